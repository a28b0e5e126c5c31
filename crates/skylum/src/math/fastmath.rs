//! Branch-free `exp`, `sin`/`cos` and `atan` in plain arithmetic, so that the inner loops
//! vectorise (a call into the system's libm does not). All are accurate to a few units in the
//! last place; the tests hold them against the standard library (measured worst cases in
//! brackets): `exp` and `exp_upper` to 1e-15 relative (4.7e-16 on 10^6 random arguments in
//! -700..709.78; `exp_upper` also keeps libm's `inf` at the top end), `sin_cos` to
//! 2.3e-16 absolute and 1.2e-15 relative where `|value| > 1e-3` (2.2e-16 and 3.1e-16 on 10^6
//! random angles in -10..10 and the bulk path's ranges; 1.5e-15 relative at the zeros
//! `k pi / 2`), `atan_ratio` to 1e-15 absolute.
#![allow(clippy::excessive_precision)] // the published digits

use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, LOG2_E};

/// How the functions here evaluate each `a * b + c` of their polynomials and reductions:
/// [`Plain`] (two roundings) or [`Fused`] (one). The names without a suffix are the
/// [`Plain`] ones, whose bits every target gives; maps and figures use those.
pub(crate) trait Madd {
    /// `a * b + c`.
    fn madd(a: f64, b: f64, c: f64) -> f64;
}

/// `a * b + c` rounded twice, as written: what every target computes alike.
pub(crate) struct Plain;

impl Madd for Plain {
    #[inline(always)]
    fn madd(a: f64, b: f64, c: f64) -> f64 {
        a * b + c
    }
}

/// `a.mul_add(b, c)`, rounded once (IEEE 754 fusedMultiplyAdd, so the same bits on every
/// target; fast only where the code is compiled with the FMA instructions, as the bulk
/// path's AVX2 and AVX-512 tasks are, and a libm call elsewhere). Half the operations of
/// a Horner step, and at least as accurate as [`Plain`].
pub(crate) struct Fused;

impl Madd for Fused {
    #[inline(always)]
    fn madd(a: f64, b: f64, c: f64) -> f64 {
        a.mul_add(b, c)
    }
}

/// `1/n!`, `n = 0..=12`.
const INV_FACT: [f64; 13] = {
    let mut out = [1.0; 13];
    let mut n = 1;
    while n < 13 {
        out[n] = out[n - 1] / n as f64;
        n += 1;
    }
    out
};

/// `sum r^n / n!, n = 0..=12` (the Taylor polynomial of [`exp`]) by Estrin's scheme:
/// pairs of terms, then pairs of pairs in `r^2`, `r^4`, `r^8` (D. E. Knuth, The Art of
/// Computer Programming, vol. 2, 4.6.4). Three multiplications more than Horner's rule,
/// but a chain of 4 multiply-adds where Horner's has 12: 5 % less time for Preetham in
/// the per-direction loops, which are bound by latency more than by the count of
/// operations (measured on an AMD Zen 5, AVX-512).
#[inline(always)]
fn exp_taylor<M: Madd>(r: f64) -> f64 {
    let c = &INV_FACT;
    let r2 = r * r;
    let r4 = r2 * r2;
    let r8 = r4 * r4;
    let a0 = M::madd(c[1], r, c[0]);
    let a1 = M::madd(c[3], r, c[2]);
    let a2 = M::madd(c[5], r, c[4]);
    let a3 = M::madd(c[7], r, c[6]);
    let a4 = M::madd(c[9], r, c[8]);
    let a5 = M::madd(c[11], r, c[10]);
    let b0 = M::madd(a1, r2, a0);
    let b1 = M::madd(a3, r2, a2);
    let b2 = M::madd(a5, r2, a4);
    let d0 = M::madd(b1, r4, b0);
    let d1 = M::madd(c[12], r4, b2);
    M::madd(d1, r8, d0)
}

/// `e^x` for `x` in `-700..=700` (clamped there): `x = k ln 2 + r`, `|r| <= ln 2 / 2`, with
/// `ln 2` split in two (Cody & Waite 1980; the split of fdlibm `e_exp.c`), `e^r` by its Taylor
/// polynomial of degree 12 (truncation below 1.6e-16 relative), and `2^k` built in the
/// exponent bits. `k` is rounded with the 1.5 x 2^52 shift, so no float-to-int conversion
/// is needed.
#[inline(always)]
pub(crate) fn exp(x: f64) -> f64 {
    exp_in::<Plain>(x)
}

