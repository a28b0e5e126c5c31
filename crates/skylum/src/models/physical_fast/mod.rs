//! `physical-fast`: the physical sky's accuracy at the analytic models' speed.
//!
//! A compact model fitted to skylum's own physical sky ([`crate::models::physical`]), with its
//! parameters (aod or T, Angstrom alpha, single-scattering albedo, ozone, ground albedo) and its
//! outputs (luminance, chromaticity, the 48 bands of spectral radiance, the sun's direct beam),
//! evaluated as fast as the analytic skies. Its form, and why:
//!
//! - **The physical sky's own decomposition, kept.** A sky is single scattering by air and by
//!   aerosol, each a smooth function of the view direction times a phase function of the
//!   scattering angle, plus the smooth multiple scattering. The phase functions (Rayleigh's,
//!   Henyey-Greenstein's) stay analytic and exact per direction, so the sharp aureole needs no
//!   fitting; the three smooth factors are what is fitted, on the physical sky's view grid
//!   (view zenith 1 deg, azimuth from the sun 6 deg; [`grid`]), and evaluated by the physical
//!   sky's own tables and bulk path ([`crate::models::physical`]'s `ScatterTable`).
//! - **No Angstrom axis.** Per band the aerosol enters only through that band's optical depth
//!   `tau_a(l) = aod (l / 550 nm)^-alpha`, so the data is tabulated per band over `tau_a`, and
//!   alpha (with aod) only moves each band along that axis. Single scattering by aerosol is
//!   proportional to the single-scattering albedo (its extinction is not), so only multiple
//!   scattering has an ssa axis.
//! - **The ground's albedo analytic.** A Lambertian ground of albedo `rho` adds to the diffuse
//!   sky `rho E(0) r(theta_v) / (1 - rho S)` (Chandrasekhar 1960, sec. 72): `E(0)` the global
//!   irradiance of a black ground (per sun), `r` the sky's response to isotropic light leaving the
//!   ground and `S` the spherical albedo from below (neither depends on the sun). In the physical
//!   sky's solver (a plane-parallel diffuse field with a mode-0 Lambertian ground) this is exact;
//!   the three are taken from its solves at albedo 0, 1/2 and 1.
//! - **Low rank per sun node.** For each sun zenith node, each of the three factors over every
//!   atmosphere node and band is a matrix (rows: `tau_a x ozone x band`, and `ssa`; columns: the
//!   view cells) cut to rank 12-16 by an SVD after weighing rows and columns to relative error
//!   ([`make`]): basis skies times coefficients. Luminance and chromaticity need only the
//!   coefficients' sums over the bands with the colour-matching weights, so a sky from a new spec
//!   costs a few hundred thousand multiply-adds; the bands themselves are made on the first
//!   spectral request.
//! - **Interpolated:** cubic (Lagrange, 4 nodes) in `tau_a^(1/2.5)` and in ssa, quadratic in the
//!   ozone column (200, 300, 450 DU; ozone stays in the fit, not analytic: a slant-column factor
//!   would miss the ozone seen by light scattered above the ozone peak), linear in the sun's
//!   zenith angle between nodes 5 deg apart to 70 deg and 1-4 deg apart below.
//! - **The sun's beam** is not fitted: the direct normal irradiance is the physical sky's own
//!   ([`crate::models::physical::PhysicalSky::direct_normal`]), exact through the same
//!   atmosphere, one column integral per sky.
//!
//! The data (`crates/skylum/data/physical-fast/physical-fast.bin`, [`mod@data`]) is made by
//! `skylum physical sweep --fast` (the sweep, [`sweep`]) and `skylum physical fast-data` (the
//! fit, [`make`]); its header records the grid, the physical sky's version and the fit's error.
//!
//! ```
//! use skylum::angles::{SkyDirection, Sun};
//! use skylum::models::Model;
//! let sky = Model::parse("physical-fast:aod=0.1,albedo=0.1")?.sky(Sun::from_degrees(45.0, 180.0)?)?;
//! let s = sky.sample(&SkyDirection::from_degrees(45.0, 0.0)?);
//! assert!(s.luminance.unwrap() > 1000.0 && s.luminance.unwrap() < 20000.0);
//! # Ok::<(), skylum::Error>(())
//! ```

// Numerical kernels index several arrays with one loop variable (bands, nodes, ranks).
#![allow(clippy::needless_range_loop)]

pub mod data;
pub mod grid;
mod info;
pub mod make;
pub mod svd;
pub mod sweep;

pub use info::*;

use crate::angles::{SkyDirection, Sun};
use crate::colour::LUMINOUS_EFFICACY;
use crate::diagnostics::{Diagnostic, DiagnosticKind};
use crate::error::{Error, Range};
use crate::models::physical::atmosphere::{
    self, band_cmf, hg_phase, rayleigh_phase, AtmosphereParams, Optics, BANDS, BAND_WIDTH_NM,
    N_BANDS,
};
use crate::models::physical::ScatterTable;
use crate::sample::SkySample;
use crate::spec::SpecParams;
use data::FastData;
use grid::{group_cells, Grid, GROUPS, NA, NV};
use std::sync::OnceLock;

