//! The options a person gives skylum, parsed and validated once for every front end: the
//! command line (`skylum map`, `skylum zenith`, ...) and the viewer (`skylum view`) call these
//! same functions, so a bad value gets the same message in a terminal and in the browser.
//!
//! Every error is an [`OptionError`]: the option it is about (named as the command line spells
//! it, e.g. `--sun-zenith`) and a message that starts with that option and says what is valid.

use crate::output::Precision;
use skylum::angles::Sun;
use skylum::models::perez_allweather::Clamps;
use skylum::models::{AbsoluteScale, Model, Sky};
use skylum::projection::{Orientation, Projection};
use skylum::sun::{solar_position, SpaConditions, SunAlgorithm};
use skylum::weather::sky_matrix::{
    OutputUnits, SkyMatrixOptions, SkyShape, SolarPosition, SunMode,
};

/// A bad option value: which option (as the command line names it) and what is wrong with it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct OptionError {
    /// The option, e.g. `--sun-zenith` or `--model`.
    pub option: &'static str,
    /// The whole message, naming the option and what is valid.
    pub message: String,
}

impl OptionError {
    /// An error about `option`.
    pub fn new(option: &'static str, message: impl Into<String>) -> Self {
        Self {
            option,
            message: message.into(),
        }
    }
}

impl std::fmt::Display for OptionError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for OptionError {}

/// A model spec given to `option` (e.g. `--model`), parsed and validated.
///
/// ```
/// use skylum_render::options::model;
/// assert!(model("--model", "preetham:T=2.4").is_ok());
/// let e = model("--model", "preetham:T=0.5").unwrap_err();
/// assert!(e.message.starts_with("--model preetham:T=0.5: "));
/// ```
pub fn model(option: &'static str, spec: &str) -> Result<Model, OptionError> {
    Model::parse(spec).map_err(|e| OptionError::new(option, format!("{option} {spec}: {e}")))
}

/// [`model`], with the physical sky's tables from the on-disk cache attached when they are
/// there ([`crate::cache::attach_if_cached`]): how `skylum eval`, `compare`, `sunlight`, the
/// viewer and the Python package read a spec, so that the same spec gives the same numbers
/// through each of them whatever the cache holds for the others.
pub fn model_cached(option: &'static str, spec: &str) -> Result<Model, OptionError> {
    model(option, spec).map(|m| crate::cache::attach_if_cached(m, None))
}

/// The sky of `model` under `sun`, with an error naming `option` when the model refuses the sun.
pub fn sky(option: &'static str, model: &Model, sun: Sun) -> Result<Sky, OptionError> {
    model
        .sky(sun)
        .map_err(|e| OptionError::new(option, format!("{option} {}: {e}", model.spec())))
}

/// Refuses a sky that cannot be drawn in absolute luminance (cd/m^2): a relative-only model,
/// or one whose absolute scale is not valid for this sun. `option` names the model's option.
pub fn check_absolute(option: &'static str, model: &Model, sky: &Sky) -> Result<(), OptionError> {
    match sky.absolute_scale() {
        AbsoluteScale::Absolute(_) => Ok(()),
        AbsoluteScale::RelativeOnly => Err(OptionError::new(
            option,
            format!(
                "{option} {}: this sky is relative only (no zenith luminance); draw it with \
                 --relative, or give the model an absolute scale (e.g. Lz= or Dv= for cie)",
                model.spec()
            ),
        )),
        AbsoluteScale::Invalid { reason, .. } => Err(OptionError::new(
            option,
            format!(
                "{option} {}: its absolute luminance is not valid for this sun ({reason}); draw \
                 it with --relative",
                model.spec()
            ),
        )),
    }
}

