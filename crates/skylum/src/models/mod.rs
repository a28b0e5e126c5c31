//! The sky models, one file each, behind one interface.
//!
//! A [`Model`] is built from a spec (`NAME[:key=value,...]`, see [`crate::spec`]) with every
//! parameter validated; [`Model::sky`] fixes the sun and does the work that depends only on the
//! sun once, giving a [`Sky`] that is evaluated per direction. [`catalogue`] describes every model
//! with its parameters, units, defaults and valid ranges (what `skylum models` prints).
//!
//! Dispatch over models is an `enum`, matched once per call; bulk evaluation
//! ([`crate::field`]) matches once per batch so that inner loops see one concrete model.

pub mod cie;
#[cfg(feature = "hosek")]
pub mod hosek;
pub mod perez_allweather;
pub mod physical;
pub mod preetham;

use crate::angles::{SkyDirection, Sun};
use crate::colour::{Spectrum, White};
use crate::diagnostics::{check_sample, Diagnostic};
use crate::error::Error;
use crate::perez::PerezForm;
use crate::sample::SkySample;
use crate::spec::{Spec, SpecParams};
use crate::spectrum::{chromaticity_or_white, radiance_from_xy, Band};
use crate::sunlight::SunDisc;

/// One parameter of a model, for `skylum models` and for error messages.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ParamInfo {
    /// The key in a spec.
    pub key: &'static str,
    /// The unit (`""` for none).
    pub unit: &'static str,
    /// The default, if the parameter may be left out.
    pub default: Option<&'static str>,
    /// What is valid, in words.
    pub valid: &'static str,
    /// What is valid, typed: what front ends build their forms from (the spec parser holds
    /// the same bounds; a test checks the two agree at every bound).
    pub domain: Domain,
    /// The part of the domain a slider should span, where the domain is open-ended or too wide
    /// for one (`None`: the domain itself).
    pub slider: Option<Slider>,
    /// Whether every spec of the model must give it (no default, no alternative).
    pub required: bool,
    /// What the parameter means, and its source.
    pub description: &'static str,
}

/// The values a parameter takes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Domain {
    /// A number between `min` and `max` (`None`: unbounded on that side; `*_open`: the bound
    /// itself excluded), an integer where `integer`. Bounds that depend on other parameters
    /// (Perez's `1367 E0` of the day of year) are left unbounded here and said in `valid`.
    Number {
        /// Lower bound.
        min: Option<f64>,
        /// Whether the lower bound is excluded.
        min_open: bool,
        /// Upper bound.
        max: Option<f64>,
        /// Whether the upper bound is excluded.
        max_open: bool,
        /// Whether only integers are valid.
        integer: bool,
    },
    /// One of these words.
    Choice(&'static [&'static str]),
}

impl Domain {
    /// Whether `v` lies in a numeric domain (`false` for a choice).
    ///
    /// ```
    /// use skylum::models::Model;
    /// let t = Model::parse("preetham:T=3")?.info().params[0].domain;
    /// assert!(t.contains(1.0) && !t.contains(0.999));
    /// # Ok::<(), skylum::Error>(())
    /// ```
    pub fn contains(&self, v: f64) -> bool {
        match *self {
            Domain::Number {
                min,
                min_open,
                max,
                max_open,
                integer,
            } => {
                v.is_finite()
                    && min.is_none_or(|m| if min_open { v > m } else { v >= m })
                    && max.is_none_or(|m| if max_open { v < m } else { v <= m })
                    && (!integer || v.fract() == 0.0)
            }
            Domain::Choice(_) => false,
        }
    }
}

/// Where a front end's slider for a parameter runs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Slider {
    /// Left end.
    pub min: f64,
    /// Right end.
    pub max: f64,
    /// Step (`None`: a front end's choice, about 1/400 of the span).
    pub step: Option<f64>,
    /// Logarithmic.
    pub log: bool,
}

/// A model's description.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModelInfo {
    /// The name in specs.
    pub name: &'static str,
    /// One line on what it is.
    pub summary: &'static str,
    /// The paper it comes from.
    pub source: &'static str,
    /// Whether it has colour (chromaticity).
    pub colour: bool,
    /// An example spec.
    pub example: &'static str,
    /// The parameters.
    pub params: &'static [ParamInfo],
    /// Further notes: fitted ranges, diagnostics, where sources disagree.
    pub notes: &'static [&'static str],
    /// The model's spectra, if it has any ([`Sky::spectral_radiance`]).
    pub spectra: Option<Spectra>,
}

/// The spectral radiance a model gives: its wavelength range and how it is made.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spectra {
    /// First wavelength with a value, nm.
    pub first_nm: f64,
    /// Last wavelength with a value, nm.
    pub last_nm: f64,
    /// How the spectra are made, in words.
    pub source: &'static str,
}

