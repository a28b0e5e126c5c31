//! Hošek & Wilkie 2012, through the `hw-skymodel` crate.
//!
//! L. Hošek, A. Wilkie, *An Analytic Model for Full Spectral Sky-Dome Radiance*, ACM TOG 31(4)
//! (SIGGRAPH 2012). The model extends the Perez function with a Mie term and a zenith glow,
//!
//! `F(theta, gamma) = (1 + A e^(B / (cos theta + 0.01))) (C + D e^(E gamma) + F cos^2 gamma +
//! G chi(H, gamma) + I sqrt(cos theta))`, with
//! `chi(g, gamma) = (1 + cos^2 gamma) / (1 + g^2 - 2 g cos gamma)^(3/2)`,
//!
//! times a separately fitted radiance `L_M`; the nine coefficients and
//! `L_M` are quintic Bézier interpolations in the solar elevation of fitted data at turbidities
//! 1..10 and albedos 0 and 1 (`references/models.md` section 5).
//!
//! The fitted data and the evaluation come from the crates.io crate `hw-skymodel` 0.1.1 (a Rust
//! port of the authors' BSD-licensed `ArHosekSkyModel.c` v1.4a, RGB datasets only, in `f32`).
//! It gives radiance in three channels with linear sRGB primaries; skylum turns them into:
//!
//! - luminance `L = 683 lm/W x Y`, `Y = 0.2126 R + 0.7152 G + 0.0722 B` (the `Y` row of the sRGB
//!   to XYZ matrix; the reference's tristimulus output is in units where `683 Y` is the luminance,
//!   `references/models.md` section 5);
//! - chromaticity `x = X / (X + Y + Z)`, `y = Y / (X + Y + Z)` through the sRGB to XYZ matrix of
//!   IEC 61966-2-1:1999 ([`SRGB_TO_XYZ`]).
//!
//! The RGB and XYZ datasets of the reference are separate fits, so `Y` from the RGB fit differs
//! from the reference's own XYZ fit: by 0.01-0.25 % at the test vectors of models.md, and by
//! 3.7 % at `T = 10`, albedo 1 (see the tests).
//!
//! skylum validates every parameter before calling the crate (turbidity 1..=10, albedo 0..=1,
//! solar elevation 0..=90 deg) and maps any error the crate could still return to a skylum
//! [`Error`]; the crate never panics on validated input. The model has no solar disc.

use super::{Domain, ModelInfo, ParamInfo};
use crate::angles::{SkyDirection, Sun};
use crate::diagnostics::{Diagnostic, DiagnosticKind};
use crate::error::{Error, Range};
use crate::sample::SkySample;
use crate::spec::SpecParams;
use hw_skymodel::rgb::{Channel, SkyParams, SkyState};

const NAME: &str = "hosek";

/// Valid turbidity: the fitted range of the model's data, 1..=10 (the reference C code reads
/// outside its tables below 1).
pub const TURBIDITY_RANGE: Range = Range::closed(1.0, 10.0, "");
/// Valid ground albedo.
pub const ALBEDO_RANGE: Range = Range::closed(0.0, 1.0, "");
/// Valid solar elevation, degrees.
pub const ELEVATION_RANGE_DEG: Range = Range::closed(0.0, 90.0, "deg");

/// Luminous efficacy of the tristimulus `Y` (lm/W): luminance = 683 `Y`
/// (`references/models.md` section 5, "Units").
pub const LUMINOUS_EFFICACY: f64 = 683.0;

/// Linear sRGB to CIE 1931 XYZ (D65), IEC 61966-2-1:1999 section 5.2 (4-digit matrix).
pub const SRGB_TO_XYZ: [[f64; 3]; 3] = [
    [0.4124, 0.3576, 0.1805],
    [0.2126, 0.7152, 0.0722],
    [0.0193, 0.1192, 0.9505],
];

/// `XYZ` from linear sRGB through [`SRGB_TO_XYZ`].
pub fn srgb_to_xyz(rgb: [f64; 3]) -> [f64; 3] {
    let m = &SRGB_TO_XYZ;
    [0, 1, 2].map(|i| m[i][0] * rgb[0] + m[i][1] * rgb[1] + m[i][2] * rgb[2])
}

