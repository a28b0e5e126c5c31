//! The sun as a light of its own, for renderers that sample it better than a few bright pixels:
//! its direction in skylum's frame and in each renderer's, its size, radiance and irradiance in
//! the map's units, and the lines that put it in a Mitsuba 3, pbrt-v4 or Blender scene
//! (`skylum envmap --sun light` writes them beside the map as `FILE.sun.json`).
//!
//! Frames, each with the map read as that renderer reads it and no transform on the light:
//!
//! - skylum: `x` east, `y` north, `z` up.
//! - Mitsuba 3 `envmap` reading skylum's equirect map: `+y` up; a direction `d` is looked up at
//!   `u = atan2(d_x, -d_z) / 2 pi`, `v = acos(d_y) / pi` (mitsuba3 `src/emitters/envmap.cpp`,
//!   `eval`), and skylum's map has north at `u = 1/2` and east at `u = 3/4`, so north is `+z`,
//!   east `-x`: `(x, y, z) = (-east, up, north)`. Checked by rendering in `tests/mitsuba/check.py`.
//! - pbrt-v4 `infinite` light reading skylum's equal-area map: skylum's frame itself (see
//!   [`equal_area_to_direction`]), zenith `+z`.
//! - Blender (Cycles) world texture reading skylum's equirect map: `u = 1/2 - atan2(d_y, d_x) / 2
//!   pi` with the top row `+z` (Cycles `direction_to_equirectangular`, range `(-2 pi, pi, -pi,
//!   pi / 2)`), so north is `+x`, east `-y`: `(x, y, z) = (north, -east, up)`.

use super::*;
use serde_json::{json, Value};

/// The sun for a renderer: what `FILE.sun.json` holds.
#[derive(Debug, Clone, PartialEq)]
pub struct SunLight {
    /// Zenith angle of the sun's centre, degrees.
    pub zenith_deg: f64,
    /// Azimuth of the sun's centre, clockwise from north, degrees.
    pub azimuth_deg: f64,
    /// Unit vector towards the sun, skylum's frame (`x` east, `y` north, `z` up).
    pub to_sun: [f64; 3],
    /// Angular radius of the disc, degrees.
    pub radius_deg: f64,
    /// Solid angle of the disc, sr.
    pub solid_angle_sr: f64,
    /// The fraction of the disc above the horizon ([`visible_fraction`]).
    pub visible_fraction: f64,
    /// Luminance of the disc, cd/m^2.
    pub luminance_cd_m2: f64,
    /// Chromaticity of the disc (CIE 1931 x, y).
    pub chromaticity: [f64; 2],
    /// The disc's radiance in the map's encoding and units (what a pixel wholly inside the disc
    /// would hold).
    pub radiance: [f64; 3],
    /// Irradiance on a plane facing the sun, map's encoding and units x sr: `radiance x solid
    /// angle x visible fraction` (W m^-2 in radiance units).
    pub irradiance: [f64; 3],
    /// Illuminance on a plane facing the sun, lx.
    pub normal_illuminance_lx: f64,
    /// Illuminance on the horizontal, lx: `normal x cos(zenith)`.
    pub horizontal_illuminance_lx: f64,
    /// Spectral radiance of the disc, (nm, W m^-2 sr^-1 nm^-1), on its own grid.
    pub spectral_radiance: Vec<(f64, f64)>,
    /// The map's units and encoding in words.
    pub units: String,
}

