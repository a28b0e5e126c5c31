//! The spectral sky-scan format of Kider et al. 2014.
//!
//! J. T. Kider Jr., D. Knowlton, J. Newlin, Y. K. Li, D. P. Greenberg, *A Framework for the
//! Experimental Comparison of Solar and Skydome Illumination*, ACM TOG 33(6), 2014. One capture
//! is a directory `<YYYY-MM-DD>___<HH.MM.SS>` (local time) holding one file per direction,
//! `<capture>_-_<index>____<azimuth>___<altitude>.asd.rad.txt`: a header line, then
//! `wavelength_nm <TAB> radiance` rows in W m^-2 sr^-1 nm^-1.
//!
//! Per direction, with the CIE 1931 2-degree colour matching functions at 1 nm
//! ([`crate::colour::cmf_table`]) and the CIE 15:2004 summation (eq. 7.1, `delta lambda = 1 nm`):
//! `X = 683 lm/W sum S(lambda) xbar(lambda)`, likewise `Y` (the luminance, cd/m^2) and `Z`, over
//! 380..=780 nm; chromaticity `x = X / (X + Y + Z)`, `y = Y / (X + Y + Z)`. Every wavelength of
//! 380..=780 must be present.
//!
//! **Spectra in full.** Each direction keeps its whole spectrum as read
//! ([`super::MeasuredSample::spectrum`], 350..=2500 nm in 1 nm steps in the published files, about
//! 17 kB a direction, 1.4 MB for a capture of 81), not only its luminance and chromaticity;
//! [`super::MeasuredSample::spectral_radiance`] gives it at any wavelengths inside it, linear
//! between the measured ones ([`super::Spectrum::interpolate`]). The values are the files' own, in
//! W m^-2 sr^-1 nm^-1, with no calibration factor: the units the data's README gives, and the
//! way Bruneton's clear-sky-models (2017) reads the same files
//! (`atmosphere/measurement/measured_atmosphere.cc`, `LoadKiderRadianceFile`: each value times
//! `watt_per_square_meter_per_sr_per_nm`, nothing else). The luminance and chromaticity above are
//! computed from the same values.
//!
//! The file azimuth is not skylum's (clockwise from north): the data's README (and its users)
//! find it running counter-clockwise with an offset of several degrees. [`KiderAzimuth`] sets the
//! convention, `azimuth = offset + file_azimuth` (clockwise) or `offset - file_azimuth`
//! (counter-clockwise), with the offset given or estimated from the scan and the sun's position
//! (from place and time).
//!
//! **Estimating the offset** ([`AzimuthOffset::Auto`], [`crate::capture::estimate_offset`]): the offset is
//! fitted jointly with the sky: `E(delta)`, the smallest relative fit error
//! ([`crate::fit`], free `Lz`) of the 16 CIE general skies against the scan turned by `delta`,
//! over every usable sample (all rings, each with its solid angle), is scanned over the whole
//! circle in 1 deg steps and refined by golden-section search to 1e-4 deg. The CIE skies are
//! symmetric about the solar vertical and peak at the sun, so every ring pins the offset, not only
//! the brightest sample of each (the circumsolar-peak estimate, [`AzimuthOffset::Peak`],
//! [`peak_azimuth`], jumps by 8-9 deg between captures of one morning when the sun is high).
//! Its uncertainty is the statistical one from the curvature of `E^2` at the minimum:
//! `sigma = sqrt(2 E^2 / (n_eff d^2(E^2)/d delta^2))`, with `n_eff = (sum w)^2 / sum w^2`
//! the effective number of samples (the change of `delta` that raises `chi^2 = n_eff E^2 /
//! E_min^2` by 1). It treats the residuals as independent, so it is a lower bound.
//! [`crate::capture::estimate_day_offset`] fits one offset to several captures (one instrument set-up, one day),
//! minimising the sum of their `E^2`.
//!
//! The place and the local time zone default to the published data's: Rhodes Hall, Cornell
//! University, 42.443449 N, 76.481962 W, EDT = UTC-4 ([`CORNELL`], [`EDT_OFFSET_S`]).

/// First and last wavelength of the luminance integral, nm (Kider et al.'s README: 380..780).
const START_NM: u32 = 380;
const END_NM: u32 = 780;

