//! The one search over a model's declared fit space ([`FitSpace`], in the model's own file):
//! [`fit_model`].
//!
//! The space's shape chooses the method:
//!
//! - **one continuous parameter**, the model's own level (Preetham's `T`): [`fit_family`], a
//!   coarse scan and golden section in the bracket of each local minimum (module documentation
//!   of [`crate::fit`]);
//! - **one discrete parameter** (the CIE types, [`FitScan::Levels`]): every level scored, the
//!   runner-up the second-best level;
//! - **up to two continuous parameters, with at most one discrete one** (Hosek-Wilkie's `T` and
//!   `albedo`; Perez's clearness bin and `Delta`): a coarse grid scan of the continuous
//!   parameters at every level, on an evenly strided subset of at most [`SCAN_DIRECTIONS`]
//!   directions; then each of the best local minima of the grid (up to [`REFINED_MINIMA`] per
//!   level) refined on every direction: one parameter by golden section (Kiefer 1953) in the
//!   bracket of the node's neighbours, two by Nelder-Mead (Nelder & Mead 1965, with the standard
//!   coefficients 1, 2, 1/2, 1/2 and the ordering rules of Lagarias et al. 1998, *SIAM J. Optim.*
//!   9(1)), started from the node with a simplex of one scan step along each axis, its vertices
//!   kept inside the searched ranges by projection. Parameters are searched in coordinates
//!   scaled to `0..1` over their ranges (in `log10` for a logarithmic scan), so that one
//!   tolerance and one simplex fit both. Deterministic: no random starts.
//!
//! The search is that of the grid first because the error surfaces have several minima (the
//! Perez coefficients jump between bins; Hosek-Wilkie's `T` trades off against `albedo`) and a
//! local method alone would stop at whichever is nearest its start.
//!
//! **Level.** With [`FitLevel::Solved`] the absolute luminance is free: the shape is fitted by
//! the relative error (its scale `k`, the least-squares optimum in `ln L`, is the zenith
//! luminance, written into the spec as the level's key), so the absolute and relative errors
//! coincide; with the zenith error the level is the target's zenith luminance. With
//! [`FitLevel::Own`] each error is the model's own.
//!
//! **Result.** Values are printed to 4 decimals (4 significant digits on a logarithmic scan)
//! and scored at the printed value. The runner-up is the best of another level where there are
//! levels, else the best refined minimum more than 0.01 of a range away from the best. When
//! invalid skies are not searched ([`Search::allow_invalid`]), the best grid node of an invalid
//! sky is refined too and reported in [`Fit::invalid_better`] when it would fit better.

use super::{
    check_measure, fit_family, invalidity, score, Candidate, Family, Fit, Measure, Score, Search,
    Target, SCAN_DIRECTIONS,
};
use crate::error::Error;
use crate::models::{FitLevel, FitScan, FitSearch, FitSpace, Model, ZenithLevel};

/// Local minima of the grid refined per level at most (the best by the coarse error).
pub const REFINED_MINIMA: usize = 3;

/// Nelder-Mead evaluations per refinement at most.
pub const NELDER_MEAD_EVALUATIONS: usize = 400;

