//! Hošek & Wilkie 2012, from the datasets of the authors' reference implementation.
//!
//! L. Hošek, A. Wilkie, *An Analytic Model for Full Spectral Sky-Dome Radiance*, ACM TOG 31(4)
//! (SIGGRAPH 2012); the sun from L. Hošek, A. Wilkie, *Adding a Solar-Radiance Function to the
//! Hošek-Wilkie Skylight Model*, IEEE CG&A 33(3) (2013). The model extends the Perez function
//! with a Mie term and a zenith glow (eq. (9)),
//!
//! `F(theta, gamma) = (1 + A e^(B / (cos theta + 0.01))) (C + D e^(E gamma) + F cos^2 gamma +
//! G chi(H, gamma) + I sqrt(cos theta))`, with
//! `chi(g, gamma) = (1 + cos^2 gamma) / (1 + g^2 - 2 g cos gamma)^(3/2)`,
//!
//! times a separately fitted radiance `L_M` (eq. (8)); the nine coefficients and `L_M` are
//! quintic Bézier interpolations in the solar elevation of fitted data at turbidities 1..10 and
//! albedos 0 and 1 ([`formula::cook`]).
//!
//! The data are those of the reference implementation `ArHosekSkyModel.c` v1.4a (3-clause BSD,
//! Copyright (c) 2012-2013 Lukas Hosek and Alexander Wilkie), built in (`crates/skylum/data/hosek/`,
//! with the licence and their provenance): three sets fitted separately,
//!
//! - `xyz` (the default): CIE 1931 XYZ, `683 lm/W x Y` the luminance in cd/m^2 (reference v1.1
//!   notes). Luminance and chromaticity come straight from the fitted tristimulus values, which
//!   the authors made from their spectral simulations through the CIE 2-degree observer;
//! - `rgb`: linear sRGB primaries, turned into XYZ by the IEC 61966-2-1 matrix
//!   ([`SRGB_TO_XYZ`]); what skylum used before it had the reference's own XYZ;
//! - `spectral`: 11 bands, 320..=720 nm in 40 nm, W m^-2 sr^-1 nm^-1, turned into XYZ by
//!   integrating the piecewise-linear spectrum against the CIE 1931 functions (360..=720 nm; the
//!   data stop at 720 nm, so about 0.1 % of `Y` and more of `X` beyond 720 nm is missing).
//!
//! Whatever `data` says, the spectra ([`HosekSky::spectral_radiance_at`]) come from the spectral
//! set, and so does the sun ([`HosekSky::sun_disc`]: the solar radiance function times the
//! limb darkening, spread over the reference's disc of radius 0.255 deg).
//!
//! Every parameter is validated (turbidity 1..=10, albedo 0..=1, solar elevation 0..=90 deg):
//! the reference code reads outside its tables otherwise.

mod data;
pub mod formula;
pub(crate) mod kernel;
pub mod sun;
#[cfg(test)]
mod tests;

use super::{
    Domain, FitLevel, FitParam, FitScan, FitSearch, FitSpace, ModelInfo, ParamInfo, Spectra,
    ZenithLevel,
};
use crate::angles::{SkyDirection, Sun};
use crate::diagnostics::{Diagnostic, DiagnosticKind};
use crate::error::{Error, Range};
use crate::sample::SkySample;
use crate::spec::SpecParams;
use crate::sunlight::SunDisc;
use formula::Channel;

pub use data::BANDS;

const NAME: &str = "hosek";

/// Valid turbidity: the fitted range of the model's data, 1..=10 (the reference C code reads
/// outside its tables below 1 and above 10).
pub const TURBIDITY_RANGE: Range = Range::closed(1.0, 10.0, "");
/// Valid ground albedo.
pub const ALBEDO_RANGE: Range = Range::closed(0.0, 1.0, "");
/// Valid solar elevation, degrees.
pub const ELEVATION_RANGE_DEG: Range = Range::closed(0.0, 90.0, "deg");

/// Luminous efficacy of the tristimulus `Y` (lm/W): luminance = 683 `Y` (reference v1.1 notes;
/// `references/models.md` section 5, "Units").
pub const LUMINOUS_EFFICACY: f64 = 683.0;

