//! Pixel grids: the directions seen by the pixels of an image in a projection.
//!
//! A [`PixelGrid`] joins a [`Projection`], an [`Orientation`] and an image size; pixel `(i, j)`
//! (column `i` from the left, row `j` from the top) looks in the direction of its centre.
//! [`GridField`] is a sky evaluated on such a grid: what a sky map draws.

use crate::angles::SkyDirection;
use crate::diagnostics::{check_sample, DiagnosticLog};
use crate::models::Sky;
use crate::projection::{Orientation, Projection};
use crate::sample::SkySample;
use std::f64::consts::FRAC_PI_2;

/// The pixels of an image and the directions they show.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PixelGrid {
    /// The projection.
    pub projection: Projection,
    /// Which azimuth lies where.
    pub orientation: Orientation,
    /// Width in pixels.
    pub width: usize,
    /// Height in pixels.
    pub height: usize,
    /// For the equirectangular projection: show only the upper hemisphere (rows from the zenith
    /// down to the horizon) rather than the whole sphere.
    pub upper_only: bool,
}

impl PixelGrid {
    /// A sky map of the upper hemisphere: a square fisheye image of `size` pixels, or for the
    /// equirectangular projection a panorama `2 size` wide and `size / 2` high.
    pub fn sky_map(projection: Projection, orientation: Orientation, size: usize) -> Self {
        if projection.is_disc() {
            Self {
                projection,
                orientation,
                width: size,
                height: size,
                upper_only: true,
            }
        } else {
            Self {
                projection,
                orientation,
                width: 2 * size,
                height: (size / 2).max(1),
                upper_only: true,
            }
        }
    }

    /// The plane point of a (continuous) pixel position; pixel centres are at `i + 0.5`.
    pub fn plane_of_pixel(&self, px: f64, py: f64) -> (f64, f64) {
        let x = 2.0 * px / self.width as f64 - 1.0;
        let y = if self.projection.is_disc() || !self.upper_only {
            1.0 - 2.0 * py / self.height as f64
        } else {
            1.0 - py / self.height as f64
        };
        (x, y)
    }

    /// The (continuous) pixel position of a plane point.
    pub fn pixel_of_plane(&self, x: f64, y: f64) -> (f64, f64) {
        let px = (x + 1.0) * 0.5 * self.width as f64;
        let py = if self.projection.is_disc() || !self.upper_only {
            (1.0 - y) * 0.5 * self.height as f64
        } else {
            (1.0 - y) * self.height as f64
        };
        (px, py)
    }

    /// Zenith angle and azimuth (radians) of pixel `(i, j)`'s centre, or `None` if it shows no
    /// direction (outside a fisheye's horizon).
    pub fn angles(&self, i: usize, j: usize) -> Option<(f64, f64)> {
        let (x, y) = self.plane_of_pixel(i as f64 + 0.5, j as f64 + 0.5);
        self.projection.to_sphere(x, y, &self.orientation)
    }

    /// The sky direction of pixel `(i, j)`, or `None` outside the picture or below the horizon.
    pub fn direction(&self, i: usize, j: usize) -> Option<SkyDirection> {
        let (z, a) = self.angles(i, j)?;
        if z > FRAC_PI_2 {
            return None;
        }
        SkyDirection::new(z, a).ok()
    }

    /// The (continuous) pixel position where a direction appears.
    pub fn pixel_of(&self, zenith: f64, azimuth: f64) -> Option<(f64, f64)> {
        let (x, y) = self
            .projection
            .to_plane(zenith, azimuth, &self.orientation)?;
        Some(self.pixel_of_plane(x, y))
    }

    /// Evaluates `sky` along row `j` into `out` (length `width`): `None` where the pixel shows no
    /// sky direction. Findings about directions go into `log`.
    pub fn evaluate_row(
        &self,
        sky: &Sky,
        j: usize,
        out: &mut [Option<SkySample>],
        log: &mut DiagnosticLog,
    ) {
        let name = sky.name();
        for (i, o) in out.iter_mut().enumerate().take(self.width) {
            *o = self.direction(i, j).map(|d| {
                let s = sky.sample(&d);
                log.extend(check_sample(name, &d, &s));
                s
            });
        }
    }
}

