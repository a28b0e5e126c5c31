//! Preetham, Shirley & Smits 1999, "A Practical Analytic Model for Daylight" (SIGGRAPH '99),
//! the model the review (Zotti et al. 2007) examines.
//!
//! Luminance `Y` and chromaticity `x`, `y` each follow the Perez function (eq. (4) of the review)
//! with coefficients linear in the turbidity `T` (Preetham et al. 1999, appendix A.2), scaled to
//! the zenith values of appendix A.2 (luminance: the review's eqs. (1)-(2); chromaticity: a cubic
//! in `theta_s` times a quadratic in `T`). The review's trial variant `preetham-cie` uses the
//! CIE 2003 form, eq. (5), in place of eq. (4) with the same coefficients.
//!
//! Two coefficient sets are in circulation: the paper's (4 decimals; the default) and the original
//! sample code's (5 decimals, as carried by Mitsuba 0.6 `sky.cpp` and Sunflow `SunSkyLight.java`).
//! Each set brings its own zenith chromaticity matrices, which differ in the last digit.
//!
//! Units: the paper writes zenith luminance in kcd/m^2; skylum converts once, in
//! [`Preetham::zenith_luminance`], and speaks cd/m^2 everywhere else.

use super::{
    Domain, FitLevel, FitParam, FitScan, FitSearch, FitSpace, ModelInfo, ModelKind, ParamInfo,
    SkyKind, Slider, Spectra, ZenithLevel,
};
use crate::bulk::BulkSample;
use crate::kernel::perez::{Gradation, Indicatrix};
use crate::kernel::{BulkVisitor, Kernel};
use crate::math::fastmath::Madd;
use crate::sunlight::SunDisc;
use crate::angles::{SkyDirection, Sun};
use crate::diagnostics::{Diagnostic, DiagnosticKind};
use crate::error::{Error, Range};
use crate::perez::{PerezCoefficients, PerezForm, PerezFunction};
use crate::sample::SkySample;
use crate::spec::SpecParams;
use std::f64::consts::PI;

/// Valid turbidity: the model is computed from `T = 1` (a perfectly clean atmosphere, the
/// smallest physical value of `T = (tau_m + tau_h) / tau_m`) upward.
pub const TURBIDITY_RANGE: Range = Range::at_least(1.0, "");
/// The turbidities Preetham et al. fitted to (review, section 3 and 7).
pub const FITTED_TURBIDITY: (f64, f64) = (2.0, 6.0);
/// From this turbidity on the atmosphere is haze (review, section 3, "Turbidity").
pub const HAZE_TURBIDITY: f64 = 10.0;
/// A sun this close to the horizon (degrees of altitude) gets a diagnostic: the review's Fig. 1
/// shows the zenith luminance failing there (`theta_s > 85 deg`).
pub const LOW_SUN_ALTITUDE_DEG: f64 = 5.0;

/// Which published digits of the coefficients to use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum CoefficientSet {
    /// The paper's appendix A.2, 4 decimals (the default).
    Paper,
    /// The original sample code's 5 decimals (Mitsuba 0.6, Sunflow).
    Code,
}

impl CoefficientSet {
    /// The name used in specs: `paper` or `code`.
    pub fn name(&self) -> &'static str {
        match self {
            CoefficientSet::Paper => "paper",
            CoefficientSet::Code => "code",
        }
    }
}

/// Linear functions of `T` for `A..E`: `[slope, intercept]` each (Preetham et al. 1999, A.2).
type LinearInT = [[f64; 2]; 5];

