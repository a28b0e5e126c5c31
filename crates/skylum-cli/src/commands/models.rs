//! `skylum models`: every model with its parameters.

use crate::cli_error::CliError;
use crate::commands::{print, TextFormat};
use skylum::models::catalogue;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Output format: text or json.
    #[arg(long, value_enum, default_value_t = TextFormat::Text)]
    format: TextFormat,
}

pub fn run(args: Args) -> Result<(), CliError> {
    let mut out = String::new();
    match args.format {
        TextFormat::Text => {
            for m in catalogue() {
                out.push_str(&format!("{}\n  {}\n", m.name, m.summary));
                out.push_str(&format!("  source: {}\n", m.source));
                out.push_str(&format!(
                    "  colour: {}\n  example: {}\n  parameters:\n",
                    if m.colour {
                        "yes (x, y)"
                    } else {
                        "no (luminance only)"
                    },
                    m.example
                ));
                if let Some(s) = m.spectra {
                    out.push_str(&format!(
                        "  spectra: {}..{} nm, {}\n",
                        s.first_nm, s.last_nm, s.source
                    ));
                }
                let mut rows = vec![["key", "unit", "default", "valid"].map(String::from)];
                for p in m.params {
                    rows.push([
                        p.key.to_string(),
                        if p.unit.is_empty() { "-" } else { p.unit }.to_string(),
                        p.default.unwrap_or("none").to_string(),
                        p.valid.to_string(),
                    ]);
                }
                let table = crate::commands::text_table(&rows, &[]);
                let mut lines = table.lines();
                if let Some(head) = lines.next() {
                    out.push_str(&format!("    {head}\n"));
                }
                for (p, line) in m.params.iter().zip(lines) {
                    out.push_str(&format!("    {line}\n      {}\n", p.description));
                }
                for n in m.notes {
                    out.push_str(&format!("  note: {n}\n"));
                }
                if let Some(f) = &m.fit {
                    out.push_str(&format!("  fit: {}\n", f.describe()));
                }
                out.push('\n');
            }
        }
        TextFormat::Json => {
            out = crate::commands::json_text(&skylum_render::json::catalogue_json());
        }
    }
    print(&out)
}