/// `[xbar, ybar, zbar]` of the CIE 1931 2-degree observer at an integer wavelength, from the
/// project's one table ([`crate::colour::cmf_table`], 360..=830 nm); `None` outside it.
fn cie1931_xyz_bar(nm: u32) -> Option<[f64; 3]> {
    let first = crate::colour::CMF_START_NM as u32;
    crate::colour::cmf_table()
        .get(nm.checked_sub(first)? as usize)
        .copied()
}
use super::{MeasuredSample, MeasuredSky, Problem, ReadError, Site, Spectrum};
use crate::error::spec_number;
use crate::sun::{SpaConditions, SunAlgorithm};
use chrono::{DateTime, FixedOffset, NaiveDateTime, TimeZone};
use std::f64::consts::TAU;

/// Maximum luminous efficacy of photopic vision, lm/W (CIE 15:2004, 7.1; rounded from 683.002).
pub const KM: f64 = 683.0;

/// Where Kider et al. measured: the roof of Rhodes Hall, Cornell University.
pub const CORNELL: Site = Site {
    latitude_deg: 42.443449,
    longitude_deg: -76.481962,
    elevation_m: 0.0,
};

/// The data's local time: EDT, UTC-4, in seconds east of UTC.
pub const EDT_OFFSET_S: i32 = -4 * 3600;

/// How to turn the file azimuth into skylum's.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KiderAzimuth {
    /// Whether the file azimuth runs counter-clockwise (seen from below, looking up: from north
    /// towards west).
    pub counter_clockwise: bool,
    /// The offset added after the sign.
    pub offset: AzimuthOffset,
}

impl Default for KiderAzimuth {
    /// Counter-clockwise, offset estimated from the circumsolar peak.
    fn default() -> Self {
        Self {
            counter_clockwise: true,
            offset: AzimuthOffset::Auto,
        }
    }
}

/// The azimuth offset, degrees.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum AzimuthOffset {
    /// A given offset, degrees.
    Fixed(f64),
    /// Fitted jointly with the CIE general skies ([`crate::capture::estimate_offset`], module documentation).
    Auto,
    /// Estimated so that the circumsolar peak sits at the sun's azimuth ([`peak_azimuth`]).
    Peak,
}

/// Samples (indices as in the file names) that are systematically wrong in every Kider et al.
/// 2014 capture: sample 0, due north near the horizon, reads far from its neighbours at the
/// same elevation in every capture (Bruneton, *A Qualitative and Quantitative Evaluation of 8
/// Clear Sky Models*, IEEE TVCG 2017, and its clear-sky-models code, replace it by the mean of
/// those two neighbours). The front ends leave these out by default
/// ([`KiderOptions::known_defects`]).
pub const KNOWN_BAD_SAMPLES: &[usize] = &[0];

/// Why a sample of [`KNOWN_BAD_SAMPLES`] is left out (the start of its `bad` reason).
pub const KNOWN_DEFECT: &str = "left out by default: a known defect of the Kider et al. 2014 \
                                captures (north, near the horizon, systematically wrong; \
                                Bruneton 2017 replaces it by its neighbours)";

/// Options of the Kider reader.
#[derive(Debug, Clone)]
pub struct KiderOptions {
    /// Azimuth convention.
    pub azimuth: KiderAzimuth,
    /// Indices (as in the file names) of samples to flag bad (e.g. sample 0, which reads low).
    pub bad_samples: Vec<usize>,
    /// Flag the samples of [`KNOWN_BAD_SAMPLES`] bad too (with [`KNOWN_DEFECT`] as the reason,
    /// and a note saying so). Off in [`KiderOptions::default`]: the reader gives the capture as
    /// it is; the command line and Python turn it on unless asked to keep every sample.
    pub known_defects: bool,
    /// The place (default [`CORNELL`]).
    pub site: Site,
    /// UTC offset of the capture names' local time, seconds (default [`EDT_OFFSET_S`]).
    pub utc_offset_s: i32,
    /// The sun `(zenith_deg, azimuth_deg)`, replacing the position from place and time.
    pub sun: Option<(f64, f64)>,
    /// Sun position algorithm.
    pub algorithm: SunAlgorithm,
    /// SPA conditions.
    pub spa: SpaConditions,
}

impl Default for KiderOptions {
    fn default() -> Self {
        Self {
            azimuth: KiderAzimuth::default(),
            bad_samples: Vec::new(),
            known_defects: false,
            site: CORNELL,
            utc_offset_s: EDT_OFFSET_S,
            sun: None,
            algorithm: SunAlgorithm::Spa,
            spa: SpaConditions::default(),
        }
    }
}