/// The Hošek-Wilkie model at one turbidity and ground albedo.
#[derive(Debug, Clone, PartialEq)]
pub struct Hosek {
    turbidity: f64,
    albedo: f64,
}

impl Hosek {
    /// The model at turbidity `T` (1..=10) and ground albedo (0..=1, the same in all three
    /// channels).
    ///
    /// ```
    /// use skylum::models::hosek::Hosek;
    /// let m = Hosek::new(3.0, 0.1).unwrap();
    /// assert_eq!(m.spec(), "hosek:T=3,albedo=0.1");
    /// assert!(Hosek::new(11.0, 0.1).is_err());
    /// assert!(Hosek::new(3.0, -0.1).is_err());
    /// ```
    pub fn new(turbidity: f64, albedo: f64) -> Result<Self, Error> {
        if !TURBIDITY_RANGE.contains(turbidity) {
            return Err(Error::out_of_range(
                format!("{NAME}:T"),
                turbidity,
                TURBIDITY_RANGE,
            ));
        }
        if !ALBEDO_RANGE.contains(albedo) {
            return Err(Error::out_of_range(
                format!("{NAME}:albedo"),
                albedo,
                ALBEDO_RANGE,
            ));
        }
        Ok(Self { turbidity, albedo })
    }

    /// Reads `T` and `albedo` from a spec.
    pub(crate) fn from_params(p: &mut SpecParams) -> Result<Self, Error> {
        let t = p.required_number("T", &TURBIDITY_RANGE)?;
        let albedo = p.required_number("albedo", &ALBEDO_RANGE)?;
        Self::new(t, albedo)
    }

    /// Turbidity.
    pub fn turbidity(&self) -> f64 {
        self.turbidity
    }

    /// Ground albedo.
    pub fn albedo(&self) -> f64 {
        self.albedo
    }

    /// The canonical spec, e.g. `hosek:T=3,albedo=0.1`.
    pub fn spec(&self) -> String {
        format!("{NAME}:T={},albedo={}", self.turbidity, self.albedo)
    }

    /// The sky for one sun. The solar elevation (`90 deg` minus the zenith angle) is checked
    /// against 0..=90 deg here, before the crate sees it.
    pub fn at(&self, sun: Sun) -> Result<HosekSky, Error> {
        let elevation = sun.altitude();
        if !ELEVATION_RANGE_DEG.contains(elevation.to_degrees()) {
            return Err(Error::out_of_range(
                "hosek: solar elevation",
                elevation.to_degrees(),
                ELEVATION_RANGE_DEG,
            ));
        }
        // Rounding to f32 can carry pi/2 a few ulps past the crate's f32 bound; the value is
        // already validated, so keep it inside.
        let params = SkyParams {
            elevation: (elevation as f32).clamp(0.0, std::f32::consts::FRAC_PI_2),
            turbidity: (self.turbidity as f32).clamp(1.0, 10.0),
            albedo: [(self.albedo as f32).clamp(0.0, 1.0); 3],
        };
        let state = SkyState::new(&params).map_err(|e| Error::Invalid {
            parameter: "hosek".into(),
            value: self.spec(),
            expected: format!("parameters the Hosek-Wilkie data cover ({e})"),
        })?;
        let mut sky = HosekSky {
            model: self.clone(),
            sun,
            state,
            zenith_luminance: 1.0,
        };
        let theta_s = sun.zenith();
        sky.zenith_luminance = sky.luminance_of(sky.rgb_angles(0.0, theta_s));
        Ok(sky)
    }
}

/// The Hošek-Wilkie sky for one sun.
#[derive(Debug, Clone, PartialEq)]
pub struct HosekSky {
    model: Hosek,
    sun: Sun,
    state: SkyState,
    zenith_luminance: f64,
}

impl HosekSky {
    /// The model.
    pub fn model(&self) -> &Hosek {
        &self.model
    }

    /// The sun.
    pub fn sun(&self) -> Sun {
        self.sun
    }

    /// Zenith luminance, cd/m^2.
    pub fn zenith_luminance(&self) -> f64 {
        self.zenith_luminance
    }

    /// Radiance in the three channels (linear sRGB primaries, the reference's units) for a view
    /// zenith angle `theta` and angle to the sun `gamma`, radians, evaluated by `hw-skymodel` in
    /// `f32`.
    #[inline]
    pub fn rgb_angles(&self, theta: f64, gamma: f64) -> [f64; 3] {
        let (t, g) = (theta as f32, gamma as f32);
        [
            f64::from(self.state.radiance(t, g, Channel::R)),
            f64::from(self.state.radiance(t, g, Channel::G)),
            f64::from(self.state.radiance(t, g, Channel::B)),
        ]
    }

