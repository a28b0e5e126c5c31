//! Every figure of the review (Zotti, Wilkie & Purgathofer 2007), regenerated: Figs. 1, 3, 4, 5,
//! 6, 7 and the table of section 6, each as PNG (and SVG for line plots) with a CSV of the numbers
//! behind it, and an `index.html` that shows them with captions saying how they were made.
//!
//! Every choice the review leaves open is a field of [`FigureOptions`], and its value is printed
//! in the caption of each figure that uses it.

use crate::canvas::{save_text, Canvas, RenderError};
use crate::plot::{LinePlot, Series};
use crate::scale::DecadeScale;
use crate::sheet::{Cell, Sheet};
use crate::skymap::{self, MapCounts, Quantity};
use plotters::prelude::*;
use skylum::angles::{SkyDirection, Sun};
use skylum::diagnostics::DiagnosticLog;
use skylum::grid::{GridField, PixelGrid};
use skylum::integrate::Quadrature;
use skylum::models::cie::{Cie, CieType, ZenithSource};
use skylum::models::preetham::{CoefficientSet, Preetham};
use skylum::models::{Model, Sky};
use skylum::perez::PerezForm;
use skylum::projection::{Orientation, Projection};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// The choices behind the figures; each is printed in the captions.
#[derive(Debug, Clone, PartialEq)]
pub struct FigureOptions {
    /// Sun zenith angles of the sheet columns (Figs. 4-7), degrees.
    pub sun_zeniths_deg: Vec<f64>,
    /// Turbidities of the rows of Figs. 6 and 7 (the review: 1.6 to 10).
    pub turbidities: Vec<f64>,
    /// Diameter of each circle, pixels.
    pub circle_px: usize,
    /// Projection of the circles (the review: stereographic).
    pub projection: Projection,
    /// Turbidity of Fig. 3 (the review: 1.8).
    pub cut_turbidity: f64,
    /// Sun zenith of Fig. 3, degrees (the review: "a low sun"; its measured sky Fig. 2(c) is at 72).
    pub cut_sun_zenith_deg: f64,
    /// The band of CIE absolute luminance (Figs. 3 and 5, the table): Kittler & Darula eq. 12 with
    /// `Dv/Ev` from `.0` (minimum) to `.1` (maximum). The review takes "maximum and minimum
    /// recommended values" from Kittler & Darula 2006, whose table is not available to skylum; the
    /// band is therefore a stated choice.
    pub cie_dv_ev: (f64, f64),
    /// Sun zenith angles of the section-6 table, degrees (the review: 15 < theta_s < 70).
    pub table_sun_zeniths_deg: Vec<f64>,
    /// Measured scans: with any, Fig. 2 is drawn and Fig. 3 gets the measured line of the scan
    /// nearest its sun zenith ([`crate::measured_maps`]).
    pub measured: Vec<skylum::measured::MeasuredSky>,
    /// Turbidity of Preetham and Hosek-Wilkie in the model sheets (the review: CIE type 12 is best
    /// approximated by Preetham with T = 2.3..2.5).
    pub models_turbidity: f64,
    /// Ground albedo of Hosek-Wilkie in the model sheets.
    pub hosek_albedo: f64,
}

impl Default for FigureOptions {
    fn default() -> Self {
        Self {
            sun_zeniths_deg: vec![15.0, 30.0, 45.0, 60.0, 75.0, 85.0],
            turbidities: vec![1.6, 1.8, 2.0, 2.4, 3.0, 4.0, 6.0, 10.0],
            circle_px: 110,
            projection: Projection::Stereographic,
            cut_turbidity: 1.8,
            cut_sun_zenith_deg: 72.0,
            cie_dv_ev: (0.05, 0.40),
            table_sun_zeniths_deg: (3..=14).map(|k| 5.0 * k as f64).collect(),
            measured: Vec::new(),
            models_turbidity: 2.4,
            hosek_albedo: 0.1,
        }
    }
}

/// One figure as written: its files and its caption.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    /// Short id, e.g. `fig4`.
    pub id: String,
    /// Title.
    pub title: String,
    /// The picture shown in index.html (PNG).
    pub image: PathBuf,
    /// Further files: SVG, CSV.
    pub files: Vec<PathBuf>,
    /// What the figure shows and how it was made.
    pub caption: String,
    /// The size of the PNG, pixels.
    pub size: (usize, usize),
    /// Findings of the models while making the figure.
    pub diagnostics: Vec<String>,
    /// A table of numbers shown under the caption (HTML, written by skylum).
    pub table_html: Option<String>,
}

