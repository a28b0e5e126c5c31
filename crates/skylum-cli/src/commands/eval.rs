//! `skylum eval`: a model in the directions of a CSV file.

use crate::cli_error::CliError;
use crate::commands::{diagnostics_json, parse_model, print, warn};
use crate::directions::read_directions;
use crate::sun_args::SunArgs;
use clap::ValueEnum;
use skylum::angles::SkyDirection;
use skylum::field::{directions_diagnostics, evaluate_directions, BulkSample};
use skylum::sample::SkySample;
use std::fmt::Write as _;
use std::path::PathBuf;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// The model, as NAME[:key=value,...], e.g. preetham:T=2.4 (see `skylum models`).
    #[arg(long, value_name = "SPEC")]
    model: String,
    #[command(flatten)]
    sun: SunArgs,
    /// CSV with a header naming zenith_deg and azimuth_deg; standard input when not given.
    #[arg(long, value_name = "FILE")]
    directions: Option<PathBuf>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Csv)]
    format: Format,
    /// Add spectral radiance columns L_<nm> (W m^-2 sr^-1 nm^-1) at these wavelengths:
    /// 450,550,650 or 380..780:10 (models with spectra: physical, preetham).
    #[arg(long, value_name = "NM")]
    spectral: Option<String>,
}

#[derive(Clone, Copy, Debug, ValueEnum)]
enum Format {
    Csv,
    Json,
}

/// The CSV header of `eval`'s output.
pub const HEADER: &str = "zenith_deg,azimuth_deg,gamma_deg,luminance,relative,x,y";

pub fn run(args: Args) -> Result<(), CliError> {
    let model = crate::cache::attach_if_cached(parse_model(&args.model)?);
    let sun = args.sun.sun()?;
    let nms = match &args.spectral {
        Some(t) => crate::spectral_args::parse(t)?,
        None => Vec::new(),
    };
    if !nms.is_empty() {
        crate::spectral_args::check(model.name(), &nms)?;
    }
    let sky = model.sky(sun)?;
    let input = match &args.directions {
        Some(path) => {
            let f = std::fs::File::open(path).map_err(|e| {
                CliError::input(format!("--directions {}: cannot open: {e}", path.display()))
            })?;
            read_directions(std::io::BufReader::new(f), &path.display().to_string())?
        }
        None => read_directions(std::io::stdin().lock(), "<stdin>")?,
    };
    // The bulk path (the model matched once, directions in parallel), as the Python package's
    // `Sky.eval` uses: both give the same bits for the same directions.
    let dirs: Vec<SkyDirection> = input.iter().map(|d| d.direction).collect();
    let mut bulk = vec![BulkSample::default(); dirs.len()];
    evaluate_directions(&sky, &dirs, &mut bulk);
    let diagnostics = directions_diagnostics(&sky, &dirs, &bulk);
    let samples: Vec<SkySample> = bulk.iter().map(BulkSample::to_sample).collect();
    let gammas: Vec<f64> = input
        .iter()
        .map(|d| sun.gamma_to(&d.direction).0.to_degrees())
        .collect();
    let spectra: Vec<Vec<f64>> = if nms.is_empty() {
        Vec::new()
    } else {
        dirs.iter()
            .map(|d| crate::spectral_args::values(&sky, d, &nms))
            .collect()
    };
    let opt = |v: Option<f64>| v.map(|v| v.to_string()).unwrap_or_default();
    let out = match args.format {
        Format::Csv => {
            let mut s = String::with_capacity(64 * (input.len() + 1));
            s.push_str(HEADER);
            for &nm in &nms {
                s.push(',');
                s.push_str(&crate::spectral_args::column(nm));
            }
            s.push('\n');
            for (k, ((d, smp), g)) in input.iter().zip(&samples).zip(&gammas).enumerate() {
                let _ = write!(
                    s,
                    "{},{},{},{},{},{},{}",
                    d.zenith_deg,
                    d.azimuth_deg,
                    g,
                    opt(smp.luminance),
                    smp.relative,
                    opt(smp.chromaticity.map(|c| c[0])),
                    opt(smp.chromaticity.map(|c| c[1])),
                );
                if let Some(l) = spectra.get(k) {
                    for v in l {
                        let _ = write!(s, ",{v}");
                    }
                }
                s.push('\n');
            }
            s
        }
        Format::Json => {
            let rows: Vec<_> = input
                .iter()
                .zip(&samples)
                .zip(&gammas)
                .enumerate()
                .map(|(k, ((d, smp), g))| {
                    let mut row = serde_json::json!({
                        "zenith_deg": d.zenith_deg,
                        "azimuth_deg": d.azimuth_deg,
                        "gamma_deg": g,
                        "luminance": smp.luminance,
                        "relative": smp.relative,
                        "x": smp.chromaticity.map(|c| c[0]),
                        "y": smp.chromaticity.map(|c| c[1]),
                    });
                    if let Some(l) = spectra.get(k) {
                        for (nm, v) in nms.iter().zip(l) {
                            row[crate::spectral_args::column(*nm)] = (*v).into();
                        }
                    }
                    row
                })
                .collect();
            let z = sky.zenith();
            let v = serde_json::json!({
                "model": model.spec(),
                "sun_zenith_deg": crate::sun_args::degrees(sun.zenith()),
                "sun_azimuth_deg": crate::sun_args::degrees(sun.azimuth()),
                "zenith_luminance": z.luminance,
                "samples": rows,
                "diagnostics": diagnostics_json(&diagnostics),
            });
            serde_json::to_string_pretty(&v).expect("json") + "\n"
        }
    };
    warn(&diagnostics);
    print(&out)
}