const NAME: &str = "physical-fast";

/// The aerosol's Henyey-Greenstein asymmetry (the physical sky's default).
pub const G: f64 = 0.7;
/// The aerosol scale height, m (the physical sky's default).
pub const AEROSOL_HEIGHT: f64 = 1200.0;

/// The domain: aerosol optical depth at 550 nm.
pub const AOD_DOMAIN: Range = Range::closed(0.0, 1.0, "");
/// The domain: Angstrom exponent.
pub const ALPHA_DOMAIN: Range = Range::closed(0.0, 2.5, "");
/// The domain: single-scattering albedo.
pub const SSA_DOMAIN: Range = Range::closed(0.75, 1.0, "");
/// The domain: ozone column, DU.
pub const OZONE_DOMAIN: Range = Range::closed(200.0, 450.0, "DU");
/// The domain: ground albedo.
pub const ALBEDO_DOMAIN: Range = Range::closed(0.0, 1.0, "");
/// The domain: Preetham's turbidity for `T=` (aod 0..=1: `1 + 1 / tau_R(550 nm)` is 11.30..11.31).
pub const TURBIDITY_DOMAIN: Range = Range::closed(1.0, 11.3, "");
/// The domain: sun zenith angle, degrees (the sun at the horizon included).
pub const SUN_ZENITH_DOMAIN: Range = Range::closed(0.0, 90.0, "deg");

/// The data file's bytes, built in. (A function that is never inlined rather than a `static`:
/// the bytes then live in this crate's object code alone, not in the metadata every crate and
/// doctest that uses skylum loads.)
#[inline(never)]
fn built_in() -> &'static [u8] {
    include_bytes!(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/data/physical-fast/physical-fast.bin"
    ))
}

/// The model's data, decoded once.
pub fn data() -> Result<&'static FastData, Error> {
    static DATA: OnceLock<Result<FastData, Error>> = OnceLock::new();
    DATA.get_or_init(|| FastData::decode(built_in(), "physical-fast data (built in)"))
        .as_ref()
        .map_err(Clone::clone)
}

/// The bytes of the model's data as built in.
pub fn data_bytes() -> &'static [u8] {
    built_in()
}

/// The `physical-fast` model: one atmosphere of its domain.
#[derive(Debug, Clone, PartialEq)]
pub struct PhysicalFast {
    params: AtmosphereParams,
    turbidity: Option<f64>,
}

fn out_of_domain(key: &str, v: f64, domain: &Range, physical: &Range) -> Error {
    Error::Invalid {
        parameter: format!("{NAME}:{key}"),
        value: crate::spec::spec_number(v),
        expected: format!(
            "{domain}, the domain physical-fast is fitted on (physical: takes {physical} and \
             solves any atmosphere)"
        ),
    }
}

impl PhysicalFast {
    /// An atmosphere of the domain (`ozone` in DU): each parameter is checked against it, and a
    /// value outside is refused with the domain and a pointer to `physical:`.
    ///
    /// ```
    /// use skylum::models::physical_fast::PhysicalFast;
    /// let m = PhysicalFast::new(0.1, 1.3, 0.95, 300.0, 0.1).unwrap();
    /// assert_eq!(m.spec(), "physical-fast:aod=0.1,alpha=1.3,ssa=0.95,ozone=300,albedo=0.1");
    /// let e = PhysicalFast::new(2.0, 1.3, 0.95, 300.0, 0.1).unwrap_err().to_string();
    /// assert!(e.contains("physical:"), "{e}");
    /// ```
    pub fn new(aod: f64, alpha: f64, ssa: f64, ozone: f64, albedo: f64) -> Result<Self, Error> {
        use crate::models::physical as p;
        let checks = [
            ("aod", aod, AOD_DOMAIN, p::AOD_RANGE),
            ("alpha", alpha, ALPHA_DOMAIN, p::ALPHA_RANGE),
            ("ssa", ssa, SSA_DOMAIN, p::SSA_RANGE),
            ("ozone", ozone, OZONE_DOMAIN, p::OZONE_RANGE),
            ("albedo", albedo, ALBEDO_DOMAIN, p::ALBEDO_RANGE),
        ];
        for (k, v, d, r) in checks {
            if !d.contains(v) {
                return Err(out_of_domain(k, v, &d, &r));
            }
        }
        Ok(Self {
            params: AtmosphereParams {
                aod,
                alpha,
                ssa,
                g: G,
                ozone,
                albedo,
                altitude: 0.0,
                aerosol_scale_height: AEROSOL_HEIGHT,
                solar_factor: 1.0,
            },
            turbidity: None,
        })
    }

