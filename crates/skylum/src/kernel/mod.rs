//! What a model's bulk kernel is, for the field's driver ([`crate::field`]) to run: the traits a
//! model implements to be evaluated over many directions at full speed, the shared geometry
//! (the angle to the sun), and the Perez-function pieces several models share
//! ([`perez`]). Below the models, beside [`crate::bulk`]: a model's file holds its own kernel,
//! the driver matches on no model.
//!
//! A sky says how it is evaluated in bulk by calling one method of a [`BulkVisitor`]
//! (`Sky::bulk` in [`crate::models`]): [`BulkVisitor::perez`] with a [`Kernel`] (a Perez-type
//! model: per-row state and a per-direction value from the angle to the sun), or
//! [`BulkVisitor::own`] with its own row and block functions ([`OwnBulk`]), or
//! [`BulkVisitor::plain`] to be evaluated by its plain `sample` per direction. Each visitor is
//! one of the driver's loops, so the loops are compiled once per concrete kernel.

use crate::bulk::{BulkSample, Columns, ZenithRows};
use crate::math::fastmath::{self, Madd};

pub(crate) mod perez;

/// Directions per block of the per-direction path: the working set of a block (six arrays of
/// this many `f64`) stays in the L1 cache.
pub(crate) const BLOCK: usize = 128;

/// What a Perez-type model does per row and per direction, for the monomorphic loops.
pub(crate) trait Kernel: Sync {
    /// Per-row state: what depends only on `cos theta`.
    type Row: Copy;
    /// The sun's unit vector.
    fn sun_vector(&self) -> [f64; 3];
    /// The per-row state for a view zenith angle's cosine.
    fn row(&self, cos_theta: f64) -> Self::Row;
    /// [`Kernel::row`] in plain arithmetic ([`fastmath::exp_upper`] for the gradation) with the
    /// multiply-adds of `M`, for the per-direction loop, where it must vectorise.
    fn row_fast<M: Madd>(&self, cos_theta: f64) -> Self::Row;
    /// The value for a row state and the angle to the sun, with the multiply-adds of `M`
    /// ([`fastmath::Plain`] in the row loop of maps).
    fn eval<M: Madd>(&self, row: &Self::Row, gamma: f64, cos_gamma: f64) -> BulkSample;
    /// Whether [`Kernel::row_fast`] gives the plain values (to rounding): false where a
    /// gradation's `A` is too large for [`fastmath::exp_upper`]'s lower end (no model's
    /// valid parameters come near), and the bulk path takes the plain one instead.
    fn row_fast_holds(&self) -> bool {
        true
    }
}

/// A model's arithmetic over one block: `zen` and `az` (radians, as
/// [`crate::angles::SkyDirection`] holds them) into `out`, all of one length `<= BLOCK`, with the
/// multiply-adds of `M`. Inlined into the driver's task, which is compiled for each vector width.
pub(crate) trait BlockEval: Sync {
    /// One block.
    fn eval_block<M: Madd>(&self, zen: &[f64], az: &[f64], out: Columns<'_>);
}

/// A model with bulk functions of its own (not of the Perez type): rows of a grid, and blocks
/// of directions ([`BlockEval`]).
pub(crate) trait OwnBulk: BlockEval {
    /// Every direction of `rows` into `out` (row after row; `out.len() == rows.len()`).
    fn evaluate_rows(&self, rows: &ZenithRows, out: &mut [BulkSample]);
}

/// One of the driver's loops, given the kernel of one sky by the sky itself.
pub(crate) trait BulkVisitor<'a> {
    /// What the loop gives.
    type Out;
    /// A Perez-type kernel.
    fn perez<K: Kernel + 'a>(self, k: K) -> Self::Out;
    /// A model's own row and block functions.
    fn own<E: OwnBulk + 'a>(self, e: E) -> Self::Out;
    /// The sky's plain `sample` per direction.
    fn plain(self) -> Self::Out;
}

/// `gamma` and `cos gamma` between unit vectors `v` and `s`, branch-free and exact to a few
/// units in the last place everywhere (near the sun and opposite it too):
/// `gamma = 2 atan(|v - s| / |v + s|)` (the half-angle form; W. Kahan, "Mathematics written in
/// sand", 1983), `cos gamma = (|v + s|^2 - |v - s|^2) / 4`, with [`fastmath::atan_ratio`].
#[inline(always)]
pub(crate) fn gamma_between(v: &[f64; 3], s: &[f64; 3]) -> (f64, f64) {
    let (d0, d1, d2) = (v[0] - s[0], v[1] - s[1], v[2] - s[2]);
    let (e0, e1, e2) = (v[0] + s[0], v[1] + s[1], v[2] + s[2]);
    let dd = d0 * d0 + d1 * d1 + d2 * d2;
    let ee = e0 * e0 + e1 * e1 + e2 * e2;
    let g = 2.0 * fastmath::atan_ratio(dd.sqrt(), ee.sqrt());
    (g, 0.25 * (ee - dd))
}

/// [`gamma_between`] with one square root: `tan(gamma / 2) = |v - s| / |v + s|
/// = sqrt(|v - s|^2 |v + s|^2) / |v + s|^2` (the same half-angle form, the ratio written so that
/// a single `sqrt` remains; `|v + s|^2 > 0` for any two directions of the upper hemisphere,
/// whose `z` are never both `-0`). What the per-direction loop uses; the row loop keeps
/// [`gamma_between`], so that maps keep their bits.
#[inline(always)]
pub(crate) fn gamma_between_1sqrt<M: Madd>(v: &[f64; 3], s: &[f64; 3]) -> (f64, f64) {
    let (d0, d1, d2) = (v[0] - s[0], v[1] - s[1], v[2] - s[2]);
    let (e0, e1, e2) = (v[0] + s[0], v[1] + s[1], v[2] + s[2]);
    let dd = M::madd(d2, d2, M::madd(d1, d1, d0 * d0));
    let ee = M::madd(e2, e2, M::madd(e1, e1, e0 * e0));
    let g = 2.0 * fastmath::atan_ratio_in::<M>((dd * ee).sqrt(), ee);
    (g, 0.25 * (ee - dd))
}

/// Rows of a grid by a per-direction function `f` (a model's `sample`), rows in parallel (with
/// the cargo feature `parallel`).
pub(crate) fn rows_each<F>(rows: &ZenithRows, out: &mut [BulkSample], f: F)
where
    F: Fn(&crate::angles::SkyDirection) -> crate::sample::SkySample + Sync,
{
    let w = rows.width();
    if w == 0 || rows.height() == 0 {
        return;
    }
    let body = |(r, line): (usize, &mut [BulkSample])| {
        for (c, o) in line.iter_mut().enumerate() {
            *o = BulkSample::from_sample(&f(&rows.direction(r, c)));
        }
    };
    #[cfg(feature = "parallel")]
    {
        use rayon::prelude::*;
        out.par_chunks_mut(w).enumerate().for_each(body);
    }
    #[cfg(not(feature = "parallel"))]
    out.chunks_mut(w).enumerate().for_each(body);
}
