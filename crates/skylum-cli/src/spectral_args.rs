//! `--spectral 450,550,650` or `--spectral 380..780:10`: wavelengths for spectral radiance
//! columns, and the spectral radiance of the models that have spectra.

use crate::cli_error::CliError;
use skylum::angles::SkyDirection;
use skylum::models::physical::atmosphere::{BANDS, N_BANDS};
use skylum::models::Sky;
use skylum::spectrum::{sky_spectral_radiance, Band};

/// Parses a wavelength list (nm): comma-separated values, or `FROM..TO:STEP`.
pub fn parse(text: &str) -> Result<Vec<f64>, CliError> {
    let bad = |why: &str| {
        CliError::input(format!(
            "--spectral {text}: {why}; give wavelengths in nm as 450,550,650 or 380..780:10"
        ))
    };
    let num = |s: &str| -> Result<f64, CliError> {
        s.trim()
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite() && *v > 0.0)
            .ok_or_else(|| bad(&format!("'{s}' is not a positive number")))
    };
    let out = if let Some((range, step)) = text.split_once(':') {
        let (a, b) = range
            .split_once("..")
            .ok_or_else(|| bad("a range is FROM..TO:STEP"))?;
        let (a, b, s) = (num(a)?, num(b)?, num(step)?);
        if b < a {
            return Err(bad("TO is below FROM"));
        }
        let n = ((b - a) / s + 1e-9).floor() as usize;
        if n > 10_000 {
            return Err(bad("more than 10000 wavelengths"));
        }
        (0..=n).map(|i| a + i as f64 * s).collect()
    } else {
        text.split(',').map(num).collect::<Result<Vec<_>, _>>()?
    };
    if out.is_empty() {
        return Err(bad("no wavelength"));
    }
    Ok(out)
}

/// The column name of a wavelength: `L_450`, `L_452.5`.
pub fn column(nm: f64) -> String {
    format!("L_{nm}")
}

/// Checks that a model (by its name, before any work) has spectra at these wavelengths; an
/// error naming the model otherwise.
pub fn check(name: &str, nms: &[f64]) -> Result<(), CliError> {
    let (lo, hi) = match name {
        "physical" => (BANDS[0].0, BANDS[N_BANDS - 1].0),
        "preetham" | "preetham-cie" => Band::Full.range_nm(),
        other => {
            return Err(CliError::input(format!(
                "--spectral: model '{other}' has no spectra (physical has them, preetham through \
                 the CIE daylight basis)"
            )))
        }
    };
    if let Some(nm) = nms.iter().find(|&&v| v < lo || v > hi) {
        return Err(CliError::input(format!(
            "--spectral: {nm} nm is outside the {lo}..{hi} nm of model '{name}'"
        )));
    }
    Ok(())
}

/// Spectral radiance (W m^-2 sr^-1 nm^-1) at each wavelength in one direction ([`check`]ed
/// first): the physical sky's bands linearly interpolated between their centres; Preetham's
/// spectrum through the daylight basis.
pub fn values(sky: &Sky, dir: &SkyDirection, nms: &[f64]) -> Vec<f64> {
    match sky {
        Sky::Physical(s) => {
            let l = s.spectral_radiance(dir);
            nms.iter()
                .map(|&nm| {
                    let f = ((nm - BANDS[0].0) / 10.0).clamp(0.0, (N_BANDS - 1) as f64);
                    let i = (f.floor() as usize).min(N_BANDS - 2);
                    let t = f - i as f64;
                    l[i] + t * (l[i + 1] - l[i])
                })
                .collect()
        }
        _ => match sky_spectral_radiance(sky, dir, skylum::colour::White::D65, Band::Full) {
            Some(s) => nms.iter().map(|&nm| s.at(nm)).collect(),
            None => vec![f64::NAN; nms.len()],
        },
    }
}