impl Spectra {
    /// Checks that every wavelength of `nms` lies in `first_nm..=last_nm`; the error names the
    /// first one outside, the model and its range.
    ///
    /// ```
    /// use skylum::models::Model;
    /// let m = Model::parse("physical")?;
    /// let spectra = m.info().spectra.unwrap();
    /// assert!(spectra.check("physical", &[450.0, 550.0]).is_ok());
    /// assert!(spectra.check("physical", &[300.0]).unwrap_err().to_string().contains("360"));
    /// # Ok::<(), skylum::Error>(())
    /// ```
    pub fn check(&self, model: &str, nms: &[f64]) -> Result<(), Error> {
        match nms
            .iter()
            .find(|&&v| !(v >= self.first_nm && v <= self.last_nm))
        {
            Some(&nm) => Err(Error::Invalid {
                parameter: "wavelength".into(),
                value: format!("{} nm", crate::spec::spec_number(nm)),
                expected: format!(
                    "{}..={} nm, the spectra of model '{model}'",
                    self.first_nm, self.last_nm
                ),
            }),
            None => Ok(()),
        }
    }
}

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

const CIE_PARAMS: &[ParamInfo] = &[
    ParamInfo {
        key: "type",
        unit: "",
        default: None,
        valid: "integer 1..=16",
        domain: Domain::Number {
            min: Some(1.0),
            min_open: false,
            max: Some(16.0),
            max_open: false,
            integer: true,
        },
        slider: None,
        required: true,
        description: "ISO 15469:2004 / CIE S 011/E:2003 sky type (see `skylum cie-types`); \
                      16 is the traditional overcast sky of Moon & Spencer, eq. (6)",
    },
    ParamInfo {
        key: "Lz",
        unit: "cd/m^2",
        default: None,
        valid: "> 0",
        domain: Domain::Number {
            min: Some(0.0),
            min_open: true,
            max: None,
            max_open: false,
            integer: false,
        },
        slider: Some(Slider {
            min: 100.0,
            max: 50000.0,
            step: None,
            log: true,
        }),
        required: false,
        description: "zenith luminance, given directly",
    },
    ParamInfo {
        key: "Dv",
        unit: "lx",
        default: None,
        valid: "> 0",
        domain: Domain::Number {
            min: Some(0.0),
            min_open: true,
            max: None,
            max_open: false,
            integer: false,
        },
        slider: Some(Slider {
            min: 1000.0,
            max: 120000.0,
            step: None,
            log: true,
        }),
        required: false,
        description: "diffuse horizontal illuminance; Lz = Dv / int (L/Lz) cos Z dw (exact \
                      integral, default) or by Kittler-Darula eq. 12 with zenith=kd",
    },
    ParamInfo {
        key: "zenith",
        unit: "",
        default: Some("integral"),
        valid: "integral | kd (only with Dv)",
        domain: Domain::Choice(&["integral", "kd"]),
        slider: None,
        required: false,
        description: "how Dv becomes Lz: the exact integral of the ISO distribution, or \
                      Kittler & Darula eq. 12 with Ev = solar_constant sin(altitude) (eq. 11)",
    },
    ParamInfo {
        key: "DvEv",
        unit: "",
        default: None,
        valid: "> 0",
        domain: Domain::Number {
            min: Some(0.0),
            min_open: true,
            max: None,
            max_open: false,
            integer: false,
        },
        slider: Some(Slider {
            min: 0.01,
            max: 1.0,
            step: None,
            log: true,
        }),
        required: false,
        description: "ratio Dv/Ev of diffuse to extraterrestrial horizontal illuminance; \
                      Lz by Kittler & Darula eq. 12 (types 1..15)",
    },
    ParamInfo {
        key: "Tv",
        unit: "",
        default: None,
        valid: "> 0; types 11, 12, 13 only",
        domain: Domain::Number {
            min: Some(0.0),
            min_open: true,
            max: None,
            max_open: false,
            integer: false,
        },
        slider: Some(Slider {
            min: 1.5,
            max: 10.0,
            step: Some(0.05),
            log: false,
        }),
        required: false,
        description: "luminous turbidity; Lz by Kittler & Darula eq. 13 (A1, A2 published for \
                      types 11-13 only)",
    },
    ParamInfo {
        key: "solar_constant",
        unit: "klx",
        default: Some("133.8"),
        valid: "> 0",
        domain: Domain::Number {
            min: Some(0.0),
            min_open: true,
            max: None,
            max_open: false,
            integer: false,
        },
        slider: Some(Slider {
            min: 120.0,
            max: 140.0,
            step: Some(0.1),
            log: false,
        }),
        required: false,
        description: "luminous solar constant of eq. 11: 133.8 (CIE 85, used by Kittler & \
                      Darula; default), 133.334 (Darula, Kittler & Gueymard 2005), 127.5 (IES, \
                      Radiance gendaylit)",
    },
];

