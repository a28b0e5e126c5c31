//! The format of `physical-fast`'s data (`crates/skylum/data/physical-fast/physical-fast.bin`)
//! and its reading.
//!
//! A text header (UTF-8 lines, ended by an empty line) records what the data is: the format
//! version, the physical sky's tables version, solver resolution and the grid
//! ([`super::sweep::SweepBlock::physics_key`]), the commands that made it, the ranks, and the
//! fit's error per block. Then, per sun node of the grid, a block: a `u64` length and the
//! block's bytes ([`FastData::block_section`]): for single scattering by air, by aerosol and
//! multiple scattering the coefficients `U` and basis skies `V` ([`QMatrix`] each), the ground's
//! irradiance, and (block 0) the albedo law's response and the spherical albedo (`u32` count,
//! `f32` values). All numbers little-endian.

use super::grid::{Grid, GROUPS, NA, NV};
use super::make::DataBlock;
use super::sweep::SweepBlock;
use crate::error::Error;
use crate::models::physical::atmosphere::N_BANDS;

/// Version of the data format.
pub const DATA_VERSION: u32 = 1;

/// Ranks of the fits of a sun node (single scattering by air, by aerosol, multiple
/// scattering): higher toward the horizon, where the sky's shape changes most with the aerosol
/// (the sun's long path), chosen so that every node's fit leaves about 1e-3 RMS or less.
pub fn ranks(sun_zenith_deg: f64) -> [usize; 3] {
    match sun_zenith_deg {
        z if z <= 45.0 => [12, 12, 16],
        z if z <= 78.0 => [16, 16, 16],
        z if z <= 84.0 => [24, 24, 24],
        _ => [32, 32, 24],
    }
}

/// The commands that make the data (recorded in its header).
pub const MADE_BY: &str = "skylum physical sweep --fast --shard I/N --out SWEEP (any N); \
                           skylum physical fast-data --sweep SWEEP --output FILE";

/// A matrix stored as 16-bit integers with one scale per row: `value = q * scale`, `scale =
/// max |row| / 32767` (relative rounding at most 1.5e-5 of the row's largest value).
#[derive(Debug, Clone, PartialEq)]
pub struct QMatrix {
    /// Rows.
    pub rows: usize,
    /// Columns.
    pub cols: usize,
    /// Per row.
    pub scales: Vec<f32>,
    /// Row-major.
    pub q: Vec<i16>,
}

impl QMatrix {
    /// Quantises a row-major `rows x cols` matrix.
    pub fn quantise(x: &[f64], rows: usize, cols: usize) -> Self {
        let mut scales = Vec::with_capacity(rows);
        let mut q = Vec::with_capacity(rows * cols);
        for i in 0..rows {
            let row = &x[i * cols..(i + 1) * cols];
            let big = row.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            let s = (big / 32767.0) as f32;
            scales.push(s);
            for &v in row {
                q.push(if s > 0.0 {
                    (v / s as f64).round().clamp(-32767.0, 32767.0) as i16
                } else {
                    0
                });
            }
        }
        Self { rows, cols, scales, q }
    }

    /// The values.
    pub fn values(&self) -> Vec<f32> {
        self.q
            .iter()
            .enumerate()
            .map(|(k, &v)| v as f32 * self.scales[k / self.cols.max(1)])
            .collect()
    }

    fn write(&self, out: &mut Vec<u8>) {
        out.extend((self.rows as u32).to_le_bytes());
        out.extend((self.cols as u32).to_le_bytes());
        for s in &self.scales {
            out.extend(s.to_le_bytes());
        }
        for v in &self.q {
            out.extend(v.to_le_bytes());
        }
    }

    fn read(r: &mut Reader<'_>) -> Result<Self, Error> {
        let rows = r.u32()? as usize;
        let cols = r.u32()? as usize;
        let scales = (0..rows).map(|_| r.f32()).collect::<Result<_, _>>()?;
        let n = rows.checked_mul(cols).ok_or_else(|| r.bad("matrix size"))?;
        let bytes = r.take(n.checked_mul(2).ok_or_else(|| r.bad("matrix size"))?)?;
        let q = bytes
            .chunks_exact(2)
            .map(|c| i16::from_le_bytes([c[0], c[1]]))
            .collect();
        Ok(Self { rows, cols, scales, q })
    }
}

struct Reader<'a> {
    bytes: &'a [u8],
    pos: usize,
    what: &'a str,
}