/// A sky evaluated on a pixel grid, row by row from the top.
#[derive(Debug, Clone)]
pub struct GridField {
    /// The grid.
    pub grid: PixelGrid,
    /// `width x height` samples, `None` where a pixel shows no sky.
    pub samples: Vec<Option<SkySample>>,
    /// Findings about the sky and its directions.
    pub diagnostics: DiagnosticLog,
}

impl GridField {
    /// Evaluates `sky` on every pixel of `grid`, one row after another. (Callers with threads can
    /// run [`PixelGrid::evaluate_row`] for rows in parallel and assemble with [`GridField::from_rows`].)
    pub fn evaluate(sky: &Sky, grid: PixelGrid) -> Self {
        let rows = (0..grid.height).map(|j| {
            let mut row = vec![None; grid.width];
            let mut log = DiagnosticLog::new();
            grid.evaluate_row(sky, j, &mut row, &mut log);
            (row, log)
        });
        Self::from_rows(sky, grid, rows)
    }

    /// Assembles a field from rows evaluated by [`PixelGrid::evaluate_row`], in order.
    pub fn from_rows(
        sky: &Sky,
        grid: PixelGrid,
        rows: impl IntoIterator<Item = (Vec<Option<SkySample>>, DiagnosticLog)>,
    ) -> Self {
        let mut diagnostics = DiagnosticLog::new();
        diagnostics.extend(sky.diagnostics());
        let mut samples = Vec::with_capacity(grid.width * grid.height);
        for (row, log) in rows {
            samples.extend(row);
            diagnostics.merge(log);
        }
        Self {
            grid,
            samples,
            diagnostics,
        }
    }

    /// The sample at pixel `(i, j)`.
    pub fn at(&self, i: usize, j: usize) -> Option<&SkySample> {
        self.samples.get(j * self.grid.width + i)?.as_ref()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::angles::Sun;
    use crate::models::Model;

    #[test]
    fn pixel_round_trip_and_sun_position() {
        let sun = Sun::from_degrees(60.0, 135.0).unwrap();
        let g = PixelGrid::sky_map(
            Projection::Stereographic,
            Orientation::sun_right(sun.azimuth()),
            200,
        );
        let (px, py) = g.pixel_of(sun.zenith(), sun.azimuth()).unwrap();
        // Sun on the right of the centre row, at radius tan(30 deg) of the half-width.
        assert!((py - 100.0).abs() < 1e-9);
        assert!((px - (100.0 + 100.0 * 30f64.to_radians().tan())).abs() < 1e-9);
        let d = g.direction(px as usize, py as usize).unwrap();
        assert!(sun.gamma_to(&d).0 < 1f64.to_radians());
        assert!(g.direction(0, 0).is_none(), "corner outside the disc");
    }

    #[test]
    fn grid_field_matches_direct_samples() {
        let sky = Model::parse("preetham:T=3")
            .unwrap()
            .sky(Sun::from_degrees(40.0, 0.0).unwrap())
            .unwrap();
        let g = PixelGrid::sky_map(Projection::Equisolid, Orientation::LOOKING_UP_NORTH_UP, 32);
        let f = GridField::evaluate(&sky, g);
        assert_eq!(f.samples.len(), 32 * 32);
        let s = f.at(10, 12).unwrap();
        assert_eq!(*s, sky.sample(&g.direction(10, 12).unwrap()));
        let e = PixelGrid::sky_map(Projection::Equirectangular, Orientation::sun_right(0.0), 16);
        assert_eq!((e.width, e.height), (32, 8));
        let (z, _) = e.angles(0, 7).unwrap();
        assert!(z < FRAC_PI_2 && z > 80f64.to_radians());
    }
}
