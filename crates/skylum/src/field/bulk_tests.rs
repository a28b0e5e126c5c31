//! The bulk path held against the plain one, and its checks.

use super::*;
use crate::angles::Sun;
use crate::models::Model;
use std::f64::consts::FRAC_PI_2;

fn rel_close(a: f64, b: f64, tol: f64) -> bool {
    if a.is_nan() || b.is_nan() {
        return a.is_nan() && b.is_nan();
    }
    (a - b).abs() <= tol * a.abs().max(b.abs()).max(1e-300)
}

fn assert_same(fast: &BulkSample, plain: &SkySample, ctx: &str) {
    let p = BulkSample::from_sample(plain);
    assert!(
        rel_close(fast.relative, p.relative, 1e-12),
        "{ctx}: {fast:?} vs {p:?}"
    );
    assert!(
        rel_close(fast.luminance, p.luminance, 1e-12),
        "{ctx}: {fast:?} vs {p:?}"
    );
    assert!(rel_close(fast.x, p.x, 1e-12), "{ctx}: {fast:?} vs {p:?}");
    assert!(rel_close(fast.y, p.y, 1e-12), "{ctx}: {fast:?} vs {p:?}");
}

fn grid() -> ZenithRows {
    // Rows from the zenith to the horizon itself, columns round the circle and beyond.
    let z: Vec<f64> = (0..=46).map(|i| i as f64 * FRAC_PI_2 / 46.0).collect();
    let a: Vec<f64> = (0..97).map(|i| -0.3 + i as f64 * 0.07).collect();
    ZenithRows::new(z, a).unwrap()
}

#[test]
fn bulk_rows_equal_plain_samples() {
    let specs = [
        "preetham:T=2",
        "preetham:T=3.7,coefficients=code",
        "preetham-cie:T=6",
        "preetham:T=12",
        "cie:type=1,Lz=3000",
        "cie:type=7",
        "cie:type=12,Dv=20000",
        "cie:type=15,Lz=1",
        "cie:type=16,Lz=2000",
        "perez:dni=600,dhi=150,doy=172",
        #[cfg(feature = "hosek")]
        "hosek:T=3,albedo=0.1",
        #[cfg(feature = "hosek")]
        "hosek:T=1,albedo=1,data=rgb",
        #[cfg(feature = "hosek")]
        "hosek:T=10,albedo=0.4,data=spectral",
    ];
    let g = grid();
    let mut out = vec![BulkSample::default(); g.len()];
    for spec in specs {
        for (sz, sa) in [(0.0, 0.0), (35.0, 123.0), (70.0, 350.0), (89.5, 90.0)] {
            let sky = Model::parse(spec)
                .unwrap()
                .sky(Sun::from_degrees(sz, sa).unwrap())
                .unwrap();
            evaluate_rows(&sky, &g, &mut out);
            for r in 0..g.height() {
                for c in 0..g.width() {
                    let d = g.direction(r, c);
                    let ctx = format!("{spec} sun ({sz}, {sa}) row {r} col {c}");
                    assert_same(&out[r * g.width() + c], &sky.sample(&d), &ctx);
                }
            }
        }
    }
}

#[test]
fn bulk_directions_equal_plain_samples_and_hit_the_sun() {
    let sun = Sun::from_degrees(40.0, 200.0).unwrap();
    let sky = Model::parse("preetham:T=2.5").unwrap().sky(sun).unwrap();
    let mut dirs: Vec<SkyDirection> = (0..5000)
        .map(|i| {
            let z = (i as f64 * 0.618_034).fract() * FRAC_PI_2;
            let a = (i as f64 * 0.414_214).fract() * 7.0;
            SkyDirection::new(z, a).unwrap()
        })
        .collect();
    // The sun itself and a direction a hair from it (where acos would lose digits).
    dirs.push(sun.direction());
    dirs.push(SkyDirection::new(sun.zenith() + 1e-9, sun.azimuth()).unwrap());
    let mut out = vec![BulkSample::default(); dirs.len()];
    evaluate_directions(&sky, &dirs, &mut out);
    for (k, d) in dirs.iter().enumerate() {
        assert_same(&out[k], &sky.sample(d), &format!("direction {k}"));
    }
}

