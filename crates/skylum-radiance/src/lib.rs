//! # skylum-radiance: skylum's skies in Radiance's files
//!
//! - [`matrix`]: Radiance matrix files (`NROWS`, `NCOLS`, `NCOMP=3`, `FORMAT=ascii|float|double`),
//!   written and read back, as `rmtxop`, `dctimestep` and `gendaymtx` use them;
//! - [`scene`]: a skylum sky as a Radiance scene description (`brightdata` glow sky, the sun as a
//!   `source`), for `rpict` and `rtrace`.
//!
//! A crate of its own rather than a module of `skylum-render`: a daylighting pipeline (or the
//! Python bindings) needs these writers without the image, plotting and font dependencies of the
//! rendering crate, and the files have nothing to do with pixels.

#![warn(missing_docs)]

pub mod matrix;
pub mod scene;

use skylum::weather::sky_matrix::SkyMatrix;

/// Writes a sky matrix ([`skylum::weather::sky_matrix`]) as a Radiance matrix: one row per patch
/// (the ground first), one column per time step.
///
/// When the sky, sun and ground colours are each grey (R = G = B: the default), each element
/// is one value: a block of rows is gathered column by column from the matrix (a dark column
/// as zeros, without looking at it) into one value per element, then encoded row by row with
/// the value repeated for R, G and B; the blocks are written in order by a thread of their own
/// while the next are gathered, as [`matrix::write_blocks`] writes them. Otherwise
/// [`matrix::write_blocks`] with the three components. The values are the same either way.
pub fn write_sky_matrix<W: std::io::Write + Send>(
    mut w: W,
    m: &SkyMatrix,
    header: &matrix::MatrixHeader,
    format: matrix::MatrixFormat,
) -> std::io::Result<()> {
    let (rows, cols) = (m.rows(), m.cols());
    let [sky, sunc, ground] = m.column_parts(0).2;
    let grey = |k: [f32; 3]| k[0] == k[1] && k[1] == k[2];
    if !(grey(sky) && grey(sunc) && grey(ground)) {
        return matrix::write_blocks(w, header, rows, cols, format, |r0, r1, c, out| {
            let (grey, sun, [sky, sunc, ground]) = m.column_parts(c);
            for (o, (r, &g)) in out.iter_mut().zip((r0..r1).zip(&grey[r0..r1])) {
                let k = if r == 0 { ground } else { sky };
                *o = [g * k[0], g * k[1], g * k[2]];
            }
            for &(p, v) in sun {
                let p = p as usize;
                if v != 0.0 && p >= r0.max(1) && p < r1 {
                    let o = &mut out[p - r0];
                    for (x, s) in o.iter_mut().zip(sunc) {
                        *x += v * s;
                    }
                }
            }
        });
    }
    w.write_all(matrix::header_text(header, rows, cols, format).as_bytes())?;
    let (sky, sunc, ground) = (sky[0], sunc[0], ground[0]);
    let element = format.element_bytes();
    let per_block = (BLOCK_BYTES / (element * cols).max(1)).clamp(1, rows.max(1));
    thread_local! {
        static VALUES: std::cell::RefCell<Vec<f32>> = const { std::cell::RefCell::new(Vec::new()) };
    }
    let lit: Vec<usize> = (0..cols).filter(|&c| !m.is_dark(c)).collect();
    matrix::write_rows(w, rows, per_block, |r0, r1, buf| {
        VALUES.with_borrow_mut(|vals| {
            // vals[(r - r0) * cols + c]: the block's values, row-major; zero for dark columns.
            vals.clear();
            vals.resize((r1 - r0) * cols, 0.0);
            for (k, &c) in lit.iter().enumerate() {
                // Each column's part of the block lies in a page of its own, which the
                // hardware does not fetch ahead: reading the parts of the columns a few
                // dozen ahead, with nothing waiting on the loads, has their cache misses run
                // together rather than one after another.
                if k % TOUCH_AHEAD == 0 {
                    let mut touch = 0.0f32;
                    for &c in lit.iter().skip(k + TOUCH_AHEAD).take(TOUCH_AHEAD) {
                        let g = m.column_parts(c).0;
                        touch += g[r0] + g[r1 - 1];
                    }
                    std::hint::black_box(touch);
                }
                let (g, sun, _) = m.column_parts(c);
                for (i, &g) in g[r0..r1].iter().enumerate() {
                    vals[i * cols + c] = g * if r0 + i == 0 { ground } else { sky };
                }
                for &(p, v) in sun {
                    let p = p as usize;
                    if v != 0.0 && p >= r0.max(1) && p < r1 {
                        vals[(p - r0) * cols + c] += v * sunc;
                    }
                }
            }
            matrix::encode_grey(vals, cols, format, buf);
        })
    })
}

/// Columns read ahead in [`write_sky_matrix`]'s gathering.
const TOUCH_AHEAD: usize = 32;

/// Bytes of output per block of rows (about).
const BLOCK_BYTES: usize = 2 << 20;
