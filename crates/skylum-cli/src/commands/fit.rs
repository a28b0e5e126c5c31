//! `skylum fit`: the parameters of a model that fit a sky best (a measured scan or a model).

use crate::cli_error::CliError;
use crate::measured_io::{self, MeasuredArgs};
use crate::sun_args::{degrees, SunRangeArgs};
use clap::ValueEnum;
use skylum::angles::Sun;
use skylum::fit::{fit_cie, fit_preetham, Candidate, Fit, Measure, Target};
use skylum::models::Model;
use skylum::perez::PerezForm;
use std::fmt::Write as _;
use std::io::Write;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// The model to fit: preetham (T), preetham-cie (T, CIE 2003 Perez form), or cie (type and Lz).
    #[arg(long, value_enum)]
    model: FitModel,
    /// What to fit to: a measured scan (a CSV file or a Kider et al. 2014 capture directory) or
    /// a model spec (e.g. cie:type=12,Lz=5000), evaluated on the equal-area grid.
    #[arg(long, value_name = "SPEC|PATH")]
    to: String,
    #[command(flatten)]
    sun: SunRangeArgs,
    #[command(flatten)]
    measured: MeasuredArgs,
    /// Which error to minimise: relative (free luminance scale), absolute, or both.
    #[arg(long, value_enum, default_value_t = Which::Both)]
    error: Which,
    /// Bands in cos Z of the equal-area grid for a model target.
    #[arg(long, value_name = "N", default_value_t = Target::DEFAULT_BANDS)]
    grid: usize,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Text)]
    format: Format,
}

#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq)]
enum FitModel {
    Preetham,
    PreethamCie,
    Cie,
}

#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq)]
enum Which {
    Relative,
    Absolute,
    Both,
}

#[derive(Clone, Copy, Debug, ValueEnum)]
enum Format {
    Text,
    Json,
}

/// The targets: one per sun for a model spec, one for a measured scan.
fn targets(args: &Args) -> Result<Vec<(Target, String)>, CliError> {
    if measured_io::exists(&args.to) {
        let given: Option<Sun> = if args.sun.sun_zenith.is_some()
            || args.sun.sun_azimuth.is_some()
            || args.sun.place.any()
        {
            let suns = args.sun.suns()?;
            if suns.len() != 1 {
                return Err(CliError::input(
                    "a measured scan has one sun: give --sun-zenith as one angle, not a range",
                ));
            }
            Some(suns[0])
        } else {
            None
        };
        let sky = measured_io::load(&args.to, &args.measured, given, &args.sun.place)?;
        let mut notes = sky.notes.clone();
        let t = Target::from_measured(&sky).map_err(|e| {
            CliError::input(format!(
                "{}: {e}; give --sun-zenith or --lat/--lon/--time",
                args.to
            ))
        })?;
        notes.insert(
            0,
            format!(
                "measured scan {}: {} samples used, {} left out (flagged bad or zero luminance); weights = nearest-sample solid angles",
                args.to,
                t.directions.len(),
                t.excluded
            ),
        );
        return Ok(vec![(t, notes.join("\n  "))]);
    }
    let model = Model::parse(&args.to).map_err(|e| {
        CliError::input(format!(
            "--to {}: not a file or directory, and not a model spec: {e}",
            args.to
        ))
    })?;
    if !(1..=2000).contains(&args.grid) {
        return Err(CliError::input(format!(
            "--grid {}: expected 1..=2000 bands",
            args.grid
        )));
    }
    let mut out = Vec::new();
    for sun in args.sun.suns()? {
        let sky = model.sky(sun)?;
        let t = Target::from_sky(model.spec(), &sky, args.grid);
        let note = format!(
            "model {} on {} equal-area cells ({} bands), weights = solid angle{}",
            model.spec(),
            4 * args.grid * args.grid,
            args.grid,
            if t.absolute { "" } else { "; relative only" }
        );
        out.push((t, note));
    }
    Ok(out)
}

fn candidate_text(c: &Candidate, measure: Measure, absolute: bool) -> String {
    let mut s = format!("{}  error {:.6}", c.model.spec(), c.score.error);
    if absolute && measure == Measure::Relative && matches!(c.model, Model::Preetham(_)) {
        let _ = write!(s, "  (luminance scale k = {:.4})", c.score.scale);
    }
    s
}