    /// [`HosekSky::rgb_angles`] with the three channels in one pass: the arithmetic of
    /// `hw-skymodel`'s `SkyState::radiance` (the formula in this module's documentation), in
    /// `f32` and in the crate's order, on its own coefficients (`SkyState::raw`), so the same
    /// bits; what the channels share (`cos gamma`, `cos theta`, `sqrt(cos theta)`) once instead
    /// of three times. For the bulk path.
    #[inline]
    pub(crate) fn rgb_fused(&self, theta: f64, gamma: f64) -> [f64; 3] {
        let (params, radiances) = self.state.raw();
        let (t, g) = (theta as f32, gamma as f32);
        let cos_gamma = g.cos();
        let cos_gamma2 = cos_gamma * cos_gamma;
        let cos_theta = t.cos().abs();
        let zenith = cos_theta.sqrt();
        std::array::from_fn(|c| {
            let p = &params[9 * c..9 * c + 9];
            let exp_m = (p[4] * g).exp();
            let mie_rhs = (1.0 + p[8] * p[8] - 2.0 * p[8] * cos_gamma).powf(1.5);
            let mie = (1.0 + cos_gamma2) / mie_rhs;
            let lhs = 1.0 + p[0] * (p[1] / (cos_theta + 0.01)).exp();
            let rhs = p[2] + p[3] * exp_m + p[5] * cos_gamma2 + p[6] * mie + p[7] * zenith;
            f64::from(radiances[c] * (lhs * rhs))
        })
    }

    /// [`HosekSky::sample_angles`] through [`HosekSky::rgb_fused`] (the same bits), as plain
    /// numbers for the bulk path: `(relative, luminance, x, y)`.
    #[inline]
    pub(crate) fn bulk_angles(&self, theta: f64, gamma: f64) -> [f64; 4] {
        let xyz = srgb_to_xyz(self.rgb_fused(theta, gamma));
        let lum = LUMINOUS_EFFICACY * xyz[1];
        let sum = xyz[0] + xyz[1] + xyz[2];
        [lum / self.zenith_luminance, lum, xyz[0] / sum, xyz[1] / sum]
    }

    fn luminance_of(&self, rgb: [f64; 3]) -> f64 {
        LUMINOUS_EFFICACY * srgb_to_xyz(rgb)[1]
    }

    /// Luminance, relative luminance and chromaticity for `theta`, `gamma` (radians). The
    /// signature is that of the other models' `sample_angles`; `cos_gamma` is not used, because
    /// the crate takes `gamma` and computes its cosine itself (in `f32`).
    #[inline]
    pub fn sample_angles(&self, theta: f64, gamma: f64, _cos_gamma: f64) -> SkySample {
        let xyz = srgb_to_xyz(self.rgb_angles(theta, gamma));
        let lum = LUMINOUS_EFFICACY * xyz[1];
        let sum = xyz[0] + xyz[1] + xyz[2];
        SkySample {
            luminance: Some(lum),
            relative: lum / self.zenith_luminance,
            chromaticity: Some([xyz[0] / sum, xyz[1] / sum]),
        }
    }

    /// The sky in one direction.
    #[inline]
    pub fn sample(&self, dir: &SkyDirection) -> SkySample {
        let (gamma, cos_gamma) = self.sun.gamma_to(dir);
        self.sample_angles(dir.zenith(), gamma, cos_gamma)
    }

    /// Findings independent of the direction: a non-positive zenith luminance.
    pub fn diagnostics(&self) -> Vec<Diagnostic> {
        let lz = self.zenith_luminance;
        if lz > 0.0 && lz.is_finite() {
            return Vec::new();
        }
        vec![Diagnostic {
            kind: DiagnosticKind::NonPositiveZenithLuminance,
            model: NAME,
            message: format!(
                "zenith luminance {lz} cd/m^2 at sun zenith {:.3} deg from {}",
                self.sun.zenith().to_degrees(),
                self.model.spec()
            ),
            direction: None,
        }]
    }
}

