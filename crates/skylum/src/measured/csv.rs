//! A plain CSV sky scan, as any luminance-meter user can write one.
//!
//! ```text
//! # latitude: 42.443449
//! # longitude: -76.481962
//! # time: 2013-05-27T12:00:00-04:00
//! altitude_deg,azimuth_deg,luminance,x,y
//! 90,0,3840,0.29,0.30
//! 12.1,143,9100,0.31,0.32
//! ```
//!
//! - The header (the first line that is not a comment) names `altitude_deg` or `zenith_deg` (not
//!   both), `azimuth_deg` (degrees clockwise from north) and `luminance` (cd/m^2), in any order;
//!   optionally `x` and `y` (CIE 1931 chromaticity, both or neither) and `bad` (`1`, `true`, `yes`
//!   or `bad` flag the sample; empty, `0`, `false`, `no` do not). Other columns are ignored.
//! - Comment lines start with `#`. Those of the form `# key: value` with a key of
//!   `latitude` (deg north), `longitude` (deg **east**), `elevation` (m), `time` (RFC 3339, with
//!   its UTC offset), `sun_zenith` and `sun_azimuth` (deg) give the place, the time and the sun;
//!   other comments are free text.
//! - The sun comes from, in this order: [`CsvOptions::sun`]; the place and time of the options
//!   (each completed from the file's comments); the file's `sun_zenith` (and `sun_azimuth`,
//!   default 0); the file's place and time. A file giving both a sun position and a time is
//!   refused as ambiguous, and so is a time without a place.
//!
//! - A UTF-8 byte-order mark at the start is skipped; blank and whitespace-only lines, and comment
//!   lines (also a last one without a newline), are not data.
//!
//! Every bad line is reported (a bad number, a NaN, negative or implausible luminance, a direction
//! below the horizon, a duplicate direction), each with the file and line. Implausible is above
//! [`MAX_PLAUSIBLE_LUMINANCE`]: brighter than the solar disc.

use super::{MeasuredSample, MeasuredSky, Problem, ReadError, Site};
use crate::angles::{SkyDirection, Sun};
use crate::error::spec_number;
use crate::sun::{solar_position, SpaConditions, SunAlgorithm};
use chrono::{DateTime, FixedOffset};

/// The largest luminance a sample may have, cd/m^2: ten times the solar disc's, about 1.6e9
/// cd/m^2 at the zenith (Wyszecki & Stiles, *Color Science*, 2nd ed., table 1(1.2.3)); above it
/// the number is a unit or typing error.
pub const MAX_PLAUSIBLE_LUMINANCE: f64 = 1.6e10;

/// What the caller knows beyond the file (each overrides the file's comments).
#[derive(Debug, Clone, Default)]
pub struct CsvOptions {
    /// The sun, `(zenith_deg, azimuth_deg)`, overriding everything else.
    pub sun: Option<(f64, f64)>,
    /// Latitude, deg north.
    pub latitude_deg: Option<f64>,
    /// Longitude, deg east.
    pub longitude_deg: Option<f64>,
    /// Time of the scan.
    pub time: Option<DateTime<FixedOffset>>,
    /// Sun position algorithm for place and time.
    pub algorithm: SunAlgorithm,
    /// SPA conditions (the file's `elevation` replaces the height).
    pub spa: SpaConditions,
}

#[derive(Default)]
struct Comments {
    latitude: Option<(usize, f64)>,
    longitude: Option<(usize, f64)>,
    elevation: Option<(usize, f64)>,
    time: Option<(usize, DateTime<FixedOffset>)>,
    sun_zenith: Option<(usize, f64)>,
    sun_azimuth: Option<(usize, f64)>,
}

