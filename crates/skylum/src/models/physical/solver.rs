//! The radiative transfer of the physical sky: transmittance, single scattering in a spherical
//! shell, and multiple scattering to convergence.
//!
//! # The scheme, and why
//!
//! The sky seen from the ground is split into the light scattered once on its way from the sun
//! (single scattering) and the rest (two or more scattering events, including reflections by
//! the ground).
//!
//! **Single scattering** is computed exactly in a spherical shell (ground radius 6360 km plus
//! the site's altitude, top at 60 km): the view ray is marched from the observer to the top of
//! the atmosphere, and at each point the sun's light arrives attenuated along its own spherical
//! path ([`Optics::columns_to_top`]), or not at all in the Earth's shadow. This is the part with
//! the sharp structure (the aureole of a forward-scattering aerosol, the horizon, a low sun),
//! so it gets no approximation but the quadrature along the ray. Along the ray the phase
//! functions do not change (the scattering angle is the angle `gamma` between view and sun), so
//! the ray march gives, per band, two integrals `A_air`, `A_aer` and the radiance is
//! `E0 (p_air(gamma) A_air + p_aer(gamma) A_aer)` ([`single_scattering`]).
//!
//! **Multiple scattering** is the smooth part. It is solved by successive orders of scattering
//! (each order the scattering of the previous one, until an order adds less than
//! [`Resolution::tolerance`] of the total) in the *pseudo-spherical* approximation of
//! radiative-transfer codes (Dahlback & Stamnes 1991, the `pseudospherical` option of
//! libRadtran's DISORT): the diffuse field is that of plane-parallel layers (a discrete-ordinate
//! field, double-Gauss in the cosine of the zenith angle and a Fourier cosine series in the
//! azimuth from the sun), but the sun's beam that feeds it is attenuated along spherical paths.
//! The plane-parallel field gives the multiple-scattering *source* `J(h, mu, phi)` at every
//! altitude, which is then integrated along the *spherical* line of sight from the observer
//! (local zenith angle of the ray changing as it rises), so that the horizon stays finite and
//! right. Bruneton 2017 instead keeps four-dimensional tables in `(r, mu, mu_s, nu)` for every
//! order; for the sky seen from one altitude the pseudo-spherical field is the same physics at a
//! fraction of the cost on a CPU, the error of treating only the diffuse field as plane-parallel
//! is known to be small for the sun above a few degrees (Dahlback & Stamnes 1991), and what the
//! approximation leaves is measured in the tests (convergence in every resolution, energy
//! balance, the optically thin limit) and against an independent Monte Carlo solution (the
//! issue's report).
//!
//! Within a layer the source is linear in optical depth (exact exponential integrals of a linear
//! source), the layers thin near the ground (`h_k = h0 + (top - h0) (k / L)^2`). Each order's
//! angular integral is, per Fourier mode `m`, a matrix on the Gauss nodes:
//! `J_m(mu) = sum_j w_j K_m(mu, mu_j) I_m(mu_j)`, `K_m = int_0^2pi p(cos Theta) cos(m dphi) d dphi`
//! (Chandrasekhar 1950 ch. VI; the `m = 0` rows renormalised so that the discrete phase function
//! integrates to 1, which makes the conservative case conserve energy exactly up to the
//! transport). The Lambertian ground reflects `albedo / pi` times the downward irradiance of the
//! previous order (mode 0 only). Radiance is in the "viewing" convention: `mu > 0` is a direction
//! one looks up along (light travelling down).

use super::atmosphere::{
    hg_phase, rayleigh_phase, ColumnTable, Optics, EARTH_RADIUS, N_BANDS, TOP_ALTITUDE,
};
use std::f64::consts::PI;

/// Resolution of the solver. Every step is checked in the tests by halving it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Resolution {
    /// Gauss nodes per hemisphere of the discrete-ordinate field.
    pub streams: usize,
    /// Plane-parallel layers.
    pub layers: usize,
    /// Fourier modes in azimuth (`m = 0 .. modes - 1`).
    pub modes: usize,
    /// Nodes in local zenith angle (0..=90 deg) of the multiple-scattering source.
    pub source_zeniths: usize,
    /// Steps along a line of sight (midpoints in `t`, `s = L t^2`).
    pub path_steps: usize,
    /// Nodes of the ground-level view zenith angle (0..=90 deg) in the output tables.
    pub view_zeniths: usize,
    /// Nodes of the azimuth from the sun (0..=180 deg) in the sky's tables.
    pub view_azimuths: usize,
    /// Successive orders stop when one adds less than this fraction of the largest radiance.
    pub tolerance: f64,
    /// At most this many orders.
    pub max_orders: usize,
}

