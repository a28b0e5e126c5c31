//! `skylum radiance`: a skylum sky as a Radiance scene description (`FILE.rad` with its
//! `FILE.dat` and `FILE.cal`), for `oconv`, `rpict` and `rtrace`.

use crate::cli_error::CliError;
use crate::commands::{parse_model, warn};
use crate::sun_args::SunArgs;
use skylum::diagnostics::DiagnosticLog;
use skylum_radiance::scene::{scene, SceneOptions};
use std::path::PathBuf;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// The model, as NAME[:key=value,...] with an absolute level (e.g. cie:type=12,Dv=20000).
    #[arg(long, value_name = "SPEC")]
    model: String,
    #[command(flatten)]
    sun_position: SunArgs,
    /// Direct normal illuminance of the sun, lx (default: the model's own sun: Preetham's
    /// attenuated sun for preetham, the direct beam for physical, the Perez 1990 direct
    /// efficacy for perez:dni=..., dnv for perez:dnv=...; other models have no sun unless
    /// given). 0 leaves the sun out.
    #[arg(long, value_name = "LX")]
    sun_dnv: Option<f64>,
    /// Ground reflectance, 0..=1 (default: the model's ground albedo where it has one, as
    /// physical and hosek do, else 0.2).
    #[arg(long, value_name = "RHO")]
    ground_reflectance: Option<f64>,
    /// Grid step of the sky data, degrees (0 < step <= 10), in zenith angle and azimuth.
    #[arg(long, value_name = "DEG", default_value_t = 1.0)]
    resolution: f64,
    /// The scene file, FILE.rad; FILE.dat and FILE.cal are written next to it.
    #[arg(short = 'o', long = "output", value_name = "FILE.rad")]
    output: PathBuf,
}

pub fn run(args: Args) -> Result<(), CliError> {
    skylum_render::output::check_extension("-o", &args.output, &["rad"])
        .map_err(CliError::input)?;
    for ext in ["rad", "dat", "cal"] {
        skylum_render::output::check_output("-o", &args.output.with_extension(ext))
            .map_err(CliError::input)?;
    }
    if let Some(v) = args.sun_dnv {
        if !(v.is_finite() && v >= 0.0) {
            return Err(CliError::input(format!(
                "--sun-dnv {v}: expected a direct normal illuminance >= 0 lx"
            )));
        }
    }
    let model = parse_model(&args.model)?;
    let sun = args.sun_position.sun()?;
    let sky = model.sky(sun)?;
    let mut log = DiagnosticLog::new();
    log.extend(sky.diagnostics());
    warn(&log);
    let stem = args
        .output
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "sky".into());
    let opts = SceneOptions::for_sky(
        &sky,
        model.spec(),
        stem.clone(),
        args.sun_dnv,
        args.ground_reflectance,
        args.resolution,
    )?;
    let sun_dnv = opts.sun_dnv;
    let files = scene(&sky, &opts)
        .map_err(|e| CliError::input(format!("--model/--resolution/--ground-reflectance: {e}")))?;
    // The three files as one unit, the scene last.
    let mut set = skylum_render::output::OutputSet::new();
    for (ext, text) in [
        ("dat", &files.dat),
        ("cal", &files.cal),
        ("rad", &files.rad),
    ] {
        set.text(&args.output.with_extension(ext), text)
            .map_err(|e| CliError::write(e.to_string()))?;
    }
    set.commit().map_err(|e| CliError::write(e.to_string()))?;
    crate::say!(
        "wrote {} with {stem}.dat and {stem}.cal (sky {:.0} lx horizontal{})",
        args.output.display(),
        files.sky_illuminance,
        match sun_dnv {
            Some(v) if v > 0.0 => format!(", sun {v:.0} lx direct normal"),
            _ => ", no sun".into(),
        }
    );
    Ok(())
}
