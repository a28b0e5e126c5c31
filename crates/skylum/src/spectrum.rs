//! Spectral sky radiance, and colour for every sky.
//!
//! Preetham et al. (1999, section 3 and appendix) turn the model's chromaticity `x, y` in a
//! direction into a spectrum through the CIE daylight basis, `S = S0 + M1 S1 + M2 S2` (CIE
//! 15:2004 eqs. 3.5-3.7, [`crate::colour::daylight_relative`]), scaled so that
//! `683 lm/W x int ybar L d lambda` is the model's luminance. With the luminance in cd/m^2 the
//! result is spectral radiance in W m^-2 sr^-1 nm^-1.
//!
//! Skies that give luminance only (the CIE general skies) get their colour from a stated white,
//! [`White`] (CIE D65 unless said otherwise): the same chromaticity everywhere, the luminance of
//! the model ([`sample_xyz`], [`crate::models::Sky::spectrum_in_white`]).

use crate::colour::{daylight_relative, xyy_to_xyz, Spectrum, White};
use crate::sample::SkySample;

/// The wavelength band of a spectrum.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Band {
    /// 380..=780 nm in 10 nm steps (the visible range of CIE 15:2004 section 7.1); the default.
    #[default]
    Visible,
    /// 300..=830 nm in 10 nm steps: the whole daylight basis table (CIE 15:2004 table T.2).
    Full,
}

impl Band {
    /// First and last wavelength, nm.
    pub fn range_nm(&self) -> (f64, f64) {
        match self {
            Band::Visible => (380.0, 780.0),
            Band::Full => (300.0, 830.0),
        }
    }
}

/// Spectral radiance (W m^-2 sr^-1 nm^-1) of a luminance (cd/m^2) of chromaticity `x, y`
/// through the daylight basis, on the grid of `band`, scaled so that
/// `683 lm/W x int ybar L d lambda = luminance` over that band (so that the spectrum cut to the
/// visible range still carries the whole luminance).
///
/// A chromaticity far from the daylight locus can give negative weights `M1, M2` large enough to
/// make parts of the spectrum negative; the basis is only fitted near the locus (CIE 15:2004
/// section 3.1).
///
/// ```
/// use skylum::spectrum::{radiance_from_xy, Band};
/// let s = radiance_from_xy(0.26, 0.27, 8000.0, Band::Visible);
/// assert!((s.luminance() - 8000.0).abs() < 1e-9);
/// assert_eq!((s.start_nm(), s.end_nm()), (380.0, 780.0));
/// ```
pub fn radiance_from_xy(x: f64, y: f64, luminance: f64, band: Band) -> Spectrum {
    let full = daylight_relative(x, y);
    let rel = match band {
        Band::Full => full,
        Band::Visible => {
            let (a, b) = band.range_nm();
            full.resample(a, b, 10.0).expect("a valid grid")
        }
    };
    let y_rel = rel.luminance();
    rel.scaled(luminance / y_rel)
}

/// The chromaticity of a sample: the model's own, or the white's for luminance-only models.
pub fn chromaticity_or_white(sample: &SkySample, white: White) -> [f64; 2] {
    sample.chromaticity.unwrap_or_else(|| white.chromaticity())
}

