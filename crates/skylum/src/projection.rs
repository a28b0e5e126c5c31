//! Maps between an image plane and the sky: pure functions, both ways.
//!
//! The plane has coordinates `(x, y)` in `[-1, 1]^2`, `x` to the right and `y` up.
//!
//! - The three fisheye projections put the zenith at the centre and the horizon on the unit
//!   circle, with radius `r = sqrt(x^2 + y^2)` a function of the zenith angle `Z`:
//!   - [`Projection::Stereographic`] (the review's): `r = tan(Z / 2)` (the horizon at `Z = 90 deg`
//!     gives `tan 45 deg = 1`), conformal;
//!   - [`Projection::Equidistant`]: `r = Z / (pi / 2)`;
//!   - [`Projection::Equisolid`]: `r = sqrt(2) sin(Z / 2)`, equal-area.
//!
//!   (e.g. Kannala & Brandt, IEEE PAMI 28(8), 2006, table 1, with the focal length chosen so the
//!   horizon falls on the unit circle.)
//! - [`Projection::Equirectangular`] covers the whole sphere: `x` runs linearly with azimuth over
//!   the full turn, `y` linearly with zenith angle from `y = 1` (zenith) through `y = 0`
//!   (horizon) to `y = -1` (nadir).
//!
//! Which azimuth lies where is an [`Orientation`]: the review draws each sky with the sun on the
//! right horizon; a measured sky is shown north up and east left, as seen looking up
//! ([`Orientation::LOOKING_UP_NORTH_UP`]).

use std::f64::consts::{FRAC_PI_2, PI, SQRT_2, TAU};

/// A projection between the image plane and directions.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Projection {
    /// `r = tan(Z/2)`: the review's projection.
    Stereographic,
    /// `r = Z / (pi/2)`.
    Equidistant,
    /// `r = sqrt(2) sin(Z/2)`: equal-area.
    Equisolid,
    /// Azimuth along `x`, zenith angle along `y`, over the whole sphere.
    Equirectangular,
}

impl Projection {
    /// All projections, with their names.
    pub const ALL: [(Projection, &'static str); 4] = [
        (Projection::Stereographic, "stereographic"),
        (Projection::Equidistant, "equidistant"),
        (Projection::Equisolid, "equisolid"),
        (Projection::Equirectangular, "equirect"),
    ];

    /// The projection's name (`stereographic`, `equidistant`, `equisolid`, `equirect`).
    pub fn name(&self) -> &'static str {
        Self::ALL
            .iter()
            .find(|(p, _)| p == self)
            .map(|(_, n)| *n)
            .unwrap_or("?")
    }

    /// The projection of a name; `None` for an unknown name.
    pub fn from_name(name: &str) -> Option<Projection> {
        let n = name.to_ascii_lowercase();
        let n = if n == "equirectangular" {
            "equirect".to_string()
        } else {
            n
        };
        Self::ALL.iter().find(|(_, m)| *m == n).map(|(p, _)| *p)
    }

    /// Whether the projection is a fisheye disc (zenith at the centre, horizon at `r = 1`).
    pub fn is_disc(&self) -> bool {
        !matches!(self, Projection::Equirectangular)
    }

    /// Radius in the plane of zenith angle `z` (fisheye projections, `0 <= z <= pi/2`).
    fn radius(&self, z: f64) -> f64 {
        match self {
            Projection::Stereographic => (0.5 * z).tan(),
            Projection::Equidistant => z / FRAC_PI_2,
            Projection::Equisolid => SQRT_2 * (0.5 * z).sin(),
            Projection::Equirectangular => f64::NAN,
        }
    }

    /// Zenith angle of plane radius `r` (fisheye projections, `0 <= r <= 1`).
    fn zenith_of_radius(&self, r: f64) -> f64 {
        match self {
            Projection::Stereographic => 2.0 * r.atan(),
            Projection::Equidistant => r * FRAC_PI_2,
            Projection::Equisolid => 2.0 * (r / SQRT_2).min(1.0).asin(),
            Projection::Equirectangular => f64::NAN,
        }
    }