/// The best parameters of the model `base` (its other parameters held) for `target`, searched
/// over the model's declared [`FitSpace`] (module documentation: the method follows the
/// space's shape). The physical sky's space is searched by [`crate::fit::physical::AodSearch`]
/// (one measure here; use the search itself to share solves between measures).
///
/// ```
/// use skylum::angles::Sun;
/// use skylum::fit::{fit_model, Measure, Search, Target};
/// use skylum::models::Model;
/// let sun = Sun::from_degrees(40.0, 0.0)?;
/// let sky = Model::parse("perez:epsilon=3,delta=0.2")?.sky(sun)?;
/// let target = Target::from_sky("perez", &sky, 20);
/// let base = Model::fit_base("perez")?;
/// let f = fit_model(&target, &base, Measure::Relative, &Search::default())?;
/// // Bin 6 (2.8 <= epsilon < 4.5), named by its lower bound; relative target: no Dv.
/// assert_eq!(f.best.model.spec(), "perez:epsilon=2.8,delta=0.2");
/// assert!(f.best.score.error < 1e-6);
/// # Ok::<(), skylum::Error>(())
/// ```
pub fn fit_model(
    target: &Target,
    base: &Model,
    measure: Measure,
    search: &Search<'_>,
) -> Result<Fit, Error> {
    let space = base.info().fit.ok_or_else(|| Error::Invalid {
        parameter: "fit model".into(),
        value: base.name().into(),
        expected: format!(
            "a model fit can vary ({})",
            crate::models::fittable_names().join(", ")
        ),
    })?;
    check_measure(target, measure)?;
    if space.search == FitSearch::Atmosphere {
        return super::physical::AodSearch::for_model(target, base)?.fit(measure, search);
    }
    if space.default_free != space.params.len() {
        return Err(Error::Invalid {
            parameter: format!("{} fit space", base.name()),
            value: format!(
                "{} of {} parameters free",
                space.default_free,
                space.params.len()
            ),
            expected: "every parameter of a scanned space free".into(),
        });
    }
    let levels = space.params.iter().filter(|p| p.scan.is_levels()).count();
    let continuous = space.params.len() - levels;
    match (levels, continuous) {
        (0, 1) if space.level == FitLevel::Own => match space.params[0].scan {
            FitScan::Step { step, log: false } => {
                let p = &space.params[0];
                let model = |v: f64| base.fitted(&[v], None);
                fit_family(
                    target,
                    &Family {
                        parameter: p.key,
                        range: (p.min, p.max),
                        scan_step: step,
                        tolerance: p.tolerance,
                        model: &model,
                    },
                    measure,
                    search,
                )
            }
            _ => Grid::new(target, base, &space, measure, search)?.fit(),
        },
        (1, 0) => fit_levels(target, base, &space, measure, search),
        (0 | 1, 1 | 2) => Grid::new(target, base, &space, measure, search)?.fit(),
        _ => Err(Error::Invalid {
            parameter: format!("{} fit space", base.name()),
            value: format!("{continuous} continuous and {levels} discrete parameters"),
            expected: "at most two continuous parameters and one discrete one".into(),
        }),
    }
}

/// The error a point of the space is searched by: for a solved level the relative error (the
/// zenith error with the zenith error), else `measure`'s.
fn search_measure(space: &FitSpace, measure: Measure) -> Measure {
    match (space.level, measure) {
        (FitLevel::Solved { .. }, Measure::Absolute) => Measure::Relative,
        _ => measure,
    }
}

/// The candidate of a point of the space: `relative` (the model at `values` without a level)
/// scored, and with a solved level the model carrying it (module documentation).
fn candidate(
    target: &Target,
    base: &Model,
    space: &FitSpace,
    values: &[f64],
    relative: Model,
    s: Score,
    measure: Measure,
) -> Result<Candidate, Error> {
    let model = match space.level {
        FitLevel::Own => relative,
        FitLevel::Solved { .. } => {
            let lz = if measure == Measure::Zenith {
                target.zenith.unwrap_or(f64::NAN)
            } else {
                s.scale
            };
            if target.absolute && lz.is_finite() && lz > 0.0 {
                base.fitted(
                    values,
                    Some(ZenithLevel {
                        luminance: lz,
                        sun: target.sun,
                    }),
                )?
            } else {
                relative
            }
        }
    };
    Ok(Candidate { model, score: s })
}

/// Every level of one discrete parameter scored (the CIE types; module documentation).
fn fit_levels(
    target: &Target,
    base: &Model,
    space: &FitSpace,
    measure: Measure,
    search: &Search<'_>,
) -> Result<Fit, Error> {
    let p = &space.params[0];
    let by = search_measure(space, measure);
    let mut cands: Vec<(f64, Candidate)> = Vec::new();
    for v in p.scan.points(p.min, p.max) {
        let rel = base.fitted(&[v], None)?;
        let sky = rel.sky(target.sun)?;
        search.tick();
        if !search.allow_invalid && invalidity(&sky).is_some() {
            continue;
        }
        let s = score(target, &sky, by);
        cands.push((v, candidate(target, base, space, &[v], rel, s, measure)?));
    }
    let curve: Vec<(f64, f64)> = cands.iter().map(|(v, c)| (*v, c.score.error)).collect();
    cands.sort_by(|a, b| a.1.score.error.total_cmp(&b.1.score.error));
    let mut it = cands.into_iter().map(|c| c.1);
    let best = it.next().ok_or_else(|| Error::Invalid {
        parameter: format!("{} fit to {}", base.name(), target.name),
        value: format!("no valid {}", p.key),
        expected: format!("a sun for which some {} {} is valid", base.name(), p.key),
    })?;
    Ok(Fit {
        measure,
        best,
        runner_up: it.next(),
        curve,
        invalid_better: None,
        at_edge: false,
    })
}

