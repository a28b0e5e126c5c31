//! `skylum fit`: the parameters of a model that fit a sky best (a measured scan or a model).

use crate::cli_error::CliError;
use crate::commands::numbered;
use crate::measured_io::{self, MeasuredArgs};
use crate::sun_args::{degrees, SunRangeArgs};
use clap::ValueEnum;
use skylum::angles::Sun;
use skylum::fit::{fit_cie, fit_preetham, Candidate, Fit, Measure, Target};
use skylum::models::Model;
use skylum::perez::PerezForm;
use std::fmt::Write as _;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// The model to fit: preetham (T), preetham-cie (T, CIE 2003 Perez form), cie (type and
    /// Lz), or physical (aod).
    #[arg(long, value_enum)]
    model: FitModel,
    /// With --model physical: the atmosphere whose aod is fitted (its other parameters stay).
    #[arg(long, value_name = "SPEC", default_value = "physical")]
    physical_base: String,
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
    /// Draw the residual target / (k model) of the best fit (relative fit when made) as a
    /// stereographic map to this PNG: dots for a measured scan, pixels for a model target. With
    /// several sun angles, one file each, named FILE-z<zenith>.png.
    #[arg(long = "residual-map", value_name = "FILE.png")]
    residual_map: Option<std::path::PathBuf>,
    /// Draw the solar-vertical cut of the best fit against the target to this PNG or SVG
    /// (measured samples within 12 deg of azimuth of the solar vertical).
    #[arg(long, value_name = "FILE.png|FILE.svg")]
    cut: Option<std::path::PathBuf>,
    /// Diameter of the residual map, pixels.
    #[arg(long = "map-size", value_name = "PX", default_value_t = 400)]
    map_size: usize,
}

/// Azimuth tolerance for measured samples on the solar-vertical cut, degrees.
pub const CUT_TOLERANCE_DEG: f64 = 12.0;

struct TargetInfo {
    target: Target,
    note: String,
    measured: Option<skylum::measured::MeasuredSky>,
    sky: Option<skylum::models::Sky>,
}

#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq)]
enum FitModel {
    Preetham,
    PreethamCie,
    Cie,
    /// The physical sky's aerosol optical depth (the rest from --physical-base).
    Physical,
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
fn targets(args: &Args) -> Result<Vec<TargetInfo>, CliError> {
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
        return Ok(vec![TargetInfo {
            target: t,
            note: notes.join("\n  "),
            measured: Some(sky),
            sky: None,
        }]);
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
        out.push(TargetInfo {
            target: t,
            note,
            measured: None,
            sky: Some(sky),
        });
    }
    Ok(out)
}

fn candidate_text(c: &Candidate, measure: Measure, absolute: bool) -> String {
    let mut s = format!("{}  error {:.6}", c.model.spec(), c.score.error);
    if let Model::Preetham(p) = &c.model {
        let (lo, hi) = skylum::fit::TURBIDITY_SEARCH;
        if p.turbidity() <= lo || p.turbidity() >= hi {
            let _ = write!(s, "  (at the end of the search range {lo}..{hi})");
        }
    }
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
            FitModel::Physical => "physical (aod at 550 nm searched over 0..2)",
        }
    );
    if let Some(m) = &args.residual_map {
        crate::commands::check_png("--residual-map", m)?;
        crate::commands::map::check_size(args.map_size)?;
    }
    if let Some(c) = &args.cut {
        let ext = c
            .extension()
            .and_then(|e| e.to_str())
            .map(|e| e.to_ascii_lowercase());
        if ext.as_deref() != Some("png") && ext.as_deref() != Some("svg") {
            return Err(CliError::input(format!(
                "--cut {}: give a file name ending in .png or .svg",
                c.display()
            )));
        }
    }
    let many = targets.len() > 1;
    for info in &targets {
        let (target, note) = (&info.target, &info.note);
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
                FitModel::Physical => {
                    let base = match crate::commands::parse_model(&args.physical_base)? {
                        Model::Physical(p) => p,
                        _ => {
                            return Err(CliError::input(format!(
                                "--physical-base {}: a physical model spec",
                                args.physical_base
                            )))
                        }
                    };
                    skylum::models::physical::fit::fit_aod(target, &base, m)?
                }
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
        if let Some(f) = fits.last() {
            pictures(&args, info, f, many)?;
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
                FitModel::Physical => "physical",
            },
            "error": "sqrt(sum w ln^2(L/(k M)) / sum w), w = solid angle; absolute k = 1, relative k free",
            "targets": json,
        }))
        .expect("json")
            + "\n",
    };
    crate::commands::print(&out)
}

