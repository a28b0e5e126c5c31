//! `skylum envmap`: a sky (and its sun) as an HDR environment map for a renderer, in OpenEXR or
//! Radiance HDR, with the model, units and orientation in the file's metadata.

use crate::cli_error::CliError;
use crate::commands::{parse_model, warn};
use crate::sun_args::SunArgs;
use skylum::colour::White;
use skylum::models::Model;
use skylum::sunlight::SunDisc;
use skylum_render::envmap::{self, Encoding, EnvMapOptions, Ground, Layout, Units, MAX_SIDE};
use std::path::{Path, PathBuf};

#[derive(clap::Args, Debug)]
pub struct Args {
    /// The model, as NAME[:key=value,...], e.g. preetham:T=2.4 (see `skylum models`).
    #[arg(long, value_name = "SPEC")]
    model: String,
    #[command(flatten)]
    sun_position: SunArgs,
    /// Draw the sun: a disc of 0.533 deg with Preetham's attenuated solar spectrum (turbidity
    /// from a preetham model, or --sun-turbidity).
    #[arg(long = "sun")]
    sun_disc: bool,
    /// Leave the sky out: the sun alone (needs --sun).
    #[arg(long)]
    no_sky: bool,
    /// Turbidity of the sun's atmosphere for models without one (>= 1).
    #[arg(long, value_name = "T")]
    sun_turbidity: Option<f64>,
    /// Layout: equirect (whole sphere, 2:1) or fisheye (equidistant, upper hemisphere, square).
    #[arg(long, value_name = "L", default_value = "equirect")]
    layout: String,
    /// Size WxH in pixels (1..=32768 each); default 2048x1024 (equirect) or 1024x1024 (fisheye).
    #[arg(long, value_name = "WxH")]
    size: Option<String>,
    /// Below the horizon: black, or constant:ALBEDO (a Lambertian ground lit by the sky).
    #[arg(long, value_name = "G", default_value = "black")]
    ground: String,
    /// White for models without colour (the CIE skies): D65 or a daylight CCT in K (4000..=25000).
    #[arg(long, value_name = "W", default_value = "D65")]
    white: String,
    /// Units: radiance (W m^-2 sr^-1, XYZ / 683 lm/W) or luminance (cd/m^2).
    #[arg(long, value_name = "U", default_value = "radiance")]
    units: String,
    /// Colour encoding: srgb (linear Rec. 709), aces (ACES2065-1) or grey (luminance only).
    #[arg(long, value_name = "E", default_value = "srgb")]
    encoding: String,
    /// The output file, .exr or .hdr.
    #[arg(short = 'o', long = "output", value_name = "FILE.exr|FILE.hdr")]
    output: PathBuf,
}

#[derive(Clone, Copy, PartialEq, Eq)]
enum Format {
    Exr,
    Hdr,
}

fn format_of(path: &Path) -> Result<Format, CliError> {
    match path
        .extension()
        .and_then(|e| e.to_str())
        .map(|e| e.to_ascii_lowercase())
        .as_deref()
    {
        Some("exr") => Ok(Format::Exr),
        Some("hdr") => Ok(Format::Hdr),
        _ => Err(CliError::input(format!(
            "-o {}: unknown file type; give a name ending in .exr (OpenEXR) or .hdr (Radiance HDR)",
            path.display()
        ))),
    }
}

/// Reads `WxH`, each side 1..=32768.
pub fn parse_size(text: &str) -> Result<(usize, usize), CliError> {
    let bad = || {
        CliError::input(format!(
            "--size {text}: expected WxH with each side 1..={MAX_SIDE} pixels, e.g. 2048x1024"
        ))
    };
    let (w, h) = text.split_once(['x', 'X']).ok_or_else(bad)?;
    let side = |s: &str| -> Result<usize, CliError> {
        let v: usize = s.trim().parse().map_err(|_| bad())?;
        if v == 0 || v > MAX_SIDE {
            return Err(bad());
        }
        Ok(v)
    };
    Ok((side(w)?, side(h)?))
}

pub fn run(args: Args) -> Result<(), CliError> {
    // Everything the user typed is checked before any work.
    let format = format_of(&args.output)?;
    skylum_render::output::check_output("-o", &args.output).map_err(CliError::input)?;
    let layout = Layout::from_name(&args.layout).ok_or_else(|| {
        CliError::input(format!(
            "--layout {}: unknown layout; valid: equirect, fisheye",
            args.layout
        ))
    })?;
    let (width, height) = match &args.size {
        Some(s) => parse_size(s)?,
        None => match layout {
            Layout::Equirect => (2048, 1024),
            Layout::Fisheye => (1024, 1024),
        },
    };
    let ground =
        Ground::parse(&args.ground).map_err(|e| CliError::input(format!("--ground: {e}")))?;
    let white = White::parse(&args.white).map_err(|e| CliError::input(format!("--white: {e}")))?;
    let units = match args.units.as_str() {
        "radiance" => Units::Radiance,
        "luminance" => Units::Luminance,
        u => {
            return Err(CliError::input(format!(
                "--units {u}: expected radiance or luminance"
            )))
        }
    };
    let encoding = match args.encoding.as_str() {
        "srgb" => Encoding::LinearSrgb,
        "aces" => Encoding::Aces,
        "grey" | "gray" => Encoding::Grey,
        e => {
            return Err(CliError::input(format!(
                "--encoding {e}: expected srgb, aces or grey"
            )))
        }
    };
    let opts = EnvMapOptions {
        layout,
        width,
        height,
        ground,
        white,
        units,
        encoding,
        include_sky: !args.no_sky,
    };
    if args.no_sky && !args.sun_disc {
        return Err(CliError::input(
            "--no-sky without --sun: nothing to draw; add --sun for the sun alone",
        ));
    }
    opts.check()
        .map_err(|e| CliError::input(format!("--size/--layout: {e}")))?;
    let model = parse_model(&args.model)?;
    let sun = args.sun_position.sun()?;
    let sky = model.sky(sun)?;
    let disc = if args.sun_disc {
        let t = match (&model, args.sun_turbidity) {
            (_, Some(t)) => t,
            (Model::Preetham(p), None) => p.turbidity(),
            _ => {
                return Err(CliError::input(format!(
                    "--sun with --model {}: give --sun-turbidity T (>= 1) for the sun's \
                     atmosphere",
                    model.spec()
                )))
            }
        };
        Some(
            SunDisc::preetham(sun, t)
                .map_err(|e| CliError::input(format!("--sun-turbidity: {e}")))?,
        )
    } else {
        None
    };
    let map = envmap::render(&sky, &model.spec(), disc.as_ref(), &opts)
        .map_err(|e| CliError::input(format!("--model {}: {e}", model.spec())))?;
    warn(&map.diagnostics);
    let written = match format {
        Format::Exr => envmap::write_exr(&map, &args.output),
        Format::Hdr => envmap::write_hdr(&map, &args.output),
    };
    written.map_err(|e| CliError::io("writing the map", std::io::Error::other(e.to_string())))?;
    crate::say!(
        "wrote {} ({width}x{height} {}, {})",
        args.output.display(),
        args.layout,
        map.metadata
            .iter()
            .find(|(k, _)| k == "units")
            .map(|(_, v)| v.as_str())
            .unwrap_or("")
    );
    Ok(())
}