/// Renders every figure into `out` (which must exist) and writes `index.html`. `progress` is
/// called with (done, total, what) as the work proceeds.
pub fn render_all(
    out: &Path,
    opts: &FigureOptions,
    progress: &(dyn Fn(usize, usize, &str) + Sync),
) -> Result<Vec<Figure>, RenderError> {
    let n_sun = opts.sun_zeniths_deg.len();
    let total = 1
        + usize::from(!opts.measured.is_empty())
        + 1
        + 16 * n_sun
        + 15 * n_sun
        + 2 * 2 * opts.turbidities.len() * n_sun
        + 1
        + 7 * n_sun;
    let done = std::sync::atomic::AtomicUsize::new(0);
    let tick = |what: &str, n: usize| {
        let d = done.fetch_add(n, std::sync::atomic::Ordering::Relaxed) + n;
        progress(d.min(total), total, what);
    };
    let mut figs = Vec::new();
    figs.push(fig1(out)?);
    tick("Fig. 1", 1);
    if !opts.measured.is_empty() {
        figs.push(crate::measured_maps::fig2(
            out,
            &opts.measured,
            opts.projection,
            opts.circle_px,
        )?);
        tick("Fig. 2", 1);
    }
    figs.push(fig3(out, opts)?);
    tick("Fig. 3", 1);
    figs.push(fig4(out, opts, &|| tick("Fig. 4", 1))?);
    figs.push(fig5(out, opts, &|| tick("Fig. 5", 1))?);
    figs.push(fig67(out, opts, false, &|| tick("Fig. 6", 1))?);
    figs.push(fig67(out, opts, true, &|| tick("Fig. 7", 1))?);
    figs.push(table6(out, opts)?);
    tick("table", 1);
    figs.push(models_sheet(out, opts, false, &|| tick("models", 1))?);
    figs.push(models_sheet(out, opts, true, &|| tick("models", 1))?);
    write_index(out, opts, &figs)?;
    Ok(figs)
}

fn sun(z: f64) -> Sun {
    Sun::from_degrees(z, 0.0).expect("figure sun angles lie in 0..=90")
}

fn preetham(t: f64, form: PerezForm) -> Preetham {
    Preetham::new(t, CoefficientSet::Paper, form).expect("figure turbidities are >= 1")
}

fn cie(t: u8, z: ZenithSource) -> Cie {
    Cie::new(t, z, skylum::models::cie::solar_constant::CIE85_KLX)
        .expect("figure CIE parameters are valid")
}

fn grid(opts: &FigureOptions) -> PixelGrid {
    PixelGrid::sky_map(opts.projection, Orientation::sun_right(0.0), opts.circle_px)
}

fn fmt_list(v: &[f64]) -> String {
    v.iter()
        .map(|x| x.to_string())
        .collect::<Vec<_>>()
        .join(", ")
}

/// Signed angle along the solar vertical: negative towards the antisolar horizon.
fn vertical_direction(s_deg: f64) -> SkyDirection {
    let (z, a) = if s_deg < 0.0 {
        (-s_deg, 180.0)
    } else {
        (s_deg, 0.0)
    };
    SkyDirection::from_degrees(z, a).expect("cut directions lie on the hemisphere")
}

/// A coarse direction grid for the CSV behind a sheet: zenith 0..90 step 5, azimuth from the sun
/// 0..180 step 10 (the skies are symmetric about the solar meridian).
fn csv_directions() -> Vec<SkyDirection> {
    let mut v = Vec::new();
    for i in 0..=18 {
        for k in 0..=18 {
            v.push(SkyDirection::from_degrees(5.0 * i as f64, 10.0 * k as f64).expect("grid"));
        }
    }
    v
}

fn opt(v: Option<f64>) -> String {
    v.map(|v| v.to_string()).unwrap_or_default()
}

fn collect_diagnostics(logs: &[&DiagnosticLog]) -> Vec<String> {
    let mut all = DiagnosticLog::new();
    for l in logs {
        all.merge((*l).clone());
    }
    let mut lines = all.lines();
    lines.sort();
    lines.dedup();
    lines
}

// ---------------------------------------------------------------------------------------------
// Fig. 1: Preetham zenith luminance over sun zenith and turbidity.

