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
//! - [`Measure::Zenith`]: both skies divided by their own zenith luminance, `k = 1`:
//!   `E = sqrt( sum w_i ln^2((L_i / L_z) / (M_i / M_z)) / sum w_i )`, how the review compares
//!   relative maps (Zotti et al. 2007, section 5: luminance "relative to the zenith"). It differs
//!   from the relative error in that the zenith is pinned: for CIE type 12 the best Preetham `T` is
//!   about 3.0 / 2.7 / 2.5 / 2.35 / 2.25 / 2.2 at sun zenith 20..70 deg with this error, and
//!   2.57 ... 2.19 with the free scale. A measured target needs a usable sample within
//!   [`ZENITH_TOLERANCE_DEG`] of the zenith.
//!
//! `E` is scale-free, symmetric in over- and under-estimation, and `e^E - 1` reads as a typical
//! relative deviation. A direction where the model is not finite and positive makes `E`
//! infinite for that parameter.
//!
//! **Valid domain.** By default only parameters whose sky has no sky-level validity diagnostic
//! ([`invalidity`]: a negative factor such as Preetham's `F(0, theta_s) <= 0`, a gradation that
//! diverges at the horizon, a non-positive zenith luminance) are searched: an optimum there
//! would fit a formula that no longer describes a sky. [`Search::allow_invalid`] searches
//! everywhere. When the invalid region would fit better, [`Fit::invalid_better`] says where and
//! with which error.
//!
//! **Search.** Preetham `T` ([`fit_preetham`]): the error on a coarse scan of `T = 1, 1.25, ..,
//! 20` (plus the edge of the valid domain, found by bisection to `1e-7`), then golden-section
//! search (Kiefer 1953; Press et al., *Numerical Recipes*, 10.2) in the bracket around each local
//! minimum of the scan, to `1e-5`. A target of more than [`SCAN_DIRECTIONS`] directions is scanned
//! on an evenly strided subset of them (the scan only brackets the minima); the refinement uses
//! every direction. The best refined minimum is the fit; the runner-up is the best *distinct*
//! local minimum: one with the error rising on both sides (not an end of the searched range or of
//! the valid domain) and more than `1e-3` in `T` from the best. CIE ([`fit_cie`]): each of the
//! 16 types with its optimal `Lz`; the runner-up is the second-best type.

pub mod physical;
pub mod space;

pub use space::fit_model;

use crate::angles::{SkyDirection, Sun};
use crate::compare::DEFAULT_BANDS;
use crate::error::Error;
use crate::measured::{equal_area_grid, MeasuredSky};
use crate::models::preetham::{CoefficientSet, Preetham, TURBIDITY_FIT};
use crate::models::{FitScan, Model, Sky};
use crate::perez::PerezForm;

/// The lowest and highest turbidity searched (Preetham's declaration, [`TURBIDITY_FIT`]).
pub const TURBIDITY_SEARCH: (f64, f64) = (TURBIDITY_FIT.min, TURBIDITY_FIT.max);
/// Step of the coarse turbidity scan.
pub const TURBIDITY_SCAN_STEP: f64 = match TURBIDITY_FIT.scan {
    FitScan::Step { step, .. } => step,
    _ => f64::NAN,
};

/// Which error is minimised (module documentation).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Measure {
    /// RMS log ratio with the best free scale: the shape only.
    Relative,
    /// RMS log ratio of absolute luminances.
    Absolute,
    /// RMS log ratio of the luminances relative to each sky's own zenith (`k = 1`).
    Zenith,
}

impl Measure {
    /// `relative`, `absolute` or `zenith`.
    pub fn name(&self) -> &'static str {
        match self {
            Measure::Relative => "relative",
            Measure::Absolute => "absolute",
            Measure::Zenith => "zenith",
        }
    }
}

/// How far from the zenith (degrees) a measured sample may be to stand for the zenith luminance
/// of [`Measure::Zenith`].
pub const ZENITH_TOLERANCE_DEG: f64 = 1.0;

/// Largest number of target directions of the coarse scan (module documentation).
pub const SCAN_DIRECTIONS: usize = 40_000;

