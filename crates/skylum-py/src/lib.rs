//! `skylum._skylum`: the native part of the Python package `skylum`.
//!
//! A thin layer, like the command line: it parses what Python hands it, calls the `skylum` and
//! `skylum-render` crates, and hands back numbers, strings and numpy arrays. Broadcasting,
//! result objects and warnings live in the Python half (`python/skylum/__init__.py`). Bad input
//! raises `ValueError` with the library's message (the text the command line prints after the
//! name of its flag). Bulk evaluation releases the GIL and runs through
//! [`skylum::field::evaluate_degrees`], the function `skylum eval` calls, so both give the same
//! bits for the same directions: the numpy arrays are read in place and the four result arrays
//! written in place, the degrees validated, converted and checked for findings inside the one
//! parallel pass.

use numpy::{PyArray1, PyReadonlyArray1};
use pyo3::exceptions::{PyOSError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rayon::prelude::*;
use skylum::angles::{SkyDirection, Sun};
use skylum::colour::White;
use skylum::diagnostics::DiagnosticLog;
use skylum::field::{evaluate_degrees, evaluate_directions, BadDirection, BulkSample, Columns};
use skylum::fit::{fit_model, Candidate, Measure, Search, Target};
use skylum::measured::kider::{AzimuthOffset, KiderAzimuth};
use skylum::measured::{MeasuredSample, MeasuredSky};
use skylum::models::{Model, Sky};
use skylum::spectrum::Band;
use skylum::sun::{solar_position, SpaConditions, SunAlgorithm};
use skylum_render::envmap::{self, Encoding, EnvMapOptions, Ground, Layout, Units};
use std::path::Path;

mod measured;
mod pool;
mod tools;

use measured::*;
use tools::*;

fn value_error(e: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(e.to_string())
}

/// Findings as `(kind, model, message, count, zenith_deg, azimuth_deg, text)` tuples.
type DiagTuple = (
    String,
    String,
    String,
    usize,
    Option<f64>,
    Option<f64>,
    String,
);

fn diagnostics_tuples(log: &DiagnosticLog) -> Vec<DiagTuple> {
    log.entries()
        .iter()
        .zip(log.lines())
        .map(|((d, n), line)| {
            (
                d.kind.code().to_string(),
                d.model.to_string(),
                d.message.clone(),
                *n,
                d.direction.map(|v| v.zenith().to_degrees()),
                d.direction.map(|v| v.azimuth().to_degrees()),
                line,
            )
        })
        .collect()
}

fn parse_time(text: &str) -> PyResult<chrono::DateTime<chrono::FixedOffset>> {
    chrono::DateTime::parse_from_rfc3339(text.trim()).map_err(|e| {
        value_error(format!(
            "time {text}: not an RFC 3339 time with a UTC offset, e.g. 2003-10-17T12:30:30-07:00 ({e})"
        ))
    })
}

fn parse_algorithm(text: &str) -> PyResult<SunAlgorithm> {
    SunAlgorithm::parse(text).map_err(|e| value_error(format!("sun_algorithm: {e}")))
}

/// A model spec given as argument `name`, with the physical sky's cached tables attached when
/// there (the command line's policy, [`skylum_render::options::model_cached`]).
fn parse_model(name: &str, spec: &str) -> PyResult<Model> {
    Model::parse(spec)
        .map(|m| skylum_render::cache::attach_if_cached(m, None))
        .map_err(|e| value_error(format!("{name} {spec}: {e}")))
}

/// The sun from `sun_zenith`/`sun_azimuth` (degrees), or from `lat`/`lon`/`time` as the command
/// line's `--lat --lon --time` computes it (SPA at sea level, standard atmosphere, estimated
/// Delta T, refraction), with the same refusals.
#[pyfunction]
#[pyo3(signature = (sun_zenith=None, sun_azimuth=None, lat=None, lon=None, time=None, sun_algorithm="spa"))]
fn _sun(
    sun_zenith: Option<f64>,
    sun_azimuth: Option<f64>,
    lat: Option<f64>,
    lon: Option<f64>,
    time: Option<&str>,
    sun_algorithm: &str,
) -> PyResult<(f64, f64)> {
    let s = sun_of(sun_zenith, sun_azimuth, lat, lon, time, sun_algorithm)?;
    Ok((s.zenith().to_degrees(), s.azimuth().to_degrees()))
}

fn sun_of(
    sun_zenith: Option<f64>,
    sun_azimuth: Option<f64>,
    lat: Option<f64>,
    lon: Option<f64>,
    time: Option<&str>,
    sun_algorithm: &str,
) -> PyResult<Sun> {
    let place = lat.is_some() || lon.is_some() || time.is_some();
    if place {
        if sun_zenith.is_some() || sun_azimuth.is_some() {
            return Err(value_error(
                "give the sun either as sun_zenith/sun_azimuth or as lat/lon/time, not both",
            ));
        }
        let missing: Vec<&str> = [
            ("lat", lat.is_none()),
            ("lon", lon.is_none()),
            ("time", time.is_none()),
        ]
        .iter()
        .filter(|(_, m)| *m)
        .map(|(n, _)| *n)
        .collect();
        if !missing.is_empty() {
            return Err(value_error(format!(
                "the sun from place and time needs lat, lon and time together: missing {}",
                missing.join(", ")
            )));
        }
        let (lat, lon, text) = (lat.unwrap_or(0.0), lon.unwrap_or(0.0), time.unwrap_or(""));
        let t = parse_time(text)?;
        let p = solar_position(
            lat,
            lon,
            &t,
            parse_algorithm(sun_algorithm)?,
            &SpaConditions::default(),
        )
        .map_err(|e| value_error(format!("lat/lon/time: {e}")))?;
        return p.sun().map_err(|e| {
            value_error(format!(
                "lat {lat} lon {lon} time {text}: {e} (sun zenith {:.4} deg, azimuth {:.4} deg)",
                p.zenith_deg, p.azimuth_deg
            ))
        });
    }
    let Some(z) = sun_zenith else {
        return Err(value_error(if sun_azimuth.is_some() {
            "sun_azimuth needs sun_zenith (or give lat, lon and time)"
        } else {
            "the sun's position is needed: give sun_zenith=DEG [sun_azimuth=DEG], or lat=, lon=, time="
        }));
    };
    Sun::from_degrees(z, sun_azimuth.unwrap_or(0.0))
        .map_err(|e| value_error(format!("sun_zenith/sun_azimuth: {e}")))
}

/// The sun's position at a place and time, as `skylum sun` computes it: `(zenith_deg,
/// azimuth_deg)`, possibly below the horizon.
#[pyfunction]
#[pyo3(signature = (lat, lon, time, algorithm="spa", elevation=0.0, pressure=1013.25, temperature=15.0, delta_t=None, refraction=true))]
#[allow(clippy::too_many_arguments)]
fn _solar_position(
    lat: f64,
    lon: f64,
    time: &str,
    algorithm: &str,
    elevation: f64,
    pressure: f64,
    temperature: f64,
    delta_t: Option<f64>,
    refraction: bool,
) -> PyResult<(f64, f64)> {
    let t = parse_time(time)?;
    let algorithm =
        SunAlgorithm::parse(algorithm).map_err(|e| value_error(format!("algorithm: {e}")))?;
    let c = SpaConditions {
        elevation_m: elevation,
        pressure_mbar: pressure,
        temperature_c: temperature,
        delta_t_s: delta_t,
        refraction,
    };
    let p = solar_position(lat, lon, &t, algorithm, &c).map_err(value_error)?;
    Ok((p.zenith_deg, p.azimuth_deg))
}

/// The model catalogue as JSON text: the one catalogue of `skylum models --format json` and
/// the viewer's `/api/models` ([`skylum_render::json::catalogue_json`]).
#[pyfunction]
fn _models() -> String {
    skylum_render::json::catalogue_json().to_string()
}

/// A model with its sun: the native half of `skylum.Sky`.
#[pyclass(frozen, module = "skylum._skylum")]
struct NativeSky {
    model: Model,
    sky: Sky,
}

/// The directions of flat degree arrays, built in parallel, or the first bad one: which input,
/// its flat index, and the library's message.
fn directions(z: &[f64], a: &[f64]) -> Result<Vec<SkyDirection>, (usize, &'static str, String)> {
    use std::sync::atomic::{AtomicUsize, Ordering};
    const CHUNK: usize = 16 * 1024;
    let first = AtomicUsize::new(usize::MAX);
    let mut dirs = vec![SkyDirection::ZENITH; z.len()];
    dirs.par_chunks_mut(CHUNK).enumerate().for_each(|(c, out)| {
        let start = c * CHUNK;
        for (k, o) in out.iter_mut().enumerate() {
            let i = start + k;
            match SkyDirection::from_degrees(z[i], a[i]) {
                Ok(d) => *o = d,
                Err(_) => {
                    first.fetch_min(i, Ordering::Relaxed);
                    return;
                }
            }
        }
    });
    let i = first.into_inner();
    if i == usize::MAX {
        return Ok(dirs);
    }
    let e = SkyDirection::from_degrees(z[i], a[i]).expect_err("found bad");
    let which = match &e {
        skylum::Error::OutOfRange { parameter, .. } if parameter == "view azimuth" => "azimuth_deg",
        _ => "zenith_deg",
    };
    Err((i, which, e.to_string()))
}

type EvalOut<'py> = (
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray1<f64>>,
    Vec<DiagTuple>,
);

