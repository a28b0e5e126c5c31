//! The sun of the spectral set: the solar radiance function and the limb darkening of Hosek &
//! Wilkie 2013 ("Adding a Solar-Radiance Function to the Hosek-Wilkie Skylight Model", IEEE
//! CG&A 33(3)), as the reference implementation `ArHosekSkyModel.c` v1.4a computes them.

use super::data::{self, BANDS, PIECES};
use std::f64::consts::FRAC_PI_2;

/// The sun's angular radius of the reference, `TERRESTRIAL_SOLAR_RADIUS` = 0.51 deg / 2, rad:
/// the disc its limb darkening is spread over.
pub const SOLAR_RADIUS: f64 = 0.51 / 2.0 * std::f64::consts::PI / 180.0;

/// The direct solar radiance of band `band` (320 + 40 `band` nm) at integer turbidity `t + 1`
/// and elevation `elevation` (radians) of the point of the disc, W m^-2 sr^-1 nm^-1, before
/// limb darkening: `arhosekskymodel_sr_internal`. The elevation's piece is
/// `floor(45 (elevation / (pi/2))^(1/3))` (at most 44), and its cubic is in
/// `elevation - (piece / 45)^3 pi/2`.
pub fn band_radiance_at(t: usize, band: usize, elevation: f64) -> f64 {
    let pos = (((2.0 * elevation / std::f64::consts::PI).powf(1.0 / 3.0) * PIECES as f64) as usize)
        .min(PIECES - 1);
    let break_x = (pos as f64 / PIECES as f64).powi(3) * FRAC_PI_2;
    let x = elevation - break_x;
    // The reference reads the four coefficients backwards from the piece's last, the constant.
    let mut res = 0.0;
    let mut x_exp = 1.0;
    for i in 0..4 {
        res += x_exp * data::solar(band, t, pos, 3 - i);
        x_exp *= x;
    }
    res
}

/// The direct solar radiance of band `band` at `turbidity` (1..=10) and elevation `elevation`,
/// linear between the integer turbidities around it (at `T = 10`, the pair 9, 10 with weight 1
/// on 10, as the reference does), before limb darkening
/// (`arhosekskymodel_solar_radiance_internal2` at a band's own wavelength).
pub fn band_radiance(turbidity: f64, band: usize, elevation: f64) -> f64 {
    let mut low = (turbidity as usize).clamp(1, 10) - 1;
    let mut frac = turbidity - (low + 1) as f64;
    if low == 9 {
        low = 8;
        frac = 1.0;
    }
    (1.0 - frac) * band_radiance_at(low, band, elevation)
        + frac * band_radiance_at(low + 1, band, elevation)
}

/// The limb darkening of band `band` at the cosine `mu` on the solar surface (1 at the disc's
/// centre, 0 at its edge): the fifth-order polynomial of `limbDarkeningDatasets`
/// (`arhosekskymodel_solar_radiance_internal2`).
pub fn limb_darkening(band: usize, mu: f64) -> f64 {
    (0..6)
        .map(|i| data::limb_darkening(band, i) * mu.powi(i as i32))
        .sum()
}

/// The mean of [`limb_darkening`] over the disc: with `rho = sin gamma / sin r` the distance
/// from the centre in disc radii and `mu = sqrt(1 - rho^2)`, the area mean
/// `int_0^1 LD(mu) 2 rho d rho = int_0^1 LD(mu) 2 mu d mu = sum_i c_i 2 / (i + 2)`.
pub fn mean_limb_darkening(band: usize) -> f64 {
    (0..6)
        .map(|i| data::limb_darkening(band, i) * 2.0 / (i as f64 + 2.0))
        .sum()
}

/// The sun's spectral radiance at angle `gamma` from the disc's centre, direct part only,
/// W m^-2 sr^-1 nm^-1, for band `band`, `turbidity` and the elevation of that point:
/// `arhosekskymodel_solar_radiance_internal2` at a band's wavelength, 0 off the disc
/// (`rho >= 1`).
pub fn radiance_at(turbidity: f64, band: usize, elevation: f64, gamma: f64) -> f64 {
    let s = SOLAR_RADIUS.sin();
    let rho = gamma.sin() / s;
    let mu = (1.0 - rho * rho).max(0.0).sqrt();
    if mu == 0.0 {
        return 0.0;
    }
    band_radiance(turbidity, band, elevation) * limb_darkening(band, mu)
}

/// The disc's mean spectral radiance in the eleven bands at the sun's elevation: the direct
/// radiance at the centre's elevation times [`mean_limb_darkening`] (the elevation changes by
/// at most the disc's radius, 0.26 deg, across it; that variation is not averaged).
pub fn disc_mean(turbidity: f64, elevation: f64) -> [f64; BANDS] {
    std::array::from_fn(|b| band_radiance(turbidity, b, elevation) * mean_limb_darkening(b))
}
