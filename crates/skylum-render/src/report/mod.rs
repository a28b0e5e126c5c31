//! `skylum report`: every fittable model fitted to every measured capture, by every error, with
//! spectra compared where a model has them, written as one offline HTML report with its CSV and
//! JSON ([`write()`]).
//!
//! **The numbers** ([`compute`]). For each capture (a [`MeasuredSky`] with its sun) and each
//! model of [`ReportOptions::models`]:
//! - three fits, each by its own error ([`skylum::fit`], `E = sqrt(sum w ln^2(L / (k M)) / sum
//!   w)`, `w` the sample's nearest-sample solid angle): *relative* (the scale `k` free: the
//!   angular shape only), *zenith-normalised* (each sky divided by its own zenith luminance,
//!   `k = 1`: how the review compares relative maps) and *absolute* (`k = 1`, cd/m^2 against
//!   cd/m^2; for CIE and Perez, whose level is a parameter, that level is fitted). Each fit is
//!   `skylum fit --model NAME --error ...`'s: [`skylum::fit::fit_model`] over the space the
//!   model declares (the physical sky's aod seeded by physical-fast, [`skylum::fit::physical`]);
//! - where the model has spectra and the capture is spectral ([`ReportOptions::spectral`]): the
//!   spectral errors of [`skylum::spectral_error`] at those wavelengths, over every usable sample:
//!   the relative log-RMS over all bands (one scale for every band and direction) of the
//!   relative fit, and Bruneton's (2017) spectral RMSE in mW m^-2 sr^-1 nm^-1 of the absolute fit
//!   (absolute radiance, no scale, as his evaluation has it);
//! - the rank of each model per capture by [`ReportOptions::rank_by`] (relative by default), the
//!   best marked, and the median of every error per model over the captures.
//!
//! Samples a capture flags bad (for Kider et al. 2014, sample 0 by default) are left out of
//! everything, as in `fit`. The report is deterministic: the same captures and options give the
//! same bytes.

mod write;

pub use write::{
    medians, medians_markdown, write, FITS_HEADER, MEDIANS_HEADER, SPECTRAL_HEADER, STAGE_PREFIX,
    SUMMARY_HEADER,
};

use skylum::angles::SkyDirection;
use skylum::fit::{fit_model, usable_measures, Fit, Measure, Search, Target};
use skylum::measured::MeasuredSky;
use skylum::models::{Model, Sky};
use skylum::spectral_error::{spectral_errors, SpectralErrors, SpectralTarget};

/// Bruneton's (2017) wavelengths: his spectra's 40 samples at `360 + 11.75 j` nm within
/// 360..=720 nm, the 31 of `360..712.5:11.75` ([`skylum::spectral_error`]).
pub fn bruneton_wavelengths() -> Vec<f64> {
    (0..31).map(|j| 360.0 + 11.75 * j as f64).collect()
}

/// What a report compares.
#[derive(Debug, Clone, PartialEq)]
pub struct ReportOptions {
    /// The models (fittable names of the catalogue, [`skylum::models::fittable_names`]).
    pub models: Vec<&'static str>,
    /// The wavelengths of the spectral comparison (nm), `None` for none.
    pub spectral: Option<Vec<f64>>,
    /// The error that ranks the models of a capture.
    pub rank_by: Measure,
    /// Diameter of the residual maps, pixels.
    pub map_px: u32,
}

impl Default for ReportOptions {
    fn default() -> Self {
        Self {
            models: skylum::models::fittable_names(),
            spectral: Some(bruneton_wavelengths()),
            rank_by: Measure::Relative,
            map_px: 260,
        }
    }
}

/// The measures fitted, in the order of the report's columns.
pub const MEASURES: [Measure; 3] = [Measure::Relative, Measure::Zenith, Measure::Absolute];

/// One model against one capture.
#[derive(Debug, Clone)]
pub struct ModelReport {
    /// The model's name.
    pub model: &'static str,
    /// Per measure of [`MEASURES`]: its fit, or why there is none (the capture cannot take the
    /// measure, or the fit failed).
    pub fits: Vec<(Measure, Result<Fit, String>)>,
    /// The spectral errors of the relative fit (relative measure), when compared.
    pub spectral_relative: Option<SpectralErrors>,
    /// The spectral errors of the absolute fit (absolute measure: Bruneton's RMSE), when
    /// compared.
    pub spectral_absolute: Option<SpectralErrors>,
    /// Why there is no spectral comparison, when there is none.
    pub spectral_note: Option<String>,
    /// Rank among the capture's models by [`ReportOptions::rank_by`] (1 is the best); `None`
    /// when that fit failed.
    pub rank: Option<usize>,
    /// The sky of each fit, as the fit scored it ([`skylum::fit::fitted_sky`]).
    pub skies: Vec<(Measure, Sky)>,
}

