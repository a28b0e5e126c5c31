//! Line plots as SVG and PNG (plotters, with the bundled font).

use crate::canvas::{ensure_font, RenderError, FONT};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

/// One line of a plot.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend entry.
    pub name: String,
    /// Points `(x, y)`; non-finite points (and non-positive ones on a log axis) break the line.
    pub points: Vec<(f64, f64)>,
    /// Colour.
    pub colour: [u8; 3],
    /// Dashed rather than solid.
    pub dashed: bool,
}

/// A line plot.
#[derive(Debug, Clone, PartialEq)]
pub struct LinePlot {
    /// Title above the plot.
    pub title: String,
    /// Label of the x axis.
    pub x_label: String,
    /// Label of the y axis.
    pub y_label: String,
    /// Logarithmic y axis.
    pub log_y: bool,
    /// x range; the data's when `None`.
    pub x_range: Option<(f64, f64)>,
    /// The lines.
    pub series: Vec<Series>,
}

impl LinePlot {
    fn y_of(&self, y: f64) -> Option<f64> {
        if self.log_y {
            (y > 0.0 && y.is_finite()).then(|| y.log10())
        } else {
            y.is_finite().then_some(y)
        }
    }

    fn ranges(&self) -> ((f64, f64), (f64, f64)) {
        let (mut x0, mut x1, mut y0, mut y1) = (
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
        );
        for s in &self.series {
            for &(x, y) in &s.points {
                if let (true, Some(y)) = (x.is_finite(), self.y_of(y)) {
                    x0 = x0.min(x);
                    x1 = x1.max(x);
                    y0 = y0.min(y);
                    y1 = y1.max(y);
                }
            }
        }
        if !x0.is_finite() {
            (x0, x1, y0, y1) = (0.0, 1.0, 0.0, 1.0);
        }
        if let Some(r) = self.x_range {
            (x0, x1) = r;
        }
        if self.log_y {
            (y0, y1) = (y0.floor(), y1.ceil());
        } else {
            let pad = 0.05 * (y1 - y0).max(1e-12);
            (y0, y1) = (y0 - pad, y1 + pad);
        }
        if y1 <= y0 {
            y1 = y0 + 1.0;
        }
        ((x0, x1), (y0, y1))
    }

    fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<(), String> {
        ensure_font();
        area.fill(&WHITE).map_err(|e| e.to_string())?;
        let ((x0, x1), (y0, y1)) = self.ranges();
        let mut chart = ChartBuilder::on(area)
            .caption(&self.title, (FONT, 18))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(70)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(|e| e.to_string())?;
        let log = self.log_y;
        let fmt_y = move |v: &f64| {
            if log {
                let p = 10f64.powf(*v);
                if p >= 1.0 {
                    format!("{p:.0}")
                } else {
                    format!("{p}")
                }
            } else {
                format!("{v}")
            }
        };
        let mut mesh = chart.configure_mesh();
        mesh.x_desc(&self.x_label)
            .y_desc(&self.y_label)
            .label_style((FONT, 13))
            .axis_desc_style((FONT, 14))
            .y_label_formatter(&fmt_y);
        if log {
            mesh.y_labels(((y1 - y0) as usize + 1).max(2));
        }
        mesh.draw().map_err(|e| e.to_string())?;
        for s in &self.series {
            let colour = RGBColor(s.colour[0], s.colour[1], s.colour[2]);
            // Split into runs of drawable points.
            let mut runs: Vec<Vec<(f64, f64)>> = vec![Vec::new()];
            for &(x, y) in &s.points {
                match (x.is_finite(), self.y_of(y)) {
                    (true, Some(y)) => runs.last_mut().expect("one run").push((x, y)),
                    _ => runs.push(Vec::new()),
                }
            }
            let style = colour.stroke_width(2);
            let mut first = true;
            for run in runs.into_iter().filter(|r| r.len() > 1) {
                let anno = if s.dashed {
                    chart
                        .draw_series(DashedLineSeries::new(run, 8, 5, style))
                        .map_err(|e| e.to_string())?
                } else {
                    chart
                        .draw_series(LineSeries::new(run, style))
                        .map_err(|e| e.to_string())?
                };
                if first {
                    let dashed = s.dashed;
                    anno.label(&s.name).legend(move |(x, y)| {
                        if dashed {
                            PathElement::new(vec![(x, y), (x + 8, y)], colour.stroke_width(2))
                        } else {
                            PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2))
                        }
                    });
                    first = false;
                }
            }
        }
        chart
            .configure_series_labels()
            .label_font((FONT, 13))
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .position(SeriesLabelPosition::UpperLeft)
            .draw()
            .map_err(|e| e.to_string())?;
        area.present().map_err(|e| e.to_string())
    }

    /// The plot as SVG text. Every text element carries the width skylum laid it out with
    /// (`textLength`, see [`fit_svg_text`]), so legends fit their boxes in any viewer's font.
    pub fn svg(&self, size: (u32, u32)) -> Result<String, String> {
        let mut svg = String::new();
        {
            let area = SVGBackend::with_string(&mut svg, size).into_drawing_area();
            self.draw(&area)?;
        }
        Ok(fit_svg_text(&svg))
    }

    /// Writes the plot as SVG ([`Self::svg`]).
    pub fn save_svg(&self, path: &Path, size: (u32, u32)) -> Result<(), RenderError> {
        let svg = self.svg(size).map_err(|e| RenderError::at(path, e))?;
        crate::canvas::save_text(path, &svg)
    }

    /// Writes the plot as PNG.
    pub fn save_png(&self, path: &Path, size: (u32, u32)) -> Result<(), RenderError> {
        let mut rgb = vec![255u8; size.0 as usize * size.1 as usize * 3];
        {
            let area = crate::text::TextBackend(BitMapBackend::with_buffer(&mut rgb, size))
                .into_drawing_area();
            self.draw(&area).map_err(|e| RenderError::at(path, e))?;
        }
        crate::canvas::Canvas {
            width: size.0 as usize,
            height: size.1 as usize,
            rgb,
        }
        .save_png(path)
    }
}