/// A projection name (`stereographic`, `equidistant`, `equisolid`, `equirect`).
///
/// ```
/// use skylum_render::options::projection;
/// assert!(projection("--projection", "equisolid").is_ok());
/// assert!(projection("--projection", "mercator").unwrap_err().message.contains("valid: "));
/// ```
pub fn projection(option: &'static str, name: &str) -> Result<Projection, OptionError> {
    Projection::from_name(name).ok_or_else(|| {
        OptionError::new(
            option,
            format!(
                "{option} {name}: unknown projection; valid: {}",
                Projection::ALL
                    .iter()
                    .map(|(_, n)| *n)
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        )
    })
}

/// An orientation name: `sun-right` (the review's: the sun on the right horizon, which needs
/// the sun's azimuth) or `north-up` (looking up, east on the left).
pub fn orientation(
    option: &'static str,
    name: &str,
    sun_azimuth: f64,
) -> Result<Orientation, OptionError> {
    match name {
        "sun-right" => Ok(Orientation::sun_right(sun_azimuth)),
        "north-up" => Ok(Orientation::LOOKING_UP_NORTH_UP),
        o => Err(OptionError::new(
            option,
            format!("{option} {o}: unknown orientation; valid: sun-right, north-up"),
        )),
    }
}

/// A map size in pixels, `min..=max`.
pub fn map_size(
    option: &'static str,
    size: usize,
    min: usize,
    max: usize,
) -> Result<usize, OptionError> {
    if size < min || size > max {
        return Err(OptionError::new(
            option,
            format!("{option} {size}: expected {min}..={max} pixels"),
        ));
    }
    Ok(size)
}

/// The library's names of the sun's inputs, and the options that carry them.
pub const SUN_FLAGS: &[(&str, &str)] = &[
    ("latitude", "--lat"),
    ("longitude", "--lon"),
    ("time", "--time"),
    ("elevation", "--elevation"),
    ("delta T", "--delta-t"),
    ("pressure/temperature", "--pressure/--temperature"),
];

/// A library error about the sun's inputs, with the option named first (`--lat 95: latitude =
/// 95 is not valid: expected -90..=90 deg`): `flags` maps the library's parameter names to
/// options (see [`SUN_FLAGS`]); `default` is the option blamed when none matches.
pub fn flag_error(
    e: skylum::Error,
    flags: &[(&str, &'static str)],
    default: &'static str,
) -> OptionError {
    let parameter = match &e {
        skylum::Error::OutOfRange { parameter, .. } | skylum::Error::Invalid { parameter, .. } => {
            Some(parameter.as_str())
        }
        _ => None,
    };
    match parameter.and_then(|p| flags.iter().find(|(name, _)| *name == p)) {
        Some((_, flag)) => OptionError::new(flag, format!("{flag}: {e}")),
        None => OptionError::new(default, e.to_string()),
    }
}

/// The sun as a person gives it: `--sun-zenith DEG [--sun-azimuth DEG]`, or the place and time
/// it is computed from, `--lat DEG --lon DEG --time RFC3339 [--sun-algorithm spa|preetham]`
/// (east longitude positive; NREL SPA at sea level, standard atmosphere, estimated Delta T).
#[derive(Debug, Clone, PartialEq)]
pub struct SunOptions {
    /// Solar zenith angle, degrees.
    pub sun_zenith: Option<f64>,
    /// Solar azimuth, degrees clockwise from north (0 when not given).
    pub sun_azimuth: Option<f64>,
    /// Latitude, degrees north.
    pub lat: Option<f64>,
    /// Longitude, degrees east.
    pub lon: Option<f64>,
    /// Time, RFC 3339 with its UTC offset.
    pub time: Option<String>,
    /// `spa` or `preetham`.
    pub sun_algorithm: String,
}

impl Default for SunOptions {
    fn default() -> Self {
        Self {
            sun_zenith: None,
            sun_azimuth: None,
            lat: None,
            lon: None,
            time: None,
            sun_algorithm: "spa".into(),
        }
    }
}

impl SunOptions {
    /// Whether any of the place and time options was given.
    pub fn place_given(&self) -> bool {
        self.lat.is_some() || self.lon.is_some() || self.time.is_some()
    }

    /// Whether any sun option was given.
    pub fn given(&self) -> bool {
        self.sun_zenith.is_some() || self.sun_azimuth.is_some() || self.place_given()
    }

    /// The parsed time, if given.
    pub fn parsed_time(
        &self,
    ) -> Result<Option<chrono::DateTime<chrono::FixedOffset>>, OptionError> {
        self.time
            .as_deref()
            .map(|t| {
                chrono::DateTime::parse_from_rfc3339(t.trim()).map_err(|e| {
                    OptionError::new(
                        "--time",
                        format!(
                            "--time {t}: not an RFC 3339 time with a UTC offset, e.g. \
                             2003-10-17T12:30:30-07:00 ({e})"
                        ),
                    )
                })
            })
            .transpose()
    }

    /// The sun-position algorithm.
    pub fn algorithm(&self) -> Result<SunAlgorithm, OptionError> {
        SunAlgorithm::parse(&self.sun_algorithm)
            .map_err(|e| OptionError::new("--sun-algorithm", format!("--sun-algorithm: {e}")))
    }

    /// The sun at the given place and time, refusing an incomplete set and a sun below the
    /// horizon.
    pub fn place_sun(&self) -> Result<Sun, OptionError> {
        let missing: Vec<&'static str> = [
            ("--lat", self.lat.is_none()),
            ("--lon", self.lon.is_none()),
            ("--time", self.time.is_none()),
        ]
        .iter()
        .filter(|(_, m)| *m)
        .map(|(n, _)| *n)
        .collect();
        if let Some(first) = missing.first() {
            return Err(OptionError::new(
                first,
                format!(
                    "the sun from place and time needs --lat, --lon and --time together: missing {}",
                    missing.join(", ")
                ),
            ));
        }
        let Some(t) = self.parsed_time()? else {
            unreachable!("--time was checked above")
        };
        let (lat, lon) = (self.lat.unwrap_or(0.0), self.lon.unwrap_or(0.0));
        let p = solar_position(lat, lon, &t, self.algorithm()?, &SpaConditions::default())
            .map_err(|e| flag_error(e, SUN_FLAGS, "--time"))?;
        p.sun().map_err(|e| {
            OptionError::new(
                "--time",
                format!(
                    "--lat {lat} --lon {lon} --time {}: {e} (sun zenith {:.4} deg, azimuth {:.4} deg)",
                    self.time.as_deref().unwrap_or(""),
                    p.zenith_deg,
                    p.azimuth_deg
                ),
            )
        })
    }

    /// The validated sun, if any option was given: conflicting or incomplete combinations and a
    /// sun below the horizon are errors.
    ///
    /// ```
    /// use skylum_render::options::SunOptions;
    /// let o = SunOptions { sun_zenith: Some(60.0), ..SunOptions::default() };
    /// assert!((o.sun_opt().unwrap().unwrap().zenith().to_degrees() - 60.0).abs() < 1e-12);
    /// let bad = SunOptions { sun_zenith: Some(95.0), ..SunOptions::default() };
    /// assert_eq!(bad.sun_opt().unwrap_err().option, "--sun-zenith");
    /// ```
    pub fn sun_opt(&self) -> Result<Option<Sun>, OptionError> {
        if !self.given() {
            return Ok(None);
        }
        if self.place_given() {
            if self.sun_zenith.is_some() || self.sun_azimuth.is_some() {
                return Err(OptionError::new(
                    "--sun-zenith",
                    "give the sun either as --sun-zenith/--sun-azimuth or as --lat/--lon/--time, not both",
                ));
            }
            return self.place_sun().map(Some);
        }
        let Some(z) = self.sun_zenith else {
            return Err(OptionError::new(
                "--sun-zenith",
                "--sun-azimuth needs --sun-zenith (or give --lat, --lon and --time)",
            ));
        };
        Sun::from_degrees(z, self.sun_azimuth.unwrap_or(0.0))
            .map(Some)
            .map_err(|e| {
                let option = match &e {
                    skylum::Error::OutOfRange { parameter, .. } if parameter == "sun azimuth" => {
                        "--sun-azimuth"
                    }
                    _ => "--sun-zenith",
                };
                OptionError::new(option, format!("--sun-zenith/--sun-azimuth: {e}"))
            })
    }

    /// The validated sun; an error when no sun option was given.
    pub fn sun(&self) -> Result<Sun, OptionError> {
        self.sun_opt()?.ok_or_else(|| {
            OptionError::new(
                "--sun-zenith",
                "the sun's position is needed: give --sun-zenith DEG [--sun-azimuth DEG], or --lat DEG --lon DEG --time RFC3339",
            )
        })
    }
}

/// Parses a precision: `full` (the shortest decimal that reads back as the same `f64`), or
/// significant digits 1..=17 (`--precision` of the command line, `precision=` of the viewer).
///
/// ```
/// use skylum_render::{options::precision, output::Precision};
/// assert_eq!(precision("full"), Ok(Precision::Full));
/// assert_eq!(precision("6"), Ok(Precision::Significant(6)));
/// assert!(precision("18").is_err());
/// ```
pub fn precision(text: &str) -> Result<Precision, String> {
    let t = text.trim();
    if t.eq_ignore_ascii_case("full") {
        return Ok(Precision::Full);
    }
    match t.parse::<u8>() {
        Ok(n @ 1..=17) => Ok(Precision::Significant(n)),
        _ => Err(format!(
            "'{text}': expected significant digits 1..=17, or full"
        )),
    }
}

/// The most wavelengths a list or range may give.
pub const MAX_WAVELENGTHS: usize = 10_000;

/// Parses a wavelength list given to `option` (nm): comma-separated values (`450,550,650`), or
/// `FROM..TO:STEP` (`380..780:10`); at most [`MAX_WAVELENGTHS`].
///
/// ```
/// use skylum_render::options::wavelengths;
/// assert_eq!(wavelengths("--spectral", "400..420:10").unwrap(), vec![400.0, 410.0, 420.0]);
/// assert!(wavelengths("--spectral", "420..400:10").is_err());
/// let list = vec!["500"; 10_001].join(",");
/// assert!(wavelengths("--spectral", &list).is_err()); // as a range of 10001 would be
/// assert!(wavelengths("--spectral", "1..10001:1").is_err());
/// assert_eq!(wavelengths("--spectral", "1..10000:1").unwrap().len(), 10_000);
/// ```
pub fn wavelengths(option: &'static str, text: &str) -> Result<Vec<f64>, OptionError> {
    let bad = |why: &str| {
        OptionError::new(
            option,
            format!("{option} {text}: {why}; give wavelengths in nm as 450,550,650 or 380..780:10"),
        )
    };
    let num = |s: &str| -> Result<f64, OptionError> {
        s.trim()
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite() && *v > 0.0)
            .ok_or_else(|| bad(&format!("'{s}' is not a positive number")))
    };
    let out = if let Some((range, step)) = text.split_once(':') {
        let (a, b) = range
            .split_once("..")
            .ok_or_else(|| bad("a range is FROM..TO:STEP"))?;
        let (a, b, s) = (num(a)?, num(b)?, num(step)?);
        if b < a {
            return Err(bad("TO is below FROM"));
        }
        let n = ((b - a) / s + 1e-9).floor();
        if n >= MAX_WAVELENGTHS as f64 {
            return Err(bad("more than 10000 wavelengths"));
        }
        (0..=n as usize).map(|i| a + i as f64 * s).collect()
    } else {
        text.split(',').map(num).collect::<Result<Vec<_>, _>>()?
    };
    if out.is_empty() {
        return Err(bad("no wavelength"));
    }
    if out.len() > MAX_WAVELENGTHS {
        return Err(bad("more than 10000 wavelengths"));
    }
    Ok(out)
}

/// The sky-matrix options of `skylum daymtx` (and Python's `skylum.daymtx`) as given, before
/// [`sky_matrix`] parses and checks them.
#[derive(Debug, Clone, Copy)]
pub struct SkyMatrixArgs<'a> {
    /// `--patches`: `tregenza` or `reinhart:N`.
    pub patches: &'a str,
    /// `--model`: `perez` (each hour's all-weather sky) or a model spec.
    pub model: &'a str,
    /// `--output-units`: `radiance`, `luminance` or `solar`.
    pub units: &'a str,
    /// `--clamps`: `radiance` or `none`.
    pub clamps: &'a str,
    /// `--solar-position`: `radiance` or `spa`.
    pub solar_position: &'a str,
    /// `--ground-reflectance`: one value or `R,G,B`.
    pub ground_reflectance: &'a str,
    /// `--sky-colour`: `R,G,B`.
    pub sky_colour: &'a str,
    /// `--sky-only`: no sun in the patches.
    pub sky_only: bool,
    /// `--sun-only`: no sky, no ground.
    pub sun_only: bool,
    /// `--hours`: `N` or `FROM..TO`, 1-based inclusive.
    pub hours: Option<&'a str>,
}

