//! Radiance matrix files, as `rmtxop`, `dctimestep` and `rcollate` read them and `gendaymtx`
//! writes them.
//!
//! A Radiance header (Radiance *Reference Manual*, "Radiance file formats": the first line
//! `#?RADIANCE`, then `NAME=value` lines and free text, ended by an empty line) with
//! `NROWS=`, `NCOLS=`, `NCOMP=3`, `FORMAT=ascii|float|double` and, for the binary formats,
//! `BigEndian=0|1` (Radiance `fputendian`; `BYTEORDER=` is read too); then the values row after row,
//! each row its columns in order, each element its R, G and B. ASCII values are separated by
//! white space (skylum writes one element per line and an empty line after each row, as
//! `gendaymtx`); binary values are IEEE 754 in the stated byte order (skylum writes the
//! machine's).

use std::io::{self, Write};

/// How the values are stored.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MatrixFormat {
    /// Text, white-space separated.
    Ascii,
    /// 4-byte IEEE floats.
    Float,
    /// 8-byte IEEE doubles.
    Double,
}

impl MatrixFormat {
    /// The `FORMAT=` name: `ascii`, `float` or `double`.
    pub fn name(&self) -> &'static str {
        match self {
            MatrixFormat::Ascii => "ascii",
            MatrixFormat::Float => "float",
            MatrixFormat::Double => "double",
        }
    }

    /// Reads `ascii`, `float` or `double`.
    pub fn parse(s: &str) -> Option<Self> {
        match s.trim() {
            "ascii" => Some(MatrixFormat::Ascii),
            "float" => Some(MatrixFormat::Float),
            "double" => Some(MatrixFormat::Double),
            _ => None,
        }
    }
}

/// What goes into a matrix header besides the sizes.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct MatrixHeader {
    /// Free lines (the command line, comments); each is written as it is.
    pub lines: Vec<String>,
    /// Site latitude (north) and longitude (**east**) in degrees, for `LATLONG=` as `gendaymtx`
    /// writes it.
    pub latlong: Option<(f64, f64)>,
}

fn header_text(h: &MatrixHeader, rows: usize, cols: usize, format: MatrixFormat) -> String {
    let mut s = String::from("#?RADIANCE\n");
    for l in &h.lines {
        s.push_str(l.trim_end_matches('\n'));
        s.push('\n');
    }
    if let Some((lat, lon)) = h.latlong {
        s.push_str(&format!("LATLONG= {lat:.8} {lon:.8}\n"));
    }
    s.push_str(&format!("NROWS={rows}\nNCOLS={cols}\nNCOMP=3\n"));
    if format != MatrixFormat::Ascii {
        let big = u8::from(cfg!(target_endian = "big"));
        s.push_str(&format!("BigEndian={big}\n"));
    }
    s.push_str(&format!("FORMAT={}\n\n", format.name()));
    s
}

/// Writes a `rows x cols` matrix of RGB elements, `get(row, col)`; rows are formatted in
/// parallel, in batches, and written in order.
///
/// ```
/// use skylum_radiance::matrix::{read_matrix, write_matrix, MatrixFormat, MatrixHeader};
/// let mut buf = Vec::new();
/// write_matrix(&mut buf, &MatrixHeader::default(), 2, 3, MatrixFormat::Float,
///              |r, c| [r as f32, c as f32, 0.5]).unwrap();
/// let m = read_matrix(&buf).unwrap();
/// assert_eq!((m.rows, m.cols), (2, 3));
/// assert_eq!(m.get(1, 2), [1.0, 2.0, 0.5]);
/// ```
pub fn write_matrix<W: Write>(
    w: W,
    header: &MatrixHeader,
    rows: usize,
    cols: usize,
    format: MatrixFormat,
    get: impl Fn(usize, usize) -> [f32; 3] + Sync,
) -> io::Result<()> {
    write_blocks(w, header, rows, cols, format, |r0, r1, c, out| {
        for (o, r) in out.iter_mut().zip(r0..r1) {
            *o = get(r, c);
        }
    })
}

