//! Fitting the physical sky's aerosol optical depth to a measured (or modelled) sky.
//!
//! The error is that of [`crate::fit::score`] (solid-angle weighted RMS of `ln(L / (k M))`,
//! `k = 1` absolute or free relative). The aerosol optical depth at 550 nm is searched over
//! [`AOD_SEARCH`]: a coarse scan on [`AOD_SCAN`], then golden-section search
//! (`crate::fit::golden_try`, to 1e-3) in the bracket of the best scan point, and in the bracket
//! of every other local minimum of the scan for the runner-up; every other parameter of the
//! atmosphere is the given base model's. Each candidate solves the atmosphere for the target's
//! sun (about 0.4 s of CPU), so [`AodSearch`] keeps every solved sky: the absolute, relative and
//! zenith fits of one target share the scan and any point they both visit.
//!
//! **Seeded by physical-fast.** When the base atmosphere is one physical-fast covers (its `g`,
//! altitude, aerosol height and solver resolution at physical-fast's, the other parameters and
//! the sun inside its domain), the scan and the golden-section search above are run on
//! physical-fast (a fraction of a millisecond per candidate), and physical's own error is then
//! solved at three points `a - h, a, a + h` around each minimum `a` it found ([`SEED_STEP`]), and
//! at the vertex of the parabola through them: four solves per minimum instead of about 30. The
//! answer is physical's error at physical's best point, not physical-fast's; physical-fast only
//! says where to look (it is within about 0.1 % of physical, so its minimum lies within a few
//! thousandths of physical's). When physical's three solves do not confirm a minimum there (the
//! middle one not the lowest, short of the interval's end), or physical-fast's answer is at the
//! end of its narrower aod domain, the full scan is run on physical as before.
//!
//! More parameters may be freed ([`FREE`]: `alpha`, `ssa`, `albedo` besides `aod`): then the fit
//! is a coordinate descent (each parameter in turn by scan and golden section, the others held;
//! later rounds search a narrow bracket around the current value) until a round improves the
//! error by less than [`DESCENT_TOLERANCE`] or [`DESCENT_ROUNDS`] rounds are done. The error
//! surface of these parameters is smooth but they trade off against each other (more aerosol
//! and more absorption can look alike), so such a fit says which atmosphere explains the scan
//! best, not that each value was measured.

use crate::error::Error;
use crate::fit::{score, Candidate, Fit, Measure, Search, Target};
use crate::models::physical::Physical;
use crate::models::{Model, Sky};

/// The interval searched.
pub const AOD_SEARCH: (f64, f64) = (FREE[0].min, FREE[0].max);
/// The coarse scan.
pub use crate::models::physical::AOD_SCAN;

/// A parameter of the atmosphere a fit can free: its spec key, the interval searched, the
/// coarse scan of the first round, and the tolerance of the golden-section search (declared by
/// the model, [`crate::models::physical::FIT`]).
pub type Free = crate::models::FitParam;

/// The parameters `fit` can free, as the physical sky's file declares them. `aod` is always
/// among them; the others are held at the base atmosphere's values unless freed.
pub const FREE: &[Free] = crate::models::physical::FIT.params;

/// The entry of [`FREE`] named `key`.
pub fn free(key: &str) -> Option<&'static Free> {
    FREE.iter().find(|f| f.key == key)
}

/// The coarse scan of a parameter of [`FREE`].
fn scan_of(p: &Free) -> &'static [f64] {
    match p.scan {
        crate::models::FitScan::Points(s) | crate::models::FitScan::Levels(s) => s,
        // The physical sky declares its scans as points.
        crate::models::FitScan::Step { .. } => &[],
    }
}

/// Rounds of the coordinate descent at most.
pub const DESCENT_ROUNDS: usize = 4;
/// A round that lowers the error by less than this ends the descent.
pub const DESCENT_TOLERANCE: f64 = 1e-4;

