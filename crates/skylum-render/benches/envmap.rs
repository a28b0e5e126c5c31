//! End to end: a 2048 x 1024 equirectangular environment map of a Preetham sky with its sun,
//! rendered and written to OpenEXR (the `skylum envmap` default size).

use criterion::{criterion_group, criterion_main, Criterion};
use skylum::angles::Sun;
use skylum::colour::White;
use skylum::models::Model;
use skylum::sunlight::SunDisc;
use skylum_render::envmap::{self, Encoding, EnvMapOptions, Ground, Layout, Units};

fn envmap_exr(c: &mut Criterion) {
    let dir = std::env::temp_dir().join(format!("skylum-bench-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("sky.exr");
    let opts = EnvMapOptions {
        layout: Layout::Equirect,
        width: 2048,
        height: 1024,
        ground: Ground::Black,
        white: White::D65,
        units: Units::Radiance,
        encoding: Encoding::LinearSrgb,
        include_sky: true,
    };
    let mut group = c.benchmark_group("envmap_2048x1024");
    group.sample_size(10);
    group.bench_function("preetham_sun_to_exr", |b| {
        b.iter(|| {
            // Everything from the spec on: model, sky, sun disc, pixels, file.
            let model = Model::parse("preetham:T=2.5").unwrap();
            let sun = Sun::from_degrees(50.0, 135.0).unwrap();
            let sky = model.sky(sun).unwrap();
            let disc = SunDisc::preetham(sun, 2.5).unwrap();
            let map = envmap::render(&sky, &model.spec(), Some(&disc), &opts).unwrap();
            envmap::write_exr(&map, &path).unwrap();
        })
    });
    group.bench_function("preetham_sun_render_only", |b| {
        let model = Model::parse("preetham:T=2.5").unwrap();
        let sun = Sun::from_degrees(50.0, 135.0).unwrap();
        let sky = model.sky(sun).unwrap();
        let disc = SunDisc::preetham(sun, 2.5).unwrap();
        b.iter(|| envmap::render(&sky, &model.spec(), Some(&disc), &opts).unwrap())
    });
    group.finish();
    let _ = std::fs::remove_dir_all(&dir);
}

criterion_group!(benches, envmap_exr);
criterion_main!(benches);