/// How to search (module documentation).
#[derive(Clone, Copy, Default)]
pub struct Search<'a> {
    /// Search parameters whose sky has a sky-level validity diagnostic too.
    pub allow_invalid: bool,
    /// Called once per model scored against the whole target (for progress bars).
    pub on_evaluation: Option<&'a (dyn Fn() + Sync)>,
}

impl std::fmt::Debug for Search<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Search")
            .field("allow_invalid", &self.allow_invalid)
            .finish()
    }
}

impl Search<'_> {
    fn tick(&self) {
        if let Some(f) = self.on_evaluation {
            f();
        }
    }
}

/// The first sky-level validity diagnostic of a sky (not about one direction) that makes its
/// luminance distribution meaningless: a negative factor, a non-finite (diverging) gradation, a
/// non-positive zenith luminance. `None` for a valid sky.
pub fn invalidity(sky: &Sky) -> Option<crate::diagnostics::Diagnostic> {
    use crate::diagnostics::DiagnosticKind as K;
    sky.diagnostics().into_iter().find(|d| {
        d.direction.is_none()
            && matches!(
                d.kind,
                K::NegativeFactor | K::NonFinite | K::NonPositiveZenithLuminance
            )
    })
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
    /// The target's own zenith luminance, in the units of `luminance` (1 for a relative target),
    /// for [`Measure::Zenith`]; `None` when a measured scan has no usable zenith sample.
    pub zenith: Option<f64>,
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
            zenith: None,
        };
        let tol = ZENITH_TOLERANCE_DEG.to_radians();
        t.zenith = sky
            .usable()
            .filter(|(s, _)| s.direction.zenith() <= tol && s.luminance > 0.0)
            .min_by(|a, b| a.0.direction.zenith().total_cmp(&b.0.direction.zenith()))
            .map(|(s, _)| s.luminance);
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
            zenith: if absolute {
                sky.zenith().luminance.filter(|l| l.is_finite() && *l > 0.0)
            } else {
                Some(1.0)
            },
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

    /// Every `stride`-th direction (weights kept: the error is a weighted mean).
    fn strided(&self, stride: usize) -> Target {
        let pick = |v: &Vec<f64>| v.iter().step_by(stride).copied().collect::<Vec<f64>>();
        Target {
            name: self.name.clone(),
            sun: self.sun,
            directions: self.directions.iter().step_by(stride).copied().collect(),
            luminance: pick(&self.luminance),
            weights: pick(&self.weights),
            absolute: self.absolute,
            excluded: self.excluded,
            zenith: self.zenith,
        }
    }
}

/// The error of one model against a target.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Score {
    /// `E` (module documentation); infinite if the model is not positive everywhere.
    pub error: f64,
    /// The scale `k` used (1 for [`Measure::Absolute`]).
    pub scale: f64,
}

