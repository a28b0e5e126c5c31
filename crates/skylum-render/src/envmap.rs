//! HDR environment maps: a sky (and optionally its sun) as linear radiance for a renderer, in
//! OpenEXR or Radiance HDR, with the model, its parameters, the units and the orientation
//! convention in the file's metadata.
//!
//! - Layouts: [`Layout::Equirect`], the whole sphere (top row the zenith, bottom row the nadir)
//!   through [`skylum::projection::Projection::Equirectangular`], centre column north, azimuth
//!   growing to the right (the view from inside: east at 3/4 of the width); [`Layout::Fisheye`],
//!   the upper hemisphere in an equidistant fisheye (`r = Z / 90 deg`), north up and east left as
//!   seen looking up ([`Orientation::LOOKING_UP_NORTH_UP`]). Pixel `(i, j)` shows the direction of
//!   its centre.
//! - The lower hemisphere is black or a Lambertian ground of constant albedo lit by the sky (and
//!   the sun when it is drawn), `L = albedo E_h / pi`; never a mirror of the sky.
//! - Values: CIE XYZ of each direction (the model's chromaticity, or the stated [`White`] for
//!   luminance-only models), then linear sRGB or ACES2065-1, in [`Units::Radiance`]
//!   (`XYZ / 683 lm/W`, W m^-2 sr^-1 weighted by the CIE 1931 functions, the convention of Hosek &
//!   Wilkie's XYZ/RGB output), [`Units::Luminance`] (cd/m^2) or [`Units::Relative`] (`Y` = luminance
//!   / zenith luminance, 1 at the zenith). A sky with relative luminance only, or whose absolute
//!   scale is not valid for its sun ([`Sky::absolute_scale`]), is written in relative units or
//!   not at all: its pixels are never labelled absolute.
//! - The sun ([`skylum::sunlight::SunDisc`]) is drawn with its true angular size. Its pixels
//!   are found by supersampling each pixel near the disc; the coverages are then normalised so
//!   that the map holds exactly the disc's energy, `L_sun x solid angle`, whatever the resolution
//!   (a disc smaller than a pixel included). The sky behind the disc is replaced by the disc.
//! - No pixel is ever NaN or infinite: a map with one is refused ([`EnvMapError::NonFinite`]),
//!   and nothing is written.
//! - Memory is bounded: [`EnvMapRenderer`] renders any band of rows on demand, and
//!   [`write_exr`] / [`write_hdr`] render, encode and write the map in strips of about
//!   [`STRIP_PIXELS`] pixels ([`streaming_memory_bytes`]: a 32768 x 32768 map needs about
//!   100 MB on 2 threads, not 13 GB). The same input
//!   gives the same bytes: the EXR header is written by skylum, attributes in name order (as the
//!   OpenEXR library itself writes them), chunks in increasing y.

use crate::canvas::RenderError;
use crate::output::write_atomically;
use rayon::prelude::*;
use skylum::angles::{SkyDirection, Sun};
use skylum::colour::{
    mat3_mul_vec, xyy_to_xyz, Mat3, White, ACES_AP0_PRIMARIES, ACES_WHITE, LUMINOUS_EFFICACY,
    SRGB_PRIMARIES, SRGB_WHITE, XYZ_TO_ACES2065_1, XYZ_TO_SRGB,
};
use skylum::diagnostics::{check_sample, DiagnosticLog};
use skylum::field::{evaluate_directions, evaluate_rows, BulkSample, ZenithRows};
use skylum::grid::PixelGrid;
use skylum::integrate::Quadrature;
use skylum::models::{AbsoluteScale, Sky};
use skylum::projection::{Orientation, Projection};
use skylum::sunlight::SunDisc;
use std::f64::consts::{FRAC_PI_2, PI, TAU};
use std::io::{Seek, SeekFrom, Write};
use std::ops::Range;
use std::path::Path;
use std::sync::{Arc, Mutex};

/// Largest width or height accepted, pixels.
pub const MAX_SIDE: usize = 32768;

/// About how many pixels the streaming writers hold at a time (rendered, encoded and compressed
/// together, then written): memory is about 70 bytes per pixel of a strip, whatever the map's size.
pub const STRIP_PIXELS: usize = 1 << 20;
/// How the sphere is laid out in the image.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Layout {
    /// Equirectangular, the whole sphere (2:1 is square pixels).
    Equirect,
    /// Equidistant fisheye of the upper hemisphere (square image).
    Fisheye,
}

impl Layout {
    /// `equirect` or `fisheye`.
    pub fn from_name(name: &str) -> Option<Layout> {
        match name {
            "equirect" | "equirectangular" => Some(Layout::Equirect),
            "fisheye" => Some(Layout::Fisheye),
            _ => None,
        }
    }

    /// The pixel grid of the layout.
    pub fn grid(&self, width: usize, height: usize) -> PixelGrid {
        match self {
            Layout::Equirect => PixelGrid {
                projection: Projection::Equirectangular,
                orientation: EQUIRECT_ORIENTATION,
                width,
                height,
                upper_only: false,
            },
            Layout::Fisheye => PixelGrid {
                projection: Projection::Equidistant,
                orientation: Orientation::LOOKING_UP_NORTH_UP,
                width,
                height,
                upper_only: true,
            },
        }
    }

    /// The orientation convention in words, for metadata.
    pub fn convention(&self) -> &'static str {
        match self {
            Layout::Equirect => {
                "equirectangular, whole sphere: row j (from the top) at zenith angle \
                 (j + 0.5) * 180 deg / height (top row the zenith, bottom row the nadir); centre \
                 column azimuth 0 deg (north), azimuth clockwise from north growing to the right \
                 (east at 3/4 of the width, west at 1/4); pixel centres; frame x east, y north, z up"
            }
            Layout::Fisheye => {
                "equidistant fisheye of the upper hemisphere: zenith at the image centre, horizon \
                 on the inscribed circle, radius = zenith angle / 90 deg; north up, east left (as \
                 seen looking up); outside the circle 0; frame x east, y north, z up"
            }
        }
    }
}

/// The equirectangular layout's orientation: north at the centre, azimuth growing rightwards.
pub const EQUIRECT_ORIENTATION: Orientation = Orientation {
    azimuth_right: 0.0,
    counterclockwise: false,
};

/// What lies below the horizon.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Ground {
    /// Zero radiance.
    Black,
    /// A Lambertian ground of this albedo (0..=1) lit by the sky (and the drawn sun).
    Constant(f64),
}

impl Ground {
    /// `black` or `constant:ALBEDO` with `ALBEDO` in `0..=1`.
    pub fn parse(text: &str) -> Result<Ground, String> {
        if text == "black" {
            return Ok(Ground::Black);
        }
        if let Some(v) = text.strip_prefix("constant:") {
            return match v.parse::<f64>() {
                Ok(a) if (0.0..=1.0).contains(&a) => Ok(Ground::Constant(a)),
                _ => Err(format!(
                    "ground albedo '{v}': expected a number in 0..=1 (constant:ALBEDO)"
                )),
            };
        }
        Err(format!(
            "ground '{text}': expected black or constant:ALBEDO (albedo 0..=1)"
        ))
    }
}

/// The unit of the pixel values.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Units {
    /// `XYZ / 683 lm/W`: W m^-2 sr^-1, weighted by the CIE 1931 functions (the default for a sky
    /// with an absolute scale).
    #[default]
    Radiance,
    /// cd/m^2 (`Y` is the luminance).
    Luminance,
    /// Relative to the zenith: `Y` = luminance / zenith luminance, 1 at the zenith (the only
    /// units of a sky without an absolute scale; the sun and the ground on the same scale).
    Relative,
}

impl Units {
    /// `radiance`, `luminance` or `relative`.
    pub fn from_name(name: &str) -> Option<Units> {
        match name {
            "radiance" => Some(Units::Radiance),
            "luminance" => Some(Units::Luminance),
            "relative" => Some(Units::Relative),
            _ => None,
        }
    }

    /// The units when none are asked for: relative for a sky without an absolute scale,
    /// else [`Units::default`] (what `skylum envmap` and the viewer's download write).
    pub fn default_for(sky: &skylum::models::Sky) -> Units {
        if sky.absolute_scale() == skylum::models::AbsoluteScale::RelativeOnly {
            Units::Relative
        } else {
            Units::default()
        }
    }

    /// The name [`Units::from_name`] reads.
    pub fn name(&self) -> &'static str {
        match self {
            Units::Radiance => "radiance",
            Units::Luminance => "luminance",
            Units::Relative => "relative",
        }
    }
}

/// The colour encoding of the pixel values.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Encoding {
    /// Linear sRGB / Rec. 709 primaries, D65 white, no transfer curve (the default).
    #[default]
    LinearSrgb,
    /// ACES2065-1 (AP0), colorimetric (no chromatic adaptation).
    Aces,
    /// `Y` in every channel.
    Grey,
}

/// The compression of an OpenEXR file's pixel data (OpenEXR's `compression` attribute; the
/// methods through the `exr` crate). The pixels are 32-bit floats: a sun is ~1e9 cd/m^2, beyond
/// the 65504 of a half float.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Compression {
    /// None: the largest file, the fastest to write and read.
    None,
    /// Run-length encoding of bytes, lossless; single scan lines. The default: about as fast as
    /// none, and the black ground (half of an equirectangular map) costs next to nothing.
    #[default]
    Rle,
    /// zlib (deflate) per scan line, lossless (OpenEXR `ZIPS`).
    Zips,
    /// zlib (deflate) per 16 scan lines, lossless (OpenEXR `ZIP`): small files, slower to write.
    Zip,
    /// PIZ: Haar wavelet and Huffman coding per 32 scan lines, lossless.
    Piz,
    /// PXR24: floats rounded to 24 bits, then zlib per 16 scan lines; lossy (relative error
    /// below 2^-15 = 3e-5).
    Pxr24,
}

impl Compression {
    /// Every method, in the order of their OpenEXR codes.
    pub const ALL: [Compression; 6] = [
        Compression::None,
        Compression::Rle,
        Compression::Zips,
        Compression::Zip,
        Compression::Piz,
        Compression::Pxr24,
    ];

    /// `none`, `rle`, `zips`, `zip`, `piz` or `pxr24`.
    pub fn from_name(name: &str) -> Option<Compression> {
        Self::ALL
            .into_iter()
            .find(|c| c.name().eq_ignore_ascii_case(name))
    }

