// Numbers as the page writes them: in specs and URLs, for reading, as powers of ten, units.

/** A number as a spec or URL writes it: at most `digits` significant digits, no trailing 0s. */
export function fmt(v, digits = 6) {
  if (!Number.isFinite(v)) return String(v);
  if (v === 0) return "0";
  let s = Number(v.toPrecision(digits)).toString();
  if (s.includes("e")) s = Number(v.toPrecision(digits)).toExponential().replace("e+", "e");
  return s;
}
/** A value for reading: thousands kept plain, tiny and huge values in powers of ten. */
export function nice(v, digits = 4) {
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
export const sup = (n) => String(n).split("").map((c) => SUP[c] ?? c).join("");
export const decadeLabel = (k, unit) => {
  if (unit.includes("%")) {
    const v = 10 ** k;
    return k >= 0 && k <= 5 ? `${v.toLocaleString("en-US")}%` : `10${sup(k)}%`;
  }
  return `10${sup(k)}`;
};

export const prettyUnit = (u) => u.replace(/\^2\b/g, "²").replace(/\^-?\d+/g, (m) => sup(m.slice(1)));
export const ratioLabel = (k) => (k === 0 ? "1" : k > 0 ? `${10 ** k}×` : `1/${10 ** -k}`);