/// One direction's file name, parsed.
#[derive(Debug, Clone, PartialEq)]
pub struct KiderFileName {
    /// The capture, `<YYYY-MM-DD>___<HH.MM.SS>`.
    pub capture: String,
    /// Sample index.
    pub index: usize,
    /// File azimuth, degrees.
    pub azimuth_deg: f64,
    /// Altitude, degrees.
    pub altitude_deg: f64,
}

/// Parses `<capture>_-_<index>____<azimuth>___<altitude>.asd.rad.txt`.
pub fn parse_file_name(name: &str) -> Option<KiderFileName> {
    let stem = name.strip_suffix(".asd.rad.txt")?;
    let (capture, rest) = stem.split_once("_-_")?;
    let (index, rest) = rest.split_once("____")?;
    let (az, alt) = rest.split_once("___")?;
    Some(KiderFileName {
        capture: capture.to_string(),
        index: index.parse().ok()?,
        azimuth_deg: az.parse().ok().filter(|v: &f64| v.is_finite())?,
        altitude_deg: alt.parse().ok().filter(|v: &f64| v.is_finite())?,
    })
}

/// The local time of a capture name `<YYYY-MM-DD>___<HH.MM.SS>`, at a UTC offset.
pub fn capture_time(capture: &str, utc_offset_s: i32) -> Option<DateTime<FixedOffset>> {
    let naive = NaiveDateTime::parse_from_str(capture, "%Y-%m-%d___%H.%M.%S").ok()?;
    FixedOffset::east_opt(utc_offset_s)?
        .from_local_datetime(&naive)
        .single()
}

/// The largest spectral radiance accepted in 380..=780 nm, W m^-2 sr^-1 nm^-1: 30 times the solar
/// disc's (about 3e4 near 500 nm: 1.9 W m^-2 nm^-1 of direct irradiance over the disc's 6.8e-5
/// sr, ASTM G173). Above it the number is a unit or file error, not sky.
pub const MAX_PLAUSIBLE_RADIANCE: f64 = 1e6;

/// Reads one spectrum file: a header line (a UTF-8 byte-order mark before it is skipped), then
/// `wavelength <TAB or spaces> radiance` rows; blank lines are not data. Within 380..=780 nm (the
/// luminance integral) a radiance must be `>= 0` and at most [`MAX_PLAUSIBLE_RADIANCE`]; outside
/// it small negative values (detector noise in the infrared) are kept.
pub fn parse_spectrum(source: &str, contents: &str) -> Result<Spectrum, ReadError> {
    let mut problems = Vec::new();
    let mut rows: Vec<(usize, f64, f64)> = Vec::new();
    let contents = contents.strip_prefix('\u{feff}').unwrap_or(contents);
    for (i, raw) in contents.lines().enumerate().skip(1) {
        let line = i + 1;
        let text = raw.trim();
        if text.is_empty() {
            continue;
        }
        let mut it = text.split_whitespace();
        let (Some(a), Some(b)) = (it.next(), it.next()) else {
            problems.push(Problem::at(
                source,
                line,
                format!("expected 'wavelength radiance', found '{text}'"),
            ));
            continue;
        };
        match (a.parse::<f64>(), b.parse::<f64>()) {
            (Ok(w), Ok(r)) if w.is_finite() && r.is_finite() => {
                let visible = (f64::from(START_NM) - 0.5..=f64::from(END_NM) + 0.5).contains(&w);
                if visible && r < 0.0 {
                    problems.push(Problem::at(
                        source,
                        line,
                        format!("radiance {} at {} nm is negative: expected >= 0 W m^-2 sr^-1 nm^-1 in 380..780 nm", spec_number(r), spec_number(w)),
                    ));
                } else if visible && r > MAX_PLAUSIBLE_RADIANCE {
                    problems.push(Problem::at(
                        source,
                        line,
                        format!("radiance {} W m^-2 sr^-1 nm^-1 at {} nm is not plausible: expected at most {MAX_PLAUSIBLE_RADIANCE:e} (30 times the solar disc)", spec_number(r), spec_number(w)),
                    ));
                } else {
                    rows.push((line, w, r));
                }
            }
            _ => problems.push(Problem::at(
                source,
                line,
                format!("wavelength '{a}' and radiance '{b}' must be finite numbers"),
            )),
        }
    }
    if !problems.is_empty() {
        return Err(ReadError { problems });
    }
    if rows.len() < 2 {
        return Err(ReadError::one(Problem::file(
            source,
            "no spectrum: expected a header line and then 'wavelength radiance' rows",
        )));
    }
    let start = rows[0].1;
    let step = rows[1].1 - rows[0].1;
    for (k, (line, w, _)) in rows.iter().enumerate() {
        let nm = spec_number(*w);
        if k > 0 && *w <= rows[k - 1].1 {
            // Reversed, repeated or shuffled rows: say so rather than name a grid.
            problems.push(Problem::at(
                source,
                *line,
                format!(
                    "wavelengths must increase: {nm} nm after {} nm at line {}",
                    spec_number(rows[k - 1].1),
                    rows[k - 1].0
                ),
            ));
            break;
        }
        let expect = start + step * k as f64;
        if (w - expect).abs() > 1e-6 * step.abs().max(1.0) {
            problems.push(Problem::at(
                source,
                *line,
                format!(
                    "wavelength {nm} nm breaks the regular grid of the first rows \
                     ({} nm, step {} nm): expected {} nm",
                    spec_number(start),
                    spec_number(step),
                    spec_number(expect)
                ),
            ));
            break;
        }
    }
    if !problems.is_empty() {
        return Err(ReadError { problems });
    }
    Ok(Spectrum {
        start_nm: start,
        step_nm: step,
        values: rows.iter().map(|r| r.2).collect(),
    })
}

