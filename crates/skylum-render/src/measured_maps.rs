//! Pictures of measured skies and of comparisons: ratio maps on a diverging scale, measured scans
//! as dots on the sky disc (optionally filled by their nearest-sample cells), residual maps, and
//! the solar-vertical cut of a model against a measurement.

use crate::canvas::RenderError;
use crate::canvas::{Align, Canvas};
use crate::figure_files::Figure;
use crate::plot::{LinePlot, Series};
use crate::scale::{DecadeScale, DivergingScale};
use crate::skymap::{self, Quantity, BACKGROUND, OUTLINE};
use skylum::angles::SkyDirection;
use skylum::grid::{GridField, PixelGrid};
use skylum::measured::index::DirectionIndex;
use skylum::measured::MeasuredSky;
use skylum::models::Sky;
use skylum::projection::{Orientation, Projection};
use std::path::Path;

/// One measured direction to draw.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dot {
    /// Zenith angle, radians.
    pub zenith: f64,
    /// Azimuth, radians clockwise from north.
    pub azimuth: f64,
    /// The value (luminance, or a ratio for residual maps).
    pub value: f64,
    /// Flagged bad: drawn hollow with a cross, left out of the nearest-sample fill.
    pub bad: bool,
}

/// The samples of a scan as dots (its luminance; bad samples marked), as `skylum map
/// --measured` draws them.
pub fn scan_dots(scan: &MeasuredSky) -> Vec<Dot> {
    scan.samples
        .iter()
        .map(|s| Dot {
            zenith: s.direction.zenith(),
            azimuth: s.direction.azimuth(),
            value: s.luminance,
            bad: s.bad.is_some(),
        })
        .collect()
}

/// The title of a scan's map: its name and sun (or that the sun is unknown).
pub fn scan_title(scan: &MeasuredSky) -> String {
    match scan.sun {
        Some(s) => format!(
            "{}  sun zenith {:.2} deg, azimuth {:.2} deg",
            scan.name,
            s.zenith().to_degrees(),
            s.azimuth().to_degrees()
        ),
        None => format!("{}  (sun unknown)", scan.name),
    }
}

/// The smallest of 0.05, 0.1, 0.2, 0.3, 0.5, 1, 2 decades that holds `max_abs_log10` (2 at most).
pub fn span_for(max_abs_log10: f64) -> f64 {
    [0.05, 0.1, 0.2, 0.3, 0.5, 1.0, 2.0]
        .into_iter()
        .find(|s| max_abs_log10 <= *s)
        .unwrap_or(2.0)
}

/// A vertical diverging colour bar, `10^span` at the top, 1 in the middle, `10^-span` at the
/// bottom, labelled at both ends, the middle and the quarter points.
pub fn diverging_bar(
    c: &mut Canvas,
    x: i64,
    y: i64,
    w: i64,
    h: i64,
    scale: &DivergingScale,
    label: &str,
) {
    for yy in 0..h {
        let t = 1.0 - 2.0 * (yy as f64 + 0.5) / h as f64; // +1 top, -1 bottom
        let col = scale.rgb(10f64.powf(t * scale.span));
        for xx in 0..w {
            c.set(x + xx, y + yy, col);
        }
    }
    c.stroke_rect(x - 1, y - 1, w + 2, h + 2, OUTLINE);
    for q in 0..=4 {
        let t = 1.0 - 0.5 * q as f64; // 1, 0.5, 0, -0.5, -1
        let yy = y + (q as i64 * h) / 4;
        for xx in 0..6 {
            c.set(x + w + xx, yy, [0, 0, 0]);
        }
        let v = 10f64.powf(t * scale.span);
        c.text(
            &format!("{}", round3(v)),
            x + w + 8,
            yy - 7,
            12.0,
            Align::Left,
            [0, 0, 0],
        );
    }
    c.text(label, x, y + h + 6, 12.0, Align::Left, [0, 0, 0]);
    c.fill_rect(x, y + h + 24, w, 10, [0, 0, 0]);
    c.text(
        "invalid",
        x + w + 8,
        y + h + 21,
        12.0,
        Align::Left,
        [0, 0, 0],
    );
}

