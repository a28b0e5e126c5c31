//! The sun's position from place and time.
//!
//! Two algorithms:
//!
//! - [`SunAlgorithm::Spa`] (default): NREL's Solar Position Algorithm, I. Reda and A. Andreas,
//!   *Solar position algorithm for solar radiation applications*, Solar Energy 76(5), 2004,
//!   577-589, as implemented by the `solar-positioning` crate (topocentric, with atmospheric
//!   refraction for a given pressure and temperature; stated accuracy 0.0003 deg).
//! - [`SunAlgorithm::Preetham`]: the formula of Preetham, Shirley & Smits 1999, appendix A.6
//!   (from the IES Lighting Handbook), as the paper's own sky model was driven. Solar time
//!   `ts = t + 0.170 sin(4 pi (J - 80) / 373) - 0.129 sin(2 pi (J - 8) / 355) + 12 (SM - L) / pi`,
//!   declination `delta = 0.4093 sin(2 pi (J - 81) / 368)`,
//!   `theta_s = pi/2 - asin(sin l sin delta - cos l cos delta cos(pi ts / 12))`, with `t` the
//!   local standard time in hours, `J` the day of the year, `SM` the standard meridian and `L`
//!   the longitude, both **west-positive** in the paper, `l` the latitude. The azimuth follows
//!   the original sample code (models.md section 3, "Sun position"): `phi = atan2(-cos delta
//!   sin(pi ts / 12), -(cos l sin delta + sin l cos delta cos(pi ts / 12)))`, measured from
//!   south, positive toward west. skylum takes east-positive longitudes, uses the time's own UTC
//!   offset as the standard meridian (`SM = 15 deg` per hour of offset, so `12 (SM - L) / pi`
//!   becomes `lon_east / 15 - offset_hours`), and turns `phi` into its azimuth clockwise from
//!   north, `180 deg + phi`. No refraction.

use crate::angles::Sun;
use crate::error::{Error, Range};
use chrono::{DateTime, Datelike, FixedOffset, Timelike};
use solar_positioning::{Location, RefractionCorrection, SolarPositions};
use std::f64::consts::PI;

/// Which formula gives the sun's position.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum SunAlgorithm {
    /// NREL SPA (Reda & Andreas 2004).
    #[default]
    Spa,
    /// Preetham et al. 1999, appendix A.6.
    Preetham,
}

impl SunAlgorithm {
    /// The name on the command line: `spa` or `preetham`.
    pub fn name(&self) -> &'static str {
        match self {
            SunAlgorithm::Spa => "spa",
            SunAlgorithm::Preetham => "preetham",
        }
    }

    /// Reads `spa` or `preetham`.
    pub fn parse(text: &str) -> Result<Self, Error> {
        match text.trim().to_ascii_lowercase().as_str() {
            "spa" => Ok(SunAlgorithm::Spa),
            "preetham" => Ok(SunAlgorithm::Preetham),
            _ => Err(Error::Invalid {
                parameter: "sun algorithm".into(),
                value: text.into(),
                expected: "spa | preetham".into(),
            }),
        }
    }
}

/// Conditions for the SPA: height, atmosphere (for refraction), Delta T.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpaConditions {
    /// Observer height above sea level, m.
    pub elevation_m: f64,
    /// Pressure, mbar (hPa), for refraction.
    pub pressure_mbar: f64,
    /// Temperature, deg C, for refraction.
    pub temperature_c: f64,
    /// Delta T = TT - UT1 in seconds; `None` estimates it for the date (Espenak & Meeus, as
    /// carried by `solar-positioning`).
    pub delta_t_s: Option<f64>,
    /// Whether to add atmospheric refraction (the apparent sun, as a sky scan sees it).
    pub refraction: bool,
}

impl Default for SpaConditions {
    /// Sea level, 1013.25 mbar, 15 deg C, estimated Delta T, with refraction.
    fn default() -> Self {
        Self {
            elevation_m: 0.0,
            pressure_mbar: 1013.25,
            temperature_c: 15.0,
            delta_t_s: None,
            refraction: true,
        }
    }
}

/// A sun position in degrees, possibly below the horizon.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolarAngles {
    /// Zenith angle, degrees (`0..=180`; above 90 the sun is down).
    pub zenith_deg: f64,
    /// Azimuth, degrees clockwise from north, `0..360`.
    pub azimuth_deg: f64,
}

impl SolarAngles {
    /// The sun for a daylight model: an error if it is below the horizon.
    pub fn sun(&self) -> Result<Sun, Error> {
        if self.zenith_deg > 90.0 {
            return Err(Error::out_of_range(
                "sun zenith (from place and time)",
                self.zenith_deg,
                Range::closed(
                    0.0,
                    90.0,
                    "deg (the sun is below the horizon; daylight models need it above)",
                ),
            ));
        }
        Sun::from_degrees(self.zenith_deg, self.azimuth_deg)
    }
}

