//! Colour: the CIE 1931 colour matching functions, spectra on a wavelength grid, the CIE daylight
//! basis `S0, S1, S2`, CIE D illuminants, and XYZ to linear sRGB and to ACES2065-1.
//!
//! Units: wavelengths in nm; a spectral radiance in W m^-2 sr^-1 nm^-1 gives, through
//! [`Spectrum::luminance`], a luminance in cd/m^2 with the maximum luminous efficacy
//! [`LUMINOUS_EFFICACY`] = 683 lm/W (CIE 15:2004 section 7.1; the SI definition of the candela).
//!
//! XYZ here is absolute CIE 1931 XYZ with `Y` the luminance (or any common scale of it). The RGB
//! encodings are *colorimetric*: a colour stays the colour it is, so a CIE D65 spectrum is neutral
//! in sRGB and slightly blue in ACES2065-1 (whose white is near D60). Where a renderer wants its
//! D65 white to stay neutral in ACES, [`AcesAdaptation::BradfordFromD65`] says so explicitly.

mod cie1931;

use crate::error::{Error, Range};

/// Maximum luminous efficacy `K_m` = 683 lm/W, the factor between radiometric and photometric
/// quantities (CIE 15:2004 section 7.1; `Y = K_m int ybar(lambda) L(lambda) d lambda`).
pub const LUMINOUS_EFFICACY: f64 = 683.0;

/// First wavelength of the colour matching functions, nm.
pub const CMF_START_NM: f64 = 360.0;
/// Last wavelength of the colour matching functions, nm.
pub const CMF_END_NM: f64 = 830.0;

/// The CIE 1931 2-degree colour matching functions `[xbar, ybar, zbar]` at 1 nm from 360 to
/// 830 nm (CIE 018:2019 / CIE 15:2004 table T.4, via CVRL `ciexyz31_1.csv`).
pub fn cmf_table() -> &'static [[f64; 3]; 471] {
    &cie1931::CIE1931_2DEG
}

/// `[xbar, ybar, zbar]` at `lambda_nm`, linearly interpolated in the 1 nm table; zero outside
/// 360..=830 nm.
///
/// ```
/// let [_, ybar, _] = skylum::colour::cmf(555.0);
/// assert_eq!(ybar, 1.0);
/// ```
pub fn cmf(lambda_nm: f64) -> [f64; 3] {
    if !(CMF_START_NM..=CMF_END_NM).contains(&lambda_nm) {
        return [0.0; 3];
    }
    let t = lambda_nm - CMF_START_NM;
    let i = (t.floor() as usize).min(469);
    let f = t - i as f64;
    let (a, b) = (cie1931::CIE1931_2DEG[i], cie1931::CIE1931_2DEG[i + 1]);
    [
        a[0] + f * (b[0] - a[0]),
        a[1] + f * (b[1] - a[1]),
        a[2] + f * (b[2] - a[2]),
    ]
}

/// A spectrum sampled on a regular wavelength grid, linearly interpolated between samples and
/// zero outside them. The unit is the caller's (skylum's sky and sun spectra are spectral
/// radiance, W m^-2 sr^-1 nm^-1).
#[derive(Debug, Clone, PartialEq)]
pub struct Spectrum {
    start_nm: f64,
    step_nm: f64,
    values: Vec<f64>,
}

impl Spectrum {
    /// Samples `values` at `start_nm + i step_nm`. Needs a finite start, a positive finite step
    /// and at least two samples.
    pub fn new(start_nm: f64, step_nm: f64, values: Vec<f64>) -> Result<Self, Error> {
        if !start_nm.is_finite() {
            return Err(Error::out_of_range(
                "spectrum start",
                start_nm,
                Range::finite("nm"),
            ));
        }
        if !Range::above(0.0, "nm").contains(step_nm) {
            return Err(Error::out_of_range(
                "spectrum step",
                step_nm,
                Range::above(0.0, "nm"),
            ));
        }
        if values.len() < 2 {
            return Err(Error::Invalid {
                parameter: "spectrum".into(),
                value: format!("{} sample(s)", values.len()),
                expected: "at least two samples".into(),
            });
        }
        Ok(Self {
            start_nm,
            step_nm,
            values,
        })
    }