/// The wavelengths of the spectral set's bands, nm.
pub const BAND_NM: [f64; BANDS] = [
    320.0, 360.0, 400.0, 440.0, 480.0, 520.0, 560.0, 600.0, 640.0, 680.0, 720.0,
];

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

/// Which of the reference's datasets gives luminance and chromaticity.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Data {
    /// The CIE XYZ set (the default).
    Xyz,
    /// The RGB set, through the sRGB matrix.
    Rgb,
    /// The spectral set, through the CIE 1931 functions.
    Spectral,
}

impl Data {
    /// The word in specs.
    pub fn name(self) -> &'static str {
        match self {
            Data::Xyz => "xyz",
            Data::Rgb => "rgb",
            Data::Spectral => "spectral",
        }
    }
}

/// `int [xbar, ybar, zbar](lambda) h_b(lambda) d lambda` for the hat function `h_b` of each band
/// (1 at its wavelength, 0 at the next ones), by [`crate::colour::Spectrum::tristimulus`]: the
/// linear map from the eleven band radiances to the tristimulus values of their
/// piecewise-linear spectrum, times 683 lm/W.
fn spectral_to_xyz() -> &'static [[f64; BANDS]; 3] {
    static W: std::sync::OnceLock<[[f64; BANDS]; 3]> = std::sync::OnceLock::new();
    W.get_or_init(|| {
        let mut w = [[0.0; BANDS]; 3];
        for b in 0..BANDS {
            let mut unit = vec![0.0; BANDS];
            unit[b] = 1.0;
            let t = crate::colour::Spectrum::new(320.0, 40.0, unit)
                .expect("a valid grid")
                .tristimulus();
            for k in 0..3 {
                w[k][b] = LUMINOUS_EFFICACY * t[k];
            }
        }
        w
    })
}

/// `m v`, the sums in the order of `v`.
fn mat_vec<const N: usize>(m: &[[f64; N]; 3], v: &[f64; N]) -> [f64; 3] {
    std::array::from_fn(|k| (0..N).fold(0.0, |acc, n| acc + m[k][n] * v[n]))
}

/// The Hošek-Wilkie model at one turbidity and ground albedo.
#[derive(Debug, Clone, PartialEq)]
pub struct Hosek {
    turbidity: f64,
    albedo: f64,
    data: Data,
}

impl Hosek {
    /// The model at turbidity `T` (1..=10) and ground albedo (0..=1), with luminance and
    /// chromaticity from the XYZ set.
    ///
    /// ```
    /// use skylum::models::hosek::Hosek;
    /// let m = Hosek::new(3.0, 0.1).unwrap();
    /// assert_eq!(m.spec(), "hosek:T=3,albedo=0.1");
    /// assert!(Hosek::new(11.0, 0.1).is_err());
    /// assert!(Hosek::new(3.0, -0.1).is_err());
    /// ```
    pub fn new(turbidity: f64, albedo: f64) -> Result<Self, Error> {
        Self::with_data(turbidity, albedo, Data::Xyz)
    }

    /// The model with luminance and chromaticity from the dataset `data`.
    pub fn with_data(turbidity: f64, albedo: f64, data: Data) -> Result<Self, Error> {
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
        Ok(Self {
            turbidity,
            albedo,
            data,
        })
    }

    /// Reads `T`, `albedo` and `data` from a spec.
    pub(crate) fn from_params(p: &mut SpecParams) -> Result<Self, Error> {
        let t = p.required_number("T", &TURBIDITY_RANGE)?;
        let albedo = p.required_number("albedo", &ALBEDO_RANGE)?;
        let data = match p.choice("data", &["xyz", "rgb", "spectral"])? {
            Some("rgb") => Data::Rgb,
            Some("spectral") => Data::Spectral,
            _ => Data::Xyz,
        };
        Self::with_data(t, albedo, data)
    }

    /// Turbidity.
    pub fn turbidity(&self) -> f64 {
        self.turbidity
    }

    /// Ground albedo.
    pub fn albedo(&self) -> f64 {
        self.albedo
    }

