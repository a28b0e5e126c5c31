//! EnergyPlus weather files (EPW).
//!
//! Layout (EnergyPlus *Auxiliary Programs*, "EnergyPlus Weather File (EPW) Data Dictionary"):
//! eight header lines (`LOCATION`, `DESIGN CONDITIONS`, `TYPICAL/EXTREME PERIODS`,
//! `GROUND TEMPERATURES`, `HOLIDAYS/DAYLIGHT SAVINGS`, `COMMENTS 1`, `COMMENTS 2`,
//! `DATA PERIODS`), then one comma-separated record per time step. skylum reads
//!
//! - `LOCATION,city,state,country,source,WMO,latitude,longitude,time zone,elevation`
//!   (latitude north, longitude **east** positive, time zone hours from UTC);
//! - `DATA PERIODS,n,records per hour,...` (the records per hour decide the hour convention);
//! - of each record the fields 1-5 (year, month, day, hour 1..=24, minute), 8 (dew point, deg C;
//!   99.9 = missing), 14-16 (global horizontal, direct normal, diffuse horizontal irradiance,
//!   W/m^2; 9999 = missing) and 17-19 (global, direct normal, diffuse horizontal illuminance, lx;
//!   999999 = missing), numbered from 1 as in the data dictionary.
//!
//! The sun's instant: the mid-hour `hour - 0.5` for hourly files, `hour - 1 + minute / 60`
//! otherwise (Radiance `loadEPW.c`, see [`super`]).
//!
//! Refused, each with the file and the line: a header line out of place; a record of fewer than
//! 19 fields; a date that is not in the calendar (February 29 of a year that is not a leap year
//! included); an hour outside 1..=24 or a minute outside 0..=60; a number that is not one; a
//! negative irradiance or illuminance, or one above the plausible bound
//! ([`super::MAX_PLAUSIBLE_IRRADIANCE_W_M2`], [`super::MAX_PLAUSIBLE_ILLUMINANCE_LX`]); records
//! out of time order or repeated, and a year that changes within a month
//! (`TimeOrder` in the weather module). The missing-value markers are read as missing as EnergyPlus reads
//! them: an irradiance `>= 9999`, an illuminance `>= 999900`, a dew point `>= 99.9`.

use super::{
    check_date, check_leap_day, field_value, illuminance, irradiance, Lines, Problem, Problems,
    ReadError, TimeOrder, Weather, WeatherFormat, WeatherRecord, WeatherSite,
};
use std::io::BufRead;

const HEADERS: [&str; 8] = [
    "LOCATION",
    "DESIGN CONDITIONS",
    "TYPICAL/EXTREME PERIODS",
    "GROUND TEMPERATURES",
    "HOLIDAYS/DAYLIGHT SAVINGS",
    "COMMENTS 1",
    "COMMENTS 2",
    "DATA PERIODS",
];

/// Reads an EPW file from its text; `source` names it in messages.
///
/// ```
/// let mut epw = String::from("LOCATION,Golden,CO,USA,TMY3,724666,39.74,-105.18,-7.0,1829.0\n");
/// for h in ["DESIGN CONDITIONS,0", "TYPICAL/EXTREME PERIODS,0", "GROUND TEMPERATURES,0",
///           "HOLIDAYS/DAYLIGHT SAVINGS,No,0,0,0", "COMMENTS 1,x", "COMMENTS 2,y",
///           "DATA PERIODS,1,1,Data,Sunday, 1/ 1,12/31"] {
///     epw.push_str(h);
///     epw.push('\n');
/// }
/// epw.push_str("1999,6,21,13,0,?,25.0,8.5,40,83000,1300,1360,400,950,820,140,\
///               100000,85000,16000,5000,180,2.0,0,0,16.0,77777,9,999999999,0,0.1,0,88,0,0,0\n");
/// let w = skylum::weather::epw::read("golden.epw", &epw).unwrap();
/// assert_eq!(w.site.longitude_deg, -105.18);
/// let r = &w.records[0];
/// assert_eq!((r.hour, r.dni_w_m2, r.dhi_w_m2, r.dew_point_c), (12.5, Some(820.0), Some(140.0), Some(8.5)));
/// assert_eq!(r.dhv_lx, Some(16000.0));
/// ```
pub fn read(source: &str, text: &str) -> Result<Weather, ReadError> {
    read_lines(&mut Lines::new(source, text.as_bytes(), Default::default()))
}