/// The search of one target and one base atmosphere, with every sky it solved kept for the
/// next fit (a different [`Measure`] of the same target).
pub struct AodSearch<'a> {
    target: &'a Target,
    /// A physical or physical-fast atmosphere.
    base: Model,
    /// The parameters the base model's file declares ([`crate::models::FitSpace`]).
    space: &'static [Free],
    free: Vec<&'static Free>,
    /// `(spec, its sky)` for every atmosphere solved so far.
    solved: Vec<(String, Sky)>,
}

impl<'a> AodSearch<'a> {
    /// A search of `base`'s aod against `target`.
    pub fn new(target: &'a Target, base: &Physical) -> Self {
        Self::for_model(target, &Model::Physical(base.clone()))
            .expect("the physical sky is an atmosphere")
    }

    /// A search of the aod of `base` (a `physical` or `physical-fast` atmosphere, each with the
    /// intervals its file declares) against `target`.
    pub fn for_model(target: &'a Target, base: &Model) -> Result<Self, Error> {
        let space = match base {
            Model::Physical(_) | Model::PhysicalFast(_) => base.info().fit.map(|f| f.params),
            _ => None,
        };
        let Some(space) = space else {
            return Err(Error::Invalid {
                parameter: "atmosphere fit".into(),
                value: base.name().into(),
                expected: "physical or physical-fast".into(),
            });
        };
        Ok(Self {
            target,
            base: base.clone(),
            space,
            free: vec![&space[0]],
            solved: Vec::new(),
        })
    }

    /// A search of `base`'s aod and the further parameters `keys` (names of [`FREE`]) against
    /// `target`. Unknown names are refused with the list of those that can be freed.
    pub fn with_free(target: &'a Target, base: &Physical, keys: &[&str]) -> Result<Self, Error> {
        Self::for_model_with_free(target, &Model::Physical(base.clone()), keys)
    }

    /// [`AodSearch::with_free`] of a `physical` or `physical-fast` atmosphere.
    pub fn for_model_with_free(
        target: &'a Target,
        base: &Model,
        keys: &[&str],
    ) -> Result<Self, Error> {
        let mut s = Self::for_model(target, base)?;
        for k in keys {
            let space = s.space;
            let f = space
                .iter()
                .find(|f| f.key == *k)
                .ok_or_else(|| Error::Invalid {
                    parameter: "physical fit parameter".into(),
                    value: (*k).into(),
                    expected: format!(
                        "one of {}",
                        space.iter().map(|f| f.key).collect::<Vec<_>>().join(", ")
                    ),
                })?;
            if !s.free.contains(&f) {
                s.free.push(f);
            }
        }
        Ok(s)
    }

