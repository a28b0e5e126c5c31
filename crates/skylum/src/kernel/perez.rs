//! The Perez function in the bulk path's arithmetic: one channel's indicatrix and gradation in
//! forms that vectorise (Perez, Seals and Michalsky 1993, eq. (1); CIE S 011/E:2003, eq. (1)-(3)),
//! and the kernel of a sky that is one relative Perez channel times a zenith luminance, which
//! the CIE skies of types 1..15 and the Perez all-weather sky share.

use super::Kernel;
use crate::bulk::BulkSample;
use crate::math::fastmath::{self, Madd};
use crate::perez::{PerezForm, PerezFunction};
use std::f64::consts::FRAC_PI_2;

/// The indicatrix of one Perez channel, `1 + C (e^(D gamma) - offset) + E cos^2 gamma`,
/// as `C e^(D gamma) + (1 - C offset) + E cos^2 gamma` (one subtraction fewer per
/// direction; the offset is 0 in the original form, `e^(D pi/2)` in the CIE 2003 one, and
/// no model's coefficients bring the terms near cancelling).
#[derive(Clone, Copy)]
pub(crate) struct Indicatrix {
    c: f64,
    d: f64,
    e: f64,
    /// `1 - C offset`.
    base: f64,
}

impl Indicatrix {
    pub(crate) fn of(f: &PerezFunction) -> Self {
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
    pub(crate) fn eval<M: Madd>(&self, gamma: f64, cos2: f64) -> f64 {
        let ed = fastmath::exp_in::<M>(self.d * gamma);
        M::madd(self.e, cos2, M::madd(self.c, ed, self.base))
    }
}

/// The gradation of one Perez channel times a factor `s` (the channel's normalisation),
/// `s (1 + A e^(B / cos theta))` as `(s A) e^(B / cos theta) + s`, in plain arithmetic:
/// [`PerezFunction::gradation`] with [`fastmath::exp_upper`], its horizon limit
/// (`cos theta <= 0`) taken by a select.
#[derive(Clone, Copy)]
pub(crate) struct Gradation {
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
    pub(crate) fn scaled(f: &PerezFunction, s: f64) -> Self {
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
    pub(crate) fn fits_exp_upper(&self) -> bool {
        self.a.abs() < 1e287 && self.s.is_finite() && self.sa.is_finite()
    }

    #[inline(always)]
    pub(crate) fn eval<M: Madd>(&self, ct: f64) -> f64 {
        let g = M::madd(self.sa, fastmath::exp_upper_in::<M>(self.b / ct), self.s);
        if ct > 0.0 {
            g
        } else {
            self.horizon
        }
    }

    /// As [`Gradation::eval`] with `1 / cos theta` given.
    #[inline(always)]
    pub(crate) fn eval_inv<M: Madd>(&self, ct: f64, inv_ct: f64) -> f64 {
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

/// One relative Perez channel times a zenith luminance: a CIE sky of types 1..15 (CIE 2003,
/// eq. (5)) or the Perez all-weather sky (Perez et al. 1993, eq. (4)). No chromaticity.
pub(crate) struct PerezLuminance {
    sun: [f64; 3],
    grad: Gradation,
    f: PerezFunction,
    ind: Indicatrix,
    inv_norm: f64,
    zenith_luminance: f64,
}

impl PerezLuminance {
    /// The kernel of `f / norm` times `zenith_luminance` (`NaN` for a relative sky), the sun in
    /// the direction of the unit vector `sun`.
    pub(crate) fn new(f: PerezFunction, norm: f64, sun: [f64; 3], zenith_luminance: f64) -> Self {
        Self {
            sun,
            grad: Gradation::scaled(&f, 1.0 / norm),
            ind: Indicatrix::of(&f),
            inv_norm: 1.0 / norm,
            f,
            zenith_luminance,
        }
    }
}

impl Kernel for PerezLuminance {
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