/// Paper coefficients (4 decimals), luminance `Y` [Preetham 1999 A.2; models.md section 3].
const PAPER_Y: LinearInT = [
    [0.1787, -1.4630],
    [-0.3554, 0.4275],
    [-0.0227, 5.3251],
    [0.1206, -2.5771],
    [-0.0670, 0.3703],
];
/// Paper coefficients, chromaticity `x`.
const PAPER_X: LinearInT = [
    [-0.0193, -0.2592],
    [-0.0665, 0.0008],
    [-0.0004, 0.2125],
    [-0.0641, -0.8989],
    [-0.0033, 0.0452],
];
/// Paper coefficients, chromaticity `y`.
const PAPER_YC: LinearInT = [
    [-0.0167, -0.2608],
    [-0.0950, 0.0092],
    [-0.0079, 0.2102],
    [-0.0441, -1.6537],
    [-0.0109, 0.0529],
];
/// Sample-code coefficients (5 decimals), luminance `Y` [Mitsuba 0.6 sky.cpp; Sunflow].
const CODE_Y: LinearInT = [
    [0.17872, -1.46303],
    [-0.35540, 0.42749],
    [-0.02266, 5.32505],
    [0.12064, -2.57705],
    [-0.06696, 0.37027],
];
/// Sample-code coefficients, chromaticity `x`.
const CODE_X: LinearInT = [
    [-0.01925, -0.25922],
    [-0.06651, 0.00081],
    [-0.00041, 0.21247],
    [-0.06409, -0.89887],
    [-0.00325, 0.04517],
];
/// Sample-code coefficients, chromaticity `y`.
const CODE_YC: LinearInT = [
    [-0.01669, -0.26078],
    [-0.09495, 0.00921],
    [-0.00792, 0.21023],
    [-0.04405, -1.65369],
    [-0.01092, 0.05291],
];

/// Zenith chromaticity matrix: rows `T^2, T, 1`; columns `theta_s^3, theta_s^2, theta_s, 1`.
type ZenithMatrix = [[f64; 4]; 3];

/// `Mx`, paper digits [Preetham 1999 A.2; models.md section 3].
const PAPER_MX: ZenithMatrix = [
    [0.00166, -0.00375, 0.00209, 0.0],
    [-0.02903, 0.06377, -0.03202, 0.00394],
    [0.11693, -0.21196, 0.06052, 0.25886],
];
/// `My`, paper digits.
const PAPER_MY: ZenithMatrix = [
    [0.00275, -0.00610, 0.00317, 0.0],
    [-0.04214, 0.08970, -0.04153, 0.00516],
    [0.15346, -0.26756, 0.06670, 0.26688],
];
/// `Mx`, sample-code digits [Mitsuba 0.6 sky.cpp].
const CODE_MX: ZenithMatrix = [
    [0.00165, -0.00374, 0.00208, 0.0],
    [-0.02902, 0.06377, -0.03202, 0.00394],
    [0.11693, -0.21196, 0.06052, 0.25885],
];
/// `My`, sample-code digits [Mitsuba 0.6 sky.cpp].
const CODE_MY: ZenithMatrix = [
    [0.00275, -0.00610, 0.00316, 0.0],
    [-0.04214, 0.08970, -0.04153, 0.00515],
    [0.15346, -0.26756, 0.06669, 0.26688],
];

/// The Preetham model at one turbidity: validated parameters and the Perez coefficients they
/// give.
#[derive(Debug, Clone, PartialEq)]
pub struct Preetham {
    turbidity: f64,
    set: CoefficientSet,
    form: PerezForm,
    perez_y: PerezCoefficients,
    perez_x: PerezCoefficients,
    perez_yc: PerezCoefficients,
}