fn fig1(out: &Path) -> Result<Figure, RenderError> {
    let png = out.join("fig1-preetham-zenith-luminance.png");
    let csv = out.join("fig1-preetham-zenith-luminance.csv");
    let (nx, ny) = (181usize, 191usize); // sun zenith 0..90 step 0.5; T 1..20 step 0.1
    let yz = |t: f64, sz: f64| preetham(t, PerezForm::Original).zenith_luminance(sz.to_radians());
    let mut table = String::from("sun_zenith_deg,T,zenith_luminance_cd_m2\n");
    let mut values = Vec::with_capacity(nx * ny);
    for j in 0..ny {
        let t = 1.0 + 0.1 * j as f64;
        for i in 0..nx {
            let sz = 0.5 * i as f64;
            let v = yz(t, sz);
            values.push(v);
            let _ = writeln!(table, "{sz},{t:.1},{v}");
        }
    }
    let negative = values.iter().filter(|v| **v < 0.0).count();
    let scale = DecadeScale::fitting(values.iter().copied(), (2, 5));
    // The zero contour: sign changes along both axes, refined by bisection.
    let mut contour = Vec::new();
    let bisect = |f: &dyn Fn(f64) -> f64, mut a: f64, mut b: f64| {
        for _ in 0..60 {
            let m = 0.5 * (a + b);
            if (f(a) < 0.0) == (f(m) < 0.0) {
                a = m;
            } else {
                b = m;
            }
        }
        0.5 * (a + b)
    };
    for k in 0..=1900 {
        let t = 1.0 + 0.01 * k as f64;
        let f = |sz: f64| yz(t, sz);
        for i in 0..900 {
            let (a, b) = (0.1 * i as f64, 0.1 * (i + 1) as f64);
            if (f(a) < 0.0) != (f(b) < 0.0) {
                contour.push((bisect(&f, a, b), t));
            }
        }
    }
    for i in 0..=900 {
        let sz = 0.1 * i as f64;
        let f = |t: f64| yz(t, sz);
        for k in 0..190 {
            let (a, b) = (1.0 + 0.1 * k as f64, 1.0 + 0.1 * (k + 1) as f64);
            if (f(a) < 0.0) != (f(b) < 0.0) {
                contour.push((sz, bisect(&f, a, b)));
            }
        }
    }
    let (w, h) = (820usize, 560usize);
    let mut rgb = vec![255u8; w * h * 3];
    {
        crate::canvas::ensure_font();
        let root =
            crate::text::TextBackend(BitMapBackend::with_buffer(&mut rgb, (w as u32, h as u32)))
                .into_drawing_area();
        let (left, _) = root.split_horizontally(w as u32 - 150);
        let mut chart = ChartBuilder::on(&left)
            .caption(
                "Fig. 1: Preetham zenith luminance Yz (eq. 1), negative in red",
                (crate::canvas::FONT, 17),
            )
            .margin(12)
            .x_label_area_size(42)
            .y_label_area_size(50)
            .build_cartesian_2d(0.0..90.0f64, 1.0..20.0f64)
            .map_err(|e| RenderError::at(&png, e))?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc("sun zenith angle theta_s [deg]")
            .y_desc("turbidity T")
            .label_style((crate::canvas::FONT, 13))
            .axis_desc_style((crate::canvas::FONT, 14))
            .draw()
            .map_err(|e| RenderError::at(&png, e))?;
        let cells = (0..ny)
            .flat_map(|j| (0..nx).map(move |i| (i, j)))
            .map(|(i, j)| {
                let v = values[j * nx + i];
                let c = scale.rgb(v);
                let (x0, y0) = (0.5 * i as f64 - 0.25, 1.0 + 0.1 * j as f64 - 0.05);
                Rectangle::new(
                    [
                        (x0.max(0.0), y0.max(1.0)),
                        ((x0 + 0.5).min(90.0), (y0 + 0.1).min(20.0)),
                    ],
                    RGBColor(c[0], c[1], c[2]).filled(),
                )
            });
        chart
            .draw_series(cells)
            .map_err(|e| RenderError::at(&png, e))?;
        chart
            .draw_series(
                contour
                    .iter()
                    .map(|&(x, y)| Circle::new((x, y), 1, BLACK.filled())),
            )
            .map_err(|e| RenderError::at(&png, e))?;
        root.present().map_err(|e| RenderError::at(&png, e))?;
    }
    let mut canvas = Canvas {
        width: w,
        height: h,
        rgb,
    };
    skymap::colour_bar(
        &mut canvas,
        w as i64 - 130,
        60,
        22,
        380,
        &scale,
        Quantity::Luminance,
    );
    canvas.save_png(&png)?;
    save_text(&csv, &table)?;
    Ok(Figure {
        id: "fig1".into(),
        title: "Fig. 1: Preetham zenith luminance".into(),
        image: png,
        files: vec![csv],
        caption: format!(
            "Zenith luminance Yz of Preetham et al. (1999), eqs. (1)-(2) of the review, in cd/m^2 \
             (paper coefficients), over sun zenith 0..90 deg (step 0.5) and turbidity 1..20 \
             (step 0.1). Logarithmic decade scale; negative values in red ({negative} of {} grid \
             cells); the black line is the zero contour Yz = 0 (sign changes refined by bisection). \
             The model was fitted for T = 2..6 only.",
            nx * ny
        ),
        size: (w, h),
        diagnostics: vec![],
        table_html: None,
    })
}

// ---------------------------------------------------------------------------------------------
// Fig. 3: a cut through the solar vertical.

