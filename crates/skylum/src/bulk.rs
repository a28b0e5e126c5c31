//! The bulk path's data: grids of directions ([`ZenithRows`]), one direction's value as plain
//! numbers ([`BulkSample`]), columns of them ([`Columns`]) and the first bad direction of an
//! input ([`BadDirection`]). Plain data below the models, which fill it in their bulk kernels,
//! and the field, which drives them ([`crate::field`]).

use crate::angles::SkyDirection;
use crate::sample::SkySample;

/// A grid of directions in rows of one view zenith angle: row `r` looks at zenith angle
/// `zeniths[r]`, column `c` at azimuth `azimuths[c]` (an equirectangular map, a zenith/azimuth
/// scan). What depends only on the zenith angle (the gradation of every Perez channel) is
/// computed once per row; the azimuth's sine and cosine once per column.
#[derive(Debug, Clone, PartialEq)]
pub struct ZenithRows {
    zeniths: Vec<f64>,
    azimuths: Vec<f64>,
}

impl ZenithRows {
    /// Rows at `zeniths` (radians, each in `0..=pi/2`) by columns at `azimuths` (radians, any
    /// finite value, reduced to `0..2pi` as [`SkyDirection`] does).
    pub fn new(zeniths: Vec<f64>, azimuths: Vec<f64>) -> Result<Self, crate::Error> {
        for &z in &zeniths {
            SkyDirection::new(z, 0.0)?;
        }
        let azimuths = azimuths
            .into_iter()
            .map(|a| SkyDirection::new(0.0, a).map(|d| d.azimuth()))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(Self { zeniths, azimuths })
    }

    /// Row zenith angles, radians.
    pub fn zeniths(&self) -> &[f64] {
        &self.zeniths
    }

    /// Column azimuths, radians in `0..2pi`.
    pub fn azimuths(&self) -> &[f64] {
        &self.azimuths
    }

    /// Number of columns.
    pub fn width(&self) -> usize {
        self.azimuths.len()
    }

    /// Number of rows.
    pub fn height(&self) -> usize {
        self.zeniths.len()
    }

    /// Number of directions, `width x height`.
    pub fn len(&self) -> usize {
        self.width() * self.height()
    }

    /// Whether the grid has no direction.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The direction of row `r`, column `c`.
    pub fn direction(&self, r: usize, c: usize) -> SkyDirection {
        SkyDirection::new(self.zeniths[r], self.azimuths[c]).expect("validated on construction")
    }
}

/// What a sky gives in every direction: an absolute luminance, a chromaticity. Asked of the sky
/// ([`crate::models::Sky::availability`]), not read off values, since bulk output stores "not
/// available" as `NaN`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Availability {
    /// The sky has an absolute luminance (cd/m^2).
    pub luminance: bool,
    /// The sky has a chromaticity.
    pub chromaticity: bool,
}

/// One direction's value in bulk output: plain numbers, `NaN` where the sky has no such value.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BulkSample {
    /// `L / Lz`.
    pub relative: f64,
    /// Luminance in cd/m^2; `NaN` for a sky without absolute luminance.
    pub luminance: f64,
    /// Chromaticity `x`; `NaN` for a luminance-only model.
    pub x: f64,
    /// Chromaticity `y`; `NaN` for a luminance-only model.
    pub y: f64,
}

impl BulkSample {
    /// Whether the value may carry a per-direction diagnostic and needs the full check
    /// ([`crate::diagnostics::check_sample`]): a negative or non-finite relative value, a negative
    /// or infinite luminance, or a chromaticity outside the triangle x, y >= 0, x + y <= 1.
    /// `NaN` luminance or chromaticity alone means "not available" and passes.
    ///
    /// Written as comparisons joined by `|` (no short circuit, no bit tests), so that the bulk
    /// path's check of a block vectorises; `x < 0` covers `-inf`, `x == inf` the rest of
    /// `is_infinite`.
    #[inline]
    pub fn needs_check(&self) -> bool {
        const INF: f64 = f64::INFINITY;
        let (r, l, x, y) = (self.relative, self.luminance, self.x, self.y);
        !(0.0..INF).contains(&r)
            | (l < 0.0)
            | (l == INF)
            | (x < 0.0)
            | (y < 0.0)
            | (x + y > 1.0)
            | (x == INF)
            | (y == INF)
    }

