// Browser test of `skylum view` (issue 14), in Debian's headless Chromium through playwright-core.
//
// It builds nothing: it starts the release binary (SKYLUM_BIN, default target/release/skylum)
// as `skylum view --port 0`, reads the URL from the first line of its standard output, loads the
// page, moves sliders (checking the map changed, timing each redraw from the input event to the
// last panel shown, and that a fast drag leaves no backlog), finds no console error, saves a
// screenshot to docs/view.png, types a bad spec and checks the server's message appears next to
// the field, and stops the server with SIGINT (it must exit with status 0).
//
//   node tests/browser/view.test.mjs          (after `cargo build --release` / `cargo test --release`)
//
// Environment: SKYLUM_BIN (the binary), CHROMIUM (default /usr/bin/chromium), SKYLUM_VIEW_MEASURED
// (optional: a capture passed as --measured; the measured panel is then checked too),
// SKYLUM_VIEW_SCREENSHOT (default docs/view.png).

import { spawn } from "node:child_process";
import { mkdirSync } from "node:fs";
import { dirname, resolve } from "node:path";
import { fileURLToPath } from "node:url";
import { createInterface } from "node:readline";
import { chromium } from "playwright-core";

const ROOT = resolve(dirname(fileURLToPath(import.meta.url)), "..", "..");
const BIN = resolve(ROOT, process.env.SKYLUM_BIN || "target/release/skylum");
const CHROMIUM = process.env.CHROMIUM || "/usr/bin/chromium";
const SHOT = resolve(ROOT, process.env.SKYLUM_VIEW_SCREENSHOT || "docs/view.png");
const MEASURED = process.env.SKYLUM_VIEW_MEASURED || "";
const started = Date.now();

let failures = 0;
function check(ok, what) {
  console.log(`${ok ? "ok  " : "FAIL"} ${what}`);
  if (!ok) failures += 1;
}
/** Console messages, each once with its count. */
const summary = (msgs) => {
  const n = new Map();
  for (const m of msgs) n.set(m, (n.get(m) || 0) + 1);
  return [...n].map(([m, k]) => (k > 1 ? `${m} (${k}x)` : m)).join(" | ");
};
const median = (xs) => {
  const s = [...xs].sort((a, b) => a - b);
  return s.length % 2 ? s[(s.length - 1) / 2] : (s[s.length / 2 - 1] + s[s.length / 2]) / 2;
};

/** Starts the server; resolves with its URL (the first stdout line) and the child process. */
function startServer() {
  const args = ["view", "--port", "0"];
  if (MEASURED) args.push("--measured", MEASURED);
  const child = spawn(BIN, args, { stdio: ["ignore", "pipe", "pipe"] });
  let stderr = "";
  child.stderr.on("data", (d) => (stderr += d));
  return new Promise((resolveUrl, reject) => {
    const timer = setTimeout(() => reject(new Error(`no URL from ${BIN} within 30 s; stderr:\n${stderr}`)), 30000);
    child.on("error", (e) => reject(new Error(`could not start ${BIN}: ${e.message}`)));
    child.on("exit", (code) => reject(new Error(`${BIN} exited with ${code} before printing its URL; stderr:\n${stderr}`)));
    createInterface({ input: child.stdout }).once("line", (line) => {
      clearTimeout(timer);
      resolveUrl({ url: line.trim(), child, stderr: () => stderr });
    });
  });
}

function stopServer(child) {
  return new Promise((done) => {
    if (child.exitCode !== null) return done(child.exitCode);
    const timer = setTimeout(() => {
      child.kill("SIGKILL");
      done("killed after 10 s");
    }, 10000);
    child.once("exit", (code, signal) => {
      clearTimeout(timer);
      done(code ?? signal);
    });
    child.kill("SIGINT");
  });
}

const server = await startServer();
// Never leave the server behind, whatever happens below.
process.on("exit", () => server.child.exitCode === null && server.child.kill("SIGKILL"));
const { url } = server;
check(/^http:\/\/127\.0\.0\.1:\d+\/$/.test(url), `first stdout line is the URL: ${url}`);

