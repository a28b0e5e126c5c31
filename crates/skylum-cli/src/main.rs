//! `skylum`: the command line over the skylum library.
//!
//! Every command is a thin layer: it parses arguments, calls the library, and writes what the
//! library returns. Input that makes no sense ends with exit status 2 and one message that names
//! the parameter (or file and line) and what is valid; diagnostics are warnings on standard error
//! and the data still comes out.

mod cache;
mod cli_error;
mod commands;
mod directions;
mod measured_io;
mod spectral_args;
mod sun_args;

use clap::{Parser, Subcommand};
use cli_error::CliError;
use std::process::ExitCode;

/// Analytic skylight models, and how far to trust them.
#[derive(Parser, Debug)]
#[command(
    name = "skylum",
    version,
    about = "skylum: analytic skylight models (Preetham, CIE 2003, Perez, Hosek-Wilkie) and how far to trust them",
    long_about = None
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// List every model with its parameters, units, defaults and valid ranges.
    Models(commands::models::Args),
    /// Zenith luminance (cd/m^2) and chromaticity of a model, with its diagnostics.
    Zenith(commands::zenith::Args),
    /// Evaluate a model in the directions of a CSV file (zenith_deg,azimuth_deg).
    Eval(commands::eval::Args),
    /// Regenerate every figure of the review (PNG, SVG, CSV and index.html) into a folder.
    Figures(commands::figures::Args),
    /// Draw one sky, or two in a split circle, as a false-colour PNG.
    Map(commands::map::Args),
    /// The table of the 16 CIE 2003 standard general skies: groups, coefficients, descriptions.
    CieTypes(commands::cie_types::Args),
    /// An HDR environment map (OpenEXR or Radiance HDR) of a sky and its sun, for renderers.
    Envmap(commands::envmap::Args),
    /// The sun's zenith angle and azimuth at a place and time (NREL SPA or Preetham's A.6).
    Sun(commands::sun::Args),
    /// Statistics of the ratio a/b of two skies over the hemisphere, per sun angle.
    Compare(commands::compare::Args),
    /// Fit a model (Preetham T, or the CIE type and Lz) to a measured scan or to another model.
    Fit(commands::fit::Args),
    /// The physical sky: precompute and cache its tables, clear the cache, sweep atmospheres.
    Physical(commands::physical::Args),
    /// Direct normal, diffuse and global horizontal irradiance and illuminance (physical).
    Sunlight(commands::sunlight::Args),
}

fn run(cli: Cli) -> Result<(), CliError> {
    match cli.command {
        Command::Models(a) => commands::models::run(a),
        Command::Zenith(a) => commands::zenith::run(a),
        Command::Eval(a) => commands::eval::run(a),
        Command::CieTypes(a) => commands::cie_types::run(a),
        Command::Envmap(a) => commands::envmap::run(a),
        Command::Sun(a) => commands::sun::run(a),
        Command::Compare(a) => commands::compare::run(a),
        Command::Fit(a) => commands::fit::run(a),
        Command::Map(a) => commands::map::run(a),
        Command::Figures(a) => commands::figures::run(a),
        Command::Physical(a) => commands::physical::run(a),
        Command::Sunlight(a) => commands::sunlight::run(a),
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("skylum: error: {e}");
            ExitCode::from(e.status())
        }
    }
}
