//! Fitting a model to a sky: which parameters make a model closest to a measured scan (or to
//! another model)?
//!
//! **Target.** A [`Target`] is a set of directions with a luminance and a weight each, and a sun:
//! a measured scan ([`Target::from_measured`]: every usable sample with the solid angle of its
//! nearest-sample cell, [`crate::measured`]; samples flagged bad and samples of zero luminance are
//! left out) or an analytic sky ([`Target::from_sky`]: the equal-area grid of
//! [`crate::compare`], every cell weighted by its solid angle).
//!
//! **Error.** The solid-angle weighted RMS of the natural log ratio of target to model,
//!
//! `E = sqrt( sum w_i ln^2(L_i / (k M_i)) / sum w_i )`,
//!
//! where `M_i` is the model's luminance in direction `i` and `k` a scale:
//! - [`Measure::Absolute`]: `k = 1`, the model's own absolute luminance (cd/m^2) against the
//!   target's (both must be absolute);
//! - [`Measure::Relative`]: `k` free, set to its least-squares optimum
//!   `ln k = sum w_i ln(L_i / M_i) / sum w_i`: only the *shape* of the distribution counts (this is
//!   Preetham with a free luminance scale, and the CIE skies with `Lz` by least squares in
//!   `ln L`).
//!
//! `E` is scale-free, symmetric in over- and under-estimation, and `e^E - 1` reads as a typical
//! relative deviation. A direction where the model is not finite and positive makes `E`
//! infinite for that parameter.
//!
//! **Search.** Preetham `T` ([`fit_preetham`]): the error on a coarse scan of `T = 1, 1.25, ..,
//! 20`, then golden-section search (Kiefer 1953; Press et al., *Numerical Recipes*, 10.2) in the
//! bracket around the best scan point, to `1e-6`; every other local minimum of the scan is refined
//! the same way, and the best of those is the runner-up. CIE ([`fit_cie`]): each of the 16 types
//! with its optimal `Lz`; the runner-up is the second-best type.

use crate::angles::{SkyDirection, Sun};
use crate::compare::DEFAULT_BANDS;
use crate::error::Error;
use crate::measured::{equal_area_grid, MeasuredSky};
use crate::models::cie::{solar_constant::CIE85_KLX, Cie, ZenithSource};
use crate::models::preetham::{CoefficientSet, Preetham};
use crate::models::{Model, Sky};
use crate::perez::PerezForm;

/// The lowest and highest turbidity searched.
pub const TURBIDITY_SEARCH: (f64, f64) = (1.0, 20.0);
/// Step of the coarse turbidity scan.
pub const TURBIDITY_SCAN_STEP: f64 = 0.25;

/// Which error is minimised (module documentation).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Measure {
    /// RMS log ratio with the best free scale: the shape only.
    Relative,
    /// RMS log ratio of absolute luminances.
    Absolute,
}

impl Measure {
    /// `relative` or `absolute`.
    pub fn name(&self) -> &'static str {
        match self {
            Measure::Relative => "relative",
            Measure::Absolute => "absolute",
        }
    }
}

/// What a model is fitted to.
#[derive(Debug, Clone, PartialEq)]
pub struct Target {
    /// A name for messages.
    pub name: String,
    /// The sun.
    pub sun: Sun,
    /// The directions.
    pub directions: Vec<SkyDirection>,
    /// The luminance in each direction (cd/m^2 if `absolute`, else relative to the zenith).
    pub luminance: Vec<f64>,
    /// The weight (solid angle, sr) of each direction.
    pub weights: Vec<f64>,
    /// Whether `luminance` is absolute.
    pub absolute: bool,
    /// Directions left out (flagged bad, or of zero luminance).
    pub excluded: usize,
}

