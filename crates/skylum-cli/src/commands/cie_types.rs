//! `skylum cie-types`: the table of the 16 CIE standard general skies.

use crate::cli_error::CliError;
use crate::commands::{print, TextFormat};
use skylum::models::cie::CIE_TYPES;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Output format.
    #[arg(long, value_enum, default_value_t = TextFormat::Text)]
    format: TextFormat,
}

pub fn run(args: Args) -> Result<(), CliError> {
    let out = match args.format {
        TextFormat::Text => {
            let mut s = String::from(
                "CIE 2003 standard general skies (ISO 15469:2004 / CIE S 011/E:2003)\n\
                 type group    a      b      c      d      e    | Kittler-Darula eq. 12: B      C     D     E    | eq. 13: A1     A2\n",
            );
            for t in &CIE_TYPES {
                let (g, i) = (t.gradation(), t.indicatrix());
                let num = |v: Option<f64>| v.map(|v| format!("{v:6.2}")).unwrap_or("     -".into());
                s.push_str(&format!(
                    "{:>4} {:<6} {} {} {} {} {} |",
                    t.number,
                    t.group_label(),
                    num(g.map(|g| g.a)),
                    num(g.map(|g| g.b)),
                    num(i.map(|i| i.c)),
                    num(i.map(|i| i.d)),
                    num(i.map(|i| i.e)),
                ));
                match t.kittler_darula {
                    Some(k) => {
                        s.push_str(&format!(
                            "                     {:6.2} {:5.2} {:5.2} {:6.2} |",
                            k.b, k.c, k.d, k.e
                        ));
                        match k.a1_a2 {
                            Some((a1, a2)) => s.push_str(&format!(" {a1:6.3} {a2:6.3}\n")),
                            None => s.push_str("      -      -\n"),
                        }
                    }
                    None => s.push_str(
                        "   (no Kittler-Darula formula: eq. (6) sky)      |      -      -\n",
                    ),
                }
                s.push_str(&format!("     {}\n", t.description));
                if let Some(k) = t.kittler_darula {
                    s.push_str(&format!("     zenith coefficients: {}\n", k.status));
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
            serde_json::to_string_pretty(&v).expect("json") + "\n"
        }
    };
    print(&out)
}
