//! Measured sky scans as data: what a luminance meter or a sky scanner gives.
//!
//! A [`MeasuredSky`] holds one scan: the directions, the luminance (cd/m^2) in each, optionally
//! the chromaticity and the spectral radiance, the sun's position, the place and the time, and a
//! flag for every sample known to be bad. It also holds the solid angle each sample stands for,
//! so that a sum over samples approximates an integral over the hemisphere (what
//! fitting and comparing weigh with).
//!
//! **Solid angles.** Each usable (not flagged) sample stands for the part of the upper hemisphere
//! that is nearer to it than to any other usable sample: its exact spherical Voronoi cell, a
//! convex spherical polygon bounded by the great circles that bisect it and its neighbours,
//! clipped at the horizon ([`index::voronoi_solid_angles`]). Clipping at the horizon means the
//! cells are those of the samples alone (nothing is mirrored below the horizon): the strip
//! between the lowest ring and the horizon goes to the nearest low sample, and the cells add up
//! to exactly `2 pi` (to rounding). Flagged samples stand for no solid angle: their share goes to
//! their neighbours. [`nearest_sample_solid_angles`] measures the same partition on an
//! equal-area grid (a plain cross-check; its error is about a grid cell along each boundary).
//!
//! Readers ([`csv`], [`kider`]) parse text handed to them with the name of its source, so that
//! every complaint names the file and the line ([`Problem`]); opening files is the caller's job.

pub mod csv;
pub mod index;
pub mod kider;

use crate::angles::{angle_between, SkyDirection, Sun};
use chrono::{DateTime, FixedOffset};
use std::f64::consts::{PI, TAU};
use std::fmt;

/// Spectral radiance of one direction on a regular wavelength grid.
#[derive(Debug, Clone, PartialEq)]
pub struct Spectrum {
    /// Wavelength of the first value, nm.
    pub start_nm: f64,
    /// Wavelength step, nm.
    pub step_nm: f64,
    /// Spectral radiance, W m^-2 sr^-1 nm^-1.
    pub values: Vec<f64>,
}

impl Spectrum {
    /// The value at an integer wavelength, if the grid holds it.
    pub fn at_nm(&self, nm: f64) -> Option<f64> {
        let k = (nm - self.start_nm) / self.step_nm;
        let i = k.round();
        if (k - i).abs() > 1e-9 || i < 0.0 {
            return None;
        }
        self.values.get(i as usize).copied()
    }

    /// The last wavelength of the grid, nm.
    pub fn end_nm(&self) -> f64 {
        self.start_nm + self.step_nm * self.values.len().saturating_sub(1) as f64
    }

    /// Spectral radiance (W m^-2 sr^-1 nm^-1) at any wavelength `nm` of
    /// `start_nm..=end_nm`, linear between the two grid wavelengths around it:
    /// `S(lambda) = (1 - t) S_i + t S_(i+1)` with `t = (lambda - lambda_i) / step`, the grid's
    /// own value at a grid wavelength (to `1e-9` of a step). This is how Bruneton's
    /// clear-sky-models resamples the Kider spectra onto its wavelengths
    /// (`physics/spectrum.h`, `WavelengthFunction::Init`: linear between the two nearest
    /// samples); unlike it, a wavelength outside the measured range is not extended as a
    /// constant but refused (`None`), as is a non-finite one.
    ///
    /// ```
    /// use skylum::measured::Spectrum;
    /// let s = Spectrum { start_nm: 400.0, step_nm: 1.0, values: vec![1.0, 3.0, 2.0] };
    /// assert_eq!(s.interpolate(401.0), Some(3.0));
    /// assert_eq!(s.interpolate(400.25), Some(1.5));
    /// assert_eq!(s.interpolate(402.5), None);
    /// ```
    pub fn interpolate(&self, nm: f64) -> Option<f64> {
        let n = self.values.len();
        if n == 0 || !nm.is_finite() || self.step_nm.is_nan() || self.step_nm <= 0.0 {
            return None;
        }
        let k = (nm - self.start_nm) / self.step_nm;
        let last = (n - 1) as f64;
        let snap = k.round();
        if (k - snap).abs() <= 1e-9 && (0.0..=last).contains(&snap) {
            return Some(self.values[snap as usize]);
        }
        if !(0.0..=last).contains(&k) {
            return None;
        }
        let i = (k.floor() as usize).min(n - 2);
        let t = k - i as f64;
        Some((1.0 - t) * self.values[i] + t * self.values[i + 1])
    }