fn check_place(latitude_deg: f64, longitude_deg: f64) -> Result<(), Error> {
    let lat = Range::closed(-90.0, 90.0, "deg");
    if !lat.contains(latitude_deg) {
        return Err(Error::out_of_range("latitude", latitude_deg, lat));
    }
    let lon = Range::closed(-180.0, 180.0, "deg (east positive)");
    if !lon.contains(longitude_deg) {
        return Err(Error::out_of_range("longitude", longitude_deg, lon));
    }
    Ok(())
}

/// The sun's position at a place (latitude north, longitude **east** positive, degrees) and time.
///
/// ```
/// use chrono::DateTime;
/// use skylum::sun::{solar_position, SpaConditions, SunAlgorithm};
/// let t = DateTime::parse_from_rfc3339("2003-10-17T12:30:30-07:00").unwrap();
/// let p = solar_position(39.742476, -105.1786, &t, SunAlgorithm::Spa, &SpaConditions::default())
///     .unwrap();
/// assert!((p.zenith_deg - 50.1).abs() < 0.1 && (p.azimuth_deg - 194.3).abs() < 0.1);
/// ```
pub fn solar_position(
    latitude_deg: f64,
    longitude_deg: f64,
    time: &DateTime<FixedOffset>,
    algorithm: SunAlgorithm,
    spa: &SpaConditions,
) -> Result<SolarAngles, Error> {
    check_place(latitude_deg, longitude_deg)?;
    match algorithm {
        SunAlgorithm::Spa => spa_position(latitude_deg, longitude_deg, time, spa),
        SunAlgorithm::Preetham => Ok(preetham_position(latitude_deg, longitude_deg, time)),
    }
}

fn spa_position(
    latitude_deg: f64,
    longitude_deg: f64,
    time: &DateTime<FixedOffset>,
    c: &SpaConditions,
) -> Result<SolarAngles, Error> {
    let elev = Range::closed(-500.0, 9000.0, "m");
    if !elev.contains(c.elevation_m) {
        return Err(Error::out_of_range("elevation", c.elevation_m, elev));
    }
    let delta_t = match c.delta_t_s {
        Some(d) => {
            let r = Range::closed(-1000.0, 1000.0, "s");
            if !r.contains(d) {
                return Err(Error::out_of_range("delta T", d, r));
            }
            d
        }
        None => solar_positioning::delta_t::estimate_from_date_like(time).map_err(|e| {
            Error::Invalid {
                parameter: "time".into(),
                value: time.to_rfc3339(),
                expected: format!("a date the Delta T estimate covers ({e})"),
            }
        })?,
    };
    let refraction = if c.refraction {
        Some(
            RefractionCorrection::new(c.pressure_mbar, c.temperature_c).map_err(|e| {
                Error::Invalid {
                    parameter: "pressure/temperature".into(),
                    value: format!("{} mbar, {} C", c.pressure_mbar, c.temperature_c),
                    expected: e.to_string(),
                }
            })?,
        )
    } else {
        None
    };
    let loc = Location {
        latitude: latitude_deg,
        longitude: longitude_deg,
    };
    let p = SolarPositions::new()
        .at(time, loc, c.elevation_m, delta_t, refraction)
        .map_err(|e| Error::Invalid {
            parameter: "time".into(),
            value: time.to_rfc3339(),
            expected: format!("a time the SPA covers ({e})"),
        })?;
    Ok(SolarAngles {
        zenith_deg: p.zenith_angle(),
        azimuth_deg: p.azimuth(),
    })
}

