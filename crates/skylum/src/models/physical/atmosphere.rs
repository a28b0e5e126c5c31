//! The atmosphere of the physical sky: spectral bands, cross-sections, density profiles and
//! optical depths (the inputs fixed by `references/physical.md`).
//!
//! Three constituents, each an extinction coefficient `beta(h, lambda) = k(lambda) d(h)`, the
//! product of a per-band coefficient `k` and a dimensionless (or per-volume) profile `d` of the
//! altitude `h` above sea level:
//!
//! - **Rayleigh** (scattering only): `d = exp(-h / 8 km)` times the sea-level number density
//!   [`RAYLEIGH_SEA_LEVEL_DENSITY`], `k = sigma(lambda)`, the dry-air cross-section of Bodhaine,
//!   Wood, Dutton & Slusser 1999 (J. Atmos. Oceanic Technol. 16, 1854-1861, eq. 29, 360 ppm CO2);
//!   the density is set so that the column from sea level to the top is Bodhaine's standard one
//!   (their eq. 30: 1013.25 hPa at 45 deg latitude), see [`rayleigh_standard_column`].
//! - **Aerosol**: `d = exp(-(h - h0) / H_a)` above the site altitude `h0`, normalised so that the
//!   column above the site is the optical depth `aod (lambda / 550 nm)^-alpha` (Angstrom 1929),
//!   single-scattering albedo `ssa`.
//! - **Ozone** (absorption only): a triangle, zero below 10 km and above 40 km and peaking at
//!   25 km, normalised to the column in Dobson units (1 DU = 2.6867e20 molecules m^-2); the
//!   cross-sections at 233 K of Serdyuchenko et al. 2014 / Gorshelev et al. 2014 (IUP Bremen)
//!   averaged over 10 nm bins as tabulated in E. Bruneton's precomputed_atmospheric_scattering
//!   demo (atmosphere/demo/demo.cc, `kOzoneCrossSection`), values in [`BANDS`]. The demo's bins
//!   are `[lambda, lambda + 10)`; skylum uses the value tabulated at a band's centre, i.e. the
//!   issue's "linear in between" evaluated on the table's own wavelengths.
//!
//! The sun: the ASTM G-173 extraterrestrial spectrum at 1 AU, the mean over each band
//! `[lambda - 5, lambda + 5]` nm (trapezoid on G-173's grid), as computed in
//! `references/physical.md`.

use std::f64::consts::PI;

/// Earth's radius under the atmosphere (m): 6360 km, as Bruneton 2017's demo.
pub const EARTH_RADIUS: f64 = 6_360_000.0;
/// Altitude of the top of the atmosphere above sea level (m).
pub const TOP_ALTITUDE: f64 = 60_000.0;
/// Rayleigh scale height (m), the 8.0 km.
pub const RAYLEIGH_SCALE_HEIGHT: f64 = 8_000.0;
/// Depolarisation factor of air, Bodhaine et al. 1999 (the 0.0279).
pub const DEPOLARISATION: f64 = 0.0279;
/// Molecules per m^2 in one Dobson unit.
pub const DOBSON_UNIT: f64 = 2.6867e20;
/// Ozone profile: zero below this altitude (m).
pub const OZONE_BOTTOM: f64 = 10_000.0;
/// Ozone profile: peak altitude (m).
pub const OZONE_PEAK: f64 = 25_000.0;
/// Ozone profile: zero above this altitude (m).
pub const OZONE_TOP: f64 = 40_000.0;

/// Number of spectral bands.
pub const N_BANDS: usize = 48;
/// Centre of the first band (nm).
pub const FIRST_BAND_NM: f64 = 360.0;
/// Band width (nm).
pub const BAND_WIDTH_NM: f64 = 10.0;