fn fig3(out: &Path, opts: &FigureOptions) -> Result<Figure, RenderError> {
    let stem = "fig3-solar-vertical-cut";
    let (png, svg, csv) = (
        out.join(format!("{stem}.png")),
        out.join(format!("{stem}.svg")),
        out.join(format!("{stem}.csv")),
    );
    let sz = opts.cut_sun_zenith_deg;
    let t = opts.cut_turbidity;
    let s = sun(sz);
    let pr = preetham(t, PerezForm::Original).at(s);
    let (lo, hi) = opts.cie_dv_ev;
    let cmax = cie(12, ZenithSource::DiffuseRatio(hi)).at(s);
    let cmin = cie(12, ZenithSource::DiffuseRatio(lo)).at(s);
    let mut table = String::from(
        "angle_deg,zenith_deg,azimuth_from_sun_deg,preetham_cd_m2,cie12_max_cd_m2,cie12_min_cd_m2,ratio_to_max,ratio_to_min\n",
    );
    let mut lines: [Vec<(f64, f64)>; 5] = Default::default();
    let mut log = DiagnosticLog::new();
    log.extend(pr.diagnostics());
    for k in 0..=360 {
        let a = -90.0 + 0.5 * k as f64;
        let d = vertical_direction(a);
        let p = pr.sample(&d).luminance.unwrap_or(f64::NAN);
        let mx = cmax.sample(&d).luminance.unwrap_or(f64::NAN);
        let mn = cmin.sample(&d).luminance.unwrap_or(f64::NAN);
        log.extend(skylum::diagnostics::check_sample(
            "preetham",
            &d,
            &pr.sample(&d),
        ));
        let _ = writeln!(
            table,
            "{a},{},{},{p},{mx},{mn},{},{}",
            a.abs(),
            if a < 0.0 { 180 } else { 0 },
            p / mx,
            p / mn
        );
        for (l, v) in lines
            .iter_mut()
            .zip([p, mx, mn, 10.0 * p / mx, 10.0 * p / mn])
        {
            l.push((a, v));
        }
    }
    let [lp, lmax, lmin, rmax, rmin] = lines;
    let plot = LinePlot {
        title: format!(
            "Fig. 3: solar vertical, Preetham T = {t} vs CIE type 12, sun zenith {sz} deg"
        ),
        x_label:
            "angle from the zenith along the solar vertical [deg] (negative: away from the sun)"
                .into(),
        y_label: "luminance [cd/m^2]; ratio x 10".into(),
        log_y: true,
        x_range: Some((-90.0, 90.0)),
        series: vec![
            Series {
                name: format!("Preetham T = {t}"),
                points: lp,
                colour: [0, 0, 0],
                dashed: false,
            },
            Series {
                name: format!("CIE 12 maximum (Dv/Ev = {hi})"),
                points: lmax,
                colour: [210, 30, 30],
                dashed: false,
            },
            Series {
                name: format!("CIE 12 minimum (Dv/Ev = {lo})"),
                points: lmin,
                colour: [30, 150, 30],
                dashed: false,
            },
            Series {
                name: "Preetham / CIE max x 10".into(),
                points: rmax,
                colour: [210, 30, 30],
                dashed: true,
            },
            Series {
                name: "Preetham / CIE min x 10".into(),
                points: rmin,
                colour: [30, 150, 30],
                dashed: true,
            },
        ],
    };
    let mut plot = plot;
    let mut measured_note = String::new();
    if let Some(scan) = crate::measured_maps::nearest_scan(&opts.measured, sz) {
        let pts = crate::measured_maps::measured_cut_points(scan);
        let msz = scan
            .sun
            .map(|s| s.zenith().to_degrees())
            .unwrap_or(f64::NAN);
        measured_note = format!(
            " Blue: the measured scan {} (sun zenith {msz:.2} deg), its {} samples within {} deg of \
             azimuth of the solar vertical.",
            scan.name,
            pts.len(),
            crate::measured_maps::CUT_TOLERANCE_DEG
        );
        plot.series.push(Series {
            name: format!("measured {} (sun zenith {msz:.1} deg)", scan.name),
            points: pts,
            colour: [30, 60, 220],
            dashed: false,
        });
    }
    let size = (900u32, 560u32);
    plot.save_png(&png, size)?;
    plot.save_svg(&svg, size)?;
    save_text(&csv, &table)?;
    Ok(Figure {
        id: "fig3".into(),
        title: "Fig. 3: a cut through the solar vertical".into(),
        image: png,
        files: vec![svg, csv],
        caption: format!(
            "Luminance along the solar vertical (sun on the right, at +{sz} deg) for a very clear \
             sky: Preetham T = {t} (black), and CIE type 12 with its zenith luminance from \
             Kittler & Darula eq. 12 at Dv/Ev = {hi} (red, maximum) and {lo} (green, minimum); \
             dashed: Preetham / CIE x 10. Options: --cut-turbidity {t}, --cut-sun-zenith {sz}, \
             --cie-dv-ev {lo}..{hi} (the review's band is Kittler & Darula 2006's recommended \
             values, whose table skylum does not have). Log scale; step 0.5 deg.{measured_note}"
        ),
        size: (size.0 as usize, size.1 as usize),
        diagnostics: collect_diagnostics(&[&log]),
        table_html: None,
    })
}