impl Default for Resolution {
    fn default() -> Self {
        Self {
            streams: 16,
            layers: 48,
            modes: 24,
            source_zeniths: 31,
            path_steps: 64,
            view_zeniths: 91,
            view_azimuths: 61,
            tolerance: 1e-4,
            max_orders: 300,
        }
    }
}

/// Gauss-Legendre nodes and weights on `[0, 1]` (Newton's iteration on `P_n`; Press et al.,
/// Numerical Recipes, `gauleg`).
pub fn gauss_legendre_01(n: usize) -> (Vec<f64>, Vec<f64>) {
    let mut x = vec![0.0; n];
    let mut w = vec![0.0; n];
    for i in 0..n {
        let mut z = (PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        let mut dp = 1.0;
        for _ in 0..100 {
            let (mut p1, mut p2) = (1.0, 0.0);
            for j in 0..n {
                let p3 = p2;
                p2 = p1;
                p1 = ((2 * j + 1) as f64 * z * p2 - j as f64 * p3) / (j + 1) as f64;
            }
            dp = n as f64 * (z * p1 - p2) / (z * z - 1.0);
            let z1 = z;
            z = z1 - p1 / dp;
            if (z - z1).abs() < 1e-15 {
                break;
            }
        }
        x[i] = 0.5 * (1.0 - z);
        w[i] = 1.0 / ((1.0 - z * z) * dp * dp);
    }
    (x, w)
}

/// The Fourier cosine kernels of a phase function `p`: `K_m(mu_a, mu_b) = int_0^2pi p(cos
/// Theta) cos(m dphi) d dphi` with `cos Theta = mu_a mu_b + sqrt(1 - mu_a^2) sqrt(1 - mu_b^2)
/// cos dphi`, by the trapezoidal rule on `[0, pi]` (spectrally accurate for the periodic,
/// smooth integrand). Returns `[m][a][b]` flattened.
fn fourier_kernels(
    p: &dyn Fn(f64) -> f64,
    mu_a: &[f64],
    mu_b: &[f64],
    modes: usize,
    steps: usize,
) -> Vec<f64> {
    let (na, nb) = (mu_a.len(), mu_b.len());
    let mut k = vec![0.0; modes * na * nb];
    let cosm: Vec<Vec<f64>> = (0..=steps)
        .map(|i| {
            let d = PI * i as f64 / steps as f64;
            (0..modes).map(|m| (m as f64 * d).cos()).collect()
        })
        .collect();
    let cos_d: Vec<f64> = (0..=steps)
        .map(|i| (PI * i as f64 / steps as f64).cos())
        .collect();
    let h = PI / steps as f64;
    for a in 0..na {
        let sa = (1.0 - mu_a[a] * mu_a[a]).max(0.0).sqrt();
        for b in 0..nb {
            let sb = (1.0 - mu_b[b] * mu_b[b]).max(0.0).sqrt();
            for (i, cm) in cosm.iter().enumerate() {
                let wt = if i == 0 || i == steps { 0.5 } else { 1.0 } * 2.0 * h;
                let c = mu_a[a] * mu_b[b] + sa * sb * cos_d[i];
                let v = p(c.clamp(-1.0, 1.0)) * wt;
                for m in 0..modes {
                    k[(m * na + a) * nb + b] += v * cm[m];
                }
            }
        }
    }
    k
}

/// Steps of the azimuthal quadrature of the kernels.
const KERNEL_STEPS: usize = 360;

/// `(e^-x, (1 - e^-x)/x - e^-x, 1 - (1 - e^-x)/x)`: transmission and the weights of the source
/// at the entering and exiting side of a layer of optical thickness `x` along the ray, for a
/// source linear in optical depth.
#[inline]
fn layer_coefficients(x: f64) -> (f64, f64, f64) {
    let e = (-x).exp();
    let q = if x < 1e-4 {
        1.0 - x / 2.0 + x * x / 6.0 - x * x * x / 24.0
    } else {
        (1.0 - e) / x
    };
    (e, q - e, 1.0 - q)
}

/// The multiple-scattering radiance at the ground for one sun, per band: `[band][view zenith
/// node][mode]`, `L(theta, phi) = sum_m L_m(theta) cos(m phi)`, W m^-2 sr^-1 nm^-1.
#[derive(Debug, Clone, PartialEq)]
pub struct GroundField {
    /// `[band][view][mode]` flattened.
    pub values: Vec<f64>,
    /// View zenith nodes.
    pub views: usize,
    /// Fourier modes.
    pub modes: usize,
    /// The most orders any band and mode needed.
    pub orders: usize,
    /// Whether every band and mode converged within `max_orders`.
    pub converged: bool,
}

impl GroundField {
    /// `L_m(theta_v)` of band `b`.
    #[inline]
    pub fn at(&self, b: usize, v: usize, m: usize) -> f64 {
        self.values[(b * self.views + v) * self.modes + m]
    }
}

/// How the sun's beam is attenuated on its way to each layer.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Beam {
    /// Along spherical paths (pseudo-spherical; the model).
    Spherical,
    /// `exp(-tau / mu_s)` (plane-parallel; for the energy-balance test).
    PlaneParallel,
}

