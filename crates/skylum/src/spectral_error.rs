//! Spectral errors: a model sky against a target (another model, or a measured capture's
//! spectra), per wavelength band and over all bands.
//!
//! **Target.** A [`SpectralTarget`] is a set of directions, each with a weight and a spectral
//! radiance at every wavelength of a grid `lambda_1 < ... < lambda_N` (nm), and a sun:
//! - a measured capture ([`SpectralTarget::from_measured`]): every usable sample (not flagged
//!   bad) with the solid angle of its nearest-sample cell as weight ([`crate::measured`]), its
//!   measured spectrum read in full and interpolated linearly onto the grid
//!   ([`crate::measured::Spectrum::interpolate`]);
//! - a model sky ([`SpectralTarget::from_sky`]): the equal-area grid of [`crate::compare`]
//!   (every cell weighted by its solid angle), or given directions and weights
//!   ([`SpectralTarget::from_sky_at`]).
//!
//! A direction whose target radiance is not finite and positive at some wavelength of the grid
//! is left out (and counted), so that every band is judged on the same directions. Model spectra
//! come from [`Sky::spectral_radiance`], the one path every front end uses for spectra; a model
//! without spectra, or a grid outside its [`crate::models::ModelInfo::spectra`], is refused with
//! an error naming the model and its range.
//!
//! **Log-RMS error** ([`spectral_errors`]). The error of [`crate::fit`] (its module
//! documentation), applied to spectral radiance: with `L_ik` the target's and `M_ik` the model's
//! radiance in direction `i` at `lambda_k`, `w_i` the weights,
//!
//! `E_k = sqrt( sum_i w_i (r_ik - ln k_k)^2 / sum_i w_i )` per band, and
//! `E = sqrt( sum_k sum_i w_i (r_ik - ln k)^2 / (N sum_i w_i) )` over all bands,
//!
//! where, by [`Measure`]:
//! - [`Measure::Absolute`]: `r_ik = ln(L_ik / M_ik)`, `k = 1`;
//! - [`Measure::Zenith`]: `r_ik = ln((L_ik / L_zk) / (M_ik / M_zk))`, each sky divided by its
//!   own zenith radiance in the same band, `k = 1` (the target's zenith is a usable sample
//!   within [`crate::fit::ZENITH_TOLERANCE_DEG`] of the zenith, as in `fit`);
//! - [`Measure::Relative`]: `r_ik = ln(L_ik / M_ik)` and the scale free, at its least-squares
//!   optimum `ln k = weighted mean of r`: one `k_k` per band for `E_k` (the angular shape in that
//!   band), and one common `k` for `E` (the angular and the spectral shape together, the absolute
//!   level left out).
//!
//! So `E` is the same formula as the luminance error of `fit`, over the pairs (direction, band)
//! instead of the directions, each pair with its direction's weight: for the absolute and zenith
//! measures `E^2` is the mean of the `E_k^2`; for the relative one `E >= sqrt(mean E_k^2)`.
//! [`log_rms`] is that formula. A model value that is not finite and positive makes the error of
//! its band and of all bands infinite (as in `fit`), and is counted
//! ([`SpectralErrors::non_positive`]).
//!
//! **Bruneton's spectral RMSE** ([`SpectralErrors::rmse_mw`], [`BandError::rmse_mw`]), beside it:
//! the root mean square of the difference of the absolute spectral radiances, every direction
//! and every wavelength counted once (no weights, no scale),
//!
//! `RMSE = sqrt( sum_i sum_k (M_ik - L_ik)^2 / (n N) )`, per band `sqrt( sum_i (M_ik - L_ik)^2 / n )`,
//!
//! in mW m^-2 sr^-1 nm^-1. This is `Comparisons::ComputeRelativeErrorAndRmse` of Bruneton's
//! clear-sky-models (E. Bruneton, *A Qualitative and Quantitative Evaluation of 8 Clear Sky
//! Models*, IEEE TVCG 23(12), 2017; source `atmosphere/comparisons.cc`): the sum of
//! `(model_spectrum[k] - measured_spectrum[k])^2` over the 81 measured directions and the
//! wavelengths `k` of its spectra within 360..=720 nm, divided by their count, square-rooted, and
//! written in units of `1e-3 W m^-2 sr^-1 nm^-1` (`rmse.to(1e-4 ...)` rounded, divided by 10: one
//! decimal). Its spectra have 40 samples at `360 + 11.75 j` nm (`physics/spectrum.h`), so its
//! 360..=720 nm range is the 31 wavelengths 360, 371.75, ..., 712.5 nm
//! (`--spectral 360..712.5:11.75` here); sample 0 of each capture, which reads low, it replaces
//! by the mean of its two neighbours on the ring, where skylum leaves a sample flagged bad out.
//! On an equal-area grid (a model target) its equal counting is the solid-angle weighting.

