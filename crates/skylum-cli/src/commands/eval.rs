//! `skylum eval`: a model in the directions of a CSV file.
//!
//! The directions are read (and checked) first, within the bounds of
//! [`crate::directions`]; then they are evaluated and written batch by batch, so the output
//! (CSV or JSON) streams and memory stays at the size of the directions read.

use crate::cli_error::CliError;
use crate::commands::{diagnostics_json, json_number, json_optional, parse_model, warn};
use crate::commands::{json_text, PrecisionArg};
use crate::directions::{read_directions, InputDirection, DEFAULT_MAX_ROWS};
use crate::sun_args::SunArgs;
use clap::ValueEnum;
use skylum::angles::Sun;
use skylum::diagnostics::DiagnosticLog;
use skylum::field::{evaluate_degrees, Columns};
use skylum::models::Sky;
use skylum::sample::SkySample;
use skylum_render::output::{format_number, CsvWriter, Precision};
use std::io::Write;
use std::path::PathBuf;

#[derive(clap::Args, Debug)]
#[command(after_help = "\
Output columns: zenith_deg, azimuth_deg (echoed exactly as read), gamma_deg (angle to the sun),
luminance (cd/m^2; empty, or null in JSON, for a relative-only model), relative (L / Lz), x, y
(CIE 1931 chromaticity; empty or null without colour). Computed numbers are printed at
--precision; NaN, inf and -inf are spelled out (in JSON as the strings \"NaN\", \"inf\", \"-inf\",
so that null only ever means \"not available\").

Input: CSV with a header naming zenith_deg and azimuth_deg (any order, other columns ignored).
Blank lines and lines starting with # are skipped, as is a UTF-8 byte-order mark. Bounded: a
line holds at most 65536 bytes, at most --max-rows lines are read, and the rows must fit in
--memory-limit; an endless stream such as /dev/zero ends with an error at the bound.")]
pub struct Args {
    /// The model, as NAME[:key=value,...], e.g. preetham:T=2.4 (see `skylum models`).
    #[arg(long, value_name = "SPEC")]
    model: String,
    #[command(flatten)]
    sun: SunArgs,
    /// CSV with a header naming zenith_deg and azimuth_deg; standard input when not given.
    #[arg(long, value_name = "FILE")]
    directions: Option<PathBuf>,
    /// Output format: csv or json.
    #[arg(long, value_enum, default_value_t = Format::Csv)]
    format: Format,
    /// The most input lines read (rows, comments and blank lines); more is refused.
    #[arg(long = "max-rows", value_name = "N", default_value_t = DEFAULT_MAX_ROWS)]
    max_rows: u64,
    #[command(flatten)]
    precision: PrecisionArg,
    /// Add spectral radiance columns L_<nm> (W m^-2 sr^-1 nm^-1) at these wavelengths:
    /// 450,550,650 or 380..780:10 (models with spectra: physical, physical-fast, preetham, hosek).
    #[arg(long, value_name = "NM")]
    spectral: Option<String>,
}

#[derive(Clone, Copy, Debug, ValueEnum)]
enum Format {
    Csv,
    Json,
}

/// The columns of `eval`'s output.
pub const COLUMNS: [&str; 7] = skylum_render::output::EVAL_COLUMNS;

fn out_err(e: std::io::Error) -> CliError {
    CliError::io("writing to standard output", e)
}

pub fn run(args: Args) -> Result<(), CliError> {
    let model = crate::cache::attach_if_cached(parse_model(&args.model)?);
    let sun = args.sun.sun()?;
    let nms = match &args.spectral {
        Some(t) => crate::spectral_args::parse(t)?,
        None => Vec::new(),
    };
    if !nms.is_empty() {
        crate::spectral_args::check(model.name(), &nms)?;
    }
    let mut columns: Vec<String> = COLUMNS.iter().map(|c| c.to_string()).collect();
    columns.extend(nms.iter().map(|&nm| crate::spectral_args::column(nm)));
    let sky = model.sky(sun)?;
    if args.max_rows == 0 {
        return Err(CliError::input("--max-rows 0: expected at least 1"));
    }
    let input = match &args.directions {
        Some(path) => {
            if path.is_dir() {
                return Err(CliError::input(format!(
                    "--directions {}: is a folder; give a CSV file",
                    path.display()
                )));
            }
            let f = std::fs::File::open(path).map_err(|e| {
                CliError::input(format!("--directions {}: cannot open: {e}", path.display()))
            })?;
            read_directions(f, &path.display().to_string(), args.max_rows)?
        }
        None => {
            use std::io::IsTerminal;
            let stdin = std::io::stdin();
            if stdin.is_terminal() {
                crate::say!(
                    "reading directions (CSV: zenith_deg,azimuth_deg) from the terminal; end with Ctrl-D"
                );
            }
            read_directions(stdin.lock(), "<stdin>", args.max_rows)?
        }
    };
    let p = args.precision.precision;
    let mut log = DiagnosticLog::new();
    log.extend(sky.diagnostics());
    let mut out = std::io::BufWriter::with_capacity(1 << 16, std::io::stdout().lock());
    let threads = std::thread::available_parallelism()
        .map(|n| n.get())
        .unwrap_or(1)
        .clamp(1, 8);
    let chunks = input.chunks(CHUNK);
    match args.format {
        Format::Csv => {
            let mut w = CsvWriter::new(&mut out, &columns).map_err(out_err)?;
            for chunk in chunks {
                for row in rows_of(&sky, chunk, p, threads, &mut log, &nms) {
                    w.row(row).map_err(out_err)?;
                }
            }
            w.finish().map_err(out_err)?;
        }
        Format::Json => {
            let z = sky.zenith();
            let head = [
                ("model", serde_json::Value::from(model.spec())),
                (
                    "sun_zenith_deg",
                    json_number(crate::sun_args::degrees(sun.zenith()), p),
                ),
                (
                    "sun_azimuth_deg",
                    json_number(crate::sun_args::degrees(sun.azimuth()), p),
                ),
                ("zenith_luminance", json_optional(z.luminance, p)),
            ];
            out.write_all(b"{\n").map_err(out_err)?;
            for (k, v) in head {
                writeln!(out, "  \"{k}\": {v},").map_err(out_err)?;
            }
            out.write_all(b"  \"samples\": [").map_err(out_err)?;
            let mut first = true;
            let mut line = String::new();
            for chunk in chunks {
                for row in rows_of(&sky, chunk, p, threads, &mut log, &nms) {
                    line.clear();
                    line.push_str(if first { "\n    {" } else { ",\n    {" });
                    first = false;
                    // The keys in the order of the CSV columns; the numbers exactly as in the
                    // CSV (format_number's spellings are JSON numbers), non-finite ones as
                    // strings, an empty (not available) field as null.
                    for (i, (k, v)) in columns.iter().zip(&row).enumerate() {
                        if i > 0 {
                            line.push_str(", ");
                        }
                        line.push('"');
                        line.push_str(k);
                        line.push_str("\": ");
                        match v.as_str() {
                            "" => line.push_str("null"),
                            "NaN" | "inf" | "-inf" => {
                                line.push('"');
                                line.push_str(v);
                                line.push('"');
                            }
                            num => line.push_str(num),
                        }
                    }
                    line.push('}');
                    out.write_all(line.as_bytes()).map_err(out_err)?;
                }
            }
            let diags = json_text(&diagnostics_json(&log));
            let diags = diags.trim_end().replace('\n', "\n  ");
            write!(
                out,
                "{}],\n  \"diagnostics\": {diags}\n}}\n",
                if first { "" } else { "\n  " }
            )
            .map_err(out_err)?;
        }
    }
    out.flush().map_err(out_err)?;
    drop(out);
    warn(&log);
    Ok(())
}

/// Rows evaluated and formatted per batch (the output streams batch by batch).
const CHUNK: usize = 1 << 15;

/// One output row as text: the direction as read (full precision: it is the user's own
/// number), then what the sky gives there at `p`; empty where a value is not available.
fn row_of(sun: Sun, d: &InputDirection, s: &SkySample, p: Precision) -> [String; 7] {
    skylum_render::output::eval_row(sun, d.zenith_deg, d.azimuth_deg, &d.direction, s, p)
}

/// The rows of one batch in input order. The sky is evaluated through the bulk path (the model
/// matched once, the directions in parallel), as the Python package's `Sky.eval` does, so both
/// give the same bits; the rows are formatted on `threads` threads. The batch's findings about
/// directions are merged into `log` (the sky's own findings are in it once, from the start).
fn rows_of(
    sky: &Sky,
    chunk: &[InputDirection],
    p: Precision,
    threads: usize,
    log: &mut DiagnosticLog,
    nms: &[f64],
) -> Vec<Vec<String>> {
    // The degrees as read, through the function `Sky.eval` calls (so the same bits), the
    // per-direction check inside its pass.
    let zenith: Vec<f64> = chunk.iter().map(|d| d.zenith_deg).collect();
    let azimuth: Vec<f64> = chunk.iter().map(|d| d.azimuth_deg).collect();
    let n = chunk.len();
    let (mut l, mut r, mut x, mut y) = (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let columns = Columns {
        luminance: &mut l,
        relative: &mut r,
        x: &mut x,
        y: &mut y,
    };
    let mut found =
        evaluate_degrees(sky, &zenith, &azimuth, columns).expect("directions validated when read");
    found.retain(|d| d.direction.is_some());
    log.merge(found);
    // What is available comes from the sky, not from the values: the bulk path stores "not
    // available" as NaN, and a NaN luminance of an absolute sky must print as NaN, not as empty.
    let available = sky.availability();
    let samples: Vec<SkySample> = (0..n)
        .map(|k| {
            skylum::field::BulkSample {
                relative: r[k],
                luminance: l[k],
                x: x[k],
                y: y[k],
            }
            .sample_of(available)
        })
        .collect();
    let sun = sky.sun();
    // The row, and the spectral radiance columns (each direction's own ray march) if asked.
    let full_row = move |d: &InputDirection, s: &SkySample| -> Vec<String> {
        let mut r = row_of(sun, d, s, p).to_vec();
        if !nms.is_empty() {
            r.extend(
                crate::spectral_args::values(sky, &d.direction, nms)
                    .into_iter()
                    .map(|v| format_number(v, p)),
            );
        }
        r
    };
    if threads == 1 || (chunk.len() < 1024 && nms.is_empty()) {
        return chunk
            .iter()
            .zip(&samples)
            .map(|(d, s)| full_row(d, s))
            .collect();
    }
    let part = chunk.len().div_ceil(threads).max(1);
    let full_row = &full_row;
    let parts: Vec<Vec<Vec<String>>> = std::thread::scope(|scope| {
        let handles: Vec<_> = chunk
            .chunks(part)
            .zip(samples.chunks(part))
            .map(|(piece, smp)| {
                scope.spawn(move || piece.iter().zip(smp).map(|(d, s)| full_row(d, s)).collect())
            })
            .collect();
        handles
            .into_iter()
            .map(|h| match h.join() {
                Ok(r) => r,
                Err(panic) => std::panic::resume_unwind(panic),
            })
            .collect()
    });
    parts.into_iter().flatten().collect()
}
