//! Kider et al. 2014 captures assembled from their spectrum files and oriented: the azimuth
//! offset of the instrument ([`AzimuthOffset`]) applied, or fitted jointly with the CIE general
//! skies ([`estimate_offset`]: a fit, which is why this sits above [`crate::fit`] and not in
//! [`crate::measured`], whose readers know nothing of models). The method is set out in the
//! documentation of [`crate::measured::kider`].

use crate::angles::{SkyDirection, Sun};
use crate::measured::kider::*;
use crate::measured::{MeasuredSample, MeasuredSky, Problem, ReadError};
use crate::sun::solar_position;
use std::f64::consts::TAU;

/// An estimated azimuth offset.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OffsetEstimate {
    /// The offset, degrees in `-180..180` (added after the sign of the convention).
    pub offset_deg: f64,
    /// Its statistical uncertainty (one standard deviation, degrees; module documentation).
    pub sigma_deg: f64,
    /// The fit error `E` at the offset.
    pub error: f64,
}

/// `E(delta)` of the module documentation: the smallest relative error of the 16 CIE skies (free
/// `Lz`) against `sky` with every direction turned by `delta` radians of azimuth. `sky` needs a
/// sun; infinite without one or without a usable sample.
pub fn offset_error(sky: &MeasuredSky, delta: f64) -> f64 {
    match crate::fit::Target::from_measured(sky) {
        Ok(t) => offset_error_of(&t, delta).0,
        Err(_) => f64::INFINITY,
    }
}

/// `(E, effective sample count)` for a target turned by `delta`: turning the samples by `delta`
/// is turning the sun by `-delta`.
fn offset_error_of(t: &crate::fit::Target, delta: f64) -> (f64, f64) {
    use crate::models::cie::{solar_constant::CIE85_KLX, Cie, ZenithSource};
    use crate::models::Model;
    let Ok(sun) = Sun::new(t.sun.zenith(), (t.sun.azimuth() - delta).rem_euclid(TAU)) else {
        return (f64::INFINITY, 0.0);
    };
    let mut t = t.clone();
    t.sun = sun;
    let mut best = f64::INFINITY;
    for n in 1..=16u8 {
        let Ok(c) = Cie::new(n, ZenithSource::Relative, CIE85_KLX) else {
            continue;
        };
        let Ok(sky) = Model::Cie(c).sky(sun) else {
            continue;
        };
        best = best.min(crate::fit::score(&t, &sky, crate::fit::Measure::Relative).error);
    }
    let sw: f64 = t.weights.iter().sum();
    let sw2: f64 = t.weights.iter().map(|w| w * w).sum();
    (best, if sw2 > 0.0 { sw * sw / sw2 } else { 0.0 })
}

/// The offset minimising `sum E_c^2(delta)` over targets (module documentation).
fn estimate_for(targets: &[crate::fit::Target]) -> Option<OffsetEstimate> {
    if targets.is_empty() {
        return None;
    }
    let total = |d: f64| -> (f64, f64) {
        targets.iter().fold((0.0, 0.0), |(s, n), t| {
            let (e, ne) = offset_error_of(t, d);
            (s + e * e, n + ne)
        })
    };
    let s2 = |deg: f64| total(deg.to_radians()).0;
    let mut best = (f64::INFINITY, 0.0);
    for k in 0..360 {
        let d = -180.0 + k as f64;
        let v = s2(d);
        if v < best.0 {
            best = (v, d);
        }
    }
    if !best.0.is_finite() {
        return None;
    }
    let x = crate::fit::golden(best.1 - 1.0, best.1 + 1.0, 1e-4, s2);
    let (s0, n_eff) = total(x.to_radians());
    // Curvature of the summed E^2 per radian^2, by a central difference of 0.25 deg.
    let h = 0.25f64;
    let curv = (s2(x + h) - 2.0 * s0 + s2(x - h)) / (h.to_radians() * h.to_radians());
    // chi^2 = sum_c n_c E_c^2 / E_c,min^2; with a common residual level, (n / E^2) S with
    // n = sum n_c / count and E^2 = S0 / count; chi^2 rises by 1 at sqrt(2 S0 / (sum n_c S'')).
    let sigma = if curv > 0.0 && n_eff > 0.0 {
        (2.0 * s0 / (n_eff * curv)).sqrt().to_degrees()
    } else {
        f64::INFINITY
    };
    let count = targets.len() as f64;
    Some(OffsetEstimate {
        offset_deg: (x + 180.0).rem_euclid(360.0) - 180.0,
        sigma_deg: sigma,
        error: (s0 / count).sqrt(),
    })
}