/// As [`write_matrix`], with the elements given a column at a time for a block of rows:
/// `fill(r0, r1, col, out)` puts the elements `(r0..r1, col)` into `out` (for sources stored
/// column by column, such as a sky matrix).
pub fn write_blocks<W: Write>(
    mut w: W,
    header: &MatrixHeader,
    rows: usize,
    cols: usize,
    format: MatrixFormat,
    fill: impl Fn(usize, usize, usize, &mut [[f32; 3]]) + Sync,
) -> io::Result<()> {
    use rayon::prelude::*;
    w.write_all(header_text(header, rows, cols, format).as_bytes())?;
    // Rows in batches. Within a batch, column chunks in parallel, each formatting its part of
    // every row of the batch; then the parts are written row by row.
    let batch = 64;
    let chunk = 512;
    let mut start = 0;
    while start < rows {
        let end = (start + batch).min(rows);
        let parts: Vec<Vec<Vec<u8>>> = (0..cols.div_ceil(chunk))
            .into_par_iter()
            .map(|k| {
                let (c0, c1) = (k * chunk, ((k + 1) * chunk).min(cols));
                let per = match format {
                    MatrixFormat::Float => 12,
                    MatrixFormat::Double => 24,
                    MatrixFormat::Ascii => 48,
                };
                let mut segs: Vec<Vec<u8>> = (start..end)
                    .map(|_| Vec::with_capacity((c1 - c0) * per))
                    .collect();
                let mut vals = vec![[0f32; 3]; end - start];
                for c in c0..c1 {
                    fill(start, end, c, &mut vals);
                    for (seg, v) in segs.iter_mut().zip(&vals) {
                        push(seg, *v, format);
                    }
                }
                segs
            })
            .collect();
        for r in 0..end - start {
            for p in &parts {
                w.write_all(&p[r])?;
            }
            if format == MatrixFormat::Ascii {
                w.write_all(b"\n")?;
            }
        }
        start = end;
    }
    w.flush()
}

#[inline]
fn push(b: &mut Vec<u8>, v: [f32; 3], format: MatrixFormat) {
    match format {
        MatrixFormat::Float => {
            let (x, y, z) = (v[0].to_ne_bytes(), v[1].to_ne_bytes(), v[2].to_ne_bytes());
            b.extend_from_slice(&[
                x[0], x[1], x[2], x[3], y[0], y[1], y[2], y[3], z[0], z[1], z[2], z[3],
            ]);
        }
        MatrixFormat::Double => {
            for x in v {
                b.extend_from_slice(&f64::from(x).to_ne_bytes());
            }
        }
        MatrixFormat::Ascii => {
            use std::io::Write as _;
            let _ = writeln!(b, "{:e} {:e} {:e}", v[0], v[1], v[2]);
        }
    }
}

/// A matrix read back.
#[derive(Debug, Clone, PartialEq)]
pub struct Matrix {
    /// Rows.
    pub rows: usize,
    /// Columns.
    pub cols: usize,
    /// Components per element.
    pub ncomp: usize,
    /// The header lines between `#?RADIANCE` and the empty line.
    pub header: Vec<String>,
    /// The values, row-major, `ncomp` per element.
    pub data: Vec<f64>,
}

impl Matrix {
    /// The first three components of element `(row, col)`.
    pub fn get(&self, row: usize, col: usize) -> [f64; 3] {
        let k = (row * self.cols + col) * self.ncomp;
        [self.data[k], self.data[k + 1], self.data[k + 2]]
    }
}