    /// The direction `(zenith, azimuth)` in radians seen at plane point `(x, y)`, or `None` where
    /// the plane shows no direction (outside the horizon circle of a fisheye, outside `[-1, 1]^2`).
    /// Fisheye zenith angles are `0..=pi/2`; equirectangular ones `0..=pi`.
    pub fn to_sphere(&self, x: f64, y: f64, o: &Orientation) -> Option<(f64, f64)> {
        if !(x.is_finite() && y.is_finite()) {
            return None;
        }
        match self {
            Projection::Equirectangular => {
                if !(-1.0..=1.0).contains(&x) || !(-1.0..=1.0).contains(&y) {
                    return None;
                }
                let z = (1.0 - y) * FRAC_PI_2;
                // x = -1 .. 1 spans one full turn centred on the azimuth at the centre.
                let psi = x * PI;
                Some((z, o.azimuth_of_plane_angle_equirect(psi)))
            }
            _ => {
                let r = (x * x + y * y).sqrt();
                if r > 1.0 {
                    return None;
                }
                let z = self.zenith_of_radius(r);
                let psi = if r == 0.0 { 0.0 } else { y.atan2(x) };
                Some((z, o.azimuth_of_plane_angle(psi)))
            }
        }
    }

    /// The plane point `(x, y)` of direction `(zenith, azimuth)` in radians, or `None` if the
    /// projection does not show it (below the horizon for a fisheye).
    pub fn to_plane(&self, zenith: f64, azimuth: f64, o: &Orientation) -> Option<(f64, f64)> {
        if !(azimuth.is_finite() && (0.0..=PI).contains(&zenith)) {
            return None;
        }
        match self {
            Projection::Equirectangular => {
                let psi = o.plane_angle_equirect(azimuth);
                Some((psi / PI, 1.0 - zenith / FRAC_PI_2))
            }
            _ => {
                if zenith > FRAC_PI_2 {
                    return None;
                }
                let r = self.radius(zenith);
                let psi = o.plane_angle(azimuth);
                Some((r * psi.cos(), r * psi.sin()))
            }
        }
    }
}

/// Which azimuth lies where in the plane.
///
/// For fisheyes, `azimuth_right` is the azimuth shown on the positive `x` axis (the right
/// horizon); with `counterclockwise` azimuth grows counter-clockwise in the image (the view
/// looking up at the sky: north up puts east on the left), otherwise clockwise (a map seen from
/// above). For the equirectangular projection `azimuth_right` is the azimuth at the image centre
/// and `counterclockwise` makes azimuth grow to the left.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Orientation {
    /// Azimuth (radians, clockwise from north) on the right horizon (fisheye) or at the centre
    /// (equirectangular).
    pub azimuth_right: f64,
    /// Whether azimuth grows counter-clockwise in the image (leftwards in equirectangular).
    pub counterclockwise: bool,
}

impl Orientation {
    /// Looking up, north at the top, east on the left: how a measured sky is shown.
    pub const LOOKING_UP_NORTH_UP: Orientation = Orientation {
        azimuth_right: 1.5 * PI,
        counterclockwise: true,
    };

    /// The review's layout: the sun on the right horizon, looking up.
    pub fn sun_right(sun_azimuth: f64) -> Orientation {
        Orientation {
            azimuth_right: sun_azimuth,
            counterclockwise: true,
        }
    }

    fn sign(&self) -> f64 {
        if self.counterclockwise {
            1.0
        } else {
            -1.0
        }
    }

    fn azimuth_of_plane_angle(&self, psi: f64) -> f64 {
        (self.azimuth_right + self.sign() * psi).rem_euclid(TAU)
    }

    fn plane_angle(&self, azimuth: f64) -> f64 {
        self.sign() * (azimuth - self.azimuth_right)
    }

    fn azimuth_of_plane_angle_equirect(&self, psi: f64) -> f64 {
        (self.azimuth_right - self.sign() * psi).rem_euclid(TAU)
    }

