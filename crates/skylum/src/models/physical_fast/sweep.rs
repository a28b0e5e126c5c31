//! The sweep of the physical sky that `physical-fast` is fitted to: one block per sun zenith
//! node of [`Grid`], each holding, for every atmosphere node, the physical sky's own
//! decomposition on the fast model's view grid (single scattering by air and by aerosol per unit
//! phase function, multiple scattering over a black ground, the ground's irradiance) and, in the
//! block of the overhead sun, the ground's response for the albedo law.
//!
//! A block depends on nothing but its index and the physical sky's code: the same block is the
//! same bytes on any machine with the same build ([`SweepBlock::to_bytes`]), so the sweep can be
//! sharded over any number of processes (`skylum physical sweep --fast --shard I/N`).

use super::grid::{Grid, NA, NV};
use crate::error::Error;
use crate::models::physical::atmosphere::{AtmosphereParams, ColumnTable, Optics, N_BANDS};
use crate::models::physical::solver::{self, Beam, Resolution};
use crate::models::physical::tables::TABLE_VERSION;
use std::f64::consts::{FRAC_PI_2, PI};

/// Version of the sweep block's layout and contents.
pub const SWEEP_VERSION: u32 = 1;

/// Ground albedos of the two extra solves (overhead-sun block) that give the albedo law's
/// response `r` and spherical albedo `S`.
pub const GROUND_ALBEDOS: [f64; 2] = [0.5, 1.0];

/// One sun node's share of the sweep. Layouts (row-major, `cell = v * NA + a`):
/// `air`, `aer`: `[tau][ozone][band][cell]`; `ms`: `[tau][ssa][ozone][band][cell]`;
/// `irradiance`: `[tau][ssa][ozone][band]`; `response`: `[tau][ssa][ozone][band][v]`;
/// `spherical`: `[tau][ssa][ozone][band]` (the last two only in block 0).
#[derive(Debug, Clone, PartialEq)]
pub struct SweepBlock {
    /// The sun zenith node.
    pub sun: usize,
    /// `A_air` (sr^-1 per unit extraterrestrial irradiance and per unit phase function).
    pub air: Vec<f32>,
    /// `A_aer` per unit single-scattering albedo.
    pub aer: Vec<f32>,
    /// Multiple scattering over a black ground, W m^-2 sr^-1 nm^-1.
    pub ms: Vec<f32>,
    /// Global irradiance on the black ground, W m^-2 nm^-1.
    pub irradiance: Vec<f32>,
    /// `r(theta_v)`: sky radiance per unit irradiance leaving an isotropic ground, sr^-1.
    pub response: Vec<f32>,
    /// `S`: the atmosphere's spherical albedo from below.
    pub spherical: Vec<f32>,
    /// Most successive orders any solve needed, and whether all converged.
    pub orders: usize,
    /// Whether every solve converged.
    pub converged: bool,
}

/// The atmosphere of one node: the same aerosol optical depth `tau` in every band (Angstrom
/// alpha 0: a band's sky depends on the aerosol only through its own optical depth).
pub fn node_optics(tau: f64, ssa: f64, ozone: f64, albedo: f64) -> Optics {
    Optics::new(&AtmosphereParams {
        aod: tau,
        alpha: 0.0,
        ssa,
        g: super::G,
        ozone,
        albedo,
        altitude: 0.0,
        aerosol_scale_height: super::AEROSOL_HEIGHT,
        solar_factor: 1.0,
    })
}

/// View unit vector of table cell `(v, a)` (x toward the sun's azimuth).
pub(crate) fn cell_vector(v: usize, a: usize) -> [f64; 3] {
    let th = FRAC_PI_2 * v as f64 / (NV - 1) as f64;
    let ph = PI * a as f64 / (NA - 1) as f64;
    let (st, ct) = th.sin_cos();
    let (sp, cp) = ph.sin_cos();
    [st * cp, st * sp, ct]
}

