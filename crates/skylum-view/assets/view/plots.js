// The page's plots: the colour bar of a scale and the cut along the solar vertical.

import { $, el, sv } from "./dom.js";
import { fmt, nice, decadeLabel, prettyUnit, ratioLabel } from "./numbers.js";

/** The colours of the skies 1-4, and of measured points. */
export const COLOURS = ["#f4f4f4", "#ff9f43", "#4cc9f0", "#e36bff"];
export const MEASURED_COLOUR = "#a6e36b";

/** A colour bar from a scale's stops, logarithmic in value; a repeated value is a hard edge. */
export function drawScale(root, scale, small) {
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

/**
 * The cut as an SVG line plot into `box`: log luminance (or, `rel`, % of zenith) against the
 * signed angle, the sun at zenith `sunZ` (null: not marked) and said in `sub`.
 */
export function drawCutPlot(box, sub, data, ok, rel, sunZ) {
  const W = 760;
  const H = 360;
  const m = { l: 58, r: 14, t: 14, b: 40 };
  const svg = sv("svg", { viewBox: `0 0 ${W} ${H}`, role: "img", "aria-label": "luminance along the solar vertical" });
  box.replaceChildren(svg);
  if (!data) return;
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
  sub.textContent = sunZ !== null && sunZ !== undefined ? `sun zenith ${fmt(sunZ, 4)}°` : "";
}
