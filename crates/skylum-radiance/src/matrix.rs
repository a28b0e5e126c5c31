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
    /// Bytes of one element (three components): 12 in float, 24 in double, and for ASCII the
    /// 30 of a typical `{:e} {:e} {:e}` line (a planning figure: the exact length varies).
    pub fn element_bytes(&self) -> usize {
        match self {
            Self::Float => 12,
            Self::Double => 24,
            Self::Ascii => 30,
        }
    }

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

pub(crate) fn header_text(
    h: &MatrixHeader,
    rows: usize,
    cols: usize,
    format: MatrixFormat,
) -> String {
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

/// Writes a `rows x cols` matrix of RGB elements, `get(row, col)`, as [`write_blocks`] does.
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
pub fn write_matrix<W: Write + Send>(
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

/// Bytes of output per block of rows in [`write_blocks`] (about; at least one row).
const BLOCK_BYTES: usize = 2 << 20;

/// Writes a `rows x cols` matrix of RGB elements given a column at a time for a block of rows:
/// `fill(r0, r1, col, out)` puts the elements `(r0..r1, col)` into `out` (for sources stored
/// column by column, such as a sky matrix).
///
/// The rows go in blocks of about 2 MB of output. The blocks are encoded in parallel, a wave
/// of one block per thread, into buffers that are reused, and a thread of their own writes
/// them in order while the next wave is encoded: one large `write` per block, no copy through
/// a `BufWriter`. The binary formats are encoded a column at a time straight to each
/// element's place in the block; ASCII a row at a time, an element whose R, G and B are the
/// same formatted once.
pub fn write_blocks<W: Write + Send>(
    mut w: W,
    header: &MatrixHeader,
    rows: usize,
    cols: usize,
    format: MatrixFormat,
    fill: impl Fn(usize, usize, usize, &mut [[f32; 3]]) + Sync,
) -> io::Result<()> {
    w.write_all(header_text(header, rows, cols, format).as_bytes())?;
    // For ASCII an estimate, for the block size only.
    let element = format.element_bytes();
    let per_block = (BLOCK_BYTES / (element * cols).max(1)).clamp(1, rows.max(1));
    let row_bytes = element * cols;
    let encode = |r0: usize, r1: usize, buf: &mut Vec<u8>| match format {
        MatrixFormat::Ascii => {
            buf.clear();
            let mut v = [[0f32; 3]];
            for r in r0..r1 {
                for c in 0..cols {
                    fill(r, r + 1, c, &mut v);
                    push_ascii(buf, v[0]);
                }
                buf.push(b'\n');
            }
        }
        MatrixFormat::Float | MatrixFormat::Double => {
            // Every byte is written below: only the length needs setting.
            buf.resize((r1 - r0) * row_bytes, 0);
            let mut vals = vec![[0f32; 3]; r1 - r0];
            for c in 0..cols {
                fill(r0, r1, c, &mut vals);
                for (i, v) in vals.iter().enumerate() {
                    let at = i * row_bytes + c * element;
                    let o = &mut buf[at..at + element];
                    if format == MatrixFormat::Float {
                        for (o, x) in o.chunks_exact_mut(4).zip(v) {
                            o.copy_from_slice(&x.to_ne_bytes());
                        }
                    } else {
                        for (o, x) in o.chunks_exact_mut(8).zip(v) {
                            o.copy_from_slice(&f64::from(*x).to_ne_bytes());
                        }
                    }
                }
            }
        }
    };
    write_rows(w, rows, per_block, encode)
}

/// Rows `0..rows` in blocks of `per_block`: `encode(r0, r1, buf)` puts rows `r0..r1` into `buf`
/// (a reused buffer, its old contents still there), the blocks of a wave encoded in parallel
/// and written in order by a writer thread while the next wave is encoded. A write error stops
/// the encoding and is returned.
pub(crate) fn write_rows<W: Write + Send>(
    mut w: W,
    rows: usize,
    per_block: usize,
    encode: impl Fn(usize, usize, &mut Vec<u8>) + Sync,
) -> io::Result<()> {
    use rayon::prelude::*;
    use std::sync::mpsc;
    let blocks: Vec<(usize, usize)> = (0..rows)
        .step_by(per_block.max(1))
        .map(|r0| (r0, (r0 + per_block).min(rows)))
        .collect();
    let threads = rayon::current_num_threads().max(1);
    std::thread::scope(|scope| {
        // A wave waits in the channel while the writer writes the one before: at most three
        // waves of buffers besides those coming back.
        let (to_writer, waves) = mpsc::sync_channel::<Vec<Vec<u8>>>(1);
        let (give_back, returned) = mpsc::channel::<Vec<Vec<u8>>>();
        let writer = scope.spawn(move || -> io::Result<()> {
            for wave in waves {
                for b in &wave {
                    w.write_all(b)?;
                }
                // The encoder may have finished; then the buffers are simply dropped.
                let _ = give_back.send(wave);
            }
            w.flush()
        });
        for wave in blocks.chunks(threads) {
            let mut bufs = returned.try_recv().unwrap_or_default();
            bufs.resize_with(wave.len(), Vec::new);
            bufs.truncate(wave.len());
            bufs.par_iter_mut()
                .zip(wave)
                .for_each(|(b, &(r0, r1))| encode(r0, r1, b));
            if to_writer.send(bufs).is_err() {
                break; // the writer stopped on an error, which join gives
            }
        }
        drop(to_writer);
        writer
            .join()
            .unwrap_or_else(|p| std::panic::resume_unwind(p))
    })
}

/// One element in ASCII as `{:e} {:e} {:e}` and a newline; equal components formatted once.
#[inline]
fn push_ascii(b: &mut Vec<u8>, v: [f32; 3]) {
    use std::io::Write as _;
    if v[0].to_bits() == v[1].to_bits() && v[1].to_bits() == v[2].to_bits() {
        push_grey_ascii(b, v[0]);
    } else {
        let _ = writeln!(b, "{:e} {:e} {:e}", v[0], v[1], v[2]);
    }
}

/// Rows of `cols` elements whose R, G and B are each one value of `vals` (row-major) into
/// `buf` (its old contents replaced), in `format`.
pub(crate) fn encode_grey(vals: &[f32], cols: usize, format: MatrixFormat, buf: &mut Vec<u8>) {
    match format {
        MatrixFormat::Float => {
            buf.resize(vals.len() * 12, 0);
            for (o, &x) in buf.chunks_exact_mut(12).zip(vals) {
                let x = x.to_ne_bytes();
                o[..4].copy_from_slice(&x);
                o[4..8].copy_from_slice(&x);
                o[8..].copy_from_slice(&x);
            }
        }
        MatrixFormat::Double => {
            buf.resize(vals.len() * 24, 0);
            for (o, &x) in buf.chunks_exact_mut(24).zip(vals) {
                let x = f64::from(x).to_ne_bytes();
                o[..8].copy_from_slice(&x);
                o[8..16].copy_from_slice(&x);
                o[16..].copy_from_slice(&x);
            }
        }
        MatrixFormat::Ascii => {
            buf.clear();
            for row in vals.chunks_exact(cols.max(1)) {
                for &x in row {
                    push_grey_ascii(buf, x);
                }
                buf.push(b'\n');
            }
        }
    }
}

/// One element whose R, G and B are all `x` in ASCII, as [`push_ascii`] writes it: the value
/// formatted once.
#[inline]
fn push_grey_ascii(b: &mut Vec<u8>, x: f32) {
    use std::io::Write as _;
    if x.to_bits() == 0 {
        b.extend_from_slice(b"0e0 0e0 0e0\n");
        return;
    }
    let start = b.len();
    let _ = write!(b, "{x:e}");
    let end = b.len();
    for _ in 0..2 {
        b.push(b' ');
        b.extend_from_within(start..end);
    }
    b.push(b'\n');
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