    /// The parameters searched.
    pub fn free_keys(&self) -> Vec<&'static str> {
        self.free.iter().map(|f| f.key).collect()
    }

    /// Skies solved so far (each one solve of the multiple scattering).
    pub fn solves(&self) -> usize {
        self.solved.len()
    }

    fn sky(&mut self, m: Model, search: &Search<'_>) -> Result<(Model, &Sky), Error> {
        let key = m.spec();
        let k = match self.solved.iter().position(|(s, _)| *s == key) {
            Some(k) => k,
            None => {
                // The physical sky solved for this very sun; physical-fast as it is.
                let sky = crate::fit::fitted_sky(&m, self.target.sun)?;
                if let Some(tick) = search.on_evaluation {
                    tick();
                }
                self.solved.push((key, sky));
                self.solved.len() - 1
            }
        };
        Ok((m, &self.solved[k].1))
    }

    /// The atmosphere `m` scored against the target (solved once, kept for later).
    fn scored(
        &mut self,
        m: Model,
        measure: Measure,
        search: &Search<'_>,
    ) -> Result<Candidate, Error> {
        let target = self.target;
        let (model, sky) = self.sky(m, search)?;
        Ok(Candidate {
            score: score(target, sky, measure),
            model,
        })
    }

    /// The candidate of `at` with parameter `key` set to `v`.
    fn candidate_at(
        &mut self,
        at: &Model,
        key: &str,
        v: f64,
        measure: Measure,
        search: &Search<'_>,
    ) -> Result<Candidate, Error> {
        let m = with_param(at, key, v)?;
        self.scored(m, measure, search)
    }

    fn candidate(
        &mut self,
        aod: f64,
        measure: Measure,
        search: &Search<'_>,
    ) -> Result<Candidate, Error> {
        let base = self.base.clone();
        self.candidate_at(&base, "aod", aod, measure, search)
    }

    /// The interval of `aod` searched (the model's).
    fn aod_interval(&self) -> (f64, f64) {
        (self.space[0].min, self.space[0].max)
    }

    /// The aod scan (the model's).
    fn aod_scan(&self) -> &'static [f64] {
        scan_of(&self.space[0])
    }

    /// Golden-section refinement of parameter `p` of `at` on `[a, b]`; returns the better of the
    /// refined point and `seed`.
    #[allow(clippy::too_many_arguments)]
    fn refine_param(
        &mut self,
        at: &Model,
        p: &Free,
        (a, b): (f64, f64),
        seed: Candidate,
        measure: Measure,
        search: &Search<'_>,
        curve: &mut Vec<(f64, f64)>,
    ) -> Result<Candidate, Error> {
        let x = crate::fit::golden_try(a, b, p.tolerance, |x| {
            let c = self.candidate_at(at, p.key, x, measure, search)?;
            if p.key == "aod" {
                curve.push((x, c.score.error));
            }
            Ok::<_, Error>(c.score.error)
        })?;
        let x = (x * 1e4).round() / 1e4;
        let refined = self.candidate_at(at, p.key, x, measure, search)?;
        if p.key == "aod" {
            curve.push((x, refined.score.error));
        }
        Ok(if refined.score.error <= seed.score.error {
            refined
        } else {
            seed
        })
    }

    fn refine(
        &mut self,
        bracket: (f64, f64),
        seed: Candidate,
        measure: Measure,
        search: &Search<'_>,
        curve: &mut Vec<(f64, f64)>,
    ) -> Result<Candidate, Error> {
        let base = self.base.clone();
        let aod = self.space[0];
        self.refine_param(&base, &aod, bracket, seed, measure, search, curve)
    }

    /// The atmosphere that fits the target best by `measure`. With aod alone free: the best aod,
    /// and the best other local minimum of the error over aod as the runner-up (none when the
    /// scan has one minimum). With more parameters free: the coordinate descent of the module
    /// documentation, without a runner-up; `curve` is the error over aod of the first round.
    pub fn fit(&mut self, measure: Measure, search: &Search<'_>) -> Result<Fit, Error> {
        let target = self.target;
        crate::fit::check_measure(target, measure)?;
        if self.free.len() > 1 {
            return self.descend(measure, search);
        }
        if let Some(twin) = self.fast_twin() {
            if let Some(f) = self.seeded(&twin, measure, search)? {
                return Ok(f);
            }
        }
        let mut curve = Vec::new();
        let mut scan = Vec::new();
        let aod_scan = self.aod_scan();
        for &a in aod_scan {
            let c = self.candidate(a, measure, search)?;
            curve.push((a, c.score.error));
            scan.push(c);
        }
        let err = |k: usize| scan[k].score.error;
        let best = (0..scan.len())
            .min_by(|&i, &j| err(i).total_cmp(&err(j)))
            .expect("a non-empty scan");
        if !err(best).is_finite() {
            return Err(Error::Invalid {
                parameter: format!("physical fit to {}", target.name),
                value: "no finite error".into(),
                expected: "a target with positive luminance".into(),
            });
        }
        // Local minima of the scan (each no higher than its neighbours), best first.
        let n = scan.len();
        let mut minima: Vec<usize> = (0..n)
            .filter(|&k| {
                err(k).is_finite()
                    && (k == 0 || err(k) < err(k - 1))
                    && (k + 1 == n || err(k) <= err(k + 1))
            })
            .collect();
        minima.sort_by(|&i, &j| err(i).total_cmp(&err(j)));
        let bracket = |k: usize| (aod_scan[k.saturating_sub(1)], aod_scan[(k + 1).min(n - 1)]);
        let best_c = self.refine(
            bracket(best),
            scan[best].clone(),
            measure,
            search,
            &mut curve,
        )?;
        let runner_up = match minima.iter().find(|&&k| k != best) {
            Some(&k) => {
                Some(self.refine(bracket(k), scan[k].clone(), measure, search, &mut curve)?)
            }
            None => None,
        };
        curve.sort_by(|p, q| p.0.total_cmp(&q.0));
        curve.dedup_by(|p, q| p.0 == q.0);
        let aod = param(&best_c.model, "aod").unwrap_or(f64::NAN);
        let (lo, hi) = self.aod_interval();
        Ok(Fit {
            measure,
            best: best_c,
            runner_up,
            curve,
            invalid_better: None,
            at_edge: aod <= lo || aod >= hi,
        })
    }
}

