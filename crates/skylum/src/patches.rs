//! Sky patches: the Tregenza (145) and Reinhart `MF:N` subdivisions of the sky, numbered and
//! oriented exactly as Radiance numbers them, with their solid angles and the mean of a sky
//! over each.
//!
//! ## Geometry (Radiance `reinhart.cal`, `reinsrc.cal`, `gendaymtx.c` `rh_init`)
//!
//! With `MF = N` (Tregenza is `MF = 1`), the row height is `alpha = 90 deg / (7 N + 0.5)`.
//! Rows `r = 0 .. 7N - 1` span the altitudes `[r alpha, (r + 1) alpha]` and hold
//! `N x (30, 30, 24, 24, 18, 12, 6)[r / N]` patches; the cap above `7 N alpha = 90 - alpha/2`
//! is one patch. MF:1 is Tregenza's 145 patches (rows of 12 deg, the cap from 84 deg), MF:4
//! has 2305. Patch `0` is the ground (every direction below the horizon), patches `1..` are
//! numbered row by row from the horizon up, and within a row with azimuth: patch `j` of a row of
//! `n` is centred on the azimuth `j 360/n deg` and spans half a width either side, so the first
//! patch of each row straddles north.
//!
//! **Azimuth.** Radiance's frame has x east, y north, z up, and `reinhart.cal` takes
//! `azi = atan2(Dx, Dy)`, which is degrees *from north toward east*: skylum's azimuth,
//! clockwise from north, is the same number, and skylum's unit vector
//! ([`SkyDirection::unit_vector`]) is Radiance's `(Dx, Dy, Dz)`. (`gensky` and `gendaylit`
//! print the sun's azimuth *west of south*; that is `skylum azimuth - 180 deg`, but no patch
//! file uses it.) So patch numbers here and in `reinhart.cal`/`reinsrc.cal` are the same, and a
//! skylum matrix drops into `rcontrib -f reinhart.cal -bn Nrbins -m sky_glow` pipelines.
//!
//! ## Solid angles, closed form
//!
//! A patch spanning altitudes `a0..a1` and an azimuth width `dphi` has
//! `Omega = dphi (sin a1 - sin a0)` (`gendaymtx` `rh_dom`); the cap `2 pi (1 - cos(alpha / 2))`;
//! the ground `2 pi`. The projected solid angle (the cosine-weighted integral that turns
//! radiance into horizontal irradiance) is `dphi (sin^2 a1 - sin^2 a0) / 2`, the cap's
//! `pi (1 - sin^2 a0) = pi sin^2(alpha / 2)` (`a0 = 90 deg - alpha / 2`), the ground's `pi`
//! (as seen from below).
//!
//! ## Means over patches
//!
//! A patch's value is the **mean** of the sky over it, `int_patch L d omega / Omega`, by
//! Gauss-Legendre quadrature in the zenith angle (weight `sin theta`) and the azimuth, at least
//! 2 x 2 nodes per patch and about [`PatchRule::DEFAULT_SPACING_DEG`] apart, with a rule
//! [`PatchRule::FINE`] times denser in each direction for the patches near the sun, where the
//! circumsolar peak has a cusp ([`PatchRule`]). `gendaymtx` samples each patch at its centre.

use crate::angles::SkyDirection;
use crate::error::{Error, Range};
use std::f64::consts::{FRAC_PI_2, PI, TAU};

/// Patches per row of the Tregenza subdivision, from the horizon up (without the cap).
pub const TREGENZA_ROWS: [usize; 7] = [30, 30, 24, 24, 18, 12, 6];

/// A sky subdivision: Tregenza (`MF:1`) or a Reinhart subdivision `MF:N`.
#[derive(Debug, Clone, PartialEq)]
pub struct SkyPatches {
    mf: u32,
    alpha: f64,
    /// For each row (the cap last): index of its first patch, patch count, altitude range.
    rows: Vec<Row>,
    patches: Vec<Patch>,
}

#[derive(Debug, Clone, Copy, PartialEq)]
struct Row {
    first: usize,
    count: usize,
    alt0: f64,
    alt1: f64,
}