/// The patches and options of a sky matrix from the text of `skylum daymtx`'s options, each
/// checked, the error naming the option as the command line spells it.
pub fn sky_matrix(
    a: &SkyMatrixArgs,
) -> Result<(skylum::patches::SkyPatches, SkyMatrixOptions), OptionError> {
    let patches = skylum::patches::SkyPatches::parse(a.patches)
        .map_err(|e| OptionError::new("--patches", format!("--patches: {e}")))?;
    let shape = if a.model.trim() == "perez" {
        SkyShape::Perez
    } else {
        SkyShape::Model(model("--model", a.model)?)
    };
    let units = match a.units {
        "radiance" => OutputUnits::Radiance,
        "luminance" => OutputUnits::Luminance,
        "solar" => OutputUnits::Solar,
        u => {
            return Err(OptionError::new(
                "--output-units",
                format!("--output-units {u}: expected radiance, luminance or solar"),
            ))
        }
    };
    let clamps = match a.clamps {
        "radiance" => Clamps::Radiance,
        "none" => Clamps::None,
        c => {
            return Err(OptionError::new(
                "--clamps",
                format!("--clamps {c}: expected radiance or none"),
            ))
        }
    };
    let solar_position = match a.solar_position {
        "radiance" => SolarPosition::Radiance,
        "spa" => SolarPosition::Spa,
        p => {
            return Err(OptionError::new(
                "--solar-position",
                format!("--solar-position {p}: expected radiance or spa"),
            ))
        }
    };
    let records = a.hours.map(hours).transpose()?;
    let opts = SkyMatrixOptions {
        shape,
        sky: !a.sun_only,
        sun: if a.sky_only {
            SunMode::None
        } else {
            SunMode::Patches
        },
        units,
        clamps,
        solar_position,
        ground_reflectance: colour("--ground-reflectance", a.ground_reflectance, true)?,
        sky_colour: colour("--sky-colour", a.sky_colour, false)?,
        sun_colour: [1.0; 3],
        records,
        kernel: Default::default(),
    };
    Ok((patches, opts))
}

