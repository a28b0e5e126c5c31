//! Sky maps in the review's style: false-colour discs, split circles, colour bars.

use crate::canvas::{Align, Canvas};
use crate::scale::{Classified, DecadeScale};
use rayon::prelude::*;
use skylum::diagnostics::DiagnosticLog;
use skylum::grid::{GridField, PixelGrid};
use skylum::models::Sky;
use skylum::sample::SkySample;

/// What a map shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantity {
    /// Luminance in percent of the zenith luminance.
    RelativePercent,
    /// Luminance in cd/m^2.
    Luminance,
}

impl Quantity {
    /// The value a sample has for this quantity (`None` for absolute luminance of a
    /// relative-only sky).
    pub fn of(&self, s: &SkySample) -> Option<f64> {
        match self {
            Quantity::RelativePercent => Some(100.0 * s.relative),
            Quantity::Luminance => s.luminance,
        }
    }

    /// The unit, for labels.
    pub fn unit(&self) -> &'static str {
        match self {
            Quantity::RelativePercent => "% of zenith",
            Quantity::Luminance => "cd/m^2",
        }
    }

    /// A label for the value `10^k`.
    pub fn decade_label(&self, k: i32) -> String {
        let v = 10f64.powi(k);
        let num = if k >= 0 {
            format!("{v:.0}")
        } else {
            format!("{v}")
        };
        match self {
            Quantity::RelativePercent => format!("{num}%"),
            Quantity::Luminance => num,
        }
    }
}

/// Evaluates `sky` on `grid` with the rows in parallel (rayon), then assembles the field.
pub fn evaluate(sky: &Sky, grid: PixelGrid) -> GridField {
    evaluate_while(sky, grid, &|| true).unwrap_or_else(|| GridField::evaluate(sky, grid))
}

/// [`evaluate`] that gives up (`None`) as soon as `keep_going()` turns false: it is asked before
/// every row, so a caller whose result is no longer wanted (the viewer, when a newer request
/// supersedes this one) stops within a row's time.
pub fn evaluate_while(
    sky: &Sky,
    grid: PixelGrid,
    keep_going: &(dyn Fn() -> bool + Sync),
) -> Option<GridField> {
    let rows: Option<Vec<_>> = (0..grid.height)
        .into_par_iter()
        .map(|j| {
            if !keep_going() {
                return None;
            }
            let mut row = vec![None; grid.width];
            let mut log = DiagnosticLog::new();
            grid.evaluate_row(sky, j, &mut row, &mut log);
            Some((row, log))
        })
        .collect();
    Some(GridField::from_rows(sky, grid, rows?))
}

/// [`evaluate`] through the bulk path of `skylum eval` ([`skylum::field::evaluate_directions`]:
/// the model matched once, the loop vectorised, bands of rows on every core): the values equal
/// [`Sky::sample`]'s to 1e-12 relative, and the per-direction findings come from the same
/// [`skylum::diagnostics::check_sample`], run on every value the bulk path flags
/// ([`skylum::field::BulkSample::needs_check`]). `skylum map` and the viewer draw with this.
pub fn evaluate_fast(sky: &Sky, grid: PixelGrid) -> GridField {
    evaluate_fast_while(sky, grid, &|| true).unwrap_or_else(|| GridField::evaluate(sky, grid))
}

