//! `skylum figures`: every figure of the review, regenerated.

use crate::cli_error::CliError;
use crate::commands::map::parse_projection;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use skylum_render::figures::{render_all, FigureOptions};
use std::path::PathBuf;
use std::time::Instant;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// The output folder (created if missing; existing files of the same names are replaced,
    /// nothing else is touched).
    #[arg(long, value_name = "DIR")]
    out: PathBuf,
    /// Sun zenith angles of the sheet columns, degrees, comma separated.
    #[arg(
        long,
        value_name = "DEG,...",
        value_delimiter = ',',
        allow_negative_numbers = true
    )]
    sun_zeniths: Option<Vec<f64>>,
    /// Turbidities of the rows of Figs. 6 and 7, comma separated.
    #[arg(
        long,
        value_name = "T,...",
        value_delimiter = ',',
        allow_negative_numbers = true
    )]
    turbidities: Option<Vec<f64>>,
    /// Diameter of each circle in the sheets, pixels.
    #[arg(long, value_name = "PX")]
    circle_size: Option<usize>,
    /// Projection of the circles.
    #[arg(long, value_name = "P", default_value = "stereographic")]
    projection: String,
    /// Turbidity of Fig. 3.
    #[arg(long, value_name = "T", allow_negative_numbers = true)]
    cut_turbidity: Option<f64>,
    /// Sun zenith angle of Fig. 3, degrees.
    #[arg(long, value_name = "DEG", allow_negative_numbers = true)]
    cut_sun_zenith: Option<f64>,
    /// Turbidity of Preetham and Hosek-Wilkie in the model comparison sheets.
    #[arg(long, value_name = "T", allow_negative_numbers = true)]
    models_turbidity: Option<f64>,
    /// Ground albedo of Hosek-Wilkie in the model comparison sheets, 0..=1.
    #[arg(long, value_name = "A", allow_negative_numbers = true)]
    hosek_albedo: Option<f64>,
    /// The band of CIE absolute luminance, MIN..MAX of Dv/Ev in Kittler & Darula's eq. 12.
    #[arg(long, value_name = "MIN..MAX")]
    cie_dv_ev: Option<String>,
    /// Measured scans for Fig. 2 and the measured line of Fig. 3: CSV files or Kider et al. 2014
    /// capture directories, or a directory holding capture directories (repeatable). Fig. 3 is
    /// then drawn at the sun zenith of the scan nearest 72 deg unless --cut-sun-zenith is given.
    #[arg(long, value_name = "PATH")]
    measured: Vec<String>,
    #[command(flatten)]
    measured_args: crate::measured_io::MeasuredArgs,
}

/// Every scan named by `--measured`: a CSV, a capture directory, or a directory of captures.
fn load_measured(a: &Args) -> Result<Vec<skylum::measured::MeasuredSky>, CliError> {
    let place = crate::sun_args::PlaceTimeArgs {
        sun_algorithm: "spa".into(),
        ..Default::default()
    };
    let opts = crate::measured_io::options(&a.measured_args, None, &place)?;
    let mut out = Vec::new();
    for path in &a.measured {
        let p = std::path::Path::new(path);
        if p.is_dir() && !skylum_render::measured_io::is_capture(p) {
            out.extend(
                skylum_render::measured_io::load_all(p, &opts)
                    .map_err(|e| CliError::input(format!("--measured {e}")))?,
            );
        } else {
            out.push(crate::measured_io::load(
                path,
                &a.measured_args,
                None,
                &place,
            )?);
        }
    }
    Ok(out)
}

fn options(a: &Args) -> Result<FigureOptions, CliError> {
    let mut o = FigureOptions::default();
    if let Some(v) = &a.sun_zeniths {
        if v.is_empty()
            || v.iter()
                .any(|z| !(z.is_finite() && (0.0..=90.0).contains(z)))
        {
            return Err(CliError::input(format!(
                "--sun-zeniths {v:?}: expected one or more angles in 0..=90 deg"
            )));
        }
        o.sun_zeniths_deg = v.clone();
    }
    if let Some(v) = &a.turbidities {
        if v.is_empty() || v.iter().any(|t| !(t.is_finite() && *t >= 1.0)) {
            return Err(CliError::input(format!(
                "--turbidities {v:?}: expected one or more turbidities >= 1"
            )));
        }
        o.turbidities = v.clone();
    }
    if let Some(px) = a.circle_size {
        if !(8..=2048).contains(&px) {
            return Err(CliError::input(format!(
                "--circle-size {px}: expected 8..=2048 pixels"
            )));
        }
        o.circle_px = px;
    }
    o.projection = parse_projection(&a.projection)?;
    if let Some(t) = a.cut_turbidity {
        if !(t.is_finite() && t >= 1.0) {
            return Err(CliError::input(format!(
                "--cut-turbidity {t}: expected >= 1"
            )));
        }
        o.cut_turbidity = t;
    }
    if let Some(z) = a.cut_sun_zenith {
        if !(z.is_finite() && (0.0..=90.0).contains(&z)) {
            return Err(CliError::input(format!(
                "--cut-sun-zenith {z}: expected 0..=90 deg"
            )));
        }
        o.cut_sun_zenith_deg = z;
    }
    if let Some(t) = a.models_turbidity {
        if !(t.is_finite() && (1.0..=10.0).contains(&t)) {
            return Err(CliError::input(format!(
                "--models-turbidity {t}: expected 1..=10 (the range of Hosek-Wilkie)"
            )));
        }
        o.models_turbidity = t;
    }
    if let Some(al) = a.hosek_albedo {
        if !(al.is_finite() && (0.0..=1.0).contains(&al)) {
            return Err(CliError::input(format!(
                "--hosek-albedo {al}: expected 0..=1"
            )));
        }
        o.hosek_albedo = al;
    }
    if let Some(b) = &a.cie_dv_ev {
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
    }
    Ok(o)
}

pub fn run(args: Args) -> Result<(), CliError> {
    let mut opts = options(&args)?;
    opts.measured = load_measured(&args)?;
    if args.cut_sun_zenith.is_none() {
        let near =
            skylum_render::measured_maps::nearest_scan(&opts.measured, opts.cut_sun_zenith_deg);
        if let Some(z) = near.and_then(|s| s.sun).map(|s| s.zenith().to_degrees()) {
            opts.cut_sun_zenith_deg = (z * 100.0).round() / 100.0;
        }
    }
    if args.out.exists() && !args.out.is_dir() {
        return Err(CliError::input(format!(
            "--out {}: exists and is not a folder",
            args.out.display()
        )));
    }
    std::fs::create_dir_all(&args.out).map_err(|e| {
        CliError::input(format!(
            "--out {}: cannot create the folder: {e}",
            args.out.display()
        ))
    })?;
    let start = Instant::now();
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
    .map_err(|e| CliError::input(e.to_string()))?;
    bar.finish_and_clear();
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
