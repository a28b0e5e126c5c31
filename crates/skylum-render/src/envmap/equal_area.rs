//! The square equal-area octahedral layout of pbrt-v4's environment maps: Clarberg's mapping of
//! the whole sphere onto a square, as pbrt-v4 implements it (`EqualAreaSquareToSphere`,
//! `EqualAreaSphereToSquare` in `src/pbrt/util/math.cpp`; the `ImageInfiniteLight` of
//! `src/pbrt/lights.cpp` looks a direction up through the second and requires a square image).
//!
//! Source: P. Clarberg, "Fast Equal-Area Mapping of the (Hemi)Sphere using SIMD", Journal of
//! Graphics Tools 13(3), 2008, and M. Pharr, W. Jakob, G. Humphreys, *Physically Based
//! Rendering*, 4th ed. (2023), section 3.8.3 "Equal-area mapping". skylum evaluates the angle
//! exactly (`atan`) where pbrt-v4 uses a polynomial approximation of it, so that a direction
//! goes to the square and back to within rounding.
//!
//! Orientation (pbrt-v4's): image coordinates `(u, v)` in `[0, 1]^2` with `u` growing to the
//! right and `v` downwards (pixel `(i, j)` has its centre at `((i + 0.5) / N, (j + 0.5) / N)`,
//! row `j` from the top, as pbrt-v4's `imgtool makesky` fills it); the centre of the square is
//! `+z`, the four corners `-z`, the middle of the right edge `+x`, of the bottom edge `+y`; the
//! upper hemisphere is the inscribed diamond `|2u - 1| + |2v - 1| <= 1`. pbrt-v4's light space has
//! no "up" of its own; its `makesky` puts the zenith at `+z` and a sun of elevation `e` at
//! `(0, cos e, sin e)`. skylum writes the map in its own frame, `x` east, `y` north, `z` up, so
//! that with no transform on the light the zenith is pbrt-v4's `+z` and north its `+y` (the
//! azimuth of `makesky`'s sun).

use super::*;

/// The direction (unit vector: `x` east, `y` north, `z` up in skylum's frame) of the point
/// `(u, v)` of the square `[0, 1]^2` (pbrt-v4 `EqualAreaSquareToSphere`, after Clarberg 2008):
/// with `u' = 2u - 1`, `v' = 2v - 1`, `d = 1 - (|u'| + |v'|)` the signed distance from the
/// diamond's edge, `r = 1 - |d|`, `phi = ((|v'| - |u'|) / r + 1) pi / 4`,
///
/// `z = sign(d) (1 - r^2)`, `x = sign(u') cos(phi) r sqrt(2 - r^2)`,
/// `y = sign(v') sin(phi) r sqrt(2 - r^2)`.
///
/// ```
/// use skylum_render::envmap::equal_area_to_direction;
/// let up = equal_area_to_direction(0.5, 0.5);
/// assert!((up[2] - 1.0).abs() < 1e-15);
/// let east = equal_area_to_direction(1.0, 0.5); // the middle of the right edge: +x
/// assert!((east[0] - 1.0).abs() < 1e-15 && east[2].abs() < 1e-15);
/// ```
pub fn equal_area_to_direction(u: f64, v: f64) -> [f64; 3] {
    let (up, vp) = (2.0 * u - 1.0, 2.0 * v - 1.0);
    let (au, av) = (up.abs(), vp.abs());
    let signed = 1.0 - (au + av);
    let r = 1.0 - signed.abs();
    let phi = if r == 0.0 { 1.0 } else { (av - au) / r + 1.0 } * std::f64::consts::FRAC_PI_4;
    let z = (1.0 - r * r).copysign(signed);
    let (sp, cp) = phi.sin_cos();
    let s = r * (2.0 - r * r).max(0.0).sqrt();
    [cp.copysign(up) * s, sp.copysign(vp) * s, z]
}