impl ModelReport {
    /// The fit by `m`, if there is one.
    pub fn fit(&self, m: Measure) -> Option<&Fit> {
        self.fits
            .iter()
            .find(|(k, _)| *k == m)
            .and_then(|(_, f)| f.as_ref().ok())
    }

    /// The sky of the fit by `m`, if there is one.
    pub fn sky(&self, m: Measure) -> Option<&Sky> {
        self.skies.iter().find(|(k, _)| *k == m).map(|(_, s)| s)
    }

    /// The error of the fit by `m` (NaN when there is none).
    pub fn error(&self, m: Measure) -> f64 {
        self.fit(m).map_or(f64::NAN, |f| f.best.score.error)
    }
}

/// One capture and every model fitted to it.
#[derive(Debug, Clone)]
pub struct CaptureReport {
    /// The capture.
    pub scan: MeasuredSky,
    /// Its luminance target (the usable samples and their weights).
    pub target: Target,
    /// Its spectral target, when spectra are compared and the capture has them.
    pub spectral: Option<SpectralTarget>,
    /// Samples left out as known defects of the data (e.g. Kider sample 0).
    pub known_defects: usize,
    /// Per model, in the order of [`ReportOptions::models`].
    pub models: Vec<ModelReport>,
}

impl CaptureReport {
    /// The best model by the ranking error, if any was fitted.
    pub fn best(&self) -> Option<&ModelReport> {
        self.models.iter().find(|m| m.rank == Some(1))
    }
}

/// A report: every capture, every model.
#[derive(Debug, Clone)]
pub struct Report {
    /// What was compared.
    pub options: ReportOptions,
    /// Per capture, in the order given.
    pub captures: Vec<CaptureReport>,
}

/// The median of the finite values (NaN when there is none).
pub fn median(values: impl IntoIterator<Item = f64>) -> f64 {
    let mut v: Vec<f64> = values.into_iter().filter(|x| x.is_finite()).collect();
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

impl Report {
    /// The median over the captures of a per-model number, for the model at `index`.
    pub fn median_of(&self, index: usize, f: impl Fn(&ModelReport) -> f64) -> f64 {
        median(self.captures.iter().map(|c| f(&c.models[index])))
    }

    /// The number of captures each model is best for.
    pub fn wins(&self, index: usize) -> usize {
        self.captures
            .iter()
            .filter(|c| c.models[index].rank == Some(1))
            .count()
    }
}

/// The relative spectral error of a model report (NaN when not compared).
pub fn spectral_relative_error(m: &ModelReport) -> f64 {
    m.spectral_relative.as_ref().map_or(f64::NAN, |s| s.error)
}

/// Bruneton's RMSE of a model report, mW m^-2 sr^-1 nm^-1 (NaN when not compared).
pub fn spectral_rmse(m: &ModelReport) -> f64 {
    m.spectral_absolute.as_ref().map_or(f64::NAN, |s| s.rmse_mw)
}

/// The catalogue's names of `list` (fittable models, [`skylum::models::fittable_names`]), in
/// order; an error naming the first that is not one, with the names there are.
pub fn model_names<S: AsRef<str>>(list: &[S]) -> Result<Vec<&'static str>, String> {
    let names = skylum::models::fittable_names();
    list.iter()
        .map(|m| {
            let m = m.as_ref().trim();
            names.iter().copied().find(|n| *n == m).ok_or_else(|| {
                format!(
                    "{m}: not a fittable model; expected some of {}",
                    names.join(", ")
                )
            })
        })
        .collect()
}

