//! `skylum`: the command line over the skylum library.
//!
//! Every command is a thin layer: it parses arguments, calls the library, and writes what the
//! library returns. Input that makes no sense ends with exit status 2 and one message that names
//! the parameter (or file and line) and what is valid; diagnostics are warnings on standard error
//! and the data still comes out.

mod cache;
mod cli_error;
mod commands;
mod direct_io;
mod directions;
mod limits;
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
    long_about = None,
    after_help = cli_error::EXIT_STATUS_HELP
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
    #[arg(long = "memory-limit", value_name = "SIZE", global = true, help = limits::MEMORY_LIMIT_HELP)]
    memory_limit: Option<String>,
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
    /// Which model fits these skies: every model fitted to every capture, as an HTML report.
    Report(commands::report::Args),
    /// The physical sky: precompute and cache its tables, clear the cache, sweep atmospheres.
    Physical(commands::physical::Args),
    /// Direct normal, diffuse and global horizontal irradiance and illuminance (physical).
    Sunlight(commands::sunlight::Args),
    /// A year of skies from a weather file (EPW, TMY3, .wea) as a Radiance sky matrix.
    Daymtx(commands::daymtx::Args),
    /// A sky as a Radiance scene description (brightdata glow sky and the sun as a source).
    Radiance(commands::radiance::Args),
    /// The models side by side, live, in the browser: a local web server (prints its address).
    View(commands::view::Args),
}

fn run(cli: Cli) -> Result<(), CliError> {
    limits::init(cli.memory_limit.as_deref())?;
    match cli.command {
        Command::Models(a) => commands::models::run(a),
        Command::Zenith(a) => commands::zenith::run(a),
        Command::Eval(a) => commands::eval::run(a),
        Command::CieTypes(a) => commands::cie_types::run(a),
        Command::Envmap(a) => commands::envmap::run(a),
        Command::Sun(a) => commands::sun::run(a),
        Command::Compare(a) => commands::compare::run(a),
        Command::Fit(a) => commands::fit::run(a),
        Command::Report(a) => commands::report::run(a),
        Command::Map(a) => commands::map::run(a),
        Command::Figures(a) => commands::figures::run(a),
        Command::Physical(a) => commands::physical::run(a),
        Command::Sunlight(a) => commands::sunlight::run(a),
        Command::Daymtx(a) => commands::daymtx::run(a),
        Command::Radiance(a) => commands::radiance::run(a),
        Command::View(a) => commands::view::run(a),
    }
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            // Help and version go to standard output (status 0), usage errors to standard error
            // (status 2). A closed or full stream is ignored: never a panic on a stream.
            let _ = e.print();
            return ExitCode::from(e.exit_code().clamp(0, 255) as u8);
        }
    };
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) if e.is_quiet() => ExitCode::SUCCESS,
        Err(e) => {
            crate::say!("error: {e}");
            ExitCode::from(e.status())
        }
    }
}
