//! The tables a physical sky is evaluated from, and their evaluation (one direction, and the
//! bulk path with the vector units the CPU has, [`crate::math::simd`]): XYZ of single
//! scattering by air and by aerosol per unit phase function and XYZ of multiple scattering, on
//! a grid uniform in the view zenith angle (0..=90 deg) and in the azimuth from the sun
//! (0..=180 deg), bilinear between the nodes, with the phase functions of the scattering angle
//! applied exactly per direction. The physical sky fills them by solving the radiative transfer;
//! `physical-fast` fills them from its fitted data; both evaluate here.

use crate::angles::{SkyDirection, Sun};
use crate::sample::SkySample;
use super::atmosphere::{hg_phase, rayleigh_phase};
use std::f64::consts::{FRAC_PI_2, PI};

/// Azimuth nodes a row of the tables holds on the stack in the bulk path (more: on the heap).
const MAX_ROW: usize = 256;

/// The sun's unit vector with the view frame's x axis toward the sun's azimuth.
pub(crate) fn sun_vector(theta_s: f64) -> [f64; 3] {
    [theta_s.sin(), 0.0, theta_s.cos()]
}

/// A sky's scattering tables.
#[derive(Clone)]
pub(crate) struct ScatterTable {
    pub(crate) sun: Sun,
    pub(crate) sun_vec: [f64; 3],
    /// The aerosol's Henyey-Greenstein asymmetry.
    pub(crate) g: f64,
    pub(crate) nv: usize,
    pub(crate) na: usize,
    /// `[v][a]`: XYZ (cd/m^2 per unit phase function) of single scattering by air and by
    /// aerosol, and XYZ of multiple scattering; `v` uniform in the view zenith angle 0..=90
    /// deg, `a` uniform in the azimuth from the sun, 0..=180 deg.
    pub(crate) tab: Vec<[f64; 9]>,
    pub(crate) zenith_luminance: f64,
}

impl ScatterTable {
    /// The tables of a sky of sun `sun` and aerosol asymmetry `g`: `tab` is `nv x na` (at least
    /// 2 x 2).
    pub(crate) fn new(sun: Sun, g: f64, nv: usize, na: usize, tab: Vec<[f64; 9]>) -> Self {
        debug_assert!(nv >= 2 && na >= 2 && tab.len() == nv * na);
        let mut t = Self {
            sun,
            sun_vec: sun_vector(sun.zenith()),
            g,
            nv,
            na,
            tab,
            zenith_luminance: 1.0,
        };
        t.zenith_luminance = t.xyz(&SkyDirection::ZENITH)[1];
        t
    }

    /// View zenith angle, azimuth from the sun in `0..=pi` (the sky is symmetric about the
    /// solar meridian), and the cosine of the angle to the sun.
    #[inline]
    pub(crate) fn angles(&self, dir: &SkyDirection) -> (f64, f64, f64) {
        let th = dir.zenith();
        let mut ph = (dir.azimuth() - self.sun.azimuth()).rem_euclid(2.0 * PI);
        if ph > PI {
            ph = 2.0 * PI - ph;
        }
        let (st, ct) = th.sin_cos();
        let cg = ct * self.sun_vec[2] + st * self.sun_vec[0] * ph.cos();
        (th, ph, cg.clamp(-1.0, 1.0))
    }

    /// The view zenith node and fraction of `theta`.
    #[inline]
    pub(crate) fn zenith_node(&self, theta: f64) -> (usize, f64) {
        let fv = (theta / FRAC_PI_2 * (self.nv - 1) as f64).clamp(0.0, (self.nv - 1) as f64 - 1e-9);
        let v0 = fv as usize;
        (v0, fv - v0 as f64)
    }

