//! # skylum-render: pixels and plots for skylum
//!
//! Colour scales, image files and charts over the fields that the `skylum` crate computes.
//! A picture never recomputes science: it draws a [`skylum::grid::GridField`] or the numbers a
//! figure was given.
//!
//! - [`scale`]: the review's logarithmic decade scale, and a diverging scale for ratios;
//! - [`envmap`]: HDR environment maps (OpenEXR, Radiance HDR) with their metadata;
//! - [`canvas`]: an RGB picture with text in the bundled font (Noto Sans), written as PNG;
//! - [`skymap`]: sky maps, split circles and colour bars;
//! - [`plot`]: line plots as SVG and PNG;
//! - [`measured_io`]: measured scans read from disk (CSV files, Kider et al. 2014 captures);
//! - [`measured_maps`]: measured scans as dots, ratio and residual maps, solar-vertical cuts;
//! - [`options`]: the options people give (sun, model, projection, size), validated once for
//!   the command line and the viewer alike; [`json`]: the JSON they share;
//! - [`output`]: how every output reaches the disk: atomic files, all-or-nothing sets, the one
//!   CSV writer, numbers at a stated precision.

pub mod cache;
pub mod canvas;
pub mod envmap;
pub mod error;
pub mod figure_files;
pub mod figures;
pub mod json;
pub mod measured_io;
pub mod measured_maps;
pub mod options;
pub mod output;
pub mod plot;
pub mod report;
pub mod scale;
pub mod sheet;
pub mod skymap;
pub mod stage;
pub mod text;
