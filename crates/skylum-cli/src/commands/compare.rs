//! `skylum compare`: statistics of the ratio of two skies over the hemisphere.

use crate::cli_error::CliError;
use crate::commands::warn;
use crate::commands::{check_png, numbered};
use crate::sun_args::{degrees, SunRangeArgs};
use clap::ValueEnum;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use skylum::compare::{compare_skies_as, Comparison, Quantity, DEFAULT_BANDS};
use skylum::diagnostics::DiagnosticLog;
use skylum::models::Model;
use skylum_render::output::OutputSet;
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
    /// What to compare: auto (absolute when both skies are absolute, else zenith), absolute
    /// (cd/m^2), zenith (each sky divided by its own zenith luminance: how the review compares
    /// relative maps), or relative (the shape only: b scaled by the free factor k that makes the
    /// weighted mean log ratio 0, as the relative fit error of `fit`).
    #[arg(long, value_enum, default_value_t = ErrorChoice::Auto)]
    error: ErrorChoice,
    /// Compare spectral radiance at these wavelengths (nm), e.g. 400..700:10 or 450,550,650
    /// (increasing, each once), for two models with spectra (physical, preetham, hosek): the
    /// log-RMS error of --error in each band and over all bands (auto = absolute; relative:
    /// one free scale per band, and one for all bands together), with Bruneton's (2017)
    /// spectral RMSE beside it in mW m^-2 sr^-1 nm^-1 (every cell and wavelength counted once,
    /// absolute radiance, no scale). Not with --map.
    #[arg(long, value_name = "RANGE")]
    spectral: Option<String>,
    /// Most sun angles of a --sun-zenith range.
    #[arg(long = "max-sun-angles", value_name = "N", default_value_t = MAX_SUN_ANGLES)]
    max_sun_angles: usize,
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

/// Default of `--max-sun-angles` (0..90:0.1 is 901).
pub const MAX_SUN_ANGLES: usize = 1000;

/// Grid cells times sun angles above which a progress bar is shown (about 2 s).
const PROGRESS_CELLS: u64 = 20_000_000;