const CIE_NOTES: &[&str] = &[
    "relative only (luminance empty in eval) unless one of Lz, Dv, DvEv, Tv is given; at most one",
    "Kittler-Darula B, C, D, E per type: types 11-13 quoted from eSim 2002 table 2, B of types 1 \
     and 5 quoted; the other values are NOT SOURCED from a reachable primary table, only \
     cross-checked against the exact integral (within 0-4 %); see `skylum cie-types`",
    "diagnostics: Kittler-Darula formulas at sun zenith below 10 deg (extrapolated) and at 90 deg \
     (outside the stated range theta_s < 90 deg: eq. 13 keeps only 0.04 Tv kcd/m^2, eq. 12 from \
     Dv has Ev = 0; the absolute scale is then not valid, and from Dv with zenith=kd not \
     available); non-positive zenith luminance",
    "horizon: the gradation at Z = 90 deg is its limit 1, as the standard prescribes",
];

const PEREZ_PARAMS: &[ParamInfo] = &[
    ParamInfo {
        key: "epsilon",
        unit: "",
        default: None,
        valid: ">= 1 (with delta; diagnostics above 12.01)",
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
        required: false,
        description: "sky clearness (Perez et al. 1990 eq. 1); its bin (1.065, 1.23, 1.5, 1.95, \
                      2.8, 4.5, 6.2) selects the coefficient row of Perez et al. 1993 table 1",
    },
    ParamInfo {
        key: "delta",
        unit: "",
        default: None,
        valid: "> 0 (with epsilon; diagnostics outside 0.01..0.6)",
        domain: Domain::Number {
            min: Some(0.0),
            min_open: true,
            max: None,
            max_open: false,
            integer: false,
        },
        slider: Some(Slider {
            min: 0.01,
            max: 0.6,
            step: Some(0.005),
            log: false,
        }),
        required: false,
        description: "sky brightness Delta = Dh m / (1367 W/m^2 E0) (Perez et al. 1990 eq. 2)",
    },
    ParamInfo {
        key: "Dv",
        unit: "lx",
        default: None,
        valid: "> 0 (only with epsilon, delta)",
        domain: Domain::Number {
            min: Some(0.0),
            min_open: true,
            max: None,
            max_open: false,
            integer: false,
        },
        slider: Some(Slider {
            min: 1000.0,
            max: 120000.0,
            step: None,
            log: true,
        }),
        required: false,
        description: "diffuse horizontal illuminance the sky integrates to; without it the sky \
                      is relative only",
    },
    ParamInfo {
        key: "dni",
        unit: "W/m^2",
        default: None,
        valid: "0..=1367 E0 (with dhi, doy)",
        domain: Domain::Number {
            min: Some(0.0),
            min_open: false,
            max: None,
            max_open: false,
            integer: false,
        },
        slider: Some(Slider {
            min: 0.0,
            max: 1100.0,
            step: Some(1.0),
            log: false,
        }),
        required: false,
        description: "direct normal irradiance; epsilon and Delta follow for the sun's zenith \
                      angle, Dv = dhi x the diffuse luminous efficacy of Perez et al. 1990 \
                      (eq. 7, table 4; as in Radiance gendaymtx.c DiffuseLumEff)",
    },
    ParamInfo {
        key: "dhi",
        unit: "W/m^2",
        default: None,
        valid: "> 0, <= 1367 E0 (with dni, doy)",
        domain: Domain::Number {
            min: Some(0.0),
            min_open: true,
            max: None,
            max_open: false,
            integer: false,
        },
        slider: Some(Slider {
            min: 1.0,
            max: 700.0,
            step: Some(1.0),
            log: false,
        }),
        required: false,
        description: "diffuse horizontal irradiance",
    },
    ParamInfo {
        key: "dnv",
        unit: "lx",
        default: None,
        valid: "0..=133800 E0 (with dhv, doy)",
        domain: Domain::Number {
            min: Some(0.0),
            min_open: false,
            max: None,
            max_open: false,
            integer: false,
        },
        slider: Some(Slider {
            min: 0.0,
            max: 120000.0,
            step: Some(100.0),
            log: false,
        }),
        required: false,
        description: "direct normal illuminance; converted to irradiance by inverting the Perez \
                      et al. 1990 efficacies (eqs. 7, 8) by iteration, as Radiance does",
    },
    ParamInfo {
        key: "dhv",
        unit: "lx",
        default: None,
        valid: "> 0, <= 133800 E0 (with dnv, doy)",
        domain: Domain::Number {
            min: Some(0.0),
            min_open: true,
            max: None,
            max_open: false,
            integer: false,
        },
        slider: Some(Slider {
            min: 100.0,
            max: 80000.0,
            step: None,
            log: true,
        }),
        required: false,
        description: "diffuse horizontal illuminance (= Dv)",
    },
    ParamInfo {
        key: "doy",
        unit: "",
        default: None,
        valid: "integer 1..=366 (with dni/dhi or dnv/dhv)",
        domain: Domain::Number {
            min: Some(1.0),
            min_open: false,
            max: Some(366.0),
            max_open: false,
            integer: true,
        },
        slider: None,
        required: false,
        description: "day of the year, for the eccentricity correction E0 = 1.00011 + 0.034221 \
                      cos G + ... (Spencer 1971, as in Radiance) of Delta and of the bounds",
    },
    ParamInfo {
        key: "Td",
        unit: "deg C",
        default: Some("11"),
        valid: "-90..=40 (with dni/dhi or dnv/dhv)",
        domain: Domain::Number {
            min: Some(-90.0),
            min_open: false,
            max: Some(40.0),
            max_open: false,
            integer: false,
        },
        slider: None,
        required: false,
        description: "surface dew point; precipitable water W = exp(0.07 Td - 0.075) cm \
                      (Perez et al. 1990 eq. 3) for the efficacies; 11 deg C (Radiance \
                      gendaymtx's default) gives W = 2.0 cm, gendaylit's fixed value",
    },
    ParamInfo {
        key: "clamps",
        unit: "",
        default: Some("none"),
        valid: "none | radiance",
        domain: Domain::Choice(&["none", "radiance"]),
        slider: None,
        required: false,
        description: "radiance: Radiance's changes, not part of the paper: Delta raised to 0.2 \
                      for 1.065 < epsilon < 2.8 (gendaylit, gendaymtx) and to at least 0.01, in \
                      the distribution only; each change is reported as a diagnostic",
    },
];