/// Reads a Radiance matrix (any of the three formats, either byte order) from its bytes.
pub fn read_matrix(bytes: &[u8]) -> Result<Matrix, String> {
    let mut pos = 0;
    let mut header = Vec::new();
    let mut first = true;
    loop {
        let end = bytes[pos..]
            .iter()
            .position(|&b| b == b'\n')
            .ok_or("the header does not end (no empty line)")?;
        let line = String::from_utf8_lossy(&bytes[pos..pos + end]).into_owned();
        pos += end + 1;
        if first {
            if line != "#?RADIANCE" {
                return Err(format!("line 1 is '{line}', expected '#?RADIANCE'"));
            }
            first = false;
            continue;
        }
        if line.is_empty() {
            break;
        }
        header.push(line);
    }
    let val = |key: &str| {
        header
            .iter()
            .rev()
            .find_map(|l| l.strip_prefix(key).map(|v| v.trim().to_string()))
    };
    let num = |key: &str| -> Result<usize, String> {
        val(key)
            .ok_or(format!("no {key} in the header"))?
            .parse::<usize>()
            .map_err(|_| format!("{key} is not a number"))
    };
    let (rows, cols, ncomp) = (num("NROWS=")?, num("NCOLS=")?, num("NCOMP=")?);
    let format = val("FORMAT=")
        .and_then(|f| MatrixFormat::parse(&f))
        .ok_or("FORMAT= is missing or not ascii/float/double")?;
    let big = val("BigEndian=").map_or_else(
        || val("BYTEORDER=").is_some_and(|b| b.eq_ignore_ascii_case("BigEndian")),
        |b| b == "1",
    );
    let n = rows * cols * ncomp;
    let body = &bytes[pos..];
    let data: Vec<f64> = match format {
        MatrixFormat::Ascii => {
            let text = std::str::from_utf8(body).map_err(|_| "ASCII data is not text")?;
            text.split_ascii_whitespace()
                .map(|t| {
                    t.parse::<f64>()
                        .map_err(|_| format!("'{t}' is not a number"))
                })
                .collect::<Result<_, _>>()?
        }
        MatrixFormat::Float => body
            .chunks_exact(4)
            .map(|c| {
                let a = [c[0], c[1], c[2], c[3]];
                f64::from(if big {
                    f32::from_be_bytes(a)
                } else {
                    f32::from_le_bytes(a)
                })
            })
            .collect(),
        MatrixFormat::Double => body
            .chunks_exact(8)
            .map(|c| {
                let a: [u8; 8] = c.try_into().expect("8 bytes");
                if big {
                    f64::from_be_bytes(a)
                } else {
                    f64::from_le_bytes(a)
                }
            })
            .collect(),
    };
    if data.len() != n {
        return Err(format!(
            "{} values for {rows} x {cols} x {ncomp} = {n}",
            data.len()
        ));
    }
    Ok(Matrix {
        rows,
        cols,
        ncomp,
        header,
        data,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_format_reads_back() {
        let get = |r: usize, c: usize| {
            let v = (r * 7 + c) as f32 * 0.37 + 1e-6;
            [v, 2.0 * v, v / 3.0]
        };
        for f in [
            MatrixFormat::Ascii,
            MatrixFormat::Float,
            MatrixFormat::Double,
        ] {
            let mut buf = Vec::new();
            let h = MatrixHeader {
                lines: vec!["skylum daymtx test".into()],
                latlong: Some((39.74, -105.18)),
            };
            write_matrix(&mut buf, &h, 5, 40, f, get).unwrap();
            let m = read_matrix(&buf).unwrap();
            assert_eq!((m.rows, m.cols, m.ncomp), (5, 40, 3));
            assert!(m
                .header
                .iter()
                .any(|l| l == &format!("FORMAT={}", f.name())));
            assert!(m
                .header
                .iter()
                .any(|l| l == "LATLONG= 39.74000000 -105.18000000"));
            for r in 0..5 {
                for c in 0..40 {
                    let got = m.get(r, c).map(|v| v as f32);
                    assert_eq!(got, get(r, c), "{f:?} {r} {c}");
                }
            }
        }
    }

    #[test]
    fn bad_files_are_refused() {
        assert!(
            read_matrix(b"#?RADIANCE\nNROWS=2\nNCOLS=2\nNCOMP=3\nFORMAT=ascii\n\n1 2 3\n")
                .unwrap_err()
                .contains("3 values")
        );
        assert!(read_matrix(b"P6\n").is_err());
    }
}