/// Per band: centre (nm), ASTM G-173 extraterrestrial band mean (W m^-2 nm^-1), ozone
/// absorption cross-section (m^2). From `references/physical.md` (G-173 band means computed
/// there; ozone values of Bruneton's demo.cc `kOzoneCrossSection`, Serdyuchenko/Gorshelev 233 K).
pub const BANDS: [(f64, f64, f64); N_BANDS] = [
    (360.0, 0.97597, 1.18e-27),
    (370.0, 1.15110, 2.182e-28),
    (380.0, 1.08725, 2.818e-28),
    (390.0, 1.05846, 6.636e-28),
    (400.0, 1.50417, 1.527e-27),
    (410.0, 1.70675, 2.763e-27),
    (420.0, 1.73979, 5.52e-27),
    (430.0, 1.56273, 8.451e-27),
    (440.0, 1.82631, 1.582e-26),
    (450.0, 1.99061, 2.316e-26),
    (460.0, 2.04147, 3.669e-26),
    (470.0, 1.99922, 4.924e-26),
    (480.0, 2.04038, 7.752e-26),
    (490.0, 1.89163, 9.016e-26),
    (500.0, 1.91911, 1.48e-25),
    (510.0, 1.92465, 1.602e-25),
    (520.0, 1.81875, 2.139e-25),
    (530.0, 1.87365, 2.755e-25),
    (540.0, 1.86515, 3.091e-25),
    (550.0, 1.86684, 3.5e-25),
    (560.0, 1.83300, 4.266e-25),
    (570.0, 1.83655, 4.672e-25),
    (580.0, 1.83660, 4.398e-25),
    (590.0, 1.77818, 4.701e-25),
    (600.0, 1.76685, 5.019e-25),
    (610.0, 1.72845, 4.305e-25),
    (620.0, 1.68564, 3.74e-25),
    (630.0, 1.65861, 3.215e-25),
    (640.0, 1.62988, 2.662e-25),
    (650.0, 1.58280, 2.238e-25),
    (660.0, 1.51453, 1.852e-25),
    (670.0, 1.53152, 1.473e-25),
    (680.0, 1.49130, 1.209e-25),
    (690.0, 1.46250, 9.423e-26),
    (700.0, 1.42270, 7.455e-26),
    (710.0, 1.39333, 6.566e-26),
    (720.0, 1.35092, 5.105e-26),
    (730.0, 1.32699, 4.15e-26),
    (740.0, 1.28994, 4.228e-26),
    (750.0, 1.27794, 3.237e-26),
    (760.0, 1.25645, 2.451e-26),
    (770.0, 1.21367, 2.801e-26),
    (780.0, 1.19672, 2.534e-26),
    (790.0, 1.16501, 1.624e-26),
    (800.0, 1.13679, 1.465e-26),
    (810.0, 1.11484, 2.078e-26),
    (820.0, 1.08162, 1.383e-26),
    (830.0, 1.05937, 7.105e-27),
];

/// The band centres (nm).
pub fn band_centres() -> [f64; N_BANDS] {
    std::array::from_fn(|i| BANDS[i].0)
}

/// Rayleigh cross-section of dry air with 360 ppm CO2 (m^2), Bodhaine et al. 1999 eq. 29:
/// `sigma = 1e-28 cm^2 (1.0455996 - 341.29061 l^-2 - 0.90230850 l^2) /
/// (1 + 0.0027059889 l^-2 - 85.968563 l^2)`, `l` in micrometres.
pub fn rayleigh_cross_section(lambda_nm: f64) -> f64 {
    let l = lambda_nm * 1e-3;
    let l2 = l * l;
    let cm2 = 1e-28 * (1.045_599_6 - 341.290_61 / l2 - 0.902_308_50 * l2)
        / (1.0 + 0.002_705_988_9 / l2 - 85.968_563 * l2);
    cm2 * 1e-4
}

/// Bodhaine et al. 1999's standard column of air (molecules m^-2), eq. 30 without the
/// cross-section: `P A / (m_a g)` with `P` = 1013.25 hPa, `A` Avogadro's number, the mean
/// molecular weight `m_a = 15.0556 CO2 + 28.9595` g/mol (eq. 17, CO2 = 360 ppm) and the gravity
/// of List (1968) at 45 deg latitude (eq. 11) at the mass-weighted column altitude
/// `z_c = 0.73737 z + 5517.56` m for `z = 0` (eq. 12).
pub fn rayleigh_standard_column() -> f64 {
    let p = 101_325.0;
    let avogadro = 6.022_140_76e23;
    let m_a = (15.0556 * 360e-6 + 28.9595) * 1e-3; // kg/mol
    let cos2phi = (2.0 * 45f64.to_radians()).cos();
    let g0 = 980.6160 * (1.0 - 0.002_637_3 * cos2phi + 0.000_005_9 * cos2phi * cos2phi);
    let z = 5517.56;
    let g_cgs = g0 - (3.085_462e-4 + 2.27e-7 * cos2phi) * z
        + (7.254e-11 + 1.0e-13 * cos2phi) * z * z
        - (1.517e-17 + 6.0e-20 * cos2phi) * z * z * z;
    p * avogadro / (m_a * g_cgs * 1e-2)
}

