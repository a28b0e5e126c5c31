//! The sun as a disc of its true angular size in a map: which pixels it covers and by how much
//! (supersampled), so that the map holds exactly the disc's energy.

use super::*;

pub(super) fn unit(z: f64, a: f64) -> [f64; 3] {
    let (sz, cz) = z.sin_cos();
    let (sa, ca) = a.sin_cos();
    [sz * sa, sz * ca, cz]
}

/// The pixels the disc touches above the horizon, with their coverage (fraction of subsamples
/// inside the disc and above the horizon).
pub fn sun_coverage(grid: &PixelGrid, disc: &SunDisc) -> Vec<(usize, usize, f64)> {
    let s: Sun = disc.sun();
    let sv = s.direction().unit_vector();
    let cos_r = disc.radius().cos();
    let (w, h) = (grid.width as i64, grid.height as i64);
    let wraps = grid.projection == Projection::Equirectangular;
    let Some((px, py)) = grid.pixel_of(s.zenith(), s.azimuth()) else {
        return Vec::new();
    };
    // The box: the disc's rim (and centre) in pixels, unwrapped round the seam.
    let mut lo = (0.0f64, py);
    let mut hi = (0.0f64, py);
    let (e1, e2) = frame(sv);
    for k in 0..64 {
        let t = k as f64 * TAU / 64.0;
        let (sr, cr) = disc.radius().sin_cos();
        let v: [f64; 3] =
            std::array::from_fn(|n| cr * sv[n] + sr * (t.cos() * e1[n] + t.sin() * e2[n]));
        let z = v[2].clamp(-1.0, 1.0).acos();
        let a = v[0].atan2(v[1]).rem_euclid(TAU);
        if let Some((qx, qy)) = grid.pixel_of(z, a) {
            let mut dx = qx - px;
            if wraps {
                dx = (dx + w as f64 / 2.0).rem_euclid(w as f64) - w as f64 / 2.0;
            }
            lo = (lo.0.min(dx), lo.1.min(qy));
            hi = (hi.0.max(dx), hi.1.max(qy));
        }
    }
    // A sun at (or within a radius of) the zenith: its rim circles the pole.
    let full_width = wraps && (hi.0 - lo.0 > w as f64 / 2.0 || s.zenith() <= disc.radius());
    let (c0, c1) = if full_width {
        (0, w - 1)
    } else {
        (
            (px + lo.0).floor() as i64 - 1,
            (px + hi.0).floor() as i64 + 1,
        )
    };
    let r0 = ((if full_width { 0.0 } else { lo.1 }).floor() as i64 - 1).max(0);
    let r1 = (hi.1.floor() as i64 + 1).min(h - 1);
    // Subsamples per pixel side: at least 16, and enough that the disc spans several.
    let pixel_angle = PI / grid.height as f64;
    let n = ((8.0 * pixel_angle / (2.0 * disc.radius())).ceil() as usize).clamp(16, 256);
    let mut out = Vec::new();
    for j in r0..=r1 {
        for ci in c0..=c1 {
            let i = if wraps {
                ci.rem_euclid(w)
            } else if (0..w).contains(&ci) {
                ci
            } else {
                continue;
            };
            let mut inside = 0usize;
            for a in 0..n {
                for b in 0..n {
                    let qx = i as f64 + (a as f64 + 0.5) / n as f64;
                    let qy = j as f64 + (b as f64 + 0.5) / n as f64;
                    let (x, y) = grid.plane_of_pixel(qx, qy);
                    if let Some((z, az)) = grid.projection.to_sphere(x, y, &grid.orientation) {
                        let v = unit(z, az);
                        // Only the part of the disc above the horizon is seen.
                        if z <= FRAC_PI_2 && v[0] * sv[0] + v[1] * sv[1] + v[2] * sv[2] >= cos_r {
                            inside += 1;
                        }
                    }
                }
            }
            if inside > 0 {
                out.push((i as usize, j as usize, inside as f64 / (n * n) as f64));
            }
        }
    }
    // Every column of a full-width box is visited once even if it wrapped.
    out.sort_by_key(|&(i, j, _)| (j, i));
    out.dedup_by_key(|&mut (i, j, _)| (i, j));
    out
}

