//! What the command line's `sunlight`, `daymtx`, `radiance` and `physical precompute|cache`
//! commands do, for Python, through the same functions.

use crate::{diagnostics_tuples, parse_model, value_error, DiagTuple};
use numpy::PyArray1;
use pyo3::prelude::*;
use skylum::angles::Sun;
use skylum::models::Model;

/// The sunlight of a physical sky (`skylum sunlight`): `(spec, wavelengths_nm, rows)` with a
/// row `(name, irradiance W/m^2, illuminance lx, spectral W m^-2 nm^-1 per band)` for the
/// direct normal, diffuse horizontal and global horizontal light, by the same functions.
#[pyfunction]
#[allow(clippy::type_complexity)]
pub(crate) fn _sunlight(
    py: Python<'_>,
    spec: &str,
    sun_zenith: f64,
    sun_azimuth: f64,
) -> PyResult<(String, Vec<f64>, Vec<(String, f64, f64, Vec<f64>)>)> {
    use skylum::models::physical::{Sunlight, SPECTRA};
    let model = parse_model("spec", spec)?;
    let s = Sun::from_degrees(sun_zenith, sun_azimuth)
        .map_err(|e| value_error(format!("sun_zenith/sun_azimuth: {e}")))?;
    let sky = model.sky(s).map_err(value_error)?;
    let Some(light) = py.detach(|| sky.sunlight()) else {
        return Err(value_error(format!(
            "spec {}: sunlight needs a model with a spectral sun and sky (physical)",
            model.spec()
        )));
    };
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
pub(crate) fn _daymtx<'py>(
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
    // The physical sky's tables for a model at every hour's sun, as `skylum daymtx` takes them.
    let mut opts = opts;
    if let skylum::weather::sky_matrix::SkyShape::Model(m) = &opts.shape {
        let prepared = py
            .detach(|| skylum_render::cache::prepare(m.clone(), None, &mut |_, _| {}))
            .map_err(value_error)?;
        opts.shape = skylum::weather::sky_matrix::SkyShape::Model(prepared);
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
pub(crate) fn _radiance_scene(
    spec: &str,
    sun_zenith: f64,
    sun_azimuth: f64,
    sun_dnv: Option<f64>,
    ground_reflectance: Option<f64>,
    resolution: f64,
    stem: &str,
) -> PyResult<(String, String, String, f64, Option<f64>)> {
    use skylum_radiance::scene::{scene, SceneOptions};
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
    let opts = SceneOptions::for_sky(
        &sky,
        model.spec(),
        stem.to_string(),
        sun_dnv,
        ground_reflectance,
        resolution,
    )
    .map_err(value_error)?;
    let f = scene(&sky, &opts)
        .map_err(|e| value_error(format!("spec/resolution/ground_reflectance: {e}")))?;
    Ok((f.rad, f.dat, f.cal, f.sky_illuminance, opts.sun_dnv))
}

/// The physical sky's tables of `spec` precomputed into the cache (`skylum physical
/// precompute`): `(path, seconds, bytes)`.
#[pyfunction]
#[pyo3(signature = (spec, cache_dir=None))]
pub(crate) fn _physical_precompute(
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
pub(crate) fn _physical_cache_dir(cache_dir: Option<&str>) -> Option<String> {
    skylum_render::cache::dir(cache_dir.map(std::path::Path::new)).map(|d| d.display().to_string())
}

/// Removes the physical-table files of the cache (`skylum physical cache clear`); returns how
/// many.
#[pyfunction]
#[pyo3(signature = (cache_dir=None))]
pub(crate) fn _physical_cache_clear(cache_dir: Option<&str>) -> PyResult<usize> {
    let dir = skylum_render::cache::dir(cache_dir.map(std::path::Path::new))
        .ok_or_else(|| value_error("no cache directory: give cache_dir or set SKYLUM_CACHE_DIR"))?;
    skylum_render::cache::clear(&dir).map_err(value_error)
}