    /// Reads a spec's parameters: those of `physical:` that the model covers, with the same
    /// meanings and defaults; `g`, `altitude` and `aerosol_height` only at the physical sky's
    /// defaults (0.7, 0 m, 1200 m), at which the model is fitted.
    pub(crate) fn from_params(p: &mut SpecParams) -> Result<Self, Error> {
        use crate::models::physical as ph;
        let t = p.number("T", &ph::TURBIDITY_RANGE)?;
        let aod = p.number("aod", &ph::AOD_RANGE)?;
        if t.is_some() && aod.is_some() {
            return Err(Error::Conflict {
                model: NAME,
                message: "give aod= or T=, not both".into(),
            });
        }
        let alpha = p.number("alpha", &ph::ALPHA_RANGE)?.unwrap_or(1.3);
        let ssa = p.number("ssa", &ph::SSA_RANGE)?.unwrap_or(0.95);
        let ozone = p.number("ozone", &ph::OZONE_RANGE)?.unwrap_or(300.0);
        let albedo = p.number("albedo", &ph::ALBEDO_RANGE)?.unwrap_or(0.1);
        let fixed = [
            ("g", G, ph::G_RANGE),
            ("altitude", 0.0, ph::ALTITUDE_RANGE),
            ("aerosol_height", AEROSOL_HEIGHT, ph::AEROSOL_HEIGHT_RANGE),
        ];
        for (key, at, range) in fixed {
            if let Some(v) = p.number(key, &range)? {
                if v != at {
                    return Err(Error::Invalid {
                        parameter: format!("{NAME}:{key}"),
                        value: crate::spec::spec_number(v),
                        expected: format!(
                            "{}: physical-fast is fitted at the physical sky's default; \
                             physical: takes {range}",
                            crate::spec::spec_number(at)
                        ),
                    });
                }
            }
        }
        let mut m = Self::new(aod.unwrap_or(0.1), alpha, ssa, ozone, albedo)?;
        if let Some(t) = t {
            m = m.with_turbidity(t)?;
        }
        Ok(m)
    }

    /// The same atmosphere with the aerosol optical depth of Preetham's turbidity `T`, as
    /// [`crate::models::physical::Physical::with_turbidity`] (`aod = (T - 1) tau_R(550 nm)`),
    /// within the domain (T up to about 11.3, aod 1).
    pub fn with_turbidity(mut self, t: f64) -> Result<Self, Error> {
        if !TURBIDITY_DOMAIN.contains(t) {
            return Err(out_of_domain(
                "T",
                t,
                &TURBIDITY_DOMAIN,
                &crate::models::physical::TURBIDITY_RANGE,
            ));
        }
        let p = &self.params;
        let phys =
            crate::models::physical::Physical::new(p.aod, p.alpha, p.ssa, p.g, p.ozone, p.albedo, 0.0)
                .expect("the domain lies within the physical sky's ranges")
                .with_turbidity(t)?;
        let aod = phys.params().aod;
        if !AOD_DOMAIN.contains(aod) {
            let t_max = 1.0 + 1.0 / (aod / (t - 1.0));
            return Err(Error::Invalid {
                parameter: format!("{NAME}:T"),
                value: crate::spec::spec_number(t),
                expected: format!(
                    "1..={:.2} (aod {AOD_DOMAIN}, the domain physical-fast is fitted on; \
                     physical: takes T 1..=20)",
                    t_max
                ),
            });
        }
        self.params.aod = aod;
        self.turbidity = Some(t);
        Ok(self)
    }

    /// The same atmosphere with one parameter changed (for fitting): `aod`, `alpha`, `ssa`,
    /// `ozone` or `albedo`, each within the domain.
    pub fn with_param(self, key: &str, value: f64) -> Result<Self, Error> {
        let p = self.params;
        let (aod, alpha, ssa, ozone, albedo) = (p.aod, p.alpha, p.ssa, p.ozone, p.albedo);
        let m = match key {
            "aod" => Self::new(value, alpha, ssa, ozone, albedo)?,
            "alpha" => Self::new(aod, value, ssa, ozone, albedo)?,
            "ssa" => Self::new(aod, alpha, value, ozone, albedo)?,
            "ozone" => Self::new(aod, alpha, ssa, value, albedo)?,
            "albedo" => Self::new(aod, alpha, ssa, ozone, value)?,
            _ => {
                return Err(Error::Invalid {
                    parameter: format!("{NAME} parameter"),
                    value: key.into(),
                    expected: "aod, alpha, ssa, ozone or albedo".into(),
                })
            }
        };
        // A T= atmosphere keeps its T unless the aod itself changes.
        Ok(Self {
            turbidity: if key == "aod" { None } else { self.turbidity },
            ..m
        })
    }