/// [`evaluate_fast`] that gives up (`None`) as soon as `keep_going()` turns false (asked before
/// every band of rows).
///
/// A disc with the sun on its horizontal axis (the review's sun-right orientation, or any whose
/// right horizon is the sun's azimuth) is symmetric about that axis for every analytic model
/// (each is a function of the zenith angle and the angle to the sun): the rows below the centre
/// are the mirror images of those above, so only the upper half is evaluated and copied down
/// (the mirrored direction differs from the pixel's own by rounding, ~1e-16 rad). The findings
/// are still checked in every pixel, so their counts are those of the whole disc. The physical
/// sky, whose symmetry is not asserted here, is evaluated in full.
pub fn evaluate_fast_while(
    sky: &Sky,
    grid: PixelGrid,
    keep_going: &(dyn Fn() -> bool + Sync),
) -> Option<GridField> {
    const BAND: usize = 16;
    let (w, h) = (grid.width, grid.height);
    let mirror = is_mirror_symmetric(sky, &grid);
    let rows_evaluated = if mirror { h.div_ceil(2) } else { h };
    // One buffer for the whole field: bands of rows write their samples in place.
    let mut samples: Vec<Option<SkySample>> = vec![None; w * h];
    let (top, bottom) = samples.split_at_mut(rows_evaluated * w);
    let logs: Option<Vec<DiagnosticLog>> = top
        .par_chunks_mut(BAND * w)
        .enumerate()
        .map(|(b, chunk)| {
            if !keep_going() {
                return None;
            }
            let j0 = b * BAND;
            let mut at = Vec::with_capacity(chunk.len());
            let mut dirs = Vec::with_capacity(chunk.len());
            for k in 0..chunk.len() {
                if let Some(d) = grid.direction(k % w, j0 + k / w) {
                    at.push(k);
                    dirs.push(d);
                }
            }
            let (out, log) = bulk_samples(sky, &dirs);
            for (k, s) in at.into_iter().zip(out) {
                chunk[k] = Some(s);
            }
            Some(log)
        })
        .collect();
    let mut logs = logs?;
    if mirror {
        let top: &[Option<SkySample>] = top;
        let name = sky.name();
        let lower: Vec<DiagnosticLog> = bottom
            .par_chunks_mut(w)
            .enumerate()
            .map(|(r, row)| {
                let j = rows_evaluated + r;
                let src = h - 1 - j;
                row.copy_from_slice(&top[src * w..(src + 1) * w]);
                let mut log = DiagnosticLog::new();
                for (i, s) in row.iter().enumerate() {
                    if let Some(s) = s {
                        if skylum::field::BulkSample::from_sample(s).needs_check() {
                            if let Some(d) = grid.direction(i, j) {
                                log.extend(skylum::diagnostics::check_sample(name, &d, s));
                            }
                        }
                    }
                }
                log
            })
            .collect();
        logs.extend(lower);
    }
    let mut diagnostics = DiagnosticLog::new();
    diagnostics.extend(sky.diagnostics());
    for log in logs {
        diagnostics.merge(log);
    }
    Some(GridField {
        grid,
        samples,
        diagnostics,
    })
}

/// Whether [`evaluate_fast_while`] may mirror the upper half of `grid` (see there).
fn is_mirror_symmetric(sky: &Sky, grid: &PixelGrid) -> bool {
    sky.mirror_symmetric()
        && grid.projection.is_disc()
        && grid.orientation.azimuth_right == sky.sun().azimuth()
        && grid.width == grid.height
}

/// `sky` in `dirs` through the bulk path ([`skylum::field::evaluate_directions`]) as samples,
/// and the findings about those directions ([`skylum::diagnostics::check_sample`] of every value
/// the bulk path flags). What is available comes from the sky, not from the values: the bulk
/// path stores "not available" as NaN, and a NaN luminance of an absolute sky stays a NaN.
/// `skylum eval` and the viewer's CSV write these.
pub fn bulk_samples(
    sky: &Sky,
    dirs: &[skylum::angles::SkyDirection],
) -> (Vec<SkySample>, DiagnosticLog) {
    use skylum::field::{evaluate_directions, BulkSample};
    let mut out = vec![BulkSample::default(); dirs.len()];
    evaluate_directions(sky, dirs, &mut out);
    let available = sky.availability();
    let name = sky.name();
    let mut log = DiagnosticLog::new();
    let samples = out
        .iter()
        .zip(dirs)
        .map(|(b, d)| {
            let s = b.sample_of(available);
            if b.needs_check() {
                // As skylum::field::directions_diagnostics checks them.
                log.extend(skylum::diagnostics::check_sample(name, d, &b.to_sample()));
            }
            s
        })
        .collect();
    (samples, log)
}