    /// The table's row at a view zenith angle, linear between the nodes.
    #[inline]
    fn row(&self, theta: f64, out: &mut [[f64; 9]]) {
        let (v0, tv) = self.zenith_node(theta);
        let (r0, r1) = (
            &self.tab[v0 * self.na..(v0 + 1) * self.na],
            &self.tab[(v0 + 1) * self.na..(v0 + 2) * self.na],
        );
        for (o, (a, b)) in out.iter_mut().zip(r0.iter().zip(r1)) {
            for j in 0..9 {
                o[j] = a[j] + tv * (b[j] - a[j]);
            }
        }
    }

    /// The azimuth node and fraction of an azimuth from the sun (any angle; folded to
    /// `0..=pi`).
    #[inline]
    pub(crate) fn azimuth_node(&self, dphi: f64) -> (usize, f64) {
        let mut ph = dphi.rem_euclid(2.0 * PI);
        if ph > PI {
            ph = 2.0 * PI - ph;
        }
        let fa = (ph / PI * (self.na - 1) as f64).clamp(0.0, (self.na - 1) as f64 - 1e-9);
        let a0 = fa as usize;
        (a0, fa - a0 as f64)
    }

    /// CIE 1931 XYZ in one direction, `Y` in cd/m^2: linear in the tables of the smooth
    /// factors (view zenith angle, azimuth from the sun), the phase functions of
    /// the scattering angle exact.
    #[inline]
    pub(crate) fn xyz(&self, dir: &SkyDirection) -> [f64; 3] {
        let th = dir.zenith();
        let cphi = (dir.azimuth() - self.sun.azimuth()).cos();
        let (st, ct) = th.sin_cos();
        let cg = (ct * self.sun_vec[2] + st * self.sun_vec[0] * cphi).clamp(-1.0, 1.0);
        // The two table entries of the row that the azimuth needs, then as in the bulk path.
        let (v0, tv) = self.zenith_node(th);
        let (a0, ta) = self.azimuth_node(dir.azimuth() - self.sun.azimuth());
        let mut row = [[0.0; 9]; 2];
        for (k, o) in row.iter_mut().enumerate() {
            let (a, b) = (
                &self.tab[v0 * self.na + a0 + k],
                &self.tab[(v0 + 1) * self.na + a0 + k],
            );
            for j in 0..9 {
                o[j] = a[j] + tv * (b[j] - a[j]);
            }
        }
        self.xyz_in_pair(&row, ta, cg)
    }

    /// XYZ from two neighbouring table entries at fraction `ta` between them.
    #[inline(always)]
    fn xyz_in_pair(&self, pq: &[[f64; 9]; 2], ta: f64, cos_gamma: f64) -> [f64; 3] {
        let pr = rayleigh_phase(cos_gamma);
        let pa = hg_phase(self.g, cos_gamma);
        Self::xyz_with_phases(pq, ta, pr, pa)
    }

    /// [`PhysicalSky::xyz_in_pair`] with the phase functions given: Rayleigh `pr`, aerosol `pa`.
    #[inline(always)]
    fn xyz_with_phases(pq: &[[f64; 9]; 2], ta: f64, pr: f64, pa: f64) -> [f64; 3] {
        let (p, q) = (&pq[0], &pq[1]);
        let mut out = [0.0; 3];
        for j in 0..3 {
            let air = p[j] + ta * (q[j] - p[j]);
            let aer = p[3 + j] + ta * (q[3 + j] - p[3 + j]);
            let ms = p[6 + j] + ta * (q[6 + j] - p[6 + j]);
            out[j] = pr * air + pa * aer + ms;
        }
        out
    }

    /// The sky in one direction.
    #[inline]
    pub(crate) fn sample(&self, dir: &SkyDirection) -> SkySample {
        let xyz = self.xyz(dir);
        let sum = xyz[0] + xyz[1] + xyz[2];
        SkySample {
            luminance: Some(xyz[1]),
            relative: xyz[1] / self.zenith_luminance,
            chromaticity: Some([xyz[0] / sum, xyz[1] / sum]),
        }
    }

