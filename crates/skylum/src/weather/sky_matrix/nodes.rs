//! The Perez function's means over the sky patches at the patch rules' nodes: flat loops with
//! skylum's branch-free `exp` and `atan` (fused multiply-adds where the CPU has them), and the
//! plain loop they are held against.

use super::*;

/// Working space of [`perez_means`].
#[derive(Default)]
pub(super) struct NodeScratch {
    /// Weighted function values at the nodes.
    v: Vec<f64>,
    /// Gradation `1 + a exp(b / cos theta)` of each ring of the coarse and the fine rule.
    coarse_rings: Vec<f64>,
    fine_rings: Vec<f64>,
}

/// Means of the (unnormalised) Perez function over every sky patch into `out[1..]`: the coarse
/// rule, the fine one near the sun; gradation once per zenith ring; `gamma` from the
/// half-angle form and `exp`/`atan` from skylum's branch-free versions, in flat loops over
/// the nodes ([`flat`]). Negative values are set to 0; returns whether there were any.
#[allow(clippy::needless_range_loop)] // patch indices address several arrays
pub(super) fn perez_means(
    rule: &PatchRule,
    k: &PerezCoefficients,
    s: [f64; 3],
    out: &mut [f64],
    scratch: &mut NodeScratch,
) -> bool {
    let PerezCoefficients { a, b, .. } = *k;
    let rings = |nodes: &PatchNodes, into: &mut Vec<f64>| {
        into.clear();
        into.extend(
            nodes
                .ring_cos
                .iter()
                .map(|&ct| 1.0 + a * fastmath::exp(b / ct)),
        );
    };
    let NodeScratch {
        v,
        coarse_rings,
        fine_rings,
    } = scratch;
    let c = &rule.coarse;
    let n = c.x.len();
    rings(c, coarse_rings);
    v.resize(n, 0.0);
    let coarse = NodeSet {
        nodes: c,
        r: 0..n,
        rings: coarse_rings,
        k,
        s,
    };
    let mut neg = flat(&coarse, v);
    for (o, w) in out.iter_mut().skip(1).zip(c.start.windows(2)) {
        let p = &v[w[0]..w[1]];
        // Most patches have 2 x 2 nodes: a sum of known length the compiler unrolls (the same
        // additions in the same order).
        *o = match <&[f64; 4]>::try_from(p) {
            Ok(p4) => p4.iter().sum(),
            Err(_) => p.iter().sum(),
        };
    }
    // The patches near the sun, again with the fine rule.
    let f = &rule.fine;
    let mut fine_done = false;
    for i in 1..out.len() {
        let cen = rule.centres[i];
        if cen[0] * s[0] + cen[1] * s[1] + cen[2] * s[2] > rule.near_sun_cos[i] {
            if !fine_done {
                rings(f, fine_rings);
                fine_done = true;
            }
            let r = f.range(i);
            let m = r.len();
            let fine = NodeSet {
                nodes: f,
                r,
                rings: fine_rings,
                k,
                s,
            };
            neg |= flat(&fine, v);
            out[i] = v[..m].iter().sum();
        }
    }
    neg
}

/// The plain path of [`perez_means`]: the relative Perez all-weather sky of the model module,
/// sampled per direction by [`sky_means`]. Negative means are set to 0 (the fast path clamps
/// per node, so the two agree where the function is nowhere negative).
pub(super) fn plain_perez_means(
    ctx: &Ctx,
    z: f64,
    azimuth: f64,
    eps: f64,
    delta: f64,
    out: &mut [f64],
) -> bool {
    use crate::models::perez_allweather::{Conditions, PerezAllWeather};
    let m = PerezAllWeather::new(
        Conditions::Indices {
            epsilon: eps,
            delta,
            dv: None,
        },
        Clamps::None,
    );
    let sky = match (m, Sun::new(z, azimuth)) {
        (Ok(m), Ok(s)) => crate::models::Sky::PerezAllWeather(m.at(s)),
        _ => return false,
    };
    let means = sky_means(ctx.patches, ctx.rule, &sky);
    let mut neg = false;
    for (o, v) in out.iter_mut().zip(means).skip(1) {
        neg |= v < 0.0;
        *o = v.max(0.0);
    }
    neg
}

/// The nodes `r` of `nodes` at one time step: what [`flat`] evaluates.
pub(super) struct NodeSet<'a> {
    nodes: &'a PatchNodes,
    r: std::ops::Range<usize>,
    /// Gradation of each ring of `nodes`.
    rings: &'a [f64],
    k: &'a PerezCoefficients,
    /// The sun, unit vector.
    s: [f64; 3],
}

