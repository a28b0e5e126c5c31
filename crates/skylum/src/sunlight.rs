//! The sun: Preetham's spectral attenuation of sunlight, and the solar disc.
//!
//! Preetham et al. (1999, appendix A.1) attenuate the extraterrestrial solar spectral radiance
//! along the relative air mass `m` with five transmittances, wavelength `lambda` in micrometres
//! (all formulas and tables as transcribed in `references/models.md` section 3 from the original
//! sample code, as carried by Sunflow `SunSkyLight.java`, and ebruneton `preetham.cc`):
//!
//! - air mass (Kasten 1966): `m = 1 / (cos theta_s + 0.15 (93.885 - theta_s[deg])^-1.253)`;
//! - Rayleigh scattering: `tau_R = exp(-0.008735 m lambda^-4.08)`;
//! - aerosol (Angstrom): `tau_a = exp(-beta m lambda^-alpha)`, `alpha = 1.3`,
//!   `beta = 0.04608 T - 0.04586` (the sample code carries more digits,
//!   0.04608365822050 T - 0.04586025928522, which differ below 1e-8 at T = 2..10);
//! - ozone: `tau_o = exp(-m k_o(lambda) l)`, `l = 0.35 cm`;
//! - mixed gases: `tau_g = exp(-1.41 k_g m / (1 + 118.93 k_g m)^0.45)`;
//! - water vapour: `tau_wa = exp(-0.2385 k_wa w m / (1 + 20.07 k_wa w m)^0.45)`, `w = 2.0 cm`.
//!
//! The absorption coefficients `k_o`, `k_g`, `k_wa` (cm^-1) are tabulated at irregular
//! wavelengths and interpolated linearly, zero outside their tables (as the sample code's
//! `IrregularSpectralCurve`). The extraterrestrial spectrum is the sample code's table,
//! 380..=750 nm in 10 nm; times 100 it is spectral radiance in W m^-2 sr^-1 nm^-1 (the factor
//! Hosek & Wilkie apply to the same data; models.md section 3). Cross-check: over the solar disc
//! it gives an extraterrestrial illuminance of 128.1 klx, inside the 127.5..133.8 klx spread of
//! published luminous solar constants (models.md section 1), and 609 W/m^2 between 380 and 750 nm.
//!
//! The sun is a uniform disc (Preetham's model has no limb darkening) of angular radius
//! [`SOLAR_RADIUS`], 0.2667 deg (0.533 deg across), the value of the Prague sky model
//! (`PragueSkyModel.cpp`, 0.004654793 rad; models.md section 5).

use crate::angles::{SkyDirection, Sun};
use crate::colour::{xyz_to_xy, Spectrum};
use crate::error::{Error, Range};
use std::f64::consts::TAU;

/// Angular radius of the solar disc, radians (0.2667 deg; Prague sky model constant).
pub const SOLAR_RADIUS: f64 = 0.004654793;

/// First wavelength of the extraterrestrial table, nm.
pub const EXTRATERRESTRIAL_START_NM: f64 = 380.0;
/// Last wavelength of the extraterrestrial table, nm.
pub const EXTRATERRESTRIAL_END_NM: f64 = 750.0;

/// Extraterrestrial solar spectral radiance of the sample code, 380..=750 nm in 10 nm, in the
/// code's units (times 100: W m^-2 sr^-1 nm^-1).
const EXTRATERRESTRIAL: [f64; 38] = [
    165.5, 162.3, 211.2, 258.8, 258.2, 242.3, 267.6, 296.6, 305.4, 300.6, 306.6, 288.3, 287.1,
    278.2, 271.0, 272.3, 263.6, 255.0, 250.6, 253.1, 253.5, 251.3, 246.3, 241.7, 236.8, 232.1,
    228.2, 223.4, 219.7, 215.3, 211.0, 207.3, 202.4, 198.7, 194.3, 190.7, 186.3, 182.6,
];

