//! Weather files as data: EnergyPlus EPW, TMY3 CSV and Radiance `.wea`, read from text.
//!
//! A [`Weather`] is the site ([`WeatherSite`]) and one [`WeatherRecord`] per time step: the date,
//! the instant taken for the sun, direct normal and diffuse horizontal irradiance (W/m^2) and
//! illuminance (lx) where the file has them, and the dew point. Like [`crate::measured`], the
//! readers parse text handed to them with the name of its source, so that every complaint names
//! the file and the line ([`Problem`]); opening files is the caller's job. [`read`] tells the
//! three formats apart by their first line.
//!
//! ## Conventions, and how each file's are converted
//!
//! skylum's site has the **latitude north positive, the longitude east positive** (degrees) and
//! the **time zone in hours east of UTC** (UTC+1 = `1.0`), whatever the file says:
//!
//! | file | longitude in the file | time zone in the file | converted by |
//! |---|---|---|---|
//! | EPW | east positive | hours from UTC, east positive | nothing |
//! | TMY3 | east positive (`-116.167`) | hours from UTC (`-8.0`) | nothing |
//! | `.wea` | **west positive** (Radiance) | **standard meridian, degrees west** | `lon = -file`, `tz = -file / 15` |
//!
//! Times are **local standard time** in every format (no daylight saving). The hour conventions:
//!
//! - EPW: hour `h` (1..=24) of an hourly file is the hour *ending* at `h:00`; skylum takes the
//!   mid-hour `h - 0.5` as the sun's instant, as Radiance does (`loadEPW.c` `scan_date`: `hour - 1
//!   + 0.5` when the file has one record per hour; `epw2wea` writes the same mid-hour). For files
//!   with several records per hour, skylum follows `loadEPW.c` too: `hour - 1 + minute / 60`.
//! - TMY3: `HH:MM` is the end of the hour (NREL TMY3 user's manual, "local standard time, hour
//!   ending"); skylum takes the mid-hour `HH + MM/60 - 0.5`.
//! - `.wea`: the hour column is the decimal hour of the instant itself (`epw2wea` writes mid-hours
//!   such as `12.5`), taken as it is.
//!
//! [`gendaymtx`](https://www.radiance-online.org/learning/documentation/manual-pages/pdfs/gendaymtx.pdf)
//! evaluates its sky at exactly these instants, so a skylum matrix and a `gendaymtx` one have the
//! same sun in each column.

pub mod epw;
pub mod radiance_sun;
pub mod sky_matrix;
pub mod tmy3;
pub mod wea;

pub use crate::measured::{Problem, ReadError};

/// Which kind of file a [`Weather`] came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum WeatherFormat {
    /// EnergyPlus weather file.
    Epw,
    /// NREL Typical Meteorological Year 3 CSV.
    Tmy3,
    /// Radiance `.wea` (gendaymtx's own input).
    Wea,
}

impl WeatherFormat {
    /// `epw`, `tmy3` or `wea`.
    pub fn name(&self) -> &'static str {
        match self {
            WeatherFormat::Epw => "epw",
            WeatherFormat::Tmy3 => "tmy3",
            WeatherFormat::Wea => "wea",
        }
    }
}

/// Where the weather was recorded, in skylum's conventions (see the module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct WeatherSite {
    /// Place name as the file gives it.
    pub name: String,
    /// Latitude, degrees north, `-90..=90`.
    pub latitude_deg: f64,
    /// Longitude, degrees **east**, `-180..=180`.
    pub longitude_deg: f64,
    /// Time zone of the file's local standard time, hours **east** of UTC, `-12..=14`.
    pub time_zone_h: f64,
    /// Height above sea level, m.
    pub elevation_m: f64,
}

impl WeatherSite {
    /// The standard meridian of the time zone, degrees east (`15 x time_zone_h`).
    pub fn standard_meridian_deg(&self) -> f64 {
        15.0 * self.time_zone_h
    }

    /// Checks the ranges; `what` names the source.
    pub(crate) fn check(&self, source: &str, line: usize) -> Result<(), Problem> {
        let checks = [
            ("latitude", self.latitude_deg, -90.0, 90.0, "deg north"),
            ("longitude", self.longitude_deg, -180.0, 180.0, "deg east"),
            ("time zone", self.time_zone_h, -12.0, 14.0, "h east of UTC"),
            ("elevation", self.elevation_m, -1000.0, 9999.9, "m"),
        ];
        for (name, v, lo, hi, unit) in checks {
            if !(v.is_finite() && (lo..=hi).contains(&v)) {
                return Err(Problem::at(
                    source,
                    line,
                    format!("{name} = {v} is not valid: expected {lo}..={hi} {unit}"),
                ));
            }
        }
        Ok(())
    }
}

/// One time step of a weather file.
#[derive(Debug, Clone, PartialEq)]
pub struct WeatherRecord {
    /// The 1-based line of the file the record came from.
    pub line: usize,
    /// Year, if the file gives one (TMY and EPW files mix the years of their typical months).
    pub year: Option<i32>,
    /// Month, 1..=12.
    pub month: u32,
    /// Day of the month, 1..=31.
    pub day: u32,
    /// The instant taken for the sun: decimal hours of local standard time after midnight
    /// (`0..=24`; see the module docs for each format's convention).
    pub hour: f64,
    /// Direct normal irradiance, W/m^2, if given.
    pub dni_w_m2: Option<f64>,
    /// Diffuse horizontal irradiance, W/m^2, if given.
    pub dhi_w_m2: Option<f64>,
    /// Global horizontal irradiance, W/m^2, if given.
    pub ghi_w_m2: Option<f64>,
    /// Direct normal illuminance, lx, if given.
    pub dnv_lx: Option<f64>,
    /// Diffuse horizontal illuminance, lx, if given.
    pub dhv_lx: Option<f64>,
    /// Surface dew point temperature, deg C, if given.
    pub dew_point_c: Option<f64>,
}