/// Parses a CSV scan. `source` names the input in messages.
///
/// ```
/// use skylum::measured::csv::{parse, CsvOptions};
/// let text = "# sun_zenith: 30\n# sun_azimuth: 180\nzenith_deg,azimuth_deg,luminance\n0,0,5000\n60,180,9000\n";
/// let sky = parse("scan.csv", text, &CsvOptions::default()).unwrap();
/// assert_eq!(sky.samples.len(), 2);
/// assert!((sky.sun.unwrap().zenith().to_degrees() - 30.0).abs() < 1e-12);
/// let bad = parse("scan.csv", "zenith_deg,azimuth_deg,luminance\n0,0,-1\n95,0,1\n", &CsvOptions::default());
/// let e = bad.unwrap_err().to_string();
/// assert!(e.contains("scan.csv:2") && e.contains("scan.csv:3"), "{e}");
/// ```
pub fn parse(source: &str, contents: &str, opts: &CsvOptions) -> Result<MeasuredSky, ReadError> {
    let mut problems = Vec::new();
    let mut comments = Comments::default();
    let mut header: Option<(usize, Vec<String>)> = None;
    let mut rows: Vec<(usize, Vec<&str>)> = Vec::new();
    let contents = contents.strip_prefix('\u{feff}').unwrap_or(contents);
    for (i, raw) in contents.lines().enumerate() {
        let line = i + 1;
        let text = raw.trim();
        if text.is_empty() {
            continue;
        }
        if let Some(c) = text.strip_prefix('#') {
            read_comment(source, line, c, &mut comments, &mut problems);
            continue;
        }
        let fields: Vec<&str> = text.split(',').map(str::trim).collect();
        if header.is_none() {
            header = Some((
                line,
                fields.iter().map(|f| f.to_ascii_lowercase()).collect(),
            ));
        } else {
            rows.push((line, fields));
        }
    }
    let Some((hline, cols)) = header else {
        return Err(ReadError::one(Problem::file(
            source,
            "no header line: expected columns altitude_deg (or zenith_deg), azimuth_deg, luminance",
        )));
    };
    let col = |name: &str| cols.iter().position(|c| c == name);
    let alt = col("altitude_deg");
    let zen = col("zenith_deg");
    let az = col("azimuth_deg");
    let lum = col("luminance");
    let (xc, yc) = (col("x"), col("y"));
    let badc = col("bad");
    let found = cols.join(",");
    if alt.is_some() && zen.is_some() {
        problems.push(Problem::at(
            source,
            hline,
            "the header names both altitude_deg and zenith_deg: give one",
        ));
    }
    let mut missing = Vec::new();
    if alt.is_none() && zen.is_none() {
        missing.push("altitude_deg (or zenith_deg)");
    }
    if az.is_none() {
        missing.push("azimuth_deg");
    }
    if lum.is_none() {
        missing.push("luminance");
    }
    if !missing.is_empty() {
        problems.push(Problem::at(
            source,
            hline,
            format!(
                "missing column{} {} (found: {found})",
                if missing.len() == 1 { "" } else { "s" },
                missing.join(", ")
            ),
        ));
    }
    if xc.is_some() != yc.is_some() {
        problems.push(Problem::at(
            source,
            hline,
            "chromaticity needs both columns x and y (only one is given)",
        ));
    }
    if !problems.is_empty() {
        return Err(ReadError { problems });
    }
    let (az, lum) = (az.unwrap_or(0), lum.unwrap_or(0));
    let mut samples = Vec::new();
    for (line, f) in &rows {
        let line = *line;
        if f.len() > cols.len() {
            // A field the header does not name: a stray comma, or columns shifted.
            problems.push(Problem::at(
                source,
                line,
                format!(
                    "{} fields, more than the {} columns of the header (line {hline}): \
                     a row holds at most one field per column",
                    f.len(),
                    cols.len()
                ),
            ));
            continue;
        }
        let mut row_problems = Vec::new();
        let mut num = |i: usize, name: &str| -> Option<f64> {
            let text = f.get(i).copied().unwrap_or("");
            match text.parse::<f64>() {
                Ok(v) if v.is_finite() => Some(v),
                _ => {
                    row_problems.push(format!("{name} = '{text}' is not a finite number"));
                    None
                }
            }
        };
        let zenith = match (alt, zen) {
            (Some(a), _) => num(a, "altitude_deg").map(|v| 90.0 - v),
            (None, Some(z)) => num(z, "zenith_deg"),
            _ => None,
        };
        let azimuth = num(az, "azimuth_deg");
        let luminance = num(lum, "luminance");
        let chroma = match (xc, yc) {
            (Some(x), Some(y)) => match (num(x, "x"), num(y, "y")) {
                (Some(x), Some(y)) => Some([x, y]),
                _ => None,
            },
            _ => None,
        };
        let bad = match badc.map(|i| f.get(i).copied().unwrap_or("").to_ascii_lowercase()) {
            None => None,
            Some(b) => match b.as_str() {
                "" | "0" | "false" | "no" => None,
                "1" | "true" | "yes" | "bad" => Some("flagged bad in the file".to_string()),
                other => {
                    row_problems.push(format!(
                        "bad = '{other}' is not valid: expected 1/true/yes/bad or 0/false/no/empty"
                    ));
                    None
                }
            },
        };
        if let Some(l) = luminance {
            if l < 0.0 {
                row_problems.push(format!(
                    "luminance = {} is not valid: expected a value >= 0 cd/m^2",
                    spec_number(l)
                ));
            } else if l > MAX_PLAUSIBLE_LUMINANCE {
                row_problems.push(format!(
                    "luminance = {} cd/m^2 is not plausible: expected at most {MAX_PLAUSIBLE_LUMINANCE:e} cd/m^2 (ten times the solar disc)",
                    spec_number(l)
                ));
            }
        }
        let direction = match (zenith, azimuth) {
            (Some(z), Some(a)) => match SkyDirection::from_degrees(z, a) {
                Ok(d) => Some(d),
                Err(_) => {
                    row_problems.push(format!(
                        "direction at altitude {:.6} deg is not in the sky: expected altitude 0..=90 deg (zenith 0..=90)",
                        90.0 - z
                    ));
                    None
                }
            },
            _ => None,
        };
        if !row_problems.is_empty() {
            for m in row_problems {
                problems.push(Problem::at(source, line, m));
            }
            continue;
        }
        if let (Some(direction), Some(luminance)) = (direction, luminance) {
            samples.push(MeasuredSample {
                direction,
                luminance,
                chromaticity: chroma,
                spectrum: None,
                bad,
                origin: format!("{source}:{line}"),
            });
        }
    }
    let place_time = resolve_sun(source, &comments, opts, &mut problems);
    if !problems.is_empty() {
        // Add duplicate and value checks so that every bad line is named at once.
        if let Err(e) = MeasuredSky::new(source, samples, None, None, None) {
            problems.extend(e.problems.into_iter().filter(|p| p.line.is_some()));
        }
        problems.sort_by_key(|p| p.line.unwrap_or(0));
        return Err(ReadError { problems });
    }
    let (sun, site, time) = place_time;
    MeasuredSky::new(source, samples, sun, site, time)
}

