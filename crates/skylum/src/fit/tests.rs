//! Tests of the fits: noise-free and noisy targets of known parameters, measures, validity.

use super::*;

/// splitmix64 (Steele, Lea & Flood 2014): a seeded generator for reproducible noise.
struct Rng(u64);
impl Rng {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    fn uniform(&mut self) -> f64 {
        ((self.next_u64() >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }
    /// Standard normal by Box-Muller.
    fn normal(&mut self) -> f64 {
        let (u, v) = (self.uniform(), self.uniform());
        (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
    }
}

fn noisy(mut t: Target, sigma: f64, seed: u64) -> Target {
    let mut rng = Rng(seed);
    for l in &mut t.luminance {
        *l *= (sigma * rng.normal()).exp();
    }
    t
}

fn sky(spec: &str, z: f64, a: f64) -> Sky {
    Model::parse(spec)
        .unwrap()
        .sky(Sun::from_degrees(z, a).unwrap())
        .unwrap()
}

fn turbidity(f: &Fit) -> f64 {
    match &f.best.model {
        Model::Preetham(p) => p.turbidity(),
        _ => panic!("not Preetham"),
    }
}

#[test]
fn recovers_preetham_turbidity_exactly_and_with_noise() {
    for (t_true, z) in [(2.41, 30.0), (4.7, 55.0), (3.5, 70.0), (8.0, 20.0)] {
        let spec = format!("preetham:T={t_true}");
        let target = Target::from_sky("synthetic", &sky(&spec, z, 120.0), 60);
        for measure in [Measure::Absolute, Measure::Relative, Measure::Zenith] {
            let f =
                fit_preetham(&target, PerezForm::Original, measure, &Search::default()).unwrap();
            assert!((turbidity(&f) - t_true).abs() < 1e-3, "{measure:?} {f:?}");
            assert!(f.best.score.error < 1e-6);
        }
        // 2 % log-normal noise, seeded, on 14 400 directions: the optimum moves by a few
        // thousandths in T inside the fitted range 2..6. (At T = 8 the shape alone pins T
        // only to about 0.015 at this noise, so that case is checked without noise.)
        if t_true > 6.0 {
            continue;
        }
        let n = noisy(target.clone(), 0.02, 7 + t_true as u64);
        for measure in [Measure::Absolute, Measure::Relative] {
            let f = fit_preetham(&n, PerezForm::Original, measure, &Search::default()).unwrap();
            assert!(
                (turbidity(&f) - t_true).abs() < 0.01,
                "{measure:?} T {}",
                turbidity(&f)
            );
            assert!((f.best.score.error - 0.02).abs() < 0.002, "{f:?}");
        }
    }
}

#[test]
fn recovers_preetham_cie_form_too() {
    let target = Target::from_sky("s", &sky("preetham-cie:T=3.3", 40.0, 0.0), 30);
    let f = fit_preetham(
        &target,
        PerezForm::Cie2003,
        Measure::Absolute,
        &Search::default(),
    )
    .unwrap();
    assert!((turbidity(&f) - 3.3).abs() < 1e-3);
    assert_eq!(f.best.model.name(), "preetham-cie");
}

#[test]
fn recovers_the_cie_type_and_lz_with_and_without_noise() {
    for (ty, z) in [
        (1u8, 30.0),
        (5, 45.0),
        (7, 50.0),
        (12, 35.0),
        (13, 60.0),
        (16, 40.0),
    ] {
        let spec = format!("cie:type={ty},Lz=4321");
        let target = Target::from_sky("s", &sky(&spec, z, 200.0), 40);
        let f = fit_cie(&target, Measure::Absolute, &Search::default()).unwrap();
        assert_eq!(f.best.model.spec(), spec, "{f:?}");
        assert!(f.best.score.error < 1e-9);
        assert!(f.runner_up.as_ref().unwrap().score.error > 1e-3);
        let n = noisy(target, 0.05, ty as u64);
        let f = fit_cie(&n, Measure::Relative, &Search::default()).unwrap();
        match &f.best.model {
            Model::Cie(c) => assert_eq!(c.sky_type().number, ty, "{f:?}"),
            _ => unreachable!(),
        }
    }
}

#[test]
fn relative_targets_refuse_the_absolute_error() {
    let target = Target::from_sky("s", &sky("cie:type=12", 30.0, 0.0), 20);
    assert!(!target.absolute);
    assert!(fit_preetham(
        &target,
        PerezForm::Original,
        Measure::Absolute,
        &Search::default()
    )
    .is_err());
    let f = fit_cie(&target, Measure::Relative, &Search::default()).unwrap();
    assert_eq!(f.best.model.spec(), "cie:type=12");
}

#[test]
fn score_scale_is_the_log_mean() {
    let target = Target::from_sky("s", &sky("cie:type=3,Lz=1000", 30.0, 0.0), 20);
    let other = sky("cie:type=3,Lz=250", 30.0, 0.0);
    let s = score(&target, &other, Measure::Relative);
    assert!((s.scale - 4.0).abs() < 1e-12 && s.error < 1e-12, "{s:?}");
    let s = score(&target, &other, Measure::Absolute);
    assert!((s.error - 4f64.ln()).abs() < 1e-12);
    let r = residuals(&target, &other, Measure::Absolute);
    assert!(r.iter().all(|v| (v - 4f64.ln()).abs() < 1e-12));
}

#[test]
fn zenith_error_against_cie_12_follows_the_review() {
    // Zotti et al. 2007 compare relative maps (each sky divided by its zenith): against CIE
    // type 12 the best Preetham T is then about 3.0 / 2.7 / 2.5 / 2.35 / 2.25 / 2.2 at sun
    // zenith 20..70 deg, where the free-scale error gives 2.57 ... 2.19.
    let expect = [3.0, 2.7, 2.5, 2.35, 2.25, 2.2];
    let mut free = Vec::new();
    for (k, z) in [20.0, 30.0, 40.0, 50.0, 60.0, 70.0].iter().enumerate() {
        let target = Target::from_sky("cie12", &sky("cie:type=12", *z, 0.0), 60);
        let f = fit_preetham(
            &target,
            PerezForm::Original,
            Measure::Zenith,
            &Search::default(),
        )
        .unwrap();
        let r = fit_preetham(
            &target,
            PerezForm::Original,
            Measure::Relative,
            &Search::default(),
        )
        .unwrap();
        assert!(
            (turbidity(&f) - expect[k]).abs() < 0.06,
            "z {z}: {}",
            turbidity(&f)
        );
        free.push(turbidity(&r));
    }
    assert!(
        (free[0] - 2.57).abs() < 0.02 && (free[5] - 2.19).abs() < 0.02,
        "{free:?}"
    );
}

#[test]
fn the_valid_domain_is_searched_by_default() {
    // A target made by Preetham T = 1.05 at sun zenith 30 deg (where B > 0: the gradation
    // diverges): the default search stays in the valid domain and says the invalid region
    // fits better; --allow-invalid finds T = 1.05 again.
    let s = sky("preetham:T=1.05", 30.0, 0.0);
    assert!(invalidity(&s).is_some());
    let target = Target::from_sky("low", &s, 40);
    let f = fit_preetham(
        &target,
        PerezForm::Original,
        Measure::Absolute,
        &Search::default(),
    )
    .unwrap();
    let best = f.best.model.sky(target.sun).unwrap();
    assert!(invalidity(&best).is_none(), "{:?}", f.best.model.spec());
    let (better, why) = f
        .invalid_better
        .clone()
        .expect("the invalid region fits better");
    assert!(better.score.error < f.best.score.error && !why.is_empty());
    let all = fit_preetham(
        &target,
        PerezForm::Original,
        Measure::Absolute,
        &Search {
            allow_invalid: true,
            ..Search::default()
        },
    )
    .unwrap();
    assert!((turbidity(&all) - 1.05).abs() < 1e-3, "{all:?}");
    assert!(all.invalid_better.is_none());
    // A valid target: no runner-up at an end of the range (T = 1 or 20), and none that
    // repeats the best.
    let target = Target::from_sky("t", &sky("preetham:T=3", 40.0, 0.0), 30);
    for m in [Measure::Relative, Measure::Absolute, Measure::Zenith] {
        let f = fit_preetham(&target, PerezForm::Original, m, &Search::default()).unwrap();
        if let Some(r) = &f.runner_up {
            let t = match &r.model {
                Model::Preetham(p) => p.turbidity(),
                _ => unreachable!(),
            };
            assert!(t > 1.0 && t < 20.0 && (t - 3.0).abs() > 1e-3, "{m:?} {t}");
        }
    }
}

#[test]
fn strided_scan_gives_the_full_result() {
    // 250 bands = 250 000 directions: scanned on a strided subset, refined on all; the same
    // T as the full search to the printed precision.
    let target = Target::from_sky("big", &sky("cie:type=11,Lz=6000", 45.0, 0.0), 250);
    assert!(target.directions.len() > SCAN_DIRECTIONS);
    let count = std::sync::atomic::AtomicUsize::new(0);
    let tick = || {
        count.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    };
    let search = Search {
        allow_invalid: false,
        on_evaluation: Some(&tick),
    };
    let f = fit_preetham(&target, PerezForm::Original, Measure::Relative, &search).unwrap();
    let small = Target::from_sky("small", &sky("cie:type=11,Lz=6000", 45.0, 0.0), 248);
    let g = fit_preetham(
        &small,
        PerezForm::Original,
        Measure::Relative,
        &Search::default(),
    )
    .unwrap();
    assert!(
        (turbidity(&f) - turbidity(&g)).abs() < 2e-3,
        "{} {}",
        turbidity(&f),
        turbidity(&g)
    );
    // Far fewer full evaluations than the 77-point scan plus the refinement.
    let n = count.load(std::sync::atomic::Ordering::Relaxed);
    assert!(n < 45, "{n} full evaluations");
}

#[test]
fn golden_section_finds_a_parabola_minimum() {
    let x = golden(0.0, 3.0, 1e-9, |x| (x - 1.234).powi(2));
    assert!((x - 1.234).abs() < 1e-8);
    assert_eq!(round_sig(4321.0004, 6), 4321.0);
}