impl<'a> Reader<'a> {
    fn bad(&self, m: &str) -> Error {
        Error::Invalid {
            parameter: self.what.to_string(),
            value: format!("{m} (at byte {})", self.pos),
            expected: format!("physical-fast data v{DATA_VERSION} of this build's physical sky"),
        }
    }
    fn take(&mut self, n: usize) -> Result<&'a [u8], Error> {
        let end = self.pos.checked_add(n).filter(|&e| e <= self.bytes.len());
        let Some(end) = end else {
            return Err(self.bad("truncated"));
        };
        let s = &self.bytes[self.pos..end];
        self.pos = end;
        Ok(s)
    }
    fn u32(&mut self) -> Result<u32, Error> {
        Ok(u32::from_le_bytes(self.take(4)?.try_into().expect("4 bytes")))
    }
    fn u64(&mut self) -> Result<u64, Error> {
        Ok(u64::from_le_bytes(self.take(8)?.try_into().expect("8 bytes")))
    }
    fn f32(&mut self) -> Result<f32, Error> {
        Ok(f32::from_le_bytes(self.take(4)?.try_into().expect("4 bytes")))
    }
}

/// One sun node's data, decoded.
#[derive(Debug, Clone)]
pub struct Block {
    /// Ranks of the three quantities.
    pub ranks: [usize; 3],
    /// The aerosol air mass `M` of each quantity and group of view cells
    /// ([`super::grid::VIEW_GROUPS`]): the stored values of aerosol node `t` in a cell of group
    /// `g` are the sweep's times `exp(tau_t M[g])`.
    pub airmass: [[f64; GROUPS]; 3],
    /// The same for the ground's irradiance.
    pub irradiance_airmass: f64,
    /// `U` of each quantity, `rows x rank`.
    pub u: [Vec<f32>; 3],
    /// `V` of each quantity, `rank x cells`.
    pub v: [Vec<f32>; 3],
    /// Ground irradiance, `[tau][ssa][ozone][band]`.
    pub irradiance: Vec<f32>,
}

/// The decoded data.
#[derive(Debug, Clone)]
pub struct FastData {
    /// The header's text.
    pub header: String,
    /// Per sun node of the grid.
    pub blocks: Vec<Block>,
    /// The albedo law's response `r`, `[tau][ssa][ozone][band][v]`.
    pub response: Vec<f32>,
    /// The spherical albedo `S`, `[tau][ssa][ozone][band]`.
    pub spherical: Vec<f32>,
    /// Size of the file, bytes.
    pub bytes: usize,
}

impl FastData {
    /// The bytes of block `b` as the data file holds them.
    pub fn block_section(b: &DataBlock) -> Vec<u8> {
        let mut out = Vec::new();
        for f in &b.fits {
            f.u.write(&mut out);
            f.v.write(&mut out);
        }
        for m in b.airmass.iter().flatten().chain([&b.irradiance_airmass]) {
            out.extend(m.to_le_bytes());
        }
        b.irradiance.write(&mut out);
        b.response.write(&mut out);
        out.extend((b.spherical.len() as u32).to_le_bytes());
        for v in &b.spherical {
            out.extend(v.to_le_bytes());
        }
        out
    }

    /// The fit line of block `k` in the header.
    pub fn fit_line(k: usize, b: &DataBlock) -> String {
        let g = Grid::get();
        let names = ["air", "aer", "ms"];
        let parts: Vec<String> = b
            .fits
            .iter()
            .zip(names)
            .zip(b.airmass)
            .map(|((f, n), m)| {
                format!("{n} rank {} M {m:?} rms {:.2e} max {:.2e}", f.u.cols, f.rms, f.max)
            })
            .collect();
        format!("fit block {k} sun {}: {}", g.sun_zeniths_deg[k], parts.join("; "))
    }

    /// The data file of all blocks (one per sun node, in order).
    pub fn encode(blocks: &[DataBlock]) -> Result<Vec<u8>, Error> {
        let g = Grid::get();
        if blocks.len() != g.sun_zeniths_deg.len() {
            return Err(Error::Invalid {
                parameter: "physical-fast sweep".into(),
                value: format!("{} blocks", blocks.len()),
                expected: format!("{} blocks, one per sun node", g.sun_zeniths_deg.len()),
            });
        }
        let mut h = format!("skylum physical-fast data v{DATA_VERSION}\n");
        h += &format!("physics: {}\n", SweepBlock::physics_key());
        h += &format!("made by: {MADE_BY}\n");
        h += "ranks: per block, physical_fast::data::ranks (in each block's factors)\n";
        h += "values: 16-bit integers, one f32 scale per row; little-endian\n";
        for (k, b) in blocks.iter().enumerate() {
            h += &Self::fit_line(k, b);
            h.push('\n');
        }
        h.push('\n');
        let mut out = h.into_bytes();
        for b in blocks {
            let s = Self::block_section(b);
            out.extend((s.len() as u64).to_le_bytes());
            out.extend(s);
        }
        Ok(out)
    }