/// Half the spacing of the three solves around physical-fast's answer ([`AodSearch::fit`]).
pub const SEED_STEP: f64 = 0.003;

/// Most further steps of [`SEED_STEP`] when physical's error falls on past the three solves.
pub const SEED_WALK: usize = 6;

/// The physical-fast atmosphere of `base`'s parameters (its aod cut to physical-fast's domain)
/// when `base` is a `physical` atmosphere physical-fast covers: its `g`, altitude, aerosol
/// height and resolution at physical-fast's, the other parameters inside its domain. An aod fit
/// of such a base is seeded by physical-fast ([`AodSearch::fit`], the module documentation).
pub fn fast_twin(base: &Model) -> Option<crate::models::physical_fast::PhysicalFast> {
    let Model::Physical(p) = base else {
        return None;
    };
    let a = p.params();
    let aod = a.aod.min(fast_aod_max());
    let twin =
        crate::models::physical_fast::PhysicalFast::new(aod, a.alpha, a.ssa, a.ozone, a.albedo)
            .ok()?;
    let same = p.clone().with_aod(aod).ok()?;
    (twin.physical() == same).then_some(twin)
}

/// The largest aod of physical-fast's domain.
fn fast_aod_max() -> f64 {
    crate::models::physical_fast::AOD_DOMAIN
        .max
        .unwrap_or(f64::INFINITY)
}

