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
//! - Values: absolute CIE XYZ of each direction (the model's chromaticity, or the stated
//!   [`White`] for luminance-only models), then linear sRGB or ACES2065-1, in
//!   [`Units::Radiance`] (`XYZ / 683 lm/W`, W m^-2 sr^-1 weighted by the CIE 1931 functions, the
//!   convention of Hosek & Wilkie's XYZ/RGB output) or [`Units::Luminance`] (cd/m^2). A sky with
//!   relative luminance only is written relative to its zenith.
//! - The sun ([`skylum::sunlight::SunDisc`]) is drawn with its true angular size. Its pixels
//!   are found by supersampling each pixel near the disc; the coverages are then normalised so
//!   that the map holds exactly the disc's energy, `L_sun x solid angle`, whatever the resolution
//!   (a disc smaller than a pixel included). The sky behind the disc is replaced by the disc.

use crate::canvas::{write_atomically, RenderError};
use skylum::angles::{SkyDirection, Sun};
use skylum::colour::{
    xyy_to_xyz, xyz_to_aces2065_1, xyz_to_linear_srgb, AcesAdaptation, White, ACES_AP0_PRIMARIES,
    ACES_WHITE, LUMINOUS_EFFICACY, SRGB_PRIMARIES, SRGB_WHITE,
};
use skylum::diagnostics::DiagnosticLog;
use skylum::field::{bulk_diagnostics, evaluate_directions, evaluate_rows, BulkSample, ZenithRows};
use skylum::grid::PixelGrid;
use skylum::integrate::Quadrature;
use skylum::models::Sky;
use skylum::projection::{Orientation, Projection};
use skylum::sunlight::SunDisc;
use std::f64::consts::{FRAC_PI_2, PI, TAU};
use std::path::Path;

/// Largest width or height accepted, pixels.
pub const MAX_SIDE: usize = 32768;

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
    /// `XYZ / 683 lm/W`: W m^-2 sr^-1, weighted by the CIE 1931 functions (the default).
    #[default]
    Radiance,
    /// cd/m^2 (`Y` is the luminance).
    Luminance,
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

/// Converts absolute XYZ to the map's encoding and units.
#[derive(Debug, Clone, Copy)]
struct Encoder {
    encoding: Encoding,
    scale: f64,
}

impl Encoder {
    fn new(units: Units, encoding: Encoding) -> Self {
        let scale = match units {
            Units::Radiance => 1.0 / LUMINOUS_EFFICACY,
            Units::Luminance => 1.0,
        };
        Self { encoding, scale }
    }

    #[inline]
    fn encode(&self, xyz: [f64; 3]) -> [f64; 3] {
        let v = match self.encoding {
            Encoding::LinearSrgb => xyz_to_linear_srgb(xyz),
            Encoding::Aces => xyz_to_aces2065_1(xyz, AcesAdaptation::None),
            Encoding::Grey => [xyz[1]; 3],
        };
        [v[0] * self.scale, v[1] * self.scale, v[2] * self.scale]
    }
}

/// Absolute XYZ of a bulk value: luminance (or relative luminance for a relative sky) with the
/// model's chromaticity or the white's.
#[inline]
fn bulk_xyz(b: &BulkSample, white: [f64; 2]) -> [f64; 3] {
    let lum = if b.luminance.is_nan() {
        b.relative
    } else {
        b.luminance
    };
    let (x, y) = if b.x.is_nan() {
        (white[0], white[1])
    } else {
        (b.x, b.y)
    };
    xyy_to_xyz(x, y, lum)
}

