//! Making `physical-fast`'s data from its sweep ([`super::sweep`]): each sun node's block
//! compressed on its own, so that one block of the sweep gives one block of the data, the same
//! bytes wherever it is made (what CI checks on a slice).
//!
//! Per block and per quantity (single scattering by air, by aerosol, multiple scattering), the
//! sweep holds a matrix whose rows are the atmosphere nodes and bands (`tau x ozone x band`,
//! with `ssa` for multiple scattering) and whose columns are the view grid's cells. The rows are
//! divided by their RMS and then the columns by theirs (so that the fit weighs relative error,
//! dim cells and dim bands as much as bright ones), and the matrix is cut to rank `R` by a
//! truncated SVD ([`super::svd`]): `X ~ U V`, with `U` (`rows x R`) the coefficients of each
//! atmosphere and band and `V` (`R x cells`) basis skies of this sun. `U`, `V`, the ground's
//! irradiance and the albedo law's response are stored as 16-bit integers with one `f32` scale
//! per row ([`QMatrix`]).

use super::data::{ranks, FastData, QMatrix};
use super::grid::{group_cells, Grid, GROUPS, NA, NV};
use super::svd;
use super::sweep::SweepBlock;
use crate::models::physical::atmosphere::N_BANDS;

/// The fit of one quantity of one block: its factors and how closely they give back the sweep.
pub struct Fitted {
    /// Coefficients, `rows x R`.
    pub u: QMatrix,
    /// Basis skies, `R x cells`.
    pub v: QMatrix,
    /// RMS and largest relative error of `U V` (as stored) against the sweep, over the entries
    /// above 1e-3 of their row's largest.
    pub rms: f64,
    /// See [`Fitted::rms`].
    pub max: f64,
}

/// Fits a `rows x cols` matrix (`f32`, row-major) at rank `rank`.
pub fn fit(x: &[f32], rows: usize, cols: usize, rank: usize) -> Fitted {
    let x: Vec<f64> = x.iter().map(|&v| v as f64).collect();
    let rms = |s: &[f64]| (s.iter().map(|v| v * v).sum::<f64>() / s.len() as f64).sqrt();
    let dr: Vec<f64> = (0..rows)
        .map(|i| {
            let r = rms(&x[i * cols..(i + 1) * cols]);
            if r > 0.0 { r } else { 1.0 }
        })
        .collect();
    let dc: Vec<f64> = (0..cols)
        .map(|c| {
            let s: f64 = (0..rows).map(|i| (x[i * cols + c] / dr[i]).powi(2)).sum();
            let r = (s / rows as f64).sqrt();
            if r > 0.0 { r } else { 1.0 }
        })
        .collect();
    let xn: Vec<f64> = (0..rows * cols)
        .map(|k| x[k] / dr[k / cols] / dc[k % cols])
        .collect();
    let (un, vn) = svd::truncated(&xn, rows, cols, rank);
    let r = vn.len() / cols;
    let u: Vec<f64> = (0..rows * r).map(|k| un[k] * dr[k / r]).collect();
    let v: Vec<f64> = (0..r * cols).map(|k| vn[k] * dc[k % cols]).collect();
    let (u, v) = (QMatrix::quantise(&u, rows, r), QMatrix::quantise(&v, r, cols));
    let (ud, vd) = (u.values(), v.values());
    let mut sum = 0.0;
    let mut n = 0usize;
    let mut max = 0.0f64;
    for i in 0..rows {
        let row = &x[i * cols..(i + 1) * cols];
        let big = row.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        for c in 0..cols {
            if row[c].abs() <= 1e-3 * big || big == 0.0 {
                continue;
            }
            let y: f64 = (0..r)
                .map(|j| ud[i * r + j] as f64 * vd[j * cols + c] as f64)
                .sum();
            let e = (y - row[c]) / row[c];
            sum += e * e;
            n += 1;
            max = max.max(e.abs());
        }
    }
    Fitted {
        u,
        v,
        rms: if n > 0 { (sum / n as f64).sqrt() } else { 0.0 },
        max,
    }
}