// ---------------------------------------------------------------------------------------------
// Sheets: Figs. 4-7.

struct SheetSpec {
    id: &'static str,
    stem: &'static str,
    title: String,
    caption: String,
    quantity: Quantity,
    row_labels: Vec<String>,
    /// Per row: (upper model, lower model), evaluated at each sun zenith.
    rows: Vec<(Model, Option<Model>)>,
}

fn render_sheet(
    out: &Path,
    opts: &FigureOptions,
    spec: SheetSpec,
    tick: &(dyn Fn() + Sync),
) -> Result<Figure, RenderError> {
    let png = out.join(format!("{}.png", spec.stem));
    let csv = out.join(format!("{}.csv", spec.stem));
    let g = grid(opts);
    let dirs = csv_directions();
    let mut table = String::from(
        "row,sun_zenith_deg,half,model,zenith_deg,azimuth_from_sun_deg,luminance_cd_m2,relative\n",
    );
    let mut logs = Vec::new();
    let mut cells = Vec::new();
    for (label, (upper, lower)) in spec.row_labels.iter().zip(&spec.rows) {
        let mut row = Vec::new();
        for &sz in &opts.sun_zeniths_deg {
            let mut fields: Vec<GridField> = Vec::new();
            for (half, m) in [("upper", Some(upper)), ("lower", lower.as_ref())] {
                let Some(m) = m else { continue };
                let sky: Sky = m.sky(sun(sz)).expect("figure skies are valid");
                for d in &dirs {
                    let s = sky.sample(d);
                    let _ = writeln!(
                        table,
                        "{label},{sz},{half},{},{},{},{},{}",
                        m.spec(),
                        d.zenith().to_degrees().round(),
                        d.azimuth().to_degrees().round(),
                        opt(s.luminance),
                        s.relative
                    );
                }
                fields.push(skymap::evaluate(&sky, g));
            }
            let lower_f = if fields.len() > 1 { fields.pop() } else { None };
            let upper_f = fields.pop().expect("upper field");
            logs.push(upper_f.diagnostics.clone());
            if let Some(l) = &lower_f {
                logs.push(l.diagnostics.clone());
            }
            row.push(Cell {
                upper: upper_f,
                lower: lower_f,
            });
            tick();
            if lower.is_some() {
                tick();
            }
        }
        cells.push(row);
    }
    let sheet = Sheet {
        title: spec.title.clone(),
        row_labels: spec.row_labels.clone(),
        column_labels: opts
            .sun_zeniths_deg
            .iter()
            .map(|z| format!("theta_s = {z}"))
            .collect(),
        cells,
        quantity: spec.quantity,
    };
    let scale = sheet.fitting_scale();
    let (canvas, counts): (Canvas, MapCounts) = sheet.draw(&scale);
    canvas.save_png(&png)?;
    save_text(&csv, &table)?;
    let log_refs: Vec<&DiagnosticLog> = logs.iter().collect();
    Ok(Figure {
        id: spec.id.into(),
        title: spec.title,
        image: png,
        files: vec![csv],
        caption: format!(
            "{} {} projection, sun on the right horizon, looking up; circles {} px; columns: sun \
             zenith {} deg; logarithmic decade scale {} from 10^{} to 10^{}; {}. The CSV holds \
             every circle's values at zenith 0..90 deg step 5 and azimuth from the sun 0..180 deg \
             step 10.",
            spec.caption,
            opts.projection.name(),
            opts.circle_px,
            fmt_list(&opts.sun_zeniths_deg),
            spec.quantity.unit(),
            scale.lo,
            scale.hi,
            counts.caption()
        ),
        size: (canvas.width, canvas.height),
        diagnostics: collect_diagnostics(&log_refs),
        table_html: None,
    })
}

fn cie_row_label(t: &CieType) -> String {
    format!("type {} ({})", t.number, t.group_label())
}

fn fig4(out: &Path, opts: &FigureOptions, tick: &(dyn Fn() + Sync)) -> Result<Figure, RenderError> {
    let types = &skylum::models::cie::CIE_TYPES;
    render_sheet(
        out,
        opts,
        SheetSpec {
            id: "fig4",
            stem: "fig4-cie-relative",
            title: "Fig. 4: the 16 CIE 2003 standard general skies, relative luminance".into(),
            caption: "Relative luminance (percent of the zenith) of the 16 CIE 2003 / ISO 15469 \
                      standard general skies, one row per type (16: Moon & Spencer)."
                .into(),
            quantity: Quantity::RelativePercent,
            row_labels: types.iter().map(cie_row_label).collect(),
            rows: types
                .iter()
                .map(|t| (Model::Cie(cie(t.number, ZenithSource::Relative)), None))
                .collect(),
        },
        tick,
    )
}