/// `E` and `k` of a sky against a target. With [`Measure::Absolute`] the sky must be absolute;
/// with [`Measure::Zenith`] the target needs its zenith luminance (else the error is infinite).
pub fn score(target: &Target, sky: &Sky, measure: Measure) -> Score {
    let absolute = measure != Measure::Relative;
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

/// What the target is held against in each of `dirs`: `k M` of the module documentation (with
/// the scale of `measure`), for residual maps and cuts.
pub fn fitted_values(
    target: &Target,
    sky: &Sky,
    measure: Measure,
    dirs: &[SkyDirection],
) -> Vec<f64> {
    let k = score(target, sky, measure).scale;
    bulk_samples(sky, dirs)
        .map(|s| k * model_value(target, &s, measure))
        .collect()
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
/// a factor on the model's luminance), else the relative luminance; for [`Measure::Zenith`] the
/// relative luminance times the target's zenith luminance.
fn model_value(target: &Target, s: &crate::sample::SkySample, measure: Measure) -> f64 {
    match measure {
        Measure::Absolute => s.luminance.unwrap_or(f64::NAN),
        Measure::Zenith => s.relative * target.zenith.unwrap_or(f64::NAN),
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
    /// The next best (the best distinct local minimum in `T`, or the second CIE type), if any.
    pub runner_up: Option<Candidate>,
    /// Every candidate scored on the way, for plots: `(parameter, error)` (T, or the CIE type).
    pub curve: Vec<(f64, f64)>,
    /// The best fit outside the valid domain when it beats `best` (searched only when invalid
    /// parameters were not allowed), with why it is invalid.
    pub invalid_better: Option<(Candidate, String)>,
    /// Whether `best` lies at an end of the searched range or of the valid domain.
    pub at_edge: bool,
}

/// The sky a fit scores for a model and a sun: the physical sky solved for that very sun
/// ([`crate::models::physical::Physical::at_exact`], no tables interpolated over sun angles),
/// every other model's [`Model::sky`]. A fitted spec evaluated through this gives the error the
/// fit reported.
pub fn fitted_sky(model: &Model, sun: Sun) -> Result<Sky, Error> {
    match model {
        Model::Physical(p) => Ok(Sky::Physical(p.at_exact(sun))),
        other => other.sky(sun),
    }
}

/// The measures of `wanted` that a fit to `target` can use: absolute only for an absolute target,
/// zenith only when the target has a usable zenith sample; for the CIE fit (`cie`, where `Lz` is
/// fitted in both) absolute is dropped when relative is there too, since the two errors then
/// coincide. (`skylum fit` and the viewer's fit.json choose their measures with this.)
pub fn usable_measures(target: &Target, wanted: &[Measure], cie: bool) -> Vec<Measure> {
    let mut ms: Vec<Measure> = wanted
        .iter()
        .copied()
        .filter(|m| match m {
            Measure::Absolute => target.absolute,
            Measure::Zenith => target.zenith.is_some(),
            Measure::Relative => true,
        })
        .collect();
    if cie && ms.contains(&Measure::Absolute) && ms.contains(&Measure::Relative) {
        ms.retain(|m| *m != Measure::Absolute);
    }
    ms
}

/// Refuses a measure the target cannot be fitted by: absolute without absolute luminance,
/// zenith-normalised without a zenith sample (shared by every family and the physical fit).
pub(crate) fn check_measure(target: &Target, measure: Measure) -> Result<(), Error> {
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
    if measure == Measure::Zenith && target.zenith.is_none() {
        return Err(Error::Invalid {
            parameter: "fit error".into(),
            value: "zenith".into(),
            expected: format!(
                "relative or absolute: the target {} has no usable sample within {ZENITH_TOLERANCE_DEG} deg of the zenith",
                target.name
            ),
        });
    }
    if target.directions.is_empty() {
        return Err(Error::Invalid {
            parameter: format!(
                "fit target {} (sun zenith {:.2} deg)",
                target.name,
                target.sun.zenith().to_degrees()
            ),
            value: "no usable direction".into(),
            expected: "at least one direction with positive luminance".into(),
        });
    }
    Ok(())
}

/// A one-parameter family of models to fit ([`fit_family`]): Preetham's `T`, and any model of
/// one free parameter.
pub struct Family<'a> {
    /// The parameter's name, for messages (e.g. `T`).
    pub parameter: &'a str,
    /// The searched range.
    pub range: (f64, f64),
    /// Step of the coarse scan.
    pub scan_step: f64,
    /// Golden-section tolerance in the parameter.
    pub tolerance: f64,
    /// The model at a parameter value.
    pub model: &'a dyn Fn(f64) -> Result<Model, Error>,
}

/// One scored parameter value.
struct Point {
    p: f64,
    error: f64,
    valid: bool,
}

/// Best parameter of a one-parameter family for a target (module documentation: valid domain,
/// scan, refinement, runner-up).
pub fn fit_family(
    target: &Target,
    family: &Family<'_>,
    measure: Measure,
    search: &Search<'_>,
) -> Result<Fit, Error> {
    check_measure(target, measure)?;
    let (lo, hi) = family.range;
    let stride = target.directions.len().div_ceil(SCAN_DIRECTIONS).max(1);
    let coarse_owned = (stride > 1).then(|| target.strided(stride));
    let coarse = coarse_owned.as_ref().unwrap_or(target);
    let sky_of = |p: f64| -> Result<Sky, Error> { (family.model)(p)?.sky(target.sun) };
    let valid_at = |p: f64| -> Result<bool, Error> { Ok(invalidity(&sky_of(p)?).is_none()) };
    let err_at = |t: &Target, p: f64| -> Result<(f64, bool), Error> {
        let sky = sky_of(p)?;
        if std::ptr::eq(t, target) {
            search.tick();
        }
        Ok((score(t, &sky, measure).error, invalidity(&sky).is_none()))
    };
    let n = ((hi - lo) / family.scan_step).round() as usize;
    let mut pts: Vec<Point> = Vec::with_capacity(n + 4);
    for k in 0..=n {
        let p = (lo + family.scan_step * k as f64).min(hi);
        let (error, valid) = err_at(coarse, p)?;
        pts.push(Point { p, error, valid });
    }
    // The edges of the valid domain, by bisection on validity.
    let mut edges = Vec::new();
    for w in pts.windows(2) {
        if w[0].valid != w[1].valid {
            let (mut a, mut b) = (w[0].p, w[1].p);
            while b - a > 1e-7 {
                let m = 0.5 * (a + b);
                if valid_at(m)? == w[0].valid {
                    a = m;
                } else {
                    b = m;
                }
            }
            edges.push(if w[0].valid { a } else { b });
        }
    }
    for e in edges {
        let (error, valid) = err_at(coarse, e)?;
        if valid {
            pts.push(Point { p: e, error, valid });
        }
    }
    pts.sort_by(|a, b| a.p.total_cmp(&b.p));
    let masked = |allow: bool| -> Vec<f64> {
        pts.iter()
            .map(|q| {
                if allow || q.valid {
                    q.error
                } else {
                    f64::INFINITY
                }
            })
            .collect()
    };
    let minima = |f: &[f64]| -> Vec<usize> {
        (0..f.len())
            .filter(|&i| {
                f[i].is_finite()
                    && (i == 0 || f[i] < f[i - 1])
                    && (i + 1 == f.len() || f[i] <= f[i + 1])
            })
            .collect()
    };
    // Refines the minimum of the scan at i; `allow` admits invalid parameters.
    let refine = |i: usize, allow: bool| -> Result<(Candidate, f64, bool), Error> {
        let a = pts[i.saturating_sub(1)].p;
        let b = pts[(i + 1).min(pts.len() - 1)].p;
        let f = |t: &Target, p: f64| -> f64 {
            match err_at(t, p) {
                Ok((e, v)) if allow || v => e,
                _ => f64::INFINITY,
            }
        };
        let mut p = golden(a, b, family.tolerance, |p| f(coarse, p));
        if stride > 1 {
            // The coarse optimum, refined on every direction in a narrow bracket around it.
            let (c, d) = ((p - 0.01).max(a), (p + 0.01).min(b));
            let q = golden(c, d, family.tolerance, |p| f(target, p));
            p = if (q - c).abs() < 1e-4 || (d - q).abs() < 1e-4 {
                golden(a, b, family.tolerance, |p| f(target, p))
            } else {
                q
            };
        }
        // Printed to 4 decimals, and scored at the printed value (kept inside the domain).
        let mut best: Option<(f64, f64, bool)> = None;
        for cand in [
            (p * 1e4).round() / 1e4,
            (p * 1e4).floor() / 1e4,
            (p * 1e4).ceil() / 1e4,
            pts[i].p,
        ] {
            let cand = cand.clamp(lo, hi);
            let (e, v) = err_at(target, cand)?;
            if !(allow || v) {
                continue;
            }
            if best.is_none_or(|b| e < b.1) {
                best = Some((cand, e, v));
            }
        }
        let (p, _, v) = best.unwrap_or((pts[i].p, pts[i].error, pts[i].valid));
        let model = (family.model)(p)?;
        let sky = model.sky(target.sun)?;
        Ok((
            Candidate {
                score: score(target, &sky, measure),
                model,
            },
            p,
            v,
        ))
    };
    let f = masked(search.allow_invalid);
    let mins = minima(&f);
    if mins.is_empty() {
        return Err(Error::Invalid {
            parameter: format!("fit to {} (sun zenith {:.2} deg)", target.name, target.sun.zenith().to_degrees()),
            value: format!("no {} in {lo}..{hi}{}", family.parameter, if search.allow_invalid { "" } else { " of a valid sky" }),
            expected: "a target the model is positive against in every direction (or allow invalid parameters)".into(),
        });
    }
    let is_edge =
        |i: usize| i == 0 || i + 1 == f.len() || !f[i - 1].is_finite() || !f[i + 1].is_finite();
    let mut refined: Vec<(Candidate, f64, bool)> = Vec::new();
    for &i in &mins {
        let (c, p, _) = refine(i, search.allow_invalid)?;
        refined.push((c, p, is_edge(i)));
    }
    refined.sort_by(|a, b| a.0.score.error.total_cmp(&b.0.score.error));
    let (best, p_best, at_edge) = refined.remove(0);
    let runner_up = refined
        .into_iter()
        .find(|(_, p, edge)| !edge && (p - p_best).abs() > 1e-3)
        .map(|r| r.0);
    let mut invalid_better = None;
    if !search.allow_invalid {
        let all = masked(true);
        for i in minima(&all) {
            if pts[i].valid || all[i] >= best.score.error {
                continue;
            }
            let (c, _, v) = refine(i, true)?;
            if !v
                && c.score.error < best.score.error
                && invalid_better
                    .as_ref()
                    .is_none_or(|(b, _): &(Candidate, String)| c.score.error < b.score.error)
            {
                let why = invalidity(&c.model.sky(target.sun)?)
                    .map(|d| d.message)
                    .unwrap_or_default();
                invalid_better = Some((c, why));
            }
        }
    }
    Ok(Fit {
        measure,
        best,
        runner_up,
        curve: pts.iter().map(|q| (q.p, q.error)).collect(),
        invalid_better,
        at_edge,
    })
}

/// Golden-section minimisation of a unimodal `f` on `[a, b]` to an interval below `tol`
/// (Kiefer 1953: each step keeps the fraction (sqrt 5 - 1) / 2 of the interval and reuses one
/// evaluation). The one search of the crate: Preetham's T, the Kider azimuth offset, the physical
/// sky's aod.
pub(crate) fn golden(a: f64, b: f64, tol: f64, mut f: impl FnMut(f64) -> f64) -> f64 {
    match golden_try::<std::convert::Infallible>(a, b, tol, |x| Ok(f(x))) {
        Ok(x) => x,
        Err(never) => match never {},
    }
}

/// [`golden`] for an `f` that may fail: the first failure ends the search and is returned.
pub(crate) fn golden_try<E>(
    mut a: f64,
    mut b: f64,
    tol: f64,
    mut f: impl FnMut(f64) -> Result<f64, E>,
) -> Result<f64, E> {
    let r = (5f64.sqrt() - 1.0) / 2.0;
    let mut c = b - r * (b - a);
    let mut d = a + r * (b - a);
    let (mut fc, mut fd) = (f(c)?, f(d)?);
    while (b - a).abs() > tol {
        if fc <= fd {
            b = d;
            d = c;
            fd = fc;
            c = b - r * (b - a);
            fc = f(c)?;
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + r * (b - a);
            fd = f(d)?;
        }
    }
    Ok(0.5 * (a + b))
}

/// Best Preetham turbidity (paper coefficients, the given Perez form) for a target, over
/// [`TURBIDITY_SEARCH`] ([`fit_model`] over Preetham's declared space: [`fit_family`]).
pub fn fit_preetham(
    target: &Target,
    form: PerezForm,
    measure: Measure,
    search: &Search<'_>,
) -> Result<Fit, Error> {
    let base = Model::Preetham(Preetham::new(3.0, CoefficientSet::Paper, form)?);
    fit_model(target, &base, measure, search)
}

/// Best CIE 2003 sky type, with `Lz` by least squares in `ln L` (module documentation); with
/// [`Measure::Zenith`] each type is held against the target relative to the zenith (`Lz` then is
/// the target's zenith luminance). The result carries `Lz` when the target is absolute
/// ([`fit_model`] over the CIE skies' declared space: 16 levels, the level solved).
pub fn fit_cie(target: &Target, measure: Measure, search: &Search<'_>) -> Result<Fit, Error> {
    fit_model(target, &Model::fit_base("cie")?, measure, search)
}

pub use crate::spec::round_sig;

#[cfg(test)]
mod tests;
