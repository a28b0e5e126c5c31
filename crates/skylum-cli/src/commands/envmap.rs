//! `skylum envmap`: a sky (and its sun) as an HDR environment map for a renderer, in OpenEXR or
//! Radiance HDR, with the model, units and orientation in the file's metadata.

use crate::cli_error::CliError;
use crate::commands::{parse_model, warn};
use crate::sun_args::SunArgs;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use skylum::colour::White;
use skylum::sunlight::SunDisc;
use skylum_render::envmap::{
    self, Compression, Encoding, EnvMapError, EnvMapOptions, EnvMapRenderer, Ground, Layout,
    PixelRows, Units, MAX_SIDE,
};
use skylum_render::output;
use std::path::{Path, PathBuf};

#[derive(clap::Args, Debug)]
pub struct Args {
    /// The model, as NAME[:key=value,...], e.g. preetham:T=2.4 (see `skylum models`).
    #[arg(long, value_name = "SPEC")]
    model: String,
    #[command(flatten)]
    sun_position: SunArgs,
    /// Draw the sun: a disc of 0.533 deg. With a physical model, the model's own direct beam
    /// through its atmosphere; otherwise Preetham's attenuated solar spectrum (turbidity from a
    /// preetham model, or --sun-turbidity).
    #[arg(long = "sun")]
    sun_disc: bool,
    /// Leave the sky out: the sun alone (needs --sun).
    #[arg(long)]
    no_sky: bool,
    /// Turbidity of the sun's atmosphere for models without one (>= 1; not with a physical
    /// model, whose sun passes through its own atmosphere).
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
    /// White for models without colour (the CIE skies): D65 (x 0.3127, y 0.3290, the white of
    /// sRGB, so a D65 sky is R = G = B) or a daylight CCT in K (4000..=25000).
    #[arg(long, value_name = "W", default_value = "D65")]
    white: String,
    /// Units: radiance (W m^-2 sr^-1, XYZ / 683 lm/W), luminance (cd/m^2) or relative (Y =
    /// luminance / zenith luminance, 1 at the zenith). Default: radiance for a sky with an
    /// absolute scale, relative for one without (e.g. cie:type=12 without Lz=/Dv=). A sky
    /// without an absolute scale, or whose scale is not valid at this sun (zenith=kd or Tv= with
    /// the sun on the horizon, a zenith luminance that is not a positive finite number), is
    /// refused in radiance or luminance units: its pixels are never labelled absolute.
    #[arg(long, value_name = "U")]
    units: Option<String>,
    /// Colour encoding: srgb (linear Rec. 709), aces (ACES2065-1) or grey (luminance only).
    #[arg(long, value_name = "E", default_value = "srgb")]
    encoding: String,
    /// OpenEXR compression of the 32-bit float pixels: none, rle, zips, zip, piz (lossless) or
    /// pxr24 (floats rounded to 24 bits). Default rle: as fast as none, and the black ground
    /// costs next to nothing; zip or piz give the smallest files, slower. Not for .hdr.
    #[arg(long, value_name = "C")]
    compression: Option<String>,
    /// The output file, .exr or .hdr. Memory stays bounded at any size (rows are rendered and
    /// written in strips; the need is checked against --memory-limit); a map with a NaN or
    /// infinite pixel is refused (status 2) and nothing is written.
    /// The same command writes the same bytes.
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
    // Everything the user typed is checked before any work: names, sizes, the output's folder,
    // the model and the sun, and what the sky can give.
    let format = format_of(&args.output)?;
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
    let units = match args.units.as_deref() {
        None => None,
        Some(u) => Some(Units::from_name(u).ok_or_else(|| {
            CliError::input(format!(
                "--units {u}: expected radiance, luminance or relative"
            ))
        })?),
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
    let compression = match (args.compression.as_deref(), format) {
        (None, _) => Compression::default(),
        (Some(c), Format::Hdr) => {
            return Err(CliError::input(format!(
                "--compression {c}: applies to .exr files only (a .hdr is written flat)"
            )))
        }
        (Some(c), Format::Exr) => Compression::from_name(c).ok_or_else(|| {
            CliError::input(format!(
                "--compression {c}: expected {}",
                Compression::ALL.map(|c| c.name()).join(", ")
            ))
        })?,
    };
    if args.no_sky && !args.sun_disc {
        return Err(CliError::input(
            "--no-sky without --sun: nothing to draw; add --sun for the sun alone",
        ));
    }
    let mut opts = EnvMapOptions {
        layout,
        width,
        height,
        ground,
        white,
        units: units.unwrap_or_default(),
        encoding,
        include_sky: !args.no_sky,
    };
    opts.check()
        .map_err(|e| CliError::input(format!("--size/--layout: {e}")))?;
    // Memory: rows are rendered and written in strips, so the need is small at any size; it is
    // still checked against --memory-limit / SKYLUM_MEMORY_LIMIT like every command's.
    crate::limits::check_memory(
        &format!("--size {width}x{height}: the map, written in strips,"),
        envmap::streaming_memory_bytes(
            width,
            height,
            match format {
                Format::Exr => compression,
                Format::Hdr => Compression::None,
            },
        ),
    )?;
    output::check_output("-o", &args.output).map_err(CliError::input)?;
    let model = parse_model(&args.model)?;
    let sun = args.sun_position.sun()?;
    let sky = model.sky(sun)?;
    if units.is_none() {
        // A relative-only sky: relative units unless asked otherwise (then refused below).
        opts.units = Units::default_for(&sky);
    }
    let disc = if args.sun_disc {
        Some(sun_disc(&sky, &model.spec(), args.sun_turbidity)?)
    } else {
        None
    };
    let spec = model.spec();
    let renderer = EnvMapRenderer::new(&sky, &spec, disc.as_ref(), &opts)
        .map_err(|e| CliError::input(format!("--model {spec}: {e}")))?;
    warn(renderer.sky_diagnostics());
    // A bar for maps that take more than a moment (about 1 s per 16 Mpixel on 2 cores).
    let bar = (width * height >= 16 << 20).then(|| {
        let bar = ProgressBar::with_draw_target(Some(height as u64), ProgressDrawTarget::stderr());
        bar.set_style(
            ProgressStyle::with_template("envmap [{bar:40}] {pos}/{len} rows")
                .expect("valid template")
                .progress_chars("=> "),
        );
        bar
    });
    let progress = |done: usize, _total: usize| {
        if let Some(b) = &bar {
            b.set_position(done as u64);
        }
    };
    let written = match format {
        Format::Exr => envmap::write_exr(&renderer, &args.output, compression, progress),
        Format::Hdr => envmap::write_hdr(&renderer, &args.output, progress),
    };
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    let log = match written {
        Ok(log) => log,
        Err(EnvMapError::Write(e)) => return Err(e.into()),
        Err(e) => return Err(CliError::input(format!("--model {spec}: {e}"))),
    };
    warn(&log);
    crate::say!(
        "wrote {} ({width}x{height} {}{}, {})",
        args.output.display(),
        args.layout,
        match format {
            Format::Exr => format!(", {} compression", compression.name()),
            Format::Hdr => String::new(),
        },
        renderer
            .metadata()
            .iter()
            .find(|(k, _)| k == "units")
            .map(|(_, v)| v.as_str())
            .unwrap_or("")
    );
    Ok(())
}

/// The sun for `--sun`: a Preetham sun of `--sun-turbidity` where one is given (and the sky
/// takes one), else the sky's own ([`skylum::models::Sky::own_sun_disc`]).
fn sun_disc(
    sky: &skylum::models::Sky,
    spec: &str,
    turbidity: Option<f64>,
) -> Result<SunDisc, CliError> {
    use skylum::models::SunDiscRefusal as R;
    sky.sun_disc_for(turbidity).map_err(|r| {
        CliError::input(match r {
            R::TurbidityNotTaken => format!(
                "--sun-turbidity with --model {spec}: the sun of this sky passes through the \
                 model's own atmosphere; leave --sun-turbidity out"
            ),
            R::BadTurbidity(e) => format!("--sun-turbidity: {e}"),
            R::OwnSun(e) => format!("--sun: {e}"),
            R::TurbidityNeeded => format!(
                "--sun with --model {spec}: give --sun-turbidity T (>= 1) for the sun's atmosphere"
            ),
        })
    })
}
