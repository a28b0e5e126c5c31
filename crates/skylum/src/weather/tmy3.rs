//! NREL TMY3 CSV files.
//!
//! Layout (S. Wilcox & W. Marion, *Users Manual for TMY3 Data Sets*, NREL/TP-581-43156, 2008,
//! section 3): line 1 holds the site, `USAF,name,state,time zone,latitude,longitude,elevation`
//! (time zone in hours from UTC, longitude **east** positive, so negative in the USA); line 2
//! the column names; then one line per hour. skylum reads the columns by name: `Date
//! (MM/DD/YYYY)`, `Time (HH:MM)` (local standard time, the *end* of the hour), `GHI (W/m^2)`,
//! `DNI (W/m^2)`, `DHI (W/m^2)`, `GH illum (lx)`, `DN illum (lx)`, `DH illum (lx)` and
//! `Dew-point (C)`; a value of -9900 or below is missing. The sun's instant is the mid-hour,
//! `HH - 0.5`.
//!
//! Refused, each with the file and the line: on line 2, a header without `Date (MM/DD/YYYY)`,
//! `Time (HH:MM)`, `DNI (W/m^2)` or `DHI (W/m^2)` (the names as the manual spells them, case
//! aside: `missing column DNI`), and a column read by skylum named twice; a data row whose field
//! count differs from the header's (a cut row is not a missing hour); a date not in the calendar
//! (February 29 of a year that is not a leap year included); a time that is not on the hour in
//! `01:00..24:00` (the manual's hours end on the hour); a number that is not one; a negative
//! irradiance or illuminance, or one above the plausible bound
//! ([`super::MAX_PLAUSIBLE_IRRADIANCE_W_M2`], [`super::MAX_PLAUSIBLE_ILLUMINANCE_LX`]); rows out
//! of time order or repeated, and a year that changes within a month (`TimeOrder` in the weather module).

use super::{
    check_date, check_leap_day, field_value, illuminance, irradiance, shown_text, Lines, Problem,
    Problems, ReadError, TimeOrder, Weather, WeatherFormat, WeatherRecord, WeatherSite,
};
use std::io::BufRead;

/// The columns skylum reads, as the TMY3 manual names them (compared without case), with the
/// short name messages use and whether a file must have it.
const COLUMNS: [(&str, &str, bool); 8] = [
    ("date (mm/dd/yyyy)", "Date", true),
    ("time (hh:mm)", "Time", true),
    ("ghi (w/m^2)", "GHI", false),
    ("dni (w/m^2)", "DNI", true),
    ("dhi (w/m^2)", "DHI", true),
    ("dn illum (lx)", "DN illum", false),
    ("dh illum (lx)", "DH illum", false),
    ("dew-point (c)", "Dew-point", false),
];

fn split(line: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut cur = String::new();
    let mut quoted = false;
    for ch in line.chars() {
        match ch {
            '"' => quoted = !quoted,
            ',' if !quoted => out.push(std::mem::take(&mut cur)),
            c => cur.push(c),
        }
    }
    out.push(cur);
    out
}

/// Reads a TMY3 CSV file from its text; `source` names it in messages.
///
/// ```
/// let t = "690150,\"TWENTYNINE PALMS\",CA,-8.0,34.300,-116.167,626\n\
///          Date (MM/DD/YYYY),Time (HH:MM),GHI (W/m^2),DNI (W/m^2),DHI (W/m^2),Dew-point (C)\n\
///          06/21/1988,13:00,980,870,110,4.0\n";
/// let w = skylum::weather::tmy3::read("tp.csv", t).unwrap();
/// assert_eq!((w.site.time_zone_h, w.site.longitude_deg), (-8.0, -116.167));
/// assert_eq!((w.records[0].hour, w.records[0].dni_w_m2), (12.5, Some(870.0)));
/// ```
pub fn read(source: &str, text: &str) -> Result<Weather, ReadError> {
    read_lines(&mut Lines::new(source, text.as_bytes(), Default::default()))
}