    /// `f(lambda)` sampled at `start_nm, start_nm + step_nm, ...` up to `end_nm` (inclusive, to a
    /// rounding error).
    pub fn from_fn(
        start_nm: f64,
        end_nm: f64,
        step_nm: f64,
        f: impl FnMut(f64) -> f64,
    ) -> Result<Self, Error> {
        if !(end_nm.is_finite() && end_nm > start_nm) {
            return Err(Error::out_of_range(
                "spectrum end",
                end_nm,
                Range::above(start_nm, "nm"),
            ));
        }
        if !Range::above(0.0, "nm").contains(step_nm) {
            return Err(Error::out_of_range(
                "spectrum step",
                step_nm,
                Range::above(0.0, "nm"),
            ));
        }
        let n = ((end_nm - start_nm) / step_nm + 1e-9).floor() as usize + 1;
        let values = (0..n)
            .map(|i| start_nm + i as f64 * step_nm)
            .map(f)
            .collect();
        Self::new(start_nm, step_nm, values)
    }

    /// First wavelength, nm.
    pub fn start_nm(&self) -> f64 {
        self.start_nm
    }

    /// Sample spacing, nm.
    pub fn step_nm(&self) -> f64 {
        self.step_nm
    }

    /// Last wavelength, nm.
    pub fn end_nm(&self) -> f64 {
        self.start_nm + (self.values.len() - 1) as f64 * self.step_nm
    }

    /// The samples.
    pub fn values(&self) -> &[f64] {
        &self.values
    }

    /// The wavelengths of the samples, nm.
    pub fn wavelengths(&self) -> impl Iterator<Item = f64> + '_ {
        (0..self.values.len()).map(|i| self.start_nm + i as f64 * self.step_nm)
    }

    /// The value at `lambda_nm`, linearly interpolated; zero outside the grid.
    pub fn at(&self, lambda_nm: f64) -> f64 {
        let t = (lambda_nm - self.start_nm) / self.step_nm;
        let last = (self.values.len() - 1) as f64;
        if !(0.0..=last).contains(&t) {
            // Within a rounding error of the ends counts as the end.
            if t < 0.0 && t > -1e-9 {
                return self.values[0];
            }
            if t > last && t < last + 1e-9 {
                return self.values[self.values.len() - 1];
            }
            return 0.0;
        }
        let i = (t.floor() as usize).min(self.values.len() - 2);
        let f = t - i as f64;
        self.values[i] + f * (self.values[i + 1] - self.values[i])
    }

    /// The spectrum resampled (by linear interpolation) at `start_nm..=end_nm` in `step_nm`.
    pub fn resample(&self, start_nm: f64, end_nm: f64, step_nm: f64) -> Result<Self, Error> {
        Self::from_fn(start_nm, end_nm, step_nm, |l| self.at(l))
    }

    /// Every sample multiplied by `k`.
    pub fn scaled(mut self, k: f64) -> Self {
        for v in &mut self.values {
            *v *= k;
        }
        self
    }

    /// `int S(lambda) d lambda` over the grid, by the trapezoidal rule (exact for the linear
    /// interpolation between samples).
    pub fn integral(&self) -> f64 {
        let n = self.values.len();
        let inner: f64 = self.values[1..n - 1].iter().sum();
        self.step_nm * (inner + 0.5 * (self.values[0] + self.values[n - 1]))
    }

    /// `int S(lambda) [xbar, ybar, zbar](lambda) d lambda` (CIE 15:2004 eq. 7.1 without the
    /// constant): the trapezoidal rule at 1 nm over the part of 360..=830 nm the spectrum covers,
    /// with the spectrum linearly interpolated and the colour matching functions tabulated at 1
    /// nm (CIE 15:2004 section 7.1 recommends 1 nm; the table's own interval).
    pub fn tristimulus(&self) -> [f64; 3] {
        let lo = self.start_nm.max(CMF_START_NM);
        let hi = self.end_nm().min(CMF_END_NM);
        if hi <= lo {
            return [0.0; 3];
        }
        // 1 nm nodes from lo to hi, plus the ends when they are not whole nanometres.
        let mut nodes = vec![lo];
        let mut l = lo.floor() + 1.0;
        while l < hi - 1e-9 {
            nodes.push(l);
            l += 1.0;
        }
        nodes.push(hi);
        let f = |l: f64| {
            let s = self.at(l);
            let c = cmf(l);
            [s * c[0], s * c[1], s * c[2]]
        };
        let mut acc = [0.0; 3];
        let mut prev = f(nodes[0]);
        for w in nodes.windows(2) {
            let next = f(w[1]);
            let h = 0.5 * (w[1] - w[0]);
            for k in 0..3 {
                acc[k] += h * (prev[k] + next[k]);
            }
            prev = next;
        }
        acc
    }

    /// Absolute XYZ, `683 lm/W x` [`Spectrum::tristimulus`]: for a spectral radiance in
    /// W m^-2 sr^-1 nm^-1, `Y` is the luminance in cd/m^2.
    pub fn xyz(&self) -> [f64; 3] {
        let t = self.tristimulus();
        [
            LUMINOUS_EFFICACY * t[0],
            LUMINOUS_EFFICACY * t[1],
            LUMINOUS_EFFICACY * t[2],
        ]
    }

    /// `683 lm/W x int ybar S d lambda`: luminance in cd/m^2 for a spectral radiance.
    pub fn luminance(&self) -> f64 {
        self.xyz()[1]
    }

    /// CIE 1931 chromaticity `[x, y]` of the spectrum.
    pub fn chromaticity(&self) -> [f64; 2] {
        xyz_to_xy(self.tristimulus())
    }
}