    /// Whether any of the samples in four columns (the first `n` places of each, `n` the
    /// shortest length) [`needs_check`](Self::needs_check): the same answer, with fewer
    /// comparisons per sample, so that a block's scan costs a few vector operations per lane
    /// group. Per sample:
    /// - `r` lies in `0..inf` exactly where the bits of `r + 0` (which makes `-0` into `+0`)
    ///   are below those of `inf`, as unsigned integers (negative values have the sign bit,
    ///   `NaN`s lie above `inf`);
    /// - `min(0, l, x, y)` over the values that are not `NaN` is below 0 exactly where one of
    ///   them is;
    /// - `max(0, l, x, y)` likewise is `inf` exactly where one of them is;
    /// - `x + y > 1` as it stands.
    #[inline(always)]
    pub(crate) fn any_needs_check(r: &[f64], l: &[f64], x: &[f64], y: &[f64]) -> bool {
        const INF_BITS: u64 = f64::INFINITY.to_bits();
        /// `min(acc, v)` by one comparison (one `minpd`), `acc` where `v` is `NaN`.
        #[inline(always)]
        fn lower(acc: f64, v: f64) -> f64 {
            if v < acc {
                v
            } else {
                acc
            }
        }
        /// `max(acc, v)` by one comparison (one `maxpd`), `acc` where `v` is `NaN`.
        #[inline(always)]
        fn upper(acc: f64, v: f64) -> f64 {
            if v > acc {
                v
            } else {
                acc
            }
        }
        let n = r.len().min(l.len()).min(x.len()).min(y.len());
        let (r, l, x, y) = (&r[..n], &l[..n], &x[..n], &y[..n]);
        let mut any = false;
        for i in 0..n {
            let low = lower(lower(lower(0.0, l[i]), x[i]), y[i]);
            let high = upper(upper(upper(0.0, l[i]), x[i]), y[i]);
            any |= ((r[i] + 0.0).to_bits() >= INF_BITS)
                | (low < 0.0)
                | (high == f64::INFINITY)
                | (x[i] + y[i] > 1.0);
        }
        any
    }

    /// As a [`SkySample`] by what `sky` has ([`Availability`]): the rule by which every front
    /// end turns bulk output back into samples, so that a `NaN` luminance of an absolute sky
    /// stays a `NaN` and is not taken for "not available".
    pub fn sample_of(&self, available: Availability) -> SkySample {
        SkySample {
            luminance: available.luminance.then_some(self.luminance),
            relative: self.relative,
            chromaticity: available.chromaticity.then_some([self.x, self.y]),
        }
    }

    /// As a [`SkySample`] (`NaN` becomes `None`).
    pub fn to_sample(&self) -> SkySample {
        SkySample {
            luminance: (!self.luminance.is_nan()).then_some(self.luminance),
            relative: self.relative,
            chromaticity: (!self.x.is_nan()).then_some([self.x, self.y]),
        }
    }

    /// From a [`SkySample`] (`None` becomes `NaN`).
    pub fn from_sample(s: &SkySample) -> Self {
        Self {
            relative: s.relative,
            luminance: s.luminance.unwrap_or(f64::NAN),
            x: s.chromaticity.map_or(f64::NAN, |c| c[0]),
            y: s.chromaticity.map_or(f64::NAN, |c| c[1]),
        }
    }
}

/// Bulk output as four columns (structure of arrays): what a caller with one array per
/// quantity (numpy, a CSV writer) fills through [`crate::field::evaluate_degrees`]. All four of one length.
#[derive(Debug)]
pub struct Columns<'a> {
    /// Luminance in cd/m^2; `NaN` for a sky without absolute luminance.
    pub luminance: &'a mut [f64],
    /// `L / Lz`.
    pub relative: &'a mut [f64],
    /// Chromaticity `x`; `NaN` for a luminance-only model.
    pub x: &'a mut [f64],
    /// Chromaticity `y`; `NaN` for a luminance-only model.
    pub y: &'a mut [f64],
}

impl<'a> Columns<'a> {
    /// Number of places (that of `relative`).
    pub fn len(&self) -> usize {
        self.relative.len()
    }

    /// Whether there is no place.
    pub fn is_empty(&self) -> bool {
        self.relative.is_empty()
    }

    /// Consecutive parts of `n` places (the last may be shorter).
    pub(crate) fn chunks(self, n: usize) -> impl Iterator<Item = Columns<'a>> {
        self.luminance
            .chunks_mut(n)
            .zip(self.relative.chunks_mut(n))
            .zip(self.x.chunks_mut(n).zip(self.y.chunks_mut(n)))
            .map(|((luminance, relative), (x, y))| Columns {
                luminance,
                relative,
                x,
                y,
            })
    }
}

/// The first invalid direction of a degree input to [`crate::field::evaluate_degrees`]: its index and the
/// error [`SkyDirection::from_degrees`] gives for it.
#[derive(Debug, Clone, PartialEq)]
pub struct BadDirection {
    /// Index of the first invalid pair.
    pub index: usize,
    /// Why it is invalid (names the parameter, `view zenith` or `view azimuth`, and its range).
    pub error: crate::Error,
}
