//! The report's files: `index.html` with its tables and pictures, `summary.csv`, `medians.csv`,
//! `fits.csv`, `spectral.csv`, `medians.md` and `report.json`, all written into a staging folder
//! and moved into the output folder together, `index.html` last ([`crate::stage::Stage`]).

use super::{
    spectral_relative_error, spectral_rmse, spectrum_directions, CaptureReport, ModelReport, Report,
};
use crate::error::RenderError;
use crate::measured_maps::{
    max_abs_log10, residual_dots, residual_map_on, solar_vertical_directions, span_for, Dot,
};
use crate::output::{csv_table, save_bytes, save_text};
use crate::plot::{LinePlot, Series};
use crate::stage::Stage;
use skylum::angles::SkyDirection;
use skylum::fit::{fitted_values, Fit, Measure};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Prefix of the report's staging folders inside the output folder.
pub const STAGE_PREFIX: &str = ".skylum-report-";

/// Colours of the models' lines, in the order of the report's models (then repeated).
const PALETTE: [[u8; 3]; 8] = [
    [31, 119, 180],
    [255, 127, 14],
    [44, 160, 44],
    [148, 103, 189],
    [140, 86, 75],
    [227, 119, 194],
    [23, 190, 207],
    [127, 127, 127],
];

/// The measured points' colour.
const MEASURED: [u8; 3] = [0, 0, 0];

/// Size of the cut and spectra plots, pixels.
const PLOT_SIZE: (u32, u32) = (760, 480);

fn html_escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// A capture's name as a file name part: letters, digits, `-`, `_` and `.` kept, others `_`.
fn slug(name: &str) -> String {
    name.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' || c == '.' {
                c
            } else {
                '_'
            }
        })
        .collect()
}

/// A number for the tables: 4 decimals, empty when not finite.
fn num(v: f64) -> String {
    if v.is_finite() {
        format!("{v:.4}")
    } else {
        String::new()
    }
}

/// A number for the CSV files: 6 significant decimals, empty when not finite.
fn csv_num(v: f64) -> String {
    if v.is_finite() {
        format!("{v:.6}")
    } else {
        String::new()
    }
}

fn deg(rad: f64) -> f64 {
    (rad.to_degrees() * 1e4).round() / 1e4
}

fn render(e: impl std::fmt::Display, path: &Path) -> RenderError {
    RenderError::at(path, format!("cannot write: {e}"))
}

/// A fit's values `k M` in `dirs` (the luminance the residuals and the cuts take).
fn fitted_line(c: &CaptureReport, m: &ModelReport, f: &Fit, dirs: &[SkyDirection]) -> Vec<f64> {
    match m.sky(f.measure) {
        Some(sky) => fitted_values(&c.target, sky, f.measure, dirs),
        None => vec![f64::NAN; dirs.len()],
    }
}

/// The residuals of a model's relative fit, `measured / (k M)` at every sample of the capture
/// (bad samples marked), when it was fitted.
fn relative_residuals(c: &CaptureReport, m: &ModelReport) -> Option<Vec<Dot>> {
    let f = m.fit(Measure::Relative)?;
    let dirs: Vec<SkyDirection> = c.scan.samples.iter().map(|s| s.direction).collect();
    Some(residual_dots(&c.scan, &fitted_line(c, m, f, &dirs)))
}

/// The residual map of one model's relative fit, on the report's one diverging scale `span`.
fn residual_png(
    dir: &Path,
    c: &CaptureReport,
    m: &ModelReport,
    dots: &[Dot],
    span: f64,
    px: u32,
) -> Result<PathBuf, RenderError> {
    let t = &c.target;
    let grid = skylum::grid::PixelGrid::sky_map(
        skylum::projection::Projection::Stereographic,
        skylum::projection::Orientation::sun_right(t.sun.azimuth()),
        px as usize,
    );
    let title = format!(
        "{}: {} (E {:.4})",
        c.scan.name,
        m.model,
        m.error(Measure::Relative)
    );
    let (canvas, _) = residual_map_on(
        grid,
        dots,
        Some((t.sun.zenith(), t.sun.azimuth())),
        &title,
        span,
    );
    let path = dir.join(format!("{}-residual-{}.png", slug(&c.scan.name), m.model));
    canvas.save_png(&path)?;
    Ok(path)
}

