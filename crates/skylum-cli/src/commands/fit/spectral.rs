//! `fit --spectral`: each best fit held against the target's spectra (`skylum::spectral_error`).

use super::{Args, Fitter, TargetInfo, ALL};
use crate::cli_error::CliError;
use skylum::angles::Sun;
use skylum::fit::Fit;

/// `--spectral`: the wavelengths, checked before any work: parsed, increasing, inside the data
/// of every model fitted that has spectra; with one model, that it has spectra. `None` without
/// the option.
pub(super) fn spectral_grid(args: &Args, fitters: &[Fitter]) -> Result<Option<Vec<f64>>, CliError> {
    let Some(text) = &args.spectral else {
        return Ok(None);
    };
    let nms = crate::spectral_args::parse(text)?;
    skylum::spectral_error::check_wavelengths(&nms)
        .map_err(|e| CliError::input(format!("--spectral {text}: {e}")))?;
    for f in fitters {
        if f.base.info().spectra.is_some() || args.model != ALL {
            crate::spectral_args::check(f.name, &nms).map_err(|e| {
                CliError::input(format!("--model {} with --spectral {text}: {e}", f.name))
            })?;
        }
    }
    Ok(Some(nms))
}

/// The spectral target of a fit target at `nms`: a capture's measured spectra, or a model
/// target's on its grid (which needs spectra); checked before any fit.
pub(super) fn spectral_target(
    args: &Args,
    info: &TargetInfo,
    nms: &[f64],
) -> Result<skylum::spectral_error::SpectralTarget, CliError> {
    use skylum::spectral_error::SpectralTarget;
    let text = args.spectral.as_deref().unwrap_or("");
    match (&info.measured, &info.sky) {
        (Some(m), _) => SpectralTarget::from_measured(m, nms)
            .map_err(|e| CliError::input(format!("--spectral {text}: {}: {e}", info.target.name))),
        (None, Some(sky)) => {
            crate::spectral_args::check(sky.name(), nms).map_err(|e| {
                CliError::input(format!("--to {} with --spectral {text}: {e}", args.to))
            })?;
            SpectralTarget::from_sky(info.target.name.clone(), sky, nms, args.grid).map_err(|e| {
                CliError::input(format!("--spectral {text}: {}: {e}", info.target.name))
            })
        }
        (None, None) => Err(CliError::input("--spectral: a target without spectra")),
    }
}

/// The spectral errors of a fit's best sky against the target's spectra, by the fit's own
/// measure; `None` for a model without spectra.
pub(super) fn spectral_of(
    st: &skylum::spectral_error::SpectralTarget,
    f: &Fit,
    sun: Sun,
) -> Option<Result<skylum::spectral_error::SpectralErrors, String>> {
    f.best.model.info().spectra?;
    Some(
        skylum::fit::fitted_sky(&f.best.model, sun)
            .and_then(|sky| skylum::spectral_error::spectral_errors(st, &sky, f.measure))
            .map_err(|e| e.to_string()),
    )
}

/// The spectral errors in words, for the text output.
pub(super) fn spectral_text(e: &Result<skylum::spectral_error::SpectralErrors, String>) -> String {
    match e {
        Ok(e) => {
            let (lo, hi) = e.bands.iter().fold((f64::INFINITY, 0f64), |(a, b), x| {
                (a.min(x.error), b.max(x.error))
            });
            format!(
                "spectral {:.6} (bands {lo:.4}..{hi:.4}), RMSE {:.2} mW m^-2 sr^-1 nm^-1",
                e.error, e.rmse_mw
            )
        }
        Err(why) => format!("spectral: not compared: {why}"),
    }
}

pub(super) fn spectral_value(
    e: &Result<skylum::spectral_error::SpectralErrors, String>,
) -> serde_json::Value {
    match e {
        Ok(e) => skylum_render::json::spectral_errors_json(e),
        Err(why) => serde_json::json!({ "none": why }),
    }
}
