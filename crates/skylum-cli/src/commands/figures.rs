//! `skylum figures`: every figure of the review, regenerated.

use crate::cli_error::CliError;
use crate::commands::map::parse_projection;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use skylum_render::figures::{render_all, FigureOptions};
use std::path::PathBuf;
use std::time::Instant;

/// The projection names `--projection` takes (shown by `--help`).
fn projection_names() -> [&'static str; 4] {
    skylum::projection::Projection::ALL.map(|(_, n)| n)
}

#[derive(clap::Args, Debug)]
#[command(
    after_help = "CSV files: one header, RFC 4180 quoting; numbers at full precision, an \
    empty cell where a value is not available, inf/NaN (with a warning on standard error) where \
    a value is not finite.\n\nAll or nothing: the files are written into a hidden folder \
    .skylum-figures-PID-N.partial inside --out and moved into place at the end, index.html \
    last; a failed or killed run leaves the previous files as they were."
)]
pub struct Args {
    /// The output folder (created if missing; existing files of the same names are replaced,
    /// nothing else is touched).
    #[arg(long, value_name = "DIR")]
    out: PathBuf,
    /// Sun zenith angles of the sheet columns (Figs. 4-7), degrees, comma separated.
    #[arg(
        long,
        value_name = "DEG,...",
        value_delimiter = ',',
        allow_negative_numbers = true,
        default_value = "15,30,45,60,75,85"
    )]
    sun_zeniths: Vec<f64>,
    /// Turbidities of the rows of Figs. 6 and 7, comma separated.
    #[arg(
        long,
        value_name = "T,...",
        value_delimiter = ',',
        allow_negative_numbers = true,
        default_value = "1.6,1.8,2,2.4,3,4,6,10"
    )]
    turbidities: Vec<f64>,
    /// Diameter of each circle in the sheets, pixels (8..=2048; the sheets of one colour scale
    /// must fit in the memory limit, --memory-limit).
    #[arg(long, value_name = "PX", default_value_t = 110)]
    circle_size: usize,
    /// Projection of the circles.
    #[arg(long, value_name = "P", default_value = "stereographic",
          value_parser = clap::builder::PossibleValuesParser::new(projection_names()))]
    projection: String,
    /// Turbidity of Fig. 3 (Preetham and the physical sky).
    #[arg(
        long,
        value_name = "T",
        allow_negative_numbers = true,
        default_value_t = 1.8
    )]
    cut_turbidity: f64,
    /// Sun zenith angle of Fig. 3, degrees, 0..=90 [default: 72, or with --measured the sun
    /// zenith of the scan nearest 72].
    #[arg(long, value_name = "DEG", allow_negative_numbers = true)]
    cut_sun_zenith: Option<f64>,
    /// Turbidity of Preetham, Hosek-Wilkie and the physical sky in the model comparison sheets,
    /// 1..=10.
    #[arg(
        long,
        value_name = "T",
        allow_negative_numbers = true,
        default_value_t = 2.4
    )]
    models_turbidity: f64,
    /// Ground albedo of Hosek-Wilkie and of the physical sky in the model comparison sheets, 0..=1.
    #[arg(
        long,
        value_name = "A",
        allow_negative_numbers = true,
        default_value_t = 0.1
    )]
    hosek_albedo: f64,
    /// The band of CIE absolute luminance (Figs. 3 and 5, the model sheets, the section-6
    /// table): MIN..MAX of Dv/Ev in Kittler & Darula's eq. 12. The review used Kittler & Darula
    /// 2006's recommended values, which skylum could not find; this band is a stated choice.
    #[arg(long, value_name = "MIN..MAX", default_value = "0.05..0.4")]
    cie_dv_ev: String,
    /// Measured scans for Fig. 2 and the measured line of Fig. 3: CSV files or Kider et al. 2014
    /// capture directories, or a directory holding capture directories (repeatable). Public
    /// captures: https://github.com/spectralskylight/sky-measurements-2014 (extract a
    /// data/DATE/RADIANCE/*.7z). Fig. 3 is then drawn at the sun zenith of the scan nearest 72
    /// deg unless --cut-sun-zenith is given.
    #[arg(long, value_name = "PATH")]
    measured: Vec<String>,
    #[command(flatten)]
    measured_args: crate::measured_io::MeasuredArgs,
}

