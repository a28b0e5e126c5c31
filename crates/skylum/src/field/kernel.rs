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

/// Hosek-Wilkie: its own kernel (`models::hosek::kernel`), three channels or eleven bands.
#[cfg(feature = "hosek")]
impl<const N: usize> Kernel for crate::models::hosek::kernel::Kernel<N> {
    type Row = crate::models::hosek::kernel::Row<N>;

    fn sun_vector(&self) -> [f64; 3] {
        self.sun_vector()
    }

    #[inline(always)]
    fn row(&self, ct: f64) -> Self::Row {
        self.row(ct)
    }

    #[inline(always)]
    fn row_fast<M: Madd>(&self, ct: f64) -> Self::Row {
        self.row_in::<M>(ct)
    }

    #[inline(always)]
    fn eval<M: Madd>(&self, row: &Self::Row, gamma: f64, cg: f64) -> BulkSample {
        let [relative, luminance, x, y] = self.eval::<M>(row, gamma, cg);
        BulkSample {
            relative,
            luminance,
            x,
            y,
        }
    }
}