fn round3(v: f64) -> f64 {
    let p = 3 - 1 - v.abs().log10().floor() as i32;
    let s = 10f64.powi(p);
    (v * s).round() / s
}

fn frame(grid: PixelGrid, title: &str) -> (Canvas, i64, i64) {
    let bar_w = 110;
    let title_h = if title.is_empty() { 8 } else { 30 };
    let mut c = Canvas::new(
        grid.width + bar_w + 16,
        grid.height + title_h + 8,
        BACKGROUND,
    );
    if !title.is_empty() {
        c.text(title, 8, 6, 16.0, Align::Left, [0, 0, 0]);
    }
    (c, 8, title_h as i64)
}

fn outline(c: &mut Canvas, grid: PixelGrid, x0: i64, y0: i64) {
    if grid.projection.is_disc() {
        let r = grid.width as f64 / 2.0;
        c.stroke_circle(x0 as f64 + r, y0 as f64 + r, r, OUTLINE);
    }
}

/// Per pixel the ratio `a / (k_b b)` of two fields on one grid (luminance, or relative
/// luminance when `relative`): `None` outside the sky, `NaN` where a value is missing; and the
/// diverging scale whose span fits them ([`span_for`]).
pub fn ratio_values(
    a: &GridField,
    b: &GridField,
    relative: bool,
    k_b: f64,
) -> (Vec<Option<f64>>, DivergingScale) {
    let g = a.grid;
    let q = |s: &skylum::sample::SkySample| {
        if relative {
            Some(s.relative)
        } else {
            s.luminance
        }
    };
    let mut ratios = Vec::with_capacity(g.width * g.height);
    let mut max_abs: f64 = 0.0;
    for (sa, sb) in a.samples.iter().zip(&b.samples) {
        let r = match (sa, sb) {
            (Some(sa), Some(sb)) => match (q(sa), q(sb)) {
                (Some(x), Some(y)) => Some(x / (k_b * y)),
                _ => Some(f64::NAN),
            },
            _ => None,
        };
        if let Some(r) = r {
            if r > 0.0 && r.is_finite() {
                max_abs = max_abs.max(r.log10().abs());
            }
        }
        ratios.push(r);
    }
    (
        ratios,
        DivergingScale {
            span: span_for(max_abs),
        },
    )
}

/// The ratio map alone, for a page that draws its own legend: exactly the grid's size, RGBA,
/// transparent outside the sky; the scale and the number of sky pixels without a ratio.
pub fn bare_ratio_map(
    a: &GridField,
    b: &GridField,
    relative: bool,
    k_b: f64,
) -> (Vec<u8>, DivergingScale, usize) {
    let g = a.grid;
    let (ratios, scale) = ratio_values(a, b, relative, k_b);
    let mut rgba = vec![0u8; g.width * g.height * 4];
    let mut invalid = 0;
    for (k, r) in ratios.iter().enumerate() {
        if let Some(r) = *r {
            if !(r > 0.0 && r.is_finite()) {
                invalid += 1;
            }
            let c = scale.rgb(r);
            rgba[4 * k..4 * k + 4].copy_from_slice(&[c[0], c[1], c[2], 255]);
        }
    }
    (rgba, scale, invalid)
}