fn map_cells<T: Send>(f: impl Fn(usize) -> T + Sync + Send) -> Vec<T> {
    #[cfg(feature = "parallel")]
    {
        use rayon::prelude::*;
        (0..NV * NA).into_par_iter().map(f).collect()
    }
    #[cfg(not(feature = "parallel"))]
    {
        (0..NV * NA).map(f).collect()
    }
}

/// Fourier synthesis of a multiple-scattering field on the view grid: `[band][cell]`.
fn synthesise(f: &solver::GroundField) -> Vec<f64> {
    let cos_m: Vec<Vec<f64>> = (0..NA)
        .map(|a| {
            let ph = PI * a as f64 / (NA - 1) as f64;
            (0..f.modes).map(|m| (m as f64 * ph).cos()).collect()
        })
        .collect();
    let mut out = vec![0.0; N_BANDS * NV * NA];
    for b in 0..N_BANDS {
        for v in 0..NV {
            for a in 0..NA {
                let mut l = 0.0;
                for m in 0..f.modes {
                    l += f.at(b, v, m) * cos_m[a][m];
                }
                out[(b * NV + v) * NA + a] = l;
            }
        }
    }
    out
}

impl SweepBlock {
    /// Computes block `sun` (a node of [`Grid::sun_zeniths_deg`]) with the physical sky's
    /// default resolution; `progress(done, total)` after each atmosphere.
    pub fn compute(sun: usize, progress: &mut dyn FnMut(usize, usize)) -> Result<Self, Error> {
        let g = Grid::get();
        if sun >= g.sun_zeniths_deg.len() {
            return Err(Error::out_of_range(
                "physical-fast sweep block",
                sun as f64,
                crate::error::Range::closed(0.0, (g.sun_zeniths_deg.len() - 1) as f64, ""),
            ));
        }
        let res = Resolution::default();
        let theta_s = g.sun_zeniths_deg[sun].to_radians();
        let mu_s = theta_s.cos();
        let sun_vec = [theta_s.sin(), 0.0, mu_s];
        let (nt, ns, no) = (g.taus.len(), g.ssas.len(), g.ozones.len());
        let cells = NV * NA;
        let mut out = Self {
            sun,
            air: Vec::with_capacity(nt * no * N_BANDS * cells),
            aer: Vec::with_capacity(nt * no * N_BANDS * cells),
            ms: Vec::with_capacity(nt * ns * no * N_BANDS * cells),
            irradiance: Vec::new(),
            response: Vec::new(),
            spherical: Vec::new(),
            orders: 0,
            converged: true,
        };
        let total = nt * no * (1 + ns);
        let mut done = 0;
        let mut ms_blocks = vec![Vec::new(); nt * ns * no];
        let mut irr = vec![[0.0; N_BANDS]; nt * ns * no];
        let mut resp = vec![Vec::new(); nt * ns * no];
        let mut sph = vec![[0.0; N_BANDS]; nt * ns * no];
        for (t, &tau) in g.taus.iter().enumerate() {
            for (o, &oz) in g.ozones.iter().enumerate() {
                // Single scattering: independent of the single-scattering albedo but for the
                // aerosol's factor, so computed once at ssa = 1.
                let optics = node_optics(tau, 1.0, oz, 0.0);
                let columns = ColumnTable::shared(&optics);
                let ss = map_cells(|c| {
                    solver::single_scattering(
                        &optics,
                        Some(&columns),
                        cell_vector(c / NA, c % NA),
                        sun_vec,
                        res.path_steps,
                    )
                });
                for b in 0..N_BANDS {
                    out.air.extend(ss.iter().map(|s| s[b][0] as f32));
                }
                for b in 0..N_BANDS {
                    out.aer.extend(ss.iter().map(|s| s[b][1] as f32));
                }
                done += 1;
                progress(done, total);
                for (s, &ssa) in g.ssas.iter().enumerate() {
                    let k = (t * ns + s) * no + o;
                    let optics = node_optics(tau, ssa, oz, 0.0);
                    let (f, e) = solver::multiple_scattering_and_irradiance(
                        &optics,
                        &res,
                        mu_s,
                        Beam::Spherical,
                    );
                    out.orders = out.orders.max(f.orders);
                    out.converged &= f.converged;
                    ms_blocks[k] = synthesise(&f);
                    irr[k] = e;
                    if sun == 0 {
                        let (r, sp, orders, conv) = ground_response(tau, ssa, oz, &res, &f, &e);
                        out.orders = out.orders.max(orders);
                        out.converged &= conv;
                        resp[k] = r;
                        sph[k] = sp;
                    }
                    done += 1;
                    progress(done, total);
                }
            }
        }
        for k in 0..nt * ns * no {
            out.ms.extend(ms_blocks[k].iter().map(|&v| v as f32));
            out.irradiance.extend(irr[k].iter().map(|&v| v as f32));
            if sun == 0 {
                out.response.extend(resp[k].iter().map(|&v| v as f32));
                out.spherical.extend(sph[k].iter().map(|&v| v as f32));
            }
        }
        Ok(out)
    }