impl SunLight {
    /// The sun `disc` of a sky as a light, in the units and encoding `opts` gives a map (in
    /// relative units, divided by the zenith luminance of `sky`, as the map's pixels are).
    pub fn new(sky: &Sky, disc: &SunDisc, opts: &EnvMapOptions) -> Result<SunLight, EnvMapError> {
        let factor = match (opts.units, sky.absolute_scale()) {
            (Units::Relative, AbsoluteScale::Absolute(lz)) => 1.0 / lz,
            (_, AbsoluteScale::Absolute(_)) => 1.0,
            _ => {
                return Err(EnvMapError::Invalid(
                    "the sun as a light needs a sky with a valid absolute luminance".into(),
                ))
            }
        };
        let enc = Encoder::new(opts.units, opts.encoding);
        let radiance = enc.encode(disc.xyz().map(|c| c * factor));
        let seen = visible_fraction(disc);
        let omega = disc.solid_angle();
        let s = disc.sun();
        let normal = disc.normal_illuminance() * seen;
        let spectrum = disc.spectral_radiance();
        let units = match opts.units {
            Units::Radiance => "W m^-2 sr^-1 (CIE XYZ / 683 lm/W); irradiance W m^-2",
            Units::Luminance => "cd/m^2 (CIE Y); irradiance lx",
            Units::Relative => "relative to the zenith luminance; irradiance x sr",
        };
        let encoding = match opts.encoding {
            Encoding::LinearSrgb => "linear sRGB",
            Encoding::Aces => "ACES2065-1",
            Encoding::Grey => "grey (Y in every channel)",
        };
        Ok(SunLight {
            zenith_deg: s.zenith().to_degrees(),
            azimuth_deg: s.azimuth().to_degrees(),
            to_sun: s.direction().unit_vector(),
            radius_deg: disc.radius().to_degrees(),
            solid_angle_sr: omega,
            visible_fraction: seen,
            luminance_cd_m2: disc.luminance(),
            chromaticity: disc.chromaticity(),
            radiance,
            irradiance: radiance.map(|c| c * omega * seen),
            normal_illuminance_lx: normal,
            horizontal_illuminance_lx: normal * s.zenith().cos(),
            spectral_radiance: spectrum
                .wavelengths()
                .zip(spectrum.values().iter().copied())
                .collect(),
            units: format!("{units}, {encoding}"),
        })
    }

    /// Towards the sun in the frame of Mitsuba 3's `envmap` reading skylum's equirect map:
    /// `(-east, up, north)`.
    pub fn to_sun_mitsuba(&self) -> [f64; 3] {
        let [e, n, u] = self.to_sun;
        [-e, u, n]
    }

    /// Towards the sun in Blender's world frame reading skylum's equirect map:
    /// `(north, -east, up)`.
    pub fn to_sun_blender(&self) -> [f64; 3] {
        let [e, n, u] = self.to_sun;
        [n, -e, u]
    }

    /// Mitsuba 3's `directional` emitter as XML: `direction` the light's travel (from the sun),
    /// `irradiance` in the map's units (Mitsuba's `directional`: "irradiance", W m^-2 in radiance
    /// units; the same units as the `envmap`'s pixels, so no scale between them).
    pub fn mitsuba_xml(&self) -> String {
        let d = self.to_sun_mitsuba().map(|c| -c);
        let e = self.irradiance;
        format!(
            "<emitter type=\"directional\">\n    <vector name=\"direction\" x=\"{}\" y=\"{}\" \
             z=\"{}\"/>\n    <rgb name=\"irradiance\" value=\"{}, {}, {}\"/>\n</emitter>",
            num(d[0]),
            num(d[1]),
            num(d[2]),
            num(e[0]),
            num(e[1]),
            num(e[2])
        )
    }

    /// The same emitter as the dictionary `mitsuba.load_dict` takes.
    pub fn mitsuba_dict(&self) -> Value {
        let d = self.to_sun_mitsuba().map(|c| -c);
        json!({
            "type": "directional",
            "direction": clean(d),
            "irradiance": {"type": "rgb", "value": self.irradiance},
        })
    }

    /// pbrt-v4's `distant` light, in the frame of its `infinite` light reading skylum's
    /// equal-area map (skylum's frame): `from` the sun, `to` the origin, `L` the irradiance in
    /// the map's units. pbrt-v4 divides both lights by the same photometric normalisation of the
    /// colour space's illuminant (`scale /= SpectrumToPhotometric(&colorSpace->illuminant)`,
    /// `src/pbrt/lights.cpp`, `Light::Create` and `DistantLight::Create`), so `scale` 1 on both
    /// keeps them on one scale.
    pub fn pbrt_distant(&self) -> String {
        let s = self.to_sun;
        let e = self.irradiance;
        format!(
            "LightSource \"distant\" \"point3 from\" [ {} {} {} ] \"point3 to\" [ 0 0 0 ] \
             \"rgb L\" [ {} {} {} ] \"float scale\" 1",
            num(s[0]),
            num(s[1]),
            num(s[2]),
            num(e[0]),
            num(e[1]),
            num(e[2])
        )
    }

    /// Blender's Sun light strength: irradiance on a plane facing the sun, W m^-2, Blender's
    /// watts being photometric at 683 lm/W (Blender manual, "Light Objects": a sun's strength is
    /// in W/m^2): `E_v / 683`.
    pub fn blender_strength_w_m2(&self) -> f64 {
        self.normal_illuminance_lx / LUMINOUS_EFFICACY
    }