/// The plane-parallel layers and kernels shared by every band.
struct Setup {
    n: usize,
    mu: Vec<f64>,
    w: Vec<f64>,
    profiles: Vec<[f64; 3]>,
    layer_columns: Vec<[f64; 3]>,
    sun_columns: Vec<Option<[f64; 3]>>,
    /// `[m][a][b]` with the weight `w_b` included.
    k_air: Vec<f64>,
    k_aer: Vec<f64>,
    /// Beam: `[m][a]`, the Fourier coefficient `p_m(mu_a, mu_s)`.
    b_air: Vec<f64>,
    b_aer: Vec<f64>,
    /// Source on the output local-zenith grid: `[m][o][b]` with `w_b`.
    ko_air: Vec<f64>,
    ko_aer: Vec<f64>,
    mu_s: f64,
}

fn setup(optics: &Optics, res: &Resolution, mu_s: f64, beam: Beam) -> Setup {
    let n = res.streams;
    let (x, wq) = gauss_legendre_01(n);
    let mut mu = x.clone();
    mu.extend(x.iter().map(|v| -v));
    let mut w = wq.clone();
    w.extend(wq.iter());
    let h0 = optics.ground_altitude;
    let l = res.layers;
    let heights: Vec<f64> = (0..=l)
        .map(|k| h0 + (TOP_ALTITUDE - h0) * (k as f64 / l as f64).powi(2))
        .collect();
    let profiles = heights.iter().map(|&h| optics.profile(h)).collect();
    let layer_columns = heights
        .windows(2)
        .map(|hw| optics.vertical_columns(hw[0], hw[1]))
        .collect();
    let sun_columns = heights
        .iter()
        .map(|&h| match beam {
            Beam::Spherical => optics.columns_to_top(h, mu_s),
            Beam::PlaneParallel => {
                (mu_s > 0.0).then(|| optics.vertical_columns(h, TOP_ALTITUDE).map(|c| c / mu_s))
            }
        })
        .collect();
    let modes = res.modes;
    let g = optics.g;
    let p_air = |c: f64| rayleigh_phase(c);
    let p_aer = move |c: f64| hg_phase(g, c);
    let m_air = modes.min(3);
    let mut k_air = fourier_kernels(&p_air, &mu, &mu, m_air, KERNEL_STEPS);
    k_air.resize(modes * 4 * n * n, 0.0);
    let mut k_aer = fourier_kernels(&p_aer, &mu, &mu, modes, KERNEL_STEPS);
    let nn = 2 * n;
    for k in [&mut k_air, &mut k_aer] {
        // Renormalise mode 0 so that sum_b w_b K_0(a, b) = 1, then fold in the weights.
        for a in 0..nn {
            let s: f64 = (0..nn).map(|b| w[b] * k[a * nn + b]).sum();
            for b in 0..nn {
                k[a * nn + b] /= s;
            }
        }
        for m in 0..modes {
            for a in 0..nn {
                for b in 0..nn {
                    k[(m * nn + a) * nn + b] *= w[b];
                }
            }
        }
    }
    let beam_coeffs = |p: &dyn Fn(f64) -> f64, nm: usize| {
        let mut bk = fourier_kernels(p, &mu, &[mu_s], nm, KERNEL_STEPS);
        bk.resize(modes * nn, 0.0);
        for m in 0..modes {
            let f = if m == 0 { 1.0 / (2.0 * PI) } else { 1.0 / PI };
            for a in 0..nn {
                bk[m * nn + a] *= f;
            }
        }
        let s: f64 = (0..nn).map(|a| 2.0 * PI * w[a] * bk[a]).sum();
        for m in 0..modes {
            for a in 0..nn {
                bk[m * nn + a] /= s;
            }
        }
        bk
    };
    let b_air = beam_coeffs(&p_air, m_air);
    let b_aer = beam_coeffs(&p_aer, modes);
    let no = res.source_zeniths;
    let mu_o: Vec<f64> = (0..no)
        .map(|o| (0.5 * PI * o as f64 / (no - 1) as f64).cos())
        .collect();
    let out_kernel = |p: &dyn Fn(f64) -> f64, nm: usize| {
        let mut k = fourier_kernels(p, &mu_o, &mu, nm, KERNEL_STEPS);
        k.resize(modes * no * nn, 0.0);
        for o in 0..no {
            let s: f64 = (0..nn).map(|b| w[b] * k[o * nn + b]).sum();
            for b in 0..nn {
                k[o * nn + b] /= s;
            }
        }
        for m in 0..modes {
            for o in 0..no {
                for b in 0..nn {
                    k[(m * no + o) * nn + b] *= w[b];
                }
            }
        }
        k
    };
    let ko_air = out_kernel(&p_air, m_air);
    let ko_aer = out_kernel(&p_aer, modes);
    Setup {
        n,
        mu,
        w,
        profiles,
        layer_columns,
        sun_columns,
        k_air,
        k_aer,
        b_air,
        b_aer,
        ko_air,
        ko_aer,
        mu_s,
    }
}