/// Ozone absorption `k_o`, cm^-1: (wavelength nm, value). 300..=355 nm in 5 nm, 445..=610 nm in
/// 5 nm, 620..=790 nm in 10 nm (models.md section 3).
const OZONE: [(f64, f64); 64] = {
    const K: [f64; 64] = [
        10.0, 4.8, 2.7, 1.35, 0.8, 0.38, 0.16, 0.075, 0.04, 0.019, 0.007, 0.0, 0.003, 0.003, 0.004,
        0.006, 0.008, 0.009, 0.012, 0.014, 0.017, 0.021, 0.025, 0.03, 0.035, 0.04, 0.045, 0.048,
        0.057, 0.063, 0.07, 0.075, 0.08, 0.085, 0.095, 0.103, 0.11, 0.12, 0.122, 0.12, 0.118,
        0.115, 0.12, 0.125, 0.13, 0.12, 0.105, 0.09, 0.079, 0.067, 0.057, 0.048, 0.036, 0.028,
        0.023, 0.018, 0.014, 0.011, 0.01, 0.009, 0.007, 0.004, 0.0, 0.0,
    ];
    let mut out = [(0.0, 0.0); 64];
    let mut i = 0;
    while i < 64 {
        let l = if i < 12 {
            300.0 + 5.0 * i as f64
        } else if i < 46 {
            445.0 + 5.0 * (i - 12) as f64
        } else {
            620.0 + 10.0 * (i - 46) as f64
        };
        out[i] = (l, K[i]);
        i += 1;
    }
    out
};

/// Mixed-gas absorption `k_g`, cm^-1 (models.md section 3).
const GASES: [(f64, f64); 4] = [(759.0, 0.0), (760.0, 3.0), (770.0, 0.21), (771.0, 0.0)];

/// Water-vapour absorption `k_wa`, cm^-1 (models.md section 3).
const WATER: [(f64, f64); 13] = [
    (689.0, 0.0),
    (690.0, 0.016),
    (700.0, 0.024),
    (710.0, 0.0125),
    (720.0, 1.0),
    (730.0, 0.87),
    (740.0, 0.061),
    (750.0, 0.001),
    (760.0, 0.00001),
    (770.0, 0.00001),
    (780.0, 0.0006),
    (790.0, 0.0175),
    (800.0, 0.036),
];

/// Linear interpolation in an irregular table, zero outside it.
fn irregular(table: &[(f64, f64)], lambda: f64) -> f64 {
    let (first, last) = (table[0].0, table[table.len() - 1].0);
    if !(first..=last).contains(&lambda) {
        return 0.0;
    }
    let i = table
        .windows(2)
        .position(|w| lambda <= w[1].0)
        .expect("inside the table");
    let ((l0, v0), (l1, v1)) = (table[i], table[i + 1]);
    v0 + (v1 - v0) * (lambda - l0) / (l1 - l0)
}

/// Extraterrestrial solar spectral radiance at `lambda_nm`, W m^-2 sr^-1 nm^-1 (the sample
/// code's table times 100, linearly interpolated; zero outside 380..=750 nm).
pub fn extraterrestrial_radiance(lambda_nm: f64) -> f64 {
    let t = (lambda_nm - EXTRATERRESTRIAL_START_NM) / 10.0;
    if !(0.0..=37.0).contains(&t) {
        return 0.0;
    }
    let i = (t.floor() as usize).min(36);
    let f = t - i as f64;
    100.0 * (EXTRATERRESTRIAL[i] + f * (EXTRATERRESTRIAL[i + 1] - EXTRATERRESTRIAL[i]))
}

/// Relative optical air mass at solar zenith angle `theta_s` (radians), Kasten (1966) as in
/// Preetham's sample code: `m = 1 / (cos theta_s + 0.15 (93.885 - theta_s[deg])^-1.253)`.
pub fn air_mass(sun_zenith: f64) -> f64 {
    1.0 / (sun_zenith.cos() + 0.15 * (93.885 - sun_zenith.to_degrees()).powf(-1.253))
}

/// The atmosphere of Preetham's sunlight: turbidity and the columns of ozone and water.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Atmosphere {
    /// Turbidity `T` (>= 1), as the sky model's.
    pub turbidity: f64,
    /// Ozone column `l`, cm (0.35 in Preetham's code).
    pub ozone_cm: f64,
    /// Precipitable water `w`, cm (2.0 in Preetham's code).
    pub water_cm: f64,
    /// Angstrom exponent `alpha` (1.3).
    pub alpha: f64,
}

impl Atmosphere {
    /// Preetham's atmosphere at turbidity `T` (>= 1): `l = 0.35 cm`, `w = 2.0 cm`,
    /// `alpha = 1.3`.
    pub fn preetham(turbidity: f64) -> Result<Self, Error> {
        let r = Range::at_least(1.0, "");
        if !r.contains(turbidity) {
            return Err(Error::out_of_range("T", turbidity, r));
        }
        Ok(Self {
            turbidity,
            ozone_cm: 0.35,
            water_cm: 2.0,
            alpha: 1.3,
        })
    }

    /// Angstrom's turbidity coefficient `beta = 0.04608 T - 0.04586` (Preetham 1999, A.1).
    pub fn beta(&self) -> f64 {
        0.04608 * self.turbidity - 0.04586
    }