/// One continuous axis of the grid: its parameter's index in the space, range and scale.
struct Axis {
    index: usize,
    min: f64,
    max: f64,
    log: bool,
    /// The scan's points in scaled coordinates.
    nodes: Vec<f64>,
    /// The refinement's tolerance in scaled coordinates (at the parameter's scale).
    tolerance: f64,
}

impl Axis {
    fn value(&self, u: f64) -> f64 {
        let u = u.clamp(0.0, 1.0);
        if self.log {
            let (a, b) = (self.min.log10(), self.max.log10());
            10f64.powf(a + u * (b - a)).clamp(self.min, self.max)
        } else {
            (self.min + u * (self.max - self.min)).clamp(self.min, self.max)
        }
    }

    fn scaled(&self, x: f64) -> f64 {
        if self.log {
            let (a, b) = (self.min.log10(), self.max.log10());
            (x.log10() - a) / (b - a)
        } else {
            (x - self.min) / (self.max - self.min)
        }
    }

    /// The printed value: 4 decimals, or 4 significant digits on a logarithmic scan.
    fn printed(&self, x: f64) -> f64 {
        let r = if self.log {
            crate::spec::round_sig(x, 4)
        } else {
            (x * 1e4).round() / 1e4
        };
        r.clamp(self.min, self.max)
    }
}

/// A scored point of the search.
#[derive(Clone)]
struct Point {
    /// Scaled coordinates, one per axis.
    u: Vec<f64>,
    error: f64,
    valid: bool,
}

/// The grid search of up to two continuous parameters at each level of at most one discrete one.
struct Grid<'a> {
    target: &'a Target,
    coarse: Option<Target>,
    base: &'a Model,
    space: &'a FitSpace,
    measure: Measure,
    search: &'a Search<'a>,
    axes: Vec<Axis>,
    /// The discrete parameter's index and levels (one level of no parameter without one).
    levels: (Option<usize>, Vec<f64>),
}

impl<'a> Grid<'a> {
    fn new(
        target: &'a Target,
        base: &'a Model,
        space: &'a FitSpace,
        measure: Measure,
        search: &'a Search<'a>,
    ) -> Result<Self, Error> {
        let mut axes = Vec::new();
        let mut levels = (None, vec![f64::NAN]);
        for (index, p) in space.params.iter().enumerate() {
            if let FitScan::Levels(v) = p.scan {
                levels = (Some(index), v.to_vec());
                continue;
            }
            let log = p.scan.is_log();
            if p.max.partial_cmp(&p.min) != Some(std::cmp::Ordering::Greater)
                || (log && p.min <= 0.0)
            {
                return Err(Error::Invalid {
                    parameter: format!("{} fit range of {}", base.name(), p.key),
                    value: format!("{}..{}", p.min, p.max),
                    expected: "min < max (and min > 0 on a log scan)".into(),
                });
            }
            let mut axis = Axis {
                index,
                min: p.min,
                max: p.max,
                log,
                nodes: Vec::new(),
                tolerance: 0.0,
            };
            axis.nodes = p
                .scan
                .points(p.min, p.max)
                .iter()
                .map(|&x| axis.scaled(x))
                .collect();
            // The largest dx/du (at the range's high end on a log scale), so that the tolerance
            // holds in the parameter everywhere.
            let dxdu = if log {
                p.max * std::f64::consts::LN_10 * (p.max.log10() - p.min.log10())
            } else {
                p.max - p.min
            };
            axis.tolerance = (p.tolerance / dxdu).max(1e-9);
            axes.push(axis);
        }
        let stride = target.directions.len().div_ceil(SCAN_DIRECTIONS).max(1);
        Ok(Self {
            target,
            coarse: (stride > 1).then(|| target.strided(stride)),
            base,
            space,
            measure,
            search,
            axes,
            levels,
        })
    }

    /// The space's values at level `level` and scaled coordinates `u`.
    fn values(&self, level: f64, u: &[f64]) -> Vec<f64> {
        let mut v = vec![0.0; self.space.params.len()];
        if let Some(i) = self.levels.0 {
            v[i] = level;
        }
        for (a, &x) in self.axes.iter().zip(u) {
            v[a.index] = a.value(x);
        }
        v
    }

