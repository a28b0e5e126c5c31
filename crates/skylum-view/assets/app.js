// skylum view: the page. Plain JS modules, no framework, no build step, nothing from the network
// but this page's own server (the contract is crates/skylum-view/API.md). This module holds the
// page's state and wiring; view/ holds what has no state: DOM helpers, number formats, specs
// and the catalogue's domains, the plots.
import { $, el } from "./view/dom.js";
import { fmt, nice, prettyUnit } from "./view/numbers.js";
import { parseSpec, joinSpec, domainOf, sliderOf, decimals } from "./view/specs.js";
import { COLOURS, drawScale, drawCutPlot } from "./view/plots.js";

(() => {
  const MAX_SKIES = 4;
  const CSV_SIZE_MAX = 512; // the server's bound on /api/map.csv (api.rs MAX_CSV_SIZE)
  const SUN_KEYS = new Set(["sun_zenith", "sun_azimuth", "lat", "lon", "time", "sun_algorithm"]);
  // A random id per page load: the server drops superseded work per (client, slot).
  const CLIENT = Math.random().toString(36).slice(2, 10) + Date.now().toString(36);


  // ---------------------------------------------------------------- state

  const DEFAULT_SKIES = ["preetham:T=2.4", "cie:type=12", "hosek:T=2.4,albedo=0.1"];
  const state = {
    skies: [],
    sun: { mode: "angles", zenith: 60, azimuth: 0, lat: 48.2, lon: 16.37, date: "2006-09-21", minutes: 900, tz: "+02:00", alg: "spa" },
    scale: "relative",
    projection: "stereographic",
    orientation: "sun-right",
    size: 512,
    layout: "grid",
    split: [0, 1],
    ratio: [0, 1],
  };

  let catalogue = [];
  const byName = new Map();

  function readHash() {
    const h = new URLSearchParams(location.hash.replace(/^#/, ""));
    if (!h.has("sky") && !h.has("sun") && !h.has("place")) return false;
    const skies = h.getAll("sky").filter((s) => s.trim()).slice(0, MAX_SKIES);
    state.skies = (skies.length ? skies : DEFAULT_SKIES).map((spec) => ({ spec }));
    const num = (k, d) => (h.has(k) && Number.isFinite(Number(h.get(k))) ? Number(h.get(k)) : d);
    const sun = state.sun;
    if (h.has("place")) {
      const [lat, lon] = h.get("place").split(",").map(Number);
      sun.mode = "place";
      if (Number.isFinite(lat)) sun.lat = lat;
      if (Number.isFinite(lon)) sun.lon = lon;
      const t = /^(\d{4}-\d{2}-\d{2})T(\d{2}):(\d{2})(?::\d{2})?(Z|[+-]\d{2}:\d{2})$/.exec(h.get("time") || "");
      if (t) {
        sun.date = t[1];
        sun.minutes = Number(t[2]) * 60 + Number(t[3]);
        sun.tz = t[4] === "Z" ? "+00:00" : t[4];
      }
      sun.alg = h.get("alg") === "preetham" ? "preetham" : "spa";
    } else {
      sun.mode = "angles";
      const [z, a] = (h.get("sun") || "").split(",").map(Number);
      if (Number.isFinite(z)) sun.zenith = z;
      if (Number.isFinite(a)) sun.azimuth = a;
    }
    const pick = (k, allowed, d) => (allowed.includes(h.get(k)) ? h.get(k) : d);
    state.scale = pick("scale", ["relative", "absolute"], "relative");
    state.projection = pick("proj", ["stereographic", "equidistant", "equisolid", "equirect"], "stereographic");
    state.orientation = pick("orient", ["sun-right", "north-up"], "sun-right");
    state.size = Math.round(Math.min(1024, Math.max(16, num("size", 512))));
    state.layout = pick("layout", ["grid", "split"], "grid");
    const pair = (k) => {
      const v = (h.get(k) || "").split(",").map((x) => Number(x) - 1);
      return v.length === 2 && v.every((x) => Number.isInteger(x) && x >= 0) ? v : [0, 1];
    };
    state.split = pair("split");
    state.ratio = pair("ratio");
    return true;
  }

  function hashOf() {
    const h = new URLSearchParams();
    for (const s of state.skies) h.append("sky", s.spec);
    const sun = state.sun;
    if (sun.mode === "place") {
      h.set("place", `${fmt(sun.lat)},${fmt(sun.lon)}`);
      h.set("time", timeOf(sun));
      h.set("alg", sun.alg);
    } else {
      h.set("sun", `${fmt(sun.zenith)},${fmt(sun.azimuth)}`);
    }
    h.set("scale", state.scale);
    h.set("proj", state.projection);
    h.set("orient", state.orientation);
    h.set("size", String(state.size));
    h.set("layout", state.layout);
    h.set("split", state.split.map((i) => i + 1).join(","));
    h.set("ratio", state.ratio.map((i) => i + 1).join(","));
    // Readable links: ':', ',' and '=' need no escape inside a value (URLSearchParams splits a
    // pair at its first '=' only).
    return h.toString().replace(/%3A/g, ":").replace(/%2C/g, ",").replace(/%3D/g, "=");
  }
  let hashTimer = 0;
  let lastHash = "";
  function saveHash() {
    clearTimeout(hashTimer);
    hashTimer = setTimeout(() => {
      lastHash = "#" + hashOf();
      if (location.hash !== lastHash) history.replaceState(null, "", lastHash);
      document.title = `skylum view — ${state.skies.map((s) => s.spec).join(" · ")}`;
    }, 120);
  }

  const pad2 = (n) => String(n).padStart(2, "0");
  const todText = (min) => `${pad2(Math.floor(min / 60))}:${pad2(min % 60)}`;
  const timeOf = (sun) => `${sun.date}T${todText(sun.minutes)}:00${sun.tz}`;

  /** The sun as query parameters. */
  function sunQuery() {
    const sun = state.sun;
    if (sun.mode === "place") {
      return { lat: fmt(sun.lat), lon: fmt(sun.lon), time: timeOf(sun), sun_algorithm: sun.alg };
    }
    return { sun_zenith: fmt(sun.zenith), sun_azimuth: fmt(sun.azimuth) };
  }
  const mapQuery = () => ({
    size: String(state.size),
    projection: state.projection,
    orientation: state.orientation,
    scale: state.scale,
  });
  function url(path, ...parts) {
    const q = new URLSearchParams();
    for (const part of parts) {
      for (const [k, v] of Array.isArray(part) ? part : Object.entries(part)) q.append(k, v);
    }
    return `${path}?${q.toString()}`;
  }

  // ---------------------------------------------------------------- requests

  class ApiError extends Error {
    constructor(message, param, key, status) {
      super(message);
      this.param = param;
      this.key = key;
      this.status = status;
    }
  }
  class Superseded extends Error {}
  const isQuiet = (e) => e instanceof Superseded || e.name === "AbortError";

  const inflight = new Map(); // slot -> AbortController
  let seq = 0;

  /** One GET for a slot; a newer request on the same slot aborts this one (and the server drops it). */
  async function request(slot, path, kind) {
    inflight.get(slot)?.abort();
    const ac = new AbortController();
    inflight.set(slot, ac);
    seq += 1;
    const sep = path.includes("?") ? "&" : "?";
    const full = `${path}${sep}client=${CLIENT}&slot=${encodeURIComponent(slot)}&seq=${seq}`;
    try {
      const r = await fetch(full, { signal: ac.signal });
      if (r.status === 409) throw new Superseded("superseded");
      if (!r.ok) {
        let j = null;
        try {
          j = await r.json();
        } catch (_) {
          j = null;
        }
        throw new ApiError(j?.error || `${r.status} ${r.statusText}`, j?.param, j?.key, r.status);
      }
      const body = kind === "blob" ? await r.blob() : await r.json();
      if (ac.signal.aborted) throw new DOMException("aborted", "AbortError");
      if (kind === "blob") body.headers = r.headers;
      return body;
    } finally {
      if (inflight.get(slot) === ac) inflight.delete(slot);
    }
  }

  /** Fetches a picture and shows it in `img` once decoded (the old one stays until then). */
  async function loadImage(slot, img, path) {
    const blob = await request(slot, path, "blob");
    const src = URL.createObjectURL(blob);
    const probe = new Image();
    probe.src = src;
    try {
      await probe.decode();
    } catch (e) {
      URL.revokeObjectURL(src);
      throw e;
    }
    if (inflight.has(slot)) {
      URL.revokeObjectURL(src); // a newer request started meanwhile
      throw new Superseded("superseded");
    }
    const old = img.dataset.blob;
    img.src = src;
    img.dataset.blob = src;
    await img.decode().catch(() => {});
    if (old) URL.revokeObjectURL(old);
    return blob;
  }

  // ---------------------------------------------------------------- redraw rounds

  // Each round of requests started by one (coalesced) change is timed from the first input that
  // caused it to the moment its last panel is shown; a newer round replaces an unfinished one.
  // For the browser test: rounds drawn, and whether anything is still to draw.
  const perf = { rounds: [], current: null, idle: () => !pending.size && !frame && !dirty.size && !holdTimer };
  window.skylumView = perf;
  let dirty = new Set();
  let dirtySince = null;
  let frame = 0;

  // While a round is in flight, newer input waits for it (so a dragged slider shows frame after
  // frame without flooding the two cores) — but never longer than HOLD_MS: then the newest state
  // is sent at once, the old requests are aborted and the server drops them (client/slot/seq).
  const HOLD_MS = 250;
  let holdTimer = 0;
  function invalidate(...what) {
    for (const w of what) dirty.add(w);
    perf.lastInput = performance.now();
    if (dirtySince === null) dirtySince = perf.lastInput;
    schedule();
  }
  function schedule() {
    if (frame || !dirty.size) return;
    const busy = pending.size > 0 && perf.current && !perf.current.done;
    const age = busy ? performance.now() - perf.current.sent : 0;
    if (!busy || age >= HOLD_MS) {
      clearTimeout(holdTimer);
      holdTimer = 0;
      frame = requestAnimationFrame(flush);
    } else if (!holdTimer) {
      holdTimer = setTimeout(() => {
        holdTimer = 0;
        schedule();
      }, HOLD_MS - age);
    }
  }

  function flush() {
    frame = 0;
    const what = dirty;
    dirty = new Set();
    const t0 = dirtySince ?? performance.now();
    dirtySince = null;
    const round = { id: (perf.current?.id ?? 0) + 1, t0, sent: performance.now(), tasks: [] };
    perf.current = round;
    const all = what.has("all");
    const skyJson = [];
    state.skies.forEach((sky, i) => {
      if (all || what.has("skies") || what.has(`sky${i}`)) {
        const p = drawSky(i);
        skyJson[i] = p.json;
        round.tasks.push(p.json, p.map);
      }
    });
    if (all || what.has("split")) round.tasks.push(drawSplit());
    if (all || what.has("ratio")) round.tasks.push(drawRatio());
    if (all || what.has("cut")) round.tasks.push(drawCut(skyJson));
    if (all || what.has("measured")) round.tasks.push(drawMeasured());
    if (all || what.has("sun")) round.tasks.push(drawSun());
    if (all || what.has("legend")) round.tasks.push(drawLegend());
    updateDownloads();
    saveHash();
    setStatus("busy");
    if (!round.tasks.length) round.tasks.push(Promise.resolve());
    // The view is drawn when every task still alive has settled (those of an older round too,
    // unless superseded): the round is timed from its first input to that moment.
    for (const t of round.tasks) {
      const task = Promise.resolve(t).catch(() => {});
      pending.add(task);
      task.then(() => {
        pending.delete(task);
        const cur = perf.current;
        if (pending.size || frame || cur.done) return;
        if (dirty.size) {
          schedule(); // newer input waited for this round: draw it now
          return;
        }
        cur.done = true;
        const ms = performance.now() - cur.t0;
        perf.rounds.push({ id: cur.id, ms, at: Date.now() });
        perf.last = ms;
        perf.drawnAt = performance.now();
        setStatus(`redrawn in ${Math.round(ms)} ms`);
        document.dispatchEvent(new CustomEvent("skylum:drawn", { detail: { ms, id: cur.id } }));
      });
    }
  }
  const pending = new Set();

  function setStatus(text) {
    const s = $("#status");
    if (text === "busy") {
      s.classList.add("busy");
      s.textContent = "drawing…";
    } else {
      s.classList.remove("busy");
      s.textContent = text;
    }
  }

  /** Runs a panel's task: spinner while loading, quiet on supersession, its error in `onError`. */
  async function guarded(box, task, onError) {
    box?.classList.add("loading");
    try {
      const r = await task();
      box?.classList.remove("loading", "failed");
      return r;
    } catch (e) {
      if (isQuiet(e)) return undefined;
      box?.classList.remove("loading");
      box?.classList.add("failed");
      onError(e);
      return undefined;
    } finally {
      if (box && !inflightFor(box)) box.classList.remove("loading");
    }
  }
  const inflightFor = (box) => box.dataset.slot && inflight.has(box.dataset.slot);

  // ---------------------------------------------------------------- the sky cards

  const cards = []; // per sky: {root, els...}

  function modelOptions(select, current) {
    select.replaceChildren();
    for (const m of catalogue) select.append(el("option", { value: m.name, text: m.name, title: m.summary }));
    if (!byName.has(current)) select.append(el("option", { value: current, text: current || "?" }));
    select.value = current;
  }

  function buildCards() {
    const box = $("#skies");
    box.replaceChildren();
    cards.length = 0;
    state.skies.forEach((sky, i) => {
      const root = $("#sky-card").content.firstElementChild.cloneNode(true);
      const c = {
        root,
        model: $(".model", root),
        params: $(".params", root),
        spec: $(".spec-input", root),
        err: $(".spec-err", root),
        map: $(".map", root),
        img: $(".map-img", root),
        msg: $(".map-msg", root),
        zl: $(".zl", root),
        xy: $(".xy", root),
        diags: $(".diags", root),
        dl: { png: $(".dl-png", root), csv: $(".dl-csv", root), exr: $(".dl-exr", root) },
        rows: new Map(),
        modelName: null,
      };
      root.dataset.index = String(i);
      $(".swatch", root).style.background = COLOURS[i];
      $(".label", root).textContent = `Sky ${i + 1}`;
      c.img.alt = `map of sky ${i + 1}`;
      c.map.dataset.slot = `map${i}`;
      $(".remove", root).hidden = state.skies.length <= 1;
      $(".remove", root).addEventListener("click", () => removeSky(i));
      c.model.addEventListener("change", () => {
        const m = byName.get(c.model.value);
        setSpec(i, m ? m.example : c.model.value);
      });
      c.spec.value = sky.spec;
      c.spec.addEventListener("input", () => {
        state.skies[i].spec = c.spec.value;
        syncForm(i);
        invalidate(`sky${i}`, "cut", "split", "ratio");
      });
      bindCursor(c.map);
      cards.push(c);
      box.append(root);
      syncForm(i);
    });
    if (state.skies.length < MAX_SKIES) {
      const add = el("button", { type: "button", class: "add-sky", title: "Add a sky (up to four)", text: "+ add sky" });
      add.addEventListener("click", addSky);
      box.append(add);
    }
    box.className = `skies n${state.skies.length} layout-${state.layout}`;
    for (const c of cards) c.map.classList.toggle("equirect", state.projection === "equirect");
    refreshPickers();
  }

  function addSky() {
    if (state.skies.length >= MAX_SKIES) return;
    const used = new Set(state.skies.map((s) => parseSpec(s.spec).name));
    const next = catalogue.find((m) => !used.has(m.name)) || catalogue[0];
    state.skies.push({ spec: next ? next.example : "preetham:T=2.4" });
    buildCards();
    invalidate("skies", "split", "ratio", "cut");
  }
  function removeSky(i) {
    if (state.skies.length <= 1) return;
    state.skies.splice(i, 1);
    const fix = (pair) => pair.map((j) => (j === i ? 0 : j > i ? j - 1 : j));
    state.split = fix(state.split);
    state.ratio = fix(state.ratio);
    buildCards();
    invalidate("skies", "split", "ratio", "cut");
  }

  function setSpec(i, spec) {
    state.skies[i].spec = spec;
    cards[i].spec.value = spec;
    syncForm(i);
    invalidate(`sky${i}`, "cut", "split", "ratio");
  }

  /** Builds (when the model changed) and fills the form of sky `i` from its spec text. */
  function syncForm(i) {
    const c = cards[i];
    const { name, pairs } = parseSpec(state.skies[i].spec);
    const given = new Map(pairs);
    if (c.modelName !== name) {
      c.modelName = name;
      modelOptions(c.model, name);
      buildForm(i, name);
    }
    const m = byName.get(name);
    if (!m) return;
    for (const p of m.parameters) {
      const row = c.rows.get(p.key);
      if (!row) continue;
      const has = given.has(p.key);
      const text = has ? given.get(p.key) : p.default ?? "";
      if (row.kind === "choice") {
        if (![...row.select.options].some((o) => o.value === text) && text) row.select.append(el("option", { value: text, text }));
        row.select.value = text || row.select.options[0]?.value;
      } else {
        if (row.use) row.use.checked = has;
        row.root.classList.toggle("off", !!row.use && !has);
        if (document.activeElement !== row.number || !has) row.number.value = text;
        const v = Number(text);
        if (text !== "" && Number.isFinite(v)) row.setSlider(v);
      }
    }
  }

  function buildForm(i, name) {
    const c = cards[i];
    c.params.replaceChildren();
    c.rows.clear();
    const m = byName.get(name);
    if (!m) return;
    for (const p of m.parameters) {
      const parsed = domainOf(p);
      const id = `s${i}-${p.key}`;
      const title = `${p.description}\nvalid: ${p.valid}${p.default !== null ? `\ndefault: ${p.default}` : ""}`;
      const pname = el("label", { class: "pname", for: id, title });
      const root = el("div", { class: "param", "data-key": p.key });
      if (parsed.choices) {
        const select = el("select", { id, "aria-label": p.key, title });
        for (const ch of parsed.choices) select.append(el("option", { value: ch, text: ch }));
        pname.append(p.key);
        root.append(pname, select);
        select.addEventListener("change", () => formChanged(i));
        c.rows.set(p.key, { kind: "choice", root, select, p });
      } else {
        const sl = sliderOf(p);
        const required = p.required;
        const optional = p.default === null && !required;
        let use = null;
        if (optional) {
          use = el("input", { type: "checkbox", "aria-label": `use ${p.key}`, title: `give ${p.key}` });
          pname.append(use);
          use.addEventListener("change", () => formChanged(i));
        }
        pname.append(p.key);
        if (p.unit) pname.append(el("span", { class: "unit", text: prettyUnit(p.unit) }));
        const range = el("input", { type: "range", min: 0, max: 1000, step: 1, "aria-label": p.key, title });
        if (!sl.log) {
          range.min = sl.min;
          range.max = sl.max;
          range.step = sl.step;
        }
        const number = el("input", { type: "number", id, step: sl.integer ? 1 : "any", "aria-label": `${p.key} value`, title });
        root.append(pname, range, number);
        const toValue = () => {
          if (!sl.log) return Number(range.value);
          const f = Number(range.value) / 1000;
          const v = Math.exp(Math.log(sl.min) + f * (Math.log(sl.max) - Math.log(sl.min)));
          return Number(v.toPrecision(3));
        };
        const setSlider = (v) => {
          if (sl.log) range.value = String(Math.round((1000 * (Math.log(Math.max(v, sl.min)) - Math.log(sl.min))) / (Math.log(sl.max) - Math.log(sl.min))));
          else range.value = String(v);
        };
        const text = (v) => (sl.integer ? String(Math.round(v)) : sl.log ? fmt(v, 3) : Number(v.toFixed(decimals(sl.step))).toString());
        range.addEventListener("input", () => {
          number.value = text(toValue());
          if (use) use.checked = true;
          formChanged(i);
        });
        number.addEventListener("input", () => {
          if (use && number.value !== "") use.checked = true;
          const v = Number(number.value);
          if (number.value !== "" && Number.isFinite(v)) setSlider(v);
          formChanged(i);
        });
        c.rows.set(p.key, { kind: "number", root, range, number, use, setSlider, p });
      }
      c.params.append(root);
    }
  }

  /** The spec from the form of sky `i`; keys the form does not know stay as the text had them. */
  function formChanged(i) {
    const c = cards[i];
    const { name, pairs } = parseSpec(state.skies[i].spec);
    const m = byName.get(name);
    if (!m) return;
    const known = new Set(m.parameters.map((p) => p.key));
    const out = [];
    for (const p of m.parameters) {
      const row = c.rows.get(p.key);
      if (row.kind === "choice") {
        if (row.select.value !== (p.default ?? "")) out.push([p.key, row.select.value]);
      } else {
        row.root.classList.toggle("off", !!row.use && !row.use.checked);
        if (row.use && !row.use.checked) continue;
        const t = row.number.value.trim();
        if (t === "") continue;
        if (!row.use && p.default !== null && Number(t) === Number(p.default)) continue;
        out.push([p.key, t]);
      }
    }
    for (const [k, v] of pairs) if (!known.has(k)) out.push([k, v]);
    const spec = joinSpec(name, out);
    state.skies[i].spec = spec;
    c.spec.value = spec;
    invalidate(`sky${i}`, "cut", "split", "ratio");
  }

  /** Shows a 400 next to the field it names: the spec (and the slider of the key), or the sun. */
  function showError(e, where) {
    if (e instanceof ApiError && SUN_KEYS.has(e.param)) {
      $("#sun-error").textContent = e.message;
      return "sun";
    }
    if (e instanceof ApiError && e.status === 400 && where.card && ["spec", "upper", "lower", "a", "b"].includes(e.param)) {
      const c = where.card;
      c.err.textContent = e.message;
      c.spec.classList.add("bad");
      c.spec.setAttribute("aria-invalid", "true");
      const key = e.key || keyInMessage(e.message);
      for (const [k, row] of c.rows) row.root.classList.toggle("bad", k === key);
      return "spec";
    }
    where.msg.textContent = e.message;
    // A relative-only CIE sky on the absolute scale: offer it an absolute scale in one click.
    const i = where.card ? cards.indexOf(where.card) : -1;
    if (i >= 0 && e.param === "scale" && parseSpec(state.skies[i].spec).name === "cie" && !/\b(Lz|Dv|DvEv|Tv)=/.test(state.skies[i].spec)) {
      const b = el("button", { type: "button", class: "fix", text: "give it Dv = 20000 lx", title: "diffuse horizontal illuminance; Lz from the exact integral" });
      b.addEventListener("click", () => setSpec(i, `${state.skies[i].spec},Dv=20000`));
      where.msg.append(" ", b);
    }
    return "panel";
  }
  function keyInMessage(msg) {
    let m = /[\w-]+:(\w+) = /.exec(msg);
    if (m) return m[1];
    m = /parameter '(\w+)'/.exec(msg);
    return m ? m[1] : null;
  }
  function clearSpecError(c) {
    c.err.textContent = "";
    c.spec.classList.remove("bad");
    c.spec.removeAttribute("aria-invalid");
    for (const row of c.rows.values()) row.root.classList.remove("bad");
  }

  /** The zenith readout and diagnostics of a card from a /api/sky answer. */
  function showSky(c, sky) {
    clearSpecError(c);
    $("#sun-error").textContent = "";
    if (sky.zenith_luminance !== null && sky.zenith_luminance !== undefined) {
      c.zl.replaceChildren("L", el("sub", { text: "z" }), ` ${nice(sky.zenith_luminance)} cd/m²`);
      c.zl.title = "zenith luminance";
    } else {
      c.zl.textContent = sky.absolute === false ? "relative only (no absolute scale)" : "Lz —";
      c.zl.title = sky.absolute_problem || "";
    }
    if (sky.invalid_fraction > 0) {
      c.zl.append(el("span", { class: "invalid-share", title: "share of the sky's pixels where the model is negative or invalid (outlined on the map)", text: ` · ${nice(sky.invalid_fraction * 100, 3)} % invalid` }));
    }
    c.xy.textContent = Number.isFinite(sky.zenith_x) && Number.isFinite(sky.zenith_y) ? `x ${sky.zenith_x.toFixed(4)}  y ${sky.zenith_y.toFixed(4)}` : "";
    c.diags.replaceChildren(
      ...(sky.diagnostics || []).map((d) => el("li", { title: d.kind }, d.message, el("span", { class: "kind", text: `[${d.kind}]` }))),
    );
  }
  function clearSky(c) {
    c.zl.textContent = "";
    c.xy.textContent = "";
    c.diags.replaceChildren();
  }
  /** The /api/sky JSON that map.png carries in `X-Skylum-Sky` (JSON, or percent-encoded JSON). */
  function skyHeader(blob) {
    const h = blob?.headers?.get("X-Skylum-Sky");
    if (!h) return null;
    try {
      return JSON.parse(h.startsWith("%") ? decodeURIComponent(h) : h);
    } catch (_) {
      return null;
    }
  }
  // Whether map.png carries the sky's JSON (then the page asks /api/sky only without a map).
  let skyInMap = null;

  /** The zenith readout, diagnostics and map of sky `i`. */
  function drawSky(i) {
    const c = cards[i];
    const spec = state.skies[i].spec;
    const q = [["spec", spec]];
    const withMap = state.layout !== "split";
    const viaMap = withMap && skyInMap === true;
    const fetchSky = async () => {
      try {
        const sky = await request(`sky${i}`, url("/api/sky", q, sunQuery()), "json");
        showSky(c, sky);
        return sky;
      } catch (e) {
        if (isQuiet(e)) throw e;
        clearSky(c);
        showError(e, { card: c, msg: c.msg });
        throw e;
      }
    };
    const map = withMap
      ? (async () => {
          const slot = `map${i}`;
          c.map.classList.add("loading");
          try {
            const blob = await loadImage(slot, c.img, url("/api/map.png", q, sunQuery(), mapQuery(), { bare: "1" }));
            c.map.classList.remove("loading", "failed");
            c.msg.textContent = "";
            const sky = skyHeader(blob);
            skyInMap = sky !== null;
            if (sky) showSky(c, sky);
            return sky;
          } catch (e) {
            if (!inflight.has(slot)) c.map.classList.remove("loading");
            if (isQuiet(e)) throw e;
            c.map.classList.add("failed");
            if (showError(e, { card: c, msg: c.msg }) !== "panel") c.msg.textContent = "";
            if (viaMap && e instanceof ApiError && e.param === "spec") clearSky(c);
            throw e;
          }
        })()
      : Promise.resolve(null);
    map.catch(() => {});
    const json = viaMap
      ? map.then(
          (sky) => sky ?? fetchSky(),
          (e) => (isQuiet(e) || (e instanceof ApiError && e.param === "spec") ? Promise.reject(e) : fetchSky()),
        )
      : fetchSky();
    json.catch(() => {});
    return { json, map };
  }

  // ---------------------------------------------------------------- split, ratio, cut

  function refreshPickers() {
    const n = state.skies.length;
    for (const pair of [state.split, state.ratio]) {
      for (let k = 0; k < 2; k++) if (pair[k] >= n) pair[k] = Math.min(k, n - 1);
    }
    const fill = (select, value) => {
      select.replaceChildren(...state.skies.map((s, i) => el("option", { value: i, text: `Sky ${i + 1}`, title: s.spec })));
      select.value = String(value);
    };
    fill($("#split-upper"), state.split[0]);
    fill($("#split-lower"), state.split[1]);
    fill($("#ratio-a"), state.ratio[0]);
    fill($("#ratio-b"), state.ratio[1]);
    $("#split-panel").hidden = state.layout !== "split";
  }

  function drawSplit() {
    if (state.layout !== "split") return Promise.resolve();
    const box = $("#split-panel .map");
    box.dataset.slot = "split";
    box.classList.toggle("equirect", state.projection === "equirect");
    const [u, l] = state.split;
    const msg = $("#split-msg");
    return guarded(
      box,
      async () => {
        await loadImage("split", $("#split-img"), splitUrl(u, l, { bare: "1" }));
        msg.textContent = "";
      },
      (e) => {
        const i = e.param === "lower" || e.key === "lower" ? l : u;
        const where = showError(e, { card: cards[i], msg });
        if (where === "spec" || (where === "panel" && ["upper", "lower"].includes(e.key))) msg.textContent = `Sky ${i + 1}: ${e.message}`;
      },
    );
  }
  const splitUrl = (u, l, extra = {}) =>
    url("/api/split.png", [["upper", state.skies[u].spec], ["lower", state.skies[l].spec]], sunQuery(), mapQuery(), extra);
  const ratioUrl = (a, b, extra = {}) =>
    url("/api/ratio.png", [["a", state.skies[a].spec], ["b", state.skies[b].spec]], sunQuery(), mapQuery(), extra);

  function drawRatio() {
    const box = $("#ratio-panel .map");
    box.dataset.slot = "ratio";
    box.classList.toggle("equirect", state.projection === "equirect");
    const [a, b] = state.ratio;
    const msg = $("#ratio-msg");
    const img = $("#ratio-img");
    if (a === b) {
      msg.textContent = "choose two different skies";
      msg.className = "map-msg note";
      img.removeAttribute("src");
      return Promise.resolve();
    }
    msg.className = "map-msg";
    $("#ratio-what").textContent = state.scale === "relative" ? "each sky relative to its own zenith" : "absolute luminances";
    // The ratio's legend, for the span the picture says it used (X-Skylum-Ratio-Span).
    const legendFor = async (span) => {
      const key = `ratio:${span}`;
      let scale = scaleCache.get(key);
      if (!scale) {
        scale = await request("ratio-scale", url("/api/scale.json", { scale: "ratio", span: String(span) }), "json");
        scaleCache.set(key, scale);
      }
      scaleCache.set("ratio", scale);
      const box = $("#ratio-legend");
      if (box.dataset.span !== String(span)) {
        drawScale(box, scale, true);
        box.dataset.span = String(span);
      }
    };
    const pic = guarded(
      box,
      async () => {
        const blob = await loadImage("ratio", img, ratioUrl(a, b, { bare: "1" }));
        msg.textContent = "";
        const span = Number(blob.headers?.get("X-Skylum-Ratio-Span") || 1);
        await legendFor(Number.isFinite(span) && span > 0 ? span : 1).catch((e) => {
          if (!isQuiet(e)) $("#ratio-legend").replaceChildren();
        });
      },
      (e) => {
        const which = ["a", "b"].includes(e.param) ? e.param : ["a", "b"].includes(e.key) ? e.key : null;
        const i = which === "b" ? b : a;
        msg.textContent = which ? `Sky ${i + 1}: ${e.message}` : e.message;
      },
    );
    return pic;
  }

  let lastCut = null;
  /**
   * The solar-vertical cut of every sky. Sent at once with every spec; when the server refuses a
   * spec (a bad one, whose card says why), sent again with the specs this round's sky answers
   * accepted, so one bad sky does not empty the plot.
   */
  async function drawCut(skyJson) {
    const msg = $("#cut-msg");
    const fetchCut = (ok) => request("cut", url("/api/cut.json", ok.map((i) => ["spec", state.skies[i].spec]), sunQuery(), { scale: state.scale }), "json");
    let ok = state.skies.map((_, i) => i).filter((i) => skyJson[i] || !cards[i].err.textContent);
    let data;
    try {
      data = await fetchCut(ok);
    } catch (e) {
      if (isQuiet(e)) return;
      if (!(e instanceof ApiError && e.status === 400 && e.param === "spec")) {
        if (e instanceof ApiError && SUN_KEYS.has(e.param)) $("#sun-error").textContent = e.message;
        else msg.textContent = e.message;
        return;
      }
      const good = [];
      for (const i of ok) {
        try {
          if (skyJson[i]) await skyJson[i];
          good.push(i);
        } catch (e2) {
          if (isQuiet(e2)) return;
        }
      }
      ok = good;
      if (!ok.length) {
        msg.textContent = "no valid sky to cut";
        renderCut(null, []);
        return;
      }
      try {
        data = await fetchCut(ok);
      } catch (e2) {
        if (!isQuiet(e2)) msg.textContent = e2.message;
        return;
      }
    }
    msg.textContent = "";
    lastCut = { data, ok };
    renderCut(data, ok);
  }

  /** The cut as an SVG line plot (`drawCutPlot`) at the current scale and sun. */
  function renderCut(data, ok) {
    const sunZ = lastSun?.zenith_deg ?? (state.sun.mode === "angles" ? state.sun.zenith : null);
    drawCutPlot($("#cut-plot"), $("#cut-sub"), data, ok, state.scale === "relative", sunZ);
  }

  // ---------------------------------------------------------------- legend

  const scaleCache = new Map();
  async function drawLegend() {
    let scale = scaleCache.get(state.scale);
    if (!scale) {
      scale = await request("legend", url("/api/scale.json", { scale: state.scale }), "json");
      scaleCache.set(state.scale, scale);
    }
    drawScale($("#legend"), scale, false);
  }

  // ---------------------------------------------------------------- the sun

  let lastSun = null;
  async function drawSun() {
    const out = $("#sun-result");
    if (state.sun.mode !== "place") {
      lastSun = null;
      return;
    }
    try {
      const q = sunQuery();
      const sun = await request("sun", url("/api/sun", { lat: q.lat, lon: q.lon, time: q.time, sun_algorithm: q.sun_algorithm }), "json");
      lastSun = sun;
      const alg = sun.algorithm === "preetham" ? "Preetham A.6" : "SPA";
      out.textContent = `${alg}: θs ${fmt(sun.zenith_deg, 5)}°  φs ${fmt(sun.azimuth_deg, 5)}°${sun.above_horizon === false ? "  (below the horizon)" : ""}`;
      $("#sun-error").textContent = "";
      if (lastCut) renderCut(lastCut.data, lastCut.ok);
    } catch (e) {
      if (isQuiet(e)) return;
      out.textContent = "";
      $("#sun-error").textContent = e.message;
    }
  }

  // ---------------------------------------------------------------- measured

  let measured = null;
  async function drawMeasured() {
    if (!measured) return;
    const box = $("#measured-panel .map");
    box.dataset.slot = "measured";
    box.classList.toggle("equirect", state.projection === "equirect");
    await guarded(
      box,
      async () => {
        await loadImage("measured", $("#measured-img"), url("/api/measured.png", mapQuery(), { bare: "1" }));
        $("#measured-msg").textContent = "";
      },
      (e) => ($("#measured-msg").textContent = e.message),
    );
  }

  function measuredSun(m) {
    const s = m.sun || m;
    const z = s.zenith_deg ?? s.sun_zenith_deg;
    const a = s.azimuth_deg ?? s.sun_azimuth_deg;
    return Number.isFinite(z) ? { z, a: Number.isFinite(a) ? a : 0 } : null;
  }

  async function initMeasured() {
    let m;
    try {
      const r = await fetch("/api/measured.json", { headers: { accept: "application/json" } });
      if (!r.ok) return;
      m = await r.json();
    } catch (_) {
      return;
    }
    if (!m || m.available === false) return;
    measured = m;
    $("#measured-panel").hidden = false;
    $(".analysis").classList.add("with-measured");
    $("#measured-name").textContent = m.name || "";
    const sun = measuredSun(m);
    const parts = [];
    if (sun) parts.push(`sun θs ${fmt(sun.z, 4)}°  φs ${fmt(sun.a, 4)}°`);
    const n = m.samples ?? m.sample_count;
    if (n !== undefined) parts.push(`${n} samples`);
    if (m.bad) parts.push(`${m.bad} flagged bad`);
    if (m.time) parts.push(m.time);
    $("#measured-info").textContent = parts.join(" · ");
    $("#measured-sun").disabled = !sun;
    $("#measured-sun").addEventListener("click", () => {
      if (!sun) return;
      state.sun.mode = "angles";
      state.sun.zenith = Number(sun.z.toFixed(2));
      state.sun.azimuth = Number((((sun.a % 360) + 360) % 360).toFixed(2));
      syncSunControls();
      invalidate(...SUN_DEPENDENT);
    });
    const fb = $("#fit-buttons");
    // The models the catalogue declares fittable (its `fit` entries), and all of them ranked.
    const fittable = catalogue.filter((m) => m.fit).map((m) => m.name);
    for (const model of [...fittable, "all"]) {
      const title = model === "all" ? "fit every model to the capture and rank them (as skylum fit --model all; the physical sky takes tens of seconds)" : `fit ${model} to the capture (as skylum fit)`;
      const b = el("button", { type: "button", text: model, title });
      b.addEventListener("click", () => fit(model, b));
      fb.append(b);
    }
    $("#measured-dl").href = url("/api/measured.png", mapQuery(), { download: "1" });
    invalidate("measured", "cut");
  }

  async function fit(model, button) {
    const results = $("#fit-results");
    let box = results.querySelector(`[data-model="${model}"]`);
    if (!box) {
      box = el("div", { class: "fit-result", "data-model": model });
      results.append(box);
    }
    box.replaceChildren(el("span", { class: "lab", text: `fitting ${model}…` }));
    button.disabled = true;
    try {
      const r = await request(`fit-${model}`, url("/api/fit.json", { model }), "json");
      const fits = r.fits || [];
      const head = el("div", { class: "fit-head" }, el("b", { text: model }), el("span", { class: "lab", text: ` to ${r.target ?? "the capture"} · ${r.samples ?? "?"} samples${r.excluded ? `, ${r.excluded} excluded` : ""}` }));
      const dl = el("dl");
      const cand = (c) => (c ? `${c.spec}  (error ${nice(c.error, 4)}${c.scale !== undefined && c.scale !== null && c.scale !== 1 ? `, k ${nice(c.scale, 4)}` : ""})` : "—");
      let best = null;
      for (const f of fits) {
        if (f.ranking) {
          // `all`: one line per model in rank order.
          const ol = el("ol", { class: "fit-ranking" });
          for (const e of f.ranking) {
            if (e.best) {
              best ??= e.best.spec;
              ol.append(el("li", {}, el("span", { class: "fspec", text: e.best.spec }), ` error ${nice(e.best.error, 4)}`));
            } else ol.append(el("li", { class: "err", text: `${e.model}: ${e.error ?? "not fitted"}` }));
          }
          dl.append(el("dt", { text: f.measure }), el("dd", {}, ol));
          continue;
        }
        best ??= f.best?.spec;
        dl.append(el("dt", { text: f.measure }), el("dd", {}, el("span", { class: "fspec", text: f.best?.spec ?? "?" }), ` error ${nice(f.best?.error, 4)}${f.best?.scale !== undefined && f.best?.scale !== null && f.measure !== "absolute" ? `, k ${nice(f.best.scale, 4)}` : ""}`));
        if (f.runner_up) dl.append(el("dt", { text: "runner-up" }), el("dd", { text: cand(f.runner_up) }));
        if (f.invalid_better) dl.append(el("dt", { text: "invalid, better" }), el("dd", { text: `${cand(f.invalid_better)} — ${f.invalid_better.why ?? ""}` }));
      }
      box.replaceChildren(head, dl);
      if (r.error_definition) box.title = `error: ${r.error_definition}`;
      const spec = best;
      if (spec) {
        const use = el("button", { type: "button", text: "show as a sky", title: "Put this spec into a sky panel (the last one when all four are used)" });
        use.addEventListener("click", () => {
          if (state.skies.length < MAX_SKIES) {
            state.skies.push({ spec });
            buildCards();
            invalidate("skies", "split", "ratio", "cut");
          } else setSpec(MAX_SKIES - 1, spec);
        });
        box.append(use);
      }
    } catch (e) {
      if (!isQuiet(e)) box.replaceChildren(el("span", { class: "err", text: `${model}: ${e.message}` }));
    } finally {
      button.disabled = false;
    }
  }

  // ---------------------------------------------------------------- the cursor on the maps

  // One cursor on every map of the same geometry: the direction under the pointer, inverted from
  // the projection as skylum::projection does (plane (-1, 1)^2 over the picture, y up; fisheyes
  // r = tan(Z/2), Z/(pi/2), sqrt(2) sin(Z/2); azimuth counter-clockwise from the right horizon,
  // which is the sun's azimuth for `sun-right` and 270 deg for `north-up`, looking up).
  const D = Math.PI / 180;
  function azimuthRight() {
    if (state.orientation === "north-up") return 270;
    if (state.sun.mode === "place") return lastSun?.azimuth_deg ?? 0;
    return state.sun.azimuth;
  }
  function toSphere(x, y) {
    const ar = azimuthRight();
    if (state.projection === "equirect") {
      if (Math.abs(x) > 1 || y < 0 || y > 1) return null;
      return { z: (1 - y) * 90, a: (((ar - x * 180) % 360) + 360) % 360 };
    }
    const r = Math.hypot(x, y);
    if (r > 1) return null;
    const z =
      state.projection === "equidistant" ? r * 90 : state.projection === "equisolid" ? (2 * Math.asin(Math.min(1, r / Math.SQRT2))) / D : (2 * Math.atan(r)) / D;
    const psi = r === 0 ? 0 : Math.atan2(y, x) / D;
    return { z, a: (((ar + psi) % 360) + 360) % 360 };
  }
  /** The maps that share the skies' geometry (not the measured one, which has its own sun). */
  const syncedMaps = () => [...cards.map((c) => c.map), $("#split-panel .map"), $("#ratio-panel .map")].filter((m) => m && m.offsetParent && $("img", m)?.getAttribute("src") && !m.classList.contains("failed"));
  let probeFrame = 0;
  let probeAt = null;
  let probeWorks = true;
  /** Where an `object-fit: contain` picture really is inside its element. */
  function contentRect(img) {
    const r = img.getBoundingClientRect();
    const nw = img.naturalWidth || 1;
    const nh = img.naturalHeight || 1;
    const k = Math.min(r.width / nw, r.height / nh);
    const w = nw * k;
    const h = nh * k;
    return { left: r.left + (r.width - w) / 2, top: r.top + (r.height - h) / 2, width: w, height: h };
  }
  function bindCursor(box) {
    box.addEventListener("pointermove", (ev) => {
      const img = $("img", box);
      if (!img || !img.src) return;
      const r = contentRect(img);
      const fx = (ev.clientX - r.left) / r.width;
      const fy = (ev.clientY - r.top) / r.height;
      // Bare pictures: a disc over (-1, 1)^2, y up; equirect the upper hemisphere, 4:1, y = 1
      // (zenith) at the top to 0 (horizon) at the bottom (skylum::grid::PixelGrid::sky_map).
      const x = 2 * fx - 1;
      const y = state.projection === "equirect" ? 1 - fy : 1 - 2 * fy;
      const dir = fx >= 0 && fx <= 1 && fy >= 0 && fy <= 1 ? toSphere(x, y) : null;
      if (!dir) return hideCursor();
      probeAt = { fx, fy, dir, from: box };
      if (!probeFrame) probeFrame = requestAnimationFrame(showCursor);
    });
    box.addEventListener("pointerleave", hideCursor);
  }
  function hideCursor() {
    probeAt = null;
    for (const m of document.querySelectorAll(".map .cursor")) m.hidden = true;
    inflight.get("probe")?.abort();
  }
  function cursorOf(box) {
    let c = $(".cursor", box);
    if (!c) {
      c = el("div", { class: "cursor", hidden: true }, el("i"), el("span", { class: "cursor-val" }));
      box.append(c);
    }
    return c;
  }
  function showCursor() {
    probeFrame = 0;
    if (!probeAt) return;
    const { fx, fy, dir, from } = probeAt;
    const maps = syncedMaps();
    for (const box of maps) {
      const img = $("img", box);
      const r = contentRect(img);
      const b = box.getBoundingClientRect();
      const c = cursorOf(box);
      c.hidden = false;
      c.style.left = `${r.left - b.left + fx * r.width}px`;
      c.style.top = `${r.top - b.top + fy * r.height}px`;
      c.classList.toggle("flip", fx > 0.62);
      const here = box === from ? `Z ${dir.z.toFixed(1)}°  A ${dir.a.toFixed(1)}°` : "";
      c.dataset.dir = here;
      $(".cursor-val", c).textContent = here;
    }
    if (probeWorks) probeValues(dir, maps);
  }
  async function probeValues(dir, maps) {
    // Only skies the server accepted (a refused spec would refuse the whole probe).
    const sent = state.skies.map((_, i) => i).filter((i) => !cards[i]?.err.textContent);
    if (!sent.length) return;
    const specs = sent.map((i) => ["spec", state.skies[i].spec]);
    let r;
    try {
      r = await request("probe", url("/api/eval.json", specs, sunQuery(), { zenith_deg: dir.z.toFixed(3), azimuth_deg: dir.a.toFixed(3) }), "json");
    } catch (e) {
      if (!isQuiet(e) && e.status === 404) probeWorks = false;
      return;
    }
    if (!probeAt) return;
    const rel = state.scale === "relative";
    const val = (v) => (v ? (rel ? (v.relative === null ? "—" : `${nice(v.relative * 100, 3)} %`) : v.luminance === null ? "—" : `${nice(v.luminance, 4)} cd/m²`) : "");
    const values = [];
    sent.forEach((i, k) => (values[i] = (r.values || [])[k]));
    const [a, b] = state.ratio;
    for (const box of maps) {
      const c = cursorOf(box);
      let text = "";
      const i = cards.findIndex((k) => k.map === box);
      if (i >= 0) text = val(values[i]);
      else if (box.closest("#ratio-panel")) {
        const va = values[a];
        const vb = values[b];
        const q = rel ? va?.relative / vb?.relative : va?.luminance / vb?.luminance;
        text = Number.isFinite(q) ? `a/b ${nice(q, 3)}` : "";
      } else if (box.closest("#split-panel")) {
        text = [state.split[0], state.split[1]].map((k) => `${k + 1}: ${val(values[k])}`).join("  ");
      }
      const d = c.dataset.dir;
      $(".cursor-val", c).textContent = d ? `${d}\n${text}` : text;
    }
  }

  // ---------------------------------------------------------------- downloads

  function updateDownloads() {
    const sun = sunQuery();
    const map = mapQuery();
    const safe = (s) => s.replace(/[^\w.=-]+/g, "_");
    state.skies.forEach((sky, i) => {
      const c = cards[i];
      const q = [["spec", sky.spec]];
      c.dl.png.href = url("/api/map.png", q, sun, map, { download: "1" });
      c.dl.png.setAttribute("download", `${safe(sky.spec)}.png`);
      const csvSize = Math.min(state.size, CSV_SIZE_MAX);
      c.dl.csv.href = url("/api/map.csv", q, sun, { ...map, size: String(csvSize) });
      c.dl.csv.title = `The map's pixel directions evaluated, as \`skylum eval\` writes them${csvSize < state.size ? ` (at ${csvSize} px, the CSV's largest size)` : ""}`;
      c.dl.csv.setAttribute("download", `${safe(sky.spec)}.csv`);
      c.dl.exr.href = url("/api/envmap.exr", q, sun);
      c.dl.exr.setAttribute("download", `${safe(sky.spec)}.exr`);
    });
    const [u, l] = state.split;
    $("#split-dl").href = splitUrl(u, l, { download: "1" });
    const [a, b] = state.ratio;
    $("#ratio-dl").href = ratioUrl(a, b, { download: "1" });
    $("#ratio-dl").setAttribute("aria-disabled", a === b ? "true" : "false");
    $("#cut-dl").href = url("/api/cut.csv", state.skies.map((s) => ["spec", s.spec]), sun, { scale: state.scale });
    if (measured) $("#measured-dl").href = url("/api/measured.png", map, { download: "1" });
  }

  // ---------------------------------------------------------------- header controls

  function seg(id, get, set) {
    const root = $(`#${id}`);
    const show = () => {
      for (const b of root.querySelectorAll("button")) b.setAttribute("aria-pressed", String(b.dataset.v === get()));
    };
    root.addEventListener("click", (ev) => {
      const b = ev.target.closest("button");
      if (!b || b.dataset.v === get()) return;
      set(b.dataset.v);
      show();
    });
    return show;
  }

  function pairSlider(range, number, onValue) {
    range.addEventListener("input", () => {
      number.value = range.value;
      onValue(Number(range.value));
    });
    number.addEventListener("input", () => {
      const v = Number(number.value);
      if (number.value === "" || !Number.isFinite(v)) return;
      range.value = String(v);
      onValue(v);
    });
  }

  let showSunMode;
  let showScale;
  let showLayout;
  function syncSunControls() {
    const s = state.sun;
    $("#sun-zenith").value = $("#sun-zenith-n").value = String(s.zenith);
    $("#sun-azimuth").value = $("#sun-azimuth-n").value = String(s.azimuth);
    $("#lat").value = String(s.lat);
    $("#lon").value = String(s.lon);
    $("#date").value = s.date;
    $("#tod").value = String(s.minutes);
    $("#tod-o").textContent = todText(s.minutes);
    $("#tz").value = s.tz;
    $("#sun-alg").value = s.alg;
    $("#sun-angles").hidden = s.mode !== "angles";
    $("#sun-place").hidden = s.mode !== "place";
    showSunMode?.();
  }
  function syncViewControls() {
    $("#projection").value = state.projection;
    $("#orientation").value = state.orientation;
    const size = $("#size");
    if (![...size.options].some((o) => o.value === String(state.size))) size.append(el("option", { text: String(state.size) }));
    size.value = String(state.size);
    showScale?.();
    showLayout?.();
  }

  // What a change redraws: the measured map has its own sun and scale, the legend only its scale.
  const SUN_DEPENDENT = ["skies", "split", "ratio", "cut", "sun"];
  const SCALE_DEPENDENT = ["skies", "split", "ratio", "cut", "legend"];
  function bindControls() {
    const sunChanged = () => {
      $("#sun-error").textContent = "";
      invalidate(...SUN_DEPENDENT);
    };
    pairSlider($("#sun-zenith"), $("#sun-zenith-n"), (v) => {
      state.sun.zenith = v;
      sunChanged();
    });
    pairSlider($("#sun-azimuth"), $("#sun-azimuth-n"), (v) => {
      state.sun.azimuth = v;
      sunChanged();
    });
    const placeNum = (id, key) =>
      $(id).addEventListener("input", () => {
        const v = Number($(id).value);
        if ($(id).value === "" || !Number.isFinite(v)) return;
        state.sun[key] = v;
        sunChanged();
      });
    placeNum("#lat", "lat");
    placeNum("#lon", "lon");
    $("#date").addEventListener("input", () => {
      if (!$("#date").value) return;
      state.sun.date = $("#date").value;
      sunChanged();
    });
    $("#tod").addEventListener("input", () => {
      state.sun.minutes = Number($("#tod").value);
      $("#tod-o").textContent = todText(state.sun.minutes);
      sunChanged();
    });
    $("#tz").addEventListener("input", () => {
      const t = $("#tz").value.trim();
      if (!/^[+-]\d{2}:\d{2}$|^Z$/.test(t)) {
        $("#sun-error").textContent = "UTC offset: write it as +HH:MM or -HH:MM (e.g. +02:00)";
        return;
      }
      state.sun.tz = t === "Z" ? "+00:00" : t;
      sunChanged();
    });
    $("#sun-alg").addEventListener("change", () => {
      state.sun.alg = $("#sun-alg").value;
      sunChanged();
    });
    showSunMode = seg("sun-mode", () => state.sun.mode, (v) => {
      state.sun.mode = v;
      syncSunControls();
      sunChanged();
    });
    showScale = seg("scale", () => state.scale, (v) => {
      state.scale = v;
      invalidate(...SCALE_DEPENDENT);
    });
    showLayout = seg("layout", () => state.layout, (v) => {
      state.layout = v;
      if (v === "split" && state.skies.length < 2) state.skies.push({ spec: "cie:type=12" });
      if (v === "split" && state.split[0] === state.split[1]) state.split = [0, 1];
      buildCards();
      invalidate("skies", "split", "ratio", "cut");
    });
    for (const [id, key] of [["#projection", "projection"], ["#orientation", "orientation"], ["#size", "size"]]) {
      $(id).addEventListener("change", () => {
        state[key] = key === "size" ? Number($(id).value) : $(id).value;
        for (const c of cards) c.map.classList.toggle("equirect", state.projection === "equirect");
        invalidate("all");
      });
    }
    const pick = (id, pair, k, what) =>
      $(id).addEventListener("change", () => {
        pair()[k] = Number($(id).value);
        invalidate(what);
      });
    pick("#split-upper", () => state.split, 0, "split");
    pick("#split-lower", () => state.split, 1, "split");
    pick("#ratio-a", () => state.ratio, 0, "ratio");
    pick("#ratio-b", () => state.ratio, 1, "ratio");
    $("#copy-link").addEventListener("click", async () => {
      clearTimeout(hashTimer);
      history.replaceState(null, "", "#" + hashOf());
      lastHash = location.hash;
      try {
        await navigator.clipboard.writeText(location.href);
        setStatus("link copied");
      } catch (_) {
        setStatus("link in the address bar");
      }
    });
    window.addEventListener("hashchange", () => {
      if (location.hash === lastHash) return;
      if (readHash()) {
        syncSunControls();
        syncViewControls();
        buildCards();
        invalidate("all");
      }
    });
    let resize = 0;
    window.addEventListener("resize", () => {
      clearTimeout(resize);
      resize = setTimeout(() => {
        const s = scaleCache.get(state.scale);
        if (s) drawScale($("#legend"), s, false);
        const r = scaleCache.get("ratio");
        if (r) drawScale($("#ratio-legend"), r, true);
      }, 150);
    });
  }

  // ---------------------------------------------------------------- start

  async function start() {
    bindCursor($("#split-panel .map"));
    bindCursor($("#ratio-panel .map"));
    if (!readHash()) state.skies = DEFAULT_SKIES.map((spec) => ({ spec }));
    bindControls();
    syncSunControls();
    syncViewControls();
    try {
      catalogue = await request("models", "/api/models", "json");
    } catch (e) {
      $("#skies").replaceChildren(el("div", { class: "panel err", text: `could not read the model catalogue: ${e.message}` }));
      return;
    }
    for (const m of catalogue) byName.set(m.name, m);
    buildCards();
    lastHash = "#" + hashOf();
    invalidate("all");
    initMeasured();
  }
  start();
})();