/// Sea-level number density of air (m^-3) such that the exponential profile with an 8 km scale
/// height, cut at [`TOP_ALTITUDE`], holds [`rayleigh_standard_column`] (2.6915e25 m^-3,
/// `references/physical.md`).
pub fn rayleigh_sea_level_density() -> f64 {
    rayleigh_standard_column()
        / (RAYLEIGH_SCALE_HEIGHT * (1.0 - (-TOP_ALTITUDE / RAYLEIGH_SCALE_HEIGHT).exp()))
}

/// The same as [`rayleigh_sea_level_density`], as a constant for documentation: 2.6915e25.
pub const RAYLEIGH_SEA_LEVEL_DENSITY: f64 = 2.6915e25;

/// Rayleigh phase function with depolarisation (Chandrasekhar 1950; Hansen & Travis 1974
/// eq. 2.15 with `gamma = rho / (2 - rho)`, `references/physical.md`), normalised to 1 over
/// the sphere: `3 / (16 pi (1 + 2 gamma)) ((1 + 3 gamma) + (1 - gamma) cos^2 theta)`.
#[inline]
pub fn rayleigh_phase(cos_theta: f64) -> f64 {
    const G: f64 = DEPOLARISATION / (2.0 - DEPOLARISATION);
    3.0 / (16.0 * PI * (1.0 + 2.0 * G)) * ((1.0 + 3.0 * G) + (1.0 - G) * cos_theta * cos_theta)
}

/// Henyey-Greenstein phase function (Henyey & Greenstein 1941), normalised to 1 over the
/// sphere: `(1 - g^2) / (4 pi (1 + g^2 - 2 g cos theta)^(3/2))`.
#[inline]
pub fn hg_phase(g: f64, cos_theta: f64) -> f64 {
    let d = 1.0 + g * g - 2.0 * g * cos_theta;
    (1.0 - g * g) / (4.0 * PI * d * d.sqrt())
}

/// One of the three constituents.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Species {
    /// Air molecules (Rayleigh scattering).
    Rayleigh = 0,
    /// Aerosol (Mie, Henyey-Greenstein).
    Aerosol = 1,
    /// Ozone (absorption).
    Ozone = 2,
}

/// The optical properties of one atmosphere: everything the solver needs, per band.
#[derive(Debug, Clone, PartialEq)]
pub struct Optics {
    /// Site (ground) altitude above sea level, m.
    pub ground_altitude: f64,
    /// Aerosol scale height, m.
    pub aerosol_scale_height: f64,
    /// Henyey-Greenstein asymmetry of the aerosol.
    pub g: f64,
    /// Aerosol single-scattering albedo.
    pub ssa: f64,
    /// Lambertian ground albedo.
    pub albedo: f64,
    /// Per band and species: `k` such that `beta_ext(h) = k d(h)` (see [`Optics::profile`]).
    pub k: [[f64; 3]; N_BANDS],
    /// Extraterrestrial spectral irradiance per band, W m^-2 nm^-1 (scaled by the Earth-Sun
    /// distance factor when given).
    pub solar: [f64; N_BANDS],
}

/// Parameters of the atmosphere's constituents.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AtmosphereParams {
    /// Aerosol optical depth at 550 nm above the site.
    pub aod: f64,
    /// Angstrom exponent.
    pub alpha: f64,
    /// Aerosol single-scattering albedo.
    pub ssa: f64,
    /// Henyey-Greenstein asymmetry.
    pub g: f64,
    /// Ozone column, Dobson units.
    pub ozone: f64,
    /// Ground albedo.
    pub albedo: f64,
    /// Site altitude, m above sea level.
    pub altitude: f64,
    /// Aerosol scale height, m.
    pub aerosol_scale_height: f64,
    /// Factor on the extraterrestrial irradiance (1 at 1 AU).
    pub solar_factor: f64,
}