/// Reads a TMY3 file line by line (see [`super::read_from`]).
pub(crate) fn read_lines<R: BufRead>(lines: &mut Lines<R>) -> Result<Weather, ReadError> {
    let source = lines.source().to_string();
    let source = source.as_str();
    let one = |line: usize, m: String| ReadError::one(Problem::at(source, line, m));
    let site_line = lines
        .next_line()
        .map_err(ReadError::one)?
        .map_or(String::new(), |(_, t)| t.to_string());
    let s = split(&site_line);
    if s.len() < 7 {
        return Err(one(
            1,
            format!(
                "the TMY3 site line has {} fields: expected 7 (USAF,name,state,time zone,\
                 latitude,longitude,elevation)",
                s.len()
            ),
        ));
    }
    let num = |i: usize, name: &str| -> Result<f64, ReadError> {
        field_value(&s[i], name, |_| false)
            .and_then(|v| v.ok_or_else(|| format!("{name} is empty")))
            .map_err(|m| one(1, m))
    };
    let site = WeatherSite {
        name: format!("{}, {}", s[1].trim(), s[2].trim()),
        time_zone_h: num(3, "time zone")?,
        latitude_deg: num(4, "latitude")?,
        longitude_deg: num(5, "longitude")?,
        elevation_m: num(6, "elevation")?,
    };
    site.check(source, 1).map_err(ReadError::one)?;
    let header = lines
        .next_line()
        .map_err(ReadError::one)?
        .map_or(String::new(), |(_, t)| t.to_string());
    let names: Vec<String> = split(&header)
        .into_iter()
        .map(|n| n.trim().to_ascii_lowercase())
        .collect();
    let mut at = [None; 8];
    for (k, (name, short, needed)) in COLUMNS.iter().enumerate() {
        let mut found = names.iter().enumerate().filter(|(_, n)| n == name);
        at[k] = found.next().map(|(i, _)| i);
        if found.next().is_some() {
            return Err(one(
                2,
                format!("column {short} named twice: the TMY3 header may name '{name}' once"),
            ));
        }
        if *needed && at[k].is_none() {
            return Err(one(
                2,
                format!(
                    "missing column {short}: the TMY3 header needs the columns 'Date \
                     (MM/DD/YYYY)', 'Time (HH:MM)', 'DNI (W/m^2)' and 'DHI (W/m^2)' (named as \
                     in the TMY3 manual, case aside)"
                ),
            ));
        }
    }
    let (date, time) = (at[0].unwrap_or(0), at[1].unwrap_or(0));
    let cols = [at[2], at[3], at[4], at[5], at[6], at[7]];
    let width = names.len();
    let mut records = Vec::new();
    let mut problems = Problems::new(source);
    let mut order = TimeOrder::default();
    while let Some((line, raw)) = lines.next_line().map_err(ReadError::one)? {
        if raw.trim().is_empty() {
            continue;
        }
        let f = split(raw);
        let result = if f.len() != width {
            Err(format!(
                "{} fields: expected {width}, as the header on line 2 names",
                f.len()
            ))
        } else {
            record(&f, line, date, time, &cols)
                .and_then(|(r, label)| order.check(&r, label).map(|()| r))
        };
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
        return Err(one(2, "no data records after the header".into()));
    }
    Ok(Weather {
        source: source.to_string(),
        format: WeatherFormat::Tmy3,
        site,
        records,
    })
}

