//! The bulk path for lists of directions ([`super::evaluate_directions`],
//! [`super::evaluate_degrees`]): blocks of [`BLOCK`] directions as structure of arrays, each
//! block one vectorised loop of one concrete model's arithmetic (no libm call inside), blocks
//! grouped into tasks of [`TASK`] directions that run in parallel (feature `parallel`).
//!
//! Per block: the input's angles into two arrays (from [`SkyDirection`]s, or from degrees,
//! validated and converted exactly as [`SkyDirection::from_degrees`] does, so both inputs give
//! the same bits), the model's block function straight into the output's four [`Columns`] (or
//! into a staging block, interleaved into an array of [`BulkSample`]), and, when asked, the
//! indices of the values that need the per-direction diagnostic check
//! ([`BulkSample::needs_check`]) noted, in a vectorised scan of the block.
//!
//! Where the time went before (perf, `Sky.eval` of 10^6 directions from Python, Preetham):
//! about 60 % in the per-direction evaluation (libm `sincos` and `exp` called per direction,
//! the loop scalar), 10 % in a single-threaded second pass for the diagnostic check, 9 % in
//! building `SkyDirection`s from degrees and copying the samples into numpy's four columns,
//! 12-15 % in the kernel zeroing fresh pages for those copies.

use super::fastmath::{self, Fused, Madd, Plain};
use super::{simd, BulkSample, Columns};
use crate::angles::SkyDirection;
use crate::kernel::{gamma_between_1sqrt, BlockEval, BulkVisitor, Kernel, OwnBulk};
use crate::models::Sky;
use std::f64::consts::TAU;

pub(super) use crate::kernel::BLOCK;

/// Directions per parallel task.
pub(super) const TASK: usize = 16 * 1024;

/// One block's values, structure of arrays (the staging area for an output of samples).
struct Values {
    relative: [f64; BLOCK],
    luminance: [f64; BLOCK],
    x: [f64; BLOCK],
    y: [f64; BLOCK],
}

impl Values {
    fn new() -> Self {
        Self {
            relative: [0.0; BLOCK],
            luminance: [0.0; BLOCK],
            x: [0.0; BLOCK],
            y: [0.0; BLOCK],
        }
    }

    /// The first `n` places as columns.
    #[inline(always)]
    fn columns(&mut self, n: usize) -> Columns<'_> {
        Columns {
            relative: &mut self.relative[..n],
            luminance: &mut self.luminance[..n],
            x: &mut self.x[..n],
            y: &mut self.y[..n],
        }
    }
}

/// A Perez-type kernel ([`Kernel`]) over a block.
struct PerezBlocks<K> {
    k: K,
    sun: [f64; 3],
}

impl<K: Kernel> PerezBlocks<K> {
    fn new(k: K) -> Self {
        Self {
            sun: k.sun_vector(),
            k,
        }
    }
}

impl<K: Kernel> BlockEval for PerezBlocks<K> {
    /// Two passes over the block, each a loop of nothing but arithmetic and selects, so that
    /// both vectorise: the geometry (the view vector from the fast `sin_cos` of both angles,
    /// `gamma` by the half-angle form with one square root), then the model's channels (the
    /// gradation with the fast `exp`, the indicatrix). Split, the loop bodies are short enough
    /// for the CPU to overlap more iterations of each: 6 % less time than one loop for
    /// Preetham (measured on an AMD Zen 5, AVX-512).
    #[inline(always)]
    fn eval_block<M: Madd>(&self, zen: &[f64], az: &[f64], out: Columns<'_>) {
        let (k, s) = (&self.k, &self.sun);
        let n = zen.len().min(az.len()).min(out.len()).min(BLOCK);
        let (zen, az) = (&zen[..n], &az[..n]);
        let (mut cos_theta, mut gamma, mut cos_gamma) = ([0.0; BLOCK], [0.0; BLOCK], [0.0; BLOCK]);
        for i in 0..n {
            let (st, ct) = fastmath::sin_cos_in::<M>(zen[i]);
            let (sa, ca) = fastmath::sin_cos_in::<M>(az[i]);
            let (g, cg) = gamma_between_1sqrt::<M>(&[st * sa, st * ca, ct], s);
            cos_theta[i] = ct;
            gamma[i] = g;
            cos_gamma[i] = cg;
        }
        let rel = &mut out.relative[..n];
        let lum = &mut out.luminance[..n];
        let xs = &mut out.x[..n];
        let ys = &mut out.y[..n];
        for i in 0..n {
            let row = k.row_fast::<M>(cos_theta[i]);
            let b = k.eval::<M>(&row, gamma[i], cos_gamma[i]);
            rel[i] = b.relative;
            lum[i] = b.luminance;
            xs[i] = b.x;
            ys[i] = b.y;
        }
    }
}

