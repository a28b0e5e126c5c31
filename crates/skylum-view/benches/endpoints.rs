//! What a parameter change costs the server, per step of a 512 px map: evaluating the sky on the
//! grid (the fast path the server uses — bulk kernel, mirrored half disc — against the plain
//! per-sample path of `skymap::evaluate`, in parallel and serially), drawing the bare disc (the
//! page's picture) or the full picture (title and colour bar, the download), encoding the PNG;
//! and whole requests through a real socket: one map, and one slider move of four skies (four
//! bare 512 px maps and the cut, in parallel, as the page sends them).
//!
//! `cargo bench -p skylum-view --features bench --bench endpoints`

use criterion::{criterion_group, criterion_main, Criterion};
use skylum::angles::Sun;
use skylum::grid::PixelGrid;
use skylum::models::Model;
use skylum::projection::{Orientation, Projection};
use skylum_render::skymap::{self, Quantity};
use std::io::{Read, Write};

fn map_steps(c: &mut Criterion) {
    let sun = Sun::from_degrees(60.0, 0.0).unwrap();
    let grid = PixelGrid::sky_map(Projection::Stereographic, Orientation::sun_right(0.0), 512);
    let scale = skylum_view::api::RELATIVE_SCALE;
    let mut g = c.benchmark_group("map512");
    g.sample_size(10);
    for spec in ["preetham:T=1.8", "cie:type=12", "hosek:T=3,albedo=0.1"] {
        let sky = Model::parse(spec).unwrap().sky(sun).unwrap();
        g.bench_function(format!("evaluate_fast {spec}"), |b| {
            b.iter(|| skymap::evaluate_fast(&sky, grid))
        });
        g.bench_function(format!("evaluate {spec}"), |b| {
            b.iter(|| skymap::evaluate(&sky, grid))
        });
        g.bench_function(format!("evaluate serial {spec}"), |b| {
            b.iter(|| skylum::grid::GridField::evaluate(&sky, grid))
        });
    }
    let sky = Model::parse("preetham:T=1.8").unwrap().sky(sun).unwrap();
    let f = skymap::evaluate(&sky, grid);
    g.bench_function("bare draw", |b| {
        b.iter(|| skymap::bare_map(&f, None, Quantity::RelativePercent, &scale))
    });
    let (rgba, _) = skymap::bare_map(&f, None, Quantity::RelativePercent, &scale);
    g.bench_function("bare png (fast)", |b| {
        b.iter(|| skylum_render::canvas::encode_png(512, 512, &rgba, true, true).unwrap())
    });
    g.bench_function("bare png (default)", |b| {
        b.iter(|| skylum_render::canvas::encode_png(512, 512, &rgba, true, false).unwrap())
    });
    g.bench_function("full draw (title, colour bar)", |b| {
        b.iter(|| {
            skymap::sky_map(
                &f,
                None,
                Quantity::RelativePercent,
                &scale,
                "preetham:T=1.8",
            )
        })
    });
    g.finish();
}

fn get(port: u16, target: &str) -> usize {
    let mut s = std::net::TcpStream::connect(("127.0.0.1", port)).unwrap();
    write!(
        s,
        "GET {target} HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\nConnection: close\r\n\r\n"
    )
    .unwrap();
    let mut out = Vec::new();
    s.read_to_end(&mut out).unwrap();
    assert!(out.starts_with(b"HTTP/1.1 200"), "{target}");
    out.len()
}

fn requests(c: &mut Criterion) {
    // No response cache: every request is computed, as after a slider move.
    let server = skylum_view::Server::bind(skylum_view::Config {
        cache_entries: 0,
        ..skylum_view::Config::default()
    })
    .unwrap();
    let port = server.local_addr().port();
    let (stop, join) = server.spawn();
    let mut g = c.benchmark_group("request");
    g.sample_size(10);
    let sun = "sun_zenith=60&sun_azimuth=0";
    let specs = [
        "preetham:T=1.8",
        "cie:type=12",
        "hosek:T=3,albedo=0.1",
        "perez:dni=600,dhi=150,doy=172",
    ];
    g.bench_function("map.png bare 512", |b| {
        b.iter(|| {
            get(
                port,
                &format!("/api/map.png?spec=preetham:T=1.8&{sun}&bare=1"),
            )
        })
    });
    g.bench_function("four maps + cut, in parallel (one slider move)", |b| {
        b.iter(|| {
            std::thread::scope(|s| {
                for spec in specs {
                    s.spawn(move || get(port, &format!("/api/map.png?spec={spec}&{sun}&bare=1")));
                }
                let cut: String = specs.iter().map(|s| format!("spec={s}&")).collect();
                s.spawn(move || get(port, &format!("/api/cut.json?{cut}{sun}")));
            })
        })
    });
    // CPU time of one slider move, from /proc/self/stat (user + system, all threads): unlike
    // the wall time above it does not depend on what else runs on the machine. On an idle
    // 2-core machine the wall time of a move is at least half of it.
    if let Some(before) = cpu_ms() {
        let moves = 20;
        let t = std::time::Instant::now();
        for k in 0..moves {
            let sun = format!("sun_zenith={}&sun_azimuth=0", 40 + k);
            std::thread::scope(|s| {
                for spec in specs {
                    let sun = &sun;
                    s.spawn(move || get(port, &format!("/api/map.png?spec={spec}&{sun}&bare=1")));
                }
                let cut: String = specs.iter().map(|s| format!("spec={s}&")).collect();
                let sun = &sun;
                s.spawn(move || get(port, &format!("/api/cut.json?{cut}{sun}")));
            })
        }
        let wall = t.elapsed().as_secs_f64() * 1e3 / moves as f64;
        if let Some(after) = cpu_ms() {
            let _ = writeln!(
                std::io::stderr(),
                "one slider move (4 bare 512 px maps + cut): {:.0} ms of CPU time, {wall:.0} ms wall here",
                (after - before) / moves as f64
            );
        }
    }
    g.bench_function("sky.json", |b| {
        b.iter(|| get(port, &format!("/api/sky?spec=preetham:T=1.8&{sun}")))
    });
    g.finish();
    stop.shutdown();
    join.join().unwrap().unwrap();
}

/// User + system CPU time of this process so far, ms (Linux: /proc/self/stat, in clock ticks of
/// 10 ms).
fn cpu_ms() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    let rest = stat.rsplit_once(')')?.1;
    let f: Vec<&str> = rest.split_whitespace().collect();
    let utime: f64 = f.get(11)?.parse().ok()?;
    let stime: f64 = f.get(12)?.parse().ok()?;
    Some((utime + stime) * 10.0)
}

criterion_group!(benches, map_steps, requests);
criterion_main!(benches);
