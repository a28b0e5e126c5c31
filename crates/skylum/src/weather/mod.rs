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
//!   ending", so always on the hour, `01:00..24:00`); skylum takes the mid-hour `HH - 0.5`.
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

pub use crate::measured::Problem;

use crate::models::perez_allweather::{LUMINOUS_SOLAR_CONSTANT_LX, SOLAR_CONSTANT_W_M2};
use std::fmt;
use std::io::{BufRead, Read};

/// The longest line a weather reader takes, in bytes (without its line end): the bound of
/// `eval`'s input lines (skylum-cli `directions::MAX_LINE_BYTES`; `skylum daymtx` checks at
/// compile time that the two agree). An EPW record is about 150 bytes and a TMY3 row about
/// 400, so no weather file comes near it; a stream without line ends (`/dev/zero`, a sparse
/// file, a binary file) reaches it within the first 64 KiB and is refused at once, naming the
/// file and the line.
pub const MAX_LINE_BYTES: usize = 64 * 1024;

/// The most problems a reader collects: at the next one it stops reading and says so
/// ([`ReadError::stopped_at`]). A wholly wrong file (or an endless stream of bad lines) is then
/// refused after a bounded read, with a bounded message; a year of bad rows (8760) would name
/// more lines than anyone reads.
pub const MAX_PROBLEMS: usize = 1000;

/// The largest irradiance a reader accepts (direct normal, diffuse horizontal and global
/// horizontal), W/m^2: twice the solar constant (1367 W/m^2, [`SOLAR_CONSTANT_W_M2`]). At the
/// ground the direct normal irradiance is at most the extraterrestrial one, 1367 x 1.034 = 1414
/// W/m^2 at perihelion (`perez_allweather::eccentricity`), and cloud enhancement lifts short
/// (one-minute) global and diffuse readings above the extraterrestrial value by some tens of
/// percent; twice the solar constant keeps every real record and refuses corruption (`1e308`,
/// `1e40`, an illuminance in an irradiance column) before it can overflow the sky's arithmetic
/// to `inf`. A file's own missing-value marker (EPW `9999`, TMY3 `-9900`) is read as missing, not
/// refused.
pub const MAX_PLAUSIBLE_IRRADIANCE_W_M2: f64 = 2.0 * SOLAR_CONSTANT_W_M2;

/// The largest illuminance a reader accepts (direct normal and diffuse horizontal), lx: twice
/// the luminous solar constant (133.8 klx, [`LUMINOUS_SOLAR_CONSTANT_LX`], the largest of the
/// published values), for the reasons of [`MAX_PLAUSIBLE_IRRADIANCE_W_M2`].
pub const MAX_PLAUSIBLE_ILLUMINANCE_LX: f64 = 2.0 * LUMINOUS_SOLAR_CONSTANT_LX;

/// Every problem found in a weather file (a partly bad file names every bad line, up to
/// [`MAX_PROBLEMS`]). Its message names the weather file (`696 problems in the weather file
/// x.wea:`), where [`crate::measured::ReadError`] speaks of the measured sky.
#[derive(Debug, Clone, PartialEq)]
pub struct ReadError {
    /// The problems, in the order found.
    pub problems: Vec<Problem>,
    /// The line at which reading stopped after [`MAX_PROBLEMS`] problems (more may follow it).
    pub stopped_at: Option<usize>,
}

impl ReadError {
    /// One problem.
    pub fn one(p: Problem) -> Self {
        Self {
            problems: vec![p],
            stopped_at: None,
        }
    }
}

impl fmt::Display for ReadError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let n = self.problems.len();
        if n == 1 && self.stopped_at.is_none() {
            return write!(f, "{}", self.problems[0]);
        }
        let source = self.problems.first().map_or("", |p| p.source.as_str());
        match self.stopped_at {
            Some(line) => write!(
                f,
                "{n} problems in the weather file {source} (reading stopped at line {line}, \
                 there may be more):"
            )?,
            None => write!(f, "{n} problems in the weather file {source}:")?,
        }
        for p in &self.problems {
            write!(f, "\n  {p}")?;
        }
        Ok(())
    }
}

