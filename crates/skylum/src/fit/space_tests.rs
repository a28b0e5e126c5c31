//! The generic search recovers the parameters of model-made targets; each model's declared
//! space is consistent with its parameters.

use super::*;
use crate::angles::Sun;
use crate::models::{catalogue, fittable_names, FitLevel, Model};

fn target_of(spec: &str, sun_zenith: f64, bands: usize) -> Target {
    let sun = Sun::from_degrees(sun_zenith, 0.0).unwrap();
    let sky = Model::parse(spec).unwrap().sky(sun).unwrap();
    Target::from_sky(spec, &sky, bands)
}

fn value(spec: &str, key: &str) -> f64 {
    crate::spec::Spec::parse(spec)
        .unwrap()
        .params
        .iter()
        .find(|(k, _)| k == key)
        .unwrap_or_else(|| panic!("no {key} in {spec}"))
        .1
        .parse()
        .unwrap()
}

#[test]
fn every_declared_space_is_inside_its_models_valid_ranges() {
    assert_eq!(
        fittable_names(),
        [
            "preetham",
            "preetham-cie",
            "cie",
            "perez",
            "hosek",
            "physical",
            "physical-fast"
        ]
        .into_iter()
        .filter(|n| cfg!(feature = "hosek") || *n != "hosek")
        .collect::<Vec<_>>()
    );
    for info in catalogue() {
        let Some(space) = info.fit else { continue };
        let base = Model::parse(space.base).unwrap();
        assert_eq!(base.name(), info.name);
        for p in space.params {
            let pts = p.scan.points(p.min, p.max);
            assert_eq!(pts.first(), Some(&p.min), "{} {}", info.name, p.key);
            assert_eq!(pts.last(), Some(&p.max), "{} {}", info.name, p.key);
            assert!(
                pts.windows(2).all(|w| w[0] < w[1]),
                "{} {}",
                info.name,
                p.key
            );
        }
        // Every corner of the space is a valid model whose spec reads back to itself.
        let lows: Vec<f64> = space.params.iter().map(|p| p.min).collect();
        let highs: Vec<f64> = space.params.iter().map(|p| p.max).collect();
        for vals in [lows, highs] {
            let m = base.fitted(&vals, None).unwrap();
            assert_eq!(Model::parse(&m.spec()).unwrap(), m, "{}", m.spec());
        }
        // Outside the range of a parameter with a bounded domain: refused, naming the key.
        let wrong = base.fitted(&[], None).unwrap_err().to_string();
        assert!(wrong.contains("fitted values"), "{wrong}");
    }
    let hosek_too_hot = Model::parse("hosek:T=3,albedo=0.1").map(|m| m.fitted(&[10.5, 0.2], None));
    if let Ok(r) = hosek_too_hot {
        assert!(r.unwrap_err().to_string().contains("hosek:T"));
    }
}

#[test]
fn a_solved_level_is_written_into_the_spec() {
    let sun = Sun::from_degrees(40.0, 0.0).unwrap();
    let perez = Model::parse("perez:epsilon=3,delta=0.2").unwrap();
    let m = perez
        .fitted(
            &[3.0, 0.2],
            Some(ZenithLevel {
                luminance: 5000.0,
                sun,
            }),
        )
        .unwrap();
    // Dv is the integral of the distribution scaled to Lz = 5000 cd/m^2.
    let lz = m.sky(sun).unwrap().zenith().luminance.unwrap();
    assert!((lz - 5000.0).abs() < 5000.0 * 1e-5, "{lz} {}", m.spec());
    assert_eq!(
        Model::fit_base("cie").unwrap().info().fit.unwrap().level,
        FitLevel::Solved { key: "Lz" }
    );
}

#[cfg(feature = "hosek")]
#[test]
fn hosek_t_and_albedo_are_recovered_from_a_model_made_target() {
    let base = Model::fit_base("hosek").unwrap();
    for (t, a, z) in [(4.3, 0.25, 40.0), (7.15, 0.8, 60.0), (2.0, 0.0, 20.0)] {
        let spec = format!("hosek:T={t},albedo={a}");
        let target = target_of(&spec, z, 30);
        for m in [Measure::Absolute, Measure::Relative] {
            let f = fit_model(&target, &base, m, &Search::default()).unwrap();
            let s = f.best.model.spec();
            assert!((value(&s, "T") - t).abs() < 2e-3, "{spec} {m:?}: {s}");
            assert!((value(&s, "albedo") - a).abs() < 2e-3, "{spec} {m:?}: {s}");
            assert!(f.best.score.error < 1e-3, "{spec} {m:?}: {f:?}");
            // A runner-up, where there is one, is a worse fit elsewhere.
            if let Some(r) = &f.runner_up {
                assert!(r.score.error >= f.best.score.error, "{r:?}");
                assert_ne!(r.model, f.best.model);
            }
        }
    }
}