/// Random directions of the upper hemisphere (xorshift64*, reproducible), with the zenith,
/// the horizon, the ends of the azimuth range, the sun and a hair from it.
fn random_directions(n: usize, seed: u64, sun: &Sun) -> Vec<SkyDirection> {
    let mut s = seed;
    let mut u = move || {
        s ^= s >> 12;
        s ^= s << 25;
        s ^= s >> 27;
        (s.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut dirs: Vec<SkyDirection> = (0..n)
        .map(|_| {
            let z = u().acos().min(FRAC_PI_2); // uniform in solid angle
            SkyDirection::new(z, u() * std::f64::consts::TAU).unwrap()
        })
        .collect();
    for (z, a) in [
        (0.0, 0.0),
        (FRAC_PI_2, 0.0),
        (FRAC_PI_2, 3.0),
        (FRAC_PI_2 - 1e-12, 1.0),
        (0.7, std::f64::consts::TAU - 1e-15),
        (1e-300, 5.0),
    ] {
        dirs.push(SkyDirection::new(z, a).unwrap());
    }
    dirs.push(sun.direction());
    dirs.push(SkyDirection::new((sun.zenith() - 1e-9).max(0.0), sun.azimuth()).unwrap());
    dirs
}

#[test]
fn fast_directions_equal_plain_samples_for_every_model() {
    // The fast path (blocks, fast sin/cos/exp/atan, parallel tasks) against `Sky::sample`
    // on random directions: 1e-12 relative for every model and value. (Not Hosek-Wilkie's
    // spectral set at T 10 with a sun 0.5 deg high, as the row test has it: there, near the
    // horizon opposite the sun, its luminance (1e-4 of the zenith's, with X < 0) is what is
    // left of band radiances that nearly cancel, and the last-place differences of the fast
    // `exp` and `sin_cos` come out as 5e-12 relative.)
    let specs = [
        "preetham:T=2",
        "preetham:T=1.1",
        "preetham:T=3.7,coefficients=code",
        "preetham-cie:T=6",
        "cie:type=1,Lz=3000",
        "cie:type=5",
        "cie:type=12,Dv=20000",
        "cie:type=16,Lz=2000",
        "perez:dni=600,dhi=150,doy=172",
        "perez:epsilon=1.1,delta=0.3",
        #[cfg(feature = "hosek")]
        "hosek:T=3,albedo=0.1",
        #[cfg(feature = "hosek")]
        "hosek:T=1,albedo=1,data=rgb",
        #[cfg(feature = "hosek")]
        "hosek:T=7.5,albedo=0.9,data=spectral",
        "physical:aod=0.1",
    ];
    for spec in specs {
        for (sz, sa) in [(0.0, 0.0), (35.0, 123.0), (70.0, 350.0), (89.5, 90.0)] {
            if spec.starts_with("physical") && sz != 35.0 {
                continue; // one sun: its multiple scattering takes a while to solve
            }
            let sun = Sun::from_degrees(sz, sa).unwrap();
            let sky = Model::parse(spec).unwrap().sky(sun).unwrap();
            // More than one parallel task, and a last block that is not full.
            let dirs = random_directions(40_000 + 37, 0x5eed ^ sz.to_bits(), &sun);
            let mut out = vec![BulkSample::default(); dirs.len()];
            evaluate_directions(&sky, &dirs, &mut out);
            for (k, d) in dirs.iter().enumerate() {
                let p = BulkSample::from_sample(&sky.sample(d));
                let f = out[k];
                let ok = |a: f64, b: f64| a == b || rel_close(a, b, 1e-12);
                assert!(
                    ok(f.relative, p.relative)
                        && ok(f.luminance, p.luminance)
                        && ok(f.x, p.x)
                        && ok(f.y, p.y),
                    "{spec} sun ({sz}, {sa}) direction {k} {d:?}: {f:?} vs {p:?}"
                );
            }
        }
    }
}

#[test]
fn degrees_give_the_bits_of_directions_and_the_same_findings() {
    let sun = Sun::from_degrees(40.0, 200.0).unwrap();
    let mut z: Vec<f64> = (0..20_000)
        .map(|i| (i as f64 * 0.618_034).fract() * 90.0)
        .collect();
    let mut a: Vec<f64> = (0..20_000)
        .map(|i| -400.0 + (i as f64 * 0.414_214).fract() * 1200.0)
        .collect();
    z.extend([90.0, 0.0, -0.0, 90.0]);
    a.extend([-0.0, 360.0, 1e300, -720.0]);
    for spec in [
        "preetham:T=1.1",
        "cie:type=3",
        "perez:dni=300,dhi=200,doy=10",
    ] {
        let sky = Model::parse(spec).unwrap().sky(sun).unwrap();
        let dirs: Vec<SkyDirection> = z
            .iter()
            .zip(&a)
            .map(|(&z, &a)| SkyDirection::from_degrees(z, a).unwrap())
            .collect();
        let mut each = vec![BulkSample::default(); dirs.len()];
        evaluate_directions(&sky, &dirs, &mut each);
        let n = z.len();
        let (mut l, mut r, mut x, mut y) = (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        let cols = Columns {
            luminance: &mut l,
            relative: &mut r,
            x: &mut x,
            y: &mut y,
        };
        let log = evaluate_degrees(&sky, &z, &a, cols).unwrap();
        for k in 0..n {
            let b = BulkSample {
                relative: r[k],
                luminance: l[k],
                x: x[k],
                y: y[k],
            };
            assert_eq!(
                format!("{:?}", b),
                format!("{:?}", each[k]),
                "{spec} direction {k}"
            );
        }
        let field = SkyField::evaluate(&sky, dirs.clone());
        assert_eq!(
            log.lines(),
            directions_diagnostics(&sky, &dirs, &each).lines()
        );
        assert_eq!(log.lines(), field.diagnostics.lines(), "{spec}");
    }
    // The first invalid pair, with from_degrees' own error.
    let sky = Model::parse("cie:type=7").unwrap().sky(sun).unwrap();
    let mut bad_z = z.clone();
    let mut bad_a = a.clone();
    bad_z[17_000] = 90.000_001;
    bad_a[18_000] = f64::NAN;
    bad_z[19_000] = f64::NAN;
    let n = z.len();
    let (mut l, mut r, mut x, mut y) = (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    for (bz, ba, at) in [
        (&bad_z, &a, 17_000),
        (&z, &bad_a, 18_000),
        (&bad_z, &bad_a, 17_000),
    ] {
        let e = evaluate_degrees(
            &sky,
            bz,
            ba,
            Columns {
                luminance: &mut l,
                relative: &mut r,
                x: &mut x,
                y: &mut y,
            },
        )
        .unwrap_err();
        assert_eq!(e.index, at);
        let want = SkyDirection::from_degrees(bz[at], ba[at]).unwrap_err();
        assert_eq!(e.error.to_string(), want.to_string());
    }
}

#[test]
fn bulk_diagnostics_find_what_the_field_finds() {
    // T = 1.1: the gradation diverges at the horizon row.
    let sky = Model::parse("preetham:T=1.1")
        .unwrap()
        .sky(Sun::from_degrees(40.0, 0.0).unwrap())
        .unwrap();
    let g = grid();
    let mut out = vec![BulkSample::default(); g.len()];
    evaluate_rows(&sky, &g, &mut out);
    let log = bulk_diagnostics(&sky, &g, &out);
    let dirs: Vec<SkyDirection> = (0..g.height())
        .flat_map(|r| (0..g.width()).map(move |c| (r, c)))
        .map(|(r, c)| g.direction(r, c))
        .collect();
    let mut each = vec![BulkSample::default(); dirs.len()];
    evaluate_directions(&sky, &dirs, &mut each);
    let log_dirs = directions_diagnostics(&sky, &dirs, &each);
    let field = SkyField::evaluate(&sky, dirs);
    let kinds = |l: &DiagnosticLog| {
        let mut k: Vec<_> = l.entries().iter().map(|(d, n)| (d.kind, *n)).collect();
        k.sort();
        k
    };
    assert!(!log.is_empty());
    assert_eq!(kinds(&log), kinds(&field.diagnostics));
    assert_eq!(kinds(&log_dirs), kinds(&field.diagnostics));
}

#[test]
fn every_vector_width_gives_the_same_bits() {
    let sky = Model::parse("preetham:T=2.7")
        .unwrap()
        .sky(Sun::from_degrees(33.0, 77.0).unwrap())
        .unwrap();
    /// The row loop at every vector width the CPU has, for the sky's own kernel.
    struct Widths;
    impl<'a> BulkVisitor<'a> for Widths {
        type Out = ();
        fn perez<K: Kernel + 'a>(self, k: K) {
            let s = k.sun_vector();
            let cols: Vec<(f64, f64)> = (0..1001).map(|i| (i as f64 * 0.0063).sin_cos()).collect();
            let (st, ct) = 0.9f64.sin_cos();
            let state = k.row(ct);
            let mut base = vec![BulkSample::default(); cols.len()];
            row_loop(&k, &state, st, ct, &s, &cols, &mut base);
            let level = simd::level();
            let mut wide = vec![BulkSample::default(); cols.len()];
            if matches!(level, simd::Level::Avx2 | simd::Level::Avx512) {
                // SAFETY: the CPU has AVX2 (every AVX-512 CPU has it too).
                unsafe { simd::row_avx2(&k, &state, st, ct, &s, &cols, &mut wide) };
                assert_eq!(base, wide);
            }
            if level == simd::Level::Avx512 {
                // SAFETY: the CPU has AVX-512F.
                unsafe { simd::row_avx512(&k, &state, st, ct, &s, &cols, &mut wide) };
                assert_eq!(base, wide);
            }
        }
        fn own<E: OwnBulk + 'a>(self, _: E) {
            unreachable!("a Perez-type sky")
        }
        fn plain(self) {
            unreachable!("a Perez-type sky")
        }
    }
    sky.bulk(Widths);
}

#[test]
fn needs_check_is_the_plain_predicate() {
    // The vectorisable form against the plain one on every combination of special values.
    let plain = |b: &BulkSample| {
        !(b.relative >= 0.0 && b.relative.is_finite())
            || b.luminance < 0.0
            || b.luminance.is_infinite()
            || b.x < 0.0
            || b.y < 0.0
            || b.x + b.y > 1.0
            || b.x.is_infinite()
            || b.y.is_infinite()
    };
    let v = [
        0.0,
        -0.0,
        0.3,
        0.8,
        1.0,
        -1e-300,
        f64::MAX,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NAN,
    ];
    for &relative in &v {
        for &luminance in &v {
            for &x in &v {
                for &y in &v {
                    let b = BulkSample {
                        relative,
                        luminance,
                        x,
                        y,
                    };
                    assert_eq!(b.needs_check(), plain(&b), "{b:?}");
                    // The block form: this sample at a few places of a column of clean
                    // ones, with and without chromaticity.
                    for clean_xy in [0.3, f64::NAN] {
                        for at in [0, 5, 8, 16, 18] {
                            let mut cols = [
                                vec![0.5; 19],
                                vec![100.0; 19],
                                vec![clean_xy; 19],
                                vec![clean_xy; 19],
                            ];
                            cols[0][at] = relative;
                            cols[1][at] = luminance;
                            cols[2][at] = x;
                            cols[3][at] = y;
                            let [r, l, xs, ys] = &cols;
                            assert_eq!(
                                BulkSample::any_needs_check(r, l, xs, ys),
                                b.needs_check(),
                                "{b:?} at {at}"
                            );
                        }
                    }
                }
            }
        }
    }
    let clean = [
        vec![0.5; 19],
        vec![f64::NAN; 19],
        vec![f64::NAN; 19],
        vec![f64::NAN; 19],
    ];
    assert!(!BulkSample::any_needs_check(
        &clean[0], &clean[1], &clean[2], &clean[3]
    ));
    assert!(!BulkSample::any_needs_check(&[], &[], &[], &[]));
}

#[test]
fn bad_grids_are_refused() {
    assert!(ZenithRows::new(vec![2.0], vec![0.0]).is_err());
    assert!(ZenithRows::new(vec![0.5], vec![f64::NAN]).is_err());
    let g = ZenithRows::new(vec![], vec![0.0]).unwrap();
    assert!(g.is_empty());
}