/// Any sky by its plain [`Sky::sample`] per direction: the bulk path's fallback for the
/// rare sky whose fast kernel would not give the plain values ([`Kernel::row_fast_holds`]).
struct PlainBlocks<'a>(&'a Sky);

impl BlockEval for PlainBlocks<'_> {
    #[inline(always)]
    fn eval_block<M: Madd>(&self, zen: &[f64], az: &[f64], out: Columns<'_>) {
        let n = zen.len().min(az.len()).min(out.len());
        for i in 0..n {
            let d = SkyDirection::new(zen[i], az[i]).expect("validated by the bulk path");
            let b = BulkSample::from_sample(&self.0.sample(&d));
            out.relative[i] = b.relative;
            out.luminance[i] = b.luminance;
            out.x[i] = b.x;
            out.y[i] = b.y;
        }
    }
}

/// A block function with its tasks compiled for each vector width, the widest the CPU has
/// chosen at run time. The AVX2 and AVX-512 tasks are compiled with FMA and use [`Fused`]
/// multiply-adds (the same bits at both widths: IEEE fusedMultiplyAdd is exact-defined), the
/// baseline task [`Plain`] ones (Rust never contracts `a * b + c` on its own), a few units in
/// the last place apart.
trait Tasks: Sync {
    fn task(&self, input: Input<'_>, start: usize, out: Output<'_>, flag: bool) -> Found;
}

struct Wide<E> {
    ev: E,
    level: simd::Level,
}

impl<E: BlockEval> Tasks for Wide<E> {
    fn task(&self, input: Input<'_>, start: usize, out: Output<'_>, flag: bool) -> Found {
        match self.level {
            // SAFETY: the CPU has the features these versions are compiled for (checked by
            // `simd::level`).
            simd::Level::Avx512 => unsafe { task_avx512(&self.ev, input, start, out, flag) },
            simd::Level::Avx2 => unsafe { task_avx2(&self.ev, input, start, out, flag) },
            simd::Level::Baseline => task::<E, Plain>(&self.ev, input, start, out, flag),
        }
    }
}

macro_rules! wide_task {
    ($name:ident, $features:literal) => {
        /// [`task`] with [`Fused`] multiply-adds, compiled with more vector features and FMA.
        ///
        /// # Safety
        ///
        /// Only where [`simd::level`] reports them.
        #[cfg_attr(target_arch = "x86_64", target_feature(enable = $features))]
        unsafe fn $name<E: BlockEval>(
            ev: &E,
            input: Input<'_>,
            start: usize,
            out: Output<'_>,
            flag: bool,
        ) -> Found {
            task::<E, Fused>(ev, input, start, out, flag)
        }
    };
}

wide_task!(task_avx2, "avx2,fma");
wide_task!(task_avx512, "avx512f,fma");

/// The tasks of `sky`, the model matched once, at the CPU's widest vector width.
fn tasks(sky: &Sky) -> Box<dyn Tasks + '_> {
    tasks_at(sky, simd::level())
}

/// The tasks of `sky` at vector width `level` (which the CPU must have).
fn tasks_at(sky: &Sky, level: simd::Level) -> Box<dyn Tasks + '_> {
    sky.bulk(TasksOf { sky, level })
}

/// The per-direction tasks of one sky, given its kernel by the sky ([`Sky::bulk`]).
struct TasksOf<'a> {
    sky: &'a Sky,
    level: simd::Level,
}

impl<'a> BulkVisitor<'a> for TasksOf<'a> {
    type Out = Box<dyn Tasks + 'a>;

    /// A Perez-type kernel's blocks, or the plain path where its fast rows do not hold.
    fn perez<K: Kernel + 'a>(self, k: K) -> Self::Out {
        if k.row_fast_holds() {
            wide(PerezBlocks::new(k), self.level)
        } else {
            wide(PlainBlocks(self.sky), self.level)
        }
    }

    fn own<E: OwnBulk + 'a>(self, e: E) -> Self::Out {
        wide(e, self.level)
    }

    fn plain(self) -> Self::Out {
        wide(PlainBlocks(self.sky), self.level)
    }
}