impl std::error::Error for ReadError {}

/// Bounds on what [`read_from`] reads, beyond [`MAX_LINE_BYTES`] a line.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ReadLimits {
    /// The most lines read (header, records, blank lines alike); a further line is refused.
    pub max_lines: usize,
    /// Added to that refusal: why the bound is what it is and how to raise it.
    pub hint: String,
}

impl Default for ReadLimits {
    /// No bound on the lines.
    fn default() -> Self {
        Self {
            max_lines: usize::MAX,
            hint: String::new(),
        }
    }
}

/// Lines of a weather file, read one at a time within [`MAX_LINE_BYTES`] and
/// [`ReadLimits::max_lines`], checked to be UTF-8, without their line ends (`\n` or `\r\n`) and,
/// on line 1, without a byte-order mark.
pub(crate) struct Lines<R> {
    reader: R,
    source: String,
    limits: ReadLimits,
    /// The number of the last line read from `reader`.
    read: usize,
    /// Lines read ahead by [`Lines::peek`], with their numbers.
    ahead: std::collections::VecDeque<(usize, String)>,
    buf: Vec<u8>,
    current: String,
}

impl<R: BufRead> Lines<R> {
    pub(crate) fn new(source: &str, reader: R, limits: ReadLimits) -> Self {
        Self {
            reader,
            source: source.to_string(),
            limits,
            read: 0,
            ahead: Default::default(),
            buf: Vec::new(),
            current: String::new(),
        }
    }

    /// The source name.
    pub(crate) fn source(&self) -> &str {
        &self.source
    }

    /// The number of the last line read (0 before the first).
    pub(crate) fn last_line(&self) -> usize {
        self.read
    }

    fn fetch(&mut self) -> Result<Option<String>, Problem> {
        let line = self.read + 1;
        self.buf.clear();
        let n = (&mut self.reader)
            .take(MAX_LINE_BYTES as u64 + 1)
            .read_until(b'\n', &mut self.buf)
            .map_err(|e| Problem::at(&self.source, line, format!("cannot read: {e}")))?;
        if n == 0 {
            return Ok(None);
        }
        if self.read >= self.limits.max_lines {
            return Err(Problem::file(
                &self.source,
                format!(
                    "more than {} lines: {}",
                    self.limits.max_lines,
                    if self.limits.hint.is_empty() {
                        "the most this reader was allowed"
                    } else {
                        &self.limits.hint
                    }
                ),
            ));
        }
        if self.buf.last() == Some(&b'\n') {
            self.buf.pop();
            if self.buf.last() == Some(&b'\r') {
                self.buf.pop();
            }
        } else if self.buf.len() > MAX_LINE_BYTES {
            return Err(Problem::at(
                &self.source,
                line,
                format!(
                    "the line is longer than {MAX_LINE_BYTES} bytes, the most a weather file's \
                     line may hold: not a weather file (a binary file, or an endless stream such \
                     as /dev/zero?)"
                ),
            ));
        }
        self.read = line;
        let mut bytes = self.buf.as_slice();
        if line == 1 {
            bytes = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes);
        }
        match std::str::from_utf8(bytes) {
            Ok(t) => Ok(Some(t.to_string())),
            Err(e) => Err(Problem::at(
                &self.source,
                line,
                format!(
                    "not UTF-8 text (byte {} of the line): not a weather file (a binary file?)",
                    e.valid_up_to() + 1
                ),
            )),
        }
    }

    /// The `k`-th line ahead (0 = the next), without taking it; `None` past the end.
    pub(crate) fn peek(&mut self, k: usize) -> Result<Option<&str>, Problem> {
        while self.ahead.len() <= k {
            match self.fetch()? {
                Some(t) => self.ahead.push_back((self.read, t)),
                None => return Ok(None),
            }
        }
        Ok(Some(self.ahead[k].1.as_str()))
    }

    /// The next line and its 1-based number; `None` at the end of the input.
    pub(crate) fn next_line(&mut self) -> Result<Option<(usize, &str)>, Problem> {
        let (line, text) = match self.ahead.pop_front() {
            Some(x) => x,
            None => match self.fetch()? {
                Some(t) => (self.read, t),
                None => return Ok(None),
            },
        };
        self.current = text;
        Ok(Some((line, self.current.as_str())))
    }
}

