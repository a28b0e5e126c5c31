//! Errors for input that makes no sense. Each names the parameter and what is valid.
//!
//! Values that make sense but lie outside a model's fitted range are not errors: they are
//! [`Diagnostic`](crate::diagnostics::Diagnostic)s.

use std::fmt;

/// A range of valid values, for error messages and for `skylum models`.
#[derive(Debug, Clone, PartialEq)]
pub struct Range {
    /// Lower bound, if any.
    pub min: Option<f64>,
    /// Upper bound, if any.
    pub max: Option<f64>,
    /// Whether the lower bound itself is excluded.
    pub min_exclusive: bool,
    /// Unit of the bounds (`""` if none).
    pub unit: &'static str,
}

impl Range {
    /// `min..=max`.
    pub const fn closed(min: f64, max: f64, unit: &'static str) -> Self {
        Self {
            min: Some(min),
            max: Some(max),
            min_exclusive: false,
            unit,
        }
    }
    /// `min..` (inclusive).
    pub const fn at_least(min: f64, unit: &'static str) -> Self {
        Self {
            min: Some(min),
            max: None,
            min_exclusive: false,
            unit,
        }
    }
    /// Strictly greater than `min`.
    pub const fn above(min: f64, unit: &'static str) -> Self {
        Self {
            min: Some(min),
            max: None,
            min_exclusive: true,
            unit,
        }
    }
    /// Any finite value.
    pub const fn finite(unit: &'static str) -> Self {
        Self {
            min: None,
            max: None,
            min_exclusive: false,
            unit,
        }
    }

    /// Whether `v` is finite and inside the range.
    pub fn contains(&self, v: f64) -> bool {
        if !v.is_finite() {
            return false;
        }
        let lo_ok = match self.min {
            Some(m) if self.min_exclusive => v > m,
            Some(m) => v >= m,
            None => true,
        };
        let hi_ok = self.max.is_none_or(|m| v <= m);
        lo_ok && hi_ok
    }
}

impl fmt::Display for Range {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let unit = if self.unit.is_empty() {
            String::new()
        } else {
            format!(" {}", self.unit)
        };
        let n = spec_number;
        match (self.min, self.max) {
            (Some(a), Some(b)) => write!(f, "{}..={}{unit}", n(a), n(b)),
            (Some(a), None) if self.min_exclusive => write!(f, "> {}{unit}", n(a)),
            (Some(a), None) => write!(f, ">= {}{unit}", n(a)),
            (None, Some(b)) => write!(f, "<= {}{unit}", n(b)),
            (None, None) => write!(f, "any finite value{unit}"),
        }
    }
}

/// Why an input was refused.
#[derive(Debug, Clone, PartialEq)]
pub enum Error {
    /// A number outside what is valid (NaN and infinities included).
    OutOfRange {
        /// The parameter, as the user names it.
        parameter: String,
        /// The value given.
        value: f64,
        /// What is valid.
        valid: Range,
    },
    /// A value that could not be read at all.
    Invalid {
        /// The parameter, as the user names it.
        parameter: String,
        /// The text given.
        value: String,
        /// What is valid, in words.
        expected: String,
    },
    /// A model name that skylum does not know.
    UnknownModel {
        /// The name given.
        name: String,
        /// The names skylum knows.
        known: Vec<&'static str>,
    },
    /// A parameter that the model does not take.
    UnknownParameter {
        /// The model.
        model: &'static str,
        /// The key given.
        key: String,
        /// The keys the model takes.
        known: Vec<&'static str>,
        /// The key it most likely meant (same letters in another case, or a near spelling).
        suggestion: Option<&'static str>,
    },
    /// A parameter the model needs but was not given.
    MissingParameter {
        /// The model.
        model: &'static str,
        /// The key needed.
        key: &'static str,
        /// What it means and what is valid.
        help: String,
    },
    /// Parameters that exclude each other.
    Conflict {
        /// The model.
        model: &'static str,
        /// What conflicts, in words.
        message: String,
    },
}

impl Error {
    /// An [`Error::OutOfRange`].
    pub fn out_of_range(parameter: impl Into<String>, value: f64, valid: Range) -> Self {
        Error::OutOfRange {
            parameter: parameter.into(),
            value,
            valid,
        }
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::OutOfRange {
                parameter,
                value,
                valid,
            } => write!(
                f,
                "{parameter} = {} is not valid: expected {valid}",
                spec_number(*value)
            ),
            Error::Invalid {
                parameter,
                value,
                expected,
            } => write!(
                f,
                "{parameter} = '{value}' is not valid: expected {expected}"
            ),
            Error::UnknownModel { name, known } => write!(
                f,
                "unknown model '{name}': known models are {} (see `skylum models`)",
                known.join(", ")
            ),
            Error::UnknownParameter {
                model,
                key,
                known,
                suggestion,
            } => write!(
                f,
                "unknown parameter '{key}'{} for model '{model}': its parameters are {}",
                suggestion
                    .map(|k| format!(" (did you mean '{k}'?)"))
                    .unwrap_or_default(),
                known.join(", ")
            ),
            Error::MissingParameter { model, key, help } => {
                write!(f, "model '{model}' needs parameter '{key}': {help}")
            }
            Error::Conflict { model, message } => write!(f, "model '{model}': {message}"),
        }
    }
}

impl std::error::Error for Error {}

/// A number as a spec (and a message) shows it: the shortest decimal that reads back as the same
/// number, in exponent form outside 1e-5..1e16, so `T=1e308` echoes as `1e308`, not as 309 digits.
///
/// ```
/// use skylum::spec::spec_number;
/// assert_eq!(spec_number(2.4), "2.4");
/// assert_eq!(spec_number(20000.0), "20000");
/// assert_eq!(spec_number(1e308), "1e308");
/// assert_eq!(spec_number(2.5e-7), "2.5e-7");
/// ```
pub fn spec_number(v: f64) -> String {
    let a = v.abs();
    if v == 0.0 || !v.is_finite() || (1e-5..1e16).contains(&a) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}