    /// Evaluates every direction of `rows` into `out` (the bulk path of
    /// [`crate::field::evaluate_rows`]): the table row once per view zenith angle, the
    /// azimuths' cosines once per call, rows in parallel with the feature `parallel`.
    pub(crate) fn evaluate_rows(
        &self,
        rows: &crate::bulk::ZenithRows,
        out: &mut [crate::bulk::BulkSample],
    ) {
        let w = rows.width();
        let cols: Vec<(f64, usize, f64)> = rows
            .azimuths()
            .iter()
            .map(|a| {
                let (a0, ta) = self.azimuth_node(a - self.sun.azimuth());
                ((a - self.sun.azimuth()).cos(), a0, ta)
            })
            .collect();
        let level = crate::math::simd::level();
        let run = |(r, chunk): (usize, &mut [crate::bulk::BulkSample])| {
            let th = rows.zeniths()[r];
            let (st, ct) = th.sin_cos();
            let mut row = [[0.0; 9]; MAX_ROW];
            let row = if self.na <= MAX_ROW {
                &mut row[..self.na]
            } else {
                &mut vec![[0.0; 9]; self.na][..]
            };
            self.row(th, row);
            match level {
                // SAFETY: the CPU has the features these versions are compiled for (checked by
                // `simd::level`).
                crate::math::simd::Level::Avx512 => unsafe {
                    self.row_values_avx512(st, ct, row, &cols, chunk)
                },
                crate::math::simd::Level::Avx2 => unsafe {
                    self.row_values_avx2(st, ct, row, &cols, chunk)
                },
                crate::math::simd::Level::Baseline => self.row_values(st, ct, row, &cols, chunk),
            }
        };
        #[cfg(feature = "parallel")]
        {
            use rayon::prelude::*;
            out.par_chunks_mut(w).enumerate().for_each(run);
        }
        #[cfg(not(feature = "parallel"))]
        out.chunks_mut(w).enumerate().for_each(run);
    }

    /// The bulk path's block ([`crate::field::evaluate_directions`]): for each direction
    /// `(zen[i], az[i])` (radians, as a [`SkyDirection`] holds them) what
    /// [`ScatterTable::sample`] gives, computed as [`ScatterTable::xyz`] does with the fast
    /// branch-free `sin`/`cos` of the bulk path in place of libm's and the azimuth folded by a
    /// select, so that the loop has no call in it. All slices of one length. Inlined into the
    /// bulk path's tasks, which are compiled for each vector width.
    #[inline(always)]
    pub(crate) fn eval_block(
        &self,
        zen: &[f64],
        az: &[f64],
        relative: &mut [f64],
        luminance: &mut [f64],
        x: &mut [f64],
        y: &mut [f64],
    ) {
        use crate::math::fastmath::sin_cos;
        const M: usize = 128;
        let n = zen.len().min(az.len()).min(relative.len());
        let n = n.min(luminance.len()).min(x.len()).min(y.len());
        let saz = self.sun.azimuth();
        let (s0, s2) = (self.sun_vec[0], self.sun_vec[2]);
        let na = self.na;
        // The last first-node index with its neighbours inside the table.
        let last = self.tab.len().saturating_sub(na + 2);
        let mut start = 0;
        while start < n {
            let m = M.min(n - start);
            let (zen, az) = (&zen[start..start + m], &az[start..start + m]);
            let mut base = [0usize; M];
            let (mut tv, mut ta, mut pr, mut pa) = ([0.0; M], [0.0; M], [0.0; M], [0.0; M]);
            // Pass 1 (vectorised): angles, table nodes and fractions, phase functions.
            for i in 0..m {
                let th = zen[i];
                // In (-2 pi, 2 pi): `rem_euclid(2 pi)` is the one addition below.
                let d = az[i] - saz;
                let (st, ct) = sin_cos(th);
                let cphi = sin_cos(d).1;
                let cg = (ct * s2 + st * s0 * cphi).clamp(-1.0, 1.0);
                let (v0, fv) = self.zenith_node(th);
                let mut ph = if d < 0.0 { d + 2.0 * PI } else { d };
                if ph > PI {
                    ph = 2.0 * PI - ph;
                }
                let fa = (ph / PI * (na - 1) as f64).clamp(0.0, (na - 1) as f64 - 1e-9);
                let a0 = fa as usize;
                base[i] = v0 * na + a0;
                tv[i] = fv;
                ta[i] = fa - a0 as f64;
                pr[i] = rayleigh_phase(cg);
                pa[i] = hg_phase(self.g, cg);
            }
            // Pass 2: the four table entries of each direction, linear between them (as
            // `xyz` does); X, Y, Z parked in the output.
            for i in 0..m {
                let b0 = base[i].min(last);
                let (lo, hi) = (&self.tab[b0..b0 + 2], &self.tab[b0 + na..b0 + na + 2]);
                let mut row = [[0.0; 9]; 2];
                for (k, o) in row.iter_mut().enumerate() {
                    let (a, b) = (&lo[k], &hi[k]);
                    for j in 0..9 {
                        o[j] = a[j] + tv[i] * (b[j] - a[j]);
                    }
                }
                let xyz = Self::xyz_with_phases(&row, ta[i], pr[i], pa[i]);
                x[start + i] = xyz[0];
                luminance[start + i] = xyz[1];
                y[start + i] = xyz[2];
            }
            // Pass 3 (vectorised): relative luminance and chromaticity, as `sample` does.
            for i in start..start + m {
                let (cx, cy, cz) = (x[i], luminance[i], y[i]);
                let sum = cx + cy + cz;
                relative[i] = cy / self.zenith_luminance;
                x[i] = cx / sum;
                y[i] = cy / sum;
            }
            start += m;
        }
    }