/// Problems as a reader collects them, up to [`MAX_PROBLEMS`].
pub(crate) struct Problems {
    source: String,
    list: Vec<Problem>,
    stopped_at: Option<usize>,
}

impl Problems {
    pub(crate) fn new(source: &str) -> Self {
        Self {
            source: source.to_string(),
            list: Vec::new(),
            stopped_at: None,
        }
    }

    /// Adds a problem on `line`; `false` when reading should stop (the list is full).
    pub(crate) fn push(&mut self, line: usize, message: String) -> bool {
        if self.list.len() >= MAX_PROBLEMS {
            self.stopped_at = Some(line);
            return false;
        }
        self.list.push(Problem::at(&self.source, line, message));
        true
    }

    /// `Err` with every problem collected, if any.
    pub(crate) fn finish(self) -> Result<(), ReadError> {
        if self.list.is_empty() {
            Ok(())
        } else {
            Err(ReadError {
                problems: self.list,
                stopped_at: self.stopped_at,
            })
        }
    }
}

/// Checks that the records of a file come in time order, each time step once.
///
/// The time of a record is its month, day and instant (the file's year aside: TMY files join
/// typical months of different years). Each record must come after the one before it, except
/// from December 31 to January 1, where a file of several years starts its next year (then the
/// year, where the file gives one, must change). Where a file gives years, the year may change
/// only where the month does (a typical month comes from one year, a calendar year's months
/// share it), so a year that changes within a month is refused as a mixed-up file.
#[derive(Default)]
pub(crate) struct TimeOrder {
    /// The record before: `(month, day, hour, year, line, label)`.
    last: Option<(u32, u32, f64, Option<i32>, usize, String)>,
}

impl TimeOrder {
    /// Checks `r` against the record before it; `label` is its time as the file writes it, for
    /// messages (`hour 6 21 12.5`).
    pub(crate) fn check(&mut self, r: &WeatherRecord, label: String) -> Result<(), String> {
        let prev = self
            .last
            .replace((r.month, r.day, r.hour, r.year, r.line, label.clone()));
        let Some((pm, pd, ph, py, pline, plabel)) = prev else {
            return Ok(());
        };
        let order = (r.month, r.day).cmp(&(pm, pd)).then(r.hour.total_cmp(&ph));
        let years_differ = matches!((r.year, py), (Some(a), Some(b)) if a != b);
        match order {
            std::cmp::Ordering::Greater => {
                if r.month == pm && years_differ {
                    return Err(format!(
                        "{label}: year {} differs from year {} of line {pline} in the same \
                         month: the year may change only where the month does",
                        r.year.unwrap_or_default(),
                        py.unwrap_or_default()
                    ));
                }
                Ok(())
            }
            std::cmp::Ordering::Equal => Err(format!(
                "{label} repeats line {pline}: each time step must come once"
            )),
            std::cmp::Ordering::Less => {
                let new_year = (pm, pd) == (12, 31)
                    && (r.month, r.day) == (1, 1)
                    && (r.year.is_none() || py.is_none() || years_differ);
                if new_year {
                    Ok(())
                } else {
                    Err(format!(
                        "{label} precedes line {pline} ({plabel}): the records must be in time \
                         order"
                    ))
                }
            }
        }
    }
}