/// The converged plane-parallel field of one band: `I_sum[m][k][a]` (all orders from one up)
/// and the per-band coefficients.
struct BandField {
    sum: Vec<f64>,
    a_air: Vec<f64>,
    a_aer: Vec<f64>,
    direct_ground: f64,
    orders: usize,
    converged: bool,
}

fn solve_band(optics: &Optics, res: &Resolution, s: &Setup, b: usize) -> BandField {
    let n = s.n;
    let nn = 2 * n;
    let l = res.layers;
    let nk = l + 1;
    let modes = res.modes;
    let f0 = optics.solar[b];
    let mut a_air = vec![0.0; nk];
    let mut a_aer = vec![0.0; nk];
    for k in 0..nk {
        let (ext, sa, sm) = optics.coefficients(b, &s.profiles[k]);
        a_air[k] = sa / ext;
        a_aer[k] = sm / ext;
    }
    let t_sun: Vec<f64> = s
        .sun_columns
        .iter()
        .map(|c| c.map_or(0.0, |c| (-optics.tau(b, &c)).exp()))
        .collect();
    // Transport coefficients per layer and node.
    let mut coef = vec![(0.0, 0.0, 0.0); l * nn];
    for k in 0..l {
        let dt = optics.tau(b, &s.layer_columns[k]);
        for a in 0..nn {
            coef[k * nn + a] = layer_coefficients(dt / s.mu[a].abs());
        }
    }
    let transport = |j: &[f64], ground: f64, out: &mut [f64]| {
        for a in 0..n {
            out[l * nn + a] = 0.0;
            for k in (0..l).rev() {
                let (e, ci, co) = coef[k * nn + a];
                out[k * nn + a] =
                    out[(k + 1) * nn + a] * e + j[(k + 1) * nn + a] * ci + j[k * nn + a] * co;
            }
        }
        for a in n..nn {
            out[a] = ground;
            for k in 0..l {
                let (e, ci, co) = coef[k * nn + a];
                out[(k + 1) * nn + a] =
                    out[k * nn + a] * e + j[k * nn + a] * ci + j[(k + 1) * nn + a] * co;
            }
        }
    };
    let down_irradiance =
        |i: &[f64]| -> f64 { (0..n).map(|a| 2.0 * PI * s.w[a] * s.mu[a] * i[a]).sum() };
    let direct_ground = s.mu_s.max(0.0) * f0 * t_sun[0];
    let mut sum = vec![0.0; modes * nk * nn];
    let mut j = vec![0.0; nk * nn];
    let mut cur = vec![0.0; nk * nn];
    let mut reference = 0.0f64;
    let mut orders = 0;
    let mut converged = true;
    for m in 0..modes {
        let use_air = m < 3;
        for k in 0..nk {
            for a in 0..nn {
                let mut v = a_aer[k] * s.b_aer[m * nn + a];
                if use_air {
                    v += a_air[k] * s.b_air[m * nn + a];
                }
                j[k * nn + a] = v * f0 * t_sun[k];
            }
        }
        let ground = if m == 0 {
            optics.albedo / PI * direct_ground
        } else {
            0.0
        };
        transport(&j, ground, &mut cur);
        let total = &mut sum[m * nk * nn..(m + 1) * nk * nn];
        total.copy_from_slice(&cur);
        let mut order = 1;
        loop {
            let biggest = cur.iter().fold(0.0f64, |x, v| x.max(v.abs()));
            if m == 0 {
                reference = total.iter().fold(0.0f64, |x, v| x.max(v.abs()));
            }
            if biggest <= res.tolerance * reference || biggest == 0.0 {
                break;
            }
            if order >= res.max_orders {
                converged = false;
                break;
            }
            // Scatter the last order.
            let ka = &s.k_aer[m * nn * nn..(m + 1) * nn * nn];
            let kr = &s.k_air[m * nn * nn..(m + 1) * nn * nn];
            for k in 0..nk {
                let ik = &cur[k * nn..(k + 1) * nn];
                for a in 0..nn {
                    let mut va = 0.0;
                    let row = &ka[a * nn..(a + 1) * nn];
                    for bb in 0..nn {
                        va += row[bb] * ik[bb];
                    }
                    let mut v = a_aer[k] * va;
                    if use_air {
                        let row = &kr[a * nn..(a + 1) * nn];
                        let mut vr = 0.0;
                        for bb in 0..nn {
                            vr += row[bb] * ik[bb];
                        }
                        v += a_air[k] * vr;
                    }
                    j[k * nn + a] = v;
                }
            }
            let ground = if m == 0 {
                optics.albedo / PI * down_irradiance(&cur[0..nn])
            } else {
                0.0
            };
            transport(&j, ground, &mut cur);
            for (t, c) in total.iter_mut().zip(&cur) {
                *t += c;
            }
            order += 1;
        }
        orders = orders.max(order);
    }
    BandField {
        sum,
        a_air,
        a_aer,
        direct_ground,
        orders,
        converged,
    }
}

