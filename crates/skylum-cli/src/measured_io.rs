//! Loading measured sky scans: a CSV file, or a Kider et al. 2014 capture directory.
//!
//! The options become [`LoadOptions`]; `skylum_render::measured_io` opens the file, or walks the
//! directory, and every problem becomes one exit-2 message.

use crate::cli_error::CliError;
use crate::sun_args::PlaceTimeArgs;
use clap::Args;
use skylum::angles::Sun;
use skylum::measured::kider::{AzimuthOffset, KiderAzimuth};
use skylum::measured::MeasuredSky;
use skylum_render::measured_io::LoadOptions;
use std::path::Path;

/// Options for reading a measured scan.
#[derive(Args, Debug, Clone)]
pub struct MeasuredArgs {
    /// Kider data: the file azimuth runs ccw (counter-clockwise, the published data) or cw.
    #[arg(long = "kider-azimuth", value_name = "ccw|cw", default_value = "ccw")]
    pub kider_azimuth: String,
    /// Kider data: azimuth offset in degrees (azimuth = offset -/+ file azimuth), or `auto` to
    /// put the circumsolar peak at the sun's azimuth from place and time.
    #[arg(
        long = "kider-azimuth-offset",
        value_name = "DEG|auto",
        default_value = "auto",
        allow_negative_numbers = true
    )]
    pub kider_offset: String,
    /// Kider data: sample indices (from the file names) to flag bad, e.g. 0.
    #[arg(long = "bad", value_name = "INDEX,...", value_delimiter = ',')]
    pub bad: Vec<usize>,
}

/// Whether `text` names something on disk.
pub fn exists(text: &str) -> bool {
    Path::new(text).exists()
}

/// The reading options of `m`, `given` (if any) replacing the scan's own sun position, `place`
/// giving the algorithm.
pub fn options(
    m: &MeasuredArgs,
    given: Option<Sun>,
    place: &PlaceTimeArgs,
) -> Result<LoadOptions, CliError> {
    let counter_clockwise = match m.kider_azimuth.to_ascii_lowercase().as_str() {
        "ccw" => true,
        "cw" => false,
        other => {
            return Err(CliError::input(format!(
                "--kider-azimuth {other}: expected ccw or cw"
            )))
        }
    };
    let offset = if m.kider_offset.eq_ignore_ascii_case("auto") {
        AzimuthOffset::Auto
    } else {
        match m.kider_offset.parse::<f64>() {
            Ok(v) if v.is_finite() => AzimuthOffset::Fixed(v),
            _ => {
                return Err(CliError::input(format!(
                    "--kider-azimuth-offset {}: expected degrees or auto",
                    m.kider_offset
                )))
            }
        }
    };
    Ok(LoadOptions {
        kider_azimuth: KiderAzimuth {
            counter_clockwise,
            offset,
        },
        bad: m.bad.clone(),
        sun: given,
        algorithm: place.algorithm()?,
    })
}

/// Reads a measured scan from `path` (a CSV file or a Kider capture directory). `given` (if any)
/// replaces the scan's own sun position; `place` gives the algorithm.
pub fn load(
    path: &str,
    m: &MeasuredArgs,
    given: Option<Sun>,
    place: &PlaceTimeArgs,
) -> Result<MeasuredSky, CliError> {
    let opts = options(m, given, place)?;
    if !Path::new(path).is_dir() && !m.bad.is_empty() {
        return Err(CliError::input(
            "--bad applies to Kider capture directories; in a CSV, flag samples with a bad column",
        ));
    }
    skylum_render::measured_io::load(Path::new(path), &opts).map_err(CliError::input)
}
