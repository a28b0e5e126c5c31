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
use skylum::fit::{fit_cie, fit_preetham, Candidate, Measure, Search, Target};
use skylum::measured::kider::{AzimuthOffset, KiderAzimuth};
use skylum::measured::{MeasuredSample, MeasuredSky};
use skylum::models::{Model, Sky};
use skylum::perez::PerezForm;
use skylum::spectrum::Band;
use skylum::sun::{solar_position, SpaConditions, SunAlgorithm};
use skylum::sunlight::SunDisc;
use skylum_render::envmap::{self, Encoding, EnvMapOptions, Ground, Layout, Units};
use std::path::Path;

mod pool;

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
        let (lo, hi) = match (own, band) {
            (Some(s), Band::Full) => (s.first_nm, s.last_nm),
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

/// A measured scan: the native half of `skylum.Measured`.
#[pyclass(frozen, module = "skylum._skylum")]
struct NativeMeasured {
    sky: MeasuredSky,
}

#[pymethods]
impl NativeMeasured {
    #[getter]
    fn name(&self) -> String {
        self.sky.name.clone()
    }

    /// `(zenith_deg, azimuth_deg)` of the sun, if known.
    #[getter]
    fn sun(&self) -> Option<(f64, f64)> {
        self.sky
            .sun
            .map(|s| (s.zenith().to_degrees(), s.azimuth().to_degrees()))
    }

    /// The time, RFC 3339, if known.
    #[getter]
    fn time(&self) -> Option<String> {
        self.sky.time.map(|t| t.to_rfc3339())
    }

    /// `(latitude_deg, longitude_deg, elevation_m)`, if known.
    #[getter]
    fn site(&self) -> Option<(f64, f64, f64)> {
        self.sky
            .site
            .as_ref()
            .map(|s| (s.latitude_deg, s.longitude_deg, s.elevation_m))
    }

    #[getter]
    fn notes(&self) -> Vec<String> {
        self.sky.notes.clone()
    }

    /// Horizontal illuminance of the usable samples, lx.
    #[getter]
    fn illuminance(&self) -> f64 {
        self.sky.illuminance()
    }

    /// `(zenith_deg, azimuth_deg, luminance, x, y, solid_angle, bad)` arrays (bad as 0/1).
    #[allow(clippy::type_complexity)]
    fn arrays<'py>(
        &self,
        py: Python<'py>,
    ) -> (
        Bound<'py, PyArray1<f64>>,
        Bound<'py, PyArray1<f64>>,
        Bound<'py, PyArray1<f64>>,
        Bound<'py, PyArray1<f64>>,
        Bound<'py, PyArray1<f64>>,
        Bound<'py, PyArray1<f64>>,
        Bound<'py, PyArray1<bool>>,
    ) {
        let s = &self.sky.samples;
        let col = |f: &dyn Fn(&MeasuredSample) -> f64| -> Vec<f64> { s.iter().map(f).collect() };
        (
            PyArray1::from_vec(py, col(&|m| m.direction.zenith().to_degrees())),
            PyArray1::from_vec(py, col(&|m| m.direction.azimuth().to_degrees())),
            PyArray1::from_vec(py, col(&|m| m.luminance)),
            PyArray1::from_vec(py, col(&|m| m.chromaticity.map_or(f64::NAN, |c| c[0]))),
            PyArray1::from_vec(py, col(&|m| m.chromaticity.map_or(f64::NAN, |c| c[1]))),
            PyArray1::from_vec(py, self.sky.solid_angles().to_vec()),
            PyArray1::from_vec(py, s.iter().map(|m| m.bad.is_some()).collect()),
        )
    }

    /// Why each flagged sample is bad (`None` for usable ones).
    fn bad_reasons(&self) -> Vec<Option<String>> {
        self.sky.samples.iter().map(|m| m.bad.clone()).collect()
    }
}

