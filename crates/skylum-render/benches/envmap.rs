//! End to end: a 2048 x 1024 equirectangular environment map of a Preetham sky with its sun,
//! from the spec to the OpenEXR file (the `skylum envmap` default size), as the command does it
//! (rendered, compressed and written strip by strip, [`envmap::write_exr`]) for each compression,
//! against the path skylum took before in the same run (the whole map in memory, then the `exr`
//! crate's image writer fed pixel by pixel, uncompressed, on one thread).

use criterion::{criterion_group, criterion_main, Criterion};
use skylum::angles::Sun;
use skylum::colour::White;
use skylum::models::Model;
use skylum::sunlight::SunDisc;
use skylum_render::envmap::{
    self, Compression, Encoding, EnvMap, EnvMapOptions, EnvMapRenderer, Ground, Layout, Units,
};
use std::path::Path;

fn opts() -> EnvMapOptions {
    EnvMapOptions {
        layout: Layout::Equirect,
        width: 2048,
        height: 1024,
        ground: Ground::Black,
        white: White::D65,
        units: Units::Radiance,
        encoding: Encoding::LinearSrgb,
        include_sky: true,
    }
}

/// The previous writer: the `exr` crate's high-level image API over a map in memory.
fn write_exr_previous(map: &EnvMap, path: &Path) {
    use exr::meta::attribute::{AttributeValue, Chromaticities, Text};
    use exr::prelude::*;
    let (w, h) = (map.width, map.height);
    let channels = SpecificChannels::rgb(|Vec2(x, y): Vec2<usize>| {
        let p = map.pixels[y * w + x];
        (p[0], p[1], p[2])
    });
    let layer = Layer::new(
        (w, h),
        LayerAttributes::named("skylum envmap"),
        exr::prelude::Encoding::UNCOMPRESSED,
        channels,
    );
    let mut image = Image::from_layer(layer);
    if let Some((p, wh)) = map.chromaticities {
        let v = |c: [f64; 2]| Vec2(c[0] as f32, c[1] as f32);
        image.attributes.chromaticities = Some(Chromaticities {
            red: v(p[0]),
            green: v(p[1]),
            blue: v(p[2]),
            white: v(wh),
        });
    }
    for (k, v) in &map.metadata {
        image.attributes.other.insert(
            Text::from(format!("skylum.{k}").as_str()),
            AttributeValue::Text(Text::from(v.as_str())),
        );
    }
    image.write().non_parallel().to_file(path).unwrap();
}

fn envmap_exr(c: &mut Criterion) {
    let dir = std::env::temp_dir().join(format!("skylum-bench-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("sky.exr");
    let opts = opts();
    let mut group = c.benchmark_group("envmap_2048x1024");
    group.sample_size(20);
    // Everything from the spec on: model, sky, sun disc, pixels, file.
    for compression in [
        Compression::Rle,
        Compression::None,
        Compression::Zip,
        Compression::Piz,
    ] {
        group.bench_function(format!("command_path_{}", compression.name()), |b| {
            b.iter(|| {
                let model = Model::parse("preetham:T=2.5").unwrap();
                let sun = Sun::from_degrees(50.0, 135.0).unwrap();
                let sky = model.sky(sun).unwrap();
                let disc = SunDisc::preetham(sun, 2.5).unwrap();
                let r = EnvMapRenderer::new(&sky, &model.spec(), Some(&disc), &opts).unwrap();
                envmap::write_exr(&r, &path, compression, |_, _| {}).unwrap();
            })
        });
    }
    group.bench_function("previous_path_uncompressed", |b| {
        b.iter(|| {
            let model = Model::parse("preetham:T=2.5").unwrap();
            let sun = Sun::from_degrees(50.0, 135.0).unwrap();
            let sky = model.sky(sun).unwrap();
            let disc = SunDisc::preetham(sun, 2.5).unwrap();
            let map = envmap::render(&sky, &model.spec(), Some(&disc), &opts).unwrap();
            write_exr_previous(&map, &path);
        })
    });
    group.bench_function("render_only_in_memory", |b| {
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