    /// `values` scored against `t` (the coarse or the whole target): the model without its
    /// level, its score by the search's measure, and whether its sky is valid.
    fn eval(&self, t: &Target, values: &[f64]) -> Result<(Model, Score, bool), Error> {
        let rel = self.base.fitted(values, None)?;
        let sky = rel.sky(self.target.sun)?;
        self.search.tick();
        let s = score(t, &sky, search_measure(self.space, self.measure));
        Ok((rel, s, invalidity(&sky).is_none()))
    }

    fn masked(&self, p: &Point, allow: bool) -> f64 {
        if allow || p.valid {
            p.error
        } else {
            f64::INFINITY
        }
    }

    /// The grid of one level: every node in scaled coordinates, row-major over the axes.
    fn scan(&self, level: f64) -> Result<Vec<Point>, Error> {
        let t = self.coarse.as_ref().unwrap_or(self.target);
        let mut out = Vec::new();
        let mut u = vec![0usize; self.axes.len()];
        loop {
            let coords: Vec<f64> = self.axes.iter().zip(&u).map(|(a, &k)| a.nodes[k]).collect();
            let (_, s, valid) = self.eval(t, &self.values(level, &coords))?;
            out.push(Point {
                u: coords,
                error: s.error,
                valid,
            });
            // The next index, the last axis fastest.
            let mut d = self.axes.len();
            loop {
                if d == 0 {
                    return Ok(out);
                }
                d -= 1;
                u[d] += 1;
                if u[d] < self.axes[d].nodes.len() {
                    break;
                }
                u[d] = 0;
            }
        }
    }

    /// Grid indices (row-major) of `k`.
    fn index_of(&self, mut k: usize) -> Vec<usize> {
        let mut idx = vec![0; self.axes.len()];
        for d in (0..self.axes.len()).rev() {
            let n = self.axes[d].nodes.len();
            idx[d] = k % n;
            k /= n;
        }
        idx
    }

    fn linear(&self, idx: &[usize]) -> usize {
        idx.iter()
            .zip(&self.axes)
            .fold(0, |acc, (&i, a)| acc * a.nodes.len() + i)
    }

    /// Local minima of a grid's masked errors: finite, lower than every neighbour before it and
    /// no higher than every neighbour after it (the 8-neighbourhood in 2-D), best first.
    fn minima(&self, grid: &[Point], allow: bool) -> Vec<usize> {
        let f: Vec<f64> = grid.iter().map(|p| self.masked(p, allow)).collect();
        let mut out: Vec<usize> = (0..grid.len())
            .filter(|&k| {
                if !f[k].is_finite() {
                    return false;
                }
                let idx = self.index_of(k);
                let offsets: Vec<Vec<i64>> = match self.axes.len() {
                    1 => vec![vec![-1], vec![1]],
                    _ => (-1..=1)
                        .flat_map(|a| (-1..=1).map(move |b| vec![a, b]))
                        .filter(|o: &Vec<i64>| o.iter().any(|&x| x != 0))
                        .collect(),
                };
                offsets.iter().all(|o| {
                    let mut n = Vec::with_capacity(idx.len());
                    for (d, (&i, &di)) in idx.iter().zip(o).enumerate() {
                        let j = i as i64 + di;
                        if j < 0 || j >= self.axes[d].nodes.len() as i64 {
                            return true;
                        }
                        n.push(j as usize);
                    }
                    let m = self.linear(&n);
                    if m < k {
                        f[k] < f[m]
                    } else {
                        f[k] <= f[m]
                    }
                })
            })
            .collect();
        out.sort_by(|&a, &b| f[a].total_cmp(&f[b]));
        out
    }

    /// The masked error of scaled coordinates on the whole target.
    fn objective(&self, level: f64, u: &[f64], allow: bool) -> Result<f64, Error> {
        let (_, s, valid) = self.eval(self.target, &self.values(level, u))?;
        Ok(if allow || valid {
            s.error
        } else {
            f64::INFINITY
        })
    }