    /// The name [`Compression::from_name`] reads.
    pub fn name(&self) -> &'static str {
        match self {
            Compression::None => "none",
            Compression::Rle => "rle",
            Compression::Zips => "zips",
            Compression::Zip => "zip",
            Compression::Piz => "piz",
            Compression::Pxr24 => "pxr24",
        }
    }

    /// Whether the pixels read back exactly.
    pub fn lossless(&self) -> bool {
        *self != Compression::Pxr24
    }

    /// The value of OpenEXR's `compression` attribute (OpenEXR file layout, "compression").
    fn code(&self) -> u8 {
        match self {
            Compression::None => 0,
            Compression::Rle => 1,
            Compression::Zips => 2,
            Compression::Zip => 3,
            Compression::Piz => 4,
            Compression::Pxr24 => 5,
        }
    }

    fn exr(&self) -> exr::compression::Compression {
        use exr::compression::Compression as C;
        match self {
            Compression::None => C::Uncompressed,
            Compression::Rle => C::RLE,
            Compression::Zips => C::ZIP1,
            Compression::Zip => C::ZIP16,
            Compression::Piz => C::PIZ,
            Compression::Pxr24 => C::PXR24,
        }
    }

    /// Scan lines per chunk (OpenEXR file layout).
    pub fn lines_per_block(&self) -> usize {
        self.exr().scan_lines_per_block()
    }
}

/// Everything an environment map is made with, besides the sky.
#[derive(Debug, Clone, PartialEq)]
pub struct EnvMapOptions {
    /// The layout.
    pub layout: Layout,
    /// Width, pixels (1..=32768).
    pub width: usize,
    /// Height, pixels (1..=32768).
    pub height: usize,
    /// Below the horizon.
    pub ground: Ground,
    /// The white of luminance-only models.
    pub white: White,
    /// Pixel units.
    pub units: Units,
    /// Colour encoding.
    pub encoding: Encoding,
    /// Whether the sky is drawn (false: the sun alone, for renderers that take the sky from
    /// elsewhere).
    pub include_sky: bool,
}

impl EnvMapOptions {
    /// Checks the size (and that a fisheye is square).
    pub fn check(&self) -> Result<(), String> {
        for (name, v) in [("width", self.width), ("height", self.height)] {
            if v == 0 || v > MAX_SIDE {
                return Err(format!("{name} {v}: expected 1..={MAX_SIDE} pixels"));
            }
        }
        if self.layout == Layout::Fisheye && self.width != self.height {
            return Err(format!(
                "a fisheye map is square: got {}x{}",
                self.width, self.height
            ));
        }
        Ok(())
    }
}

/// Why an environment map was not made or not written.
#[derive(Debug)]
pub enum EnvMapError {
    /// The options and the sky cannot make a map (the message says why and what would).
    Invalid(String),
    /// A pixel came out NaN or infinite (in `f32`); the map is refused and nothing is written.
    NonFinite {
        /// Column.
        i: usize,
        /// Row from the top.
        j: usize,
        /// The direction of the pixel, degrees (`None` outside a fisheye's circle).
        direction_deg: Option<(f64, f64)>,
        /// The value.
        value: [f32; 3],
    },
    /// The file could not be written.
    Write(RenderError),
}

impl std::fmt::Display for EnvMapError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            EnvMapError::Invalid(m) => f.write_str(m),
            EnvMapError::NonFinite {
                i,
                j,
                direction_deg,
                value,
            } => {
                write!(f, "pixel ({i}, {j})")?;
                if let Some((z, a)) = direction_deg {
                    write!(f, " (zenith {z:.4} deg, azimuth {a:.4} deg)")?;
                }
                write!(
                    f,
                    " is not a finite number ({:?}); an environment map holds finite values \
                     only, so nothing was written",
                    value
                )
            }
            EnvMapError::Write(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for EnvMapError {}

impl From<RenderError> for EnvMapError {
    fn from(e: RenderError) -> Self {
        EnvMapError::Write(e)
    }
}

/// An environment map in memory: linear values, rows from the top, with its metadata.
#[derive(Debug, Clone)]
pub struct EnvMap {
    /// Width, pixels.
    pub width: usize,
    /// Height, pixels.
    pub height: usize,
    /// `width x height` RGB values (or grey in all three), rows from the top.
    pub pixels: Vec<[f32; 3]>,
    /// Name and value of each metadata entry (written as EXR attributes `skylum.NAME` and HDR
    /// header lines `SKYLUM_NAME=value`).
    pub metadata: Vec<(String, String)>,
    /// The chromaticities of the encoding's primaries and white (`None` for grey).
    pub chromaticities: Option<([[f64; 2]; 3], [f64; 2])>,
    /// Findings about the sky and its directions.
    pub diagnostics: DiagnosticLog,
}

impl EnvMap {
    /// The value of pixel `(i, j)`.
    pub fn at(&self, i: usize, j: usize) -> [f32; 3] {
        self.pixels[j * self.width + i]
    }
}

/// A source of pixel rows for the writers: an [`EnvMap`] in memory, or an [`EnvMapRenderer`]
/// that renders them on demand.
pub trait PixelRows: Sync {
    /// Width, pixels.
    fn width(&self) -> usize;
    /// Height, pixels.
    fn height(&self) -> usize;
    /// Metadata entries (name, value).
    fn metadata(&self) -> &[(String, String)];
    /// The encoding's primaries and white (`None` for grey).
    fn chromaticities(&self) -> Option<([[f64; 2]; 3], [f64; 2])>;
    /// Writes rows `rows` (from the top) into `out` (`rows.len() x width` values, row after row)
    /// and returns the findings about their directions. A NaN or infinite value is an
    /// [`EnvMapError::NonFinite`].
    fn rows(&self, rows: Range<usize>, out: &mut [[f32; 3]]) -> Result<DiagnosticLog, EnvMapError>;
}

impl PixelRows for EnvMap {
    fn width(&self) -> usize {
        self.width
    }
    fn height(&self) -> usize {
        self.height
    }
    fn metadata(&self) -> &[(String, String)] {
        &self.metadata
    }
    fn chromaticities(&self) -> Option<([[f64; 2]; 3], [f64; 2])> {
        self.chromaticities
    }
    fn rows(&self, rows: Range<usize>, out: &mut [[f32; 3]]) -> Result<DiagnosticLog, EnvMapError> {
        let w = self.width;
        out.copy_from_slice(&self.pixels[rows.start * w..rows.end * w]);
        check_finite(out, w, rows.start, None)?;
        Ok(DiagnosticLog::new())
    }
}

/// The first non-finite value of `out` (rows from `j0`) as an error.
fn check_finite(
    out: &[[f32; 3]],
    w: usize,
    j0: usize,
    grid: Option<&PixelGrid>,
) -> Result<(), EnvMapError> {
    match out.iter().position(|p| !p.iter().all(|c| c.is_finite())) {
        None => Ok(()),
        Some(k) => {
            let (i, j) = (k % w, j0 + k / w);
            Err(EnvMapError::NonFinite {
                i,
                j,
                direction_deg: grid
                    .and_then(|g| g.angles(i, j))
                    .map(|(z, a)| (z.to_degrees(), a.to_degrees())),
                value: out[k],
            })
        }
    }
}

/// Converts CIE XYZ (luminance, or relative luminance for relative units) to the map's encoding
/// and units: one matrix, the encoding's times the units' scale.
#[derive(Debug, Clone, Copy)]
struct Encoder {
    matrix: Mat3,
}

impl Encoder {
    fn new(units: Units, encoding: Encoding) -> Self {
        let scale = match units {
            Units::Radiance => 1.0 / LUMINOUS_EFFICACY,
            Units::Luminance | Units::Relative => 1.0,
        };
        let m = match encoding {
            Encoding::LinearSrgb => XYZ_TO_SRGB,
            Encoding::Aces => XYZ_TO_ACES2065_1,
            Encoding::Grey => [[0.0, 1.0, 0.0]; 3],
        };
        Self {
            matrix: m.map(|row| row.map(|c| c * scale)),
        }
    }

    #[inline]
    fn encode(&self, xyz: [f64; 3]) -> [f64; 3] {
        mat3_mul_vec(&self.matrix, xyz)
    }

    #[inline]
    fn encode_f32(&self, xyz: [f64; 3]) -> [f32; 3] {
        let v = self.encode(xyz);
        [v[0] as f32, v[1] as f32, v[2] as f32]
    }

    /// `out[k]` = the encoded value of `bulk[k]` ([`value_xyz`]), in a loop without branches.
    fn encode_bulk(
        &self,
        bulk: &[BulkSample],
        absolute: bool,
        white: [f64; 2],
        out: &mut [[f32; 3]],
    ) {
        for (p, b) in out.iter_mut().zip(bulk) {
            *p = self.encode_f32(value_xyz(b, absolute, white));
        }
    }
}

/// XYZ of a bulk value: its luminance (`absolute`) or its relative luminance, with the model's
/// chromaticity or the white's.
#[inline]
fn value_xyz(b: &BulkSample, absolute: bool, white: [f64; 2]) -> [f64; 3] {
    let lum = if absolute { b.luminance } else { b.relative };
    let (x, y) = if b.x.is_nan() {
        (white[0], white[1])
    } else {
        (b.x, b.y)
    };
    xyy_to_xyz(x, y, lum)
}

/// Renders an environment map on demand, any band of rows at a time ([`PixelRows`]): the
/// streaming writers use it so that memory does not grow with the map.
#[derive(Debug)]
pub struct EnvMapRenderer<'a> {
    sky: &'a Sky,
    opts: EnvMapOptions,
    grid: PixelGrid,
    enc: Encoder,
    white: [f64; 2],
    /// Sky values from luminance (true) or relative luminance.
    absolute: bool,
    /// Equirect: zenith angle of each row; the first `sky_rows` are sky.
    zeniths: Vec<f64>,
    sky_rows: usize,
    azimuths: Vec<f64>,
    /// The sun's pixels, sorted by (row, column): `pixel = keep x pixel + add`.
    sun: Vec<(usize, usize, f64, [f64; 3])>,
    /// The ground's value and its first row.
    ground: Option<([f32; 3], usize)>,
    metadata: Vec<(String, String)>,
    chromaticities: Option<([[f64; 2]; 3], [f64; 2])>,
    sky_diagnostics: DiagnosticLog,
}