    /// The bytes of a block file: a text line naming what it is, then the arrays as
    /// little-endian `f32`, each preceded by its length (`u64`).
    pub fn to_bytes(&self) -> Vec<u8> {
        let mut out = format!("{}\n", Self::header(self.sun, self.orders, self.converged)).into_bytes();
        for a in [&self.air, &self.aer, &self.ms, &self.irradiance, &self.response, &self.spherical] {
            out.extend((a.len() as u64).to_le_bytes());
            for v in a.iter() {
                out.extend(v.to_le_bytes());
            }
        }
        out
    }

    fn header(sun: usize, orders: usize, converged: bool) -> String {
        format!(
            "skylum physical-fast sweep v{SWEEP_VERSION}; block {sun}; {}; orders {orders}; \
             converged {converged}",
            Self::physics_key()
        )
    }

    /// What the sweep's numbers depend on besides the code: the physical sky's tables version,
    /// its resolution and the grid.
    pub fn physics_key() -> String {
        format!(
            "tables v{TABLE_VERSION}; {:?}; {}",
            Resolution::default(),
            Grid::get().describe()
        )
    }

    /// Reads a block file's bytes (`what` names it in errors).
    pub fn from_bytes(bytes: &[u8], what: &str) -> Result<Self, Error> {
        let bad = |m: String| Error::Invalid {
            parameter: what.to_string(),
            value: m,
            expected: format!("a physical-fast sweep block v{SWEEP_VERSION} of this build"),
        };
        let nl = bytes
            .iter()
            .position(|&b| b == b'\n')
            .ok_or_else(|| bad("no header line".into()))?;
        let header = std::str::from_utf8(&bytes[..nl]).map_err(|_| bad("header not UTF-8".into()))?;
        let field = |name: &str| -> Option<&str> {
            header
                .split("; ")
                .find_map(|f| f.strip_prefix(name).map(str::trim))
        };
        let sun: usize = field("block ")
            .and_then(|v| v.parse().ok())
            .ok_or_else(|| bad(format!("header '{header}'")))?;
        let orders: usize = field("orders ").and_then(|v| v.parse().ok()).unwrap_or(0);
        let converged = field("converged ") == Some("true");
        if !header.starts_with(&format!("skylum physical-fast sweep v{SWEEP_VERSION};"))
            || !header.contains(&Self::physics_key())
        {
            return Err(bad(format!("header '{header}'")));
        }
        let mut pos = nl + 1;
        let mut arrays = Vec::new();
        for _ in 0..6 {
            let n = bytes
                .get(pos..pos + 8)
                .map(|b| u64::from_le_bytes(b.try_into().expect("8 bytes")) as usize)
                .ok_or_else(|| bad("truncated".into()))?;
            pos += 8;
            let end = n
                .checked_mul(4)
                .and_then(|l| l.checked_add(pos))
                .filter(|&e| e <= bytes.len())
                .ok_or_else(|| bad("truncated".into()))?;
            arrays.push(
                bytes[pos..end]
                    .chunks_exact(4)
                    .map(|c| f32::from_le_bytes(c.try_into().expect("4 bytes")))
                    .collect::<Vec<f32>>(),
            );
            pos = end;
        }
        if pos != bytes.len() {
            return Err(bad("trailing bytes".into()));
        }
        let spherical = arrays.pop().expect("6 arrays");
        let response = arrays.pop().expect("6 arrays");
        let irradiance = arrays.pop().expect("6 arrays");
        let ms = arrays.pop().expect("6 arrays");
        let aer = arrays.pop().expect("6 arrays");
        let air = arrays.pop().expect("6 arrays");
        let g = Grid::get();
        let (nt, ns, no) = (g.taus.len(), g.ssas.len(), g.ozones.len());
        let cells = NV * NA;
        let ground = if sun == 0 { 1 } else { 0 };
        if air.len() != nt * no * N_BANDS * cells
            || aer.len() != air.len()
            || ms.len() != nt * ns * no * N_BANDS * cells
            || irradiance.len() != nt * ns * no * N_BANDS
            || response.len() != ground * nt * ns * no * N_BANDS * NV
            || spherical.len() != ground * nt * ns * no * N_BANDS
        {
            return Err(bad("array sizes do not match the grid".into()));
        }
        Ok(Self {
            sun,
            air,
            aer,
            ms,
            irradiance,
            response,
            spherical,
            orders,
            converged,
        })
    }