/// The residual map and the solar-vertical cut of one fit, as requested.
fn pictures(args: &Args, info: &TargetInfo, f: &Fit, many: bool) -> Result<(), CliError> {
    use skylum_render::measured_maps::{
        ratio_map, residual_map, solar_vertical_angle, solar_vertical_cut, Dot,
    };
    if args.residual_map.is_none() && args.cut.is_none() {
        return Ok(());
    }
    let t = &info.target;
    let z = degrees(t.sun.zenith());
    let model_sky = f.best.model.sky(t.sun)?;
    let k = f.best.score.scale;
    let relative = !t.absolute;
    let model_value = |s: &skylum::sample::SkySample| {
        if relative {
            s.relative
        } else {
            s.luminance.unwrap_or(s.relative)
        }
    };
    let title = format!(
        "{} / ({}{})  sun zenith {z:.2} deg",
        t.name,
        if k != 1.0 && k.is_finite() && matches!(f.best.model, Model::Preetham(_)) {
            format!("{k:.4} x ")
        } else {
            String::new()
        },
        f.best.model.spec()
    );
    let grid = skylum::grid::PixelGrid::sky_map(
        skylum::projection::Projection::Stereographic,
        skylum::projection::Orientation::sun_right(t.sun.azimuth()),
        args.map_size,
    );
    // CIE fits carry their Lz in the spec (k is that Lz): their own luminance is already scaled.
    let k_model = if matches!(f.best.model, Model::Cie(_)) && t.absolute {
        1.0
    } else {
        k
    };
    if let Some(path) = &args.residual_map {
        let file = numbered(path, many, z);
        let written = if let Some(m) = &info.measured {
            let dots: Vec<Dot> = m
                .samples
                .iter()
                .map(|s| {
                    let mv = model_value(&model_sky.sample(&s.direction));
                    Dot {
                        zenith: s.direction.zenith(),
                        azimuth: s.direction.azimuth(),
                        value: s.luminance / (k_model * mv),
                        bad: s.bad.is_some() || s.luminance <= 0.0,
                    }
                })
                .collect();
            let (c, scale) =
                residual_map(grid, &dots, Some((t.sun.zenith(), t.sun.azimuth())), &title);
            c.save_png(&file)
                .map_err(|e| CliError::input(e.to_string()))?;
            scale.span
        } else {
            let target_sky = info.sky.as_ref().expect("a model target has its sky");
            let fa = skylum_render::skymap::evaluate(target_sky, grid);
            let fb = skylum_render::skymap::evaluate(&model_sky, grid);
            let (c, scale, _) = ratio_map(&fa, &fb, relative, k_model, &title);
            c.save_png(&file)
                .map_err(|e| CliError::input(e.to_string()))?;
            scale.span
        };
        crate::say!(
            "wrote {} (residual map, diverging scale 10^-{written}..10^{written})",
            file.display()
        );
    }
    if let Some(path) = &args.cut {
        let file = numbered(path, many, z);
        let (points, name) = if let Some(m) = &info.measured {
            let tol = CUT_TOLERANCE_DEG.to_radians();
            let pts: Vec<(f64, f64)> = m
                .usable()
                .filter_map(|(s, _)| {
                    solar_vertical_angle(&s.direction, t.sun.azimuth(), tol)
                        .map(|a| (a, s.luminance))
                })
                .collect();
            (
                pts,
                format!(
                    "measured: {} (samples within {CUT_TOLERANCE_DEG} deg of the solar vertical)",
                    m.name
                ),
            )
        } else {
            let target_sky = info.sky.as_ref().expect("a model target has its sky");
            let pts: Vec<(f64, f64)> = (0..=360)
                .map(|s| {
                    let a = -90.0 + 0.5 * s as f64;
                    let az = if a < 0.0 {
                        t.sun.azimuth() + std::f64::consts::PI
                    } else {
                        t.sun.azimuth()
                    };
                    let d = skylum::angles::SkyDirection::new(a.abs().to_radians(), az)
                        .expect("on the hemisphere");
                    (a, model_value(&target_sky.sample(&d)))
                })
                .collect();
            (pts, format!("target: {}", t.name))
        };
        let plot = solar_vertical_cut(
            &model_sky,
            &format!(
                "fit: {}{}",
                f.best.model.spec(),
                if k_model != 1.0 {
                    format!(" x {k_model:.4}")
                } else {
                    String::new()
                }
            ),
            k_model,
            relative,
            &points,
            &name,
            &format!(
                "solar vertical, sun zenith {z:.2} deg ({} fit)",
                f.measure.name()
            ),
        );
        let svg = file
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("svg"));
        if svg {
            plot.save_svg(&file, (900, 560))
        } else {
            plot.save_png(&file, (900, 560))
        }
        .map_err(|e| CliError::input(e.to_string()))?;
        crate::say!("wrote {} (solar-vertical cut)", file.display());
    }
    Ok(())
}