    /// The parameters (those of the physical sky; `g`, `altitude`, `aerosol_scale_height` at
    /// its defaults).
    pub fn params(&self) -> &AtmosphereParams {
        &self.params
    }

    /// The physical sky of the same parameters (what this model is fitted to).
    pub fn physical(&self) -> crate::models::physical::Physical {
        let p = &self.params;
        let m =
            crate::models::physical::Physical::new(p.aod, p.alpha, p.ssa, p.g, p.ozone, p.albedo, 0.0)
                .expect("the domain lies within the physical sky's ranges");
        match self.turbidity {
            Some(t) => m.with_turbidity(t).expect("T of the domain is a valid T"),
            None => m,
        }
    }

    /// The canonical spec.
    pub fn spec(&self) -> String {
        let p = &self.params;
        let n = crate::spec::spec_number;
        let head = match self.turbidity {
            Some(t) => format!("{NAME}:T={}", n(t)),
            None => format!("{NAME}:aod={}", n(p.aod)),
        };
        format!(
            "{head},alpha={},ssa={},ozone={},albedo={}",
            n(p.alpha),
            n(p.ssa),
            n(p.ozone),
            n(p.albedo)
        )
    }

    /// The sky for one sun (zenith angle 0..=90 deg).
    pub fn at(&self, sun: Sun) -> Result<PhysicalFastSky, Error> {
        let z = sun.zenith().to_degrees();
        if !SUN_ZENITH_DOMAIN.contains(z) {
            return Err(Error::Invalid {
                parameter: format!("{NAME}: sun zenith"),
                value: format!("{z} deg"),
                expected: format!("{SUN_ZENITH_DOMAIN}, the domain physical-fast is fitted on"),
            });
        }
        PhysicalFastSky::build(self.clone(), sun, data()?)
    }
}

/// The sun nodes a sky is made from and their weights: linear between the two around the sun
/// up to 70 deg; beyond, where the sky changes fastest with the sun and the nodes are 1-4 deg
/// apart, cubic (Lagrange) over the four around it.
fn sun_nodes(z: f64, zs: &[f64]) -> Vec<(usize, f64)> {
    let k = zs[1..zs.len() - 1].iter().take_while(|&&v| v <= z).count();
    if zs[k] < 70.0 {
        let t = ((z - zs[k]) / (zs[k + 1] - zs[k])).clamp(0.0, 1.0);
        return vec![(k, 1.0 - t), (k + 1, t)];
    }
    let start = k.saturating_sub(1).min(zs.len() - 4);
    let w = lagrange(z, &zs[start..start + 4]);
    (start..start + 4).zip(w).collect()
}

/// Lagrange weights of `x` on the uniform nodes `0, 1, .., n - 1` (in node units), from the
/// `order + 1` nodes around it: the first node and the weights.
fn lagrange_uniform(x: f64, n: usize, order: usize) -> (usize, Vec<f64>) {
    let m = order + 1;
    let start = ((x.floor() as isize) - (order as isize - 1) / 2).clamp(0, (n - m) as isize) as usize;
    let nodes: Vec<f64> = (start..start + m).map(|i| i as f64).collect();
    (start, lagrange(x, &nodes))
}

/// Lagrange weights of `x` on the nodes `xs`.
pub(crate) fn lagrange(x: f64, xs: &[f64]) -> Vec<f64> {
    (0..xs.len())
        .map(|i| {
            let mut w = 1.0;
            for j in 0..xs.len() {
                if j != i {
                    w *= (x - xs[j]) / (xs[i] - xs[j]);
                }
            }
            w
        })
        .collect()
}

/// Where an atmosphere sits on the grid: per band the aerosol nodes and weights, and the ssa
/// and ozone nodes and weights (the same for all bands).
struct Weights {
    tau: Vec<(usize, Vec<f64>)>,
    band_tau: [f64; N_BANDS],
    ssa: (usize, Vec<f64>),
    ozone: Vec<f64>,
}

impl Weights {
    fn new(p: &AtmosphereParams, g: &Grid) -> Self {
        let nt = g.taus.len();
        let top = g.taus[nt - 1];
        let band_tau: [f64; N_BANDS] =
            std::array::from_fn(|b| p.aod * (BANDS[b].0 / 550.0).powf(-p.alpha));
        let tau = band_tau
            .iter()
            .map(|&t| {
                let u = (t / top).powf(1.0 / grid::TAU_POWER) * (nt - 1) as f64;
                lagrange_uniform(u, nt, 3)
            })
            .collect();
        let ns = g.ssas.len();
        let s = (p.ssa - g.ssas[0]) / (g.ssas[ns - 1] - g.ssas[0]) * (ns - 1) as f64;
        Self {
            tau,
            band_tau,
            ssa: lagrange_uniform(s, ns, 3),
            ozone: lagrange(p.ozone, &g.ozones),
        }
    }
}

