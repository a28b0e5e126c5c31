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
    /// What `fit` may vary ([`FitSpace`]); `None`: the model is not fitted.
    pub fit: Option<FitSpace>,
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

/// What `fit` may vary in a model ([`ModelInfo::fit`]): its free parameters, how its absolute
/// level is found, and how the space is searched. Declared in the model's own file; the fit
/// ([`crate::fit::fit_model`]) reads nothing else about the model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FitSpace {
    /// The parameters `fit` may vary, in the order [`crate::models::Model::fitted`] takes their
    /// values.
    pub params: &'static [FitParam],
    /// How many of `params`, from the first, are free by default (the others keep the base
    /// model's values unless freed; the physical sky frees only `aod` by default).
    pub default_free: usize,
    /// How the absolute luminance level is found.
    pub level: FitLevel,
    /// How the space is searched.
    pub search: FitSearch,
    /// The spec whose other parameters the fit holds (e.g. `cie:type=1`: the CIE solar
    /// constant).
    pub base: &'static str,
}

/// One parameter `fit` may vary.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FitParam {
    /// The spec key.
    pub key: &'static str,
    /// The lowest value searched.
    pub min: f64,
    /// The highest value searched.
    pub max: f64,
    /// The values of the coarse scan.
    pub scan: FitScan,
    /// The refinement's tolerance, in the parameter's units.
    pub tolerance: f64,
    /// Why this range and scan, in words (printed by `skylum fit`).
    pub note: &'static str,
}

/// The coarse scan of a [`FitParam`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FitScan {
    /// Every `step` from `min` to `max` (the last point `max`); with `log` the step is in
    /// `log10` of the parameter (`min` then must be positive).
    Step {
        /// The step (in `log10` units with `log`).
        step: f64,
        /// Logarithmic.
        log: bool,
    },
    /// These points (ascending, from `min` to `max`), refined between neighbours.
    Points(&'static [f64]),
    /// A discrete parameter: only these values are scored, none refined (the CIE types; the
    /// Perez clearness bins, within which the distribution does not depend on `epsilon`).
    Levels(&'static [f64]),
}

impl FitScan {
    /// The scan's points over `min..=max`.
    ///
    /// ```
    /// use skylum::models::FitScan;
    /// let s = FitScan::Step { step: 0.5, log: false };
    /// assert_eq!(s.points(1.0, 2.0), vec![1.0, 1.5, 2.0]);
    /// let l = FitScan::Step { step: 1.0, log: true };
    /// assert_eq!(l.points(0.01, 1.0).len(), 3);
    /// ```
    pub fn points(&self, min: f64, max: f64) -> Vec<f64> {
        match *self {
            FitScan::Step { step, log } => {
                let (a, b) = if log {
                    (min.log10(), max.log10())
                } else {
                    (min, max)
                };
                let n = ((b - a) / step).round().max(0.0) as usize;
                (0..=n)
                    .map(|k| {
                        let u = (a + step * k as f64).min(b);
                        let v = if log { 10f64.powf(u) } else { u };
                        if k == n {
                            max
                        } else if k == 0 {
                            min
                        } else {
                            v
                        }
                    })
                    .collect()
            }
            FitScan::Points(p) | FitScan::Levels(p) => p.to_vec(),
        }
    }

    /// Whether this is a discrete parameter ([`FitScan::Levels`]).
    pub fn is_levels(&self) -> bool {
        matches!(self, FitScan::Levels(_))
    }

    /// Whether a continuous scan is logarithmic.
    pub fn is_log(&self) -> bool {
        matches!(self, FitScan::Step { log: true, .. })
    }
}

/// How `fit` finds a model's absolute luminance level.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FitLevel {
    /// The model's own (Preetham's zenith formula, Hosek-Wilkie's radiance, the physical sky's
    /// solar irradiance): the absolute error holds it against the target; the relative error
    /// frees a scale `k`.
    Own,
    /// Free: by least squares in `ln L` (the relative error's `k`), written into the fitted spec
    /// as `key` (CIE's `Lz`, Perez's `Dv`); the absolute and relative errors then coincide.
    Solved {
        /// The spec key the level is written as.
        key: &'static str,
    },
}

/// How a model's [`FitSpace`] is searched.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FitSearch {
    /// Scanned and refined ([`crate::fit::fit_model`]: one continuous parameter by golden
    /// section, two by Nelder-Mead, a discrete one level by level).
    Scan,
    /// Each point a multiple-scattering solve: the physical sky's search with its solves shared
    /// between the errors of one target ([`crate::fit::physical::AodSearch`]).
    Atmosphere,
}

impl FitSpace {
    /// The parameter named `key`.
    pub fn param(&self, key: &str) -> Option<&'static FitParam> {
        self.params.iter().find(|p| p.key == key)
    }

    /// The parameters free by default.
    pub fn default_params(&self) -> &'static [FitParam] {
        &self.params[..self.default_free.min(self.params.len())]
    }

    /// What the fit varies, in words (for `skylum models` and `skylum fit`), e.g. `T over
    /// 1..20 (scan every 0.25); level: the model's own`.
    ///
    /// ```
    /// let cie = skylum::models::Model::parse("cie:type=1")?.info().fit.unwrap();
    /// assert!(cie.describe().contains("Lz by least squares in ln L"));
    /// # Ok::<(), skylum::Error>(())
    /// ```
    pub fn describe(&self) -> String {
        let n = |v: f64| crate::spec::spec_number(v);
        let mut parts: Vec<String> = Vec::new();
        for (i, p) in self.params.iter().enumerate() {
            let free = if i < self.default_free {
                ""
            } else {
                " (held unless freed)"
            };
            parts.push(match p.scan {
                FitScan::Levels(v) => format!("{}: {} levels, {}{free}", p.key, v.len(), p.note),
                FitScan::Step { step, log } => format!(
                    "{} over {}..{} ({}scan every {}{}){free}",
                    p.key,
                    n(p.min),
                    n(p.max),
                    if log { "log " } else { "" },
                    n(step),
                    if log { " in log10" } else { "" }
                ),
                FitScan::Points(v) => format!(
                    "{} over {}..{} (scan at {} points){free}",
                    p.key,
                    n(p.min),
                    n(p.max),
                    v.len()
                ),
            });
        }
        let level = match self.level {
            FitLevel::Own => "level: the model's own".to_string(),
            FitLevel::Solved { key } => format!("{key} by least squares in ln L"),
        };
        format!("{}; {level}", parts.join(", "))
    }

    /// About how many models one fit scores (for progress bars): the scan of the default free
    /// parameters and its refinements.
    pub fn evaluations(&self) -> u64 {
        let ps = self.default_params();
        let nodes: u64 = ps
            .iter()
            .map(|p| p.scan.points(p.min, p.max).len() as u64)
            .product();
        let continuous = ps.iter().filter(|p| !p.scan.is_levels()).count() as u64;
        let levels: u64 = ps
            .iter()
            .filter(|p| p.scan.is_levels())
            .map(|p| p.scan.points(p.min, p.max).len() as u64)
            .product();
        match self.search {
            FitSearch::Atmosphere => nodes + 18,
            FitSearch::Scan => nodes + continuous * 40 * levels.max(1),
        }
    }
}
