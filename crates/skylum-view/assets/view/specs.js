// Specs (`name:key=value,...`) and the catalogue's typed domains and sliders.

/** `name:key=value,...` -> {name, pairs: [[key, value], ...]} (a spec as `skylum models` documents it). */
export function parseSpec(text) {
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
export const joinSpec = (name, pairs) =>
  pairs.length ? `${name}:${pairs.map(([k, v]) => `${k}=${v}`).join(",")}` : name;

/**
 * A parameter's typed domain from the catalogue (`skylum models --format json`): a set of
 * choices, or a numeric range with its open bounds and whether it takes integers only.
 */
export function domainOf(p) {
  const d = p.domain;
  if (d.kind === "choice") return { choices: d.choices };
  return { integer: d.integer, min: d.min, max: d.max, minOpen: d.min_open };
}

/** The slider of one numeric parameter: its range, step and scale. */
export function sliderOf(p) {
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
export function niceStep(x) {
  const p = 10 ** Math.floor(Math.log10(x));
  const m = x / p;
  return (m < 2 ? 1 : m < 5 ? 2 : 5) * p;
}
export const decimals = (step) => Math.max(0, -Math.floor(Math.log10(step) + 1e-9));
