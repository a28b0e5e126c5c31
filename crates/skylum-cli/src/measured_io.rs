//! Loading measured sky scans: a CSV file, or a Kider et al. 2014 capture directory.
//!
//! The library parses text; this module opens the file, or walks the directory and reads every
//! `.asd.rad.txt` file in it, and turns every problem into one exit-2 message.

use crate::cli_error::CliError;
use crate::sun_args::PlaceTimeArgs;
use clap::Args;
use skylum::angles::Sun;
use skylum::measured::csv::CsvOptions;
use skylum::measured::kider::{AzimuthOffset, KiderAzimuth, KiderOptions};
use skylum::measured::MeasuredSky;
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

/// Reads a measured scan from `path` (a CSV file or a Kider capture directory). `given` (if any)
/// replaces the scan's own sun position; `place` gives the algorithm.
pub fn load(
    path: &str,
    m: &MeasuredArgs,
    given: Option<Sun>,
    place: &PlaceTimeArgs,
) -> Result<MeasuredSky, CliError> {
    let p = Path::new(path);
    if p.is_dir() {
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
        let mut opts = KiderOptions {
            azimuth: KiderAzimuth {
                counter_clockwise,
                offset,
            },
            bad_samples: m.bad.clone(),
            sun: given.map(|s| (s.zenith().to_degrees(), s.azimuth().to_degrees())),
            ..KiderOptions::default()
        };
        opts.algorithm = place.algorithm()?;
        let mut files = Vec::new();
        let entries = std::fs::read_dir(p)
            .map_err(|e| CliError::input(format!("{path}: cannot read the directory: {e}")))?;
        for entry in entries {
            let entry = entry.map_err(|e| CliError::input(format!("{path}: {e}")))?;
            let name = entry.file_name().to_string_lossy().into_owned();
            if !name.ends_with(".asd.rad.txt") {
                continue;
            }
            let text = std::fs::read_to_string(entry.path()).map_err(|e| {
                CliError::input(format!("{}: cannot read: {e}", entry.path().display()))
            })?;
            files.push((name, text));
        }
        let capture = p
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_else(|| path.to_string());
        return skylum::measured::kider::parse_capture(&capture, &files, &opts)
            .map_err(|e| CliError::input(e.to_string()));
    }
    if !m.bad.is_empty() {
        return Err(CliError::input(
            "--bad applies to Kider capture directories; in a CSV, flag samples with a bad column",
        ));
    }
    let text = std::fs::read_to_string(p)
        .map_err(|e| CliError::input(format!("{path}: cannot open: {e}")))?;
    let opts = CsvOptions {
        sun: given.map(|s| (s.zenith().to_degrees(), s.azimuth().to_degrees())),
        algorithm: place.algorithm()?,
        ..CsvOptions::default()
    };
    skylum::measured::csv::parse(path, &text, &opts).map_err(|e| CliError::input(e.to_string()))
}