impl<'a> EnvMapRenderer<'a> {
    /// Checks the options against the sky and prepares everything that does not depend on the
    /// row: the sun's pixels, the ground's value, the metadata.
    ///
    /// Refused ([`EnvMapError::Invalid`]): bad options; neither sky nor sun drawn; a sun on a
    /// sky without an absolute scale; [`Units::Radiance`] or [`Units::Luminance`] for a sky
    /// with relative luminance only, or whose absolute scale is not valid for this sun
    /// ([`Sky::absolute_scale`]: a zenith formula outside its range, a zenith luminance that is
    /// not a positive finite number).
    pub fn new(
        sky: &'a Sky,
        model_spec: &str,
        sun: Option<&SunDisc>,
        opts: &EnvMapOptions,
    ) -> Result<Self, EnvMapError> {
        opts.check().map_err(EnvMapError::Invalid)?;
        if !opts.include_sky && sun.is_none() {
            return Err(EnvMapError::Invalid(
                "neither the sky nor the sun is drawn: nothing to write".into(),
            ));
        }
        let s = sky.sun();
        let scale = match sky.absolute_scale() {
            AbsoluteScale::Absolute(lz) => Some(lz),
            AbsoluteScale::RelativeOnly => None,
            AbsoluteScale::Invalid { reason, .. }
                if opts.units != Units::Relative || sun.is_some() =>
            {
                return Err(EnvMapError::Invalid(format!(
                    "the sky's absolute scale is not valid at sun zenith {:.4} deg ({reason}), \
                     so its pixels cannot be written in absolute units or with a sun (use \
                     --units relative without --sun, or give the zenith luminance, e.g. Lz=)",
                    s.zenith().to_degrees()
                )))
            }
            AbsoluteScale::Invalid { .. } => None,
        };
        if sun.is_some() && scale.is_none() {
            return Err(EnvMapError::Invalid(
                "the sun disc needs a sky with absolute luminance; this sky is relative only \
                 (give its zenith luminance, e.g. Lz= or Dv=)"
                    .into(),
            ));
        }
        if scale.is_none() && opts.units != Units::Relative {
            return Err(EnvMapError::Invalid(format!(
                "the sky has relative luminance only (no absolute scale), so it cannot be \
                 written in {} units: use --units relative (zenith = 1), or give its zenith \
                 luminance (e.g. Lz= or Dv=)",
                opts.units.name()
            )));
        }
        let absolute = opts.units != Units::Relative;
        // Relative units of an absolute sky: the sun and the ground divided by Lz too.
        let sun_factor = match (absolute, scale) {
            (false, Some(lz)) => 1.0 / lz,
            _ => 1.0,
        };
        let (w, h) = (opts.width, opts.height);
        let grid = opts.layout.grid(w, h);
        let white = opts.white.chromaticity();
        let enc = Encoder::new(opts.units, opts.encoding);
        let zeniths: Vec<f64> = (0..h).map(|j| (j as f64 + 0.5) * PI / h as f64).collect();
        // Rows down to the horizon (a row centred on it included) are sky.
        let sky_rows = match opts.layout {
            Layout::Equirect => zeniths.iter().take_while(|&&z| z <= FRAC_PI_2).count(),
            Layout::Fisheye => h,
        };
        let azimuths: Vec<f64> = match opts.layout {
            Layout::Equirect => (0..w)
                .map(|i| grid.angles(i, 0).map_or(0.0, |(_, a)| a))
                .collect(),
            Layout::Fisheye => Vec::new(),
        };

        // The sun.
        let mut sun_px = Vec::new();
        let mut sun_note = "none".to_string();
        if let Some(disc) = sun {
            let xyz = disc.xyz().map(|c| c * sun_factor);
            sun_px = sun_pixels(&grid, disc, enc.encode(xyz));
            let [x, y] = disc.chromaticity();
            sun_note = format!(
                "disc of angular radius {:.4} deg ({:.4e} sr), uniform, luminance {:.6e} cd/m^2, \
                 chromaticity x {x:.5} y {y:.5}; Preetham et al. 1999 spectral attenuation",
                disc.radius().to_degrees(),
                disc.solid_angle(),
                disc.luminance()
            );
        }

        // The ground.
        let mut ground = None;
        let mut ground_note = "black (zero radiance below the horizon)".to_string();
        if let (Ground::Constant(albedo), Layout::Equirect) = (opts.ground, opts.layout) {
            let sky_e = if opts.include_sky {
                sky_horizontal_illuminance(sky, absolute, white)
            } else {
                [0.0; 3]
            };
            let sun_e = horizontal_illuminance_xyz_sun(sun);
            let e: [f64; 3] = std::array::from_fn(|k| sky_e[k] + sun_e[k] * sun_factor);
            let l = e.map(|c| albedo * c / PI);
            ground = Some((enc.encode_f32(l), sky_rows));
            ground_note = format!(
                "Lambertian, albedo {albedo}, lit by {}: L = albedo E_h / pi with \
                 E_h = {:.6e} ({})",
                match (opts.include_sky, sun.is_some()) {
                    (true, true) => "the sky and the sun",
                    (true, false) => "the sky",
                    _ => "the sun",
                },
                e[1],
                if absolute {
                    "Y, lx"
                } else {
                    "Y, relative to the zenith luminance"
                }
            );
        } else if let (Ground::Constant(albedo), Layout::Fisheye) = (opts.ground, opts.layout) {
            ground_note = format!("albedo {albedo} given, but a fisheye shows no ground");
        }

        let units = match (opts.units, scale) {
            (Units::Radiance, _) => "W m^-2 sr^-1: CIE XYZ / 683 lm/W (Y x 683 lm/W = luminance \
                 in cd/m^2; not Radiance's 179 lm/W convention)"
                .to_string(),
            (Units::Luminance, _) => "cd/m^2 (CIE Y = luminance)".to_string(),
            (Units::Relative, Some(lz)) => format!(
                "relative to the zenith luminance: CIE Y = luminance / {lz:.6e} cd/m^2 (Y = 1 at \
                 the zenith)"
            ),
            (Units::Relative, None) => "relative to the zenith luminance: CIE Y = luminance / \
                 zenith luminance (Y = 1 at the zenith; the sky has no valid absolute scale)"
                .to_string(),
        };
        let (encoding, chromaticities) = match opts.encoding {
            Encoding::LinearSrgb => (
                "linear sRGB (IEC 61966-2-1 primaries, D65 white), no transfer curve",
                Some((SRGB_PRIMARIES, SRGB_WHITE)),
            ),
            Encoding::Aces => (
                "ACES2065-1 (SMPTE ST 2065-1, AP0), colorimetric: no chromatic adaptation",
                Some((ACES_AP0_PRIMARIES, ACES_WHITE)),
            ),
            Encoding::Grey => ("grey: CIE Y in every channel", None),
        };
        let metadata = vec![
            (
                "software".into(),
                format!("skylum {}", env!("CARGO_PKG_VERSION")),
            ),
            ("model".into(), model_spec.to_string()),
            (
                "sun_zenith_deg".into(),
                format!("{:.6}", s.zenith().to_degrees()),
            ),
            (
                "sun_azimuth_deg".into(),
                format!("{:.6}", s.azimuth().to_degrees()),
            ),
            (
                "sky".into(),
                if opts.include_sky {
                    "drawn".to_string()
                } else {
                    "not drawn (sun only)".to_string()
                },
            ),
            ("sun_disc".into(), sun_note),
            ("units".into(), units),
            ("encoding".into(), encoding.to_string()),
            (
                "white".into(),
                format!(
                    "{} (x {:.5}, y {:.5}), the colour of models without chromaticity",
                    opts.white.name(),
                    white[0],
                    white[1]
                ),
            ),
            ("layout".into(), opts.layout.convention().to_string()),
            ("ground".into(), ground_note),
        ];
        let mut sky_diagnostics = DiagnosticLog::new();
        sky_diagnostics.extend(sky.diagnostics());
        Ok(Self {
            sky,
            opts: opts.clone(),
            grid,
            enc,
            white,
            absolute,
            zeniths,
            sky_rows,
            azimuths,
            sun: sun_px,
            ground,
            metadata,
            chromaticities,
            sky_diagnostics,
        })
    }

    /// The findings that do not depend on the direction (the sky's parameters, its zenith).
    pub fn sky_diagnostics(&self) -> &DiagnosticLog {
        &self.sky_diagnostics
    }

    /// The whole map in memory (`12 x width x height` bytes plus the sky's evaluation), with the
    /// sky's findings and every direction's.
    pub fn render(&self) -> Result<EnvMap, EnvMapError> {
        let (w, h) = (self.opts.width, self.opts.height);
        let mut pixels = vec![[0f32; 3]; w * h];
        // Bands of 16 rows on every core.
        let logs: Vec<Result<DiagnosticLog, EnvMapError>> = pixels
            .par_chunks_mut(16 * w)
            .enumerate()
            .map(|(b, band)| self.rows(16 * b..16 * b + band.len() / w, band))
            .collect();
        let mut diagnostics = self.sky_diagnostics.clone();
        for log in logs {
            diagnostics.merge(log?);
        }
        Ok(EnvMap {
            width: w,
            height: h,
            pixels,
            metadata: self.metadata.clone(),
            chromaticities: self.chromaticities,
            diagnostics,
        })
    }
}