impl AodSearch<'_> {
    /// The physical-fast atmosphere of the same parameters as the base, when the base is a
    /// `physical` atmosphere that physical-fast covers (its `g`, altitude, aerosol height and
    /// resolution at physical-fast's, the others inside its domain) and the sun lies in it.
    fn fast_twin(&self) -> Option<crate::models::physical_fast::PhysicalFast> {
        use crate::models::physical_fast::SUN_ZENITH_DOMAIN;
        if !SUN_ZENITH_DOMAIN.contains(self.target.sun.zenith().to_degrees()) {
            return None;
        }
        fast_twin(&self.base)
    }

    /// Whether the aod fit of this search starts from physical-fast's answer (see
    /// [`AodSearch::fit`]): about 4 solves per minimum instead of about 30.
    pub fn is_seeded(&self) -> bool {
        self.free.len() == 1 && self.fast_twin().is_some()
    }

    /// The aod fit seeded by physical-fast (the module documentation): `None` when physical's
    /// own error does not confirm the seed (no minimum between the three solves, or the seed at
    /// the edge of physical-fast's narrower aod domain), and the full scan is to be run.
    fn seeded(
        &mut self,
        twin: &crate::models::physical_fast::PhysicalFast,
        measure: Measure,
        search: &Search<'_>,
    ) -> Result<Option<Fit>, Error> {
        let quiet = Search {
            allow_invalid: search.allow_invalid,
            on_evaluation: None,
        };
        let fast = AodSearch::for_model(self.target, &Model::PhysicalFast(twin.clone()))?
            .fit(measure, &quiet)?;
        let fast_max = fast_aod_max();
        let (lo, hi) = self.aod_interval();
        let mut curve = Vec::new();
        let mut polish = |s: &mut Self, c: &Candidate| -> Result<Option<Candidate>, Error> {
            let a0 = param(&c.model, "aod").unwrap_or(f64::NAN);
            if !(a0.is_finite() && a0 < fast_max) {
                return Ok(None);
            }
            s.polish(a0, (lo, hi), measure, search, &mut curve)
        };
        let Some(best) = polish(self, &fast.best)? else {
            return Ok(None);
        };
        let runner_up = match &fast.runner_up {
            Some(r) => polish(self, r)?,
            None => None,
        };
        curve.sort_by(|p, q| p.0.total_cmp(&q.0));
        curve.dedup_by(|p, q| p.0 == q.0);
        let aod = param(&best.model, "aod").unwrap_or(f64::NAN);
        Ok(Some(Fit {
            measure,
            best,
            runner_up,
            curve,
            invalid_better: None,
            at_edge: aod <= lo || aod >= hi,
        }))
    }

    /// Physical's minimum near `a0`: three solves `a0 - h, a0, a0 + h` ([`SEED_STEP`], the
    /// triple moved inside `[lo, hi]` at an end); while the lowest is the outermost, one more
    /// step of `h` beyond it (at most [`SEED_WALK`], for a flat error whose minimum physical-fast
    /// places a little off); then the vertex of the parabola through the lowest and its two
    /// neighbours (rounded to 1e-4, as the golden search's answer is) solved, and the best of all.
    /// `None` when the walk ends without the lowest solve between two higher ones, short of the
    /// interval's end.
    fn polish(
        &mut self,
        a0: f64,
        (lo, hi): (f64, f64),
        measure: Measure,
        search: &Search<'_>,
        curve: &mut Vec<(f64, f64)>,
    ) -> Result<Option<Candidate>, Error> {
        let h = SEED_STEP;
        let mid = ((a0 * 1e4).round() / 1e4).clamp(lo + h, hi - h);
        // Solves on the lattice mid + k h, in order of k.
        let mut pts: Vec<(i32, Candidate)> = Vec::new();
        let x = |k: i32| mid + f64::from(k) * h;
        for k in -1..=1 {
            pts.push((k, self.candidate(x(k), measure, search)?));
        }
        let err = |c: &Candidate| c.score.error;
        for _ in 0..SEED_WALK {
            let lowest = (0..pts.len())
                .min_by(|&i, &j| err(&pts[i].1).total_cmp(&err(&pts[j].1)))
                .expect("solves");
            let next = if lowest == 0 {
                pts[0].0 - 1
            } else if lowest + 1 == pts.len() {
                pts[lowest].0 + 1
            } else {
                break;
            };
            if !(lo..=hi).contains(&x(next)) || !err(&pts[lowest].1).is_finite() {
                break;
            }
            let c = self.candidate(x(next), measure, search)?;
            if next < pts[0].0 {
                pts.insert(0, (next, c));
            } else {
                pts.push((next, c));
            }
        }
        for (k, c) in &pts {
            curve.push((x(*k), err(c)));
        }
        let lowest = (0..pts.len())
            .min_by(|&i, &j| err(&pts[i].1).total_cmp(&err(&pts[j].1)))
            .expect("solves");
        let e0 = err(&pts[lowest].1);
        if !e0.is_finite() {
            return Ok(None);
        }
        let inside = lowest > 0 && lowest + 1 < pts.len();
        let at_end = (lowest == 0 && x(pts[0].0) - h < lo)
            || (lowest + 1 == pts.len() && x(pts[lowest].0) + h > hi);
        if !inside && !at_end {
            return Ok(None);
        }
        let mut best = pts[lowest].1.clone();
        if inside {
            let (em, ep) = (err(&pts[lowest - 1].1), err(&pts[lowest + 1].1));
            let curvature = em - 2.0 * e0 + ep;
            let xm = x(pts[lowest].0);
            if curvature > 0.0 {
                let v = xm - 0.5 * h * (ep - em) / curvature;
                let v = ((v * 1e4).round() / 1e4).clamp(xm - h, xm + h);
                if (v - xm).abs() > 1e-9 {
                    let c = self.candidate(v, measure, search)?;
                    curve.push((v, err(&c)));
                    if err(&c) < err(&best) {
                        best = c;
                    }
                }
            }
        }
        Ok(Some(best))
    }

    /// One parameter by scan (the first round) or a narrow bracket around its value (later
    /// rounds), then golden section; the others held at `at`'s values.
    fn search_param(
        &mut self,
        at: &Candidate,
        p: &'static Free,
        first: bool,
        measure: Measure,
        search: &Search<'_>,
        curve: &mut Vec<(f64, f64)>,
    ) -> Result<Candidate, Error> {
        let m = at.model.clone();
        let v = param(&m, p.key).unwrap_or(p.min);
        let (lo, hi) = (p.min, p.max);
        let scan = scan_of(p);
        let bracket = if first {
            let mut best = (at.score.error, None::<usize>);
            for (k, &x) in scan.iter().enumerate() {
                let c = self.candidate_at(&m, p.key, x, measure, search)?;
                if p.key == "aod" {
                    curve.push((x, c.score.error));
                }
                if c.score.error < best.0 {
                    best = (c.score.error, Some(k));
                }
            }
            match best.1 {
                Some(k) => (scan[k.saturating_sub(1)], scan[(k + 1).min(scan.len() - 1)]),
                // The held value beats every scan point: search around it.
                None => {
                    let step = (hi - lo) / (scan.len() - 1) as f64;
                    ((v - step).max(lo), (v + step).min(hi))
                }
            }
        } else {
            let w = (hi - lo) / 20.0;
            ((v - w).max(lo), (v + w).min(hi))
        };
        self.refine_param(&m, p, bracket, at.clone(), measure, search, curve)
    }

    /// The free parameters' values of a candidate.
    fn values(&self, c: &Candidate) -> Vec<f64> {
        self.free
            .iter()
            .map(|p| param(&c.model, p.key).unwrap_or(f64::NAN))
            .collect()
    }

    /// The best point on the line from `from` through `at` (golden section over the step
    /// `t (at - from)`, `t` in `[0, 4]` cut to the search intervals); `at` when nothing beats it.
    fn pattern_move(
        &mut self,
        at: &Candidate,
        from: &[f64],
        measure: Measure,
        search: &Search<'_>,
    ) -> Result<Candidate, Error> {
        let to = self.values(at);
        let m0 = at.model.clone();
        let d: Vec<f64> = to.iter().zip(from).map(|(a, b)| a - b).collect();
        if d.iter().all(|v| *v == 0.0) || from.len() != to.len() {
            return Ok(at.clone());
        }
        // The largest t that keeps every parameter inside its interval.
        let mut t_max: f64 = 4.0;
        for ((p, x), dx) in self.free.iter().zip(&to).zip(&d) {
            if *dx > 0.0 {
                t_max = t_max.min(1.0 + (p.max - x) / dx);
            } else if *dx < 0.0 {
                t_max = t_max.min(1.0 + (p.min - x) / dx);
            }
        }
        if t_max <= 1.0 {
            return Ok(at.clone());
        }
        let free = self.free.clone();
        let point = |t: f64| -> Result<Model, Error> {
            let mut m = m0.clone();
            for ((p, x0), dx) in free.iter().zip(from).zip(&d) {
                let v = (x0 + t * dx).clamp(p.min, p.max);
                m = with_param(&m, p.key, (v * 1e4).round() / 1e4)?;
            }
            Ok(m)
        };
        let mut eval = |t: f64| -> Result<Candidate, Error> {
            let m = point(t)?;
            self.scored(m, measure, search)
        };
        let t = crate::fit::golden_try(1.0, t_max, 0.05, |t| Ok::<_, Error>(eval(t)?.score.error))?;
        let c = eval(t)?;
        Ok(if c.score.error < at.score.error {
            c
        } else {
            at.clone()
        })
    }

    fn descend(&mut self, measure: Measure, search: &Search<'_>) -> Result<Fit, Error> {
        let base = self.base.clone();
        let start = param(&base, "aod").unwrap_or(0.1);
        let mut best = self.candidate_at(&base, "aod", start, measure, search)?;
        let mut curve = Vec::new();
        for round in 0..DESCENT_ROUNDS {
            let before = best.score.error;
            let start = self.values(&best);
            for p in self.free.clone() {
                let mut c = Vec::new();
                best = self.search_param(&best, p, round == 0, measure, search, &mut c)?;
                if round == 0 {
                    curve.extend(c);
                }
            }
            // The pattern move of Hooke & Jeeves (1961): along the round's whole step, which
            // follows a valley where the parameters trade off, as coordinate steps alone do not.
            best = self.pattern_move(&best, &start, measure, search)?;
            if !best.score.error.is_finite() {
                return Err(Error::Invalid {
                    parameter: format!("physical fit to {}", self.target.name),
                    value: "no finite error".into(),
                    expected: "a target with positive luminance".into(),
                });
            }
            if before - best.score.error < DESCENT_TOLERANCE {
                break;
            }
        }
        curve.sort_by(|p, q| p.0.total_cmp(&q.0));
        curve.dedup_by(|p, q| p.0 == q.0);
        let at_edge = self.free.iter().any(|p| {
            let v = param(&best.model, p.key).unwrap_or(f64::NAN);
            v <= p.min || v >= p.max
        });
        Ok(Fit {
            measure,
            best,
            runner_up: None,
            curve,
            invalid_better: None,
            at_edge,
        })
    }
}