/// The title of a ratio map, as `skylum compare --map` prints it: `a / b`, the scale `k` of
/// `b` when the quantity is [`skylum::compare::Quantity::Relative`], "(each / its zenith)" for
/// [`skylum::compare::Quantity::Zenith`], and the sun's zenith angle.
pub fn ratio_title(
    a: &str,
    b: &str,
    quantity: skylum::compare::Quantity,
    k: f64,
    sun_zenith: f64,
) -> String {
    use skylum::compare::Quantity as Q;
    format!(
        "{a} / {}{}  sun zenith {} deg",
        if quantity == Q::Relative {
            format!("({k:.4} x {b})")
        } else {
            b.to_string()
        },
        if quantity == Q::Zenith {
            " (each / its zenith)"
        } else {
            ""
        },
        (sun_zenith.to_degrees() * 1e9).round() / 1e9
    )
}

/// The ratio `k_a a / (k_b b)` of two fields on one grid (luminance, or relative luminance when
/// `relative`) on a diverging scale whose span fits the data ([`span_for`]), with its bar.
/// Returns the canvas, the scale, and the number of sky pixels without a ratio.
pub fn ratio_map(
    a: &GridField,
    b: &GridField,
    relative: bool,
    k_b: f64,
    title: &str,
) -> (Canvas, DivergingScale, usize) {
    let g = a.grid;
    let (ratios, scale) = ratio_values(a, b, relative, k_b);
    let (mut c, x0, y0) = frame(g, title);
    let mut invalid = 0;
    for j in 0..g.height {
        for i in 0..g.width {
            if let Some(r) = ratios[j * g.width + i] {
                if !(r > 0.0 && r.is_finite()) {
                    invalid += 1;
                }
                c.set(x0 + i as i64, y0 + j as i64, scale.rgb(r));
            }
        }
    }
    outline(&mut c, g, x0, y0);
    let bar_h = crate::skymap::colour_bar_height(g.height);
    diverging_bar(
        &mut c,
        x0 + g.width as i64 + 12,
        y0 + 10,
        22,
        bar_h,
        &scale,
        "ratio",
    );
    (c, scale, invalid)
}

fn fill_disc(c: &mut Canvas, cx: f64, cy: f64, r: f64, col: [u8; 3]) {
    let ri = r.ceil() as i64;
    for dy in -ri..=ri {
        for dx in -ri..=ri {
            if (dx * dx + dy * dy) as f64 <= r * r {
                c.set(cx.floor() as i64 + dx, cy.floor() as i64 + dy, col);
            }
        }
    }
}

fn draw_dots(
    c: &mut Canvas,
    grid: PixelGrid,
    x0: i64,
    y0: i64,
    dots: &[Dot],
    colour: &dyn Fn(f64) -> [u8; 3],
    sun: Option<(f64, f64)>,
) {
    let r = (grid.width as f64 / 70.0).clamp(3.0, 12.0);
    for d in dots {
        let Some((px, py)) = grid.pixel_of(d.zenith, d.azimuth) else {
            continue;
        };
        let (cx, cy) = (x0 as f64 + px, y0 as f64 + py);
        if d.bad {
            c.stroke_circle(cx, cy, r, [0, 0, 0]);
            for t in -(r as i64)..=(r as i64) {
                c.set(cx as i64 + t, cy as i64 + t, [0, 0, 0]);
                c.set(cx as i64 + t, cy as i64 - t, [0, 0, 0]);
            }
        } else {
            fill_disc(c, cx, cy, r, colour(d.value));
            c.stroke_circle(cx, cy, r + 0.5, [40, 40, 40]);
        }
    }
    if let Some((z, a)) = sun {
        if let Some((px, py)) = grid.pixel_of(z, a) {
            let (cx, cy) = (x0 as f64 + px, y0 as f64 + py);
            c.stroke_circle(cx, cy, r * 0.8, [255, 200, 0]);
            c.stroke_circle(cx, cy, r * 0.8 + 1.0, [0, 0, 0]);
        }
    }
}

