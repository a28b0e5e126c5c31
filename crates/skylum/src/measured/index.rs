//! Nearest-direction lookups and exact nearest-sample (spherical Voronoi) cells.
//!
//! **Index.** [`DirectionIndex`] is a k-d tree (Bentley 1975) over the unit vectors of a set of
//! directions. On the unit sphere the angle between two directions grows with their chord
//! `|u - v|`, so the nearest unit vector in the Euclidean sense is the angularly nearest
//! direction, and "within an angle" is "within a chord". A query costs about `log n` node visits
//! instead of `n` angle evaluations: a 512 px map filled from 10 000 samples makes 2e5 queries
//! instead of 2e9 angle evaluations.
//!
//! **Cells.** The nearest-sample cell of a sample `p` among samples `q_j` is the spherical
//! Voronoi cell `{x : x . p >= x . q_j for every j}`: the intersection of the hemispheres
//! `x . (p - q_j) >= 0`, each bounded by the great circle that bisects `p` and `q_j`. It is a
//! convex spherical polygon, clipped at the horizon (`z >= 0`): the cells partition the upper
//! hemisphere, and the strip between the lowest samples and the horizon belongs to the nearest of
//! them. [`voronoi_solid_angles`] builds every cell by clipping the upper hemisphere (a polygon of
//! four quarter arcs of the horizon) with those bisectors, nearest first (Sutherland & Hodgman
//! 1974, with great-circle edges), until no farther sample can reach the cell: a sample at chord
//! `c` from `p` can cut the cell only if `c < 2 R`, with `R` the cell's largest chord from `p`.
//! Its area is the sum of the triangles `(p, v_k, v_k+1)` of the fan around `p`, each by
//! Van Oosterom & Strackee (IEEE Trans. Biomed. Eng. 30, 1983), `tan(Omega / 2) = p . (a x b) /
//! (1 + p . a + a . b + b . p)`. The cells add up to `2 pi` to rounding.

use crate::angles::SkyDirection;

type V3 = [f64; 3];

fn dot(a: &V3, b: &V3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn cross(a: &V3, b: &V3) -> V3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn dist2(a: &V3, b: &V3) -> f64 {
    (a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)
}

fn normalise(a: V3) -> V3 {
    let n = dot(&a, &a).sqrt();
    [a[0] / n, a[1] / n, a[2] / n]
}

/// A k-d tree over unit vectors (module documentation). Points keep the indices they were given.
#[derive(Debug, Clone)]
pub struct DirectionIndex {
    points: Vec<V3>,
    /// Point indices in tree order: the node of `lo..hi` is at `(lo + hi) / 2`.
    order: Vec<usize>,
    /// Split axis of each tree position.
    axis: Vec<u8>,
}

impl DirectionIndex {
    /// An index over the unit vectors `points` (each of length 1).
    pub fn new(points: Vec<[f64; 3]>) -> Self {
        let n = points.len();
        let mut idx = Self {
            order: (0..n).collect(),
            axis: vec![0; n],
            points,
        };
        idx.build(0, n);
        idx
    }

    /// An index over directions.
    pub fn of_directions(dirs: &[SkyDirection]) -> Self {
        Self::new(dirs.iter().map(|d| d.unit_vector()).collect())
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.points.len()
    }

    /// Whether the index is empty.
    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }

    /// The unit vector of point `i`.
    pub fn point(&self, i: usize) -> [f64; 3] {
        self.points[i]
    }

    fn build(&mut self, lo: usize, hi: usize) {
        if hi - lo <= 1 {
            return;
        }
        let mut mn = [f64::INFINITY; 3];
        let mut mx = [f64::NEG_INFINITY; 3];
        for &i in &self.order[lo..hi] {
            for k in 0..3 {
                mn[k] = mn[k].min(self.points[i][k]);
                mx[k] = mx[k].max(self.points[i][k]);
            }
        }
        let a = (0..3)
            .max_by(|&p, &q| (mx[p] - mn[p]).total_cmp(&(mx[q] - mn[q])))
            .unwrap_or(0);
        let mid = (lo + hi) / 2;
        let pts = &self.points;
        self.order[lo..hi]
            .select_nth_unstable_by(mid - lo, |&p, &q| pts[p][a].total_cmp(&pts[q][a]));
        self.axis[mid] = a as u8;
        self.build(lo, mid);
        self.build(mid + 1, hi);
    }

    /// The point nearest `q` (a unit vector), or `None` for an empty index. Of equally near
    /// points, the one of the lowest index.
    pub fn nearest(&self, q: &[f64; 3]) -> Option<usize> {
        let mut best = (f64::INFINITY, usize::MAX);
        self.nearest_in(q, 0, self.points.len(), &mut best);
        (best.1 != usize::MAX).then_some(best.1)
    }

    fn nearest_in(&self, q: &V3, lo: usize, hi: usize, best: &mut (f64, usize)) {
        if lo >= hi {
            return;
        }
        let mid = (lo + hi) / 2;
        let i = self.order[mid];
        let p = &self.points[i];
        let d2 = dist2(p, q);
        if d2 < best.0 || (d2 == best.0 && i < best.1) {
            *best = (d2, i);
        }
        let a = self.axis[mid] as usize;
        let diff = q[a] - p[a];
        let (first, second) = if diff < 0.0 {
            ((lo, mid), (mid + 1, hi))
        } else {
            ((mid + 1, hi), (lo, mid))
        };
        self.nearest_in(q, first.0, first.1, best);
        if diff * diff <= best.0 {
            self.nearest_in(q, second.0, second.1, best);
        }
    }

    /// Every point within chord `r` of `q` (inclusive), in no particular order.
    pub fn within_chord(&self, q: &[f64; 3], r: f64) -> Vec<usize> {
        let mut out = Vec::new();
        self.within_in(q, r * r, 0, self.points.len(), &mut out);
        out
    }

    fn within_in(&self, q: &V3, r2: f64, lo: usize, hi: usize, out: &mut Vec<usize>) {
        if lo >= hi {
            return;
        }
        let mid = (lo + hi) / 2;
        let i = self.order[mid];
        let p = &self.points[i];
        if dist2(p, q) <= r2 {
            out.push(i);
        }
        let a = self.axis[mid] as usize;
        let diff = q[a] - p[a];
        if diff < 0.0 || diff * diff <= r2 {
            self.within_in(q, r2, lo, mid, out);
        }
        if diff >= 0.0 || diff * diff <= r2 {
            self.within_in(q, r2, mid + 1, hi, out);
        }
    }
}