/// Fluxes of the plane-parallel field of one band (W m^-2 nm^-1), for the energy balance:
/// `(upward at the top, downward diffuse at the ground, direct at the ground, upward at the
/// ground, incoming at the top mu_s E0)`.
pub fn fluxes(
    optics: &Optics,
    res: &Resolution,
    mu_s: f64,
    b: usize,
    beam: Beam,
) -> (f64, f64, f64, f64, f64) {
    let s = setup(optics, res, mu_s, beam);
    let f = solve_band(optics, res, &s, b);
    let n = s.n;
    let nn = 2 * n;
    let l = res.layers;
    let top = &f.sum[l * nn..(l + 1) * nn];
    let bottom = &f.sum[0..nn];
    let up_top: f64 = (n..nn)
        .map(|a| 2.0 * PI * s.w[a] * s.mu[a].abs() * top[a])
        .sum();
    let down_bottom: f64 = (0..n)
        .map(|a| 2.0 * PI * s.w[a] * s.mu[a] * bottom[a])
        .sum();
    let up_bottom: f64 = (n..nn)
        .map(|a| 2.0 * PI * s.w[a] * s.mu[a].abs() * bottom[a])
        .sum();
    (
        up_top,
        down_bottom,
        f.direct_ground,
        up_bottom,
        mu_s * optics.solar[b],
    )
}

/// Runs `f` for every band, in parallel with the feature `parallel`.
fn map_bands<T: Send>(f: impl Fn(usize) -> T + Sync + Send) -> Vec<T> {
    #[cfg(feature = "parallel")]
    {
        use rayon::prelude::*;
        (0..N_BANDS).into_par_iter().map(f).collect()
    }
    #[cfg(not(feature = "parallel"))]
    {
        (0..N_BANDS).map(f).collect()
    }
}

