//! `--spectral 450,550,650` or `--spectral 380..780:10`: wavelengths for spectral radiance
//! columns, and the spectral radiance of the models that have spectra.

use crate::cli_error::CliError;
use skylum::angles::SkyDirection;
use skylum::models::Sky;

/// Parses a wavelength list (nm) of `--spectral` ([`skylum_render::options::wavelengths`]).
pub fn parse(text: &str) -> Result<Vec<f64>, CliError> {
    Ok(skylum_render::options::wavelengths("--spectral", text)?)
}

/// The column name of a wavelength: `L_450`, `L_452.5`.
pub fn column(nm: f64) -> String {
    format!("L_{nm}")
}

/// Checks that a model (by its name, before any work) has spectra at these wavelengths
/// ([`skylum::models::ModelInfo::spectra`]); an error naming the model otherwise.
pub fn check(name: &str, nms: &[f64]) -> Result<(), CliError> {
    let info = skylum::models::catalogue()
        .iter()
        .find(|m| m.name == name)
        .ok_or_else(|| CliError::input(format!("--spectral: unknown model '{name}'")))?;
    let Some(spectra) = info.spectra else {
        return Err(CliError::input(format!(
            "--spectral: model '{name}' has no spectra (these have: {})",
            skylum::models::spectral_model_names()
        )));
    };
    if let Some(nm) = spectra.first_outside(nms) {
        return Err(CliError::input(format!(
            "--spectral: {nm} nm is outside the {}..{} nm of model '{name}'",
            spectra.first_nm, spectra.last_nm
        )));
    }
    Ok(())
}

/// Spectral radiance (W m^-2 sr^-1 nm^-1) at each wavelength in one direction ([`check`]ed
/// first), by [`Sky::spectral_radiance`]; `NaN` where the sky has no absolute luminance.
pub fn values(sky: &Sky, dir: &SkyDirection, nms: &[f64]) -> Vec<f64> {
    sky.spectral_radiance(dir, nms)
        .unwrap_or_else(|_| vec![f64::NAN; nms.len()])
}