/// One block of the data: the three quantities' fits, the ground's irradiance
/// (`[tau][ssa][ozone] x band`) and, for block 0, the albedo law's response
/// (`[tau][ssa][ozone][band] x NV`) and spherical albedo.
pub struct DataBlock {
    /// Single scattering by air, by aerosol (per unit ssa), multiple scattering.
    pub fits: [Fitted; 3],
    /// The aerosol air mass taken out of each quantity's values, per group of view cells
    /// ([`GROUPS`]), before they are interpolated over the aerosol nodes ([`best_airmass`]).
    pub airmass: [[f32; GROUPS]; 3],
    /// The same for the ground's irradiance.
    pub irradiance_airmass: f32,
    /// Global irradiance on a black ground.
    pub irradiance: QMatrix,
    /// The albedo law's response `r` (block 0 only, else empty).
    pub response: QMatrix,
    /// The spherical albedo `S` (block 0 only, else empty).
    pub spherical: Vec<f32>,
}

impl DataBlock {
    /// Compresses one block of the sweep.
    pub fn from_sweep(b: &SweepBlock) -> Self {
        let g = Grid::get();
        let (nt, ns, no) = (g.taus.len(), g.ssas.len(), g.ozones.len());
        let cells = NV * NA;
        let ss_rows = nt * no * N_BANDS;
        let ms_rows = nt * ns * no * N_BANDS;
        let r = ranks(g.sun_zeniths_deg[b.sun]);
        // Rows of tau node t scaled by exp(tau_t M), M per quantity and group of view cells
        // (t is the slowest index of every layout).
        let per_tau = |rows: usize| rows / nt;
        let rows = [ss_rows, ss_rows, ms_rows];
        let data = [&b.air, &b.aer, &b.ms];
        let airmass: [[f64; GROUPS]; 3] = std::array::from_fn(|q| {
            std::array::from_fn(|gr| {
                best_airmass(data[q], per_tau(rows[q]), cells, group_cells(gr), &g.taus)
            })
        });
        let fits: [Fitted; 3] = std::array::from_fn(|q| {
            let x = scaled(data[q], per_tau(rows[q]), cells, &g.taus, &airmass[q]);
            fit(&x, rows[q], cells, r[q])
        });
        let f64s = |a: &[f32]| a.iter().map(|&v| v as f64).collect::<Vec<f64>>();
        // The ground's irradiance: one value per row, its own air mass.
        let e_rows = ns * no * N_BANDS;
        let e_airmass = best_airmass(&b.irradiance, e_rows, 1, 0..1, &g.taus);
        let irr = scaled(&b.irradiance, e_rows, 1, &g.taus, &[e_airmass; GROUPS]);
        let irradiance = QMatrix::quantise(&f64s(&irr), nt * ns * no, N_BANDS);
        let response = if b.response.is_empty() {
            QMatrix::quantise(&[], 0, NV)
        } else {
            QMatrix::quantise(&f64s(&b.response), ms_rows, NV)
        };
        Self {
            fits,
            airmass: airmass.map(|q| q.map(|m| m as f32)),
            irradiance_airmass: e_airmass as f32,
            irradiance,
            response,
            spherical: b.spherical.clone(),
        }
    }
}

/// The candidates of [`best_airmass`].
pub const AIRMASS_CANDIDATES: [f64; 16] = [
    0.0, 0.5, 1.0, 1.5, 2.0, 3.0, 4.5, 7.0, 10.0, 15.0, 22.0, 32.0, 45.0, 64.0, 90.0, 128.0,
];