/// Luminance (cd/m^2) and chromaticity of a spectral radiance (module documentation). The
/// spectrum must hold every integer wavelength of 380..=780 nm.
pub fn luminance_and_chromaticity(
    source: &str,
    s: &Spectrum,
) -> Result<(f64, Option<[f64; 2]>), ReadError> {
    let mut xyz = [0.0; 3];
    for nm in START_NM..=END_NM {
        let Some(v) = s.at_nm(nm as f64) else {
            return Err(ReadError::one(Problem::file(
                source,
                format!(
                    "the spectrum ({} to {} nm, step {} nm) lacks {nm} nm: luminance needs every nm of 380..=780",
                    s.start_nm,
                    s.start_nm + s.step_nm * (s.values.len().saturating_sub(1)) as f64,
                    s.step_nm
                ),
            )));
        };
        let bar = cie1931_xyz_bar(nm).expect("inside the table");
        for k in 0..3 {
            xyz[k] += KM * v * bar[k];
        }
    }
    if !xyz.iter().all(|v| v.is_finite()) {
        return Err(ReadError::one(Problem::file(
            source,
            format!("the luminance integral is not finite (X, Y, Z = {xyz:?}): the radiance is not plausible"),
        )));
    }
    let sum = xyz[0] + xyz[1] + xyz[2];
    let chroma = (sum > 0.0 && xyz.iter().all(|v| *v > 0.0)).then(|| [xyz[0] / sum, xyz[1] / sum]);
    Ok((xyz[1], chroma))
}