// The catalogue entry: parameters with their typed domains, notes, and the description.

const HOSEK_PARAMS: &[ParamInfo] = &[
    ParamInfo {
        key: "T",
        unit: "",
        default: None,
        valid: "1..=10",
        domain: Domain::Number {
            min: Some(1.0),
            min_open: false,
            max: Some(10.0),
            max_open: false,
            integer: false,
        },
        slider: None,
        required: true,
        description: "turbidity; the data are fitted at T = 1..10 and interpolated linearly \
                      between integers",
    },
    ParamInfo {
        key: "albedo",
        unit: "",
        default: None,
        valid: "0..=1",
        domain: Domain::Number {
            min: Some(0.0),
            min_open: false,
            max: Some(1.0),
            max_open: false,
            integer: false,
        },
        slider: None,
        required: true,
        description: "ground albedo (all three channels); interpolated linearly between the \
                      albedo 0 and 1 datasets",
    },
];

const HOSEK_NOTES: &[&str] = &[
    "through the crates.io crate hw-skymodel 0.1.1 (RGB datasets of ArHosekSkyModel.c v1.4a, \
     f32); skylum's cargo feature `hosek` (on by default)",
    "luminance = 683 lm/W x (0.2126 R + 0.7152 G + 0.0722 B); chromaticity through the \
     IEC 61966-2-1 sRGB to XYZ matrix. The RGB fit's Y differs from the reference's XYZ fit by \
     up to 0.25 % at its test vectors, 3.7 % at T = 10, albedo 1",
    "sun elevation 0..=90 deg (sun zenith 0..=90); no solar disc; view zenith 0..=90 deg",
    "diagnostics: non-positive zenith luminance, negative values in a direction",
];

/// This model in the catalogue ([`crate::models::catalogue`]).
pub const INFO: ModelInfo = ModelInfo {
    name: "hosek",
    summary: "Hosek & Wilkie analytic sky-dome radiance (RGB), as luminance and \
              chromaticity",
    source: "L. Hosek, A. Wilkie, An Analytic Model for Full Spectral Sky-Dome \
             Radiance, ACM TOG 31(4), SIGGRAPH 2012",
    colour: true,
    example: "hosek:T=3,albedo=0.1",
    params: HOSEK_PARAMS,
    notes: HOSEK_NOTES,
    spectra: None,
};

impl super::ModelKind for Hosek {
    type Sky = HosekSky;
    const INFOS: &'static [ModelInfo] = &[INFO];

    fn from_params(_name: &'static str, p: &mut SpecParams) -> Result<Self, Error> {
        Hosek::from_params(p)
    }

    fn name(&self) -> &'static str {
        NAME
    }

    fn spec(&self) -> String {
        Hosek::spec(self)
    }

    fn at(&self, sun: Sun) -> Result<HosekSky, Error> {
        Hosek::at(self, sun)
    }
}

impl super::SkyKind for HosekSky {
    /// A function of the view zenith angle and the angle to the sun only.
    fn mirror_symmetric(&self) -> bool {
        true
    }

    fn name(&self) -> &'static str {
        NAME
    }

    fn sun(&self) -> Sun {
        HosekSky::sun(self)
    }

    #[inline]
    fn sample(&self, dir: &SkyDirection) -> SkySample {
        HosekSky::sample(self, dir)
    }

    fn diagnostics(&self) -> Vec<Diagnostic> {
        HosekSky::diagnostics(self)
    }

    fn ground_albedo(&self) -> Option<f64> {
        Some(self.model().albedo())
    }

    /// Rows by [`HosekSky::sample`] per direction, blocks by [`HosekBlocks`].
    fn bulk<'a, V: crate::kernel::BulkVisitor<'a>>(&'a self, v: V) -> V::Out {
        v.own(HosekBlocks {
            sky: self,
            sun: self.sun().direction().unit_vector(),
        })
    }
}

/// Hosek-Wilkie over a block: the view vector from the fast `sin_cos`, `gamma` by the
/// half-angle form, the model's three channels in one pass of the crate's own `f32` arithmetic
/// ([`HosekSky::bulk_angles`], libm's `f32` functions: the same bits as its `sample` for the
/// same `gamma` in `f32`).
struct HosekBlocks<'a> {
    sky: &'a HosekSky,
    sun: [f64; 3],
}