#[test]
fn perez_bin_delta_and_dv_are_recovered_from_a_model_made_target() {
    let base = Model::fit_base("perez").unwrap();
    // epsilon 3 lies in bin 6 (2.8..4.5), named by its lower bound.
    for (eps, bin_low, delta, z) in [
        (3.0, 2.8, 0.2, 40.0),
        (1.1, 1.065, 0.3, 30.0),
        (7.0, 6.2, 0.12, 50.0),
    ] {
        let spec = format!("perez:epsilon={eps},delta={delta},Dv=20000");
        let target = target_of(&spec, z, 30);
        let f = fit_model(&target, &base, Measure::Relative, &Search::default()).unwrap();
        let s = f.best.model.spec();
        assert_eq!(value(&s, "epsilon"), bin_low, "{spec}: {s}");
        assert!((value(&s, "delta") - delta).abs() < 1e-3, "{spec}: {s}");
        assert!(
            (value(&s, "Dv") / 20000.0 - 1.0).abs() < 1e-3,
            "{spec}: {s}"
        );
        assert!(f.best.score.error < 1e-3, "{spec}: {f:?}");
        // The runner-up is another bin, and fits worse.
        let r = f.runner_up.as_ref().expect("a runner-up of another bin");
        assert_ne!(value(&r.model.spec(), "epsilon"), bin_low);
        assert!(r.score.error > f.best.score.error);
        // The curve holds each bin once.
        assert_eq!(f.curve.len(), 8);
        // The absolute error solves the level too: the same fit.
        let a = fit_model(&target, &base, Measure::Absolute, &Search::default()).unwrap();
        assert_eq!(a.best.model, f.best.model);
    }
}

#[test]
fn the_generic_search_leaves_preetham_and_cie_as_they_were() {
    // Preetham through its declaration is fit_family with T 1..20, step 0.25, tolerance 1e-5.
    let target = target_of("cie:type=12", 40.0, 30);
    let model = |t: f64| {
        Ok(Model::Preetham(crate::models::preetham::Preetham::new(
            t,
            crate::models::preetham::CoefficientSet::Paper,
            crate::perez::PerezForm::Original,
        )?))
    };
    let direct = fit_family(
        &target,
        &Family {
            parameter: "T",
            range: (1.0, 20.0),
            scan_step: 0.25,
            tolerance: 1e-5,
            model: &model,
        },
        Measure::Relative,
        &Search::default(),
    )
    .unwrap();
    let declared = super::super::fit_preetham(
        &target,
        crate::perez::PerezForm::Original,
        Measure::Relative,
        &Search::default(),
    )
    .unwrap();
    assert_eq!(direct, declared);
    let cie = super::super::fit_cie(&target, Measure::Relative, &Search::default()).unwrap();
    assert_eq!(cie.best.model.spec(), "cie:type=12");
    assert!(cie.best.score.error < 1e-9);
    assert_eq!(cie.curve.len(), 16);
}

#[test]
fn invalid_skies_are_not_searched_unless_allowed() {
    // Perez bins 3-6 turn invalid (gradation b > 0) at small Delta: with allow_invalid the
    // search may go there, without it never returns an invalid sky.
    let base = Model::fit_base("perez").unwrap();
    let target = target_of("cie:type=1", 30.0, 20);
    let f = fit_model(&target, &base, Measure::Relative, &Search::default()).unwrap();
    let sky = f.best.model.sky(target.sun).unwrap();
    assert!(invalidity(&sky).is_none(), "{}", f.best.model.spec());
    if let Some((c, why)) = &f.invalid_better {
        assert!(c.score.error < f.best.score.error && !why.is_empty());
        let any = Search {
            allow_invalid: true,
            on_evaluation: None,
        };
        let g = fit_model(&target, &base, Measure::Relative, &any).unwrap();
        assert!(g.best.score.error <= f.best.score.error);
    }
}

#[test]
fn a_model_without_a_fit_space_or_a_bad_measure_is_refused() {
    let target = target_of("cie:type=12", 40.0, 10);
    // The target is relative only: no absolute fit.
    let e = fit_model(
        &target,
        &Model::fit_base("perez").unwrap(),
        Measure::Absolute,
        &Search::default(),
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("absolute"), "{e}");
    assert!(Model::fit_base("nope")
        .unwrap_err()
        .to_string()
        .contains("cie"));
}