/// The per-band coefficients of one sun node for one atmosphere: `[quantity][band][rank]`
/// (single scattering by air and by aerosol per unit phase function and extraterrestrial
/// irradiance, aerosol per unit ssa; multiple scattering over a black ground), and the ground's
/// irradiance per band.
struct NodeCoefficients {
    coef: [Vec<f64>; 3],
    /// Per quantity, group of view cells and band: `exp(-tau_a M)`, the air mass the stored
    /// values carry put back ([`data::Block::airmass`]).
    back: [[[f64; N_BANDS]; GROUPS]; 3],
    ranks: [usize; 3],
    irradiance: [f64; N_BANDS],
}

fn node_coefficients(block: &data::Block, w: &Weights, g: &Grid) -> NodeCoefficients {
    let (ns, no) = (g.ssas.len(), g.ozones.len());
    let mut coef: [Vec<f64>; 3] = Default::default();
    for q in 0..3 {
        coef[q] = vec![0.0; N_BANDS * block.ranks[q]];
    }
    let mut irradiance = [0.0; N_BANDS];
    for b in 0..N_BANDS {
        let (t0, tw) = &w.tau[b];
        for (i, &wt) in tw.iter().enumerate() {
            let t = t0 + i;
            for (o, &wo) in w.ozone.iter().enumerate() {
                // Single scattering: rows [tau][ozone][band].
                let row = (t * no + o) * N_BANDS + b;
                for q in 0..2 {
                    let r = block.ranks[q];
                    let u = &block.u[q][row * r..(row + 1) * r];
                    let c = &mut coef[q][b * r..(b + 1) * r];
                    let wgt = wt * wo;
                    for k in 0..r {
                        c[k] += wgt * u[k] as f64;
                    }
                }
                let (s0, sw) = &w.ssa;
                for (j, &ws) in sw.iter().enumerate() {
                    let cfg = (t * ns + s0 + j) * no + o;
                    let row = cfg * N_BANDS + b;
                    let r = block.ranks[2];
                    let u = &block.u[2][row * r..(row + 1) * r];
                    let c = &mut coef[2][b * r..(b + 1) * r];
                    let wgt = wt * wo * ws;
                    for k in 0..r {
                        c[k] += wgt * u[k] as f64;
                    }
                    irradiance[b] += wgt * block.irradiance[row] as f64;
                }
            }
        }
    }
    // The stored values of aerosol node t carry exp(tau_t M): each band's exp(-tau_b M) back.
    let back = block
        .airmass
        .map(|q| q.map(|m| std::array::from_fn(|b| (-w.band_tau[b] * m).exp())));
    for b in 0..N_BANDS {
        irradiance[b] *= (-w.band_tau[b] * block.irradiance_airmass).exp();
    }
    NodeCoefficients {
        coef,
        back,
        ranks: block.ranks,
        irradiance,
    }
}

/// The sky of a [`PhysicalFast`] atmosphere for one sun.
#[derive(Clone)]
pub struct PhysicalFastSky {
    model: PhysicalFast,
    optics: Optics,
    table: ScatterTable,
    /// The sun nodes the sky is made from and their weights ([`sun_nodes`]).
    nodes: Vec<(usize, f64)>,
    coefficients: std::sync::Arc<Vec<NodeCoefficients>>,
    /// The ground's term per band and view zenith node, `[band][v]`, W m^-2 sr^-1 nm^-1.
    ground: std::sync::Arc<Vec<f64>>,
    /// The bands on the view grid, made on the first spectral request: `[cell][band][3]`
    /// (air and aerosol single scattering per unit phase function with the extraterrestrial
    /// irradiance and ssa applied, multiple scattering with the ground's term).
    bands: std::sync::Arc<OnceLock<Vec<f32>>>,
}

impl std::fmt::Debug for PhysicalFastSky {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PhysicalFastSky")
            .field("model", &self.model)
            .field("sun", &self.table.sun)
            .finish()
    }
}

impl PartialEq for PhysicalFastSky {
    fn eq(&self, other: &Self) -> bool {
        self.model == other.model && self.table.sun == other.table.sun
    }
}