/// The nearest usable dot of every sky pixel (for the filled map), through a k-d tree over the
/// dots' unit vectors ([`skylum::measured::index::DirectionIndex`]): about `log n` per pixel
/// instead of `n`.
fn nearest_fill(grid: PixelGrid, dots: &[Dot]) -> Vec<Option<usize>> {
    let usable: Vec<usize> = (0..dots.len()).filter(|&i| !dots[i].bad).collect();
    let index = DirectionIndex::new(
        usable
            .iter()
            .map(|&i| unit_vector(dots[i].zenith, dots[i].azimuth))
            .collect(),
    );
    let mut out = vec![None; grid.width * grid.height];
    for j in 0..grid.height {
        for i in 0..grid.width {
            let Some(d) = grid.direction(i, j) else {
                continue;
            };
            out[j * grid.width + i] = index.nearest(&d.unit_vector()).map(|k| usable[k]);
        }
    }
    out
}

/// The plain search of [`nearest_fill`] (every dot for every pixel), for the test that checks it.
#[cfg(test)]
fn nearest_fill_plain(grid: PixelGrid, dots: &[Dot]) -> Vec<Option<usize>> {
    let usable: Vec<usize> = (0..dots.len()).filter(|&i| !dots[i].bad).collect();
    let mut out = vec![None; grid.width * grid.height];
    for j in 0..grid.height {
        for i in 0..grid.width {
            let Some(d) = grid.direction(i, j) else {
                continue;
            };
            let v = d.unit_vector();
            out[j * grid.width + i] = usable.iter().copied().min_by(|&p, &q| {
                let dist = |k: usize| {
                    let u = unit_vector(dots[k].zenith, dots[k].azimuth);
                    (u[0] - v[0]).powi(2) + (u[1] - v[1]).powi(2) + (u[2] - v[2]).powi(2)
                };
                dist(p).total_cmp(&dist(q)).then(p.cmp(&q))
            });
        }
    }
    out
}

fn unit_vector(zenith: f64, azimuth: f64) -> [f64; 3] {
    let (sz, cz) = zenith.sin_cos();
    let (sa, ca) = azimuth.sin_cos();
    [sz * sa, sz * ca, cz]
}

/// A measured scan as dots on the sky disc in the decade scale of luminance (cd/m^2), with its
/// colour bar; `fill` paints every sky pixel with its nearest usable sample first (the
/// nearest-sample cells that weigh the samples in fits). `sun` is `(zenith, azimuth)`.
pub fn measured_map(
    grid: PixelGrid,
    dots: &[Dot],
    fill: bool,
    sun: Option<(f64, f64)>,
    title: &str,
) -> (Canvas, DecadeScale) {
    let scale = DecadeScale::fitting(dots.iter().filter(|d| !d.bad).map(|d| d.value), (0, 1));
    let (mut c, x0, y0) = frame(grid, title);
    if fill {
        let near = nearest_fill(grid, dots);
        for j in 0..grid.height {
            for i in 0..grid.width {
                if let Some(k) = near[j * grid.width + i] {
                    c.set(x0 + i as i64, y0 + j as i64, scale.rgb(dots[k].value));
                }
            }
        }
    }
    outline(&mut c, grid, x0, y0);
    draw_dots(&mut c, grid, x0, y0, dots, &|v| scale.rgb(v), sun);
    let bar_h = crate::skymap::colour_bar_height(grid.height);
    skymap::colour_bar(
        &mut c,
        x0 + grid.width as i64 + 12,
        y0 + 10,
        22,
        bar_h,
        &scale,
        Quantity::Luminance,
    );
    (c, scale)
}

/// The residual dots of a scan against a fit: `measured / fitted` at every sample, `fitted`
/// the fit's values in the samples' directions (e.g. [`skylum::fit::fitted_values`]); samples
/// flagged bad or of no luminance drawn as bad.
pub fn residual_dots(scan: &MeasuredSky, fitted: &[f64]) -> Vec<Dot> {
    scan.samples
        .iter()
        .zip(fitted)
        .map(|(s, mv)| Dot {
            zenith: s.direction.zenith(),
            azimuth: s.direction.azimuth(),
            value: s.luminance / mv,
            bad: s.bad.is_some() || s.luminance <= 0.0,
        })
        .collect()
}