/// Preetham et al. 1999, appendix A.6 (module documentation), east-positive longitude.
fn preetham_position(
    latitude_deg: f64,
    longitude_deg: f64,
    time: &DateTime<FixedOffset>,
) -> SolarAngles {
    let offset_h = time.offset().local_minus_utc() as f64 / 3600.0;
    let t = time.hour() as f64
        + time.minute() as f64 / 60.0
        + (time.second() as f64 + time.nanosecond() as f64 * 1e-9) / 3600.0;
    let j = time.ordinal() as f64;
    // 12 (SM - L) / pi with SM, L west-positive radians = (SM_w - L_w) / 15 in degrees
    // = (lon_east - 15 offset_h) / 15.
    let ts = t + 0.170 * (4.0 * PI * (j - 80.0) / 373.0).sin()
        - 0.129 * (2.0 * PI * (j - 8.0) / 355.0).sin()
        + (longitude_deg - 15.0 * offset_h) / 15.0;
    let delta = 0.4093 * (2.0 * PI * (j - 81.0) / 368.0).sin();
    let l = latitude_deg.to_radians();
    let h = PI * ts / 12.0;
    let sin_alt = l.sin() * delta.sin() - l.cos() * delta.cos() * h.cos();
    let zenith = PI / 2.0 - sin_alt.clamp(-1.0, 1.0).asin();
    let phi =
        (-delta.cos() * h.sin()).atan2(-(l.cos() * delta.sin() + l.sin() * delta.cos() * h.cos()));
    SolarAngles {
        zenith_deg: zenith.to_degrees(),
        azimuth_deg: (180.0 + phi.to_degrees()).rem_euclid(360.0),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn t(s: &str) -> DateTime<FixedOffset> {
        DateTime::parse_from_rfc3339(s).unwrap()
    }

    #[test]
    fn spa_reference_case() {
        // Reda & Andreas 2004, table A4.1 (NREL SPA reference): 2003-10-17 12:30:30 at UTC-7,
        // 39.742476 N, 105.1786 W, 1830.14 m, 820 mbar, 11 C, Delta T 67 s:
        // topocentric zenith 50.11162 deg, azimuth 194.34024 deg.
        let c = SpaConditions {
            elevation_m: 1830.14,
            pressure_mbar: 820.0,
            temperature_c: 11.0,
            delta_t_s: Some(67.0),
            refraction: true,
        };
        let p = solar_position(
            39.742476,
            -105.1786,
            &t("2003-10-17T12:30:30-07:00"),
            SunAlgorithm::Spa,
            &c,
        )
        .unwrap();
        assert!((p.zenith_deg - 50.11162).abs() < 1e-4, "{p:?}");
        assert!((p.azimuth_deg - 194.34024).abs() < 1e-4, "{p:?}");
        // The same instant written in UTC gives the same position.
        let q = solar_position(
            39.742476,
            -105.1786,
            &t("2003-10-17T19:30:30Z"),
            SunAlgorithm::Spa,
            &c,
        )
        .unwrap();
        assert_eq!(p, q);
    }

    #[test]
    fn preetham_formula_is_close_to_spa() {
        // The A.6 formula is an approximation (equation of time and declination to about
        // 0.5 deg); on the reference case it lands within a degree of the SPA.
        let c = SpaConditions {
            refraction: false,
            ..SpaConditions::default()
        };
        for (lat, lon, when) in [
            (39.742476, -105.1786, "2003-10-17T12:30:30-07:00"),
            (42.443449, -76.481962, "2013-05-27T12:00:00-04:00"),
            (-33.9, 18.4, "2020-01-10T08:00:00+02:00"),
            (60.0, 25.0, "2021-06-21T18:00:00+03:00"),
        ] {
            let a = solar_position(lat, lon, &t(when), SunAlgorithm::Spa, &c).unwrap();
            let b = solar_position(lat, lon, &t(when), SunAlgorithm::Preetham, &c).unwrap();
            assert!(
                (a.zenith_deg - b.zenith_deg).abs() < 1.0,
                "{when}: {a:?} {b:?}"
            );
            let daz = (a.azimuth_deg - b.azimuth_deg + 540.0).rem_euclid(360.0) - 180.0;
            assert!(daz.abs() < 1.5, "{when}: {a:?} {b:?}");
        }
    }

    #[test]
    fn preetham_solar_noon_is_south_in_the_north() {
        // At local solar noon on the standard meridian, the sun is due south (180 deg) and
        // theta_s = latitude - declination.
        let p = preetham_position(40.0, 0.0, &t("2021-03-21T12:00:00+00:00"));
        assert!((p.azimuth_deg - 180.0).abs() < 3.0, "{p:?}");
        assert!((p.zenith_deg - 40.0).abs() < 2.0, "{p:?}");
    }

    #[test]
    fn below_horizon_and_bad_places_are_errors() {
        let night = solar_position(
            42.4,
            -76.5,
            &t("2013-05-27T01:00:00-04:00"),
            SunAlgorithm::Spa,
            &SpaConditions::default(),
        )
        .unwrap();
        assert!(night.zenith_deg > 90.0);
        let e = night.sun().unwrap_err().to_string();
        assert!(e.contains("below the horizon"), "{e}");
        let e = solar_position(
            95.0,
            0.0,
            &t("2013-05-27T01:00:00-04:00"),
            SunAlgorithm::Spa,
            &SpaConditions::default(),
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("latitude"), "{e}");
        assert!(SunAlgorithm::parse("grena").is_err());
    }
}
