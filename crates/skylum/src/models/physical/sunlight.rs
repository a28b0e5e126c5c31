//! The sunlight of a physical sky at the ground: the direct beam, and the sky's radiance
//! integrated over the upper hemisphere.

use super::*;

/// Sunlight at the ground per band (W m^-2 nm^-1): the direct normal irradiance, and the
/// diffuse and global horizontal irradiance.
#[derive(Debug, Clone, PartialEq)]
pub struct Sunlight {
    /// Direct normal irradiance of the sun's disc.
    pub direct_normal: [f64; N_BANDS],
    /// Sky radiance integrated over the upper hemisphere, cosine weighted.
    pub diffuse_horizontal: [f64; N_BANDS],
    /// `direct_normal cos theta_s + diffuse_horizontal`.
    pub global_horizontal: [f64; N_BANDS],
}

impl Sunlight {
    /// The three quantities with their names: `direct_normal`, `diffuse_horizontal`,
    /// `global_horizontal` (what `skylum sunlight` prints, in this order).
    pub fn named(&self) -> [(&'static str, &[f64; N_BANDS]); 3] {
        [
            ("direct_normal", &self.direct_normal),
            ("diffuse_horizontal", &self.diffuse_horizontal),
            ("global_horizontal", &self.global_horizontal),
        ]
    }

    /// Irradiance over the bands (360-830 nm), W/m^2: `sum E_b x 10 nm`.
    pub fn irradiance(e: &[f64; N_BANDS]) -> f64 {
        e.iter().sum::<f64>() * BAND_WIDTH_NM
    }

    /// Illuminance, lx: `683 lm/W x sum ybar_b E_b x 10 nm`, with the bands' colour-matching
    /// weights ([`atmosphere::band_cmf`], the sky's own).
    pub fn illuminance(e: &[f64; N_BANDS]) -> f64 {
        let cmf = band_cmf();
        (0..N_BANDS)
            .map(|b| LUMINOUS_EFFICACY * BAND_WIDTH_NM * cmf[b][1] * e[b])
            .sum()
    }

    /// Spectral irradiance at `nm` (W m^-2 nm^-1), linear between band centres (within
    /// [`SPECTRA`]'s range; check wavelengths with [`crate::models::Spectra::check`]).
    pub fn at(e: &[f64; N_BANDS], nm: f64) -> f64 {
        atmosphere::at_wavelength(e, nm)
    }
}

/// The sunlight of a physical sky: the direct beam along the sun's spherical path, and the
/// diffuse horizontal irradiance `int L cos Z d omega`, with single scattering integrated by
/// [`crate::integrate::Quadrature`] (8 x 8 Gauss nodes in `Z`, 72 azimuths aligned on the sun,
/// each direction's own ray march) and the multiple-scattering mode 0 (the only one that
/// survives the azimuth integral) by the trapezoid on the view zenith nodes.
pub fn sunlight(sky: &PhysicalSky) -> Sunlight {
    let direct_normal = sky.direct_normal();
    let q = crate::integrate::Quadrature {
        zenith_panels: 8,
        azimuth_steps: 72,
    };
    let ss = single_scattering_irradiance(sky, &q);
    let ms = &sky.ms;
    let nv = ms.views;
    let mut diffuse = [0.0; N_BANDS];
    for (b, d) in diffuse.iter_mut().enumerate() {
        // 2 pi int L_0(theta) cos theta sin theta d theta, trapezoid on the nodes.
        let h = FRAC_PI_2 / (nv - 1) as f64;
        let mut m0 = 0.0;
        for v in 0..nv {
            let th = h * v as f64;
            let w = if v == 0 || v == nv - 1 { 0.5 } else { 1.0 };
            m0 += w * ms.at(b, v, 0) * th.cos() * th.sin() * h;
        }
        *d = ss[b] + 2.0 * PI * m0;
    }
    let cz = sky.table.sun_vec[2];
    let global_horizontal = std::array::from_fn(|b| direct_normal[b] * cz + diffuse[b]);
    Sunlight {
        direct_normal,
        diffuse_horizontal: diffuse,
        global_horizontal,
    }
}

/// `int L_single cos Z d omega` per band.
pub(super) fn single_scattering_irradiance(
    sky: &PhysicalSky,
    q: &crate::integrate::Quadrature,
) -> [f64; N_BANDS] {
    let mut out = [0.0; N_BANDS];
    let sun_az = sky.table.sun.azimuth();
    let res = sky.model.resolution;
    // The quadrature's nodes, then every band's integral over the same ray marches.
    let mut nodes: Vec<(f64, f64)> = Vec::new();
    q.cos_weighted(sun_az, |z, a| {
        nodes.push((z, a));
        0.0
    });
    let spectra: Vec<[f64; N_BANDS]> = nodes
        .iter()
        .map(|&(z, a)| {
            let v = view_vector(z, a - sun_az);
            let cg = v[0] * sky.table.sun_vec[0] + v[2] * sky.table.sun_vec[2];
            let pr = rayleigh_phase(cg);
            let pa = hg_phase(sky.optics.g, cg);
            let s = solver::single_scattering(&sky.optics, None, v, sky.table.sun_vec, res.path_steps);
            std::array::from_fn(|b| sky.optics.solar[b] * (pr * s[b][0] + pa * s[b][1]))
        })
        .collect();
    for (b, o) in out.iter_mut().enumerate() {
        let mut i = 0usize;
        *o = q.cos_weighted(sun_az, |_, _| {
            let v = spectra[i][b];
            i += 1;
            v
        });
    }
    out
}