    /// [`Spectrum::interpolate`] at every wavelength of `nms`; an error naming the first
    /// wavelength outside the measured range, `origin` (the sample, for the message) and the
    /// range.
    pub fn radiance_at(&self, origin: &str, nms: &[f64]) -> Result<Vec<f64>, crate::Error> {
        nms.iter()
            .map(|&nm| {
                self.interpolate(nm).ok_or_else(|| crate::Error::Invalid {
                    parameter: "wavelength".into(),
                    value: format!("{} nm", crate::error::spec_number(nm)),
                    expected: format!(
                        "{}..={} nm, the measured spectrum of {origin}",
                        crate::error::spec_number(self.start_nm),
                        crate::error::spec_number(self.end_nm())
                    ),
                })
            })
            .collect()
    }
}

/// One measured direction.
#[derive(Debug, Clone, PartialEq)]
pub struct MeasuredSample {
    /// Where the sample looks.
    pub direction: SkyDirection,
    /// Luminance, cd/m^2 (finite, `>= 0`).
    pub luminance: f64,
    /// CIE 1931 chromaticity `[x, y]`, if measured.
    pub chromaticity: Option<[f64; 2]>,
    /// Spectral radiance, if measured.
    pub spectrum: Option<Spectrum>,
    /// Why the sample is known to be bad (it is then left out of every fit and statistic).
    pub bad: Option<String>,
    /// Where the sample came from, for messages (e.g. `scan.csv:12` or a file name).
    pub origin: String,
}

impl MeasuredSample {
    /// Spectral radiance (W m^-2 sr^-1 nm^-1) of this direction at each wavelength of `nms`,
    /// from its measured spectrum in full ([`Spectrum::radiance_at`]: linear between the
    /// measured wavelengths); an error naming the sample when it has no spectrum (a luminance
    /// scan) or a wavelength lies outside it.
    pub fn spectral_radiance(&self, nms: &[f64]) -> Result<Vec<f64>, crate::Error> {
        match &self.spectrum {
            Some(s) => s.radiance_at(&self.origin, nms),
            None => Err(crate::Error::Invalid {
                parameter: "measured sample".into(),
                value: self.origin.clone(),
                expected: "a sample with a spectrum (a Kider et al. 2014 capture): this one has \
                           luminance only"
                    .into(),
            }),
        }
    }
}

/// Where a scan was taken.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Site {
    /// Latitude, degrees north (`-90..=90`).
    pub latitude_deg: f64,
    /// Longitude, degrees east (`-180..=180`).
    pub longitude_deg: f64,
    /// Height above sea level, m.
    pub elevation_m: f64,
}

/// One complaint about an input: which source, which line, what is wrong.
#[derive(Debug, Clone, PartialEq)]
pub struct Problem {
    /// The file (or other source) name.
    pub source: String,
    /// The 1-based line, if the problem is on one line.
    pub line: Option<usize>,
    /// What is wrong, and what is valid.
    pub message: String,
}

impl Problem {
    /// A problem on one line of `source`.
    pub fn at(source: &str, line: usize, message: impl Into<String>) -> Self {
        Self {
            source: source.to_string(),
            line: Some(line),
            message: message.into(),
        }
    }

