//! Reading view directions from CSV (`zenith_deg,azimuth_deg`).

use crate::cli_error::CliError;
use skylum::angles::SkyDirection;
use std::io::Read;

/// One direction as read, with the degrees the user wrote.
#[derive(Debug, Clone, Copy)]
pub struct InputDirection {
    pub zenith_deg: f64,
    pub azimuth_deg: f64,
    pub direction: SkyDirection,
}

/// Reads every row of a CSV with the columns `zenith_deg` and `azimuth_deg` (in any order; other
/// columns are ignored). `source` names the input in messages (a path or `<stdin>`). Every bad
/// row is reported, each with its line number.
pub fn read_directions(reader: impl Read, source: &str) -> Result<Vec<InputDirection>, CliError> {
    let mut rdr = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .comment(Some(b'#'))
        .flexible(true)
        .from_reader(reader);
    let headers = rdr
        .headers()
        .map_err(|e| CliError::input(format!("{source}: cannot read the CSV header: {e}")))?
        .clone();
    let col = |name: &str| headers.iter().position(|h| h == name);
    let (Some(zc), Some(ac)) = (col("zenith_deg"), col("azimuth_deg")) else {
        return Err(CliError::input(format!(
            "{source}:1: the header must name the columns zenith_deg and azimuth_deg (found: {})",
            if headers.is_empty() {
                "nothing".to_string()
            } else {
                headers.iter().collect::<Vec<_>>().join(",")
            }
        )));
    };
    let mut out = Vec::new();
    let mut errors = Vec::new();
    for rec in rdr.records() {
        let rec = match rec {
            Ok(r) => r,
            Err(e) => {
                let line = e.position().map(|p| p.line()).unwrap_or(0);
                errors.push(format!("{source}:{line}: {e}"));
                continue;
            }
        };
        let line = rec.position().map(|p| p.line()).unwrap_or(0);
        let field = |i: usize, name: &str| -> Result<f64, String> {
            let text = rec.get(i).unwrap_or("");
            text.parse::<f64>()
                .map_err(|_| format!("{source}:{line}: {name} = '{text}' is not a number"))
        };
        let parsed = field(zc, "zenith_deg").and_then(|z| {
            field(ac, "azimuth_deg").and_then(|a| {
                SkyDirection::from_degrees(z, a)
                    .map(|d| InputDirection {
                        zenith_deg: z,
                        azimuth_deg: a,
                        direction: d,
                    })
                    .map_err(|e| format!("{source}:{line}: {e}"))
            })
        });
        match parsed {
            Ok(d) => out.push(d),
            Err(e) => errors.push(e),
        }
    }
    if !errors.is_empty() {
        let n = errors.len();
        let mut msg = errors.into_iter().take(20).collect::<Vec<_>>().join("\n  ");
        if n > 20 {
            msg.push_str(&format!("\n  ... and {} more bad rows", n - 20));
        }
        return Err(CliError::input(format!(
            "{n} bad row{} in the directions (each needs zenith_deg in 0..=90 and a finite azimuth_deg):\n  {msg}",
            if n == 1 { "" } else { "s" }
        )));
    }
    Ok(out)
}