fn wide<'a, E: BlockEval + 'a>(ev: E, level: simd::Level) -> Box<dyn Tasks + 'a> {
    Box::new(Wide { ev, level })
}

/// Where the directions come from.
#[derive(Clone, Copy)]
pub(super) enum Input<'a> {
    /// Directions already built.
    Directions(&'a [SkyDirection]),
    /// Zenith angles and azimuths in degrees, not yet validated.
    Degrees(&'a [f64], &'a [f64]),
}

impl Input<'_> {
    fn len(&self) -> usize {
        match self {
            Input::Directions(d) => d.len(),
            Input::Degrees(z, _) => z.len(),
        }
    }

    /// Direction `k` (of a valid input).
    pub(super) fn direction(&self, k: usize) -> SkyDirection {
        match self {
            Input::Directions(d) => d[k],
            Input::Degrees(z, a) => {
                SkyDirection::from_degrees(z[k], a[k]).expect("validated by the bulk path")
            }
        }
    }

    /// The angles of directions `start..start + zen.len()` into `zen`, `az` (radians); for
    /// degrees the offset in the block of the first invalid one, if any.
    #[inline(always)]
    fn fill(&self, start: usize, zen: &mut [f64], az: &mut [f64]) -> Option<usize> {
        let n = zen.len().min(az.len());
        match self {
            Input::Directions(d) => {
                for ((z, a), d) in zen.iter_mut().zip(az.iter_mut()).zip(&d[start..start + n]) {
                    *z = d.zenith();
                    *a = d.azimuth();
                }
                None
            }
            Input::Degrees(zd, ad) => degrees_to_radians(
                &zd[start..start + n],
                &ad[start..start + n],
                &mut zen[..n],
                &mut az[..n],
            ),
        }
    }
}

/// Degrees to radians exactly as [`SkyDirection::from_degrees`] converts and checks them (the
/// zenith angle in `0..=90` deg and within `0..=pi/2` once converted, the azimuth finite and
/// reduced to `0..2pi` by `rem_euclid` where it lies outside), in one vectorised pass with a
/// scalar pass only for the rare azimuths to reduce; `Some(offset)` of the first invalid pair.
///
/// The pass tests each pair with three comparisons: the bits of `z + 0` (which makes `-0`
/// into `+0`) at most those of 90 as unsigned integers (negative values have the sign bit,
/// `NaN` lies above), `a.is_finite()`, and, for the reduction, the bits of
/// `a.to_radians() + 0` below those of `2 pi`. `z <= 90` implies `z.to_radians() <= pi/2`,
/// as the conversion is monotonic and takes 90 deg to `pi/2` exactly (a test holds it), so
/// the converted zenith angle needs no test of its own.
#[inline(always)]
fn degrees_to_radians(zd: &[f64], ad: &[f64], zen: &mut [f64], az: &mut [f64]) -> Option<usize> {
    const NINETY_BITS: u64 = 90f64.to_bits();
    let n = zd.len().min(ad.len()).min(zen.len()).min(az.len());
    let (zd, ad, zen, az) = (&zd[..n], &ad[..n], &mut zen[..n], &mut az[..n]);
    let mut ok = true;
    let mut inside = true;
    for i in 0..n {
        let (z, a) = (zd[i], ad[i]);
        let ar = a.to_radians();
        ok &= ((z + 0.0).to_bits() <= NINETY_BITS) & a.is_finite();
        inside &= (ar + 0.0).to_bits() < TAU.to_bits();
        zen[i] = z.to_radians();
        az[i] = ar;
    }
    if !ok {
        return (0..n).find(|&i| SkyDirection::from_degrees(zd[i], ad[i]).is_err());
    }
    if !inside {
        for a in az.iter_mut() {
            if !(0.0..TAU).contains(a) {
                *a = a.rem_euclid(TAU);
            }
        }
    }
    None
}

/// Where the values go.
pub(super) enum Output<'a> {
    /// An array of samples.
    Samples(&'a mut [BulkSample]),
    /// Four columns.
    Columns(Columns<'a>),
}

impl Output<'_> {
    fn len(&self) -> usize {
        match self {
            Output::Samples(s) => s.len(),
            Output::Columns(c) => c.len(),
        }
    }

    /// The value at `k`.
    #[inline(always)]
    pub(super) fn get(&self, k: usize) -> BulkSample {
        match self {
            Output::Samples(s) => s[k],
            Output::Columns(c) => BulkSample {
                relative: c.relative[k],
                luminance: c.luminance[k],
                x: c.x[k],
                y: c.y[k],
            },
        }
    }
}

