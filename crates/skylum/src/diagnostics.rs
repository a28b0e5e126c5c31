//! Where a model leaves its valid domain, as data.
//!
//! The review (Zotti et al. 2007) exists to show where models break, so skylum computes what a
//! model gives outside its fitted range and *reports* it: each [`Diagnostic`] says what is wrong
//! and where (which parameter, or which sky direction). Nothing here prints; the command line
//! turns diagnostics into warnings on standard error.

use crate::angles::SkyDirection;
use crate::sample::SkySample;
use std::fmt;

/// What kind of trouble a diagnostic reports.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum DiagnosticKind {
    /// A parameter outside the range the model was fitted to (e.g. Preetham T outside 2..6).
    OutsideFittedRange,
    /// Preetham T >= 10: haze, where a clear-sky model should no longer be used.
    Haze,
    /// The sun within a few degrees of the horizon, where the model is unreliable.
    SunNearHorizon,
    /// The model's zenith luminance is negative (or zero).
    NonPositiveZenithLuminance,
    /// A negative luminance (or a negative relative luminance) in a direction.
    NegativeLuminance,
    /// A negative chromaticity coordinate (x, y or z = 1 - x - y) in a direction.
    NegativeChromaticity,
    /// A factor of a model's formula that should be positive is not (e.g. Preetham's gradation
    /// at the zenith for `T` near 1).
    NegativeFactor,
    /// A value that is not finite (e.g. a gradation that diverges at the horizon).
    NonFinite,
    /// An empirical formula applied outside the range its authors state.
    FormulaOutsideRange,
}

impl DiagnosticKind {
    /// A short stable code, for machine-readable output.
    pub fn code(&self) -> &'static str {
        match self {
            DiagnosticKind::OutsideFittedRange => "outside-fitted-range",
            DiagnosticKind::Haze => "haze",
            DiagnosticKind::SunNearHorizon => "sun-near-horizon",
            DiagnosticKind::NonPositiveZenithLuminance => "non-positive-zenith-luminance",
            DiagnosticKind::NegativeLuminance => "negative-luminance",
            DiagnosticKind::NegativeChromaticity => "negative-chromaticity",
            DiagnosticKind::NegativeFactor => "negative-factor",
            DiagnosticKind::NonFinite => "non-finite",
            DiagnosticKind::FormulaOutsideRange => "formula-outside-range",
        }
    }
}

/// One finding: what is wrong, and where.
#[derive(Debug, Clone, PartialEq)]
pub struct Diagnostic {
    /// The kind of finding.
    pub kind: DiagnosticKind,
    /// The model's name (as in its spec).
    pub model: &'static str,
    /// What is wrong, in words, with the numbers involved.
    pub message: String,
    /// The sky direction concerned, if the finding is about one direction.
    pub direction: Option<SkyDirection>,
}

impl fmt::Display for Diagnostic {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.model, self.message)?;
        if let Some(d) = &self.direction {
            write!(
                f,
                " at zenith {:.4} deg, azimuth {:.4} deg",
                d.zenith().to_degrees(),
                d.azimuth().to_degrees()
            )?;
        }
        write!(f, " [{}]", self.kind.code())
    }
}

/// Checks one evaluated direction for values no sky can have: negative or non-finite luminance,
/// relative luminance or chromaticity. Every model's samples go through this one check.
pub fn check_sample(model: &'static str, dir: &SkyDirection, s: &SkySample) -> Vec<Diagnostic> {
    let mut out = Vec::new();
    let mut push = |kind, message: String| {
        out.push(Diagnostic {
            kind,
            model,
            message,
            direction: Some(*dir),
        })
    };
    let values = [
        Some(("relative luminance", s.relative)),
        s.luminance.map(|l| ("luminance", l)),
        s.chromaticity.map(|c| ("chromaticity x", c[0])),
        s.chromaticity.map(|c| ("chromaticity y", c[1])),
    ];
    for (name, v) in values.into_iter().flatten() {
        if !v.is_finite() {
            push(DiagnosticKind::NonFinite, format!("{name} is {v}"));
        }
    }
    if s.relative < 0.0 || s.luminance.is_some_and(|l| l < 0.0) {
        push(
            DiagnosticKind::NegativeLuminance,
            format!(
                "negative luminance (relative {:.6}{})",
                s.relative,
                s.luminance
                    .map(|l| format!(", {l:.4} cd/m^2"))
                    .unwrap_or_default()
            ),
        );
    }
    if let Some([x, y]) = s.chromaticity {
        let z = 1.0 - x - y;
        if x < 0.0 || y < 0.0 || z < 0.0 {
            push(
                DiagnosticKind::NegativeChromaticity,
                format!("negative chromaticity (x {x:.6}, y {y:.6}, z {z:.6})"),
            );
        }
    }
    out
}