impl PhysicalFastSky {
    fn build(model: PhysicalFast, sun: Sun, data: &'static FastData) -> Result<Self, Error> {
        let g = Grid::get();
        let p = model.params;
        let optics = Optics::new(&p);
        let z = sun.zenith().to_degrees();
        let nodes = sun_nodes(z, &g.sun_zeniths_deg);
        let w = Weights::new(&p, &g);
        let coefficients: Vec<NodeCoefficients> = nodes
            .iter()
            .map(|&(n, _)| node_coefficients(&data.blocks[n], &w, &g))
            .collect();
        // The ground's term: rho E(0) r(theta_v) / (1 - rho S), E(0) linear between the sun
        // nodes, r and S interpolated over the atmosphere nodes as the coefficients are.
        let (ns, no) = (g.ssas.len(), g.ozones.len());
        let rho = p.albedo;
        let mut ground = vec![0.0; N_BANDS * NV];
        if rho > 0.0 {
            for b in 0..N_BANDS {
                let e: f64 = nodes
                    .iter()
                    .zip(coefficients.iter())
                    .map(|(&(_, wn), c)| wn * c.irradiance[b])
                    .sum();
                let mut s = 0.0;
                let mut r = [0.0; NV];
                let (t0, tw) = &w.tau[b];
                let (s0, sw) = &w.ssa;
                for (i, &wt) in tw.iter().enumerate() {
                    for (j, &ws) in sw.iter().enumerate() {
                        for (o, &wo) in w.ozone.iter().enumerate() {
                            let row = (((t0 + i) * ns + s0 + j) * no + o) * N_BANDS + b;
                            let wgt = wt * ws * wo;
                            s += wgt * data.spherical[row] as f64;
                            let rr = &data.response[row * NV..(row + 1) * NV];
                            for v in 0..NV {
                                r[v] += wgt * rr[v] as f64;
                            }
                        }
                    }
                }
                let f = rho * e / (1.0 - rho * s);
                for v in 0..NV {
                    ground[b * NV + v] = f * r[v];
                }
            }
        }
        // XYZ weights per band: the colour-matching functions over the band (683 lm/W, 10 nm),
        // with the extraterrestrial irradiance for single scattering and ssa for the aerosol's.
        let cmf = band_cmf();
        let scale = LUMINOUS_EFFICACY * BAND_WIDTH_NM;
        // Per quantity, its three channels (X, Y, Z) over the cells: the basis skies of each sun
        // node weighed by the coefficients' sums over the bands (the quantities in parallel;
        // each writes its own channels, so the bits do not depend on the threads).
        let channels = |q: usize| -> [Vec<f32>; 3] {
            let cells = NV * NA;
            // In f32 (the basis skies' own precision; sums of at most 4 x 32 terms), which the
            // vector units take twice as wide as f64.
            let mut out: [Vec<f32>; 3] = std::array::from_fn(|_| vec![0.0f32; cells]);
            for ((n, wn), c) in nodes.iter().zip(coefficients.iter()) {
                if *wn == 0.0 {
                    continue;
                }
                let r = c.ranks[q];
                let v = &data.blocks[*n].v[q];
                let [o0, o1, o2] = &mut out;
                for gr in 0..GROUPS {
                    let cells_g = group_cells(gr);
                    let mut cq = vec![[0.0f64; 3]; r];
                    for b in 0..N_BANDS {
                        let f = match q {
                            0 => optics.solar[b],
                            1 => optics.solar[b] * p.ssa,
                            _ => 1.0,
                        } * scale
                            * wn
                            * c.back[q][gr][b];
                        let u = &c.coef[q][b * r..(b + 1) * r];
                        for j in 0..3 {
                            let fj = f * cmf[b][j];
                            for k in 0..r {
                                cq[k][j] += fj * u[k];
                            }
                        }
                    }
                    let (o0, o1, o2) = (
                        &mut o0[cells_g.clone()],
                        &mut o1[cells_g.clone()],
                        &mut o2[cells_g.clone()],
                    );
                    for k in 0..r {
                        let vk = &v[k * cells + cells_g.start..k * cells + cells_g.end];
                        let [c0, c1, c2] = cq[k].map(|v| v as f32);
                        for (((x, a), b), d) in vk.iter().zip(o0.iter_mut()).zip(o1.iter_mut()).zip(o2.iter_mut()) {
                            *a += c0 * x;
                            *b += c1 * x;
                            *d += c2 * x;
                        }
                    }
                }
            }
            out
        };
        #[cfg(feature = "parallel")]
        let (air, (aer, ms)) = rayon::join(|| channels(0), || rayon::join(|| channels(1), || channels(2)));
        #[cfg(not(feature = "parallel"))]
        let (air, aer, ms) = (channels(0), channels(1), channels(2));
        let mut tab: Vec<[f64; 9]> = (0..NV * NA)
            .map(|c| {
                [
                    air[0][c], air[1][c], air[2][c], aer[0][c], aer[1][c], aer[2][c], ms[0][c],
                    ms[1][c], ms[2][c],
                ]
                .map(f64::from)
            })
            .collect();
        if rho > 0.0 {
            for v in 0..NV {
                let mut xyz = [0.0; 3];
                for b in 0..N_BANDS {
                    for j in 0..3 {
                        xyz[j] += scale * cmf[b][j] * ground[b * NV + v];
                    }
                }
                for a in 0..NA {
                    for j in 0..3 {
                        tab[v * NA + a][6 + j] += xyz[j];
                    }
                }
            }
        }
        let table = ScatterTable::new(sun, G, NV, NA, tab);
        Ok(Self {
            model,
            optics,
            table,
            nodes,
            coefficients: std::sync::Arc::new(coefficients),
            ground: std::sync::Arc::new(ground),
            bands: std::sync::Arc::new(OnceLock::new()),
        })
    }