fn colour(i: usize) -> [u8; 3] {
    PALETTE[i % PALETTE.len()]
}

/// One line per model with a relative fit: its `k M` at each `(x, direction)` of `line`.
fn relative_fit_series(c: &CaptureReport, line: &[(f64, SkyDirection)]) -> Vec<Series> {
    let dirs: Vec<SkyDirection> = line.iter().map(|(_, d)| *d).collect();
    c.models
        .iter()
        .enumerate()
        .filter_map(|(i, m)| {
            let f = m.fit(Measure::Relative)?;
            let v = fitted_line(c, m, f, &dirs);
            Some(Series {
                name: m.model.into(),
                points: line.iter().map(|(x, _)| *x).zip(v).collect(),
                colour: colour(i),
                dashed: false,
            })
        })
        .collect()
}

/// The solar-vertical cut: each model's relative fit `k M` every 0.5 deg, and the measured
/// samples within [`crate::measured_maps::CUT_TOLERANCE_DEG`] of the solar vertical.
fn vertical_plot(c: &CaptureReport) -> LinePlot {
    let sun = c.target.sun;
    let mut series = relative_fit_series(c, &solar_vertical_directions(sun));
    let pts = crate::measured_maps::measured_cut_points(&c.scan);
    series.push(Series {
        name: format!(
            "measured (within {} deg of the solar vertical)",
            crate::measured_maps::CUT_TOLERANCE_DEG
        ),
        points: pts,
        colour: MEASURED,
        dashed: true,
    });
    LinePlot {
        title: format!(
            "{}: solar vertical, sun zenith {:.2} deg",
            c.scan.name,
            deg(sun.zenith())
        ),
        x_label: "angle from the zenith [deg] (negative: away from the sun)".into(),
        y_label: "luminance [cd/m^2] (relative fits, k M)".into(),
        log_y: true,
        x_range: Some((-90.0, 90.0)),
        series,
    }
}

/// The zenith angle of the ring of usable samples nearest the sun's zenith angle, and that
/// ring's samples as `(azimuth from the sun in deg, -180..180, luminance)`.
fn almucantar_ring(c: &CaptureReport) -> Option<(f64, Vec<(f64, f64)>)> {
    let sun = c.target.sun;
    let z_ring = c
        .scan
        .usable()
        .map(|(s, _)| s.direction.zenith())
        .min_by(|a, b| {
            (a - sun.zenith())
                .abs()
                .total_cmp(&(b - sun.zenith()).abs())
        })?;
    let mut pts: Vec<(f64, f64)> = c
        .scan
        .usable()
        .filter(|(s, _)| (s.direction.zenith() - z_ring).abs() < 1f64.to_radians())
        .filter(|(s, _)| s.luminance > 0.0)
        .map(|(s, _)| {
            let da = (s.direction.azimuth() - sun.azimuth()).to_degrees();
            let da = (da + 180.0).rem_euclid(360.0) - 180.0;
            (da, s.luminance)
        })
        .collect();
    pts.sort_by(|a, b| a.0.total_cmp(&b.0));
    Some((z_ring, pts))
}

/// The almucantar cut at the sample ring nearest the sun's elevation ([`almucantar_ring`]).
fn almucantar_plot(c: &CaptureReport) -> Option<LinePlot> {
    let sun = c.target.sun;
    let (z_ring, pts) = almucantar_ring(c)?;
    if z_ring < 1e-6 {
        return None; // the zenith sample alone: no almucantar
    }
    // Every degree of azimuth from the sun, -180..=180.
    let line: Vec<(f64, SkyDirection)> = (0..=360)
        .filter_map(|k| {
            let a = -180.0 + k as f64;
            SkyDirection::new(z_ring, sun.azimuth() + a.to_radians())
                .ok()
                .map(|d| (a, d))
        })
        .collect();
    let mut series = relative_fit_series(c, &line);
    series.push(Series {
        name: format!(
            "measured (the ring at zenith {:.2} deg)",
            z_ring.to_degrees()
        ),
        points: pts,
        colour: MEASURED,
        dashed: true,
    });
    Some(LinePlot {
        title: format!(
            "{}: almucantar at zenith {:.2} deg (sun at {:.2} deg)",
            c.scan.name,
            z_ring.to_degrees(),
            deg(sun.zenith())
        ),
        x_label: "azimuth from the sun [deg]".into(),
        y_label: "luminance [cd/m^2] (relative fits, k M)".into(),
        log_y: true,
        x_range: Some((-180.0, 180.0)),
        series,
    })
}

