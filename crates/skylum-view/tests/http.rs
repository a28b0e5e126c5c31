//! The server over real sockets: a server on a free port inside the test, a plain `TcpStream`
//! client. Every endpoint, bad input (400 with the command line's message and the query key),
//! foreign Host and Origin (403), oversized requests (413/414/431), a panicking handler (500, the
//! server goes on), concurrent requests, supersession (409). Timings of each endpoint are printed
//! (`cargo test -p skylum-view --release --test http -- --nocapture`); nothing is timed as a test.

use skylum::angles::{SkyDirection, Sun};
use skylum::measured::{MeasuredSample, MeasuredSky};
use skylum::models::Model;
use skylum_view::http::{Handler, Request, Response};
use skylum_view::{Config, Server, ShutdownHandle};
use std::io::{Read, Write};
use std::net::TcpStream;
use std::thread::JoinHandle;
use std::time::Instant;

/// A running server; stopped (and joined) when dropped.
struct Running {
    port: u16,
    stop: ShutdownHandle,
    join: Option<JoinHandle<std::io::Result<()>>>,
}

impl Drop for Running {
    fn drop(&mut self) {
        self.stop.shutdown();
        if let Some(j) = self.join.take() {
            j.join().unwrap().unwrap();
        }
    }
}

fn start(measured: Option<MeasuredSky>) -> Running {
    start_with(Config {
        measured,
        ..Config::default()
    })
}

fn start_with(config: Config) -> Running {
    let server = Server::bind(config).unwrap();
    let port = server.local_addr().port();
    assert_eq!(server.url(), format!("http://127.0.0.1:{port}/"));
    let (stop, join) = server.spawn();
    Running {
        port,
        stop,
        join: Some(join),
    }
}

/// A reply: status, headers (lower-case names), body.
#[derive(Debug)]
struct Reply {
    status: u16,
    headers: Vec<(String, String)>,
    body: Vec<u8>,
}

impl Reply {
    fn header(&self, name: &str) -> Option<&str> {
        self.headers
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, v)| v.as_str())
    }

    fn json(&self) -> serde_json::Value {
        serde_json::from_slice(&self.body)
            .unwrap_or_else(|e| panic!("not JSON ({e}): {}", String::from_utf8_lossy(&self.body)))
    }

    fn text(&self) -> String {
        String::from_utf8_lossy(&self.body).into_owned()
    }
}

/// Parses one response from the front of `bytes`; returns it and the bytes it took.
fn parse_reply(bytes: &[u8], head_only: bool) -> (Reply, usize) {
    let end = bytes
        .windows(4)
        .position(|w| w == b"\r\n\r\n")
        .expect("a whole response head")
        + 4;
    let head = std::str::from_utf8(&bytes[..end]).unwrap();
    let mut lines = head.split("\r\n");
    let status: u16 = lines
        .next()
        .unwrap()
        .split(' ')
        .nth(1)
        .unwrap()
        .parse()
        .unwrap();
    let headers: Vec<(String, String)> = lines
        .filter(|l| !l.is_empty())
        .map(|l| {
            let (n, v) = l.split_once(':').unwrap();
            (n.trim().to_ascii_lowercase(), v.trim().to_string())
        })
        .collect();
    let len: usize = headers
        .iter()
        .find(|(n, _)| n == "content-length")
        .map(|(_, v)| v.parse().unwrap())
        .unwrap_or(0);
    let body_len = if head_only { 0 } else { len };
    let body = bytes[end..end + body_len].to_vec();
    (
        Reply {
            status,
            headers,
            body,
        },
        end + body_len,
    )
}

/// Sends raw bytes on a new connection and reads until the server closes it.
fn raw(port: u16, bytes: &[u8]) -> Reply {
    raw_as(port, bytes, false)
}

fn raw_as(port: u16, bytes: &[u8], head_only: bool) -> Reply {
    let mut s = TcpStream::connect(("127.0.0.1", port)).unwrap();
    // The server may answer (and close) before it has read everything: ignore a reset here.
    let _ = s.write_all(bytes);
    let mut out = Vec::new();
    let _ = s.read_to_end(&mut out);
    parse_reply(&out, head_only).0
}