/// Reads a measured scan (CSV file or Kider et al. 2014 capture directory) through
/// `skylum_render::measured_io`, as the command line does.
#[pyfunction]
#[pyo3(signature = (path, kider_azimuth="ccw", kider_azimuth_offset=None, bad=vec![], sun_zenith=None, sun_azimuth=None, sun_algorithm="spa"))]
fn _read_measured(
    path: &str,
    kider_azimuth: &str,
    kider_azimuth_offset: Option<f64>,
    bad: Vec<usize>,
    sun_zenith: Option<f64>,
    sun_azimuth: Option<f64>,
    sun_algorithm: &str,
) -> PyResult<NativeMeasured> {
    let counter_clockwise = match kider_azimuth.to_ascii_lowercase().as_str() {
        "ccw" => true,
        "cw" => false,
        other => {
            return Err(value_error(format!(
                "kider_azimuth {other}: expected ccw or cw"
            )))
        }
    };
    let offset = match kider_azimuth_offset {
        None => AzimuthOffset::Auto,
        Some(v) if v.is_finite() => AzimuthOffset::Fixed(v),
        Some(v) => {
            return Err(value_error(format!(
                "kider_azimuth_offset {v}: expected degrees or None (auto)"
            )))
        }
    };
    let sun = if sun_zenith.is_some() || sun_azimuth.is_some() {
        Some(sun_of(sun_zenith, sun_azimuth, None, None, None, "spa")?)
    } else {
        None
    };
    let p = Path::new(path);
    if !p.exists() {
        return Err(PyOSError::new_err(format!(
            "{path}: no such file or directory"
        )));
    }
    let opts = skylum_render::measured_io::LoadOptions {
        kider_azimuth: KiderAzimuth {
            counter_clockwise,
            offset,
        },
        bad,
        sun,
        algorithm: parse_algorithm(sun_algorithm)?,
    };
    let sky = skylum_render::measured_io::load(p, &opts).map_err(value_error)?;
    Ok(NativeMeasured { sky })
}

/// A fit target: the native half of `skylum.fit`'s `to`.
#[pyclass(frozen, module = "skylum._skylum")]
struct NativeTarget {
    target: Target,
}

#[pymethods]
impl NativeTarget {
    /// A model spec at one sun, on the equal-area grid of `grid` bands.
    #[staticmethod]
    fn from_spec(spec: &str, sun_zenith: f64, sun_azimuth: f64, grid: usize) -> PyResult<Self> {
        let model = Model::parse(spec).map_err(|e| {
            value_error(format!(
                "to {spec}: not a file or directory, and not a model spec: {e}"
            ))
        })?;
        if !(1..=2000).contains(&grid) {
            return Err(value_error(format!("grid {grid}: expected 1..=2000 bands")));
        }
        let sun = Sun::from_degrees(sun_zenith, sun_azimuth)
            .map_err(|e| value_error(format!("sun_zenith/sun_azimuth: {e}")))?;
        let sky = model.sky(sun).map_err(value_error)?;
        Ok(Self {
            target: Target::from_sky(model.spec(), &sky, grid),
        })
    }

    /// A measured scan.
    #[staticmethod]
    fn from_measured(m: &NativeMeasured) -> PyResult<Self> {
        let target = Target::from_measured(&m.sky).map_err(|e| {
            value_error(format!(
                "{}: {e}; give sun_zenith or lat/lon/time",
                m.sky.name
            ))
        })?;
        Ok(Self { target })
    }

    /// Directions and luminance as arrays, weighted by nearest-sample solid angles as a
    /// measured scan is.
    #[staticmethod]
    fn from_arrays(
        zenith_deg: PyReadonlyArray1<'_, f64>,
        azimuth_deg: PyReadonlyArray1<'_, f64>,
        luminance: PyReadonlyArray1<'_, f64>,
        sun_zenith: f64,
        sun_azimuth: f64,
    ) -> PyResult<Self> {
        let z = zenith_deg.as_slice().map_err(value_error)?;
        let a = azimuth_deg.as_slice().map_err(value_error)?;
        let l = luminance.as_slice().map_err(value_error)?;
        if z.len() != a.len() || z.len() != l.len() {
            return Err(value_error(format!(
                "zenith_deg, azimuth_deg and luminance need one length: got {}, {}, {}",
                z.len(),
                a.len(),
                l.len()
            )));
        }
        let dirs =
            directions(z, a).map_err(|(i, which, msg)| PyValueError::new_err((msg, i, which)))?;
        let sun = Sun::from_degrees(sun_zenith, sun_azimuth)
            .map_err(|e| value_error(format!("sun_zenith/sun_azimuth: {e}")))?;
        let samples = dirs
            .into_iter()
            .zip(l)
            .enumerate()
            .map(|(i, (d, &lum))| MeasuredSample {
                direction: d,
                luminance: lum,
                chromaticity: None,
                spectrum: None,
                bad: None,
                origin: format!("luminance[{i}]"),
            })
            .collect();
        let sky =
            MeasuredSky::new("arrays", samples, Some(sun), None, None).map_err(value_error)?;
        let target = Target::from_measured(&sky).map_err(value_error)?;
        Ok(Self { target })
    }