/// What one task found: the first invalid direction (degrees only) and the indices of the
/// values that need the per-direction check.
#[derive(Default)]
struct Found {
    bad: Option<usize>,
    flagged: Vec<usize>,
}

/// One task: directions `start..start + out.len()` of `input` into `out`, block by block.
#[inline(always)]
fn task<E: BlockEval, M: Madd>(
    ev: &E,
    input: Input<'_>,
    start: usize,
    mut out: Output<'_>,
    flag: bool,
) -> Found {
    let mut found = Found::default();
    let mut zen = [0.0; BLOCK];
    let mut az = [0.0; BLOCK];
    let mut vals = Values::new();
    let len = out.len();
    let mut b = 0;
    while b < len {
        let n = BLOCK.min(len - b);
        if let Some(i) = input.fill(start + b, &mut zen[..n], &mut az[..n]) {
            found.bad = Some(start + b + i);
            return found;
        }
        // Columns are written in place; samples are staged and interleaved.
        let block = match &mut out {
            Output::Columns(c) => Columns {
                relative: &mut c.relative[b..b + n],
                luminance: &mut c.luminance[b..b + n],
                x: &mut c.x[b..b + n],
                y: &mut c.y[b..b + n],
            },
            Output::Samples(_) => vals.columns(n),
        };
        ev.eval_block::<M>(&zen[..n], &az[..n], block);
        if let Output::Samples(s) = &mut out {
            for (i, o) in s[b..b + n].iter_mut().enumerate() {
                *o = BulkSample {
                    relative: vals.relative[i],
                    luminance: vals.luminance[i],
                    x: vals.x[i],
                    y: vals.y[i],
                };
            }
        }
        if flag {
            let (r, l, x, y): (&[f64], &[f64], &[f64], &[f64]) = match &out {
                Output::Columns(c) => (
                    &c.relative[b..b + n],
                    &c.luminance[b..b + n],
                    &c.x[b..b + n],
                    &c.y[b..b + n],
                ),
                Output::Samples(_) => (
                    &vals.relative[..n],
                    &vals.luminance[..n],
                    &vals.x[..n],
                    &vals.y[..n],
                ),
            };
            let at = |i: usize| BulkSample {
                relative: r[i],
                luminance: l[i],
                x: x[i],
                y: y[i],
            };
            // The block in one pass of running extremes; the indices only where needed.
            let any = BulkSample::any_needs_check(r, l, x, y);
            if any {
                for i in 0..n {
                    if at(i).needs_check() {
                        found.flagged.push(start + b + i);
                    }
                }
            }
        }
        b += n;
    }
    found
}