/// The azimuth offset of one scan (read with offset 0), fitted jointly with the CIE general skies
/// (module documentation); `None` without a sun or a usable sample.
pub fn estimate_offset(sky: &MeasuredSky) -> Option<OffsetEstimate> {
    let t = crate::fit::Target::from_measured(sky).ok()?;
    estimate_for(&[t])
}

/// One azimuth offset for several scans of one instrument set-up (e.g. the captures of one day),
/// each read with offset 0: the offset minimising the sum of their `E^2`.
pub fn estimate_day_offset(skies: &[MeasuredSky]) -> Option<OffsetEstimate> {
    let ts: Option<Vec<crate::fit::Target>> = skies
        .iter()
        .map(|s| crate::fit::Target::from_measured(s).ok())
        .collect();
    estimate_for(&ts?)
}

/// Parses one capture from its directory name and its files `(file name, contents)` (files that
/// are not `.asd.rad.txt` are ignored). Every bad file is reported.
pub fn parse_capture(
    capture: &str,
    files: &[(String, String)],
    opts: &KiderOptions,
) -> Result<MeasuredSky, ReadError> {
    let mut problems = Vec::new();
    let mut samples: Vec<(usize, f64, MeasuredSample)> = Vec::new();
    let convention = |file_az: f64, offset: f64| {
        if opts.azimuth.counter_clockwise {
            offset - file_az
        } else {
            offset + file_az
        }
    };
    for (name, contents) in files {
        if !name.ends_with(".asd.rad.txt") {
            continue;
        }
        let source = format!("{capture}/{name}");
        let Some(fname) = parse_file_name(name) else {
            problems.push(Problem::file(
                &source,
                "file name is not <capture>_-_<index>____<azimuth>___<altitude>.asd.rad.txt",
            ));
            continue;
        };
        let spectrum = match parse_spectrum(&source, contents) {
            Ok(s) => s,
            Err(e) => {
                problems.extend(e.problems);
                continue;
            }
        };
        let (luminance, chroma) = match luminance_and_chromaticity(&source, &spectrum) {
            Ok(v) => v,
            Err(e) => {
                problems.extend(e.problems);
                continue;
            }
        };
        let dir = SkyDirection::from_degrees(
            90.0 - fname.altitude_deg,
            convention(fname.azimuth_deg, 0.0),
        );
        let direction = match dir {
            Ok(d) => d,
            Err(_) => {
                problems.push(Problem::file(
                    &source,
                    format!(
                        "altitude {} deg is not in the sky: expected 0..=90 deg",
                        fname.altitude_deg
                    ),
                ));
                continue;
            }
        };
        let bad = if opts.bad_samples.contains(&fname.index) {
            Some(format!("sample {} flagged bad by the user", fname.index))
        } else if opts.known_defects && KNOWN_BAD_SAMPLES.contains(&fname.index) {
            Some(format!("sample {} {KNOWN_DEFECT}", fname.index))
        } else {
            None
        };
        samples.push((
            fname.index,
            fname.azimuth_deg,
            MeasuredSample {
                direction,
                luminance,
                chromaticity: chroma,
                spectrum: Some(spectrum),
                bad,
                origin: source,
            },
        ));
    }
    samples.sort_by_key(|s| s.0);
    let time = capture_time(capture, opts.utc_offset_s);
    if time.is_none() && opts.sun.is_none() {
        problems.push(Problem::file(
            capture,
            "capture name is not <YYYY-MM-DD>___<HH.MM.SS> (local time), so the time is unknown: give the sun's position",
        ));
    }
    if samples.is_empty() && problems.is_empty() {
        problems.push(Problem::file(capture, "no .asd.rad.txt files"));
    }
    if !problems.is_empty() {
        return Err(ReadError { problems });
    }
    let sun = match opts.sun {
        Some((z, a)) => Sun::from_degrees(z, a)
            .map_err(|e| ReadError::one(Problem::file(capture, e.to_string())))?,
        None => {
            let t = time.expect("checked above");
            solar_position(
                opts.site.latitude_deg,
                opts.site.longitude_deg,
                &t,
                opts.algorithm,
                &opts.spa,
            )
            .and_then(|p| p.sun())
            .map_err(|e| ReadError::one(Problem::file(capture, e.to_string())))?
        }
    };
    let list: Vec<MeasuredSample> = samples.into_iter().map(|s| s.2).collect();
    let sky = MeasuredSky::new(capture, list, Some(sun), Some(opts.site), time)?;
    let (offset, note) = match opts.azimuth.offset {
        AzimuthOffset::Fixed(o) => (o, format!("azimuth = {o} deg {} file azimuth", sign(opts))),
        AzimuthOffset::Auto => match estimate_offset(&sky) {
            Some(e) => (
                e.offset_deg,
                format!(
                    "azimuth offset fitted jointly with the CIE skies: azimuth = {:.2} deg {} file azimuth (+- {:.2} deg statistical; error {:.4})",
                    e.offset_deg,
                    sign(opts),
                    e.sigma_deg,
                    e.error
                ),
            ),
            None => (
                0.0,
                "azimuth offset could not be estimated (no usable sample): offset 0".into(),
            ),
        },
        AzimuthOffset::Peak => match peak_azimuth(&sky) {
            Some(peak) => {
                let o = (sun.azimuth() - peak).to_degrees();
                let o = (o + 180.0).rem_euclid(360.0) - 180.0;
                (
                    o,
                    format!(
                        "azimuth offset estimated from the circumsolar peak: azimuth = {o:.2} deg {} file azimuth",
                        sign(opts)
                    ),
                )
            }
            None => (
                0.0,
                "azimuth offset could not be estimated (no clear circumsolar peak): offset 0"
                    .into(),
            ),
        },
    };
    let mut sky = sky.rotated(offset.to_radians());
    sky.notes.push(note);
    let defects: Vec<String> = sky
        .samples
        .iter()
        .filter_map(|s| s.bad.as_deref())
        .filter(|b| b.contains(KNOWN_DEFECT))
        .map(|b| b.split(' ').take(2).collect::<Vec<_>>().join(" "))
        .collect();
    if !defects.is_empty() {
        sky.notes.push(format!(
            "{} {KNOWN_DEFECT}; --bad none keeps it",
            defects.join(", ")
        ));
    }
    Ok(sky)
}