/// Gathers diagnostics over many directions, keeping one entry per (model, kind) with a count and
/// the first occurrence, so a map of a million pixels reports a few lines, not a million.
#[derive(Debug, Clone, Default)]
pub struct DiagnosticLog {
    entries: Vec<(Diagnostic, usize)>,
}

impl DiagnosticLog {
    /// An empty log.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds a finding; repeated kinds from the same model are counted, not stored.
    pub fn push(&mut self, d: Diagnostic) {
        self.push_counted(d, 1);
    }

    fn push_counted(&mut self, d: Diagnostic, count: usize) {
        let same = |(e, _): &&mut (Diagnostic, usize)| {
            e.kind == d.kind
                && e.model == d.model
                && e.direction.is_some() == d.direction.is_some()
                && (d.direction.is_some() || e.message == d.message)
        };
        if let Some((_, n)) = self.entries.iter_mut().find(same) {
            *n += count;
        } else {
            self.entries.push((d, count));
        }
    }

    /// Adds every finding of an iterator.
    pub fn extend(&mut self, ds: impl IntoIterator<Item = Diagnostic>) {
        for d in ds {
            self.push(d);
        }
    }

    /// Adds every finding of another log, with its counts.
    pub fn merge(&mut self, other: DiagnosticLog) {
        for (d, n) in other.entries {
            self.push_counted(d, n);
        }
    }

    /// Keeps only the findings for which `keep` is true (e.g. those about directions, when the
    /// sky's own findings are already in another log).
    pub fn retain(&mut self, mut keep: impl FnMut(&Diagnostic) -> bool) {
        self.entries.retain(|(d, _)| keep(d));
    }

    /// Each distinct finding with the number of times it occurred.
    pub fn entries(&self) -> &[(Diagnostic, usize)] {
        &self.entries
    }

    /// Whether nothing was found.
    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }

    /// One line per distinct finding, e.g. for warnings on standard error.
    pub fn lines(&self) -> Vec<String> {
        self.entries
            .iter()
            .map(|(d, n)| match (*n, d.direction.is_some()) {
                (1, _) => d.to_string(),
                (2, true) => format!("{d} (and 1 more direction)"),
                (n, true) => format!("{d} (and {} more directions)", n - 1),
                (n, false) => format!("{d} ({n} times)"),
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(z: f64) -> Diagnostic {
        Diagnostic {
            kind: DiagnosticKind::NegativeLuminance,
            model: "m",
            message: "negative".into(),
            direction: Some(SkyDirection::from_degrees(z, 0.0).unwrap()),
        }
    }

    #[test]
    fn counts_read_as_english() {
        let mut log = DiagnosticLog::new();
        log.push(at(10.0));
        assert!(!log.lines()[0].contains("more"));
        log.push(at(20.0));
        assert!(
            log.lines()[0].ends_with("(and 1 more direction)"),
            "{:?}",
            log.lines()
        );
        log.push(at(30.0));
        assert!(log.lines()[0].ends_with("(and 2 more directions)"));
        // A finding about the whole sky, merged from several skies, has no directions to count.
        let mut sky = DiagnosticLog::new();
        for _ in 0..3 {
            sky.push(Diagnostic {
                kind: DiagnosticKind::Haze,
                model: "m",
                message: "haze".into(),
                direction: None,
            });
        }
        assert_eq!(sky.lines(), ["m: haze [haze] (3 times)"]);
    }
}