    /// The byte ranges of the blocks' sections in a data file, and its header.
    pub fn sections(bytes: &[u8], what: &str) -> Result<(String, Vec<std::ops::Range<usize>>), Error> {
        let mut r = Reader { bytes, pos: 0, what };
        let end = bytes
            .windows(2)
            .position(|w| w == b"\n\n")
            .ok_or_else(|| r.bad("no header"))?;
        let header = std::str::from_utf8(&bytes[..end])
            .map_err(|_| r.bad("header not UTF-8"))?
            .to_string();
        if !header.starts_with(&format!("skylum physical-fast data v{DATA_VERSION}\n"))
            || !header.contains(&format!("physics: {}\n", SweepBlock::physics_key()))
        {
            return Err(r.bad("header of another version, physical sky or grid"));
        }
        r.pos = end + 2;
        let n = Grid::get().sun_zeniths_deg.len();
        let mut ranges = Vec::with_capacity(n);
        for _ in 0..n {
            let len = r.u64()? as usize;
            let start = r.pos;
            r.take(len)?;
            ranges.push(start..r.pos);
        }
        if r.pos != bytes.len() {
            return Err(r.bad("trailing bytes"));
        }
        Ok((header, ranges))
    }

    /// Reads a data file's bytes (`what` names it in errors), checking every size against the
    /// grid.
    pub fn decode(bytes: &[u8], what: &str) -> Result<Self, Error> {
        let (header, ranges) = Self::sections(bytes, what)?;
        let g = Grid::get();
        let (nt, ns, no) = (g.taus.len(), g.ssas.len(), g.ozones.len());
        let rows = [nt * no * N_BANDS, nt * no * N_BANDS, nt * ns * no * N_BANDS];
        let cells = NV * NA;
        let mut blocks = Vec::with_capacity(ranges.len());
        let (mut response, mut spherical) = (Vec::new(), Vec::new());
        for (k, range) in ranges.into_iter().enumerate() {
            let mut r = Reader { bytes, pos: range.start, what };
            let mut us: Vec<Vec<f32>> = Vec::new();
            let mut vs: Vec<Vec<f32>> = Vec::new();
            let mut ranks = [0; 3];
            for q in 0..3 {
                let u = QMatrix::read(&mut r)?;
                let v = QMatrix::read(&mut r)?;
                if u.rows != rows[q] || v.cols != cells || u.cols != v.rows || u.cols == 0 {
                    return Err(r.bad("factor sizes do not match the grid"));
                }
                ranks[q] = u.cols;
                us.push(u.values());
                vs.push(v.values());
            }
            let mut airmass = [[0.0; GROUPS]; 3];
            for q in airmass.iter_mut() {
                for m in q.iter_mut() {
                    *m = r.f32()? as f64;
                }
            }
            let irradiance_airmass = r.f32()? as f64;
            let irr = QMatrix::read(&mut r)?;
            let resp = QMatrix::read(&mut r)?;
            let n = r.u32()? as usize;
            let sph = (0..n).map(|_| r.f32()).collect::<Result<Vec<_>, _>>()?;
            if irr.rows != nt * ns * no || irr.cols != N_BANDS || r.pos != range.end {
                return Err(r.bad("block sizes do not match the grid"));
            }
            if k == 0 {
                if resp.rows != rows[2] || resp.cols != NV || n != rows[2] {
                    return Err(r.bad("the albedo law's sizes do not match the grid"));
                }
                response = resp.values();
                spherical = sph;
            }
            let [u0, u1, u2]: [Vec<f32>; 3] = us.try_into().expect("three quantities");
            let [v0, v1, v2]: [Vec<f32>; 3] = vs.try_into().expect("three quantities");
            blocks.push(Block {
                ranks,
                airmass,
                irradiance_airmass,
                u: [u0, u1, u2],
                v: [v0, v1, v2],
                irradiance: irr.values(),
            });
        }
        Ok(Self {
            header,
            blocks,
            response,
            spherical,
            bytes: bytes.len(),
        })
    }
}