/// The aerosol optical depth of `base` that fits `target` best (one measure; see [`AodSearch`]
/// to fit several measures of one target with shared solves).
pub fn fit_aod(target: &Target, base: &Physical, measure: Measure) -> Result<Fit, Error> {
    AodSearch::new(target, base).fit(
        measure,
        &Search {
            allow_invalid: false,
            on_evaluation: None,
        },
    )
}

/// A parameter of a `physical` or `physical-fast` atmosphere by its spec key.
fn param(m: &Model, key: &str) -> Option<f64> {
    match m {
        Model::Physical(p) => p.param(key),
        Model::PhysicalFast(p) => {
            let a = p.params();
            Some(match key {
                "aod" => a.aod,
                "alpha" => a.alpha,
                "ssa" => a.ssa,
                "ozone" => a.ozone,
                "albedo" => a.albedo,
                _ => return None,
            })
        }
        _ => None,
    }
}

/// The atmosphere `m` with one parameter changed.
fn with_param(m: &Model, key: &str, v: f64) -> Result<Model, Error> {
    match m {
        Model::Physical(p) => Ok(Model::Physical(p.clone().with_param(key, v)?)),
        Model::PhysicalFast(p) => Ok(Model::PhysicalFast(p.clone().with_param(key, v)?)),
        other => Err(Error::Invalid {
            parameter: "atmosphere fit".into(),
            value: other.name().into(),
            expected: "physical or physical-fast".into(),
        }),
    }
}