/// Clips the convex spherical polygon `poly` (vertices counter-clockwise seen from outside, edges
/// minor great-circle arcs) to the hemisphere `n . x >= 0`. The new edge along the circle
/// `n . x = 0` gets its midpoint when it spans more than 90 deg, so that every edge stays a minor
/// arc (the first clip of the hemisphere can leave two antipodal vertices).
fn clip(poly: &[V3], n: &V3) -> Vec<V3> {
    let m = poly.len();
    let d: Vec<f64> = poly.iter().map(|v| dot(n, v)).collect();
    let Some(start) = (0..m).find(|&k| d[k] >= 0.0) else {
        return Vec::new();
    };
    if d.iter().all(|&v| v >= 0.0) {
        return poly.to_vec();
    }
    let mut out = Vec::with_capacity(m + 2);
    let mut exit: Option<V3> = None;
    for step in 0..m {
        let k = (start + step) % m;
        let k2 = (k + 1) % m;
        let (a, b, da, db) = (&poly[k], &poly[k2], d[k], d[k2]);
        if da >= 0.0 {
            push_distinct(&mut out, *a);
        }
        if (da >= 0.0) != (db >= 0.0) {
            // The point of the arc a-b on the great circle n . x = 0: (b da - a db) / (da - db)
            // is a positive combination of a and b (da and db have opposite signs), so it lies
            // on the minor arc.
            let s = 1.0 / (da - db);
            let x = normalise([
                (b[0] * da - a[0] * db) * s,
                (b[1] * da - a[1] * db) * s,
                (b[2] * da - a[2] * db) * s,
            ]);
            if da >= 0.0 {
                push_distinct(&mut out, x);
                exit = Some(x);
            } else {
                if let Some(e) = exit.take() {
                    if dot(&e, &x) < 0.0 {
                        // Travelling from e along the circle with the kept side on the left
                        // goes along n x e.
                        let t = cross(n, &e);
                        let sum = [e[0] + x[0], e[1] + x[1], e[2] + x[2]];
                        let mid = if dot(&sum, &sum) > 1e-20 {
                            let mid = normalise(sum);
                            if dot(&mid, &t) < 0.0 {
                                [-mid[0], -mid[1], -mid[2]]
                            } else {
                                mid
                            }
                        } else {
                            normalise(t)
                        };
                        push_distinct(&mut out, mid);
                    }
                }
                push_distinct(&mut out, x);
            }
        }
    }
    if out.len() > 1 && dist2(&out[0], &out[out.len() - 1]) < 1e-28 {
        out.pop();
    }
    out
}

