//! Fitting the physical sky's aerosol optical depth to a measured (or modelled) sky.
//!
//! The error is that of [`crate::fit::score`] (solid-angle weighted RMS of `ln(L / (k M))`,
//! `k = 1` absolute or free relative). The aerosol optical depth at 550 nm is searched over
//! [`AOD_SEARCH`]: a coarse scan on [`AOD_SCAN`], then golden-section search (to 1e-3) in the
//! bracket of the best scan point; every other parameter of the atmosphere is the given base
//! model's. Each candidate solves the atmosphere for the target's sun (about 0.3 s of CPU).

use super::Physical;
use crate::error::Error;
use crate::fit::{score, Candidate, Fit, Measure, Target};
use crate::models::Model;

/// The interval searched.
pub const AOD_SEARCH: (f64, f64) = (0.0, 2.0);
/// The coarse scan.
pub const AOD_SCAN: [f64; 12] = [
    0.0, 0.02, 0.05, 0.08, 0.12, 0.17, 0.25, 0.35, 0.5, 0.75, 1.2, 2.0,
];

fn candidate(
    target: &Target,
    base: &Physical,
    aod: f64,
    measure: Measure,
) -> Result<Candidate, Error> {
    let m = base.clone().with_aod(aod)?;
    let sky = crate::models::Sky::Physical(m.at(target.sun));
    Ok(Candidate {
        score: score(target, &sky, measure),
        model: Model::Physical(m),
    })
}

/// The aerosol optical depth of `base` that fits `target` best.
pub fn fit_aod(target: &Target, base: &Physical, measure: Measure) -> Result<Fit, Error> {
    if measure == Measure::Absolute && !target.absolute {
        return Err(Error::Invalid {
            parameter: "fit error".into(),
            value: "absolute".into(),
            expected: format!(
                "relative: the target {} has no absolute luminance",
                target.name
            ),
        });
    }
    let mut curve = Vec::new();
    let mut scan = Vec::new();
    for &a in &AOD_SCAN {
        let c = candidate(target, base, a, measure)?;
        curve.push((a, c.score.error));
        scan.push(c);
    }
    let best = (0..scan.len())
        .min_by(|&i, &j| scan[i].score.error.total_cmp(&scan[j].score.error))
        .expect("a non-empty scan");
    if !scan[best].score.error.is_finite() {
        return Err(Error::Invalid {
            parameter: format!("physical fit to {}", target.name),
            value: "no finite error".into(),
            expected: "a target with positive luminance".into(),
        });
    }
    let (a, b) = (
        AOD_SCAN[best.saturating_sub(1)],
        AOD_SCAN[(best + 1).min(AOD_SCAN.len() - 1)],
    );
    let f = |x: f64| -> Result<f64, Error> {
        let c = candidate(target, base, x, measure)?;
        curve.push((x, c.score.error));
        Ok(c.score.error)
    };
    let x = (crate::fit::golden_try(a, b, 1e-3, f)? * 1e4).round() / 1e4;
    let refined = candidate(target, base, x, measure)?;
    let best = if refined.score.error <= scan[best].score.error {
        refined
    } else {
        scan[best].clone()
    };
    curve.sort_by(|p, q| p.0.total_cmp(&q.0));
    let aod = match &best.model {
        Model::Physical(p) => p.params().aod,
        _ => f64::NAN,
    };
    Ok(Fit {
        measure,
        best,
        runner_up: None,
        curve,
        invalid_better: None,
        at_edge: aod <= AOD_SEARCH.0 || aod >= AOD_SEARCH.1,
    })
}