    /// One row of [`ScatterTable::evaluate_rows`]: the row's table `row` (interpolated to its
    /// zenith angle), each column's `(cos phi, azimuth node, fraction)`.
    #[inline(always)]
    fn row_values(
        &self,
        st: f64,
        ct: f64,
        row: &[[f64; 9]],
        cols: &[(f64, usize, f64)],
        chunk: &mut [crate::bulk::BulkSample],
    ) {
        for (o, &(cphi, a0, ta)) in chunk.iter_mut().zip(cols) {
            let cg = (ct * self.sun_vec[2] + st * self.sun_vec[0] * cphi).clamp(-1.0, 1.0);
            let xyz = self.xyz_in_pair(&[row[a0], row[a0 + 1]], ta, cg);
            let sum = xyz[0] + xyz[1] + xyz[2];
            *o = crate::bulk::BulkSample {
                relative: xyz[1] / self.zenith_luminance,
                luminance: xyz[1],
                x: xyz[0] / sum,
                y: xyz[1] / sum,
            };
        }
    }

    /// [`ScatterTable::row_values`] compiled for AVX2 (the same bits).
    ///
    /// # Safety
    ///
    /// Only where the CPU has AVX2.
    #[cfg_attr(target_arch = "x86_64", target_feature(enable = "avx2"))]
    unsafe fn row_values_avx2(
        &self,
        st: f64,
        ct: f64,
        row: &[[f64; 9]],
        cols: &[(f64, usize, f64)],
        chunk: &mut [crate::bulk::BulkSample],
    ) {
        self.row_values(st, ct, row, cols, chunk)
    }

    /// [`ScatterTable::row_values`] compiled for AVX-512F (the same bits).
    ///
    /// # Safety
    ///
    /// Only where the CPU has AVX-512F.
    #[cfg_attr(target_arch = "x86_64", target_feature(enable = "avx512f"))]
    unsafe fn row_values_avx512(
        &self,
        st: f64,
        ct: f64,
        row: &[[f64; 9]],
        cols: &[(f64, usize, f64)],
        chunk: &mut [crate::bulk::BulkSample],
    ) {
        self.row_values(st, ct, row, cols, chunk)
    }
}
