//! The model's formulas, as the reference implementation `ArHosekSkyModel.c` v1.4a computes
//! them (Hosek & Wilkie 2012, section 4 and eqs. (8)-(9); the interpolation of section 5).

use super::data::SkySet;

/// One channel of the model at one turbidity, albedo and solar elevation: the nine
/// coefficients of eq. (9) (stored order `A B C D E F G I H`) and the radiance scale `L_M`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Channel {
    /// `A, B, C, D, E, F, G, I, H`.
    pub config: [f64; 9],
    /// `L_M`, in the set's units.
    pub radiance: f64,
}

/// The quintic Bernstein weights of the six control points at `s`,
/// `(1-s)^5, 5 (1-s)^4 s, 10 (1-s)^3 s^2, 10 (1-s)^2 s^3, 5 (1-s) s^4, s^5`
/// (`ArHosekSkyModel_CookConfiguration`).
fn bernstein(s: f64) -> [f64; 6] {
    let r = 1.0 - s;
    [
        r.powi(5),
        5.0 * r.powi(4) * s,
        10.0 * r.powi(3) * s.powi(2),
        10.0 * r.powi(2) * s.powi(3),
        5.0 * r * s.powi(4),
        s.powi(5),
    ]
}

/// Channel `c` of `set` at `turbidity` (1..=10), `albedo` (0..=1) and solar elevation
/// `elevation` (radians, 0..=pi/2): `ArHosekSkyModel_CookConfiguration` and
/// `ArHosekSkyModel_CookRadianceConfiguration`. Each coefficient is the quintic Bezier of its
/// six control points at `s = (elevation / (pi/2))^(1/3)`, linear in albedo between the albedo
/// 0 and 1 datasets and linear in turbidity between the integers around it; at `T = 10` only
/// the turbidity 10 data (the reference returns before reading past its table).
pub fn cook(set: &SkySet, c: usize, turbidity: f64, albedo: f64, elevation: f64) -> Channel {
    let ti = (turbidity as usize).clamp(1, 10);
    let rem = turbidity - ti as f64;
    let s = (elevation / std::f64::consts::FRAC_PI_2).powf(1.0 / 3.0);
    let w = bernstein(s);
    let mut blocks = vec![(1.0 - albedo) * (1.0 - rem), albedo * (1.0 - rem)];
    if ti < 10 {
        blocks.extend([(1.0 - albedo) * rem, albedo * rem]);
    }
    let mut config = [0.0; 9];
    let mut radiance = 0.0;
    for (b, &weight) in blocks.iter().enumerate() {
        // Blocks in the reference's order: low turbidity (albedo 0, 1), then high.
        let (a, t) = (b % 2, ti - 1 + b / 2);
        for (k, out) in config.iter_mut().enumerate() {
            let bez: f64 = (0..6).map(|p| w[p] * set.coefficient(c, a, t, p, k)).sum();
            *out += weight * bez;
        }
        let bez: f64 = (0..6).map(|p| w[p] * set.radiance(c, a, t, p)).sum();
        radiance += weight * bez;
    }
    Channel { config, radiance }
}

/// The extended Perez function, eq. (9) of Hosek & Wilkie 2012, as
/// `ArHosekSkyModel_GetRadianceInternal` computes it:
/// `(1 + A e^(B / (cos theta + 0.01))) (C + D e^(E gamma) + F cos^2 gamma +
/// G chi(H, gamma) + I sqrt(cos theta))`, with
/// `chi(H, gamma) = (1 + cos^2 gamma) / (1 + H^2 - 2 H cos gamma)^(3/2)`, for `cos theta` of
/// the view's zenith angle and `gamma`, `cos gamma` of its angle to the sun.
#[inline]
pub fn perez_extended(c: &[f64; 9], cos_theta: f64, gamma: f64, cos_gamma: f64) -> f64 {
    let exp_m = (c[4] * gamma).exp();
    let ray_m = cos_gamma * cos_gamma;
    let mie_m =
        (1.0 + cos_gamma * cos_gamma) / (1.0 + c[8] * c[8] - 2.0 * c[8] * cos_gamma).powf(1.5);
    let zenith = cos_theta.sqrt();
    (1.0 + c[0] * (c[1] / (cos_theta + 0.01)).exp())
        * (c[2] + c[3] * exp_m + c[5] * ray_m + c[6] * mie_m + c[7] * zenith)
}

impl Channel {
    /// The channel's radiance in a direction, `F(theta, gamma) L_M`
    /// (`arhosek_tristim_skymodel_radiance`; one band of `arhosekskymodel_radiance`).
    #[inline]
    pub fn radiance_at(&self, cos_theta: f64, gamma: f64, cos_gamma: f64) -> f64 {
        perez_extended(&self.config, cos_theta, gamma, cos_gamma) * self.radiance
    }
}

/// Spectral radiance at `nm` from the radiances `bands` at 320, 360, ..., 720 nm, as
/// `arhosekskymodel_radiance` interpolates them: linear between the two bands around `nm`,
/// the lower band alone when `nm` is within `4e-5` nm of it (the reference's `interp < 1e-6`
/// in band units), 0 outside 320..760 nm.
pub fn interpolate_bands(bands: &[f64; super::data::BANDS], nm: f64) -> f64 {
    let u = (nm - 320.0) / 40.0;
    if !(0.0..11.0).contains(&u) {
        return 0.0;
    }
    let low = u as usize;
    let t = u % 1.0;
    if t < 1e-6 {
        return bands[low];
    }
    let mut out = (1.0 - t) * bands[low];
    if low + 1 < bands.len() {
        out += t * bands[low + 1];
    }
    out
}