impl PixelRows for EnvMapRenderer<'_> {
    fn width(&self) -> usize {
        self.opts.width
    }
    fn height(&self) -> usize {
        self.opts.height
    }
    fn metadata(&self) -> &[(String, String)] {
        &self.metadata
    }
    fn chromaticities(&self) -> Option<([[f64; 2]; 3], [f64; 2])> {
        self.chromaticities
    }

    fn rows(&self, rows: Range<usize>, out: &mut [[f32; 3]]) -> Result<DiagnosticLog, EnvMapError> {
        let w = self.opts.width;
        let (j0, j1) = (rows.start, rows.end);
        assert_eq!(out.len(), (j1 - j0) * w, "rows: output size");
        // Outside the sky (a fisheye's corners, the ground) 0 unless drawn below.
        let sky_end = match self.opts.layout {
            Layout::Equirect if self.opts.include_sky => j1.min(self.sky_rows).max(j0),
            _ => j0,
        };
        out[(sky_end - j0) * w..].fill([0.0; 3]);
        let mut log = DiagnosticLog::new();
        let name = self.sky.name();
        let (enc, absolute, white) = (self.enc, self.absolute, self.white);
        // The sky.
        match self.opts.layout {
            _ if !self.opts.include_sky => {}
            Layout::Equirect => {
                let js = j1.min(self.sky_rows);
                if js > j0 {
                    let zr = ZenithRows::new(self.zeniths[j0..js].to_vec(), self.azimuths.clone())
                        .map_err(|e| EnvMapError::Invalid(e.to_string()))?;
                    let mut bulk = vec![BulkSample::default(); zr.len()];
                    evaluate_rows(self.sky, &zr, &mut bulk);
                    enc.encode_bulk(&bulk, absolute, white, out);
                    if bulk.iter().any(BulkSample::needs_check) {
                        for (k, b) in bulk.iter().enumerate().filter(|(_, b)| b.needs_check()) {
                            let d = zr.direction(k / w, k % w);
                            log.extend(check_sample(name, &d, &b.to_sample()));
                        }
                    }
                }
            }
            Layout::Fisheye => {
                let mut index = Vec::new();
                let mut dirs = Vec::new();
                for j in j0..j1 {
                    for i in 0..w {
                        if let Some(d) = self.grid.direction(i, j) {
                            index.push((j - j0) * w + i);
                            dirs.push(d);
                        }
                    }
                }
                let mut bulk = vec![BulkSample::default(); dirs.len()];
                evaluate_directions(self.sky, &dirs, &mut bulk);
                for ((&k, b), d) in index.iter().zip(&bulk).zip(&dirs) {
                    out[k] = enc.encode_f32(value_xyz(b, absolute, white));
                    if b.needs_check() {
                        log.extend(check_sample(name, d, &b.to_sample()));
                    }
                }
            }
        }
        // The sun.
        let first = self.sun.partition_point(|&(_, j, _, _)| j < j0);
        for &(i, j, keep, add) in self.sun[first..].iter().take_while(|s| s.1 < j1) {
            let p = &mut out[(j - j0) * w + i];
            for k in 0..3 {
                p[k] = (keep * p[k] as f64 + add[k]) as f32;
            }
        }
        // The ground.
        if let Some((v, from)) = self.ground {
            let g0 = from.max(j0);
            if g0 < j1 {
                out[(g0 - j0) * w..].fill(v);
            }
        }
        check_finite(out, w, j0, Some(&self.grid))?;
        Ok(log)
    }
}

/// Renders the sky (and `sun`, if given) into an environment map in memory
/// ([`EnvMapRenderer::render`]).
///
/// `model_spec` is recorded in the metadata. The options and the sky are checked as
/// [`EnvMapRenderer::new`] says; a map with a NaN or infinite pixel is refused.
pub fn render(
    sky: &Sky,
    model_spec: &str,
    sun: Option<&SunDisc>,
    opts: &EnvMapOptions,
) -> Result<EnvMap, EnvMapError> {
    EnvMapRenderer::new(sky, model_spec, sun, opts)?.render()
}

/// The sky's horizontal illuminance (XYZ) in luminance (`absolute`) or relative units.
fn sky_horizontal_illuminance(sky: &Sky, absolute: bool, white: [f64; 2]) -> [f64; 3] {
    let q = Quadrature::default();
    let az0 = sky.sun().azimuth();
    let mut e = [0.0; 3];
    for (k, v) in e.iter_mut().enumerate() {
        *v = q.cos_weighted(az0, |z, a| match SkyDirection::new(z, a) {
            Ok(d) => value_xyz(&BulkSample::from_sample(&sky.sample(&d)), absolute, white)[k],
            Err(_) => 0.0,
        });
    }
    e
}
/// Horizontal illuminance (XYZ, `Y` in lx, or relative units for a relative sky) from the sky, `int L cos Z d omega`
/// ([`Quadrature::cos_weighted`]), plus the sun's `L Omega cos theta_s` when it is drawn.
pub fn horizontal_illuminance_xyz(sky: &Sky, sun: Option<&SunDisc>, white: [f64; 2]) -> [f64; 3] {
    let absolute = sky.zenith().luminance.is_some();
    let e = sky_horizontal_illuminance(sky, absolute, white);
    let s = horizontal_illuminance_xyz_sun(sun);
    [e[0] + s[0], e[1] + s[1], e[2] + s[2]]
}

/// The sun's horizontal illuminance (XYZ), `L Omega cos theta_s`; zero without a sun.
pub fn horizontal_illuminance_xyz_sun(sun: Option<&SunDisc>) -> [f64; 3] {
    let Some(disc) = sun else {
        return [0.0; 3];
    };
    let c = disc.solid_angle() * disc.sun().zenith().cos();
    let xyz = disc.xyz();
    [xyz[0] * c, xyz[1] * c, xyz[2] * c]
}

/// Solid angle of pixel `(i, j)` of a grid, sr: exact for the equirectangular layout,
/// `(2 pi / W)(cos Z_top - cos Z_bottom)`; for fisheyes the cross product of the direction's
/// derivatives across the pixel (central differences), 0 outside the picture.
pub fn pixel_solid_angle(grid: &PixelGrid, i: usize, j: usize) -> f64 {
    if grid.projection == Projection::Equirectangular && !grid.upper_only {
        let h = grid.height as f64;
        let (z0, z1) = (j as f64 * PI / h, (j as f64 + 1.0) * PI / h);
        return TAU / grid.width as f64 * (z0.cos() - z1.cos());
    }
    let dir = |px: f64, py: f64| -> Option<[f64; 3]> {
        let (x, y) = grid.plane_of_pixel(px, py);
        let (z, a) = grid.projection.to_sphere(x, y, &grid.orientation)?;
        Some(unit(z, a))
    };
    let (cx, cy) = (i as f64 + 0.5, j as f64 + 0.5);
    match (
        dir(cx - 0.5, cy),
        dir(cx + 0.5, cy),
        dir(cx, cy - 0.5),
        dir(cx, cy + 0.5),
    ) {
        (Some(l), Some(r), Some(t), Some(b)) => {
            let u = [r[0] - l[0], r[1] - l[1], r[2] - l[2]];
            let v = [b[0] - t[0], b[1] - t[1], b[2] - t[2]];
            let c = [
                u[1] * v[2] - u[2] * v[1],
                u[2] * v[0] - u[0] * v[2],
                u[0] * v[1] - u[1] * v[0],
            ];
            (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]).sqrt()
        }
        _ => 0.0,
    }
}

fn unit(z: f64, a: f64) -> [f64; 3] {
    let (sz, cz) = z.sin_cos();
    let (sa, ca) = a.sin_cos();
    [sz * sa, sz * ca, cz]
}

/// The pixels the disc touches above the horizon, with their coverage (fraction of subsamples
/// inside the disc and above the horizon).
pub fn sun_coverage(grid: &PixelGrid, disc: &SunDisc) -> Vec<(usize, usize, f64)> {
    let s: Sun = disc.sun();
    let sv = s.direction().unit_vector();
    let cos_r = disc.radius().cos();
    let (w, h) = (grid.width as i64, grid.height as i64);
    let wraps = grid.projection == Projection::Equirectangular;
    let Some((px, py)) = grid.pixel_of(s.zenith(), s.azimuth()) else {
        return Vec::new();
    };
    // The box: the disc's rim (and centre) in pixels, unwrapped round the seam.
    let mut lo = (0.0f64, py);
    let mut hi = (0.0f64, py);
    let (e1, e2) = frame(sv);
    for k in 0..64 {
        let t = k as f64 * TAU / 64.0;
        let (sr, cr) = disc.radius().sin_cos();
        let v: [f64; 3] =
            std::array::from_fn(|n| cr * sv[n] + sr * (t.cos() * e1[n] + t.sin() * e2[n]));
        let z = v[2].clamp(-1.0, 1.0).acos();
        let a = v[0].atan2(v[1]).rem_euclid(TAU);
        if let Some((qx, qy)) = grid.pixel_of(z, a) {
            let mut dx = qx - px;
            if wraps {
                dx = (dx + w as f64 / 2.0).rem_euclid(w as f64) - w as f64 / 2.0;
            }
            lo = (lo.0.min(dx), lo.1.min(qy));
            hi = (hi.0.max(dx), hi.1.max(qy));
        }
    }
    // A sun at (or within a radius of) the zenith: its rim circles the pole.
    let full_width = wraps && (hi.0 - lo.0 > w as f64 / 2.0 || s.zenith() <= disc.radius());
    let (c0, c1) = if full_width {
        (0, w - 1)
    } else {
        (
            (px + lo.0).floor() as i64 - 1,
            (px + hi.0).floor() as i64 + 1,
        )
    };
    let r0 = ((if full_width { 0.0 } else { lo.1 }).floor() as i64 - 1).max(0);
    let r1 = (hi.1.floor() as i64 + 1).min(h - 1);
    // Subsamples per pixel side: at least 16, and enough that the disc spans several.
    let pixel_angle = PI / grid.height as f64;
    let n = ((8.0 * pixel_angle / (2.0 * disc.radius())).ceil() as usize).clamp(16, 256);
    let mut out = Vec::new();
    for j in r0..=r1 {
        for ci in c0..=c1 {
            let i = if wraps {
                ci.rem_euclid(w)
            } else if (0..w).contains(&ci) {
                ci
            } else {
                continue;
            };
            let mut inside = 0usize;
            for a in 0..n {
                for b in 0..n {
                    let qx = i as f64 + (a as f64 + 0.5) / n as f64;
                    let qy = j as f64 + (b as f64 + 0.5) / n as f64;
                    let (x, y) = grid.plane_of_pixel(qx, qy);
                    if let Some((z, az)) = grid.projection.to_sphere(x, y, &grid.orientation) {
                        let v = unit(z, az);
                        // Only the part of the disc above the horizon is seen.
                        if z <= FRAC_PI_2 && v[0] * sv[0] + v[1] * sv[1] + v[2] * sv[2] >= cos_r {
                            inside += 1;
                        }
                    }
                }
            }
            if inside > 0 {
                out.push((i as usize, j as usize, inside as f64 / (n * n) as f64));
            }
        }
    }
    // Every column of a full-width box is visited once even if it wrapped.
    out.sort_by_key(|&(i, j, _)| (j, i));
    out.dedup_by_key(|&mut (i, j, _)| (i, j));
    out
}

/// An orthonormal pair perpendicular to `s`.
fn frame(s: [f64; 3]) -> ([f64; 3], [f64; 3]) {
    let a = if s[2].abs() < 0.9 {
        [0.0, 0.0, 1.0]
    } else {
        [1.0, 0.0, 0.0]
    };
    let c = [
        a[1] * s[2] - a[2] * s[1],
        a[2] * s[0] - a[0] * s[2],
        a[0] * s[1] - a[1] * s[0],
    ];
    let n = (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]).sqrt();
    let e1 = [c[0] / n, c[1] / n, c[2] / n];
    let e2 = [
        s[1] * e1[2] - s[2] * e1[1],
        s[2] * e1[0] - s[0] * e1[2],
        s[0] * e1[1] - s[1] * e1[0],
    ];
    (e1, e2)
}