impl crate::kernel::BlockEval for HosekBlocks<'_> {
    #[inline(always)]
    fn eval_block<M: crate::math::fastmath::Madd>(
        &self,
        zen: &[f64],
        az: &[f64],
        out: crate::bulk::Columns<'_>,
    ) {
        use crate::kernel::{gamma_between_1sqrt, BLOCK};
        use crate::math::fastmath;
        let n = zen.len().min(az.len()).min(out.len()).min(BLOCK);
        // The geometry in a pass of its own (it vectorises; the crate's libm calls below do
        // not), then the model per direction.
        let mut gamma = [0.0; BLOCK];
        for i in 0..n {
            let (st, ct) = fastmath::sin_cos_in::<M>(zen[i]);
            let (sa, ca) = fastmath::sin_cos_in::<M>(az[i]);
            gamma[i] = gamma_between_1sqrt::<M>(&[st * sa, st * ca, ct], &self.sun).0;
        }
        for i in 0..n {
            let [r, l, x, y] = self.sky.bulk_angles(zen[i], gamma[i]);
            out.relative[i] = r;
            out.luminance[i] = l;
            out.x[i] = x;
            out.y[i] = y;
        }
    }
}

impl crate::kernel::OwnBulk for HosekBlocks<'_> {
    /// The crate's own `f32` code per direction ([`HosekSky::sample`]), rows in parallel.
    fn evaluate_rows(&self, rows: &crate::bulk::ZenithRows, out: &mut [crate::bulk::BulkSample]) {
        crate::kernel::rows_each(rows, out, |d| self.sky.sample(d))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fused_channels_give_the_crate_bits() {
        let mut seed = 0x9e37_79b9_7f4a_7c15u64;
        let mut u = move || {
            seed ^= seed >> 12;
            seed ^= seed << 25;
            seed ^= seed >> 27;
            (seed.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
        };
        for (t, albedo, sz) in [(2.0, 0.0, 30.0), (6.5, 0.4, 80.0), (10.0, 1.0, 0.0)] {
            let sky = sky(t, albedo, 90.0 - sz);
            for _ in 0..20_000 {
                let (theta, gamma) = (
                    u() * std::f64::consts::FRAC_PI_2,
                    u() * std::f64::consts::PI,
                );
                let a = sky.rgb_angles(theta, gamma);
                let b = sky.rgb_fused(theta, gamma);
                assert_eq!(a.map(f64::to_bits), b.map(f64::to_bits), "{theta} {gamma}");
                let s = sky.sample_angles(theta, gamma, gamma.cos());
                let [rel, lum, x, y] = sky.bulk_angles(theta, gamma);
                let c = s.chromaticity.unwrap();
                assert_eq!(
                    [rel, lum, x, y],
                    [s.relative, s.luminance.unwrap(), c[0], c[1]]
                );
            }
        }
    }

    /// `references/models.md` section 5 test vectors: (T, albedo, elevation deg), then RGB at
    /// (theta 0, gamma 90 - el), (60, 30), (85, 120) deg, then XYZ at (60, 30).
    #[allow(clippy::type_complexity)]
    const VECTORS: [((f64, f64, f64), [[f64; 3]; 3], [f64; 3]); 4] = [
        (
            (2.0, 0.0, 30.0),
            [
                [1.29262, 2.66311, 5.6111],
                [5.31383, 8.46493, 13.3797],
                [9.93263, 15.2832, 18.8571],
            ],
            [7.6248, 8.14619, 13.8265],
        ),
        (
            (3.0, 0.3, 45.0),
            [
                [2.53525, 4.43185, 8.97707],
                [8.9302, 12.9136, 19.689],
                [13.6272, 20.0369, 26.8818],
            ],
            [11.807, 12.557, 20.4467],
        ),
        (
            (6.5, 0.1, 10.0),
            [
                [1.3871, 2.17096, 3.25398],
                [13.1651, 12.1049, 9.74904],
                [6.69677, 7.43104, 6.52366],
            ],
            [11.5337, 12.1317, 10.9295],
        ),
        (
            (10.0, 1.0, 80.0),
            [
                [97.7512, 92.5379, 83.6122],
                [53.7903, 59.1908, 55.0217],
                [31.2519, 29.639, 35.8741],
            ],
            [56.1376, 59.9384, 61.3024],
        ),
    ];

    fn sky(t: f64, albedo: f64, el: f64) -> HosekSky {
        Hosek::new(t, albedo)
            .unwrap()
            .at(Sun::from_degrees(90.0 - el, 0.0).unwrap())
            .unwrap()
    }

    #[test]
    fn rgb_matches_the_reference_vectors_to_f32_precision() {
        // The vectors carry 6 significant digits (rounding <= 5e-6 relative); the crate's f32
        // data match the C tables to ~6e-8 and f32 arithmetic (exp, powf, sqrt over a handful of
        // terms) adds a few 1e-7. Measured worst case: 3.4e-6. 1e-5 relative covers both and
        // still fails on any wrong coefficient, channel or angle.
        for ((t, a, el), rgbs, _) in VECTORS {
            let s = sky(t, a, el);
            let views = [(0.0, 90.0 - el), (60.0, 30.0), (85.0, 120.0)];
            for ((th, g), want) in views.into_iter().zip(rgbs) {
                let (th, g) = (f64::to_radians(th), f64::to_radians(g));
                let got = s.rgb_angles(th, g);
                for c in 0..3 {
                    let rel = (got[c] - want[c]).abs() / want[c];
                    assert!(rel < 1e-5, "T {t} a {a} el {el}: {got:?} vs {want:?}");
                }
            }
        }
    }

    #[test]
    fn luminance_against_the_xyz_vectors() {
        // Y from the RGB fit vs the reference's XYZ fit, measured relative differences:
        // +0.045 %, -0.009 %, +0.235 %, -3.66 %. The conversion itself is exact (the sRGB Y row);
        // the difference is between two separately fitted datasets, and grows at T = 10,
        // albedo 1. The tolerances are those differences rounded up, per vector.
        let tol = [1e-3, 1e-3, 4e-3, 4e-2];
        for (((t, a, el), _, xyz), tol) in VECTORS.into_iter().zip(tol) {
            let s = sky(t, a, el);
            let (th, g) = (60f64.to_radians(), 30f64.to_radians());
            let smp = s.sample_angles(th, g, g.cos());
            let lum = smp.luminance.unwrap();
            let want = LUMINOUS_EFFICACY * xyz[1];
            let rel = (lum - want) / want;
            assert!(rel.abs() < tol, "T {t}: L {lum} vs {want} ({rel:+.5})");
            // Chromaticity from the RGB against x, y of the XYZ vector (measured: within 0.006).
            let sum = xyz[0] + xyz[1] + xyz[2];
            let [x, y] = smp.chromaticity.unwrap();
            assert!((x - xyz[0] / sum).abs() < 0.01 && (y - xyz[1] / sum).abs() < 0.01);
        }
    }

    #[test]
    fn srgb_white_is_d65() {
        // IEC 61966-2-1: RGB (1, 1, 1) is D65, x = 0.3127, y = 0.3290.
        let [x, y, z] = srgb_to_xyz([1.0, 1.0, 1.0]);
        let s = x + y + z;
        assert!((x / s - 0.3127).abs() < 1e-4 && (y / s - 0.3290).abs() < 1e-4);
        assert!((y - 1.0).abs() < 1e-12);
    }

    #[test]
    fn ranges_are_skylum_errors() {
        let e = Hosek::new(0.5, 0.1).unwrap_err().to_string();
        assert!(e.contains("hosek:T") && e.contains("1..=10"), "{e}");
        let e = Hosek::new(3.0, 1.5).unwrap_err().to_string();
        assert!(e.contains("hosek:albedo") && e.contains("0..=1"), "{e}");
        assert!(Hosek::new(f64::NAN, 0.1).is_err());
        // The ends of every range work.
        for (t, a, sz) in [(1.0, 0.0, 0.0), (10.0, 1.0, 90.0), (10.0, 0.0, 0.0)] {
            let s = Hosek::new(t, a)
                .unwrap()
                .at(Sun::from_degrees(sz, 0.0).unwrap())
                .unwrap();
            assert!(s.zenith_luminance() > 0.0);
        }
    }

    #[test]
    fn zenith_is_relative_one() {
        let s = sky(3.0, 0.1, 35.0);
        let z = s.sample(&SkyDirection::ZENITH);
        assert!((z.relative - 1.0).abs() < 1e-12);
        assert!(s.diagnostics().is_empty());
    }
}
