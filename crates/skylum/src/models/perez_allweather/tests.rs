//! Tests of the Perez all-weather sky against the published coefficients and test points.

use super::*;

#[test]
fn coefficient_test_points_of_models_md() {
    // references/models.md section 4, (Z, epsilon, Delta) -> bin, a, b, c, d, e.
    let cases = [
        (
            30.0,
            1.00,
            0.20,
            1,
            [1.013381, -0.524865, 0.744790, -0.523693, -0.039930],
        ),
        (
            30.0,
            1.10,
            0.25,
            2,
            [-1.128743, -1.044532, 8.663593, -2.277003, 0.186745],
        ),
        (
            45.0,
            3.0,
            0.20,
            6,
            [-0.881569, -0.370816, 12.972025, -3.453019, 0.232467],
        ),
        (
            60.0,
            6.5,
            0.12,
            8,
            [-0.923503, -0.110258, 17.302987, -5.126746, 1.120663],
        ),
    ];
    for (z, eps, del, bin, want) in cases {
        let (b, k) = coefficients(f64::to_radians(z), eps, del);
        assert_eq!(b, bin, "Z {z} eps {eps}");
        for (got, w) in [k.a, k.b, k.c, k.d, k.e].into_iter().zip(want) {
            assert!((got - w).abs() < 1e-6, "Z {z} eps {eps}: {got} vs {w}");
        }
    }
}

#[test]
fn bins_are_half_open() {
    assert_eq!(clearness_bin(1.0649999), 1);
    for (k, lo) in BIN_LOWER_BOUNDS.iter().enumerate() {
        assert_eq!(clearness_bin(*lo), k + 2);
        assert_eq!(clearness_bin(lo - 1e-9), k + 1);
    }
}

#[test]
fn epsilon_and_delta_by_hand() {
    // dni = 600, dhi = 150 W/m^2, sun zenith Z = 30 deg, day 172 (21 June).
    // Z = pi/6 = 0.5235988 rad; Z^3 = 0.1435476; 1.041 Z^3 = 0.1494330.
    // epsilon = ((150 + 600)/150 + 0.1494330) / (1 + 0.1494330) = 5.1494330 / 1.1494330
    //         = 4.479977 (bin 6, [2.8, 4.5)).
    // Kasten: (93.885 - 30)^-1.253 = 63.885^-1.253 = 0.0054654; x 0.15 = 0.00081981;
    //         m = 1 / (0.8660254 + 0.0008198) = 1.153608.
    // Day angle G = 2 pi 171 / 365 = 2.943629 rad: cos G = -0.980575, sin G = 0.196143,
    //         cos 2G = 0.923056, sin 2G = -0.384665;
    //         E0 = 1.00011 - 0.0335563 + 0.0002511 + 0.0006637 - 0.0000296 = 0.967443.
    // Delta = 150 x 1.153608 / (1367 x 0.967443) = 173.0412 / 1322.494 = 0.130845.
    let z = 30f64.to_radians();
    assert!((sky_clearness(150.0, 600.0, z) - 4.479977).abs() < 1e-6);
    assert!((air_mass_kasten(z) - 1.153608).abs() < 1e-6);
    assert!((eccentricity(172) - 0.967443).abs() < 1e-6);
    assert!((sky_brightness(150.0, z, 172) - 0.130845).abs() < 1e-6);
    // W = exp(0.07 x 11 - 0.075) = exp(0.695) = 2.003709 cm; diffuse efficacy of bin 6:
    // 106.42 + 3.83 x 2.003709 - 36.15 x 0.8660254 - 28.83 x ln 0.130845
    // = 106.42 + 7.674206 - 31.306818 + 58.632874 = 141.420262 lm/W; Dv = 21213.04 lx.
    assert!((precipitable_water(11.0) - 2.003709).abs() < 1e-6);
    let sky = perez("perez:dni=600,dhi=150,doy=172").at(Sun::new(z, 0.0).unwrap());
    assert_eq!(sky.bin(), 6);
    assert!((sky.diffuse_illuminance().unwrap() - 21213.04).abs() < 0.01);
}

fn perez(spec: &str) -> PerezAllWeather {
    match crate::models::Model::parse(spec).unwrap() {
        crate::models::Model::PerezAllWeather(m) => m,
        other => panic!("{other:?}"),
    }
}