type SpectrumOut<'py> = (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>);

#[pymethods]
impl NativeSky {
    #[new]
    fn new(spec: &str, sun_zenith: f64, sun_azimuth: f64) -> PyResult<Self> {
        let model = parse_model("spec", spec)?;
        let sun = Sun::from_degrees(sun_zenith, sun_azimuth)
            .map_err(|e| value_error(format!("sun_zenith/sun_azimuth: {e}")))?;
        let sky = model.sky(sun).map_err(value_error)?;
        Ok(Self { model, sky })
    }

    /// The canonical spec.
    #[getter]
    fn spec(&self) -> String {
        self.model.spec()
    }

    /// The model's name.
    #[getter]
    fn name(&self) -> &'static str {
        self.model.name()
    }

    /// `(zenith_deg, azimuth_deg)` of the sun.
    #[getter]
    fn sun(&self) -> (f64, f64) {
        let s = self.sky.sun();
        (s.zenith().to_degrees(), s.azimuth().to_degrees())
    }

    /// The sky's own findings (parameters, sun, zenith values).
    fn diagnostics(&self) -> Vec<DiagTuple> {
        let mut log = DiagnosticLog::new();
        log.extend(self.sky.diagnostics());
        diagnostics_tuples(&log)
    }

    /// `(luminance, relative, x, y)` at the zenith, NaN where the model has no such value.
    fn zenith(&self) -> (f64, f64, f64, f64) {
        let b = BulkSample::from_sample(&self.sky.zenith());
        (b.luminance, b.relative, b.x, b.y)
    }

    /// Bulk evaluation of flat, contiguous degree arrays of one length: `(luminance, relative,
    /// x, y, findings)`, the findings those of the directions only (per-direction checks,
    /// counted; the sky's own are [`NativeSky::diagnostics`]). A bad direction raises
    /// `ValueError((message, flat index, input name))`.
    fn eval<'py>(
        &self,
        py: Python<'py>,
        zenith_deg: PyReadonlyArray1<'py, f64>,
        azimuth_deg: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<EvalOut<'py>> {
        let z = zenith_deg.as_slice().map_err(value_error)?;
        let a = azimuth_deg.as_slice().map_err(value_error)?;
        if z.len() != a.len() {
            return Err(value_error(format!(
                "zenith_deg has {} values, azimuth_deg {}",
                z.len(),
                a.len()
            )));
        }
        let n = z.len();
        // The four result columns, written in place by the bulk path (no copy, no
        // initialisation: every element is written before Python sees it), in buffers recycled
        // between calls (`pool`).
        let mut cols = [
            pool::take(n)?,
            pool::take(n)?,
            pool::take(n)?,
            pool::take(n)?,
        ];
        let sky = &self.sky;
        let result = {
            let [l, r, x, y] = &mut cols;
            py.detach(|| {
                let out = Columns {
                    luminance: l,
                    relative: r,
                    x,
                    y,
                };
                // The sky's own findings are reported once, by the Sky; keep the directions'.
                evaluate_degrees(sky, z, a, out).map(|log| {
                    diagnostics_tuples(&log)
                        .into_iter()
                        .filter(|d| d.4.is_some())
                        .collect::<Vec<DiagTuple>>()
                })
            })
        };
        match result {
            Ok(d) => {
                let [l, r, x, y] = cols.map(|c| pool::into_array(py, c));
                Ok((l?, r?, x?, y?, d))
            }
            Err(BadDirection { index, error }) => {
                let which = match &error {
                    skylum::Error::OutOfRange { parameter, .. } if parameter == "view azimuth" => {
                        "azimuth_deg"
                    }
                    _ => "zenith_deg",
                };
                Err(PyValueError::new_err((error.to_string(), index, which)))
            }
        }
    }

    /// Spectral radiance (W m^-2 sr^-1 nm^-1) in each direction of flat degree arrays:
    /// `(wavelengths_nm, values)` with `values` of `n x wavelengths`. A model with spectra of
    /// its own gives them by `Sky::spectral_radiance` (the bits of `skylum eval --spectral`);
    /// the others through the CIE daylight basis of their chromaticity or `white`'s.
    fn spectrum<'py>(
        &self,
        py: Python<'py>,
        zenith_deg: PyReadonlyArray1<'py, f64>,
        azimuth_deg: PyReadonlyArray1<'py, f64>,
        white: &str,
        band: &str,
    ) -> PyResult<SpectrumOut<'py>> {
        let white = White::parse(white).map_err(|e| value_error(format!("white: {e}")))?;
        let band = match band {
            "visible" => Band::Visible,
            "full" => Band::Full,
            other => {
                return Err(value_error(format!(
                    "band {other}: expected visible (380..=780 nm) or full (300..=830 nm)"
                )))
            }
        };
        if self.sky.zenith().luminance.is_none() {
            return Err(value_error(format!(
                "spectrum: {} is relative only (no absolute luminance); give its zenith \
                 luminance, e.g. Lz= or Dv=",
                self.model.spec()
            )));
        }
        let z = zenith_deg.as_slice().map_err(value_error)?;
        let a = azimuth_deg.as_slice().map_err(value_error)?;
        let dirs =
            directions(z, a).map_err(|(i, which, msg)| PyValueError::new_err((msg, i, which)))?;
        let sky = &self.sky;
        // Models with spectra of their own: the band's 10 nm grid within the model's range,
        // through `Sky::spectral_radiance`, the path `skylum eval --spectral` takes.
        let own = sky.info().spectra;
        // "visible" is 380..=780 nm within the model's own range (Hosek-Wilkie's spectral set
        // ends at 720 nm), "full" the model's whole range.
        let (lo, hi) = match (own, band) {
            (Some(s), Band::Full) => (s.first_nm, s.last_nm),
            (Some(s), Band::Visible) => {
                let (lo, hi) = band.range_nm();
                (
                    (lo.max(s.first_nm) / 10.0).ceil() * 10.0,
                    (hi.min(s.last_nm) / 10.0).floor() * 10.0,
                )
            }
            _ => band.range_nm(),
        };
        let n = ((hi - lo) / 10.0).round() as usize + 1;
        let wl: Vec<f64> = (0..n).map(|k| lo + 10.0 * k as f64).collect();
        let values = py.detach(|| -> Result<Vec<f64>, skylum::Error> {
            let spectra: Vec<Vec<f64>> = match own {
                Some(_) => dirs
                    .par_iter()
                    .map(|d| sky.spectral_radiance(d, &wl))
                    .collect::<Result<_, _>>()?,
                None => dirs
                    .par_iter()
                    .map(|d| {
                        let s = sky.spectrum_in_white(d, white, band).expect("absolute sky");
                        wl.iter().map(|&l| s.at(l)).collect()
                    })
                    .collect(),
            };
            Ok(spectra.concat())
        });
        let values = values.map_err(value_error)?;
        Ok((PyArray1::from_vec(py, wl), PyArray1::from_vec(py, values)))
    }
}