    /// The grid node `start` refined on the whole target (module documentation); the candidate
    /// at its printed values, with whether its sky is valid.
    fn refine(
        &self,
        level: f64,
        start: &Point,
        allow: bool,
    ) -> Result<(Candidate, Vec<f64>, bool), Error> {
        let u = match self.axes.len() {
            1 => {
                let a = &self.axes[0];
                let k = a.nodes.iter().position(|&x| x == start.u[0]).unwrap_or(0);
                let lo = a.nodes[k.saturating_sub(1)];
                let hi = a.nodes[(k + 1).min(a.nodes.len() - 1)];
                let x =
                    super::golden_try(lo, hi, a.tolerance, |x| self.objective(level, &[x], allow))?;
                vec![x]
            }
            _ => self.nelder_mead(level, start, allow)?,
        };
        // Printed values, scored there; the start node when the printed point is not allowed
        // or fits worse.
        let printed: Vec<f64> = self
            .axes
            .iter()
            .zip(&u)
            .map(|(a, &x)| a.scaled(a.printed(a.value(x))))
            .collect();
        let mut best: Option<(Vec<f64>, Model, Score, bool)> = None;
        for cand in [printed, start.u.clone()] {
            let values = self.values(level, &cand);
            let values: Vec<f64> = values
                .iter()
                .enumerate()
                .map(|(i, &v)| match self.axes.iter().find(|a| a.index == i) {
                    Some(a) => a.printed(v),
                    None => v,
                })
                .collect();
            let (rel, s, valid) = self.eval(self.target, &values)?;
            if !(allow || valid) {
                continue;
            }
            if best.as_ref().is_none_or(|b| s.error < b.2.error) {
                best = Some((values, rel, s, valid));
            }
        }
        let (values, rel, s, valid) = match best {
            Some(b) => b,
            None => {
                let values = self.values(level, &start.u);
                let (rel, s, valid) = self.eval(self.target, &values)?;
                (values, rel, s, valid)
            }
        };
        let c = candidate(
            self.target,
            self.base,
            self.space,
            &values,
            rel,
            s,
            self.measure,
        )?;
        Ok((c, values, valid))
    }