    /// A problem with `source` as a whole.
    pub fn file(source: &str, message: impl Into<String>) -> Self {
        Self {
            source: source.to_string(),
            line: None,
            message: message.into(),
        }
    }
}

impl fmt::Display for Problem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.line {
            Some(l) => write!(f, "{}:{}: {}", self.source, l, self.message),
            None => write!(f, "{}: {}", self.source, self.message),
        }
    }
}

/// Every problem found in an input (a partly bad file names every bad line).
#[derive(Debug, Clone, PartialEq)]
pub struct ReadError {
    /// The problems, in the order found.
    pub problems: Vec<Problem>,
}

impl ReadError {
    /// One problem.
    pub fn one(p: Problem) -> Self {
        Self { problems: vec![p] }
    }
}

impl fmt::Display for ReadError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let n = self.problems.len();
        if n == 1 {
            return write!(f, "{}", self.problems[0]);
        }
        write!(f, "{n} problems in the measured sky:")?;
        for p in &self.problems {
            write!(f, "\n  {p}")?;
        }
        Ok(())
    }
}

impl std::error::Error for ReadError {}

/// Two samples closer than this (degrees) are the same direction.
pub const DUPLICATE_TOLERANCE_DEG: f64 = 1e-3;

/// Bands in `cos Z` of the equal-area grid of the plain cross-check of the solid angles
/// ([`nearest_sample_solid_angles`], with 4x as many azimuth steps): 256 x 1024 cells of
/// `2 pi / 262144` sr each.
pub const SOLID_ANGLE_GRID: usize = 256;

/// One measured sky scan.
#[derive(Debug, Clone, PartialEq)]
pub struct MeasuredSky {
    /// A name for the scan (a file or directory name).
    pub name: String,
    /// The samples, in the order read.
    pub samples: Vec<MeasuredSample>,
    /// The sun's position, if known (given, or computed from place and time).
    pub sun: Option<Sun>,
    /// Where the scan was taken, if known.
    pub site: Option<Site>,
    /// When the scan was taken, if known.
    pub time: Option<DateTime<FixedOffset>>,
    /// What a reader did that the user should know (e.g. an estimated azimuth offset).
    pub notes: Vec<String>,
    solid_angles: Vec<f64>,
}

impl MeasuredSky {
    /// A scan from its samples. Refuses (naming each sample's origin) a negative or non-finite
    /// luminance, a chromaticity outside `0..1`, two samples in the same direction (closer than
    /// [`DUPLICATE_TOLERANCE_DEG`]), and a scan without a usable sample. Computes the solid
    /// angles (module documentation).
    pub fn new(
        name: impl Into<String>,
        samples: Vec<MeasuredSample>,
        sun: Option<Sun>,
        site: Option<Site>,
        time: Option<DateTime<FixedOffset>>,
    ) -> Result<Self, ReadError> {
        let name = name.into();
        let mut problems = Vec::new();
        for s in &samples {
            if !(s.luminance.is_finite() && s.luminance >= 0.0) {
                problems.push(origin_problem(
                    &s.origin,
                    format!(
                        "luminance = {} is not valid: expected a finite value >= 0 cd/m^2",
                        crate::error::spec_number(s.luminance)
                    ),
                ));
            }
            if let Some([x, y]) = s.chromaticity {
                if !(x.is_finite() && y.is_finite() && x > 0.0 && y > 0.0 && x + y < 1.0) {
                    problems.push(origin_problem(
                        &s.origin,
                        format!(
                            "chromaticity x = {}, y = {} is not a colour: expected x > 0, y > 0, x + y < 1",
                            crate::error::spec_number(x),
                            crate::error::spec_number(y)
                        ),
                    ));
                }
            }
        }
        problems.extend(duplicates(&samples));
        if problems.is_empty() && !samples.iter().any(|s| s.bad.is_none()) {
            problems.push(Problem::file(
                &name,
                "no usable sample (every sample is flagged bad, or there are none)",
            ));
        }
        if !problems.is_empty() {
            return Err(ReadError { problems });
        }
        let dirs: Vec<SkyDirection> = samples.iter().map(|s| s.direction).collect();
        let usable: Vec<bool> = samples.iter().map(|s| s.bad.is_none()).collect();
        let solid_angles = index::voronoi_solid_angles(&dirs, &usable);
        Ok(Self {
            name,
            samples,
            sun,
            site,
            time,
            notes: Vec::new(),
            solid_angles,
        })
    }