    /// The five transmittances at `lambda_nm` for air mass `m`.
    pub fn transmittance(&self, lambda_nm: f64, m: f64) -> Transmittance {
        let lum = lambda_nm / 1000.0;
        let kg = irregular(&GASES, lambda_nm);
        let kwa = irregular(&WATER, lambda_nm);
        let w = self.water_cm;
        Transmittance {
            rayleigh: (-0.008735 * m * lum.powf(-4.08)).exp(),
            aerosol: (-self.beta() * m * lum.powf(-self.alpha)).exp(),
            ozone: (-m * irregular(&OZONE, lambda_nm) * self.ozone_cm).exp(),
            gases: (-1.41 * kg * m / (1.0 + 118.93 * kg * m).powf(0.45)).exp(),
            water: (-0.2385 * kwa * w * m / (1.0 + 20.07 * kwa * w * m).powf(0.45)).exp(),
        }
    }
}

/// Transmittances of the five attenuators at one wavelength.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Transmittance {
    /// Rayleigh scattering.
    pub rayleigh: f64,
    /// Aerosol (Angstrom).
    pub aerosol: f64,
    /// Ozone absorption.
    pub ozone: f64,
    /// Mixed-gas absorption.
    pub gases: f64,
    /// Water-vapour absorption.
    pub water: f64,
}

impl Transmittance {
    /// The product of all five.
    pub fn total(&self) -> f64 {
        self.rayleigh * self.aerosol * self.ozone * self.gases * self.water
    }
}

/// The disc radius a [`SunDisc`] takes: `0 < radius <= 0.1` rad.
fn check_radius(radius: f64) -> Result<(), Error> {
    let r = Range::closed(0.0, 0.1, "rad");
    if r.contains(radius) && radius > 0.0 {
        Ok(())
    } else {
        Err(Error::out_of_range("sun radius", radius, r))
    }
}

/// The solid angle of a disc of angular radius `radius`, `2 pi (1 - cos r)`, sr.
pub fn disc_solid_angle(radius: f64) -> f64 {
    TAU * (1.0 - radius.cos())
}

/// The sun seen from the ground: spectral radiance of the disc after the atmosphere, and the
/// disc's size.
#[derive(Debug, Clone, PartialEq)]
pub struct SunDisc {
    sun: Sun,
    radius: f64,
    spectrum: Spectrum,
    xyz: [f64; 3],
    source: &'static str,
}

impl SunDisc {
    /// The sun of Preetham's model at turbidity `T` (>= 1) and the given position, with the
    /// disc radius [`SOLAR_RADIUS`]: spectral radiance 380..=750 nm in 10 nm, W m^-2 sr^-1 nm^-1.
    ///
    /// ```
    /// use skylum::{angles::Sun, sunlight::SunDisc};
    /// let disc = SunDisc::preetham(Sun::from_degrees(30.0, 180.0)?, 2.5)?;
    /// let lum = disc.luminance(); // cd/m^2, about 1.6e9 for a clear sky
    /// assert!(lum > 5e8 && lum < 2.2e9);
    /// # Ok::<(), skylum::Error>(())
    /// ```
    pub fn preetham(sun: Sun, turbidity: f64) -> Result<Self, Error> {
        Self::with_atmosphere(sun, &Atmosphere::preetham(turbidity)?, SOLAR_RADIUS)
    }

    /// The sun through a given atmosphere with a disc of angular radius `radius` (radians,
    /// `0 < radius <= 0.1`).
    pub fn with_atmosphere(sun: Sun, atm: &Atmosphere, radius: f64) -> Result<Self, Error> {
        check_radius(radius)?;
        let m = air_mass(sun.zenith());
        let spectrum = Spectrum::from_fn(
            EXTRATERRESTRIAL_START_NM,
            EXTRATERRESTRIAL_END_NM,
            10.0,
            |l| extraterrestrial_radiance(l) * atm.transmittance(l, m).total(),
        )?;
        let xyz = spectrum.xyz();
        Self::from_model(
            sun,
            radius,
            spectrum,
            xyz,
            "Preetham et al. 1999 spectral attenuation",
        )
    }