/// An orthonormal pair perpendicular to `s`.
pub(super) fn frame(s: [f64; 3]) -> ([f64; 3], [f64; 3]) {
    let a = if s[2].abs() < 0.9 {
        [0.0, 0.0, 1.0]
    } else {
        [1.0, 0.0, 0.0]
    };
    let c = [
        a[1] * s[2] - a[2] * s[1],
        a[2] * s[0] - a[0] * s[2],
        a[0] * s[1] - a[1] * s[0],
    ];
    let n = (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]).sqrt();
    let e1 = [c[0] / n, c[1] / n, c[2] / n];
    let e2 = [
        s[1] * e1[2] - s[2] * e1[1],
        s[2] * e1[0] - s[0] * e1[2],
        s[0] * e1[1] - s[1] * e1[0],
    ];
    (e1, e2)
}

/// The fraction of the disc's solid angle above the horizon (1 unless the sun is within its
/// radius of the horizon): a 256 x 256 midpoint rule over the disc in polar coordinates about
/// its centre, weighted by `sin rho`.
pub fn visible_fraction(disc: &SunDisc) -> f64 {
    let r = disc.radius();
    let s = disc.sun();
    if s.zenith() + r <= FRAC_PI_2 {
        return 1.0;
    }
    let sv = s.direction().unit_vector();
    let (e1, e2) = frame(sv);
    let n = 256;
    let (mut seen, mut all) = (0.0, 0.0);
    for a in 0..n {
        let rho = (a as f64 + 0.5) * r / n as f64;
        let (sr, cr) = rho.sin_cos();
        for b in 0..n {
            let t = (b as f64 + 0.5) * TAU / n as f64;
            let vz = cr * sv[2] + sr * (t.cos() * e1[2] + t.sin() * e2[2]);
            all += sr;
            if vz >= 0.0 {
                seen += sr;
            }
        }
    }
    seen / all
}

/// The sun's pixels, sorted by (row, column), as `(i, j, keep, add, f_n)`: each touched pixel
/// becomes `(1 - f) sky + f_n L_sun` (`add = f_n L_sun`), where `f` is its coverage (`cov`, from
/// [`sun_coverage`] or [`equal_area_sun_coverage`]) and `f_n = f Omega_seen / sum(f Omega)` the
/// coverage normalised so that the pixels hold the energy of the disc's visible part exactly
/// (`Omega_seen` = solid angle times [`visible_fraction`], `Omega` the pixel's solid angle,
/// `solid(i, j)`). If no subsample hit the disc, the pixel of its centre (`centre`) takes it.
/// `l` is the disc's encoded value.
pub(super) fn sun_pixels(
    mut cov: Vec<(usize, usize, f64)>,
    centre: Option<(usize, usize)>,
    solid: impl Fn(usize, usize) -> f64,
    disc: &SunDisc,
    l: [f64; 3],
) -> Vec<(usize, usize, f64, [f64; 3], f64)> {
    if cov.is_empty() {
        if let Some((i, j)) = centre {
            cov.push((i, j, 1.0));
        }
    }
    cov.sort_by_key(|&(i, j, _)| (j, i));
    let weight: f64 = cov.iter().map(|&(i, j, f)| f * solid(i, j)).sum();
    if weight <= 0.0 {
        return Vec::new();
    }
    let seen = disc.solid_angle() * visible_fraction(disc);
    cov.into_iter()
        .map(|(i, j, f)| {
            let fnorm = f * seen / weight;
            (i, j, 1.0 - f.min(1.0), l.map(|c| fnorm * c), fnorm)
        })
        .collect()
}

/// The pixel of the disc's centre in a grid, if it has one.
pub(super) fn centre_pixel(grid: &PixelGrid, disc: &SunDisc) -> Option<(usize, usize)> {
    let s = disc.sun();
    grid.pixel_of(s.zenith(), s.azimuth()).map(|(px, py)| {
        let i = (px.floor().max(0.0) as usize).min(grid.width - 1);
        let j = (py.floor().max(0.0) as usize).min(grid.height - 1);
        (i, j)
    })
}