/// The spectra in one direction: the measured one and each spectral model's absolute fit.
fn spectrum_plot(c: &CaptureReport, nms: &[f64], label: &str, sample: usize) -> Option<LinePlot> {
    let s = &c.scan.samples[sample];
    let measured = s.spectral_radiance(nms).ok()?;
    let mw = skylum::spectral_error::MW_PER_W;
    let mut series = Vec::new();
    for (i, m) in c.models.iter().enumerate() {
        if m.spectral_absolute.is_none() {
            continue;
        }
        let Some(sky) = m.sky(Measure::Absolute) else {
            continue;
        };
        let Ok(v) = sky.spectral_radiance(&s.direction, nms) else {
            continue;
        };
        series.push(Series {
            name: m.model.into(),
            points: nms.iter().copied().zip(v.iter().map(|x| x * mw)).collect(),
            colour: colour(i),
            dashed: false,
        });
    }
    series.push(Series {
        name: format!(
            "measured ({})",
            Path::new(&s.origin)
                .file_name()
                .map_or(s.origin.clone(), |n| n.to_string_lossy().into_owned())
        ),
        points: nms
            .iter()
            .copied()
            .zip(measured.iter().map(|x| x * mw))
            .collect(),
        colour: MEASURED,
        dashed: true,
    });
    Some(LinePlot {
        title: format!(
            "{}: {label} (zenith {:.1} deg, azimuth {:.1} deg)",
            c.scan.name,
            s.direction.zenith().to_degrees(),
            s.direction.azimuth().to_degrees()
        ),
        x_label: "wavelength [nm]".into(),
        y_label: "spectral radiance [mW m^-2 sr^-1 nm^-1] (absolute fits)".into(),
        log_y: false,
        x_range: Some((nms[0], nms[nms.len() - 1])),
        series,
    })
}

fn save_plot(dir: &Path, name: String, plot: &LinePlot) -> Result<PathBuf, RenderError> {
    let path = dir.join(name);
    plot.save_svg(&path, PLOT_SIZE)?;
    Ok(path)
}

/// The pictures of one capture, `(kind, label, file)`.
fn capture_pictures(
    dir: &Path,
    report: &Report,
    c: &CaptureReport,
    residuals: &[Option<Vec<Dot>>],
    span: f64,
) -> Result<Vec<(&'static str, String, PathBuf)>, RenderError> {
    let mut out = Vec::new();
    let slug = slug(&c.scan.name);
    for (m, dots) in c.models.iter().zip(residuals) {
        if let Some(dots) = dots {
            let p = residual_png(dir, c, m, dots, span, report.options.map_px)?;
            out.push(("residual", m.model.to_string(), p));
        }
    }
    out.push((
        "cut",
        "solar vertical".into(),
        save_plot(dir, format!("{slug}-vertical.svg"), &vertical_plot(c))?,
    ));
    if let Some(p) = almucantar_plot(c) {
        out.push((
            "cut",
            "almucantar".into(),
            save_plot(dir, format!("{slug}-almucantar.svg"), &p)?,
        ));
    }
    if let (Some(nms), Some(_)) = (&report.options.spectral, &c.spectral) {
        for (k, (label, i)) in spectrum_directions(&c.scan).into_iter().enumerate() {
            if let Some(p) = spectrum_plot(c, nms, label, i) {
                out.push((
                    "spectrum",
                    label.to_string(),
                    save_plot(dir, format!("{slug}-spectrum-{}.svg", k + 1), &p)?,
                ));
            }
        }
    }
    Ok(out)
}

/// The header of `summary.csv`.
pub const SUMMARY_HEADER: [&str; 12] = [
    "capture",
    "sun_zenith_deg",
    "model",
    "rank",
    "best",
    "spec_relative",
    "relative",
    "zenith",
    "absolute",
    "spectral_relative",
    "rmse_mw",
    "note",
];