impl Preetham {
    /// The model at turbidity `T` (valid: `T >= 1`, finite), with a coefficient set and a Perez
    /// form ([`PerezForm::Original`] is the model as published, [`PerezForm::Cie2003`] the
    /// review's `preetham-cie` trial).
    ///
    /// ```
    /// use skylum::models::preetham::{CoefficientSet, Preetham};
    /// use skylum::perez::PerezForm;
    /// let m = Preetham::new(2.0, CoefficientSet::Paper, PerezForm::Original).unwrap();
    /// let yz = m.zenith_luminance(30f64.to_radians());
    /// assert!((yz - 5886.743).abs() < 1e-3); // cd/m^2
    /// assert!(Preetham::new(0.5, CoefficientSet::Paper, PerezForm::Original).is_err());
    /// ```
    pub fn new(turbidity: f64, set: CoefficientSet, form: PerezForm) -> Result<Self, Error> {
        if !TURBIDITY_RANGE.contains(turbidity) {
            return Err(Error::out_of_range("T", turbidity, TURBIDITY_RANGE));
        }
        let (ty, tx, tyc) = match set {
            CoefficientSet::Paper => (&PAPER_Y, &PAPER_X, &PAPER_YC),
            CoefficientSet::Code => (&CODE_Y, &CODE_X, &CODE_YC),
        };
        Ok(Self {
            turbidity,
            set,
            form,
            perez_y: coefficients_at(ty, turbidity),
            perez_x: coefficients_at(tx, turbidity),
            perez_yc: coefficients_at(tyc, turbidity),
        })
    }

    /// Reads `T` and `coefficients` from a spec (the model name decides the form).
    pub(crate) fn from_params(p: &mut SpecParams, form: PerezForm) -> Result<Self, Error> {
        let t = p.required_number("T", &TURBIDITY_RANGE)?;
        let set = match p.choice("coefficients", &["paper", "code"])? {
            Some("code") => CoefficientSet::Code,
            _ => CoefficientSet::Paper,
        };
        Self::new(t, set, form)
    }

    /// Turbidity `T`.
    pub fn turbidity(&self) -> f64 {
        self.turbidity
    }

    /// Coefficient set.
    pub fn coefficient_set(&self) -> CoefficientSet {
        self.set
    }

    /// Perez form.
    pub fn form(&self) -> PerezForm {
        self.form
    }

    /// The model's name in specs: `preetham` or `preetham-cie`.
    pub fn name(&self) -> &'static str {
        match self.form {
            PerezForm::Original => "preetham",
            PerezForm::Cie2003 => "preetham-cie",
        }
    }

    /// The canonical spec, e.g. `preetham:T=2.4`.
    pub fn spec(&self) -> String {
        let mut s = format!(
            "{}:T={}",
            self.name(),
            crate::spec::spec_number(self.turbidity)
        );
        if self.set == CoefficientSet::Code {
            s.push_str(",coefficients=code");
        }
        s
    }

    /// Perez coefficients `A..E` for luminance `Y` at this `T` (Preetham 1999 A.2).
    pub fn luminance_coefficients(&self) -> PerezCoefficients {
        self.perez_y
    }

    /// Perez coefficients for chromaticity `x` and `y` at this `T` (Preetham 1999 A.2).
    pub fn chromaticity_coefficients(&self) -> [PerezCoefficients; 2] {
        [self.perez_x, self.perez_yc]
    }

    /// Zenith luminance `Yz` in cd/m^2, the review's eqs. (1)-(2) (Preetham 1999 A.2):
    /// `chi = (4/9 - T/120)(pi - 2 theta_s)`,
    /// `Yz = [(4.0453 T - 4.9710) tan chi - 0.2155 T + 2.4192]` kcd/m^2, times 1000.
    ///
    /// `chi < pi/2` for every `T >= 0`, so `tan chi` is finite; `Yz` itself goes negative at low
    /// suns for `T > 11.2` and at high suns for `T < 1.23` (the review's Fig. 1).
    pub fn zenith_luminance(&self, sun_zenith: f64) -> f64 {
        let t = self.turbidity;
        let chi = (4.0 / 9.0 - t / 120.0) * (PI - 2.0 * sun_zenith);
        let kcd = (4.0453 * t - 4.9710) * chi.tan() - 0.2155 * t + 2.4192;
        kcd * 1000.0
    }

    /// Zenith chromaticity `[xz, yz]` (Preetham 1999 A.2):
    /// `xz = [T^2 T 1] Mx [theta_s^3 theta_s^2 theta_s 1]^T`, and likewise `yz` with `My`.
    pub fn zenith_chromaticity(&self, sun_zenith: f64) -> [f64; 2] {
        let (mx, my) = match self.set {
            CoefficientSet::Paper => (&PAPER_MX, &PAPER_MY),
            CoefficientSet::Code => (&CODE_MX, &CODE_MY),
        };
        let t = self.turbidity;
        let ts = sun_zenith;
        let tv = [t * t, t, 1.0];
        let sv = [ts * ts * ts, ts * ts, ts, 1.0];
        let eval = |m: &ZenithMatrix| -> f64 {
            (0..3)
                .map(|i| tv[i] * (0..4).map(|j| m[i][j] * sv[j]).sum::<f64>())
                .sum()
        };
        [eval(mx), eval(my)]
    }

    /// The sky of this model for one sun: everything that depends only on the sun is computed
    /// here, once.
    pub fn at(&self, sun: Sun) -> PreethamSky {
        let ts = sun.zenith();
        let fy = PerezFunction::new(self.perez_y, self.form);
        let fx = PerezFunction::new(self.perez_x, self.form);
        let fyc = PerezFunction::new(self.perez_yc, self.form);
        let [xz, yz] = self.zenith_chromaticity(ts);
        PreethamSky {
            model: self.clone(),
            sun,
            zenith_luminance: self.zenith_luminance(ts),
            zenith_chromaticity: [xz, yz],
            fy0: fy.at_zenith(ts),
            fx0: fx.at_zenith(ts),
            fyc0: fyc.at_zenith(ts),
            fy,
            fx,
            fyc,
        }
    }
}