fn fig5(out: &Path, opts: &FigureOptions, tick: &(dyn Fn() + Sync)) -> Result<Figure, RenderError> {
    let types = &skylum::models::cie::CIE_TYPES[..15];
    let (lo, hi) = opts.cie_dv_ev;
    render_sheet(
        out,
        opts,
        SheetSpec {
            id: "fig5",
            stem: "fig5-cie-absolute",
            title: format!(
                "Fig. 5: CIE skies 1-15, absolute luminance (upper: Dv/Ev = {hi}, lower: {lo})"
            ),
            caption: format!(
                "Absolute luminance (cd/m^2) of CIE types 1-15; the zenith luminance is Kittler & \
                 Darula's eq. 12 with Dv/Ev = {hi} in each upper half (maximum) and {lo} in each \
                 lower half (minimum) (option --cie-dv-ev {lo}..{hi}; the review's maxima and \
                 minima are Kittler & Darula 2006's recommended values, whose table skylum does \
                 not have; several of the eq. 12 coefficients are themselves not sourced, see \
                 `skylum cie-types`)."
            ),
            quantity: Quantity::Luminance,
            row_labels: types.iter().map(cie_row_label).collect(),
            rows: types
                .iter()
                .map(|t| {
                    (
                        Model::Cie(cie(t.number, ZenithSource::DiffuseRatio(hi))),
                        Some(Model::Cie(cie(t.number, ZenithSource::DiffuseRatio(lo)))),
                    )
                })
                .collect(),
        },
        tick,
    )
}

fn fig67(
    out: &Path,
    opts: &FigureOptions,
    absolute: bool,
    tick: &(dyn Fn() + Sync),
) -> Result<Figure, RenderError> {
    let (id, stem, what, quantity) = if absolute {
        (
            "fig7",
            "fig7-preetham-absolute",
            "absolute luminance (cd/m^2)",
            Quantity::Luminance,
        )
    } else {
        (
            "fig6",
            "fig6-preetham-relative",
            "relative luminance (percent of the zenith)",
            Quantity::RelativePercent,
        )
    };
    render_sheet(
        out,
        opts,
        SheetSpec {
            id,
            stem,
            title: format!(
                "Fig. {}: Preetham, {what}; upper eq. (4), lower eq. (5)",
                if absolute { 7 } else { 6 }
            ),
            caption: format!(
                "Preetham et al. (1999) {what}, one row per turbidity T = {} (paper coefficients); \
                 each upper half uses the Perez function eq. (4) as published, each lower half the \
                 review's trial variant with the CIE form eq. (5).",
                fmt_list(&opts.turbidities)
            ),
            quantity,
            row_labels: opts
                .turbidities
                .iter()
                .map(|t| format!("T = {t}"))
                .collect(),
            rows: opts
                .turbidities
                .iter()
                .map(|&t| {
                    (
                        Model::Preetham(preetham(t, PerezForm::Original)),
                        Some(Model::Preetham(preetham(t, PerezForm::Cie2003))),
                    )
                })
                .collect(),
        },
        tick,
    )
}

// ---------------------------------------------------------------------------------------------
// Beyond the review: Preetham, Hosek-Wilkie and the CIE clear sky side by side.

