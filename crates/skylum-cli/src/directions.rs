//! Reading view directions from CSV (`zenith_deg,azimuth_deg`).
//!
//! The file is read line by line: a UTF-8 byte-order mark is skipped, blank and whitespace-only
//! lines and comment lines (first non-blank character `#`, with or without a final newline) are
//! not rows, and what is read is bounded, so an endless stream (`/dev/zero`, `yes`) ends with an
//! error at the bound instead of growing without limit:
//!
//! - a line may hold at most [`MAX_LINE_BYTES`] bytes;
//! - at most `max_rows` lines are read (rows, comments and blank lines alike; `eval --max-rows`),
//!   and the rows must fit in the memory limit ([`crate::limits`]).

use crate::cli_error::CliError;
use skylum::angles::SkyDirection;
use std::io::{BufRead, Read};

/// The longest line accepted, in bytes. No directions row comes near it; a stream without
/// newlines (a binary file, `/dev/zero`) hits it at once.
pub const MAX_LINE_BYTES: usize = 64 * 1024;

/// The default of `eval --max-rows`: lines read at most.
pub const DEFAULT_MAX_ROWS: u64 = 10_000_000;

/// One direction as read, with the degrees the user wrote.
#[derive(Debug, Clone, Copy)]
pub struct InputDirection {
    pub zenith_deg: f64,
    pub azimuth_deg: f64,
    pub direction: SkyDirection,
}

/// Splits one CSV line into fields (RFC 4180: a field in double quotes may hold commas, `""` is a
/// quote), each trimmed of blanks outside the quotes. A quote left open is an error.
fn split_fields(line: &str) -> Result<Vec<String>, String> {
    let mut fields = Vec::new();
    let mut cur = String::new();
    let mut chars = line.chars().peekable();
    loop {
        // One field.
        while chars.peek().is_some_and(|c| *c == ' ' || *c == '\t') {
            chars.next();
        }
        if chars.peek() == Some(&'"') {
            chars.next();
            let mut closed = false;
            while let Some(c) = chars.next() {
                if c == '"' {
                    if chars.peek() == Some(&'"') {
                        chars.next();
                        cur.push('"');
                    } else {
                        closed = true;
                        break;
                    }
                } else {
                    cur.push(c);
                }
            }
            if !closed {
                return Err("a quoted field is not closed on its line".into());
            }
            while chars.peek().is_some_and(|c| *c == ' ' || *c == '\t') {
                chars.next();
            }
            match chars.peek() {
                None | Some(',') => {}
                Some(c) => return Err(format!("'{c}' after a closing quote")),
            }
        } else {
            while let Some(&c) = chars.peek() {
                if c == ',' {
                    break;
                }
                cur.push(c);
                chars.next();
            }
            let t = cur.trim_end().len();
            cur.truncate(t);
        }
        fields.push(std::mem::take(&mut cur));
        match chars.next() {
            Some(',') => continue,
            _ => break,
        }
    }
    Ok(fields)
}

/// Reads the next line (without its terminator) into `buf`, at most [`MAX_LINE_BYTES`] bytes.
/// `Ok(false)` at the end of the input.
fn next_line(
    reader: &mut impl BufRead,
    buf: &mut Vec<u8>,
    source: &str,
    line: u64,
) -> Result<bool, CliError> {
    buf.clear();
    let n = reader
        .by_ref()
        .take(MAX_LINE_BYTES as u64 + 1)
        .read_until(b'\n', buf)
        .map_err(|e| CliError::input(format!("{source}:{line}: cannot read: {e}")))?;
    if n == 0 {
        return Ok(false);
    }
    if buf.last() == Some(&b'\n') {
        buf.pop();
        if buf.last() == Some(&b'\r') {
            buf.pop();
        }
    } else if buf.len() > MAX_LINE_BYTES {
        return Err(CliError::input(format!(
            "{source}:{line}: the line is longer than {MAX_LINE_BYTES} bytes, the most a \
             directions row may hold: not a directions CSV (a binary file, or an endless stream \
             such as /dev/zero?)"
        )));
    }
    Ok(true)
}