/// `x` (`[tau][rows_per_tau][cols]`) with the values of aerosol node `t` in a cell of group `g`
/// times `exp(tau_t M[g])` (with `cols` 1: one group).
fn scaled(x: &[f32], rows_per_tau: usize, cols: usize, taus: &[f64], m: &[f64; GROUPS]) -> Vec<f32> {
    let stride = rows_per_tau * cols;
    let group_of: Vec<usize> = (0..cols)
        .map(|c| {
            if cols == 1 {
                0
            } else {
                (0..GROUPS).find(|&g| group_cells(g).contains(&c)).unwrap_or(0)
            }
        })
        .collect();
    x.iter()
        .enumerate()
        .map(|(k, &v)| (v as f64 * (taus[k / stride] * m[group_of[k % cols]]).exp()) as f32)
        .collect()
}

/// The aerosol air mass `M` whose factor `exp(-tau M)`, taken out of the sweep before the
/// values are interpolated over the aerosol nodes (and put back per band at evaluation),
/// leaves the smoothest function of `tau`: the candidate of [`AIRMASS_CANDIDATES`] with the
/// least RMS relative error of cubic interpolation (in `tau^(1/2.5)`, as the model) of each interior node from
/// its neighbours, node left out, over the entries of the columns `within` above 1e-3 of their
/// row's largest. Near the
/// horizon a sky falls with the aerosol as `exp(-tau m)` with `m` the sun path's air mass (tens),
/// which no polynomial in `tau` follows between nodes; with it divided out the remainder is
/// smooth.
pub fn best_airmass(
    x: &[f32],
    rows_per_tau: usize,
    cols: usize,
    within: std::ops::Range<usize>,
    taus: &[f64],
) -> f64 {
    let nt = taus.len();
    let top = taus[nt - 1];
    let u: Vec<f64> = taus
        .iter()
        .map(|t| (t / top).powf(1.0 / super::grid::TAU_POWER))
        .collect();
    let stride = rows_per_tau * cols;
    // Per row, its largest value (over every tau node), for the threshold.
    let big: Vec<f64> = (0..rows_per_tau)
        .map(|r| {
            (0..nt)
                .flat_map(|t| x[t * stride + r * cols..t * stride + (r + 1) * cols].iter())
                .fold(0.0f64, |m, v| m.max(v.abs() as f64))
        })
        .collect();
    let mut best = (f64::INFINITY, 0.0);
    for &m in &AIRMASS_CANDIDATES {
        let mut sum = 0.0;
        let mut n = 0usize;
        for i in 1..nt - 1 {
            let others: Vec<usize> = (0..nt).filter(|&j| j != i).collect();
            let pos = others.iter().take_while(|&&j| j < i).count();
            let start = pos.saturating_sub(2).min(others.len() - 4);
            let nodes = &others[start..start + 4];
            let xs: Vec<f64> = nodes.iter().map(|&j| u[j]).collect();
            let w = super::lagrange(u[i], &xs);
            let f: Vec<f64> = nodes.iter().map(|&j| ((taus[j] - taus[i]) * m).exp()).collect();
            for r in 0..rows_per_tau {
                let thr = 1e-3 * big[r];
                for c in within.clone() {
                    let truth = x[i * stride + r * cols + c] as f64;
                    if truth.abs() <= thr || thr == 0.0 {
                        continue;
                    }
                    let mut p = 0.0;
                    for k in 0..4 {
                        p += w[k] * f[k] * x[nodes[k] * stride + r * cols + c] as f64;
                    }
                    let e = p / truth - 1.0;
                    sum += e * e;
                    n += 1;
                }
            }
        }
        let rms = if n > 0 { (sum / n as f64).sqrt() } else { 0.0 };
        if rms < best.0 {
            best = (rms, m);
        }
    }
    best.1
}

/// The data file from every block of the sweep, in order (`blocks[k]` of sun node `k`).
pub fn data_from_blocks(blocks: &[DataBlock]) -> Result<Vec<u8>, crate::Error> {
    FastData::encode(blocks)
}