/// plotters lays text out (legend boxes, label areas) with the bundled font at pixel height `S`
/// but writes `font-size = S / 1.24` into the SVG, and a viewer then draws it in whatever
/// "sans-serif" it has: text ran 10-20 % wider than the legend box drawn around it. This rewrites
/// every `<text>` element to the bundled font's em size for `S` (Noto Sans first in the family
/// list) and adds `textLength` = the width of the layout with `lengthAdjust="spacingAndGlyphs"`,
/// so a viewer stretches or squeezes its own font to exactly the laid-out width.
pub fn fit_svg_text(svg: &str) -> String {
    use ab_glyph::Font;
    let font = ab_glyph::FontRef::try_from_slice(ttf_noto_sans::REGULAR).ok();
    // Pixel height (ascent - descent) per em of the bundled font.
    let height_per_em = font
        .as_ref()
        .and_then(|f| Some(f.height_unscaled() / f.units_per_em()?))
        .unwrap_or(1.0) as f64;
    let mut out = String::with_capacity(svg.len() + svg.len() / 8);
    let mut rest = svg;
    while let Some(start) = rest.find("<text ") {
        out.push_str(&rest[..start]);
        rest = &rest[start..];
        let (Some(open_end), Some(close)) = (rest.find('>'), rest.find("</text>")) else {
            break;
        };
        if close < open_end {
            break;
        }
        let tag = &rest[..open_end];
        let content = &rest[open_end + 1..close];
        let text = svg_unescape(content.trim());
        let size = tag
            .split("font-size=\"")
            .nth(1)
            .and_then(|r| r.split('"').next())
            .and_then(|v| v.parse::<f64>().ok());
        match size {
            Some(css) if !text.is_empty() && !tag.contains("textLength") => {
                let px = css * 1.24;
                let width = crate::text::measure(&text, px).0;
                let em = px / height_per_em;
                let new_tag = tag
                    .replace(
                        &format!("font-size=\"{css}\""),
                        &format!("font-size=\"{em:.3}\""),
                    )
                    .replace(
                        "font-family=\"sans-serif\"",
                        "font-family=\"Noto Sans, sans-serif\"",
                    );
                out.push_str(&new_tag);
                out.push_str(&format!(
                    " textLength=\"{width:.1}\" lengthAdjust=\"spacingAndGlyphs\""
                ));
            }
            _ => out.push_str(tag),
        }
        out.push('>');
        out.push_str(content);
        rest = &rest[close..];
    }
    out.push_str(rest);
    out
}

fn svg_unescape(s: &str) -> String {
    s.replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&quot;", "\"")
        .replace("&apos;", "'")
        .replace("&#39;", "'")
        .replace("&amp;", "&")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn svg_text_gets_the_width_it_was_laid_out_with() {
        let svg = "<text x=\"1\" font-family=\"sans-serif\" font-size=\"10.483870967741936\">\nA &amp; B\n</text><rect/>";
        let out = fit_svg_text(svg);
        let w = crate::text::measure("A & B", 13.0).0;
        assert!(out.contains(&format!("textLength=\"{w:.1}\"")), "{out}");
        assert!(out.contains("lengthAdjust=\"spacingAndGlyphs\""));
        assert!(out.contains("font-family=\"Noto Sans, sans-serif\""));
        assert!(out.contains(">\nA &amp; B\n</text><rect/>"), "{out}");
        // The em size of the bundled font for a 13 px line box is smaller than 13 / 1.24.
        let em: f64 = out
            .split("font-size=\"")
            .nth(1)
            .and_then(|r| r.split('"').next())
            .unwrap()
            .parse()
            .unwrap();
        assert!(em < 10.4 && em > 9.0, "{em}");
        assert_eq!(fit_svg_text(&out), out, "applied once");
    }

    #[test]
    fn writes_svg_and_png() {
        let dir = std::env::temp_dir().join(format!("skylum-plot-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = LinePlot {
            title: "test".into(),
            x_label: "x".into(),
            y_label: "y".into(),
            log_y: true,
            x_range: None,
            series: vec![
                Series {
                    name: "a".into(),
                    points: (0..50)
                        .map(|i| (i as f64, 10f64.powf(i as f64 / 10.0)))
                        .collect(),
                    colour: [0, 0, 0],
                    dashed: false,
                },
                Series {
                    name: "b".into(),
                    points: vec![(0.0, 5.0), (10.0, -1.0), (20.0, 50.0), (30.0, 60.0)],
                    colour: [200, 0, 0],
                    dashed: true,
                },
            ],
        };
        p.save_svg(&dir.join("p.svg"), (640, 400)).unwrap();
        p.save_png(&dir.join("p.png"), (640, 400)).unwrap();
        let svg = std::fs::read_to_string(dir.join("p.svg")).unwrap();
        assert!(svg.contains("<svg") && svg.contains("test"));
        // Every text carries its laid-out width, in the bundled font's em size.
        assert_eq!(
            svg.matches("<text").count(),
            svg.matches("textLength=").count()
        );
        assert!(!svg.contains("font-family=\"sans-serif\""));
        let png = image::open(dir.join("p.png")).unwrap();
        assert_eq!((png.width(), png.height()), (640, 400));
    }
}
