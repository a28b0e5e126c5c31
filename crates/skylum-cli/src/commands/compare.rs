//! `skylum compare`: statistics of the ratio of two skies over the hemisphere.

use crate::cli_error::CliError;
use crate::commands::warn;
use crate::commands::{check_png, numbered};
use crate::sun_args::{degrees, SunRangeArgs};
use clap::ValueEnum;
use skylum::compare::{compare_skies, Comparison, DEFAULT_BANDS};
use skylum::diagnostics::DiagnosticLog;
use skylum::models::Model;
use std::fmt::Write as _;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// The numerator sky, as NAME[:key=value,...] (see `skylum models`).
    #[arg(long, value_name = "SPEC")]
    a: String,
    /// The denominator sky.
    #[arg(long, value_name = "SPEC")]
    b: String,
    #[command(flatten)]
    sun: SunRangeArgs,
    /// Bands in cos Z of the equal-area grid (times 4x as many azimuth steps).
    #[arg(long, value_name = "N", default_value_t = DEFAULT_BANDS)]
    grid: usize,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Text)]
    format: Format,
    /// Also draw the ratio a/b as a stereographic map (sun on the right, diverging scale) to
    /// this PNG; with several sun angles, one file each, named FILE-z<zenith>.png.
    #[arg(long, value_name = "FILE.png")]
    map: Option<std::path::PathBuf>,
    /// Diameter of the map, pixels.
    #[arg(long = "map-size", value_name = "PX", default_value_t = 400)]
    map_size: usize,
}

#[derive(Clone, Copy, Debug, ValueEnum)]
enum Format {
    Text,
    Csv,
    Json,
}

fn model(flag: &str, spec: &str) -> Result<Model, CliError> {
    Model::parse(spec).map_err(|e| CliError::input(format!("--{flag} {spec}: {e}")))
}