/// The title of a map, as `skylum map` prints it: the spec (or both halves of a split circle)
/// and the sun's zenith angle (rounded to 1e-9 deg, so that a given `30` prints as `30`).
pub fn map_title(upper: &str, lower: Option<&str>, sun_zenith: f64) -> String {
    let z = (sun_zenith.to_degrees() * 1e9).round() / 1e9;
    match lower {
        None => format!("{upper}  sun zenith {z} deg"),
        Some(l) => format!("upper: {upper}  lower: {l}  sun zenith {z} deg"),
    }
}

/// Whether a sample is one the diagnostics report (negative or non-finite luminance, a
/// chromaticity outside the triangle): the same test as
/// [`skylum::diagnostics::check_sample`], which the command line's warnings come from.
pub fn sample_is_invalid(s: &SkySample) -> bool {
    skylum::field::BulkSample::from_sample(s).needs_check()
        && !skylum::diagnostics::check_sample("", &skylum::angles::SkyDirection::ZENITH, s)
            .is_empty()
}

/// Colours of the outline around invalid regions: dashes of black and white, so that it shows
/// on every hue of the scale and on the red of the invalid pixels.
pub const INVALID_OUTLINE: [[u8; 3]; 2] = [[0, 0, 0], [255, 255, 255]];

/// Outlines the regions of invalid pixels ([`sample_is_invalid`]) of `half` of `field` drawn at
/// `(x0, y0)`: every valid sky pixel next to an invalid one (of the 8 around it) becomes a dash
/// of [`INVALID_OUTLINE`], so a negative region is marked on the map, not only counted. Returns
/// the number of invalid pixels.
pub fn outline_invalid(
    canvas: &mut Canvas,
    x0: i64,
    y0: i64,
    field: &GridField,
    half: Half,
) -> usize {
    let g = field.grid;
    let (w, h) = (g.width, g.height);
    let mid = h.div_ceil(2);
    let rows = match half {
        Half::Full => 0..h,
        Half::Upper => 0..mid,
        Half::Lower => mid..h,
    };
    let invalid: Vec<bool> = field
        .samples
        .iter()
        .map(|s| s.as_ref().is_some_and(sample_is_invalid))
        .collect();
    let n = rows
        .clone()
        .map(|j| invalid[j * w..(j + 1) * w].iter().filter(|b| **b).count())
        .sum();
    if n == 0 {
        return 0;
    }
    for j in rows.clone() {
        for i in 0..w {
            if invalid[j * w + i] || field.samples[j * w + i].is_none() {
                continue;
            }
            let near = (-1i64..=1).any(|dj| {
                (-1i64..=1).any(|di| {
                    let (ii, jj) = (i as i64 + di, j as i64 + dj);
                    ii >= 0
                        && jj >= 0
                        && (ii as usize) < w
                        && rows.contains(&(jj as usize))
                        && invalid[jj as usize * w + ii as usize]
                })
            });
            if near {
                let c = INVALID_OUTLINE[((i + j) / 3) % 2];
                canvas.set(x0 + i as i64, y0 + j as i64, c);
            }
        }
    }
    n
}