/// Reads an EPW file line by line (see [`super::read_from`]).
pub(crate) fn read_lines<R: BufRead>(lines: &mut Lines<R>) -> Result<Weather, ReadError> {
    let source = lines.source().to_string();
    let source = source.as_str();
    let one = |line: usize, m: String| ReadError::one(Problem::at(source, line, m));
    let mut head: Vec<String> = Vec::with_capacity(8);
    for (k, want) in HEADERS.iter().enumerate() {
        let got = lines
            .next_line()
            .map_err(ReadError::one)?
            .map_or(String::new(), |(_, t)| t.to_string());
        if !got.to_ascii_uppercase().starts_with(&format!("{want},")) {
            return Err(one(
                k + 1,
                format!(
                    "EPW header line {} should start with '{want},' (found '{}')",
                    k + 1,
                    truncate(&got)
                ),
            ));
        }
        head.push(got);
    }
    let loc: Vec<&str> = head[0].split(',').collect();
    if loc.len() < 10 {
        return Err(one(
            1,
            format!(
                "LOCATION has {} fields: expected 10 (LOCATION,city,state,country,source,WMO,\
                 latitude,longitude,time zone,elevation)",
                loc.len()
            ),
        ));
    }
    let num = |i: usize, name: &str| -> Result<f64, ReadError> {
        field_value(loc[i], name, |_| false)
            .and_then(|v| v.ok_or_else(|| format!("{name} is empty")))
            .map_err(|m| one(1, m))
    };
    let site = WeatherSite {
        name: [loc[1], loc[2], loc[3]]
            .iter()
            .map(|s| s.trim())
            .filter(|s| !s.is_empty() && *s != "-")
            .collect::<Vec<_>>()
            .join(", "),
        latitude_deg: num(6, "latitude")?,
        longitude_deg: num(7, "longitude")?,
        time_zone_h: num(8, "time zone")?,
        elevation_m: num(9, "elevation")?,
    };
    site.check(source, 1).map_err(ReadError::one)?;
    let periods: Vec<&str> = head[7].split(',').collect();
    let per_hour = periods
        .get(2)
        .and_then(|s| s.trim().parse::<u32>().ok())
        .filter(|n| (1..=60).contains(n))
        .ok_or_else(|| {
            one(
                8,
                format!(
                    "DATA PERIODS: records per hour = '{}' is not valid: expected 1..=60",
                    truncate(periods.get(2).map_or("", |s| s.trim()))
                ),
            )
        })?;
    let mut records = Vec::new();
    let mut problems = Problems::new(source);
    let mut order = TimeOrder::default();
    while let Some((line, raw)) = lines.next_line().map_err(ReadError::one)? {
        if raw.trim().is_empty() {
            continue;
        }
        let result =
            record(raw, line, per_hour).and_then(|(r, label)| order.check(&r, label).map(|()| r));
        match result {
            Ok(r) => records.push(r),
            Err(m) => {
                if !problems.push(line, m) {
                    break;
                }
            }
        }
    }
    problems.finish()?;
    if records.is_empty() {
        return Err(one(
            lines.last_line().max(8),
            "no data records after the header".into(),
        ));
    }
    Ok(Weather {
        source: source.to_string(),
        format: WeatherFormat::Epw,
        site,
        records,
    })
}

fn truncate(s: &str) -> String {
    s.chars().take(40).collect()
}