type EnvOut<'py> = (
    Bound<'py, PyArray1<f32>>,
    usize,
    usize,
    Vec<(String, String)>,
    Vec<DiagTuple>,
    Option<String>,
);

/// An environment map (`skylum envmap`) in memory: `(pixels as flat f32, height, width,
/// metadata, findings, the sun as a light as JSON when sun is "light")`.
#[pyfunction]
#[pyo3(signature = (spec, sun_zenith, sun_azimuth, sun, sky, sun_turbidity, layout, width, height, ground, white, units, encoding))]
#[allow(clippy::too_many_arguments)]
fn _envmap<'py>(
    py: Python<'py>,
    spec: &str,
    sun_zenith: f64,
    sun_azimuth: f64,
    sun: &str,
    sky: bool,
    sun_turbidity: Option<f64>,
    layout: &str,
    width: Option<usize>,
    height: Option<usize>,
    ground: &str,
    white: &str,
    units: &str,
    encoding: &str,
) -> PyResult<EnvOut<'py>> {
    let layout = Layout::from_name(layout).ok_or_else(|| {
        value_error(format!(
            "layout {layout}: unknown layout; valid: equirect, fisheye, equal-area"
        ))
    })?;
    // "none", "disc" (the sun drawn in the map) or "light" (the map without it, and the sun as
    // a light of its own: `skylum envmap --sun light`).
    let (sun, light) = match sun {
        "none" => (false, false),
        "disc" => (true, false),
        "light" => (true, true),
        other => {
            return Err(value_error(format!(
                "sun {other}: expected True (the sun as a disc in the map), \"disc\", \"light\" \
                 (the map without the sun, and the sun as a light) or False"
            )))
        }
    };
    let (dw, dh) = match layout {
        Layout::Equirect => (2048, 1024),
        Layout::Fisheye | Layout::EqualArea => (1024, 1024),
    };
    let (width, height) = (width.unwrap_or(dw), height.unwrap_or(dh));
    let ground = Ground::parse(ground).map_err(|e| value_error(format!("ground: {e}")))?;
    let white = White::parse(white).map_err(|e| value_error(format!("white: {e}")))?;
    let units = match units {
        "radiance" => Units::Radiance,
        "luminance" => Units::Luminance,
        u => {
            return Err(value_error(format!(
                "units {u}: expected radiance or luminance"
            )))
        }
    };
    let encoding = match encoding {
        "srgb" => Encoding::LinearSrgb,
        "aces" => Encoding::Aces,
        "grey" | "gray" => Encoding::Grey,
        e => {
            return Err(value_error(format!(
                "encoding {e}: expected srgb, aces or grey"
            )))
        }
    };
    if !sky && !sun {
        return Err(value_error(
            "sky=False without sun=True: nothing to draw; add sun=True for the sun alone",
        ));
    }
    let opts = EnvMapOptions {
        layout,
        width,
        height,
        ground,
        white,
        units,
        encoding,
        include_sky: sky,
    };
    opts.check()
        .map_err(|e| value_error(format!("size/layout: {e}")))?;
    let model = parse_model("spec", spec)?;
    let s = Sun::from_degrees(sun_zenith, sun_azimuth)
        .map_err(|e| value_error(format!("sun_zenith/sun_azimuth: {e}")))?;
    let sk = model.sky(s).map_err(value_error)?;
    let disc = if sun {
        let spec = model.spec();
        use skylum::models::SunDiscRefusal as R;
        Some(sk.sun_disc_for(sun_turbidity).map_err(|r| {
            value_error(match r {
                R::TurbidityNotTaken => format!(
                    "sun_turbidity with {spec}: the sun of this sky passes through the model's \
                     own atmosphere; leave sun_turbidity out"
                ),
                R::BadTurbidity(e) => format!("sun_turbidity: {e}"),
                R::OwnSun(e) => format!("sun: {e}"),
                R::TurbidityNeeded => format!(
                    "sun=True with {spec}: give sun_turbidity=T (>= 1) for the sun's atmosphere"
                ),
            })
        })?)
    } else {
        None
    };
    let spec = model.spec();
    let mode = match (&disc, light) {
        (Some(d), true) => envmap::SunMode::Light(d),
        (Some(d), false) => envmap::SunMode::Disc(d),
        (None, _) => envmap::SunMode::None,
    };
    let (map, sun_light) = py
        .detach(|| -> Result<_, envmap::EnvMapError> {
            let map = envmap::EnvMapRenderer::with(&sk, &spec, mode, &opts, &[])?.render()?;
            let sun_light = match (&disc, light) {
                (Some(d), true) => Some(
                    envmap::SunLight::new(&sk, d, &opts)?
                        .to_json("")
                        .to_string(),
                ),
                _ => None,
            };
            Ok((map, sun_light))
        })
        .map_err(|e| value_error(format!("spec {spec}: {e}")))?;
    let flat: Vec<f32> = map.pixels.iter().flatten().copied().collect();
    Ok((
        PyArray1::from_vec(py, flat),
        map.height,
        map.width,
        map.metadata.clone(),
        diagnostics_tuples(&map.diagnostics),
        sun_light,
    ))
}