fn models_sheet(
    out: &Path,
    opts: &FigureOptions,
    absolute: bool,
    tick: &(dyn Fn() + Sync),
) -> Result<Figure, RenderError> {
    let t = opts.models_turbidity;
    let al = opts.hosek_albedo;
    let (lo, hi) = opts.cie_dv_ev;
    let mut rows: Vec<(String, Model)> = vec![(
        format!("Preetham T = {t}"),
        Model::Preetham(preetham(t, PerezForm::Original)),
    )];
    let mut note = String::new();
    match Model::parse(&format!("hosek:T={t},albedo={al}")) {
        Ok(m) => rows.push((format!("Hosek-Wilkie T = {t}"), m)),
        Err(e) => note = format!(" Hosek-Wilkie is not shown: {e}."),
    }
    if absolute {
        rows.push((
            format!("CIE 12, Dv/Ev {hi}"),
            Model::Cie(cie(12, ZenithSource::DiffuseRatio(hi))),
        ));
        rows.push((
            format!("CIE 12, Dv/Ev {lo}"),
            Model::Cie(cie(12, ZenithSource::DiffuseRatio(lo))),
        ));
        rows.push((
            format!("CIE 13, Dv/Ev {hi}"),
            Model::Cie(cie(13, ZenithSource::DiffuseRatio(hi))),
        ));
    } else {
        rows.push((
            "CIE 12 (V-4)".into(),
            Model::Cie(cie(12, ZenithSource::Relative)),
        ));
        rows.push((
            "CIE 13 (V-5)".into(),
            Model::Cie(cie(13, ZenithSource::Relative)),
        ));
    }
    let (id, stem, quantity, what) = if absolute {
        (
            "models-absolute",
            "models-absolute",
            Quantity::Luminance,
            "absolute luminance (cd/m^2)",
        )
    } else {
        (
            "models-relative",
            "models-relative",
            Quantity::RelativePercent,
            "relative luminance (percent of the zenith)",
        )
    };
    render_sheet(
        out,
        opts,
        SheetSpec {
            id,
            stem,
            title: format!("Preetham, Hosek-Wilkie and the CIE clear skies, {what}"),
            caption: format!(
                "Beyond the review: the model that replaced Preetham's in rendering (Hosek & \
                 Wilkie 2012, built to answer the review's findings; RGB data of the hw-skymodel \
                 crate, luminance = 683 x Rec. 709 Y) next to Preetham at the same turbidity \
                 T = {t} (option --models-turbidity; Hosek albedo {al}, --hosek-albedo) and the \
                 CIE clear skies 12 and 13{}.{note}",
                if absolute {
                    format!(" with Kittler & Darula eq. 12 at Dv/Ev = {lo}..{hi}")
                } else {
                    String::new()
                }
            ),
            quantity,
            row_labels: rows.iter().map(|(l, _)| l.clone()).collect(),
            rows: rows.into_iter().map(|(_, m)| (m, None)).collect(),
        },
        tick,
    )
}

// ---------------------------------------------------------------------------------------------
// The table of section 6.

fn table6(out: &Path, opts: &FigureOptions) -> Result<Figure, RenderError> {
    let csv = out.join("table6-preetham-cie-ratio.csv");
    let png = out.join("table6-preetham-cie-ratio.png");
    let svg = out.join("table6-preetham-cie-ratio.svg");
    let (lo, hi) = opts.cie_dv_ev;
    let pairs = [(10.0, 6u8, "> 2"), (5.0, 7, ">~ 1"), (2.9, 10, "<~ 1.25")];
    let q = Quadrature {
        zenith_panels: 12,
        azimuth_steps: 180,
    };
    let mut table = String::from("T,cie_type,sun_zenith_deg,mean_ratio_to_cie_max,mean_ratio_to_cie_min,zenith_ratio_to_cie_max,zenith_ratio_to_cie_min\n");
    let mut series = Vec::new();
    let mut summary = Vec::new();
    let colours = [[200, 30, 30], [30, 110, 200], [30, 150, 30]];
    for ((t, ty, review), colour) in pairs.iter().zip(colours) {
        let (mut pmax, mut pmin) = (Vec::new(), Vec::new());
        let (mut all_max, mut all_min) = (Vec::new(), Vec::new());
        for &sz in &opts.table_sun_zeniths_deg {
            let s = sun(sz);
            let p = preetham(*t, PerezForm::Original).at(s);
            let cmax = cie(*ty, ZenithSource::DiffuseRatio(hi)).at(s);
            let cmin = cie(*ty, ZenithSource::DiffuseRatio(lo)).at(s);
            // Solid-angle weighted mean of Y_Pr / Y_CIE over the hemisphere:
            // int ratio d omega / 2 pi, with d omega = sin Z dZ d alpha; the quadrature weighs by
            // cos Z, so divide it out.
            let mean = |c: &skylum::models::cie::CieSky| {
                q.cos_weighted(0.0, |z, a| {
                    let d = SkyDirection::new(z, a).expect("node");
                    let r = p.sample(&d).luminance.unwrap_or(f64::NAN)
                        / c.sample(&d).luminance.unwrap_or(f64::NAN);
                    r / z.cos().max(1e-12)
                }) / std::f64::consts::TAU
            };
            let (mmax, mmin) = (mean(&cmax), mean(&cmin));
            let z = |c: &skylum::models::cie::CieSky| {
                p.zenith_luminance() / c.zenith_luminance().unwrap_or(f64::NAN)
            };
            let _ = writeln!(
                table,
                "{t},{ty},{sz},{mmax},{mmin},{},{}",
                z(&cmax),
                z(&cmin)
            );
            pmax.push((sz, mmax));
            pmin.push((sz, mmin));
            all_max.push(mmax);
            all_min.push(mmin);
        }
        let range = |v: &[f64]| {
            let (a, b) = v
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
                    (a.min(*x), b.max(*x))
                });
            format!("{a:.2}..{b:.2}")
        };
        summary.push(format!(
            "<tr><td>{t}</td><td>{ty}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
            html_escape(review),
            range(&all_max),
            range(&all_min)
        ));
        series.push(Series {
            name: format!("T = {t} / type {ty}, vs CIE max"),
            points: pmax,
            colour,
            dashed: false,
        });
        series.push(Series {
            name: format!("T = {t} / type {ty}, vs CIE min"),
            points: pmin,
            colour,
            dashed: true,
        });
    }
    let plot = LinePlot {
        title: "Section 6: Preetham / CIE luminance ratio, hemisphere mean".into(),
        x_label: "sun zenith angle [deg]".into(),
        y_label: "solid-angle weighted mean of Y_Pr / Y_CIE".into(),
        log_y: true,
        x_range: None,
        series,
    };
    plot.save_png(&png, (900, 520))?;
    plot.save_svg(&svg, (900, 520))?;
    save_text(&csv, &table)?;
    Ok(Figure {
        id: "table6".into(),
        title: "Table of section 6: Preetham / CIE luminance ratio".into(),
        image: png,
        files: vec![svg, csv],
        caption: format!(
            "The review's comparison of Preetham with CIE skies of similar shape: (T = 10, type 6), \
             (T = 5, type 7), (T = 2.9, type 10) over sun zenith {} deg. Statistic: for each sun \
             angle, the solid-angle weighted mean over the hemisphere of Y_Preetham / Y_CIE \
             (Gauss-Legendre x trapezoid quadrature, 96 x 180 nodes), against the CIE sky with \
             Kittler & Darula eq. 12 at Dv/Ev = {hi} (max) and {lo} (min).",
            fmt_list(&opts.table_sun_zeniths_deg),
        ),
        table_html: Some(format!(
            "<table><tr><th>T</th><th>CIE type</th><th>review</th><th>range of mean ratio vs \
             max</th><th>vs min</th></tr>{}</table>",
            summary.join("")
        )),
        size: (900, 520),
        diagnostics: vec![],
    })
}