/// GET `target` with the server's own Host and `extra` header lines.
fn get_with(port: u16, target: &str, extra: &str) -> Reply {
    raw(
        port,
        format!(
            "GET {target} HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\n{extra}Connection: close\r\n\r\n"
        )
        .as_bytes(),
    )
}

fn get(port: u16, target: &str) -> Reply {
    get_with(port, target, "")
}

/// GET, printing how long it took (server side, from Server-Timing, and on the wire).
fn timed(port: u16, target: &str) -> Reply {
    let t = Instant::now();
    let r = get(port, target);
    let wall = t.elapsed().as_secs_f64() * 1e3;
    let _ = writeln!(
        std::io::stderr(),
        "timing {:>7.1} ms wall  [{}]  {target}",
        wall,
        r.header("server-timing").unwrap_or("")
    );
    r
}

/// Width and height of a PNG, from its IHDR chunk.
fn png_size(b: &[u8]) -> (u32, u32) {
    assert_eq!(&b[..8], b"\x89PNG\r\n\x1a\n", "a PNG");
    let w = u32::from_be_bytes(b[16..20].try_into().unwrap());
    let h = u32::from_be_bytes(b[20..24].try_into().unwrap());
    (w, h)
}

const SUN: &str = "sun_zenith=60&sun_azimuth=30";

/// A measured capture made from a model: CIE type 12 with Lz = 5000 cd/m^2, in 200 directions.
fn capture() -> MeasuredSky {
    let sun = Sun::from_degrees(40.0, 150.0).unwrap();
    let sky = Model::parse("cie:type=12,Lz=5000")
        .unwrap()
        .sky(sun)
        .unwrap();
    let mut samples = Vec::new();
    for k in 0..200 {
        let z = 5.0 + 80.0 * ((k * 37) % 200) as f64 / 200.0;
        let a = (k as f64 * 137.5) % 360.0;
        let d = SkyDirection::from_degrees(z, a).unwrap();
        samples.push(MeasuredSample {
            direction: d,
            luminance: sky.sample(&d).luminance.unwrap(),
            chromaticity: None,
            spectrum: None,
            bad: None,
            origin: format!("test:{k}"),
        });
    }
    MeasuredSky::new("made-from-cie12", samples, Some(sun), None, None).unwrap()
}