/// One record and its time as the file writes it (`hour 13 of 6/21`, with the minute in a file
/// of several records an hour).
fn record(raw: &str, line: usize, per_hour: u32) -> Result<(WeatherRecord, String), String> {
    let f: Vec<&str> = raw.split(',').collect();
    if f.len() < 19 {
        return Err(format!(
            "{} fields: an EPW record has 35 (at least 19 are read: date, time, dew point, \
             irradiances and illuminances)",
            f.len()
        ));
    }
    let int = |i: usize, name: &str| -> Result<i64, String> {
        f[i].trim()
            .parse::<i64>()
            .map_err(|_| format!("{name} = '{}' is not an integer", truncate(f[i].trim())))
    };
    let year = int(0, "year")?;
    let month = int(1, "month")?;
    let day = int(2, "day")?;
    let hour = int(3, "hour")?;
    let minute = int(4, "minute")?;
    if !(1..=12).contains(&month) || !(1..=31).contains(&day) {
        return Err(format!("date {month}/{day} is not valid"));
    }
    check_date(month as u32, day as u32)?;
    let year = i32::try_from(year).map_err(|_| {
        format!(
            "year = {year} is not valid: expected {}..={}",
            i32::MIN,
            i32::MAX
        )
    })?;
    check_leap_day(Some(year), month as u32, day as u32)?;
    if !(1..=24).contains(&hour) {
        return Err(format!(
            "hour = {hour} is not valid: expected 1..=24 (hour 1 ends at 01:00)"
        ));
    }
    if !(0..=60).contains(&minute) {
        return Err(format!("minute = {minute} is not valid: expected 0..=60"));
    }
    let t = if per_hour == 1 {
        hour as f64 - 0.5
    } else {
        hour as f64 - 1.0 + minute as f64 / 60.0
    };
    let mut r = WeatherRecord::empty(line, Some(year), month as u32, day as u32, t);
    let label = if per_hour == 1 {
        format!("hour {hour} of {month}/{day}")
    } else {
        format!("hour {hour} minute {minute} of {month}/{day}")
    };
    // Fields numbered from 1 as in the data dictionary; index = number - 1.
    let w = |i: usize, name: &str| field_value(f[i], name, |v| v >= 9999.0);
    let lx = |i: usize, name: &str| field_value(f[i], name, |v| v >= 999_900.0);
    r.dew_point_c = field_value(f[7], "dew point (field 8)", |v| v >= 99.9)?;
    r.ghi_w_m2 = irradiance(
        w(13, "global horizontal irradiance (field 14)")?,
        "global horizontal irradiance (field 14)",
    )?;
    r.dni_w_m2 = irradiance(
        w(14, "direct normal irradiance (field 15)")?,
        "direct normal irradiance (field 15)",
    )?;
    r.dhi_w_m2 = irradiance(
        w(15, "diffuse horizontal irradiance (field 16)")?,
        "diffuse horizontal irradiance (field 16)",
    )?;
    r.dnv_lx = illuminance(
        lx(17, "direct normal illuminance (field 18)")?,
        "direct normal illuminance (field 18)",
    )?;
    r.dhv_lx = illuminance(
        lx(18, "diffuse horizontal illuminance (field 19)")?,
        "diffuse horizontal illuminance (field 19)",
    )?;
    Ok((r, label))
}

#[cfg(test)]
mod tests {
    use super::*;

    pub(crate) fn header(lat: f64, lon: f64, tz: f64, per_hour: u32) -> String {
        format!(
            "LOCATION,Test,ST,XYZ,gen,000000,{lat},{lon},{tz},100.0\nDESIGN CONDITIONS,0\n\
             TYPICAL/EXTREME PERIODS,0\nGROUND TEMPERATURES,0\nHOLIDAYS/DAYLIGHT SAVINGS,No,0,0,0\n\
             COMMENTS 1,generated\nCOMMENTS 2,generated\n\
             DATA PERIODS,1,{per_hour},Data,Sunday, 1/ 1,12/31\n"
        )
    }

    fn rec(mo: u32, d: u32, h: u32, min: u32, dew: &str, dni: &str, dhi: &str) -> String {
        rec_y(2001, mo, d, h, min, dew, dni, dhi)
    }

    #[allow(clippy::too_many_arguments)]
    fn rec_y(y: i32, mo: u32, d: u32, h: u32, min: u32, dew: &str, dni: &str, dhi: &str) -> String {
        format!(
            "{y},{mo},{d},{h},{min},?9?9?9?9E0?9?9?9?9?9?9?9?9?9?9?9?9?9*9*9?9?9?9,20.0,{dew},50,\
             100000,1000,1300,300,500,{dni},{dhi},999999,999999,999999,9999,180,2.0,5,5,20.0,77777,\
             9,999999999,0,0.1,0,88,0,0,0\n"
        )
    }

    #[test]
    fn hourly_mid_hour_and_missing_markers() {
        let mut t = header(52.0, 13.4, 1.0, 1);
        t += &rec(1, 1, 1, 60, "99.9", "9999", "0");
        t += &rec(1, 1, 24, 60, "-3.5", "0", "9999");
        let w = read("b.epw", &t).unwrap();
        assert_eq!(w.site.time_zone_h, 1.0);
        assert_eq!(w.site.longitude_deg, 13.4);
        let (a, b) = (&w.records[0], &w.records[1]);
        assert_eq!(
            (a.hour, a.dew_point_c, a.dni_w_m2, a.dhi_w_m2),
            (0.5, None, None, Some(0.0))
        );
        assert_eq!(
            (b.hour, b.dew_point_c, b.dhi_w_m2),
            (23.5, Some(-3.5), None)
        );
        assert_eq!(a.dnv_lx, None);
        assert_eq!(a.line, 9);
    }

    #[test]
    fn subhourly_takes_the_minute() {
        let mut t = header(52.0, 13.4, 1.0, 4);
        t += &rec(3, 2, 13, 15, "1", "10", "10");
        let w = read("b.epw", &t).unwrap();
        assert_eq!(w.records[0].hour, 12.25);
    }