/// `A..E` at turbidity `t` from `[slope, intercept]` pairs.
fn coefficients_at(table: &LinearInT, t: f64) -> PerezCoefficients {
    let v = |i: usize| table[i][0] * t + table[i][1];
    PerezCoefficients {
        a: v(0),
        b: v(1),
        c: v(2),
        d: v(3),
        e: v(4),
    }
}

/// The Preetham sky for one sun: the review's eq. (3) for `Y`, `x` and `y`.
#[derive(Debug, Clone, PartialEq)]
pub struct PreethamSky {
    model: Preetham,
    sun: Sun,
    zenith_luminance: f64,
    zenith_chromaticity: [f64; 2],
    fy: PerezFunction,
    fx: PerezFunction,
    fyc: PerezFunction,
    fy0: f64,
    fx0: f64,
    fyc0: f64,
}

impl PreethamSky {
    /// The model.
    pub fn model(&self) -> &Preetham {
        &self.model
    }

    /// The sun.
    pub fn sun(&self) -> Sun {
        self.sun
    }

    /// Zenith luminance, cd/m^2 (eqs. (1)-(2)).
    pub fn zenith_luminance(&self) -> f64 {
        self.zenith_luminance
    }

    /// Zenith chromaticity `[x, y]`.
    pub fn zenith_chromaticity(&self) -> [f64; 2] {
        self.zenith_chromaticity
    }

    /// Luminance, relative luminance and chromaticity in a direction given by `theta`, `gamma`
    /// and `cos gamma`: `Y = Yz F(theta, gamma) / F(0, theta_s)` (review eq. (3)), and the same for
    /// `x` and `y`.
    #[inline]
    pub fn sample_angles(&self, theta: f64, gamma: f64, cos_gamma: f64) -> SkySample {
        let ct = theta.cos();
        let rel = self.fy.gradation(ct) * self.fy.indicatrix(gamma, cos_gamma) / self.fy0;
        let x = self.zenith_chromaticity[0]
            * self.fx.gradation(ct)
            * self.fx.indicatrix(gamma, cos_gamma)
            / self.fx0;
        let y = self.zenith_chromaticity[1]
            * self.fyc.gradation(ct)
            * self.fyc.indicatrix(gamma, cos_gamma)
            / self.fyc0;
        SkySample {
            luminance: Some(self.zenith_luminance * rel),
            relative: rel,
            chromaticity: Some([x, y]),
        }
    }