/// [`exp`] with the multiply-adds of `M`.
#[inline(always)]
pub(crate) fn exp_in<M: Madd>(x: f64) -> f64 {
    const SHIFT: f64 = 6_755_399_441_055_744.0; // 1.5 * 2^52
    const LN2_HI: f64 = 6.931_471_803_691_238_164_90e-1;
    const LN2_LO: f64 = 1.908_214_929_270_587_700_02e-10;
    let x = x.clamp(-700.0, 700.0);
    let t = M::madd(x, LOG2_E, SHIFT);
    let kf = t - SHIFT;
    let k = (t.to_bits() as i64).wrapping_sub(SHIFT.to_bits() as i64);
    let r = M::madd(-kf, LN2_LO, M::madd(-kf, LN2_HI, x));
    let p = exp_taylor::<M>(r);
    p * f64::from_bits(((k + 1023) as u64) << 52)
}

/// `atan(num / den)` for finite `num, den >= 0` (not both zero), in `0..=pi/2`: the Cephes
/// `atan.c` reduction (to `|x| <= 0.66` through `tan(3 pi/8)` and `pi/4`) and its rational
/// approximation `x + x z P(z) / Q(z)`, `z = x^2` (S. L. Moshier, Cephes Math Library 2.8,
/// 2000; the same coefficients as Go's `math/atan.go`), with selects in place of branches.
#[inline(always)]
pub(crate) fn atan_ratio(num: f64, den: f64) -> f64 {
    atan_ratio_in::<Plain>(num, den)
}

/// [`atan_ratio`] with the multiply-adds of `M`.
#[inline(always)]
pub(crate) fn atan_ratio_in<M: Madd>(num: f64, den: f64) -> f64 {
    const TAN_3PI_8: f64 = 2.414_213_562_373_095_048_80;
    const MOREBITS: f64 = 6.123_233_995_736_765_886_130e-17; // pi/2 - FRAC_PI_2
    const P: [f64; 5] = [
        -8.750_608_600_031_904_122_785e-1,
        -1.615_753_718_733_365_076_637e1,
        -7.500_855_792_314_704_667_340e1,
        -1.228_866_684_490_136_173_410e2,
        -6.485_021_904_942_025_371_773e1,
    ];
    const Q: [f64; 5] = [
        2.485_846_490_142_306_297_962e1,
        1.650_270_098_316_988_542_046e2,
        4.328_810_604_912_902_668_951e2,
        4.853_903_996_359_136_964_868e2,
        1.945_506_571_482_613_964_425e2,
    ];
    let big = num > TAN_3PI_8 * den;
    let mid = num > 0.66 * den;
    let (n, d, base, more) = if big {
        (-den, num, FRAC_PI_2, MOREBITS)
    } else if mid {
        (num - den, num + den, FRAC_PI_4, 0.5 * MOREBITS)
    } else {
        (num, den, 0.0, 0.0)
    };
    // x + x z P(z) / Q(z), x = n / d (|x| <= 0.66), z = x^2, Q monic: two divisions in
    // place of the powers of d^2 that a form with one division needs (a vector division
    // issues every few cycles; the powers cost more operations and a longer chain).
    let x = n / d;
    let z = x * x;
    let p = P[1..].iter().fold(P[0], |acc, &c| M::madd(acc, z, c));
    let q = Q[1..].iter().fold(z + Q[0], |acc, &c| M::madd(acc, z, c));
    base + (M::madd(x * z, p / q, x) + more)
}

