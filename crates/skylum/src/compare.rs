//! Two skies held against each other: statistics of the ratio `a / b` over the hemisphere.
//!
//! **Grid and weights.** Both skies are evaluated at the cell centres of an equal-area grid of
//! the upper hemisphere ([`crate::measured::equal_area_grid`]): `n` bands uniform in `cos Z`
//! times `4 n` azimuth steps starting at the sun's azimuth (default `n = 90`: 32 400 cells of
//! `2 pi / 32400` sr each; the lowest centre is `0.32 deg` above the horizon). Every cell
//! carries its solid angle as its weight, so a weighted mean is the hemispherical mean
//! `(1 / 2 pi) int (a / b) d omega`.
//!
//! **Statistics** ([`RatioStats`]): the solid-angle weighted mean of `r = a / b`; the weighted
//! median and 5th / 95th percentiles (the `p`-quantile is the smallest `r` whose cumulative
//! weight reaches `p` of the total); min and max; and the RMS of the natural log ratio,
//! `sqrt(sum w ln^2 r / sum w)`, which is 0 for identical skies and symmetric in `a` and `b`.
//! Directions where either value is not finite and positive have no ratio; they are left out
//! and counted.
//!
//! **What is compared** ([`Quantity`], the same choice as the fit error of [`crate::fit`]):
//! absolute luminance (cd/m^2); each sky relative to its own zenith, `(a / a_z) / (b / b_z)`
//! (how the review compares relative maps); or the shape only, `a / (k b)` with the free scale
//! `ln k = sum w ln(a / b) / sum w` (the ratio's weighted geometric mean is then 1).
//! [`compare_skies`] compares absolute luminance when both skies have it, else relative to the
//! zenith; [`compare_skies_as`] takes the choice, and [`Comparison::quantity`] says what was
//! compared.

use crate::angles::Sun;
use crate::measured::equal_area_grid;
use crate::models::Sky;

/// Default number of `cos Z` bands of the comparison grid.
pub const DEFAULT_BANDS: usize = 90;

/// What was compared.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Quantity {
    /// Luminance, cd/m^2.
    Absolute,
    /// Luminance relative to each sky's zenith, `L / Lz`.
    Zenith,
    /// The shape only: `a / (k b)` with the least-squares scale `k` in `ln`.
    Relative,
}

impl Quantity {
    /// `absolute`, `zenith` or `relative`.
    pub fn name(&self) -> &'static str {
        match self {
            Quantity::Absolute => "absolute",
            Quantity::Zenith => "zenith",
            Quantity::Relative => "relative",
        }
    }
}

/// Weighted statistics of a ratio (module documentation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RatioStats {
    /// Solid-angle weighted mean.
    pub mean: f64,
    /// Weighted median.
    pub median: f64,
    /// Weighted 5th percentile.
    pub p05: f64,
    /// Weighted 95th percentile.
    pub p95: f64,
    /// Smallest ratio.
    pub min: f64,
    /// Largest ratio.
    pub max: f64,
    /// RMS of the natural log of the ratio.
    pub rms_log: f64,
    /// Directions with a ratio.
    pub count: usize,
    /// Directions left out (a value not finite and positive).
    pub excluded: usize,
    /// Solid angle of the directions with a ratio, sr.
    pub solid_angle: f64,
}

/// Statistics of `a / b` over `(a, b, weight)` triples; `None` if no triple has a ratio.
///
/// ```
/// use skylum::compare::ratio_statistics;
/// let s = ratio_statistics(&[(2.0, 1.0, 1.0), (4.0, 1.0, 1.0), (1.0, 0.0, 1.0)]).unwrap();
/// assert_eq!((s.mean, s.median, s.max, s.excluded), (3.0, 2.0, 4.0, 1));
/// ```
pub fn ratio_statistics(values: &[(f64, f64, f64)]) -> Option<RatioStats> {
    let mut rw: Vec<(f64, f64)> = Vec::with_capacity(values.len());
    let mut excluded = 0;
    for &(a, b, w) in values {
        let ok = |v: f64| v.is_finite() && v > 0.0;
        if ok(a) && ok(b) && w.is_finite() && w > 0.0 {
            rw.push((a / b, w));
        } else {
            excluded += 1;
        }
    }
    if rw.is_empty() {
        return None;
    }
    let total: f64 = rw.iter().map(|v| v.1).sum();
    let mean = rw.iter().map(|(r, w)| r * w).sum::<f64>() / total;
    let rms_log = (rw.iter().map(|(r, w)| r.ln().powi(2) * w).sum::<f64>() / total).sqrt();
    rw.sort_by(|a, b| a.0.total_cmp(&b.0));
    let quantile = |p: f64| -> f64 {
        let target = p * total;
        let mut acc = 0.0;
        for (r, w) in &rw {
            acc += w;
            if acc >= target * (1.0 - 1e-12) {
                return *r;
            }
        }
        rw[rw.len() - 1].0
    };
    Some(RatioStats {
        mean,
        median: quantile(0.5),
        p05: quantile(0.05),
        p95: quantile(0.95),
        min: rw[0].0,
        max: rw[rw.len() - 1].0,
        rms_log,
        count: rw.len(),
        excluded,
        solid_angle: total,
    })
}