use crate::angles::{SkyDirection, Sun};
use crate::error::{spec_number, Error};
use crate::fit::{Measure, ZENITH_TOLERANCE_DEG};
use crate::measured::{equal_area_grid, MeasuredSky};
use crate::models::Sky;

/// Milliwatts per watt: Bruneton's RMSE is given in mW m^-2 sr^-1 nm^-1.
pub const MW_PER_W: f64 = 1e3;

/// Most values (directions times wavelengths) one target may hold: 2e7, 160 MB of spectra
/// (and as much again for the model's).
pub const MAX_SPECTRAL_VALUES: usize = 20_000_000;

/// The solid-angle weighted RMS of log ratios (the error of [`crate::fit`], its module
/// documentation): `E = sqrt( sum w (r - ln k)^2 / sum w )` over `(r, w)` pairs, `r` the natural
/// log of target over model, with `ln k = sum w r / sum w` when `free_scale` (the least-squares
/// optimum), else `k = 1`. Returns `(E, k)`; `(inf, NaN)` when some `r` is not finite (a model
/// value not finite and positive) or there is no weight.
///
/// ```
/// use skylum::spectral_error::log_rms;
/// // Target twice the model everywhere: E = ln 2 at k = 1, 0 with the free scale k = 2.
/// let r = 2f64.ln();
/// let (e, k) = log_rms(&[(r, 1.0), (r, 3.0)], false);
/// assert!((e - r).abs() < 1e-15 && k == 1.0);
/// let (e, k) = log_rms(&[(r, 1.0), (r, 3.0)], true);
/// assert!(e.abs() < 1e-15 && (k - 2.0).abs() < 1e-15);
/// ```
pub fn log_rms(pairs: &[(f64, f64)], free_scale: bool) -> (f64, f64) {
    let total: f64 = pairs.iter().map(|p| p.1).sum();
    if total.is_nan() || total <= 0.0 || pairs.iter().any(|p| !p.0.is_finite()) {
        return (f64::INFINITY, f64::NAN);
    }
    let ln_k = if free_scale {
        pairs.iter().map(|(r, w)| r * w).sum::<f64>() / total
    } else {
        0.0
    };
    let e2 = pairs
        .iter()
        .map(|(r, w)| (r - ln_k).powi(2) * w)
        .sum::<f64>()
        / total;
    (e2.sqrt(), ln_k.exp())
}

/// Checks a wavelength grid: at least one wavelength, each finite and positive, strictly
/// increasing (each once).
pub fn check_wavelengths(nms: &[f64]) -> Result<(), Error> {
    let shown = || {
        let list: Vec<String> = nms.iter().take(6).map(|v| spec_number(*v)).collect();
        format!(
            "{}{} nm",
            list.join(","),
            if nms.len() > 6 { ",..." } else { "" }
        )
    };
    if nms.is_empty() {
        return Err(Error::Invalid {
            parameter: "wavelengths".into(),
            value: String::new(),
            expected: "at least one wavelength, nm".into(),
        });
    }
    if let Some(v) = nms.iter().find(|v| !(v.is_finite() && **v > 0.0)) {
        return Err(Error::Invalid {
            parameter: "wavelengths".into(),
            value: shown(),
            expected: format!("finite positive wavelengths in nm, not {}", spec_number(*v)),
        });
    }
    if let Some(w) = nms.windows(2).find(|w| w[1] <= w[0]) {
        return Err(Error::Invalid {
            parameter: "wavelengths".into(),
            value: shown(),
            expected: format!(
                "increasing wavelengths, each once ({} nm comes after {} nm)",
                spec_number(w[1]),
                spec_number(w[0])
            ),
        });
    }
    Ok(())
}

