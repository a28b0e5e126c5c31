//! One module per subcommand.

pub mod cie_types;
pub mod compare;
pub mod envmap;
pub mod eval;
pub mod figures;
pub mod fit;
pub mod map;
pub mod models;
pub mod physical;
pub mod sun;
pub mod sunlight;
pub mod zenith;

use skylum::diagnostics::{Diagnostic, DiagnosticLog};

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

/// Writes the findings as warnings on standard error.
pub fn warn(log: &DiagnosticLog) {
    for line in log.lines() {
        crate::say!("warning: {line}");
    }
}

/// A finding as JSON.
pub fn diagnostic_json(d: &Diagnostic, count: usize) -> serde_json::Value {
    let mut v = serde_json::json!({
        "kind": d.kind.code(),
        "model": d.model,
        "message": d.message,
        "count": count,
    });
    if let Some(dir) = &d.direction {
        v["zenith_deg"] = dir.zenith().to_degrees().into();
        v["azimuth_deg"] = dir.azimuth().to_degrees().into();
    }
    v
}

/// All findings of a log as a JSON array.
pub fn diagnostics_json(log: &DiagnosticLog) -> serde_json::Value {
    log.entries()
        .iter()
        .map(|(d, n)| diagnostic_json(d, *n))
        .collect::<Vec<_>>()
        .into()
}

/// A model option: `--model SPEC`, parsed and validated.
pub fn parse_model(spec: &str) -> Result<skylum::models::Model, crate::cli_error::CliError> {
    skylum::models::Model::parse(spec)
        .map_err(|e| crate::cli_error::CliError::input(format!("--model {spec}: {e}")))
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