impl Optics {
    /// The optics of an atmosphere.
    pub fn new(p: &AtmosphereParams) -> Self {
        let n0 = rayleigh_sea_level_density();
        let h0 = p.altitude;
        let ha = p.aerosol_scale_height;
        let aerosol_shape_column = ha * (1.0 - (-(TOP_ALTITUDE - h0) / ha).exp());
        let ozone_shape_column = 0.5 * (OZONE_TOP - OZONE_BOTTOM);
        let mut k = [[0.0; 3]; N_BANDS];
        let mut solar = [0.0; N_BANDS];
        for (i, &(nm, e0, o3)) in BANDS.iter().enumerate() {
            let tau_a = p.aod * (nm / 550.0).powf(-p.alpha);
            k[i] = [
                n0 * rayleigh_cross_section(nm),
                tau_a / aerosol_shape_column,
                o3 * p.ozone * DOBSON_UNIT / ozone_shape_column,
            ];
            solar[i] = e0 * p.solar_factor;
        }
        Self {
            ground_altitude: h0,
            aerosol_scale_height: ha,
            g: p.g,
            ssa: p.ssa,
            albedo: p.albedo,
            k,
            solar,
        }
    }

    /// The three profiles `d(h)` at altitude `h` (m above sea level): `[exp(-h / 8 km),
    /// exp(-(h - h0) / H_a), ozone triangle]`.
    #[inline]
    pub fn profile(&self, h: f64) -> [f64; 3] {
        [
            (-h / RAYLEIGH_SCALE_HEIGHT).exp(),
            (-(h - self.ground_altitude) / self.aerosol_scale_height).exp(),
            ozone_triangle(h),
        ]
    }

    /// The vertical columns of the three profiles between altitudes `h1 < h2` (exact).
    pub fn vertical_columns(&self, h1: f64, h2: f64) -> [f64; 3] {
        let hr = RAYLEIGH_SCALE_HEIGHT;
        let ha = self.aerosol_scale_height;
        let h0 = self.ground_altitude;
        [
            hr * ((-h1 / hr).exp() - (-h2 / hr).exp()),
            ha * ((-(h1 - h0) / ha).exp() - (-(h2 - h0) / ha).exp()),
            ozone_column(h1, h2),
        ]
    }

    /// Extinction, scattering by air, scattering by aerosol in band `b` for profiles `d`.
    #[inline]
    pub fn coefficients(&self, b: usize, d: &[f64; 3]) -> (f64, f64, f64) {
        let k = &self.k[b];
        let ext = k[0] * d[0] + k[1] * d[1] + k[2] * d[2];
        (ext, k[0] * d[0], self.ssa * k[1] * d[1])
    }

    /// Optical depth in band `b` of columns `c`.
    #[inline]
    pub fn tau(&self, b: usize, c: &[f64; 3]) -> f64 {
        let k = &self.k[b];
        k[0] * c[0] + k[1] * c[1] + k[2] * c[2]
    }

    /// Vertical optical depth above the ground in band `b`.
    pub fn vertical_tau(&self, b: usize) -> f64 {
        self.tau(
            b,
            &self.vertical_columns(self.ground_altitude, TOP_ALTITUDE),
        )
    }

    /// Radius of the ground, m.
    pub fn ground_radius(&self) -> f64 {
        EARTH_RADIUS + self.ground_altitude
    }