#[test]
fn every_endpoint_answers() {
    let s = start(Some(capture()));
    let p = s.port;
    // The page and its files.
    for (target, ctype) in [
        ("/", "text/html"),
        ("/assets/NotoSans-Regular.ttf", "font/ttf"),
    ] {
        let r = get(p, target);
        assert_eq!(r.status, 200, "{target}");
        assert!(
            r.header("content-type").unwrap().starts_with(ctype),
            "{target}"
        );
        assert!(!r.body.is_empty());
    }
    for name in skylum_view::assets::names() {
        let r = get(p, &format!("/assets/{name}"));
        assert_eq!(r.status, 200, "{name}");
        assert_eq!(r.body, skylum_view::assets::get(name).unwrap().1, "{name}");
    }
    // The catalogue: the same JSON as `skylum models --format json`.
    let r = timed(p, "/api/models");
    assert_eq!(r.json(), skylum_render::json::catalogue_json());
    let r = timed(p, "/api/info");
    assert_eq!(r.json()["measured"], true);
    // The sun at a place and time (NREL SPA), as `skylum sun` gives it.
    let r = timed(
        p,
        "/api/sun?lat=39.742&lon=-105.178&time=2003-10-17T12:30:30-07:00",
    );
    assert_eq!(r.status, 200, "{}", r.text());
    let z = r.json()["zenith_deg"].as_f64().unwrap();
    let time = skylum_render::options::SunOptions {
        time: Some("2003-10-17T12:30:30-07:00".into()),
        ..Default::default()
    }
    .parsed_time()
    .unwrap()
    .unwrap();
    let want = skylum::sun::solar_position(
        39.742,
        -105.178,
        &time,
        skylum::sun::SunAlgorithm::parse("spa").unwrap(),
        &skylum::sun::SpaConditions::default(),
    )
    .unwrap();
    assert!(
        (z - want.zenith_deg).abs() < 1e-6,
        "zenith {z}, {}",
        want.zenith_deg
    );
    assert!(
        z > 49.0 && z < 52.0,
        "near SPA's example (50.11 deg at 1830 m): {z}"
    );
    // A sky: zenith values and diagnostics.
    let r = timed(p, &format!("/api/sky?spec=preetham:T=2.4&{SUN}"));
    let v = r.json();
    let sun = Sun::from_degrees(60.0, 30.0).unwrap();
    let lz = Model::parse("preetham:T=2.4")
        .unwrap()
        .sky(sun)
        .unwrap()
        .zenith()
        .luminance
        .unwrap();
    assert!((v["zenith_luminance"].as_f64().unwrap() / lz - 1.0).abs() < 1e-7);
    assert_eq!(v["absolute"], true);
    assert_eq!(v["sun_zenith_deg"], 60.0);
    // Preetham at low turbidity goes negative: the diagnostics say so, with the share of pixels.
    let v = timed(p, &format!("/api/sky?spec=preetham:T=1.5&{SUN}")).json();
    assert!(v["invalid_fraction"].as_f64().unwrap() > 0.0, "{v}");
    assert!(v["diagnostics"]
        .as_array()
        .unwrap()
        .iter()
        .any(|d| d["kind"] == "negative-luminance"));
    let v = get(p, &format!("/api/sky?spec=cie:type=12&{SUN}")).json();
    assert_eq!(v["absolute"], false);
    assert!(v["zenith_luminance"].is_null());
    // Maps: the full picture (title, colour bar) and the bare disc of exactly `size` pixels.
    let r = timed(p, &format!("/api/map.png?spec=preetham:T=1.8&{SUN}"));
    assert_eq!(r.header("content-type"), Some("image/png"));
    let (w, h) = png_size(&r.body);
    assert!(w > 512 && h > 512, "{w}x{h}");
    let r = timed(p, &format!("/api/map.png?spec=preetham:T=1.8&{SUN}&bare=1"));
    assert_eq!(png_size(&r.body), (512, 512));
    // The map carries its sky's /api/sky answer (from the map's own pixels), in ASCII.
    let header = r.header("x-skylum-sky").unwrap();
    assert!(header.is_ascii());
    let with_map: serde_json::Value = serde_json::from_str(header).unwrap();
    let alone = get(p, &format!("/api/sky?spec=preetham:T=1.8&{SUN}")).json();
    for k in [
        "spec",
        "zenith_luminance",
        "zenith_x",
        "absolute",
        "sun_zenith_deg",
    ] {
        assert_eq!(with_map[k], alone[k], "{k}");
    }
    assert!(with_map["pixels"].as_u64().unwrap() > 200_000);
    let r = timed(
        p,
        &format!("/api/map.png?spec=cie:type=12,Lz=5000&{SUN}&bare=1&size=200&scale=absolute&projection=equirect&orientation=north-up"),
    );
    assert_eq!(png_size(&r.body), (400, 100));
    let r = get(
        p,
        &format!("/api/map.png?spec=preetham:T=1.8&{SUN}&download=1"),
    );
    assert!(r
        .header("content-disposition")
        .unwrap()
        .starts_with("attachment"));
    // A negative region is counted (and outlined, see the renderer's tests).
    let r = get(
        p,
        &format!("/api/map.png?spec=preetham:T=1.5&{SUN}&bare=1&size=128"),
    );
    let invalid: usize = r
        .header("x-skylum-invalid-pixels")
        .unwrap()
        .parse()
        .unwrap();
    assert!(invalid > 0);
    let r = timed(
        p,
        &format!("/api/split.png?upper=preetham:T=1.8&lower=cie:type=12&{SUN}&bare=1"),
    );
    assert_eq!(png_size(&r.body), (512, 512));
    let r = timed(
        p,
        &format!("/api/ratio.png?a=preetham:T=1.8&b=cie:type=12&{SUN}&bare=1"),
    );
    assert_eq!(png_size(&r.body), (512, 512));
    let span: f64 = r.header("x-skylum-ratio-span").unwrap().parse().unwrap();
    assert!(span > 0.0);
    let r = get(
        p,
        &format!("/api/ratio.png?a=preetham:T=1.8&b=cie:type=12&{SUN}"),
    );
    assert_eq!(r.status, 200);
    // Legends.
    let v = timed(p, "/api/scale.json?scale=absolute").json();
    assert_eq!(
        (v["min"].as_f64(), v["max"].as_f64()),
        (Some(10.0), Some(1e6))
    );
    assert_eq!(v["stops"].as_array().unwrap().len(), 10);
    let v = get(p, "/api/scale.json").json();
    assert_eq!(
        (v["min"].as_f64(), v["max"].as_f64()),
        (Some(0.1), Some(1e5))
    );
    let v = get(p, &format!("/api/scale.json?scale=ratio&span={span}")).json();
    assert_eq!(v["stops"][8][1], "#ffffff");
    // The cut: every sky on the solar vertical, and the capture's samples on its own.
    let r = timed(
        p,
        &format!(
            "/api/cut.json?spec=preetham:T=1.8&spec=cie:type=12&spec=hosek:T=3,albedo=0.1&{SUN}"
        ),
    );
    let v = r.json();
    let angles = v["angle_deg"].as_array().unwrap();
    assert_eq!(angles.len(), 361);
    assert_eq!(
        (angles[0].as_f64(), angles[360].as_f64()),
        (Some(-90.0), Some(90.0))
    );
    let series = v["series"].as_array().unwrap();
    assert_eq!(series.len(), 3);
    assert!(series[1]["luminance"]
        .as_array()
        .unwrap()
        .iter()
        .all(|x| x.is_null()));
    // At the zenith, relative = 1.
    assert!((series[0]["relative"][180].as_f64().unwrap() - 1.0).abs() < 1e-7);
    assert!(!v["measured"].as_array().unwrap().is_empty());
    let r = timed(
        p,
        &format!("/api/cut.csv?spec=preetham:T=1.8&spec=cie:type=12&{SUN}"),
    );
    let t = r.text();
    assert!(t.starts_with("angle_deg,zenith_deg,azimuth_deg,luminance_cd_m2 preetham:T=1.8,"));
    assert_eq!(t.lines().count(), 362);
    // One direction, every sky (the hover readout).
    let v = timed(
        p,
        &format!(
            "/api/eval.json?spec=preetham:T=2&spec=cie:type=12&{SUN}&zenith_deg=30&azimuth_deg=10"
        ),
    )
    .json();
    assert_eq!(v["values"].as_array().unwrap().len(), 2);
    assert!(v["values"][1]["luminance"].is_null());
    // Downloads: the CSV of skylum eval, the EXR of skylum envmap.
    let r = timed(p, &format!("/api/map.csv?spec=preetham:T=2&{SUN}&size=64"));
    let t = r.text();
    assert!(t.starts_with("zenith_deg,azimuth_deg,gamma_deg,luminance,relative,x,y\n"));
    let rows = t.lines().count() - 1;
    assert!(rows > 3000 && rows < 64 * 64, "{rows}");
    let r = timed(
        p,
        &format!("/api/envmap.exr?spec=preetham:T=2&{SUN}&width=256"),
    );
    assert_eq!(r.header("content-type"), Some("image/x-exr"));
    assert_eq!(&r.body[..4], &[0x76, 0x2f, 0x31, 0x01], "EXR magic number");
    // The capture.
    let v = timed(p, "/api/measured.json").json();
    assert_eq!(
        (v["available"].as_bool(), v["samples"].as_u64()),
        (Some(true), Some(200))
    );
    let r = timed(p, "/api/measured.png");
    assert_eq!(r.status, 200);
    png_size(&r.body);
    let v = timed(p, "/api/fit.json?model=cie").json();
    let best = v["fits"][0]["best"]["spec"].as_str().unwrap().to_string();
    assert!(
        best.starts_with("cie:type=12,Lz=5000"),
        "the capture is CIE 12: {v}"
    );
    let v = timed(p, "/api/fit.json?model=preetham").json();
    assert_eq!(
        v["fits"].as_array().unwrap().len(),
        2,
        "absolute and relative"
    );
    // HEAD: the headers, no body.
    let r = raw_as(
        p,
        format!("HEAD /api/models HTTP/1.1\r\nHost: 127.0.0.1:{p}\r\nConnection: close\r\n\r\n")
            .as_bytes(),
        true,
    );
    assert_eq!(r.status, 200);
    assert!(r.body.is_empty());
    assert!(
        r.header("content-length")
            .unwrap()
            .parse::<usize>()
            .unwrap()
            > 100
    );
}