/// Checks the options before any work: known models, each once; wavelengths increasing and
/// within the data of every model with spectra (an error naming the model and its range).
pub fn check(opts: &ReportOptions) -> Result<(), String> {
    let names = skylum::models::fittable_names();
    if opts.models.is_empty() {
        return Err(format!(
            "--models: no model given; expected some of {}",
            names.join(", ")
        ));
    }
    for (i, m) in opts.models.iter().enumerate() {
        if !names.contains(m) {
            return Err(format!(
                "--models {m}: not a fittable model; expected some of {}",
                names.join(", ")
            ));
        }
        if opts.models[..i].contains(m) {
            return Err(format!("--models {m}: given twice"));
        }
    }
    if !(64..=2000).contains(&opts.map_px) {
        return Err(format!(
            "--map-size {}: expected 64..=2000 pixels",
            opts.map_px
        ));
    }
    if let Some(nms) = &opts.spectral {
        skylum::spectral_error::check_wavelengths(nms).map_err(|e| format!("--spectral: {e}"))?;
        for m in &opts.models {
            let info = Model::fit_base(m).map_err(|e| e.to_string())?.info();
            if let Some(s) = info.spectra {
                s.check(m, nms).map_err(|e| format!("--spectral: {e}"))?;
            }
        }
    }
    Ok(())
}

/// The luminance target of a capture, and the samples it leaves out as known defects; an error
/// naming the capture when it has no sun or no usable sample.
pub fn target_of(scan: &MeasuredSky) -> Result<(Target, usize), String> {
    let t = Target::from_measured(scan).map_err(|e| format!("{}: {e}", scan.name))?;
    if t.directions.is_empty() {
        return Err(format!(
            "{}: no usable sample (every sample flagged bad or of zero luminance)",
            scan.name
        ));
    }
    let known = scan
        .samples
        .iter()
        .filter_map(|s| s.bad.as_deref())
        .filter(|b| b.contains(skylum::measured::kider::KNOWN_DEFECT))
        .count();
    Ok((t, known))
}

/// Fits every model to every capture (module documentation). `progress(done, total, what)` is
/// called as each model of each capture is done. An error (before any fit) when the options are
/// bad ([`check`]) or a capture has no sun or no usable sample.
pub fn compute(
    scans: &[MeasuredSky],
    opts: &ReportOptions,
    progress: &(dyn Fn(usize, usize, &str) + Sync),
) -> Result<Report, String> {
    check(opts)?;
    if scans.is_empty() {
        return Err("no measured capture to report on".into());
    }
    let mut prepared = Vec::new();
    for s in scans {
        let (t, known) = target_of(s)?;
        prepared.push((s, t, known));
    }
    let total = scans.len() * opts.models.len();
    let done = std::sync::atomic::AtomicUsize::new(0);
    let tick = |what: &str| {
        let d = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
        progress(d.min(total), total, what);
    };
    // One capture after another: the work inside (the physical sky's solves, the bulk
    // evaluations) is parallel already, and lazily built shared data (physical-fast's tables)
    // must not be first touched from two pool threads at once.
    let captures: Vec<CaptureReport> = prepared
        .into_iter()
        .map(|(scan, target, known)| capture_report(scan, target, known, opts, &tick))
        .collect();
    Ok(Report {
        options: opts.clone(),
        captures,
    })
}

fn capture_report(
    scan: &MeasuredSky,
    target: Target,
    known_defects: usize,
    opts: &ReportOptions,
    tick: &(dyn Fn(&str) + Sync),
) -> CaptureReport {
    // The spectral target, or why there is none (said in each spectral model's note).
    let (spectral, no_spectra) = match &opts.spectral {
        None => (None, String::new()),
        Some(_) if !scan.usable().all(|(s, _)| s.spectrum.is_some()) => {
            (None, "the capture has no spectra".to_string())
        }
        Some(nms) => match SpectralTarget::from_measured(scan, nms) {
            Ok(t) => (Some(t), String::new()),
            Err(e) => (None, format!("the capture's spectra: {e}")),
        },
    };
    let search = Search {
        allow_invalid: false,
        on_evaluation: None,
    };
    let usable = usable_measures(&target, &MEASURES, false);
    let mut models: Vec<ModelReport> = opts
        .models
        .iter()
        .map(|&name| {
            let spectral = spectral.as_ref().ok_or(no_spectra.as_str());
            let r = model_report(name, &target, &usable, spectral, opts, &search);
            tick(&format!("{} {name}", scan.name));
            r
        })
        .collect();
    // Ranks by the ranking error (ties by the catalogue order).
    let mut order: Vec<usize> = (0..models.len())
        .filter(|&i| models[i].error(opts.rank_by).is_finite())
        .collect();
    order.sort_by(|&i, &j| {
        models[i]
            .error(opts.rank_by)
            .total_cmp(&models[j].error(opts.rank_by))
    });
    for (r, &i) in order.iter().enumerate() {
        models[i].rank = Some(r + 1);
    }
    CaptureReport {
        scan: scan.clone(),
        target,
        spectral,
        known_defects,
        models,
    }
}