const PEREZ_NOTES: &[&str] = &[
    "give one set: epsilon= and delta= [Dv=]; or dni=, dhi=, doy= [Td=]; or dnv=, dhv=, doy= [Td=]",
    "the coefficients jump at the clearness bin bounds: the distribution is discontinuous in \
     epsilon (and so in dni, dhi and the sun's zenith angle when computed from irradiances)",
    "absolute luminance: the distribution scaled so that int L cos zeta d omega = Dv \
     (hemispherical quadrature, not Radiance's 145 Tregenza or Reinhart patches)",
    "diagnostics: epsilon above 12.01 or Delta outside 0.01..0.6 (the ranges Radiance gendaylit \
     accepts), a non-positive efficacy, negative luminance in a direction, and gradation b > 0: \
     1 + a e^(b/cos zeta) then diverges at the horizon (to -inf, as a < 0), so the integral for \
     Dv diverges too. b > 0 happens for small Delta in bins 3-6 (below 0.06-0.13; Radiance's \
     Delta >= 0.2 clamp avoids it in bins 2-5) and in bin 8 for Delta above 0.18 (sun at the \
     horizon) to 0.42 (sun at the zenith); Radiance's sky patches stop short of the horizon and \
     do not see it",
    "not applied even with clamps=radiance: gendaymtx's cap of the sun altitude at 87 deg",
];

#[cfg(feature = "hosek")]
const HOSEK_PARAMS: &[ParamInfo] = &[
    ParamInfo {
        key: "T",
        unit: "",
        default: None,
        valid: "1..=10",
        domain: Domain::Number {
            min: Some(1.0),
            min_open: false,
            max: Some(10.0),
            max_open: false,
            integer: false,
        },
        slider: None,
        required: true,
        description: "turbidity; the data are fitted at T = 1..10 and interpolated linearly \
                      between integers",
    },
    ParamInfo {
        key: "albedo",
        unit: "",
        default: None,
        valid: "0..=1",
        domain: Domain::Number {
            min: Some(0.0),
            min_open: false,
            max: Some(1.0),
            max_open: false,
            integer: false,
        },
        slider: None,
        required: true,
        description: "ground albedo (all three channels); interpolated linearly between the \
                      albedo 0 and 1 datasets",
    },
];

#[cfg(feature = "hosek")]
const HOSEK_NOTES: &[&str] = &[
    "through the crates.io crate hw-skymodel 0.1.1 (RGB datasets of ArHosekSkyModel.c v1.4a, \
     f32); skylum's cargo feature `hosek` (on by default)",
    "luminance = 683 lm/W x (0.2126 R + 0.7152 G + 0.0722 B); chromaticity through the \
     IEC 61966-2-1 sRGB to XYZ matrix. The RGB fit's Y differs from the reference's XYZ fit by \
     up to 0.25 % at its test vectors, 3.7 % at T = 10, albedo 1",
    "sun elevation 0..=90 deg (sun zenith 0..=90); no solar disc; view zenith 0..=90 deg",
    "diagnostics: non-positive zenith luminance, negative values in a direction",
];