type SunPlaceTime = (Option<Sun>, Option<Site>, Option<DateTime<FixedOffset>>);

fn resolve_sun(
    source: &str,
    c: &Comments,
    opts: &CsvOptions,
    problems: &mut Vec<Problem>,
) -> SunPlaceTime {
    let lat = opts.latitude_deg.or(c.latitude.map(|v| v.1));
    let lon = opts.longitude_deg.or(c.longitude.map(|v| v.1));
    let time = opts.time.or(c.time.map(|v| v.1));
    let mut spa = opts.spa;
    if let Some((_, e)) = c.elevation {
        spa.elevation_m = e;
    }
    let site = match (lat, lon) {
        (Some(a), Some(b)) => Some(Site {
            latitude_deg: a,
            longitude_deg: b,
            elevation_m: spa.elevation_m,
        }),
        _ => None,
    };
    if let Some((z, a)) = opts.sun {
        return (given_sun(source, z, a, None, problems), site, time);
    }
    let from_place_time = opts.time.is_some()
        || opts.latitude_deg.is_some()
        || opts.longitude_deg.is_some()
        || c.sun_zenith.is_none();
    if !from_place_time {
        if let (Some((zl, _)), Some((tl, _))) = (c.sun_zenith, c.time) {
            problems.push(Problem::at(
                source,
                tl,
                format!("the file gives both a time and (line {zl}) a sun position: give one"),
            ));
            return (None, site, time);
        }
        let (zl, z) = c.sun_zenith.expect("checked above");
        let a = c.sun_azimuth.map(|v| v.1).unwrap_or(0.0);
        return (given_sun(source, z, a, Some(zl), problems), site, time);
    }
    let Some(t) = time else {
        return (None, site, None);
    };
    let Some(site) = site else {
        let msg = "a time needs a place: give latitude and longitude (# latitude: DEG, # longitude: DEG, or --lat/--lon)";
        problems.push(match (opts.time, c.time) {
            (None, Some((l, _))) => Problem::at(source, l, msg),
            _ => Problem::file(source, msg),
        });
        return (None, None, Some(t));
    };
    match solar_position(
        site.latitude_deg,
        site.longitude_deg,
        &t,
        opts.algorithm,
        &spa,
    )
    .and_then(|p| p.sun())
    {
        Ok(s) => (Some(s), Some(site), Some(t)),
        Err(e) => {
            problems.push(match c.time {
                Some((l, _)) if opts.time.is_none() => Problem::at(source, l, e.to_string()),
                _ => Problem::file(source, e.to_string()),
            });
            (None, Some(site), Some(t))
        }
    }
}