/// One patch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Patch {
    /// Radiance's bin number: 0 the ground, `1..` the sky.
    pub index: usize,
    /// Lower and upper altitude, radians (the ground: `-pi/2..0`).
    pub altitude: (f64, f64),
    /// Azimuth of the centre, radians clockwise from north.
    pub azimuth: f64,
    /// Azimuth width, radians (`2 pi` for the cap and the ground).
    pub azimuth_width: f64,
    /// Solid angle, sr.
    pub solid_angle: f64,
    /// Projected solid angle `int |cos theta| d omega`, sr.
    pub projected_solid_angle: f64,
}

impl Patch {
    /// The centre as `gendaymtx` places it (`rh_init`): the middle altitude of the row (the
    /// zenith for the cap, the nadir for the ground) at the centre azimuth; as a unit vector,
    /// x east, y north, z up.
    pub fn centre_vector(&self) -> [f64; 3] {
        let alt = if self.index == 0 {
            -FRAC_PI_2
        } else if self.azimuth_width >= TAU {
            FRAC_PI_2
        } else {
            0.5 * (self.altitude.0 + self.altitude.1)
        };
        let (sa, ca) = alt.sin_cos();
        let (sz, cz) = self.azimuth.sin_cos();
        [ca * sz, ca * cz, sa]
    }
}

impl SkyPatches {
    /// Tregenza's 145 sky patches and the ground (Radiance `tregenza.cal`, = `MF:1`).
    pub fn tregenza() -> Self {
        Self::reinhart(1).expect("MF 1 is valid")
    }

    /// Reinhart's subdivision `MF:mf` (`mf` in `1..=64`): `144 mf^2 + 1` sky patches and the
    /// ground.
    ///
    /// ```
    /// use skylum::patches::SkyPatches;
    /// let p = SkyPatches::reinhart(4).unwrap();
    /// assert_eq!(p.len(), 2306); // 2305 sky patches + the ground, as gendaymtx -m 4
    /// let total: f64 = (1..p.len()).map(|i| p.patch(i).solid_angle).sum();
    /// assert!((total - 2.0 * std::f64::consts::PI).abs() < 1e-12);
    /// ```
    pub fn reinhart(mf: u32) -> Result<Self, Error> {
        if !(1..=64).contains(&mf) {
            return Err(Error::out_of_range(
                "reinhart MF",
                f64::from(mf),
                Range::closed(1.0, 64.0, ""),
            ));
        }
        let n = mf as usize;
        let alpha = FRAC_PI_2 / (7.0 * mf as f64 + 0.5);
        let mut rows = Vec::new();
        let mut patches = vec![Patch {
            index: 0,
            altitude: (-FRAC_PI_2, 0.0),
            azimuth: 0.0,
            azimuth_width: TAU,
            solid_angle: TAU,
            projected_solid_angle: PI,
        }];
        for r in 0..7 * n {
            let count = n * TREGENZA_ROWS[r / n];
            let (a0, a1) = (alpha * r as f64, alpha * (r + 1) as f64);
            let width = TAU / count as f64;
            rows.push(Row {
                first: patches.len(),
                count,
                alt0: a0,
                alt1: a1,
            });
            for j in 0..count {
                patches.push(Patch {
                    index: patches.len(),
                    altitude: (a0, a1),
                    azimuth: width * j as f64,
                    azimuth_width: width,
                    solid_angle: width * (a1.sin() - a0.sin()),
                    projected_solid_angle: 0.5 * width * (a1.sin().powi(2) - a0.sin().powi(2)),
                });
            }
        }
        let a0 = alpha * (7 * n) as f64;
        rows.push(Row {
            first: patches.len(),
            count: 1,
            alt0: a0,
            alt1: FRAC_PI_2,
        });
        patches.push(Patch {
            index: patches.len(),
            altitude: (a0, FRAC_PI_2),
            azimuth: 0.0,
            azimuth_width: TAU,
            solid_angle: TAU * (1.0 - (0.5 * alpha).cos()),
            projected_solid_angle: PI * (1.0 - a0.sin().powi(2)),
        });
        Ok(Self {
            mf,
            alpha,
            rows,
            patches,
        })
    }