#[test]
fn the_envmap_download_is_the_bytes_skylum_envmap_writes() {
    use skylum_render::envmap::*;
    let s = start(None);
    let r = get(
        s.port,
        &format!("/api/envmap.exr?spec=cie:type=12&{SUN}&width=128"),
    );
    assert_eq!(r.status, 200, "{}", r.text());
    let sky = Model::parse("cie:type=12")
        .unwrap()
        .sky(Sun::from_degrees(60.0, 30.0).unwrap())
        .unwrap();
    let opts = EnvMapOptions {
        layout: Layout::Equirect,
        width: 128,
        height: 64,
        ground: Ground::parse("black").unwrap(),
        white: skylum::colour::White::parse("D65").unwrap(),
        units: Units::default_for(&sky),
        encoding: Encoding::default(),
        include_sky: true,
    };
    let renderer = EnvMapRenderer::new(&sky, "cie:type=12", None, &opts).unwrap();
    let path = std::env::temp_dir().join(format!("skylum-view-{}.exr", std::process::id()));
    write_exr(&renderer, &path, Compression::default(), |_, _| {}).unwrap();
    let file = std::fs::read(&path).unwrap();
    let _ = std::fs::remove_file(&path);
    assert_eq!(r.body, file);
}

#[test]
fn without_a_capture_the_measured_endpoints_say_so() {
    let s = start(None);
    let v = get(s.port, "/api/measured.json").json();
    assert_eq!(v["available"], false);
    assert_eq!(get(s.port, "/api/measured.png").status, 404);
    assert_eq!(get(s.port, "/api/fit.json?model=cie").status, 404);
    assert_eq!(get(s.port, "/api/info").json()["measured"], false);
}