    #[getter]
    fn name(&self) -> String {
        self.target.name.clone()
    }

    #[getter]
    fn samples(&self) -> usize {
        self.target.directions.len()
    }

    #[getter]
    fn excluded(&self) -> usize {
        self.target.excluded
    }

    #[getter]
    fn absolute(&self) -> bool {
        self.target.absolute
    }

    #[getter]
    fn sun(&self) -> (f64, f64) {
        let s = self.target.sun;
        (s.zenith().to_degrees(), s.azimuth().to_degrees())
    }
}

fn candidate(py: Python<'_>, c: &Candidate) -> PyResult<Py<PyAny>> {
    let d = PyDict::new(py);
    d.set_item("spec", c.model.spec())?;
    d.set_item("error", c.score.error)?;
    d.set_item("scale", c.score.scale)?;
    Ok(d.into_any().unbind())
}

/// Fits `model` (preetham, preetham-cie or cie) to a target with one error measure; with
/// `allow_invalid` also over parameters whose sky is invalid (as `skylum fit --allow-invalid`).
#[pyfunction]
#[pyo3(signature = (model, target, measure, allow_invalid=false))]
fn _fit(
    py: Python<'_>,
    model: &str,
    target: &NativeTarget,
    measure: &str,
    allow_invalid: bool,
) -> PyResult<Py<PyAny>> {
    let measure = match measure {
        "relative" => Measure::Relative,
        "absolute" => Measure::Absolute,
        "zenith" => Measure::Zenith,
        other => {
            return Err(value_error(format!(
                "error {other}: expected relative, absolute or zenith"
            )))
        }
    };
    let search = Search {
        allow_invalid,
        on_evaluation: None,
    };
    let t = &target.target;
    if measure == Measure::Absolute && !t.absolute {
        return Err(value_error(format!(
            "error absolute: the target {} is relative only; use error=\"relative\"",
            t.name
        )));
    }
    let f = py
        .detach(|| match model {
            "preetham" => Ok(fit_preetham(t, PerezForm::Original, measure, &search)),
            "preetham-cie" => Ok(fit_preetham(t, PerezForm::Cie2003, measure, &search)),
            "cie" => Ok(fit_cie(t, measure, &search)),
            other => Err(format!(
                "model {other}: expected preetham, preetham-cie or cie"
            )),
        })
        .map_err(value_error)?
        .map_err(value_error)?;
    let mut log = DiagnosticLog::new();
    if let Ok(sky) = f.best.model.sky(t.sun) {
        log.extend(sky.diagnostics());
    }
    let d = PyDict::new(py);
    d.set_item("measure", f.measure.name())?;
    d.set_item("best", candidate(py, &f.best)?)?;
    d.set_item(
        "runner_up",
        f.runner_up.as_ref().map(|c| candidate(py, c)).transpose()?,
    )?;
    d.set_item("curve", f.curve.clone())?;
    d.set_item("diagnostics", diagnostics_tuples(&log))?;
    Ok(d.into_any().unbind())
}