/// A number for a message: plain, or in exponent form when plain would be long (`1e308`, not
/// 309 digits).
pub(crate) fn show(v: f64) -> String {
    if v != 0.0 && v.is_finite() && !(1e-4..1e7).contains(&v.abs()) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

/// A field's text for a message, cut to 40 characters.
pub(crate) fn shown_text(t: &str) -> String {
    if t.chars().count() > 40 {
        format!("{}...", t.chars().take(40).collect::<String>())
    } else {
        t.to_string()
    }
}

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
                    format!(
                        "{name} = {} is not valid: expected {lo}..={hi} {unit}",
                        show(v)
                    ),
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
/// The text is read as [`read_from`] reads a file: a line longer than [`MAX_LINE_BYTES`] is
/// refused.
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
    read_from(source, text.as_bytes(), ReadLimits::default())
}

/// Reads a weather file of any of the three formats (see [`read`]) from `reader`, line by line:
/// memory stays in proportion to the records, never to a line, and an input that is no weather
/// file (`/dev/zero`, `/dev/urandom`, a binary file) is refused at its first line. Refused, each
/// with the file and the line: a line longer than [`MAX_LINE_BYTES`], a line that is not UTF-8,
/// more lines than `limits.max_lines`, and whatever the format's reader refuses (its module
/// docs). Reading stops after [`MAX_PROBLEMS`] problems.
pub fn read_from(
    source: &str,
    reader: impl BufRead,
    limits: ReadLimits,
) -> Result<Weather, ReadError> {
    let mut lines = Lines::new(source, reader, limits);
    let first = lines
        .peek(0)
        .map_err(ReadError::one)?
        .unwrap_or("")
        .to_string();
    if first.to_ascii_uppercase().starts_with("LOCATION,") {
        return epw::read_lines(&mut lines);
    }
    if first.to_ascii_lowercase().starts_with("place") {
        return wea::read_lines(&mut lines);
    }
    if lines
        .peek(1)
        .map_err(ReadError::one)?
        .is_some_and(|l| l.trim_start().to_ascii_lowercase().starts_with("date"))
    {
        return tmy3::read_lines(&mut lines);
    }
    Err(ReadError::one(Problem::at(
        source,
        1,
        "not a weather file skylum knows: expected an EPW file (first line 'LOCATION,...'), \
         a Radiance .wea file (first line 'place ...') or a TMY3 CSV file (a site line, then \
         a header line starting with 'Date')",
    )))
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

/// Checks February 29 against the year, where the file gives one (Gregorian calendar: every
/// fourth year, except centuries not divisible by 400).
pub(crate) fn check_leap_day(year: Option<i32>, month: u32, day: u32) -> Result<(), String> {
    match year {
        Some(y) if (month, day) == (2, 29) && !(y % 4 == 0 && (y % 100 != 0 || y % 400 == 0)) => {
            Err(format!(
                "date 2/29/{y} is not valid: {y} is not a leap year (February has 28 days)"
            ))
        }
        _ => Ok(()),
    }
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
        Ok(v) if !v.is_finite() => Err(format!(
            "{name} = '{}' is not a finite number",
            shown_text(t)
        )),
        Ok(v) if missing(v) => Ok(None),
        Ok(v) => Ok(Some(v)),
        Err(_) => Err(format!("{name} = '{}' is not a number", shown_text(t))),
    }
}

/// Refuses an irradiance outside `0..=`[`MAX_PLAUSIBLE_IRRADIANCE_W_M2`] (W/m^2).
pub(crate) fn irradiance(v: Option<f64>, name: &str) -> Result<Option<f64>, String> {
    bounded(
        v,
        name,
        MAX_PLAUSIBLE_IRRADIANCE_W_M2,
        "W/m^2",
        "the solar constant",
    )
}

/// Refuses an illuminance outside `0..=`[`MAX_PLAUSIBLE_ILLUMINANCE_LX`] (lx).
pub(crate) fn illuminance(v: Option<f64>, name: &str) -> Result<Option<f64>, String> {
    bounded(
        v,
        name,
        MAX_PLAUSIBLE_ILLUMINANCE_LX,
        "lx",
        "the luminous solar constant",
    )
}