    /// The model.
    pub fn model(&self) -> &PhysicalFast {
        &self.model
    }

    /// The sun.
    pub fn sun(&self) -> Sun {
        self.table.sun
    }

    /// Zenith luminance, cd/m^2.
    pub fn zenith_luminance(&self) -> f64 {
        self.table.zenith_luminance
    }

    /// CIE 1931 XYZ in one direction, `Y` in cd/m^2.
    #[inline]
    pub fn xyz(&self, dir: &SkyDirection) -> [f64; 3] {
        self.table.xyz(dir)
    }

    /// The sky in one direction.
    #[inline]
    pub fn sample(&self, dir: &SkyDirection) -> SkySample {
        self.table.sample(dir)
    }

    /// The bands on the view grid (made once per sky).
    fn bands(&self) -> &[f32] {
        self.bands.get_or_init(|| {
            let data = data().expect("a sky exists only with its data decoded");
            let cells = NV * NA;
            let p = &self.model.params;
            let mut out = vec![0.0f64; cells * N_BANDS * 3];
            for ((n, wn), c) in self.nodes.iter().zip(self.coefficients.iter()) {
                if *wn == 0.0 {
                    continue;
                }
                let block = &data.blocks[*n];
                for q in 0..3 {
                    let r = c.ranks[q];
                    let v = &block.v[q];
                    for b in 0..N_BANDS {
                        let f = match q {
                            0 => self.optics.solar[b],
                            1 => self.optics.solar[b] * p.ssa,
                            _ => 1.0,
                        } * wn;
                        let u = &c.coef[q][b * r..(b + 1) * r];
                        for gr in 0..GROUPS {
                            let fg = f * c.back[q][gr][b];
                            for k in 0..r {
                                let fk = fg * u[k];
                                let vk = &v[k * cells..(k + 1) * cells];
                                for cell in group_cells(gr) {
                                    out[(cell * N_BANDS + b) * 3 + q] += fk * vk[cell] as f64;
                                }
                            }
                        }
                    }
                }
            }
            for cell in 0..cells {
                let v = cell / NA;
                for b in 0..N_BANDS {
                    out[(cell * N_BANDS + b) * 3 + 2] += self.ground[b * NV + v];
                }
            }
            out.into_iter().map(|x| x as f32).collect()
        })
    }

    /// Spectral radiance (W m^-2 sr^-1 nm^-1) in each band of [`atmosphere::BANDS`] in one
    /// direction: the bands' tables bilinear between the view grid's nodes, the phase
    /// functions exact.
    pub fn spectral_radiance(&self, dir: &SkyDirection) -> [f64; N_BANDS] {
        let bands = self.bands();
        let (th, ph, cg) = self.table.angles(dir);
        let (v0, tv) = self.table.zenith_node(th);
        let (a0, ta) = self.table.azimuth_node(ph);
        let pr = rayleigh_phase(cg);
        let pa = hg_phase(G, cg);
        let corners = [
            (v0 * NA + a0, (1.0 - tv) * (1.0 - ta)),
            (v0 * NA + a0 + 1, (1.0 - tv) * ta),
            ((v0 + 1) * NA + a0, tv * (1.0 - ta)),
            ((v0 + 1) * NA + a0 + 1, tv * ta),
        ];
        std::array::from_fn(|b| {
            let mut l = 0.0;
            for &(cell, w) in &corners {
                let e = &bands[(cell * N_BANDS + b) * 3..(cell * N_BANDS + b) * 3 + 3];
                l += w * (pr * e[0] as f64 + pa * e[1] as f64 + e[2] as f64);
            }
            l
        })
    }

    /// Spectral radiance at wavelengths `nms` (nm, within [`crate::models::physical::SPECTRA`]), linear between the
    /// band centres.
    pub fn spectral_radiance_at(&self, dir: &SkyDirection, nms: &[f64]) -> Vec<f64> {
        let l = self.spectral_radiance(dir);
        nms.iter()
            .map(|&nm| atmosphere::at_wavelength(&l, nm))
            .collect()
    }

    /// Direct normal spectral irradiance of the sun at the ground per band, W m^-2 nm^-1: the
    /// physical sky's own beam through the same atmosphere (`E0 T` along the sun's spherical
    /// path; not fitted).
    pub fn direct_normal(&self) -> [f64; N_BANDS] {
        crate::models::physical::direct_beam(&self.optics, self.table.sun_vec[2])
    }

    /// The solar disc for envmaps: the direct beam ([`Self::direct_normal`]) spread evenly over
    /// a disc of [`crate::sunlight::SOLAR_RADIUS`], as the physical sky's.
    pub fn sun_disc(&self) -> Result<crate::sunlight::SunDisc, Error> {
        crate::models::physical::beam_disc(
            self.table.sun,
            &self.direct_normal(),
            "the physical sky's direct beam through the same atmosphere",
        )
    }

