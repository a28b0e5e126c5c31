//! A skylum sky as a Radiance scene description: a `brightdata` glow sky with its data file and
//! function file, the sun as a `source`, and a glowing ground, so that `oconv`, `rpict` and
//! `rtrace` render skylum's sky.
//!
//! - The sky: the model's luminance on a grid of zenith angle x azimuth (default 1 deg x 1 deg,
//!   the horizon and the full circle included) in a Radiance data file (Radiance *Reference
//!   Manual*, "Auxiliary files: data files": the number of dimensions, `begin end count` per
//!   dimension, then the values with the last dimension fastest), read by `brightdata`, which
//!   interpolates linearly; the function file gives the zenith angle `acos(Dz)` and the azimuth
//!   `atan2(Dx, Dy)`, degrees clockwise from north in Radiance's frame (x east, y north, z up),
//!   which is skylum's azimuth. Rays below the horizon see the horizon's value.
//! - Units: Radiance RGB radiance, W m^-2 sr^-1 = luminance / 179 lm/W (Radiance's
//!   `WHTEFFICACY`), R = G = B (luminance only).
//! - The sun, when its direct normal illuminance `Nv` is known: `light` of radiance
//!   `Nv / (179 x Omega)` with `Omega = 2 pi (1 - cos 0.2665 deg)`, as a `source` of 0.533 deg.
//! - The ground: `glow` of radiance `rho (E_sky + Nv cos theta_s) / (pi x 179)`.

use skylum::angles::Sun;
use skylum::field::{evaluate_rows, BulkSample, ZenithRows};
use skylum::integrate::Quadrature;
use skylum::models::Sky;
use std::f64::consts::PI;

/// Radiance's luminous efficacy of white light, lm/W.
pub const WHITE_EFFICACY: f64 = 179.0;

/// The sun's full angle in degrees, as `gensky` and `gendaymtx` use it.
pub const SUN_ANGLE_DEG: f64 = 0.533;

/// The ground's reflectance under skies whose model has no ground albedo: 0.2, what
/// Radiance's gensky and gendaylit assume (the default of their `-g` option).
pub const DEFAULT_GROUND_REFLECTANCE: f64 = 0.2;

/// What to write.
#[derive(Debug, Clone)]
pub struct SceneOptions {
    /// File stem of the data and function files the scene refers to (`sky` -> `sky.dat`,
    /// `sky.cal`), found by Radiance in the working directory or on `RAYPATH`.
    pub stem: String,
    /// The model's spec, for the comments.
    pub spec: String,
    /// Direct normal illuminance of the sun, lx (`None`: no sun in the scene).
    pub sun_dnv: Option<f64>,
    /// Ground reflectance.
    pub ground_reflectance: f64,
    /// Grid steps, degrees: zenith angle and azimuth.
    pub step_deg: (f64, f64),
}

impl SceneOptions {
    /// The options of a scene of `sky` (whose canonical spec is `spec`) on a grid of
    /// `step_deg` in zenith angle and azimuth: the sun's direct normal illuminance and the
    /// ground's reflectance as given, else the model's own ([`Sky::direct_normal_illuminance`],
    /// [`Sky::ground_albedo`]), else no sun and [`DEFAULT_GROUND_REFLECTANCE`]. What
    /// `skylum radiance` and Python's `radiance_scene` both write.
    pub fn for_sky(
        sky: &Sky,
        spec: String,
        stem: String,
        sun_dnv: Option<f64>,
        ground_reflectance: Option<f64>,
        step_deg: f64,
    ) -> Result<Self, skylum::Error> {
        let sun_dnv = match sun_dnv {
            Some(v) => Some(v),
            None => sky.direct_normal_illuminance().transpose()?,
        };
        Ok(Self {
            stem,
            spec,
            sun_dnv,
            ground_reflectance: ground_reflectance
                .or(sky.ground_albedo())
                .unwrap_or(DEFAULT_GROUND_REFLECTANCE),
            step_deg: (step_deg, step_deg),
        })
    }
}

/// The three files of a scene.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneFiles {
    /// The scene description (`.rad`).
    pub rad: String,
    /// The data file (`.dat`).
    pub dat: String,
    /// The function file (`.cal`).
    pub cal: String,
    /// The sky's horizontal illuminance, lx.
    pub sky_illuminance: f64,
}