    /// The solid angle (sr) each sample stands for, in sample order; 0 for flagged samples. They
    /// add up to `2 pi`.
    pub fn solid_angles(&self) -> &[f64] {
        &self.solid_angles
    }

    /// The usable samples (not flagged bad) with their solid angles.
    pub fn usable(&self) -> impl Iterator<Item = (&MeasuredSample, f64)> {
        self.samples
            .iter()
            .zip(&self.solid_angles)
            .filter(|(s, _)| s.bad.is_none())
            .map(|(s, w)| (s, *w))
    }

    /// Number of samples flagged bad.
    pub fn bad_count(&self) -> usize {
        self.samples.iter().filter(|s| s.bad.is_some()).count()
    }

    /// The same scan with a different sun (e.g. given by the user).
    pub fn with_sun(mut self, sun: Option<Sun>) -> Self {
        self.sun = sun;
        self
    }

    /// Every sample's direction turned by `delta` radians of azimuth (solid angles are kept:
    /// a rotation does not change the partition).
    pub fn rotated(mut self, delta: f64) -> Self {
        for s in &mut self.samples {
            s.direction = SkyDirection::new(s.direction.zenith(), s.direction.azimuth() + delta)
                .expect("a rotation keeps a direction in the hemisphere");
        }
        self
    }

    /// The horizontal illuminance of the scan, `E = sum L_i cos Z_i w_i` over usable samples
    /// (lx), with the nearest-sample weights.
    pub fn illuminance(&self) -> f64 {
        self.usable()
            .map(|(s, w)| s.luminance * s.direction.zenith().cos() * w)
            .sum()
    }
}

fn origin_problem(origin: &str, message: String) -> Problem {
    // Origins are `source:line` or a file name.
    match origin.rsplit_once(':') {
        Some((src, line)) if line.parse::<usize>().is_ok() => {
            Problem::at(src, line.parse().unwrap_or(0), message)
        }
        _ => Problem::file(origin, message),
    }
}

/// Every pair of samples closer than [`DUPLICATE_TOLERANCE_DEG`], as problems naming both.
fn duplicates(samples: &[MeasuredSample]) -> Vec<Problem> {
    let tol = DUPLICATE_TOLERANCE_DEG.to_radians();
    let mut idx: Vec<usize> = (0..samples.len()).collect();
    idx.sort_by(|&a, &b| {
        samples[a]
            .direction
            .zenith()
            .total_cmp(&samples[b].direction.zenith())
    });
    let mut out = Vec::new();
    for (k, &i) in idx.iter().enumerate() {
        let di = samples[i].direction;
        for &j in &idx[k + 1..] {
            let dj = samples[j].direction;
            if dj.zenith() - di.zenith() > tol {
                break;
            }
            if angle_between(di.zenith(), di.azimuth(), dj.zenith(), dj.azimuth()) < tol {
                let (first, second) = if i < j { (i, j) } else { (j, i) };
                out.push(origin_problem(
                    &samples[second].origin,
                    format!(
                        "duplicate direction: zenith {:.4} deg, azimuth {:.4} deg was already given at {}",
                        samples[second].direction.zenith().to_degrees(),
                        samples[second].direction.azimuth().to_degrees(),
                        samples[first].origin
                    ),
                ));
            }
        }
    }
    out
}