/// Residuals as dots: `value` is the ratio measured / model, on a diverging scale fitting the
/// data.
pub fn residual_map(
    grid: PixelGrid,
    dots: &[Dot],
    sun: Option<(f64, f64)>,
    title: &str,
) -> (Canvas, DivergingScale) {
    residual_map_on(grid, dots, sun, title, span_for(max_abs_log10(dots)))
}

/// The largest `|log10 value|` of the dots not bad, with a finite positive value (0 for none):
/// what a diverging scale fitting them must span.
pub fn max_abs_log10(dots: &[Dot]) -> f64 {
    dots.iter()
        .filter(|d| !d.bad && d.value > 0.0 && d.value.is_finite())
        .map(|d| d.value.log10().abs())
        .fold(0.0, f64::max)
}

/// [`residual_map`] on a given diverging scale, `10^-span..10^span` (one scale for many maps).
pub fn residual_map_on(
    grid: PixelGrid,
    dots: &[Dot],
    sun: Option<(f64, f64)>,
    title: &str,
    span: f64,
) -> (Canvas, DivergingScale) {
    let scale = DivergingScale { span };
    let (mut c, x0, y0) = frame(grid, title);
    outline(&mut c, grid, x0, y0);
    draw_dots(&mut c, grid, x0, y0, dots, &|v| scale.rgb(v), sun);
    let bar_h = crate::skymap::colour_bar_height(grid.height);
    diverging_bar(
        &mut c,
        x0 + grid.width as i64 + 12,
        y0 + 10,
        22,
        bar_h,
        &scale,
        "measured/model",
    );
    (c, scale)
}

/// Signed angle along the solar vertical of a direction within `tolerance` (radians of azimuth)
/// of the solar meridian: `+Z` on the sun's side, `-Z` on the antisolar side, `None` elsewhere
/// (the zenith counts as 0).
pub fn solar_vertical_angle(d: &SkyDirection, sun_azimuth: f64, tolerance: f64) -> Option<f64> {
    let z = d.zenith().to_degrees();
    if z < 1e-9 {
        return Some(0.0);
    }
    let da = (d.azimuth() - sun_azimuth).rem_euclid(std::f64::consts::TAU);
    let off = da.min(std::f64::consts::TAU - da);
    if off <= tolerance {
        Some(z)
    } else if std::f64::consts::PI - off <= tolerance {
        Some(-z)
    } else {
        None
    }
}

/// The directions of a solar-vertical cut, every 0.5 deg from -90 to 90 (the angle convention of
/// the review's Fig. 3: the signed angle from the zenith, positive towards the sun, negative
/// towards the antisolar horizon), with their signed angles in degrees.
pub fn solar_vertical_directions(sun: skylum::angles::Sun) -> Vec<(f64, SkyDirection)> {
    (0..=360)
        .filter_map(|s| {
            let a = -90.0 + 0.5 * s as f64;
            let az = if a < 0.0 {
                sun.azimuth() + std::f64::consts::PI
            } else {
                sun.azimuth()
            };
            SkyDirection::new(a.abs().to_radians(), az)
                .ok()
                .map(|d| (a, d))
        })
        .collect()
}