    /// The columns of the three profiles along the ray from altitude `h` in the direction whose
    /// cosine to the local zenith is `mu`, to the top of the atmosphere; `None` if the ray hits
    /// the ground (the sun is below the horizon there). Spherical geometry, numerical quadrature
    /// ([`COLUMN_STEPS`] midpoint steps in `t`, `s = L t^2`, nodes concentrated at the start).
    pub fn columns_to_top(&self, h: f64, mu: f64) -> Option<[f64; 3]> {
        let r = EARTH_RADIUS + h.max(self.ground_altitude);
        let rg = self.ground_radius();
        let rt = EARTH_RADIUS + TOP_ALTITUDE;
        // Hits the ground if the perigee of a downward ray is below the ground radius.
        if mu < 0.0 && r * r * (1.0 - mu * mu) < rg * rg {
            return None;
        }
        let disc = r * r * (mu * mu - 1.0) + rt * rt;
        let len = -r * mu + disc.max(0.0).sqrt();
        if len <= 0.0 {
            return Some([0.0; 3]);
        }
        let mut c = [0.0; 3];
        // For a downward ray, integrate both sides of the perigee separately.
        let (segments, n): (&[(f64, f64)], usize) = if mu < 0.0 {
            let sp = -r * mu; // distance to the perigee
            (&[(0.0, sp), (sp, len)], COLUMN_STEPS)
        } else {
            (&[(0.0, len)], COLUMN_STEPS)
        };
        for &(a, bnd) in segments {
            // Concentrate nodes at the lower end of the segment's altitude: the start for an
            // upward ray, the perigee for a downward one.
            let from_perigee = mu < 0.0 && a == 0.0;
            let l = bnd - a;
            for i in 0..n {
                let t = (i as f64 + 0.5) / n as f64;
                let (s, ds) = (l * t * t, 2.0 * l * t / n as f64);
                let s = if from_perigee { bnd - s } else { a + s };
                let rr = (r * r + s * s + 2.0 * r * s * mu).sqrt();
                let d = self.profile(rr - EARTH_RADIUS);
                for j in 0..3 {
                    c[j] += d[j] * ds;
                }
            }
        }
        Some(c)
    }
}

/// Midpoint steps of [`Optics::columns_to_top`] (per segment).
pub const COLUMN_STEPS: usize = 96;

/// The ozone profile: 0 below 10 km and above 40 km, linear to 1 at 25 km.
#[inline]
pub fn ozone_triangle(h: f64) -> f64 {
    if h <= OZONE_BOTTOM || h >= OZONE_TOP {
        0.0
    } else if h < OZONE_PEAK {
        (h - OZONE_BOTTOM) / (OZONE_PEAK - OZONE_BOTTOM)
    } else {
        (OZONE_TOP - h) / (OZONE_TOP - OZONE_PEAK)
    }
}

/// The exact integral of [`ozone_triangle`] from `h1` to `h2` (piecewise linear: trapezoids
/// between the breakpoints).
pub fn ozone_column(h1: f64, h2: f64) -> f64 {
    let mut pts = vec![h1];
    for b in [OZONE_BOTTOM, OZONE_PEAK, OZONE_TOP] {
        if b > h1 && b < h2 {
            pts.push(b);
        }
    }
    pts.push(h2);
    pts.windows(2)
        .map(|w| 0.5 * (w[1] - w[0]) * (ozone_triangle(w[0]) + ozone_triangle(w[1])))
        .sum()
}

/// A per-band quantity (one value per band of [`BANDS`]) at `nm`, linear between the band
/// centres, in the quantity's own unit per nm. Wavelengths outside the centres' span
/// ([`FIRST_BAND_NM`] to the last centre) take the end value: check them first with
/// [`crate::models::Spectra::check`].
pub fn at_wavelength(values: &[f64; N_BANDS], nm: f64) -> f64 {
    let f = ((nm - FIRST_BAND_NM) / BAND_WIDTH_NM).clamp(0.0, (N_BANDS - 1) as f64);
    let i = (f.floor() as usize).min(N_BANDS - 2);
    let t = f - i as f64;
    values[i] + t * (values[i + 1] - values[i])
}

