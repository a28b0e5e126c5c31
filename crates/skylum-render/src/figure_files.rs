//! What a figure is once written ([`Figure`]: its files, caption and findings) and the CSV
//! tables behind the figures (`CsvTable`): shared by the review's figures
//! ([`crate::figures`]) and the measured-sky figures ([`crate::measured_maps`]).

use crate::canvas::RenderError;
use crate::output::{format_optional, CsvWriter, Precision};
use std::path::{Path, PathBuf};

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
    /// Findings of the models while making the figure, each naming the sky (row, half, sun
    /// zenith) it comes from.
    pub diagnostics: Vec<String>,
    /// Numbers the figure's files could not hold (non-finite values written as empty CSV
    /// cells): a caller should show these as warnings, not only in index.html.
    pub warnings: Vec<String>,
    /// A table of numbers shown under the caption (HTML, written by skylum).
    pub table_html: Option<String>,
}

/// One cell of a CSV row.
#[derive(Debug, Clone, Copy)]
pub(crate) enum V<'a> {
    /// Text (quoted by the writer when it holds a comma, quote or line break).
    S(&'a str),
    /// A number; a non-finite one is counted.
    F(f64),
    /// A number that may be unavailable (an empty cell).
    O(Option<f64>),
}

/// A CSV file of the figures, through the one CSV writer ([`crate::output::CsvWriter`]: RFC 4180
/// quoting, every row the width of the header). Numbers are written at full precision
/// ([`Precision::Full`]); an unavailable value is an empty cell; a non-finite one is spelled out
/// (`inf`, `NaN`, as [`crate::output::format_number`] does) and counted per column, so that
/// [`CsvTable::warning`] can say so on standard error and in index.html.
pub(crate) struct CsvTable {
    columns: Vec<&'static str>,
    writer: Option<CsvWriter<Vec<u8>>>,
    error: Option<String>,
    non_finite: Vec<usize>,
    rows: usize,
}

impl CsvTable {
    pub(crate) fn new(columns: &[&'static str]) -> Self {
        let (writer, error) = match CsvWriter::new(Vec::new(), columns) {
            Ok(w) => (Some(w), None),
            Err(e) => (None, Some(e.to_string())),
        };
        Self {
            columns: columns.to_vec(),
            writer,
            error,
            non_finite: vec![0; columns.len()],
            rows: 0,
        }
    }

    pub(crate) fn row(&mut self, cells: &[V]) {
        let mut fields = Vec::with_capacity(cells.len());
        for (k, c) in cells.iter().enumerate() {
            let v = match *c {
                V::S(s) => {
                    fields.push(s.to_string());
                    continue;
                }
                V::F(v) => Some(v),
                V::O(v) => v,
            };
            if let (Some(v), Some(n)) = (v, self.non_finite.get_mut(k)) {
                if !v.is_finite() {
                    *n += 1;
                }
            }
            fields.push(format_optional(v, Precision::Full));
        }
        if let Some(w) = self.writer.as_mut() {
            if let Err(e) = w.row(&fields) {
                self.error.get_or_insert(e.to_string());
            }
        }
        self.rows += 1;
    }

    /// A warning naming the file and the columns that got non-finite values, if any did.
    pub(crate) fn warning(&self, file: &Path, why: &str) -> Option<String> {
        let cols: Vec<String> = self
            .columns
            .iter()
            .zip(&self.non_finite)
            .filter(|(_, n)| **n > 0)
            .map(|(c, n)| format!("{c} ({n} of {} rows)", self.rows))
            .collect();
        (!cols.is_empty()).then(|| {
            format!(
                "{}: non-finite values (written as inf or NaN) in {}{why}",
                file_name(file),
                cols.join(", ")
            )
        })
    }

    /// Writes the table to `path` (atomically).
    pub(crate) fn save(&mut self, path: &Path) -> Result<(), RenderError> {
        if let Some(e) = &self.error {
            return Err(RenderError::at(path, e));
        }
        let bytes = self
            .writer
            .take()
            .ok_or_else(|| RenderError::at(path, "the table was already written"))?
            .finish()
            .map_err(|e| RenderError::at(path, e))?;
        crate::output::save_bytes(path, &bytes)
    }
}

/// The file name of `p`, for messages.
pub(crate) fn file_name(p: &Path) -> String {
    p.file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default()
}
