//! `skylum report`: every model fitted to every measured capture, one offline HTML report with
//! its CSV and JSON (`skylum_render::report`).

use crate::cli_error::CliError;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use skylum::fit::Measure;
use skylum_render::report::ReportOptions;
use std::path::PathBuf;
use std::time::Instant;

#[derive(clap::Args, Debug)]
#[command(
    after_help = "Files in --out: index.html (the tables, the residual maps, the cuts and the \
    spectra), summary.csv (one row per capture and model), medians.csv, fits.csv (every fit: \
    spec, error, scale, runner-up), spectral.csv (per band), medians.md (the medians as a \
    Markdown table), report.json (every number), CAPTURE-residual-MODEL.png, \
    CAPTURE-vertical.svg, CAPTURE-almucantar.svg, CAPTURE-spectrum-N.svg.\n\nAll or nothing: the \
    files are written into a hidden folder .skylum-report-PID-N.partial inside --out and moved \
    into place at the end, index.html last; a failed or killed run leaves the previous report \
    as it was. The same captures and options give the same bytes."
)]
pub struct Args {
    /// The measured skies: a Kider et al. 2014 capture directory, a directory of captures, or a
    /// CSV scan (with its sun).
    #[arg(long, value_name = "PATH")]
    measured: String,
    /// The folder to write the report into (created if missing).
    #[arg(long, value_name = "DIR")]
    out: PathBuf,
    /// The models, comma-separated: any the catalogue declares fittable, or all.
    #[arg(
        long,
        value_name = "LIST|all",
        value_delimiter = ',',
        default_value = "all"
    )]
    models: Vec<String>,
    /// The error that ranks the models of each capture (every error is fitted and shown).
    #[arg(long, value_enum, default_value = "relative")]
    error: RankBy,
    /// The wavelengths of the spectral comparison (nm): FROM..TO:STEP or a list, or none. The
    /// default is Bruneton's (2017) 31 wavelengths within 360..720 nm, so that the RMSE can be
    /// set beside his.
    #[arg(long, value_name = "RANGE|none", default_value = "360..712.5:11.75")]
    spectral: String,
    /// Diameter of each residual map, pixels (64..=2000).
    #[arg(long, value_name = "PX", default_value_t = 260)]
    map_size: u32,
    #[command(flatten)]
    measured_args: crate::measured_io::MeasuredArgs,
}

#[derive(Clone, Copy, Debug, clap::ValueEnum)]
enum RankBy {
    Relative,
    Zenith,
    Absolute,
}

fn options(a: &Args) -> Result<ReportOptions, CliError> {
    let models = if a.models.len() == 1 && a.models[0] == "all" {
        skylum::models::fittable_names()
    } else {
        skylum_render::report::model_names(&a.models)
            .map_err(|e| CliError::input(format!("--models {e}, or all")))?
    };
    let spectral = if a.spectral.eq_ignore_ascii_case("none") {
        None
    } else {
        Some(crate::spectral_args::parse(&a.spectral)?)
    };
    let o = ReportOptions {
        models,
        spectral,
        rank_by: match a.error {
            RankBy::Relative => Measure::Relative,
            RankBy::Zenith => Measure::Zenith,
            RankBy::Absolute => Measure::Absolute,
        },
        map_px: a.map_size,
    };
    skylum_render::report::check(&o).map_err(CliError::input)?;
    Ok(o)
}

fn load(a: &Args) -> Result<Vec<skylum::measured::MeasuredSky>, CliError> {
    let p = std::path::Path::new(&a.measured);
    if !p.exists() {
        return Err(CliError::input(format!(
            "--measured {}: no such file or directory",
            a.measured
        )));
    }
    let place = crate::sun_args::PlaceTimeArgs {
        sun_algorithm: "spa".into(),
        ..Default::default()
    };
    let folder = p.is_dir() && !skylum_render::measured_io::is_capture(p);
    let scans = if folder {
        crate::measured_io::load_all(&a.measured, &a.measured_args, None, &place)?
    } else {
        vec![crate::measured_io::load(
            &a.measured,
            &a.measured_args,
            None,
            &place,
        )?]
    };
    if scans.is_empty() {
        return Err(CliError::input(format!(
            "--measured {}: no measured capture in it",
            a.measured
        )));
    }
    for s in &scans {
        skylum_render::report::target_of(s)
            .map_err(|e| CliError::input(format!("--measured {e}")))?;
    }
    Ok(scans)
}

pub fn run(args: Args) -> Result<(), CliError> {
    // Every option, the output folder and every capture are checked before any fit.
    let opts = options(&args)?;
    let scans = load(&args)?;
    crate::commands::figures::check_out_folder(&args.out)?;
    let start = Instant::now();
    let bar = ProgressBar::with_draw_target(Some(1), ProgressDrawTarget::stderr());
    bar.set_style(
        ProgressStyle::with_template("{msg:>8} [{bar:40}] {pos}/{len} {prefix}, {elapsed}")
            .expect("valid template")
            .progress_chars("=> "),
    );
    bar.set_prefix("models fitted");
    let report = skylum_render::report::compute(&scans, &opts, &|done, total, _what| {
        bar.set_length(total as u64);
        bar.set_position(done as u64);
        bar.set_message("fitting");
    })
    .map_err(CliError::input)?;
    bar.set_prefix("captures drawn");
    bar.set_position(0);
    let files = skylum_render::report::write(&args.out, &report, &|done, total, _what| {
        bar.set_length(total as u64);
        bar.set_position(done as u64);
        bar.set_message("drawing");
    })
    .map_err(|e| CliError::write(e.to_string()))?;
    bar.finish_and_clear();
    for c in &report.captures {
        if let Some(b) = c.best() {
            let spec = b
                .fit(opts.rank_by)
                .map(|f| f.best.model.spec())
                .unwrap_or_default();
            crate::say!(
                "{}: best {} ({} error {:.4})",
                c.scan.name,
                spec,
                opts.rank_by.name(),
                b.error(opts.rank_by)
            );
        }
    }
    crate::say!(
        "wrote the report of {} capture{} and {} models ({} files) to {} in {:.1} s",
        report.captures.len(),
        if report.captures.len() == 1 { "" } else { "s" },
        opts.models.len(),
        files.len(),
        args.out.join("index.html").display(),
        start.elapsed().as_secs_f64()
    );
    Ok(())
}