/// `skylum report --measured MEASURED --out OUT_DIR`: every model of `models` (fittable names;
/// `None`: all) fitted to every capture under `measured` (a Kider capture, a folder of them, or a
/// CSV scan with its sun) by every error, ranked by `error`, spectra compared at `spectral` (nm;
/// Bruneton's 31 wavelengths when `bruneton`, none when neither), written all at once through
/// `skylum_render::report`. Returns the files written and the medians as a Markdown table.
#[pyfunction]
#[pyo3(signature = (out_dir, measured, models=None, error="relative", spectral=None, bruneton=true, map_size=260))]
#[allow(clippy::too_many_arguments)]
fn _report(
    py: Python<'_>,
    out_dir: &str,
    measured: &str,
    models: Option<Vec<String>>,
    error: &str,
    spectral: Option<Vec<f64>>,
    bruneton: bool,
    map_size: u32,
) -> PyResult<(Vec<String>, String)> {
    use skylum_render::report::{bruneton_wavelengths, ReportOptions};
    let models = match models {
        None => skylum::models::fittable_names(),
        Some(list) => skylum_render::report::model_names(&list)
            .map_err(|e| value_error(format!("models {e}")))?,
    };
    let rank_by = match error {
        "relative" => skylum::fit::Measure::Relative,
        "zenith" => skylum::fit::Measure::Zenith,
        "absolute" => skylum::fit::Measure::Absolute,
        other => {
            return Err(value_error(format!(
                "error {other}: expected relative, zenith or absolute"
            )))
        }
    };
    let opts = ReportOptions {
        models,
        spectral: match (spectral, bruneton) {
            (Some(nms), _) => Some(nms),
            (None, true) => Some(bruneton_wavelengths()),
            (None, false) => None,
        },
        rank_by,
        map_px: map_size,
    };
    skylum_render::report::check(&opts).map_err(|e| {
        // The checks name the command line's flags; here the arguments.
        value_error(
            e.replace("--spectral", "spectral")
                .replace("--map-size", "map_size")
                .replace("--models", "models"),
        )
    })?;
    let p = Path::new(measured);
    if !p.exists() {
        return Err(PyOSError::new_err(format!(
            "measured {measured}: no such file or directory"
        )));
    }
    let load = skylum_render::measured_io::LoadOptions::default();
    let scans = if p.is_dir() && !skylum_render::measured_io::is_capture(p) {
        skylum_render::measured_io::load_all(p, &load).map_err(value_error)?
    } else {
        vec![skylum_render::measured_io::load(p, &load).map_err(value_error)?]
    };
    if scans.is_empty() {
        return Err(value_error(format!(
            "measured {measured}: no measured capture in it"
        )));
    }
    for s in &scans {
        skylum_render::report::target_of(s).map_err(value_error)?;
    }
    let out = Path::new(out_dir);
    if out.exists() && !out.is_dir() {
        return Err(value_error(format!(
            "out_dir {out_dir}: exists and is not a folder"
        )));
    }
    std::fs::create_dir_all(out).map_err(|e| {
        PyOSError::new_err(format!("out_dir {out_dir}: cannot create the folder: {e}"))
    })?;
    let (files, medians) = py
        .detach(|| -> Result<_, String> {
            let report = skylum_render::report::compute(&scans, &opts, &|_, _, _| {})?;
            let files = skylum_render::report::write(out, &report, &|_, _, _| {})
                .map_err(|e| e.to_string())?;
            Ok((files, skylum_render::report::medians_markdown(&report)))
        })
        .map_err(PyOSError::new_err)?;
    Ok((
        files.iter().map(|f| f.display().to_string()).collect(),
        medians,
    ))
}