/// The fraction of the disc's solid angle above the horizon (1 unless the sun is within its
/// radius of the horizon): a 256 x 256 midpoint rule over the disc in polar coordinates about
/// its centre, weighted by `sin rho`.
pub fn visible_fraction(disc: &SunDisc) -> f64 {
    let r = disc.radius();
    let s = disc.sun();
    if s.zenith() + r <= FRAC_PI_2 {
        return 1.0;
    }
    let sv = s.direction().unit_vector();
    let (e1, e2) = frame(sv);
    let n = 256;
    let (mut seen, mut all) = (0.0, 0.0);
    for a in 0..n {
        let rho = (a as f64 + 0.5) * r / n as f64;
        let (sr, cr) = rho.sin_cos();
        for b in 0..n {
            let t = (b as f64 + 0.5) * TAU / n as f64;
            let vz = cr * sv[2] + sr * (t.cos() * e1[2] + t.sin() * e2[2]);
            all += sr;
            if vz >= 0.0 {
                seen += sr;
            }
        }
    }
    seen / all
}

/// The sun's pixels, sorted by (row, column), as `(i, j, keep, add)`: each touched pixel becomes
/// `(1 - f) sky + f_n L_sun`, where `f` is its coverage and `f_n = f Omega_seen / sum(f Omega)`
/// the coverage normalised so that the pixels hold the energy of the disc's visible part exactly
/// (`Omega_seen` = solid angle times [`visible_fraction`]). If no subsample hit the disc, the
/// pixel of its centre takes it. `l` is the disc's encoded value.
fn sun_pixels(grid: &PixelGrid, disc: &SunDisc, l: [f64; 3]) -> Vec<(usize, usize, f64, [f64; 3])> {
    let mut cov = sun_coverage(grid, disc);
    if cov.is_empty() {
        let s = disc.sun();
        if let Some((px, py)) = grid.pixel_of(s.zenith(), s.azimuth()) {
            let i = (px.floor().max(0.0) as usize).min(grid.width - 1);
            let j = (py.floor().max(0.0) as usize).min(grid.height - 1);
            cov.push((i, j, 1.0));
        }
    }
    let weight: f64 = cov
        .iter()
        .map(|&(i, j, f)| f * pixel_solid_angle(grid, i, j))
        .sum();
    if weight <= 0.0 {
        return Vec::new();
    }
    let seen = disc.solid_angle() * visible_fraction(disc);
    cov.into_iter()
        .map(|(i, j, f)| {
            let fnorm = f * seen / weight;
            (i, j, 1.0 - f.min(1.0), l.map(|c| fnorm * c))
        })
        .collect()
}

/// Rows per task of the streaming writers (16, or one 32-line PIZ block).
fn task_rows(lines_per_block: usize) -> usize {
    lines_per_block * (16 / lines_per_block).max(1)
}

/// Rows per strip: as many tasks as fit in [`STRIP_PIXELS`], at least one.
fn strip_rows(width: usize, task_rows: usize) -> usize {
    task_rows * (STRIP_PIXELS / (width * task_rows)).max(1)
}

/// Bytes a pixel of a task in progress holds at most: the pixel (12), the sky's bulk value (32),
/// its planar copy for the encoder (12) and the compressor's working copy (12).
pub const TASK_BYTES_PER_PIXEL: u64 = 68;

/// The memory the streaming writers ([`write_exr`], [`write_hdr`] over an [`EnvMapRenderer`])
/// need for a map of `width x height`, bytes: the encoded bytes of one strip ([`STRIP_PIXELS`],
/// or 16-32 full rows when the map is wider; at most 12 bytes a pixel, the `exr` crate storing a
/// block uncompressed when compression would not make it smaller), the tasks in progress (one
/// per thread, [`TASK_BYTES_PER_PIXEL`]), the row angles and the offset table. It does not grow
/// with the height.
pub fn streaming_memory_bytes(width: usize, height: usize, compression: Compression) -> u64 {
    let task = task_rows(compression.lines_per_block());
    let rows = strip_rows(width.max(1), task).min(height);
    let threads = rayon::current_num_threads().min(rows.div_ceil(task)).max(1);
    let strip = (rows * width) as u64 * 12;
    let tasks = (threads * task.min(height) * width) as u64 * TASK_BYTES_PER_PIXEL;
    strip + tasks + 8 * (width + 2 * height) as u64 + (1 << 20)
}

