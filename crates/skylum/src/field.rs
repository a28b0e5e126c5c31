//! Evaluating a sky over many directions.
//!
//! A [`SkyField`] holds the directions and the values a sky takes there, with the diagnostics
//! gathered on the way: what every analysis and picture downstream reads.

use crate::angles::SkyDirection;
use crate::diagnostics::{check_sample, DiagnosticLog};
use crate::math::fastmath;
use crate::models::Sky;
use crate::sample::SkySample;

pub use crate::bulk::{Availability, BadDirection, BulkSample, Columns, ZenithRows};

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
/// kernels, and so does Hosek-Wilkie (`models::hosek::kernel`); the physical sky its own row
/// loop (its tables' row once per zenith angle).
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
        #[cfg(feature = "hosek")]
        Sky::Hosek(s) => match s.kernel() {
            crate::models::hosek::kernel::Kernels::Tristimulus(k) => run_rows(&k, rows, out),
            crate::models::hosek::kernel::Kernels::Spectral(k) => run_rows(&k, rows, out),
        },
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
/// functions), its tables gathered, and a vectorised pass for the chromaticity; Hosek-Wilkie
/// a vectorised pass for the geometry and one for its channels (`models::hosek::kernel`).
/// [`evaluate_degrees`] gives the same bits from degrees.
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

fn run_rows<K: Kernel>(k: &K, rows: &ZenithRows, out: &mut [BulkSample]) {
    let w = rows.width();
    if w == 0 || rows.height() == 0 {
        return;
    }
    let s = k.sun_vector();
    let cols: Vec<(f64, f64)> = rows.azimuths().iter().map(|a| a.sin_cos()).collect();
    let level = simd::level();
    let body = |(r, line): (usize, &mut [BulkSample])| {
        let (st, ct) = rows.zeniths()[r].sin_cos();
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
    pub(crate) use crate::math::simd::{level, Level};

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

mod kernel;

#[cfg(test)]
mod bulk_tests;