    /// The file name of block `sun` in a sweep folder.
    pub fn file_name(sun: usize) -> String {
        format!("physical-fast-sweep-{sun:02}.bin")
    }
}

/// The albedo law's response of one atmosphere (overhead sun; the response does not depend on
/// the sun): with `D(rho) = L(rho) - L(0)` the multiple scattering that a ground of albedo `rho`
/// adds (azimuth-independent: Fourier mode 0), `D(rho) = rho E r / (1 - rho S)`
/// (Chandrasekhar 1960, sec. 72; Lenoble 1985), two albedos give `S` per band from the ratio
/// `k = D(1) / D(1/2) = 2 (1 - S/2) / (1 - S)`, `S = (k - 2) / (k - 1)`, and `r = D(1) (1 - S) /
/// E` on the view zenith nodes. The ratio is taken of the sums over the view nodes.
fn ground_response(
    tau: f64,
    ssa: f64,
    oz: f64,
    res: &Resolution,
    black: &solver::GroundField,
    e: &[f64; N_BANDS],
) -> (Vec<f64>, [f64; N_BANDS], usize, bool) {
    let mut d = Vec::new();
    let (mut orders, mut converged) = (0, true);
    for &rho in &GROUND_ALBEDOS {
        let optics = node_optics(tau, ssa, oz, rho);
        let f = solver::multiple_scattering(&optics, res, 1.0);
        orders = orders.max(f.orders);
        converged &= f.converged;
        let diff: Vec<f64> = (0..N_BANDS * NV)
            .map(|i| f.at(i / NV, i % NV, 0) - black.at(i / NV, i % NV, 0))
            .collect();
        d.push(diff);
    }
    let mut r = vec![0.0; N_BANDS * NV];
    let mut s = [0.0; N_BANDS];
    for b in 0..N_BANDS {
        let sum = |x: &Vec<f64>| -> f64 { x[b * NV..(b + 1) * NV].iter().sum() };
        let (dh, d1) = (sum(&d[0]), sum(&d[1]));
        let k = d1 / dh;
        s[b] = if (k - 1.0).abs() > 1e-12 { (k - 2.0) / (k - 1.0) } else { 0.0 };
        for v in 0..NV {
            r[b * NV + v] = d[1][b * NV + v] * (1.0 - s[b]) / e[b];
        }
    }
    (r, s, orders, converged)
}
