//! Tests of the CIE 2003 skies against published and independently computed values.

use super::*;
use std::f64::consts::PI;

fn rel(t: u8, sz: f64, vz: f64, va: f64, sa: f64) -> f64 {
    Cie::new(t, ZenithSource::Relative, 133.8)
        .unwrap()
        .at(Sun::from_degrees(sz, sa).unwrap())
        .sample(&SkyDirection::from_degrees(vz, va).unwrap())
        .relative
}

#[test]
fn published_vectors_colour_science() {
    // colour-science test_cie2003.py: sun Zs = 30, alpha_s = 0; view Z = 45, alpha = 180.
    assert!((rel(1, 30.0, 45.0, 180.0, 0.0) - 0.83258464279644).abs() < 1e-12);
    assert!((rel(12, 30.0, 45.0, 180.0, 0.0) - 0.45445243068520).abs() < 1e-12);
    assert!((rel(1, 30.0, 0.0, 0.0, 0.0) - 1.0).abs() < 1e-15);
    for (z, a) in [(10.0, 20.0), (80.0, 300.0), (90.0, 90.0)] {
        assert!((rel(5, 30.0, z, a, 0.0) - 1.0).abs() < 1e-15);
    }
}

#[test]
fn further_vectors_of_models_md_for_all_15_types() {
    let a = [
        0.8325846428,
        0.4997014405,
        0.9067017224,
        0.5441850996,
        1.0,
        0.6001809484,
        0.4485942339,
        0.3419067502,
        0.7669379924,
        0.5732337257,
        0.4369036993,
        0.4544524307,
        0.3593669238,
        0.3710115815,
        0.2869259884,
    ];
    let b = [
        0.6651577006,
        0.6651577006,
        0.8178527486,
        0.8178527486,
        1.0,
        1.0,
        1.0,
        1.0,
        1.5769498104,
        1.5769498104,
        1.5769498104,
        1.7261490371,
        1.7261490371,
        1.8607079764,
        1.8607079764,
    ];
    let c = [
        0.3586383085,
        0.2916145289,
        0.6765746602,
        0.5501336475,
        1.0,
        0.8131159499,
        0.7651007297,
        0.7081078223,
        1.8410832747,
        1.7323656696,
        1.6033204963,
        2.1762316861,
        1.9793545994,
        2.6745888491,
        2.2241947270,
    ];
    for t in 1..=15u8 {
        let i = (t - 1) as usize;
        let (ga, gb, gc) = (
            rel(t, 30.0, 45.0, 180.0, 0.0),
            rel(t, 30.0, 60.0, 0.0, 0.0),
            rel(t, 60.0, 80.0, 90.0, 0.0),
        );
        assert!((ga - a[i]).abs() < 1e-9, "type {t}: {ga} vs {}", a[i]);
        assert!((gb - b[i]).abs() < 1e-9, "type {t}: {gb} vs {}", b[i]);
        assert!((gc - c[i]).abs() < 1e-9, "type {t}: {gc} vs {}", c[i]);
    }
}

#[test]
fn the_horizon_takes_the_gradation_limit_one() {
    // ISO 15469: phi(Z = 90 deg) = 1. Type 12 (a = -1, b = -0.32; c = 10, d = -3, e = 0.45),
    // sun at Zs = 30, view on the horizon opposite the sun: chi = 120 deg.
    let f = |chi: f64| {
        1.0 + 10.0 * ((-3.0 * chi).exp() - (-3.0 * PI / 2.0).exp()) + 0.45 * chi.cos().powi(2)
    };
    let phi0 = 1.0 - (-0.32f64).exp();
    let want = f(120f64.to_radians()) / (f(30f64.to_radians()) * phi0);
    let got = rel(12, 30.0, 90.0, 180.0, 0.0);
    assert!((got - want).abs() < 1e-12, "{got} vs {want}");
}

#[test]
fn type_16_is_moon_spencer() {
    assert!((rel(16, 40.0, 60.0, 10.0, 0.0) - (1.0 + 2.0 * 0.5) / 3.0).abs() < 1e-15);
    assert!((rel(16, 40.0, 90.0, 10.0, 0.0) - 1.0 / 3.0).abs() < 1e-15);
}

