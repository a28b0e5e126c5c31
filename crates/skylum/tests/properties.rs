//! Property tests of the Preetham model: symmetry about the solar meridian, relative luminance 1
//! at the zenith, and continuity in every parameter.

use proptest::prelude::*;
use skylum::angles::{SkyDirection, Sun};
use skylum::models::preetham::{CoefficientSet, Preetham};
use skylum::perez::PerezForm;

fn model(t: f64, cie: bool) -> Preetham {
    let form = if cie {
        PerezForm::Cie2003
    } else {
        PerezForm::Original
    };
    Preetham::new(t, CoefficientSet::Paper, form).unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn symmetric_about_the_solar_meridian(
        t in 1.0f64..20.0, sz in 0.0f64..90.0, sa in 0.0f64..360.0,
        vz in 0.0f64..89.9, dphi in 0.0f64..180.0, cie in any::<bool>(),
    ) {
        let sky = model(t, cie).at(Sun::from_degrees(sz, sa).unwrap());
        let left = sky.sample(&SkyDirection::from_degrees(vz, sa + dphi).unwrap());
        let right = sky.sample(&SkyDirection::from_degrees(vz, sa - dphi).unwrap());
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * a.abs().max(b.abs()).max(1e-12);
        prop_assert!(close(left.relative, right.relative), "{} vs {}", left.relative, right.relative);
        let (lc, rc) = (left.chromaticity.unwrap(), right.chromaticity.unwrap());
        prop_assert!(close(lc[0], rc[0]) && close(lc[1], rc[1]));
    }

    #[test]
    fn relative_luminance_is_one_at_the_zenith(
        t in 1.0f64..20.0, sz in 0.0f64..90.0, sa in -720.0f64..720.0, cie in any::<bool>(),
    ) {
        let sky = model(t, cie).at(Sun::from_degrees(sz, sa).unwrap());
        let z = sky.sample(&SkyDirection::ZENITH);
        prop_assert!((z.relative - 1.0).abs() < 1e-12, "{}", z.relative);
        prop_assert!((z.luminance.unwrap() - sky.zenith_luminance()).abs()
            <= 1e-12 * sky.zenith_luminance().abs());
    }

    #[test]
    fn continuous_in_every_parameter(
        t in 2.0f64..9.0, sz in 1.0f64..85.0, vz in 1.0f64..85.0, va in 0.0f64..360.0,
    ) {
        // A step of 1e-7 in any input moves the luminance by a relative amount of the same order.
        let h = 1e-7;
        let eval = |t: f64, sz: f64, vz: f64, va: f64| {
            model(t, false)
                .at(Sun::from_degrees(sz, 0.0).unwrap())
                .sample(&SkyDirection::from_degrees(vz, va).unwrap())
                .luminance
                .unwrap()
        };
        let base = eval(t, sz, vz, va);
        for moved in [eval(t + h, sz, vz, va), eval(t, sz + h, vz, va),
                      eval(t, sz, vz + h, va), eval(t, sz, vz, va + h)] {
            prop_assert!((moved - base).abs() <= 1e-4 * base.abs().max(1.0),
                "{base} -> {moved}");
        }
    }
}

#[test]
fn preetham_cie_differs_from_preetham_but_agrees_at_the_zenith() {
    let sun = Sun::from_degrees(45.0, 0.0).unwrap();
    let a = model(3.0, false).at(sun);
    let b = model(3.0, true).at(sun);
    let d = SkyDirection::from_degrees(60.0, 20.0).unwrap();
    assert!((a.sample(&d).relative - b.sample(&d).relative).abs() > 1e-3);
    assert_eq!(a.zenith_luminance(), b.zenith_luminance());
}

mod cie {
    use proptest::prelude::*;
    use skylum::angles::{SkyDirection, Sun};
    use skylum::models::cie::{Cie, ZenithSource};

    fn sky(t: u8, sz: f64, sa: f64) -> skylum::models::cie::CieSky {
        Cie::new(t, ZenithSource::Relative, 133.8)
            .unwrap()
            .at(Sun::from_degrees(sz, sa).unwrap())
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(256))]

        #[test]
        fn one_at_the_zenith(t in 1u8..=16, sz in 0.0f64..=90.0, sa in 0.0f64..360.0) {
            let r = sky(t, sz, sa).sample(&SkyDirection::ZENITH).relative;
            prop_assert!((r - 1.0).abs() < 1e-12, "type {t}: {r}");
        }

        #[test]
        fn symmetric_about_the_solar_meridian(
            t in 1u8..=16, sz in 0.0f64..=90.0, sa in 0.0f64..360.0,
            vz in 0.0f64..=90.0, dphi in 0.0f64..=180.0,
        ) {
            let s = sky(t, sz, sa);
            let l = s.sample(&SkyDirection::from_degrees(vz, sa + dphi).unwrap()).relative;
            let r = s.sample(&SkyDirection::from_degrees(vz, sa - dphi).unwrap()).relative;
            prop_assert!((l - r).abs() <= 1e-9 * l.abs().max(1e-12), "type {t}: {l} vs {r}");
        }

        #[test]
        fn azimuthally_uniform_types(
            ti in 0usize..4, sz in 0.0f64..=90.0, vz in 0.0f64..=90.0,
            a in 0.0f64..360.0, b in 0.0f64..360.0,
        ) {
            let t = [1u8, 3, 5, 16][ti];
            let s = sky(t, sz, 0.0);
            let x = s.sample(&SkyDirection::from_degrees(vz, a).unwrap()).relative;
            let y = s.sample(&SkyDirection::from_degrees(vz, b).unwrap()).relative;
            prop_assert!((x - y).abs() <= 1e-12 * x.abs(), "type {t}: {x} vs {y}");
        }

        #[test]
        fn positive_everywhere(t in 1u8..=16, sz in 0.0f64..=90.0, vz in 0.0f64..=90.0, a in 0.0f64..360.0) {
            let r = sky(t, sz, 0.0).sample(&SkyDirection::from_degrees(vz, a).unwrap()).relative;
            prop_assert!(r > 0.0 && r.is_finite());
        }
    }
}