#[test]
fn sky_integrates_back_to_dv() {
    let fine = Quadrature {
        zenith_panels: 64,
        azimuth_steps: 1440,
    };
    for spec in [
        "perez:epsilon=3,delta=0.2,Dv=20000",
        "perez:epsilon=1.02,delta=0.3,Dv=10000",
        "perez:epsilon=1.7,delta=0.25,Dv=15000",
        "perez:epsilon=7,delta=0.12,Dv=18000",
        "perez:dni=600,dhi=150,doy=172",
        "perez:dnv=60000,dhv=18000,doy=100",
    ] {
        let m = perez(spec);
        for sz in [0.0, 35.0, 70.0, 88.0] {
            let sky = m.at(Sun::from_degrees(sz, 40.0).unwrap());
            let dv = sky.diffuse_illuminance().unwrap();
            let lz = sky.zenith_luminance().unwrap();
            // Integrate the absolute luminance afresh with a finer rule.
            let sun = sky.sun();
            let got = fine.cos_weighted(0.0, |z, a| {
                let d = SkyDirection::new(z, a).unwrap();
                let (g, c) = sun.gamma_to(&d);
                lz * sky.relative_angles(z, g, c)
            });
            assert!(
                (got - dv).abs() / dv < 1e-3,
                "{spec} sun {sz}: {got} vs {dv}"
            );
            assert!(sky
                .diagnostics()
                .iter()
                .all(|d| d.kind != DiagnosticKind::NonFinite));
        }
    }
}

#[test]
fn illuminance_input_reproduces_the_irradiance_case() {
    // Take the irradiance case, convert with the model's own efficacies, and invert.
    let z = 30f64.to_radians();
    let (eps, del) = (
        sky_clearness(150.0, 600.0, z),
        sky_brightness(150.0, z, 172),
    );
    let w = precipitable_water(11.0);
    let bin = clearness_bin(eps);
    let dhv = 150.0 * diffuse_efficacy(bin, w, z, del);
    let dnv = 600.0 * direct_efficacy(bin, w, z, del);
    let (e2, d2, trouble) = indices_from_illuminance(dnv, dhv, z, 172, w);
    assert!(trouble.is_none(), "{trouble:?}");
    assert!(
        (e2 - eps).abs() < 1e-8 && (d2 - del).abs() < 1e-8,
        "{e2} {d2}"
    );
}

#[test]
fn negative_direct_efficacy_is_reported() {
    // Overcast (bin 1) with the sun 2 deg above the horizon: eq. 8 gives
    // 57.20 - 4.55 W - 2.98 exp(5.73 x 1.5359 - 5) + 117.12 Delta < 0 for Delta below ~0.9,
    // so a direct illuminance cannot be turned into an irradiance.
    let z = 88f64.to_radians();
    let w = precipitable_water(DEFAULT_DEW_POINT_C);
    assert!(direct_efficacy(1, w, z, 0.4) < 0.0);
    let sky = perez("perez:dnv=100,dhv=3000,doy=1").at(Sun::new(z, 0.0).unwrap());
    let d = sky.diagnostics();
    assert!(
        d.iter()
            .any(|d| d.kind == DiagnosticKind::FormulaOutsideRange
                && d.message.contains("not positive")),
        "{d:?}"
    );
    assert_eq!(sky.bin(), 1);
    assert!(sky.zenith_luminance().unwrap() > 0.0);
}

#[test]
fn relative_sky_has_no_luminance() {
    let sky = perez("perez:epsilon=3,delta=0.2").at(Sun::from_degrees(45.0, 0.0).unwrap());
    let s = sky.sample(&SkyDirection::from_degrees(60.0, 180.0).unwrap());
    assert!(s.luminance.is_none());
    assert!(s.relative > 0.0);
    assert!((sky.sample(&SkyDirection::ZENITH).relative - 1.0).abs() < 1e-14);
    assert!(sky.diagnostics().is_empty(), "{:?}", sky.diagnostics());
}

