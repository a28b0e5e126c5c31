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
    matrix::write_matrix(w, header, m.rows(), m.cols(), format, |r, c| m.get(r, c))
}