// ---------------------------------------------------------------------------------------------
// index.html

fn html_escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

fn file_name(p: &Path) -> String {
    p.file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default()
}

fn write_index(out: &Path, opts: &FigureOptions, figs: &[Figure]) -> Result<(), RenderError> {
    let mut h = String::from(
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\
         <title>skylum: the figures of A Critical Review of the Preetham Skylight Model</title>\
         <style>body{font-family:sans-serif;max-width:1100px;margin:2em auto;padding:0 1em;color:#222}\
         figure{margin:2em 0;border-top:1px solid #ccc;padding-top:1em}img{max-width:100%}\
         figcaption{margin-top:.5em;line-height:1.4}table{border-collapse:collapse;margin:.5em 0}\
         td,th{border:1px solid #bbb;padding:2px 8px}.diag{color:#8a4b00;font-size:90%}</style>\
         </head><body>\n<h1>The figures of <i>A Critical Review of the Preetham Skylight Model</i></h1>\n",
    );
    let _ = writeln!(
        h,
        "<p>Regenerated by skylum {} (Zotti, Wilkie &amp; Purgathofer, WSCG 2007). Options: sun \
         zenith columns {} deg; turbidity rows {}; circles {} px in {} projection; Fig. 3 at T = {} \
         and sun zenith {} deg; CIE absolute band Kittler &amp; Darula eq. 12 with Dv/Ev = {}..{}.</p>",
        env!("CARGO_PKG_VERSION"),
        fmt_list(&opts.sun_zeniths_deg),
        fmt_list(&opts.turbidities),
        opts.circle_px,
        opts.projection.name(),
        opts.cut_turbidity,
        opts.cut_sun_zenith_deg,
        opts.cie_dv_ev.0,
        opts.cie_dv_ev.1
    );
    for f in figs {
        let _ = writeln!(
            h,
            "<figure id=\"{}\"><h2>{}</h2><img src=\"{}\" width=\"{}\" height=\"{}\" alt=\"{}\">\
             <figcaption>{} Files: {}.",
            f.id,
            html_escape(&f.title),
            file_name(&f.image),
            f.size.0,
            f.size.1,
            html_escape(&f.title),
            html_escape(&f.caption),
            f.files
                .iter()
                .map(|p| format!("<a href=\"{0}\">{0}</a>", file_name(p)))
                .collect::<Vec<_>>()
                .join(", ")
        );
        if let Some(t) = &f.table_html {
            h.push_str(t);
        }
        if !f.diagnostics.is_empty() {
            let _ = writeln!(h, "<div class=\"diag\">Model diagnostics:<ul>");
            for d in &f.diagnostics {
                let _ = writeln!(h, "<li>{}</li>", html_escape(d));
            }
            let _ = writeln!(h, "</ul></div>");
        }
        let _ = writeln!(h, "</figcaption></figure>");
    }
    h.push_str("</body></html>\n");
    save_text(&out.join("index.html"), &h)
}
