//! JSON shared by every front end (the command line's `--format json` and the viewer's API):
//! numbers at a stated precision, diagnostics, the model catalogue.

use crate::output::{format_number, Precision};
use serde_json::Value;
use skylum::diagnostics::{Diagnostic, DiagnosticLog};

/// A number for JSON at `precision`: a JSON number when finite, else the string `"NaN"`,
/// `"inf"` or `"-inf"` (JSON has no such numbers; `null` is kept for "not available").
///
/// ```
/// use skylum_render::{json::json_number, output::Precision};
/// assert_eq!(json_number(1.0 / 3.0, Precision::Significant(3)), serde_json::json!(0.333));
/// assert_eq!(json_number(f64::NAN, Precision::DEFAULT), serde_json::json!("NaN"));
/// ```
pub fn json_number(v: f64, precision: Precision) -> Value {
    if v.is_finite() {
        let r = format_number(v, precision).parse::<f64>().unwrap_or(v);
        Value::from(r)
    } else {
        Value::String(format_number(v, precision))
    }
}

/// An optional number for JSON: `null` when not available, else as [`json_number`].
pub fn json_optional(v: Option<f64>, precision: Precision) -> Value {
    v.map(|v| json_number(v, precision)).unwrap_or(Value::Null)
}

/// A finding as JSON: `kind` (its stable code), `model`, `message`, `count`, and the direction
/// (`zenith_deg`, `azimuth_deg`) when it is about one.
pub fn diagnostic_json(d: &Diagnostic, count: usize) -> Value {
    let mut v = serde_json::json!({
        "kind": d.kind.code(),
        "model": d.model,
        "message": d.message,
        "count": count,
    });
    if let Some(dir) = &d.direction {
        v["zenith_deg"] = json_number(dir.zenith().to_degrees(), Precision::DEFAULT);
        v["azimuth_deg"] = json_number(dir.azimuth().to_degrees(), Precision::DEFAULT);
    }
    v
}

/// All findings of a log as a JSON array.
pub fn diagnostics_json(log: &DiagnosticLog) -> Value {
    log.entries()
        .iter()
        .map(|(d, n)| diagnostic_json(d, *n))
        .collect::<Vec<_>>()
        .into()
}

/// Every model of [`skylum::models::catalogue`] with its parameters, units, defaults and valid
/// ranges: what `skylum models --format json` prints.
pub fn catalogue_json() -> Value {
    skylum::models::catalogue()
        .iter()
        .map(|m| {
            serde_json::json!({
                "name": m.name,
                "summary": m.summary,
                "source": m.source,
                "colour": m.colour,
                "example": m.example,
                "parameters": m.params.iter().map(|p| serde_json::json!({
                    "key": p.key, "unit": p.unit, "default": p.default,
                    "valid": p.valid, "description": p.description,
                    "domain": domain_json(&p.domain),
                    "slider": p.slider.map(|s| serde_json::json!({
                        "min": s.min, "max": s.max, "step": s.step, "log": s.log,
                    })),
                    "required": p.required,
                })).collect::<Vec<_>>(),
                "notes": m.notes,
                "spectra": m.spectra.map(|s| serde_json::json!({
                    "first_nm": s.first_nm, "last_nm": s.last_nm, "source": s.source,
                })),
                "fit": m.fit.as_ref().map(fit_space_json),
            })
        })
        .collect::<Vec<_>>()
        .into()
}

/// What `fit` may vary in a model ([`skylum::models::FitSpace`]) as JSON: `params` (each with
/// `key`, `min`, `max`, `scan` — `{"kind": "step", "step", "log"}`, `{"kind": "points",
/// "points"}` or `{"kind": "levels", "levels"}` — `tolerance`, `note`, and whether it is
/// `free` by default), `level` (`{"kind": "own"}` or `{"kind": "solved", "key"}`), `search`
/// (`scan` or `atmosphere`) and the `base` spec whose other parameters are held.
fn fit_space_json(f: &skylum::models::FitSpace) -> Value {
    use skylum::models::{FitLevel, FitScan, FitSearch};
    serde_json::json!({
        "params": f.params.iter().enumerate().map(|(i, p)| serde_json::json!({
            "key": p.key,
            "min": p.min,
            "max": p.max,
            "scan": match p.scan {
                FitScan::Step { step, log } => serde_json::json!({"kind": "step", "step": step, "log": log}),
                FitScan::Points(v) => serde_json::json!({"kind": "points", "points": v}),
                FitScan::Levels(v) => serde_json::json!({"kind": "levels", "levels": v}),
            },
            "tolerance": p.tolerance,
            "note": p.note,
            "free": i < f.default_free,
        })).collect::<Vec<_>>(),
        "level": match f.level {
            FitLevel::Own => serde_json::json!({"kind": "own"}),
            FitLevel::Solved { key } => serde_json::json!({"kind": "solved", "key": key}),
        },
        "search": match f.search {
            FitSearch::Scan => "scan",
            FitSearch::Atmosphere => "atmosphere",
        },
        "base": f.base,
    })
}

/// A parameter's domain as JSON: `{"kind": "number", "min", "min_open", "max", "max_open",
/// "integer"}` (`null` for no bound) or `{"kind": "choice", "choices": [...]}`.
fn domain_json(d: &skylum::models::Domain) -> Value {
    match *d {
        skylum::models::Domain::Number {
            min,
            min_open,
            max,
            max_open,
            integer,
        } => serde_json::json!({
            "kind": "number", "min": min, "min_open": min_open, "max": max,
            "max_open": max_open, "integer": integer,
        }),
        skylum::models::Domain::Choice(c) => serde_json::json!({"kind": "choice", "choices": c}),
    }
}

/// A fitted candidate as JSON: `spec`, `error`, `scale` (what `skylum fit --format json` prints).
pub fn candidate_json(c: &skylum::fit::Candidate) -> Value {
    serde_json::json!({
        "spec": c.model.spec(),
        "error": c.score.error,
        "scale": c.score.scale,
    })
}

/// One fit as JSON: the measure, the best candidate, the runner-up, and the better invalid
/// candidate with why it is invalid (as `skylum fit --format json` prints each fit).
pub fn fit_json(f: &skylum::fit::Fit) -> Value {
    serde_json::json!({
        "measure": f.measure.name(),
        "best": candidate_json(&f.best),
        "runner_up": f.runner_up.as_ref().map(candidate_json),
        "invalid_better": f.invalid_better.as_ref().map(|(c, why)| {
            let mut v = candidate_json(c);
            v["why"] = why.clone().into();
            v
        }),
    })
}

/// A model's spectral errors ([`skylum::spectral_error::SpectralErrors`]) as JSON: the measure,
/// the error and scale over all bands, Bruneton's RMSE (mW m^-2 sr^-1 nm^-1), the directions
/// compared and left out, and each band's.
pub fn spectral_errors_json(e: &skylum::spectral_error::SpectralErrors) -> Value {
    serde_json::json!({
        "measure": e.measure.name(),
        "error": e.error,
        "scale": e.scale,
        "rmse_mw": e.rmse_mw,
        "directions": e.directions,
        "excluded": e.excluded,
        "non_positive": e.non_positive,
        "bands": e.bands.iter().map(|b| serde_json::json!({
            "nm": b.nm, "error": b.error, "scale": b.scale, "rmse_mw": b.rmse_mw,
        })).collect::<Vec<_>>(),
    })
}