    /// The sky in one direction.
    pub fn sample(&self, dir: &SkyDirection) -> SkySample {
        let (gamma, cos_gamma) = self.sun.gamma_to(dir);
        self.sample_angles(dir.zenith(), gamma, cos_gamma)
    }

    /// Where this sky leaves the model's valid domain (independent of the view direction):
    /// turbidity outside the fitted 2..6, haze (`T >= 10`), a sun within 5 deg of the horizon,
    /// a non-positive zenith luminance, a gradation that diverges at the horizon (`B > 0`) or
    /// changes sign, a negative zenith chromaticity.
    pub fn diagnostics(&self) -> Vec<Diagnostic> {
        let name = self.model.name();
        let t = self.model.turbidity;
        // Echoed as the spec reads it: `1e308`, not 309 digits.
        let ts = crate::spec::spec_number(t);
        let mut out = Vec::new();
        let mut push = |kind, message: String| {
            out.push(Diagnostic {
                kind,
                model: name,
                message,
                direction: None,
            })
        };
        let (lo, hi) = FITTED_TURBIDITY;
        if !(lo..=hi).contains(&t) {
            push(
                DiagnosticKind::OutsideFittedRange,
                format!(
                    "T = {ts} is outside the turbidities {lo}..{hi} the model was fitted to \
                     (Preetham et al. 1999); values are extrapolated"
                ),
            );
        }
        if t >= HAZE_TURBIDITY {
            push(
                DiagnosticKind::Haze,
                format!("T = {ts} >= {HAZE_TURBIDITY} is haze, not a clear sky (Zotti et al. 2007, section 3)"),
            );
        }
        let alt = self.sun.altitude().to_degrees();
        if alt < LOW_SUN_ALTITUDE_DEG {
            push(
                DiagnosticKind::SunNearHorizon,
                format!(
                    "sun altitude {alt:.3} deg is within {LOW_SUN_ALTITUDE_DEG} deg of the horizon, \
                     where the zenith luminance formula fails (Zotti et al. 2007, Fig. 1)"
                ),
            );
        }
        if self.zenith_luminance <= 0.0 || !self.zenith_luminance.is_finite() {
            push(
                DiagnosticKind::NonPositiveZenithLuminance,
                format!(
                    "zenith luminance Yz = {:.4} cd/m^2 (eq. (1)) at T = {ts}, sun zenith {:.4} deg",
                    self.zenith_luminance,
                    self.sun.zenith().to_degrees()
                ),
            );
        }
        let b = self.fy.coefficients.b;
        if b > 0.0 {
            push(
                DiagnosticKind::NonFinite,
                format!(
                    "luminance gradation B = {b:.5} > 0 at T = {ts}: 1 + A e^(B/cos theta) diverges \
                     towards the horizon (B > 0 for T < {:.4})",
                    -self.luminance_b_root()
                ),
            );
        }
        if self.fy0 <= 0.0 {
            push(
                DiagnosticKind::NegativeFactor,
                format!(
                    "the Perez luminance function at the zenith F(0, theta_s) = {:.5} is not positive \
                     (gradation 1 + A e^B = {:.5}); relative luminance is a ratio of negative numbers",
                    self.fy0,
                    self.fy.gradation(1.0)
                ),
            );
        }
        let [xz, yz] = self.zenith_chromaticity;
        if xz <= 0.0 || yz <= 0.0 || xz + yz >= 1.0 {
            push(
                DiagnosticKind::NegativeChromaticity,
                format!("zenith chromaticity x = {xz:.5}, y = {yz:.5} is not a colour"),
            );
        }
        out
    }

    /// `-T` at which `B` of the luminance crosses zero (negated, for the message).
    fn luminance_b_root(&self) -> f64 {
        let table = match self.model.set {
            CoefficientSet::Paper => &PAPER_Y,
            CoefficientSet::Code => &CODE_Y,
        };
        table[1][1] / table[1][0]
    }
}

// The catalogue entry: parameters with their typed domains, notes, and the description.