#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq)]
enum ErrorChoice {
    Auto,
    Absolute,
    Zenith,
    Relative,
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
    if suns.len() > args.max_sun_angles {
        return Err(CliError::input(format!(
            "--sun-zenith {}: {} sun angles, more than --max-sun-angles {}; use a coarser step, or raise --max-sun-angles",
            args.sun.sun_zenith.as_deref().unwrap_or(""),
            suns.len(),
            args.max_sun_angles
        )));
    }
    let spectral = match &args.spectral {
        Some(text) => Some(spectral_grid(&args, text, &a, &b)?),
        None => None,
    };
    if let Some(m) = &args.map {
        check_png("--map", m)?;
        crate::commands::map::check_size(args.map_size)?;
        crate::commands::map::check_map_memory("--map-size", args.map_size, 2)?;
    }
    if let Some(m) = &args.map {
        for sun in &suns {
            let file = numbered(m, suns.len() > 1, degrees(sun.zenith()));
            skylum_render::output::check_output("--map", &file).map_err(CliError::input)?;
        }
    }
    // The physical sky at many sun angles: its tables once (cached) beat a solve per sun.
    let (a, b) = if suns.len() > 20 {
        (
            crate::cache::prepare(a, None)?,
            crate::cache::prepare(b, None)?,
        )
    } else {
        (a, b)
    };
    // Every sun's skies, and the quantity, before any work.
    let mut pairs = Vec::with_capacity(suns.len());
    for sun in &suns {
        let at = |flag: &str, spec: String, e: skylum::Error| {
            CliError::input(format!(
                "--{flag} {spec} at sun zenith {} deg: {e}",
                degrees(sun.zenith())
            ))
        };
        let sa = a.sky(*sun).map_err(|e| at("a", a.spec(), e))?;
        let sb = b.sky(*sun).map_err(|e| at("b", b.spec(), e))?;
        let absolute = sa.zenith().luminance.is_some() && sb.zenith().luminance.is_some();
        if args.error == ErrorChoice::Absolute && !absolute {
            return Err(CliError::input(format!(
                "--error absolute: {} is relative only (no zenith luminance); use --error zenith or relative",
                if sa.zenith().luminance.is_none() { a.spec() } else { b.spec() }
            )));
        }
        pairs.push((sa, sb, absolute));
    }
    if let Some(nms) = spectral {
        return run_spectral(&args, &a, &b, &pairs, &nms);
    }
    let cells = 4 * (args.grid as u64) * (args.grid as u64);
    let bar = (cells * suns.len() as u64 > PROGRESS_CELLS).then(|| {
        let b =
            ProgressBar::with_draw_target(Some(suns.len() as u64), ProgressDrawTarget::stderr());
        b.set_style(
            ProgressStyle::with_template(
                "comparing [{bar:40}] {pos}/{len} sun angles, {elapsed} ({eta} left)",
            )
            .expect("valid template")
            .progress_chars("=> "),
        );
        b
    });
    let mut log = DiagnosticLog::new();
    let mut rows: Vec<Comparison> = Vec::new();
    let mut set = OutputSet::new();
    let mut written = Vec::new();
    for (sun, (sa, sb, absolute)) in suns.iter().zip(&pairs) {
        log.extend(sa.diagnostics());
        log.extend(sb.diagnostics());
        let q = match args.error {
            ErrorChoice::Auto if *absolute => Quantity::Absolute,
            ErrorChoice::Auto | ErrorChoice::Zenith => Quantity::Zenith,
            ErrorChoice::Absolute => Quantity::Absolute,
            ErrorChoice::Relative => Quantity::Relative,
        };
        let c = compare_skies_as(sa, sb, args.grid, q).expect("checked above");
        if let Some(m) = &args.map {
            let file = numbered(m, suns.len() > 1, degrees(sun.zenith()));
            let grid = skylum::grid::PixelGrid::sky_map(
                skylum::projection::Projection::Stereographic,
                skylum::projection::Orientation::sun_right(sun.azimuth()),
                args.map_size,
            );
            let fa = skylum_render::skymap::evaluate_fast(sa, grid);
            let fb = skylum_render::skymap::evaluate_fast(sb, grid);
            let relative =
                c.quantity == Quantity::Zenith || (c.quantity == Quantity::Relative && !absolute);
            let title = skylum_render::measured_maps::ratio_title(
                &a.spec(),
                &b.spec(),
                c.quantity,
                c.scale,
                sun.zenith(),
            );
            let (canvas, dscale, invalid) =
                skylum_render::measured_maps::ratio_map(&fa, &fb, relative, c.scale, &title);
            set.write(&file, |tmp| canvas.save_png(tmp).map_err(|e| e.to_string()))
                .map_err(|e| {
                    CliError::io(
                        "writing the ratio maps",
                        std::io::Error::other(e.to_string()),
                    )
                })?;
            written.push(format!(
                "wrote {} (ratio map, diverging scale 10^-{span}..10^{span}{})",
                file.display(),
                if invalid > 0 {
                    format!("; {invalid} pixels without a ratio, black")
                } else {
                    String::new()
                },
                span = dscale.span
            ));
        }
        rows.push(c);
        if let Some(b) = &bar {
            b.inc(1);
        }
    }
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    set.commit().map_err(|e| {
        CliError::io(
            "writing the ratio maps",
            std::io::Error::other(e.to_string()),
        )
    })?;
    for w in written {
        crate::say!("{w}");
    }
    let quantity = match rows.first().map(|r| r.quantity) {
        Some(Quantity::Absolute) => "absolute luminance (cd/m^2)".to_string(),
        Some(Quantity::Relative) => "the shape only: a / (k b), k free (the weighted mean of ln(a / (k b)) is 0; k per sun angle in the rows)".to_string(),
        _ => format!(
            "luminance relative to each sky's zenith, (a / a_z) / (b / b_z){}",
            if args.error == ErrorChoice::Auto { " (at least one model is relative only)" } else { "" }
        ),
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
            // Through the one CSV writer; numbers at full precision (a file is read back by
            // programs).
            use skylum_render::output::{format_number, Precision};
            let g = |v: Option<f64>| {
                v.map(|v| format_number(v, Precision::Full))
                    .unwrap_or_default()
            };
            let table: Vec<Vec<String>> = rows
                .iter()
                .map(|r| {
                    let st = r.stats;
                    vec![
                        format_number(degrees(r.sun.zenith()), Precision::Full),
                        format_number(degrees(r.sun.azimuth()), Precision::Full),
                        r.quantity.name().to_string(),
                        format_number(r.scale, Precision::Full),
                        g(st.map(|v| v.mean)),
                        g(st.map(|v| v.median)),
                        g(st.map(|v| v.p05)),
                        g(st.map(|v| v.p95)),
                        g(st.map(|v| v.min)),
                        g(st.map(|v| v.max)),
                        g(st.map(|v| v.rms_log)),
                        st.map(|v| v.count).unwrap_or(0).to_string(),
                        st.map(|v| v.excluded).unwrap_or(cells).to_string(),
                    ]
                })
                .collect();
            skylum_render::output::csv_table(
                &[
                    "sun_zenith_deg",
                    "sun_azimuth_deg",
                    "quantity",
                    "scale_k",
                    "mean",
                    "median",
                    "p05",
                    "p95",
                    "min",
                    "max",
                    "rms_log",
                    "count",
                    "excluded",
                ],
                table,
            )
            .map_err(|e| CliError::io("writing the CSV", e))?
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
                    "scale_k": r.scale,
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

/// The wavelengths of `--spectral`, checked before any work: parsed, increasing, inside both
/// models' spectra ([`crate::spectral_args::check`]: an error naming the model and its range),
/// and within the values a comparison may hold; not with `--map`.
fn spectral_grid(args: &Args, text: &str, a: &Model, b: &Model) -> Result<Vec<f64>, CliError> {
    let nms = crate::spectral_args::parse(text)?;
    skylum::spectral_error::check_wavelengths(&nms)
        .map_err(|e| CliError::input(format!("--spectral {text}: {e}")))?;
    for (flag, m) in [("a", a), ("b", b)] {
        crate::spectral_args::check(m.name(), &nms).map_err(|e| {
            CliError::input(format!("--{flag} {} with --spectral {text}: {e}", m.spec()))
        })?;
    }
    if args.map.is_some() {
        return Err(CliError::input(format!(
            "--map with --spectral {text}: the map is of the luminance ratio; run compare without --spectral for it"
        )));
    }
    let values = 4 * args.grid * args.grid * nms.len();
    if values > skylum::spectral_error::MAX_SPECTRAL_VALUES {
        return Err(CliError::input(format!(
            "--grid {} with --spectral {text}: {} cells x {} wavelengths = {values} values, more than {}; use a coarser --grid or fewer wavelengths",
            args.grid,
            4 * args.grid * args.grid,
            nms.len(),
            skylum::spectral_error::MAX_SPECTRAL_VALUES
        )));
    }
    Ok(nms)
}

/// `compare --spectral`: a's spectra on the equal-area grid are the target, b the model
/// ([`skylum::spectral_error`]), so that the scale k is a factor on b, as in the luminance
/// comparison.
fn run_spectral(
    args: &Args,
    a: &Model,
    b: &Model,
    pairs: &[(skylum::models::Sky, skylum::models::Sky, bool)],
    nms: &[f64],
) -> Result<(), CliError> {
    use skylum::fit::Measure;
    use skylum::spectral_error::{spectral_errors, SpectralErrors, SpectralTarget};
    use skylum_render::json::json_number;
    use skylum_render::output::{format_number, Precision};
    let measure = match args.error {
        ErrorChoice::Auto | ErrorChoice::Absolute => Measure::Absolute,
        ErrorChoice::Zenith => Measure::Zenith,
        ErrorChoice::Relative => Measure::Relative,
    };
    let mut log = DiagnosticLog::new();
    let mut rows: Vec<(skylum::angles::Sun, SpectralErrors)> = Vec::with_capacity(pairs.len());
    for (sa, sb, _) in pairs {
        log.extend(sa.diagnostics());
        log.extend(sb.diagnostics());
        let fail = |e: skylum::Error| {
            CliError::input(format!(
                "--spectral at sun zenith {} deg: {e}",
                degrees(sa.sun().zenith())
            ))
        };
        let target = SpectralTarget::from_sky(a.spec(), sa, nms, args.grid).map_err(fail)?;
        rows.push((
            sa.sun(),
            spectral_errors(&target, sb, measure).map_err(fail)?,
        ));
    }
    let cells = 4 * args.grid * args.grid;
    let range = if nms.len() == 1 {
        format!("{} nm", format_number(nms[0], Precision::Full))
    } else {
        format!(
            "{}..{} nm",
            format_number(nms[0], Precision::Full),
            format_number(nms[nms.len() - 1], Precision::Full)
        )
    };
    let compared = format!(
        "spectral radiance (W m^-2 sr^-1 nm^-1, each model's own spectra) at {} wavelengths, {range}",
        nms.len()
    );
    let error = match measure {
        Measure::Absolute => "absolute: RMS of ln(a / b), solid-angle weighted".to_string(),
        Measure::Zenith => "zenith: RMS of ln((a / a_z) / (b / b_z)), each band divided by its own zenith, solid-angle weighted".to_string(),
        _ => "relative: RMS of ln(a / (k b)), k free per band (and one k over all bands), solid-angle weighted".to_string(),
    };
    let rmse =
        "Bruneton 2017: sqrt(mean (b - a)^2) over every cell and wavelength, mW m^-2 sr^-1 nm^-1";
    let note = |e: &SpectralErrors| {
        (e.non_positive > 0).then(|| {
            format!(
                "{} model values not finite and positive: their bands' log error is inf",
                e.non_positive
            )
        })
    };
    let out = match args.format {
        Format::Text => {
            let f = |v: f64| format!("{v:.6}");
            let mut s = format!(
                "a: {}\nb: {}\ncompared: {compared}\nerror: {error}\nrmse: {rmse}\ngrid: {cells} equal-area cells ({} bands in cos Z x {} azimuths), weights = solid angle\n",
                a.spec(),
                b.spec(),
                args.grid,
                4 * args.grid
            );
            for (sun, e) in &rows {
                let _ = writeln!(
                    s,
                    "\nsun_zenith {} deg, sun_azimuth {} deg: {} directions, {} excluded",
                    degrees(sun.zenith()),
                    degrees(sun.azimuth()),
                    e.directions,
                    e.excluded
                );
                if let Some(n) = note(e) {
                    let _ = writeln!(s, "note: {n}");
                }
                s.push_str("band_nm     rms_log     scale_k     rmse_mW\n");
                for band in &e.bands {
                    let _ = writeln!(
                        s,
                        "{:<11} {:<11} {:<11} {:.3}",
                        format_number(band.nm, Precision::Full),
                        f(band.error),
                        f(band.scale),
                        band.rmse_mw
                    );
                }
                let _ = writeln!(
                    s,
                    "{:<11} {:<11} {:<11} {:.3}",
                    "all",
                    f(e.error),
                    f(e.scale),
                    e.rmse_mw
                );
            }
            s
        }
        Format::Csv => {
            let g = |v: f64| format_number(v, Precision::Full);
            let mut table = Vec::new();
            for (sun, e) in &rows {
                let row = |band: String, err: f64, k: f64, r: f64| {
                    vec![
                        g(degrees(sun.zenith())),
                        g(degrees(sun.azimuth())),
                        band,
                        measure.name().to_string(),
                        g(err),
                        g(k),
                        g(r),
                        e.directions.to_string(),
                        e.excluded.to_string(),
                        e.non_positive.to_string(),
                    ]
                };
                for band in &e.bands {
                    table.push(row(g(band.nm), band.error, band.scale, band.rmse_mw));
                }
                table.push(row("all".into(), e.error, e.scale, e.rmse_mw));
            }
            skylum_render::output::csv_table(
                &[
                    "sun_zenith_deg",
                    "sun_azimuth_deg",
                    "band_nm",
                    "error",
                    "rms_log",
                    "scale_k",
                    "rmse_mw_m2_sr_nm",
                    "count",
                    "excluded",
                    "non_positive",
                ],
                table,
            )
            .map_err(|e| CliError::io("writing the CSV", e))?
        }
        Format::Json => {
            let n = |v: f64| json_number(v, Precision::Full);
            let v = serde_json::json!({
                "a": a.spec(),
                "b": b.spec(),
                "compared": compared,
                "error": measure.name(),
                "error_definition": error,
                "rmse_definition": rmse,
                "wavelengths_nm": nms,
                "grid": {"bands": args.grid, "azimuths": 4 * args.grid, "cells": cells,
                         "weights": "solid angle (equal-area cells)"},
                "rows": rows.iter().map(|(sun, e)| serde_json::json!({
                    "sun_zenith_deg": degrees(sun.zenith()),
                    "sun_azimuth_deg": degrees(sun.azimuth()),
                    "count": e.directions,
                    "excluded": e.excluded,
                    "non_positive": e.non_positive,
                    "bands": e.bands.iter().map(|band| serde_json::json!({
                        "nm": band.nm,
                        "rms_log": n(band.error),
                        "scale_k": n(band.scale),
                        "rmse_mw": n(band.rmse_mw),
                    })).collect::<Vec<_>>(),
                    "all": {"rms_log": n(e.error), "scale_k": n(e.scale), "rmse_mw": n(e.rmse_mw)},
                    "note": note(e),
                })).collect::<Vec<_>>(),
                "diagnostics": crate::commands::diagnostics_json(&log),
            });
            serde_json::to_string_pretty(&v).expect("json") + "\n"
        }
    };
    warn(&log);
    crate::commands::print(&out)
}