#[test]
fn radiance_clamps_are_optional_and_reported() {
    let sun = Sun::from_degrees(20.0, 0.0).unwrap();
    let plain = perez("perez:epsilon=1.7,delta=0.1").at(sun);
    let clamped = perez("perez:epsilon=1.7,delta=0.1,clamps=radiance").at(sun);
    assert_eq!(plain.delta_used(), 0.1);
    assert_eq!(clamped.delta_used(), 0.2);
    assert_eq!(
        clamped.coefficients(),
        coefficients(sun.zenith(), 1.7, 0.2).1
    );
    assert!(clamped
        .diagnostics()
        .iter()
        .any(|d| d.message.contains("clamps=radiance")));
    // Unclamped, bin 4 at Delta 0.1 has b > 0: the gradation diverges, and skylum says so.
    assert!(plain.coefficients().b > 0.0);
    assert!(plain
        .diagnostics()
        .iter()
        .any(|d| d.kind == DiagnosticKind::NonFinite));
    assert!(!clamped
        .diagnostics()
        .iter()
        .any(|d| d.kind == DiagnosticKind::NonFinite));
}

#[test]
fn outside_gendaylit_ranges_is_reported() {
    let sky = perez("perez:epsilon=14,delta=0.7").at(Sun::from_degrees(30.0, 0.0).unwrap());
    let n = sky
        .diagnostics()
        .iter()
        .filter(|d| d.kind == DiagnosticKind::OutsideFittedRange)
        .count();
    assert_eq!(n, 2, "{:?}", sky.diagnostics());
}

#[test]
fn bad_input_names_the_parameter_and_range() {
    let err = |s: &str| crate::models::Model::parse(s).unwrap_err().to_string();
    let e = err("perez:epsilon=0.9,delta=0.2");
    assert!(e.contains("perez:epsilon") && e.contains(">= 1"), "{e}");
    let e = err("perez:epsilon=2,delta=0");
    assert!(e.contains("perez:delta") && e.contains("> 0"), "{e}");
    let e = err("perez:dni=-5,dhi=100,doy=10");
    assert!(e.contains("perez:dni") && e.contains("0..="), "{e}");
    let e = err("perez:dni=100,dhi=-1,doy=10");
    assert!(e.contains("perez:dhi") && e.contains("> 0"), "{e}");
    // Extraterrestrial normal irradiance on day 172: 1367 x 0.967443 = 1322.5 W/m^2.
    let e = err("perez:dni=1330,dhi=100,doy=172");
    assert!(e.contains("perez:dni") && e.contains("1322.49"), "{e}");
    assert!(crate::models::Model::parse("perez:dni=1330,dhi=100,doy=3").is_ok());
    let e = err("perez:dnv=140000,dhv=100,doy=172");
    assert!(e.contains("perez:dnv") && e.contains("lx"), "{e}");
    let e = err("perez:epsilon=3,delta=0.2,dni=100");
    assert!(e.contains("describe the sky twice"), "{e}");
    let e = err("perez:dni=100,dhi=100,dhv=1000,doy=1");
    assert!(e.contains("dhv") && e.contains("dni"), "{e}");
    let e = err("perez:dni=100,dhi=100");
    assert!(e.contains("doy"), "{e}");
    let e = err("perez:dni=100,dhi=100,doy=400");
    assert!(e.contains("perez:doy") && e.contains("1..=366"), "{e}");
    let e = err("perez:dni=100,dhi=100,doy=10.5");
    assert!(e.contains("perez:doy"), "{e}");
    let e = err("perez:epsilon=3,delta=0.2,doy=10");
    assert!(e.contains("doy="), "{e}");
    let e = err("perez:dni=100,dhi=100,doy=10,Td=60");
    assert!(e.contains("perez:Td") && e.contains("-90..=40"), "{e}");
    let e = err("perez");
    assert!(e.contains("epsilon") && e.contains("dni"), "{e}");
    let e = err("perez:epsilon=3");
    assert!(e.contains("delta"), "{e}");
    let e = err("perez:epsilon=3,delta=0.2,clamps=yes");
    assert!(e.contains("none, radiance"), "{e}");
}

#[test]
fn specs_round_trip() {
    for s in [
        "perez:epsilon=3,delta=0.2",
        "perez:epsilon=3,delta=0.2,Dv=20000",
        "perez:dni=600,dhi=150,doy=172",
        "perez:dni=600,dhi=150,doy=172,Td=-3.5",
        "perez:dnv=60000,dhv=18000,doy=100,clamps=radiance",
    ] {
        let m = crate::models::Model::parse(s).unwrap();
        assert_eq!(m.spec(), s);
        assert_eq!(crate::models::Model::parse(&m.spec()).unwrap(), m);
    }
    let m =
        crate::models::Model::parse("perez:dhi=150,doy=172,dni=600,Td=11,clamps=none").unwrap();
    assert_eq!(m.spec(), "perez:dni=600,dhi=150,doy=172");
}
