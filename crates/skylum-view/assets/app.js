// skylum view: the page. Plain JS, no framework, no build step, nothing from the network but
// this page's own server (the contract is crates/skylum-view/API.md).
"use strict";

(() => {
  const MAX_SKIES = 4;
  const CSV_SIZE_MAX = 512; // the server's bound on /api/map.csv (api.rs MAX_CSV_SIZE)
  const COLOURS = ["#f4f4f4", "#ff9f43", "#4cc9f0", "#e36bff"];
  const MEASURED_COLOUR = "#a6e36b";
  const SUN_KEYS = new Set(["sun_zenith", "sun_azimuth", "lat", "lon", "time", "sun_algorithm"]);
  // A random id per page load: the server drops superseded work per (client, slot).
  const CLIENT = Math.random().toString(36).slice(2, 10) + Date.now().toString(36);


  const $ = (sel, root = document) => root.querySelector(sel);
  const el = (tag, attrs = {}, ...kids) => {
    const e = document.createElement(tag);
    for (const [k, v] of Object.entries(attrs)) {
      if (k === "class") e.className = v;
      else if (k === "text") e.textContent = v;
      else if (v !== undefined && v !== null && v !== false) e.setAttribute(k, v === true ? "" : v);
    }
    for (const kid of kids) e.append(kid);
    return e;
  };
  const SVGNS = "http://www.w3.org/2000/svg";
  const sv = (tag, attrs = {}) => {
    const e = document.createElementNS(SVGNS, tag);
    for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, v);
    return e;
  };

  // ---------------------------------------------------------------- numbers

  /** A number as a spec or URL writes it: at most `digits` significant digits, no trailing 0s. */
  function fmt(v, digits = 6) {
    if (!Number.isFinite(v)) return String(v);
    if (v === 0) return "0";
    let s = Number(v.toPrecision(digits)).toString();
    if (s.includes("e")) s = Number(v.toPrecision(digits)).toExponential().replace("e+", "e");
    return s;
  }
  /** A value for reading: thousands kept plain, tiny and huge values in powers of ten. */
  function nice(v, digits = 4) {
    if (v === null || v === undefined) return "—";
    if (!Number.isFinite(v)) return String(v);
    const a = Math.abs(v);
    if (a !== 0 && (a < 1e-3 || a >= 1e7)) {
      const [m, e] = v.toExponential(digits - 1).split("e");
      return `${Number(m)}×10${sup(Number(e))}`;
    }
    return Number(v.toPrecision(digits)).toLocaleString("en-US", { maximumFractionDigits: 6 });
  }
  const SUP = { "-": "⁻", 0: "⁰", 1: "¹", 2: "²", 3: "³", 4: "⁴", 5: "⁵", 6: "⁶", 7: "⁷", 8: "⁸", 9: "⁹" };
  const sup = (n) => String(n).split("").map((c) => SUP[c] ?? c).join("");
  const decadeLabel = (k, unit) => {
    if (unit.includes("%")) {
      const v = 10 ** k;
      return k >= 0 && k <= 5 ? `${v.toLocaleString("en-US")}%` : `10${sup(k)}%`;
    }
    return `10${sup(k)}`;
  };

  // ---------------------------------------------------------------- specs

  /** `name:key=value,...` -> {name, pairs: [[key, value], ...]} (a spec as `skylum models` documents it). */
  function parseSpec(text) {
    const t = text.trim();
    const i = t.indexOf(":");
    const name = (i < 0 ? t : t.slice(0, i)).trim();
    const pairs = [];
    if (i >= 0) {
      for (const part of t.slice(i + 1).split(",")) {
        if (!part.trim()) continue;
        const j = part.indexOf("=");
        pairs.push(j < 0 ? [part.trim(), ""] : [part.slice(0, j).trim(), part.slice(j + 1).trim()]);
      }
    }
    return { name, pairs };
  }
  const joinSpec = (name, pairs) =>
    pairs.length ? `${name}:${pairs.map(([k, v]) => `${k}=${v}`).join(",")}` : name;

  /**
   * A parameter's typed domain from the catalogue (`skylum models --format json`): a set of
   * choices, or a numeric range with its open bounds and whether it takes integers only.
   */
  function domainOf(p) {
    const d = p.domain;
    if (d.kind === "choice") return { choices: d.choices };
    return { integer: d.integer, min: d.min, max: d.max, minOpen: d.min_open };
  }

  /** The slider of one numeric parameter: its range, step and scale. */
  function sliderOf(p) {
    const parsed = domainOf(p);
    // The catalogue's slider where the domain is open-ended or too wide for one.
    const hint = p.slider || {};
    let min = hint.min ?? parsed.min ?? 0;
    let max = hint.max ?? parsed.max ?? (min + 10);
    if (parsed.minOpen && min <= parsed.min) min = parsed.min + (hint.log ? 1e-3 : (max - parsed.min) / 1000);
    const integer = parsed.integer;
    const step = integer ? 1 : hint.step ?? niceStep((max - min) / 400);
    return { min, max, step, integer, log: !!hint.log && min > 0 };
  }
  function niceStep(x) {
    const p = 10 ** Math.floor(Math.log10(x));
    const m = x / p;
    return (m < 2 ? 1 : m < 5 ? 2 : 5) * p;
  }
  const decimals = (step) => Math.max(0, -Math.floor(Math.log10(step) + 1e-9));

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

  /** The cut as an SVG line plot: log luminance (or % of zenith) against the signed angle. */
  function renderCut(data, ok) {
    const box = $("#cut-plot");
    const W = 760;
    const H = 360;
    const m = { l: 58, r: 14, t: 14, b: 40 };
    const svg = sv("svg", { viewBox: `0 0 ${W} ${H}`, role: "img", "aria-label": "luminance along the solar vertical" });
    box.replaceChildren(svg);
    if (!data) return;
    const rel = state.scale === "relative";
    const angles = data.angle_deg;
    const series = data.series.map((s, k) => ({
      i: ok[k],
      spec: s.spec,
      y: (rel ? s.relative : s.luminance)?.map((v) => (v === null || v === undefined ? null : rel ? v * 100 : v)) ?? [],
    }));
    // Measured points carry luminance; relative, they are divided by the sample nearest the
    // zenith (said in the key).
    let measRef = null;
    for (const p of data.measured || []) if (p.luminance > 0 && (!measRef || Math.abs(p.angle_deg) < Math.abs(measRef.angle_deg))) measRef = p;
    const meas = (data.measured || [])
      .map((p) => ({ a: p.angle_deg, y: p.luminance === null ? null : rel ? (measRef ? (100 * p.luminance) / measRef.luminance : null) : p.luminance }))
      .filter((p) => p.y !== null);
    let lo = Infinity;
    let hi = -Infinity;
    for (const s of series) for (const v of s.y) if (v > 0 && Number.isFinite(v)) (lo = Math.min(lo, v)), (hi = Math.max(hi, v));
    for (const p of meas) if (p.y > 0) (lo = Math.min(lo, p.y)), (hi = Math.max(hi, p.y));
    if (!Number.isFinite(lo)) {
      lo = 1;
      hi = 10;
    }
    let k0 = Math.floor(Math.log10(lo));
    let k1 = Math.ceil(Math.log10(hi));
    if (k1 === k0) k1 += 1;
    if (k1 - k0 > 8) k0 = k1 - 8;
    const x0 = Math.min(...angles, -90);
    const x1 = Math.max(...angles, 90);
    const X = (a) => m.l + ((a - x0) / (x1 - x0)) * (W - m.l - m.r);
    const Y = (v) => H - m.b - ((Math.log10(v) - k0) / (k1 - k0)) * (H - m.t - m.b);
    // grid and axes
    for (let k = k0; k <= k1; k++) {
      svg.append(sv("line", { class: "grid", x1: m.l, x2: W - m.r, y1: Y(10 ** k), y2: Y(10 ** k) }));
      const t = sv("text", { x: m.l - 6, y: Y(10 ** k) + 4, "text-anchor": "end" });
      t.textContent = rel ? decadeLabel(k, "%") : decadeLabel(k, "cd");
      svg.append(t);
      if (k < k1) {
        for (let j = 2; j < 10; j++) {
          const y = Y(j * 10 ** k);
          svg.append(sv("line", { class: "grid", x1: m.l, x2: m.l + 4, y1: y, y2: y }));
        }
      }
    }
    for (let a = Math.ceil(x0 / 30) * 30; a <= x1; a += 30) {
      svg.append(sv("line", { class: a === 0 ? "axis" : "grid", x1: X(a), x2: X(a), y1: m.t, y2: H - m.b }));
      const t = sv("text", { x: X(a), y: H - m.b + 15, "text-anchor": "middle" });
      t.textContent = `${a}°`;
      svg.append(t);
    }
    svg.append(sv("rect", { x: m.l, y: m.t, width: W - m.l - m.r, height: H - m.t - m.b, fill: "none", class: "axis" }));
    const cap = sv("text", { x: (m.l + W - m.r) / 2, y: H - 6, "text-anchor": "middle" });
    cap.textContent = "angle from the zenith along the solar vertical (negative: away from the sun)";
    svg.append(cap);
    const yl = sv("text", { x: 12, y: (m.t + H - m.b) / 2, "text-anchor": "middle", transform: `rotate(-90 12 ${(m.t + H - m.b) / 2})` });
    yl.textContent = rel ? "% of zenith" : "cd/m²";
    svg.append(yl);
    // the sun
    const sunZ = lastSun?.zenith_deg ?? (state.sun.mode === "angles" ? state.sun.zenith : null);
    if (sunZ !== null && sunZ !== undefined && sunZ <= x1) {
      svg.append(sv("line", { class: "sunmark", x1: X(sunZ), x2: X(sunZ), y1: m.t, y2: H - m.b }));
      svg.append(sv("circle", { cx: X(sunZ), cy: m.t + 8, r: 4.5, fill: "#f0b341" }));
    }
    // the series, split where a value is missing or not positive; non-positive values marked red
    const clip = sv("clipPath", { id: "cutclip" });
    clip.append(sv("rect", { x: m.l, y: m.t, width: W - m.l - m.r, height: H - m.t - m.b }));
    svg.append(clip);
    const g = sv("g", { "clip-path": "url(#cutclip)" });
    svg.append(g);
    for (const s of series) {
      let d = "";
      let pen = false;
      s.y.forEach((v, j) => {
        if (v > 0 && Number.isFinite(v)) {
          d += `${pen ? "L" : "M"}${X(angles[j]).toFixed(1)},${Y(v).toFixed(1)}`;
          pen = true;
        } else {
          pen = false;
          if (v !== null && v !== undefined) {
            g.append(sv("line", { class: "neg", x1: X(angles[j]), x2: X(angles[j]), y1: H - m.b - 7, y2: H - m.b }));
          }
        }
      });
      g.append(sv("path", { class: "series", d, stroke: COLOURS[s.i] }));
    }
    for (const p of meas) {
      g.append(sv("circle", { class: "meas", cx: X(p.a), cy: Y(p.y), r: 3, fill: MEASURED_COLOUR }));
    }
    // key
    let ky = m.t + 8;
    const keyItems = series.map((s) => ({ colour: COLOURS[s.i], text: `${s.i + 1}  ${s.spec}${s.y.every((v) => v === null) ? "  (no absolute scale)" : ""}` }));
    if (meas.length) {
      const ms = data.measured_sun_zenith_deg;
      const note = [ms !== null && ms !== undefined ? `its sun at ${fmt(ms, 4)}°` : "", rel && measRef ? `÷ its sample at ${fmt(measRef.angle_deg, 3)}°` : ""].filter(Boolean).join(", ");
      keyItems.push({ colour: MEASURED_COLOUR, text: `measured${note ? ` (${note})` : ""}`, dot: true });
    }
    const kg = sv("g", {});
    for (const it of keyItems) {
      if (it.dot) kg.append(sv("circle", { cx: m.l + 19, cy: ky + 10, r: 3, fill: it.colour }));
      else kg.append(sv("line", { x1: m.l + 10, x2: m.l + 28, y1: ky + 10, y2: ky + 10, stroke: it.colour, "stroke-width": 2 }));
      const t = sv("text", { x: m.l + 34, y: ky + 14 });
      t.textContent = it.text;
      kg.append(t);
      ky += 16;
    }
    svg.append(kg);
    // hover readout
    const hover = sv("g", { class: "hover", visibility: "hidden" });
    const hl = sv("line", { y1: m.t, y2: H - m.b });
    const hr = sv("rect", { rx: 3, width: 10, height: 10 });
    const ht = sv("text", {});
    hover.append(hl, hr, ht);
    svg.append(hover);
    svg.addEventListener("mousemove", (ev) => {
      const pt = svg.createSVGPoint();
      pt.x = ev.clientX;
      pt.y = ev.clientY;
      const p = pt.matrixTransform(svg.getScreenCTM().inverse());
      if (p.x < m.l || p.x > W - m.r) return hover.setAttribute("visibility", "hidden");
      const a = x0 + ((p.x - m.l) / (W - m.l - m.r)) * (x1 - x0);
      let j = 0;
      for (let k = 1; k < angles.length; k++) if (Math.abs(angles[k] - a) < Math.abs(angles[j] - a)) j = k;
      const xx = X(angles[j]);
      hl.setAttribute("x1", xx);
      hl.setAttribute("x2", xx);
      ht.replaceChildren();
      const lines = [`${fmt(angles[j], 4)}°`, ...series.map((s) => `${s.i + 1}: ${nice(s.y[j])}${rel ? " %" : " cd/m²"}`)];
      lines.forEach((line, k) => {
        const ts = sv("tspan", { x: 0, dy: k ? 15 : 0 });
        ts.textContent = line;
        if (k) ts.setAttribute("fill", COLOURS[series[k - 1].i]);
        ht.append(ts);
      });
      const bw = 12 + 7 * Math.max(...lines.map((l) => l.length));
      const bh = 8 + 15 * lines.length;
      const left = xx + bw + 14 > W - m.r ? xx - bw - 8 : xx + 8;
      hr.setAttribute("x", left);
      hr.setAttribute("y", m.t + 20);
      hr.setAttribute("width", bw);
      hr.setAttribute("height", bh);
      ht.setAttribute("transform", `translate(${left + 7} ${m.t + 36})`);
      for (const ts of ht.children) ts.setAttribute("x", 0);
      hover.setAttribute("visibility", "visible");
    });
    svg.addEventListener("mouseleave", () => hover.setAttribute("visibility", "hidden"));
    $("#cut-sub").textContent = sunZ !== null && sunZ !== undefined ? `sun zenith ${fmt(sunZ, 4)}°` : "";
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

  /** A colour bar from a scale's stops, logarithmic in value; a repeated value is a hard edge. */
  function drawScale(root, scale, small) {
    let canvas = $("canvas", root);
    let ticks = $(".ticks", root);
    if (!canvas) {
      canvas = el("canvas", { height: 10 });
      ticks = el("div", { class: "ticks" });
      root.replaceChildren(canvas, ticks);
    }
    const w = Math.max(200, Math.round(canvas.getBoundingClientRect().width * (window.devicePixelRatio || 1)) || 600);
    canvas.width = w;
    const ctx = canvas.getContext("2d");
    const stops = scale.stops.filter((s) => s[0] > 0);
    const lmin = Math.log10(scale.min ?? stops[0][0]);
    const lmax = Math.log10(scale.max ?? stops[stops.length - 1][0]);
    const pos = (v) => (Math.log10(v) - lmin) / (lmax - lmin);
    for (let k = 0; k + 1 < stops.length; k++) {
      const a = pos(stops[k][0]);
      const b = pos(stops[k + 1][0]);
      if (!(b > a)) continue;
      const grad = ctx.createLinearGradient(a * w, 0, b * w, 0);
      grad.addColorStop(0, stops[k][1]);
      grad.addColorStop(1, stops[k + 1][1]);
      ctx.fillStyle = grad;
      ctx.fillRect(Math.floor(a * w), 0, Math.ceil((b - a) * w) + 1, canvas.height);
    }
    ticks.replaceChildren();
    const unit = scale.unit || "";
    const k0 = Math.ceil(lmin - 1e-9);
    const k1 = Math.floor(lmax + 1e-9);
    // Decades; a ratio scale narrower than two decades also gets its ends and x2, 1/2.
    const marks = [];
    for (let k = k0; k <= k1; k++) marks.push([10 ** k, small ? ratioLabel(k) : decadeLabel(k, unit)]);
    if (small && k1 - k0 < 2) {
      const r = (v) => (v >= 1 ? `${fmt(v, 3)}×` : `1/${fmt(1 / v, 3)}`);
      marks.length = 0;
      marks.push([10 ** lmin, r(10 ** lmin)], [1, "1"], [10 ** lmax, r(10 ** lmax)]);
      if (lmax > Math.log10(2) * 1.6) marks.push([0.5, "1/2"], [2, "2×"]);
    }
    for (const [v, text] of marks) {
      const span = el("span", { text });
      const f = pos(v);
      span.style.left = `${f * 100}%`;
      if (f < 0.02) span.classList.add("first");
      if (f > 0.98) span.classList.add("last");
      ticks.append(span);
    }
    if (!small) $("#legend-unit").textContent = prettyUnit(unit);
  }
  const prettyUnit = (u) => u.replace(/\^2\b/g, "²").replace(/\^-?\d+/g, (m) => sup(m.slice(1)));
  const ratioLabel = (k) => (k === 0 ? "1" : k > 0 ? `${10 ** k}×` : `1/${10 ** -k}`);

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
