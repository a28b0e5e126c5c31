//! The sun's position as Radiance computes it for `gendaymtx` and `gendaylit` (`src/common/sun.c`,
//! "SOLAR CALCULATIONS", G. Ward 1987, with the declination period corrected from 368 to 365
//! days in revision 2.7, 2019), so that a skylum sky matrix puts the sun where `gendaymtx` puts it.
//!
//! With `J` the day of the year, `t` the local standard time in hours, `SM` and `L` the standard
//! meridian and the longitude in radians **west** positive, and `l` the latitude:
//!
//! - solar time `ts = t + 0.170 sin(4 pi (J - 80) / 373) - 0.129 sin(2 pi (J - 8) / 355)
//!   + 12 (SM - L) / pi` (`stadj`);
//! - declination `delta = 0.4093 sin(2 pi (J - 81) / 365)` (`sdec`);
//! - altitude `asin(sin l sin delta - cos l cos delta cos(pi ts / 12))` (`salt`);
//! - azimuth from south, positive toward west, `-atan2(cos delta sin(pi ts / 12),
//!   -cos l sin delta - sin l cos delta cos(pi ts / 12))` (`sazi`); gendaymtx adds `pi` to get
//!   its azimuth east of north, which is skylum's clockwise from north.
//!
//! skylum's site is east positive, so `12 (SM - L) / pi` is `(lon_east - 15 tz) / 15` hours.
//! Accuracy: about 0.5 deg against NREL SPA ([`crate::sun`]); the point here is agreement with
//! Radiance, not astronomy.

use std::f64::consts::PI;

/// A sun position that may be below the horizon, radians.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SunAngles {
    /// Altitude above the horizon, radians (negative below).
    pub altitude: f64,
    /// Azimuth clockwise from north, radians, `0..2pi`.
    pub azimuth: f64,
}

impl SunAngles {
    /// Unit vector, x east, y north, z up (Radiance's and skylum's frame).
    pub fn vector(&self) -> [f64; 3] {
        let (sa, ca) = self.altitude.sin_cos();
        let (sz, cz) = self.azimuth.sin_cos();
        [ca * sz, ca * cz, sa]
    }
}

/// Solar time minus local standard time, hours (Radiance `stadj`), for a site at
/// `longitude_deg` (east positive) in time zone `time_zone_h` (hours east of UTC).
pub fn solar_time_offset_h(day_of_year: u32, longitude_deg: f64, time_zone_h: f64) -> f64 {
    let j = f64::from(day_of_year);
    0.170 * (4.0 * PI / 373.0 * (j - 80.0)).sin() - 0.129 * (2.0 * PI / 355.0 * (j - 8.0)).sin()
        + (longitude_deg - 15.0 * time_zone_h) / 15.0
}

/// Solar declination, radians (Radiance `sdec`, 365-day period).
pub fn declination(day_of_year: u32) -> f64 {
    0.4093 * (2.0 * PI / 365.0 * (f64::from(day_of_year) - 81.0)).sin()
}

/// The sun at `hour` (local standard time) on day `day_of_year`, at latitude `latitude_deg`
/// (north), longitude `longitude_deg` (east), time zone `time_zone_h` (hours east of UTC).
///
/// ```
/// use skylum::weather::radiance_sun::position;
/// // Solar noon at the standard meridian on an equinox: the sun due south, 90 - latitude high.
/// let s = position(80, 12.0 - 0.170 * 0.0 + 0.129 * (2.0 * std::f64::consts::PI / 355.0 * 72.0).sin(),
///                  40.0, -105.0, -7.0);
/// assert!((s.azimuth.to_degrees() - 180.0).abs() < 0.01);
/// assert!((s.altitude.to_degrees() - 50.0).abs() < 0.5);
/// ```
pub fn position(
    day_of_year: u32,
    hour: f64,
    latitude_deg: f64,
    longitude_deg: f64,
    time_zone_h: f64,
) -> SunAngles {
    let st = hour + solar_time_offset_h(day_of_year, longitude_deg, time_zone_h);
    let sd = declination(day_of_year);
    let lat = latitude_deg.to_radians();
    let (sl, cl) = lat.sin_cos();
    let (sdd, cdd) = sd.sin_cos();
    let (sh, ch) = (st * PI / 12.0).sin_cos();
    let altitude = (sl * sdd - cl * cdd * ch).clamp(-1.0, 1.0).asin();
    let from_south = -(cdd * sh).atan2(-cl * sdd - sl * cdd * ch);
    SunAngles {
        altitude,
        azimuth: (from_south + PI).rem_euclid(2.0 * PI),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn morning_sun_is_in_the_east_and_afternoon_in_the_west() {
        let am = position(172, 8.0, 45.0, 0.0, 0.0);
        let pm = position(172, 16.0, 45.0, 0.0, 0.0);
        assert!(am.azimuth.to_degrees() > 45.0 && am.azimuth.to_degrees() < 135.0);
        assert!(pm.azimuth.to_degrees() > 225.0 && pm.azimuth.to_degrees() < 315.0);
        let v = am.vector();
        assert!(v[0] > 0.0, "x is east");
        // Symmetric about solar noon.
        assert!((am.altitude - pm.altitude).abs() < 0.02);
    }

    #[test]
    fn agrees_with_spa_to_a_degree() {
        use crate::sun::{solar_position, SpaConditions, SunAlgorithm};
        let t = chrono::DateTime::parse_from_rfc3339("2003-10-17T12:30:30-07:00").unwrap();
        let spa = solar_position(
            39.742476,
            -105.1786,
            &t,
            SunAlgorithm::Spa,
            &SpaConditions {
                refraction: false,
                ..SpaConditions::default()
            },
        )
        .unwrap();
        let r = position(290, 12.5 + 30.0 / 3600.0, 39.742476, -105.1786, -7.0);
        assert!(((90.0 - r.altitude.to_degrees()) - spa.zenith_deg).abs() < 1.0);
        assert!((r.azimuth.to_degrees() - spa.azimuth_deg).abs() < 1.0);
    }
}