/// `XYZ -> [x, y]`, `x = X / (X + Y + Z)`, `y = Y / (X + Y + Z)` (CIE 15:2004 eq. 7.3).
pub fn xyz_to_xy(xyz: [f64; 3]) -> [f64; 2] {
    let s = xyz[0] + xyz[1] + xyz[2];
    [xyz[0] / s, xyz[1] / s]
}

pub use crate::sample::xyy_to_xyz;

/// First wavelength of the daylight basis, nm.
pub const DAYLIGHT_START_NM: f64 = 300.0;
/// Spacing of the daylight basis, nm.
pub const DAYLIGHT_STEP_NM: f64 = 10.0;

/// CIE daylight basis `S0`, 300..=830 nm in 10 nm steps (CIE 15:2004 table T.2; the same digits
/// as luxrender `skychroma_spect.h`, models.md section 3, and colour-science
/// `DATA_BASIS_FUNCTIONS_CIE_ILLUMINANT_D_SERIES`).
pub const DAYLIGHT_S0: [f64; 54] = [
    0.04, 6.0, 29.6, 55.3, 57.3, 61.8, 61.5, 68.8, 63.4, 65.8, 94.8, 104.8, 105.9, 96.8, 113.9,
    125.6, 125.5, 121.3, 121.3, 113.5, 113.1, 110.8, 106.5, 108.8, 105.3, 104.4, 100.0, 96.0, 95.1,
    89.1, 90.5, 90.3, 88.4, 84.0, 85.1, 81.9, 82.6, 84.9, 81.3, 71.9, 74.3, 76.4, 63.3, 71.7, 77.0,
    65.2, 47.7, 68.6, 65.0, 66.0, 61.0, 53.3, 58.9, 61.9,
];
/// CIE daylight basis `S1` (CIE 15:2004 table T.2), 300..=830 nm in 10 nm steps.
pub const DAYLIGHT_S1: [f64; 54] = [
    0.02, 4.5, 22.4, 42.0, 40.6, 41.6, 38.0, 42.4, 38.5, 35.0, 43.4, 46.3, 43.9, 37.1, 36.7, 35.9,
    32.6, 27.9, 24.3, 20.1, 16.2, 13.2, 8.6, 6.1, 4.2, 1.9, 0.0, -1.6, -3.5, -3.5, -5.8, -7.2,
    -8.6, -9.5, -10.9, -10.7, -12.0, -14.0, -13.6, -12.0, -13.3, -12.9, -10.6, -11.6, -12.2, -10.2,
    -7.8, -11.2, -10.4, -10.6, -9.7, -8.3, -9.3, -9.8,
];
/// CIE daylight basis `S2` (CIE 15:2004 table T.2), 300..=830 nm in 10 nm steps.
pub const DAYLIGHT_S2: [f64; 54] = [
    0.0, 2.0, 4.0, 8.5, 7.8, 6.7, 5.3, 6.1, 3.0, 1.2, -1.1, -0.5, -0.7, -1.2, -2.6, -2.9, -2.8,
    -2.6, -2.6, -1.8, -1.5, -1.3, -1.2, -1.0, -0.5, -0.3, 0.0, 0.2, 0.5, 2.1, 3.2, 4.1, 4.7, 5.1,
    6.7, 7.3, 8.6, 9.8, 10.2, 8.3, 9.6, 8.5, 7.0, 7.6, 8.0, 6.7, 5.2, 7.4, 6.8, 7.0, 6.4, 5.5, 6.1,
    6.5,
];

/// The weights `M1, M2` of the daylight basis for a chromaticity `x, y` (CIE 15:2004 eq. 3.5;
/// Preetham et al. 1999, appendix; the same coefficients as ebruneton `preetham.cc`):
/// `M = 0.0241 + 0.2562 x - 0.7341 y`, `M1 = (-1.3515 - 1.7703 x + 5.9114 y) / M`,
/// `M2 = (0.0300 - 31.4424 x + 30.0717 y) / M`.
///
/// CIE 15:2004 rounds `M1`, `M2` to three decimals for its tabulated D illuminants; skylum does
/// not (the sky's chromaticities are not on the daylight locus, and rounding would shift them).
pub fn daylight_m1_m2(x: f64, y: f64) -> (f64, f64) {
    let m = 0.0241 + 0.2562 * x - 0.7341 * y;
    let m1 = (-1.3515 - 1.7703 * x + 5.9114 * y) / m;
    let m2 = (0.0300 - 31.4424 * x + 30.0717 * y) / m;
    (m1, m2)
}