fn bounded(
    v: Option<f64>,
    name: &str,
    max: f64,
    unit: &str,
    what: &str,
) -> Result<Option<f64>, String> {
    match v {
        Some(x) if x < 0.0 => Err(format!(
            "{name} = {} is not valid: expected 0..={max} {unit}",
            show(x)
        )),
        Some(x) if x > max => Err(format!(
            "{name} = {} {unit} is not plausible: expected 0..={max} {unit} (twice {what})",
            show(x)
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

    const WEA: &str = "place Golden_USA\nlatitude 39.74\nlongitude 105.18\ntime_zone 105\n\
                       site_elevation 1829.0\nweather_data_file_units 1\n";

    /// Endless copies of one line.
    struct Cycle(&'static [u8], usize);
    impl Read for Cycle {
        fn read(&mut self, out: &mut [u8]) -> std::io::Result<usize> {
            let mut n = 0;
            while n < out.len() {
                out[n] = self.0[self.1 % self.0.len()];
                self.1 += 1;
                n += 1;
            }
            Ok(n)
        }
    }

    #[test]
    fn an_endless_line_is_refused_at_line_one() {
        // /dev/zero: no line end ever; the reader stops after MAX_LINE_BYTES + 1 bytes.
        let zeros = std::io::BufReader::new(std::io::repeat(0));
        let e = read_from("/dev/zero", zeros, ReadLimits::default()).unwrap_err();
        assert!(
            e.to_string()
                .starts_with("/dev/zero:1: the line is longer than 65536 bytes"),
            "{e}"
        );
        // The same in the middle of a file, and in text handed over whole.
        let t = format!(
            "{WEA}1 1 12.5 100 100\n{}\n",
            "9".repeat(MAX_LINE_BYTES + 1)
        );
        let e = read("g.wea", &t).unwrap_err();
        assert!(
            e.to_string().starts_with("g.wea:8: the line is longer"),
            "{e}"
        );
        // A line of exactly the limit is a line (here a bad row, not a refusal of the file).
        let t = format!("{WEA}1 1 12.5 100 {}\n", "9".repeat(MAX_LINE_BYTES - 13));
        let e = read("g.wea", &t).unwrap_err();
        assert!(e.to_string().contains("g.wea:7: diffuse"), "{e}");
    }

    #[test]
    fn bytes_that_are_not_utf8_are_refused_with_the_line() {
        let mut t = WEA.as_bytes().to_vec();
        t.extend_from_slice(b"1 1 12.5 \xff\xfe 100\n");
        let e = read_from("g.wea", t.as_slice(), ReadLimits::default()).unwrap_err();
        assert!(e.to_string().starts_with("g.wea:7: not UTF-8"), "{e}");
        let e = read_from("r.bin", &b"\x80\x81LOCATION"[..], ReadLimits::default()).unwrap_err();
        assert!(e.to_string().starts_with("r.bin:1: not UTF-8"), "{e}");
    }

    #[test]
    fn lines_past_the_bound_are_refused_with_the_hint() {
        let t = format!("{WEA}1 1 11.5 100 100\n1 1 12.5 100 100\n1 1 13.5 100 100\n");
        let limits = |n| ReadLimits {
            max_lines: n,
            hint: "raise it".into(),
        };
        assert_eq!(
            read_from("g.wea", t.as_bytes(), limits(9))
                .unwrap()
                .records
                .len(),
            3
        );
        let e = read_from("g.wea", t.as_bytes(), limits(8)).unwrap_err();
        assert_eq!(e.to_string(), "g.wea: more than 8 lines: raise it");
        // An endless stream of blank lines ends at the bound too.
        let endless = std::io::BufReader::new(WEA.as_bytes().chain(Cycle(b"\n", 0)));
        let e = read_from("yes.wea", endless, limits(100_000)).unwrap_err();
        assert!(e.to_string().contains("more than 100000 lines"), "{e}");
    }

    #[test]
    fn an_endless_stream_of_bad_rows_stops_at_max_problems() {
        let endless = std::io::BufReader::new(WEA.as_bytes().chain(Cycle(b"1 1 x 0 0\n", 0)));
        let e = read_from("bad.wea", endless, ReadLimits::default()).unwrap_err();
        assert_eq!(e.problems.len(), MAX_PROBLEMS);
        assert_eq!(e.stopped_at, Some(6 + MAX_PROBLEMS + 1));
        assert!(
            e.to_string().starts_with(
                "1000 problems in the weather file bad.wea (reading stopped at line 1007"
            ),
            "{}",
            &e.to_string()[..200]
        );
    }

    #[test]
    fn many_problems_name_the_weather_file_not_a_measured_sky() {
        let t = format!("{WEA}1 1 x 1 1\n1 1 y 1 1\n");
        let e = read("g.wea", &t).unwrap_err().to_string();
        assert!(
            e.starts_with("2 problems in the weather file g.wea:\n  g.wea:7: hour"),
            "{e}"
        );
        assert!(!e.contains("measured sky"), "{e}");
    }

    #[test]
    fn implausible_irradiance_is_refused_with_file_line_and_range() {
        let e = read("g.wea", &format!("{WEA}1 1 9.5 1e308 80\n")).unwrap_err();
        assert_eq!(
            e.to_string(),
            "g.wea:7: direct = 1e308 W/m^2 is not plausible: expected 0..=2734 W/m^2 (twice \
             the solar constant)"
        );
        let e = read("g.wea", &format!("{WEA}1 1 9.5 100 2735\n")).unwrap_err();
        assert!(e
            .to_string()
            .starts_with("g.wea:7: diffuse = 2735 W/m^2 is not plausible"));
        assert!(read("g.wea", &format!("{WEA}1 1 9.5 1414 2734\n")).is_ok());
        let lx = WEA.replace("units 1", "units 3");
        let e = read("g.wea", &format!("{lx}1 1 9.5 1e40 100\n")).unwrap_err();
        assert!(
            e.to_string()
                .contains("g.wea:7: direct = 1e40 lx is not plausible: expected 0..=267600 lx"),
            "{e}"
        );
    }

    #[test]
    fn hours_must_come_in_order_once() {
        let rows = |r: &str| read("g.wea", &format!("{WEA}{r}"));
        let e = rows("1 1 11.5 1 1\n1 1 11.5 1 1\n").unwrap_err();
        assert_eq!(
            e.to_string(),
            "g.wea:8: hour 1 1 11.5 repeats line 7: each time step must come once"
        );
        let e = rows("1 2 11.5 1 1\n1 1 12.5 1 1\n").unwrap_err();
        assert_eq!(
            e.to_string(),
            "g.wea:8: hour 1 1 12.5 precedes line 7 (hour 1 2 11.5): the records must be in time \
             order"
        );
        // Two years in one file: from December 31 back to January 1, and only there.
        assert_eq!(
            rows("12 31 23.5 1 1\n1 1 0.5 1 1\n").unwrap().records.len(),
            2
        );
        assert!(rows("12 30 23.5 1 1\n1 1 0.5 1 1\n").is_err());
    }

    #[test]
    fn site_values_are_shown_short() {
        let e = read(
            "g.wea",
            &WEA.replace("site_elevation 1829.0", "site_elevation 1e308"),
        )
        .unwrap_err();
        assert!(
            e.to_string().contains("elevation = 1e308 is not valid"),
            "{e}"
        );
    }

    #[test]
    fn leap_days() {
        assert!(check_leap_day(Some(2001), 2, 29).is_err());
        assert!(check_leap_day(Some(1900), 2, 29).is_err());
        assert!(check_leap_day(Some(2000), 2, 29).is_ok());
        assert!(check_leap_day(Some(2004), 2, 29).is_ok());
        assert!(check_leap_day(None, 2, 29).is_ok());
        assert!(check_leap_day(Some(2001), 2, 28).is_ok());
    }
}