fn sign(opts: &KiderOptions) -> &'static str {
    if opts.azimuth.counter_clockwise {
        "-"
    } else {
        "+"
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::measured::kider::tests::{cie_capture, file, synthetic_capture};
    use crate::sun::{SpaConditions, SunAlgorithm};

    #[test]
    fn reads_a_capture_and_estimates_the_offset() {
        // The SPA puts the sun at 12:00 EDT near azimuth 143.6 deg.
        let t = capture_time("2013-05-27___12.00.00", EDT_OFFSET_S).unwrap();
        let sun = solar_position(
            CORNELL.latitude_deg,
            CORNELL.longitude_deg,
            &t,
            SunAlgorithm::Spa,
            &SpaConditions::default(),
        )
        .unwrap();
        let files = synthetic_capture(sun.azimuth_deg, 7.0);
        let opts = KiderOptions {
            bad_samples: vec![0],
            ..KiderOptions::default()
        };
        let sky = parse_capture("2013-05-27___12.00.00", &files, &opts).unwrap();
        assert_eq!(sky.samples.len(), 41);
        assert!(sky.samples[0].bad.is_some() && sky.bad_count() == 1);
        assert!(sky.notes[0].contains("fitted"), "{:?}", sky.notes);
        // The brightest sample now sits at the sun's azimuth (to a fraction of a ring step).
        let peak = peak_azimuth(&sky).unwrap().to_degrees();
        let d = (peak - sun.azimuth_deg + 540.0).rem_euclid(360.0) - 180.0;
        assert!(d.abs() < 0.5, "{peak} vs {}", sun.azimuth_deg);
        // A fixed offset: file azimuth 0 at offset 7, counter-clockwise, is azimuth 7.
        let fixed = KiderOptions {
            azimuth: KiderAzimuth {
                counter_clockwise: true,
                offset: AzimuthOffset::Fixed(7.0),
            },
            ..KiderOptions::default()
        };
        let sky = parse_capture("2013-05-27___12.00.00", &files, &fixed).unwrap();
        assert!((sky.samples[0].direction.azimuth().to_degrees() - 7.0).abs() < 1e-9);
        assert!(
            (sky.samples[1].direction.azimuth().to_degrees() - (7.0 - 15.0 + 360.0)).abs() < 1e-9
        );
    }

    #[test]
    fn names_every_bad_file() {
        let cap = "2013-05-27___12.00.00";
        let files = vec![
            (
                format!("{cap}_-_0____0.0___12.1.asd.rad.txt"),
                file(350, 700, |_| 0.01),
            ),
            (
                format!("{cap}_-_1____10.0___12.1.asd.rad.txt"),
                "h\n380\tnan\n".to_string(),
            ),
            (
                format!("{cap}_-_2____20.0___-5.asd.rad.txt"),
                file(350, 800, |_| 0.01),
            ),
            ("garbage.asd.rad.txt".to_string(), file(350, 800, |_| 0.01)),
        ];
        let e = parse_capture(cap, &files, &KiderOptions::default()).unwrap_err();
        let t = e.to_string();
        assert!(
            t.contains("_-_0____0.0___12.1.asd.rad.txt: the spectrum"),
            "{t}"
        );
        assert!(t.contains("lacks 701 nm"), "{t}");
        assert!(t.contains("_-_1____10.0___12.1.asd.rad.txt:2:"), "{t}");
        assert!(t.contains("altitude -5 deg"), "{t}");
        assert!(t.contains("garbage.asd.rad.txt: file name"), "{t}");
        assert_eq!(e.problems.len(), 4);
    }

    #[test]
    fn offset_fit_recovers_the_offset_and_agrees_with_an_exhaustive_scan() {
        // A morning and a near-noon capture (sun zenith 49 and 23 deg), true offset 11.3 deg.
        let mut read = Vec::new();
        for (cap, seed) in [("2013-05-27___09.30.00", 3), ("2013-05-27___12.00.00", 4)] {
            let files = cie_capture(cap, 11.3, seed);
            let sky = parse_capture(cap, &files, &KiderOptions::default()).unwrap();
            assert!(sky.notes[0].contains("fitted"), "{:?}", sky.notes);
            let zero = KiderOptions {
                azimuth: KiderAzimuth {
                    counter_clockwise: true,
                    offset: AzimuthOffset::Fixed(0.0),
                },
                ..KiderOptions::default()
            };
            let raw = parse_capture(cap, &files, &zero).unwrap();
            let e = estimate_offset(&raw).unwrap();
            // Within 3 of its own standard deviations of the truth (3 % noise on 81 samples).
            assert!(
                (e.offset_deg - 11.3).abs() < 3.0 * e.sigma_deg,
                "{cap}: {e:?}"
            );
            assert!(e.sigma_deg > 0.05 && e.sigma_deg < 1.0, "{e:?}");
            // Exhaustive: E(delta) on a 0.05 deg grid over the whole circle.
            let best = (0..7200)
                .map(|k| -180.0 + 0.05 * k as f64)
                .map(|d| (offset_error(&raw, f64::to_radians(d)), d))
                .min_by(|a, b| a.0.total_cmp(&b.0))
                .unwrap();
            assert!(
                (best.1 - e.offset_deg).abs() < 1.0,
                "{cap}: scan {best:?}, fit {e:?}"
            );
            read.push(raw);
        }
        let day = estimate_day_offset(&read).unwrap();
        assert!(
            (day.offset_deg - 11.3).abs() < 3.0 * day.sigma_deg,
            "{day:?}"
        );
    }
}