fn integral(t: u8, sz: f64) -> f64 {
    Cie::new(t, ZenithSource::Relative, 133.8)
        .unwrap()
        .at(Sun::from_degrees(sz, 0.0).unwrap())
        .relative_illuminance_integral(&Quadrature::default())
}

#[test]
fn integral_of_uniform_and_traditional_overcast() {
    assert!((1.0 / integral(5, 30.0) - 1.0 / PI).abs() < 1e-13);
    assert!((integral(16, 30.0) - 7.0 * PI / 9.0).abs() < 1e-13);
}

#[test]
#[allow(clippy::approx_constant)] // the table's printed digits
fn lz_per_dv_table_of_models_md() {
    // models.md section 1: exact Lvz/Dv [1/sr] at solar altitudes 10, 30, 50, 70 deg.
    let table: [[f64; 4]; 15] = [
        [0.4082, 0.4082, 0.4082, 0.4082],
        [0.3733, 0.3911, 0.4387, 0.5363],
        [0.3610, 0.3610, 0.3610, 0.3610],
        [0.3275, 0.3460, 0.3930, 0.4853],
        [0.3183, 0.3183, 0.3183, 0.3183],
        [0.2868, 0.3051, 0.3503, 0.4366],
        [0.2557, 0.2722, 0.3429, 0.5224],
        [0.2271, 0.2425, 0.3321, 0.5928],
        [0.2032, 0.2196, 0.2586, 0.3292],
        [0.1778, 0.1944, 0.2564, 0.4056],
        [0.1550, 0.1719, 0.2513, 0.4722],
        [0.1383, 0.1564, 0.2336, 0.4449],
        [0.1237, 0.1430, 0.2333, 0.4936],
        [0.1088, 0.1297, 0.2175, 0.4672],
        [0.0941, 0.1232, 0.2259, 0.5041],
    ];
    for (i, row) in table.iter().enumerate() {
        for (j, alt) in [10.0, 30.0, 50.0, 70.0].iter().enumerate() {
            let got = 1.0 / integral(i as u8 + 1, 90.0 - alt);
            let rel_err = (got - row[j]).abs() / row[j];
            assert!(
                rel_err < 1e-3,
                "type {} alt {alt}: {got} vs {}",
                i + 1,
                row[j]
            );
        }
    }
}

#[test]
fn quadrature_is_converged() {
    for t in [2u8, 8, 12, 15] {
        for sz in [0.0, 20.0, 60.0, 89.0] {
            let fine = Quadrature {
                zenith_panels: 64,
                azimuth_steps: 1440,
            };
            let sky = Cie::new(t, ZenithSource::Relative, 133.8)
                .unwrap()
                .at(Sun::from_degrees(sz, 0.0).unwrap());
            let a = sky.relative_illuminance_integral(&Quadrature::default());
            let b = sky.relative_illuminance_integral(&fine);
            assert!((a - b).abs() / b < 1e-5, "type {t} sz {sz}: {a} vs {b}");
        }
    }
}

#[test]
fn kittler_darula_eq12_agrees_with_the_integral_within_a_few_percent() {
    for t in 1..=15u8 {
        let m = Cie::new(t, ZenithSource::Relative, 133.8).unwrap();
        for alt in [10.0, 30.0, 50.0, 70.0] {
            let sun = Sun::from_degrees(90.0 - alt, 0.0).unwrap();
            let kd = m.kittler_darula_lz_per_dv(sun).unwrap();
            let exact = 1.0 / integral(t, 90.0 - alt);
            let e = (kd - exact) / exact;
            assert!(
                e.abs() < 0.05,
                "type {t} alt {alt}: eq. 12 {kd} vs integral {exact}"
            );
        }
    }
}