impl Target {
    /// A measured scan: usable samples with positive luminance, weighted by their solid angle.
    /// The scan needs a sun.
    pub fn from_measured(sky: &MeasuredSky) -> Result<Self, Error> {
        let sun = sky.sun.ok_or_else(|| Error::Invalid {
            parameter: format!("measured sky {}", sky.name),
            value: "no sun position".into(),
            expected: "a sun position (in the file, or from place and time)".into(),
        })?;
        let mut t = Target {
            name: sky.name.clone(),
            sun,
            directions: Vec::new(),
            luminance: Vec::new(),
            weights: Vec::new(),
            absolute: true,
            excluded: 0,
        };
        for (s, w) in sky.samples.iter().zip(sky.solid_angles()) {
            if s.bad.is_some() || s.luminance <= 0.0 || *w <= 0.0 {
                t.excluded += 1;
                continue;
            }
            t.directions.push(s.direction);
            t.luminance.push(s.luminance);
            t.weights.push(*w);
        }
        Ok(t)
    }

    /// An analytic sky on the equal-area grid of `bands` bands (absolute if the sky is).
    pub fn from_sky(name: impl Into<String>, sky: &Sky, bands: usize) -> Self {
        let sun = sky.sun();
        let (dirs, w) = equal_area_grid(bands, sun.azimuth());
        let absolute = sky.zenith().luminance.is_some();
        let mut t = Target {
            name: name.into(),
            sun,
            directions: Vec::with_capacity(dirs.len()),
            luminance: Vec::with_capacity(dirs.len()),
            weights: Vec::with_capacity(dirs.len()),
            absolute,
            excluded: 0,
        };
        for (d, s) in dirs.iter().zip(bulk_samples(sky, &dirs)) {
            let l = if absolute {
                s.luminance.unwrap_or(f64::NAN)
            } else {
                s.relative
            };
            if l.is_finite() && l > 0.0 {
                t.directions.push(*d);
                t.luminance.push(l);
                t.weights.push(w);
            } else {
                t.excluded += 1;
            }
        }
        t
    }

    /// The sun-up target's default grid resolution.
    pub const DEFAULT_BANDS: usize = DEFAULT_BANDS;
}

/// The error of one model against a target.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Score {
    /// `E` (module documentation); infinite if the model is not positive everywhere.
    pub error: f64,
    /// The scale `k` used (1 for [`Measure::Absolute`]).
    pub scale: f64,
}

/// `E` and `k` of a sky against a target. With [`Measure::Absolute`] the sky must be absolute.
pub fn score(target: &Target, sky: &Sky, measure: Measure) -> Score {
    let absolute = measure == Measure::Absolute;
    let mut logs = Vec::with_capacity(target.directions.len());
    for (s, l) in bulk_samples(sky, &target.directions).zip(&target.luminance) {
        let m = model_value(target, &s, measure);
        if !(m.is_finite() && m > 0.0) {
            return Score {
                error: f64::INFINITY,
                scale: f64::NAN,
            };
        }
        logs.push((l / m).ln());
    }
    let total: f64 = target.weights.iter().sum();
    let ln_k = if absolute {
        0.0
    } else {
        logs.iter()
            .zip(&target.weights)
            .map(|(v, w)| v * w)
            .sum::<f64>()
            / total
    };
    let e2 = logs
        .iter()
        .zip(&target.weights)
        .map(|(v, w)| (v - ln_k).powi(2) * w)
        .sum::<f64>()
        / total;
    Score {
        error: e2.sqrt(),
        scale: ln_k.exp(),
    }
}

/// Per-direction residuals `ln(L_i / (k M_i))` of a sky against a target, with the scale of
/// `measure` (for residual maps and cuts).
pub fn residuals(target: &Target, sky: &Sky, measure: Measure) -> Vec<f64> {
    let k = score(target, sky, measure).scale;
    bulk_samples(sky, &target.directions)
        .zip(&target.luminance)
        .map(|(s, l)| (l / (k * model_value(target, &s, measure))).ln())
        .collect()
}

/// A sky in many directions through the bulk path ([`crate::field::evaluate_directions`]: the
/// model matched once, directions in parallel with feature `parallel`); the same values as
/// [`Sky::sample`] to rounding.
fn bulk_samples(
    sky: &Sky,
    dirs: &[SkyDirection],
) -> impl Iterator<Item = crate::sample::SkySample> {
    let mut out = vec![crate::field::BulkSample::default(); dirs.len()];
    crate::field::evaluate_directions(sky, dirs, &mut out);
    out.into_iter().map(|b| b.to_sample())
}