/// The header of `medians.csv`.
pub const MEDIANS_HEADER: [&str; 8] = [
    "model",
    "captures",
    "best_for",
    "relative",
    "zenith",
    "absolute",
    "spectral_relative",
    "rmse_mw",
];

/// The header of `fits.csv`.
pub const FITS_HEADER: [&str; 10] = [
    "capture",
    "model",
    "measure",
    "spec",
    "error",
    "scale",
    "at_edge",
    "runner_up",
    "runner_up_error",
    "note",
];

/// The header of `spectral.csv`.
pub const SPECTRAL_HEADER: [&str; 7] = [
    "capture", "model", "measure", "spec", "nm", "error", "rmse_mw",
];

fn io(path: &Path) -> impl Fn(std::io::Error) -> RenderError + '_ {
    move |e| render(e, path)
}

fn summary_csv(report: &Report, path: &Path) -> Result<String, RenderError> {
    let mut rows = Vec::new();
    for c in &report.captures {
        for m in &c.models {
            let spec = m
                .fit(Measure::Relative)
                .map(|f| f.best.model.spec())
                .unwrap_or_default();
            rows.push(vec![
                c.scan.name.clone(),
                csv_num(deg(c.target.sun.zenith())),
                m.model.to_string(),
                m.rank.map(|r| r.to_string()).unwrap_or_default(),
                u8::from(m.rank == Some(1)).to_string(),
                spec,
                csv_num(m.error(Measure::Relative)),
                csv_num(m.error(Measure::Zenith)),
                csv_num(m.error(Measure::Absolute)),
                csv_num(spectral_relative_error(m)),
                csv_num(spectral_rmse(m)),
                m.spectral_note.clone().unwrap_or_default(),
            ]);
        }
    }
    csv_table(&SUMMARY_HEADER, rows).map_err(io(path))
}

/// The medians per model: `(model, captures fitted, best for, [relative, zenith, absolute,
/// spectral relative, RMSE])`.
pub fn medians(report: &Report) -> Vec<(&'static str, usize, usize, [f64; 5])> {
    let n = report.options.models.len();
    (0..n)
        .map(|i| {
            let fitted = report
                .captures
                .iter()
                .filter(|c| c.models[i].fit(report.options.rank_by).is_some())
                .count();
            (
                report.options.models[i],
                fitted,
                report.wins(i),
                [
                    report.median_of(i, |m| m.error(Measure::Relative)),
                    report.median_of(i, |m| m.error(Measure::Zenith)),
                    report.median_of(i, |m| m.error(Measure::Absolute)),
                    report.median_of(i, spectral_relative_error),
                    report.median_of(i, spectral_rmse),
                ],
            )
        })
        .collect()
}

fn medians_csv(report: &Report, path: &Path) -> Result<String, RenderError> {
    let rows = medians(report).into_iter().map(|(m, n, w, v)| {
        let mut r = vec![m.to_string(), n.to_string(), w.to_string()];
        r.extend(v.iter().map(|x| csv_num(*x)));
        r
    });
    csv_table(&MEDIANS_HEADER, rows).map_err(io(path))
}

/// The medians as a Markdown table (the README's), models in the order of the ranking error's
/// median.
pub fn medians_markdown(report: &Report) -> String {
    let mut rows = medians(report);
    let k = match report.options.rank_by {
        Measure::Relative => 0,
        Measure::Zenith => 1,
        Measure::Absolute => 2,
    };
    rows.sort_by(|a, b| {
        let (x, y) = (a.3[k], b.3[k]);
        match (x.is_finite(), y.is_finite()) {
            (true, true) => x.total_cmp(&y),
            (true, false) => std::cmp::Ordering::Less,
            (false, true) => std::cmp::Ordering::Greater,
            (false, false) => std::cmp::Ordering::Equal,
        }
    });
    let dash = |v: f64| {
        if v.is_finite() {
            num(v)
        } else {
            "-".into()
        }
    };
    let mut s = String::from(
        "| model | relative | zenith-normalised | absolute | spectral (relative) | RMSE (mW m^-2 sr^-1 nm^-1) | best for |\n\
         |---|---|---|---|---|---|---|\n",
    );
    for (m, n, w, v) in rows {
        let rmse = if v[4].is_finite() {
            format!("{:.1}", v[4])
        } else {
            "-".into()
        };
        let _ = writeln!(
            s,
            "| {m} | {} | {} | {} | {} | {rmse} | {w} of {n} |",
            dash(v[0]),
            dash(v[1]),
            dash(v[2]),
            dash(v[3]),
        );
    }
    s
}

