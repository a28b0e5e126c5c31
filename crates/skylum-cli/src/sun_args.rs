//! The sun's position as command-line options.

use clap::Args;
use skylum::angles::Sun;

use crate::cli_error::CliError;

/// `--sun-zenith DEG [--sun-azimuth DEG]`.
#[derive(Args, Debug, Clone)]
pub struct SunArgs {
    /// Solar zenith angle in degrees, 0..=90.
    #[arg(long = "sun-zenith", value_name = "DEG", allow_negative_numbers = true)]
    pub sun_zenith: f64,
    /// Solar azimuth in degrees, clockwise from north.
    #[arg(
        long = "sun-azimuth",
        value_name = "DEG",
        default_value_t = 0.0,
        allow_negative_numbers = true
    )]
    pub sun_azimuth: f64,
}

impl SunArgs {
    /// The validated sun.
    pub fn sun(&self) -> Result<Sun, CliError> {
        Sun::from_degrees(self.sun_zenith, self.sun_azimuth)
            .map_err(|e| CliError::input(format!("--sun-zenith/--sun-azimuth: {e}")))
    }
}
