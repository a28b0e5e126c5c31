//! `skylum zenith`: a model's zenith luminance and chromaticity.

use crate::cli_error::CliError;
use crate::commands::{diagnostics_json, json_number, json_optional, json_text, parse_model, warn};
use crate::commands::{print, text_table, PrecisionArg, TextFormat};
use crate::sun_args::SunArgs;
use skylum::diagnostics::DiagnosticLog;
use skylum::models::AbsoluteScale;
use skylum_render::output::format_number;

#[derive(clap::Args, Debug)]
#[command(after_help = "\
The model's diagnostics are printed once, as warnings on standard error (in JSON they are also
in the \"diagnostics\" array). \"absolute_scale\" in JSON is absolute, relative-only or invalid
(a zenith formula outside its stated range for this sun, with the reason); a luminance of null
means not available, and NaN/inf are the strings \"NaN\", \"inf\", \"-inf\".")]
pub struct Args {
    /// The model, as NAME[:key=value,...], e.g. preetham:T=2.4 (see `skylum models`).
    #[arg(long, value_name = "SPEC")]
    model: String,
    #[command(flatten)]
    sun: SunArgs,
    /// Output format: text or json.
    #[arg(long, value_enum, default_value_t = TextFormat::Text)]
    format: TextFormat,
    #[command(flatten)]
    precision: PrecisionArg,
}

pub fn run(args: Args) -> Result<(), CliError> {
    let model = parse_model(&args.model)?;
    let sun = args.sun.sun()?;
    let sky = model.sky(sun)?;
    let p = args.precision.precision;
    let z = sky.zenith();
    let scale = sky.absolute_scale();
    let mut log = DiagnosticLog::new();
    log.extend(sky.diagnostics());
    let sun_z = crate::sun_args::degrees(sun.zenith());
    let sun_a = crate::sun_args::degrees(sun.azimuth());
    let out = match args.format {
        TextFormat::Text => {
            let f = |v: f64| format_number(v, p);
            let lum = match (&scale, z.luminance) {
                (AbsoluteScale::Invalid { .. }, Some(l)) => {
                    format!("{} cd/m^2 (not valid for this sun: see the warning)", f(l))
                }
                (AbsoluteScale::Invalid { .. }, None) => {
                    "not available for this sun (see the warning)".to_string()
                }
                (_, Some(l)) => format!("{} cd/m^2", f(l)),
                (_, None) => "none: the model is relative only".to_string(),
            };
            let mut rows = vec![
                ["model:".to_string(), model.spec()],
                [
                    "sun:".into(),
                    format!("zenith {} deg, azimuth {} deg", f(sun_z), f(sun_a)),
                ],
                ["zenith luminance:".into(), lum],
            ];
            if let Some([x, y]) = z.chromaticity {
                rows.push([
                    "zenith chromaticity:".into(),
                    format!("x {} y {}", f(x), f(y)),
                ]);
            }
            let n = log.entries().len();
            rows.push([
                "diagnostics:".into(),
                if n == 0 {
                    "none".into()
                } else {
                    format!("{n} (printed as warnings on standard error)")
                },
            ]);
            text_table(&rows, &[])
        }
        TextFormat::Json => {
            let (kind, problem) = match &scale {
                AbsoluteScale::Absolute(_) => ("absolute", None),
                AbsoluteScale::RelativeOnly => ("relative-only", None),
                AbsoluteScale::Invalid { reason, .. } => ("invalid", Some(reason.clone())),
            };
            json_text(&serde_json::json!({
                "model": model.spec(),
                "sun_zenith_deg": json_number(sun_z, p),
                "sun_azimuth_deg": json_number(sun_a, p),
                "luminance": json_optional(z.luminance, p),
                "absolute_scale": kind,
                "absolute_scale_problem": problem,
                "x": json_optional(z.chromaticity.map(|c| c[0]), p),
                "y": json_optional(z.chromaticity.map(|c| c[1]), p),
                "diagnostics": diagnostics_json(&log),
            }))
        }
    };
    print(&out)?;
    warn(&log);
    Ok(())
}