// Playwright gives the browser a fresh, empty profile of its own.
const browser = await chromium.launch({
  executablePath: CHROMIUM,
  headless: true,
  args: [
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
  ],
});

try {
  const page = await browser.newPage({ viewport: { width: 1560, height: 1180 }, deviceScaleFactor: 1 });
  const errors = [];
  page.on("console", (m) => {
    if (m.type() === "error") errors.push(m.text());
  });
  page.on("pageerror", (e) => errors.push(`page error: ${e.message}`));

  // --- load: the default view, every panel drawn once
  const tLoad = Date.now();
  await page.goto(url);
  await page.waitForFunction(() => window.skylumView && window.skylumView.rounds.length >= 1 && window.skylumView.idle(), null, { timeout: 60000 });
  console.log(`     first view drawn ${Date.now() - tLoad} ms after navigation`);
  const skies = await page.locator(".sky").count();
  check(skies >= 2, `${skies} sky panels`);
  const mapsShown = await page.$$eval(".sky .map-img", (imgs) => imgs.filter((i) => i.complete && i.naturalWidth > 0).length);
  check(mapsShown === skies, `every sky's map is shown (${mapsShown} of ${skies})`);
  check((await page.locator("#cut-plot svg path.series").count()) >= 1, "the solar-vertical cut is drawn");

  /** Sets a range input like a user dragging it, and waits for the redraw it causes. */
  async function move(selector, value) {
    const n0 = await page.evaluate(() => window.skylumView.rounds.length);
    await page.locator(selector).evaluate((input, v) => {
      input.value = String(v);
      input.dispatchEvent(new Event("input", { bubbles: true }));
    }, value);
    await page.waitForFunction((n) => window.skylumView.rounds.length > n && window.skylumView.idle(), n0, { timeout: 30000 });
    return page.evaluate(() => window.skylumView.last);
  }
  /** A move as above, also giving the slowest request of its redraw (Resource Timing). */
  async function timedMove(selector, value) {
    const mark = await page.evaluate(() => performance.now());
    const ms = await move(selector, value);
    const slowest = await page.evaluate(
      (t) => Math.max(0, ...performance.getEntriesByType("resource").filter((e) => e.startTime >= t && e.responseStatus === 200).map((e) => e.duration)),
      mark,
    );
    return { ms, slowest };
  }

  // --- a slider changes the map
  const firstMap = page.locator(".sky .map-img").first();
  const tSlider = '.sky >> nth=0 >> .param[data-key="T"] input[type=range]';
  const before = await firstMap.screenshot();
  const specBefore = await page.locator(".sky .spec-input").first().inputValue();
  await move(tSlider, 4.5);
  const after = await firstMap.screenshot();
  const specAfter = await page.locator(".sky .spec-input").first().inputValue();
  check(!before.equals(after), "moving the turbidity slider changed the first map's pixels");
  check(specBefore !== specAfter && /T=4\.5\b/.test(specAfter), `the spec text follows the slider (${specBefore} -> ${specAfter})`);

  // --- redraw latency: input event to every panel shown (in-page clock), several moves
  await page.evaluate(() => performance.clearResourceTimings());
  const moves = [];
  for (const z of [70, 80, 50, 40, 65, 75, 55, 60]) moves.push(await timedMove("#sun-zenith", z));
  for (const t of [2, 3, 5, 2.4]) moves.push(await timedMove(tSlider, t));
  const latencies = moves.map((m) => m.ms);
  const med = median(latencies);
  console.log(`     redraw latency over ${latencies.length} slider moves (all panels, ${await page.locator("#size").inputValue()} px maps): median ${med.toFixed(0)} ms, min ${Math.min(...latencies).toFixed(0)} ms, max ${Math.max(...latencies).toFixed(0)} ms`);
  console.log(`       of which the slowest request of each redraw: median ${median(moves.map((m) => m.slowest)).toFixed(0)} ms; the page's own part (scheduling, decoding, drawing): median ${median(moves.map((m) => m.ms - m.slowest)).toFixed(0)} ms`);
  check(Number.isFinite(med), "redraw latency measured");
  // Where the time goes: each endpoint's request time (and the server's own Server-Timing total).
  const perEndpoint = await page.evaluate(() => {
    const by = {};
    for (const e of performance.getEntriesByType("resource")) {
      const path = new URL(e.name).pathname;
      if (!path.startsWith("/api/")) continue;
      const total = (e.serverTiming || []).find((t) => t.name === "total");
      (by[path] ||= []).push([e.duration, total ? total.duration : null]);
    }
    return by;
  });
  for (const [path, xs] of Object.entries(perEndpoint)) {
    const server = xs.map((x) => x[1]).filter((x) => x !== null);
    console.log(`       ${path}: ${xs.length} requests, median ${median(xs.map((x) => x[0])).toFixed(0)} ms in the browser${server.length ? `, ${median(server).toFixed(0)} ms in the server` : ""}`);
  }

  // --- no backlog: 20 inputs in quick succession, one per frame, then the last state is shown soon
  const n0 = await page.evaluate(() => window.skylumView.rounds.length);
  await page.evaluate(() => performance.clearResourceTimings());
  await page.evaluate(async () => {
    const input = document.querySelector("#sun-zenith");
    for (let k = 0; k < 20; k++) {
      input.value = String(30 + k * 2);
      input.dispatchEvent(new Event("input", { bubbles: true }));
      await new Promise((r) => requestAnimationFrame(r));
    }
  });
  await page.waitForFunction(() => window.skylumView.idle(), null, { timeout: 30000 });
  const settle = await page.evaluate(() => window.skylumView.drawnAt - window.skylumView.lastInput);
  const rounds = (await page.evaluate(() => window.skylumView.rounds.length)) - n0;
  const hash = await page.evaluate(() => location.hash);
  const drawnMaps = await page.evaluate(
    () => performance.getEntriesByType("resource").filter((e) => new URL(e.name).pathname === "/api/map.png" && e.responseStatus === 200).length,
  );
  console.log(`     fast drag of 20 inputs (one per frame): ${drawnMaps} maps answered and shown for ${20 * skies} asked (about ${(drawnMaps / skies).toFixed(0)} views on the way), the last state shown ${settle.toFixed(0)} ms after the last input`);
  check(rounds >= 1 && drawnMaps < 20 * skies, "a fast drag builds no backlog (fewer maps drawn than inputs times skies)");
  // The map shown is the server's map of the last input, byte for byte.
  const same = await page.evaluate(async () => {
    const img = document.querySelector(".sky .map-img");
    const shown = new Uint8Array(await (await fetch(img.src)).arrayBuffer());
    const spec = document.querySelector(".sky .spec-input").value;
    const q = new URLSearchParams({ spec, sun_zenith: "68", sun_azimuth: "0", size: document.querySelector("#size").value, projection: "stereographic", orientation: "sun-right", scale: "relative", bare: "1" });
    const fresh = new Uint8Array(await (await fetch(`/api/map.png?${q}`)).arrayBuffer());
    return shown.length === fresh.length && shown.every((b, k) => b === fresh[k]);
  });
  check(same, "after the drag the first map is the server's map of the last input (sun zenith 68)");
  await page.waitForFunction(() => /sun=68,/.test(location.hash), null, { timeout: 5000 }).catch(() => {});
  check(/sun=68,/.test(await page.evaluate(() => location.hash)), `the URL holds the last sun (${hash.slice(0, 80)}…)`);

  // --- the state in the URL reloads identically
  const specs = await page.$$eval(".sky .spec-input", (xs) => xs.map((x) => x.value));
  await page.reload();
  await page.waitForFunction(() => window.skylumView && window.skylumView.rounds.length >= 1 && window.skylumView.idle(), null, { timeout: 60000 });
  const specs2 = await page.$$eval(".sky .spec-input", (xs) => xs.map((x) => x.value));
  const zen2 = await page.locator("#sun-zenith").inputValue();
  check(JSON.stringify(specs) === JSON.stringify(specs2) && zen2 === "68", `a reload restores the view from the URL (${specs2.join(" | ")}, sun zenith ${zen2})`);

  // --- the download links answer with the files they name
  const hrefs = await page.evaluate(() =>
    [...document.querySelectorAll(".sky:first-of-type a.dl, #cut-dl, #ratio-dl")].map((a) => ({ text: a.textContent.trim(), href: a.href })),
  );
  const expectType = { PNG: "image/png", CSV: "text/csv", EXR: "image/x-exr" };
  for (const { text, href } of hrefs) {
    const r = await page.request.get(href);
    const type = r.headers()["content-type"] || "";
    const disp = r.headers()["content-disposition"] || "";
    const body = await r.body();
    const ok = r.status() === 200 && type.startsWith(expectType[text] || "?") && /attachment/.test(disp) && body.length > 100;
    check(ok, `download ${text} ${new URL(href).pathname}: ${r.status()} ${type}, ${body.length} bytes, ${disp || "no Content-Disposition"}`);
  }

  // --- measured capture (only when one is given)
  if (MEASURED) {
    await page.waitForSelector("#measured-panel:not([hidden]) #measured-img[src]", { timeout: 30000 });
    check(true, "the measured panel shows the capture");
    check((await page.locator("#cut-plot svg circle.meas").count()) > 0, "the capture's points are on the cut");
    await page.locator("#fit-buttons button", { hasText: /^preetham$/ }).click();
    const fitted = page.locator('.fit-result[data-model="preetham"] .fspec').first();
    await fitted.waitFor({ timeout: 60000 });
    const spec = (await fitted.textContent()).trim();
    check(/^preetham:T=[\d.]+/.test(spec), `the fit of preetham to the capture is shown: ${spec}`);
  }

  check(errors.length === 0, `no console error${errors.length ? `: ${summary(errors)}` : ""}`);

  // --- the screenshot for the README: the review's Fig. 3 case (a very clear sky, T = 1.8, the
  // sun at 72 deg) for Preetham, CIE type 12, Hosek-Wilkie and the physical sky, set through the
  // URL alone (a hash change: the view follows it)
  const nShot = await page.evaluate(() => window.skylumView.rounds.length);
  await page.goto(`${url}#sky=preetham:T=1.8&sky=cie:type=12&sky=hosek:T=1.8,albedo=0.1&sky=physical&sun=72,0&scale=relative`);
  await page.waitForFunction((n) => window.skylumView.rounds.length > n && window.skylumView.idle(), nShot, { timeout: 60000 });
  const shotSpecs = await page.$$eval(".sky .spec-input", (xs) => xs.map((x) => x.value).join(" | "));
  check(shotSpecs === "preetham:T=1.8 | cie:type=12 | hosek:T=1.8,albedo=0.1 | physical", `a pasted URL sets the view: ${shotSpecs}`);
  check(errors.length === 0, `no console error after the URL change${errors.length ? `: ${summary(errors)}` : ""}`);
  mkdirSync(dirname(SHOT), { recursive: true });
  await page.screenshot({ path: SHOT, fullPage: true });
  console.log(`     screenshot: ${SHOT}`);

  // --- the split circle, and the sun from place and time
  const eSplit = errors.length;
  const nSplit = await page.evaluate(() => window.skylumView.rounds.length);
  await page.locator('#layout button[data-v="split"]').click();
  await page.waitForFunction((n) => window.skylumView.rounds.length > n && window.skylumView.idle(), nSplit, { timeout: 30000 });
  const split = await page.$eval("#split-img", (i) => i.complete && i.naturalWidth > 0 && !document.querySelector("#split-panel").hidden);
  check(split, "the split circle shows two skies");
  const nPlace = await page.evaluate(() => window.skylumView.rounds.length);
  await page.locator('#sun-mode button[data-v="place"]').click();
  await page.waitForFunction((n) => window.skylumView.rounds.length > n && window.skylumView.idle(), nPlace, { timeout: 30000 });
  const sunText = (await page.locator("#sun-result").textContent()).trim();
  check(/^SPA: θs [\d.]+°\s+φs [\d.]+°/.test(sunText), `place and time give the SPA sun: ${sunText}`);
  await page.locator('#sun-mode button[data-v="angles"]').click();
  await page.locator('#layout button[data-v="grid"]').click();
  await page.waitForFunction(() => window.skylumView.idle(), null, { timeout: 30000 });
  check(errors.length === eSplit, `no console error in the split and place steps${errors.length > eSplit ? `: ${summary(errors.slice(eSplit))}` : ""}`);

  // --- a bad spec: the server's 400 message next to the field
  const e0 = errors.length;
  const bad = "preetham:T=0.5";
  const card = page.locator(".sky").first();
  await card.locator(".spec-input").fill(bad);
  await card.locator(".spec-err").filter({ hasText: /\S/ }).waitFor({ timeout: 15000 });
  const shown = (await card.locator(".spec-err").textContent()).trim();
  const expected = await page.evaluate(async (spec) => {
    const r = await fetch(`/api/sky?spec=${encodeURIComponent(spec)}&sun_zenith=60`);
    return { status: r.status, body: await r.json() };
  }, bad);
  check(expected.status === 400, `the server answers ${bad} with HTTP 400`);
  check(shown === expected.body.error, `the card shows the server's message: "${shown}"`);
  const nextTo = await card.evaluate((c) => {
    const input = c.querySelector(".spec-input").getBoundingClientRect();
    const err = c.querySelector(".spec-err").getBoundingClientRect();
    return err.height > 0 && err.top >= input.bottom - 1 && err.top - input.bottom < 40;
  });
  check(nextTo, "the message sits right under the spec field");
  check(await card.locator('.param.bad[data-key="T"]').count() === 1, "the T slider is marked as the wrong parameter");
  const other = errors.slice(e0).filter((e) => !/status of 400/.test(e));
  check(other.length === 0, `no console error other than the 400 itself${other.length ? `: ${summary(other)}` : ""}`);

  // --- physical-fast (issue 20) redraws as fast as Preetham: a view of the two, the sun moved,
  // each panel's map requests timed (Resource Timing, by the spec in the request)
  await page.goto(`${url}#sky=preetham:T=2.4&sky=physical-fast:T=2.4&sun=40,0&scale=relative`);
  await page.waitForFunction(() => window.skylumView && window.skylumView.rounds.length >= 1 && window.skylumView.idle(), null, { timeout: 60000 });
  await page.evaluate(() => performance.clearResourceTimings());
  for (const z of [45, 55, 65, 75, 85, 60, 50, 35]) await move("#sun-zenith", z);
  const perModel = await page.evaluate(() => {
    const by = {};
    for (const e of performance.getEntriesByType("resource")) {
      const u = new URL(e.name);
      if (u.pathname !== "/api/map.png" || e.responseStatus !== 200) continue;
      const name = (u.searchParams.get("spec") || "").split(":")[0];
      (by[name] ||= []).push(e.duration);
    }
    return by;
  });
  const pre = median(perModel["preetham"] || []);
  const fast = median(perModel["physical-fast"] || []);
  console.log(`     map requests while the sun moves: preetham median ${pre.toFixed(0)} ms (${(perModel["preetham"] || []).length}), physical-fast median ${fast.toFixed(0)} ms (${(perModel["physical-fast"] || []).length})`);
  check(Number.isFinite(pre) && Number.isFinite(fast) && fast <= 2 * pre + 25, `a physical-fast panel redraws about as fast as a Preetham panel (${fast.toFixed(0)} vs ${pre.toFixed(0)} ms)`);
} finally {
  await browser.close();
  const code = await stopServer(server.child);
  check(code === 0, `SIGINT stops the server cleanly (exit ${code})`);
}

console.log(`browser test: ${failures ? `${failures} FAILED` : "passed"} in ${((Date.now() - started) / 1000).toFixed(1)} s`);
process.exit(failures ? 1 : 0);
