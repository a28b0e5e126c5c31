//! The sky's state from irradiances and illuminances: Perez, Ineichen, Seals, Michalsky &
//! Stewart 1990, *Modeling daylight availability and irradiance components from direct and
//! global irradiance*, Solar Energy 44(5):271-289 — clearness (eq. 1), brightness (eq. 2),
//! precipitable water (eq. 3), the diffuse and direct luminous efficacies (eqs. 7, 8, table 4),
//! with Kasten's air mass and the day's eccentricity correction they use. Tables transcribed
//! from Radiance gendaymtx.c (identical in gendaylit.c).

use std::f64::consts::PI;

/// Diffuse luminous efficacy `a + b W + c cos Z + d ln Delta` (lm/W), one `[a, b, c, d]` per
/// clearness bin: Perez et al. 1990, eq. 7 and table 4; transcribed from Radiance gendaymtx.c
/// `DiffuseLumEff` (identical in gendaylit.c `glob_h_diffuse_effi_PEREZ`).
#[rustfmt::skip]
pub const DIFFUSE_EFFICACY: [[f64; 4]; 8] = [
    [97.24, -0.46, 12.00, -8.91],
    [107.22, 1.15, 0.59, -3.95],
    [104.97, 2.96, -5.53, -8.77],
    [102.39, 5.59, -13.95, -13.90],
    [100.71, 5.94, -22.75, -23.74],
    [106.42, 3.83, -36.15, -28.83],
    [141.88, 1.90, -53.24, -14.03],
    [152.23, 0.35, -45.27, -7.98],
];

/// Direct normal luminous efficacy `a + b W + c exp(5.73 Z - 5) + d Delta` (lm/W), one
/// `[a, b, c, d]` per clearness bin: Perez et al. 1990, eq. 8 and table 4; transcribed from
/// Radiance gendaymtx.c `DirectLumEff` (identical in gendaylit.c `direct_n_effi_PEREZ`).
#[rustfmt::skip]
pub const DIRECT_EFFICACY: [[f64; 4]; 8] = [
    [57.20, -4.55, -2.98, 117.12],
    [98.99, -3.46, -1.21, 12.38],
    [109.83, -4.90, -1.71, -8.81],
    [110.34, -5.84, -1.99, -4.56],
    [106.36, -3.97, -1.75, -6.16],
    [107.19, -1.25, -1.51, -26.73],
    [105.75, 0.77, -1.26, -34.44],
    [101.18, 1.58, -1.10, -8.29],
];

/// The solar constant `I0` of the brightness index, W/m^2 (Perez et al. 1990 eq. 2; Radiance
/// `solar_constant_e`).
pub const SOLAR_CONSTANT_W_M2: f64 = 1367.0;

/// The luminous solar constant used to bound direct normal and diffuse illuminance, lx. Sources
/// disagree (127.5 klx in Radiance, 133.334 klx Darula et al. 2005, 133.8 klx CIE 85;
/// `references/models.md` section 1); the bound takes the largest, 133.8 klx, so that no
/// illuminance consistent with any of them is refused.
pub const LUMINOUS_SOLAR_CONSTANT_LX: f64 = 133_800.0;

/// The ratio of illuminance to irradiance that starts the conversion of illuminances to
/// irradiances, lm/W: Radiance's `solar_constant_l * 1000 / solar_constant_e` = 127500/1367
/// (gendaylit `illu_to_irra_index`, gendaymtx `CalcSkyParamFromIllum`).
pub const START_EFFICACY_LM_W: f64 = 127_500.0 / 1367.0;

/// Relative optical air mass of Kasten 1966, `m = 1 / (cos Z + 0.15 (93.885 - Z_deg)^-1.253)`
/// (F. Kasten, *A new table and approximation formula for the relative optical air mass*, Arch.
/// Meteorol. Geophys. Bioklimatol. B14 (1966) 206-233; as used by Radiance gendaymtx
/// `CalcAirMass`). `Z` in radians, `0..=pi/2`.
pub fn air_mass_kasten(sun_zenith: f64) -> f64 {
    1.0 / (sun_zenith.cos() + 0.15 * (93.885 - sun_zenith.to_degrees()).powf(-1.253))
}