/// The picture alone, for a page that draws its own legend: exactly the grid's size (a disc
/// `size x size`, an equirectangular map `2 size x size/2`), `upper` (above the centre line when
/// `lower` is given) and `lower` drawn on `scale`, invalid regions outlined, and an alpha
/// channel that is transparent outside the sky. Returns RGBA bytes, row-major, and the counts.
pub fn bare_map(
    upper: &GridField,
    lower: Option<&GridField>,
    quantity: Quantity,
    scale: &DecadeScale,
) -> (Vec<u8>, MapCounts) {
    let g = upper.grid;
    let (w, h) = (g.width, g.height);
    let mid = h.div_ceil(2);
    let field_of = |j: usize| match lower {
        Some(l) if j >= mid => l,
        _ => upper,
    };
    // Rows in parallel: the colours of draw_field (the scale's classification), transparent
    // outside the sky.
    let rows: Vec<(Vec<u8>, MapCounts)> = (0..h)
        .into_par_iter()
        .map(|j| {
            let f = field_of(j);
            let mut row = vec![0u8; 4 * w];
            let mut counts = MapCounts::default();
            for i in 0..w {
                let Some(s) = f.at(i, j) else { continue };
                counts.sky += 1;
                let c = match quantity.of(s) {
                    Some(v) => scale.classify(v),
                    None => Classified::Invalid,
                };
                match c {
                    Classified::Invalid => counts.invalid += 1,
                    Classified::Below => counts.below += 1,
                    Classified::Above(_) => counts.above += 1,
                    Classified::Inside(_) => {}
                }
                row[4 * i..4 * i + 4].copy_from_slice(&[c.rgb()[0], c.rgb()[1], c.rgb()[2], 255]);
            }
            (row, counts)
        })
        .collect();
    let mut counts = MapCounts::default();
    let mut rgba = Vec::with_capacity(4 * w * h);
    for (row, c) in rows {
        rgba.extend_from_slice(&row);
        counts.add(c);
    }
    // The invalid regions outlined, as outline_invalid marks them.
    let invalid: Vec<bool> = (0..h)
        .into_par_iter()
        .flat_map_iter(|j| {
            let f = field_of(j);
            (0..w).map(move |i| f.at(i, j).is_some_and(sample_is_invalid))
        })
        .collect();
    if invalid.iter().any(|b| *b) {
        let half_of = |j: usize| lower.is_some() && j >= mid;
        for j in 0..h {
            for i in 0..w {
                if invalid[j * w + i] || field_of(j).at(i, j).is_none() {
                    continue;
                }
                let near = (-1i64..=1).any(|dj| {
                    (-1i64..=1).any(|di| {
                        let (ii, jj) = (i as i64 + di, j as i64 + dj);
                        ii >= 0
                            && jj >= 0
                            && (ii as usize) < w
                            && (jj as usize) < h
                            && half_of(jj as usize) == half_of(j)
                            && invalid[jj as usize * w + ii as usize]
                    })
                });
                if near {
                    let c = INVALID_OUTLINE[((i + j) / 3) % 2];
                    rgba[4 * (j * w + i)..4 * (j * w + i) + 3].copy_from_slice(&c);
                }
            }
        }
    }
    // The horizon and (split) the centre line, as draw_field draws them.
    if g.projection.is_disc() {
        let mut c = Canvas::new(w, h, BACKGROUND);
        let r = w as f64 / 2.0;
        c.stroke_circle(r, r, r, OUTLINE);
        if lower.is_some() {
            for i in 0..w as i64 {
                c.set(i, mid as i64, OUTLINE);
            }
        }
        for j in 0..h {
            for i in 0..w {
                let p = c.get(i, j);
                if p != BACKGROUND {
                    rgba[4 * (j * w + i)..4 * (j * w + i) + 4]
                        .copy_from_slice(&[p[0], p[1], p[2], 255]);
                }
            }
        }
    }
    (rgba, counts)
}

/// Counts of what could not be shown as a colour of the scale.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct MapCounts {
    /// Pixels showing sky.
    pub sky: usize,
    /// Negative, zero or non-finite values (drawn red).
    pub invalid: usize,
    /// Values below the scale (drawn black).
    pub below: usize,
    /// Values above the scale (drawn at its top colour).
    pub above: usize,
}

impl MapCounts {
    /// Adds another count.
    pub fn add(&mut self, o: MapCounts) {
        self.sky += o.sky;
        self.invalid += o.invalid;
        self.below += o.below;
        self.above += o.above;
    }