    /// The dataset of luminance and chromaticity.
    pub fn data(&self) -> Data {
        self.data
    }

    /// The canonical spec, e.g. `hosek:T=3,albedo=0.1` (`data` only where it is not `xyz`).
    pub fn spec(&self) -> String {
        let mut s = format!("{NAME}:T={},albedo={}", self.turbidity, self.albedo);
        if self.data != Data::Xyz {
            s.push_str(",data=");
            s.push_str(self.data.name());
        }
        s
    }

    /// The sky for one sun. The solar elevation (`90 deg` minus the zenith angle) is checked
    /// against 0..=90 deg.
    pub fn at(&self, sun: Sun) -> Result<HosekSky, Error> {
        let el_deg = sun.altitude().to_degrees();
        if !ELEVATION_RANGE_DEG.contains(el_deg) {
            return Err(Error::out_of_range(
                "hosek: solar elevation",
                el_deg,
                ELEVATION_RANGE_DEG,
            ));
        }
        let elevation = sun.altitude().clamp(0.0, std::f64::consts::FRAC_PI_2);
        let (t, a) = (self.turbidity, self.albedo);
        let tristimulus_set = match self.data {
            Data::Rgb => &data::RGB_SET,
            _ => &data::XYZ_SET,
        };
        let mut sky = HosekSky {
            model: self.clone(),
            sun,
            channels: std::array::from_fn(|c| formula::cook(tristimulus_set, c, t, a, elevation)),
            bands: std::array::from_fn(|b| formula::cook(&data::SPECTRAL_SET, b, t, a, elevation)),
            zenith_luminance: 1.0,
        };
        let ts = sun.zenith();
        sky.zenith_luminance = sky.xyz_angles(1.0, ts, ts.cos())[1];
        Ok(sky)
    }
}

/// The Hošek-Wilkie sky for one sun.
#[derive(Debug, Clone, PartialEq)]
pub struct HosekSky {
    model: Hosek,
    sun: Sun,
    /// The XYZ or RGB set's channels (unused with `data=spectral`).
    channels: [Channel; 3],
    /// The spectral set's bands.
    bands: [Channel; BANDS],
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

    /// The three channels of the XYZ or RGB set in the reference's units, for the view zenith
    /// angle `theta` and angle to the sun `gamma` (radians): `arhosek_tristim_skymodel_radiance`
    /// of the set `data` names (`xyz` for `data=spectral`, whose luminance does not use it).
    pub fn tristimulus_angles(&self, theta: f64, gamma: f64) -> [f64; 3] {
        let (ct, cg) = (theta.cos(), gamma.cos());
        self.channels.map(|c| c.radiance_at(ct, gamma, cg))
    }

    /// Spectral radiance in the eleven bands ([`BAND_NM`]), W m^-2 sr^-1 nm^-1, for
    /// `cos theta`, `gamma`, `cos gamma`: `arhosekskymodel_radiance` at the bands' wavelengths.
    pub fn bands_at(&self, cos_theta: f64, gamma: f64, cos_gamma: f64) -> [f64; BANDS] {
        self.bands
            .map(|b| b.radiance_at(cos_theta, gamma, cos_gamma))
    }

    /// Absolute CIE XYZ (`Y` the luminance, cd/m^2) from the set `data` names.
    fn xyz_angles(&self, cos_theta: f64, gamma: f64, cos_gamma: f64) -> [f64; 3] {
        match self.model.data {
            Data::Spectral => mat_vec(
                spectral_to_xyz(),
                &self.bands_at(cos_theta, gamma, cos_gamma),
            ),
            _ => mat_vec(
                &self.tristimulus_to_xyz(),
                &self
                    .channels
                    .map(|c| c.radiance_at(cos_theta, gamma, cos_gamma)),
            ),
        }
    }

    /// The matrix from the three channels to absolute XYZ: `683 I` for the XYZ set, `683`
    /// [`SRGB_TO_XYZ`] for the RGB set.
    fn tristimulus_to_xyz(&self) -> [[f64; 3]; 3] {
        match self.model.data {
            Data::Rgb => SRGB_TO_XYZ.map(|r| r.map(|v| LUMINOUS_EFFICACY * v)),
            _ => std::array::from_fn(|i| {
                std::array::from_fn(|j| if i == j { LUMINOUS_EFFICACY } else { 0.0 })
            }),
        }
    }