/// A line of sight from the observer at the ground: the nodes of the march.
#[derive(Debug, Clone)]
pub(crate) struct PathNode {
    /// Altitude above sea level, m.
    pub h: f64,
    /// Cosine of the ray's local zenith angle.
    pub mu: f64,
    /// Step length, m.
    pub ds: f64,
    /// Columns of the three profiles from the observer to the node.
    pub col: [f64; 3],
    /// Profiles at the node.
    pub d: [f64; 3],
    /// Position relative to the Earth's centre (observer on the z axis).
    pub p: [f64; 3],
}

/// The march along the ray from the ground observer in direction `v` (unit vector, z up) to the
/// top of the atmosphere: midpoints in `t`, `s = L t^2`, the columns accumulated by the midpoint
/// rule (half a step at each node).
pub(crate) fn line_of_sight(optics: &Optics, v: [f64; 3], steps: usize) -> Vec<PathNode> {
    let r0 = optics.ground_radius();
    let rt = EARTH_RADIUS + TOP_ALTITUDE;
    let mu = v[2];
    let len = -r0 * mu + (r0 * r0 * (mu * mu - 1.0) + rt * rt).sqrt();
    let mut out = Vec::with_capacity(steps);
    let mut col = [0.0; 3];
    let mut prev_half = [0.0; 3];
    for i in 0..steps {
        let t = (i as f64 + 0.5) / steps as f64;
        let s = len * t * t;
        let ds = 2.0 * len * t / steps as f64;
        let p = [s * v[0], s * v[1], r0 + s * v[2]];
        let r = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt();
        let h = r - EARTH_RADIUS;
        let d = optics.profile(h);
        let half = d.map(|x| 0.5 * x * ds);
        for j in 0..3 {
            col[j] += prev_half[j] + half[j];
        }
        prev_half = half;
        out.push(PathNode {
            h,
            mu: (r0 * mu + s) / r,
            ds,
            col,
            d,
            p,
        });
    }
    out
}

/// The two single-scattering integrals per band along the ray `v` for the sun `sun` (unit
/// vectors, z up at the observer): `A_air = int beta_air T_view T_sun ds`,
/// `A_aer = int beta_aer,sca T_view T_sun ds`; the radiance is
/// `E0 (p_air(gamma) A_air + p_aer(gamma) A_aer)`. The sun's columns from `columns` (a table
/// of `optics`), or by direct quadrature when `None`.
pub fn single_scattering(
    optics: &Optics,
    columns: Option<&ColumnTable>,
    v: [f64; 3],
    sun: [f64; 3],
    steps: usize,
) -> [[f64; 2]; N_BANDS] {
    let path = line_of_sight(optics, v, steps);
    let mut out = [[0.0; 2]; N_BANDS];
    for node in &path {
        let r = node.h + EARTH_RADIUS;
        let mu_s = (node.p[0] * sun[0] + node.p[1] * sun[1] + node.p[2] * sun[2]) / r;
        let sc = match columns {
            Some(t) => t.get(optics, node.h, mu_s),
            None => optics.columns_to_top(node.h, mu_s),
        };
        let Some(sc) = sc else {
            continue;
        };
        let c = [
            node.col[0] + sc[0],
            node.col[1] + sc[1],
            node.col[2] + sc[2],
        ];
        for (b, o) in out.iter_mut().enumerate() {
            let t = (-optics.tau(b, &c)).exp();
            let (_, sa, sm) = optics.coefficients(b, &node.d);
            o[0] += sa * t * node.ds;
            o[1] += sm * t * node.ds;
        }
    }
    out
}

/// The multiple-scattering radiance at the ground for a sun at zenith-angle cosine `mu_s`:
/// every order from two up, the plane-parallel source integrated along spherical lines of sight
/// at the view zenith nodes `0..=90 deg` ([`Resolution::view_zeniths`]).
pub fn multiple_scattering(optics: &Optics, res: &Resolution, mu_s: f64) -> GroundField {
    multiple_scattering_with(optics, res, mu_s, Beam::Spherical)
}