/// The point `(u, v)` of the square `[0, 1]^2` of a direction `d` (a unit vector, skylum's
/// frame): the inverse of [`equal_area_to_direction`] (pbrt-v4 `EqualAreaSphereToSquare`, after
/// Clarberg 2008): `r = sqrt(1 - |z|)`, `phi = (2 / pi) atan(min(|x|, |y|) / max(|x|, |y|))`
/// (`1 - phi` when `|x| < |y|`), `v' = phi r`, `u' = r - v'`; in the lower hemisphere
/// `(u', v') -> (1 - v', 1 - u')`; then the signs of `x` and `y`, and `u = (u' + 1) / 2`,
/// `v = (v' + 1) / 2`.
///
/// ```
/// use skylum_render::envmap::{equal_area_to_direction, equal_area_from_direction};
/// let d = equal_area_to_direction(0.3, 0.8);
/// let [u, v] = equal_area_from_direction(d);
/// assert!((u - 0.3).abs() < 1e-14 && (v - 0.8).abs() < 1e-14);
/// ```
pub fn equal_area_from_direction(d: [f64; 3]) -> [f64; 2] {
    let (x, y, z) = (d[0].abs(), d[1].abs(), d[2].abs());
    let r = (1.0 - z).max(0.0).sqrt();
    let a = x.max(y);
    let b = if a == 0.0 { 0.0 } else { x.min(y) / a };
    let mut phi = b.atan() * std::f64::consts::FRAC_2_PI;
    if x < y {
        phi = 1.0 - phi;
    }
    let mut v = phi * r;
    let mut u = r - v;
    if d[2] < 0.0 {
        std::mem::swap(&mut u, &mut v);
        u = 1.0 - u;
        v = 1.0 - v;
    }
    u = u.copysign(d[0]);
    v = v.copysign(d[1]);
    [(u + 1.0) * 0.5, (v + 1.0) * 0.5]
}

/// The solid angle of every pixel of an `n x n` equal-area map, `4 pi / n^2` sr: the mapping's
/// Jacobian is constant. Within one octant of the upper hemisphere (`u', v' >= 0`), `z = 1 - r^2`
/// with `r = u' + v'` and `phi = ((v' - u') / r + 1) pi / 4`; the sphere's area element is
/// `dz dphi`, and `|d(z, phi) / d(u', v')| = |dz/dr| x (pi / 4) x |d(r, t) / d(u', v')|` with
/// `t = (v' - u') / r`, which is `2r x (pi / 4) x (2 / r) = pi`; the lower hemisphere is the same
/// by the fold. `[-1, 1]^2` has area 4, so `[0, 1]^2` carries `4 pi` per unit area.
pub fn equal_area_pixel_solid_angle(n: usize) -> f64 {
    4.0 * PI / (n as f64 * n as f64)
}

/// The direction of the centre of pixel `(i, j)` (row `j` from the top) of an `n x n`
/// equal-area map.
pub fn equal_area_pixel_direction(n: usize, i: usize, j: usize) -> [f64; 3] {
    let s = n as f64;
    equal_area_to_direction((i as f64 + 0.5) / s, (j as f64 + 0.5) / s)
}

/// Zenith angle and azimuth (clockwise from north, radians) of a unit vector of skylum's frame.
pub(super) fn angles_of(d: [f64; 3]) -> (f64, f64) {
    (
        d[2].clamp(-1.0, 1.0).acos(),
        d[0].atan2(d[1]).rem_euclid(TAU),
    )
}