/// The model value held against the target: absolute luminance for [`Measure::Absolute`];
/// for [`Measure::Relative`] the absolute luminance when both have it (so that the scale `k` is
/// a factor on the model's luminance), else the relative luminance.
fn model_value(target: &Target, s: &crate::sample::SkySample, measure: Measure) -> f64 {
    match measure {
        Measure::Absolute => s.luminance.unwrap_or(f64::NAN),
        Measure::Relative if target.absolute => s.luminance.unwrap_or(s.relative),
        Measure::Relative => s.relative,
    }
}

/// One fitted model.
#[derive(Debug, Clone, PartialEq)]
pub struct Candidate {
    /// The model, as a spec any command accepts.
    pub model: Model,
    /// Its error and scale.
    pub score: Score,
}

/// The result of a fit.
#[derive(Debug, Clone, PartialEq)]
pub struct Fit {
    /// The measure minimised.
    pub measure: Measure,
    /// The best model.
    pub best: Candidate,
    /// The next best (another local minimum in `T`, or the second CIE type), if any.
    pub runner_up: Option<Candidate>,
    /// Every candidate scored on the way, for plots: `(parameter, error)` (T, or the CIE type).
    pub curve: Vec<(f64, f64)>,
}

fn check_measure(target: &Target, measure: Measure) -> Result<(), Error> {
    if measure == Measure::Absolute && !target.absolute {
        return Err(Error::Invalid {
            parameter: "fit error".into(),
            value: "absolute".into(),
            expected: format!(
                "relative: the target {} has no absolute luminance",
                target.name
            ),
        });
    }
    if target.directions.is_empty() {
        return Err(Error::Invalid {
            parameter: format!("fit target {}", target.name),
            value: "no usable direction".into(),
            expected: "at least one direction with positive luminance".into(),
        });
    }
    Ok(())
}

fn preetham_score(target: &Target, form: PerezForm, t: f64, measure: Measure) -> Candidate {
    let m = Preetham::new(t, CoefficientSet::Paper, form).expect("T inside the search range");
    let model = Model::Preetham(m);
    let sky = model.sky(target.sun).expect("a Preetham sky for any sun");
    Candidate {
        score: score(target, &sky, measure),
        model,
    }
}

/// Golden-section minimisation of `f` on `[a, b]` to an interval below `tol`.
fn golden(mut a: f64, mut b: f64, tol: f64, mut f: impl FnMut(f64) -> f64) -> f64 {
    let r = (5f64.sqrt() - 1.0) / 2.0;
    let mut c = b - r * (b - a);
    let mut d = a + r * (b - a);
    let (mut fc, mut fd) = (f(c), f(d));
    while (b - a).abs() > tol {
        if fc <= fd {
            b = d;
            d = c;
            fd = fc;
            c = b - r * (b - a);
            fc = f(c);
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + r * (b - a);
            fd = f(d);
        }
    }
    0.5 * (a + b)
}

/// Best Preetham turbidity (paper coefficients, the given Perez form) for a target.
pub fn fit_preetham(target: &Target, form: PerezForm, measure: Measure) -> Result<Fit, Error> {
    check_measure(target, measure)?;
    let (lo, hi) = TURBIDITY_SEARCH;
    let n = ((hi - lo) / TURBIDITY_SCAN_STEP).round() as usize;
    let ts: Vec<f64> = (0..=n)
        .map(|k| lo + TURBIDITY_SCAN_STEP * k as f64)
        .collect();
    let es: Vec<f64> = ts
        .iter()
        .map(|&t| preetham_score(target, form, t, measure).score.error)
        .collect();
    // Local minima of the scan (ties resolved to the first), best first.
    let mut minima: Vec<usize> = (0..ts.len())
        .filter(|&i| {
            es[i].is_finite()
                && (i == 0 || es[i] < es[i - 1])
                && (i + 1 == ts.len() || es[i] <= es[i + 1])
        })
        .collect();
    if minima.is_empty() {
        return Err(Error::Invalid {
            parameter: format!("Preetham fit to {}", target.name),
            value: "no turbidity in 1..20".into(),
            expected: "a target the model is positive against in every direction".into(),
        });
    }
    minima.sort_by(|&a, &b| es[a].total_cmp(&es[b]));
    let refine = |i: usize| -> Candidate {
        let a = ts[i.saturating_sub(1)];
        let b = ts[(i + 1).min(ts.len() - 1)];
        let t = golden(a, b, 1e-6, |t| {
            preetham_score(target, form, t, measure).score.error
        });
        // Printed to 4 decimals, and scored at the printed value.
        let t = ((t * 1e4).round() / 1e4).clamp(lo, hi);
        let c = preetham_score(target, form, t, measure);
        let s = preetham_score(target, form, ts[i], measure);
        if c.score.error <= s.score.error {
            c
        } else {
            s
        }
    };
    let mut refined: Vec<Candidate> = minima.iter().map(|&i| refine(i)).collect();
    refined.sort_by(|a, b| a.score.error.total_cmp(&b.score.error));
    let best = refined.remove(0);
    Ok(Fit {
        measure,
        best,
        runner_up: refined.into_iter().next(),
        curve: ts.into_iter().zip(es).collect(),
    })
}