/// Every figure of the review into `out_dir` (`skylum figures --out DIR`), with measured scans
/// (paths of CSV files, capture directories or directories of captures) for Fig. 2 and the
/// measured line of Fig. 3. Returns `(id, title, image, files, diagnostics)` per figure.
#[pyfunction]
#[allow(clippy::type_complexity)]
fn _figures(
    py: Python<'_>,
    out_dir: &str,
    measured: Vec<String>,
) -> PyResult<Vec<(String, String, String, Vec<String>, Vec<String>)>> {
    let out = Path::new(out_dir);
    if out.exists() && !out.is_dir() {
        return Err(value_error(format!(
            "out_dir {out_dir}: exists and is not a folder"
        )));
    }
    let load = skylum_render::measured_io::LoadOptions::default();
    let mut opts = skylum_render::figures::FigureOptions::default();
    for m in &measured {
        opts.measured.extend(
            skylum_render::measured_io::load_all(Path::new(m), &load).map_err(value_error)?,
        );
    }
    // As `skylum figures` without --cut-sun-zenith: Fig. 3 at the scan nearest its default.
    let near = skylum_render::measured_maps::nearest_scan(&opts.measured, opts.cut_sun_zenith_deg);
    if let Some(z) = near.and_then(|s| s.sun).map(|s| s.zenith().to_degrees()) {
        opts.cut_sun_zenith_deg = (z * 100.0).round() / 100.0;
    }
    std::fs::create_dir_all(out).map_err(|e| {
        PyOSError::new_err(format!("out_dir {out_dir}: cannot create the folder: {e}"))
    })?;
    let figs = py
        .detach(|| skylum_render::figures::render_all(out, &opts, &|_, _, _| {}))
        .map_err(|e| PyOSError::new_err(e.to_string()))?;
    let s = |p: &Path| p.display().to_string();
    Ok(figs
        .into_iter()
        .map(|f| {
            (
                f.id,
                f.title,
                s(&f.image),
                f.files.iter().map(|p| s(p)).collect(),
                f.diagnostics,
            )
        })
        .collect())
}