fn candidate_json(c: &Candidate) -> serde_json::Value {
    serde_json::json!({
        "spec": c.model.spec(),
        "error": c.score.error,
        "scale": c.score.scale,
    })
}

pub fn run(args: Args) -> Result<(), CliError> {
    let targets = targets(&args)?;
    let mut text = String::new();
    let mut json = Vec::new();
    let _ = writeln!(
        text,
        "model: {}\nerror: E = sqrt(sum w ln^2(L / (k M)) / sum w), w = solid angle; absolute: k = 1; relative: k free (least squares in ln L)",
        match args.model {
            FitModel::Preetham => "preetham (T searched over 1..20)",
            FitModel::PreethamCie => "preetham-cie (T searched over 1..20)",
            FitModel::Cie => "cie (16 types, Lz by least squares in ln L)",
        }
    );
    for (target, note) in &targets {
        let mut measures = match args.error {
            Which::Relative => vec![Measure::Relative],
            Which::Absolute => vec![Measure::Absolute],
            Which::Both => vec![Measure::Absolute, Measure::Relative],
        };
        if !target.absolute {
            if args.error == Which::Absolute {
                return Err(CliError::input(format!(
                    "--error absolute: the target {} is relative only; use --error relative",
                    target.name
                )));
            }
            measures.retain(|m| *m == Measure::Relative);
        }
        if args.model == FitModel::Cie && measures.len() == 2 {
            // Lz is fitted in both: the two errors coincide.
            measures = vec![Measure::Relative];
        }
        let _ = writeln!(
            text,
            "\ntarget: {}\n  sun: zenith {} deg, azimuth {} deg\n  {note}",
            target.name,
            degrees(target.sun.zenith()),
            degrees(target.sun.azimuth())
        );
        let mut fits: Vec<Fit> = Vec::new();
        for m in measures {
            let f = match args.model {
                FitModel::Preetham => fit_preetham(target, PerezForm::Original, m)?,
                FitModel::PreethamCie => fit_preetham(target, PerezForm::Cie2003, m)?,
                FitModel::Cie => fit_cie(target, m)?,
            };
            let label = match (args.model, m) {
                (FitModel::Cie, _) => "fit (Lz free)",
                (_, Measure::Absolute) => "absolute (k = 1)",
                (_, Measure::Relative) => "relative (k free)",
            };
            let _ = writeln!(text, "  {label}:");
            let _ = writeln!(
                text,
                "    best:      {}",
                candidate_text(&f.best, m, target.absolute)
            );
            match &f.runner_up {
                Some(r) => {
                    let _ = writeln!(
                        text,
                        "    runner-up: {}",
                        candidate_text(r, m, target.absolute)
                    );
                }
                None => {
                    let _ = writeln!(
                        text,
                        "    runner-up: none (one minimum of the error over T = 1..20)"
                    );
                }
            }
            if let Ok(sky) = f.best.model.sky(target.sun) {
                let mut log = skylum::diagnostics::DiagnosticLog::new();
                log.extend(sky.diagnostics());
                crate::commands::warn(&log);
            }
            fits.push(f);
        }
        json.push(serde_json::json!({
            "target": target.name,
            "sun_zenith_deg": degrees(target.sun.zenith()),
            "sun_azimuth_deg": degrees(target.sun.azimuth()),
            "samples": target.directions.len(),
            "excluded": target.excluded,
            "note": note,
            "fits": fits.iter().map(|f| serde_json::json!({
                "measure": f.measure.name(),
                "best": candidate_json(&f.best),
                "runner_up": f.runner_up.as_ref().map(candidate_json),
            })).collect::<Vec<_>>(),
        }));
    }
    let out = match args.format {
        Format::Text => text,
        Format::Json => serde_json::to_string_pretty(&serde_json::json!({
            "model": match args.model {
                FitModel::Preetham => "preetham",
                FitModel::PreethamCie => "preetham-cie",
                FitModel::Cie => "cie",
            },
            "error": "sqrt(sum w ln^2(L/(k M)) / sum w), w = solid angle; absolute k = 1, relative k free",
            "targets": json,
        }))
        .expect("json")
            + "\n",
    };
    std::io::stdout()
        .write_all(out.as_bytes())
        .map_err(|e| CliError::io("writing to standard output", e))
}
