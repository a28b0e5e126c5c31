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
    /// Kider data: azimuth offset in degrees (azimuth = offset -/+ file azimuth); `auto` fits it
    /// per capture jointly with the 16 CIE skies over every sample (printed with its statistical
    /// uncertainty); `day` fits one offset to all the captures of each day of a folder of
    /// captures; `peak` puts the circumsolar peak at the sun's azimuth (the old estimate).
    #[arg(
        long = "kider-azimuth-offset",
        value_name = "DEG|auto|day|peak",
        default_value = "auto",
        allow_negative_numbers = true
    )]
    pub kider_offset: String,
    /// Kider data: sample indices (from the file names) to flag bad, besides sample 0 of every
    /// capture (north, near the horizon, systematically wrong), which is left out by default;
    /// `none` keeps every sample, sample 0 included.
    #[arg(long = "bad", value_name = "INDEX,...|none", value_delimiter = ',')]
    pub bad: Vec<String>,
}

impl MeasuredArgs {
    /// `--bad`: the indices given, and whether `none` keeps the known defects.
    pub fn bad_samples(&self) -> Result<(Vec<usize>, bool), CliError> {
        if self.bad.iter().any(|b| b.eq_ignore_ascii_case("none")) {
            if self.bad.len() > 1 {
                return Err(CliError::input(format!(
                    "--bad {}: none keeps every sample; give it alone",
                    self.bad.join(",")
                )));
            }
            return Ok((Vec::new(), true));
        }
        let mut out = Vec::new();
        for b in &self.bad {
            out.push(b.trim().parse::<usize>().map_err(|_| {
                CliError::input(format!(
                    "--bad {b}: expected sample indices (integers >= 0, comma-separated) or none"
                ))
            })?);
        }
        Ok((out, false))
    }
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
    let (bad, keep_known_defects) = m.bad_samples()?;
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
    } else if m.kider_offset.eq_ignore_ascii_case("peak") {
        AzimuthOffset::Peak
    } else if m.kider_offset.eq_ignore_ascii_case("day") {
        // Each capture is read in the file frame; the day's offset is fitted afterwards.
        AzimuthOffset::Fixed(0.0)
    } else {
        match m.kider_offset.parse::<f64>() {
            Ok(v) if v.is_finite() => AzimuthOffset::Fixed(v),
            _ => {
                return Err(CliError::input(format!(
                    "--kider-azimuth-offset {}: expected degrees, auto, day or peak",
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
        bad,
        keep_known_defects,
        sun: given,
        algorithm: place.algorithm()?,
    })
}

/// Whether the scan at `path` carries its own sun: a Kider capture (its name is its local time)
/// or a CSV whose comments give the sun or place and time.
fn carries_sun(path: &Path, place: &PlaceTimeArgs) -> Result<bool, CliError> {
    if path.is_dir() {
        let name = path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        return Ok(skylum::measured::kider::capture_time(
            &name,
            skylum::measured::kider::EDT_OFFSET_S,
        )
        .is_some());
    }
    let opts = LoadOptions {
        algorithm: place.algorithm()?,
        ..LoadOptions::default()
    };
    Ok(skylum_render::measured_io::load(path, &opts)
        .map(|s| s.sun.is_some())
        .unwrap_or(false))
}

/// Refuses a sun given on the command line for a scan that carries its own (its time, or its
/// sun, in the file), unless `override_sun`; then a warning says what was replaced.
pub fn check_sun_conflict(
    path: &str,
    given: Option<Sun>,
    place: &PlaceTimeArgs,
    override_sun: bool,
) -> Result<(), CliError> {
    let Some(g) = given else {
        return Ok(());
    };
    if !carries_sun(Path::new(path), place)? {
        return Ok(());
    }
    let own = skylum_render::measured_io::load(
        Path::new(path),
        &LoadOptions {
            kider_azimuth: KiderAzimuth {
                counter_clockwise: true,
                offset: AzimuthOffset::Fixed(0.0),
            },
            algorithm: place.algorithm()?,
            ..LoadOptions::default()
        },
    )
    .ok()
    .and_then(|s| s.sun);
    let own_text = own
        .map(|s| {
            format!(
                "zenith {:.2} deg, azimuth {:.2} deg",
                s.zenith().to_degrees(),
                s.azimuth().to_degrees()
            )
        })
        .unwrap_or_else(|| "its own".into());
    let given_text = format!(
        "zenith {:.2} deg, azimuth {:.2} deg",
        g.zenith().to_degrees(),
        g.azimuth().to_degrees()
    );
    if !override_sun {
        return Err(CliError::input(format!(
            "{path}: the scan carries its own sun ({own_text}, from its time or its file); \
             the sun given on the command line ({given_text}) would replace it and turn the scan: \
             leave out --sun-zenith/--sun-azimuth/--lat/--lon/--time, or add --override-sun"
        )));
    }
    crate::say!(
        "warning: {path}: the scan's own sun ({own_text}) is overridden by the command line's ({given_text})"
    );
    Ok(())
}

/// Every scan under `path` (a scan, or a folder of Kider captures), with the day offset of
/// `--kider-azimuth-offset day` applied: one offset fitted to all the captures of each day.
pub fn load_all(
    path: &str,
    m: &MeasuredArgs,
    given: Option<Sun>,
    place: &PlaceTimeArgs,
) -> Result<Vec<MeasuredSky>, CliError> {
    let opts = options(m, given, place)?;
    let mut skies =
        skylum_render::measured_io::load_all(Path::new(path), &opts).map_err(CliError::input)?;
    if m.kider_offset.eq_ignore_ascii_case("day") {
        apply_day_offsets(&mut skies, m)?;
    }
    Ok(skies)
}

/// Groups captures by their date and turns each group by one fitted offset.
fn apply_day_offsets(skies: &mut [MeasuredSky], m: &MeasuredArgs) -> Result<(), CliError> {
    let day_of = |s: &MeasuredSky| s.time.map(|t| t.date_naive());
    let mut days: Vec<chrono::NaiveDate> = skies.iter().filter_map(day_of).collect();
    days.sort();
    days.dedup();
    if skies.iter().any(|s| day_of(s).is_none()) {
        return Err(CliError::input(
            "--kider-azimuth-offset day: every scan needs its time (a Kider capture name)",
        ));
    }
    let sign = if m.kider_azimuth.eq_ignore_ascii_case("cw") {
        "+"
    } else {
        "-"
    };
    for day in days {
        let idx: Vec<usize> = (0..skies.len())
            .filter(|&i| day_of(&skies[i]) == Some(day))
            .collect();
        let group: Vec<MeasuredSky> = idx.iter().map(|&i| skies[i].clone()).collect();
        let est = skylum::capture::estimate_day_offset(&group).ok_or_else(|| {
            CliError::input(format!(
                "--kider-azimuth-offset day: no offset could be fitted for {day}"
            ))
        })?;
        for &i in &idx {
            let mut s = skies[i].clone().rotated(est.offset_deg.to_radians());
            s.notes.retain(|n| !n.starts_with("azimuth = "));
            s.notes.push(format!(
                "azimuth offset of the day {day} ({} capture{}) fitted jointly with the CIE skies: azimuth = {:.2} deg {sign} file azimuth (+- {:.2} deg statistical; error {:.4})",
                idx.len(),
                if idx.len() == 1 { "" } else { "s" },
                est.offset_deg,
                est.sigma_deg,
                est.error
            ));
            skies[i] = s;
        }
    }
    Ok(())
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
    let p = Path::new(path);
    if p.is_dir() && !skylum_render::measured_io::is_capture(p) {
        let n = std::fs::read_dir(p)
            .map(|r| {
                r.flatten()
                    .filter(|e| skylum_render::measured_io::is_capture(&e.path()))
                    .count()
            })
            .unwrap_or(0);
        return Err(CliError::input(if n > 0 {
            format!("{path}: a folder of {n} Kider captures, not one scan: give one capture folder inside it (or a CSV file)")
        } else {
            format!("{path}: a folder without Kider files (*.asd.rad.txt): give a capture folder or a CSV file")
        }));
    }
    if m.kider_offset.eq_ignore_ascii_case("day") {
        return Err(CliError::input(
            "--kider-azimuth-offset day needs a folder of the captures of one day; for one scan use auto",
        ));
    }
    if !Path::new(path).is_dir() && !m.bad_samples()?.0.is_empty() {
        return Err(CliError::input(
            "--bad applies to Kider capture directories; in a CSV, flag samples with a bad column",
        ));
    }
    skylum_render::measured_io::load(Path::new(path), &opts).map_err(CliError::input)
}