fn model_report(
    name: &'static str,
    target: &Target,
    usable: &[Measure],
    spectral: Result<&SpectralTarget, &str>,
    opts: &ReportOptions,
    search: &Search<'_>,
) -> ModelReport {
    let base = Model::fit_base(name);
    let fits: Vec<(Measure, Result<Fit, String>)> = MEASURES
        .iter()
        .map(|&m| {
            let r = if !usable.contains(&m) {
                Err(match m {
                    Measure::Absolute => "the capture is relative only".to_string(),
                    _ => "the capture has no usable sample at the zenith".to_string(),
                })
            } else {
                match &base {
                    Ok(b) => fit_model(target, b, m, search).map_err(|e| e.to_string()),
                    Err(e) => Err(e.to_string()),
                }
            };
            (m, r)
        })
        .collect();
    let skies = fits
        .iter()
        .filter_map(|(m, f)| {
            let f = f.as_ref().ok()?;
            skylum::fit::fitted_sky(&f.best.model, target.sun)
                .ok()
                .map(|s| (*m, s))
        })
        .collect();
    let mut r = ModelReport {
        model: name,
        skies,
        fits,
        spectral_relative: None,
        spectral_absolute: None,
        spectral_note: None,
        rank: None,
    };
    let has_spectra = base.as_ref().is_ok_and(|b| b.info().spectra.is_some());
    match (opts.spectral.is_some(), has_spectra, spectral) {
        (false, _, _) => r.spectral_note = Some("spectra not compared".into()),
        (true, false, _) => r.spectral_note = Some(format!("{name} has luminance only")),
        (true, true, Err(why)) => r.spectral_note = Some(why.to_string()),
        (true, true, Ok(st)) => {
            let errors = |m: Measure, fit_by: Measure| -> Result<Option<SpectralErrors>, String> {
                let Some(sky) = r.sky(fit_by) else {
                    return Ok(None);
                };
                spectral_errors(st, sky, m)
                    .map(Some)
                    .map_err(|e| e.to_string())
            };
            match (
                errors(Measure::Relative, Measure::Relative),
                errors(Measure::Absolute, Measure::Absolute),
            ) {
                (Ok(a), Ok(b)) => {
                    r.spectral_relative = a;
                    r.spectral_absolute = b;
                }
                (Err(e), _) | (_, Err(e)) => r.spectral_note = Some(e),
            }
        }
    }
    r
}

/// The usable sample of a capture nearest each of three directions, for the spectra plots:
/// the zenith, 90 deg from the sun (on the sun's almucantar side nearest the zenith: the
/// sample whose angle from the sun is nearest 90 deg), and near the horizon (of the lowest
/// ring, the sample farthest in azimuth from the sun). `(label, sample index)`.
pub fn spectrum_directions(scan: &MeasuredSky) -> Vec<(&'static str, usize)> {
    let Some(sun) = scan.sun else {
        return Vec::new();
    };
    let usable: Vec<usize> = (0..scan.samples.len())
        .filter(|&i| scan.samples[i].bad.is_none() && scan.samples[i].luminance > 0.0)
        .collect();
    if usable.is_empty() {
        return Vec::new();
    }
    let dir = |i: usize| scan.samples[i].direction;
    let from_sun = |d: &SkyDirection| {
        skylum::angles::angle_between(d.zenith(), d.azimuth(), sun.zenith(), sun.azimuth())
    };
    let by = |f: &dyn Fn(usize) -> f64| {
        *usable
            .iter()
            .min_by(|&&a, &&b| f(a).total_cmp(&f(b)).then(a.cmp(&b)))
            .expect("non-empty")
    };
    let zenith = by(&|i| dir(i).zenith());
    let ninety = by(&|i| (from_sun(&dir(i)) - std::f64::consts::FRAC_PI_2).abs());
    let lowest = usable.iter().map(|&i| dir(i).zenith()).fold(0.0, f64::max);
    let horizon = by(&|i| {
        let d = dir(i);
        if (d.zenith() - lowest).abs() > 2f64.to_radians() {
            return f64::INFINITY;
        }
        let da = (d.azimuth() - sun.azimuth()).rem_euclid(std::f64::consts::TAU);
        -(da.min(std::f64::consts::TAU - da))
    });
    vec![
        ("zenith", zenith),
        ("90 deg from the sun", ninety),
        ("near the horizon, away from the sun", horizon),
    ]
}
