//! What a model says about itself, for `skylum models`, for front ends' forms and for error
//! messages: its parameters with typed domains and slider ranges ([`ParamInfo`], [`Domain`],
//! [`Slider`]), its spectra ([`Spectra`]), its description ([`ModelInfo`]).

use crate::error::Error;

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
    /// The model's spectra, if it has any ([`super::Sky::spectral_radiance`]).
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
    /// The first wavelength of `nms` outside `first_nm..=last_nm` (a NaN counts as outside).
    pub fn first_outside(&self, nms: &[f64]) -> Option<f64> {
        nms.iter()
            .copied()
            .find(|&v| !(v >= self.first_nm && v <= self.last_nm))
    }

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
        match self.first_outside(nms) {
            Some(nm) => Err(Error::Invalid {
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
