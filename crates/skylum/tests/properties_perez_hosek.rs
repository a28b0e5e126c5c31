//! Property tests of the Perez all-weather and Hosek-Wilkie models: symmetry about the solar
//! meridian and relative luminance 1 at the zenith, through the common `Model`/`Sky` interface.

use proptest::prelude::*;
use skylum::angles::{SkyDirection, Sun};
use skylum::models::Model;

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * a.abs().max(b.abs()).max(1e-12)
}

mod perez {
    use super::*;

    fn spec(eps: f64, delta: f64, clamps: bool) -> String {
        format!(
            "perez:epsilon={eps},delta={delta}{}",
            if clamps { ",clamps=radiance" } else { "" }
        )
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(256))]

        #[test]
        fn symmetric_about_the_solar_meridian(
            eps in 1.0f64..14.0, delta in 0.01f64..0.6, clamps in any::<bool>(),
            sz in 0.0f64..=90.0, sa in 0.0f64..360.0, vz in 0.0f64..89.9, dphi in 0.0f64..=180.0,
        ) {
            let sky = Model::parse(&spec(eps, delta, clamps)).unwrap()
                .sky(Sun::from_degrees(sz, sa).unwrap()).unwrap();
            let l = sky.sample(&SkyDirection::from_degrees(vz, sa + dphi).unwrap()).relative;
            let r = sky.sample(&SkyDirection::from_degrees(vz, sa - dphi).unwrap()).relative;
            prop_assert!(close(l, r, 1e-9), "{l} vs {r}");
        }

        #[test]
        fn one_at_the_zenith(
            eps in 1.0f64..14.0, delta in 0.01f64..0.6, clamps in any::<bool>(),
            sz in 0.0f64..=90.0, sa in -720.0f64..720.0,
        ) {
            let sky = Model::parse(&spec(eps, delta, clamps)).unwrap()
                .sky(Sun::from_degrees(sz, sa).unwrap()).unwrap();
            let z = sky.zenith();
            prop_assert!((z.relative - 1.0).abs() < 1e-12, "{}", z.relative);
            prop_assert!(z.luminance.is_none());
        }

        #[test]
        fn irradiance_skies_are_symmetric_and_absolute(
            dni in 0.0f64..1000.0, dhi in 20.0f64..500.0, doy in 1u16..=365,
            sz in 0.0f64..=85.0, vz in 0.0f64..89.0, dphi in 0.0f64..=180.0,
        ) {
            let sky = Model::parse(&format!("perez:dni={dni},dhi={dhi},doy={doy}")).unwrap()
                .sky(Sun::from_degrees(sz, 100.0).unwrap()).unwrap();
            let l = sky.sample(&SkyDirection::from_degrees(vz, 100.0 + dphi).unwrap());
            let r = sky.sample(&SkyDirection::from_degrees(vz, 100.0 - dphi).unwrap());
            prop_assert!(close(l.relative, r.relative, 1e-9));
            let z = sky.zenith();
            prop_assert!((z.relative - 1.0).abs() < 1e-12);
            prop_assert!(z.luminance.is_some());
        }
    }
}

#[cfg(feature = "hosek")]
mod hosek {
    use super::*;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(256))]

        #[test]
        fn symmetric_about_the_solar_meridian(
            t in 1.0f64..=10.0, albedo in 0.0f64..=1.0,
            sz in 0.0f64..=90.0, sa in 0.0f64..360.0, vz in 0.0f64..=90.0, dphi in 0.0f64..=180.0,
        ) {
            let sky = Model::parse(&format!("hosek:T={t},albedo={albedo}")).unwrap()
                .sky(Sun::from_degrees(sz, sa).unwrap()).unwrap();
            let l = sky.sample(&SkyDirection::from_degrees(vz, sa + dphi).unwrap());
            let r = sky.sample(&SkyDirection::from_degrees(vz, sa - dphi).unwrap());
            // f32 evaluation of gamma: the two sides agree to f32 precision.
            prop_assert!(close(l.relative, r.relative, 1e-5), "{} vs {}", l.relative, r.relative);
            let (lc, rc) = (l.chromaticity.unwrap(), r.chromaticity.unwrap());
            prop_assert!(close(lc[0], rc[0], 1e-5) && close(lc[1], rc[1], 1e-5));
        }

        #[test]
        fn one_at_the_zenith_and_positive(
            t in 1.0f64..=10.0, albedo in 0.0f64..=1.0, sz in 0.0f64..=90.0, sa in 0.0f64..360.0,
        ) {
            let sky = Model::parse(&format!("hosek:T={t},albedo={albedo}")).unwrap()
                .sky(Sun::from_degrees(sz, sa).unwrap()).unwrap();
            let z = sky.zenith();
            prop_assert!((z.relative - 1.0).abs() < 1e-12, "{}", z.relative);
            prop_assert!(z.luminance.unwrap() > 0.0);
            prop_assert!(sky.diagnostics().is_empty());
        }
    }
}

#[test]
fn perez_and_hosek_specs_round_trip_through_the_interface() {
    let mut specs = vec![
        "perez:epsilon=3,delta=0.2",
        "perez:epsilon=3,delta=0.2,Dv=20000",
        "perez:dni=600,dhi=150,doy=172",
        "perez:dnv=60000,dhv=18000,doy=100,Td=5",
    ];
    if cfg!(feature = "hosek") {
        specs.push("hosek:T=3,albedo=0.1");
    }
    for s in specs {
        let m = Model::parse(s).unwrap();
        assert_eq!(m.spec(), s);
        assert_eq!(Model::parse(&m.spec()).unwrap(), m);
        assert!(m.info().name == m.name());
    }
}

#[cfg(not(feature = "hosek"))]
#[test]
fn hosek_without_the_feature_says_so() {
    let e = Model::parse("hosek:T=3,albedo=0.1")
        .unwrap_err()
        .to_string();
    assert!(e.contains("feature"), "{e}");
}