fn fits_csv(report: &Report, path: &Path) -> Result<String, RenderError> {
    let mut rows = Vec::new();
    for c in &report.captures {
        for m in &c.models {
            for (measure, f) in &m.fits {
                let row = match f {
                    Ok(f) => vec![
                        c.scan.name.clone(),
                        m.model.to_string(),
                        measure.name().to_string(),
                        f.best.model.spec(),
                        csv_num(f.best.score.error),
                        csv_num(f.best.score.scale),
                        u8::from(f.at_edge).to_string(),
                        f.runner_up
                            .as_ref()
                            .map(|r| r.model.spec())
                            .unwrap_or_default(),
                        f.runner_up
                            .as_ref()
                            .map(|r| csv_num(r.score.error))
                            .unwrap_or_default(),
                        String::new(),
                    ],
                    Err(why) => vec![
                        c.scan.name.clone(),
                        m.model.to_string(),
                        measure.name().to_string(),
                        String::new(),
                        String::new(),
                        String::new(),
                        String::new(),
                        String::new(),
                        String::new(),
                        why.clone(),
                    ],
                };
                rows.push(row);
            }
        }
    }
    csv_table(&FITS_HEADER, rows).map_err(io(path))
}

fn spectral_csv(report: &Report, path: &Path) -> Result<String, RenderError> {
    let mut rows = Vec::new();
    for c in &report.captures {
        for m in &c.models {
            for (e, by) in [
                (&m.spectral_relative, Measure::Relative),
                (&m.spectral_absolute, Measure::Absolute),
            ] {
                let (Some(e), Some(f)) = (e, m.fit(by)) else {
                    continue;
                };
                for b in &e.bands {
                    rows.push(vec![
                        c.scan.name.clone(),
                        m.model.to_string(),
                        by.name().to_string(),
                        f.best.model.spec(),
                        format!("{}", b.nm),
                        csv_num(b.error),
                        csv_num(b.rmse_mw),
                    ]);
                }
            }
        }
    }
    csv_table(&SPECTRAL_HEADER, rows).map_err(io(path))
}

fn spectral_json(e: &Option<skylum::spectral_error::SpectralErrors>) -> serde_json::Value {
    e.as_ref()
        .map_or(serde_json::Value::Null, crate::json::spectral_errors_json)
}

/// How the numbers were made, in words (the captions and the JSON's `method`).
fn method(report: &Report) -> Vec<(String, String)> {
    let mut v = vec![
        (
            "error".to_string(),
            "E = sqrt(sum w ln^2(L / (k M)) / sum w) over the usable samples, w the sample's \
             nearest-sample (spherical Voronoi) solid angle, L measured, M the model: relative \
             with the scale k free (least squares in ln L: the angular shape), zenith-normalised \
             with each sky divided by its own zenith luminance and k = 1, absolute with k = 1 \
             (for cie and perez, whose level Lz or Dv is a parameter, the level is fitted). Each \
             error is its own fit, as `skylum fit --model NAME --error ...` makes it."
                .to_string(),
        ),
        (
            "ranking".to_string(),
            format!(
                "models ranked per capture by the {} error; rank 1 is the best",
                report.options.rank_by.name()
            ),
        ),
    ];
    let spaces: Vec<String> = report
        .options
        .models
        .iter()
        .filter_map(|m| {
            skylum::models::Model::fit_base(m)
                .ok()
                .and_then(|b| b.info().fit.map(|f| format!("{m}: {}", f.describe())))
        })
        .collect();
    v.push(("free parameters".into(), spaces.join("; ")));
    if let Some(nms) = &report.options.spectral {
        v.push((
            "spectra".into(),
            format!(
                "at {} wavelengths {}..{} nm, every usable sample's measured spectrum read in full \
                 and interpolated linearly: the relative log-RMS over all bands (one scale k for \
                 every band and direction) of each model's relative fit, and Bruneton's (2017) \
                 spectral RMSE (the RMS of the absolute radiance difference over every direction \
                 and wavelength, mW m^-2 sr^-1 nm^-1, no scale) of its absolute fit; the spectra \
                 plots show the absolute fits",
                nms.len(),
                nms[0],
                nms[nms.len() - 1]
            ),
        ));
    }
    v
}