/// Spectra through the CIE daylight basis from the model's chromaticity (Preetham et al. 1999,
/// section 3; CIE 15:2004 table T.2 spans 300..=830 nm).
const DAYLIGHT_BASIS_SPECTRA: Spectra = Spectra {
    first_nm: 300.0,
    last_nm: 830.0,
    source: "the CIE daylight basis S0 + M1 S1 + M2 S2 from the model's chromaticity, scaled \
             to its luminance over 300..830 nm (Preetham et al. 1999, section 3)",
};

const PREETHAM_PARAMS: &[ParamInfo] = &[
    ParamInfo {
        key: "T",
        unit: "",
        default: None,
        valid: ">= 1 (fitted 2..6; diagnostics outside 2..6 and from 10)",
        domain: Domain::Number {
            min: Some(1.0),
            min_open: false,
            max: None,
            max_open: false,
            integer: false,
        },
        slider: Some(Slider {
            min: 1.0,
            max: 12.0,
            step: Some(0.01),
            log: false,
        }),
        required: true,
        description: "turbidity T = (tau_m + tau_h) / tau_m (Preetham et al. 1999, section 3)",
    },
    ParamInfo {
        key: "coefficients",
        unit: "",
        default: Some("paper"),
        valid: "paper | code",
        domain: Domain::Choice(&["paper", "code"]),
        slider: None,
        required: false,
        description: "Perez coefficients and zenith chromaticity matrices: the paper's 4-digit \
                      set (appendix A.2) or the original sample code's 5-digit set",
    },
];

const PREETHAM_NOTES: &[&str] = &[
    "zenith luminance by eqs. (1)-(2) of Zotti et al. 2007, converted from kcd/m^2 to cd/m^2",
    "diagnostics: T outside 2..6, T >= 10 (haze), sun within 5 deg of the horizon, zenith \
     luminance <= 0, B > 0 (diverging horizon, T < 1.2), negative values in a direction",
    "sun zenith 0..=90 deg; view zenith 0..=90 deg",
];

/// What `fit` varies: the turbidity over 1..20 (the model's valid range), by a scan every 0.25
/// and golden section to 1e-5 ([`crate::fit::fit_family`]); the level is the model's own zenith
/// luminance (Preetham et al. 1999 appendix A.2).
pub const TURBIDITY_FIT: FitParam = FitParam {
    key: "T",
    min: 1.0,
    max: 20.0,
    scan: FitScan::Step {
        step: 0.25,
        log: false,
    },
    tolerance: 1e-5,
    note: "turbidity over the model's valid range",
};

const PREETHAM_FIT_PARAMS: &[FitParam] = &[TURBIDITY_FIT];

const fn preetham_fit(base: &'static str) -> FitSpace {
    FitSpace {
        params: PREETHAM_FIT_PARAMS,
        default_free: 1,
        level: FitLevel::Own,
        search: FitSearch::Scan,
        base,
    }
}

/// This model in the catalogue ([`crate::models::catalogue`]).
pub const INFO: ModelInfo = ModelInfo {
    name: "preetham",
    summary: "Preetham, Shirley & Smits analytic daylight: luminance and chromaticity",
    source: "A. J. Preetham, P. Shirley, B. Smits, A Practical Analytic Model for \
             Daylight, SIGGRAPH 1999; Perez function eq. (4) of Zotti et al. 2007",
    colour: true,
    example: "preetham:T=2.4",
    params: PREETHAM_PARAMS,
    notes: PREETHAM_NOTES,
    spectra: Some(DAYLIGHT_BASIS_SPECTRA),
    fit: Some(preetham_fit("preetham:T=3")),
};

/// The review's variant, eq. (5), in the catalogue ([`crate::models::catalogue`]).
pub const INFO_CIE: ModelInfo = ModelInfo {
    name: "preetham-cie",
    summary: "the review's trial variant: Preetham's coefficients in the CIE 2003 \
              Perez form, eq. (5)",
    source: "Zotti, Wilkie & Purgathofer, A Critical Review of the Preetham Skylight \
             Model, WSCG 2007, section 6 and eq. (5)",
    colour: true,
    example: "preetham-cie:T=2.4",
    params: PREETHAM_PARAMS,
    notes: PREETHAM_NOTES,
    spectra: Some(DAYLIGHT_BASIS_SPECTRA),
    fit: Some(preetham_fit("preetham-cie:T=3")),
};