/// `e^x` as the standard library gives it for `x >= -700`, with its upper limit: `+inf`
/// where `e^x` overflows (above `ln(f64::MAX)` = 709.78), `NaN` for `NaN`; below -700 it
/// gives `e^-700` (1e-304). [`exp`]'s reduction and polynomial (the same bits where both
/// are defined), the scale `2^k` applied as `2^(k - 1)` times 2, so that the top end
/// (`k = 1024`) overflows by itself, with no select. What the bulk path uses for the
/// gradation `1 + A e^x` (`x = B / cos theta`, which runs off to `-inf` or `+inf` at the
/// horizon): there an infinite value must stay infinite and keep its diagnostic, while
/// the lower end cannot show, as `|A| e^-700 < 2^-54` (for `|A| < 5e287`) rounds away
/// against 1 exactly as `e^x` itself does (so subnormals need no care).
#[inline(always)]
#[allow(dead_code)] // the bulk path takes `exp_upper_in`; the tests hold this one to libm
pub(crate) fn exp_upper(x: f64) -> f64 {
    exp_upper_in::<Plain>(x)
}

/// [`exp_upper`] with the multiply-adds of `M`.
#[inline(always)]
pub(crate) fn exp_upper_in<M: Madd>(x: f64) -> f64 {
    const SHIFT: f64 = 6_755_399_441_055_744.0; // 1.5 * 2^52
    const LN2_HI: f64 = 6.931_471_803_691_238_164_90e-1;
    const LN2_LO: f64 = 1.908_214_929_270_587_700_02e-10;
    // Past ln(f64::MAX), so that e^x overflows; k stays <= 1024.
    let xc = x.clamp(-700.0, 710.0);
    let t = M::madd(xc, LOG2_E, SHIFT);
    let kf = t - SHIFT;
    let k = (t.to_bits() as i64).wrapping_sub(SHIFT.to_bits() as i64);
    let r = M::madd(-kf, LN2_LO, M::madd(-kf, LN2_HI, xc));
    let p = exp_taylor::<M>(r);
    p * f64::from_bits(((k + 1022) as u64) << 52) * 2.0
}

/// `(sin x, cos x)` for `|x| <= 1e6`, branch-free: `x = q pi/2 + r`, `|r| <= pi/4`, with
/// `pi/2` split in three (twice the Cody-Waite constants `DP1..DP3` of Cephes `sin.c`,
/// S. L. Moshier, Cephes Math Library 2.8, 2000; Go's `math/sin.go` has the same), and on
/// `r` the Cephes polynomials `r + r z S(z)` and `1 - z/2 + z^2 C(z)`, `z = r^2` (their
/// `sincof`, `coscof`); the quadrant `q mod 4` picks and negates by selects. The tests hold
/// both to 2e-16 absolute and 1e-15 relative (away from the zeros) against the
/// standard library on 10^6 random angles in `-10..10`.
#[inline(always)]
pub(crate) fn sin_cos(x: f64) -> (f64, f64) {
    sin_cos_in::<Plain>(x)
}