fn report_json(report: &Report) -> serde_json::Value {
    let captures: Vec<serde_json::Value> = report
        .captures
        .iter()
        .map(|c| {
            let models: Vec<serde_json::Value> = c
                .models
                .iter()
                .map(|m| {
                    let fits: serde_json::Map<String, serde_json::Value> = m
                        .fits
                        .iter()
                        .map(|(measure, f)| {
                            let v = match f {
                                Ok(f) => crate::json::fit_json(f),
                                Err(why) => serde_json::json!({ "none": why }),
                            };
                            (measure.name().to_string(), v)
                        })
                        .collect();
                    serde_json::json!({
                        "model": m.model,
                        "rank": m.rank,
                        "fits": fits,
                        "spectral_relative": spectral_json(&m.spectral_relative),
                        "spectral_absolute": spectral_json(&m.spectral_absolute),
                        "spectral_note": m.spectral_note,
                    })
                })
                .collect();
            serde_json::json!({
                "capture": c.scan.name,
                "sun_zenith_deg": deg(c.target.sun.zenith()),
                "sun_azimuth_deg": deg(c.target.sun.azimuth()),
                "samples_used": c.target.directions.len(),
                "samples_left_out": c.target.excluded,
                "known_defects_left_out": c.known_defects,
                "notes": c.scan.notes,
                "best": c.best().map(|m| m.model),
                "models": models,
            })
        })
        .collect();
    let medians: Vec<serde_json::Value> = medians(report)
        .into_iter()
        .map(|(m, n, w, v)| {
            serde_json::json!({
                "model": m, "captures": n, "best_for": w,
                "relative": v[0], "zenith": v[1], "absolute": v[2],
                "spectral_relative": v[3], "rmse_mw": v[4],
            })
        })
        .collect();
    let method: serde_json::Map<String, serde_json::Value> = method(report)
        .into_iter()
        .map(|(k, v)| (k, v.into()))
        .collect();
    serde_json::json!({
        "skylum": env!("CARGO_PKG_VERSION"),
        "models": report.options.models,
        "rank_by": report.options.rank_by.name(),
        "wavelengths_nm": report.options.spectral,
        "method": method,
        "medians": medians,
        "captures": captures,
    })
}

fn file_name(p: &Path) -> String {
    p.file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default()
}