/// One row and its time as the file writes it (`MM/DD/YYYY HH:MM`).
fn record(
    f: &[String],
    line: usize,
    date: usize,
    time: usize,
    cols: &[Option<usize>; 6],
) -> Result<(WeatherRecord, String), String> {
    let get = |i: usize| f.get(i).map(|s| s.trim()).unwrap_or("");
    let d: Vec<&str> = get(date).split('/').collect();
    let parse = |s: &str| s.trim().parse::<i64>().ok();
    let bad_date = || format!("date = '{}' is not MM/DD/YYYY", shown_text(get(date)));
    let (mo, da, yr) = match d.as_slice() {
        [m, d, y] => match (
            parse(m),
            parse(d),
            parse(y).and_then(|y| i32::try_from(y).ok()),
        ) {
            (Some(m), Some(d), Some(y)) if (1..=12).contains(&m) && (1..=31).contains(&d) => {
                (m as u32, d as u32, y)
            }
            _ => return Err(bad_date()),
        },
        _ => return Err(bad_date()),
    };
    check_date(mo, da)?;
    check_leap_day(Some(yr), mo, da)?;
    let t: Vec<&str> = get(time).split(':').collect();
    let hour = match t.as_slice() {
        [h, m] => match (parse(h), parse(m)) {
            (Some(h), Some(0)) if (1..=24).contains(&h) => h as f64 - 0.5,
            _ => {
                return Err(format!(
                    "time = '{}' is not valid: expected HH:MM in 01:00..24:00, on the hour (TMY3 \
                     times end each hour)",
                    shown_text(get(time))
                ))
            }
        },
        _ => {
            return Err(format!(
                "time = '{}' is not HH:MM (01:00..24:00, on the hour)",
                shown_text(get(time))
            ))
        }
    };
    let label = format!("hour {} {}", get(date), get(time));
    let mut r = WeatherRecord::empty(line, Some(yr), mo, da, hour);
    let val = |k: usize, name: &str| -> Result<Option<f64>, String> {
        match cols[k] {
            None => Ok(None),
            Some(i) => field_value(get(i), name, |v| v <= -9900.0),
        }
    };
    r.ghi_w_m2 = irradiance(val(0, "GHI")?, "GHI")?;
    r.dni_w_m2 = irradiance(val(1, "DNI")?, "DNI")?;
    r.dhi_w_m2 = irradiance(val(2, "DHI")?, "DHI")?;
    r.dnv_lx = illuminance(val(3, "DN illum")?, "DN illum")?;
    r.dhv_lx = illuminance(val(4, "DH illum")?, "DH illum")?;
    r.dew_point_c = val(5, "Dew-point")?;
    Ok((r, label))
}

#[cfg(test)]
mod tests {
    use super::*;

    const HEAD: &str = "723650,\"ALBUQUERQUE INTL, AIRPORT\",NM,-7.0,35.033,-106.617,1619\n\
        Date (MM/DD/YYYY),Time (HH:MM),ETR (W/m^2),GHI (W/m^2),DNI (W/m^2),DHI (W/m^2),\
        GH illum (lx),DN illum (lx),DH illum (lx),Dew-point (C)\n";

    #[test]
    fn columns_by_name_hour_ending_and_quoted_names() {
        let t = format!(
            "{HEAD}01/01/1976,01:00,0,0,0,0,0,0,0,-9.0\n07/04/1985,24:00,0,0,-9900,0,0,0,0,5\n"
        );
        let w = read("abq.csv", &t).unwrap();
        assert_eq!(w.site.name, "ALBUQUERQUE INTL, AIRPORT, NM");
        assert_eq!(w.site.elevation_m, 1619.0);
        assert_eq!(w.records[0].hour, 0.5);
        assert_eq!(w.records[0].dew_point_c, Some(-9.0));
        assert_eq!(w.records[1].hour, 23.5);
        assert_eq!(w.records[1].dni_w_m2, None);
        assert_eq!(w.records[1].line, 4);
    }

    #[test]
    fn bad_rows() {
        let t = format!("{HEAD}13/01/1976,01:00,0,0,0,0,0,0,0,1\n01/01/1976,1h,0,0,0,0,0,0,0,1\n01/01/1976,02:00,0,0,-3,0,0,0,0,1\n");
        let e = read("abq.csv", &t).unwrap_err();
        let lines: Vec<_> = e.problems.iter().map(|p| p.line.unwrap()).collect();
        assert_eq!(lines, vec![3, 4, 5], "{e}");
        assert!(e.to_string().contains("abq.csv:5: DNI = -3"), "{e}");
    }

    fn problems(t: &str) -> String {
        read("abq.csv", t).unwrap_err().to_string()
    }

    const SITE: &str = "723650,\"ALBUQUERQUE\",NM,-7.0,35.033,-106.617,1619\n";