/// The relative spectrum `S0 + M1 S1 + M2 S2` of a chromaticity, 300..=830 nm in 10 nm
/// (CIE 15:2004 eq. 3.7), with `S(560 nm) = S0(560 nm) = 100` (S1 and S2 vanish there).
pub fn daylight_relative(x: f64, y: f64) -> Spectrum {
    let (m1, m2) = daylight_m1_m2(x, y);
    let values = (0..54)
        .map(|i| DAYLIGHT_S0[i] + m1 * DAYLIGHT_S1[i] + m2 * DAYLIGHT_S2[i])
        .collect();
    Spectrum::new(DAYLIGHT_START_NM, DAYLIGHT_STEP_NM, values).expect("54 samples")
}

/// The daylight spectrum of chromaticity `x, y` scaled to luminance `luminance`:
/// `L(lambda) = k (S0 + M1 S1 + M2 S2)` with `683 lm/W int ybar L d lambda = luminance`
/// (Preetham et al. 1999, section 3 and appendix; the integral as [`Spectrum::tristimulus`]).
/// For `luminance` in cd/m^2 the result is spectral radiance in W m^-2 sr^-1 nm^-1, 300..=830 nm
/// in 10 nm steps.
pub fn daylight_spectrum(x: f64, y: f64, luminance: f64) -> Spectrum {
    let rel = daylight_relative(x, y);
    let y_rel = rel.luminance();
    rel.scaled(luminance / y_rel)
}

/// Valid correlated colour temperatures of the CIE daylight locus (CIE 15:2004 eq. 3.3).
pub const DAYLIGHT_CCT_RANGE: Range = Range::closed(4000.0, 25000.0, "K");

/// Chromaticity of CIE daylight at correlated colour temperature `cct_k` (CIE 15:2004 eqs. 3.3,
/// 3.4): for 4000..=7000 K `x = -4.6070e9/T^3 + 2.9678e6/T^2 + 0.09911e3/T + 0.244063`, for
/// 7000..=25000 K `x = -2.0064e9/T^3 + 1.9018e6/T^2 + 0.24748e3/T + 0.237040`, and
/// `y = -3.000 x^2 + 2.870 x - 0.275`.
///
/// The nominal CCT of D65 is 6504 K (6500 K times 1.4388/1.4380, the change of `c2` in 1968,
/// CIE 15:2004 section 3.1); its locus point (0.31271, 0.32912) differs from the chromaticity
/// of the tabulated D65 spectrum, [`D65_XY`], in the fourth decimal.
pub fn daylight_locus(cct_k: f64) -> Result<[f64; 2], Error> {
    if !DAYLIGHT_CCT_RANGE.contains(cct_k) {
        return Err(Error::out_of_range("CCT", cct_k, DAYLIGHT_CCT_RANGE));
    }
    let t = cct_k;
    let x = if t <= 7000.0 {
        -4.6070e9 / t.powi(3) + 2.9678e6 / t.powi(2) + 0.09911e3 / t + 0.244063
    } else {
        -2.0064e9 / t.powi(3) + 1.9018e6 / t.powi(2) + 0.24748e3 / t + 0.237040
    };
    let y = -3.000 * x * x + 2.870 * x - 0.275;
    Ok([x, y])
}

/// Chromaticity of CIE standard illuminant D65, the one D65 white of skylum: `x = 0.3127,
/// y = 0.3290`, as ITU-R BT.709-6 (item 1.4) and IEC 61966-2-1:1999 (table 1) define the white of
/// Rec. 709 / sRGB, and as OpenEXR's default `chromaticities` and every sRGB file carry it.
///
/// CIE 15:2004 table T.3 gives the tabulated D65 spectrum's chromaticity to five decimals,
/// 0.31272, 0.32903; the four-decimal value is its rounding and is the one colour encodings are
/// built on. skylum used both once (the sky's white and the encoding's), so a D65 sky did not
/// encode neutral (R, G, B apart by 3e-4); now the sky's white ([`White::D65`]), [`SRGB_WHITE`]
/// and [`XYZ_TO_SRGB`] are all this constant.
pub const D65_XY: [f64; 2] = [0.3127, 0.3290];