/// A list as the user would type it: `30,95`.
fn typed(v: &[f64]) -> String {
    v.iter()
        .map(|x| x.to_string())
        .collect::<Vec<_>>()
        .join(",")
}

/// Every scan named by `--measured`: a CSV, a capture directory, or a directory of captures.
fn load_measured(a: &Args) -> Result<Vec<skylum::measured::MeasuredSky>, CliError> {
    load_scans(&a.measured, &a.measured_args)
}

/// Every scan of `paths` (CSV files, capture directories, directories of captures), read with
/// `args`'s options; the figures' and the report's `--measured`.
pub(crate) fn load_scans(
    paths: &[String],
    args: &crate::measured_io::MeasuredArgs,
) -> Result<Vec<skylum::measured::MeasuredSky>, CliError> {
    let place = crate::sun_args::PlaceTimeArgs {
        sun_algorithm: "spa".into(),
        ..Default::default()
    };
    let opts = crate::measured_io::options(args, None, &place)?;
    let mut out = Vec::new();
    for path in paths {
        let p = std::path::Path::new(path);
        if p.is_dir() && !skylum_render::measured_io::is_capture(p) {
            out.extend(
                skylum_render::measured_io::load_all(p, &opts)
                    .map_err(|e| CliError::input(format!("--measured {e}")))?,
            );
        } else {
            out.push(crate::measured_io::load(path, args, None, &place)?);
        }
    }
    Ok(out)
}

fn options(a: &Args) -> Result<FigureOptions, CliError> {
    let mut o = FigureOptions::default();
    let v = &a.sun_zeniths;
    if v.is_empty()
        || v.iter()
            .any(|z| !(z.is_finite() && (0.0..=90.0).contains(z)))
    {
        return Err(CliError::input(format!(
            "--sun-zeniths {}: expected one or more angles in 0..=90 deg",
            typed(v)
        )));
    }
    o.sun_zeniths_deg = v.clone();
    let v = &a.turbidities;
    if v.is_empty() || v.iter().any(|t| !(t.is_finite() && *t >= 1.0)) {
        return Err(CliError::input(format!(
            "--turbidities {}: expected one or more turbidities >= 1",
            typed(v)
        )));
    }
    o.turbidities = v.clone();
    let px = a.circle_size;
    if !(8..=2048).contains(&px) {
        return Err(CliError::input(format!(
            "--circle-size {px}: expected 8..=2048 pixels"
        )));
    }
    o.circle_px = px;
    o.projection = parse_projection(&a.projection)?;
    let t = a.cut_turbidity;
    if !(t.is_finite() && t >= 1.0) {
        return Err(CliError::input(format!(
            "--cut-turbidity {t}: expected >= 1"
        )));
    }
    o.cut_turbidity = t;
    if let Some(z) = a.cut_sun_zenith {
        if !(z.is_finite() && (0.0..=90.0).contains(&z)) {
            return Err(CliError::input(format!(
                "--cut-sun-zenith {z}: expected 0..=90 deg"
            )));
        }
        o.cut_sun_zenith_deg = z;
    }
    let t = a.models_turbidity;
    if !(t.is_finite() && (1.0..=10.0).contains(&t)) {
        return Err(CliError::input(format!(
            "--models-turbidity {t}: expected 1..=10 (the range of Hosek-Wilkie)"
        )));
    }
    o.models_turbidity = t;
    let al = a.hosek_albedo;
    if !(al.is_finite() && (0.0..=1.0).contains(&al)) {
        return Err(CliError::input(format!(
            "--hosek-albedo {al}: expected 0..=1"
        )));
    }
    o.hosek_albedo = al;
    let b = &a.cie_dv_ev;
    let bad = || {
        CliError::input(format!(
            "--cie-dv-ev {b}: expected MIN..MAX with 0 < MIN <= MAX, e.g. 0.05..0.4"
        ))
    };
    let (lo, hi) = b.split_once("..").ok_or_else(bad)?;
    let (lo, hi): (f64, f64) = (
        lo.trim().parse().map_err(|_| bad())?,
        hi.trim().parse().map_err(|_| bad())?,
    );
    if !(lo > 0.0 && hi >= lo && hi.is_finite()) {
        return Err(bad());
    }
    o.cie_dv_ev = (lo, hi);
    o.check().map_err(CliError::input)?;
    let (rel, abs) = o.circles_per_scale();
    crate::limits::check_memory(
        &format!(
            "--circle-size {px}: drawing the sheets of one colour scale ({} circles of {px} px for {} sun \
             zeniths and {} turbidities)",
            rel.max(abs),
            o.sun_zeniths_deg.len(),
            o.turbidities.len()
        ),
        o.peak_memory(),
    )?;
    Ok(o)
}

