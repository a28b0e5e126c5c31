//! # skylum: analytic skylight models, and how far to trust them
//!
//! skylum computes analytic sky luminance models and verifies them against each other, against
//! the CIE standard general skies and against measured skies, following and extending
//! G. Zotti, A. Wilkie, W. Purgathofer, *A Critical Review of the Preetham Skylight Model*,
//! WSCG 2007.
//!
//! This crate is the science: pure functions and plain data, no files, no printing.
//!
//! - [`angles`]: sky directions, the sun, and the review's angles `theta`, `phi`, `gamma`;
//! - [`perez`]: the Perez function family, eq. (4) and the CIE 2003 form eq. (5);
//! - [`models`]: the models ([`models::preetham`], ...) behind one interface, built from specs
//!   such as `preetham:T=2.4`;
//! - [`diagnostics`]: where a model leaves its valid domain, as data;
//! - [`field`]: a sky evaluated over many directions;
//! - [`grid`]: the directions of an image's pixels in a projection, and a sky evaluated on them;
//! - [`integrate`]: integrals over the hemisphere (illuminance from luminance);
//! - [`projection`]: image plane <-> hemisphere (stereographic, equidistant, equisolid, equirectangular);
//! - [`compare`]: two skies held against each other (statistics of a / b over the hemisphere);
//! - [`fit`]: the parameters of a model that fit a measured (or another model's) sky best;
//! - [`sun`]: the sun's position from place and time (NREL SPA; Preetham 1999 A.6);
//! - [`measured`]: measured sky scans (directions, luminance, solid angles) and their readers.
//! - [`colour`]: CIE 1931 colour matching functions, spectra, the CIE daylight basis and D
//!   illuminants, XYZ to linear sRGB and ACES2065-1;
//! - [`spectrum`]: spectral sky radiance through the daylight basis, and colour for
//!   luminance-only skies from a stated white;
//! - [`sunlight`]: Preetham's spectrally attenuated sun and the solar disc;
//! - [`weather`]: weather files (EPW, TMY3, `.wea`) and a year of skies as a sky matrix;
//! - [`patches`]: Tregenza and Reinhart sky patches, numbered as Radiance numbers them;
//! - bulk evaluation at full speed: [`field::evaluate_rows`] (every core with the default
//!   feature `parallel`).
//!
//! ## Example
//!
//! ```
//! use skylum::angles::{SkyDirection, Sun};
//! use skylum::models::Model;
//!
//! let model = Model::parse("preetham:T=2.4")?;
//! let sky = model.sky(Sun::from_degrees(60.0, 0.0)?)?;
//!
//! // Zenith luminance in cd/m^2 (Preetham et al. 1999, A.2; the review's eqs. (1)-(2)).
//! let zenith = sky.zenith();
//! println!("Yz = {:.1} cd/m^2", zenith.luminance.unwrap());
//!
//! // A direction opposite the sun, 45 degrees from the zenith.
//! let s = sky.sample(&SkyDirection::from_degrees(45.0, 180.0)?);
//! println!("L = {:.1} cd/m^2 = {:.3} Lz, xy = {:?}", s.luminance.unwrap(), s.relative, s.chromaticity);
//! assert!(s.relative > 0.0 && s.relative < 1.5);
//!
//! // Outside the fitted turbidities the model still computes, and says so.
//! let haze = Model::parse("preetham:T=12")?.sky(Sun::from_degrees(89.0, 0.0)?)?;
//! for d in haze.diagnostics() {
//!     println!("warning: {d}");
//! }
//! assert!(!haze.diagnostics().is_empty());
//! # Ok::<(), skylum::Error>(())
//! ```

#![warn(missing_docs)]

pub mod angles;
pub mod bulk;
pub mod capture;
pub mod colour;
pub mod compare;
pub mod diagnostics;
pub mod error;
pub mod field;
pub mod fit;
pub mod grid;
pub mod integrate;
pub(crate) mod kernel;
pub(crate) mod math;
pub mod measured;
pub mod models;
pub mod patches;
pub mod perez;
pub mod projection;
pub mod sample;
pub mod spec;
pub mod spectral_error;
pub mod spectrum;
pub mod sun;
pub mod sunlight;
pub mod weather;

pub use error::Error;
