//! Measured skies, fit targets, fits and comparisons: the native halves of `skylum.Measured`,
//! `skylum.fit` and `skylum.compare`.

use crate::*;

/// A measured scan: the native half of `skylum.Measured`.
#[pyclass(frozen, module = "skylum._skylum")]
pub(crate) struct NativeMeasured {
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
#[pyo3(signature = (path, kider_azimuth="ccw", kider_azimuth_offset=None, bad=vec![], sun_zenith=None, sun_azimuth=None, sun_algorithm="spa", keep_known_defects=false))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn _read_measured(
    path: &str,
    kider_azimuth: &str,
    kider_azimuth_offset: Option<f64>,
    bad: Vec<usize>,
    sun_zenith: Option<f64>,
    sun_azimuth: Option<f64>,
    sun_algorithm: &str,
    keep_known_defects: bool,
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
        keep_known_defects,
        sun,
        algorithm: parse_algorithm(sun_algorithm)?,
    };
    let sky = skylum_render::measured_io::load(p, &opts).map_err(value_error)?;
    Ok(NativeMeasured { sky })
}

/// A fit target: the native half of `skylum.fit`'s `to`.
#[pyclass(frozen, module = "skylum._skylum")]
pub(crate) struct NativeTarget {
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

pub(crate) fn candidate(py: Python<'_>, c: &Candidate) -> PyResult<Py<PyAny>> {
    let d = PyDict::new(py);
    d.set_item("spec", c.model.spec())?;
    d.set_item("error", c.score.error)?;
    d.set_item("scale", c.score.scale)?;
    Ok(d.into_any().unbind())
}

/// The error measure named `measure`.
fn measure_of(measure: &str) -> PyResult<Measure> {
    Ok(match measure {
        "relative" => Measure::Relative,
        "absolute" => Measure::Absolute,
        "zenith" => Measure::Zenith,
        other => {
            return Err(value_error(format!(
                "error {other}: expected relative, absolute or zenith"
            )))
        }
    })
}

/// Fits `model` (any model the catalogue declares fittable, [`skylum::models::fittable_names`],
/// from its fit base, as `skylum fit --model MODEL`) to a target with one error measure; with
/// `allow_invalid` also over parameters whose sky is invalid (as `skylum fit --allow-invalid`).
#[pyfunction]
#[pyo3(signature = (model, target, measure, allow_invalid=false))]
pub(crate) fn _fit(
    py: Python<'_>,
    model: &str,
    target: &NativeTarget,
    measure: &str,
    allow_invalid: bool,
) -> PyResult<Py<PyAny>> {
    let measure = measure_of(measure)?;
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
    let base = Model::fit_base(model).map_err(|_| {
        value_error(format!(
            "model {model}: expected one of {}, all",
            skylum::models::fittable_names().join(", ")
        ))
    })?;
    let f = py
        .detach(|| fit_model(t, &base, measure, &search))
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
pub(crate) fn _compare(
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