/// Eccentricity correction factor `E0 = (R0/R)^2` of the day of year `J` (1..=366):
/// `E0 = 1.00011 + 0.034221 cos G + 0.00128 sin G + 0.000719 cos 2G + 0.000077 sin 2G`,
/// `G = 2 pi (J - 1) / 365` (Spencer 1971, as given by Sen 2008 p. 72 and used by Radiance
/// gendaymtx `CalcEccentricity` and gendaylit `get_eccentricity`).
pub fn eccentricity(day_of_year: u16) -> f64 {
    let g = 2.0 * PI * (f64::from(day_of_year) - 1.0) / 365.0;
    1.00011
        + 0.034221 * g.cos()
        + 0.00128 * g.sin()
        + 0.000719 * (2.0 * g).cos()
        + 0.000077 * (2.0 * g).sin()
}

/// Sky clearness `epsilon = ((Dh + I) / Dh + 1.041 Z^3) / (1 + 1.041 Z^3)` from diffuse horizontal
/// `Dh` and direct normal `I` irradiance (same unit) and the sun zenith angle `Z` in radians
/// (Perez et al. 1990 eq. 1; Perez et al. 1993).
pub fn sky_clearness(dhi: f64, dni: f64, sun_zenith: f64) -> f64 {
    let k = 1.041 * sun_zenith.powi(3);
    ((dhi + dni) / dhi + k) / (1.0 + k)
}

/// Sky brightness `Delta = Dh m / (I0 E0)` from the diffuse horizontal irradiance `Dh` in W/m^2,
/// the sun zenith angle (radians) and the day of year (Perez et al. 1990 eq. 2), with `m` from
/// [`air_mass_kasten`], `E0` from [`eccentricity`] and `I0` = [`SOLAR_CONSTANT_W_M2`].
pub fn sky_brightness(dhi: f64, sun_zenith: f64, day_of_year: u16) -> f64 {
    dhi * air_mass_kasten(sun_zenith) / (SOLAR_CONSTANT_W_M2 * eccentricity(day_of_year))
}

/// Atmospheric precipitable water `W = exp(0.07 Td - 0.075)` in cm from the surface dew point
/// `Td` in deg C (Perez et al. 1990 eq. 3, after Wright, Perez & Michalsky 1989).
pub fn precipitable_water(dew_point_c: f64) -> f64 {
    (0.07 * dew_point_c - 0.075).exp()
}

/// Diffuse luminous efficacy, lm/W, of bin `bin` (1..=8): `a + b W + c cos Z + d ln Delta`
/// (Perez et al. 1990 eq. 7, table 4; [`DIFFUSE_EFFICACY`]). `W` in cm, `Z` in radians.
pub fn diffuse_efficacy(bin: usize, w: f64, sun_zenith: f64, delta: f64) -> f64 {
    let [a, b, c, d] = DIFFUSE_EFFICACY[bin - 1];
    a + b * w + c * sun_zenith.cos() + d * delta.ln()
}

/// Direct normal luminous efficacy, lm/W, of bin `bin` (1..=8):
/// `a + b W + c exp(5.73 Z - 5) + d Delta` (Perez et al. 1990 eq. 8, table 4;
/// [`DIRECT_EFFICACY`]). It goes negative for an
/// overcast bin with a low sun; Radiance clamps it at 0, skylum returns it as it is.
pub fn direct_efficacy(bin: usize, w: f64, sun_zenith: f64, delta: f64) -> f64 {
    let [a, b, c, d] = DIRECT_EFFICACY[bin - 1];
    a + b * w + c * (5.73 * sun_zenith - 5.0).exp() + d * delta
}

/// The extraterrestrial normal irradiance of a day, `I0 E0`, W/m^2.
pub fn extraterrestrial_irradiance(day_of_year: u16) -> f64 {
    SOLAR_CONSTANT_W_M2 * eccentricity(day_of_year)
}

/// The extraterrestrial normal illuminance of a day bounding `dnv` and `dhv`, lx.
pub fn extraterrestrial_illuminance(day_of_year: u16) -> f64 {
    LUMINOUS_SOLAR_CONSTANT_LX * eccentricity(day_of_year)
}