impl ModelKind for Preetham {
    type Sky = PreethamSky;
    const INFOS: &'static [ModelInfo] = &[INFO, INFO_CIE];

    fn from_params(name: &'static str, p: &mut SpecParams) -> Result<Self, Error> {
        let form = if name == INFO_CIE.name {
            PerezForm::Cie2003
        } else {
            PerezForm::Original
        };
        Preetham::from_params(p, form)
    }

    fn name(&self) -> &'static str {
        Preetham::name(self)
    }

    fn spec(&self) -> String {
        Preetham::spec(self)
    }

    fn at(&self, sun: Sun) -> Result<PreethamSky, Error> {
        Ok(Preetham::at(self, sun))
    }

    /// `T` replaced; the coefficient set and the form kept.
    fn fitted(&self, values: &[f64], _level: Option<ZenithLevel>) -> Result<Self, Error> {
        Preetham::new(values[0], self.set, self.form)
    }
}

impl SkyKind for PreethamSky {
    /// A function of the view zenith angle and the angle to the sun only.
    fn mirror_symmetric(&self) -> bool {
        true
    }

    fn name(&self) -> &'static str {
        self.model().name()
    }

    fn sun(&self) -> Sun {
        PreethamSky::sun(self)
    }

    #[inline]
    fn sample(&self, dir: &SkyDirection) -> SkySample {
        PreethamSky::sample(self, dir)
    }

    fn diagnostics(&self) -> Vec<Diagnostic> {
        PreethamSky::diagnostics(self)
    }

    /// Preetham's sun attenuated by the model's turbidity ([`SunDisc::preetham`], Preetham et
    /// al. 1999 appendix A.1).
    fn own_sun_disc(&self) -> Option<Result<SunDisc, Error>> {
        Some(SunDisc::preetham(self.sun(), self.model().turbidity()))
    }

    fn bulk<'a, V: BulkVisitor<'a>>(&'a self, v: V) -> V::Out {
        v.perez(PreethamKernel::new(self))
    }
}

/// The bulk kernel: three Perez channels (Y, x, y), in the forms of [`crate::kernel::perez`].
pub(crate) struct PreethamKernel {
    sun: [f64; 3],
    grad: [Gradation; 3],
    f: [PerezFunction; 3],
    ind: [Indicatrix; 3],
    /// `1 / F(0, theta_s)` times the zenith value, per channel (Y: relative, so 1 / F0).
    scale: [f64; 3],
    zenith_luminance: f64,
}