    /// Reads `tregenza` or `reinhart:N` (also `MF:N`, Radiance's notation).
    pub fn parse(text: &str) -> Result<Self, Error> {
        let t = text.trim().to_ascii_lowercase();
        if t == "tregenza" {
            return Ok(Self::tregenza());
        }
        let bad = || Error::Invalid {
            parameter: "patches".into(),
            value: text.into(),
            expected: "tregenza, or reinhart:N with N in 1..=64 (MF:N; reinhart:4 has 2305 sky \
                       patches)"
                .into(),
        };
        let n = t
            .strip_prefix("reinhart:")
            .or_else(|| t.strip_prefix("mf:"))
            .ok_or_else(bad)?;
        let mf = n.parse::<u32>().map_err(|_| bad())?;
        Self::reinhart(mf).map_err(|_| bad())
    }

    /// `tregenza` or `reinhart:N`.
    pub fn name(&self) -> String {
        if self.mf == 1 {
            "tregenza".into()
        } else {
            format!("reinhart:{}", self.mf)
        }
    }

    /// The Reinhart subdivision factor (1 for Tregenza).
    pub fn mf(&self) -> u32 {
        self.mf
    }

    /// Row height `alpha`, radians.
    pub fn row_height(&self) -> f64 {
        self.alpha
    }

    /// Number of patches, the ground included (Radiance's `Nrbins`).
    #[allow(clippy::len_without_is_empty)]
    pub fn len(&self) -> usize {
        self.patches.len()
    }

    /// Patch `i` (`0` the ground).
    ///
    /// # Panics
    ///
    /// If `i >= self.len()`.
    pub fn patch(&self, i: usize) -> Patch {
        self.patches[i]
    }

    /// Every patch, the ground first.
    pub fn patches(&self) -> &[Patch] {
        &self.patches
    }

    /// The patch holding a direction (Radiance `reinhart.cal` `rbin`): `0` below the horizon.
    /// `v` is a unit vector, x east, y north, z up.
    ///
    /// ```
    /// use skylum::patches::SkyPatches;
    /// let t = SkyPatches::tregenza();
    /// assert_eq!(t.find([0.0, 1.0, 0.01]), 1);   // north at the horizon: patch 1
    /// assert_eq!(t.find([1.0, 0.0, 0.01]), 9);   // east: patch 1 + 30 / 4 = 9 (each 12 deg)
    /// assert_eq!(t.find([0.0, 0.0, 1.0]), 145);  // the zenith
    /// assert_eq!(t.find([0.0, 0.0, -1.0]), 0);   // the ground
    /// ```
    pub fn find(&self, v: [f64; 3]) -> usize {
        if v[2] < 0.0 {
            return 0;
        }
        let alt = v[2].clamp(-1.0, 1.0).asin();
        let r = ((alt / self.alpha).floor() as usize).min(self.rows.len() - 1);
        let row = self.rows[r];
        if row.count == 1 {
            return row.first;
        }
        let azi = v[0].atan2(v[1]).rem_euclid(TAU).to_degrees();
        let inc = 360.0 / row.count as f64;
        let j = if 359.9999 - 0.5 * inc - azi > 0.0 {
            ((azi + 0.5 * inc) / inc).floor() as usize
        } else {
            0
        };
        row.first + j.min(row.count - 1)
    }

    /// The patch holding a sky direction.
    pub fn find_direction(&self, d: &SkyDirection) -> usize {
        self.find(d.unit_vector())
    }
}