/// The solar-vertical cut: the model's luminance (or, with `relative`, its relative luminance),
/// times `k`, along the solar vertical every 0.5 deg, against the measured points
/// `(signed angle deg, value)` (sorted by angle).
pub fn solar_vertical_cut(
    model: &Sky,
    model_name: &str,
    k: f64,
    relative: bool,
    measured: &[(f64, f64)],
    measured_name: &str,
    title: &str,
) -> LinePlot {
    let mut line = Vec::new();
    for (a, d) in solar_vertical_directions(model.sun()) {
        let smp = model.sample(&d);
        let v = if relative {
            smp.relative
        } else {
            smp.luminance.unwrap_or(smp.relative)
        };
        line.push((a, v * k));
    }
    let mut pts = measured.to_vec();
    pts.sort_by(|a, b| a.0.total_cmp(&b.0));
    LinePlot {
        title: title.into(),
        x_label:
            "angle from the zenith along the solar vertical [deg] (negative: away from the sun)"
                .into(),
        y_label: if relative {
            "relative luminance L/Lz".into()
        } else {
            "luminance [cd/m^2]".into()
        },
        log_y: true,
        x_range: Some((-90.0, 90.0)),
        series: vec![
            Series {
                name: model_name.into(),
                points: line,
                colour: [0, 0, 0],
                dashed: false,
            },
            Series {
                name: measured_name.into(),
                points: pts,
                colour: [210, 30, 30],
                dashed: true,
            },
        ],
    }
}

/// The measured samples of a scan on its solar vertical (within [`CUT_TOLERANCE_DEG`] of
/// azimuth), `(signed angle deg, luminance)` sorted by angle; empty without a sun.
pub fn measured_cut_points(scan: &MeasuredSky) -> Vec<(f64, f64)> {
    let Some(sun) = scan.sun else {
        return Vec::new();
    };
    let tol = CUT_TOLERANCE_DEG.to_radians();
    let mut pts: Vec<(f64, f64)> = scan
        .usable()
        .filter_map(|(s, _)| {
            solar_vertical_angle(&s.direction, sun.azimuth(), tol).map(|a| (a, s.luminance))
        })
        .collect();
    pts.sort_by(|a, b| a.0.total_cmp(&b.0));
    pts
}

/// Azimuth tolerance for measured samples on a solar-vertical cut, degrees.
pub const CUT_TOLERANCE_DEG: f64 = 12.0;

/// The scan whose sun zenith is nearest `sun_zenith_deg`, if any scan has a sun.
pub fn nearest_scan(scans: &[MeasuredSky], sun_zenith_deg: f64) -> Option<&MeasuredSky> {
    scans.iter().filter(|s| s.sun.is_some()).min_by(|a, b| {
        let da = (a.sun.map(|s| s.zenith().to_degrees()).unwrap_or(0.0) - sun_zenith_deg).abs();
        let db = (b.sun.map(|s| s.zenith().to_degrees()).unwrap_or(0.0) - sun_zenith_deg).abs();
        da.total_cmp(&db)
    })
}

