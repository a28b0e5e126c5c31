//! Figure sheets: a grid of sky circles with row and column labels and one colour bar, as in the
//! review's Figs. 4-7.
//!
//! A sheet holds only the values it shows ([`ValueField`]), so several sheets can be computed
//! first and drawn with one scale: [`DecadeScale::fitting`] over [`Sheet::values`] of all of them.

use crate::canvas::{Align, Canvas};
use crate::scale::DecadeScale;
use crate::skymap::{colour_bar, draw_values, Half, MapCounts, Quantity, ValueField, BACKGROUND};

/// One circle of a sheet: a full sky, or a split circle (upper half, lower half).
#[derive(Debug, Clone)]
pub struct Cell {
    /// The sky of the upper half (or the whole circle).
    pub upper: ValueField,
    /// The sky of the lower half, for a split circle.
    pub lower: Option<ValueField>,
}

/// A sheet of circles: `rows x columns` cells.
#[derive(Debug, Clone)]
pub struct Sheet {
    /// Title at the top.
    pub title: String,
    /// A label per row (left).
    pub row_labels: Vec<String>,
    /// A label per column (top).
    pub column_labels: Vec<String>,
    /// Cells, row-major.
    pub cells: Vec<Vec<Cell>>,
    /// What the colours show.
    pub quantity: Quantity,
}

impl Sheet {
    /// Every value of every sky pixel of every cell (the halves a split circle shows and the
    /// ones it hides alike).
    pub fn values(&self) -> impl Iterator<Item = f64> + '_ {
        self.cells.iter().flatten().flat_map(|c| {
            std::iter::once(&c.upper)
                .chain(c.lower.as_ref())
                .flat_map(|f| f.sky_values())
        })
    }

    /// The smallest decade scale that holds every value of every cell.
    pub fn fitting_scale(&self) -> DecadeScale {
        DecadeScale::fitting(self.values(), (0, 1))
    }

    /// The smallest decade scale that holds every value of every cell of every sheet: one scale
    /// for sheets whose colours are to be compared.
    pub fn common_scale<'a>(sheets: impl IntoIterator<Item = &'a Sheet>) -> DecadeScale {
        DecadeScale::fitting(sheets.into_iter().flat_map(|s| s.values()), (0, 1))
    }

    /// Draws the sheet with `scale`.
    pub fn draw(&self, scale: &DecadeScale) -> (Canvas, MapCounts) {
        let px = self
            .cells
            .first()
            .and_then(|r| r.first())
            .map(|c| c.upper.grid.width)
            .unwrap_or(64);
        let gap = 8usize;
        let (label_w, head_h, title_h, bar_w) = (120usize, 26usize, 34usize, 150usize);
        let rows = self.cells.len();
        let cols = self.cells.iter().map(|r| r.len()).max().unwrap_or(0);
        // Wide enough for the title: a sheet of few or small circles must not clip it.
        let title_w = crate::text::measure(&self.title, 17.0).0.ceil() as usize + 20;
        let w = (label_w + cols * (px + gap) + bar_w).max(title_w);
        let h = (title_h + head_h + rows * (px + gap) + gap).max(title_h + 300);
        let mut c = Canvas::new(w, h, BACKGROUND);
        c.text(&self.title, 10, 8, 17.0, Align::Left, [0, 0, 0]);
        for (k, l) in self.column_labels.iter().enumerate() {
            let x = label_w + k * (px + gap) + px / 2;
            c.text(
                l,
                x as i64,
                title_h as i64 + 4,
                14.0,
                Align::Centre,
                [0, 0, 0],
            );
        }
        let mut counts = MapCounts::default();
        for (r, row) in self.cells.iter().enumerate() {
            let y = title_h + head_h + r * (px + gap);
            if let Some(l) = self.row_labels.get(r) {
                c.text(
                    l,
                    label_w as i64 - 8,
                    (y + px / 2) as i64 - 8,
                    13.0,
                    Align::Right,
                    [0, 0, 0],
                );
            }
            for (k, cell) in row.iter().enumerate() {
                let x = (label_w + k * (px + gap)) as i64;
                match &cell.lower {
                    None => counts.add(draw_values(
                        &mut c,
                        x,
                        y as i64,
                        &cell.upper,
                        scale,
                        Half::Full,
                    )),
                    Some(lower) => {
                        counts.add(draw_values(
                            &mut c,
                            x,
                            y as i64,
                            &cell.upper,
                            scale,
                            Half::Upper,
                        ));
                        counts.add(draw_values(&mut c, x, y as i64, lower, scale, Half::Lower));
                    }
                }
            }
        }
        let bar_x = (label_w + cols * (px + gap) + 16) as i64;
        let bar_h = ((h - title_h - head_h) as i64 - 80).clamp(100, 700);
        colour_bar(
            &mut c,
            bar_x,
            (title_h + head_h) as i64,
            22,
            bar_h,
            scale,
            self.quantity,
        );
        (c, counts)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use skylum::angles::Sun;
    use skylum::grid::PixelGrid;
    use skylum::models::Model;
    use skylum::projection::{Orientation, Projection};

    fn sheet(spec: &str, title: &str) -> Sheet {
        let sky = Model::parse(spec)
            .unwrap()
            .sky(Sun::from_degrees(40.0, 0.0).unwrap())
            .unwrap();
        let g = PixelGrid::sky_map(Projection::Stereographic, Orientation::sun_right(0.0), 16);
        let f = crate::skymap::evaluate(&sky, g);
        Sheet {
            title: title.into(),
            row_labels: vec!["r".into()],
            column_labels: vec!["c".into()],
            cells: vec![vec![Cell {
                upper: ValueField::of(&f, Quantity::RelativePercent),
                lower: None,
            }]],
            quantity: Quantity::RelativePercent,
        }
    }

    #[test]
    fn a_common_scale_holds_every_sheet_and_draws_them_alike() {
        let a = sheet("cie:type=1", "a");
        let b = sheet("cie:type=15", "b");
        let (sa, sb) = (a.fitting_scale(), b.fitting_scale());
        assert_ne!(sa, sb, "the two skies span different decades");
        let s = Sheet::common_scale([&a, &b]);
        assert!(s.lo <= sa.lo.min(sb.lo) && s.hi >= sa.hi.max(sb.hi));
        // Drawn with the common scale, both sheets carry the same colour bar.
        let (ca, _) = a.draw(&s);
        let (cb, _) = b.draw(&s);
        let bar = |c: &Canvas| {
            let x = c.width - 150 + 16 + 10;
            (0..c.height)
                .map(|y| c.get(x.min(c.width - 1), y))
                .collect::<Vec<_>>()
        };
        assert_eq!(bar(&ca), bar(&cb));
        // A sheet drawn with its own scale (where that differs) has another bar.
        let (own, common) = if sa != s {
            (a.draw(&sa).0, ca)
        } else {
            (b.draw(&sb).0, cb)
        };
        assert_ne!(bar(&own), bar(&common), "its own scale would differ");
    }

    #[test]
    fn a_narrow_sheet_is_as_wide_as_its_title() {
        let title = "Fig. 6: Preetham, relative luminance (percent of the zenith); upper eq. (4), \
                     lower eq. (5)";
        let s = sheet("cie:type=12", title);
        let (c, _) = s.draw(&s.fitting_scale());
        assert!(c.width as f64 >= crate::text::measure(title, 17.0).0 + 10.0);
        // Nothing of the title touches the right edge.
        let right: usize = (0..30).filter(|&y| c.get(c.width - 2, y)[0] < 200).count();
        assert_eq!(right, 0);
    }
}
