//! `skylum sun`: the sun's zenith angle and azimuth at a place and time.

use crate::cli_error::CliError;
use clap::ValueEnum;
use skylum::sun::{solar_position, SpaConditions, SunAlgorithm};

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Latitude in degrees north, -90..=90.
    #[arg(long, value_name = "DEG", allow_negative_numbers = true)]
    lat: f64,
    /// Longitude in degrees, EAST positive, -180..=180.
    #[arg(long, value_name = "DEG", allow_negative_numbers = true)]
    lon: f64,
    /// Time, RFC 3339 with its UTC offset, e.g. 2003-10-17T12:30:30-07:00.
    #[arg(long, value_name = "RFC3339")]
    time: String,
    /// spa: NREL SPA (Reda & Andreas 2004); preetham: Preetham et al. 1999, appendix A.6.
    #[arg(long, value_name = "NAME", default_value = "spa")]
    algorithm: String,
    /// Height above sea level, m (SPA only).
    #[arg(
        long,
        value_name = "M",
        default_value_t = 0.0,
        allow_negative_numbers = true
    )]
    elevation: f64,
    /// Pressure for refraction, mbar (SPA only).
    #[arg(long, value_name = "MBAR", default_value_t = 1013.25)]
    pressure: f64,
    /// Temperature for refraction, deg C (SPA only).
    #[arg(
        long,
        value_name = "C",
        default_value_t = 15.0,
        allow_negative_numbers = true
    )]
    temperature: f64,
    /// Delta T = TT - UT1 in seconds (SPA only; estimated for the date when not given).
    #[arg(long = "delta-t", value_name = "S", allow_negative_numbers = true)]
    delta_t: Option<f64>,
    /// No atmospheric refraction (the true, not the apparent, sun; SPA only).
    #[arg(long = "no-refraction")]
    no_refraction: bool,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Text)]
    format: Format,
}

#[derive(Clone, Copy, Debug, ValueEnum)]
enum Format {
    Text,
    Json,
}

pub fn run(args: Args) -> Result<(), CliError> {
    let time = chrono::DateTime::parse_from_rfc3339(args.time.trim()).map_err(|e| {
        CliError::input(format!(
            "--time {}: not an RFC 3339 time with a UTC offset, e.g. 2003-10-17T12:30:30-07:00 ({e})",
            args.time
        ))
    })?;
    let algorithm = SunAlgorithm::parse(&args.algorithm)
        .map_err(|e| CliError::input(format!("--algorithm: {e}")))?;
    let c = SpaConditions {
        elevation_m: args.elevation,
        pressure_mbar: args.pressure,
        temperature_c: args.temperature,
        delta_t_s: args.delta_t,
        refraction: !args.no_refraction,
    };
    let p = solar_position(args.lat, args.lon, &time, algorithm, &c)?;
    let up = p.zenith_deg <= 90.0;
    let out = match args.format {
        Format::Text => {
            let mut s = format!(
                "time: {} ({} UTC)\nplace: latitude {} deg, longitude {} deg (east positive)\nalgorithm: {}\nzenith: {:.5} deg\nazimuth: {:.5} deg (clockwise from north)\n",
                time.to_rfc3339(),
                time.with_timezone(&chrono::Utc).format("%Y-%m-%d %H:%M:%S"),
                args.lat,
                args.lon,
                algorithm.name(),
                p.zenith_deg,
                p.azimuth_deg
            );
            if !up {
                s.push_str("note: the sun is below the horizon (daylight models need it above)\n");
            }
            s
        }
        Format::Json => {
            let v = serde_json::json!({
                "time": time.to_rfc3339(),
                "latitude_deg": args.lat,
                "longitude_deg": args.lon,
                "algorithm": algorithm.name(),
                "zenith_deg": p.zenith_deg,
                "azimuth_deg": p.azimuth_deg,
                "above_horizon": up,
            });
            serde_json::to_string_pretty(&v).expect("json") + "\n"
        }
    };
    crate::commands::print(&out)
}