    #[test]
    fn the_header_must_name_dni_and_dhi_once() {
        let row = "01/01/1976,01:00,0,0,0\n";
        let head = |names: &str| format!("{SITE}{names}\n{row}");
        assert!(read(
            "abq.csv",
            &head("Date (MM/DD/YYYY),Time (HH:MM),GHI (W/m^2),DNI (W/m^2),DHI (W/m^2)")
        )
        .is_ok());
        let e = problems(&head(
            "Date (MM/DD/YYYY),Time (HH:MM),GHI (W/m^2),ETR (W/m^2),DHI (W/m^2)",
        ));
        assert!(e.starts_with("abq.csv:2: missing column DNI"), "{e}");
        let e = problems(&head(
            "Date (MM/DD/YYYY),Time (HH:MM),GHI (W/m^2),DNI (W/m2),DHI (W/m^2)",
        ));
        assert!(e.starts_with("abq.csv:2: missing column DNI"), "{e}");
        let e = problems(&head(
            "Date (MM/DD/YYYY),Time (HH:MM),GHI (W/m^2),DNI (W/m^2),ETR (W/m^2)",
        ));
        assert!(e.starts_with("abq.csv:2: missing column DHI"), "{e}");
        let e = problems(&head(
            "Date (MM/DD/YYYY),Time (HH:MM),DNI (W/m^2),DNI (W/m^2),DHI (W/m^2)",
        ));
        assert!(e.starts_with("abq.csv:2: column DNI named twice"), "{e}");
    }

    #[test]
    fn a_cut_row_is_refused_not_taken_as_missing() {
        let t = format!("{HEAD}01/01/1976,01:00,0,0,0,0,0,0,0\n");
        assert_eq!(
            problems(&t),
            "abq.csv:3: 9 fields: expected 10, as the header on line 2 names"
        );
        let t = format!("{HEAD}01/01/1976,01:00,0,0,0,0,0,0,0,1,1\n");
        assert!(problems(&t).starts_with("abq.csv:3: 11 fields"));
    }

    #[test]
    fn times_are_on_the_hour_from_one_to_twenty_four() {
        for time in ["24:30", "12:30", "00:00", "25:00"] {
            let t = format!("{HEAD}01/01/1976,{time},0,0,0,0,0,0,0,1\n");
            let e = problems(&t);
            assert!(
                e.starts_with(&format!("abq.csv:3: time = '{time}' is not valid"))
                    && e.contains("01:00..24:00, on the hour"),
                "{e}"
            );
        }
    }

    #[test]
    fn implausible_irradiance_is_refused() {
        let t = format!("{HEAD}06/21/1976,13:00,0,900,1e40,100,0,0,0,1\n");
        assert!(
            problems(&t)
                .starts_with("abq.csv:3: DNI = 1e40 W/m^2 is not plausible: expected 0..=2734"),
            "{}",
            problems(&t)
        );
        let t = format!("{HEAD}06/21/1976,13:00,0,900,800,1e40,0,0,0,1\n");
        assert!(problems(&t).starts_with("abq.csv:3: DHI = 1e40 W/m^2 is not plausible"));
        let t = format!("{HEAD}06/21/1976,13:00,0,900,800,100,0,0,0,1\n");
        assert!(read("abq.csv", &t).is_ok());
    }

    #[test]
    fn rows_out_of_order_repeated_or_on_feb_29_of_2001_are_refused() {
        let r = |d: &str, t: &str| format!("{d},{t},0,0,0,0,0,0,0,1\n");
        let e = problems(&format!(
            "{HEAD}{}{}",
            r("01/01/1976", "02:00"),
            r("01/01/1976", "02:00")
        ));
        assert_eq!(
            e,
            "abq.csv:4: hour 01/01/1976 02:00 repeats line 3: each time step must come once"
        );
        let e = problems(&format!(
            "{HEAD}{}{}",
            r("01/01/1976", "02:00"),
            r("01/01/1976", "01:00")
        ));
        assert!(
            e.starts_with("abq.csv:4: hour 01/01/1976 01:00 precedes line 3"),
            "{e}"
        );
        let e = problems(&format!("{HEAD}{}", r("02/29/2001", "02:00")));
        assert!(
            e.starts_with("abq.csv:3: date 2/29/2001 is not valid"),
            "{e}"
        );
    }
}