    /// Everything above as JSON (the `FILE.sun.json` beside a map), `map` the map's file name.
    pub fn to_json(&self, map: &str) -> Value {
        let (nm, l): (Vec<f64>, Vec<f64>) = self.spectral_radiance.iter().copied().unzip();
        let f = self.solid_angle_sr * self.visible_fraction;
        json!({
            "software": format!("skylum {}", env!("CARGO_PKG_VERSION")),
            "map": map,
            "map_without_sun": true,
            "units": self.units,
            "zenith_deg": self.zenith_deg,
            "azimuth_deg": self.azimuth_deg,
            "direction_to_sun": {
                "skylum": clean(self.to_sun),
                "skylum_frame": "x east, y north, z up",
                "mitsuba": clean(self.to_sun_mitsuba()),
                "mitsuba_frame": "Mitsuba 3 envmap reading the equirect map: x west, y up, z north",
                "pbrt": clean(self.to_sun),
                "pbrt_frame": "pbrt-v4 infinite light reading the equal-area map, no transform: \
                               x east, y north, z up",
                "blender": clean(self.to_sun_blender()),
                "blender_frame": "Blender world texture reading the equirect map: x north, \
                                  y west, z up",
            },
            "angular_radius_deg": self.radius_deg,
            "solid_angle_sr": self.solid_angle_sr,
            "visible_fraction": self.visible_fraction,
            "luminance_cd_m2": self.luminance_cd_m2,
            "chromaticity_xy": self.chromaticity,
            "radiance": self.radiance,
            "irradiance_normal": self.irradiance,
            "illuminance_normal_lx": self.normal_illuminance_lx,
            "illuminance_horizontal_lx": self.horizontal_illuminance_lx,
            "spectral": {
                "wavelength_nm": nm,
                "radiance_w_m2_sr_nm": l,
                "irradiance_normal_w_m2_nm": l.iter().map(|v| v * f).collect::<Vec<f64>>(),
            },
            "mitsuba": {
                "xml": self.mitsuba_xml(),
                "dict": self.mitsuba_dict(),
                "note": "with the equirect map as <emitter type=\"envmap\"> (scale 1), both in \
                         the map's units",
            },
            "pbrt": {
                "distant": self.pbrt_distant(),
                "note": "with the equal-area map as LightSource \"infinite\" \"string filename\" \
                         (scale 1; no transform: z up)",
            },
            "blender": {
                "sun_strength_w_m2": self.blender_strength_w_m2(),
                "sun_angle_deg": 2.0 * self.radius_deg,
                "sun_rotation_euler_xyz_deg": [self.zenith_deg, 0.0, 90.0 - self.azimuth_deg],
                "note": "Sun light: Strength in W/m^2 (683 lm/W); the world's Environment \
                         Texture with the equirect map, Background strength 1 for radiance \
                         units (Blender's watts are Y / 683)",
            },
        })
    }
}

/// A vector without negative zeros, for the JSON.
fn clean(v: [f64; 3]) -> [f64; 3] {
    v.map(|c| if c == 0.0 { 0.0 } else { c })
}

/// A number for a scene file: shortest round-trip form.
fn num(v: f64) -> String {
    let v = if v == 0.0 { 0.0 } else { v };
    format!("{v}")
}

/// What the map is to each renderer, and the scale that gives it physical illuminance: the
/// `renderers` attribute of maps made with the new layouts and options.
pub(super) fn renderer_note(opts: &EnvMapOptions) -> String {
    let unit = match opts.units {
        Units::Radiance => {
            "a pixel is radiance, W m^-2 sr^-1 weighted by the CIE 1931 functions (Y x 683 lm/W \
             = cd/m^2)"
        }
        Units::Luminance => "a pixel is luminance, cd/m^2 (Y)",
        Units::Relative => "a pixel is relative to the zenith luminance (no absolute scale)",
    };
    let layout = match opts.layout {
        Layout::Equirect => {
            "Mitsuba 3: <emitter type=\"envmap\"> with scale 1 renders in the map's units (+y up, \
             north +z, east -x); Blender: Environment Texture, strength 1 (Blender's watts are \
             Y / 683)"
        }
        Layout::EqualArea => {
            "pbrt-v4: LightSource \"infinite\" \"string filename\" with scale 1, no transform (z \
             up, north +y, east +x); the film holds the map's units"
        }
        Layout::Fisheye => "a fisheye of the upper hemisphere, for viewing; renderers take equirect or equal-area maps",
    };
    format!(
        "{unit}; {layout}; illuminance on a horizontal plane = pi x (radiance a white \
         Lambertian plane reflects) x 683 lm/W in radiance units; the sun, if a separate light, \
         in FILE.sun.json"
    )
}