impl WeatherRecord {
    fn empty(line: usize, year: Option<i32>, month: u32, day: u32, hour: f64) -> Self {
        Self {
            line,
            year,
            month,
            day,
            hour,
            dni_w_m2: None,
            dhi_w_m2: None,
            ghi_w_m2: None,
            dnv_lx: None,
            dhv_lx: None,
            dew_point_c: None,
        }
    }
}

/// A weather file: its site and its records, in file order.
#[derive(Debug, Clone, PartialEq)]
pub struct Weather {
    /// The source name given to the reader (a file name).
    pub source: String,
    /// The format.
    pub format: WeatherFormat,
    /// The site.
    pub site: WeatherSite,
    /// The records.
    pub records: Vec<WeatherRecord>,
}

/// Reads a weather file of any of the three formats, told apart by the first line: `LOCATION,`
/// (EPW), `place ` (`.wea`), or a TMY3 site line (six or more comma-separated fields whose
/// fourth to sixth are numbers, followed by a header line that starts with `Date`).
///
/// ```
/// use skylum::weather::{read, WeatherFormat};
/// let wea = "place Somewhere\nlatitude 40.0\nlongitude 105.0\ntime_zone 105\n\
///            site_elevation 1600\nweather_data_file_units 1\n6 21 12.5 850 110\n";
/// let w = read("x.wea", wea).unwrap();
/// assert_eq!(w.format, WeatherFormat::Wea);
/// assert_eq!(w.site.longitude_deg, -105.0); // .wea is west positive; skylum east positive
/// assert_eq!(w.site.time_zone_h, -7.0);
/// assert_eq!(w.records[0].dni_w_m2, Some(850.0));
/// ```
pub fn read(source: &str, text: &str) -> Result<Weather, ReadError> {
    let first = text
        .lines()
        .next()
        .unwrap_or("")
        .trim_start_matches('\u{feff}');
    if first.to_ascii_uppercase().starts_with("LOCATION,") {
        epw::read(source, text)
    } else if first.to_ascii_lowercase().starts_with("place") {
        wea::read(source, text)
    } else if text
        .lines()
        .nth(1)
        .is_some_and(|l| l.trim_start().to_ascii_lowercase().starts_with("date"))
    {
        tmy3::read(source, text)
    } else {
        Err(ReadError::one(Problem::at(
            source,
            1,
            "not a weather file skylum knows: expected an EPW file (first line 'LOCATION,...'), \
             a Radiance .wea file (first line 'place ...') or a TMY3 CSV file (a site line, then \
             a header line starting with 'Date')",
        )))
    }
}

/// Day of the year of a month and day in a year without February 29 (1..=365), as Radiance's
/// `jdate`.
pub fn day_of_year(month: u32, day: u32) -> u32 {
    const START: [u32; 12] = [0, 31, 59, 90, 120, 151, 181, 212, 243, 273, 304, 334];
    START[(month.clamp(1, 12) - 1) as usize] + day
}

/// Checks a calendar date (February 29 allowed).
pub(crate) fn check_date(month: u32, day: u32) -> Result<(), String> {
    const LEN: [u32; 12] = [31, 29, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31];
    if !(1..=12).contains(&month) {
        return Err(format!("month = {month} is not valid: expected 1..=12"));
    }
    let n = LEN[(month - 1) as usize];
    if !(1..=n).contains(&day) {
        return Err(format!(
            "day = {day} is not valid for month {month}: expected 1..={n}"
        ));
    }
    Ok(())
}

/// A number of a field, `None` for the file's "missing" marker (`missing(v)` true) or an empty
/// field; an error message for text that is no number.
pub(crate) fn field_value(
    text: &str,
    name: &str,
    missing: impl Fn(f64) -> bool,
) -> Result<Option<f64>, String> {
    let t = text.trim();
    if t.is_empty() {
        return Ok(None);
    }
    match t.parse::<f64>() {
        Ok(v) if !v.is_finite() => Err(format!("{name} = '{t}' is not a finite number")),
        Ok(v) if missing(v) => Ok(None),
        Ok(v) => Ok(Some(v)),
        Err(_) => Err(format!("{name} = '{t}' is not a number")),
    }
}

/// Refuses a negative irradiance or illuminance.
pub(crate) fn non_negative(v: Option<f64>, name: &str, unit: &str) -> Result<Option<f64>, String> {
    match v {
        Some(x) if x < 0.0 => Err(format!(
            "{name} = {x} is not valid: expected a value >= 0 {unit}"
        )),
        other => Ok(other),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unknown_format_names_line_one() {
        let e = read("f.txt", "hello\nworld\n").unwrap_err();
        assert!(e.to_string().starts_with("f.txt:1:"), "{e}");
    }

    #[test]
    fn days_of_year() {
        assert_eq!(day_of_year(1, 1), 1);
        assert_eq!(day_of_year(3, 1), 60);
        assert_eq!(day_of_year(12, 31), 365);
        assert!(check_date(2, 29).is_ok());
        assert!(check_date(2, 30).is_err());
        assert!(check_date(13, 1).is_err());
    }
}