/// Solid angles of the nearest-sample partition of the upper hemisphere measured on a grid (the
/// plain cross-check of the exact cells, module documentation): `bands` bands uniform in `cos Z` times `4 bands` azimuth steps, each grid cell to the nearest
/// usable direction. Unusable directions get 0.
pub fn nearest_sample_solid_angles(
    dirs: &[SkyDirection],
    usable: &[bool],
    bands: usize,
) -> Vec<f64> {
    let mut out = vec![0.0; dirs.len()];
    let cand: Vec<usize> = (0..dirs.len()).filter(|&i| usable[i]).collect();
    if cand.is_empty() {
        return out;
    }
    // Candidates sorted by zenith angle: a sample whose zenith angle differs from a cell's by
    // more than the best distance so far cannot be nearer (|Z1 - Z2| <= angle between).
    let mut sorted = cand.clone();
    sorted.sort_by(|&a, &b| dirs[a].zenith().total_cmp(&dirs[b].zenith()));
    let zs: Vec<f64> = sorted.iter().map(|&i| dirs[i].zenith()).collect();
    let vs: Vec<[f64; 3]> = sorted.iter().map(|&i| dirs[i].unit_vector()).collect();
    let n_mu = bands.max(8);
    let n_az = 4 * n_mu;
    let cell = TAU / (n_mu * n_az) as f64;
    let mut counts = vec![0usize; sorted.len()];
    let mut guess = 0usize;
    for i in 0..n_mu {
        let mu = (i as f64 + 0.5) / n_mu as f64;
        let z = mu.acos();
        let sz = (1.0 - mu * mu).sqrt();
        for k in 0..n_az {
            let a = (k as f64 + 0.5) * TAU / n_az as f64;
            let v = [sz * a.sin(), sz * a.cos(), mu];
            let dot = |j: usize| vs[j][0] * v[0] + vs[j][1] * v[1] + vs[j][2] * v[2];
            let mut best = guess;
            let mut best_dot = dot(guess);
            let reach = best_dot.clamp(-1.0, 1.0).acos() + 1e-12;
            // Search outward from the first candidate with zenith >= z - reach.
            let lo = zs.partition_point(|&zj| zj < z - reach);
            let hi = zs.partition_point(|&zj| zj <= z + reach);
            for j in lo..hi {
                let d = dot(j);
                if d > best_dot {
                    best_dot = d;
                    best = j;
                }
            }
            counts[best] += 1;
            guess = best;
        }
    }
    for (j, &c) in counts.iter().enumerate() {
        out[sorted[j]] = c as f64 * cell;
    }
    out
}