/// The result of comparing two skies for one sun.
#[derive(Debug, Clone, PartialEq)]
pub struct Comparison {
    /// The sun.
    pub sun: Sun,
    /// What was compared.
    pub quantity: Quantity,
    /// The statistics of `a / b`; `None` if no direction has a ratio.
    pub stats: Option<RatioStats>,
    /// The scale `k` of [`Quantity::Relative`] (1 otherwise).
    pub scale: f64,
}

/// Compares two skies (for the same sun) on the equal-area grid of `bands` bands.
///
/// ```
/// use skylum::{angles::Sun, compare::{compare_skies, Quantity}, models::Model};
/// let sun = Sun::from_degrees(30.0, 0.0).unwrap();
/// let a = Model::parse("cie:type=12,Lz=5000").unwrap().sky(sun).unwrap();
/// let b = Model::parse("cie:type=12,Lz=2500").unwrap().sky(sun).unwrap();
/// let c = compare_skies(&a, &b, 20);
/// assert_eq!(c.quantity, Quantity::Absolute);
/// assert!((c.stats.unwrap().mean - 2.0).abs() < 1e-12);
/// ```
pub fn compare_skies(a: &Sky, b: &Sky, bands: usize) -> Comparison {
    let absolute = a.zenith().luminance.is_some() && b.zenith().luminance.is_some();
    let q = if absolute {
        Quantity::Absolute
    } else {
        Quantity::Zenith
    };
    compare_skies_as(a, b, bands, q).expect("both skies are absolute when absolute is chosen")
}