/// Statistics of the ratio a/b over the hemisphere (`skylum compare`), one sun.
#[pyfunction]
fn _compare(
    py: Python<'_>,
    a: &str,
    b: &str,
    sun_zenith: f64,
    sun_azimuth: f64,
    grid: usize,
) -> PyResult<Py<PyAny>> {
    let ma = parse_model("a", a)?;
    let mb = parse_model("b", b)?;
    if !(1..=2000).contains(&grid) {
        return Err(value_error(format!("grid {grid}: expected 1..=2000 bands")));
    }
    let sun = Sun::from_degrees(sun_zenith, sun_azimuth)
        .map_err(|e| value_error(format!("sun_zenith/sun_azimuth: {e}")))?;
    let sa = ma.sky(sun).map_err(value_error)?;
    let sb = mb.sky(sun).map_err(value_error)?;
    let mut log = DiagnosticLog::new();
    log.extend(sa.diagnostics());
    log.extend(sb.diagnostics());
    let c = py.detach(|| skylum::compare::compare_skies(&sa, &sb, grid));
    let d = PyDict::new(py);
    d.set_item("a", ma.spec())?;
    d.set_item("b", mb.spec())?;
    d.set_item("quantity", c.quantity.name())?;
    d.set_item("cells", 4 * grid * grid)?;
    match c.stats {
        Some(st) => {
            let s = PyDict::new(py);
            s.set_item("mean", st.mean)?;
            s.set_item("median", st.median)?;
            s.set_item("p05", st.p05)?;
            s.set_item("p95", st.p95)?;
            s.set_item("min", st.min)?;
            s.set_item("max", st.max)?;
            s.set_item("rms_log", st.rms_log)?;
            s.set_item("count", st.count)?;
            s.set_item("excluded", st.excluded)?;
            s.set_item("solid_angle", st.solid_angle)?;
            d.set_item("stats", s)?;
        }
        None => d.set_item("stats", py.None())?,
    }
    d.set_item("diagnostics", diagnostics_tuples(&log))?;
    Ok(d.into_any().unbind())
}

type EnvOut<'py> = (
    Bound<'py, PyArray1<f32>>,
    usize,
    usize,
    Vec<(String, String)>,
    Vec<DiagTuple>,
);

/// An environment map (`skylum envmap`) in memory: `(pixels as flat f32, height, width,
/// metadata, findings)`.
#[pyfunction]
#[pyo3(signature = (spec, sun_zenith, sun_azimuth, sun, sky, sun_turbidity, layout, width, height, ground, white, units, encoding))]
#[allow(clippy::too_many_arguments)]
fn _envmap<'py>(
    py: Python<'py>,
    spec: &str,
    sun_zenith: f64,
    sun_azimuth: f64,
    sun: bool,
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
            "layout {layout}: unknown layout; valid: equirect, fisheye"
        ))
    })?;
    let (dw, dh) = match layout {
        Layout::Equirect => (2048, 1024),
        Layout::Fisheye => (1024, 1024),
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
        Some(match (sun_turbidity, sk.own_sun_disc()) {
            (Some(_), _) if !sk.sun_takes_turbidity() => {
                return Err(value_error(format!(
                    "sun_turbidity with {spec}: the sun of this sky passes through the model's \
                     own atmosphere; leave sun_turbidity out"
                )))
            }
            (Some(t), _) => {
                SunDisc::preetham(s, t).map_err(|e| value_error(format!("sun_turbidity: {e}")))?
            }
            (None, Some(d)) => d.map_err(|e| value_error(format!("sun: {e}")))?,
            (None, None) => {
                return Err(value_error(format!(
                    "sun=True with {spec}: give sun_turbidity=T (>= 1) for the sun's atmosphere"
                )))
            }
        })
    } else {
        None
    };
    let spec = model.spec();
    let map = py
        .detach(|| envmap::render(&sk, &spec, disc.as_ref(), &opts))
        .map_err(|e| value_error(format!("spec {spec}: {e}")))?;
    let flat: Vec<f32> = map.pixels.iter().flatten().copied().collect();
    Ok((
        PyArray1::from_vec(py, flat),
        map.height,
        map.width,
        map.metadata.clone(),
        diagnostics_tuples(&map.diagnostics),
    ))
}