/// A regular grid over the hemisphere for integrals of analytic skies: `bands` bands uniform in
/// `cos Z` (equal area) times `4 bands` azimuth steps starting at `azimuth0`, cell centres, each of
/// solid angle `2 pi / (4 bands^2)`. Returns the directions and that common solid angle. The
/// centres never lie on the horizon (the lowest has `cos Z = 1 / (2 bands)`).
pub fn equal_area_grid(bands: usize, azimuth0: f64) -> (Vec<SkyDirection>, f64) {
    let n_mu = bands.max(1);
    let n_az = 4 * n_mu;
    let mut dirs = Vec::with_capacity(n_mu * n_az);
    for i in 0..n_mu {
        let mu = (i as f64 + 0.5) / n_mu as f64;
        let z = mu.acos();
        for k in 0..n_az {
            let a = azimuth0 + (k as f64 + 0.5) * TAU / n_az as f64;
            dirs.push(SkyDirection::new(z, a).expect("grid directions lie in the hemisphere"));
        }
    }
    (dirs, 2.0 * PI / (n_mu * n_az) as f64)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample(z: f64, a: f64, l: f64, origin: &str) -> MeasuredSample {
        MeasuredSample {
            direction: SkyDirection::from_degrees(z, a).unwrap(),
            luminance: l,
            chromaticity: None,
            spectrum: None,
            bad: None,
            origin: origin.into(),
        }
    }

    #[test]
    fn solid_angles_add_up_and_follow_symmetry() {
        // Zenith plus four samples at 60 deg: by symmetry the four get equal shares.
        let mut s = vec![sample(0.0, 0.0, 1.0, "t:1")];
        for (k, a) in [0.0, 90.0, 180.0, 270.0].iter().enumerate() {
            s.push(sample(60.0, *a, 1.0, &format!("t:{}", k + 2)));
        }
        let sky = MeasuredSky::new("t", s, None, None, None).unwrap();
        let w = sky.solid_angles();
        let total: f64 = w.iter().sum();
        assert!((total - TAU).abs() < 1e-9, "{total}");
        for k in 2..5 {
            assert!((w[k] - w[1]).abs() < 1e-12, "{w:?}");
        }
    }

    #[test]
    fn two_samples_split_the_hemisphere_along_their_bisector() {
        // The zenith and a horizon point: the bisector is the great circle z = y, and the zenith's
        // cell is a quarter sphere (pi) plus a 45 deg lune (pi / 2).
        let s = vec![sample(0.0, 0.0, 1.0, "t:1"), sample(90.0, 0.0, 1.0, "t:2")];
        let sky = MeasuredSky::new("t", s, None, None, None).unwrap();
        let w = sky.solid_angles();
        assert!((w[0] - 1.5 * PI).abs() < 1e-12, "{w:?}");
        assert!((w[1] - 0.5 * PI).abs() < 1e-12, "{w:?}");
    }

    /// The layout of a Kider et al. 2014 scan: rings of 32, 24, 16 and 8 samples at altitudes
    /// 12.1151, 33.749, 53.3665 and 71.9187 deg, and the zenith.
    fn kider_layout() -> Vec<MeasuredSample> {
        let mut s = Vec::new();
        for (alt, n) in [(12.1151, 32), (33.749, 24), (53.3665, 16), (71.9187, 8)] {
            for k in 0..n {
                let o = format!("t:{}", s.len() + 1);
                s.push(sample(90.0 - alt, 360.0 * k as f64 / n as f64, 1.0, &o));
            }
        }
        s.push(sample(0.0, 0.0, 1.0, "t:81"));
        s
    }

    #[test]
    fn kider_zenith_cell_is_the_exact_octagon() {
        // The zenith's cell is the regular spherical octagon bounded by the bisectors with the
        // 8-sample ring at zenith angle 18.0813 deg. Its area by Girard's theorem, computed
        // independently (a few lines of Python from the vertex equidistant from the zenith and two
        // neighbouring ring samples): 0.0822445 sr. The grid partition gave 0.0786 sr.
        let sky = MeasuredSky::new("t", kider_layout(), None, None, None).unwrap();
        let w = sky.solid_angles();
        assert!((w[80] - 0.082_244_508).abs() < 1e-8, "{}", w[80]);
        let total: f64 = w.iter().sum();
        assert!((total - TAU).abs() < 1e-12, "{total}");
        // A cell of the lowest ring: between the meridians at +-5.625 deg (bisectors with its ring
        // neighbours), the horizon, and the great circle bisecting it and the sample above it;
        // its area int cos Z_top(A) dA, integrated independently (Python, 2e5-point midpoint
        // rule): 0.0764012169 sr.
        assert!((w[0] - 0.076_401_216_9).abs() < 1e-9, "{}", w[0]);
        // Ring by ring against a plain midpoint rule in (Z, azimuth), sin Z dZ dA, of 997 x 1999
        // cells each given to its nearest sample. (Cell by cell a column of that grid moves
        // between neighbours of a ring, about 1 %; the grid of `nearest_sample_solid_angles` is
        // coarse in Z near the zenith: 0.0813 sr for the zenith's cell at 512 bands.)
        let dirs: Vec<SkyDirection> = sky.samples.iter().map(|s| s.direction).collect();
        let idx = index::DirectionIndex::of_directions(&dirs);
        let (nz, na) = (997usize, 1999usize);
        let mut plain = vec![0.0; dirs.len()];
        for i in 0..nz {
            let z = (i as f64 + 0.5) * std::f64::consts::FRAC_PI_2 / nz as f64;
            let dw = z.sin() * (std::f64::consts::FRAC_PI_2 / nz as f64) * (TAU / na as f64);
            for k in 0..na {
                let d = SkyDirection::new(z, (k as f64 + 0.5) * TAU / na as f64).unwrap();
                plain[idx.nearest(&d.unit_vector()).unwrap()] += dw;
            }
        }
        let mut start = 0;
        for n in [32, 24, 16, 8, 1] {
            let e: f64 = w[start..start + n].iter().sum();
            let g: f64 = plain[start..start + n].iter().sum();
            assert!((e - g).abs() < 5e-4, "ring of {n}: {e} vs {g}");
            start += n;
        }
    }

    #[test]
    fn bad_samples_stand_for_nothing() {
        let mut s = vec![
            sample(0.0, 0.0, 1.0, "t:1"),
            sample(80.0, 0.0, 1.0, "t:2"),
            sample(80.0, 180.0, 1.0, "t:3"),
        ];
        s[1].bad = Some("flagged".into());
        let sky = MeasuredSky::new("t", s, None, None, None).unwrap();
        assert_eq!(sky.solid_angles()[1], 0.0);
        let total: f64 = sky.solid_angles().iter().sum();
        assert!((total - TAU).abs() < 1e-12);
        assert_eq!(sky.usable().count(), 2);
        assert_eq!(sky.bad_count(), 1);
    }

    #[test]
    fn uniform_sky_illuminance_is_pi_l() {
        // Illuminance of a uniform sky of 1000 cd/m^2 is pi * 1000 lx; with a fine regular
        // sampling the nearest-sample weights give it to about 1 %.
        let mut s = Vec::new();
        let mut n = 0;
        for i in 0..9 {
            let z = 5.0 + 10.0 * i as f64;
            let m = (36.0 * (z.to_radians().sin())).ceil().max(1.0) as usize;
            for k in 0..m {
                n += 1;
                s.push(sample(
                    z,
                    360.0 * k as f64 / m as f64,
                    1000.0,
                    &format!("t:{n}"),
                ));
            }
        }
        let sky = MeasuredSky::new("t", s, None, None, None).unwrap();
        let e = sky.illuminance();
        assert!((e / (PI * 1000.0) - 1.0).abs() < 0.01, "{e}");
    }

    #[test]
    fn refuses_duplicates_and_bad_luminance_naming_every_line() {
        let s = vec![
            sample(10.0, 20.0, 1.0, "scan.csv:2"),
            sample(10.0, 20.0, 1.0, "scan.csv:3"),
            sample(30.0, 20.0, -1.0, "scan.csv:4"),
            sample(40.0, 20.0, f64::NAN, "scan.csv:5"),
        ];
        let e = MeasuredSky::new("scan.csv", s, None, None, None).unwrap_err();
        let lines: Vec<Option<usize>> = e.problems.iter().map(|p| p.line).collect();
        assert!(lines.contains(&Some(3)) && lines.contains(&Some(4)) && lines.contains(&Some(5)));
        let text = e.to_string();
        assert!(text.contains("scan.csv:3: duplicate direction"), "{text}");
        assert!(text.contains("scan.csv:2"), "{text}");
    }

    #[test]
    fn grid_is_equal_area_and_off_the_horizon() {
        let (d, w) = equal_area_grid(10, 0.3);
        assert_eq!(d.len(), 400);
        assert!((w * 400.0 - TAU).abs() < 1e-12);
        assert!(d.iter().all(|d| d.zenith() < std::f64::consts::FRAC_PI_2));
    }
}
