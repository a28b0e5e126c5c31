//! `skylum sunlight`: direct normal, diffuse horizontal and global horizontal irradiance and
//! illuminance of a model with a sun (the physical sky).

use crate::cli_error::CliError;
use crate::commands::{parse_model, print, TextFormat};
use crate::sun_args::SunArgs;
use skylum::models::physical::atmosphere::{BANDS, N_BANDS};
use skylum::models::physical::Sunlight;
use std::fmt::Write as _;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// The model, e.g. physical:aod=0.1 (models with a spectral sun: physical).
    #[arg(long, value_name = "SPEC")]
    model: String,
    #[command(flatten)]
    sun: SunArgs,
    /// Also the spectral irradiances (W m^-2 nm^-1) at these wavelengths: 450,550,650 or
    /// 380..780:10.
    #[arg(long, value_name = "NM")]
    spectral: Option<String>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = TextFormat::Text)]
    format: TextFormat,
}

pub fn run(args: Args) -> Result<(), CliError> {
    let model = crate::cache::attach_if_cached(parse_model(&args.model)?);
    let nms = match &args.spectral {
        Some(t) => crate::spectral_args::parse(t)?,
        None => Vec::new(),
    };
    let sun = args.sun.sun()?;
    // Wavelengths before any work (a model without spectra has no sunlight either: refused
    // below, by the sky).
    if model.info().spectra.is_some() {
        crate::spectral_args::check(model.name(), &nms)?;
    }
    let sky = model.sky(sun)?;
    let Some(s) = sky.sunlight() else {
        return Err(CliError::input(format!(
            "--model {}: sunlight needs a model with a spectral sun and sky (physical)",
            args.model
        )));
    };
    let (total, lum, interp) = (Sunlight::irradiance, Sunlight::illuminance, Sunlight::at);
    let rows = s.named();
    let out = match args.format {
        TextFormat::Text => {
            let mut o = format!(
                "model {}\nsun zenith {} deg\nirradiance 360-830 nm (W/m^2), illuminance (lx):\n",
                model.spec(),
                crate::sun_args::degrees(sun.zenith())
            );
            for (name, e) in rows {
                let _ = write!(o, "  {name:<20} {:10.3} W/m^2 {:12.1} lx", total(e), lum(e));
                for &nm in &nms {
                    let _ = write!(o, "  E_{nm} {:.5}", interp(e, nm));
                }
                o.push('\n');
            }
            o
        }
        TextFormat::Json => {
            let mut v = serde_json::json!({
                "model": model.spec(),
                "sun_zenith_deg": crate::sun_args::degrees(sun.zenith()),
                "band_nm": [BANDS[0].0 - 5.0, BANDS[N_BANDS - 1].0 + 5.0],
            });
            for (name, e) in rows {
                let mut r = serde_json::json!({"irradiance": total(e), "illuminance": lum(e)});
                for &nm in &nms {
                    r[format!("E_{nm}")] = interp(e, nm).into();
                }
                v[name] = r;
            }
            serde_json::to_string_pretty(&v).expect("json") + "\n"
        }
    };
    print(&out)
}