/// Every model skylum knows.
pub fn catalogue() -> &'static [ModelInfo] {
    &[
        ModelInfo {
            name: "preetham",
            summary: "Preetham, Shirley & Smits analytic daylight: luminance and chromaticity",
            source: "A. J. Preetham, P. Shirley, B. Smits, A Practical Analytic Model for \
                     Daylight, SIGGRAPH 1999; Perez function eq. (4) of Zotti et al. 2007",
            colour: true,
            example: "preetham:T=2.4",
            params: PREETHAM_PARAMS,
            notes: PREETHAM_NOTES,
            spectra: Some(DAYLIGHT_BASIS_SPECTRA),
        },
        ModelInfo {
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
        },
        ModelInfo {
            name: "cie",
            summary: "the 16 CIE 2003 standard general skies, with absolute zenith luminance \
                      from Lz, Dv, or Kittler & Darula",
            source: "ISO 15469:2004 / CIE S 011/E:2003; R. Kittler, S. Darula, eSim 2002 (zenith \
                     luminance); Zotti et al. 2007 eqs. (5), (6)",
            colour: false,
            example: "cie:type=12,Dv=20000",
            params: CIE_PARAMS,
            notes: CIE_NOTES,
            spectra: None,
        },
        ModelInfo {
            name: "perez",
            summary: "Perez, Seals & Michalsky all-weather sky luminance distribution, from sky \
                      clearness and brightness, irradiances or illuminances",
            source: "R. Perez, R. Seals, J. Michalsky, All-weather model for sky luminance \
                     distribution, Solar Energy 50(3):235-245 (1993), erratum 51(5):423; \
                     efficacies: Perez, Ineichen, Seals, Michalsky, Stewart, Solar Energy \
                     44(5):271-289 (1990)",
            colour: false,
            example: "perez:dni=600,dhi=150,doy=172",
            params: PEREZ_PARAMS,
            notes: PEREZ_NOTES,
            spectra: None,
        },
        #[cfg(feature = "hosek")]
        ModelInfo {
            name: "hosek",
            summary: "Hosek & Wilkie analytic sky-dome radiance (RGB), as luminance and \
                      chromaticity",
            source: "L. Hosek, A. Wilkie, An Analytic Model for Full Spectral Sky-Dome \
                     Radiance, ACM TOG 31(4), SIGGRAPH 2012",
            colour: true,
            example: "hosek:T=3,albedo=0.1",
            params: HOSEK_PARAMS,
            notes: HOSEK_NOTES,
            spectra: None,
        },
        ModelInfo {
            name: "physical",
            summary: "skylum's physically based spectral clear sky: Rayleigh, aerosol, ozone, \
                      ground, multiple scattering in a spherical shell, 360-830 nm",
            source: "Bodhaine et al. 1999 (Rayleigh); Serdyuchenko et al. 2014 / Gorshelev et \
                     al. 2014 via Bruneton 2017 (ozone); ASTM G-173 (sun); successive orders, \
                     pseudo-spherical (Dahlback & Stamnes 1991); see models::physical",
            colour: true,
            example: "physical:aod=0.1,alpha=1.3,ssa=0.95,g=0.7,ozone=300,albedo=0.1,altitude=0",
            params: physical::PARAMS,
            notes: physical::NOTES,
            spectra: Some(physical::SPECTRA),
        },
    ]
}

/// The names of all models.
pub fn names() -> Vec<&'static str> {
    catalogue().iter().map(|m| m.name).collect()
}

/// A model with validated parameters.
#[derive(Debug, Clone, PartialEq)]
pub enum Model {
    /// Preetham et al. 1999, in either Perez form.
    Preetham(preetham::Preetham),
    /// A CIE 2003 standard general sky.
    Cie(cie::Cie),
    /// The Perez et al. 1993 all-weather sky.
    PerezAllWeather(perez_allweather::PerezAllWeather),
    /// Hosek & Wilkie 2012.
    #[cfg(feature = "hosek")]
    Hosek(hosek::Hosek),
    /// skylum's physically based sky.
    Physical(physical::Physical),
}

