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
pub fn write_sky_matrix<W: std::io::Write>(
    w: W,
    m: &SkyMatrix,
    header: &matrix::MatrixHeader,
    format: matrix::MatrixFormat,
) -> std::io::Result<()> {
    matrix::write_blocks(w, header, m.rows(), m.cols(), format, |r0, r1, c, out| {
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
    })
}