/// Gauss-Legendre nodes and weights on `[-1, 1]` for `n` points, by Newton's iteration on
/// `P_n` from Chebyshev starting values (Abramowitz & Stegun 25.4.29; e.g. Press et al.,
/// *Numerical Recipes*, 3rd ed., section 4.6).
pub fn gauss_legendre(n: usize) -> Vec<(f64, f64)> {
    let mut out = Vec::with_capacity(n);
    for i in 0..n {
        let mut x = (PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        let mut dp = 1.0;
        for _ in 0..100 {
            let (mut p0, mut p1) = (1.0, x);
            for k in 2..=n {
                let p2 = ((2 * k - 1) as f64 * x * p1 - (k - 1) as f64 * p0) / k as f64;
                p0 = p1;
                p1 = p2;
            }
            let p = if n == 0 { 1.0 } else { p1 };
            let pm1 = if n <= 1 { 1.0 } else { p0 };
            dp = n as f64 * (x * p - pm1) / (x * x - 1.0);
            let dx = p / dp;
            x -= dx;
            if dx.abs() < 1e-15 {
                break;
            }
        }
        out.push((x, 2.0 / ((1.0 - x * x) * dp * dp)));
    }
    out
}

/// Quadrature nodes over every sky patch (not the ground), in structure-of-arrays form for fast
/// loops: unit vectors, weights normalised so that each patch's weights sum to 1 (a patch
/// mean is `sum f w`), and for each node the index of its zenith-angle "ring" (nodes of a ring
/// share `cos theta`, so what depends only on it is computed once per ring).
#[derive(Debug, Clone, PartialEq)]
pub struct PatchNodes {
    /// x (east) of each node.
    pub x: Vec<f64>,
    /// y (north) of each node.
    pub y: Vec<f64>,
    /// z (up) = `cos theta` of each node.
    pub z: Vec<f64>,
    /// Weight of each node within its patch (each patch sums to 1).
    pub w: Vec<f64>,
    /// Ring of each node.
    pub ring: Vec<u32>,
    /// `cos theta` of each ring.
    pub ring_cos: Vec<f64>,
    /// Nodes of sky patch `i` (`1..`) are `start[i - 1]..start[i]`.
    pub start: Vec<usize>,
}

impl PatchNodes {
    /// The nodes of sky patch `i` (`1..len`).
    pub fn range(&self, i: usize) -> std::ops::Range<usize> {
        self.start[i - 1]..self.start[i]
    }

    /// The node directions (for bulk evaluation of any sky).
    pub fn directions(&self) -> Vec<SkyDirection> {
        (0..self.x.len())
            .map(|k| {
                let z = self.z[k].clamp(0.0, 1.0).acos();
                let a = self.x[k].atan2(self.y[k]);
                SkyDirection::new(z, a).expect("nodes lie in the upper hemisphere")
            })
            .collect()
    }
}

/// The quadrature for patch means: a coarse rule for every patch and a fine one for the
/// patches near the sun.
#[derive(Debug, Clone, PartialEq)]
pub struct PatchRule {
    /// Every sky patch, nodes about `spacing` apart (at least 2 x 2 per patch).
    pub coarse: PatchNodes,
    /// Every sky patch, [`PatchRule::FINE`] times denser in each direction.
    pub fine: PatchNodes,
    /// Centre unit vector of each patch (index 0 the ground).
    pub centres: Vec<[f64; 3]>,
    /// Cosine of the angular radius around each patch centre within which the sun makes the
    /// patch use the fine rule (the patch's half-diagonal plus two coarse node spacings).
    pub near_sun_cos: Vec<f64>,
}

impl PatchRule {
    /// Default node spacing of the coarse rule, degrees.
    pub const DEFAULT_SPACING_DEG: f64 = 3.0;
    /// Refinement factor of the fine rule in each direction.
    pub const FINE: usize = 4;

    /// The rule for `patches` with the default spacing.
    pub fn new(patches: &SkyPatches) -> Self {
        Self::with_spacing(patches, Self::DEFAULT_SPACING_DEG.to_radians())
    }

    /// The rule with coarse nodes about `spacing` (radians) apart.
    pub fn with_spacing(patches: &SkyPatches, spacing: f64) -> Self {
        let coarse = nodes(patches, spacing, 1);
        let fine = nodes(patches, spacing, Self::FINE);
        let centres: Vec<[f64; 3]> = patches.patches.iter().map(|p| p.centre_vector()).collect();
        let near_sun_cos = patches
            .patches
            .iter()
            .map(|p| {
                if p.index == 0 {
                    return 2.0;
                }
                let h = 0.5 * (p.altitude.1 - p.altitude.0);
                let half_w = if p.azimuth_width >= TAU {
                    h
                } else {
                    0.5 * p.azimuth_width * p.altitude.0.cos()
                };
                let r = (h * h + half_w * half_w).sqrt() + 2.0 * spacing;
                r.min(PI).cos()
            })
            .collect();
        Self {
            coarse,
            fine,
            centres,
            near_sun_cos,
        }
    }
}

fn nodes(patches: &SkyPatches, spacing: f64, factor: usize) -> PatchNodes {
    let mut out = PatchNodes {
        x: Vec::new(),
        y: Vec::new(),
        z: Vec::new(),
        w: Vec::new(),
        ring: Vec::new(),
        ring_cos: Vec::new(),
        start: Vec::new(),
    };
    for row in &patches.rows {
        // Zenith angles of the row: theta from (90 deg - alt1) to (90 deg - alt0).
        let (t0, t1) = (FRAC_PI_2 - row.alt1, FRAC_PI_2 - row.alt0);
        let cap = row.count == 1;
        let nt = factor * ((t1 - t0) / spacing).ceil().max(2.0) as usize;
        let gt = gauss_legendre(nt);
        let ring0 = out.ring_cos.len();
        let thetas: Vec<(f64, f64)> = gt
            .iter()
            .map(|&(x, w)| {
                let t = 0.5 * (t0 + t1) + 0.5 * (t1 - t0) * x;
                (t, 0.5 * (t1 - t0) * w * t.sin())
            })
            .collect();
        out.ring_cos.extend(thetas.iter().map(|(t, _)| t.cos()));
        let width = TAU / row.count as f64;
        let arc = width * (0.5 * (row.alt0 + row.alt1)).cos();
        let (nphi, phis): (usize, Vec<(f64, f64)>) = if cap {
            let m = factor * ((TAU * t1.sin() / spacing).ceil().max(4.0) as usize);
            (
                m,
                (0..m)
                    .map(|k| (TAU * k as f64 / m as f64, TAU / m as f64))
                    .collect(),
            )
        } else {
            let m = factor * ((arc / spacing).ceil().max(2.0) as usize);
            (
                m,
                gauss_legendre(m)
                    .into_iter()
                    .map(|(x, w)| (0.5 * width * x, 0.5 * width * w))
                    .collect(),
            )
        };
        debug_assert_eq!(phis.len(), nphi);
        for j in 0..row.count {
            let centre = width * j as f64;
            let first = out.w.len();
            let mut total = 0.0;
            for (k, &(t, wt)) in thetas.iter().enumerate() {
                let (st, ct) = t.sin_cos();
                for &(dp, wp) in &phis {
                    let a = centre + dp;
                    let (sa, ca) = a.sin_cos();
                    out.x.push(st * sa);
                    out.y.push(st * ca);
                    out.z.push(ct);
                    out.w.push(wt * wp);
                    out.ring.push((ring0 + k) as u32);
                    total += wt * wp;
                }
            }
            for w in &mut out.w[first..] {
                *w /= total;
            }
            out.start.push(out.w.len());
        }
    }
    // `start` holds the ends; make start[i-1]..start[i] the range of patch i.
    out.start.insert(0, 0);
    out
}

/// The mean over each sky patch of a function of the direction (unit vector, x east, y north,
/// z up), with the coarse rule everywhere; index 0 (the ground) is left at 0. For the sky of a
/// model prefer [`sky_means`], which refines near the sun and evaluates in bulk.
pub fn patch_means(
    patches: &SkyPatches,
    rule: &PatchRule,
    f: impl Fn([f64; 3]) -> f64,
) -> Vec<f64> {
    let n = &rule.coarse;
    let mut out = vec![0.0; patches.len()];
    for (i, o) in out.iter_mut().enumerate().skip(1) {
        *o = n
            .range(i)
            .map(|k| f([n.x[k], n.y[k], n.z[k]]) * n.w[k])
            .sum();
    }
    out
}

/// The mean luminance (cd/m^2; the relative luminance `L/Lz` for a relative-only sky) of a
/// model's sky over each sky patch; index 0 (the ground) is 0. The coarse rule everywhere,
/// the fine rule for the patches within [`PatchRule::near_sun_cos`] of the sun; the nodes
/// evaluated in bulk ([`crate::field::evaluate_directions`]).
///
/// ```
/// use skylum::{angles::Sun, models::Model, patches::{sky_means, PatchRule, SkyPatches}};
/// let p = SkyPatches::tregenza();
/// let sky = Model::parse("cie:type=16,Lz=3000")?.sky(Sun::from_degrees(40.0, 180.0)?)?;
/// let m = sky_means(&p, &PatchRule::new(&p), &sky);
/// // The traditional overcast sky is brightest at the zenith: Lz (1 + 2 cos theta) / 3.
/// assert!(m[145] > m[1] && (m[145] - 3000.0).abs() < 3000.0 * 0.01);
/// # Ok::<(), skylum::Error>(())
/// ```
#[allow(clippy::needless_range_loop)] // patch indices address several arrays
pub fn sky_means(patches: &SkyPatches, rule: &PatchRule, sky: &crate::models::Sky) -> Vec<f64> {
    use crate::field::{evaluate_directions, BulkSample};
    let pick = |b: &BulkSample| {
        if b.luminance.is_nan() {
            b.relative
        } else {
            b.luminance
        }
    };
    let dirs = rule.coarse.directions();
    let mut vals = vec![BulkSample::default(); dirs.len()];
    evaluate_directions(sky, &dirs, &mut vals);
    let n = &rule.coarse;
    let mut out = vec![0.0; patches.len()];
    for (i, o) in out.iter_mut().enumerate().skip(1) {
        *o = n.range(i).map(|k| pick(&vals[k]) * n.w[k]).sum();
    }
    let s = sky.sun().direction().unit_vector();
    let f = &rule.fine;
    for i in 1..patches.len() {
        let c = rule.centres[i];
        if c[0] * s[0] + c[1] * s[1] + c[2] * s[2] > rule.near_sun_cos[i] {
            let r = f.range(i);
            let d: Vec<SkyDirection> = r
                .clone()
                .map(|k| {
                    SkyDirection::new(f.z[k].clamp(0.0, 1.0).acos(), f.x[k].atan2(f.y[k]))
                        .expect("nodes lie in the upper hemisphere")
                })
                .collect();
            let mut v = vec![BulkSample::default(); d.len()];
            evaluate_directions(sky, &d, &mut v);
            out[i] = r.zip(&v).map(|(k, b)| pick(b) * f.w[k]).sum();
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_match_radiance() {
        for (mf, n) in [(1, 146), (2, 578), (4, 2306), (8, 9218)] {
            assert_eq!(SkyPatches::reinhart(mf).unwrap().len(), n, "MF {mf}");
        }
        assert!(SkyPatches::reinhart(0).is_err());
        assert_eq!(SkyPatches::parse("MF:4").unwrap().len(), 2306);
        assert_eq!(SkyPatches::parse("tregenza").unwrap().len(), 146);
        let e = SkyPatches::parse("reinhart:x").unwrap_err().to_string();
        assert!(e.contains("reinhart:N"), "{e}");
    }

    #[test]
    fn solid_angles_sum_to_two_pi_and_match_the_closed_forms() {
        for mf in [1, 2, 3, 4, 6] {
            let p = SkyPatches::reinhart(mf).unwrap();
            let sum: f64 = p.patches()[1..].iter().map(|q| q.solid_angle).sum();
            assert!((sum - TAU).abs() < 1e-12, "MF {mf}: {sum}");
            let proj: f64 = p.patches()[1..]
                .iter()
                .map(|q| q.projected_solid_angle)
                .sum();
            assert!((proj - PI).abs() < 1e-12, "MF {mf}: {proj}");
            // Each against an independent numerical integral of sin(theta) over the patch.
            let rule = PatchRule::new(&p);
            for q in &p.patches()[1..] {
                let (t0, t1) = (FRAC_PI_2 - q.altitude.1, FRAC_PI_2 - q.altitude.0);
                let steps = 2000;
                let h = (t1 - t0) / steps as f64;
                let num: f64 = (0..steps)
                    .map(|k| (t0 + (k as f64 + 0.5) * h).sin() * h)
                    .sum::<f64>()
                    * q.azimuth_width;
                assert!(
                    (num / q.solid_angle - 1.0).abs() < 1e-6,
                    "patch {}",
                    q.index
                );
                // Mean of cos(theta) over the patch = projected / solid angle.
                let m = patch_means(&p, &rule, |v| v[2])[q.index];
                assert!(
                    (m * q.solid_angle / q.projected_solid_angle - 1.0).abs() < 1e-6,
                    "patch {} {m}",
                    q.index
                );
            }
        }
    }

    #[test]
    fn numbering_follows_reinhart_cal() {
        // Independent transcription of reinhart.cal's rbin.
        fn rbin(mf: f64, alt_deg: f64, azi_deg: f64) -> usize {
            let alpha = 90.0 / (mf * 7.0 + 0.5);
            let tnaz = |r: usize| [30.0, 30.0, 24.0, 24.0, 18.0, 12.0, 6.0][r];
            let rnaz = |r: f64| {
                if r - (7.0 * mf - 0.5) > 0.0 {
                    1.0
                } else {
                    mf * tnaz(((r + 0.5) / mf).floor() as usize)
                }
            };
            let raccum = |r: f64| (0..r as usize).map(|k| rnaz(k as f64)).sum::<f64>();
            let row = (alt_deg / alpha).floor();
            let inc = 360.0 / rnaz(row);
            let azn = if 359.9999 - 0.5 * inc - azi_deg > 0.0 {
                ((azi_deg + 0.5 * inc) / inc).floor()
            } else {
                0.0
            };
            (raccum(row) + azn + 1.0) as usize
        }
        for mf in [1u32, 2, 4] {
            let p = SkyPatches::reinhart(mf).unwrap();
            for i in 0..4000 {
                let alt = (i as f64 * 0.618_033_988_7).fract() * 89.99;
                let azi = (i as f64 * 0.414_213_562_3).fract() * 360.0;
                let (a, z) = (alt.to_radians(), azi.to_radians());
                let v = [a.cos() * z.sin(), a.cos() * z.cos(), a.sin()];
                assert_eq!(
                    p.find(v),
                    rbin(f64::from(mf), alt, azi),
                    "MF {mf} {alt} {azi}"
                );
            }
            // Each centre lies in its own patch.
            for q in &p.patches()[1..] {
                assert_eq!(p.find(q.centre_vector()), q.index);
            }
        }
    }

    #[test]
    fn gauss_legendre_integrates_polynomials() {
        for n in 1..12 {
            let g = gauss_legendre(n);
            let sw: f64 = g.iter().map(|p| p.1).sum();
            assert!((sw - 2.0).abs() < 1e-13);
            let deg = 2 * n - 1;
            let v: f64 = g.iter().map(|(x, w)| w * x.powi(deg as i32 - 1)).sum();
            let exact = if (deg - 1) % 2 == 0 {
                2.0 / deg as f64
            } else {
                0.0
            };
            assert!((v - exact).abs() < 1e-13, "n {n}");
        }
    }

    #[test]
    fn overcast_patch_means_match_closed_form_integrals() {
        // Moon & Spencer (CIE type 16): L = Lz (1 + 2 sin a) / 3 in altitude a. Over a band
        // patch, int L d omega = Lz dphi / 3 [(sin a1 - sin a0) + (sin^2 a1 - sin^2 a0)].
        use crate::angles::Sun;
        use crate::models::Model;
        for spec in ["tregenza", "reinhart:2", "reinhart:4"] {
            let p = SkyPatches::parse(spec).unwrap();
            let rule = PatchRule::new(&p);
            let sky = Model::parse("cie:type=16,Lz=1000")
                .unwrap()
                .sky(Sun::from_degrees(35.0, 120.0).unwrap())
                .unwrap();
            let m = sky_means(&p, &rule, &sky);
            for q in &p.patches()[1..] {
                let (s0, s1) = (q.altitude.0.sin(), q.altitude.1.sin());
                let exact = 1000.0 * q.azimuth_width / 3.0 * ((s1 - s0) + (s1 * s1 - s0 * s0))
                    / q.solid_angle;
                assert!(
                    (m[q.index] / exact - 1.0).abs() < 1e-6,
                    "{spec} patch {}: {} vs {exact}",
                    q.index,
                    m[q.index]
                );
            }
        }
    }
}