/// The sunlight of a physical sky (`skylum sunlight`): `(spec, wavelengths_nm, rows)` with a
/// row `(name, irradiance W/m^2, illuminance lx, spectral W m^-2 nm^-1 per band)` for the
/// direct normal, diffuse horizontal and global horizontal light, by the same functions.
#[pyfunction]
#[allow(clippy::type_complexity)]
fn _sunlight(
    py: Python<'_>,
    spec: &str,
    sun_zenith: f64,
    sun_azimuth: f64,
) -> PyResult<(String, Vec<f64>, Vec<(String, f64, f64, Vec<f64>)>)> {
    use skylum::models::physical::{sunlight, Sunlight, SPECTRA};
    let model = parse_model("spec", spec)?;
    let Some(_) = model.info().spectra.filter(|_| model.name() == "physical") else {
        return Err(value_error(format!(
            "spec {}: sunlight needs a model with a spectral sun and sky (physical)",
            model.spec()
        )));
    };
    let s = Sun::from_degrees(sun_zenith, sun_azimuth)
        .map_err(|e| value_error(format!("sun_zenith/sun_azimuth: {e}")))?;
    let sky = model.sky(s).map_err(value_error)?;
    let Sky::Physical(ps) = &sky else {
        unreachable!("a physical model gives a physical sky")
    };
    let light = py.detach(|| sunlight(ps));
    let n = ((SPECTRA.last_nm - SPECTRA.first_nm) / 10.0).round() as usize + 1;
    let wl: Vec<f64> = (0..n).map(|k| SPECTRA.first_nm + 10.0 * k as f64).collect();
    let rows = light
        .named()
        .iter()
        .map(|(name, e)| {
            (
                name.to_string(),
                Sunlight::irradiance(e),
                Sunlight::illuminance(e),
                e.to_vec(),
            )
        })
        .collect();
    Ok((model.spec(), wl, rows))
}

/// A sky matrix of a weather file (`skylum daymtx`, options as text, parsed by the same
/// function): `(values, rows, cols, columns, diagnostics)` with `values` the flat
/// `rows x cols x 3` float32 array (patch 0 the ground) and a column
/// `(line, month, day, hour, status, dv_lx, nv_lx)` per time step.
#[pyfunction]
#[allow(clippy::too_many_arguments, clippy::type_complexity)]
fn _daymtx<'py>(
    py: Python<'py>,
    weather: &str,
    patches: &str,
    model: &str,
    units: &str,
    clamps: &str,
    solar_position: &str,
    ground_reflectance: &str,
    sky_colour: &str,
    sky_only: bool,
    sun_only: bool,
    hours: Option<&str>,
) -> PyResult<(
    Bound<'py, PyArray1<f32>>,
    usize,
    usize,
    Vec<(usize, u32, u32, f64, String, f64, f64)>,
    Vec<DiagTuple>,
)> {
    use skylum::weather::sky_matrix::{sky_matrix, HourStatus};
    let (patches, opts) =
        skylum_render::options::sky_matrix(&skylum_render::options::SkyMatrixArgs {
            patches,
            model,
            units,
            clamps,
            solar_position,
            ground_reflectance,
            sky_colour,
            sky_only,
            sun_only,
            hours,
        })
        .map_err(|e| value_error(e.message))?;
    let file = std::fs::File::open(weather)
        .map_err(|e| value_error(format!("weather {weather}: cannot read: {e}")))?;
    let w = skylum::weather::read_from(
        weather,
        std::io::BufReader::with_capacity(1 << 16, file),
        skylum::weather::ReadLimits::default(),
    )
    .map_err(|e| value_error(e.to_string()))?;
    if let Some(r) = &opts.records {
        if r.end > w.records.len() {
            return Err(value_error(format!(
                "hours {}: {weather} has {} records",
                hours.unwrap_or(""),
                w.records.len()
            )));
        }
    }
    let m = py
        .detach(|| sky_matrix(&w, &patches, &opts, &|_| {}))
        .map_err(value_error)?;
    let (rows, cols) = (m.rows(), m.cols());
    let values = py.detach(|| {
        let mut v = vec![0f32; rows * cols * 3];
        for r in 0..rows {
            for c in 0..cols {
                v[(r * cols + c) * 3..][..3].copy_from_slice(&m.get(r, c));
            }
        }
        v
    });
    let columns = m
        .columns()
        .iter()
        .map(|c| {
            let status = match c.status {
                HourStatus::Sky => "sky",
                HourStatus::Night => "night",
                HourStatus::Missing => "missing",
                HourStatus::Irreproducible => "irreproducible",
            };
            (
                c.line,
                c.month,
                c.day,
                c.hour,
                status.to_string(),
                c.dv,
                c.nv,
            )
        })
        .collect();
    Ok((
        PyArray1::from_vec(py, values),
        rows,
        cols,
        columns,
        diagnostics_tuples(&m.diagnostics),
    ))
}

