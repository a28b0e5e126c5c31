//! `skylum cie-types`: the table of the 16 CIE standard general skies.

use crate::cli_error::CliError;
use crate::commands::{print, TextFormat};
use skylum::models::cie::CIE_TYPES;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Output format: text or json.
    #[arg(long, value_enum, default_value_t = TextFormat::Text)]
    format: TextFormat,
}

pub fn run(args: Args) -> Result<(), CliError> {
    let out = match args.format {
        TextFormat::Text => {
            let num = |v: Option<f64>, d: usize| {
                v.map(|v| format!("{v:.d$}")).unwrap_or_else(|| "-".into())
            };
            let mut rows: Vec<Vec<String>> = vec![[
                "type",
                "group",
                "a",
                "b",
                "c",
                "d",
                "e",
                "|",
                "KD eq. 12: B",
                "C",
                "D",
                "E",
                "|",
                "eq. 13: A1",
                "A2",
            ]
            .iter()
            .map(|h| h.to_string())
            .collect()];
            for t in &CIE_TYPES {
                let (g, i) = (t.gradation(), t.indicatrix());
                let k = t.kittler_darula;
                rows.push(vec![
                    t.number.to_string(),
                    t.group_label().to_string(),
                    num(g.map(|g| g.a), 2),
                    num(g.map(|g| g.b), 2),
                    num(i.map(|i| i.c), 2),
                    num(i.map(|i| i.d), 2),
                    num(i.map(|i| i.e), 2),
                    "|".into(),
                    num(k.map(|k| k.b), 2),
                    num(k.map(|k| k.c), 2),
                    num(k.map(|k| k.d), 2),
                    num(k.map(|k| k.e), 2),
                    "|".into(),
                    num(k.and_then(|k| k.a1_a2).map(|a| a.0), 3),
                    num(k.and_then(|k| k.a1_a2).map(|a| a.1), 3),
                ]);
            }
            let numeric: Vec<usize> = (0..15).filter(|&c| c != 1 && c != 7 && c != 12).collect();
            let table = crate::commands::text_table(&rows, &numeric);
            let mut lines = table.lines();
            let mut s = String::from(
                "CIE 2003 standard general skies (ISO 15469:2004 / CIE S 011/E:2003)\n",
            );
            if let Some(head) = lines.next() {
                s.push_str(head);
                s.push('\n');
            }
            for (t, line) in CIE_TYPES.iter().zip(lines) {
                s.push_str(line);
                s.push('\n');
                s.push_str(&format!("     {}\n", t.description));
                match t.kittler_darula {
                    Some(k) => s.push_str(&format!("     zenith coefficients: {}\n", k.status)),
                    None => s.push_str("     no Kittler-Darula formula: eq. (6) sky\n"),
                }
            }
            s.push_str(
                "\nType 16: L/Lz = (1 + 2 cos Z) / 3 (Moon & Spencer 1942; the review's eq. (6)).\n\
                 Kittler-Darula A1, A2 are published for types 11-13 only, so Tv= works for those.\n\
                 Status tags: [S] quoted from a source (Darula & Kittler, CIE General Sky Standard\n\
                 Defining Luminance Distributions, eSim 2002, table 2); [R] no primary source\n\
                 found, checked against the exact integral of the ISO relative distribution\n\
                 (Lz/Dv = 1 / integral of (L/Lz) cos Z over the sky), which `cie:type=N,Dv=...`\n\
                 uses by default.\n",
            );
            s
        }
        TextFormat::Json => {
            let v: Vec<_> = CIE_TYPES
                .iter()
                .map(|t| {
                    serde_json::json!({
                        "type": t.number,
                        "groups": t.group_label(),
                        "description": t.description,
                        "a": t.gradation().map(|g| g.a),
                        "b": t.gradation().map(|g| g.b),
                        "c": t.indicatrix().map(|i| i.c),
                        "d": t.indicatrix().map(|i| i.d),
                        "e": t.indicatrix().map(|i| i.e),
                        "kittler_darula": t.kittler_darula.map(|k| serde_json::json!({
                            "B": k.b, "C": k.c, "D": k.d, "E": k.e,
                            "A1": k.a1_a2.map(|a| a.0), "A2": k.a1_a2.map(|a| a.1),
                            "status": k.status,
                        })),
                    })
                })
                .collect();
            crate::commands::json_text(&serde_json::Value::from(v))
        }
    };
    print(&out)
}