/// [`sin_cos`] with the multiply-adds of `M`.
#[inline(always)]
pub(crate) fn sin_cos_in<M: Madd>(x: f64) -> (f64, f64) {
    const SHIFT: f64 = 6_755_399_441_055_744.0; // 1.5 * 2^52
    const PIO2_1: f64 = 2.0 * 7.853_981_256_484_985_351_56e-1;
    const PIO2_2: f64 = 2.0 * 3.774_894_707_930_798_176_68e-8;
    const PIO2_3: f64 = 2.0 * 2.695_151_429_079_059_526_45e-15;
    const S: [f64; 6] = [
        1.589_623_015_765_465_680_60e-10,
        -2.505_074_776_285_780_728_66e-8,
        2.755_731_362_138_572_452_13e-6,
        -1.984_126_982_958_953_859_96e-4,
        8.333_333_333_322_118_588_78e-3,
        -1.666_666_666_666_663_072_95e-1,
    ];
    const C: [f64; 6] = [
        -1.135_853_652_138_768_173_00e-11,
        2.087_570_084_197_473_167_78e-9,
        -2.755_731_417_929_673_881_12e-7,
        2.480_158_728_885_170_453_48e-5,
        -1.388_888_888_887_305_641_16e-3,
        4.166_666_666_666_659_292_18e-2,
    ];
    let t = M::madd(x, std::f64::consts::FRAC_2_PI, SHIFT);
    let qf = t - SHIFT;
    let q = (t.to_bits() as i64).wrapping_sub(SHIFT.to_bits() as i64);
    let r = M::madd(-qf, PIO2_3, M::madd(-qf, PIO2_2, M::madd(-qf, PIO2_1, x)));
    let z = r * r;
    let horner = |k: &[f64; 6]| k[1..].iter().fold(k[0], |p, &c| M::madd(p, z, c));
    let (ps, pc) = (horner(&S), horner(&C));
    let s = M::madd(r * z, ps, r);
    let c = M::madd(z * z, pc, M::madd(-0.5, z, 1.0));
    let (s1, c1) = if q & 1 != 0 { (c, s) } else { (s, c) };
    let s1 = if q & 2 != 0 { -s1 } else { s1 };
    let c1 = if (q + 1) & 2 != 0 { -c1 } else { c1 };
    (s1, c1)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exp_matches_the_standard_library() {
        let mut worst: f64 = 0.0;
        for i in 0..=200_000 {
            let x = -40.0 + 80.0 * i as f64 / 200_000.0;
            let e = x.exp();
            worst = worst.max(((exp(x) - e) / e).abs());
        }
        assert!(worst < 1e-15, "{worst}");
        assert_eq!(exp(0.0), 1.0);
        assert!((exp(-700.0) / (-700f64).exp() - 1.0).abs() < 1e-14);
    }

    /// A xorshift64* stream of uniform numbers in `0..1` (Vigna 2016), for reproducible
    /// random inputs without a dependency.
    fn uniform(seed: u64) -> impl Iterator<Item = f64> {
        let mut s = seed;
        std::iter::from_fn(move || {
            s ^= s >> 12;
            s ^= s << 25;
            s ^= s >> 27;
            Some((s.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64)
        })
    }

    #[test]
    fn exp_upper_matches_the_standard_library_with_its_upper_limit() {
        let mut worst: f64 = 0.0;
        for u in uniform(7).take(1_000_000) {
            let x = -700.0 + 1409.78 * u;
            let e = x.exp();
            worst = worst.max(((exp_upper(x) - e) / e).abs());
            if x <= 700.0 {
                assert_eq!(exp_upper(x).to_bits(), exp(x).to_bits(), "{x}");
            }
        }
        eprintln!("exp_upper: max rel error {worst:e}");
        assert!(worst < 1e-15, "{worst}");
        // The top end: finite up to ln(f64::MAX), then infinite.
        assert!(exp_upper(709.78).is_finite());
        assert!((exp_upper(709.78) / 709.78f64.exp() - 1.0).abs() < 1e-15);
        assert_eq!(exp_upper(709.79), f64::INFINITY);
        assert_eq!(exp_upper(710.0), f64::INFINITY);
        assert_eq!(exp_upper(1e300), f64::INFINITY);
        assert_eq!(exp_upper(f64::INFINITY), f64::INFINITY);
        assert!(exp_upper(f64::NAN).is_nan());
    }

    #[test]
    fn gradations_with_exp_upper_equal_those_with_the_standard_exp() {
        // 1 + A e^x, both ways of rounding, over the whole line, the lower end included:
        // below -700 the same bits as with libm's `exp` (whose subnormals and zeros vanish
        // against 1 as e^-700 does), infinite where it is, and elsewhere the same value to
        // 1e-15 of the terms.
        let mut xs: Vec<f64> = uniform(3)
            .take(200_000)
            .map(|u| -1000.0 + 1720.0 * u)
            .collect();
        xs.extend([
            -745.2,
            -745.1,
            -720.0,
            -700.0,
            709.78,
            709.79,
            f64::INFINITY,
        ]);
        xs.push(f64::NEG_INFINITY);
        for a in [-1.0, -0.3, 0.1, 4.0, 16.0, -1e6] {
            for &x in &xs {
                let want = [a * x.exp() + 1.0, a.mul_add(x.exp(), 1.0)];
                let got = [
                    a * exp_upper(x) + 1.0,
                    a.mul_add(exp_upper_in::<Fused>(x), 1.0),
                ];
                for (g, w) in got.into_iter().zip(want) {
                    if x < -700.0 {
                        assert_eq!(g.to_bits(), w.to_bits(), "A {a}, x {x}");
                    } else if w.is_infinite() {
                        assert_eq!(g, w, "A {a}, x {x}");
                    } else {
                        let scale = a.abs() * x.exp() + 1.0;
                        assert!((g - w).abs() <= 1e-15 * scale, "A {a}, x {x}: {g} {w}");
                    }
                }
            }
        }
    }

    #[test]
    fn sin_cos_match_the_standard_library() {
        let (mut abs, mut rel): (f64, f64) = (0.0, 0.0);
        let mut check = |x: f64| {
            let (s, c) = sin_cos(x);
            let (s0, c0) = x.sin_cos();
            abs = abs.max((s - s0).abs()).max((c - c0).abs());
            // Relative error where the value is not near a zero of the function.
            if s0.abs() > 1e-3 {
                rel = rel.max(((s - s0) / s0).abs());
            }
            if c0.abs() > 1e-3 {
                rel = rel.max(((c - c0) / c0).abs());
            }
        };
        for u in uniform(11).take(1_000_000) {
            check(-10.0 + 20.0 * u);
        }
        // The angles the bulk path sees: 0..=pi/2 and 0..2pi, with their ends.
        for i in 0..=100_000 {
            check(i as f64 / 100_000.0 * FRAC_PI_2);
            check(i as f64 / 100_000.0 * std::f64::consts::TAU);
        }
        eprintln!("sin_cos: max abs error {abs:e}, max rel error {rel:e}");
        assert!(abs < 2.3e-16, "{abs}");
        assert!(rel < 1.2e-15, "{rel}");
        assert_eq!(sin_cos(0.0), (0.0, 1.0));
        // Near the zeros the error stays a fraction of the value (the three-part pi/2).
        for x in [FRAC_PI_2, std::f64::consts::PI, 1.5 * std::f64::consts::PI] {
            let (s, c) = sin_cos(x);
            let (s0, c0) = x.sin_cos();
            assert!((s - s0).abs() <= 3e-15 * s0.abs(), "{x}: {s:e} {s0:e}");
            assert!((c - c0).abs() <= 3e-15 * c0.abs(), "{x}: {c:e} {c0:e}");
        }
    }

    #[test]
    fn fused_forms_match_the_standard_library() {
        // The bulk path's AVX2 and AVX-512 forms (here each `mul_add` a libm `fma`, the
        // same bits): the bounds of the plain forms above.
        let (mut e, mut sc, mut at): (f64, f64, f64) = (0.0, 0.0, 0.0);
        for u in uniform(13).take(300_000) {
            let x = -700.0 + 1409.0 * u;
            e = e.max((exp_upper_in::<Fused>(x) / x.exp() - 1.0).abs());
            let y = -40.0 + 80.0 * u;
            e = e.max((exp_in::<Fused>(y) / y.exp() - 1.0).abs());
            let w = -10.0 + 20.0 * u;
            let (s, c) = sin_cos_in::<Fused>(w);
            let (s0, c0) = w.sin_cos();
            sc = sc.max((s - s0).abs()).max((c - c0).abs());
            let a = u * FRAC_PI_2;
            let (s, c) = a.sin_cos();
            at = at.max((atan_ratio_in::<Fused>(s, c) - s.atan2(c)).abs());
        }
        eprintln!("fused: exp {e:e}, sin_cos {sc:e}, atan {at:e}");
        assert!(e < 1e-15, "{e}");
        assert!(sc < 2.3e-16, "{sc}");
        assert!(at < 1e-15, "{at}");
        assert_eq!(exp_upper_in::<Fused>(710.0), f64::INFINITY);
        assert_eq!(sin_cos_in::<Fused>(0.0), (0.0, 1.0));
    }

    #[test]
    fn atan_matches_the_standard_library() {
        let mut worst: f64 = 0.0;
        for i in 0..=200_000 {
            let a = i as f64 / 200_000.0 * FRAC_PI_2;
            let (s, c) = a.sin_cos();
            worst = worst.max((atan_ratio(s, c) - s.atan2(c)).abs());
            let t = (i as f64 * 1e-3).powi(3);
            worst = worst.max((atan_ratio(t, 1.0) - t.atan()).abs());
        }
        assert!(worst < 1e-15, "{worst}");
        assert_eq!(atan_ratio(0.0, 1.0), 0.0);
        assert!((atan_ratio(1.0, 0.0) - FRAC_PI_2).abs() < 1e-16);
    }
}