/// A white: the chromaticity given to models that have luminance only (the CIE skies).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum White {
    /// CIE standard illuminant D65 ([`D65_XY`]); the default.
    #[default]
    D65,
    /// CIE daylight of a correlated colour temperature (K) on the daylight locus
    /// ([`daylight_locus`]).
    Daylight(f64),
}

impl White {
    /// CIE daylight at `cct_k` (validated to 4000..=25000 K).
    pub fn daylight(cct_k: f64) -> Result<Self, Error> {
        daylight_locus(cct_k)?;
        Ok(White::Daylight(cct_k))
    }

    /// Reads `D65` or a temperature such as `5500` or `5500K`.
    ///
    /// ```
    /// use skylum::colour::White;
    /// assert_eq!(White::parse("D65").unwrap(), White::D65);
    /// assert_eq!(White::parse("5500K").unwrap(), White::Daylight(5500.0));
    /// assert!(White::parse("3000").is_err());
    /// ```
    pub fn parse(text: &str) -> Result<Self, Error> {
        let t = text.trim();
        if t.eq_ignore_ascii_case("d65") {
            return Ok(White::D65);
        }
        let num = t.strip_suffix(['K', 'k']).unwrap_or(t);
        match num.parse::<f64>() {
            Ok(v) => White::daylight(v),
            Err(_) => Err(Error::Invalid {
                parameter: "white".into(),
                value: text.into(),
                expected: format!(
                    "D65 or a correlated colour temperature in K ({DAYLIGHT_CCT_RANGE})"
                ),
            }),
        }
    }

    /// The chromaticity `[x, y]`.
    pub fn chromaticity(&self) -> [f64; 2] {
        match self {
            White::D65 => D65_XY,
            White::Daylight(t) => daylight_locus(*t).expect("validated on construction"),
        }
    }

    /// A name for metadata: `D65` or `D(5500 K)`.
    pub fn name(&self) -> String {
        match self {
            White::D65 => "D65".into(),
            White::Daylight(t) => format!("CIE daylight {t} K"),
        }
    }

    /// The white's spectrum scaled to `luminance`, through the daylight basis
    /// ([`daylight_spectrum`]).
    pub fn spectrum(&self, luminance: f64) -> Spectrum {
        let [x, y] = self.chromaticity();
        daylight_spectrum(x, y, luminance)
    }
}

/// A 3x3 matrix, rows first.
pub type Mat3 = [[f64; 3]; 3];

/// `m v`.
#[inline]
pub fn mat3_mul_vec(m: &Mat3, v: [f64; 3]) -> [f64; 3] {
    [
        m[0][0] * v[0] + m[0][1] * v[1] + m[0][2] * v[2],
        m[1][0] * v[0] + m[1][1] * v[1] + m[1][2] * v[2],
        m[2][0] * v[0] + m[2][1] * v[1] + m[2][2] * v[2],
    ]
}