/// The 400 of `target`: its message and `param`.
fn bad(port: u16, target: &str) -> (String, String) {
    let r = get(port, target);
    assert_eq!(r.status, 400, "{target}: {}", r.text());
    let v = r.json();
    (
        v["error"].as_str().unwrap().to_string(),
        v["param"].as_str().unwrap_or("").to_string(),
    )
}

#[test]
fn bad_input_is_400_with_the_command_lines_message() {
    let s = start(None);
    let p = s.port;
    // The message is the one `skylum map --model preetham:T=0.5` prints (the same function).
    let cli = skylum_render::options::model("--model", "preetham:T=0.5")
        .unwrap_err()
        .message;
    let r = get(p, &format!("/api/map.png?spec=preetham:T=0.5&{SUN}"));
    assert_eq!(r.status, 400);
    let v = r.json();
    assert_eq!(v["error"], cli.as_str());
    assert_eq!(v["param"], "spec");
    assert_eq!(v["key"], "T");
    assert!(cli.starts_with("--model preetham:T=0.5: "), "{cli}");
    // Which panel of a split circle or a ratio.
    assert_eq!(
        bad(
            p,
            &format!("/api/split.png?upper=cie:type=12&lower=cie:type=17&{SUN}")
        )
        .1,
        "lower"
    );
    assert_eq!(
        bad(p, &format!("/api/ratio.png?a=nosuch&b=cie:type=12&{SUN}")).1,
        "a"
    );
    // The sun, as the command line checks it.
    let (m, param) = bad(p, "/api/map.png?spec=cie:type=12&sun_zenith=95");
    assert_eq!(param, "sun_zenith");
    assert!(m.starts_with("--sun-zenith/--sun-azimuth: "), "{m}");
    let (m, param) = bad(p, "/api/sky?spec=cie:type=12&lat=40&lon=-105");
    assert_eq!(param, "time");
    assert!(m.contains("missing --time"), "{m}");
    let (_, param) = bad(
        p,
        "/api/sky?spec=cie:type=12&lat=95&lon=0&time=2003-10-17T12:30:30-07:00",
    );
    assert_eq!(param, "lat");
    let (_, param) = bad(p, "/api/sky?spec=cie:type=12&sun_zenith=abc");
    assert_eq!(param, "sun_zenith");
    let (_, param) = bad(p, "/api/sky?spec=cie:type=12");
    assert_eq!(param, "sun_zenith");
    // Map options, with the valid values named.
    let (m, param) = bad(
        p,
        &format!("/api/map.png?spec=cie:type=12&{SUN}&projection=mercator"),
    );
    assert_eq!(param, "projection");
    assert!(m.contains("valid: stereographic"), "{m}");
    let (m, param) = bad(p, &format!("/api/map.png?spec=cie:type=12&{SUN}&size=5000"));
    assert_eq!(
        (m.as_str(), param.as_str()),
        ("--size 5000: expected 16..=1024 pixels", "size")
    );
    assert_eq!(
        bad(
            p,
            &format!("/api/map.png?spec=cie:type=12&{SUN}&orientation=up")
        )
        .1,
        "orientation"
    );
    assert_eq!(
        bad(
            p,
            &format!("/api/map.png?spec=cie:type=12&{SUN}&scale=linear")
        )
        .1,
        "scale"
    );
    // A relative-only sky on the absolute scale.
    let (m, param) = bad(
        p,
        &format!("/api/map.png?spec=cie:type=12&{SUN}&scale=absolute"),
    );
    assert_eq!(param, "scale");
    assert!(m.contains("relative only"), "{m}");
    // Bounds on the number of skies, keys given twice, unknown keys, bad escapes.
    let five: String = (0..5).map(|_| "spec=cie:type=1&").collect();
    assert_eq!(bad(p, &format!("/api/cut.json?{five}{SUN}")).1, "spec");
    assert_eq!(
        bad(
            p,
            &format!("/api/map.png?spec=cie:type=1&spec=cie:type=2&{SUN}")
        )
        .1,
        "spec"
    );
    assert_eq!(
        bad(p, &format!("/api/sky?spec=cie:type=1&{SUN}&colour=red")).1,
        "colour"
    );
    assert_eq!(bad(p, &format!("/api/sky?spec=cie%zz&{SUN}")).1, "spec");
    assert_eq!(
        bad(p, &format!("/api/map.csv?spec=cie:type=1&{SUN}&size=1024")).1,
        "size"
    );
    assert_eq!(
        bad(
            p,
            &format!("/api/envmap.exr?spec=cie:type=1&{SUN}&width=4096")
        )
        .1,
        "width"
    );
    assert_eq!(
        bad(
            p,
            &format!("/api/eval.json?spec=cie:type=1&{SUN}&zenith_deg=120&azimuth_deg=0")
        )
        .1,
        "zenith_deg"
    );
    assert_eq!(
        bad(p, &format!("/api/sky?spec=cie:type=1&{SUN}&seq=x")).1,
        "seq"
    );
    // Not found, not allowed, no file from a request's path.
    assert_eq!(get(p, "/api/nothing").status, 404);
    assert_eq!(get(p, "/assets/../Cargo.toml").status, 404);
    assert_eq!(get(p, "/assets/%2e%2e/Cargo.toml").status, 404);
    assert_eq!(get(p, "/etc/passwd").status, 404);
    let r = raw(
        p,
        format!("POST /api/models HTTP/1.1\r\nHost: 127.0.0.1:{p}\r\nContent-Length: 0\r\n\r\n")
            .as_bytes(),
    );
    assert_eq!(r.status, 405);
}

