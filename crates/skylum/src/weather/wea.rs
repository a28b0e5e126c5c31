//! Radiance `.wea` files, the input of `gendaymtx` (and what `epw2wea` writes).
//!
//! Six header lines, then `month day hour direct diffuse` per time step (whitespace separated):
//!
//! ```text
//! place Golden_USA
//! latitude 39.74          degrees north
//! longitude 105.18        degrees WEST of Greenwich (Radiance's convention)
//! time_zone 105           the standard meridian, degrees WEST
//! site_elevation 1829.0   m
//! weather_data_file_units 1
//! ```
//!
//! skylum turns the longitude and the meridian into its own east-positive convention
//! (`longitude_deg = -longitude`, `time_zone_h = -time_zone / 15`), see [`super`]. The hour is
//! the decimal local standard time of the sun's instant and is taken as it is.
//!
//! Units (Radiance `loadEPW.h`): `1` direct normal and diffuse horizontal irradiance, W/m^2;
//! `3` direct normal and diffuse horizontal illuminance, lx. Units `2` are refused: Radiance
//! 6's `loadEPW.c` reads them as direct *horizontal* irradiance, while older `gendaymtx` read
//! them as illuminance, so a file with units 2 cannot be read without knowing its writer.
//!
//! Refused, each with the file and the line: a header line out of place; a row of fewer than
//! five fields; a date that is not in the calendar; an hour outside `0..=24`; a number that is
//! not one; a negative irradiance or illuminance, or one above the plausible bound
//! ([`super::MAX_PLAUSIBLE_IRRADIANCE_W_M2`], [`super::MAX_PLAUSIBLE_ILLUMINANCE_LX`]; a `.wea`
//! has no missing-value marker); rows out of time order or repeated (`TimeOrder` in the weather module: a
//! file of several years goes from December 31 back to January 1).

use super::{
    check_date, field_value, illuminance, irradiance, shown_text, Lines, Problem, Problems,
    ReadError, TimeOrder, Weather, WeatherFormat, WeatherRecord, WeatherSite,
};
use std::io::BufRead;

/// Reads a `.wea` file from its text; `source` names it in messages.
pub fn read(source: &str, text: &str) -> Result<Weather, ReadError> {
    read_lines(&mut Lines::new(source, text.as_bytes(), Default::default()))
}

/// Reads a `.wea` file line by line (see [`super::read_from`]).
pub(crate) fn read_lines<R: BufRead>(lines: &mut Lines<R>) -> Result<Weather, ReadError> {
    let source = lines.source().to_string();
    let source = source.as_str();
    let one = |line: usize, m: String| ReadError::one(Problem::at(source, line, m));
    let keys = [
        "place",
        "latitude",
        "longitude",
        "time_zone",
        "site_elevation",
        "weather_data_file_units",
    ];
    let mut vals = Vec::new();
    for (k, key) in keys.iter().enumerate() {
        let l = lines
            .next_line()
            .map_err(ReadError::one)?
            .map_or(String::new(), |(_, t)| t.to_string());
        let rest = l
            .trim()
            .strip_prefix(key)
            .filter(|r| r.is_empty() || r.starts_with(char::is_whitespace))
            .ok_or_else(|| {
                one(
                    k + 1,
                    format!("a .wea header line {} should start with '{key} '", k + 1),
                )
            })?;
        vals.push(rest.trim().to_string());
    }
    let num = |k: usize| -> Result<f64, ReadError> {
        field_value(&vals[k], keys[k], |_| false)
            .and_then(|v| v.ok_or_else(|| format!("{} has no value", keys[k])))
            .map_err(|m| one(k + 1, m))
    };
    let site = WeatherSite {
        name: vals[0].replace('_', " "),
        latitude_deg: num(1)?,
        longitude_deg: -num(2)?,
        time_zone_h: -num(3)? / 15.0,
        elevation_m: num(4)?,
    };
    site.check(source, 2).map_err(ReadError::one)?;
    let units = vals[5].parse::<u32>().ok();
    let photometric =
        match units {
            Some(1) => false,
            Some(3) => true,
            Some(2) => return Err(one(
                6,
                "weather_data_file_units 2 is ambiguous (direct horizontal irradiance in Radiance \
                 6's loadEPW.c, illuminance in older gendaymtx): rewrite the file with units 1 \
                 (direct normal and diffuse horizontal irradiance, W/m^2) or 3 (the same as \
                 illuminance, lx)"
                    .into(),
            )),
            _ => {
                return Err(one(
                    6,
                    format!(
                        "weather_data_file_units = '{}' is not valid: expected 1 (W/m^2) or 3 (lx)",
                        shown_text(&vals[5])
                    ),
                ))
            }
        };
    let mut records = Vec::new();
    let mut problems = Problems::new(source);
    let mut order = TimeOrder::default();
    while let Some((line, raw)) = lines.next_line().map_err(ReadError::one)? {
        if raw.trim().is_empty() {
            continue;
        }
        let result = record(raw, line, photometric)
            .and_then(|(r, label)| order.check(&r, label).map(|()| r));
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
        return Err(one(6, "no data records after the header".into()));
    }
    Ok(Weather {
        source: source.to_string(),
        format: WeatherFormat::Wea,
        site,
        records,
    })
}