/// Checks that `sky`'s model has spectra covering every wavelength of `nms`: an error naming
/// the model and its range otherwise ([`crate::models::Spectra::check`]), or naming the models
/// that have spectra when it has none.
pub fn check_model(sky: &Sky, nms: &[f64]) -> Result<(), Error> {
    match sky.info().spectra {
        None => Err(Error::Invalid {
            parameter: "model".into(),
            value: sky.name().into(),
            expected: format!(
                "a model with spectra ({}): '{}' has luminance only",
                crate::models::spectral_model_names(),
                sky.name()
            ),
        }),
        Some(s) => s.check(sky.name(), nms),
    }
}

fn check_size(directions: usize, bands: usize) -> Result<(), Error> {
    if directions.saturating_mul(bands) > MAX_SPECTRAL_VALUES {
        return Err(Error::Invalid {
            parameter: "spectral comparison".into(),
            value: format!("{directions} directions x {bands} wavelengths"),
            expected: format!(
                "at most {MAX_SPECTRAL_VALUES} values: use fewer wavelengths or a coarser grid"
            ),
        });
    }
    Ok(())
}

/// The spectra of `sky` in `dirs` at `nms` ([`Sky::spectral_radiance`]), in parallel with
/// feature `parallel`.
fn spectra_of(sky: &Sky, dirs: &[SkyDirection], nms: &[f64]) -> Result<Vec<Vec<f64>>, Error> {
    #[cfg(feature = "parallel")]
    {
        use rayon::prelude::*;
        dirs.par_iter()
            .map(|d| sky.spectral_radiance(d, nms))
            .collect()
    }
    #[cfg(not(feature = "parallel"))]
    dirs.iter().map(|d| sky.spectral_radiance(d, nms)).collect()
}

/// An angle in degrees for messages, to 1e-6 deg.
fn deg(rad: f64) -> String {
    spec_number((rad.to_degrees() * 1e6).round() / 1e6)
}

fn positive(v: &[f64]) -> bool {
    v.iter().all(|x| x.is_finite() && *x > 0.0)
}

/// What a model is held against, spectrally (module documentation).
#[derive(Debug, Clone, PartialEq)]
pub struct SpectralTarget {
    /// A name for messages.
    pub name: String,
    /// The sun.
    pub sun: Sun,
    /// The wavelengths, nm (increasing).
    pub wavelengths: Vec<f64>,
    /// The directions.
    pub directions: Vec<SkyDirection>,
    /// The weight (solid angle, sr) of each direction.
    pub weights: Vec<f64>,
    /// The spectral radiance (W m^-2 sr^-1 nm^-1) of each direction at each wavelength:
    /// `spectra[i][k]`, finite and positive.
    pub spectra: Vec<Vec<f64>>,
    /// The target's zenith spectrum (for [`Measure::Zenith`]); `None` when a measured capture
    /// has no usable sample within [`ZENITH_TOLERANCE_DEG`] of the zenith.
    pub zenith: Option<Vec<f64>>,
    /// Directions left out: flagged bad, of no solid angle, or not positive at some wavelength.
    pub excluded: usize,
}