/// For the benchmark (`bench/bench_eval.py`): the seconds each of `repeats` runs of the bare
/// Rust bulk path ([`evaluate_directions`] on directions already built, into a buffer already
/// allocated) takes on the directions of flat degree arrays, in this process, so that the
/// Python call can be held against it in the same run.
#[pyfunction]
fn _bench_bulk(
    py: Python<'_>,
    spec: &str,
    sun_zenith: f64,
    sun_azimuth: f64,
    zenith_deg: PyReadonlyArray1<'_, f64>,
    azimuth_deg: PyReadonlyArray1<'_, f64>,
    repeats: usize,
) -> PyResult<Vec<f64>> {
    let sky = NativeSky::new(spec, sun_zenith, sun_azimuth)?.sky;
    let z = zenith_deg.as_slice().map_err(value_error)?;
    let a = azimuth_deg.as_slice().map_err(value_error)?;
    if z.len() != a.len() {
        return Err(value_error("zenith_deg and azimuth_deg need one length"));
    }
    let dirs =
        directions(z, a).map_err(|(i, which, msg)| PyValueError::new_err((msg, i, which)))?;
    Ok(py.detach(|| {
        let mut out = vec![BulkSample::default(); dirs.len()];
        (0..repeats)
            .map(|_| {
                let t = std::time::Instant::now();
                evaluate_directions(&sky, &dirs, &mut out);
                std::hint::black_box(&out);
                t.elapsed().as_secs_f64()
            })
            .collect()
    }))
}