#[test]
fn foreign_hosts_and_origins_are_refused() {
    let s = start(None);
    let p = s.port;
    let refused = |r: Reply| {
        assert_eq!(r.status, 403, "{}", r.text());
        assert!(r.json()["error"].as_str().unwrap().starts_with("refused"));
    };
    // DNS rebinding: the browser sends the attacker's name as Host.
    refused(raw(
        p,
        format!("GET /api/models HTTP/1.1\r\nHost: evil.example:{p}\r\n\r\n").as_bytes(),
    ));
    refused(raw(
        p,
        b"GET /api/models HTTP/1.1\r\nHost: 127.0.0.1:1\r\n\r\n",
    ));
    refused(raw(p, b"GET / HTTP/1.1\r\n\r\n"));
    refused(raw(
        p,
        format!("GET / HTTP/1.1\r\nHost: 127.0.0.1:{p}\r\nHost: evil.example:{p}\r\n\r\n")
            .as_bytes(),
    ));
    // Another site's page calling the API.
    refused(get_with(
        p,
        "/api/models",
        "Origin: http://evil.example\r\n",
    ));
    refused(get_with(
        p,
        "/api/models",
        &format!("Origin: http://evil.example:{p}\r\n"),
    ));
    refused(get_with(p, "/api/models", "Origin: null\r\n"));
    refused(get_with(
        p,
        "/api/models",
        &format!("Origin: https://127.0.0.1:{p}\r\n"),
    ));
    // Its own names pass.
    let ok = raw(
        p,
        format!("GET /api/models HTTP/1.1\r\nHost: localhost:{p}\r\nConnection: close\r\n\r\n")
            .as_bytes(),
    );
    assert_eq!(ok.status, 200);
    let ok = get_with(
        p,
        "/api/models",
        &format!("Origin: http://127.0.0.1:{p}\r\n"),
    );
    assert_eq!(ok.status, 200);
    let ok = get_with(
        p,
        "/api/models",
        &format!("Origin: http://localhost:{p}\r\n"),
    );
    assert_eq!(ok.status, 200);
}