/// Renders `src` in strips of about [`STRIP_PIXELS`] pixels, each strip cut into tasks of
/// `task_rows` rows done in parallel by `work(rows, pixels)`; the results come back in row order
/// to `sink`, strip by strip, so that memory stays bounded. `progress(rows done, height)` after
/// each strip.
fn stream_rows<T: Send>(
    src: &dyn PixelRows,
    task_rows: usize,
    work: impl Fn(Range<usize>, &[[f32; 3]]) -> Result<T, EnvMapError> + Sync,
    mut sink: impl FnMut(T) -> Result<(), EnvMapError>,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<DiagnosticLog, EnvMapError> {
    let (w, h) = (src.width(), src.height());
    let tasks_per_strip = strip_rows(w, task_rows) / task_rows;
    let tasks: Vec<Range<usize>> = (0..h)
        .step_by(task_rows)
        .map(|j| j..(j + task_rows).min(h))
        .collect();
    let mut log = DiagnosticLog::new();
    for strip in tasks.chunks(tasks_per_strip) {
        let done: Vec<Result<(T, DiagnosticLog), EnvMapError>> = strip
            .par_iter()
            .map(|rows| {
                let mut px = vec![[0f32; 3]; rows.len() * w];
                let l = src.rows(rows.clone(), &mut px)?;
                Ok((work(rows.clone(), &px)?, l))
            })
            .collect();
        for d in done {
            let (t, l) = d?;
            log.merge(l);
            sink(t)?;
        }
        progress(strip.last().map_or(h, |r| r.end), h);
    }
    Ok(log)
}

/// Writes an OpenEXR file (single part, scan lines, increasing y): 32-bit float `B`, `G`, `R`
/// channels, the encoding's primaries in the standard `chromaticities` attribute, every metadata
/// entry as a `string` attribute `skylum.NAME`, pixel data with `compression`. Rows are rendered
/// and compressed in parallel, strip by strip ([`STRIP_PIXELS`]); `progress(rows, height)` after
/// each strip. Returns the findings about the directions (for an [`EnvMapRenderer`]).
///
/// Reproducible: the header is built here with its attributes in name order (the order the
/// OpenEXR library writes, its header being a sorted map) and the chunks in increasing y, so the
/// same map gives the same bytes. The file appears atomically ([`write_atomically`]); a map with
/// a non-finite pixel is refused and leaves nothing behind.
pub fn write_exr(
    src: &dyn PixelRows,
    path: &Path,
    compression: Compression,
    mut progress: impl FnMut(usize, usize),
) -> Result<DiagnosticLog, EnvMapError> {
    let mut outcome: Option<Result<DiagnosticLog, EnvMapError>> = None;
    let written = write_atomically(path, |tmp| {
        let file = std::fs::File::create(tmp).map_err(|e| e.to_string())?;
        let mut out = std::io::BufWriter::with_capacity(1 << 20, file);
        match write_exr_to(src, &mut out, compression, &mut progress) {
            Ok(log) => {
                outcome = Some(Ok(log));
                Ok(())
            }
            Err(EnvMapError::Invalid(m)) => Err(m),
            Err(e) => {
                let m = e.to_string();
                outcome = Some(Err(e));
                Err(m)
            }
        }
    });
    finish(written, outcome)
}

/// [`write_exr`] into any seekable writer: a file, or memory (`std::io::Cursor<Vec<u8>>`, as
/// the viewer's download does), with the same bytes. Nothing is made atomic here: a caller
/// writing a file should use [`write_exr`].
pub fn write_exr_to<W: Write + Seek>(
    src: &dyn PixelRows,
    out: &mut W,
    compression: Compression,
    mut progress: impl FnMut(usize, usize),
) -> Result<DiagnosticLog, EnvMapError> {
    let (w, h) = (src.width(), src.height());
    let lpb = compression.lines_per_block();
    let blocks = h.div_ceil(lpb);
    let header = exr_header(src, compression);
    // The exr crate's description of the layer, for its compressors.
    let exr_header = exr::meta::header::Header::new(
        exr::meta::attribute::Text::from("skylum"),
        (w, h),
        ["B", "G", "R"]
            .into_iter()
            .map(|n| {
                exr::meta::attribute::ChannelDescription::new(
                    n,
                    exr::meta::attribute::SampleType::F32,
                    false,
                )
            })
            .collect(),
    )
    .with_encoding(
        compression.exr(),
        exr::meta::BlockDescription::ScanLines,
        exr::meta::attribute::LineOrder::Increasing,
    );
    // A task: 16 (or 32) rows, one or more chunks.
    let task_rows = task_rows(lpb);
    type Uniform = Vec<(([u32; 3], usize), Arc<Vec<u8>>)>;
    let uniform: Mutex<Uniform> = Mutex::new(Vec::new());
    let io = |e: std::io::Error| EnvMapError::Invalid(e.to_string());
    out.write_all(&header).map_err(io)?;
    out.write_all(&vec![0u8; 8 * blocks]).map_err(io)?;
    let mut offsets: Vec<u64> = Vec::with_capacity(blocks);
    let mut pos = (header.len() + 8 * blocks) as u64;
    let log = stream_rows(
        src,
        task_rows,
        |rows, px| {
            let mut chunks = Vec::new();
            for y0 in rows.clone().step_by(lpb) {
                let y1 = (y0 + lpb).min(rows.end);
                let part = &px[(y0 - rows.start) * w..(y1 - rows.start) * w];
                let encode = || -> Result<Arc<Vec<u8>>, EnvMapError> {
                    Ok(Arc::new(match compression {
                        Compression::None => planar_le(part, w),
                        c => {
                            let section = exr::meta::attribute::IntegerBounds::new(
                                (0, y0 as i32),
                                (w, y1 - y0),
                            );
                            c.exr()
                                .compress_image_section_to_le(
                                    &exr_header,
                                    planar_native(part, w),
                                    section,
                                )
                                .map_err(|e| {
                                    EnvMapError::Invalid(format!("EXR compression: {e}"))
                                })?
                        }
                    }))
                };
                // A block of one value (the ground, a fisheye's corners) encodes to the
                // same bytes wherever it is: encoded once per value and height.
                let bits = part[0].map(f32::to_bits);
                let data = if part.iter().all(|p| p.map(f32::to_bits) == bits) {
                    let key = (bits, y1 - y0);
                    let known = uniform
                        .lock()
                        .ok()
                        .and_then(|u| u.iter().find(|(k, _)| *k == key).map(|e| e.1.clone()));
                    match known {
                        Some(d) => d,
                        None => {
                            let d = encode()?;
                            if let Ok(mut u) = uniform.lock() {
                                u.push((key, d.clone()));
                            }
                            d
                        }
                    }
                } else {
                    encode()?
                };
                chunks.push((y0, data));
            }
            Ok(chunks)
        },
        |chunks| {
            for (y0, data) in chunks {
                offsets.push(pos);
                out.write_all(&(y0 as i32).to_le_bytes()).map_err(io)?;
                out.write_all(&(data.len() as i32).to_le_bytes())
                    .map_err(io)?;
                out.write_all(&data).map_err(io)?;
                pos += 8 + data.len() as u64;
            }
            Ok(())
        },
        &mut progress,
    )?;
    let mut table = Vec::with_capacity(8 * blocks);
    for o in &offsets {
        table.extend_from_slice(&o.to_le_bytes());
    }
    out.seek(SeekFrom::Start(header.len() as u64)).map_err(io)?;
    out.write_all(&table).map_err(io)?;
    out.flush().map_err(io)?;
    Ok(log)
}

/// The writers' result: a refusal found while rendering wins over the write error it caused.
fn finish(
    written: Result<(), RenderError>,
    outcome: Option<Result<DiagnosticLog, EnvMapError>>,
) -> Result<DiagnosticLog, EnvMapError> {
    match (written, outcome) {
        (_, Some(Err(e))) => Err(e),
        (Err(e), _) => Err(EnvMapError::Write(e)),
        (Ok(()), Some(Ok(log))) => Ok(log),
        (Ok(()), None) => Ok(DiagnosticLog::new()),
    }
}

/// One block's pixels as OpenEXR lays them out: per line, all `B`, then all `G`, then all `R`
/// (channels in name order), native-endian `f32`.
fn planar_native(px: &[[f32; 3]], w: usize) -> Vec<u8> {
    let mut v = Vec::with_capacity(px.len() * 12);
    for line in px.chunks(w) {
        for c in [2, 1, 0] {
            for p in line {
                v.extend_from_slice(&p[c].to_ne_bytes());
            }
        }
    }
    v
}

/// [`planar_native`] in little-endian bytes, the file's (uncompressed) layout.
fn planar_le(px: &[[f32; 3]], w: usize) -> Vec<u8> {
    let mut v = Vec::with_capacity(px.len() * 12);
    for line in px.chunks(w) {
        for c in [2, 1, 0] {
            for p in line {
                v.extend_from_slice(&p[c].to_le_bytes());
            }
        }
    }
    v
}

/// The OpenEXR header: magic number, version 2 (single-part scan lines; the long-names flag if a
/// name exceeds 31 bytes), the attributes sorted by name, the terminating null byte (OpenEXR
/// file layout, "Header").
fn exr_header(src: &dyn PixelRows, compression: Compression) -> Vec<u8> {
    let (w, h) = (src.width() as i32, src.height() as i32);
    let mut attrs: Vec<(String, &'static str, Vec<u8>)> = Vec::new();
    let mut channels = Vec::new();
    for name in ["B", "G", "R"] {
        channels.extend_from_slice(name.as_bytes());
        channels.push(0);
        channels.extend_from_slice(&2i32.to_le_bytes()); // FLOAT
        channels.extend_from_slice(&[0, 0, 0, 0]); // pLinear, reserved
        channels.extend_from_slice(&1i32.to_le_bytes()); // xSampling
        channels.extend_from_slice(&1i32.to_le_bytes()); // ySampling
    }
    channels.push(0);
    attrs.push(("channels".into(), "chlist", channels));
    attrs.push((
        "compression".into(),
        "compression",
        vec![compression.code()],
    ));
    let window: Vec<u8> = [0, 0, w - 1, h - 1]
        .iter()
        .flat_map(|v: &i32| v.to_le_bytes())
        .collect();
    attrs.push(("dataWindow".into(), "box2i", window.clone()));
    attrs.push(("displayWindow".into(), "box2i", window));
    attrs.push(("lineOrder".into(), "lineOrder", vec![0])); // INCREASING_Y
    attrs.push((
        "pixelAspectRatio".into(),
        "float",
        1f32.to_le_bytes().to_vec(),
    ));
    attrs.push((
        "screenWindowCenter".into(),
        "v2f",
        [0f32, 0.0].iter().flat_map(|v| v.to_le_bytes()).collect(),
    ));
    attrs.push((
        "screenWindowWidth".into(),
        "float",
        1f32.to_le_bytes().to_vec(),
    ));
    if let Some((p, wh)) = src.chromaticities() {
        let v: Vec<u8> = [p[0], p[1], p[2], wh]
            .iter()
            .flat_map(|c| [c[0] as f32, c[1] as f32])
            .flat_map(|f| f.to_le_bytes())
            .collect();
        attrs.push(("chromaticities".into(), "chromaticities", v));
    }
    for (k, v) in src.metadata() {
        attrs.push((format!("skylum.{k}"), "string", v.as_bytes().to_vec()));
    }
    attrs.sort_by(|a, b| a.0.cmp(&b.0));
    attrs.dedup_by(|a, b| a.0 == b.0);
    let long = attrs.iter().any(|(n, t, _)| n.len() > 31 || t.len() > 31);
    let mut out = vec![0x76, 0x2f, 0x31, 0x01];
    let version: u32 = 2 | if long { 0x400 } else { 0 };
    out.extend_from_slice(&version.to_le_bytes());
    for (name, ty, value) in attrs {
        out.extend_from_slice(name.as_bytes());
        out.push(0);
        out.extend_from_slice(ty.as_bytes());
        out.push(0);
        out.extend_from_slice(&(value.len() as i32).to_le_bytes());
        out.extend_from_slice(&value);
    }
    out.push(0);
    out
}

/// Writes a Radiance HDR (RGBE) file: the `#?RADIANCE` header with `FORMAT=32-bit_rle_rgbe`,
/// `PRIMARIES=` for a colour encoding, one `SKYLUM_NAME=value` line per metadata entry (in the
/// map's order), then flat (not run-length encoded) scan lines from the top (`-Y H +X W`),
/// rendered strip by strip ([`STRIP_PIXELS`]). RGBE holds no negative values: those are written
/// as 0 (the EXR keeps them). Same input, same bytes.
pub fn write_hdr(
    src: &dyn PixelRows,
    path: &Path,
    mut progress: impl FnMut(usize, usize),
) -> Result<DiagnosticLog, EnvMapError> {
    let mut header = String::from("#?RADIANCE\n");
    header.push_str("FORMAT=32-bit_rle_rgbe\n");
    if let Some((p, w)) = src.chromaticities() {
        header.push_str(&format!(
            "PRIMARIES= {} {} {} {} {} {} {} {}\n",
            p[0][0], p[0][1], p[1][0], p[1][1], p[2][0], p[2][1], w[0], w[1]
        ));
    }
    for (k, v) in src.metadata() {
        let v = v.replace('\n', " ");
        header.push_str(&format!("SKYLUM_{}={v}\n", k.to_ascii_uppercase()));
    }
    header.push_str(&format!("\n-Y {} +X {}\n", src.height(), src.width()));
    let mut outcome: Option<Result<DiagnosticLog, EnvMapError>> = None;
    let written = write_atomically(path, |tmp| {
        let file = std::fs::File::create(tmp).map_err(|e| e.to_string())?;
        let mut out = std::io::BufWriter::with_capacity(1 << 20, file);
        let io = |e: std::io::Error| EnvMapError::Invalid(e.to_string());
        let mut run = || -> Result<DiagnosticLog, EnvMapError> {
            out.write_all(header.as_bytes()).map_err(io)?;
            let log = stream_rows(
                src,
                task_rows(1),
                |_, px| Ok(px.iter().flat_map(|p| rgbe(*p)).collect::<Vec<u8>>()),
                |bytes| out.write_all(&bytes).map_err(io),
                &mut progress,
            )?;
            out.flush().map_err(io)?;
            Ok(log)
        };
        match run() {
            Ok(log) => {
                outcome = Some(Ok(log));
                Ok(())
            }
            Err(EnvMapError::Invalid(m)) => Err(m),
            Err(e) => {
                let m = e.to_string();
                outcome = Some(Err(e));
                Err(m)
            }
        }
    });
    finish(written, outcome)
}

/// Ward's RGBE: a shared exponent `e` with `max(r, g, b) = m 2^e`, `m` in `[0.5, 1)`, and each
/// channel as `c 256 / 2^e` (G. Ward, "Real pixels", Graphics Gems II, 1991).
fn rgbe(p: [f32; 3]) -> [u8; 4] {
    let c = [p[0].max(0.0), p[1].max(0.0), p[2].max(0.0)];
    let v = c[0].max(c[1]).max(c[2]);
    if v.is_nan() || v < 1e-32 || !v.is_finite() {
        return [0; 4];
    }
    // frexp: v = m 2^e with m in [0.5, 1).
    let e = (v as f64).log2().floor() as i32 + 1;
    let scale = 256.0 / 2f64.powi(e);
    let q = |x: f32| ((x as f64 * scale) as u32).min(255) as u8;
    [q(c[0]), q(c[1]), q(c[2]), (e + 128).clamp(0, 255) as u8]
}

#[cfg(test)]
mod tests {
    use super::*;
    use skylum::models::Model;

    fn sky(spec: &str, sz: f64, sa: f64) -> Sky {
        Model::parse(spec)
            .unwrap()
            .sky(Sun::from_degrees(sz, sa).unwrap())
            .unwrap()
    }

    fn opts(layout: Layout, w: usize, h: usize) -> EnvMapOptions {
        EnvMapOptions {
            layout,
            width: w,
            height: h,
            ground: Ground::Black,
            white: White::D65,
            units: Units::Radiance,
            encoding: Encoding::LinearSrgb,
            include_sky: true,
        }
    }

    fn tmp(name: &str) -> std::path::PathBuf {
        let dir = std::env::temp_dir().join(format!("skylum-envmap-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        dir.join(name)
    }

    /// The direct evaluation at a pixel: Sky::sample, XYZ, the encoding, the units.
    fn direct(sky: &Sky, grid: &PixelGrid, i: usize, j: usize, o: &EnvMapOptions) -> [f64; 3] {
        let d = grid.direction(i, j).unwrap();
        let s = sky.sample(&d);
        let lum = s.luminance.unwrap_or(s.relative);
        let [x, y] = s.chromaticity.unwrap_or(o.white.chromaticity());
        Encoder::new(o.units, o.encoding).encode(xyy_to_xyz(x, y, lum))
    }

    #[test]
    fn exr_read_back_holds_the_direct_evaluation() {
        // An EXR written by skylum, read back through the image crate, holds the values
        // of a direct evaluation at sampled pixels.
        let sky = sky("preetham:T=2.5", 40.0, 135.0);
        let o = opts(Layout::Equirect, 256, 128);
        let map = render(&sky, "preetham:T=2.5", None, &o).unwrap();
        let p = tmp("sky.exr");
        write_exr(&map, &p, Compression::None, |_, _| {}).unwrap();
        let back = image::open(&p).unwrap().to_rgb32f();
        assert_eq!(back.dimensions(), (256, 128));
        let grid = o.layout.grid(256, 128);
        for (i, j) in [(0, 0), (17, 3), (128, 32), (200, 50), (255, 63)] {
            let want = direct(&sky, &grid, i, j, &o);
            let got = back.get_pixel(i as u32, j as u32).0;
            for k in 0..3 {
                let rel = (got[k] as f64 - want[k]).abs() / want[k].abs().max(1e-30);
                assert!(
                    rel < 1e-6,
                    "pixel ({i}, {j}) channel {k}: {} vs {}",
                    got[k],
                    want[k]
                );
            }
        }
        // Below the horizon: black.
        assert_eq!(back.get_pixel(10, 100).0, [0.0; 3]);
        // The metadata is in the file.
        let bytes = std::fs::read(&p).unwrap();
        let text = String::from_utf8_lossy(&bytes);
        assert!(text.contains("skylum.model") && text.contains("preetham:T=2.5"));
        assert!(text.contains("skylum.units") && text.contains("683 lm/W"));
        assert!(text.contains("skylum.layout") && text.contains("north"));
    }

    #[test]
    fn hdr_read_back_is_within_rgbe_precision() {
        let sky = sky("cie:type=12,Lz=5000", 30.0, 90.0);
        let mut o = opts(Layout::Equirect, 128, 64);
        o.units = Units::Luminance;
        let map = render(&sky, "cie:type=12,Lz=5000", None, &o).unwrap();
        let p = tmp("sky.hdr");
        write_hdr(&map, &p, |_, _| {}).unwrap();
        let back = image::open(&p).unwrap().to_rgb32f();
        assert_eq!(back.dimensions(), (128, 64));
        let grid = o.layout.grid(128, 64);
        for (i, j) in [(5, 2), (64, 16), (100, 30)] {
            let want = direct(&sky, &grid, i, j, &o);
            let got = back.get_pixel(i as u32, j as u32).0;
            let m = want.iter().cloned().fold(0.0, f64::max);
            for k in 0..3 {
                // RGBE keeps 8 bits of mantissa relative to the largest channel.
                assert!(
                    (got[k] as f64 - want[k]).abs() < m / 128.0,
                    "{got:?} {want:?}"
                );
            }
        }
        let head = String::from_utf8_lossy(&std::fs::read(&p).unwrap()[..2048]).into_owned();
        assert!(head.starts_with("#?RADIANCE\n"));
        assert!(head.contains("SKYLUM_MODEL=cie:type=12,Lz=5000"));
        assert!(head.contains("SKYLUM_WHITE=D65"));
    }

    #[test]
    fn sun_energy_is_radiance_times_solid_angle() {
        // The disc's energy in the map, sum (pixel - sky) x pixel solid angle, matches its
        // radiance times its solid angle; at a fine and at a coarse resolution, at a high sun.
        for (w, h, sz) in [(2048, 1024, 40.0), (64, 32, 40.0), (512, 256, 0.1)] {
            let s = Sun::from_degrees(sz, 135.0).unwrap();
            let sky = Model::parse("preetham:T=3").unwrap().sky(s).unwrap();
            let disc = SunDisc::preetham(s, 3.0).unwrap();
            let mut o = opts(Layout::Equirect, w, h);
            o.encoding = Encoding::Grey;
            o.units = Units::Luminance;
            let plain = render(&sky, "preetham:T=3", None, &o).unwrap();
            let lit = render(&sky, "preetham:T=3", Some(&disc), &o).unwrap();
            let grid = o.layout.grid(w, h);
            let mut energy = 0.0;
            for j in 0..h {
                for i in 0..w {
                    let d = lit.at(i, j)[1] as f64 - plain.at(i, j)[1] as f64;
                    if d != 0.0 {
                        energy += d * pixel_solid_angle(&grid, i, j);
                    }
                }
            }
            let want = disc.luminance() * disc.solid_angle();
            // The sky behind the disc is replaced: below 1e-4 of the disc's energy here; f32
            // pixels add ~1e-7.
            assert!(
                (energy / want - 1.0).abs() < 2e-4,
                "{w}x{h}: {energy} vs {want}"
            );
        }
    }

    #[test]
    fn a_setting_sun_is_cut_by_the_horizon() {
        // Sun centre 0.1 deg above the horizon, radius 0.2667 deg: part of the disc is below.
        let s = Sun::from_degrees(89.9, 200.0).unwrap();
        let sky = Model::parse("preetham:T=3").unwrap().sky(s).unwrap();
        let disc = SunDisc::preetham(s, 3.0).unwrap();
        let f = visible_fraction(&disc);
        // Circular segment: h = 0.1 + 0.2667 of the 0.5334 deg diameter is above.
        let (r, d) = (0.2667f64, 0.1f64);
        let seg = (r * r * (d / r).acos() - d * (r * r - d * d).sqrt()) / (PI * r * r);
        assert!((f - (1.0 - seg)).abs() < 2e-3, "{f} vs {}", 1.0 - seg);
        let mut o = opts(Layout::Equirect, 4096, 2048);
        o.encoding = Encoding::Grey;
        o.units = Units::Luminance;
        let plain = render(&sky, "preetham:T=3", None, &o).unwrap();
        let lit = render(&sky, "preetham:T=3", Some(&disc), &o).unwrap();
        let grid = o.layout.grid(4096, 2048);
        let mut energy = 0.0;
        for j in 0..2048 {
            for i in 0..4096 {
                let d = lit.at(i, j)[1] as f64 - plain.at(i, j)[1] as f64;
                if d != 0.0 {
                    assert!(j < 1024, "sun below the horizon at row {j}");
                    energy += d * pixel_solid_angle(&grid, i, j);
                }
            }
        }
        // This dim setting sun (air mass ~36) is only a few times brighter than the sky it
        // covers, so the sky it replaces counts: add it back.
        let behind: f64 = sun_coverage(&grid, &disc)
            .iter()
            .map(|&(i, j, c)| c * plain.at(i, j)[1] as f64 * pixel_solid_angle(&grid, i, j))
            .sum();
        let want = disc.luminance() * disc.solid_angle() * f;
        let got = energy + behind;
        assert!(
            (got / want - 1.0).abs() < 2e-3,
            "{got} vs {want} (sky behind {behind})"
        );
    }

    #[test]
    fn equirect_solid_angles_cover_the_sphere() {
        let g = Layout::Equirect.grid(64, 32);
        let total: f64 = (0..32)
            .flat_map(|j| (0..64).map(move |i| (i, j)))
            .map(|(i, j)| pixel_solid_angle(&g, i, j))
            .sum();
        assert!((total - 2.0 * TAU).abs() < 1e-12, "{total}");
        let f = Layout::Fisheye.grid(256, 256);
        let hemi: f64 = (0..256)
            .flat_map(|j| (0..256).map(move |i| (i, j)))
            .map(|(i, j)| pixel_solid_angle(&f, i, j))
            .sum();
        // Pixels cut by the horizon circle are counted whole or not at all.
        assert!((hemi / TAU - 1.0).abs() < 0.02, "{hemi}");
    }

    #[test]
    fn layout_convention_north_centre_east_right() {
        let g = Layout::Equirect.grid(360, 180);
        let (z, a) = g.angles(180, 45).unwrap();
        assert!((z.to_degrees() - 45.5).abs() < 1e-9);
        assert!(a.to_degrees().abs() < 1.0 || (a.to_degrees() - 360.0).abs() < 1.0);
        let (_, east) = g.angles(270, 45).unwrap();
        assert!(
            (east.to_degrees() - 90.5).abs() < 1e-9,
            "{}",
            east.to_degrees()
        );
    }

    #[test]
    fn ground_is_lambertian_not_a_mirror() {
        let s = Sun::from_degrees(30.0, 0.0).unwrap();
        let sky = Model::parse("preetham:T=3").unwrap().sky(s).unwrap();
        let mut o = opts(Layout::Equirect, 64, 32);
        o.ground = Ground::Constant(0.2);
        o.encoding = Encoding::Grey;
        o.units = Units::Luminance;
        let map = render(&sky, "preetham:T=3", None, &o).unwrap();
        let e = horizontal_illuminance_xyz(&sky, None, White::D65.chromaticity())[1];
        let want = 0.2 * e / PI;
        // Every ground pixel holds the same value, the Lambertian one.
        for j in 16..32 {
            for i in 0..64 {
                assert!((map.at(i, j)[1] as f64 / want - 1.0).abs() < 1e-6);
            }
        }
        assert!(Ground::parse("constant:1.5").is_err());
        assert!(Ground::parse("mirror").is_err());
        assert_eq!(
            Ground::parse("constant:0.3").unwrap(),
            Ground::Constant(0.3)
        );
    }

    #[test]
    fn fisheye_and_bad_options() {
        let sky = sky("preetham:T=2", 50.0, 200.0);
        let o = opts(Layout::Fisheye, 64, 64);
        let map = render(&sky, "preetham:T=2", None, &o).unwrap();
        assert_eq!(map.at(0, 0), [0.0; 3], "outside the circle");
        let grid = o.layout.grid(64, 64);
        let want = direct(&sky, &grid, 32, 32, &o);
        let got = map.at(32, 32);
        assert!((got[1] as f64 / want[1] - 1.0).abs() < 1e-6);
        assert!(opts(Layout::Fisheye, 64, 32).check().is_err());
        assert!(opts(Layout::Equirect, 0, 32).check().is_err());
        assert!(opts(Layout::Equirect, 32769, 32).check().is_err());
        let rel = Model::parse("cie:type=5")
            .unwrap()
            .sky(Sun::from_degrees(30.0, 0.0).unwrap())
            .unwrap();
        let disc = SunDisc::preetham(Sun::from_degrees(30.0, 0.0).unwrap(), 3.0).unwrap();
        assert!(render(&rel, "cie:type=5", Some(&disc), &o).is_err());
    }

    #[test]
    fn sun_alone() {
        let s = Sun::from_degrees(30.0, 0.0).unwrap();
        let sky = Model::parse("preetham:T=3").unwrap().sky(s).unwrap();
        let disc = SunDisc::preetham(s, 3.0).unwrap();
        let mut o = opts(Layout::Equirect, 128, 64);
        o.include_sky = false;
        o.ground = Ground::Constant(0.5);
        assert!(render(&sky, "preetham:T=3", None, &o).is_err());
        let map = render(&sky, "preetham:T=3", Some(&disc), &o).unwrap();
        // Zenith black, sun bright, ground lit by the sun alone.
        assert_eq!(map.at(10, 0), [0.0; 3]);
        let g = map.at(5, 50)[1] as f64;
        let want = 0.5 * horizontal_illuminance_xyz_sun(Some(&disc))[1] / PI / LUMINOUS_EFFICACY;
        // Linear sRGB G of a near-neutral colour is close to Y.
        assert!((g / want - 1.0).abs() < 0.1, "{g} vs {want}");
    }

    #[test]
    fn exr_bytes_repeat_and_attributes_are_in_name_order() {
        let sky = sky("preetham:T=2.5", 40.0, 135.0);
        let o = opts(Layout::Equirect, 64, 32);
        let map = render(&sky, "preetham:T=2.5", None, &o).unwrap();
        let (a, b) = (tmp("rep-a.exr"), tmp("rep-b.exr"));
        write_exr(&map, &a, Compression::Zip, |_, _| {}).unwrap();
        write_exr(&map, &b, Compression::Zip, |_, _| {}).unwrap();
        let bytes = std::fs::read(&a).unwrap();
        assert_eq!(bytes, std::fs::read(&b).unwrap());
        let mut names = Vec::new();
        let mut k = 8;
        while bytes[k] != 0 {
            let end = k + bytes[k..].iter().position(|&c| c == 0).unwrap();
            names.push(String::from_utf8_lossy(&bytes[k..end]).into_owned());
            let t = end + 1 + bytes[end + 1..].iter().position(|&c| c == 0).unwrap();
            k = t + 5 + i32::from_le_bytes(bytes[t + 1..t + 5].try_into().unwrap()) as usize;
        }
        let mut sorted = names.clone();
        sorted.sort();
        assert_eq!(names, sorted);
        assert_eq!(names.len(), 8 + 1 + map.metadata.len(), "{names:?}");
    }

    /// A synthetic source that records the bands it is asked for.
    struct Counting {
        w: usize,
        h: usize,
        calls: std::sync::Mutex<Vec<Range<usize>>>,
    }

    impl PixelRows for Counting {
        fn width(&self) -> usize {
            self.w
        }
        fn height(&self) -> usize {
            self.h
        }
        fn metadata(&self) -> &[(String, String)] {
            &[]
        }
        fn chromaticities(&self) -> Option<([[f64; 2]; 3], [f64; 2])> {
            None
        }
        fn rows(
            &self,
            rows: Range<usize>,
            out: &mut [[f32; 3]],
        ) -> Result<DiagnosticLog, EnvMapError> {
            for (k, p) in out.iter_mut().enumerate() {
                let (i, j) = (k % self.w, rows.start + k / self.w);
                *p = [i as f32, j as f32, (i * j) as f32 * 0.5];
            }
            self.calls.lock().unwrap().push(rows);
            Ok(DiagnosticLog::new())
        }
    }

    #[test]
    fn writers_stream_in_bounded_strips() {
        // A 32768 x 32768 map allocated 12.9 GB and aborted. The writers now
        // ask for at most 32 rows at a time and hold about STRIP_PIXELS pixels: here a 2048 x
        // 2048 source (4 Mpixel, 4 strips) is written in bands and reads back exactly.
        for c in [Compression::None, Compression::Zip, Compression::Piz] {
            let src = Counting {
                w: 2048,
                h: 2048,
                calls: Default::default(),
            };
            let p = tmp(&format!("stream-{}.exr", c.name()));
            write_exr(&src, &p, c, |_, _| {}).unwrap();
            let calls = src.calls.into_inner().unwrap();
            assert!(calls.iter().all(|r| r.len() <= 32), "{c:?}");
            assert_eq!(calls.iter().map(|r| r.len()).sum::<usize>(), 2048);
            let back = image::open(&p).unwrap().to_rgb32f();
            for (i, j) in [(0, 0), (2047, 0), (5, 1000), (2047, 2047), (1024, 1537)] {
                let want = [i as f32, j as f32, (i * j) as f32 * 0.5];
                assert_eq!(
                    back.get_pixel(i as u32, j as u32).0,
                    want,
                    "{c:?} ({i}, {j})"
                );
            }
        }
        let src = Counting {
            w: 300,
            h: 7000,
            calls: Default::default(),
        };
        let p = tmp("stream.hdr");
        write_hdr(&src, &p, |_, _| {}).unwrap();
        assert!(src.calls.lock().unwrap().iter().all(|r| r.len() <= 32));
        assert_eq!(
            image::open(&p).unwrap().to_rgb32f().dimensions(),
            (300, 7000)
        );
    }

    #[test]
    fn a_non_finite_pixel_is_refused_and_nothing_written() {
        let s = sky("preetham:T=2.5", 40.0, 135.0);
        let o = opts(Layout::Equirect, 64, 32);
        let mut map = render(&s, "preetham:T=2.5", None, &o).unwrap();
        map.pixels[3 * 64 + 7][1] = f32::NAN;
        for (p, r) in [
            (
                tmp("nan.exr"),
                write_exr(&map, &tmp("nan.exr"), Compression::Rle, |_, _| {}),
            ),
            (tmp("nan.hdr"), write_hdr(&map, &tmp("nan.hdr"), |_, _| {})),
        ] {
            match r {
                Err(EnvMapError::NonFinite { i: 7, j: 3, .. }) => {}
                other => panic!("{other:?}"),
            }
            assert!(!p.exists());
        }
        // A sky whose values overflow: refused at render.
        let huge = sky("preetham:T=1e308", 40.0, 0.0);
        let mut o = opts(Layout::Equirect, 64, 32);
        assert!(matches!(
            render(&huge, "preetham:T=1e308", None, &o),
            Err(EnvMapError::Invalid(_))
        ));
        o.units = Units::Relative;
        assert!(matches!(
            render(&huge, "preetham:T=1e308", None, &o),
            Err(EnvMapError::NonFinite { .. })
        ));
    }

    #[test]
    fn a_failed_write_is_a_write_error() {
        // A write that fails late is EnvMapError::Write (the CLI's status 1
        // through From<RenderError>), not a refusal of the input.
        let s = sky("preetham:T=2.5", 40.0, 135.0);
        let map = render(&s, "p", None, &opts(Layout::Equirect, 16, 8)).unwrap();
        let p = tmp("no-such-folder").join("x.exr");
        assert!(matches!(
            write_exr(&map, &p, Compression::Rle, |_, _| {}),
            Err(EnvMapError::Write(_))
        ));
        assert!(matches!(
            write_hdr(&map, &p.with_extension("hdr"), |_, _| {}),
            Err(EnvMapError::Write(_))
        ));
    }

    #[test]
    fn units_follow_the_sky_scale() {
        let rel = sky("cie:type=12", 40.0, 0.0);
        let mut o = opts(Layout::Equirect, 64, 32);
        o.encoding = Encoding::Grey;
        for u in [Units::Radiance, Units::Luminance] {
            o.units = u;
            assert!(matches!(
                render(&rel, "cie:type=12", None, &o),
                Err(EnvMapError::Invalid(m)) if m.contains("relative luminance only")
            ));
        }
        // Sun on the horizon, Lz by Kittler & Darula's eq. 12: NaN, no absolute scale.
        let kd = sky("cie:type=12,Dv=20000,zenith=kd", 90.0, 0.0);
        assert!(matches!(kd.absolute_scale(), AbsoluteScale::Invalid { .. }));
        o.units = Units::Radiance;
        assert!(render(&kd, "kd", None, &o).is_err());
        o.units = Units::Relative;
        let m = render(&kd, "kd", None, &o).unwrap();
        assert!(m
            .metadata
            .iter()
            .any(|(k, v)| k == "units" && v.contains("relative")));
        // An absolute sky in relative units is its luminance map over Lz, the sun included.
        let s = Sun::from_degrees(30.0, 90.0).unwrap();
        let abs = Model::parse("preetham:T=3").unwrap().sky(s).unwrap();
        let disc = SunDisc::preetham(s, 3.0).unwrap();
        let lz = abs.zenith().luminance.unwrap();
        let mut o = opts(Layout::Equirect, 256, 128);
        o.ground = Ground::Constant(0.3);
        o.units = Units::Luminance;
        let lum = render(&abs, "p", Some(&disc), &o).unwrap();
        o.units = Units::Relative;
        let r = render(&abs, "p", Some(&disc), &o).unwrap();
        for (a, b) in lum.pixels.iter().zip(&r.pixels) {
            for k in 0..3 {
                let want = a[k] as f64 / lz;
                assert!(
                    (b[k] as f64 - want).abs() <= 1e-6 * want.abs().max(1e-30),
                    "{a:?} {b:?}"
                );
            }
        }
    }

    #[test]
    fn a_d65_sky_is_neutral() {
        // One D65 for the sky's white and the encoding's.
        let sky = sky("cie:type=12,Lz=5000", 40.0, 0.0);
        let mut o = opts(Layout::Equirect, 64, 32);
        o.units = Units::Luminance;
        let map = render(&sky, "cie", None, &o).unwrap();
        for p in &map.pixels[..64 * 16] {
            assert!(
                (p[0] / p[1] - 1.0).abs() < 1e-6 && (p[2] / p[1] - 1.0).abs() < 1e-6,
                "{p:?}"
            );
        }
    }

    #[test]
    fn rgbe_encoding() {
        assert_eq!(rgbe([0.0; 3]), [0; 4]);
        // 1.0 = 0.5 x 2^1: mantissa 128, exponent 129.
        assert_eq!(rgbe([1.0, 0.5, 0.25]), [128, 64, 32, 129]);
        assert_eq!(rgbe([-1.0, 0.0, 0.0]), [0; 4]);
    }
}