/// Reads every row of a CSV with the columns `zenith_deg` and `azimuth_deg` (in any order; other
/// columns are ignored). `source` names the input in messages (a path or `<stdin>`). Every bad
/// row is reported, each with its line number. At most `max_rows` lines are read (see the module
/// docs); more is an error naming the bound and how to raise it.
pub fn read_directions(
    reader: impl Read,
    source: &str,
    max_rows: u64,
) -> Result<Vec<InputDirection>, CliError> {
    let mut reader = std::io::BufReader::with_capacity(1 << 16, reader);
    let row_bytes = std::mem::size_of::<InputDirection>() as u64;
    let memory_rows = crate::limits::memory_limit() / row_bytes;
    let max_lines = max_rows.min(memory_rows);
    let mut buf = Vec::new();
    let mut line = 0u64;
    let mut header: Option<(usize, usize, usize)> = None; // (zenith col, azimuth col, width)
    let mut out = Vec::new();
    let mut errors = Vec::new();
    let mut n_errors = 0usize;
    loop {
        if line >= max_lines {
            // One more line would pass the bound: is there one?
            if next_line(&mut reader, &mut buf, source, line + 1)? {
                return Err(if max_lines == max_rows {
                    CliError::input(format!(
                        "{source}: more than {max_rows} lines, the most eval reads (--max-rows \
                         {max_rows}); raise the bound with --max-rows N, or split the input"
                    ))
                } else {
                    CliError::input(format!(
                        "{source}: more than {max_lines} lines: the directions ({row_bytes} \
                         bytes each) would pass the memory limit of {}; raise it with \
                         --memory-limit SIZE (or {}=SIZE), or split the input",
                        crate::limits::format_bytes(crate::limits::memory_limit()),
                        crate::limits::MEMORY_LIMIT_ENV
                    ))
                });
            }
            break;
        }
        if !next_line(&mut reader, &mut buf, source, line + 1)? {
            break;
        }
        line += 1;
        let mut bytes = buf.as_slice();
        if line == 1 {
            bytes = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes);
        }
        let Ok(text) = std::str::from_utf8(bytes) else {
            if header.is_none() {
                return Err(CliError::input(format!(
                    "{source}:{line}: not UTF-8 text: not a directions CSV"
                )));
            }
            n_errors += 1;
            if errors.len() < 20 {
                errors.push(format!("{source}:{line}: not UTF-8 text"));
            }
            continue;
        };
        let t = text.trim();
        if t.is_empty() || t.starts_with('#') {
            continue;
        }
        let fields = match split_fields(text) {
            Ok(f) => f,
            Err(e) => {
                if header.is_none() {
                    return Err(CliError::input(format!(
                        "{source}:{line}: cannot read the CSV header: {e}"
                    )));
                }
                n_errors += 1;
                if errors.len() < 20 {
                    errors.push(format!("{source}:{line}: {e}"));
                }
                continue;
            }
        };
        let Some((zc, ac, _)) = header else {
            let col = |name: &str| fields.iter().position(|h| h == name);
            let (Some(zc), Some(ac)) = (col("zenith_deg"), col("azimuth_deg")) else {
                return Err(CliError::input(format!(
                    "{source}:{line}: the header must name the columns zenith_deg and \
                     azimuth_deg (found: {})",
                    fields.join(",")
                )));
            };
            header = Some((zc, ac, fields.len()));
            continue;
        };
        let field = |i: usize, name: &str| -> Result<f64, String> {
            let Some(text) = fields.get(i) else {
                return Err(format!(
                    "{source}:{line}: {} field{} where the header names {name} in column {}",
                    fields.len(),
                    if fields.len() == 1 { "" } else { "s" },
                    i + 1
                ));
            };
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
            Err(e) => {
                n_errors += 1;
                if errors.len() < 20 {
                    errors.push(e);
                }
            }
        }
    }
    if header.is_none() {
        return Err(CliError::input(format!(
            "{source}:{}: no CSV header: the first line that is not blank or a comment must \
             name the columns zenith_deg and azimuth_deg",
            line.max(1)
        )));
    }
    if n_errors > 0 {
        let mut msg = errors.join("\n  ");
        if n_errors > 20 {
            msg.push_str(&format!("\n  ... and {} more bad rows", n_errors - 20));
        }
        return Err(CliError::input(format!(
            "{n_errors} bad row{} in the directions (each needs zenith_deg in 0..=90 and a finite azimuth_deg):\n  {msg}",
            if n_errors == 1 { "" } else { "s" }
        )));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn read(s: &str) -> Result<Vec<InputDirection>, CliError> {
        read_directions(s.as_bytes(), "<t>", DEFAULT_MAX_ROWS)
    }

    #[test]
    fn fields_split_as_rfc_4180() {
        assert_eq!(split_fields("1, 2 ,3").unwrap(), ["1", "2", "3"]);
        assert_eq!(
            split_fields("\"a,b\", \"x\"\"y\" ").unwrap(),
            ["a,b", "x\"y"]
        );
        assert_eq!(split_fields("").unwrap(), [""]);
        assert_eq!(split_fields("1,").unwrap(), ["1", ""]);
        assert!(split_fields("\"open").is_err());
        assert!(split_fields("\"a\"b").is_err());
    }

    #[test]
    fn comments_blank_lines_and_a_bom_are_not_rows() {
        let d = read("\u{feff}# made by hand\nzenith_deg,azimuth_deg\r\n10,20\n   \n\t\n# tail")
            .unwrap();
        assert_eq!(d.len(), 1);
        assert_eq!((d[0].zenith_deg, d[0].azimuth_deg), (10.0, 20.0));
        let d = read("zenith_deg,azimuth_deg\n10,20\n  # indented comment, no newline").unwrap();
        assert_eq!(d.len(), 1);
        let d = read("azimuth_deg,\"zenith_deg\",note\n5,\"7\",\"a, b\"\n").unwrap();
        assert_eq!((d[0].zenith_deg, d[0].azimuth_deg), (7.0, 5.0));
    }

    #[test]
    fn bad_rows_carry_their_line() {
        let e = read("zenith_deg,azimuth_deg\n\n10,20\n95,0\n1\n").unwrap_err();
        let m = e.to_string();
        assert!(m.contains("2 bad rows"), "{m}");
        assert!(m.contains("<t>:4:"), "{m}");
        assert!(m.contains("<t>:5: 1 field where"), "{m}");
        assert!(read("").unwrap_err().to_string().contains("no CSV header"));
        assert!(read("# only\n\n")
            .unwrap_err()
            .to_string()
            .contains("<t>:2: no CSV header"));
    }

    #[test]
    fn endless_input_ends_at_the_bound() {
        let zeros = std::io::repeat(0).take(1 << 30);
        let m = read_directions(zeros, "/dev/zero", DEFAULT_MAX_ROWS)
            .unwrap_err()
            .to_string();
        assert!(
            m.contains("/dev/zero:1: the line is longer than 65536 bytes"),
            "{m}"
        );
        let yes = std::io::repeat(b'\n').take(1 << 30);
        let m = read_directions(yes, "<stdin>", 1000)
            .unwrap_err()
            .to_string();
        assert!(m.contains("more than 1000 lines"), "{m}");
        assert!(m.contains("--max-rows"), "{m}");
        // Exactly at the bound is fine.
        let ok = "zenith_deg,azimuth_deg\n1,2\n3,4\n";
        assert_eq!(read_directions(ok.as_bytes(), "<t>", 3).unwrap().len(), 2);
    }
}