/// CIE 1931 colour matching functions averaged over each band `[lambda - 5, lambda + 5]` nm
/// (trapezoid on the 1 nm table of [`crate::colour::cmf_table`]; zero outside 360-830 nm).
pub fn band_cmf() -> [[f64; 3]; N_BANDS] {
    let mut out = [[0.0; 3]; N_BANDS];
    for (b, o) in out.iter_mut().enumerate() {
        let c = BANDS[b].0;
        let mut acc = [0.0; 3];
        for k in 0..10 {
            let l0 = c - 5.0 + k as f64;
            let (a, z) = (crate::colour::cmf(l0), crate::colour::cmf(l0 + 1.0));
            for j in 0..3 {
                acc[j] += 0.5 * (a[j] + z[j]);
            }
        }
        *o = acc.map(|v| v / 10.0);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rayleigh_cross_sections_match_the_table() {
        // references/physical.md: 1.6739e-26, 4.5105e-27, 1.6924e-27 cm^2.
        for (nm, cm2) in [
            (400.0, 1.67385e-26),
            (550.0, 4.51047e-27),
            (700.0, 1.69242e-27),
        ] {
            let s = rayleigh_cross_section(nm) * 1e4;
            assert!((s / cm2 - 1.0).abs() < 1e-5, "{nm}: {s}");
        }
    }

    #[test]
    fn rayleigh_optical_depths_are_bodhaines() {
        // Bodhaine et al. 1999 standard column: 0.360, 0.0971, 0.0364 (physical.md: 0.36022,
        // 0.09707, 0.03642), independently of the profile's normalisation.
        let col = rayleigh_standard_column();
        for (nm, tau) in [(400.0, 0.36022), (550.0, 0.09707), (700.0, 0.03642)] {
            let t = rayleigh_cross_section(nm) * col;
            assert!((t / tau - 1.0).abs() < 2e-4, "{nm}: {t}");
        }
        // Through the model's profile and its exact vertical column.
        let o = Optics::new(&AtmosphereParams {
            aod: 0.0,
            alpha: 1.3,
            ssa: 1.0,
            g: 0.7,
            ozone: 0.0,
            albedo: 0.0,
            altitude: 0.0,
            aerosol_scale_height: 1200.0,
            solar_factor: 1.0,
        });
        for (b, tau) in [(4, 0.360), (19, 0.0971), (34, 0.0364)] {
            let t = o.vertical_tau(b);
            assert!((t / tau - 1.0).abs() < 1.5e-3, "band {b}: {t}");
        }
        assert!((rayleigh_sea_level_density() / RAYLEIGH_SEA_LEVEL_DENSITY - 1.0).abs() < 1e-4);
    }

    #[test]
    fn phase_functions_are_normalised() {
        let n = 20000;
        let (mut r, mut h) = (0.0, 0.0);
        for i in 0..n {
            let mu = -1.0 + 2.0 * (i as f64 + 0.5) / n as f64;
            r += rayleigh_phase(mu) * 2.0 * PI * 2.0 / n as f64;
            h += hg_phase(0.7, mu) * 2.0 * PI * 2.0 / n as f64;
        }
        assert!((r - 1.0).abs() < 1e-8, "{r}");
        assert!((h - 1.0).abs() < 1e-4, "{h}");
    }

    #[test]
    fn slant_columns_match_vertical_and_spherical_closed_forms() {
        let o = Optics::new(&AtmosphereParams {
            aod: 0.1,
            alpha: 1.3,
            ssa: 0.9,
            g: 0.7,
            ozone: 300.0,
            albedo: 0.0,
            altitude: 0.0,
            aerosol_scale_height: 1200.0,
            solar_factor: 1.0,
        });
        let v = o.columns_to_top(0.0, 1.0).unwrap();
        let e = o.vertical_columns(0.0, TOP_ALTITUDE);
        for j in 0..3 {
            assert!((v[j] / e[j] - 1.0).abs() < 1e-3, "{j}: {} {}", v[j], e[j]);
        }
        // Ozone column equals the DU column: k * column = sigma * DU * 2.6867e20.
        let tau_o3 = o.k[19][2] * e[2];
        assert!((tau_o3 / (3.5e-25 * 300.0 * DOBSON_UNIT) - 1.0).abs() < 1e-12);
        // Horizontal Rayleigh column from the ground: sqrt(pi R H / 2) H-scaled Chapman limit.
        let c = o.columns_to_top(0.0, 0.0).unwrap()[0];
        let chap =
            (PI * EARTH_RADIUS / (2.0 * RAYLEIGH_SCALE_HEIGHT)).sqrt() * RAYLEIGH_SCALE_HEIGHT;
        assert!((c / chap - 1.0).abs() < 0.01, "{c} vs {chap}");
        assert!(o.columns_to_top(0.0, -0.01).is_none());
        assert!(o.columns_to_top(1000.0, -0.01).is_some());
    }
}

/// The columns of [`Optics::columns_to_top`] tabulated for fast lookup (the sun's path from
/// every point of a view ray): altitude nodes `h = h0 + (top - h0) t^2` and direction nodes
/// `mu = mu_g + (1 - mu_g) u^2`, `t, u` uniform in `0..=1`, with `mu_g(h) = -sqrt(1 - (r_g /
/// r)^2)` the direction grazing the ground; bilinear in `(t, u)`, in the logarithm of the air
/// and aerosol columns (exponential profiles: nearly linear in altitude) and linearly in the
/// ozone column.
#[derive(Debug, Clone, PartialEq)]
pub struct ColumnTable {
    nt: usize,
    nu: usize,
    h0: f64,
    data: Vec<[f64; 3]>,
}

/// Added to the columns before their logarithm (m; no column is this thin but the top's).
const TINY: f64 = 1e-6;

impl ColumnTable {
    /// Nodes in `t` and `u`.
    pub const SIZE: (usize, usize) = (96, 160);

    /// The table of `optics`.
    pub fn new(optics: &Optics) -> Self {
        let (nt, nu) = Self::SIZE;
        let h0 = optics.ground_altitude;
        let mut data = Vec::with_capacity(nt * nu);
        for i in 0..nt {
            let t = i as f64 / (nt - 1) as f64;
            let h = h0 + (TOP_ALTITUDE - h0) * t * t;
            let mg = Self::grazing(optics, h);
            for j in 0..nu {
                let u = j as f64 / (nu - 1) as f64;
                let mu = (mg + (1.0 - mg) * u * u).min(1.0);
                // Just above grazing, so that the ray clears the ground.
                let mu = if j == 0 { mg + 1e-9 } else { mu };
                let c = optics.columns_to_top(h, mu).unwrap_or([0.0; 3]);
                data.push([(c[0] + TINY).ln(), (c[1] + TINY).ln(), c[2]]);
            }
        }
        Self { nt, nu, h0, data }
    }

    /// The table of `optics`, shared by every atmosphere of the same ground altitude and aerosol
    /// scale height: the table holds columns of the density profiles
    /// ([`Optics::profile`]), not optical depths, so it depends on nothing else (not on aod,
    /// alpha, ssa, g, ozone or albedo). A fit that solves 150 atmospheres of one place builds it
    /// once: it was three quarters of the time of each solve at a coarse resolution. The last
    /// [`ColumnTable::SHARED`] tables are kept (a memo of a pure function: the same values as
    /// [`ColumnTable::new`]).
    pub fn shared(optics: &Optics) -> std::sync::Arc<Self> {
        type Memo = Vec<((u64, u64), std::sync::Arc<ColumnTable>)>;
        static MEMO: std::sync::Mutex<Memo> = std::sync::Mutex::new(Vec::new());
        let key = (
            optics.ground_altitude.to_bits(),
            optics.aerosol_scale_height.to_bits(),
        );
        let found = {
            let memo = MEMO.lock().unwrap_or_else(|e| e.into_inner());
            memo.iter().find(|(k, _)| *k == key).map(|(_, t)| t.clone())
        };
        if let Some(t) = found {
            return t;
        }
        // Built outside the lock (two threads may both build one; the values are the same).
        let t = std::sync::Arc::new(Self::new(optics));
        let mut memo = MEMO.lock().unwrap_or_else(|e| e.into_inner());
        if memo.len() >= Self::SHARED {
            memo.remove(0);
        }
        memo.push((key, t.clone()));
        t
    }

    /// Tables [`ColumnTable::shared`] keeps.
    pub const SHARED: usize = 4;

    fn grazing(optics: &Optics, h: f64) -> f64 {
        let r = EARTH_RADIUS + h.max(optics.ground_altitude);
        let q = optics.ground_radius() / r;
        -(1.0 - q * q).max(0.0).sqrt()
    }

    /// The columns from altitude `h` in direction `mu` to the top; `None` when the ray hits
    /// the ground.
    #[inline]
    pub fn get(&self, optics: &Optics, h: f64, mu: f64) -> Option<[f64; 3]> {
        let rg = optics.ground_radius();
        let r = EARTH_RADIUS + h.max(self.h0);
        if mu < 0.0 && r * r * (1.0 - mu * mu) < rg * rg {
            return None;
        }
        let tf = (((h - self.h0) / (TOP_ALTITUDE - self.h0)).max(0.0).sqrt()
            * (self.nt - 1) as f64)
            .min((self.nt - 1) as f64 - 1e-9);
        let i = tf as usize;
        let ft = tf - i as f64;
        let mut out = [0.0; 3];
        for (k, w) in [(i, 1.0 - ft), (i + 1, ft)] {
            let t = k as f64 / (self.nt - 1) as f64;
            let hk = self.h0 + (TOP_ALTITUDE - self.h0) * t * t;
            let mg = Self::grazing(optics, hk);
            let u = ((mu - mg) / (1.0 - mg)).clamp(0.0, 1.0).sqrt() * (self.nu - 1) as f64;
            let u = u.min((self.nu - 1) as f64 - 1e-9);
            let j = u as usize;
            let fu = u - j as f64;
            let (a, b) = (&self.data[k * self.nu + j], &self.data[k * self.nu + j + 1]);
            for s in 0..3 {
                out[s] += w * (a[s] + fu * (b[s] - a[s]));
            }
        }
        Some([out[0].exp() - TINY, out[1].exp() - TINY, out[2]].map(|v| v.max(0.0)))
    }
}

#[cfg(test)]
mod table_tests {
    use super::*;

    #[test]
    fn the_shared_column_table_is_the_table_of_any_aerosol_amount() {
        // Columns of density: the same table for every aod, ssa and albedo of one place, and
        // another for another ground altitude or aerosol scale height.
        let params = |aod: f64, altitude: f64, ha: f64| AtmosphereParams {
            aod,
            alpha: 1.3,
            ssa: 0.9,
            g: 0.7,
            ozone: 300.0,
            albedo: 0.1,
            altitude,
            aerosol_scale_height: ha,
            solar_factor: 1.0,
        };
        let a = Optics::new(&params(0.05, 0.0, 1200.0));
        let b = Optics::new(&AtmosphereParams {
            ssa: 0.8,
            albedo: 0.3,
            ozone: 250.0,
            ..params(0.4, 0.0, 1200.0)
        });
        let ta = ColumnTable::shared(&a);
        assert!(*ta == ColumnTable::new(&b));
        assert!(std::sync::Arc::ptr_eq(&ta, &ColumnTable::shared(&b)));
        let high = Optics::new(&params(0.05, 1500.0, 1200.0));
        assert!(*ColumnTable::shared(&high) == ColumnTable::new(&high));
        assert!(*ColumnTable::shared(&high) != *ta);
        let thick = Optics::new(&params(0.05, 0.0, 2000.0));
        assert!(*ColumnTable::shared(&thick) != *ta);
    }

    #[test]
    fn column_table_matches_the_direct_quadrature() {
        let o = Optics::new(&AtmosphereParams {
            aod: 0.2,
            alpha: 1.3,
            ssa: 0.9,
            g: 0.7,
            ozone: 300.0,
            albedo: 0.1,
            altitude: 0.0,
            aerosol_scale_height: 1200.0,
            solar_factor: 1.0,
        });
        let t = ColumnTable::new(&o);
        let mut worst: f64 = 0.0;
        for &h in &[0.0, 137.0, 950.0, 3300.0, 12_345.0, 27_000.0, 51_000.0] {
            for &mu in &[1.0, 0.83, 0.5, 0.26, 0.1, 0.03, 0.0] {
                let (a, b) = (t.get(&o, h, mu).unwrap(), o.columns_to_top(h, mu).unwrap());
                // Relative to the optical depth that matters: the total slant column in band 550.
                let (ta, tb) = (o.tau(19, &a), o.tau(19, &b));
                let e = (ta - tb).abs() / tb.max(1e-3);
                if e > 1e-3 {
                    let _ = std::io::Write::write_fmt(
                        &mut std::io::stderr(),
                        format_args!("h {h} mu {mu}: {ta} vs {tb}\n"),
                    );
                }
                worst = worst.max(e);
            }
        }
        assert!(worst < 2e-3, "{worst}");
    }
}