impl SpectralTarget {
    /// A measured capture's spectra at `nms` (module documentation). The capture needs a sun,
    /// and every usable sample a spectrum covering `nms` (an error naming the first that does
    /// not, and its range).
    ///
    /// ```
    /// use skylum::angles::{SkyDirection, Sun};
    /// use skylum::measured::{MeasuredSample, MeasuredSky, Spectrum};
    /// use skylum::spectral_error::SpectralTarget;
    /// let sample = |z: f64, v: f64| MeasuredSample {
    ///     direction: SkyDirection::from_degrees(z, 0.0).unwrap(),
    ///     luminance: 1000.0,
    ///     chromaticity: None,
    ///     spectrum: Some(Spectrum { start_nm: 400.0, step_nm: 10.0, values: vec![v, 2.0 * v] }),
    ///     bad: None,
    ///     origin: format!("z{z}"),
    /// };
    /// let sun = Sun::from_degrees(30.0, 0.0)?;
    /// let sky = MeasuredSky::new("s", vec![sample(0.0, 0.5), sample(60.0, 1.0)], Some(sun), None, None)
    ///     .unwrap();
    /// let t = SpectralTarget::from_measured(&sky, &[405.0])?;
    /// assert_eq!(t.spectra, vec![vec![0.75], vec![1.5]]);
    /// assert_eq!(t.zenith, Some(vec![0.75]));
    /// assert!(SpectralTarget::from_measured(&sky, &[420.0]).is_err()); // outside 400..=410 nm
    /// # Ok::<(), skylum::Error>(())
    /// ```
    pub fn from_measured(sky: &MeasuredSky, nms: &[f64]) -> Result<Self, Error> {
        check_wavelengths(nms)?;
        let sun = sky.sun.ok_or_else(|| Error::Invalid {
            parameter: format!("measured sky {}", sky.name),
            value: "no sun position".into(),
            expected: "a sun position (in the file, or from place and time)".into(),
        })?;
        check_size(sky.samples.len(), nms.len())?;
        let mut t = SpectralTarget {
            name: sky.name.clone(),
            sun,
            wavelengths: nms.to_vec(),
            directions: Vec::new(),
            weights: Vec::new(),
            spectra: Vec::new(),
            zenith: None,
            excluded: 0,
        };
        let tol = ZENITH_TOLERANCE_DEG.to_radians();
        let mut zenith: Option<(f64, Vec<f64>)> = None;
        for (s, &w) in sky.samples.iter().zip(sky.solid_angles()) {
            if s.bad.is_some() || w.is_nan() || w <= 0.0 {
                t.excluded += 1;
                continue;
            }
            let v = s.spectral_radiance(nms)?;
            if !positive(&v) {
                t.excluded += 1;
                continue;
            }
            let z = s.direction.zenith();
            if z <= tol && zenith.as_ref().is_none_or(|(best, _)| z < *best) {
                zenith = Some((z, v.clone()));
            }
            t.directions.push(s.direction);
            t.weights.push(w);
            t.spectra.push(v);
        }
        if t.directions.is_empty() {
            return Err(Error::Invalid {
                parameter: format!("measured sky {}", sky.name),
                value: format!("{} samples", sky.samples.len()),
                expected: format!(
                    "a usable sample with a positive spectral radiance at every wavelength of \
                     {}..{} nm",
                    spec_number(nms[0]),
                    spec_number(nms[nms.len() - 1])
                ),
            });
        }
        t.zenith = zenith.map(|z| z.1);
        Ok(t)
    }

    /// A model sky on the equal-area grid of `bands` bands in `cos Z` (times `4 bands` azimuths
    /// from the sun's, [`equal_area_grid`]), each cell weighted by its solid angle. An error when
    /// the model has no spectra or `nms` leaves its range ([`check_model`]).
    ///
    /// ```
    /// use skylum::{angles::Sun, fit::Measure, models::Model};
    /// use skylum::spectral_error::{spectral_errors, SpectralTarget};
    /// let sun = Sun::from_degrees(40.0, 0.0)?;
    /// let a = Model::parse("preetham:T=3")?.sky(sun)?;
    /// let t = SpectralTarget::from_sky("preetham:T=3", &a, &[450.0, 550.0], 10)?;
    /// assert_eq!(t.directions.len(), 400);
    /// let e = spectral_errors(&t, &a, Measure::Absolute)?;
    /// assert!(e.error.abs() < 1e-12 && e.rmse_mw.abs() < 1e-12);
    /// let cie = Model::parse("cie:type=12,Lz=5000")?.sky(sun)?;
    /// assert!(SpectralTarget::from_sky("cie", &cie, &[550.0], 10).is_err()); // no spectra
    /// # Ok::<(), skylum::Error>(())
    /// ```
    pub fn from_sky(
        name: impl Into<String>,
        sky: &Sky,
        nms: &[f64],
        bands: usize,
    ) -> Result<Self, Error> {
        if bands == 0 {
            return Err(Error::out_of_range(
                "grid bands",
                0.0,
                crate::error::Range::at_least(1.0, ""),
            ));
        }
        check_size(4 * bands * bands, nms.len())?;
        let (dirs, w) = equal_area_grid(bands, sky.sun().azimuth());
        let weights = vec![w; dirs.len()];
        Self::from_sky_at(name, sky, nms, &dirs, &weights)
    }