#[test]
fn oversized_requests_are_refused() {
    use skylum_view::http::{MAX_BODY, MAX_HEAD, MAX_HEADERS, MAX_TARGET};
    let s = start(None);
    let p = s.port;
    let long = format!("/api/models?{}", "a".repeat(MAX_TARGET + 10));
    assert_eq!(get(p, &long).status, 414);
    let big = format!("X-Big: {}\r\n", "b".repeat(MAX_HEAD));
    assert_eq!(get_with(p, "/api/models", &big).status, 431);
    let many: String = (0..MAX_HEADERS + 1)
        .map(|k| format!("X-{k}: 1\r\n"))
        .collect();
    assert_eq!(get_with(p, "/api/models", &many).status, 431);
    let body = format!("Content-Length: {}\r\n", MAX_BODY + 1);
    assert_eq!(get_with(p, "/api/models", &body).status, 413);
    assert_eq!(
        get_with(p, "/api/models", "Transfer-Encoding: chunked\r\n").status,
        411
    );
    assert_eq!(
        raw(p, b"\x16\x03\x01\x02\x00\x01\x00\x01\xfc\x03\x03\r\n\r\n").status,
        400
    );
    // A small body is read and dropped; the request is answered.
    let r = raw(
        p,
        format!("GET /api/info HTTP/1.1\r\nHost: 127.0.0.1:{p}\r\nContent-Length: 3\r\nConnection: close\r\n\r\nabc")
            .as_bytes(),
    );
    assert_eq!(r.status, 200);
    // Still serving.
    assert_eq!(get(p, "/api/info").status, 200);
}

#[test]
fn keep_alive_serves_several_requests_on_one_connection() {
    let s = start(None);
    let p = s.port;
    let mut c = TcpStream::connect(("127.0.0.1", p)).unwrap();
    let one = format!("GET /api/info HTTP/1.1\r\nHost: 127.0.0.1:{p}\r\n\r\n");
    let last =
        format!("GET /api/scale.json HTTP/1.1\r\nHost: 127.0.0.1:{p}\r\nConnection: close\r\n\r\n");
    c.write_all(format!("{one}{one}{last}").as_bytes()).unwrap();
    let mut out = Vec::new();
    c.read_to_end(&mut out).unwrap();
    let (a, n) = parse_reply(&out, false);
    let (b, m) = parse_reply(&out[n..], false);
    let (d, _) = parse_reply(&out[n + m..], false);
    assert_eq!((a.status, b.status, d.status), (200, 200, 200));
    assert_eq!(a.body, b.body);
    assert_eq!(d.json()["scale"], "relative");
}

#[test]
fn concurrent_requests_from_several_threads() {
    // No cache: every request is computed.
    let s = start_with(Config {
        cache_entries: 0,
        ..Config::default()
    });
    let p = s.port;
    let targets: Vec<String> = [
        "preetham:T=1.8",
        "preetham:T=3",
        "cie:type=12",
        "cie:type=1,Lz=3000",
        "hosek:T=3,albedo=0.1",
        "perez:dni=600,dhi=150,doy=172",
    ]
    .iter()
    .map(|spec| format!("/api/map.png?spec={spec}&{SUN}&bare=1&size=96"))
    .collect();
    // Serially first: the reference bytes.
    let serial: Vec<Vec<u8>> = targets.iter().map(|t| get(p, t).body).collect();
    let t0 = Instant::now();
    std::thread::scope(|scope| {
        let handles: Vec<_> = (0..12)
            .map(|k| {
                let (targets, serial) = (&targets, &serial);
                scope.spawn(move || {
                    for i in 0..targets.len() {
                        let j = (i + k) % targets.len();
                        let r = get(p, &targets[j]);
                        assert_eq!(r.status, 200, "{}", r.text());
                        assert_eq!(r.body, serial[j], "{}", targets[j]);
                        let r = get(p, "/api/info");
                        assert_eq!(r.status, 200);
                    }
                })
            })
            .collect();
        for h in handles {
            h.join().unwrap();
        }
    });
    let _ = writeln!(
        std::io::stderr(),
        "timing: 144 requests from 12 threads in {:.0} ms",
        t0.elapsed().as_secs_f64() * 1e3
    );
}

