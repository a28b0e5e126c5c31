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
pub mod preetham;

use crate::angles::{SkyDirection, Sun};
use crate::diagnostics::{check_sample, Diagnostic};
use crate::error::Error;
use crate::perez::PerezForm;
use crate::sample::SkySample;
use crate::spec::{Spec, SpecParams};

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
    /// What the parameter means, and its source.
    pub description: &'static str,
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
}

const PREETHAM_PARAMS: &[ParamInfo] = &[
    ParamInfo {
        key: "T",
        unit: "",
        default: None,
        valid: ">= 1 (fitted 2..6; diagnostics outside 2..6 and from 10)",
        description: "turbidity T = (tau_m + tau_h) / tau_m (Preetham et al. 1999, section 3)",
    },
    ParamInfo {
        key: "coefficients",
        unit: "",
        default: Some("paper"),
        valid: "paper | code",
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
        description: "ISO 15469:2004 / CIE S 011/E:2003 sky type (see `skylum cie-types`); \
                      16 is the traditional overcast sky of Moon & Spencer, eq. (6)",
    },
    ParamInfo {
        key: "Lz",
        unit: "cd/m^2",
        default: None,
        valid: "> 0",
        description: "zenith luminance, given directly",
    },
    ParamInfo {
        key: "Dv",
        unit: "lx",
        default: None,
        valid: "> 0",
        description: "diffuse horizontal illuminance; Lz = Dv / int (L/Lz) cos Z dw (exact \
                      integral, default) or by Kittler-Darula eq. 12 with zenith=kd",
    },
    ParamInfo {
        key: "zenith",
        unit: "",
        default: Some("integral"),
        valid: "integral | kd (only with Dv)",
        description: "how Dv becomes Lz: the exact integral of the ISO distribution, or \
                      Kittler & Darula eq. 12 with Ev = solar_constant sin(altitude) (eq. 11)",
    },
    ParamInfo {
        key: "DvEv",
        unit: "",
        default: None,
        valid: "> 0",
        description: "ratio Dv/Ev of diffuse to extraterrestrial horizontal illuminance; \
                      Lz by Kittler & Darula eq. 12 (types 1..15)",
    },
    ParamInfo {
        key: "Tv",
        unit: "",
        default: None,
        valid: "> 0; types 11, 12, 13 only",
        description: "luminous turbidity; Lz by Kittler & Darula eq. 13 (A1, A2 published for \
                      types 11-13 only)",
    },
    ParamInfo {
        key: "solar_constant",
        unit: "klx",
        default: Some("133.8"),
        valid: "> 0",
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
    "diagnostics: Kittler-Darula formulas at sun zenith below 10 deg; non-positive zenith luminance",
    "horizon: the gradation at Z = 90 deg is its limit 1, as the standard prescribes",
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
        }
    }

    /// The canonical spec, which [`Model::parse`] reads back to the same model.
    pub fn spec(&self) -> String {
        match self {
            Model::Preetham(m) => m.spec(),
            Model::Cie(m) => m.spec(),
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
        })
    }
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
}

impl Sky {
    /// The model's name.
    pub fn name(&self) -> &'static str {
        match self {
            Sky::Preetham(s) => s.model().name(),
            Sky::Cie(_) => "cie",
        }
    }

    /// The sun.
    pub fn sun(&self) -> Sun {
        match self {
            Sky::Preetham(s) => s.sun(),
            Sky::Cie(s) => s.sun(),
        }
    }

    /// The sky in one direction.
    #[inline]
    pub fn sample(&self, dir: &SkyDirection) -> SkySample {
        match self {
            Sky::Preetham(s) => s.sample(dir),
            Sky::Cie(s) => s.sample(dir),
        }
    }

    /// The sky at the zenith: `relative` is 1, `luminance` the zenith luminance.
    pub fn zenith(&self) -> SkySample {
        self.sample(&SkyDirection::ZENITH)
    }

    /// Findings that do not depend on the view direction (parameters, sun, zenith values).
    pub fn diagnostics(&self) -> Vec<Diagnostic> {
        match self {
            Sky::Preetham(s) => s.diagnostics(),
            Sky::Cie(s) => s.diagnostics(),
        }
    }

    /// The sky in one direction with the findings about that direction.
    pub fn evaluate(&self, dir: &SkyDirection) -> (SkySample, Vec<Diagnostic>) {
        let s = self.sample(dir);
        (s, check_sample(self.name(), dir, &s))
    }
}