/// Best CIE 2003 sky type, with `Lz` by least squares in `ln L` (module documentation). The
/// result carries `Lz` when the target is absolute.
pub fn fit_cie(target: &Target, measure: Measure) -> Result<Fit, Error> {
    check_measure(target, measure)?;
    let mut cands: Vec<Candidate> = (1..=16u8)
        .map(|n| {
            let rel = Cie::new(n, ZenithSource::Relative, CIE85_KLX).expect("types 1..=16");
            let sky = Model::Cie(rel)
                .sky(target.sun)
                .expect("a CIE sky for any sun");
            let s = score(target, &sky, Measure::Relative);
            let model = if target.absolute && s.scale.is_finite() && s.scale > 0.0 {
                Model::Cie(
                    Cie::new(n, ZenithSource::Luminance(round_sig(s.scale, 6)), CIE85_KLX)
                        .expect("positive Lz"),
                )
            } else {
                Model::Cie(Cie::new(n, ZenithSource::Relative, CIE85_KLX).expect("types 1..=16"))
            };
            Candidate { model, score: s }
        })
        .collect();
    let curve: Vec<(f64, f64)> = cands
        .iter()
        .enumerate()
        .map(|(i, c)| ((i + 1) as f64, c.score.error))
        .collect();
    cands.sort_by(|a, b| a.score.error.total_cmp(&b.score.error));
    let mut it = cands.into_iter();
    let best = it.next().expect("16 types");
    Ok(Fit {
        measure,
        best,
        runner_up: it.next(),
        curve,
    })
}

/// `v` rounded to `n` significant digits (so that specs print short and read back the same).
pub fn round_sig(v: f64, n: i32) -> f64 {
    if v == 0.0 || !v.is_finite() {
        return v;
    }
    let p = n - 1 - v.abs().log10().floor() as i32;
    let s = 10f64.powi(p);
    (v * s).round() / s
}

#[cfg(test)]
mod tests {
    use super::*;

    /// splitmix64 (Steele, Lea & Flood 2014): a seeded generator for reproducible noise.
    struct Rng(u64);
    impl Rng {
        fn next_u64(&mut self) -> u64 {
            self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = self.0;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            z ^ (z >> 31)
        }
        fn uniform(&mut self) -> f64 {
            ((self.next_u64() >> 11) as f64 + 0.5) / (1u64 << 53) as f64
        }
        /// Standard normal by Box-Muller.
        fn normal(&mut self) -> f64 {
            let (u, v) = (self.uniform(), self.uniform());
            (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
        }
    }

    fn noisy(mut t: Target, sigma: f64, seed: u64) -> Target {
        let mut rng = Rng(seed);
        for l in &mut t.luminance {
            *l *= (sigma * rng.normal()).exp();
        }
        t
    }

    fn sky(spec: &str, z: f64, a: f64) -> Sky {
        Model::parse(spec)
            .unwrap()
            .sky(Sun::from_degrees(z, a).unwrap())
            .unwrap()
    }

    fn turbidity(f: &Fit) -> f64 {
        match &f.best.model {
            Model::Preetham(p) => p.turbidity(),
            _ => panic!("not Preetham"),
        }
    }

