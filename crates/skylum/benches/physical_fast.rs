//! `physical-fast` (issue 20) beside Preetham and the physical sky, in the same run:
//!
//! - luminance and chromaticity of a 2048 x 512 grid through the bulk path (every core), for
//!   physical-fast, Preetham and Hosek-Wilkie (the analytic skies) and physical (its tables
//!   ready);
//! - a sky from a new spec (parse, then the sky for a sun): physical-fast high and near the
//!   horizon (4 sun nodes there), against Preetham's;
//! - the spectral radiance of 10^6 directions at 41 wavelengths (380..780:10, what `eval
//!   --spectral` computes), on every core, physical-fast's own bands.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use skylum::angles::{SkyDirection, Sun};
use skylum::field::{evaluate_rows, BulkSample, ZenithRows};
use skylum::models::Model;
use std::f64::consts::{FRAC_PI_2, TAU};
use std::hint::black_box;

fn rows(w: usize, h: usize) -> ZenithRows {
    let z = (0..h)
        .map(|j| (j as f64 + 0.5) * FRAC_PI_2 / h as f64)
        .collect();
    let a = (0..w).map(|i| (i as f64 + 0.5) * TAU / w as f64).collect();
    ZenithRows::new(z, a).unwrap()
}

fn benches(c: &mut Criterion) {
    let sun = Sun::from_degrees(50.0, 135.0).unwrap();
    let g = rows(2048, 512);
    let mut out = vec![BulkSample::default(); g.len()];
    let mut group = c.benchmark_group("grid_2048x512_Yxy");
    group.throughput(Throughput::Elements(g.len() as u64));
    group.sample_size(20);
    for (name, spec) in [
        ("physical_fast", "physical-fast:aod=0.1"),
        ("preetham", "preetham:T=2.5"),
        ("hosek", "hosek:T=2.5,albedo=0.1"),
        ("physical", "physical:aod=0.1"),
    ] {
        let sky = Model::parse(spec).unwrap().sky(sun).unwrap();
        group.bench_function(name, |b| {
            b.iter(|| evaluate_rows(black_box(&sky), black_box(&g), &mut out))
        });
    }
    group.finish();

    let mut group = c.benchmark_group("sky_from_new_spec");
    group.sample_size(50);
    let mut k = 0u32;
    for (name, zenith) in [
        ("physical_fast_sun_50", 50.0),
        ("physical_fast_sun_88", 88.3),
    ] {
        let sun = Sun::from_degrees(zenith, 135.0).unwrap();
        group.bench_function(name, |b| {
            b.iter(|| {
                k = k.wrapping_add(1);
                let spec = format!(
                    "physical-fast:aod={},alpha=1.1,ssa=0.93,ozone=310,albedo=0.15",
                    0.05 + 1e-4 * (k % 1000) as f64
                );
                Model::parse(black_box(&spec)).unwrap().sky(sun).unwrap()
            })
        });
    }
    group.bench_function("preetham", |b| {
        b.iter(|| {
            k = k.wrapping_add(1);
            let spec = format!("preetham:T={}", 2.0 + 1e-3 * (k % 1000) as f64);
            Model::parse(black_box(&spec)).unwrap().sky(sun).unwrap()
        })
    });
    group.finish();

    let sky = Model::parse("physical-fast:aod=0.1")
        .unwrap()
        .sky(sun)
        .unwrap();
    let nms: Vec<f64> = (0..41).map(|i| 380.0 + 10.0 * i as f64).collect();
    let dirs: Vec<SkyDirection> = (0..1_000_000)
        .map(|i| {
            let z = (i % 1000) as f64 * 0.09;
            let a = (i / 1000) as f64 * 0.36;
            SkyDirection::from_degrees(z, a).unwrap()
        })
        .collect();
    let mut group = c.benchmark_group("spectral_1e6_directions_41_wavelengths");
    group.throughput(Throughput::Elements(dirs.len() as u64));
    group.sample_size(10);
    group.bench_function("physical_fast", |b| {
        b.iter(|| {
            use rayon::prelude::*;
            dirs.par_chunks(4096)
                .map(|ch| {
                    let mut acc = 0.0;
                    for d in ch {
                        acc += sky.spectral_radiance(black_box(d), &nms).unwrap()[20];
                    }
                    acc
                })
                .sum::<f64>()
        })
    });
    group.finish();
}

criterion_group!(group, benches);
criterion_main!(group);
