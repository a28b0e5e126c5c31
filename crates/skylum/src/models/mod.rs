//! The sky models, one file each, behind one interface.
//!
//! A [`Model`] is built from a spec (`NAME[:key=value,...]`, see [`crate::spec`]) with every
//! parameter validated; [`Model::sky`] fixes the sun and does the work that depends only on the
//! sun once, giving a [`Sky`] that is evaluated per direction. [`catalogue`] describes every model
//! with its parameters, units, defaults and valid ranges (what `skylum models` prints).
//!
//! Dispatch over models is an `enum`, matched once per call; bulk evaluation
//! ([`crate::field`]) matches once per batch so that inner loops see one concrete model.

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
            other => unreachable!("catalogue lists '{other}' without a constructor"),
        };
        p.finish()?;
        Ok(model)
    }

    /// The model's name in specs.
    pub fn name(&self) -> &'static str {
        match self {
            Model::Preetham(m) => m.name(),
        }
    }

    /// The canonical spec, which [`Model::parse`] reads back to the same model.
    pub fn spec(&self) -> String {
        match self {
            Model::Preetham(m) => m.spec(),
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
        })
    }
}

/// A model with the sun fixed: ready to evaluate in any direction.
#[derive(Debug, Clone, PartialEq)]
pub enum Sky {
    /// A Preetham sky.
    Preetham(preetham::PreethamSky),
}

impl Sky {
    /// The model's name.
    pub fn name(&self) -> &'static str {
        match self {
            Sky::Preetham(s) => s.model().name(),
        }
    }

    /// The sun.
    pub fn sun(&self) -> Sun {
        match self {
            Sky::Preetham(s) => s.sun(),
        }
    }

    /// The sky in one direction.
    #[inline]
    pub fn sample(&self, dir: &SkyDirection) -> SkySample {
        match self {
            Sky::Preetham(s) => s.sample(dir),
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
        }
    }

    /// The sky in one direction with the findings about that direction.
    pub fn evaluate(&self, dir: &SkyDirection) -> (SkySample, Vec<Diagnostic>) {
        let s = self.sample(dir);
        (s, check_sample(self.name(), dir, &s))
    }
}