    /// The sunlight at the ground per band: the direct beam, and the sky's spectral radiance
    /// integrated over the hemisphere (the same quadrature as the physical sky's,
    /// [`crate::integrate::Quadrature`] on 8 x 8 Gauss nodes in zenith and 72 azimuths).
    pub fn sunlight(&self) -> crate::models::physical::Sunlight {
        let direct_normal = self.direct_normal();
        let q = crate::integrate::Quadrature {
            zenith_panels: 8,
            azimuth_steps: 72,
        };
        let sun_az = self.table.sun.azimuth();
        let mut nodes: Vec<(f64, f64)> = Vec::new();
        q.cos_weighted(sun_az, |z, a| {
            nodes.push((z, a));
            0.0
        });
        let spectra: Vec<[f64; N_BANDS]> = nodes
            .iter()
            .map(|&(z, a)| {
                let d = SkyDirection::new(z, a.rem_euclid(std::f64::consts::TAU))
                    .unwrap_or(SkyDirection::ZENITH);
                self.spectral_radiance(&d)
            })
            .collect();
        let mut diffuse = [0.0; N_BANDS];
        for (b, o) in diffuse.iter_mut().enumerate() {
            let mut i = 0usize;
            *o = q.cos_weighted(sun_az, |_, _| {
                let v = spectra[i][b];
                i += 1;
                v
            });
        }
        let cz = self.table.sun_vec[2];
        crate::models::physical::Sunlight {
            direct_normal,
            diffuse_horizontal: diffuse,
            global_horizontal: std::array::from_fn(|b| direct_normal[b] * cz + diffuse[b]),
        }
    }

    /// Findings independent of the direction.
    pub fn diagnostics(&self) -> Vec<Diagnostic> {
        let mut out = Vec::new();
        let z = self.table.sun.zenith().to_degrees();
        if z > 85.0 {
            out.push(Diagnostic {
                kind: DiagnosticKind::SunNearHorizon,
                model: NAME,
                message: format!(
                    "sun zenith {z:.2} deg: within 5 deg of the horizon the physical sky it is \
                     fitted to is least accurate (its pseudo-spherical diffuse field)"
                ),
                direction: None,
            });
        }
        out
    }
}

impl super::ModelKind for PhysicalFast {
    type Sky = PhysicalFastSky;
    const INFOS: &'static [super::ModelInfo] = &[INFO];

    fn from_params(_name: &'static str, p: &mut SpecParams) -> Result<Self, Error> {
        PhysicalFast::from_params(p)
    }

    fn name(&self) -> &'static str {
        NAME
    }

    fn spec(&self) -> String {
        PhysicalFast::spec(self)
    }

    fn at(&self, sun: Sun) -> Result<PhysicalFastSky, Error> {
        PhysicalFast::at(self, sun)
    }

    /// `aod`, `alpha`, `ssa` and `albedo` ([`FIT`]) set by [`PhysicalFast::with_param`].
    fn fitted(&self, values: &[f64], _level: Option<super::ZenithLevel>) -> Result<Self, Error> {
        let mut m = self.clone();
        for (p, &v) in FIT.params.iter().zip(values) {
            m = m.with_param(p.key, v)?;
        }
        Ok(m)
    }
}

impl super::SkyKind for PhysicalFastSky {
    fn name(&self) -> &'static str {
        NAME
    }

    fn sun(&self) -> Sun {
        PhysicalFastSky::sun(self)
    }

    #[inline]
    fn sample(&self, dir: &SkyDirection) -> SkySample {
        PhysicalFastSky::sample(self, dir)
    }

    fn diagnostics(&self) -> Vec<Diagnostic> {
        PhysicalFastSky::diagnostics(self)
    }

    /// Its 48 bands, linear between their centres.
    fn own_spectral_radiance(&self, dir: &SkyDirection, nms: &[f64]) -> Option<Vec<f64>> {
        Some(self.spectral_radiance_at(dir, nms))
    }

    /// The direct beam through the model's own atmosphere.
    fn own_sun_disc(&self) -> Option<Result<crate::sunlight::SunDisc, Error>> {
        Some(self.sun_disc())
    }

    /// No: the sun must pass through the model's own atmosphere.
    fn sun_takes_turbidity(&self) -> bool {
        false
    }

    fn ground_albedo(&self) -> Option<f64> {
        Some(self.model.params.albedo)
    }

    fn sunlight(&self) -> Option<crate::models::physical::Sunlight> {
        Some(PhysicalFastSky::sunlight(self))
    }

    fn bulk<'a, V: crate::kernel::BulkVisitor<'a>>(&'a self, v: V) -> V::Out {
        v.own(crate::models::physical::PhysicalBulk(&self.table))
    }
}