fn given_sun(
    source: &str,
    z: f64,
    a: f64,
    line: Option<usize>,
    problems: &mut Vec<Problem>,
) -> Option<Sun> {
    match Sun::from_degrees(z, a) {
        Ok(s) => Some(s),
        Err(e) => {
            problems.push(match line {
                Some(l) => Problem::at(source, l, e.to_string()),
                None => Problem::file(source, e.to_string()),
            });
            None
        }
    }
}

fn read_comment(
    source: &str,
    line: usize,
    text: &str,
    c: &mut Comments,
    problems: &mut Vec<Problem>,
) {
    let Some((key, value)) = text.split_once(':') else {
        return;
    };
    let key = key.trim().to_ascii_lowercase();
    let value = value.trim();
    // A key given again with the same value is harmless; with another value the file
    // contradicts itself, and both lines are named (the first value is kept).
    let mut number = |name: &str, slot: &mut Option<(usize, f64)>| match value.parse::<f64>() {
        Ok(v) if v.is_finite() => match *slot {
            Some((first, old)) if old != v => problems.push(Problem::at(
                source,
                line,
                format!(
                    "{name} = {} conflicts with {name} = {} at line {first}: give one",
                    spec_number(v),
                    spec_number(old)
                ),
            )),
            Some(_) => {}
            None => *slot = Some((line, v)),
        },
        _ => problems.push(Problem::at(
            source,
            line,
            format!("{name} = '{value}' is not a finite number"),
        )),
    };
    match key.as_str() {
        "latitude" | "lat" => number("latitude", &mut c.latitude),
        "longitude" | "lon" => number("longitude", &mut c.longitude),
        "elevation" | "elevation_m" => number("elevation", &mut c.elevation),
        "sun_zenith" => number("sun_zenith", &mut c.sun_zenith),
        "sun_azimuth" => number("sun_azimuth", &mut c.sun_azimuth),
        "time" => match DateTime::parse_from_rfc3339(value) {
            Ok(t) => match c.time {
                Some((first, old)) if old != t || old.offset() != t.offset() => {
                    problems.push(Problem::at(
                        source,
                        line,
                        format!("time = {} conflicts with time = {} at line {first}: give one", t.to_rfc3339(), old.to_rfc3339()),
                    ))
                }
                Some(_) => {}
                None => c.time = Some((line, t)),
            },
            Err(e) => problems.push(Problem::at(
                source,
                line,
                format!("time = '{value}' is not valid: expected RFC 3339 with a UTC offset, e.g. 2013-05-27T12:00:00-04:00 ({e})"),
            )),
        },
        _ => {}
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn opts() -> CsvOptions {
        CsvOptions::default()
    }

    #[test]
    fn reads_altitude_and_chromaticity_with_place_and_time() {
        let text =
            "# a free comment: with a colon\n# latitude: 42.443449\n# longitude: -76.481962\n\
                    # time: 2013-05-27T12:00:00-04:00\n\
                    luminance, altitude_deg ,azimuth_deg,x,y,bad\n\
                    3840,90,0,0.29,0.30,\n9100,12.1,143,0.31,0.32,1\n";
        let sky = parse("s.csv", text, &opts()).unwrap();
        assert_eq!(sky.samples.len(), 2);
        assert_eq!(sky.samples[0].direction.zenith(), 0.0);
        assert_eq!(sky.samples[1].chromaticity, Some([0.31, 0.32]));
        assert!(sky.samples[1].bad.is_some());
        assert_eq!(sky.samples[1].origin, "s.csv:7");
        let sun = sky.sun.unwrap();
        // README of the Kider data: at 12:00 EDT the sun stood near azimuth 143, elevation 65.
        assert!((sun.azimuth().to_degrees() - 143.0).abs() < 3.0, "{sun:?}");
        assert!((sun.altitude().to_degrees() - 65.0).abs() < 3.0, "{sun:?}");
        assert!(sky.site.is_some() && sky.time.is_some());
    }

    #[test]
    fn options_override_the_file() {
        let text = "# sun_zenith: 30\nzenith_deg,azimuth_deg,luminance\n0,0,1\n";
        let o = CsvOptions {
            sun: Some((45.0, 90.0)),
            ..opts()
        };
        let sky = parse("s.csv", text, &o).unwrap();
        assert!((sky.sun.unwrap().zenith().to_degrees() - 45.0).abs() < 1e-12);
    }

    #[test]
    fn names_every_bad_line() {
        let text =
            "zenith_deg,azimuth_deg,luminance\n0,0,1\n10,0,nan\n20,0,-3\n95,0,1\n0,0,2\n30,abc,1\n";
        let e = parse("s.csv", text, &opts()).unwrap_err();
        let lines: Vec<usize> = e.problems.iter().filter_map(|p| p.line).collect();
        for l in [3, 4, 5, 6, 7] {
            assert!(lines.contains(&l), "line {l} missing in {e}");
        }
        assert!(!lines.contains(&2), "{e}");
        let t = e.to_string();
        assert!(t.contains("s.csv:6: duplicate direction"), "{t}");
        assert!(t.contains("s.csv:5: direction at altitude -5"), "{t}");
    }

    #[test]
    fn missing_columns_and_ambiguous_suns() {
        let e = parse("s.csv", "zenith_deg,luminance\n0,1\n", &opts()).unwrap_err();
        assert!(
            e.to_string()
                .contains("s.csv:1: missing column azimuth_deg"),
            "{e}"
        );
        let e = parse("s.csv", "# only a comment\n", &opts()).unwrap_err();
        assert!(e.to_string().contains("no header"), "{e}");
        let e = parse(
            "s.csv",
            "# time: 2013-05-27T12:00:00-04:00\nzenith_deg,azimuth_deg,luminance\n0,0,1\n",
            &opts(),
        )
        .unwrap_err();
        assert!(
            e.to_string().contains("s.csv:1: a time needs a place"),
            "{e}"
        );
        let e = parse(
            "s.csv",
            "# sun_zenith: 20\n# time: 2013-05-27T12:00:00-04:00\n# lat: 1\n# lon: 2\nzenith_deg,azimuth_deg,luminance\n0,0,1\n",
            &opts(),
        )
        .unwrap_err();
        assert!(
            e.to_string().contains("s.csv:2: the file gives both"),
            "{e}"
        );
        let e = parse(
            "s.csv",
            "# time: 2013-05-27T01:00:00-04:00\n# lat: 42.4\n# lon: -76.5\nzenith_deg,azimuth_deg,luminance\n0,0,1\n",
            &opts(),
        )
        .unwrap_err();
        assert!(e.to_string().contains("below the horizon"), "{e}");
    }
}

#[cfg(test)]
mod edge_tests {
    use super::*;

    #[test]
    fn bom_blank_lines_and_a_last_comment_are_not_data() {
        let text = "\u{feff}# sun_zenith: 30\nzenith_deg,azimuth_deg,luminance\n0,0,5000\n \t \n\u{a0}\n60,180,9000\n# end, no newline";
        let sky = parse("scan.csv", text, &CsvOptions::default()).unwrap();
        assert_eq!(sky.samples.len(), 2);
        assert!((sky.sun.unwrap().zenith().to_degrees() - 30.0).abs() < 1e-12);
    }

    #[test]
    fn implausible_luminance_is_refused_with_its_line() {
        let text = "# sun_zenith: 30\nzenith_deg,azimuth_deg,luminance\n0,0,5000\n60,180,1e300\n70,0,inf\n";
        let e = parse("scan.csv", text, &CsvOptions::default())
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("scan.csv:4") && e.contains("not plausible"),
            "{e}"
        );
        assert!(e.contains("scan.csv:5"), "{e}");
    }
}

