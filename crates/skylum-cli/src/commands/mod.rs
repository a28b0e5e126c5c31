//! One module per subcommand.

pub mod cie_types;
pub mod compare;
pub mod daymtx;
pub mod envmap;
pub mod eval;
pub mod figures;
pub mod fit;
pub mod map;
pub mod models;
pub mod physical;
pub mod radiance;
pub mod report;
pub mod sun;
pub mod sunlight;
pub mod view;
pub mod zenith;

use skylum::diagnostics::DiagnosticLog;
use skylum_render::output::Precision;

/// Output format of the commands that print a report: human-readable text or JSON.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum TextFormat {
    /// Text for people.
    Text,
    /// JSON for programs.
    Json,
}

/// Writes a command's output to standard output.
pub fn print(out: &str) -> Result<(), crate::cli_error::CliError> {
    use std::io::Write;
    std::io::stdout()
        .write_all(out.as_bytes())
        .map_err(|e| crate::cli_error::CliError::io("writing to standard output", e))
}

/// `--precision DIGITS|full`: how numbers are printed (shared by every command that prints
/// computed numbers).
#[derive(clap::Args, Debug, Clone, Copy)]
pub struct PrecisionArg {
    /// Digits of the numbers printed: significant digits, 1..=17, or `full` (the shortest decimal
    /// that reads back as the same 64-bit number). Not-finite values print as NaN, inf, -inf.
    #[arg(
        long,
        value_name = "DIGITS|full",
        default_value = "8",
        value_parser = parse_precision
    )]
    pub precision: Precision,
}

/// Parses `--precision` ([`skylum_render::options::precision`]).
pub fn parse_precision(text: &str) -> Result<Precision, String> {
    skylum_render::options::precision(text)
}

pub use skylum_render::json::{diagnostics_json, json_number, json_optional};

/// JSON as text, pretty-printed, with a final newline.
pub fn json_text(v: &serde_json::Value) -> String {
    // Serialising a `Value` cannot fail (its map keys are strings).
    serde_json::to_string_pretty(v).unwrap_or_default() + "\n"
}

/// Rows of text cells as an aligned table: each column as wide as its widest cell (counted in
/// characters), two spaces between columns, the columns in `right` aligned right (numbers), the
/// others left; no trailing blanks. Every line ends with a newline.
pub fn text_table<R: AsRef<[String]>>(rows: &[R], right: &[usize]) -> String {
    let ncols = rows.iter().map(|r| r.as_ref().len()).max().unwrap_or(0);
    let mut widths = vec![0usize; ncols];
    for r in rows {
        for (i, c) in r.as_ref().iter().enumerate() {
            widths[i] = widths[i].max(c.chars().count());
        }
    }
    let mut out = String::new();
    for r in rows {
        let cells = r.as_ref();
        let mut line = String::new();
        for (i, c) in cells.iter().enumerate() {
            if i > 0 {
                line.push_str("  ");
            }
            let pad = widths[i] - c.chars().count();
            if right.contains(&i) {
                line.push_str(&" ".repeat(pad));
                line.push_str(c);
            } else {
                line.push_str(c);
                if i + 1 < cells.len() {
                    line.push_str(&" ".repeat(pad));
                }
            }
        }
        out.push_str(line.trim_end());
        out.push('\n');
    }
    out
}

/// Writes the findings as warnings on standard error.
pub fn warn(log: &DiagnosticLog) {
    for line in log.lines() {
        crate::say!("warning: {line}");
    }
}

/// A model option: `--model SPEC`, parsed and validated.
pub fn parse_model(spec: &str) -> Result<skylum::models::Model, crate::cli_error::CliError> {
    Ok(skylum_render::options::model("--model", spec)?)
}

/// Checks, before any work, that an output PNG can be written: the name ends in `.png`, its
/// folder exists and takes a new file (status 2 otherwise; `flag` names the option).
pub fn check_png(flag: &str, path: &std::path::Path) -> Result<(), crate::cli_error::CliError> {
    check_output_file(flag, path, &["png"])
}

/// Checks, before any work, that `path` ends in one of `extensions` and can be written (its
/// folder exists and takes a new file): status 2 otherwise, the message starting with `flag`.
pub fn check_output_file(
    flag: &str,
    path: &std::path::Path,
    extensions: &[&str],
) -> Result<(), crate::cli_error::CliError> {
    use skylum_render::output::{check_extension, check_output};
    check_extension(flag, path, extensions).map_err(crate::cli_error::CliError::input)?;
    check_output(flag, path).map_err(crate::cli_error::CliError::input)
}

/// `FILE.ext`, or `FILE-z<zenith>.ext` when there are several targets.
pub fn numbered(path: &std::path::Path, many: bool, zenith_deg: f64) -> std::path::PathBuf {
    if !many {
        return path.to_path_buf();
    }
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let ext = path
        .extension()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    path.with_file_name(format!("{stem}-z{zenith_deg}.{ext}"))
}