    /// A sentence for a caption, e.g. "12 of 31,000 sky pixels negative or invalid (red)".
    pub fn caption(&self) -> String {
        let mut parts = vec![format!(
            "{} of {} sky pixels negative or invalid (red)",
            self.invalid, self.sky
        )];
        if self.below > 0 {
            parts.push(format!("{} below the scale (black)", self.below));
        }
        if self.above > 0 {
            parts.push(format!("{} above the scale (top colour)", self.above));
        }
        parts.join("; ")
    }
}

/// Which rows of a field a drawing takes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Half {
    /// All rows.
    Full,
    /// Rows above the centre line (and the centre row of an odd height).
    Upper,
    /// Rows below the centre line.
    Lower,
}

/// Background outside the sky.
pub const BACKGROUND: [u8; 3] = [255, 255, 255];
/// Outline of the horizon.
pub const OUTLINE: [u8; 3] = [90, 90, 90];

/// One quantity of a field, compactly: per pixel `None` where it shows no sky, else the value
/// (`NaN` where the sample has none, e.g. absolute luminance of a relative-only sky). A sheet of
/// many circles keeps these (4 bytes a pixel) instead of whole samples, so that one colour scale
/// can be chosen over several sheets before any is drawn.
#[derive(Debug, Clone, PartialEq)]
pub struct ValueField {
    /// The grid.
    pub grid: PixelGrid,
    /// `width x height` values, row-major.
    pub values: Vec<Option<f32>>,
}

impl ValueField {
    /// The `quantity` of every pixel of `field`.
    pub fn of(field: &GridField, quantity: Quantity) -> Self {
        Self {
            grid: field.grid,
            values: field
                .samples
                .iter()
                .map(|s| {
                    s.as_ref()
                        .map(|s| quantity.of(s).map(|v| v as f32).unwrap_or(f32::NAN))
                })
                .collect(),
        }
    }

    /// Every value of a sky pixel, as f64.
    pub fn sky_values(&self) -> impl Iterator<Item = f64> + '_ {
        self.values.iter().flatten().map(|v| *v as f64)
    }

    /// Bytes one field of `width x height` pixels holds.
    pub const fn bytes_per_pixel() -> usize {
        std::mem::size_of::<Option<f32>>()
    }
}

/// Draws a field's pixels (of `half` of its rows) on `canvas` with their top left at `(x0, y0)`.
/// A relative-only sky drawn as [`Quantity::Luminance`] counts as invalid everywhere: callers
/// should refuse that before drawing.
pub fn draw_field(
    canvas: &mut Canvas,
    x0: i64,
    y0: i64,
    field: &GridField,
    quantity: Quantity,
    scale: &DecadeScale,
    half: Half,
) -> MapCounts {
    draw_pixels(canvas, x0, y0, &field.grid, scale, half, |i, j| {
        field.at(i, j).map(|s| quantity.of(s))
    })
}

/// [`draw_field`] for a [`ValueField`].
pub fn draw_values(
    canvas: &mut Canvas,
    x0: i64,
    y0: i64,
    field: &ValueField,
    scale: &DecadeScale,
    half: Half,
) -> MapCounts {
    let w = field.grid.width;
    draw_pixels(canvas, x0, y0, &field.grid, scale, half, |i, j| {
        field.values[j * w + i].map(|v| v.is_finite().then_some(v as f64))
    })
}