/// [`multiple_scattering`] with a choice of beam attenuation.
pub fn multiple_scattering_with(
    optics: &Optics,
    res: &Resolution,
    mu_s: f64,
    beam: Beam,
) -> GroundField {
    multiple_scattering_and_irradiance(optics, res, mu_s, beam).0
}

/// [`multiple_scattering_with`] and, per band, the global (direct plus diffuse) irradiance on
/// the ground that the solver's Lambertian ground reflects, W m^-2 nm^-1: the direct beam
/// `mu_s E0 T` plus the downward flux of the plane-parallel field (all orders) at the ground.
/// With a black ground it is the `E(0)` of the rational albedo law that `physical-fast` uses.
pub fn multiple_scattering_and_irradiance(
    optics: &Optics,
    res: &Resolution,
    mu_s: f64,
    beam: Beam,
) -> (GroundField, [f64; N_BANDS]) {
    let s = setup(optics, res, mu_s, beam);
    let nv = res.view_zeniths;
    let no = res.source_zeniths;
    let l = res.layers;
    let h0 = optics.ground_altitude;
    // Geometry of the lines of sight, shared by all bands.
    let paths: Vec<Vec<PathNode>> = (0..nv)
        .map(|v| {
            let th = 0.5 * PI * v as f64 / (nv - 1) as f64;
            line_of_sight(optics, [th.sin(), 0.0, th.cos()], res.path_steps)
        })
        .collect();
    let per_band = map_bands(|b| {
        let f = solve_band(optics, res, &s, b);
        let nn = 2 * s.n;
        let nk = l + 1;
        let modes = res.modes;
        // Source on the output grid: J[m][k][o].
        let mut jo = vec![0.0; modes * nk * no];
        for m in 0..modes {
            let ka = &s.ko_aer[m * no * nn..(m + 1) * no * nn];
            let kr = &s.ko_air[m * no * nn..(m + 1) * no * nn];
            for k in 0..nk {
                let ik = &f.sum[(m * nk + k) * nn..(m * nk + k + 1) * nn];
                for o in 0..no {
                    let (mut va, mut vr) = (0.0, 0.0);
                    for bb in 0..nn {
                        va += ka[o * nn + bb] * ik[bb];
                        vr += kr[o * nn + bb] * ik[bb];
                    }
                    jo[(m * nk + k) * no + o] = f.a_aer[k] * va + f.a_air[k] * vr;
                }
            }
        }
        let mut out = vec![0.0; nv * modes];
        for (v, path) in paths.iter().enumerate() {
            for node in path {
                let kf = (l as f64 * ((node.h - h0) / (TOP_ALTITUDE - h0)).max(0.0).sqrt())
                    .min(l as f64 - 1e-9);
                let k0 = kf.floor() as usize;
                let fk = kf - k0 as f64;
                let of = (node.mu.clamp(-1.0, 1.0).acos() / (0.5 * PI) * (no - 1) as f64)
                    .min((no - 1) as f64 - 1e-9);
                let o0 = of.floor() as usize;
                let fo = of - o0 as f64;
                let (ext, _, _) = optics.coefficients(b, &node.d);
                let wgt = ext * (-optics.tau(b, &node.col)).exp() * node.ds;
                for m in 0..modes {
                    let at = |k: usize, o: usize| jo[(m * nk + k) * no + o];
                    let jv = (1.0 - fk) * ((1.0 - fo) * at(k0, o0) + fo * at(k0, o0 + 1))
                        + fk * ((1.0 - fo) * at(k0 + 1, o0) + fo * at(k0 + 1, o0 + 1));
                    out[v * modes + m] += wgt * jv;
                }
            }
        }
        let down: f64 = (0..s.n)
            .map(|a| 2.0 * PI * s.w[a] * s.mu[a] * f.sum[a])
            .sum();
        (out, f.orders, f.converged, f.direct_ground + down)
    });
    let mut values = Vec::with_capacity(N_BANDS * nv * res.modes);
    let mut orders = 0;
    let mut converged = true;
    let mut irradiance = [0.0; N_BANDS];
    for (b, (o, n, c, e)) in per_band.into_iter().enumerate() {
        values.extend(o);
        orders = orders.max(n);
        converged &= c;
        irradiance[b] = e;
    }
    let field = GroundField {
        values,
        views: nv,
        modes: res.modes,
        orders,
        converged,
    };
    (field, irradiance)
}