pub fn run(args: Args) -> Result<(), CliError> {
    let a = crate::cache::attach_if_cached(model("a", &args.a)?);
    let b = crate::cache::attach_if_cached(model("b", &args.b)?);
    if !(1..=2000).contains(&args.grid) {
        return Err(CliError::input(format!(
            "--grid {}: expected 1..=2000 bands",
            args.grid
        )));
    }
    let suns = args.sun.suns()?;
    // The physical sky at many sun angles: its tables once (cached) beat a solve per sun.
    let (a, b) = if suns.len() > 20 {
        (
            crate::cache::prepare(a, None)?,
            crate::cache::prepare(b, None)?,
        )
    } else {
        (a, b)
    };
    if let Some(m) = &args.map {
        check_png("--map", m)?;
        crate::commands::map::check_size(args.map_size)?;
    }
    let mut log = DiagnosticLog::new();
    let mut rows: Vec<Comparison> = Vec::new();
    for sun in &suns {
        let sa = a.sky(*sun)?;
        let sb = b.sky(*sun)?;
        log.extend(sa.diagnostics());
        log.extend(sb.diagnostics());
        let c = compare_skies(&sa, &sb, args.grid);
        if let Some(m) = &args.map {
            let file = numbered(m, suns.len() > 1, degrees(sun.zenith()));
            let grid = skylum::grid::PixelGrid::sky_map(
                skylum::projection::Projection::Stereographic,
                skylum::projection::Orientation::sun_right(sun.azimuth()),
                args.map_size,
            );
            let fa = skylum_render::skymap::evaluate(&sa, grid);
            let fb = skylum_render::skymap::evaluate(&sb, grid);
            let relative = c.quantity == skylum::compare::Quantity::Relative;
            let title = format!(
                "{} / {}{}  sun zenith {} deg",
                a.spec(),
                b.spec(),
                if relative { " (relative)" } else { "" },
                degrees(sun.zenith())
            );
            let (canvas, dscale, invalid) =
                skylum_render::measured_maps::ratio_map(&fa, &fb, relative, 1.0, &title);
            canvas
                .save_png(&file)
                .map_err(|e| CliError::input(e.to_string()))?;
            crate::say!(
                "wrote {} (ratio map, diverging scale 10^-{span}..10^{span}{})",
                file.display(),
                if invalid > 0 {
                    format!("; {invalid} pixels without a ratio, black")
                } else {
                    String::new()
                },
                span = dscale.span
            );
        }
        rows.push(c);
    }
    let quantity = if rows
        .iter()
        .all(|r| r.quantity == skylum::compare::Quantity::Absolute)
    {
        "absolute luminance (cd/m^2)"
    } else {
        "relative luminance L/Lz (at least one model is relative only)"
    };
    let cells = 4 * args.grid * args.grid;
    let f = |v: f64| format!("{v:.6}");
    let out = match args.format {
        Format::Text => {
            let mut s = format!(
                "a: {}\nb: {}\ncompared: {quantity}\ngrid: {cells} equal-area cells ({} bands in cos Z x {} azimuths), weights = solid angle\n",
                a.spec(),
                b.spec(),
                args.grid,
                4 * args.grid
            );
            s.push_str("sun_zenith  sun_azimuth  mean        median      p05         p95         min         max         rms_log     excluded\n");
            for r in &rows {
                let _ = write!(
                    s,
                    "{:<11} {:<12}",
                    degrees(r.sun.zenith()),
                    degrees(r.sun.azimuth())
                );
                match &r.stats {
                    Some(st) => {
                        let _ = writeln!(
                            s,
                            " {:<11} {:<11} {:<11} {:<11} {:<11} {:<11} {:<11} {}",
                            f(st.mean),
                            f(st.median),
                            f(st.p05),
                            f(st.p95),
                            f(st.min),
                            f(st.max),
                            f(st.rms_log),
                            st.excluded
                        );
                    }
                    None => s.push_str(" (no direction where both values are positive)\n"),
                }
            }
            s
        }
        Format::Csv => {
            let mut s = String::from(
                "sun_zenith_deg,sun_azimuth_deg,quantity,mean,median,p05,p95,min,max,rms_log,count,excluded\n",
            );
            for r in &rows {
                let st = r.stats;
                let g = |v: Option<f64>| v.map(|v| v.to_string()).unwrap_or_default();
                let _ = writeln!(
                    s,
                    "{},{},{},{},{},{},{},{},{},{},{},{}",
                    degrees(r.sun.zenith()),
                    degrees(r.sun.azimuth()),
                    r.quantity.name(),
                    g(st.map(|v| v.mean)),
                    g(st.map(|v| v.median)),
                    g(st.map(|v| v.p05)),
                    g(st.map(|v| v.p95)),
                    g(st.map(|v| v.min)),
                    g(st.map(|v| v.max)),
                    g(st.map(|v| v.rms_log)),
                    st.map(|v| v.count).unwrap_or(0),
                    st.map(|v| v.excluded).unwrap_or(cells),
                );
            }
            s
        }
        Format::Json => {
            let v = serde_json::json!({
                "a": a.spec(),
                "b": b.spec(),
                "compared": quantity,
                "grid": {"bands": args.grid, "azimuths": 4 * args.grid, "cells": cells,
                         "weights": "solid angle (equal-area cells)"},
                "rows": rows.iter().map(|r| serde_json::json!({
                    "sun_zenith_deg": degrees(r.sun.zenith()),
                    "sun_azimuth_deg": degrees(r.sun.azimuth()),
                    "quantity": r.quantity.name(),
                    "stats": r.stats.map(|st| serde_json::json!({
                        "mean": st.mean, "median": st.median, "p05": st.p05, "p95": st.p95,
                        "min": st.min, "max": st.max, "rms_log": st.rms_log,
                        "count": st.count, "excluded": st.excluded,
                    })),
                })).collect::<Vec<_>>(),
                "diagnostics": crate::commands::diagnostics_json(&log),
            });
            serde_json::to_string_pretty(&v).expect("json") + "\n"
        }
    };
    warn(&log);
    crate::commands::print(&out)
}
