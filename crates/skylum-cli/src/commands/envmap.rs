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
    PixelRows, SunLight, SunMode, Units, MAX_SIDE,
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
    /// The sun: `--sun` (or `--sun disc`) draws it in the map, a disc of 0.533 deg; `--sun
    /// light` leaves it out of the map and writes it beside the map as FILE.sun.json, a light
    /// for the renderer (direction in skylum's, Mitsuba's, pbrt's and Blender's frames, solid
    /// angle, radiance, irradiance, spectrum; Mitsuba 3 `directional` as XML and dict, a pbrt-v4
    /// `distant` light, Blender's Sun strength). With a physical model, the model's own direct
    /// beam through its atmosphere; otherwise Preetham's attenuated solar spectrum (turbidity
    /// from a preetham model, or --sun-turbidity).
    #[arg(long = "sun", value_name = "disc|light", num_args = 0..=1, default_missing_value = "disc")]
    sun_disc: Option<String>,
    /// Spectral channels as well, one 32-bit float per wavelength (nm: 380..780:10 or
    /// 450,550,650), named S0.<nm>nm as Fichet et al. 2021 (JCGT 10(3)) lay out spectral
    /// OpenEXR: spectral radiance, W m^-2 sr^-1 nm^-1, beside the RGB. For models with spectra
    /// (physical, preetham), within their range; .exr only; units radiance.
    #[arg(long, value_name = "NM")]
    spectral: Option<String>,
    /// Leave the sky out: the sun alone (needs --sun).
    #[arg(long)]
    no_sky: bool,
    /// Turbidity of the sun's atmosphere for models without one (>= 1; not with a physical
    /// model, whose sun passes through its own atmosphere).
    #[arg(long, value_name = "T")]
    sun_turbidity: Option<f64>,
    /// Layout: equirect (whole sphere, 2:1), fisheye (equidistant, upper hemisphere, square) or
    /// equal-area (pbrt-v4's square equal-area octahedral map of the whole sphere, Clarberg
    /// 2008; what pbrt-v4's `infinite` light reads).
    #[arg(long, value_name = "L", default_value = "equirect")]
    layout: String,
    /// Size WxH in pixels (1..=32768 each); default 2048x1024 (equirect) or 1024x1024 (fisheye,
    /// equal-area; both square).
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
            "--layout {}: unknown layout; valid: equirect, fisheye, equal-area",
            args.layout
        ))
    })?;
    let (width, height) = match &args.size {
        Some(s) => parse_size(s)?,
        None => match layout {
            Layout::Equirect => (2048, 1024),
            Layout::Fisheye | Layout::EqualArea => (1024, 1024),
        },
    };
    let sun_mode = match args.sun_disc.as_deref() {
        None => SunChoice::None,
        Some("disc") => SunChoice::Disc,
        Some("light") => SunChoice::Light,
        Some(v) => {
            return Err(CliError::input(format!(
                "--sun {v}: expected disc (the sun drawn in the map; --sun alone) or light (the \
                 map without the sun, and the sun as a light in FILE.sun.json)"
            )))
        }
    };
    let nms = match &args.spectral {
        None => Vec::new(),
        Some(t) => {
            if format == Format::Hdr {
                return Err(CliError::input(format!(
                    "--spectral with -o {}: a Radiance HDR file holds RGB only; write an .exr",
                    args.output.display()
                )));
            }
            crate::spectral_args::parse(t)?
        }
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
    if args.no_sky && sun_mode == SunChoice::None {
        return Err(CliError::input(
            "--no-sky without --sun: nothing to draw; add --sun for the sun alone",
        ));
    }
    if args.no_sky && sun_mode == SunChoice::Light {
        return Err(CliError::input(
            "--no-sky with --sun light: the map would hold nothing (the sun goes to \
             FILE.sun.json); use --sun (disc) for the sun alone in the map",
        ));
    }
    if !nms.is_empty() && units.is_some_and(|u| u != Units::Radiance) {
        return Err(CliError::input(format!(
            "--spectral with --units {}: the spectral channels are spectral radiance (W m^-2 \
             sr^-1 nm^-1), so the map goes with --units radiance",
            args.units.as_deref().unwrap_or("")
        )));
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
        envmap::streaming_memory_bytes_spectral(
            width,
            height,
            match format {
                Format::Exr => compression,
                Format::Hdr => Compression::None,
            },
            nms.len(),
        ),
    )?;
    output::check_output("-o", &args.output).map_err(CliError::input)?;
    let sidecar = sidecar_path(&args.output);
    if sun_mode == SunChoice::Light {
        output::check_output("-o (its FILE.sun.json)", &sidecar).map_err(CliError::input)?;
    }
    let model = crate::cache::attach_if_cached(parse_model(&args.model)?);
    if !nms.is_empty() {
        // A model without spectra, or wavelengths outside them: refused before the sky is made.
        if model.info().spectra.is_none() {
            return Err(CliError::input(format!(
                "--spectral with --model {}: this model has no spectra; models with spectra: {}",
                model.spec(),
                skylum::models::catalogue()
                    .iter()
                    .filter(|m| m.spectra.is_some())
                    .map(|m| m.name)
                    .collect::<Vec<_>>()
                    .join(", ")
            )));
        }
        crate::spectral_args::check(model.name(), &nms)?;
    }
    let sun = args.sun_position.sun()?;
    let sky = model.sky(sun)?;
    if units.is_none() {
        // A relative-only sky: relative units unless asked otherwise (then refused below).
        opts.units = Units::default_for(&sky);
    }
    let disc = if sun_mode != SunChoice::None {
        Some(sun_disc(&sky, &model.spec(), args.sun_turbidity)?)
    } else {
        None
    };
    let spec = model.spec();
    let mode = match (&disc, sun_mode) {
        (Some(d), SunChoice::Disc) => SunMode::Disc(d),
        (Some(d), SunChoice::Light) => SunMode::Light(d),
        _ => SunMode::None,
    };
    let renderer = EnvMapRenderer::with(&sky, &spec, mode, &opts, &nms)
        .map_err(|e| CliError::input(format!("--model {spec}: {e}")))?;
    let light = match (&disc, sun_mode) {
        (Some(d), SunChoice::Light) => Some(
            SunLight::new(&sky, d, &opts)
                .map_err(|e| CliError::input(format!("--sun light: {e}")))?,
        ),
        _ => None,
    };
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
    if let Some(light) = &light {
        let name = args
            .output
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        let text = serde_json::to_string_pretty(&light.to_json(&name)).expect("json") + "\n";
        output::save_text(&sidecar, &text)?;
        crate::say!("wrote {} (the sun as a light)", sidecar.display());
    }
    crate::say!(
        "wrote {} ({width}x{height} {}{}{}, {})",
        args.output.display(),
        args.layout,
        if nms.is_empty() {
            String::new()
        } else {
            format!(", {} spectral channels", nms.len())
        },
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

/// What `--sun` asks for.
#[derive(Clone, Copy, PartialEq, Eq)]
enum SunChoice {
    None,
    Disc,
    Light,
}

/// `FILE.sun.json` beside `FILE.exr` (or `.hdr`).
fn sidecar_path(output: &Path) -> PathBuf {
    output.with_extension("sun.json")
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