    /// Luminance, relative luminance and chromaticity for `theta`, `gamma` (radians) and
    /// `cos gamma`.
    #[inline]
    pub fn sample_angles(&self, theta: f64, gamma: f64, cos_gamma: f64) -> SkySample {
        let xyz = self.xyz_angles(theta.cos(), gamma, cos_gamma);
        let lum = xyz[1];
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

    /// Spectral radiance (W m^-2 sr^-1 nm^-1) at each wavelength of `nms` in one direction,
    /// from the spectral set whatever `data` says: the bands interpolated as
    /// `arhosekskymodel_radiance` does ([`formula::interpolate_bands`]). The caller checks the
    /// wavelengths against 320..=720 nm ([`INFO`]`.spectra`).
    pub fn spectral_radiance_at(&self, dir: &SkyDirection, nms: &[f64]) -> Vec<f64> {
        let (gamma, cos_gamma) = self.sun.gamma_to(dir);
        let l = self.bands_at(dir.zenith().cos(), gamma, cos_gamma);
        nms.iter()
            .map(|&nm| formula::interpolate_bands(&l, nm))
            .collect()
    }

    /// The sun of the spectral set as a disc for environment maps: in each band the solar
    /// radiance function at the sun's elevation and the model's turbidity, times the mean
    /// limb darkening over the disc ([`sun::disc_mean`]), on the reference's disc of radius
    /// [`sun::SOLAR_RADIUS`]; XYZ by the CIE 1931 functions over the bands' piecewise-linear
    /// spectrum (320..=720 nm).
    pub fn sun_disc(&self) -> Result<SunDisc, Error> {
        let elevation = self.sun.altitude().clamp(0.0, std::f64::consts::FRAC_PI_2);
        let l = sun::disc_mean(self.model.turbidity, elevation);
        let spectrum = crate::colour::Spectrum::new(320.0, 40.0, l.to_vec())?;
        let xyz = spectrum.xyz();
        SunDisc::from_model(
            self.sun,
            sun::SOLAR_RADIUS,
            spectrum,
            xyz,
            "Hosek & Wilkie 2013 solar radiance with limb darkening",
        )
    }

    /// The bulk path's kernel ([`kernel`]): the channels of the set `data` names and their
    /// matrix into XYZ.
    pub(crate) fn kernel(&self) -> kernel::Kernels {
        let s = self.sun.direction().unit_vector();
        match self.model.data {
            Data::Spectral => kernel::Kernels::Spectral(kernel::Kernel::new(
                &self.bands,
                *spectral_to_xyz(),
                s,
                self.zenith_luminance,
            )),
            _ => kernel::Kernels::Tristimulus(kernel::Kernel::new(
                &self.channels,
                self.tristimulus_to_xyz(),
                s,
                self.zenith_luminance,
            )),
        }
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
        description: "ground albedo (every channel); interpolated linearly between the \
                      albedo 0 and 1 datasets",
    },
    ParamInfo {
        key: "data",
        unit: "",
        default: Some("xyz"),
        valid: "xyz | rgb | spectral",
        domain: Domain::Choice(&["xyz", "rgb", "spectral"]),
        slider: None,
        required: false,
        description: "the reference's dataset for luminance and chromaticity: its CIE XYZ fit \
                      (the default: the tristimulus values the authors derived from their \
                      spectra, so Y is the luminance with nothing converted), its RGB fit \
                      through the sRGB matrix, or its 11-band spectral fit through the CIE 1931 \
                      functions; spectra and the sun always come from the spectral set",
    },
];

const HOSEK_NOTES: &[&str] = &[
    "the datasets of the reference implementation ArHosekSkyModel.c v1.4a (3-clause BSD, \
     Hosek & Wilkie 2012-2013), built in: spectral (11 bands, 320..=720 nm), CIE XYZ, RGB, the \
     solar radiance function and limb darkening; skylum's cargo feature `hosek` (on by default)",
    "luminance = 683 lm/W x Y of the set `data` names (xyz by default); the three sets are \
     separate fits: at T = 10, albedo 1 the RGB set's Y is 3.7 % below the XYZ set's",
    "spectra (eval --spectral, Sky.spectrum): the spectral set, linear between its bands, \
     320..=720 nm",
    "own sun (envmap --sun): the spectral set's solar radiance at the sun's elevation and T, \
     times the disc's mean limb darkening, on a disc of radius 0.255 deg (the reference's)",
    "sun elevation 0..=90 deg (sun zenith 0..=90); view zenith 0..=90 deg",
    "diagnostics: non-positive zenith luminance, negative values in a direction",
];

/// This model in the catalogue ([`crate::models::catalogue`]).
pub const INFO: ModelInfo = ModelInfo {
    name: "hosek",
    summary: "Hosek & Wilkie analytic sky-dome radiance: luminance and chromaticity from \
              the reference's XYZ, RGB or spectral data, spectra and the sun",
    source: "L. Hosek, A. Wilkie, An Analytic Model for Full Spectral Sky-Dome \
             Radiance, ACM TOG 31(4), SIGGRAPH 2012",
    colour: true,
    example: "hosek:T=3,albedo=0.1",
    params: HOSEK_PARAMS,
    notes: HOSEK_NOTES,
    spectra: Some(Spectra {
        first_nm: 320.0,
        last_nm: 720.0,
        source: "the spectral dataset of the reference implementation (11 bands, 320..=720 nm \
                 in 40 nm), linear between bands",
    }),
    fit: Some(HOSEK_FIT),
};

/// What `fit` varies: turbidity and ground albedo over the whole of the data's fitted range
/// (T 1..10, albedo 0..1; the model is linear in albedo between its two datasets and piecewise
/// linear in T between integers, so a scan every 0.5 in T and 0.1 in albedo brackets every
/// minimum of a smooth target), refined by Nelder-Mead ([`crate::fit::fit_model`]); the level
/// is the model's own radiance (683 lm/W x Y).
const HOSEK_FIT: FitSpace = FitSpace {
    params: &[
        FitParam {
            key: "T",
            min: 1.0,
            max: 10.0,
            scan: FitScan::Step {
                step: 0.5,
                log: false,
            },
            tolerance: 1e-4,
            note: "turbidity over the data's fitted range",
        },
        FitParam {
            key: "albedo",
            min: 0.0,
            max: 1.0,
            scan: FitScan::Step {
                step: 0.1,
                log: false,
            },
            tolerance: 1e-4,
            note: "ground albedo over the data's range",
        },
    ],
    default_free: 2,
    level: FitLevel::Own,
    search: FitSearch::Scan,
    base: "hosek:T=3,albedo=0.1",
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

    /// `T` and `albedo` replaced; the dataset kept.
    fn fitted(&self, values: &[f64], _level: Option<ZenithLevel>) -> Result<Self, Error> {
        Hosek::with_data(values[0], values[1], self.data)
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

    /// The eleven bands of the spectral set, linear between their centres
    /// ([`HosekSky::spectral_radiance_at`]).
    fn own_spectral_radiance(&self, dir: &SkyDirection, nms: &[f64]) -> Option<Vec<f64>> {
        Some(self.spectral_radiance_at(dir, nms))
    }

    /// The solar radiance function with its limb darkening ([`HosekSky::sun_disc`]).
    fn own_sun_disc(&self) -> Option<Result<SunDisc, Error>> {
        Some(self.sun_disc())
    }

    fn ground_albedo(&self) -> Option<f64> {
        Some(self.model().albedo())
    }

    /// The extended Perez form in the Perez block loop ([`kernel::Kernel`]): three channels
    /// (the XYZ or RGB set) or eleven bands (the spectral set).
    fn bulk<'a, V: crate::kernel::BulkVisitor<'a>>(&'a self, v: V) -> V::Out {
        match self.kernel() {
            kernel::Kernels::Tristimulus(k) => v.perez(k),
            kernel::Kernels::Spectral(k) => v.perez(k),
        }
    }
}