    /// Nelder-Mead in scaled coordinates from `start` (module documentation).
    fn nelder_mead(&self, level: f64, start: &Point, allow: bool) -> Result<Vec<f64>, Error> {
        let n = self.axes.len();
        let clamp = |u: Vec<f64>| u.into_iter().map(|x| x.clamp(0.0, 1.0)).collect::<Vec<_>>();
        let f = |u: &[f64]| self.objective(level, u, allow);
        let mut simplex: Vec<(Vec<f64>, f64)> = Vec::with_capacity(n + 1);
        simplex.push((start.u.clone(), f(&start.u)?));
        for d in 0..n {
            let a = &self.axes[d];
            let step = 1.0 / (a.nodes.len().max(2) - 1) as f64;
            let mut v = start.u.clone();
            v[d] = if v[d] + step <= 1.0 {
                v[d] + step
            } else {
                v[d] - step
            };
            let e = f(&v)?;
            simplex.push((v, e));
        }
        let mut evals = n + 1;
        let combine = |a: &[f64], b: &[f64], t: f64| -> Vec<f64> {
            clamp(a.iter().zip(b).map(|(x, y)| x + t * (y - x)).collect())
        };
        loop {
            simplex.sort_by(|a, b| a.1.total_cmp(&b.1));
            let converged = (0..n).all(|d| {
                let (lo, hi) = simplex
                    .iter()
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |m, v| {
                        (m.0.min(v.0[d]), m.1.max(v.0[d]))
                    });
                hi - lo <= self.axes[d].tolerance
            });
            if converged || evals >= NELDER_MEAD_EVALUATIONS {
                return Ok(simplex[0].0.clone());
            }
            let centroid: Vec<f64> = (0..n)
                .map(|d| simplex[..n].iter().map(|v| v.0[d]).sum::<f64>() / n as f64)
                .collect();
            let worst = simplex[n].clone();
            // Reflection, expansion, contraction (outside or inside), shrink.
            let xr = combine(&centroid, &worst.0, -1.0);
            let fr = f(&xr)?;
            evals += 1;
            if fr < simplex[0].1 {
                let xe = combine(&centroid, &worst.0, -2.0);
                let fe = f(&xe)?;
                evals += 1;
                simplex[n] = if fe < fr { (xe, fe) } else { (xr, fr) };
                continue;
            }
            if fr < simplex[n - 1].1 {
                simplex[n] = (xr, fr);
                continue;
            }
            let (xc, fc) = if fr < worst.1 {
                let xc = combine(&centroid, &worst.0, -0.5);
                let fc = f(&xc)?;
                (xc, fc)
            } else {
                let xc = combine(&centroid, &worst.0, 0.5);
                let fc = f(&xc)?;
                (xc, fc)
            };
            evals += 1;
            if fc < fr.min(worst.1) {
                simplex[n] = (xc, fc);
                continue;
            }
            let best = simplex[0].0.clone();
            for v in simplex.iter_mut().skip(1) {
                let x = combine(&best, &v.0, 0.5);
                let e = f(&x)?;
                *v = (x, e);
                evals += 1;
            }
        }
    }

    fn fit(&self) -> Result<Fit, Error> {
        let allow = self.search.allow_invalid;
        let mut per_level: Vec<(f64, Vec<Point>)> = Vec::new();
        for &level in &self.levels.1 {
            per_level.push((level, self.scan(level)?));
        }
        // Each level's refined minima, best first.
        let mut refined: Vec<(usize, Candidate, Vec<f64>)> = Vec::new();
        for (li, (level, grid)) in per_level.iter().enumerate() {
            for &k in self.minima(grid, allow).iter().take(REFINED_MINIMA) {
                let (c, values, _) = self.refine(*level, &grid[k], allow)?;
                refined.push((li, c, values));
            }
        }
        refined.sort_by(|a, b| a.1.score.error.total_cmp(&b.1.score.error));
        if refined.is_empty() || !refined[0].1.score.error.is_finite() {
            return Err(Error::Invalid {
                parameter: format!(
                    "{} fit to {} (sun zenith {:.2} deg)",
                    self.base.name(),
                    self.target.name,
                    self.target.sun.zenith().to_degrees()
                ),
                value: format!(
                    "no {} in the searched ranges{}",
                    self.space
                        .params
                        .iter()
                        .map(|p| p.key)
                        .collect::<Vec<_>>()
                        .join(", "),
                    if allow { "" } else { " of a valid sky" }
                ),
                expected: "a target the model is positive against in every direction (or allow \
                           invalid parameters)"
                    .into(),
            });
        }
        let (best_level, best, best_values) = refined.remove(0);
        let distance = |v: &[f64]| -> f64 {
            self.axes
                .iter()
                .map(|a| (a.scaled(v[a.index]) - a.scaled(best_values[a.index])).abs())
                .fold(0.0, f64::max)
        };
        let runner_up = if self.levels.0.is_some() {
            refined
                .iter()
                .find(|(li, c, _)| *li != best_level && c.score.error.is_finite())
        } else {
            refined
                .iter()
                .find(|(_, c, v)| distance(v) > 1e-2 && c.score.error.is_finite())
        }
        .map(|r| r.1.clone());
        // The invalid region: its best node refined, when it beats the fit.
        let mut invalid_better = None;
        if !allow {
            let mut best_invalid: Option<(f64, &Point)> = None;
            for (level, grid) in &per_level {
                for p in grid.iter().filter(|p| !p.valid && p.error.is_finite()) {
                    if p.error < best.score.error
                        && best_invalid.is_none_or(|(_, b)| p.error < b.error)
                    {
                        best_invalid = Some((*level, p));
                    }
                }
            }
            if let Some((level, p)) = best_invalid {
                let (c, _, valid) = self.refine(level, p, true)?;
                if !valid && c.score.error < best.score.error {
                    let why = c
                        .model
                        .sky(self.target.sun)
                        .ok()
                        .and_then(|s| invalidity(&s))
                        .map(|d| d.message)
                        .unwrap_or_default();
                    invalid_better = Some((c, why));
                }
            }
        }
        let at_edge = self.axes.iter().any(|a| {
            let v = best_values[a.index];
            v <= a.min || v >= a.max
        });
        // The curve: the best error of each level, or over the first axis the best error of
        // the grid across the other.
        let curve = if self.levels.0.is_some() {
            per_level
                .iter()
                .map(|(level, grid)| {
                    let e = grid
                        .iter()
                        .map(|p| self.masked(p, allow))
                        .fold(f64::INFINITY, f64::min);
                    (*level, e)
                })
                .collect()
        } else {
            let grid = &per_level[0].1;
            let a = &self.axes[0];
            a.nodes
                .iter()
                .map(|&x| {
                    let e = grid
                        .iter()
                        .filter(|p| p.u[0] == x)
                        .map(|p| self.masked(p, allow))
                        .fold(f64::INFINITY, f64::min);
                    (a.value(x), e)
                })
                .collect()
        };
        Ok(Fit {
            measure: self.measure,
            best,
            runner_up,
            curve,
            invalid_better,
            at_edge,
        })
    }
}

#[cfg(test)]
#[path = "space_tests.rs"]
mod tests;