/// Draws pixels given `value(i, j)`: `None` outside the sky, `Some(None)` a sky pixel without a
/// value (drawn as invalid).
fn draw_pixels(
    canvas: &mut Canvas,
    x0: i64,
    y0: i64,
    g: &PixelGrid,
    scale: &DecadeScale,
    half: Half,
    value: impl Fn(usize, usize) -> Option<Option<f64>>,
) -> MapCounts {
    let mid = g.height.div_ceil(2);
    let rows = match half {
        Half::Full => 0..g.height,
        Half::Upper => 0..mid,
        Half::Lower => mid..g.height,
    };
    let mut counts = MapCounts::default();
    for j in rows {
        for i in 0..g.width {
            let Some(v) = value(i, j) else { continue };
            counts.sky += 1;
            let c = match v {
                Some(v) => scale.classify(v),
                None => Classified::Invalid,
            };
            match c {
                Classified::Invalid => counts.invalid += 1,
                Classified::Below => counts.below += 1,
                Classified::Above(_) => counts.above += 1,
                Classified::Inside(_) => {}
            }
            canvas.set(x0 + i as i64, y0 + j as i64, c.rgb());
        }
    }
    if g.projection.is_disc() {
        let r = g.width as f64 / 2.0;
        canvas.stroke_circle(x0 as f64 + r, y0 as f64 + r, r, OUTLINE);
        if half != Half::Full {
            for i in 0..g.width as i64 {
                canvas.set(x0 + i, y0 + mid as i64, OUTLINE);
            }
        }
    }
    counts
}

/// One sky map (or a split circle: `upper` above the centre line, `lower` below) on its own
/// canvas with a colour bar, its invalid regions outlined ([`outline_invalid`]). Both fields
/// must share a grid.
pub fn sky_map(
    upper: &GridField,
    lower: Option<&GridField>,
    quantity: Quantity,
    scale: &DecadeScale,
    title: &str,
) -> (Canvas, MapCounts) {
    let g = upper.grid;
    let bar_w = 110;
    let title_h = if title.is_empty() { 8 } else { 30 };
    let mut c = Canvas::new(g.width + bar_w + 16, g.height + title_h + 8, BACKGROUND);
    if !title.is_empty() {
        c.text(title, 8, 6, 16.0, Align::Left, [0, 0, 0]);
    }
    let mut counts = MapCounts::default();
    match lower {
        None => {
            counts.add(draw_field(
                &mut c,
                8,
                title_h as i64,
                upper,
                quantity,
                scale,
                Half::Full,
            ));
            outline_invalid(&mut c, 8, title_h as i64, upper, Half::Full);
        }
        Some(l) => {
            counts.add(draw_field(
                &mut c,
                8,
                title_h as i64,
                upper,
                quantity,
                scale,
                Half::Upper,
            ));
            counts.add(draw_field(
                &mut c,
                8,
                title_h as i64,
                l,
                quantity,
                scale,
                Half::Lower,
            ));
            outline_invalid(&mut c, 8, title_h as i64, upper, Half::Upper);
            outline_invalid(&mut c, 8, title_h as i64, l, Half::Lower);
        }
    }
    let bar_h = colour_bar_height(g.height);
    colour_bar(
        &mut c,
        g.width as i64 + 20,
        title_h as i64 + 10,
        22,
        bar_h,
        scale,
        quantity,
    );
    (c, counts)
}

/// Height of the colour bar beside a map `map_height` pixels high: room below it for the unit and
/// the invalid-colour key.
pub fn colour_bar_height(map_height: usize) -> i64 {
    (map_height as i64 - 56).clamp(60, 600)
}