/// `a b`.
pub fn mat3_mul(a: &Mat3, b: &Mat3) -> Mat3 {
    let mut out = [[0.0; 3]; 3];
    for (i, row) in out.iter_mut().enumerate() {
        for (j, v) in row.iter_mut().enumerate() {
            *v = (0..3).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    out
}

/// The inverse of `m` (by the adjugate); `None` when `m` is singular.
pub fn mat3_inverse(m: &Mat3) -> Option<Mat3> {
    let c = |r: usize, s: usize| {
        let (r1, r2) = ((r + 1) % 3, (r + 2) % 3);
        let (s1, s2) = ((s + 1) % 3, (s + 2) % 3);
        m[r1][s1] * m[r2][s2] - m[r1][s2] * m[r2][s1]
    };
    let det = m[0][0] * c(0, 0) + m[0][1] * c(0, 1) + m[0][2] * c(0, 2);
    if det == 0.0 || !det.is_finite() {
        return None;
    }
    let mut out = [[0.0; 3]; 3];
    for (i, row) in out.iter_mut().enumerate() {
        for (j, v) in row.iter_mut().enumerate() {
            *v = c(j, i) / det;
        }
    }
    Some(out)
}

/// The `RGB -> XYZ` matrix of a colour space from its primaries' and white's chromaticities,
/// with the white at `Y = 1` (SMPTE RP 177-1993 section 3.3).
pub fn rgb_to_xyz_matrix(primaries: [[f64; 2]; 3], white: [f64; 2]) -> Mat3 {
    let col = |[x, y]: [f64; 2]| [x / y, 1.0, (1.0 - x - y) / y];
    let (r, g, b) = (col(primaries[0]), col(primaries[1]), col(primaries[2]));
    let p: Mat3 = [[r[0], g[0], b[0]], [r[1], g[1], b[1]], [r[2], g[2], b[2]]];
    let w = col(white);
    let s = mat3_mul_vec(&mat3_inverse(&p).expect("independent primaries"), w);
    [
        [p[0][0] * s[0], p[0][1] * s[1], p[0][2] * s[2]],
        [p[1][0] * s[0], p[1][1] * s[1], p[1][2] * s[2]],
        [p[2][0] * s[0], p[2][1] * s[1], p[2][2] * s[2]],
    ]
}

/// sRGB (ITU-R BT.709) primaries, `[x, y]` of R, G, B (IEC 61966-2-1:1999 table 1).
pub const SRGB_PRIMARIES: [[f64; 2]; 3] = [[0.64, 0.33], [0.30, 0.60], [0.15, 0.06]];
/// sRGB white: [`D65_XY`] (IEC 61966-2-1:1999 table 1).
pub const SRGB_WHITE: [f64; 2] = D65_XY;

/// `XYZ -> linear sRGB`: the inverse of the `RGB -> XYZ` matrix of the sRGB primaries and white
/// [`D65_XY`] (SMPTE RP 177-1993 section 3.3, [`rgb_to_xyz_matrix`]), in full double precision
/// (computed in exact rational arithmetic, then rounded to `f64`). IEC 61966-2-1:1999 eq. (5)
/// prints a four-decimal matrix (3.2406, -1.5372, -0.4986, ...), within 4e-4 of this one, that
/// sends D65 to `R, G, B = 0.99984, 1.00010, 1.00007`; this one sends it to `R = G = B` within
/// 1e-15.
#[allow(clippy::excessive_precision)]
pub const XYZ_TO_SRGB: Mat3 = [
    [3.2409699419045213, -1.5373831775700935, -0.4986107602930033],
    [-0.9692436362808798, 1.8759675015077206, 0.04155505740717561],
    [
        0.05563007969699361,
        -0.20397695888897657,
        1.0569715142428786,
    ],
];

/// Linear sRGB (no transfer curve: scene-linear, for HDR files) from absolute XYZ. The scale is
/// kept: `Y` in cd/m^2 gives RGB in cd/m^2.
#[inline]
pub fn xyz_to_linear_srgb(xyz: [f64; 3]) -> [f64; 3] {
    mat3_mul_vec(&XYZ_TO_SRGB, xyz)
}

/// ACES2065-1 (AP0) primaries (SMPTE ST 2065-1:2012 section 4.1.2).
pub const ACES_AP0_PRIMARIES: [[f64; 2]; 3] =
    [[0.7347, 0.2653], [0.0000, 1.0000], [0.0001, -0.0770]];
/// The ACES white (SMPTE ST 2065-1:2012 section 4.1.2; near CIE D60).
pub const ACES_WHITE: [f64; 2] = [0.32168, 0.33767];

/// `XYZ -> ACES2065-1`, the 10-decimal matrix of SMPTE ST 2065-1:2012 / AMPAS (the inverse of
/// the normative `ACES -> XYZ` matrix, as published in the ACES reference implementation
/// `ACESlib.Utilities_Color`). No chromatic adaptation is in it: the ACES white maps to
/// `R = G = B`.
#[allow(clippy::excessive_precision)]
pub const XYZ_TO_ACES2065_1: Mat3 = [
    [1.0498110175, 0.0000000000, -0.0000974845],
    [-0.4959030231, 1.3733130458, 0.0982400361],
    [0.0000000000, 0.0000000000, 0.9912520182],
];

/// The Bradford cone response matrix (Lam 1985; CIE 160:2004 / ICC.1 annex E).
#[allow(clippy::excessive_precision)]
pub const BRADFORD: Mat3 = [
    [0.8951, 0.2664, -0.1614],
    [-0.7502, 1.7135, 0.0367],
    [0.0389, -0.0685, 1.0296],
];

/// The von Kries transform in Bradford cone space that takes white `from` to white `to`
/// (chromaticities; `Y` kept): `M^-1 diag(rho_to / rho_from) M`.
pub fn bradford_adaptation(from: [f64; 2], to: [f64; 2]) -> Mat3 {
    let w = |[x, y]: [f64; 2]| [x / y, 1.0, (1.0 - x - y) / y];
    let a = mat3_mul_vec(&BRADFORD, w(from));
    let b = mat3_mul_vec(&BRADFORD, w(to));
    let d: Mat3 = [
        [b[0] / a[0], 0.0, 0.0],
        [0.0, b[1] / a[1], 0.0],
        [0.0, 0.0, b[2] / a[2]],
    ];
    let inv = mat3_inverse(&BRADFORD).expect("Bradford is invertible");
    mat3_mul(&inv, &mat3_mul(&d, &BRADFORD))
}

/// How XYZ reaches ACES2065-1.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum AcesAdaptation {
    /// None: the colorimetric encoding of SMPTE ST 2065-1 (a D65 spectrum comes out slightly
    /// blue, as it is relative to the ACES white). The default: a sky is a scene, not a display.
    #[default]
    None,
    /// Bradford adaptation from D65 ([`SRGB_WHITE`]) to the ACES white first, so that what is
    /// neutral in sRGB stays neutral (the practice of sRGB-to-ACES conversions).
    BradfordFromD65,
}

/// ACES2065-1 from absolute XYZ (scale kept), with the stated adaptation.
pub fn xyz_to_aces2065_1(xyz: [f64; 3], adaptation: AcesAdaptation) -> [f64; 3] {
    match adaptation {
        AcesAdaptation::None => mat3_mul_vec(&XYZ_TO_ACES2065_1, xyz),
        AcesAdaptation::BradfordFromD65 => {
            let m = mat3_mul(
                &XYZ_TO_ACES2065_1,
                &bradford_adaptation(SRGB_WHITE, ACES_WHITE),
            );
            mat3_mul_vec(&m, xyz)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64, tol: f64) -> bool {
        (a - b).abs() <= tol
    }

    #[test]
    fn cmf_table_landmarks() {
        // CVRL ciexyz31_1.csv: 360 nm first, ybar(555) = 1, 830 nm last.
        assert_eq!(cmf(360.0), [0.0001299, 3.917e-06, 0.0006061]);
        assert_eq!(cmf(555.0)[1], 1.0);
        assert_eq!(cmf(830.0), [1.251141e-06, 4.5181e-07, 0.0]);
        assert_eq!(cmf(359.9), [0.0; 3]);
        // Sums of the 1 nm table (equal-energy white is near x = y = 1/3).
        let s = cmf_table()
            .iter()
            .fold([0.0; 3], |a, r| [a[0] + r[0], a[1] + r[1], a[2] + r[2]]);
        assert!(close(s[0], 106.8655, 1e-3), "{s:?}");
        assert!(close(s[1], 106.8569, 1e-3), "{s:?}");
        assert!(close(s[2], 106.8923, 1e-3), "{s:?}");
        // Interpolation halfway.
        let m = cmf(555.5)[0];
        assert!(close(m, 0.5 * (0.5120501 + 0.5282959), 1e-15));
    }

    #[test]
    fn equal_energy_is_illuminant_e() {
        let e = Spectrum::from_fn(360.0, 830.0, 5.0, |_| 1.0).unwrap();
        let [x, y] = e.chromaticity();
        assert!(
            close(x, 1.0 / 3.0, 2e-4) && close(y, 1.0 / 3.0, 2e-4),
            "{x} {y}"
        );
        // 683 * int ybar = 683 * 106.857 lm/W for a flat 1 W m^-2 sr^-1 nm^-1.
        assert!(
            close(e.luminance(), 683.0 * 106.8569, 1.0),
            "{}",
            e.luminance()
        );
    }

    #[test]
    fn one_d65_white_encodes_neutral() {
        // The sky's D65 and the encoding's are one constant, and the matrix
        // sends it to R = G = B.
        assert_eq!(White::D65.chromaticity(), SRGB_WHITE);
        let [x, y] = D65_XY;
        let rgb = xyz_to_linear_srgb([x / y, 1.0, (1.0 - x - y) / y]);
        for c in rgb {
            assert!((c - 1.0).abs() < 1e-12, "{rgb:?}");
        }
        // The literal is the inverse of the matrix built from the primaries and the white, and
        // within 4e-4 of the four-decimal matrix printed in IEC 61966-2-1:1999 eq. (5).
        let inv = mat3_inverse(&rgb_to_xyz_matrix(SRGB_PRIMARIES, D65_XY)).unwrap();
        let iec = [
            [3.2406, -1.5372, -0.4986],
            [-0.9689, 1.8758, 0.0415],
            [0.0557, -0.2040, 1.0570],
        ];
        for i in 0..3 {
            for j in 0..3 {
                assert!((inv[i][j] - XYZ_TO_SRGB[i][j]).abs() < 1e-13);
                assert!((XYZ_TO_SRGB[i][j] - iec[i][j]).abs() <= 0.0004, "{i} {j}");
            }
        }
    }

    #[test]
    fn daylight_basis_reproduces_d65() {
        // The basis weighted for D65's chromaticity gives back that chromaticity.
        let [x, y] = daylight_relative(0.3127, 0.3290).chromaticity();
        assert!(close(x, 0.3127, 2e-4), "x {x}");
        assert!(close(y, 0.3290, 2e-4), "y {y}");
        // M1, M2 of the 6504 K locus point by CIE 15:2004 eq. 3.5, recomputed independently
        // (Python, from the printed formulas): -0.294470, -0.689214.
        let [lx, ly] = daylight_locus(6504.0).unwrap();
        let (m1, m2) = daylight_m1_m2(lx, ly);
        assert!(close(m1, -0.294470, 1e-6), "{m1}");
        assert!(close(m2, -0.689214, 1e-6), "{m2}");
    }

    #[test]
    fn daylight_locus_points() {
        // colour-science 0.4.7 CCT_to_xy_CIE_D(6504) = (0.31271406, 0.3291191).
        let [x, y] = daylight_locus(6504.0).unwrap();
        assert!(
            close(x, 0.31271406, 1e-8) && close(y, 0.3291191, 1e-7),
            "{x} {y}"
        );
        // D50 (5003 K): CIE 15:2004 table T.3 x = 0.34567, y = 0.35850 (tabulated spectrum).
        let [x, y] = daylight_locus(5003.0).unwrap();
        assert!(
            close(x, 0.34567, 2e-4) && close(y, 0.35850, 2e-4),
            "{x} {y}"
        );
        // D75 (7504 K): x = 0.29902, y = 0.31485.
        let [x, y] = daylight_locus(7504.0).unwrap();
        assert!(
            close(x, 0.29902, 2e-4) && close(y, 0.31485, 2e-4),
            "{x} {y}"
        );
        assert!(daylight_locus(3000.0).is_err());
        assert!(daylight_locus(f64::NAN).is_err());
    }

    #[test]
    fn daylight_spectrum_is_scaled_to_its_luminance() {
        let s = daylight_spectrum(0.28, 0.29, 5000.0);
        assert!(close(s.luminance(), 5000.0, 1e-9));
        let [x, y] = s.chromaticity();
        assert!(close(x, 0.28, 1e-3) && close(y, 0.29, 1e-3), "{x} {y}");
    }

    #[test]
    fn aces_matrix_matches_its_primaries() {
        let derived = mat3_inverse(&rgb_to_xyz_matrix(ACES_AP0_PRIMARIES, ACES_WHITE)).unwrap();
        for i in 0..3 {
            for j in 0..3 {
                assert!(
                    close(derived[i][j], XYZ_TO_ACES2065_1[i][j], 1e-8),
                    "{i}{j}"
                );
            }
        }
        let w = xyz_to_aces2065_1(xyy_to_xyz(0.32168, 0.33767, 1.0), AcesAdaptation::None);
        for c in w {
            assert!(close(c, 1.0, 1e-8), "{w:?}");
        }
        // With Bradford from D65, the sRGB white becomes the ACES white.
        let d65 = xyz_to_aces2065_1(
            xyy_to_xyz(0.3127, 0.3290, 1.0),
            AcesAdaptation::BradfordFromD65,
        );
        for c in d65 {
            assert!(close(c, 1.0, 1e-9), "{d65:?}");
        }
        // Without it, D65 is bluer than the ACES white.
        let raw = xyz_to_aces2065_1(xyy_to_xyz(0.3127, 0.3290, 1.0), AcesAdaptation::None);
        assert!(raw[2] > raw[0], "{raw:?}");
    }

    #[test]
    fn spectrum_interpolation_and_integral() {
        let s = Spectrum::new(400.0, 10.0, vec![0.0, 10.0, 20.0]).unwrap();
        assert_eq!(s.end_nm(), 420.0);
        assert_eq!(s.at(405.0), 5.0);
        assert_eq!(s.at(399.0), 0.0);
        assert_eq!(s.at(421.0), 0.0);
        assert_eq!(s.integral(), 200.0);
        assert!(Spectrum::new(400.0, 0.0, vec![1.0, 2.0]).is_err());
        assert!(Spectrum::new(400.0, 1.0, vec![1.0]).is_err());
        let r = s.resample(400.0, 420.0, 5.0).unwrap();
        assert_eq!(r.values(), &[0.0, 5.0, 10.0, 15.0, 20.0]);
    }

    #[test]
    fn white_parsing() {
        assert_eq!(White::default().chromaticity(), D65_XY);
        assert!(White::parse("cool")
            .unwrap_err()
            .to_string()
            .contains("white"));
        let w = White::parse("6504").unwrap().chromaticity();
        assert!(close(w[0], D65_XY[0], 1e-4) && close(w[1], D65_XY[1], 3e-4));
    }
}