/// The scene of an absolute sky (one with luminance in cd/m^2); an error message naming what
/// is missing otherwise.
///
/// ```
/// use skylum::{angles::Sun, models::Model};
/// use skylum_radiance::scene::{scene, SceneOptions};
/// let sun = Sun::from_degrees(40.0, 200.0).unwrap();
/// let sky = Model::parse("cie:type=12,Dv=15000").unwrap().sky(sun).unwrap();
/// let opts = SceneOptions { stem: "sky".into(), spec: "cie:type=12,Dv=15000".into(),
///     sun_dnv: Some(80000.0), ground_reflectance: 0.2, step_deg: (1.0, 1.0) };
/// let f = scene(&sky, &opts).unwrap();
/// assert!(f.rad.contains("brightdata") && f.rad.contains("source sun"));
/// assert!((f.sky_illuminance / 15000.0 - 1.0).abs() < 1e-4);
/// ```
pub fn scene(sky: &Sky, o: &SceneOptions) -> Result<SceneFiles, String> {
    if sky.zenith().luminance.is_none() {
        return Err(format!(
            "the sky of '{}' is relative only (no cd/m^2): give its level in the spec (Lz= or \
             Dv= for cie and perez, or perez's dni/dhi)",
            o.spec
        ));
    }
    let (dz, da) = o.step_deg;
    if !(dz > 0.0 && dz <= 10.0 && da > 0.0 && da <= 10.0) {
        return Err(format!(
            "grid steps {dz} x {da} deg are not valid: expected 0 < step <= 10 deg"
        ));
    }
    if !(o.ground_reflectance.is_finite() && (0.0..=1.0).contains(&o.ground_reflectance)) {
        return Err(format!(
            "ground reflectance {} is not valid: expected 0..=1",
            o.ground_reflectance
        ));
    }
    let nz = (90.0 / dz).round() as usize;
    let na = (360.0 / da).round() as usize;
    let zen: Vec<f64> = (0..=nz)
        .map(|i| (90.0 * i as f64 / nz as f64).to_radians())
        .collect();
    let az: Vec<f64> = (0..=na)
        .map(|j| (360.0 * j as f64 / na as f64).to_radians())
        .collect();
    let rows = ZenithRows::new(zen, az).map_err(|e| e.to_string())?;
    let mut vals = vec![BulkSample::default(); rows.len()];
    evaluate_rows(sky, &rows, &mut vals);
    let mut dat = format!("2\n0 90 {}\n0 360 {}\n", rows.height(), rows.width());
    for r in 0..rows.height() {
        let line: Vec<String> = (0..rows.width())
            .map(|c| {
                let l = vals[r * rows.width() + c].luminance;
                let v = if l.is_finite() { l.max(0.0) } else { 0.0 };
                format!("{:.6e}", v / WHITE_EFFICACY)
            })
            .collect();
        dat.push_str(&line.join(" "));
        dat.push('\n');
    }
    let s = sky.sun();
    let e_sky = horizontal_illuminance(sky, &s);
    let sun_part = o.sun_dnv.unwrap_or(0.0) * s.zenith().cos();
    let ground = o.ground_reflectance * (e_sky + sun_part) / (PI * WHITE_EFFICACY);
    let v = s.direction().unit_vector();
    let mut rad = format!(
        "# skylum radiance: the sky of {spec}, sun at zenith angle {z:.4} deg, azimuth {a:.4} deg \
         (clockwise from north)\n\
         # Units: Radiance RGB radiance, W m^-2 sr^-1 = luminance (cd/m^2) / 179 lm/W (Radiance's\n\
         # WHTEFFICACY); R = G = B (luminance only). Frame: x east, y north, z up.\n\
         # The sky: {stem}.dat (luminance / 179 on a {dz} x {da} deg grid of zenith angle x azimuth)\n\
         # through {stem}.cal; its horizontal illuminance is {e_sky:.1} lx.\n",
        spec = o.spec,
        z = s.zenith().to_degrees(),
        a = s.azimuth().to_degrees(),
        stem = o.stem,
    );
    match o.sun_dnv {
        Some(nv) if nv > 0.0 => {
            let omega = 2.0 * PI * (1.0 - (0.5 * SUN_ANGLE_DEG).to_radians().cos());
            let l = nv / (WHITE_EFFICACY * omega);
            rad.push_str(&format!(
                "# The sun: direct normal illuminance {nv:.1} lx, a disc of {SUN_ANGLE_DEG} deg.\n\n\
                 void light solar\n0\n0\n3 {l:.6e} {l:.6e} {l:.6e}\n\n\
                 solar source sun\n0\n0\n4 {:.6} {:.6} {:.6} {SUN_ANGLE_DEG}\n",
                v[0], v[1], v[2]
            ));
        }
        _ => rad.push_str("# No sun: the model gives no direct illuminance (skylum radiance --sun-dnv LX adds one).\n"),
    }
    rad.push_str(&format!(
        "\nvoid brightdata skyfunc\n5 skylum_noneg {stem}.dat {stem}.cal skylum_zen skylum_azi\n0\n0\n\n\
         skyfunc glow sky_glow\n0\n0\n4 1 1 1 0\n\n\
         sky_glow source sky\n0\n0\n4 0 0 1 180\n\n\
         # The ground: reflectance {rho} under the sky and the sun.\n\
         void glow ground_glow\n0\n0\n4 {ground:.6e} {ground:.6e} {ground:.6e} 0\n\n\
         ground_glow source ground\n0\n0\n4 0 0 -1 180\n",
        stem = o.stem,
        rho = o.ground_reflectance,
    ));
    let cal = "{ skylum sky coordinates for brightdata: zenith angle and azimuth in degrees.\n  \
               Radiance's frame: x east, y north, z up; the azimuth clockwise from north,\n  \
               atan2(Dx, Dy), as skylum's. Below the horizon: the horizon's value. }\n\
               skylum_zen = if(Dz, acos(if(Dz - 1, 1, Dz)) / DEGREE, 90);\n\
               skylum_pos(a) : if(-a, a + 360, a);\n\
               skylum_azi = if(Dx*Dx + Dy*Dy - 1e-12, skylum_pos(atan2(Dx, Dy) / DEGREE), 0);\n\
               skylum_noneg(v) : if(v, v, 0);\n"
        .to_string();
    Ok(SceneFiles {
        rad,
        dat,
        cal,
        sky_illuminance: e_sky,
    })
}