/// Appends `v` unless it repeats the last vertex (a vertex on the clipping circle).
fn push_distinct(out: &mut Vec<V3>, v: V3) {
    if out.last().is_none_or(|l| dist2(l, &v) >= 1e-28) {
        out.push(v);
    }
}

/// Solid angle of a convex spherical polygon as the fan of triangles around `p` inside it.
fn fan_area(p: &V3, poly: &[V3]) -> f64 {
    let m = poly.len();
    let mut total = 0.0;
    for k in 0..m {
        let a = &poly[k];
        let b = &poly[(k + 1) % m];
        let num = dot(p, &cross(a, b));
        let den = 1.0 + dot(p, a) + dot(a, b) + dot(b, p);
        total += 2.0 * num.atan2(den);
    }
    total
}

/// The exact nearest-sample cell of every usable direction (module documentation), clipped at
/// the horizon; 0 for unusable ones. The cells add up to `2 pi` when any direction is usable.
pub fn voronoi_solid_angles(dirs: &[SkyDirection], usable: &[bool]) -> Vec<f64> {
    let mut out = vec![0.0; dirs.len()];
    let cand: Vec<usize> = (0..dirs.len()).filter(|&i| usable[i]).collect();
    if cand.is_empty() {
        return out;
    }
    let pts: Vec<V3> = cand.iter().map(|&i| dirs[i].unit_vector()).collect();
    let index = DirectionIndex::new(pts.clone());
    // A first search radius of a few typical spacings (a cell of 2 pi / n has a chord of about
    // sqrt(2 pi / n) across).
    let r0 = (3.0 * (std::f64::consts::TAU / pts.len() as f64).sqrt()).min(2.0);
    let horizon: Vec<V3> = vec![
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [-1.0, 0.0, 0.0],
        [0.0, -1.0, 0.0],
    ];
    for (c, &i) in cand.iter().enumerate() {
        let p = pts[c];
        let mut poly = horizon.clone();
        let mut done = vec![false; pts.len()];
        done[c] = true;
        let mut r = r0;
        loop {
            let mut near: Vec<(f64, usize)> = index
                .within_chord(&p, r)
                .into_iter()
                .filter(|&j| !done[j])
                .map(|j| (dist2(&p, &pts[j]), j))
                .collect();
            near.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
            for (_, j) in near {
                done[j] = true;
                let q = &pts[j];
                let n = [p[0] - q[0], p[1] - q[1], p[2] - q[2]];
                poly = clip(&poly, &n);
                if poly.len() < 3 {
                    break;
                }
            }
            if poly.len() < 3 {
                break;
            }
            let reach = poly.iter().map(|v| dist2(&p, v)).fold(0.0, f64::max).sqrt();
            if 2.0 * reach <= r || r >= 2.0 {
                break;
            }
            r = (2.0 * reach).min(2.0);
        }
        out[i] = if poly.len() < 3 {
            0.0
        } else {
            fan_area(&p, &poly).max(0.0)
        };
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::{PI, TAU};

    fn dir(z: f64, a: f64) -> SkyDirection {
        SkyDirection::from_degrees(z, a).unwrap()
    }

    #[test]
    fn nearest_matches_a_plain_search() {
        // A seeded scatter (a Weyl sequence) of 500 directions and 2000 queries.
        let mut dirs = Vec::new();
        for k in 0..500 {
            let u = (k as f64 * 0.618_033_988_75).fract();
            let v = (k as f64 * 0.414_213_562_37).fract();
            dirs.push(dir(u.acos().to_degrees(), 360.0 * v));
        }
        let idx = DirectionIndex::of_directions(&dirs);
        for k in 0..2000 {
            let u = (k as f64 * 0.732_050_807_57 + 0.1).fract();
            let v = (k as f64 * 0.236_067_977_5 + 0.3).fract();
            let q = dir(u.acos().to_degrees(), 360.0 * v).unit_vector();
            let plain = (0..dirs.len())
                .min_by(|&a, &b| {
                    dist2(&dirs[a].unit_vector(), &q)
                        .total_cmp(&dist2(&dirs[b].unit_vector(), &q))
                        .then(a.cmp(&b))
                })
                .unwrap();
            assert_eq!(idx.nearest(&q), Some(plain));
            let mut w = idx.within_chord(&q, 0.3);
            w.sort();
            let mut p: Vec<usize> = (0..dirs.len())
                .filter(|&j| dist2(&dirs[j].unit_vector(), &q) <= 0.09)
                .collect();
            p.sort();
            assert_eq!(w, p);
        }
        assert_eq!(
            DirectionIndex::new(Vec::new()).nearest(&[0.0, 0.0, 1.0]),
            None
        );
    }

    #[test]
    fn cells_in_closed_form() {
        // One sample: the whole hemisphere.
        let w = voronoi_solid_angles(&[dir(30.0, 10.0)], &[true]);
        assert!((w[0] - TAU).abs() < 1e-12, "{w:?}");
        // The zenith and a horizon point: the bisector is the great circle z = y; the zenith's
        // cell is a quarter sphere (pi) plus a 45 deg lune (pi / 2).
        let w = voronoi_solid_angles(&[dir(0.0, 0.0), dir(90.0, 0.0)], &[true, true]);
        assert!((w[0] - 1.5 * PI).abs() < 1e-12, "{w:?}");
        assert!((w[1] - 0.5 * PI).abs() < 1e-12, "{w:?}");
        // The zenith and n equally spaced samples on a ring at zenith angle Z: for large n the
        // zenith's cell tends to the cap bounded at Z / 2, of area 2 pi (1 - cos(Z / 2)); for
        // n = 720 the polygon is within 1e-4 of it.
        let z: f64 = 20.0;
        let mut d = vec![dir(0.0, 0.0)];
        for k in 0..720 {
            d.push(dir(z, k as f64 * 0.5));
        }
        let w = voronoi_solid_angles(&d, &vec![true; d.len()]);
        let cap = TAU * (1.0 - (z / 2.0).to_radians().cos());
        assert!((w[0] / cap - 1.0).abs() < 1e-4, "{} vs {cap}", w[0]);
        let total: f64 = w.iter().sum();
        assert!((total - TAU).abs() < 1e-9, "{total}");
        // Symmetry: the ring samples all get the same share.
        assert!(w[1..].iter().all(|v| (v - w[1]).abs() < 1e-9));
    }

    #[test]
    fn a_regular_polygon_cell_in_closed_form() {
        // The zenith and 4 samples at zenith angle 60 deg, azimuths 0, 90, 180, 270: the zenith's
        // cell is the spherical square bounded by the four bisecting great circles, its vertices
        // at azimuths 45 + 90 k equidistant from the zenith and two ring samples: v = (x, x, z)
        // with z = x sin 60 + z cos 60, i.e. (x, z) along (1 - cos 60, sin 60). Its area by
        // Girard's theorem (sum of interior angles minus (n - 2) pi), with the interior angle of
        // a regular n-gon of circumradius r from Napier's rule, tan(alpha / 2) = 1 / (tan(pi / n)
        // cos r): independent of the fan formula.
        let d = vec![
            dir(0.0, 0.0),
            dir(60.0, 0.0),
            dir(60.0, 90.0),
            dir(60.0, 180.0),
            dir(60.0, 270.0),
        ];
        let w = voronoi_solid_angles(&d, &[true; 5]);
        let (s60, c60) = (60f64.to_radians().sin(), 60f64.to_radians().cos());
        let v = normalise([1.0 - c60, 1.0 - c60, s60]);
        let r = v[2].acos();
        let n = 4.0;
        let alpha = 2.0 * (1.0 / ((PI / n).tan() * r.cos())).atan();
        let girard = n * alpha - (n - 2.0) * PI;
        assert!((w[0] - girard).abs() < 1e-12, "{} vs {girard}", w[0]);
        let total: f64 = w.iter().sum();
        assert!((total - TAU).abs() < 1e-12);
        for k in 2..5 {
            assert!((w[k] - w[1]).abs() < 1e-12);
        }
    }
}