/// Compares two skies as `quantity` (module documentation); `None` when [`Quantity::Absolute`]
/// is asked of a sky that is relative only. Both skies are evaluated through the bulk path
/// ([`crate::field::evaluate_directions`]).
///
/// ```
/// use skylum::{angles::Sun, compare::{compare_skies_as, Quantity}, models::Model};
/// let sun = Sun::from_degrees(30.0, 0.0).unwrap();
/// let a = Model::parse("cie:type=12,Lz=5000").unwrap().sky(sun).unwrap();
/// let b = Model::parse("cie:type=12,Lz=2500").unwrap().sky(sun).unwrap();
/// let c = compare_skies_as(&a, &b, 20, Quantity::Relative).unwrap();
/// assert!((c.scale - 2.0).abs() < 1e-12 && (c.stats.unwrap().mean - 1.0).abs() < 1e-12);
/// ```
pub fn compare_skies_as(a: &Sky, b: &Sky, bands: usize, quantity: Quantity) -> Option<Comparison> {
    let sun = a.sun();
    let absolute = a.zenith().luminance.is_some() && b.zenith().luminance.is_some();
    if quantity == Quantity::Absolute && !absolute {
        return None;
    }
    let (dirs, w) = equal_area_grid(bands, sun.azimuth());
    let eval = |s: &Sky| {
        let mut out = vec![crate::field::BulkSample::default(); dirs.len()];
        crate::field::evaluate_directions(s, &dirs, &mut out);
        out
    };
    let (ea, eb) = (eval(a), eval(b));
    let pick = |s: &crate::field::BulkSample| {
        let s = s.to_sample();
        match quantity {
            Quantity::Absolute => s.luminance.unwrap_or(f64::NAN),
            Quantity::Zenith => s.relative,
            // The shape: absolute when both have it (k is then a factor on b's luminance).
            Quantity::Relative if absolute => s.luminance.unwrap_or(f64::NAN),
            Quantity::Relative => s.relative,
        }
    };
    let mut values: Vec<(f64, f64, f64)> = ea
        .iter()
        .zip(&eb)
        .map(|(sa, sb)| (pick(sa), pick(sb), w))
        .collect();
    let mut scale = 1.0;
    if quantity == Quantity::Relative {
        let ok = |v: f64| v.is_finite() && v > 0.0;
        let (mut sl, mut sw) = (0.0, 0.0);
        for &(x, y, w) in &values {
            if ok(x) && ok(y) {
                sl += w * (x / y).ln();
                sw += w;
            }
        }
        if sw > 0.0 {
            scale = (sl / sw).exp();
            for v in &mut values {
                v.1 *= scale;
            }
        }
    }
    Some(Comparison {
        sun,
        quantity,
        stats: ratio_statistics(&values),
        scale,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::models::Model;

    #[test]
    fn ratio_of_two_is_exactly_two_everywhere() {
        for z in [0.0, 30.0, 60.0, 85.0] {
            let sun = Sun::from_degrees(z, 40.0).unwrap();
            let a = Model::parse("cie:type=12,Lz=5000")
                .unwrap()
                .sky(sun)
                .unwrap();
            let b = Model::parse("cie:type=12,Lz=2500")
                .unwrap()
                .sky(sun)
                .unwrap();
            let s = compare_skies(&a, &b, 30).stats.unwrap();
            for v in [s.mean, s.median, s.p05, s.p95, s.min, s.max] {
                assert!((v - 2.0).abs() < 1e-12, "{s:?}");
            }
            assert!((s.rms_log - 2f64.ln()).abs() < 1e-12);
            assert_eq!(s.excluded, 0);
            assert!((s.solid_angle - 2.0 * std::f64::consts::PI).abs() < 1e-9);
        }
    }

    #[test]
    fn uniform_against_overcast_in_closed_form() {
        // A uniform sky against the CIE type 16 (Moon & Spencer, L/Lz = (1 + 2 cos Z) / 3):
        // r = 3 / (1 + 2 mu), mu = cos Z uniform on 0..1 over the hemisphere (equal area), so
        // mean = int_0^1 3 / (1 + 2 mu) d mu = (3/2) ln 3; the p-quantile is r at mu = 1 - p,
        // 3 / (3 - 2 p); max -> 3 at the horizon, min -> 1 at the zenith;
        // RMS log^2 = int_0^1 (ln 3 - ln(1 + 2 mu))^2 d mu, evaluated by substitution
        // u = 1 + 2 mu: (1/2) int_1^3 (ln 3 - ln u)^2 du = (1/2)[u ((ln 3 - ln u)^2
        // + 2 (ln 3 - ln u) + 2)]_1^3 = (1/2)(6 - (ln^2 3 + 2 ln 3 + 2)).
        let sun = Sun::from_degrees(40.0, 0.0).unwrap();
        let over = Model::parse("cie:type=16").unwrap().sky(sun).unwrap();
        let (dirs, w) = equal_area_grid(400, 0.0);
        let values: Vec<_> = dirs
            .iter()
            .map(|d| (1.0, over.sample(d).relative, w))
            .collect();
        let s = ratio_statistics(&values).unwrap();
        let l3 = 3f64.ln();
        assert!((s.mean - 1.5 * l3).abs() < 1e-5, "{s:?}");
        assert!((s.median - 1.5).abs() < 5e-3, "{s:?}");
        assert!((s.p05 - 3.0 / 2.9).abs() < 5e-3, "{s:?}");
        assert!((s.p95 - 3.0 / 1.1).abs() < 1e-2, "{s:?}");
        assert!(
            (s.max - 3.0).abs() < 1e-2 && (s.min - 1.0).abs() < 1e-2,
            "{s:?}"
        );
        let rms = (0.5 * (6.0 - (l3 * l3 + 2.0 * l3 + 2.0))).sqrt();
        assert!((s.rms_log - rms).abs() < 1e-5, "{} vs {rms}", s.rms_log);
    }

    #[test]
    fn relative_only_models_are_compared_relative() {
        let sun = Sun::from_degrees(30.0, 0.0).unwrap();
        let a = Model::parse("preetham:T=3").unwrap().sky(sun).unwrap();
        let b = Model::parse("cie:type=12").unwrap().sky(sun).unwrap();
        let c = compare_skies(&a, &b, 20);
        assert_eq!(c.quantity, Quantity::Zenith);
        let s = c.stats.unwrap();
        assert!(s.min < 1.0 && s.max > 1.0 && s.rms_log > 0.0);
        assert!(compare_skies_as(&a, &b, 20, Quantity::Absolute).is_none());
        // The free scale: the weighted mean log ratio is 0, and the RMS log ratio is at most the
        // zenith-normalised one (k minimises it).
        let r = compare_skies_as(&a, &b, 20, Quantity::Relative).unwrap();
        let rs = r.stats.unwrap();
        assert!(rs.rms_log <= s.rms_log + 1e-12, "{rs:?} {s:?}");
        assert!((r.scale - 1.0).abs() > 1e-3);
    }

    #[test]
    fn weighted_quantiles() {
        // Weight 3 on 1.0 and 1 on 10.0: median 1, p95 10, mean 3.25.
        let s = ratio_statistics(&[(1.0, 1.0, 3.0), (10.0, 1.0, 1.0)]).unwrap();
        assert_eq!((s.median, s.p95, s.p05), (1.0, 10.0, 1.0));
        assert!((s.mean - 3.25).abs() < 1e-15);
        assert!(ratio_statistics(&[(0.0, 1.0, 1.0)]).is_none());
    }
}