/// The bytes of result buffers the pool holds (for the tests, `tests/test_shapes.py`).
#[pyfunction]
fn _pooled_bytes() -> usize {
    pool::pooled_bytes()
}

/// Frees the buffers the pool holds (for the benchmark, `bench/bench_eval.py`).
#[pyfunction]
fn _pool_clear() {
    pool::clear()
}

/// The native module.
#[pymodule]
fn _skylum(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<NativeSky>()?;
    m.add_class::<pool::Buffer>()?;
    m.add_function(wrap_pyfunction!(_pooled_bytes, m)?)?;
    m.add_function(wrap_pyfunction!(_pool_clear, m)?)?;
    m.add_class::<NativeMeasured>()?;
    m.add_class::<NativeTarget>()?;
    m.add_function(wrap_pyfunction!(_models, m)?)?;
    m.add_function(wrap_pyfunction!(_sun, m)?)?;
    m.add_function(wrap_pyfunction!(_solar_position, m)?)?;
    m.add_function(wrap_pyfunction!(_read_measured, m)?)?;
    m.add_function(wrap_pyfunction!(_fit, m)?)?;
    m.add_function(wrap_pyfunction!(_compare, m)?)?;
    m.add_function(wrap_pyfunction!(_envmap, m)?)?;
    m.add_function(wrap_pyfunction!(_sunlight, m)?)?;
    m.add_function(wrap_pyfunction!(_daymtx, m)?)?;
    m.add_function(wrap_pyfunction!(_radiance_scene, m)?)?;
    m.add_function(wrap_pyfunction!(_physical_precompute, m)?)?;
    m.add_function(wrap_pyfunction!(_physical_cache_dir, m)?)?;
    m.add_function(wrap_pyfunction!(_physical_cache_clear, m)?)?;
    m.add_function(wrap_pyfunction!(_figures, m)?)?;
    m.add_function(wrap_pyfunction!(_report, m)?)?;
    m.add_function(wrap_pyfunction!(_bench_bulk, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