/// The `<img>` of every picture of `kind`, its alt text `alt` and its label.
fn images(h: &mut String, pics: &[(&'static str, String, PathBuf)], kind: &str, alt: &str) {
    for (k, label, p) in pics {
        if *k == kind {
            let label = html_escape(label);
            let _ = write!(
                h,
                "<img src=\"{}\" alt=\"{}{label}\" title=\"{label}\">",
                html_escape(&file_name(p)),
                html_escape(alt)
            );
        }
    }
}

fn index_html(
    report: &Report,
    pictures: &[Vec<(&'static str, String, PathBuf)>],
    span: f64,
) -> String {
    let mut h = String::from(
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\
         <title>skylum report: which model fits these skies?</title>\
         <style>body{font-family:sans-serif;max-width:1200px;margin:2em auto;padding:0 1em;color:#222}\
         table{border-collapse:collapse;margin:.5em 0;font-size:90%}td,th{border:1px solid #bbb;padding:2px 6px;text-align:right}\
         td.l,th.l{text-align:left}tr.best td{font-weight:bold;background:#eef6ee}section{border-top:1px solid #ccc;margin-top:2em}\
         img{max-width:100%;height:auto}.pics img{width:260px}.cuts img{width:49%}.note{color:#555;font-size:90%}\
         .spec{font-family:monospace;font-size:85%}</style></head><body>\n\
         <h1>Which model fits these skies?</h1>\n",
    );
    let _ = writeln!(
        h,
        "<p>skylum {} report: {} capture{}, models {}. Files: <a href=\"summary.csv\">summary.csv</a>, \
         <a href=\"medians.csv\">medians.csv</a>, <a href=\"fits.csv\">fits.csv</a>, \
         <a href=\"spectral.csv\">spectral.csv</a>, <a href=\"report.json\">report.json</a>, \
         <a href=\"medians.md\">medians.md</a>.</p>",
        env!("CARGO_PKG_VERSION"),
        report.captures.len(),
        if report.captures.len() == 1 { "" } else { "s" },
        html_escape(&report.options.models.join(", "))
    );
    h.push_str("<h2>How the numbers were made</h2>\n<ul>\n");
    for (k, v) in method(report) {
        let _ = writeln!(
            h,
            "<li><b>{}</b>: {}</li>",
            html_escape(&k),
            html_escape(&v)
        );
    }
    h.push_str(
        "</ul>\n<h2>Medians over the captures</h2>\n<table><tr><th class=\"l\">model</th>\
        <th>relative</th><th>zenith-normalised</th><th>absolute</th><th>spectral (relative)</th>\
        <th>RMSE mW m<sup>-2</sup> sr<sup>-1</sup> nm<sup>-1</sup></th><th>best for</th></tr>\n",
    );
    for (m, n, w, v) in medians(report) {
        let _ = writeln!(
            h,
            "<tr><td class=\"l\">{m}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{w} of {n}</td></tr>",
            num(v[0]),
            num(v[1]),
            num(v[2]),
            num(v[3]),
            if v[4].is_finite() { format!("{:.1}", v[4]) } else { String::new() }
        );
    }
    h.push_str(
        "</table>\n<h2>Every model and every capture</h2>\n<p class=\"note\">The best model \
        of each capture (rank 1) is in bold. The spec is the relative fit's; each error is that of \
        its own fit (fits.csv has every fit's spec, scale and runner-up). An empty cell: not \
        fitted or not compared (the note says why).</p>\n<table><tr><th class=\"l\">capture</th>\
        <th>sun zenith</th><th>rank</th><th class=\"l\">model</th><th class=\"l\">relative fit</th>\
        <th>relative</th><th>zenith-normalised</th><th>absolute</th><th>spectral (relative)</th>\
        <th>RMSE</th><th class=\"l\">note</th></tr>\n",
    );
    for c in &report.captures {
        for m in &c.models {
            let spec = m
                .fit(Measure::Relative)
                .map(|f| f.best.model.spec())
                .unwrap_or_default();
            let notes: Vec<String> = m
                .fits
                .iter()
                .filter_map(|(k, f)| f.as_ref().err().map(|e| format!("{}: {e}", k.name())))
                .chain(
                    m.spectral_note
                        .iter()
                        .filter(|_| report.options.spectral.is_some())
                        .cloned(),
                )
                .collect();
            let rmse = spectral_rmse(m);
            let _ = writeln!(
                h,
                "<tr{}><td class=\"l\">{}</td><td>{:.2}</td><td>{}</td><td class=\"l\">{}</td>\
                 <td class=\"l spec\">{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td>\
                 <td class=\"l note\">{}</td></tr>",
                if m.rank == Some(1) { " class=\"best\"" } else { "" },
                html_escape(&c.scan.name),
                deg(c.target.sun.zenith()),
                m.rank.map(|r| r.to_string()).unwrap_or_default(),
                m.model,
                html_escape(&spec),
                num(m.error(Measure::Relative)),
                num(m.error(Measure::Zenith)),
                num(m.error(Measure::Absolute)),
                num(spectral_relative_error(m)),
                if rmse.is_finite() { format!("{rmse:.1}") } else { String::new() },
                html_escape(&notes.join("; "))
            );
        }
    }
    h.push_str("</table>\n");
    for (c, pics) in report.captures.iter().zip(pictures) {
        let t = &c.target;
        let _ = writeln!(
            h,
            "<section id=\"{}\"><h2>{}</h2><p>Sun zenith {:.2} deg, azimuth {:.2} deg; {} samples \
             used, {} left out ({} as known defects of the data). {}</p>",
            html_escape(&slug(&c.scan.name)),
            html_escape(&c.scan.name),
            deg(t.sun.zenith()),
            deg(t.sun.azimuth()),
            t.directions.len(),
            t.excluded,
            c.known_defects,
            html_escape(&c.scan.notes.join(" "))
        );
        let _ = writeln!(
            h,
            "<h3>Residuals of the relative fits</h3><p class=\"note\">measured / (k model) at each \
             sample, stereographic projection, sun on the right, one diverging scale for every map \
             of the report (10<sup>-{span}</sup>..10<sup>{span}</sup>); samples left out are \
             drawn hollow.</p><div class=\"pics\">"
        );
        images(&mut h, pics, "residual", "residuals of ");
        h.push_str(
            "</div>\n<h3>Cuts</h3><p class=\"note\">Each model's relative fit (k M, \
            luminance) along the solar vertical and along the almucantar of the sample ring \
            nearest the sun's elevation, with the measured samples on them (dashed, black).</p>\
            <div class=\"cuts\">",
        );
        images(&mut h, pics, "cut", "");
        h.push_str("</div>\n");
        if pics.iter().any(|(k, _, _)| *k == "spectrum") {
            h.push_str(
                "<h3>Spectra</h3><p class=\"note\">The measured spectral radiance (dashed, \
                black) and each spectral model's absolute fit (k = 1) in three directions: the \
                zenith, 90 deg from the sun, and near the horizon away from the sun.</p>\
                <div class=\"cuts\">",
            );
            images(&mut h, pics, "spectrum", "spectra: ");
            h.push_str("</div>\n");
        }
        h.push_str("</section>\n");
    }
    h.push_str("</body></html>\n");
    h
}

/// Writes the report into `out` (which must exist): all files at once, `index.html` last; a run
/// that fails or is killed leaves the previous report whole ([`crate::stage::Stage`]).
/// `progress(done, total, what)` is called per capture drawn. Returns the files written.
pub fn write(
    out: &Path,
    report: &Report,
    progress: &(dyn Fn(usize, usize, &str) + Sync),
) -> Result<Vec<PathBuf>, RenderError> {
    let stage = Stage::new(out, STAGE_PREFIX)?;
    let dir = stage.dir.clone();
    // Every relative fit's residuals, once: the one scale of all the maps spans them all.
    let residuals: Vec<Vec<Option<Vec<Dot>>>> = report
        .captures
        .iter()
        .map(|c| c.models.iter().map(|m| relative_residuals(c, m)).collect())
        .collect();
    let span = span_for(
        residuals
            .iter()
            .flatten()
            .flatten()
            .map(|d| max_abs_log10(d))
            .fold(0.0, f64::max),
    );
    let total = report.captures.len();
    let done = std::sync::atomic::AtomicUsize::new(0);
    use rayon::prelude::*;
    let pictures: Vec<Vec<(&'static str, String, PathBuf)>> = report
        .captures
        .par_iter()
        .zip(&residuals)
        .map(|(c, r)| {
            let p = capture_pictures(&dir, report, c, r, span);
            let d = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
            progress(d, total, &c.scan.name);
            p
        })
        .collect::<Result<_, _>>()?;
    let mut files: Vec<PathBuf> = pictures
        .iter()
        .flat_map(|p| p.iter().map(|(_, _, f)| f.clone()))
        .collect();
    for (name, text) in [
        (
            "summary.csv",
            summary_csv(report, &dir.join("summary.csv"))?,
        ),
        (
            "medians.csv",
            medians_csv(report, &dir.join("medians.csv"))?,
        ),
        ("fits.csv", fits_csv(report, &dir.join("fits.csv"))?),
        (
            "spectral.csv",
            spectral_csv(report, &dir.join("spectral.csv"))?,
        ),
        ("medians.md", medians_markdown(report)),
    ] {
        let p = dir.join(name);
        save_text(&p, &text)?;
        files.push(p);
    }
    let json = serde_json::to_string_pretty(&report_json(report)).map_err(|e| render(e, out))?;
    let p = dir.join("report.json");
    save_bytes(&p, format!("{json}\n").as_bytes())?;
    files.push(p);
    let p = dir.join("index.html");
    save_text(&p, &index_html(report, &pictures, span))?;
    files.push(p);
    stage.commit(&files)?;
    Ok(files
        .iter()
        .map(|f| out.join(f.file_name().unwrap_or_default()))
        .collect())
}
