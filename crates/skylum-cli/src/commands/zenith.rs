//! `skylum zenith`: a model's zenith luminance and chromaticity.

use crate::cli_error::CliError;
use crate::commands::{diagnostics_json, parse_model, warn};
use crate::commands::{print, TextFormat};
use crate::sun_args::SunArgs;
use skylum::diagnostics::DiagnosticLog;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// The model, as NAME[:key=value,...], e.g. preetham:T=2.4 (see `skylum models`).
    #[arg(long, value_name = "SPEC")]
    model: String,
    #[command(flatten)]
    sun: SunArgs,
    /// Output format.
    #[arg(long, value_enum, default_value_t = TextFormat::Text)]
    format: TextFormat,
}

pub fn run(args: Args) -> Result<(), CliError> {
    let model = parse_model(&args.model)?;
    let sun = args.sun.sun()?;
    let sky = model.sky(sun)?;
    let z = sky.zenith();
    let mut log = DiagnosticLog::new();
    log.extend(sky.diagnostics());
    let out = match args.format {
        TextFormat::Text => {
            let mut s = format!(
                "model: {}\nsun: zenith {} deg, azimuth {} deg\n",
                model.spec(),
                crate::sun_args::degrees(sun.zenith()),
                crate::sun_args::degrees(sun.azimuth())
            );
            match z.luminance {
                Some(l) => s.push_str(&format!("zenith luminance: {l} cd/m^2\n")),
                None => s.push_str("zenith luminance: (none: the model is relative only)\n"),
            }
            if let Some([x, y]) = z.chromaticity {
                s.push_str(&format!("zenith chromaticity: x {x} y {y}\n"));
            }
            s.push_str(&format!("diagnostics: {}\n", log.entries().len()));
            for line in log.lines() {
                s.push_str(&format!("  {line}\n"));
            }
            s
        }
        TextFormat::Json => {
            let v = serde_json::json!({
                "model": model.spec(),
                "sun_zenith_deg": crate::sun_args::degrees(sun.zenith()),
                "sun_azimuth_deg": crate::sun_args::degrees(sun.azimuth()),
                "luminance": z.luminance,
                "x": z.chromaticity.map(|c| c[0]),
                "y": z.chromaticity.map(|c| c[1]),
                "diagnostics": diagnostics_json(&log),
            });
            serde_json::to_string_pretty(&v).expect("json") + "\n"
        }
    };
    warn(&log);
    print(&out)
}