/// The review's Fig. 2: measured sky luminances (cd/m^2), one disc per scan in the order of the
/// sun zenith, samples as dots on a shared decade scale, sun on the right, the sun marked, bad
/// samples hollow. Writes `fig2-measured.png` and `fig2-measured.csv` (every sample) in `out`.
pub fn fig2(
    out: &Path,
    scans: &[MeasuredSky],
    projection: Projection,
    circle_px: usize,
) -> Result<Figure, RenderError> {
    let png = out.join("fig2-measured.png");
    let csv = out.join("fig2-measured.csv");
    let mut order: Vec<&MeasuredSky> = scans.iter().collect();
    order.sort_by(|a, b| {
        let z = |s: &MeasuredSky| s.sun.map(|s| s.zenith()).unwrap_or(f64::INFINITY);
        z(a).total_cmp(&z(b))
    });
    let px = (3 * circle_px).max(320);
    let scale = DecadeScale::fitting(
        order
            .iter()
            .flat_map(|s| s.usable().map(|(smp, _)| smp.luminance)),
        (0, 1),
    );
    let title_h = 30i64;
    let label_h = 40i64;
    let bar_w = 120usize;
    let w = order.len() * (px + 12) + bar_w + 12;
    let h = px + (title_h + label_h) as usize + 16;
    let mut c = Canvas::new(w, h, BACKGROUND);
    c.text(
        "Fig. 2: measured sky luminances [cd/m^2]",
        8,
        6,
        16.0,
        Align::Left,
        [0, 0, 0],
    );
    let mut table = crate::figure_files::CsvTable::new(&[
        "scan",
        "sun_zenith_deg",
        "sun_azimuth_deg",
        "zenith_deg",
        "azimuth_deg",
        "luminance_cd_m2",
        "bad",
        "solid_angle_sr",
    ]);
    let mut descr = Vec::new();
    for (k, scan) in order.iter().enumerate() {
        let sun = scan.sun;
        let grid = PixelGrid::sky_map(
            projection,
            Orientation::sun_right(sun.map(|s| s.azimuth()).unwrap_or(0.0)),
            px,
        );
        let x0 = 8 + (k * (px + 12)) as i64;
        let y0 = title_h + label_h;
        let dots: Vec<Dot> = scan
            .samples
            .iter()
            .map(|s| Dot {
                zenith: s.direction.zenith(),
                azimuth: s.direction.azimuth(),
                value: s.luminance,
                bad: s.bad.is_some(),
            })
            .collect();
        outline(&mut c, grid, x0, y0);
        draw_dots(
            &mut c,
            grid,
            x0,
            y0,
            &dots,
            &|v| scale.rgb(v),
            sun.map(|s| (s.zenith(), s.azimuth())),
        );
        let label = match sun {
            Some(s) => format!("sun zenith {:.1} deg", s.zenith().to_degrees()),
            None => "sun unknown".to_string(),
        };
        // Each disc names its capture (the scan's name) above its sun zenith.
        c.text(&scan.name, x0, title_h, 13.0, Align::Left, [0, 0, 0]);
        c.text(&label, x0, title_h + 18, 13.0, Align::Left, [0, 0, 0]);
        let (sz, sa) = (
            sun.map(|s| s.zenith().to_degrees()),
            sun.map(|s| s.azimuth().to_degrees()),
        );
        use crate::figure_files::V;
        for (s, w) in scan.samples.iter().zip(scan.solid_angles()) {
            table.row(&[
                V::S(&scan.name),
                V::O(sz),
                V::O(sa),
                V::F(s.direction.zenith().to_degrees()),
                V::F(s.direction.azimuth().to_degrees()),
                V::F(s.luminance),
                V::S(if s.bad.is_some() { "true" } else { "false" }),
                V::F(*w),
            ]);
        }
        descr.push(format!(
            "{} ({}; {} samples, {} flagged bad{})",
            scan.name,
            label,
            scan.samples.len(),
            scan.bad_count(),
            if scan.notes.is_empty() {
                String::new()
            } else {
                format!("; {}", scan.notes.join("; "))
            }
        ));
    }
    let bar_h = crate::skymap::colour_bar_height(px);
    skymap::colour_bar(
        &mut c,
        (w - bar_w) as i64 + 4,
        title_h + label_h + 10,
        22,
        bar_h,
        &scale,
        Quantity::Luminance,
    );
    c.save_png(&png)?;
    table.save(&csv)?;
    let warnings = table.warning(&csv, "").into_iter().collect();
    Ok(Figure {
        id: "fig2".into(),
        title: "Fig. 2: measured skies".into(),
        image: png,
        files: vec![csv],
        caption: format!(
            "Measured sky luminances, one disc per scan ({} projection, sun on the right, the \
             sun's position ringed), samples as dots on one decade scale, samples flagged bad \
             hollow with a cross. Scans: {}.",
            projection.name(),
            descr.join("; ")
        ),
        size: (w, h),
        diagnostics: Vec::new(),
        warnings,
        table_html: None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use skylum::angles::Sun;
    use skylum::models::Model;
    use skylum::projection::{Orientation, Projection};

    #[test]
    fn ratio_of_equal_skies_is_white_and_of_double_is_orange() {
        let sun = Sun::from_degrees(40.0, 0.0).unwrap();
        let grid = PixelGrid::sky_map(Projection::Stereographic, Orientation::sun_right(0.0), 64);
        let a = GridField::evaluate(
            &Model::parse("cie:type=12,Lz=2000")
                .unwrap()
                .sky(sun)
                .unwrap(),
            grid,
        );
        let b = GridField::evaluate(
            &Model::parse("cie:type=12,Lz=1000")
                .unwrap()
                .sky(sun)
                .unwrap(),
            grid,
        );
        let (c, s, invalid) = ratio_map(&a, &a, false, 1.0, "");
        assert_eq!(invalid, 0);
        assert_eq!(c.get(8 + 32, 8 + 32), [255, 255, 255]);
        assert_eq!(s.span, 0.05);
        let (c, s, _) = ratio_map(&a, &b, false, 1.0, "t");
        assert_eq!(s.span, 0.5); // log10 2 = 0.301 > 0.3
        assert_eq!(c.get(8 + 32, 30 + 32), s.rgb(2.0));
        // With k_b = 2 the ratio is 1 again.
        let (c, _, _) = ratio_map(&a, &b, false, 2.0, "t");
        assert_eq!(c.get(8 + 32, 30 + 32), [255, 255, 255]);
    }

    #[test]
    fn dots_land_on_their_directions_and_bad_ones_are_hollow() {
        let grid = PixelGrid::sky_map(Projection::Stereographic, Orientation::sun_right(0.0), 200);
        let dots = [
            Dot {
                zenith: 0.0,
                azimuth: 0.0,
                value: 1000.0,
                bad: false,
            },
            Dot {
                zenith: 1.0,
                azimuth: 0.0,
                value: 100.0,
                bad: false,
            },
            Dot {
                zenith: 1.0,
                azimuth: 3.0,
                value: 50.0,
                bad: true,
            },
        ];
        let (c, scale) = measured_map(grid, &dots, true, None, "");
        let (px, py) = grid.pixel_of(0.0, 0.0).unwrap();
        assert_eq!(c.get(8 + px as usize, 8 + py as usize), scale.rgb(1000.0));
        let (px, py) = grid.pixel_of(1.0, 0.0).unwrap();
        assert_eq!(c.get(8 + px as usize, 8 + py as usize), scale.rgb(100.0));
        // The bad dot's centre carries the cross, not its value.
        let (px, py) = grid.pixel_of(1.0, 3.0).unwrap();
        assert_eq!(c.get(8 + px as usize, 8 + py as usize), [0, 0, 0]);
    }

    #[test]
    fn solar_vertical_angles() {
        let d = SkyDirection::from_degrees(30.0, 185.0).unwrap();
        let a = solar_vertical_angle(&d, 0.0, 0.1).unwrap();
        assert!((a + 30.0).abs() < 1e-9);
        assert!(solar_vertical_angle(&d, 90f64.to_radians(), 0.1).is_none());
        assert!((solar_vertical_angle(&d, 180f64.to_radians(), 0.1).unwrap() - 30.0).abs() < 1e-9);
        assert_eq!(
            solar_vertical_angle(&SkyDirection::ZENITH, 1.0, 0.0),
            Some(0.0)
        );
    }

    #[test]
    fn indexed_fill_matches_the_plain_search() {
        // 3000 scattered dots (a Weyl sequence), some bad, on a 96 px disc.
        let dots: Vec<Dot> = (0..3000)
            .map(|k| Dot {
                zenith: (k as f64 * 0.618_033_988_75).fract().acos(),
                azimuth: std::f64::consts::TAU * (k as f64 * 0.414_213_562_37).fract(),
                value: 1.0,
                bad: k % 17 == 0,
            })
            .collect();
        let grid = PixelGrid::sky_map(Projection::Stereographic, Orientation::sun_right(0.3), 96);
        let fast = nearest_fill(grid, &dots);
        assert_eq!(fast, nearest_fill_plain(grid, &dots));
        assert!(fast.iter().flatten().all(|&k| !dots[k].bad));
    }
}