    /// A model sky in the given directions with the given weights (sr); directions of weight
    /// not finite and positive, or whose spectrum is not positive at every wavelength, are left
    /// out. An error when the model has no spectra or `nms` leaves its range, or the lengths
    /// differ.
    pub fn from_sky_at(
        name: impl Into<String>,
        sky: &Sky,
        nms: &[f64],
        directions: &[SkyDirection],
        weights: &[f64],
    ) -> Result<Self, Error> {
        check_wavelengths(nms)?;
        check_model(sky, nms)?;
        check_size(directions.len(), nms.len())?;
        if directions.len() != weights.len() {
            return Err(Error::Invalid {
                parameter: "weights".into(),
                value: format!("{} weights", weights.len()),
                expected: format!("one per direction ({})", directions.len()),
            });
        }
        let spectra = spectra_of(sky, directions, nms)?;
        let zenith = sky.spectral_radiance(&SkyDirection::ZENITH, nms)?;
        let mut t = SpectralTarget {
            name: name.into(),
            sun: sky.sun(),
            wavelengths: nms.to_vec(),
            directions: Vec::with_capacity(directions.len()),
            weights: Vec::with_capacity(directions.len()),
            spectra: Vec::with_capacity(directions.len()),
            zenith: positive(&zenith).then_some(zenith),
            excluded: 0,
        };
        for ((d, &w), v) in directions.iter().zip(weights).zip(spectra) {
            if w.is_finite() && w > 0.0 && positive(&v) {
                t.directions.push(*d);
                t.weights.push(w);
                t.spectra.push(v);
            } else {
                t.excluded += 1;
            }
        }
        Ok(t)
    }
}

/// The errors in one band.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BandError {
    /// The wavelength, nm.
    pub nm: f64,
    /// `E_k`, the log-RMS error (module documentation); infinite when a model value is not
    /// finite and positive.
    pub error: f64,
    /// The scale `k_k` on the model (1 unless [`Measure::Relative`]).
    pub scale: f64,
    /// Bruneton's RMSE in this band, mW m^-2 sr^-1 nm^-1 (module documentation).
    pub rmse_mw: f64,
}

/// A model's spectral errors against a target (module documentation).
#[derive(Debug, Clone, PartialEq)]
pub struct SpectralErrors {
    /// The measure of the log-RMS errors.
    pub measure: Measure,
    /// Per band, in the order of the target's wavelengths.
    pub bands: Vec<BandError>,
    /// `E` over all bands; infinite when a model value is not finite and positive.
    pub error: f64,
    /// The common scale `k` on the model of `E` (1 unless [`Measure::Relative`]).
    pub scale: f64,
    /// Bruneton's RMSE over all bands, mW m^-2 sr^-1 nm^-1.
    pub rmse_mw: f64,
    /// Directions compared.
    pub directions: usize,
    /// Directions the target left out ([`SpectralTarget::excluded`]).
    pub excluded: usize,
    /// Model values (direction and band, the model's zenith included for
    /// [`Measure::Zenith`]) that were not finite and positive.
    pub non_positive: usize,
}