/// Checks `--out` before any work: a folder (created if missing) that takes new files.
pub(crate) fn check_out_folder(out: &std::path::Path) -> Result<(), CliError> {
    if out.exists() && !out.is_dir() {
        return Err(CliError::input(format!(
            "--out {}: exists and is not a folder",
            out.display()
        )));
    }
    std::fs::create_dir_all(out).map_err(|e| {
        CliError::input(format!(
            "--out {}: cannot create the folder: {e}",
            out.display()
        ))
    })?;
    skylum_render::output::check_output("--out", &out.join("index.html")).map_err(|e| {
        CliError::input(e.replace(
            &format!("--out {}", out.join("index.html").display()),
            &format!("--out {}", out.display()),
        ))
    })
}

pub fn run(args: Args) -> Result<(), CliError> {
    // Everything that can be checked is checked before the measured skies are read and before
    // any figure is drawn.
    let mut opts = options(&args)?;
    check_out_folder(&args.out)?;
    opts.measured = load_measured(&args)?;
    if args.cut_sun_zenith.is_none() {
        let near =
            skylum_render::measured_maps::nearest_scan(&opts.measured, opts.cut_sun_zenith_deg);
        if let Some(z) = near.and_then(|s| s.sun).map(|s| s.zenith().to_degrees()) {
            opts.cut_sun_zenith_deg = (z * 100.0).round() / 100.0;
        }
    }
    let start = Instant::now();
    // The model sheets' physical sky from the cache of its tables (computed, with a progress
    // bar, and stored there when missing), as `compare` and `fit` take it.
    for p in opts.physical_models() {
        if let skylum::models::Model::Physical(p) =
            crate::cache::prepare(skylum::models::Model::Physical(p), None)?
        {
            opts.physical_tables.extend(p.tables().cloned());
        }
    }
    let bar = ProgressBar::with_draw_target(Some(1), ProgressDrawTarget::stderr());
    bar.set_style(
        ProgressStyle::with_template("{msg:>8} [{bar:40}] {pos}/{len} circles and plots")
            .expect("valid template")
            .progress_chars("=> "),
    );
    let figs = render_all(&args.out, &opts, &|done, total, what| {
        bar.set_length(total as u64);
        bar.set_position(done as u64);
        bar.set_message(what.to_string());
    })
    .map_err(|e| CliError::write(e.to_string()))?;
    bar.finish_and_clear();
    for f in &figs {
        for w in &f.warnings {
            crate::say!("warning: {}: {w}", f.id);
        }
    }
    let n_diag: usize = figs.iter().map(|f| f.diagnostics.len()).sum();
    if n_diag > 0 {
        crate::say!(
            "note: {n_diag} model diagnostics (each naming its sky and sun zenith) are listed under \
             their figures in index.html"
        );
    }
    let n_files: usize = figs.iter().map(|f| 1 + f.files.len()).sum();
    crate::say!(
        "wrote {} figures ({} files) and index.html to {} in {:.2} s",
        figs.len(),
        n_files,
        args.out.display(),
        start.elapsed().as_secs_f64()
    );
    Ok(())
}
