//! Evaluating a sky over many directions.
//!
//! A [`SkyField`] holds the directions and the values a sky takes there, with the diagnostics
//! gathered on the way: what every analysis and picture downstream reads.

use crate::angles::SkyDirection;
use crate::diagnostics::{check_sample, DiagnosticLog};
use crate::models::Sky;
use crate::sample::SkySample;

mod directions;

/// Values of one sky over a set of directions.
#[derive(Debug, Clone)]
pub struct SkyField {
    /// The directions, in the order given.
    pub directions: Vec<SkyDirection>,
    /// The sky's value in each direction.
    pub samples: Vec<SkySample>,
    /// Findings about the sky and about individual directions.
    pub diagnostics: DiagnosticLog,
}

impl SkyField {
    /// Evaluates `sky` in every direction of `directions`.
    ///
    /// ```
    /// use skylum::{angles::{SkyDirection, Sun}, field::SkyField, models::Model};
    /// let sky = Model::parse("preetham:T=3").unwrap()
    ///     .sky(Sun::from_degrees(40.0, 0.0).unwrap()).unwrap();
    /// let dirs = vec![SkyDirection::from_degrees(45.0, 180.0).unwrap()];
    /// let field = SkyField::evaluate(&sky, dirs);
    /// assert!(field.samples[0].relative > 0.0);
    /// assert!(field.diagnostics.is_empty());
    /// ```
    pub fn evaluate(sky: &Sky, directions: Vec<SkyDirection>) -> Self {
        let mut diagnostics = DiagnosticLog::new();
        diagnostics.extend(sky.diagnostics());
        let name = sky.name();
        let samples = directions
            .iter()
            .map(|d| {
                let s = sky.sample(d);
                diagnostics.extend(check_sample(name, d, &s));
                s
            })
            .collect();
        Self {
            directions,
            samples,
            diagnostics,
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Bulk evaluation at full speed.
// ---------------------------------------------------------------------------------------------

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

/// Evaluates `sky` on every direction of `rows` into `out` (row after row, `rows.len()` values),
/// at full speed: rows in parallel on every core (with the default cargo feature `parallel`),
/// the zenith-angle work once per row, nothing allocated per sample, and the model matched once
/// per call so that the inner loop is one concrete model's arithmetic.
///
/// The values equal [`Sky::sample`] in the same directions to rounding: the same formulas, in
/// the same order up to the association of products, with `gamma` from the half-angle form and
/// `exp`/`atan` from skylum's own branch-free versions (accurate to 1e-15, so that the loop
/// vectorises; the row loop is compiled for AVX2 and AVX-512 too, chosen at run time, with
/// bit-identical results). The tests hold every value to 1e-12 relative of [`Sky::sample`],
/// which the issue's 1e-9 bound contains. Preetham, CIE and Perez all-weather have row
/// kernels; the physical sky its own row loop (its tables' row once per zenith angle);
/// Hosek-Wilkie runs the `hw-skymodel` crate's per-direction code here, rows in parallel.
///
/// # Panics
///
/// If `out.len() != rows.len()`.
///
/// ```
/// use skylum::{angles::{SkyDirection, Sun}, field::{evaluate_rows, BulkSample, ZenithRows}};
/// use skylum::models::Model;
/// let sky = Model::parse("preetham:T=3")?.sky(Sun::from_degrees(40.0, 0.0)?)?;
/// let rows = ZenithRows::new(vec![0.3, 1.2], vec![0.0, 1.0, 2.0])?;
/// let mut out = vec![BulkSample::default(); rows.len()];
/// evaluate_rows(&sky, &rows, &mut out);
/// let plain = sky.sample(&rows.direction(1, 2));
/// assert!((out[5].luminance / plain.luminance.unwrap() - 1.0).abs() < 1e-12);
/// # Ok::<(), skylum::Error>(())
/// ```
pub fn evaluate_rows(sky: &Sky, rows: &ZenithRows, out: &mut [BulkSample]) {
    assert_eq!(
        out.len(),
        rows.len(),
        "evaluate_rows: output has {} places for {} directions",
        out.len(),
        rows.len()
    );
    match sky {
        Sky::Preetham(s) => run_rows(&kernel::Preetham::new(s), rows, out),
        Sky::Cie(s) => match kernel::CiePerez::new(s) {
            Some(k) => run_rows(&k, rows, out),
            None => run_rows(&kernel::CieOvercast::new(s), rows, out),
        },
        Sky::PerezAllWeather(s) => run_rows(&kernel::CiePerez::all_weather(s), rows, out),
        // Hosek-Wilkie: the hw-skymodel crate's own f32 code per direction, still matched once.
        #[cfg(feature = "hosek")]
        Sky::Hosek(s) => run_rows_each(rows, out, |d| s.sample(d)),
        Sky::Physical(s) => s.evaluate_rows(rows, out),
    }
}

/// Evaluates `sky` in every direction of `dirs` into `out`, at full speed, with the model
/// matched once per call: blocks of directions as structure of arrays, each block one
/// vectorised loop of the model's arithmetic with skylum's own `sin`/`cos`/`exp`/`atan`
/// (the crate's `fastmath`: no libm call in the loop), blocks in parallel tasks (feature
/// `parallel`).
/// Each direction has its own zenith angle, so the gradation is computed per direction; use
/// [`evaluate_rows`] where directions come in rows.
///
/// The values equal [`Sky::sample`] in the same directions to rounding: the tests hold every
/// model's to 1e-12 relative on random directions. Preetham, CIE and Perez all-weather run one
/// vectorised loop per block; the physical sky a vectorised pass (angles, table nodes, phase
/// functions), its tables gathered, and a vectorised pass for the chromaticity; Hosek-Wilkie a
/// vectorised pass for `gamma`, then the `hw-skymodel` crate's own `f32` arithmetic (the same
/// bits as `sample` wherever the two `gamma`s round to the same `f32`, which they did in every
/// direction tested; where they would not, the difference is one `f32` step of `gamma`, a
/// few 1e-7 relative). [`evaluate_degrees`] gives the same bits from degrees.
///
/// # Panics
///
/// If `out.len() != dirs.len()`.
pub fn evaluate_directions(sky: &Sky, dirs: &[SkyDirection], out: &mut [BulkSample]) {
    assert_eq!(
        out.len(),
        dirs.len(),
        "evaluate_directions: output has {} places for {} directions",
        out.len(),
        dirs.len()
    );
    // Directions are valid: no error can come back.
    let _ = directions::run(
        sky,
        directions::Input::Directions(dirs),
        directions::Output::Samples(out),
        false,
    );
}

/// Bulk output as four columns (structure of arrays): what a caller with one array per
/// quantity (numpy, a CSV writer) fills through [`evaluate_degrees`]. All four of one length.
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
    fn chunks(self, n: usize) -> impl Iterator<Item = Columns<'a>> {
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

/// The first invalid direction of a degree input to [`evaluate_degrees`]: its index and the
/// error [`SkyDirection::from_degrees`] gives for it.
#[derive(Debug, Clone, PartialEq)]
pub struct BadDirection {
    /// Index of the first invalid pair.
    pub index: usize,
    /// Why it is invalid (names the parameter, `view zenith` or `view azimuth`, and its range).
    pub error: crate::Error,
}

/// Evaluates `sky` in the directions `(zenith_deg[k], azimuth_deg[k])` (degrees, validated and
/// converted as [`SkyDirection::from_degrees`] does) into the four columns of `out`, through
/// the path of [`evaluate_directions`] (the same bits for the same directions), and returns the
/// findings as [`directions_diagnostics`] would: the sky's own, then those of the directions
/// whose values need the per-direction check, once per finding with its count. The check is
/// done inside the parallel pass ([`BulkSample::needs_check`] per block), so a clean sky costs
/// no second pass. What `skylum eval` and the Python package's `Sky.eval` run.
///
/// An invalid direction (zenith angle outside `0..=90` deg, a non-finite number) gives
/// [`BadDirection`] with the first such index; `out` then holds nothing meaningful.
///
/// # Panics
///
/// If the inputs and the columns do not all have one length.
///
/// ```
/// use skylum::{angles::Sun, field::{evaluate_degrees, Columns}, models::Model};
/// let sky = Model::parse("preetham:T=3")?.sky(Sun::from_degrees(40.0, 0.0)?)?;
/// let (z, a) = ([0.0, 45.0, 89.0], [0.0, 180.0, 90.0]);
/// let [mut l, mut r, mut x, mut y] = [[0.0; 3]; 4];
/// let out = Columns { luminance: &mut l, relative: &mut r, x: &mut x, y: &mut y };
/// let log = evaluate_degrees(&sky, &z, &a, out).unwrap();
/// assert!(log.is_empty() && (r[0] - 1.0).abs() < 1e-12 && l[1] > 0.0);
/// let bad = [0.0, 95.0, 0.0];
/// let out = Columns { luminance: &mut l, relative: &mut r, x: &mut x, y: &mut y };
/// assert_eq!(evaluate_degrees(&sky, &bad, &a, out).unwrap_err().index, 1);
/// # Ok::<(), skylum::Error>(())
/// ```
pub fn evaluate_degrees(
    sky: &Sky,
    zenith_deg: &[f64],
    azimuth_deg: &[f64],
    out: Columns<'_>,
) -> Result<DiagnosticLog, BadDirection> {
    let n = zenith_deg.len();
    assert!(
        azimuth_deg.len() == n
            && out.luminance.len() == n
            && out.relative.len() == n
            && out.x.len() == n
            && out.y.len() == n,
        "evaluate_degrees: {n} zenith angles, {} azimuths, columns of {}, {}, {}, {}",
        azimuth_deg.len(),
        out.luminance.len(),
        out.relative.len(),
        out.x.len(),
        out.y.len()
    );
    let input = directions::Input::Degrees(zenith_deg, azimuth_deg);
    let mut out = directions::Output::Columns(out);
    let flagged = match directions::run(sky, input, reborrow(&mut out), true) {
        Ok(f) => f,
        Err(index) => {
            let error = SkyDirection::from_degrees(zenith_deg[index], azimuth_deg[index])
                .expect_err("found invalid");
            return Err(BadDirection { index, error });
        }
    };
    let mut log = DiagnosticLog::new();
    log.extend(sky.diagnostics());
    let name = sky.name();
    for k in flagged {
        log.extend(check_sample(
            name,
            &input.direction(k),
            &out.get(k).to_sample(),
        ));
    }
    Ok(log)
}

/// A shorter-lived view of an output.
fn reborrow<'b>(o: &'b mut directions::Output<'_>) -> directions::Output<'b> {
    match o {
        directions::Output::Samples(s) => directions::Output::Samples(s),
        directions::Output::Columns(c) => directions::Output::Columns(Columns {
            luminance: c.luminance,
            relative: c.relative,
            x: c.x,
            y: c.y,
        }),
    }
}

/// The findings of [`SkyField::evaluate`] for bulk output: the sky's own, and the per-direction
/// check ([`check_sample`]) of every value (a separate pass, outside the fast loop).
pub fn bulk_diagnostics(sky: &Sky, rows: &ZenithRows, out: &[BulkSample]) -> DiagnosticLog {
    let w = rows.width();
    diagnostics_where(sky, out, |k| rows.direction(k / w, k % w))
}

/// The findings of [`SkyField::evaluate`] for the output of [`evaluate_directions`]: the sky's
/// own, and the per-direction check ([`check_sample`]) of every value, in a pass of its own.
///
/// ```
/// use skylum::{angles::{SkyDirection, Sun}, field::*, models::Model};
/// let sky = Model::parse("preetham:T=1.1")?.sky(Sun::from_degrees(40.0, 0.0)?)?;
/// let dirs = vec![SkyDirection::from_degrees(90.0, 0.0)?, SkyDirection::ZENITH];
/// let mut out = vec![BulkSample::default(); dirs.len()];
/// evaluate_directions(&sky, &dirs, &mut out);
/// let log = directions_diagnostics(&sky, &dirs, &out);
/// assert!(!log.is_empty()); // T < 1.2: the gradation diverges at the horizon
/// # Ok::<(), skylum::Error>(())
/// ```
pub fn directions_diagnostics(
    sky: &Sky,
    dirs: &[SkyDirection],
    out: &[BulkSample],
) -> DiagnosticLog {
    diagnostics_where(sky, out, |k| dirs[k])
}

/// The sky's findings and [`check_sample`] of each value no sky can have; `dir(k)` is the
/// direction of `out[k]`.
fn diagnostics_where(
    sky: &Sky,
    out: &[BulkSample],
    dir: impl Fn(usize) -> SkyDirection,
) -> DiagnosticLog {
    let mut log = DiagnosticLog::new();
    log.extend(sky.diagnostics());
    let name = sky.name();
    for (k, b) in out.iter().enumerate() {
        if b.needs_check() {
            log.extend(check_sample(name, &dir(k), &b.to_sample()));
        }
    }
    log
}

/// What a model does per row and per direction, for the monomorphic loops.
trait Kernel: Sync {
    /// Per-row state: what depends only on `cos theta`.
    type Row: Copy;
    /// The sun's unit vector.
    fn sun_vector(&self) -> [f64; 3];
    /// The per-row state for a view zenith angle's cosine.
    fn row(&self, cos_theta: f64) -> Self::Row;
    /// [`Kernel::row`] in plain arithmetic ([`fastmath::exp_upper`] for the gradation) with the
    /// multiply-adds of `M`, for the per-direction loop, where it must vectorise.
    fn row_fast<M: fastmath::Madd>(&self, cos_theta: f64) -> Self::Row;
    /// The value for a row state and the angle to the sun, with the multiply-adds of `M`
    /// ([`fastmath::Plain`] in the row loop of maps).
    fn eval<M: fastmath::Madd>(&self, row: &Self::Row, gamma: f64, cos_gamma: f64) -> BulkSample;
    /// Whether [`Kernel::row_fast`] gives the plain values (to rounding): false where a
    /// gradation's `A` is too large for [`fastmath::exp_upper`]'s lower end (no model's
    /// valid parameters come near), and the bulk path takes the plain one instead.
    fn row_fast_holds(&self) -> bool {
        true
    }
}

/// `gamma` and `cos gamma` between unit vectors `v` and `s`, branch-free and exact to a few
/// units in the last place everywhere (near the sun and opposite it too):
/// `gamma = 2 atan(|v - s| / |v + s|)` (the half-angle form; W. Kahan, "Mathematics written in
/// sand", 1983), `cos gamma = (|v + s|^2 - |v - s|^2) / 4`, with [`fastmath::atan_ratio`].
#[inline(always)]
fn gamma_between(v: &[f64; 3], s: &[f64; 3]) -> (f64, f64) {
    let (d0, d1, d2) = (v[0] - s[0], v[1] - s[1], v[2] - s[2]);
    let (e0, e1, e2) = (v[0] + s[0], v[1] + s[1], v[2] + s[2]);
    let dd = d0 * d0 + d1 * d1 + d2 * d2;
    let ee = e0 * e0 + e1 * e1 + e2 * e2;
    let g = 2.0 * fastmath::atan_ratio(dd.sqrt(), ee.sqrt());
    (g, 0.25 * (ee - dd))
}

/// [`gamma_between`] with one square root: `tan(gamma / 2) = |v - s| / |v + s|
/// = sqrt(|v - s|^2 |v + s|^2) / |v + s|^2` (the same half-angle form, the ratio written so that
/// a single `sqrt` remains; `|v + s|^2 > 0` for any two directions of the upper hemisphere,
/// whose `z` are never both `-0`). What the per-direction loop uses; the row loop keeps
/// [`gamma_between`], so that maps keep their bits.
#[inline(always)]
fn gamma_between_1sqrt<M: fastmath::Madd>(v: &[f64; 3], s: &[f64; 3]) -> (f64, f64) {
    let (d0, d1, d2) = (v[0] - s[0], v[1] - s[1], v[2] - s[2]);
    let (e0, e1, e2) = (v[0] + s[0], v[1] + s[1], v[2] + s[2]);
    let dd = M::madd(d2, d2, M::madd(d1, d1, d0 * d0));
    let ee = M::madd(e2, e2, M::madd(e1, e1, e0 * e0));
    let g = 2.0 * fastmath::atan_ratio_in::<M>((dd * ee).sqrt(), ee);
    (g, 0.25 * (ee - dd))
}

/// Branch-free `exp`, `sin`/`cos` and `atan` in plain arithmetic, so that the inner loops
/// vectorise (a call into the system's libm does not). All are accurate to a few units in the
/// last place; the tests hold them against the standard library (measured worst cases in
/// brackets): `exp` and `exp_upper` to 1e-15 relative (4.7e-16 on 10^6 random arguments in
/// -700..709.78; `exp_upper` also keeps libm's `inf` at the top end), `sin_cos` to
/// 2.3e-16 absolute and 1.2e-15 relative where `|value| > 1e-3` (2.2e-16 and 3.1e-16 on 10^6
/// random angles in -10..10 and the bulk path's ranges; 1.5e-15 relative at the zeros
/// `k pi / 2`), `atan_ratio` to 1e-15 absolute.
#[allow(clippy::excessive_precision)] // the published digits
pub(crate) mod fastmath {
    use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, LOG2_E};

    /// How the functions here evaluate each `a * b + c` of their polynomials and reductions:
    /// [`Plain`] (two roundings) or [`Fused`] (one). The names without a suffix are the
    /// [`Plain`] ones, whose bits every target gives; maps and figures use those.
    pub(crate) trait Madd {
        /// `a * b + c`.
        fn madd(a: f64, b: f64, c: f64) -> f64;
    }

    /// `a * b + c` rounded twice, as written: what every target computes alike.
    pub(crate) struct Plain;

    impl Madd for Plain {
        #[inline(always)]
        fn madd(a: f64, b: f64, c: f64) -> f64 {
            a * b + c
        }
    }

    /// `a.mul_add(b, c)`, rounded once (IEEE 754 fusedMultiplyAdd, so the same bits on every
    /// target; fast only where the code is compiled with the FMA instructions, as the bulk
    /// path's AVX2 and AVX-512 tasks are, and a libm call elsewhere). Half the operations of
    /// a Horner step, and at least as accurate as [`Plain`].
    pub(crate) struct Fused;

    impl Madd for Fused {
        #[inline(always)]
        fn madd(a: f64, b: f64, c: f64) -> f64 {
            a.mul_add(b, c)
        }
    }

    /// `1/n!`, `n = 0..=12`.
    const INV_FACT: [f64; 13] = {
        let mut out = [1.0; 13];
        let mut n = 1;
        while n < 13 {
            out[n] = out[n - 1] / n as f64;
            n += 1;
        }
        out
    };

    /// `sum r^n / n!, n = 0..=12` (the Taylor polynomial of [`exp`]) by Estrin's scheme:
    /// pairs of terms, then pairs of pairs in `r^2`, `r^4`, `r^8` (D. E. Knuth, The Art of
    /// Computer Programming, vol. 2, 4.6.4). Three multiplications more than Horner's rule,
    /// but a chain of 4 multiply-adds where Horner's has 12: 5 % less time for Preetham in
    /// the per-direction loops, which are bound by latency more than by the count of
    /// operations (measured on an AMD Zen 5, AVX-512).
    #[inline(always)]
    fn exp_taylor<M: Madd>(r: f64) -> f64 {
        let c = &INV_FACT;
        let r2 = r * r;
        let r4 = r2 * r2;
        let r8 = r4 * r4;
        let a0 = M::madd(c[1], r, c[0]);
        let a1 = M::madd(c[3], r, c[2]);
        let a2 = M::madd(c[5], r, c[4]);
        let a3 = M::madd(c[7], r, c[6]);
        let a4 = M::madd(c[9], r, c[8]);
        let a5 = M::madd(c[11], r, c[10]);
        let b0 = M::madd(a1, r2, a0);
        let b1 = M::madd(a3, r2, a2);
        let b2 = M::madd(a5, r2, a4);
        let d0 = M::madd(b1, r4, b0);
        let d1 = M::madd(c[12], r4, b2);
        M::madd(d1, r8, d0)
    }

    /// `e^x` for `x` in `-700..=700` (clamped there): `x = k ln 2 + r`, `|r| <= ln 2 / 2`, with
    /// `ln 2` split in two (Cody & Waite 1980; the split of fdlibm `e_exp.c`), `e^r` by its Taylor
    /// polynomial of degree 12 (truncation below 1.6e-16 relative), and `2^k` built in the
    /// exponent bits. `k` is rounded with the 1.5 x 2^52 shift, so no float-to-int conversion
    /// is needed.
    #[inline(always)]
    pub(crate) fn exp(x: f64) -> f64 {
        exp_in::<Plain>(x)
    }

    /// [`exp`] with the multiply-adds of `M`.
    #[inline(always)]
    pub(crate) fn exp_in<M: Madd>(x: f64) -> f64 {
        const SHIFT: f64 = 6_755_399_441_055_744.0; // 1.5 * 2^52
        const LN2_HI: f64 = 6.931_471_803_691_238_164_90e-1;
        const LN2_LO: f64 = 1.908_214_929_270_587_700_02e-10;
        let x = x.clamp(-700.0, 700.0);
        let t = M::madd(x, LOG2_E, SHIFT);
        let kf = t - SHIFT;
        let k = (t.to_bits() as i64).wrapping_sub(SHIFT.to_bits() as i64);
        let r = M::madd(-kf, LN2_LO, M::madd(-kf, LN2_HI, x));
        let p = exp_taylor::<M>(r);
        p * f64::from_bits(((k + 1023) as u64) << 52)
    }

    /// `atan(num / den)` for finite `num, den >= 0` (not both zero), in `0..=pi/2`: the Cephes
    /// `atan.c` reduction (to `|x| <= 0.66` through `tan(3 pi/8)` and `pi/4`) and its rational
    /// approximation `x + x z P(z) / Q(z)`, `z = x^2` (S. L. Moshier, Cephes Math Library 2.8,
    /// 2000; the same coefficients as Go's `math/atan.go`), with selects in place of branches.
    #[inline(always)]
    pub(crate) fn atan_ratio(num: f64, den: f64) -> f64 {
        atan_ratio_in::<Plain>(num, den)
    }

    /// [`atan_ratio`] with the multiply-adds of `M`.
    #[inline(always)]
    pub(crate) fn atan_ratio_in<M: Madd>(num: f64, den: f64) -> f64 {
        const TAN_3PI_8: f64 = 2.414_213_562_373_095_048_80;
        const MOREBITS: f64 = 6.123_233_995_736_765_886_130e-17; // pi/2 - FRAC_PI_2
        const P: [f64; 5] = [
            -8.750_608_600_031_904_122_785e-1,
            -1.615_753_718_733_365_076_637e1,
            -7.500_855_792_314_704_667_340e1,
            -1.228_866_684_490_136_173_410e2,
            -6.485_021_904_942_025_371_773e1,
        ];
        const Q: [f64; 5] = [
            2.485_846_490_142_306_297_962e1,
            1.650_270_098_316_988_542_046e2,
            4.328_810_604_912_902_668_951e2,
            4.853_903_996_359_136_964_868e2,
            1.945_506_571_482_613_964_425e2,
        ];
        let big = num > TAN_3PI_8 * den;
        let mid = num > 0.66 * den;
        let (n, d, base, more) = if big {
            (-den, num, FRAC_PI_2, MOREBITS)
        } else if mid {
            (num - den, num + den, FRAC_PI_4, 0.5 * MOREBITS)
        } else {
            (num, den, 0.0, 0.0)
        };
        // x + x z P(z) / Q(z), x = n / d (|x| <= 0.66), z = x^2, Q monic: two divisions in
        // place of the powers of d^2 that a form with one division needs (a vector division
        // issues every few cycles; the powers cost more operations and a longer chain).
        let x = n / d;
        let z = x * x;
        let p = P[1..].iter().fold(P[0], |acc, &c| M::madd(acc, z, c));
        let q = Q[1..].iter().fold(z + Q[0], |acc, &c| M::madd(acc, z, c));
        base + (M::madd(x * z, p / q, x) + more)
    }

    /// `e^x` as the standard library gives it for `x >= -700`, with its upper limit: `+inf`
    /// where `e^x` overflows (above `ln(f64::MAX)` = 709.78), `NaN` for `NaN`; below -700 it
    /// gives `e^-700` (1e-304). [`exp`]'s reduction and polynomial (the same bits where both
    /// are defined), the scale `2^k` applied as `2^(k - 1)` times 2, so that the top end
    /// (`k = 1024`) overflows by itself, with no select. What the bulk path uses for the
    /// gradation `1 + A e^x` (`x = B / cos theta`, which runs off to `-inf` or `+inf` at the
    /// horizon): there an infinite value must stay infinite and keep its diagnostic, while
    /// the lower end cannot show, as `|A| e^-700 < 2^-54` (for `|A| < 5e287`) rounds away
    /// against 1 exactly as `e^x` itself does (so subnormals need no care).
    #[inline(always)]
    #[allow(dead_code)] // the bulk path takes `exp_upper_in`; the tests hold this one to libm
    pub(crate) fn exp_upper(x: f64) -> f64 {
        exp_upper_in::<Plain>(x)
    }

    /// [`exp_upper`] with the multiply-adds of `M`.
    #[inline(always)]
    pub(crate) fn exp_upper_in<M: Madd>(x: f64) -> f64 {
        const SHIFT: f64 = 6_755_399_441_055_744.0; // 1.5 * 2^52
        const LN2_HI: f64 = 6.931_471_803_691_238_164_90e-1;
        const LN2_LO: f64 = 1.908_214_929_270_587_700_02e-10;
        // Past ln(f64::MAX), so that e^x overflows; k stays <= 1024.
        let xc = x.clamp(-700.0, 710.0);
        let t = M::madd(xc, LOG2_E, SHIFT);
        let kf = t - SHIFT;
        let k = (t.to_bits() as i64).wrapping_sub(SHIFT.to_bits() as i64);
        let r = M::madd(-kf, LN2_LO, M::madd(-kf, LN2_HI, xc));
        let p = exp_taylor::<M>(r);
        p * f64::from_bits(((k + 1022) as u64) << 52) * 2.0
    }

    /// `(sin x, cos x)` for `|x| <= 1e6`, branch-free: `x = q pi/2 + r`, `|r| <= pi/4`, with
    /// `pi/2` split in three (twice the Cody-Waite constants `DP1..DP3` of Cephes `sin.c`,
    /// S. L. Moshier, Cephes Math Library 2.8, 2000; Go's `math/sin.go` has the same), and on
    /// `r` the Cephes polynomials `r + r z S(z)` and `1 - z/2 + z^2 C(z)`, `z = r^2` (their
    /// `sincof`, `coscof`); the quadrant `q mod 4` picks and negates by selects. The tests hold
    /// both to 2e-16 absolute and 1e-15 relative (away from the zeros) against the
    /// standard library on 10^6 random angles in `-10..10`.
    #[inline(always)]
    pub(crate) fn sin_cos(x: f64) -> (f64, f64) {
        sin_cos_in::<Plain>(x)
    }

    /// [`sin_cos`] with the multiply-adds of `M`.
    #[inline(always)]
    pub(crate) fn sin_cos_in<M: Madd>(x: f64) -> (f64, f64) {
        const SHIFT: f64 = 6_755_399_441_055_744.0; // 1.5 * 2^52
        const PIO2_1: f64 = 2.0 * 7.853_981_256_484_985_351_56e-1;
        const PIO2_2: f64 = 2.0 * 3.774_894_707_930_798_176_68e-8;
        const PIO2_3: f64 = 2.0 * 2.695_151_429_079_059_526_45e-15;
        const S: [f64; 6] = [
            1.589_623_015_765_465_680_60e-10,
            -2.505_074_776_285_780_728_66e-8,
            2.755_731_362_138_572_452_13e-6,
            -1.984_126_982_958_953_859_96e-4,
            8.333_333_333_322_118_588_78e-3,
            -1.666_666_666_666_663_072_95e-1,
        ];
        const C: [f64; 6] = [
            -1.135_853_652_138_768_173_00e-11,
            2.087_570_084_197_473_167_78e-9,
            -2.755_731_417_929_673_881_12e-7,
            2.480_158_728_885_170_453_48e-5,
            -1.388_888_888_887_305_641_16e-3,
            4.166_666_666_666_659_292_18e-2,
        ];
        let t = M::madd(x, std::f64::consts::FRAC_2_PI, SHIFT);
        let qf = t - SHIFT;
        let q = (t.to_bits() as i64).wrapping_sub(SHIFT.to_bits() as i64);
        let r = M::madd(-qf, PIO2_3, M::madd(-qf, PIO2_2, M::madd(-qf, PIO2_1, x)));
        let z = r * r;
        let horner = |k: &[f64; 6]| k[1..].iter().fold(k[0], |p, &c| M::madd(p, z, c));
        let (ps, pc) = (horner(&S), horner(&C));
        let s = M::madd(r * z, ps, r);
        let c = M::madd(z * z, pc, M::madd(-0.5, z, 1.0));
        let (s1, c1) = if q & 1 != 0 { (c, s) } else { (s, c) };
        let s1 = if q & 2 != 0 { -s1 } else { s1 };
        let c1 = if (q + 1) & 2 != 0 { -c1 } else { c1 };
        (s1, c1)
    }

    #[cfg(test)]
    mod tests {
        use super::*;

        #[test]
        fn exp_matches_the_standard_library() {
            let mut worst: f64 = 0.0;
            for i in 0..=200_000 {
                let x = -40.0 + 80.0 * i as f64 / 200_000.0;
                let e = x.exp();
                worst = worst.max(((exp(x) - e) / e).abs());
            }
            assert!(worst < 1e-15, "{worst}");
            assert_eq!(exp(0.0), 1.0);
            assert!((exp(-700.0) / (-700f64).exp() - 1.0).abs() < 1e-14);
        }

        /// A xorshift64* stream of uniform numbers in `0..1` (Vigna 2016), for reproducible
        /// random inputs without a dependency.
        fn uniform(seed: u64) -> impl Iterator<Item = f64> {
            let mut s = seed;
            std::iter::from_fn(move || {
                s ^= s >> 12;
                s ^= s << 25;
                s ^= s >> 27;
                Some((s.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64)
            })
        }

        #[test]
        fn exp_upper_matches_the_standard_library_with_its_upper_limit() {
            let mut worst: f64 = 0.0;
            for u in uniform(7).take(1_000_000) {
                let x = -700.0 + 1409.78 * u;
                let e = x.exp();
                worst = worst.max(((exp_upper(x) - e) / e).abs());
                if x <= 700.0 {
                    assert_eq!(exp_upper(x).to_bits(), exp(x).to_bits(), "{x}");
                }
            }
            eprintln!("exp_upper: max rel error {worst:e}");
            assert!(worst < 1e-15, "{worst}");
            // The top end: finite up to ln(f64::MAX), then infinite.
            assert!(exp_upper(709.78).is_finite());
            assert!((exp_upper(709.78) / 709.78f64.exp() - 1.0).abs() < 1e-15);
            assert_eq!(exp_upper(709.79), f64::INFINITY);
            assert_eq!(exp_upper(710.0), f64::INFINITY);
            assert_eq!(exp_upper(1e300), f64::INFINITY);
            assert_eq!(exp_upper(f64::INFINITY), f64::INFINITY);
            assert!(exp_upper(f64::NAN).is_nan());
        }

        #[test]
        fn gradations_with_exp_upper_equal_those_with_the_standard_exp() {
            // 1 + A e^x, both ways of rounding, over the whole line, the lower end included:
            // below -700 the same bits as with libm's `exp` (whose subnormals and zeros vanish
            // against 1 as e^-700 does), infinite where it is, and elsewhere the same value to
            // 1e-15 of the terms.
            let mut xs: Vec<f64> = uniform(3)
                .take(200_000)
                .map(|u| -1000.0 + 1720.0 * u)
                .collect();
            xs.extend([
                -745.2,
                -745.1,
                -720.0,
                -700.0,
                709.78,
                709.79,
                f64::INFINITY,
            ]);
            xs.push(f64::NEG_INFINITY);
            for a in [-1.0, -0.3, 0.1, 4.0, 16.0, -1e6] {
                for &x in &xs {
                    let want = [a * x.exp() + 1.0, a.mul_add(x.exp(), 1.0)];
                    let got = [
                        a * exp_upper(x) + 1.0,
                        a.mul_add(exp_upper_in::<Fused>(x), 1.0),
                    ];
                    for (g, w) in got.into_iter().zip(want) {
                        if x < -700.0 {
                            assert_eq!(g.to_bits(), w.to_bits(), "A {a}, x {x}");
                        } else if w.is_infinite() {
                            assert_eq!(g, w, "A {a}, x {x}");
                        } else {
                            let scale = a.abs() * x.exp() + 1.0;
                            assert!((g - w).abs() <= 1e-15 * scale, "A {a}, x {x}: {g} {w}");
                        }
                    }
                }
            }
        }

        #[test]
        fn sin_cos_match_the_standard_library() {
            let (mut abs, mut rel): (f64, f64) = (0.0, 0.0);
            let mut check = |x: f64| {
                let (s, c) = sin_cos(x);
                let (s0, c0) = x.sin_cos();
                abs = abs.max((s - s0).abs()).max((c - c0).abs());
                // Relative error where the value is not near a zero of the function.
                if s0.abs() > 1e-3 {
                    rel = rel.max(((s - s0) / s0).abs());
                }
                if c0.abs() > 1e-3 {
                    rel = rel.max(((c - c0) / c0).abs());
                }
            };
            for u in uniform(11).take(1_000_000) {
                check(-10.0 + 20.0 * u);
            }
            // The angles the bulk path sees: 0..=pi/2 and 0..2pi, with their ends.
            for i in 0..=100_000 {
                check(i as f64 / 100_000.0 * FRAC_PI_2);
                check(i as f64 / 100_000.0 * std::f64::consts::TAU);
            }
            eprintln!("sin_cos: max abs error {abs:e}, max rel error {rel:e}");
            assert!(abs < 2.3e-16, "{abs}");
            assert!(rel < 1.2e-15, "{rel}");
            assert_eq!(sin_cos(0.0), (0.0, 1.0));
            // Near the zeros the error stays a fraction of the value (the three-part pi/2).
            for x in [FRAC_PI_2, std::f64::consts::PI, 1.5 * std::f64::consts::PI] {
                let (s, c) = sin_cos(x);
                let (s0, c0) = x.sin_cos();
                assert!((s - s0).abs() <= 3e-15 * s0.abs(), "{x}: {s:e} {s0:e}");
                assert!((c - c0).abs() <= 3e-15 * c0.abs(), "{x}: {c:e} {c0:e}");
            }
        }

        #[test]
        fn fused_forms_match_the_standard_library() {
            // The bulk path's AVX2 and AVX-512 forms (here each `mul_add` a libm `fma`, the
            // same bits): the bounds of the plain forms above.
            let (mut e, mut sc, mut at): (f64, f64, f64) = (0.0, 0.0, 0.0);
            for u in uniform(13).take(300_000) {
                let x = -700.0 + 1409.0 * u;
                e = e.max((exp_upper_in::<Fused>(x) / x.exp() - 1.0).abs());
                let y = -40.0 + 80.0 * u;
                e = e.max((exp_in::<Fused>(y) / y.exp() - 1.0).abs());
                let w = -10.0 + 20.0 * u;
                let (s, c) = sin_cos_in::<Fused>(w);
                let (s0, c0) = w.sin_cos();
                sc = sc.max((s - s0).abs()).max((c - c0).abs());
                let a = u * FRAC_PI_2;
                let (s, c) = a.sin_cos();
                at = at.max((atan_ratio_in::<Fused>(s, c) - s.atan2(c)).abs());
            }
            eprintln!("fused: exp {e:e}, sin_cos {sc:e}, atan {at:e}");
            assert!(e < 1e-15, "{e}");
            assert!(sc < 2.3e-16, "{sc}");
            assert!(at < 1e-15, "{at}");
            assert_eq!(exp_upper_in::<Fused>(710.0), f64::INFINITY);
            assert_eq!(sin_cos_in::<Fused>(0.0), (0.0, 1.0));
        }

        #[test]
        fn atan_matches_the_standard_library() {
            let mut worst: f64 = 0.0;
            for i in 0..=200_000 {
                let a = i as f64 / 200_000.0 * FRAC_PI_2;
                let (s, c) = a.sin_cos();
                worst = worst.max((atan_ratio(s, c) - s.atan2(c)).abs());
                let t = (i as f64 * 1e-3).powi(3);
                worst = worst.max((atan_ratio(t, 1.0) - t.atan()).abs());
            }
            assert!(worst < 1e-15, "{worst}");
            assert_eq!(atan_ratio(0.0, 1.0), 0.0);
            assert!((atan_ratio(1.0, 0.0) - FRAC_PI_2).abs() < 1e-16);
        }
    }
}

fn run_rows<K: Kernel>(k: &K, rows: &ZenithRows, out: &mut [BulkSample]) {
    let w = rows.width();
    if w == 0 || rows.height() == 0 {
        return;
    }
    let s = k.sun_vector();
    let cols: Vec<(f64, f64)> = rows.azimuths.iter().map(|a| a.sin_cos()).collect();
    let level = simd::level();
    let body = |(r, line): (usize, &mut [BulkSample])| {
        let (st, ct) = rows.zeniths[r].sin_cos();
        let state = k.row(ct);
        match level {
            // SAFETY: the CPU has the features these versions are compiled for (checked by
            // `simd::level`).
            simd::Level::Avx512 => unsafe { simd::row_avx512(k, &state, st, ct, &s, &cols, line) },
            simd::Level::Avx2 => unsafe { simd::row_avx2(k, &state, st, ct, &s, &cols, line) },
            simd::Level::Baseline => row_loop(k, &state, st, ct, &s, &cols, line),
        }
    };
    #[cfg(feature = "parallel")]
    {
        use rayon::prelude::*;
        out.par_chunks_mut(w).enumerate().for_each(body);
    }
    #[cfg(not(feature = "parallel"))]
    out.chunks_mut(w).enumerate().for_each(body);
}

/// Rows of a model without a row kernel: its own `sample` per direction, rows in parallel.
#[cfg(feature = "hosek")]
fn run_rows_each<F>(rows: &ZenithRows, out: &mut [BulkSample], f: F)
where
    F: Fn(&SkyDirection) -> SkySample + Sync,
{
    let w = rows.width();
    if w == 0 || rows.height() == 0 {
        return;
    }
    let body = |(r, line): (usize, &mut [BulkSample])| {
        for (c, o) in line.iter_mut().enumerate() {
            *o = BulkSample::from_sample(&f(&rows.direction(r, c)));
        }
    };
    #[cfg(feature = "parallel")]
    {
        use rayon::prelude::*;
        out.par_chunks_mut(w).enumerate().for_each(body);
    }
    #[cfg(not(feature = "parallel"))]
    out.chunks_mut(w).enumerate().for_each(body);
}

/// The inner loop over one row: one concrete kernel, no calls, no branches but selects.
#[inline(always)]
fn row_loop<K: Kernel>(
    k: &K,
    state: &K::Row,
    st: f64,
    ct: f64,
    s: &[f64; 3],
    cols: &[(f64, f64)],
    line: &mut [BulkSample],
) {
    for (o, &(sa, ca)) in line.iter_mut().zip(cols) {
        let v = [st * sa, st * ca, ct];
        let (g, cg) = gamma_between(&v, s);
        *o = k.eval::<fastmath::Plain>(state, g, cg);
    }
}

/// The same loop compiled for wider vector units where the CPU has them (detected at run time,
/// so the crate itself stays portable). Rust never contracts `a * b + c` into a fused
/// multiply-add on its own, so every version gives bit-identical results.
pub(crate) mod simd {

    use super::{row_loop, BulkSample, Kernel};

    /// The widest vector unit available.
    #[derive(Debug, Clone, Copy, PartialEq, Eq)]
    pub(crate) enum Level {
        /// AVX-512F (with FMA): 8 lanes of f64.
        Avx512,
        /// AVX2 with FMA: 4 lanes.
        Avx2,
        /// What the target guarantees (SSE2 on x86_64: 2 lanes).
        Baseline,
    }

    /// The level of this CPU (the wide levels with FMA, which their tasks are compiled with).
    pub(crate) fn level() -> Level {
        #[cfg(target_arch = "x86_64")]
        {
            let fma = std::arch::is_x86_feature_detected!("fma");
            if std::arch::is_x86_feature_detected!("avx512f") && fma {
                return Level::Avx512;
            }
            if std::arch::is_x86_feature_detected!("avx2") && fma {
                return Level::Avx2;
            }
        }
        Level::Baseline
    }

    macro_rules! wide {
        ($name:ident, $features:literal) => {
            /// [`row_loop`] compiled with more vector features.
            ///
            /// # Safety
            ///
            /// Only where [`level`] reports them.
            #[cfg_attr(target_arch = "x86_64", target_feature(enable = $features))]
            pub(super) unsafe fn $name<K: Kernel>(
                k: &K,
                state: &K::Row,
                st: f64,
                ct: f64,
                s: &[f64; 3],
                cols: &[(f64, f64)],
                line: &mut [BulkSample],
            ) {
                row_loop(k, state, st, ct, s, cols, line)
            }
        };
    }

    wide!(row_avx2, "avx2");
    wide!(row_avx512, "avx512f");
}

mod kernel {
    //! The concrete models' per-row and per-direction arithmetic.

    use super::fastmath::{self, Madd};
    use super::{BulkSample, Kernel};
    use crate::models::cie::CieSky;
    use crate::models::perez_allweather::PerezAllWeatherSky;
    use crate::models::preetham::PreethamSky;
    use crate::perez::{PerezForm, PerezFunction};
    use std::f64::consts::FRAC_PI_2;

    /// The indicatrix of one Perez channel, `1 + C (e^(D gamma) - offset) + E cos^2 gamma`,
    /// as `C e^(D gamma) + (1 - C offset) + E cos^2 gamma` (one subtraction fewer per
    /// direction; the offset is 0 in the original form, `e^(D pi/2)` in the CIE 2003 one, and
    /// no model's coefficients bring the terms near cancelling).
    #[derive(Clone, Copy)]
    struct Indicatrix {
        c: f64,
        d: f64,
        e: f64,
        /// `1 - C offset`.
        base: f64,
    }

    impl Indicatrix {
        fn of(f: &PerezFunction) -> Self {
            let k = f.coefficients;
            // As PerezFunction::new computes it.
            let offset = match f.form {
                PerezForm::Original => 0.0,
                PerezForm::Cie2003 => (k.d * FRAC_PI_2).exp(),
            };
            Self {
                c: k.c,
                d: k.d,
                e: k.e,
                base: 1.0 - k.c * offset,
            }
        }

        /// With the multiply-adds of `M` (for [`fastmath::Plain`]: as written above).
        #[inline(always)]
        fn eval<M: Madd>(&self, gamma: f64, cos2: f64) -> f64 {
            let ed = fastmath::exp_in::<M>(self.d * gamma);
            M::madd(self.e, cos2, M::madd(self.c, ed, self.base))
        }
    }

    /// The gradation of one Perez channel times a factor `s` (the channel's normalisation),
    /// `s (1 + A e^(B / cos theta))` as `(s A) e^(B / cos theta) + s`, in plain arithmetic:
    /// [`PerezFunction::gradation`] with [`super::fastmath::exp_upper`], its horizon limit
    /// (`cos theta <= 0`) taken by a select.
    #[derive(Clone, Copy)]
    struct Gradation {
        /// `A` itself, for [`Gradation::fits_exp_upper`].
        a: f64,
        /// `s A`.
        sa: f64,
        b: f64,
        s: f64,
        /// `s` times the horizon limit.
        horizon: f64,
    }

    impl Gradation {
        fn scaled(f: &PerezFunction, s: f64) -> Self {
            Self {
                a: f.coefficients.a,
                sa: s * f.coefficients.a,
                b: f.coefficients.b,
                s,
                horizon: f.gradation(0.0) * s,
            }
        }

        /// Whether `A e^-700` vanishes against 1 (it does for `|A| < 5.6e287`; the test takes
        /// 1e287, with room to spare), so that [`fastmath::exp_upper`] serves, and the factor
        /// and `s A` are finite, so that the fused form has the values of the plain one (false
        /// for `NaN`).
        fn fits_exp_upper(&self) -> bool {
            self.a.abs() < 1e287 && self.s.is_finite() && self.sa.is_finite()
        }

        #[inline(always)]
        fn eval<M: Madd>(&self, ct: f64) -> f64 {
            let g = M::madd(self.sa, fastmath::exp_upper_in::<M>(self.b / ct), self.s);
            if ct > 0.0 {
                g
            } else {
                self.horizon
            }
        }

        /// As [`Gradation::eval`] with `1 / cos theta` given.
        #[inline(always)]
        fn eval_inv<M: Madd>(&self, ct: f64, inv_ct: f64) -> f64 {
            let g = M::madd(
                self.sa,
                fastmath::exp_upper_in::<M>(self.b * inv_ct),
                self.s,
            );
            if ct > 0.0 {
                g
            } else {
                self.horizon
            }
        }
    }

    /// Preetham: three Perez channels (Y, x, y).
    pub(super) struct Preetham {
        sun: [f64; 3],
        grad: [Gradation; 3],
        f: [PerezFunction; 3],
        ind: [Indicatrix; 3],
        /// `1 / F(0, theta_s)` times the zenith value, per channel (Y: relative, so 1 / F0).
        scale: [f64; 3],
        zenith_luminance: f64,
    }

    impl Preetham {
        pub(super) fn new(s: &PreethamSky) -> Self {
            let m = s.model();
            let [kx, ky] = m.chromaticity_coefficients();
            let f = [
                PerezFunction::new(m.luminance_coefficients(), m.form()),
                PerezFunction::new(kx, m.form()),
                PerezFunction::new(ky, m.form()),
            ];
            let ts = s.sun().zenith();
            let [xz, yz] = s.zenith_chromaticity();
            let scale = [
                1.0 / f[0].at_zenith(ts),
                xz / f[1].at_zenith(ts),
                yz / f[2].at_zenith(ts),
            ];
            Self {
                sun: s.sun().direction().unit_vector(),
                ind: [
                    Indicatrix::of(&f[0]),
                    Indicatrix::of(&f[1]),
                    Indicatrix::of(&f[2]),
                ],
                grad: [
                    Gradation::scaled(&f[0], scale[0]),
                    Gradation::scaled(&f[1], scale[1]),
                    Gradation::scaled(&f[2], scale[2]),
                ],
                scale,
                f,
                zenith_luminance: s.zenith_luminance(),
            }
        }
    }

    impl Kernel for Preetham {
        type Row = [f64; 3];

        fn sun_vector(&self) -> [f64; 3] {
            self.sun
        }

        fn row_fast_holds(&self) -> bool {
            self.grad.iter().all(Gradation::fits_exp_upper)
        }

        #[inline(always)]
        fn row(&self, ct: f64) -> [f64; 3] {
            [
                self.f[0].gradation(ct) * self.scale[0],
                self.f[1].gradation(ct) * self.scale[1],
                self.f[2].gradation(ct) * self.scale[2],
            ]
        }

        /// One division for the three channels: `B / cos theta` as `B (1 / cos theta)`
        /// (a rounding of difference in the exponent, `|B / cos theta|` x 1e-16 relative in
        /// `e^(B / cos theta)`).
        #[inline(always)]
        fn row_fast<M: Madd>(&self, ct: f64) -> [f64; 3] {
            let inv = 1.0 / ct;
            [
                self.grad[0].eval_inv::<M>(ct, inv),
                self.grad[1].eval_inv::<M>(ct, inv),
                self.grad[2].eval_inv::<M>(ct, inv),
            ]
        }

        #[inline(always)]
        fn eval<M: Madd>(&self, row: &[f64; 3], gamma: f64, cg: f64) -> BulkSample {
            let c2 = cg * cg;
            let rel = row[0] * self.ind[0].eval::<M>(gamma, c2);
            BulkSample {
                relative: rel,
                luminance: self.zenith_luminance * rel,
                x: row[1] * self.ind[1].eval::<M>(gamma, c2),
                y: row[2] * self.ind[2].eval::<M>(gamma, c2),
            }
        }
    }

    /// One Perez channel: a CIE sky of types 1..15 (eq. (5)), or the Perez all-weather sky
    /// (eq. (4)).
    pub(super) struct CiePerez {
        sun: [f64; 3],
        grad: Gradation,
        f: PerezFunction,
        ind: Indicatrix,
        inv_norm: f64,
        zenith_luminance: f64,
    }

    impl CiePerez {
        pub(super) fn new(s: &CieSky) -> Option<Self> {
            let k = s.model().sky_type().perez()?;
            let f = PerezFunction::new(k, PerezForm::Cie2003);
            Some(Self {
                sun: s.sun().direction().unit_vector(),
                grad: Gradation::scaled(&f, 1.0 / f.at_zenith(s.sun().zenith())),
                ind: Indicatrix::of(&f),
                inv_norm: 1.0 / f.at_zenith(s.sun().zenith()),
                f,
                zenith_luminance: s.zenith_luminance().unwrap_or(f64::NAN),
            })
        }

        /// The Perez all-weather sky: its Perez function over its own normalisation
        /// (`PerezAllWeatherSky::relative_angles`).
        pub(super) fn all_weather(s: &PerezAllWeatherSky) -> Self {
            let f = *s.perez_function();
            Self {
                sun: s.sun().direction().unit_vector(),
                grad: Gradation::scaled(&f, 1.0 / s.norm()),
                ind: Indicatrix::of(&f),
                inv_norm: 1.0 / s.norm(),
                f,
                zenith_luminance: s.zenith_luminance().unwrap_or(f64::NAN),
            }
        }
    }

    impl Kernel for CiePerez {
        type Row = f64;

        fn sun_vector(&self) -> [f64; 3] {
            self.sun
        }

        fn row_fast_holds(&self) -> bool {
            self.grad.fits_exp_upper()
        }

        #[inline(always)]
        fn row(&self, ct: f64) -> f64 {
            self.f.gradation(ct) * self.inv_norm
        }

        #[inline(always)]
        fn row_fast<M: Madd>(&self, ct: f64) -> f64 {
            self.grad.eval::<M>(ct)
        }

        #[inline(always)]
        fn eval<M: Madd>(&self, row: &f64, gamma: f64, cg: f64) -> BulkSample {
            let rel = row * self.ind.eval::<M>(gamma, cg * cg);
            BulkSample {
                relative: rel,
                luminance: self.zenith_luminance * rel,
                x: f64::NAN,
                y: f64::NAN,
            }
        }
    }

    /// CIE type 16, the traditional overcast sky: `(1 + 2 cos Z) / 3`, a function of the row only.
    pub(super) struct CieOvercast {
        sun: [f64; 3],
        zenith_luminance: f64,
    }

    impl CieOvercast {
        pub(super) fn new(s: &CieSky) -> Self {
            Self {
                sun: s.sun().direction().unit_vector(),
                zenith_luminance: s.zenith_luminance().unwrap_or(f64::NAN),
            }
        }
    }

    impl Kernel for CieOvercast {
        type Row = f64;

        fn sun_vector(&self) -> [f64; 3] {
            self.sun
        }

        #[inline(always)]
        fn row(&self, ct: f64) -> f64 {
            (1.0 + 2.0 * ct) / 3.0
        }

        #[inline(always)]
        fn row_fast<M: Madd>(&self, ct: f64) -> f64 {
            self.row(ct)
        }

        #[inline(always)]
        fn eval<M: Madd>(&self, row: &f64, _gamma: f64, _cg: f64) -> BulkSample {
            BulkSample {
                relative: *row,
                luminance: self.zenith_luminance * row,
                x: f64::NAN,
                y: f64::NAN,
            }
        }
    }
}

#[cfg(test)]
mod bulk_tests {
    use super::*;
    use crate::angles::Sun;
    use crate::models::Model;
    use std::f64::consts::FRAC_PI_2;

    fn rel_close(a: f64, b: f64, tol: f64) -> bool {
        if a.is_nan() || b.is_nan() {
            return a.is_nan() && b.is_nan();
        }
        (a - b).abs() <= tol * a.abs().max(b.abs()).max(1e-300)
    }

    fn assert_same(fast: &BulkSample, plain: &SkySample, ctx: &str) {
        let p = BulkSample::from_sample(plain);
        assert!(
            rel_close(fast.relative, p.relative, 1e-12),
            "{ctx}: {fast:?} vs {p:?}"
        );
        assert!(
            rel_close(fast.luminance, p.luminance, 1e-12),
            "{ctx}: {fast:?} vs {p:?}"
        );
        assert!(rel_close(fast.x, p.x, 1e-12), "{ctx}: {fast:?} vs {p:?}");
        assert!(rel_close(fast.y, p.y, 1e-12), "{ctx}: {fast:?} vs {p:?}");
    }

    fn grid() -> ZenithRows {
        // Rows from the zenith to the horizon itself, columns round the circle and beyond.
        let z: Vec<f64> = (0..=46).map(|i| i as f64 * FRAC_PI_2 / 46.0).collect();
        let a: Vec<f64> = (0..97).map(|i| -0.3 + i as f64 * 0.07).collect();
        ZenithRows::new(z, a).unwrap()
    }

    #[test]
    fn bulk_rows_equal_plain_samples() {
        let specs = [
            "preetham:T=2",
            "preetham:T=3.7,coefficients=code",
            "preetham-cie:T=6",
            "preetham:T=12",
            "cie:type=1,Lz=3000",
            "cie:type=7",
            "cie:type=12,Dv=20000",
            "cie:type=15,Lz=1",
            "cie:type=16,Lz=2000",
            "perez:dni=600,dhi=150,doy=172",
            #[cfg(feature = "hosek")]
            "hosek:T=3,albedo=0.1",
        ];
        let g = grid();
        let mut out = vec![BulkSample::default(); g.len()];
        for spec in specs {
            for (sz, sa) in [(0.0, 0.0), (35.0, 123.0), (70.0, 350.0), (89.5, 90.0)] {
                let sky = Model::parse(spec)
                    .unwrap()
                    .sky(Sun::from_degrees(sz, sa).unwrap())
                    .unwrap();
                evaluate_rows(&sky, &g, &mut out);
                for r in 0..g.height() {
                    for c in 0..g.width() {
                        let d = g.direction(r, c);
                        let ctx = format!("{spec} sun ({sz}, {sa}) row {r} col {c}");
                        assert_same(&out[r * g.width() + c], &sky.sample(&d), &ctx);
                    }
                }
            }
        }
    }

    #[test]
    fn bulk_directions_equal_plain_samples_and_hit_the_sun() {
        let sun = Sun::from_degrees(40.0, 200.0).unwrap();
        let sky = Model::parse("preetham:T=2.5").unwrap().sky(sun).unwrap();
        let mut dirs: Vec<SkyDirection> = (0..5000)
            .map(|i| {
                let z = (i as f64 * 0.618_034).fract() * FRAC_PI_2;
                let a = (i as f64 * 0.414_214).fract() * 7.0;
                SkyDirection::new(z, a).unwrap()
            })
            .collect();
        // The sun itself and a direction a hair from it (where acos would lose digits).
        dirs.push(sun.direction());
        dirs.push(SkyDirection::new(sun.zenith() + 1e-9, sun.azimuth()).unwrap());
        let mut out = vec![BulkSample::default(); dirs.len()];
        evaluate_directions(&sky, &dirs, &mut out);
        for (k, d) in dirs.iter().enumerate() {
            assert_same(&out[k], &sky.sample(d), &format!("direction {k}"));
        }
    }

    /// Random directions of the upper hemisphere (xorshift64*, reproducible), with the zenith,
    /// the horizon, the ends of the azimuth range, the sun and a hair from it.
    fn random_directions(n: usize, seed: u64, sun: &Sun) -> Vec<SkyDirection> {
        let mut s = seed;
        let mut u = move || {
            s ^= s >> 12;
            s ^= s << 25;
            s ^= s >> 27;
            (s.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut dirs: Vec<SkyDirection> = (0..n)
            .map(|_| {
                let z = u().acos().min(FRAC_PI_2); // uniform in solid angle
                SkyDirection::new(z, u() * std::f64::consts::TAU).unwrap()
            })
            .collect();
        for (z, a) in [
            (0.0, 0.0),
            (FRAC_PI_2, 0.0),
            (FRAC_PI_2, 3.0),
            (FRAC_PI_2 - 1e-12, 1.0),
            (0.7, std::f64::consts::TAU - 1e-15),
            (1e-300, 5.0),
        ] {
            dirs.push(SkyDirection::new(z, a).unwrap());
        }
        dirs.push(sun.direction());
        dirs.push(SkyDirection::new((sun.zenith() - 1e-9).max(0.0), sun.azimuth()).unwrap());
        dirs
    }

    #[test]
    fn fast_directions_equal_plain_samples_for_every_model() {
        // The fast path (blocks, fast sin/cos/exp/atan, parallel tasks) against `Sky::sample`
        // on random directions: 1e-12 relative for every model and value (Hosek-Wilkie: the
        // crate's own f32 code on both paths).
        let specs = [
            "preetham:T=2",
            "preetham:T=1.1",
            "preetham:T=3.7,coefficients=code",
            "preetham-cie:T=6",
            "cie:type=1,Lz=3000",
            "cie:type=5",
            "cie:type=12,Dv=20000",
            "cie:type=16,Lz=2000",
            "perez:dni=600,dhi=150,doy=172",
            "perez:epsilon=1.1,delta=0.3",
            #[cfg(feature = "hosek")]
            "hosek:T=3,albedo=0.1",
            "physical:aod=0.1",
        ];
        for spec in specs {
            for (sz, sa) in [(0.0, 0.0), (35.0, 123.0), (70.0, 350.0), (89.5, 90.0)] {
                if spec.starts_with("physical") && sz != 35.0 {
                    continue; // one sun: its multiple scattering takes a while to solve
                }
                let sun = Sun::from_degrees(sz, sa).unwrap();
                let sky = Model::parse(spec).unwrap().sky(sun).unwrap();
                // More than one parallel task, and a last block that is not full.
                let dirs = random_directions(40_000 + 37, 0x5eed ^ sz.to_bits(), &sun);
                let mut out = vec![BulkSample::default(); dirs.len()];
                evaluate_directions(&sky, &dirs, &mut out);
                for (k, d) in dirs.iter().enumerate() {
                    let p = BulkSample::from_sample(&sky.sample(d));
                    let f = out[k];
                    let ok = |a: f64, b: f64| a == b || rel_close(a, b, 1e-12);
                    assert!(
                        ok(f.relative, p.relative)
                            && ok(f.luminance, p.luminance)
                            && ok(f.x, p.x)
                            && ok(f.y, p.y),
                        "{spec} sun ({sz}, {sa}) direction {k} {d:?}: {f:?} vs {p:?}"
                    );
                }
            }
        }
    }

    #[test]
    fn degrees_give_the_bits_of_directions_and_the_same_findings() {
        let sun = Sun::from_degrees(40.0, 200.0).unwrap();
        let mut z: Vec<f64> = (0..20_000)
            .map(|i| (i as f64 * 0.618_034).fract() * 90.0)
            .collect();
        let mut a: Vec<f64> = (0..20_000)
            .map(|i| -400.0 + (i as f64 * 0.414_214).fract() * 1200.0)
            .collect();
        z.extend([90.0, 0.0, -0.0, 90.0]);
        a.extend([-0.0, 360.0, 1e300, -720.0]);
        for spec in [
            "preetham:T=1.1",
            "cie:type=3",
            "perez:dni=300,dhi=200,doy=10",
        ] {
            let sky = Model::parse(spec).unwrap().sky(sun).unwrap();
            let dirs: Vec<SkyDirection> = z
                .iter()
                .zip(&a)
                .map(|(&z, &a)| SkyDirection::from_degrees(z, a).unwrap())
                .collect();
            let mut each = vec![BulkSample::default(); dirs.len()];
            evaluate_directions(&sky, &dirs, &mut each);
            let n = z.len();
            let (mut l, mut r, mut x, mut y) =
                (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
            let cols = Columns {
                luminance: &mut l,
                relative: &mut r,
                x: &mut x,
                y: &mut y,
            };
            let log = evaluate_degrees(&sky, &z, &a, cols).unwrap();
            for k in 0..n {
                let b = BulkSample {
                    relative: r[k],
                    luminance: l[k],
                    x: x[k],
                    y: y[k],
                };
                assert_eq!(
                    format!("{:?}", b),
                    format!("{:?}", each[k]),
                    "{spec} direction {k}"
                );
            }
            let field = SkyField::evaluate(&sky, dirs.clone());
            assert_eq!(
                log.lines(),
                directions_diagnostics(&sky, &dirs, &each).lines()
            );
            assert_eq!(log.lines(), field.diagnostics.lines(), "{spec}");
        }
        // The first invalid pair, with from_degrees' own error.
        let sky = Model::parse("cie:type=7").unwrap().sky(sun).unwrap();
        let mut bad_z = z.clone();
        let mut bad_a = a.clone();
        bad_z[17_000] = 90.000_001;
        bad_a[18_000] = f64::NAN;
        bad_z[19_000] = f64::NAN;
        let n = z.len();
        let (mut l, mut r, mut x, mut y) = (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        for (bz, ba, at) in [
            (&bad_z, &a, 17_000),
            (&z, &bad_a, 18_000),
            (&bad_z, &bad_a, 17_000),
        ] {
            let e = evaluate_degrees(
                &sky,
                bz,
                ba,
                Columns {
                    luminance: &mut l,
                    relative: &mut r,
                    x: &mut x,
                    y: &mut y,
                },
            )
            .unwrap_err();
            assert_eq!(e.index, at);
            let want = SkyDirection::from_degrees(bz[at], ba[at]).unwrap_err();
            assert_eq!(e.error.to_string(), want.to_string());
        }
    }

    #[test]
    fn bulk_diagnostics_find_what_the_field_finds() {
        // T = 1.1: the gradation diverges at the horizon row.
        let sky = Model::parse("preetham:T=1.1")
            .unwrap()
            .sky(Sun::from_degrees(40.0, 0.0).unwrap())
            .unwrap();
        let g = grid();
        let mut out = vec![BulkSample::default(); g.len()];
        evaluate_rows(&sky, &g, &mut out);
        let log = bulk_diagnostics(&sky, &g, &out);
        let dirs: Vec<SkyDirection> = (0..g.height())
            .flat_map(|r| (0..g.width()).map(move |c| (r, c)))
            .map(|(r, c)| g.direction(r, c))
            .collect();
        let mut each = vec![BulkSample::default(); dirs.len()];
        evaluate_directions(&sky, &dirs, &mut each);
        let log_dirs = directions_diagnostics(&sky, &dirs, &each);
        let field = SkyField::evaluate(&sky, dirs);
        let kinds = |l: &DiagnosticLog| {
            let mut k: Vec<_> = l.entries().iter().map(|(d, n)| (d.kind, *n)).collect();
            k.sort();
            k
        };
        assert!(!log.is_empty());
        assert_eq!(kinds(&log), kinds(&field.diagnostics));
        assert_eq!(kinds(&log_dirs), kinds(&field.diagnostics));
    }

    #[test]
    fn every_vector_width_gives_the_same_bits() {
        let sky = Model::parse("preetham:T=2.7")
            .unwrap()
            .sky(Sun::from_degrees(33.0, 77.0).unwrap())
            .unwrap();
        let Sky::Preetham(p) = &sky else {
            unreachable!()
        };
        let k = kernel::Preetham::new(p);
        let s = k.sun_vector();
        let cols: Vec<(f64, f64)> = (0..1001).map(|i| (i as f64 * 0.0063).sin_cos()).collect();
        let (st, ct) = 0.9f64.sin_cos();
        let state = k.row(ct);
        let mut base = vec![BulkSample::default(); cols.len()];
        row_loop(&k, &state, st, ct, &s, &cols, &mut base);
        let level = simd::level();
        let mut wide = vec![BulkSample::default(); cols.len()];
        if matches!(level, simd::Level::Avx2 | simd::Level::Avx512) {
            // SAFETY: the CPU has AVX2 (every AVX-512 CPU has it too).
            unsafe { simd::row_avx2(&k, &state, st, ct, &s, &cols, &mut wide) };
            assert_eq!(base, wide);
        }
        if level == simd::Level::Avx512 {
            // SAFETY: the CPU has AVX-512F.
            unsafe { simd::row_avx512(&k, &state, st, ct, &s, &cols, &mut wide) };
            assert_eq!(base, wide);
        }
    }

    #[test]
    fn needs_check_is_the_plain_predicate() {
        // The vectorisable form against the plain one on every combination of special values.
        let plain = |b: &BulkSample| {
            !(b.relative >= 0.0 && b.relative.is_finite())
                || b.luminance < 0.0
                || b.luminance.is_infinite()
                || b.x < 0.0
                || b.y < 0.0
                || b.x + b.y > 1.0
                || b.x.is_infinite()
                || b.y.is_infinite()
        };
        let v = [
            0.0,
            -0.0,
            0.3,
            0.8,
            1.0,
            -1e-300,
            f64::MAX,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
        ];
        for &relative in &v {
            for &luminance in &v {
                for &x in &v {
                    for &y in &v {
                        let b = BulkSample {
                            relative,
                            luminance,
                            x,
                            y,
                        };
                        assert_eq!(b.needs_check(), plain(&b), "{b:?}");
                        // The block form: this sample at a few places of a column of clean
                        // ones, with and without chromaticity.
                        for clean_xy in [0.3, f64::NAN] {
                            for at in [0, 5, 8, 16, 18] {
                                let mut cols = [
                                    vec![0.5; 19],
                                    vec![100.0; 19],
                                    vec![clean_xy; 19],
                                    vec![clean_xy; 19],
                                ];
                                cols[0][at] = relative;
                                cols[1][at] = luminance;
                                cols[2][at] = x;
                                cols[3][at] = y;
                                let [r, l, xs, ys] = &cols;
                                assert_eq!(
                                    BulkSample::any_needs_check(r, l, xs, ys),
                                    b.needs_check(),
                                    "{b:?} at {at}"
                                );
                            }
                        }
                    }
                }
            }
        }
        let clean = [
            vec![0.5; 19],
            vec![f64::NAN; 19],
            vec![f64::NAN; 19],
            vec![f64::NAN; 19],
        ];
        assert!(!BulkSample::any_needs_check(
            &clean[0], &clean[1], &clean[2], &clean[3]
        ));
        assert!(!BulkSample::any_needs_check(&[], &[], &[], &[]));
    }

    #[test]
    fn bad_grids_are_refused() {
        assert!(ZenithRows::new(vec![2.0], vec![0.0]).is_err());
        assert!(ZenithRows::new(vec![0.5], vec![f64::NAN]).is_err());
        let g = ZenithRows::new(vec![], vec![0.0]).unwrap();
        assert!(g.is_empty());
    }
}
