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
    /// pbrt-v4's square equal-area octahedral map of the whole sphere (Clarberg 2008;
    /// [`equal_area_to_direction`]): every pixel the same solid angle, `4 pi / N^2`.
    EqualArea,
}

impl Layout {
    /// `equirect`, `fisheye` or `equal-area`.
    pub fn from_name(name: &str) -> Option<Layout> {
        match name {
            "equirect" | "equirectangular" => Some(Layout::Equirect),
            "fisheye" => Some(Layout::Fisheye),
            "equal-area" | "equalarea" => Some(Layout::EqualArea),
            _ => None,
        }
    }

    /// The name [`Layout::from_name`] reads.
    pub fn name(&self) -> &'static str {
        match self {
            Layout::Equirect => "equirect",
            Layout::Fisheye => "fisheye",
            Layout::EqualArea => "equal-area",
        }
    }

    /// The pixel grid of the layout (`None` for [`Layout::EqualArea`], which is not one of
    /// [`skylum::projection::Projection`]'s: its pixels are [`equal_area_pixel_direction`]).
    pub fn grid(&self, width: usize, height: usize) -> Option<PixelGrid> {
        Some(match self {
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
            Layout::EqualArea => return None,
        })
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
            Layout::EqualArea => {
                "pbrt-v4 equal-area octahedral square (Clarberg 2008), whole sphere, every pixel \
                 4 pi / N^2 sr: pixel (i, j) (row j from the top) is the direction \
                 EqualAreaSquareToSphere((i + 0.5) / N, (j + 0.5) / N) in the frame x east, \
                 y north, z up (pbrt-v4's light space with no transform: zenith +z at the \
                 centre, nadir at the corners, east +x at the middle of the right edge, north \
                 +y at the middle of the bottom edge); upper hemisphere the inscribed diamond"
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
        if self.layout == Layout::EqualArea && self.width != self.height {
            return Err(format!(
                "an equal-area map (pbrt-v4's) is square: got {}x{}; give NxN, e.g. 1024x1024",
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
    /// The spectral channels (name, wavelength in nm), in name order; none by default
    /// ([`Spectral`]).
    fn spectral_channels(&self) -> &[(String, f64)] {
        &[]
    }
    /// Writes the spectral values of rows `rows` into `out` (per pixel, one value per channel
    /// of [`PixelRows::spectral_channels`], in that order).
    fn spectral_rows(&self, _rows: Range<usize>, _out: &mut [f32]) -> Result<(), EnvMapError> {
        Ok(())
    }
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

mod equal_area;
mod illuminance;
mod renderer;
mod spectral;
mod sun_disc;
mod sun_light;
mod write;

pub use equal_area::*;
pub use illuminance::*;
pub use renderer::*;
pub use spectral::*;
pub use sun_disc::*;
pub use sun_light::*;
pub use write::*;

#[cfg(test)]
mod tests;
#[cfg(test)]
mod tests_renderers;