/// A vertical colour bar with a label at every decade, lowest at the bottom.
pub fn colour_bar(
    c: &mut Canvas,
    x: i64,
    y: i64,
    w: i64,
    h: i64,
    scale: &DecadeScale,
    quantity: Quantity,
) {
    let n = scale.decades() as i64;
    for yy in 0..h {
        // Fraction up the bar, 0 at the bottom.
        let t = 1.0 - (yy as f64 + 0.5) / h as f64;
        let e = scale.lo as f64 + t * n as f64;
        let k = e.floor() as i32;
        let col = scale.colour_at(k.min(scale.hi - 1), (e - k as f64) as f32);
        for xx in 0..w {
            c.set(x + xx, y + yy, col);
        }
    }
    c.stroke_rect(x - 1, y - 1, w + 2, h + 2, OUTLINE);
    for d in 0..=n {
        let yy = y + h - (d * h) / n;
        for xx in 0..6 {
            c.set(x + w + xx, yy, [0, 0, 0]);
        }
        c.text(
            &quantity.decade_label(scale.lo + d as i32),
            x + w + 8,
            yy - 7,
            12.0,
            Align::Left,
            [0, 0, 0],
        );
    }
    c.text(quantity.unit(), x, y + h + 6, 12.0, Align::Left, [0, 0, 0]);
    // The invalid colour, labelled.
    c.fill_rect(x, y + h + 24, w, 10, crate::scale::INVALID);
    c.text(
        "< 0 / invalid",
        x + w + 8,
        y + h + 21,
        12.0,
        Align::Left,
        [0, 0, 0],
    );
}

#[cfg(test)]
mod tests {
    use super::*;
    use skylum::angles::Sun;
    use skylum::models::Model;
    use skylum::projection::{Orientation, Projection};

    #[test]
    fn the_suns_pixel_is_where_the_projection_says() {
        // CIE type 12 peaks at the sun: the brightest pixel must sit on the sun's projected spot.
        let sun = Sun::from_degrees(50.0, 200.0).unwrap();
        let sky = Model::parse("cie:type=12,Lz=5000")
            .unwrap()
            .sky(sun)
            .unwrap();
        let grid = PixelGrid::sky_map(
            Projection::Stereographic,
            Orientation::sun_right(sun.azimuth()),
            201,
        );
        let f = evaluate(&sky, grid);
        let (mut best, mut at) = (0.0, (0, 0));
        for j in 0..grid.height {
            for i in 0..grid.width {
                if let Some(s) = f.at(i, j) {
                    if s.luminance.unwrap() > best {
                        best = s.luminance.unwrap();
                        at = (i, j);
                    }
                }
            }
        }
        let (px, py) = grid.pixel_of(sun.zenith(), sun.azimuth()).unwrap();
        assert!(
            (at.0 as f64 + 0.5 - px).abs() <= 1.0 && (at.1 as f64 + 0.5 - py).abs() <= 1.0,
            "brightest pixel {at:?}, sun at ({px}, {py})"
        );
        // With the sun on the right: same row as the centre, right of it.
        assert!((py - 100.5).abs() < 1e-9 && px > 100.5);
        // The drawn map shows the sun's pixel in the top hue of the scale.
        let scale = DecadeScale::fitting(
            f.samples.iter().flatten().filter_map(|s| s.luminance),
            (0, 1),
        );
        let (c, counts) = sky_map(&f, None, Quantity::Luminance, &scale, "");
        assert_eq!(counts.invalid, 0);
        assert_eq!(c.get(8 + at.0, 8 + at.1), scale.rgb(best));
    }

