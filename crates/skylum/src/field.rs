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