/// The azimuth (radians) of the circumsolar peak of a ring scan: for every ring of at least 16
/// equally spaced usable samples, the maximum of `ln L` refined by a parabola through it and its
/// two neighbours; the circular mean over the rings. `None` without such a ring.
pub fn peak_azimuth(sky: &MeasuredSky) -> Option<f64> {
    let mut rings: Vec<(f64, Vec<&MeasuredSample>)> = Vec::new();
    for s in &sky.samples {
        let z = s.direction.zenith();
        match rings.iter_mut().find(|(rz, _)| (rz - z).abs() < 1e-6) {
            Some((_, v)) => v.push(s),
            None => rings.push((z, vec![s])),
        }
    }
    let (mut cx, mut cy) = (0.0, 0.0);
    for (_, mut ring) in rings {
        if ring.len() < 16 {
            continue;
        }
        ring.sort_by(|a, b| a.direction.azimuth().total_cmp(&b.direction.azimuth()));
        let n = ring.len();
        let step = TAU / n as f64;
        let usable = |s: &MeasuredSample| s.bad.is_none() && s.luminance > 0.0;
        let Some(k) = (0..n)
            .filter(|&k| usable(ring[k]))
            .max_by(|&a, &b| ring[a].luminance.total_cmp(&ring[b].luminance))
        else {
            continue;
        };
        let (p, q) = (ring[(k + n - 1) % n], ring[(k + 1) % n]);
        let mut az = ring[k].direction.azimuth();
        if usable(p) && usable(q) {
            let (lm, l0, lp) = (p.luminance.ln(), ring[k].luminance.ln(), q.luminance.ln());
            let den = lm - 2.0 * l0 + lp;
            if den < 0.0 {
                az += 0.5 * (lm - lp) / den * step;
            }
        }
        cx += az.cos();
        cy += az.sin();
    }
    (cx != 0.0 || cy != 0.0).then(|| cy.atan2(cx).rem_euclid(TAU))
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::angles::SkyDirection;
    use crate::sun::solar_position;

    /// A spectrum file with radiance `f(nm)` from `lo` to `hi` nm.
    pub(crate) fn file(lo: u32, hi: u32, f: impl Fn(f64) -> f64) -> String {
        let mut s = String::from("Wavelength\tsomething.asd.rad\r\n");
        for nm in lo..=hi {
            s.push_str(&format!("{nm}\t {:.15E} \r\n", f(nm as f64)));
        }
        s
    }

    #[test]
    fn equal_energy_spectrum_integrates_in_closed_form() {
        // S = c (flat): Y = 683 c sum ybar, and x = y = 1/3 to the table's normalisation. With
        // sum ybar over 380..780 at 1 nm = 106.856 (the table's own sum, checked independently in
        // colour::cmf_table), c = 0.01 gives Y = 683 * 0.01 * 106.856 = 729.8 cd/m^2.
        let s = parse_spectrum("f", &file(350, 2500, |_| 0.01)).unwrap();
        let (y, c) = luminance_and_chromaticity("f", &s).unwrap();
        let ybar_sum: f64 = (380..=780).map(|nm| cie1931_xyz_bar(nm).unwrap()[1]).sum();
        assert!((y - 683.0 * 0.01 * ybar_sum).abs() < 1e-9, "{y}");
        assert!((y - 729.8).abs() < 0.1, "{y}");
        let [x, yc] = c.unwrap();
        assert!((x - 1.0 / 3.0).abs() < 1e-3 && (yc - 1.0 / 3.0).abs() < 1e-3);
        // A monochromatic line at 555 nm of 1 W m^-2 sr^-1 nm^-1 (1 nm wide): Y = 683 cd/m^2,
        // chromaticity = the spectral locus at 555 nm.
        let s = parse_spectrum(
            "f",
            &file(380, 780, |nm| if nm == 555.0 { 1.0 } else { 0.0 }),
        )
        .unwrap();
        let (y, c) = luminance_and_chromaticity("f", &s).unwrap();
        assert!((y - 683.0).abs() < 1e-9);
        // The spectral locus at 555 nm: x = 0.3373, y = 0.6589 (CIE 15:2004, table T.4).
        let [x, yc] = c.unwrap();
        assert!(
            (x - 0.3373).abs() < 1e-4 && (yc - 0.6589).abs() < 1e-4,
            "{x} {yc}"
        );
    }

    #[test]
    fn file_names_and_times() {
        let f =
            parse_file_name("2013-05-27___12.00.00_-_10____112.5___12.1151.asd.rad.txt").unwrap();
        assert_eq!(f.capture, "2013-05-27___12.00.00");
        assert_eq!(f.index, 10);
        assert_eq!(f.azimuth_deg, 112.5);
        assert_eq!(f.altitude_deg, 12.1151);
        assert!(parse_file_name("notes.txt").is_none());
        let t = capture_time("2013-05-27___12.00.00", EDT_OFFSET_S).unwrap();
        assert_eq!(t.to_rfc3339(), "2013-05-27T12:00:00-04:00");
    }

    pub(crate) fn synthetic_capture(sun_az_deg: f64, true_offset: f64) -> Vec<(String, String)> {
        // Two rings of 16 and 24 and a zenith, luminance peaked at the sun's azimuth, file
        // azimuth counter-clockwise: file_az = true_offset - azimuth.
        let cap = "2013-05-27___12.00.00";
        let mut files = Vec::new();
        let mut idx = 0;
        for (alt, n) in [(30.0, 24usize), (60.0, 16), (90.0, 1)] {
            for k in 0..n {
                let file_az = 360.0 * k as f64 / n as f64;
                let az = true_offset - file_az;
                let d = ((az - sun_az_deg).to_radians()).cos();
                let level = 0.01 * (1.0 + 2.0 * (3.0 * d).exp());
                files.push((
                    format!("{cap}_-_{idx}____{file_az}___{alt}.asd.rad.txt"),
                    file(350, 800, |_| level),
                ));
                idx += 1;
            }
        }
        files.push(("README".into(), "not a spectrum".into()));
        files
    }

    #[test]
    fn bom_blank_lines_and_absurd_radiance() {
        let mut f = String::from("\u{feff}Wavelength\tx.asd.rad\r\n\r\n   \r\n");
        for nm in 350..=800 {
            f.push_str(&format!(
                "{nm}\t{}\r\n",
                if nm < 380 { -0.001 } else { 0.01 }
            ));
        }
        let s = parse_spectrum("a.txt", &f).unwrap();
        assert_eq!(s.values.len(), 451);
        assert!(luminance_and_chromaticity("a.txt", &s).unwrap().0 > 0.0);
        let absurd = f.replace("550\t0.01", "550\t1e300");
        let e = parse_spectrum("a.txt", &absurd).unwrap_err().to_string();
        assert!(e.contains("a.txt:") && e.contains("not plausible"), "{e}");
        let neg = f.replace("600\t0.01", "600\t-0.5");
        let e = parse_spectrum("a.txt", &neg).unwrap_err().to_string();
        assert!(e.contains("negative") && e.contains("at 600 nm"), "{e}");
    }

    #[test]
    fn reversed_or_off_grid_wavelengths_are_named_plainly() {
        // Issue 24, item 9: rows from 2500 nm down to 350 nm.
        let mut f = String::from("Wavelength\tx.asd.rad\n");
        for nm in (350..=2500).rev() {
            f.push_str(&format!("{nm}\t0.01\n"));
        }
        let e = parse_spectrum("r.txt", &f).unwrap_err().to_string();
        assert!(
            e.contains("r.txt:3: wavelengths must increase: 2499 nm after 2500 nm at line 2"),
            "{e}"
        );
        assert!(!e.contains("step -1"), "{e}");
        let mut g = String::from("Wavelength\tx.asd.rad\n");
        for nm in [350, 351, 352, 354] {
            g.push_str(&format!("{nm}\t0.01\n"));
        }
        let e = parse_spectrum("g.txt", &g).unwrap_err().to_string();
        assert!(
            e.contains("g.txt:5: wavelength 354 nm breaks the regular grid of the first rows (350 nm, step 1 nm): expected 353 nm"),
            "{e}"
        );
        let huge = "Wavelength\tx\n380\t0.01\n550\t1e308\n";
        let e = parse_spectrum("h.txt", huge).unwrap_err().to_string();
        assert!(e.contains("radiance 1e308 W m^-2"), "{e}");
    }

    /// A capture in the Kider layout (rings of 32, 24, 16, 8 and the zenith) of CIE type 12 at the
    /// capture's SPA sun, with seeded 3 % log-normal noise, file azimuth counter-clockwise with
    /// `offset`: `file_az = offset - azimuth`.
    pub(crate) fn cie_capture(cap: &str, offset: f64, seed: u64) -> Vec<(String, String)> {
        use crate::models::Model;
        let t = capture_time(cap, EDT_OFFSET_S).unwrap();
        let p = solar_position(
            CORNELL.latitude_deg,
            CORNELL.longitude_deg,
            &t,
            SunAlgorithm::Spa,
            &SpaConditions::default(),
        )
        .unwrap();
        let sky = Model::parse("cie:type=12,Lz=4000")
            .unwrap()
            .sky(p.sun().unwrap())
            .unwrap();
        // A flat spectrum of 1 W m^-2 sr^-1 nm^-1 has this luminance.
        let unit = luminance_and_chromaticity(
            "u",
            &parse_spectrum("u", &file(380, 780, |_| 1.0)).unwrap(),
        )
        .unwrap()
        .0;
        let mut state = seed;
        let mut normal = move || {
            // Irwin-Hall: the sum of 12 uniforms minus 6 (splitmix64 uniforms).
            let mut acc = 0.0;
            for _ in 0..12 {
                state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
                let mut z = state;
                z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
                z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
                acc += ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64;
            }
            acc - 6.0
        };
        let mut files = Vec::new();
        let mut idx = 0;
        for (alt, n) in [
            (12.1151, 32usize),
            (33.749, 24),
            (53.3665, 16),
            (71.9187, 8),
            (90.0, 1),
        ] {
            for k in 0..n {
                let file_az = 360.0 * k as f64 / n as f64;
                let az = offset - file_az;
                let d = SkyDirection::from_degrees(90.0 - alt, az.rem_euclid(360.0)).unwrap();
                let l = sky.sample(&d).luminance.unwrap() * (0.03 * normal()).exp();
                files.push((
                    format!("{cap}_-_{idx}____{file_az}___{alt}.asd.rad.txt"),
                    file(350, 800, |_| l / unit),
                ));
                idx += 1;
            }
        }
        files
    }
}