/// One row and its time as the file writes it (`month day hour`).
fn record(raw: &str, line: usize, photometric: bool) -> Result<(WeatherRecord, String), String> {
    let f: Vec<&str> = raw.split_whitespace().collect();
    if f.len() < 5 {
        return Err(format!(
            "{} fields: expected 'month day hour direct diffuse'",
            f.len()
        ));
    }
    let int = |i: usize, name: &str| {
        f[i].parse::<u32>()
            .map_err(|_| format!("{name} = '{}' is not a whole number", shown_text(f[i])))
    };
    let (month, day) = (int(0, "month")?, int(1, "day")?);
    check_date(month, day)?;
    let hour = field_value(f[2], "hour", |_| false)?.unwrap_or(f64::NAN);
    if !(0.0..=24.0).contains(&hour) {
        return Err(format!(
            "hour = {} is not valid: expected 0..=24",
            super::show(hour)
        ));
    }
    let mut r = WeatherRecord::empty(line, None, month, day, hour);
    let label = format!("hour {month} {day} {}", shown_text(f[2]));
    let bound = if photometric { illuminance } else { irradiance };
    let dir = bound(field_value(f[3], "direct", |_| false)?, "direct")?;
    let dif = bound(field_value(f[4], "diffuse", |_| false)?, "diffuse")?;
    if photometric {
        (r.dnv_lx, r.dhv_lx) = (dir, dif);
    } else {
        (r.dni_w_m2, r.dhi_w_m2) = (dir, dif);
    }
    Ok((r, label))
}

#[cfg(test)]
mod tests {
    use super::*;

    const HEAD: &str = "place Golden_USA\nlatitude 39.74\nlongitude 105.18\ntime_zone 105\n\
                        site_elevation 1829.0\nweather_data_file_units 1\n";

    #[test]
    fn west_positive_is_turned_east_positive() {
        let w = read("g.wea", &format!("{HEAD}1 1 0.5 0 0\n6 21 12.5 850 110\n")).unwrap();
        assert_eq!(w.site.name, "Golden USA");
        assert_eq!(w.site.longitude_deg, -105.18);
        assert_eq!(w.site.time_zone_h, -7.0);
        assert_eq!(w.records[1].hour, 12.5);
        assert_eq!(w.records[1].dhi_w_m2, Some(110.0));
        assert_eq!(w.records[1].line, 8);
    }

    #[test]
    fn photometric_and_refusals() {
        let t = HEAD.replace("units 1", "units 3") + "6 21 12.5 85000 11000\n";
        let w = read("g.wea", &t).unwrap();
        assert_eq!(
            (w.records[0].dnv_lx, w.records[0].dni_w_m2),
            (Some(85000.0), None)
        );
        let e = read("g.wea", &HEAD.replace("units 1", "units 2")).unwrap_err();
        assert!(
            e.to_string()
                .starts_with("g.wea:6: weather_data_file_units 2"),
            "{e}"
        );
        let e = read(
            "g.wea",
            &format!("{HEAD}6 31 12.5 1 1\n6 1 25 1 1\n6 1 2 -1 1\n"),
        )
        .unwrap_err();
        let lines: Vec<_> = e.problems.iter().map(|p| p.line.unwrap()).collect();
        assert_eq!(lines, vec![7, 8, 9], "{e}");
    }
}