/// The pixels of an `n x n` equal-area map the disc touches above the horizon, with their
/// coverage: the fraction of `m x m` subsamples of the pixel inside the disc and above the
/// horizon (as [`sun_coverage`] for the other layouts). The box searched is the disc's rim in
/// the square, which is continuous there: the rim lies in the upper hemisphere's diamond or, for
/// a sun within its radius of the horizon, across the diamond's edge, where the folded lower
/// hemisphere joins it without a seam.
pub fn equal_area_sun_coverage(n: usize, disc: &SunDisc) -> Vec<(usize, usize, f64)> {
    let sv = disc.sun().direction().unit_vector();
    let cos_r = disc.radius().cos();
    let (e1, e2) = frame(sv);
    let s = n as f64;
    let [cu, cv] = equal_area_from_direction(sv);
    let (mut lo, mut hi) = ([cu * s, cv * s], [cu * s, cv * s]);
    let (sr, cr) = disc.radius().sin_cos();
    for k in 0..64 {
        let t = k as f64 * TAU / 64.0;
        let v: [f64; 3] =
            std::array::from_fn(|c| cr * sv[c] + sr * (t.cos() * e1[c] + t.sin() * e2[c]));
        let [u, w] = equal_area_from_direction(v);
        lo = [lo[0].min(u * s), lo[1].min(w * s)];
        hi = [hi[0].max(u * s), hi[1].max(w * s)];
    }
    let clamp = |x: f64| (x.floor() as i64).clamp(0, n as i64 - 1) as usize;
    let (i0, i1) = (clamp(lo[0] - 1.0), clamp(hi[0] + 1.0));
    let (j0, j1) = (clamp(lo[1] - 1.0), clamp(hi[1] + 1.0));
    // Subsamples per pixel side: at least 16, and enough that the disc spans several.
    let pixel_angle = (4.0 * PI).sqrt() / s;
    let m = ((8.0 * pixel_angle / (2.0 * disc.radius())).ceil() as usize).clamp(16, 256);
    let mut out = Vec::new();
    for j in j0..=j1 {
        for i in i0..=i1 {
            let mut inside = 0usize;
            for a in 0..m {
                for b in 0..m {
                    let u = (i as f64 + (a as f64 + 0.5) / m as f64) / s;
                    let w = (j as f64 + (b as f64 + 0.5) / m as f64) / s;
                    let d = equal_area_to_direction(u, w);
                    if d[2] >= 0.0 && d[0] * sv[0] + d[1] * sv[1] + d[2] * sv[2] >= cos_r {
                        inside += 1;
                    }
                }
            }
            if inside > 0 {
                out.push((i, j, inside as f64 / (m * m) as f64));
            }
        }
    }
    out
}

/// The fraction of pixel `(i, j)` of an `n x n` equal-area map above the horizon (`z > 0`): 1 or
/// 0 for a pixel the horizon misses, else the fraction of 16 x 16 subsamples with `z > 0` (a
/// subsample on the horizon counting half). The horizon is the diamond `|u'| + |v'| = 1`, a
/// straight line in each quadrant (Clarberg 2008: `z > 0` exactly inside it); for even `n` it
/// runs through the centres of the pixels it cuts, along their diagonals, so each is cut in two
/// equal halves.
pub fn equal_area_sky_fraction(n: usize, i: usize, j: usize) -> f64 {
    let s = n as f64;
    let signed = |x: f64, y: f64| 1.0 - ((2.0 * x / s - 1.0).abs() + (2.0 * y / s - 1.0).abs());
    let (x0, y0) = (i as f64, j as f64);
    let corners = [
        signed(x0, y0),
        signed(x0 + 1.0, y0),
        signed(x0, y0 + 1.0),
        signed(x0 + 1.0, y0 + 1.0),
        signed(x0 + 0.5, y0 + 0.5),
    ];
    // The corners and the centre decide it unless the pixel holds a fold of |u'| + |v'| (an
    // axis crosses it), where the subsamples do.
    let axis =
        (2.0 * x0 + 2.0 - s) * (2.0 * x0 - s) < 0.0 || (2.0 * y0 + 2.0 - s) * (2.0 * y0 - s) < 0.0;
    if !axis && corners.iter().all(|&c| c > 0.0) {
        return 1.0;
    }
    if !axis && corners.iter().all(|&c| c < 0.0) {
        return 0.0;
    }
    let m = 16;
    let mut above = 0.0;
    for a in 0..m {
        for b in 0..m {
            let d = signed(
                x0 + (a as f64 + 0.5) / m as f64,
                y0 + (b as f64 + 0.5) / m as f64,
            );
            above += if d > 0.0 {
                1.0
            } else if d == 0.0 {
                0.5
            } else {
                0.0
            };
        }
    }
    above / (m * m) as f64
}