#[test]
fn dv_through_the_integral_reproduces_dv() {
    let m = Cie::new(12, ZenithSource::DiffuseIntegral(20000.0), 133.8).unwrap();
    let sky = m.at(Sun::from_degrees(35.0, 100.0).unwrap());
    let lz = sky.zenith_luminance().unwrap();
    let dv = lz * sky.relative_illuminance_integral(&Quadrature::default());
    assert!((dv - 20000.0).abs() < 1e-9);
}

#[test]
fn worked_example_type_12_tv_3_at_45_deg() {
    // models.md section 1: eq. 13 at Tv = 3, altitude 45 deg gives Lvz = 3.60 kcd/m^2, and
    // eq. 12 then Dv = 17.47 klx.
    let sun = Sun::from_degrees(45.0, 0.0).unwrap();
    let lz = Cie::new(12, ZenithSource::Turbidity(3.0), 133.8)
        .unwrap()
        .at(sun)
        .zenith_luminance()
        .unwrap();
    assert!((lz - 3600.0).abs() < 5.0, "{lz}");
    let per_dv = Cie::new(12, ZenithSource::Relative, 133.8)
        .unwrap()
        .kittler_darula_lz_per_dv(sun)
        .unwrap();
    assert!((lz / per_dv - 17470.0).abs() < 20.0, "{}", lz / per_dv);
}

#[test]
fn kd_outside_its_range_is_reported() {
    let sky = Cie::new(12, ZenithSource::Turbidity(3.0), 133.8)
        .unwrap()
        .at(Sun::from_degrees(5.0, 0.0).unwrap());
    assert!(sky
        .diagnostics()
        .iter()
        .any(|d| d.kind == DiagnosticKind::FormulaOutsideRange));
    let sky = Cie::new(12, ZenithSource::DiffuseRatio(0.1), 133.8)
        .unwrap()
        .at(Sun::from_degrees(90.0, 0.0).unwrap());
    assert!(sky
        .diagnostics()
        .iter()
        .any(|d| d.kind == DiagnosticKind::NonPositiveZenithLuminance));
    assert!(sky.absolute_scale_problem().is_some());
}

#[test]
fn kd_with_the_sun_on_the_horizon_has_no_valid_scale() {
    let horizon = Sun::from_degrees(90.0, 0.0).unwrap();
    // Eq. 13 at gamma_s = 0: only 0.04 Tv kcd/m^2 is left (120 cd/m^2 at Tv = 3).
    let sky = Cie::new(12, ZenithSource::Turbidity(3.0), 133.8)
        .unwrap()
        .at(horizon);
    assert!((sky.zenith_luminance().unwrap() - 120.0).abs() < 1e-9);
    let p = sky
        .absolute_scale_problem()
        .expect("outside the stated range");
    assert!(
        p.contains("below 90 deg") && p.contains("120 cd/m^2"),
        "{p}"
    );
    assert!(sky
        .diagnostics()
        .iter()
        .any(|d| d.kind == DiagnosticKind::FormulaOutsideRange && d.message == p));
    // Eq. 12 from Dv with Ev = 0: no zenith luminance at all (was NaN), and it says why.
    let sky = Cie::new(12, ZenithSource::DiffuseKittlerDarula(20000.0), 133.8)
        .unwrap()
        .at(horizon);
    assert_eq!(sky.zenith_luminance(), None);
    assert!(sky.absolute_scale_problem().unwrap().contains("Ev = 0"));
    // Just inside the range eq. 12 has its finite limit Dv E / 133.8 klx (type 12: E = 18.52).
    let sky = Cie::new(12, ZenithSource::DiffuseKittlerDarula(20000.0), 133.8)
        .unwrap()
        .at(Sun::from_degrees(89.999, 0.0).unwrap());
    let lz = sky.zenith_luminance().unwrap();
    assert!((lz - 20.0 * 18.52 / 133.8 * 1000.0).abs() < 5.0, "{lz}");
    assert!(sky.absolute_scale_problem().is_none());
    // The exact integral has no such limit.
    let sky = Cie::new(12, ZenithSource::DiffuseIntegral(20000.0), 133.8)
        .unwrap()
        .at(horizon);
    assert!(sky.absolute_scale_problem().is_none());
}