impl Model {
    /// Builds a model from a spec such as `preetham:T=2.4` or
    /// `preetham:T=2.4,coefficients=code`.
    ///
    /// ```
    /// use skylum::models::Model;
    /// let m = Model::parse("preetham-cie:T=2.4").unwrap();
    /// assert_eq!(m.spec(), "preetham-cie:T=2.4");
    /// let e = Model::parse("preetham:T=0.5").unwrap_err();
    /// assert!(e.to_string().contains("preetham:T"));
    /// ```
    pub fn parse(text: &str) -> Result<Self, Error> {
        let spec = Spec::parse(text)?;
        #[cfg(not(feature = "hosek"))]
        if spec.name == "hosek" {
            return Err(Error::Invalid {
                parameter: "model".into(),
                value: "hosek".into(),
                expected: "a model built into this skylum: hosek needs the cargo feature \
                           `hosek` of the skylum crate (on by default)"
                    .into(),
            });
        }
        let info = catalogue()
            .iter()
            .find(|m| m.name == spec.name)
            .ok_or_else(|| Error::UnknownModel {
                name: spec.name.clone(),
                known: names(),
            })?;
        let keys: Vec<&'static str> = info.params.iter().map(|p| p.key).collect();
        let mut p = SpecParams::new(info.name, &keys, &spec);
        let model = match info.name {
            "preetham" => Model::Preetham(preetham::Preetham::from_params(
                &mut p,
                PerezForm::Original,
            )?),
            "preetham-cie" => {
                Model::Preetham(preetham::Preetham::from_params(&mut p, PerezForm::Cie2003)?)
            }
            "cie" => Model::Cie(cie::Cie::from_params(&mut p)?),
            "perez" => {
                Model::PerezAllWeather(perez_allweather::PerezAllWeather::from_params(&mut p)?)
            }
            #[cfg(feature = "hosek")]
            "hosek" => Model::Hosek(hosek::Hosek::from_params(&mut p)?),
            "physical" => Model::Physical(physical::Physical::from_params(&mut p)?),
            other => unreachable!("catalogue lists '{other}' without a constructor"),
        };
        p.finish()?;
        Ok(model)
    }

    /// The model's name in specs.
    pub fn name(&self) -> &'static str {
        match self {
            Model::Preetham(m) => m.name(),
            Model::Cie(_) => "cie",
            Model::PerezAllWeather(_) => "perez",
            #[cfg(feature = "hosek")]
            Model::Hosek(_) => "hosek",
            Model::Physical(_) => "physical",
        }
    }

    /// The canonical spec, which [`Model::parse`] reads back to the same model.
    pub fn spec(&self) -> String {
        match self {
            Model::Preetham(m) => m.spec(),
            Model::Cie(m) => m.spec(),
            Model::PerezAllWeather(m) => m.spec(),
            #[cfg(feature = "hosek")]
            Model::Hosek(m) => m.spec(),
            Model::Physical(m) => m.spec(),
        }
    }

    /// The model's description.
    pub fn info(&self) -> &'static ModelInfo {
        let name = self.name();
        catalogue()
            .iter()
            .find(|m| m.name == name)
            .expect("every model is in the catalogue")
    }

    /// The sky for one sun position.
    pub fn sky(&self, sun: Sun) -> Result<Sky, Error> {
        Ok(match self {
            Model::Preetham(m) => Sky::Preetham(m.at(sun)),
            Model::Cie(m) => Sky::Cie(m.at(sun)),
            Model::PerezAllWeather(m) => Sky::PerezAllWeather(m.at(sun)),
            #[cfg(feature = "hosek")]
            Model::Hosek(m) => Sky::Hosek(m.at(sun)?),
            Model::Physical(m) => Sky::Physical(m.at(sun)),
        })
    }
}

/// What a sky's luminance is on an absolute scale; see [`Sky::absolute_scale`].
#[derive(Debug, Clone, PartialEq)]
pub enum AbsoluteScale {
    /// Absolute, with this zenith luminance in cd/m^2.
    Absolute(f64),
    /// Relative to the zenith luminance only (the spec gives no absolute scale).
    RelativeOnly,
    /// The spec asks for an absolute scale, but for this sun it is not valid.
    Invalid {
        /// What the formula gives at the zenith, if anything (cd/m^2).
        zenith_luminance: Option<f64>,
        /// Why, in words, with the source of the stated range.
        reason: String,
    },
}

/// A model with the sun fixed: ready to evaluate in any direction.
///
/// Built once per sun and evaluated millions of times, so its variants are stored inline
/// (no boxing) even where their sizes differ.
#[derive(Debug, Clone, PartialEq)]
#[allow(clippy::large_enum_variant)]
pub enum Sky {
    /// A Preetham sky.
    Preetham(preetham::PreethamSky),
    /// A CIE sky.
    Cie(cie::CieSky),
    /// A Perez all-weather sky.
    PerezAllWeather(perez_allweather::PerezAllWeatherSky),
    /// A Hosek-Wilkie sky.
    #[cfg(feature = "hosek")]
    Hosek(hosek::HosekSky),
    /// A physical sky.
    Physical(physical::PhysicalSky),
}

