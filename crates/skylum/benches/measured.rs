//! Nearest-sample lookups and cells of measured scans: the k-d tree
//! (`measured::index::DirectionIndex`) against a plain search over every sample, and the exact
//! spherical Voronoi cells against the equal-area grid partition, in the same run, for 10 000
//! scattered samples (the size of `map --measured --fill` in issue 10).

use criterion::{criterion_group, criterion_main, Criterion};
use skylum::angles::SkyDirection;
use skylum::measured::index::{voronoi_solid_angles, DirectionIndex};
use skylum::measured::nearest_sample_solid_angles;
use std::hint::black_box;

/// `n` directions of a Weyl sequence, uniform over the hemisphere.
fn scatter(n: usize, a: f64, b: f64) -> Vec<SkyDirection> {
    (0..n)
        .map(|k| {
            let u = (k as f64 * a + 0.1).fract();
            let v = (k as f64 * b + 0.3).fract();
            SkyDirection::new(u.acos(), std::f64::consts::TAU * v).unwrap()
        })
        .collect()
}

fn lookups(c: &mut Criterion) {
    let samples = scatter(10_000, 0.618_033_988_75, 0.414_213_562_37);
    let queries: Vec<[f64; 3]> = scatter(10_000, 0.732_050_807_57, 0.236_067_977_5)
        .iter()
        .map(|d| d.unit_vector())
        .collect();
    let pts: Vec<[f64; 3]> = samples.iter().map(|d| d.unit_vector()).collect();
    let index = DirectionIndex::new(pts.clone());
    let mut g = c.benchmark_group("nearest_10k_samples_10k_queries");
    g.sample_size(10);
    g.bench_function("kd_tree", |b| {
        b.iter(|| {
            queries
                .iter()
                .map(|q| index.nearest(q).unwrap())
                .sum::<usize>()
        })
    });
    g.bench_function("plain", |b| {
        b.iter(|| {
            queries
                .iter()
                .map(|q| {
                    (0..pts.len())
                        .max_by(|&i, &j| {
                            let d =
                                |k: usize| pts[k][0] * q[0] + pts[k][1] * q[1] + pts[k][2] * q[2];
                            d(i).total_cmp(&d(j))
                        })
                        .unwrap()
                })
                .sum::<usize>()
        })
    });
    g.finish();
    let usable = vec![true; samples.len()];
    let mut g = c.benchmark_group("cells_10k_samples");
    g.sample_size(10);
    g.bench_function("exact_voronoi", |b| {
        b.iter(|| voronoi_solid_angles(black_box(&samples), &usable))
    });
    g.bench_function("grid_256_bands", |b| {
        b.iter(|| nearest_sample_solid_angles(black_box(&samples), &usable, 256))
    });
    g.finish();
}

criterion_group!(benches, lookups);
criterion_main!(benches);