/// The errors of `sky` against `target` (module documentation) by `measure`, at the target's
/// wavelengths. An error (before any work) when the model has no spectra or the wavelengths
/// leave its range ([`check_model`]), when the sky's sun is not the target's, or when
/// [`Measure::Zenith`] is asked of a target without a zenith spectrum.
///
/// ```
/// use skylum::{angles::Sun, fit::Measure, models::Model};
/// use skylum::spectral_error::{spectral_errors, SpectralTarget};
/// let sun = Sun::from_degrees(40.0, 0.0)?;
/// let a = Model::parse("preetham:T=3")?.sky(sun)?;
/// let b = Model::parse("preetham:T=5")?.sky(sun)?;
/// let t = SpectralTarget::from_sky("a", &a, &[450.0, 550.0, 650.0], 12)?;
/// let e = spectral_errors(&t, &b, Measure::Relative)?;
/// assert_eq!(e.bands.len(), 3);
/// assert!(e.error > 0.0 && e.rmse_mw > 0.0);
/// // The all-band relative error has one scale: never below the RMS of the per-band ones.
/// let mean2 = e.bands.iter().map(|b| b.error * b.error).sum::<f64>() / 3.0;
/// assert!(e.error >= mean2.sqrt() - 1e-12);
/// # Ok::<(), skylum::Error>(())
/// ```
pub fn spectral_errors(
    target: &SpectralTarget,
    sky: &Sky,
    measure: Measure,
) -> Result<SpectralErrors, Error> {
    let nms = &target.wavelengths;
    check_wavelengths(nms)?;
    check_model(sky, nms)?;
    let (ts, ss) = (target.sun, sky.sun());
    if (ts.zenith() - ss.zenith()).abs() > 1e-9
        || crate::angles::angle_between(ts.zenith(), ts.azimuth(), ss.zenith(), ss.azimuth()) > 1e-9
    {
        return Err(Error::Invalid {
            parameter: format!("sun of model {}", sky.name()),
            value: format!(
                "zenith {} deg, azimuth {} deg",
                deg(ss.zenith()),
                deg(ss.azimuth())
            ),
            expected: format!(
                "the sun of the target {}: zenith {} deg, azimuth {} deg",
                target.name,
                deg(ts.zenith()),
                deg(ts.azimuth())
            ),
        });
    }
    let target_zenith = match measure {
        Measure::Zenith => Some(target.zenith.as_ref().ok_or_else(|| Error::Invalid {
            parameter: "error".into(),
            value: "zenith".into(),
            expected: format!(
                "relative or absolute: the target {} has no usable sample within {} deg of the \
                 zenith",
                target.name, ZENITH_TOLERANCE_DEG
            ),
        })?),
        _ => None,
    };
    let model = spectra_of(sky, &target.directions, nms)?;
    let n_bands = nms.len();
    let ok = |v: f64| v.is_finite() && v > 0.0;
    let mut non_positive = model.iter().flatten().filter(|v| !ok(**v)).count();
    let model_zenith = match measure {
        Measure::Zenith => {
            let z = sky.spectral_radiance(&SkyDirection::ZENITH, nms)?;
            non_positive += z.iter().filter(|v| !ok(**v)).count();
            Some(z)
        }
        _ => None,
    };
    // r_ik of the module documentation, band-major; a non-positive model value gives a
    // non-finite r (log of a non-positive or infinite ratio), which `log_rms` turns into an
    // infinite error.
    let log_ratio = |i: usize, k: usize| -> f64 {
        let (l, m) = (target.spectra[i][k], model[i][k]);
        if !ok(m) {
            return f64::NAN;
        }
        match (target_zenith, &model_zenith) {
            (Some(lz), Some(mz)) if ok(mz[k]) => ((l / lz[k]) / (m / mz[k])).ln(),
            (Some(_), _) => f64::NAN,
            _ => (l / m).ln(),
        }
    };
    let free = measure == Measure::Relative;
    let n_dirs = target.directions.len();
    let mut all = Vec::with_capacity(n_dirs * n_bands);
    let mut bands = Vec::with_capacity(n_bands);
    let mut sq_all = 0.0;
    for (k, &nm) in nms.iter().enumerate() {
        let pairs: Vec<(f64, f64)> = (0..n_dirs)
            .map(|i| (log_ratio(i, k), target.weights[i]))
            .collect();
        let (error, scale) = log_rms(&pairs, free);
        all.extend_from_slice(&pairs);
        let sq: f64 = (0..n_dirs)
            .map(|i| (model[i][k] - target.spectra[i][k]).powi(2))
            .sum();
        sq_all += sq;
        bands.push(BandError {
            nm,
            error,
            scale,
            rmse_mw: rmse_mw(sq, n_dirs),
        });
    }
    let (error, scale) = log_rms(&all, free);
    Ok(SpectralErrors {
        measure,
        bands,
        error,
        scale,
        rmse_mw: rmse_mw(sq_all, n_dirs * n_bands),
        directions: n_dirs,
        excluded: target.excluded,
        non_positive,
    })
}

/// `sqrt(sum / count)` in mW m^-2 sr^-1 nm^-1 from a sum of squares in (W m^-2 sr^-1 nm^-1)^2;
/// infinite when a model value was not finite (its square is then not finite either), or
/// without a value.
fn rmse_mw(sum_sq: f64, count: usize) -> f64 {
    if count == 0 || !sum_sq.is_finite() {
        return f64::INFINITY;
    }
    MW_PER_W * (sum_sq / count as f64).sqrt()
}

#[cfg(test)]
mod tests;