    #[test]
    fn bad_rows_name_file_and_line() {
        let mut t = header(52.0, 13.4, 1.0, 1);
        t += &rec(1, 1, 1, 60, "1", "10", "10");
        t += &rec(2, 30, 1, 60, "1", "10", "10");
        t += &rec(1, 1, 25, 60, "1", "10", "10");
        t += &rec(1, 1, 3, 60, "1", "-5", "10");
        t += &rec(1, 1, 4, 60, "1", "x", "10");
        let e = read("b.epw", &t).unwrap_err();
        let lines: Vec<_> = e.problems.iter().map(|p| p.line.unwrap()).collect();
        assert_eq!(lines, vec![10, 11, 12, 13], "{e}");
        assert!(e.to_string().contains("b.epw:11: hour = 25"), "{e}");
        let bad_site = header(95.0, 13.4, 1.0, 1) + &rec(1, 1, 1, 60, "1", "1", "1");
        let e = read("s.epw", &bad_site).unwrap_err();
        assert!(e.to_string().starts_with("s.epw:1: latitude = 95"), "{e}");
        let e = read("h.epw", "LOCATION,a,b,c,d,e,1,2,3,4\nnope\n").unwrap_err();
        assert!(e.to_string().starts_with("h.epw:2:"), "{e}");
    }

    fn problems(t: &str) -> String {
        read("b.epw", t).unwrap_err().to_string()
    }

    #[test]
    fn records_out_of_order_or_repeated_are_refused_with_the_line() {
        let h = header(52.0, 13.4, 1.0, 1);
        let a = rec(1, 1, 1, 60, "1", "0", "0");
        let b = rec(1, 1, 2, 60, "1", "0", "0");
        assert_eq!(
            problems(&format!("{h}{a}{b}{b}")),
            "b.epw:11: hour 2 of 1/1 repeats line 10: each time step must come once"
        );
        assert_eq!(
            problems(&format!("{h}{b}{a}")),
            "b.epw:10: hour 1 of 1/1 precedes line 9 (hour 2 of 1/1): the records must be in \
             time order"
        );
        // Several records an hour: the minute counts.
        let h4 = header(52.0, 13.4, 1.0, 4);
        let q = |m| rec(1, 1, 1, m, "1", "0", "0");
        assert!(read("b.epw", &format!("{h4}{}{}", q(15), q(30))).is_ok());
        assert!(problems(&format!("{h4}{}{}", q(30), q(15)))
            .contains("b.epw:10: hour 1 minute 15 of 1/1 precedes"));
    }

    #[test]
    fn years_change_only_between_months_and_feb_29_needs_a_leap_year() {
        let h = header(52.0, 13.4, 1.0, 1);
        // A typical year: each month from its own year (as TMY-derived EPW files are).
        let tmy = format!(
            "{h}{}{}",
            rec_y(1999, 1, 31, 24, 60, "1", "0", "0"),
            rec_y(2005, 2, 1, 1, 60, "1", "0", "0")
        );
        assert!(read("b.epw", &tmy).is_ok());
        // A file of two calendar years.
        let two = format!(
            "{h}{}{}",
            rec_y(2001, 12, 31, 24, 60, "1", "0", "0"),
            rec_y(2002, 1, 1, 1, 60, "1", "0", "0")
        );
        assert_eq!(read("b.epw", &two).unwrap().records.len(), 2);
        let mixed = format!(
            "{h}{}{}",
            rec_y(2001, 1, 1, 1, 60, "1", "0", "0"),
            rec_y(1997, 1, 1, 2, 60, "1", "0", "0")
        );
        assert_eq!(
            problems(&mixed),
            "b.epw:10: hour 2 of 1/1: year 1997 differs from year 2001 of line 9 in the same \
             month: the year may change only where the month does"
        );
        let leap = |y| format!("{h}{}", rec_y(y, 2, 29, 12, 60, "1", "0", "0"));
        assert_eq!(
            problems(&leap(2001)),
            "b.epw:9: date 2/29/2001 is not valid: 2001 is not a leap year (February has 28 days)"
        );
        assert!(read("b.epw", &leap(2004)).is_ok());
    }

    #[test]
    fn implausible_irradiance_is_refused_and_the_marker_is_missing() {
        let h = header(52.0, 13.4, 1.0, 1);
        let e = problems(&format!("{h}{}", rec(6, 1, 12, 60, "1", "5000", "100")));
        assert_eq!(
            e,
            "b.epw:9: direct normal irradiance (field 15) = 5000 W/m^2 is not plausible: \
             expected 0..=2734 W/m^2 (twice the solar constant)"
        );
        // 9999 and above: EnergyPlus's missing marker.
        let w = read(
            "b.epw",
            &format!("{h}{}", rec(6, 1, 12, 60, "1", "1e40", "9999")),
        )
        .unwrap();
        assert_eq!((w.records[0].dni_w_m2, w.records[0].dhi_w_m2), (None, None));
    }
}
