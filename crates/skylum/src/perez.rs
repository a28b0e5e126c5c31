//! The Perez function family: one home for every Perez-type model in skylum.
//!
//! Perez, Seals & Ineichen (1993) describe the sky as the product of a *gradation* term in the
//! view zenith angle `theta` and an *indicatrix* (scattering) term in the angle `gamma` to the
//! sun. Two forms are in use (Zotti et al. 2007, eqs. (4) and (5)):
//!
//! - [`PerezForm::Original`], eq. (4), used by Preetham et al. (1999) and the Perez all-weather
//!   model: `F(theta, gamma) = (1 + A e^(B / cos theta)) (1 + C e^(D gamma) + E cos^2 gamma)`;
//! - [`PerezForm::Cie2003`], eq. (5), the form of ISO 15469:2004 / CIE S 011/E:2003:
//!   `F(theta, gamma) = (1 + A e^(B / cos theta)) (1 + C (e^(D gamma) - e^(D pi/2)) + E cos^2 gamma)`.
//!
//! A model's value in a direction is its zenith value times `F(theta, gamma) / F(0, theta_s)`
//! (the review's eq. (3)).
//!
//! At the horizon (`theta = pi/2`), `cos theta` is zero (or a rounding error from it). For
//! `B < 0`, `e^(B / cos theta)` tends to 0 and the gradation to 1, which is the limit the CIE
//! standard prescribes at `Z = 90 deg`; skylum evaluates that limit exactly rather than relying on
//! the sign of a rounding error. For `B > 0` (Preetham's luminance at `T < 1.2`) the gradation
//! diverges: the result is `+inf`, which the models report as a diagnostic.

use std::f64::consts::FRAC_PI_2;

/// Which form of the Perez function.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum PerezForm {
    /// Zotti et al. 2007 eq. (4); Perez et al. 1993; Preetham et al. 1999 eq. (3).
    Original,
    /// Zotti et al. 2007 eq. (5); ISO 15469:2004 / CIE S 011/E:2003.
    Cie2003,
}

/// The five coefficients `A..E` of a Perez function (the CIE standard calls them `a..e`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PerezCoefficients {
    /// Gradation amplitude `A` (CIE `a`).
    pub a: f64,
    /// Gradation exponent `B` (CIE `b`).
    pub b: f64,
    /// Indicatrix amplitude `C` (CIE `c`).
    pub c: f64,
    /// Indicatrix exponent `D` (CIE `d`).
    pub d: f64,
    /// Forward-scattering term `E` (CIE `e`).
    pub e: f64,
}

/// A Perez function: coefficients with the form they are used in.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PerezFunction {
    /// The coefficients.
    pub coefficients: PerezCoefficients,
    /// The form.
    pub form: PerezForm,
    /// `e^(D pi/2)` for the CIE form (0 for the original form), precomputed.
    indicatrix_offset: f64,
}

impl PerezFunction {
    /// A Perez function of the given form.
    pub fn new(coefficients: PerezCoefficients, form: PerezForm) -> Self {
        let indicatrix_offset = match form {
            PerezForm::Original => 0.0,
            PerezForm::Cie2003 => (coefficients.d * FRAC_PI_2).exp(),
        };
        Self {
            coefficients,
            form,
            indicatrix_offset,
        }
    }

    /// Gradation `1 + A e^(B / cos theta)`, from `cos theta` (eqs. (4), (5), first factor).
    ///
    /// At `cos theta <= 0` (the horizon) the limit `1` is returned for `B < 0`, `1 + A` for
    /// `B = 0`, and `+inf` (or `-inf` for `A < 0`) for `B > 0`.
    #[inline]
    pub fn gradation(&self, cos_theta: f64) -> f64 {
        let PerezCoefficients { a, b, .. } = self.coefficients;
        if cos_theta > 0.0 {
            1.0 + a * (b / cos_theta).exp()
        } else if b < 0.0 {
            1.0
        } else if b == 0.0 {
            1.0 + a
        } else {
            1.0 + a * f64::INFINITY
        }
    }

    /// Indicatrix `1 + C e^(D gamma) + E cos^2 gamma` (eq. (4)) or
    /// `1 + C (e^(D gamma) - e^(D pi/2)) + E cos^2 gamma` (eq. (5)), with `cos gamma` given
    /// alongside `gamma` so callers that have it need not recompute it.
    #[inline]
    pub fn indicatrix(&self, gamma: f64, cos_gamma: f64) -> f64 {
        let PerezCoefficients { c, d, e, .. } = self.coefficients;
        1.0 + c * ((d * gamma).exp() - self.indicatrix_offset) + e * cos_gamma * cos_gamma
    }

    /// `F(theta, gamma)`, the product of gradation and indicatrix.
    #[inline]
    pub fn eval(&self, theta: f64, gamma: f64) -> f64 {
        self.gradation(theta.cos()) * self.indicatrix(gamma, gamma.cos())
    }

    /// `F(0, theta_s)`: the value at the zenith, the denominator of eq. (3).
    pub fn at_zenith(&self, sun_zenith: f64) -> f64 {
        self.gradation(1.0) * self.indicatrix(sun_zenith, sun_zenith.cos())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn coeffs(a: f64, b: f64, c: f64, d: f64, e: f64) -> PerezCoefficients {
        PerezCoefficients { a, b, c, d, e }
    }

    #[test]
    fn cie_vectors_from_colour_science() {
        // colour-science test_cie2003.py: gradation group I (4.0, -0.7) at Z = 0 and
        // indicatrix group 4 (10, -3, 0.45) at chi = 30 deg.
        let f = PerezFunction::new(coeffs(4.0, -0.7, 10.0, -3.0, 0.45), PerezForm::Cie2003);
        assert!((f.gradation(1.0) - 2.986_341_2).abs() < 1e-7);
        let g = 30f64.to_radians();
        assert!((f.indicatrix(g, g.cos()) - 3.326_462_853_296_32).abs() < 1e-12);
    }

    #[test]
    fn horizon_limits() {
        let f = PerezFunction::new(coeffs(4.0, -0.7, 0.0, -1.0, 0.0), PerezForm::Cie2003);
        assert_eq!(f.gradation(0.0), 1.0);
        assert!((f.gradation(FRAC_PI_2.cos()) - 1.0).abs() < 1e-300);
        let g = PerezFunction::new(coeffs(0.5, 0.1, 0.0, -1.0, 0.0), PerezForm::Original);
        assert_eq!(g.gradation(0.0), f64::INFINITY);
        let h = PerezFunction::new(coeffs(0.5, 0.0, 0.0, -1.0, 0.0), PerezForm::Original);
        assert_eq!(h.gradation(0.0), 1.5);
    }

    #[test]
    fn forms_differ_by_the_constant_offset() {
        let k = coeffs(-1.0, -0.32, 10.0, -3.0, 0.45);
        let o = PerezFunction::new(k, PerezForm::Original);
        let c = PerezFunction::new(k, PerezForm::Cie2003);
        let g = 1.1;
        let diff = o.indicatrix(g, g.cos()) - c.indicatrix(g, g.cos());
        assert!((diff - 10.0 * (-3.0 * FRAC_PI_2).exp()).abs() < 1e-14);
    }
}
