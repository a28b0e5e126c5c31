//! Horizontal illuminance of a sky and a sun, and the solid angle of a pixel: what the ground
//! and the sun's energy in a map are made from.

use super::*;

/// The sky's horizontal illuminance (XYZ) in luminance (`absolute`) or relative units.
pub(super) fn sky_horizontal_illuminance(sky: &Sky, absolute: bool, white: [f64; 2]) -> [f64; 3] {
    let q = Quadrature::default();
    let az0 = sky.sun().azimuth();
    let mut e = [0.0; 3];
    for (k, v) in e.iter_mut().enumerate() {
        *v = q.cos_weighted(az0, |z, a| match SkyDirection::new(z, a) {
            Ok(d) => value_xyz(&BulkSample::from_sample(&sky.sample(&d)), absolute, white)[k],
            Err(_) => 0.0,
        });
    }
    e
}
/// Horizontal illuminance (XYZ, `Y` in lx, or relative units for a relative sky) from the sky, `int L cos Z d omega`
/// ([`Quadrature::cos_weighted`]), plus the sun's `L Omega cos theta_s` when it is drawn.
pub fn horizontal_illuminance_xyz(sky: &Sky, sun: Option<&SunDisc>, white: [f64; 2]) -> [f64; 3] {
    let absolute = sky.zenith().luminance.is_some();
    let e = sky_horizontal_illuminance(sky, absolute, white);
    let s = horizontal_illuminance_xyz_sun(sun);
    [e[0] + s[0], e[1] + s[1], e[2] + s[2]]
}

/// The sun's horizontal illuminance (XYZ), `L Omega cos theta_s`; zero without a sun.
pub fn horizontal_illuminance_xyz_sun(sun: Option<&SunDisc>) -> [f64; 3] {
    let Some(disc) = sun else {
        return [0.0; 3];
    };
    let c = disc.solid_angle() * disc.sun().zenith().cos();
    let xyz = disc.xyz();
    [xyz[0] * c, xyz[1] * c, xyz[2] * c]
}

/// Solid angle of pixel `(i, j)` of a grid, sr: exact for the equirectangular layout,
/// `(2 pi / W)(cos Z_top - cos Z_bottom)`; for fisheyes the cross product of the direction's
/// derivatives across the pixel (central differences), 0 outside the picture.
pub fn pixel_solid_angle(grid: &PixelGrid, i: usize, j: usize) -> f64 {
    if grid.projection == Projection::Equirectangular && !grid.upper_only {
        let h = grid.height as f64;
        let (z0, z1) = (j as f64 * PI / h, (j as f64 + 1.0) * PI / h);
        return TAU / grid.width as f64 * (z0.cos() - z1.cos());
    }
    let dir = |px: f64, py: f64| -> Option<[f64; 3]> {
        let (x, y) = grid.plane_of_pixel(px, py);
        let (z, a) = grid.projection.to_sphere(x, y, &grid.orientation)?;
        Some(unit(z, a))
    };
    let (cx, cy) = (i as f64 + 0.5, j as f64 + 0.5);
    match (
        dir(cx - 0.5, cy),
        dir(cx + 0.5, cy),
        dir(cx, cy - 0.5),
        dir(cx, cy + 0.5),
    ) {
        (Some(l), Some(r), Some(t), Some(b)) => {
            let u = [r[0] - l[0], r[1] - l[1], r[2] - l[2]];
            let v = [b[0] - t[0], b[1] - t[1], b[2] - t[2]];
            let c = [
                u[1] * v[2] - u[2] * v[1],
                u[2] * v[0] - u[0] * v[2],
                u[0] * v[1] - u[1] * v[0],
            ];
            (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]).sqrt()
        }
        _ => 0.0,
    }
}