    fn plane_angle_equirect(&self, azimuth: f64) -> f64 {
        // In (-pi, pi]: the seam sits at the left/right edges.
        let d = (-(azimuth - self.azimuth_right) * self.sign()).rem_euclid(TAU);
        if d > PI {
            d - TAU
        } else {
            d
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn orientations() -> [Orientation; 3] {
        [
            Orientation::LOOKING_UP_NORTH_UP,
            Orientation::sun_right(0.7),
            Orientation {
                azimuth_right: 4.0,
                counterclockwise: false,
            },
        ]
    }

    #[test]
    fn plane_sphere_plane_round_trips() {
        for (p, _) in Projection::ALL {
            for o in orientations() {
                for i in 0..41 {
                    for j in 0..41 {
                        let (x, y) = (-1.0 + i as f64 * 0.05, -1.0 + j as f64 * 0.05);
                        let Some((z, a)) = p.to_sphere(x, y, &o) else {
                            continue;
                        };
                        let (x2, y2) = p.to_plane(z, a, &o).unwrap();
                        // Points on the equirectangular seam may come back on the other edge.
                        let dx =
                            if p == Projection::Equirectangular && (x.abs() - 1.0).abs() < 1e-12 {
                                (x.abs() - x2.abs()).abs()
                            } else {
                                (x - x2).abs()
                            };
                        assert!(
                            dx < 1e-9 && (y - y2).abs() < 1e-9,
                            "{p:?} {o:?} ({x}, {y}) -> ({x2}, {y2})"
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn sphere_plane_sphere_round_trips() {
        for (p, _) in Projection::ALL {
            for o in orientations() {
                for i in 0..=18 {
                    for k in 0..36 {
                        let z = i as f64 * 5f64.to_radians();
                        let a = k as f64 * 10f64.to_radians();
                        let (x, y) = p.to_plane(z, a, &o).unwrap();
                        let (z2, a2) = p.to_sphere(x, y, &o).unwrap();
                        assert!((z - z2).abs() < 1e-9, "{p:?} zenith {z} -> {z2}");
                        if z > 1e-6 {
                            let da = (a - a2).rem_euclid(TAU);
                            assert!(da.min(TAU - da) < 1e-9, "{p:?} azimuth {a} -> {a2}");
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn horizon_on_the_unit_circle_and_known_radii() {
        let o = Orientation::sun_right(0.0);
        for p in [
            Projection::Stereographic,
            Projection::Equidistant,
            Projection::Equisolid,
        ] {
            let (x, y) = p.to_plane(FRAC_PI_2, 0.3, &o).unwrap();
            assert!(((x * x + y * y).sqrt() - 1.0).abs() < 1e-15);
            assert!(p.to_plane(FRAC_PI_2 + 0.01, 0.0, &o).is_none());
            assert!(p.to_sphere(0.8, 0.8, &o).is_none());
        }
        let r = |p: Projection| p.to_plane(60f64.to_radians(), 0.0, &o).unwrap().0;
        assert!((r(Projection::Stereographic) - 30f64.to_radians().tan()).abs() < 1e-15);
        assert!((r(Projection::Equidistant) - 2.0 / 3.0).abs() < 1e-15);
        assert!((r(Projection::Equisolid) - SQRT_2 * 0.5).abs() < 1e-15);
    }

    #[test]
    fn orientation_conventions() {
        // Looking up, north up: north at the top, east on the left.
        let o = Orientation::LOOKING_UP_NORTH_UP;
        let p = Projection::Equidistant;
        let (x, y) = p.to_plane(FRAC_PI_2, 0.0, &o).unwrap();
        assert!(x.abs() < 1e-12 && (y - 1.0).abs() < 1e-12, "north up");
        let (x, y) = p.to_plane(FRAC_PI_2, FRAC_PI_2, &o).unwrap();
        assert!((x + 1.0).abs() < 1e-12 && y.abs() < 1e-12, "east left");
        // The review: the sun on the right horizon.
        let o = Orientation::sun_right(2.0);
        let (x, y) = p.to_plane(FRAC_PI_2, 2.0, &o).unwrap();
        assert!((x - 1.0).abs() < 1e-12 && y.abs() < 1e-12);
        // Equirectangular: the centre shows azimuth_right at the horizon; the top row is the zenith.
        let e = Projection::Equirectangular;
        let (z, a) = e.to_sphere(0.0, 0.0, &o).unwrap();
        assert!((z - FRAC_PI_2).abs() < 1e-15 && (a - 2.0).abs() < 1e-15);
        assert_eq!(e.to_sphere(0.3, 1.0, &o).unwrap().0, 0.0);
        assert!((e.to_sphere(0.3, -1.0, &o).unwrap().0 - PI).abs() < 1e-15);
    }

    #[test]
    fn names() {
        for (p, n) in Projection::ALL {
            assert_eq!(Projection::from_name(n), Some(p));
            assert_eq!(p.name(), n);
        }
        assert_eq!(
            Projection::from_name("Equirectangular"),
            Some(Projection::Equirectangular)
        );
        assert_eq!(Projection::from_name("mercator"), None);
    }
}