/// Absolute XYZ of a sample (`Y` = luminance, cd/m^2), with the white's chromaticity where the
/// model has none. `None` when the sky has no absolute luminance (a relative CIE sky).
///
/// ```
/// use skylum::{angles::{SkyDirection, Sun}, colour::White, models::Model, spectrum::sample_xyz};
/// let sky = Model::parse("cie:type=12,Lz=5000")?.sky(Sun::from_degrees(40.0, 0.0)?)?;
/// let s = sky.sample(&SkyDirection::ZENITH);
/// let xyz = sample_xyz(&s, White::D65).unwrap();
/// assert!((xyz[1] - 5000.0).abs() < 1e-9);
/// assert!((xyz[0] / (xyz[0] + xyz[1] + xyz[2]) - 0.3127).abs() < 1e-12); // D65_XY
/// # Ok::<(), skylum::Error>(())
/// ```
pub fn sample_xyz(sample: &SkySample, white: White) -> Option<[f64; 3]> {
    let lum = sample.luminance?;
    let [x, y] = chromaticity_or_white(sample, white);
    Some(xyy_to_xyz(x, y, lum))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::angles::{SkyDirection, Sun};
    use crate::colour::{cmf, xyz_to_xy, D65_XY};
    use crate::models::Model;

    /// An independent integration: the CIE 15:2004 10 nm summation `sum S cmf 10 nm` at the
    /// spectrum's own samples (no interpolation to 1 nm).
    fn xyz_10nm(s: &Spectrum) -> [f64; 3] {
        let mut acc = [0.0; 3];
        for (l, v) in s.wavelengths().zip(s.values()) {
            let c = cmf(l);
            for k in 0..3 {
                acc[k] += 683.0 * v * c[k] * 10.0;
            }
        }
        acc
    }

    #[test]
    fn sky_spectra_integrate_back_to_luminance_and_chromaticity() {
        // The spectrum of a sky direction integrates back to that direction's luminance
        // and chromaticity to 0.5 %.
        for (t, sz) in [(2.0, 30.0), (3.0, 60.0), (6.0, 75.0), (2.4, 10.0)] {
            let sky = Model::parse(&format!("preetham:T={t}"))
                .unwrap()
                .sky(Sun::from_degrees(sz, 90.0).unwrap())
                .unwrap();
            for (z, a) in [
                (0.0, 0.0),
                (45.0, 270.0),
                (80.0, 90.0),
                (60.0, 180.0),
                (30.0, 100.0),
            ] {
                let d = SkyDirection::from_degrees(z, a).unwrap();
                let smp = sky.sample(&d);
                let lum = smp.luminance.unwrap();
                let [x, y] = smp.chromaticity.unwrap();
                for band in [Band::Visible, Band::Full] {
                    let s = sky.spectrum_in_white(&d, White::D65, band).unwrap();
                    let xyz = xyz_10nm(&s);
                    let [sx, sy] = xyz_to_xy(xyz);
                    let ctx = format!("T {t} sun {sz} view ({z}, {a}) {band:?}");
                    assert!(
                        (xyz[1] / lum - 1.0).abs() < 5e-3,
                        "{ctx}: {} vs {lum}",
                        xyz[1]
                    );
                    assert!((sx / x - 1.0).abs() < 5e-3, "{ctx}: x {sx} vs {x}");
                    assert!((sy / y - 1.0).abs() < 5e-3, "{ctx}: y {sy} vs {y}");
                    // Through the 1 nm integral the luminance is exact by construction.
                    assert!((s.luminance() / lum - 1.0).abs() < 1e-12, "{ctx}");
                }
            }
        }
    }

    #[test]
    fn spectra_are_in_physical_units() {
        // A 10 000 cd/m^2 sky of D65 colour: about 10000 / (683 x 106.9 nm) ~ 0.14 W m^-2 sr^-1
        // nm^-1 averaged over the luminous band; at 560 nm (where S = S0 = 100) the value is
        // within a factor 1.5 of that mean.
        let s = radiance_from_xy(D65_XY[0], D65_XY[1], 10_000.0, Band::Visible);
        let v = s.at(560.0);
        assert!(v > 0.09 && v < 0.21, "{v}");
        assert!(s.values().iter().all(|&v| v > 0.0));
    }

    #[test]
    fn luminance_only_skies_take_the_white() {
        let sky = Model::parse("cie:type=12,Lz=6000")
            .unwrap()
            .sky(Sun::from_degrees(40.0, 0.0).unwrap())
            .unwrap();
        let d = SkyDirection::from_degrees(50.0, 30.0).unwrap();
        let lum = sky.sample(&d).luminance.unwrap();
        for white in [White::D65, White::daylight(5500.0).unwrap()] {
            let xyz = sample_xyz(&sky.sample(&d), white).unwrap();
            assert!((xyz[1] - lum).abs() < 1e-9 * lum);
            let [x, y] = xyz_to_xy(xyz);
            let w = white.chromaticity();
            assert!((x - w[0]).abs() < 1e-12 && (y - w[1]).abs() < 1e-12);
            let s = sky.spectrum_in_white(&d, white, Band::Visible).unwrap();
            let [sx, sy] = s.chromaticity();
            assert!(
                (sx - w[0]).abs() < 5e-4 && (sy - w[1]).abs() < 5e-4,
                "{white:?}"
            );
        }
        // A 5500 K white is warmer (larger x) than D65.
        assert!(White::daylight(5500.0).unwrap().chromaticity()[0] > D65_XY[0]);
        // A relative sky has no absolute colour.
        let rel = Model::parse("cie:type=12")
            .unwrap()
            .sky(Sun::from_degrees(40.0, 0.0).unwrap())
            .unwrap();
        assert!(sample_xyz(&rel.sample(&d), White::D65).is_none());
        assert!(rel.spectrum_in_white(&d, White::D65, Band::Full).is_none());
    }
}