impl PreethamKernel {
    fn new(s: &PreethamSky) -> Self {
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

impl Kernel for PreethamKernel {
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

#[cfg(test)]
mod tests {
    use super::*;

    fn paper(t: f64) -> Preetham {
        Preetham::new(t, CoefficientSet::Paper, PerezForm::Original).unwrap()
    }

    #[test]
    fn zenith_vectors_of_models_md() {
        // models.md section 3, "Zenith test vectors [C, paper coefficients]":
        // T, theta_s -> Yz [kcd/m^2], xz, yz.
        let cases = [
            (2.0, 0.0, 15.500672, 0.266740, 0.277200),
            (2.0, 30.0, 5.886743, 0.251421, 0.255924),
            (2.0, 60.0, 3.487327, 0.238013, 0.241988),
            (3.0, 30.0, 10.413087, 0.253434, 0.259793),
            (6.0, 60.0, 9.585270, 0.265468, 0.281789),
            (10.0, 85.0, 2.503446, 0.310683, 0.337436),
        ];
        for (t, ts, yz, xz, ycz) in cases {
            let m = paper(t);
            let ts = f64::to_radians(ts);
            let got = m.zenith_luminance(ts);
            assert!((got - yz * 1000.0).abs() < 1e-3, "T {t}: {got} vs {yz}");
            let [x, y] = m.zenith_chromaticity(ts);
            assert!((x - xz).abs() < 1e-6, "T {t}: x {x} vs {xz}");
            assert!((y - ycz).abs() < 1e-6, "T {t}: y {y} vs {ycz}");
        }
    }

    #[test]
    fn zenith_luminance_negative_where_the_review_says() {
        // models.md section 3 pitfalls: at theta_s = 90, Yz = 2.4192 - 0.2155 T kcd/m^2,
        // negative for T > 11.23; T = 12 gives -0.1668.
        let m = paper(12.0);
        let yz = m.zenith_luminance(std::f64::consts::FRAC_PI_2);
        assert!((yz - (-166.8)).abs() < 1e-9, "{yz}");
        let sky = m.at(Sun::new(std::f64::consts::FRAC_PI_2, 0.0).unwrap());
        let kinds: Vec<_> = sky.diagnostics().iter().map(|d| d.kind).collect();
        assert!(kinds.contains(&DiagnosticKind::NonPositiveZenithLuminance));
        assert!(kinds.contains(&DiagnosticKind::Haze));
        assert!(kinds.contains(&DiagnosticKind::SunNearHorizon));
        assert!(kinds.contains(&DiagnosticKind::OutsideFittedRange));
    }

    #[test]
    fn code_set_differs_in_the_last_digits_only() {
        let p = paper(3.0);
        let c = Preetham::new(3.0, CoefficientSet::Code, PerezForm::Original).unwrap();
        let (a, b) = (p.luminance_coefficients(), c.luminance_coefficients());
        assert!((a.c - b.c).abs() < 2e-4 && a.c != b.c);
        let ts = 0.7;
        let (za, zb) = (p.zenith_chromaticity(ts), c.zenith_chromaticity(ts));
        assert!((za[0] - zb[0]).abs() < 1e-4 && za[0] != zb[0]);
        assert_eq!(c.spec(), "preetham:T=3,coefficients=code");
    }

    #[test]
    fn no_diagnostics_inside_the_fit() {
        let sky = paper(3.0).at(Sun::from_degrees(40.0, 0.0).unwrap());
        assert!(sky.diagnostics().is_empty(), "{:?}", sky.diagnostics());
    }

    #[test]
    fn low_turbidity_gradation_diverges_and_is_reported() {
        let sky = paper(1.1).at(Sun::from_degrees(40.0, 0.0).unwrap());
        let d = sky.diagnostics();
        assert!(
            d.iter().any(|d| d.kind == DiagnosticKind::NonFinite),
            "{d:?}"
        );
        let horizon = SkyDirection::from_degrees(90.0, 90.0).unwrap();
        assert!(!sky.sample(&horizon).relative.is_finite());
    }

    #[test]
    fn a_huge_turbidity_is_echoed_as_the_spec_reads_it() {
        // Issue 24, item 9: `T = 1e308`, not 309 digits.
        let sky = paper(1e308).at(Sun::from_degrees(30.0, 0.0).unwrap());
        let d = sky.diagnostics();
        assert!(d.iter().any(|d| d.message.contains("T = 1e308 ")), "{d:?}");
        assert!(d.iter().all(|d| d.message.len() < 300), "{d:?}");
    }

    #[test]
    fn zenith_sample_is_the_zenith_value() {
        let sky = paper(2.4).at(Sun::from_degrees(50.0, 123.0).unwrap());
        let s = sky.sample(&SkyDirection::ZENITH);
        assert!((s.relative - 1.0).abs() < 1e-14);
        assert!((s.luminance.unwrap() - sky.zenith_luminance()).abs() < 1e-9);
        let c = s.chromaticity.unwrap();
        assert!((c[0] - sky.zenith_chromaticity()[0]).abs() < 1e-15);
    }
}