    #[test]
    fn recovers_preetham_turbidity_exactly_and_with_noise() {
        for (t_true, z) in [(2.41, 30.0), (4.7, 55.0), (3.5, 70.0), (8.0, 20.0)] {
            let spec = format!("preetham:T={t_true}");
            let target = Target::from_sky("synthetic", &sky(&spec, z, 120.0), 60);
            for measure in [Measure::Absolute, Measure::Relative] {
                let f = fit_preetham(&target, PerezForm::Original, measure).unwrap();
                assert!((turbidity(&f) - t_true).abs() < 1e-3, "{measure:?} {f:?}");
                assert!(f.best.score.error < 1e-6);
            }
            // 2 % log-normal noise, seeded, on 14 400 directions: the optimum moves by a few
            // thousandths in T inside the fitted range 2..6. (At T = 8 the shape alone pins T
            // only to about 0.015 at this noise, so that case is checked without noise.)
            if t_true > 6.0 {
                continue;
            }
            let n = noisy(target.clone(), 0.02, 7 + t_true as u64);
            for measure in [Measure::Absolute, Measure::Relative] {
                let f = fit_preetham(&n, PerezForm::Original, measure).unwrap();
                assert!(
                    (turbidity(&f) - t_true).abs() < 0.01,
                    "{measure:?} T {}",
                    turbidity(&f)
                );
                assert!((f.best.score.error - 0.02).abs() < 0.002, "{f:?}");
            }
        }
    }

    #[test]
    fn recovers_preetham_cie_form_too() {
        let target = Target::from_sky("s", &sky("preetham-cie:T=3.3", 40.0, 0.0), 30);
        let f = fit_preetham(&target, PerezForm::Cie2003, Measure::Absolute).unwrap();
        assert!((turbidity(&f) - 3.3).abs() < 1e-3);
        assert_eq!(f.best.model.name(), "preetham-cie");
    }

    #[test]
    fn recovers_the_cie_type_and_lz_with_and_without_noise() {
        for (ty, z) in [
            (1u8, 30.0),
            (5, 45.0),
            (7, 50.0),
            (12, 35.0),
            (13, 60.0),
            (16, 40.0),
        ] {
            let spec = format!("cie:type={ty},Lz=4321");
            let target = Target::from_sky("s", &sky(&spec, z, 200.0), 40);
            let f = fit_cie(&target, Measure::Absolute).unwrap();
            assert_eq!(f.best.model.spec(), spec, "{f:?}");
            assert!(f.best.score.error < 1e-9);
            assert!(f.runner_up.as_ref().unwrap().score.error > 1e-3);
            let n = noisy(target, 0.05, ty as u64);
            let f = fit_cie(&n, Measure::Relative).unwrap();
            match &f.best.model {
                Model::Cie(c) => assert_eq!(c.sky_type().number, ty, "{f:?}"),
                _ => unreachable!(),
            }
        }
    }

    #[test]
    fn relative_targets_refuse_the_absolute_error() {
        let target = Target::from_sky("s", &sky("cie:type=12", 30.0, 0.0), 20);
        assert!(!target.absolute);
        assert!(fit_preetham(&target, PerezForm::Original, Measure::Absolute).is_err());
        let f = fit_cie(&target, Measure::Relative).unwrap();
        assert_eq!(f.best.model.spec(), "cie:type=12");
    }

    #[test]
    fn score_scale_is_the_log_mean() {
        let target = Target::from_sky("s", &sky("cie:type=3,Lz=1000", 30.0, 0.0), 20);
        let other = sky("cie:type=3,Lz=250", 30.0, 0.0);
        let s = score(&target, &other, Measure::Relative);
        assert!((s.scale - 4.0).abs() < 1e-12 && s.error < 1e-12, "{s:?}");
        let s = score(&target, &other, Measure::Absolute);
        assert!((s.error - 4f64.ln()).abs() < 1e-12);
        let r = residuals(&target, &other, Measure::Absolute);
        assert!(r.iter().all(|v| (v - 4f64.ln()).abs() < 1e-12));
    }

    #[test]
    fn golden_section_finds_a_parabola_minimum() {
        let x = golden(0.0, 3.0, 1e-9, |x| (x - 1.234).powi(2));
        assert!((x - 1.234).abs() < 1e-8);
        assert_eq!(round_sig(4321.0004, 6), 4321.0);
    }
}