#[test]
fn a_newer_request_supersedes_an_older_one() {
    let s = start_with(Config {
        cache_entries: 0,
        ..Config::default()
    });
    let p = s.port;
    let q = |seq: u64| {
        format!("/api/map.png?spec=cie:type=12&{SUN}&bare=1&size=64&client=c1&slot=a&seq={seq}")
    };
    assert_eq!(get(p, &q(5)).status, 200);
    // Older than the newest seen: 409 at once.
    let r = get(p, &q(4));
    assert_eq!(r.status, 409);
    assert_eq!(r.json()["param"], "seq");
    // The same seq again, a newer one, another slot, another client: answered.
    assert_eq!(get(p, &q(5)).status, 200);
    assert_eq!(get(p, &q(6)).status, 200);
    assert_eq!(get(p, &q(5).replace("slot=a", "slot=b")).status, 200);
    assert_eq!(get(p, &q(1).replace("client=c1", "client=c2")).status, 200);
    // A slow request (Hosek-Wilkie, 1024 px) overtaken by a newer one of its slot: the older is
    // abandoned (409) unless it was already done; the newer is answered either way.
    let slow = |seq: u64| {
        format!(
            "/api/map.png?spec=hosek:T=3,albedo=0.1&{SUN}&bare=1&size=1024&client=c1&slot=slow&seq={seq}"
        )
    };
    let t0 = Instant::now();
    let older = std::thread::spawn(move || {
        let r = get(p, &slow(1));
        (r.status, t0.elapsed())
    });
    std::thread::sleep(std::time::Duration::from_millis(30));
    let newer = get(p, &slow(2).replace("size=1024", "size=32"));
    assert_eq!(newer.status, 200);
    let (status, took) = older.join().unwrap();
    assert!(status == 409 || status == 200, "{status}");
    let _ = writeln!(
        std::io::stderr(),
        "supersession: the older 1024 px request ended with {status} after {:.0} ms",
        took.as_secs_f64() * 1e3
    );
    assert_eq!(get(p, &slow(1)).status, 409);
}

/// A handler that panics on `/panic`.
struct Panicky;

impl Handler for Panicky {
    fn handle(&self, r: &Request) -> Response {
        if r.path == "/panic" {
            panic!("a bug in a handler");
        }
        Response::json(200, &serde_json::json!({ "path": r.path }))
    }
}

#[test]
fn a_panicking_handler_is_answered_500_and_the_server_goes_on() {
    let listener = std::net::TcpListener::bind("127.0.0.1:0").unwrap();
    let port = listener.local_addr().unwrap().port();
    let stop = skylum_view::http::shutdown_handle(&listener).unwrap();
    let handle = stop.clone();
    // One worker: the same thread must answer after the panic.
    let join = std::thread::spawn(move || {
        skylum_view::http::serve(
            listener,
            std::sync::Arc::new(Panicky),
            1,
            skylum_view::http::MAX_CONNECTIONS,
            &handle,
        )
    });
    for _ in 0..3 {
        let r = get(port, "/panic");
        assert_eq!(r.status, 500);
        assert!(r.json()["error"]
            .as_str()
            .unwrap()
            .contains("internal error"));
        assert_eq!(get(port, "/fine").json()["path"], "/fine");
    }
    stop.shutdown();
    join.join().unwrap().unwrap();
}

#[test]
fn a_busy_port_is_an_error_before_serving() {
    let s = start(None);
    let e = match Server::bind(Config {
        port: s.port,
        ..Config::default()
    }) {
        Ok(_) => panic!("bound a port in use"),
        Err(e) => e,
    };
    assert!(e.to_string().contains("the port is in use"), "{e}");
}