impl Sky {
    /// The model's name.
    pub fn name(&self) -> &'static str {
        match self {
            Sky::Preetham(s) => s.model().name(),
            Sky::Cie(_) => "cie",
            Sky::PerezAllWeather(_) => "perez",
            #[cfg(feature = "hosek")]
            Sky::Hosek(_) => "hosek",
            Sky::Physical(_) => "physical",
        }
    }

    /// The sun.
    pub fn sun(&self) -> Sun {
        match self {
            Sky::Preetham(s) => s.sun(),
            Sky::Cie(s) => s.sun(),
            Sky::PerezAllWeather(s) => s.sun(),
            #[cfg(feature = "hosek")]
            Sky::Hosek(s) => s.sun(),
            Sky::Physical(s) => s.sun(),
        }
    }

    /// The sky in one direction.
    #[inline]
    pub fn sample(&self, dir: &SkyDirection) -> SkySample {
        match self {
            Sky::Preetham(s) => s.sample(dir),
            Sky::Cie(s) => s.sample(dir),
            Sky::PerezAllWeather(s) => s.sample(dir),
            #[cfg(feature = "hosek")]
            Sky::Hosek(s) => s.sample(dir),
            Sky::Physical(s) => s.sample(dir),
        }
    }

    /// The sky at the zenith: `relative` is 1, `luminance` the zenith luminance.
    pub fn zenith(&self) -> SkySample {
        self.sample(&SkyDirection::ZENITH)
    }

    /// Whether this sky's luminance is absolute (cd/m^2), relative to the zenith only, or asked
    /// for as absolute but not valid for this sun (a zenith formula outside its stated range, or
    /// a zenith luminance that is not a positive finite number). Consumers that label values as
    /// absolute (environment maps in radiance units, absolute comparisons) read this first.
    ///
    /// ```
    /// use skylum::{angles::Sun, models::{AbsoluteScale, Model}};
    /// let sun = Sun::from_degrees(90.0, 0.0).unwrap();
    /// let sky = Model::parse("cie:type=12,Dv=20000,zenith=kd").unwrap().sky(sun).unwrap();
    /// assert!(matches!(sky.absolute_scale(), AbsoluteScale::Invalid { zenith_luminance: None, .. }));
    /// let sky = Model::parse("cie:type=12,Dv=20000").unwrap().sky(sun).unwrap();
    /// assert!(matches!(sky.absolute_scale(), AbsoluteScale::Absolute(_)));
    /// let sky = Model::parse("cie:type=12").unwrap().sky(sun).unwrap();
    /// assert_eq!(sky.absolute_scale(), AbsoluteScale::RelativeOnly);
    /// ```
    pub fn absolute_scale(&self) -> AbsoluteScale {
        let lz = self.zenith().luminance;
        if let Sky::Cie(s) = self {
            if let Some(reason) = s.absolute_scale_problem() {
                return AbsoluteScale::Invalid {
                    zenith_luminance: lz,
                    reason,
                };
            }
        }
        match lz {
            None => AbsoluteScale::RelativeOnly,
            Some(l) if l.is_finite() && l > 0.0 => AbsoluteScale::Absolute(l),
            Some(l) => AbsoluteScale::Invalid {
                zenith_luminance: Some(l),
                reason: format!(
                    "the zenith luminance is {} cd/m^2, not a positive finite number",
                    crate::spec::spec_number(l)
                ),
            },
        }
    }

    /// Findings that do not depend on the view direction (parameters, sun, zenith values).
    pub fn diagnostics(&self) -> Vec<Diagnostic> {
        match self {
            Sky::Preetham(s) => s.diagnostics(),
            Sky::Cie(s) => s.diagnostics(),
            Sky::PerezAllWeather(s) => s.diagnostics(),
            #[cfg(feature = "hosek")]
            Sky::Hosek(s) => s.diagnostics(),
            Sky::Physical(s) => s.diagnostics(),
        }
    }

    /// The sky in one direction with the findings about that direction.
    pub fn evaluate(&self, dir: &SkyDirection) -> (SkySample, Vec<Diagnostic>) {
        let s = self.sample(dir);
        (s, check_sample(self.name(), dir, &s))
    }

    /// The model's description.
    pub fn info(&self) -> &'static ModelInfo {
        let name = self.name();
        catalogue()
            .iter()
            .find(|m| m.name == name)
            .expect("every model is in the catalogue")
    }

    /// What this sky gives in every direction ([`crate::bulk::Availability`]): the rule by
    /// which bulk output becomes samples ([`crate::bulk::BulkSample::sample_of`]).
    pub fn availability(&self) -> crate::bulk::Availability {
        let z = self.zenith();
        crate::bulk::Availability {
            luminance: z.luminance.is_some(),
            chromaticity: z.chromaticity.is_some(),
        }
    }

    /// Spectral radiance (W m^-2 sr^-1 nm^-1) at each wavelength of `nms` (nm) in one
    /// direction: the model's own spectra ([`ModelInfo::spectra`]). The physical sky's bands
    /// are interpolated linearly between their centres
    /// ([`physical::PhysicalSky::spectral_radiance_at`]); Preetham's spectrum is the CIE
    /// daylight basis of its chromaticity scaled to its luminance over 300..=830 nm
    /// (Preetham et al. 1999, section 3). This is the one path by which every front end
    /// (`skylum eval --spectral`, `sunlight`, Python's `Sky.spectrum`) gets a sky's spectra.
    ///
    /// An error when the model has no spectra, when a wavelength is outside their range, or
    /// when the sky has no absolute luminance.
    ///
    /// ```
    /// use skylum::{angles::{SkyDirection, Sun}, models::Model};
    /// let sky = Model::parse("preetham:T=3")?.sky(Sun::from_degrees(40.0, 0.0)?)?;
    /// let l = sky.spectral_radiance(&SkyDirection::from_degrees(30.0, 180.0)?, &[450.0, 550.0])?;
    /// assert!(l[0] > l[1] && l[1] > 0.0); // a blue sky
    /// assert!(sky.spectral_radiance(&SkyDirection::ZENITH, &[900.0]).is_err());
    /// # Ok::<(), skylum::Error>(())
    /// ```
    pub fn spectral_radiance(&self, dir: &SkyDirection, nms: &[f64]) -> Result<Vec<f64>, Error> {
        let Some(spectra) = self.info().spectra else {
            return Err(Error::Invalid {
                parameter: "model".into(),
                value: self.name().into(),
                expected: format!("a model with spectra ({})", spectral_model_names()),
            });
        };
        spectra.check(self.name(), nms)?;
        match self {
            Sky::Physical(s) => Ok(s.spectral_radiance_at(dir, nms)),
            _ => {
                let spectrum = self
                    .spectrum_in_white(dir, White::D65, Band::Full)
                    .ok_or_else(|| Error::Invalid {
                        parameter: "model".into(),
                        value: self.name().into(),
                        expected: "a sky with an absolute luminance".into(),
                    })?;
                Ok(nms.iter().map(|&nm| spectrum.at(nm)).collect())
            }
        }
    }

    /// Spectral radiance through the daylight basis in one direction (W m^-2 sr^-1 nm^-1), on
    /// the grid of `band`: from the model's chromaticity where it has one (Preetham), else from
    /// the chromaticity of `white` (the CIE and Perez skies give luminance only), scaled to the
    /// direction's luminance ([`radiance_from_xy`]). `None` when the sky has no absolute
    /// luminance. For a model's own spectra use [`Sky::spectral_radiance`].
    pub fn spectrum_in_white(
        &self,
        dir: &SkyDirection,
        white: White,
        band: Band,
    ) -> Option<Spectrum> {
        let s = self.sample(dir);
        let lum = s.luminance?;
        let [x, y] = chromaticity_or_white(&s, white);
        Some(radiance_from_xy(x, y, lum, band))
    }

    /// The sun of this sky's own atmosphere, as a disc for environment maps: the physical
    /// sky's direct beam ([`physical::PhysicalSky::sun_disc`]), Preetham's sun attenuated by
    /// the model's turbidity ([`SunDisc::preetham`], Preetham et al. 1999 appendix A.1).
    /// `None` for models without a sun of their own (CIE, Perez, Hosek-Wilkie's RGB data):
    /// give those a turbidity for [`SunDisc::preetham`].
    pub fn own_sun_disc(&self) -> Option<Result<SunDisc, Error>> {
        match self {
            Sky::Physical(s) => Some(s.sun_disc()),
            Sky::Preetham(s) => Some(SunDisc::preetham(s.sun(), s.model().turbidity())),
            _ => None,
        }
    }

    /// Whether a sun of another turbidity ([`SunDisc::preetham`]) may be put in this sky:
    /// false where the sun must pass through the model's own atmosphere (the physical sky).
    pub fn sun_takes_turbidity(&self) -> bool {
        !matches!(self, Sky::Physical(_))
    }

    /// The sun's direct normal illuminance (lx) that this sky's inputs give: that of
    /// [`Sky::own_sun_disc`], or for the Perez all-weather sky from its irradiances
    /// ([`perez_allweather::PerezAllWeatherSky::direct_normal_illuminance`]). `None` when the
    /// model does not say.
    pub fn direct_normal_illuminance(&self) -> Option<Result<f64, Error>> {
        match self {
            Sky::PerezAllWeather(s) => s.direct_normal_illuminance().map(Ok),
            _ => self
                .own_sun_disc()
                .map(|d| d.map(|d| d.normal_illuminance())),
        }
    }

    /// The ground albedo the sky was computed with, where the model has one (the physical
    /// sky's `albedo`, Hosek-Wilkie's `albedo`): what a scene's ground under this sky should
    /// reflect.
    pub fn ground_albedo(&self) -> Option<f64> {
        match self {
            Sky::Physical(s) => Some(s.model().params().albedo),
            #[cfg(feature = "hosek")]
            Sky::Hosek(s) => Some(s.model().albedo()),
            _ => None,
        }
    }
}

/// The names of the models with spectra, for messages.
pub fn spectral_model_names() -> String {
    catalogue()
        .iter()
        .filter(|m| m.spectra.is_some())
        .map(|m| m.name)
        .collect::<Vec<_>>()
        .join(", ")
}