/// `w F(theta, gamma)` for the nodes of `set` into `out[..set.r.len()]`, negative values set
/// to 0; whether there were any. Compiled for AVX-512F and AVX2 with FMA too, chosen at run
/// time: those two use fused multiply-adds in `atan` and `exp` ([`fastmath::Fused`], the same
/// values at both widths), the baseline plain ones (a few units in the last place apart).
pub(super) fn flat(set: &NodeSet, out: &mut [f64]) -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        /// [`flat_loop`] with AVX-512F and FMA. Safety: only on a CPU that has them.
        #[target_feature(enable = "avx512f,fma")]
        unsafe fn avx512(set: &NodeSet, out: &mut [f64]) -> bool {
            flat_loop::<fastmath::Fused>(set, out)
        }
        /// [`flat_loop`] with AVX2 and FMA. Safety: only on a CPU that has them.
        #[target_feature(enable = "avx2,fma")]
        unsafe fn avx2(set: &NodeSet, out: &mut [f64]) -> bool {
            flat_loop::<fastmath::Fused>(set, out)
        }
        // The bulk path's one detection of the vector level (AVX2 and AVX-512 with FMA).
        match crate::math::simd::level() {
            // SAFETY: the CPU has AVX-512F and FMA (`simd::level` checked them).
            crate::math::simd::Level::Avx512 => return unsafe { avx512(set, out) },
            // SAFETY: the CPU has AVX2 and FMA (`simd::level` checked them).
            crate::math::simd::Level::Avx2 => return unsafe { avx2(set, out) },
            crate::math::simd::Level::Baseline => {}
        }
    }
    flat_loop::<fastmath::Plain>(set, out)
}

/// The body of [`flat`]. The nodes go in chunks of [`CHUNK`], each through four short loops
/// (the angle to the sun, `gamma`, `exp(d gamma)`, the function and its weight) rather than
/// one long one: a long body is one chain of dependent operations per node (the polynomials of
/// `atan` and `exp`), which the CPU cannot overlap across nodes; short loops over independent
/// nodes it can. The operations on each node, and so the values, are those of the one loop.
#[inline(always)]
pub(super) fn flat_loop<M: fastmath::Madd>(set: &NodeSet, out: &mut [f64]) -> bool {
    let PerezCoefficients { c, d, e, .. } = *set.k;
    let (r, s) = (set.r.clone(), set.s);
    let nodes = set.nodes;
    let n = r.len();
    let (x, y, z, w, ring) = (
        &nodes.x[r.clone()],
        &nodes.y[r.clone()],
        &nodes.z[r.clone()],
        &nodes.w[r.clone()],
        &nodes.ring[r],
    );
    let out = &mut out[..n];
    let mut neg = false;
    let mut cgs = [0.0f64; CHUNK];
    let mut t = [0.0f64; CHUNK];
    let mut g = [0.0f64; CHUNK];
    let mut start = 0;
    while start < n {
        let m = CHUNK.min(n - start);
        let span = start..start + m;
        let (cgs, t, g) = (&mut cgs[..m], &mut t[..m], &mut g[..m]);
        let (x, y, z, w) = (
            &x[span.clone()],
            &y[span.clone()],
            &z[span.clone()],
            &w[span.clone()],
        );
        for (g, &k) in g.iter_mut().zip(&ring[span.clone()]) {
            *g = set.rings[k as usize];
        }
        let out = &mut out[span];
        for i in 0..m {
            #[allow(clippy::manual_clamp)] // min/max vectorise; clamp's NaN assertion does not
            let cg = M::madd(z[i], s[2], M::madd(y[i], s[1], x[i] * s[0]))
                .min(1.0)
                .max(-1.0);
            cgs[i] = cg;
            t[i] = ((1.0 - cg) / (1.0 + cg)).sqrt();
        }
        // gamma = 2 atan(|v - s| / |v + s|), |v -+ s|^2 = 2 -+ 2 cos gamma for unit vectors
        // (nodes lie above the horizon and the sun on or above it, so 1 + cos gamma > 0).
        for v in t.iter_mut() {
            *v = d * (2.0 * fastmath::atan_ratio_in::<M>(*v, 1.0));
        }
        for v in t.iter_mut() {
            *v = fastmath::exp_in::<M>(*v);
        }
        for i in 0..m {
            let cg = cgs[i];
            let o = g[i] * M::madd(e * cg, cg, M::madd(c, t[i], 1.0));
            neg |= o < 0.0;
            out[i] = o.max(0.0) * w[i];
        }
        start += m;
    }
    neg
}

/// Nodes per chunk in [`flat_loop`].
pub(super) const CHUNK: usize = 128;