#[cfg(test)]
mod hostile_tests {
    use super::*;

    fn refused(text: &str) -> String {
        parse("scan.csv", text, &CsvOptions::default())
            .unwrap_err()
            .to_string()
    }

    #[test]
    fn two_conflicting_sun_zeniths_are_refused_with_both_lines() {
        let e = refused(
            "# sun_zenith: 40\n# sun_zenith: 60\nzenith_deg,azimuth_deg,luminance\n0,0,5000\n",
        );
        assert!(
            e.contains("scan.csv:2: sun_zenith = 60 conflicts with sun_zenith = 40 at line 1"),
            "{e}"
        );
        let e = refused(
            "# lat: 42\n# latitude: 43\n# lon: 1\n# time: 2013-05-27T12:00:00-04:00\n\
             # time: 2013-05-27T13:00:00-04:00\nzenith_deg,azimuth_deg,luminance\n0,0,5000\n",
        );
        assert!(e.contains("scan.csv:2: latitude = 43 conflicts"), "{e}");
        assert!(
            e.contains("scan.csv:5: time = 2013-05-27T13:00:00-04:00 conflicts"),
            "{e}"
        );
        // The same value twice says nothing new: accepted.
        let sky = parse(
            "scan.csv",
            "# sun_zenith: 40\n# sun_zenith: 40.0\nzenith_deg,azimuth_deg,luminance\n0,0,5000\n",
            &CsvOptions::default(),
        )
        .unwrap();
        assert!((sky.sun.unwrap().zenith().to_degrees() - 40.0).abs() < 1e-12);
    }

    #[test]
    fn a_row_wider_than_the_header_is_refused_with_its_line() {
        let e = refused(
            "# sun_zenith: 30\nzenith_deg,azimuth_deg,luminance\n0,0,5000\n60,180,9000,7\n10,0,1,\n",
        );
        assert!(
            e.contains("scan.csv:4: 4 fields, more than the 3 columns of the header (line 2)"),
            "{e}"
        );
        assert!(e.contains("scan.csv:5: 4 fields"), "{e}");
    }

    #[test]
    fn a_huge_luminance_is_echoed_as_written() {
        let e =
            refused("# sun_zenith: 30\nzenith_deg,azimuth_deg,luminance\n0,0,1e308\n10,0,-1e308\n");
        assert!(
            e.contains("luminance = 1e308 cd/m^2 is not plausible"),
            "{e}"
        );
        assert!(e.contains("luminance = -1e308 is not valid"), "{e}");
        assert!(e.len() < 600, "{e}");
        let e =
            refused("# sun_zenith: 30\nzenith_deg,azimuth_deg,luminance,x,y\n0,0,1,1e308,0.3\n");
        assert!(
            e.contains("chromaticity x = 1e308, y = 0.3 is not a colour"),
            "{e}"
        );
    }
}
