//! Evaluating a sky over many directions.
//!
//! A [`SkyField`] holds the directions and the values a sky takes there, with the diagnostics
//! gathered on the way: what every analysis and picture downstream reads.

use crate::angles::SkyDirection;
use crate::diagnostics::{check_sample, DiagnosticLog};
use crate::models::Sky;
use crate::sample::SkySample;

/// Values of one sky over a set of directions.
#[derive(Debug, Clone)]
pub struct SkyField {
    /// The directions, in the order given.
    pub directions: Vec<SkyDirection>,
    /// The sky's value in each direction.
    pub samples: Vec<SkySample>,
    /// Findings about the sky and about individual directions.
    pub diagnostics: DiagnosticLog,
}

impl SkyField {
    /// Evaluates `sky` in every direction of `directions`.
    ///
    /// ```
    /// use skylum::{angles::{SkyDirection, Sun}, field::SkyField, models::Model};
    /// let sky = Model::parse("preetham:T=3").unwrap()
    ///     .sky(Sun::from_degrees(40.0, 0.0).unwrap()).unwrap();
    /// let dirs = vec![SkyDirection::from_degrees(45.0, 180.0).unwrap()];
    /// let field = SkyField::evaluate(&sky, dirs);
    /// assert!(field.samples[0].relative > 0.0);
    /// assert!(field.diagnostics.is_empty());
    /// ```
    pub fn evaluate(sky: &Sky, directions: Vec<SkyDirection>) -> Self {
        let mut diagnostics = DiagnosticLog::new();
        diagnostics.extend(sky.diagnostics());
        let name = sky.name();
        let samples = directions
            .iter()
            .map(|d| {
                let s = sky.sample(d);
                diagnostics.extend(check_sample(name, d, &s));
                s
            })
            .collect();
        Self {
            directions,
            samples,
            diagnostics,
        }
    }
}