/// A sky as a Radiance scene (`skylum radiance`): `(rad, dat, cal, sky_illuminance_lx,
/// sun_dnv_lx)`; the sun and the ground's reflectance default to the model's own, as the
/// command line's do.
#[pyfunction]
#[allow(clippy::type_complexity)]
fn _radiance_scene(
    spec: &str,
    sun_zenith: f64,
    sun_azimuth: f64,
    sun_dnv: Option<f64>,
    ground_reflectance: Option<f64>,
    resolution: f64,
    stem: &str,
) -> PyResult<(String, String, String, f64, Option<f64>)> {
    use skylum_radiance::scene::{scene, SceneOptions, DEFAULT_GROUND_REFLECTANCE};
    if let Some(v) = sun_dnv {
        if !(v.is_finite() && v >= 0.0) {
            return Err(value_error(format!(
                "sun_dnv {v}: expected a direct normal illuminance >= 0 lx"
            )));
        }
    }
    let model = parse_model("spec", spec)?;
    let s = Sun::from_degrees(sun_zenith, sun_azimuth)
        .map_err(|e| value_error(format!("sun_zenith/sun_azimuth: {e}")))?;
    let sky = model.sky(s).map_err(value_error)?;
    let sun_dnv = match sun_dnv {
        Some(v) => Some(v),
        None => sky
            .direct_normal_illuminance()
            .transpose()
            .map_err(value_error)?,
    };
    let opts = SceneOptions {
        stem: stem.to_string(),
        spec: model.spec(),
        sun_dnv,
        ground_reflectance: ground_reflectance
            .or(sky.ground_albedo())
            .unwrap_or(DEFAULT_GROUND_REFLECTANCE),
        step_deg: (resolution, resolution),
    };
    let f = scene(&sky, &opts)
        .map_err(|e| value_error(format!("spec/resolution/ground_reflectance: {e}")))?;
    Ok((f.rad, f.dat, f.cal, f.sky_illuminance, sun_dnv))
}

/// The physical sky's tables of `spec` precomputed into the cache (`skylum physical
/// precompute`): `(path, seconds, bytes)`.
#[pyfunction]
#[pyo3(signature = (spec, cache_dir=None))]
fn _physical_precompute(
    py: Python<'_>,
    spec: &str,
    cache_dir: Option<&str>,
) -> PyResult<(String, f64, usize)> {
    let m = Model::parse(spec).map_err(|e| value_error(format!("spec {spec}: {e}")))?;
    let Model::Physical(p) = &m else {
        return Err(value_error(format!(
            "spec {spec}: precompute is for the physical model"
        )));
    };
    let dir = skylum_render::cache::dir(cache_dir.map(std::path::Path::new))
        .ok_or_else(|| value_error("no cache directory: give cache_dir or set SKYLUM_CACHE_DIR"))?;
    let t0 = std::time::Instant::now();
    let tables = py.detach(|| p.precompute(&mut |_, _| {}));
    let secs = t0.elapsed().as_secs_f64();
    let path = skylum_render::cache::store(&dir, p, &tables).map_err(value_error)?;
    Ok((path.display().to_string(), secs, tables.byte_len()))
}

/// The physical-table cache directory (`skylum physical cache dir`), if one is known.
#[pyfunction]
#[pyo3(signature = (cache_dir=None))]
fn _physical_cache_dir(cache_dir: Option<&str>) -> Option<String> {
    skylum_render::cache::dir(cache_dir.map(std::path::Path::new)).map(|d| d.display().to_string())
}

/// Removes the physical-table files of the cache (`skylum physical cache clear`); returns how
/// many.
#[pyfunction]
#[pyo3(signature = (cache_dir=None))]
fn _physical_cache_clear(cache_dir: Option<&str>) -> PyResult<usize> {
    let dir = skylum_render::cache::dir(cache_dir.map(std::path::Path::new))
        .ok_or_else(|| value_error("no cache directory: give cache_dir or set SKYLUM_CACHE_DIR"))?;
    skylum_render::cache::clear(&dir).map_err(value_error)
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
    m.add_function(wrap_pyfunction!(_bench_bulk, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