/// Evaluates `sky` on `input` into `out` (of the same length), tasks in parallel; with `flag`,
/// the indices (ascending) of the values that need the per-direction check. `Err(k)`: the first
/// invalid direction of a degree input (nothing else is meaningful then).
pub(super) fn run(
    sky: &Sky,
    input: Input<'_>,
    out: Output<'_>,
    flag: bool,
) -> Result<Vec<usize>, usize> {
    assert_eq!(
        input.len(),
        out.len(),
        "bulk path: input and output lengths differ"
    );
    let ev = tasks(sky);
    let ev: &dyn Tasks = &*ev;
    let parts: Vec<(usize, Output<'_>)> = match out {
        Output::Samples(s) => s
            .chunks_mut(TASK)
            .enumerate()
            .map(|(i, c)| (i * TASK, Output::Samples(c)))
            .collect(),
        Output::Columns(c) => c
            .chunks(TASK)
            .enumerate()
            .map(|(i, c)| (i * TASK, Output::Columns(c)))
            .collect(),
    };
    let each = |(start, part): (usize, Output<'_>)| ev.task(input, start, part, flag);
    #[cfg(feature = "parallel")]
    let found: Vec<Found> = if parts.len() > 1 {
        use rayon::prelude::*;
        parts.into_par_iter().map(each).collect()
    } else {
        parts.into_iter().map(each).collect()
    };
    #[cfg(not(feature = "parallel"))]
    let found: Vec<Found> = parts.into_iter().map(each).collect();
    if let Some(k) = found.iter().filter_map(|f| f.bad).min() {
        return Err(k);
    }
    Ok(found.into_iter().flat_map(|f| f.flagged).collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::angles::Sun;
    use crate::models::Model;
    use std::f64::consts::FRAC_PI_2;

    /// Directions with azimuths outside `0..360` too (the reduction), `3 BLOCK + 17` of them (a
    /// short last block).
    fn test_degrees() -> (Vec<f64>, Vec<f64>) {
        let n = 3 * BLOCK + 17;
        let z = (0..n)
            .map(|i| (i as f64 * 0.618_034).fract() * 90.0)
            .collect();
        let a = (0..n)
            .map(|i| (i as f64 * 0.414_214).fract() * 720.0 - 200.0)
            .collect();
        (z, a)
    }

    /// The four columns' bits of `run` on the degrees `z`, `a`.
    fn column_bits(
        z: &[f64],
        a: &[f64],
        run: impl FnOnce(Input<'_>, Output<'_>) -> Found,
    ) -> [Vec<u64>; 4] {
        let n = z.len();
        let mut out = [vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]];
        let [l, r, x, y] = &mut out;
        let cols = Columns {
            luminance: l,
            relative: r,
            x,
            y,
        };
        let found = run(Input::Degrees(z, a), Output::Columns(cols));
        assert!(found.bad.is_none());
        out.map(|c| c.iter().map(|v| v.to_bits()).collect::<Vec<u64>>())
    }

    #[test]
    fn ninety_degrees_convert_to_half_pi() {
        // What lets `degrees_to_radians` skip the test of the converted zenith angle.
        assert_eq!(90f64.to_radians(), FRAC_PI_2);
        assert!(90f64.next_up().to_radians() > FRAC_PI_2);
    }

    #[test]
    fn degrees_are_checked_and_converted_as_one_direction_is() {
        // Every pair of special and ordinary values, at a few places of a short block: the
        // same first invalid offset as `SkyDirection::from_degrees` finds, and for a valid
        // block the same radians.
        let v = [
            0.0,
            -0.0,
            45.0,
            90.0,
            90f64.next_up(),
            -1e-300,
            359.9,
            360.0,
            -720.5,
            1e300,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
        ];
        let n = 2 * 8 + 3;
        for &bad_z in &v {
            for &bad_a in &v {
                for at in [0, 7, 8, 15, 16, 18] {
                    let mut zd: Vec<f64> = (0..n).map(|i| i as f64 * 4.0).collect();
                    let mut ad: Vec<f64> = (0..n).map(|i| i as f64 * 19.0).collect();
                    zd[at] = bad_z;
                    ad[at] = bad_a;
                    let (mut zen, mut az) = (vec![0.0; n], vec![0.0; n]);
                    let got = degrees_to_radians(&zd, &ad, &mut zen, &mut az);
                    let want = (0..n).find(|&i| SkyDirection::from_degrees(zd[i], ad[i]).is_err());
                    assert_eq!(got, want, "z {bad_z}, a {bad_a} at {at}");
                    if want.is_none() {
                        for i in 0..n {
                            let d = SkyDirection::from_degrees(zd[i], ad[i]).unwrap();
                            assert_eq!(zen[i].to_bits(), d.zenith().to_bits());
                            assert_eq!(az[i].to_bits(), d.azimuth().to_bits());
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn absurd_gradations_take_the_plain_path() {
        // Preetham at T = 1e308 (a sky the CLI evaluates with its diagnostics): gradation
        // coefficients A near 1e306, for which e^-700 does not vanish against 1; the bulk path
        // gives exactly the plain samples.
        let (z, a) = test_degrees();
        let preetham = |t: &str| {
            Model::parse(&format!("preetham:T={t}"))
                .unwrap()
                .sky(Sun::from_degrees(33.0, 77.0).unwrap())
                .unwrap()
        };
        /// Whether the sky's Perez-type kernel holds in the fast rows.
        struct Holds;
        impl<'a> BulkVisitor<'a> for Holds {
            type Out = bool;
            fn perez<K: Kernel + 'a>(self, k: K) -> bool {
                k.row_fast_holds()
            }
            fn own<E: OwnBulk + 'a>(self, _: E) -> bool {
                unreachable!("a Perez-type sky")
            }
            fn plain(self) -> bool {
                unreachable!("a Perez-type sky")
            }
        }
        let holds = |sky: &Sky| sky.bulk(Holds);
        assert!(holds(&preetham("2.7")));
        let sky = preetham("1e308");
        assert!(!holds(&sky));
        let got = column_bits(&z, &a, |i, o| tasks(&sky).task(i, 0, o, true));
        for k in 0..z.len() {
            let d = SkyDirection::from_degrees(z[k], a[k]).unwrap();
            let want = BulkSample::from_sample(&sky.sample(&d));
            let want = [want.luminance, want.relative, want.x, want.y].map(f64::to_bits);
            let row = [got[0][k], got[1][k], got[2][k], got[3][k]];
            assert_eq!(row, want, "{k}");
        }
    }

    #[test]
    fn every_vector_width_gives_the_same_bits() {
        // The tasks compiled for AVX2 and AVX-512 (those this CPU has; both with fused
        // multiply-adds) on the same directions, every model: identical bits, so that `skylum
        // eval` and `Sky.eval` agree whatever the machine chooses. The SSE2 task (plain
        // multiply-adds) within a few units in the last place of them.
        let wide: Vec<simd::Level> = match simd::level() {
            simd::Level::Avx512 => vec![simd::Level::Avx2, simd::Level::Avx512],
            simd::Level::Avx2 => vec![simd::Level::Avx2],
            simd::Level::Baseline => vec![],
        };
        let (z, a) = test_degrees();
        for spec in [
            "preetham:T=2.7",
            "cie:type=9",
            "cie:type=16",
            "perez:dni=500,dhi=100,doy=100",
            #[cfg(feature = "hosek")]
            "hosek:T=4,albedo=0.3",
            #[cfg(feature = "hosek")]
            "hosek:T=4,albedo=0.3,data=spectral",
            "physical:aod=0.2",
        ] {
            let sky = Model::parse(spec)
                .unwrap()
                .sky(Sun::from_degrees(33.0, 77.0).unwrap())
                .unwrap();
            let bits =
                |level| column_bits(&z, &a, |i, o| tasks_at(&sky, level).task(i, 0, o, true));
            let plain = bits(simd::Level::Baseline);
            if let Some((&first, rest)) = wide.split_first() {
                let fused = bits(first);
                for &level in rest {
                    assert!(
                        bits(level) == fused,
                        "{spec}: {level:?} differs from {first:?}"
                    );
                }
                for (p, f) in plain.iter().flatten().zip(fused.iter().flatten()) {
                    let (p, f) = (f64::from_bits(*p), f64::from_bits(*f));
                    let close = (p - f).abs() <= 1e-14 * p.abs().max(f.abs());
                    assert!(
                        close || (p.is_nan() && f.is_nan()),
                        "{spec}: {p:e} against {f:e}"
                    );
                }
            }
        }
    }

    #[test]
    fn fused_arithmetic_gives_the_same_bits_without_fma_instructions() {
        // The Preetham and CIE tasks with fused multiply-adds compiled for the baseline target
        // (each `mul_add` a libm `fma`): the same bits as the widest task this CPU runs, which
        // is what makes the AVX2 and AVX-512 results machine-independent.
        if simd::level() == simd::Level::Baseline {
            return;
        }
        let (z, a) = test_degrees();
        let sun = Sun::from_degrees(33.0, 77.0).unwrap();
        for spec in [
            "preetham:T=2.7",
            "cie:type=9",
            #[cfg(feature = "hosek")]
            "hosek:T=4,albedo=0.3,data=spectral",
        ] {
            let sky = Model::parse(spec).unwrap().sky(sun).unwrap();
            let want = column_bits(&z, &a, |i, o| {
                tasks_at(&sky, simd::level()).task(i, 0, o, true)
            });
            /// The sky's Perez-type kernel's blocks by the FMA task, whatever the CPU.
            struct Fma<'t>(&'t [f64], &'t [f64]);
            impl<'a> BulkVisitor<'a> for Fma<'_> {
                type Out = [Vec<u64>; 4];
                fn perez<K: Kernel + 'a>(self, k: K) -> [Vec<u64>; 4] {
                    let ev = PerezBlocks::new(k);
                    column_bits(self.0, self.1, |i, o| task::<_, Fused>(&ev, i, 0, o, true))
                }
                fn own<E: OwnBulk + 'a>(self, _: E) -> [Vec<u64>; 4] {
                    unreachable!("a Perez-type sky")
                }
                fn plain(self) -> [Vec<u64>; 4] {
                    unreachable!("a Perez-type sky")
                }
            }
            let got = sky.bulk(Fma(&z, &a));
            assert!(got == want, "{spec}");
        }
    }
}