/// A colour given to `option`: `R,G,B` (or, with `one_ok`, one value for all three), each
/// finite and >= 0.
pub fn colour(option: &'static str, text: &str, one_ok: bool) -> Result<[f64; 3], OptionError> {
    let bad = || {
        OptionError::new(
            option,
            format!(
                "{option} {text}: expected {}R,G,B with each value >= 0",
                if one_ok { "one value or " } else { "" }
            ),
        )
    };
    let v: Vec<f64> = text
        .split(',')
        .map(|s| s.trim().parse::<f64>().map_err(|_| bad()))
        .collect::<Result<_, _>>()?;
    if v.iter().any(|x| !(x.is_finite() && *x >= 0.0)) {
        return Err(bad());
    }
    match v.as_slice() {
        [x] if one_ok => Ok([*x; 3]),
        [r, g, b] => Ok([*r, *g, *b]),
        _ => Err(bad()),
    }
}

/// `--hours`: `N` or `FROM..TO` (1-based inclusive) into a 0-based half-open range of records.
///
/// ```
/// use skylum_render::options::hours;
/// assert_eq!(hours("1..24").unwrap(), 0..24);
/// assert_eq!(hours("5").unwrap(), 4..5);
/// assert!(hours("0").is_err() && hours("9..3").is_err());
/// ```
pub fn hours(text: &str) -> Result<std::ops::Range<usize>, OptionError> {
    let bad = || {
        OptionError::new(
            "--hours",
            format!("--hours {text}: expected N or FROM..TO, record numbers from 1 (e.g. 1..24)"),
        )
    };
    let num = |s: &str| s.trim().parse::<usize>().ok().filter(|&n| n >= 1);
    let (a, b) = match text.split_once("..") {
        Some((a, b)) => (num(a).ok_or_else(bad)?, num(b).ok_or_else(bad)?),
        None => {
            let n = num(text).ok_or_else(bad)?;
            (n, n)
        }
    };
    if b < a {
        return Err(bad());
    }
    Ok(a - 1..b)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_sun_from_place_and_time_names_what_is_missing() {
        let o = SunOptions {
            lat: Some(40.0),
            ..SunOptions::default()
        };
        let e = o.sun().unwrap_err();
        assert_eq!(e.option, "--lon");
        assert!(e.message.ends_with("missing --lon, --time"), "{e}");
        let both = SunOptions {
            lat: Some(40.0),
            sun_zenith: Some(30.0),
            ..SunOptions::default()
        };
        assert!(both.sun().unwrap_err().message.contains("not both"));
        let bad_lat = SunOptions {
            lat: Some(95.0),
            lon: Some(0.0),
            time: Some("2003-10-17T12:30:30-07:00".into()),
            ..SunOptions::default()
        };
        let e = bad_lat.sun().unwrap_err();
        assert_eq!(e.option, "--lat", "{e}");
        let night = SunOptions {
            lat: Some(40.0),
            lon: Some(-105.0),
            time: Some("2003-10-17T23:30:30-07:00".into()),
            ..SunOptions::default()
        };
        assert_eq!(night.sun().unwrap_err().option, "--time");
    }

    #[test]
    fn map_options_name_the_valid_values() {
        assert_eq!(
            map_size("--size", 0, 1, 8192).unwrap_err().message,
            "--size 0: expected 1..=8192 pixels"
        );
        assert!(orientation("--orientation", "south-up", 0.0)
            .unwrap_err()
            .message
            .contains("valid: sun-right, north-up"));
        let m = model("--model", "cie:type=12").unwrap();
        let s = sky("--model", &m, Sun::from_degrees(40.0, 0.0).unwrap()).unwrap();
        assert!(check_absolute("--model", &m, &s)
            .unwrap_err()
            .message
            .contains("relative only"));
    }
}