/// `int L cos theta d omega` of an absolute sky, lx.
fn horizontal_illuminance(sky: &Sky, sun: &Sun) -> f64 {
    use skylum::angles::SkyDirection;
    Quadrature::default().cos_weighted(sun.azimuth(), |z, a| {
        SkyDirection::new(z, a)
            .ok()
            .and_then(|d| sky.sample(&d).luminance)
            .filter(|l| l.is_finite())
            .unwrap_or(0.0)
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use skylum::models::Model;

    #[test]
    fn data_file_has_the_grid_and_the_values() {
        let sun = Sun::from_degrees(30.0, 90.0).unwrap();
        let sky = Model::parse("cie:type=16,Lz=1790")
            .unwrap()
            .sky(sun)
            .unwrap();
        let o = SceneOptions {
            stem: "s".into(),
            spec: "cie:type=16,Lz=1790".into(),
            sun_dnv: None,
            ground_reflectance: 0.2,
            step_deg: (10.0, 10.0),
        };
        let f = scene(&sky, &o).unwrap();
        let mut l = f.dat.lines();
        assert_eq!(l.next(), Some("2"));
        assert_eq!(l.next(), Some("0 90 10"));
        assert_eq!(l.next(), Some("0 360 37"));
        let zenith: Vec<f64> = l
            .next()
            .unwrap()
            .split(' ')
            .map(|v| v.parse().unwrap())
            .collect();
        assert_eq!(zenith.len(), 37);
        assert!((zenith[0] - 10.0).abs() < 1e-5, "{}", zenith[0]); // 1790 / 179
                                                                   // Moon & Spencer: the horizon is a third of the zenith.
        let horizon: Vec<f64> = f
            .dat
            .lines()
            .last()
            .unwrap()
            .split(' ')
            .map(|v| v.parse().unwrap())
            .collect();
        assert!((horizon[15] - 10.0 / 3.0).abs() < 1e-5);
        // E = 7 pi / 9 Lz.
        assert!((f.sky_illuminance / (7.0 * PI / 9.0 * 1790.0) - 1.0).abs() < 1e-6);
        assert!(f.rad.contains("No sun"));
        let rel = Model::parse("cie:type=16").unwrap().sky(sun).unwrap();
        assert!(scene(&rel, &o).unwrap_err().contains("relative only"));
    }
}