    #[test]
    fn the_fast_path_equals_the_plain_one() {
        // Mirrored discs (sun-right), a north-up disc and an equirectangular map (evaluated in
        // full), every analytic family: the values agree to 1e-12, the findings (with their
        // counts) are the same, and a map that is given up returns None.
        let sun = Sun::from_degrees(62.0, 200.0).unwrap();
        for spec in [
            "preetham:T=1.5",
            "cie:type=12,Lz=4000",
            "cie:type=1",
            "perez:dni=600,dhi=150,doy=172",
            "hosek:T=3,albedo=0.2",
        ] {
            let sky = Model::parse(spec).unwrap().sky(sun).unwrap();
            for (projection, orientation, size) in [
                (
                    Projection::Stereographic,
                    Orientation::sun_right(sun.azimuth()),
                    65,
                ),
                (
                    Projection::Equisolid,
                    Orientation::sun_right(sun.azimuth()),
                    64,
                ),
                (
                    Projection::Equidistant,
                    Orientation::LOOKING_UP_NORTH_UP,
                    40,
                ),
                (
                    Projection::Equirectangular,
                    Orientation::sun_right(sun.azimuth()),
                    40,
                ),
            ] {
                let grid = PixelGrid::sky_map(projection, orientation, size);
                let fast = evaluate_fast(&sky, grid);
                let plain = GridField::evaluate(&sky, grid);
                assert_eq!(fast.samples.len(), plain.samples.len());
                let close = |a: f64, b: f64| {
                    (a - b).abs() <= 1e-12 * a.abs().max(b.abs()) || (a.is_nan() && b.is_nan())
                };
                for (f, p) in fast.samples.iter().zip(&plain.samples) {
                    match (f, p) {
                        (None, None) => {}
                        (Some(f), Some(p)) => {
                            assert!(close(f.relative, p.relative), "{spec}: {f:?} {p:?}");
                            assert_eq!(f.luminance.is_some(), p.luminance.is_some());
                            if let (Some(a), Some(b)) = (f.luminance, p.luminance) {
                                assert!(close(a, b), "{spec}: {a} {b}");
                            }
                        }
                        _ => panic!("{spec}: sky pixels differ"),
                    }
                }
                let count = |f: &GridField| -> Vec<(String, usize)> {
                    f.diagnostics
                        .entries()
                        .iter()
                        .map(|(d, n)| (d.kind.code().to_string(), *n))
                        .collect()
                };
                assert_eq!(count(&fast), count(&plain), "{spec} {projection:?}");
            }
            let grid =
                PixelGrid::sky_map(Projection::Stereographic, Orientation::sun_right(0.0), 32);
            assert!(evaluate_fast_while(&sky, grid, &|| false).is_none());
        }
    }

    #[test]
    fn the_bare_map_has_the_full_maps_colours_and_an_outline() {
        let sun = Sun::from_degrees(60.0, 0.0).unwrap();
        let sky = Model::parse("preetham:T=1.5").unwrap().sky(sun).unwrap();
        let grid = PixelGrid::sky_map(Projection::Stereographic, Orientation::sun_right(0.0), 96);
        let f = evaluate_fast(&sky, grid);
        let scale = DecadeScale::new(-1, 5);
        let (rgba, counts) = bare_map(&f, None, Quantity::RelativePercent, &scale);
        let (full, full_counts) = sky_map(&f, None, Quantity::RelativePercent, &scale, "t");
        assert_eq!(counts, full_counts);
        assert!(counts.invalid > 0);
        let (mut outlined, mut transparent) = (0, 0);
        for j in 0..96 {
            for i in 0..96 {
                let p = &rgba[4 * (j * 96 + i)..4 * (j * 96 + i) + 4];
                if p[3] == 0 {
                    transparent += 1;
                    assert!(f.at(i, j).is_none());
                    continue;
                }
                // The same pixel of the full picture (drawn at (8, 30)).
                assert_eq!(&p[..3], &full.get(8 + i, 30 + j), "({i}, {j})");
                if INVALID_OUTLINE.iter().any(|c| c == &p[..3]) {
                    outlined += 1;
                }
            }
        }
        assert!(outlined > 0 && transparent > 0);
    }

    #[test]
    fn negative_values_are_counted_and_red() {
        let sun = Sun::from_degrees(60.0, 0.0).unwrap();
        let sky = Model::parse("preetham:T=1.5").unwrap().sky(sun).unwrap();
        let grid = PixelGrid::sky_map(Projection::Stereographic, Orientation::sun_right(0.0), 64);
        let f = evaluate(&sky, grid);
        let scale = DecadeScale::new(0, 3);
        let (_, counts) = sky_map(&f, None, Quantity::RelativePercent, &scale, "t");
        assert!(counts.invalid > 0);
        assert!(counts.caption().contains("negative or invalid"));
        let serial = GridField::evaluate(&sky, grid);
        assert_eq!(serial.samples, f.samples);
    }
}
