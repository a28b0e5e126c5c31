//! NREL TMY3 CSV files.
//!
//! Layout (S. Wilcox & W. Marion, *Users Manual for TMY3 Data Sets*, NREL/TP-581-43156, 2008,
//! section 3): line 1 holds the site, `USAF,name,state,time zone,latitude,longitude,elevation`
//! (time zone in hours from UTC, longitude **east** positive, so negative in the USA); line 2
//! the column names; then one line per hour. skylum reads the columns by name: `Date
//! (MM/DD/YYYY)`, `Time (HH:MM)` (local standard time, the *end* of the hour), `GHI (W/m^2)`,
//! `DNI (W/m^2)`, `DHI (W/m^2)`, `GH illum (lx)`, `DN illum (lx)`, `DH illum (lx)` and
//! `Dew-point (C)`; a value of -9900 or below is missing. The sun's instant is the mid-hour,
//! `HH + MM/60 - 0.5`.

use super::{
    check_date, field_value, non_negative, Problem, ReadError, Weather, WeatherFormat,
    WeatherRecord, WeatherSite,
};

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
    let one = |line: usize, m: String| ReadError::one(Problem::at(source, line, m));
    let mut lines = text.lines();
    let site_line = lines.next().unwrap_or("").trim_start_matches('\u{feff}');
    let s = split(site_line);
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
    let names: Vec<String> = split(lines.next().unwrap_or(""))
        .into_iter()
        .map(|n| n.trim().to_ascii_lowercase())
        .collect();
    let col = |prefix: &str| names.iter().position(|n| n.starts_with(prefix));
    let (date, time) = match (col("date"), col("time")) {
        (Some(d), Some(t)) => (d, t),
        _ => {
            return Err(one(
                2,
                "the TMY3 header needs the columns 'Date (MM/DD/YYYY)' and 'Time (HH:MM)'".into(),
            ))
        }
    };
    let cols = [
        col("ghi (w/m^2)"),
        col("dni (w/m^2)"),
        col("dhi (w/m^2)"),
        col("dn illum (lx)"),
        col("dh illum (lx)"),
        col("dew-point (c)"),
    ];
    if cols[1].is_none() && cols[3].is_none() {
        return Err(one(
            2,
            "the TMY3 header has neither 'DNI (W/m^2)' and 'DHI (W/m^2)' nor 'DN illum (lx)' \
             and 'DH illum (lx)'"
                .into(),
        ));
    }
    let mut records = Vec::new();
    let mut problems = Vec::new();
    for (k, raw) in lines.enumerate() {
        let line = k + 3;
        if raw.trim().is_empty() {
            continue;
        }
        let f = split(raw);
        match record(&f, line, date, time, &cols) {
            Ok(r) => records.push(r),
            Err(m) => problems.push(Problem::at(source, line, m)),
        }
    }
    if !problems.is_empty() {
        return Err(ReadError { problems });
    }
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

fn record(
    f: &[String],
    line: usize,
    date: usize,
    time: usize,
    cols: &[Option<usize>; 6],
) -> Result<WeatherRecord, String> {
    let get = |i: usize| f.get(i).map(|s| s.trim()).unwrap_or("");
    let d: Vec<&str> = get(date).split('/').collect();
    let parse = |s: &str| s.trim().parse::<i64>().ok();
    let (mo, da, yr) = match d.as_slice() {
        [m, d, y] => match (parse(m), parse(d), parse(y)) {
            (Some(m), Some(d), Some(y)) if (1..=12).contains(&m) && (1..=31).contains(&d) => {
                (m as u32, d as u32, y as i32)
            }
            _ => return Err(format!("date = '{}' is not MM/DD/YYYY", get(date))),
        },
        _ => return Err(format!("date = '{}' is not MM/DD/YYYY", get(date))),
    };
    check_date(mo, da)?;
    let t: Vec<&str> = get(time).split(':').collect();
    let hour = match t.as_slice() {
        [h, m] => match (parse(h), parse(m)) {
            (Some(h), Some(m)) if (0..=24).contains(&h) && (0..60).contains(&m) => {
                h as f64 + m as f64 / 60.0 - 0.5
            }
            _ => {
                return Err(format!(
                    "time = '{}' is not HH:MM (01:00..24:00)",
                    get(time)
                ))
            }
        },
        _ => {
            return Err(format!(
                "time = '{}' is not HH:MM (01:00..24:00)",
                get(time)
            ))
        }
    };
    if hour < 0.0 {
        return Err(format!(
            "time = '{}' is not valid: TMY3 hours end at 01:00..24:00",
            get(time)
        ));
    }
    let mut r = WeatherRecord::empty(line, Some(yr), mo, da, hour);
    let val = |k: usize, name: &str| -> Result<Option<f64>, String> {
        match cols[k] {
            None => Ok(None),
            Some(i) => field_value(get(i), name, |v| v <= -9900.0),
        }
    };
    r.ghi_w_m2 = non_negative(val(0, "GHI")?, "GHI", "W/m^2")?;
    r.dni_w_m2 = non_negative(val(1, "DNI")?, "DNI", "W/m^2")?;
    r.dhi_w_m2 = non_negative(val(2, "DHI")?, "DHI", "W/m^2")?;
    r.dnv_lx = non_negative(val(3, "DN illum")?, "DN illum", "lx")?;
    r.dhv_lx = non_negative(val(4, "DH illum")?, "DH illum", "lx")?;
    r.dew_point_c = val(5, "Dew-point")?;
    Ok(r)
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
}
