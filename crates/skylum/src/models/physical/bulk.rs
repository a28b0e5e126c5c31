//! The physical sky's bulk path: rows of a grid and blocks of directions, with the vector
//! units the CPU has ([`crate::math::simd`]).

use super::*;

impl PhysicalSky {
    /// Evaluates every direction of `rows` into `out` (the bulk path of
    /// [`crate::field::evaluate_rows`]): the table row once per view zenith angle, the
    /// azimuths' cosines once per call, rows in parallel with the feature `parallel`.
    pub fn evaluate_rows(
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
    /// [`PhysicalSky::sample`] gives, computed as [`PhysicalSky::xyz`] does with the fast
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
                pa[i] = hg_phase(self.optics.g, cg);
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

    /// One row of [`PhysicalSky::evaluate_rows`]: the row's table `row` (interpolated to its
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

    /// [`PhysicalSky::row_values`] compiled for AVX2 (the same bits).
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

    /// [`PhysicalSky::row_values`] compiled for AVX-512F (the same bits).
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

/// The physical sky's own bulk functions, for the field's driver ([`crate::kernel::OwnBulk`]):
/// [`PhysicalSky::evaluate_rows`] and [`PhysicalSky::eval_block`] (its own arithmetic, plain
/// whatever the multiply-adds `M` of the task).
pub(crate) struct PhysicalBulk<'a>(pub(crate) &'a PhysicalSky);

impl crate::kernel::BlockEval for PhysicalBulk<'_> {
    #[inline(always)]
    fn eval_block<M: crate::math::fastmath::Madd>(
        &self,
        zen: &[f64],
        az: &[f64],
        out: crate::bulk::Columns<'_>,
    ) {
        self.0
            .eval_block(zen, az, out.relative, out.luminance, out.x, out.y);
    }
}

impl crate::kernel::OwnBulk for PhysicalBulk<'_> {
    fn evaluate_rows(&self, rows: &crate::bulk::ZenithRows, out: &mut [crate::bulk::BulkSample]) {
        self.0.evaluate_rows(rows, out)
    }
}