    /// A disc of angular radius `radius` (as [`Self::with_atmosphere`]) whose spectral radiance
    /// and XYZ a model computed itself (the physical sky: its direct beam spread evenly over the
    /// disc, [`crate::models::physical::PhysicalSky::sun_disc`]); `xyz` must be the model's own
    /// integral of `spectrum`, so that the disc agrees with the model's sunlight. `source` says
    /// in a few words where the spectrum comes from ([`SunDisc::source`]).
    pub(crate) fn from_model(
        sun: Sun,
        radius: f64,
        spectrum: Spectrum,
        xyz: [f64; 3],
        source: &'static str,
    ) -> Result<Self, Error> {
        check_radius(radius)?;
        Ok(Self {
            sun,
            radius,
            spectrum,
            xyz,
            source,
        })
    }

    /// Where the disc's spectrum comes from, in a few words (what an environment map's sun note
    /// names): Preetham's spectral attenuation, the physical sky's direct beam, Hosek-Wilkie's
    /// solar radiance with its limb darkening.
    pub fn source(&self) -> &'static str {
        self.source
    }

    /// The sun's position.
    pub fn sun(&self) -> Sun {
        self.sun
    }

    /// Angular radius, radians.
    pub fn radius(&self) -> f64 {
        self.radius
    }

    /// Solid angle of the disc, `2 pi (1 - cos r)`, sr.
    pub fn solid_angle(&self) -> f64 {
        disc_solid_angle(self.radius)
    }

    /// Spectral radiance of the disc, W m^-2 sr^-1 nm^-1: 380..=750 nm for Preetham's sun, the
    /// model's own bands for a disc of [`crate::models::physical::PhysicalSky::sun_disc`]
    /// (360..=830 nm).
    pub fn spectral_radiance(&self) -> &Spectrum {
        &self.spectrum
    }

    /// XYZ of the disc's radiance, `Y` its luminance in cd/m^2.
    pub fn xyz(&self) -> [f64; 3] {
        self.xyz
    }

    /// Luminance of the disc, cd/m^2.
    pub fn luminance(&self) -> f64 {
        self.xyz[1]
    }

    /// Chromaticity of the disc.
    pub fn chromaticity(&self) -> [f64; 2] {
        xyz_to_xy(self.xyz)
    }

    /// Spectral irradiance the disc gives on a plane facing it, `L(lambda) x solid angle`,
    /// W m^-2 nm^-1.
    pub fn normal_spectral_irradiance(&self) -> Spectrum {
        self.spectrum.clone().scaled(self.solid_angle())
    }

    /// Illuminance on a plane facing the sun, lx: `luminance x solid angle`.
    pub fn normal_illuminance(&self) -> f64 {
        self.luminance() * self.solid_angle()
    }

    /// Whether `dir` looks at the disc (angle to the sun's centre at most the radius).
    #[inline]
    pub fn contains(&self, dir: &SkyDirection) -> bool {
        self.sun.gamma_to(dir).0 <= self.radius
    }

    /// Whether the unit vector `v` (x east, y north, z up) looks at the disc: a dot product
    /// against `cos r`, for bulk use.
    #[inline]
    pub fn contains_vector(&self, v: [f64; 3]) -> bool {
        let s = self.sun.direction().unit_vector();
        v[0] * s[0] + v[1] * s[1] + v[2] * s[2] >= self.radius.cos()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::colour::LUMINOUS_EFFICACY;

    #[test]
    fn extraterrestrial_illuminance_is_a_solar_constant() {
        // 683 int ybar E dlambda over the disc: 128.1 klx, within the published 127.5..133.8 klx
        // (models.md section 1); and ~609 W/m^2 in 380..750 nm.
        let s = Spectrum::from_fn(380.0, 750.0, 10.0, extraterrestrial_radiance).unwrap();
        let omega = TAU * (1.0 - SOLAR_RADIUS.cos());
        let ev = s.luminance() * omega;
        assert!((127_500.0..=133_800.0).contains(&ev), "{ev}");
        assert!((ev - 128_121.0).abs() < 50.0, "{ev}");
        let e = s.integral() * omega;
        assert!((e - 608.7).abs() < 1.0, "{e}");
        assert_eq!(LUMINOUS_EFFICACY, 683.0);
    }

    #[test]
    fn air_mass_values() {
        assert!((air_mass(0.0) - 0.99949).abs() < 1e-5);
        // Recomputed from the formula [C]: 0.99949 at 0 deg, 1.99277 at 60 deg; about 36 at 90 deg.
        assert!((air_mass(60f64.to_radians()) - 1.99277).abs() < 1e-5);
        let h = air_mass(90f64.to_radians());
        assert!(h > 30.0 && h < 40.0, "{h}");
    }

    #[test]
    fn transmittances_behave() {
        let atm = Atmosphere::preetham(3.0).unwrap();
        let (blue, red) = (atm.transmittance(450.0, 1.0), atm.transmittance(650.0, 1.0));
        // Rayleigh: exp(-0.008735 * 0.45^-4.08) at m = 1.
        assert!((blue.rayleigh - (-0.008735f64 * 0.45f64.powf(-4.08)).exp()).abs() < 1e-15);
        assert!(blue.rayleigh < red.rayleigh && blue.aerosol < red.aerosol);
        // Ozone has its Chappuis band near 600 nm; gases only at the O2 A band.
        assert!(atm.transmittance(600.0, 1.0).ozone < atm.transmittance(450.0, 1.0).ozone);
        assert_eq!(atm.transmittance(500.0, 2.0).gases, 1.0);
        assert!(atm.transmittance(760.0, 1.0).gases < 0.9);
        assert!(atm.transmittance(720.0, 1.0).water < 0.95);
        assert_eq!(atm.transmittance(600.0, 1.0).water, 1.0);
        // More turbidity, less light.
        let hazy = Atmosphere::preetham(8.0).unwrap();
        assert!(hazy.transmittance(500.0, 1.5).total() < atm.transmittance(500.0, 1.5).total());
        assert!(Atmosphere::preetham(0.5).is_err());
    }

    #[test]
    fn low_sun_is_redder_and_dimmer() {
        let high = SunDisc::preetham(Sun::from_degrees(20.0, 0.0).unwrap(), 2.5).unwrap();
        let low = SunDisc::preetham(Sun::from_degrees(85.0, 0.0).unwrap(), 2.5).unwrap();
        assert!(low.luminance() < 0.5 * high.luminance());
        assert!(low.chromaticity()[0] > high.chromaticity()[0]);
        // A clear high sun gives a direct normal illuminance of the order of 100 klx.
        let en = high.normal_illuminance();
        assert!(en > 70_000.0 && en < 125_000.0, "{en}");
    }

    #[test]
    fn disc_energy_is_radiance_times_solid_angle() {
        // Integrate the disc's radiance numerically over a patch of sky around the sun
        // (midpoint rule in polar coordinates about the sun, well resolved) and compare with
        // L x solid angle.
        let sun = Sun::from_degrees(40.0, 120.0).unwrap();
        let disc = SunDisc::preetham(sun, 3.0).unwrap();
        let s = sun.direction().unit_vector();
        // An orthonormal frame (e1, e2, s).
        let e1 = {
            let up = [0.0, 0.0, 1.0];
            let c = [
                up[1] * s[2] - up[2] * s[1],
                up[2] * s[0] - up[0] * s[2],
                up[0] * s[1] - up[1] * s[0],
            ];
            let n = (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]).sqrt();
            [c[0] / n, c[1] / n, c[2] / n]
        };
        let e2 = [
            s[1] * e1[2] - s[2] * e1[1],
            s[2] * e1[0] - s[0] * e1[2],
            s[0] * e1[1] - s[1] * e1[0],
        ];
        let (n_rho, n_phi) = (400, 64);
        let rho_max = 2.0 * disc.radius();
        let mut energy = 0.0;
        for i in 0..n_rho {
            let rho = (i as f64 + 0.5) * rho_max / n_rho as f64;
            let ring = rho.sin() * (rho_max / n_rho as f64) * (TAU / n_phi as f64);
            for j in 0..n_phi {
                let phi = (j as f64 + 0.5) * TAU / n_phi as f64;
                let (sr, cr) = rho.sin_cos();
                let (sp, cp) = phi.sin_cos();
                let v: [f64; 3] =
                    std::array::from_fn(|k| cr * s[k] + sr * (cp * e1[k] + sp * e2[k]));
                if disc.contains_vector(v) {
                    energy += disc.luminance() * ring;
                }
            }
        }
        let expected = disc.normal_illuminance();
        assert!(
            (energy / expected - 1.0).abs() < 5e-3,
            "{energy} vs {expected}"
        );
        // And the spectral irradiance integrates to the same luminous quantity.
        let e = disc.normal_spectral_irradiance().luminance();
        assert!((e / expected - 1.0).abs() < 1e-12);
    }

    #[test]
    fn bad_radius_is_refused() {
        let sun = Sun::from_degrees(40.0, 0.0).unwrap();
        let atm = Atmosphere::preetham(3.0).unwrap();
        assert!(SunDisc::with_atmosphere(sun, &atm, 0.0).is_err());
        assert!(SunDisc::with_atmosphere(sun, &atm, f64::NAN).is_err());
        assert!(SunDisc::with_atmosphere(sun, &atm, 0.2).is_err());
    }
}