/// Renders the sky (and `sun`, if given) into an environment map.
///
/// `model_spec` is recorded in the metadata. The caller checks the options first
/// ([`EnvMapOptions::check`]); a sun needs an absolute sky (one with luminance), which is
/// checked here.
pub fn render(
    sky: &Sky,
    model_spec: &str,
    sun: Option<&SunDisc>,
    opts: &EnvMapOptions,
) -> Result<EnvMap, String> {
    opts.check()?;
    if !opts.include_sky && sun.is_none() {
        return Err("neither the sky nor the sun is drawn: nothing to write".into());
    }
    let absolute = sky.zenith().luminance.is_some();
    if sun.is_some() && !absolute {
        return Err(format!(
            "the sun disc needs a sky with absolute luminance; {model_spec} is relative only \
             (give its zenith luminance, e.g. Lz= or Dv=)"
        ));
    }
    let (w, h) = (opts.width, opts.height);
    let grid = opts.layout.grid(w, h);
    let white = opts.white.chromaticity();
    let enc = Encoder::new(opts.units, opts.encoding);
    let mut pixels = vec![[0f32; 3]; w * h];
    let mut diagnostics = DiagnosticLog::new();
    let to_f32 = |v: [f64; 3]| [v[0] as f32, v[1] as f32, v[2] as f32];

    // The sky.
    match opts.layout {
        _ if !opts.include_sky => {}
        Layout::Equirect => {
            // Rows down to the horizon (a row centred on it included) are sky.
            let sky_rows: Vec<f64> = (0..h)
                .map(|j| (j as f64 + 0.5) * PI / h as f64)
                .take_while(|&z| z <= FRAC_PI_2)
                .collect();
            let azimuths: Vec<f64> = (0..w)
                .map(|i| grid.angles(i, 0).map_or(0.0, |(_, a)| a))
                .collect();
            let rows = ZenithRows::new(sky_rows, azimuths).map_err(|e| e.to_string())?;
            let mut out = vec![BulkSample::default(); rows.len()];
            evaluate_rows(sky, &rows, &mut out);
            diagnostics.merge(bulk_diagnostics(sky, &rows, &out));
            convert(&out, &mut pixels[..rows.len()], |b| {
                to_f32(enc.encode(bulk_xyz(b, white)))
            });
        }
        Layout::Fisheye => {
            let mut index = Vec::new();
            let mut dirs = Vec::new();
            for j in 0..h {
                for i in 0..w {
                    if let Some(d) = grid.direction(i, j) {
                        index.push(j * w + i);
                        dirs.push(d);
                    }
                }
            }
            let mut out = vec![BulkSample::default(); dirs.len()];
            evaluate_directions(sky, &dirs, &mut out);
            diagnostics.extend(sky.diagnostics());
            let name = sky.name();
            for ((&k, b), d) in index.iter().zip(&out).zip(&dirs) {
                pixels[k] = to_f32(enc.encode(bulk_xyz(b, white)));
                if !(b.relative.is_finite() && b.relative >= 0.0) || b.luminance < 0.0 {
                    diagnostics.extend(skylum::diagnostics::check_sample(name, d, &b.to_sample()));
                }
            }
        }
    }

    // The sun.
    let mut sun_note = "none".to_string();
    if let Some(disc) = sun {
        draw_sun(&grid, disc, &mut pixels, &enc);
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
    let mut ground_note = "black (zero radiance below the horizon)".to_string();
    if let (Ground::Constant(albedo), Layout::Equirect) = (opts.ground, opts.layout) {
        let e = if opts.include_sky {
            horizontal_illuminance_xyz(sky, sun, white)
        } else {
            horizontal_illuminance_xyz_sun(sun)
        };
        let l = [albedo * e[0] / PI, albedo * e[1] / PI, albedo * e[2] / PI];
        let v = to_f32(enc.encode(l));
        let first = (0..h)
            .position(|j| (j as f64 + 0.5) * PI / h as f64 > FRAC_PI_2)
            .unwrap_or(h);
        pixels[first * w..].fill(v);
        ground_note = format!(
            "Lambertian, albedo {albedo}, lit by {}: L = albedo E_h / pi with \
             E_h = {:.6e} (Y, lx or relative units)",
            match (opts.include_sky, sun.is_some()) {
                (true, true) => "the sky and the sun",
                (true, false) => "the sky",
                _ => "the sun",
            },
            e[1]
        );
    } else if let (Ground::Constant(albedo), Layout::Fisheye) = (opts.ground, opts.layout) {
        ground_note = format!("albedo {albedo} given, but a fisheye shows no ground");
    }

    let units = match (absolute, opts.units) {
        (false, _) => "relative to the zenith luminance (the sky has no absolute scale)",
        (true, Units::Radiance) => {
            "W m^-2 sr^-1: CIE XYZ / 683 lm/W (Y x 683 lm/W = luminance in cd/m^2; not Radiance's \
             179 lm/W convention)"
        }
        (true, Units::Luminance) => "cd/m^2 (CIE Y = luminance)",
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
    let s = sky.sun();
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
        ("units".into(), units.to_string()),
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
    Ok(EnvMap {
        width: w,
        height: h,
        pixels,
        metadata,
        chromaticities,
        diagnostics,
    })
}

/// `out[k] = f(&src[k])` on every core.
fn convert(src: &[BulkSample], out: &mut [[f32; 3]], f: impl Fn(&BulkSample) -> [f32; 3] + Sync) {
    use rayon::prelude::*;
    out.par_chunks_mut(8192)
        .zip(src.par_chunks(8192))
        .for_each(|(o, s)| {
            for (p, b) in o.iter_mut().zip(s) {
                *p = f(b);
            }
        });
}

/// Horizontal illuminance (XYZ, `Y` in lx) from the sky, `int L cos Z d omega`
/// ([`Quadrature::cos_weighted`]), plus the sun's `L Omega cos theta_s` when it is drawn.
pub fn horizontal_illuminance_xyz(sky: &Sky, sun: Option<&SunDisc>, white: [f64; 2]) -> [f64; 3] {
    let q = Quadrature::default();
    let az0 = sky.sun().azimuth();
    let mut e = [0.0; 3];
    for (k, v) in e.iter_mut().enumerate() {
        *v = q.cos_weighted(az0, |z, a| {
            let d = SkyDirection::new(z, a).expect("quadrature nodes lie on the hemisphere");
            bulk_xyz(&BulkSample::from_sample(&sky.sample(&d)), white)[k]
        });
    }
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

/// Draws the disc: each touched pixel becomes `(1 - f) sky + f_n L_sun`, where `f` is its
/// coverage and `f_n = f Omega_seen / sum(f Omega)` the coverage normalised so that the pixels
/// hold the energy of the disc's visible part exactly (`Omega_seen` = solid angle times
/// [`visible_fraction`]). If no subsample hit the disc, the pixel of its centre takes it.
fn draw_sun(grid: &PixelGrid, disc: &SunDisc, pixels: &mut [[f32; 3]], enc: &Encoder) {
    let mut cov = sun_coverage(grid, disc);
    if cov.is_empty() {
        let s = disc.sun();
        if let Some((px, py)) = grid.pixel_of(s.zenith(), s.azimuth()) {
            let i = (px.floor() as usize).min(grid.width - 1);
            let j = (py.floor() as usize).min(grid.height - 1);
            cov.push((i, j, 1.0));
        }
    }
    let weight: f64 = cov
        .iter()
        .map(|&(i, j, f)| f * pixel_solid_angle(grid, i, j))
        .sum();
    if weight <= 0.0 {
        return;
    }
    let l = enc.encode(disc.xyz());
    let seen = disc.solid_angle() * visible_fraction(disc);
    for (i, j, f) in cov {
        let fnorm = f * seen / weight;
        let p = &mut pixels[j * grid.width + i];
        for k in 0..3 {
            p[k] = ((1.0 - f.min(1.0)) * p[k] as f64 + fnorm * l[k]) as f32;
        }
    }
}

/// Writes an OpenEXR file: 32-bit float RGB, uncompressed scan lines, the encoding's primaries
/// in the standard `chromaticities` attribute, and every metadata entry as a text attribute
/// `skylum.NAME`.
pub fn write_exr(map: &EnvMap, path: &Path) -> Result<(), RenderError> {
    use exr::meta::attribute::{AttributeValue, Chromaticities, Text};
    use exr::prelude::*;
    let (w, h) = (map.width, map.height);
    let channels = SpecificChannels::rgb(|Vec2(x, y): Vec2<usize>| {
        let p = map.pixels[y * w + x];
        (p[0], p[1], p[2])
    });
    let mut attrs = LayerAttributes::named("skylum envmap");
    attrs.software_name = Some(Text::from(
        format!("skylum {}", env!("CARGO_PKG_VERSION")).as_str(),
    ));
    let layer = Layer::new(
        (w, h),
        attrs,
        exr::prelude::Encoding::UNCOMPRESSED,
        channels,
    );
    let mut image = Image::from_layer(layer);
    if let Some((p, wh)) = map.chromaticities {
        let v = |c: [f64; 2]| Vec2(c[0] as f32, c[1] as f32);
        image.attributes.chromaticities = Some(Chromaticities {
            red: v(p[0]),
            green: v(p[1]),
            blue: v(p[2]),
            white: v(wh),
        });
    }
    for (k, v) in &map.metadata {
        image.attributes.other.insert(
            Text::from(format!("skylum.{k}").as_str()),
            AttributeValue::Text(Text::from(v.as_str())),
        );
    }
    write_atomically(path, |tmp| {
        image
            .write()
            .non_parallel()
            .to_file(tmp)
            .map_err(|e| e.to_string())
    })
}

/// Writes a Radiance HDR (RGBE) file: the `#?RADIANCE` header with `FORMAT=32-bit_rle_rgbe`,
/// `PRIMARIES=` for a colour encoding, one `SKYLUM_NAME=value` line per metadata entry, then flat
/// (not run-length encoded) scan lines from the top (`-Y H +X W`). RGBE holds no negative values:
/// those are written as 0 (the EXR keeps them).
pub fn write_hdr(map: &EnvMap, path: &Path) -> Result<(), RenderError> {
    let mut bytes = Vec::with_capacity(map.width * map.height * 4 + 4096);
    let mut header = String::from("#?RADIANCE\n");
    header.push_str("FORMAT=32-bit_rle_rgbe\n");
    if let Some((p, w)) = map.chromaticities {
        header.push_str(&format!(
            "PRIMARIES= {} {} {} {} {} {} {} {}\n",
            p[0][0], p[0][1], p[1][0], p[1][1], p[2][0], p[2][1], w[0], w[1]
        ));
    }
    for (k, v) in &map.metadata {
        let v = v.replace('\n', " ");
        header.push_str(&format!("SKYLUM_{}={v}\n", k.to_ascii_uppercase()));
    }
    header.push_str(&format!("\n-Y {} +X {}\n", map.height, map.width));
    bytes.extend_from_slice(header.as_bytes());
    for p in &map.pixels {
        bytes.extend_from_slice(&rgbe(*p));
    }
    write_atomically(path, |tmp| {
        std::fs::write(tmp, &bytes).map_err(|e| e.to_string())
    })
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
        // Issue 6: an EXR written by skylum, read back through the image crate, holds the values
        // of a direct evaluation at sampled pixels.
        let sky = sky("preetham:T=2.5", 40.0, 135.0);
        let o = opts(Layout::Equirect, 256, 128);
        let map = render(&sky, "preetham:T=2.5", None, &o).unwrap();
        let p = tmp("sky.exr");
        write_exr(&map, &p).unwrap();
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
        write_hdr(&map, &p).unwrap();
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
        // Issue 6: the disc's energy in the map, sum (pixel - sky) x pixel solid angle, matches its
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
    fn rgbe_encoding() {
        assert_eq!(rgbe([0.0; 3]), [0; 4]);
        // 1.0 = 0.5 x 2^1: mantissa 128, exponent 129.
        assert_eq!(rgbe([1.0, 0.5, 0.25]), [128, 64, 32, 129]);
        assert_eq!(rgbe([-1.0, 0.0, 0.0]), [0; 4]);
    }
}
