//! Fuzz targets for every reader of outside input: EPW, TMY3 and `.wea` weather files, the
//! measured-sky CSV, Kider et al. 2014 spectrum files and captures, model specs, `--spectral`
//! lists, the viewer's HTTP request head and its query strings.
//!
//! The machine has no nightly toolchain (cargo-fuzz needs one), so these are proptest targets:
//! each input is a seed of the corpus in `fuzz/seeds/` (real formats, small) with a random list
//! of edits applied (bytes replaced, inserted or deleted, tokens such as `1e308`, `NaN`, `-0`,
//! `24:30`, `02/29/2001` or a stray separator inserted, numbers replaced, lines repeated,
//! dropped or swapped, the text cut short). What must hold for every input:
//!
//! - no panic;
//! - an error names where it is (the file, or the option, or the query key) and is not empty;
//! - what is accepted is finite where it must be (irradiances, luminances, wavelengths).
//!
//! `SKYLUM_FUZZ_CASES` sets the inputs per target (default 200, well under a second each), or
//! `SKYLUM_FUZZ_SECONDS` the time per target, in batches of `SKYLUM_FUZZ_CASES`: `.ci/run` gives
//! each target 20 s. Longer runs:
//! `SKYLUM_FUZZ_SECONDS=600 cargo test --release -p skylum-cli --test fuzz -- --nocapture`.
//! A failing input is shrunk by proptest and printed; add it as a regression test next to the
//! reader it broke.

// The report of how many inputs each target ran goes to the test's standard output.
#![allow(clippy::disallowed_macros)]

use proptest::prelude::*;
use proptest::test_runner::{Config, TestRunner};
use std::path::Path;

fn cases() -> u32 {
    std::env::var("SKYLUM_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(200)
}

fn seeds(kind: &str) -> Vec<(String, Vec<u8>)> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../fuzz/seeds")
        .join(kind);
    let mut out: Vec<(String, Vec<u8>)> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| {
            let p = e.unwrap().path();
            (
                p.file_name().unwrap().to_string_lossy().into_owned(),
                std::fs::read(&p).unwrap(),
            )
        })
        .collect();
    out.sort();
    assert!(!out.is_empty(), "no seed in {}", dir.display());
    out
}

/// Seeds that are one input per line (specs, lists, queries).
fn line_seeds(kind: &str) -> Vec<(String, Vec<u8>)> {
    seeds(kind)
        .into_iter()
        .flat_map(|(name, bytes)| {
            String::from_utf8(bytes)
                .unwrap()
                .lines()
                .map(|l| (name.clone(), l.as_bytes().to_vec()))
                .collect::<Vec<_>>()
        })
        .collect()
}

/// Text that readers of numbers, dates and fields meet at their edges.
const TOKENS: &[&str] = &[
    "1e308",
    "-1e308",
    "1e40",
    "NaN",
    "nan",
    "inf",
    "-inf",
    "-0",
    "0",
    "9999",
    "-9900",
    "99999999999999999999",
    "24:30",
    "12:30",
    "00:00",
    "02/29/2001",
    "13/45/2001",
    ",",
    ",,",
    "\t",
    " ",
    "\n",
    "\r\n",
    "\r",
    "#",
    "# sun_zenith: 60\n",
    "=",
    ":",
    "..",
    "%",
    "%zz",
    "%00",
    "+",
    "\u{feff}",
    "\u{fffd}",
    "é",
    "\0",
    "\"",
    "..=",
    "e",
    ".",
    "..10000000:0.0001",
    "Content-Length: 5\r\n",
    "Transfer-Encoding: chunked\r\n",
    "Host: evil.example\r\n",
];

/// One edit: what, where (a fraction of the length), and a byte or token index.
#[derive(Debug, Clone)]
struct Edit {
    kind: u8,
    at: f64,
    arg: u16,
}

fn edit() -> impl Strategy<Value = Edit> {
    (0u8..9, 0.0f64..1.0, any::<u16>()).prop_map(|(kind, at, arg)| Edit { kind, at, arg })
}

/// The seed with the edits applied, in order.
fn mutate(seed: &[u8], edits: &[Edit]) -> Vec<u8> {
    let mut v = seed.to_vec();
    for e in edits {
        let n = v.len();
        let at = ((e.at * n as f64) as usize).min(n);
        let token = TOKENS[e.arg as usize % TOKENS.len()].as_bytes();
        let line = |v: &[u8]| {
            let start = v[..at]
                .iter()
                .rposition(|&b| b == b'\n')
                .map_or(0, |i| i + 1);
            let end = v[at..]
                .iter()
                .position(|&b| b == b'\n')
                .map_or(v.len(), |i| at + i + 1);
            (start, end)
        };
        match e.kind {
            0 if at < n => v[at] = e.arg as u8,
            1 => v.insert(at, e.arg as u8),
            2 if at < n => {
                v.remove(at);
            }
            3 => {
                v.splice(at..at, token.iter().copied());
            }
            4 => {
                let (s, t) = line(&v);
                let copy = v[s..t].to_vec();
                v.splice(t..t, copy);
            }
            5 => {
                let (s, t) = line(&v);
                v.drain(s..t);
            }
            6 => v.truncate(at),
            7 => {
                // The number around `at`, replaced by a token.
                let is_num = |b: u8| b.is_ascii_digit() || b == b'.' || b == b'-';
                let mut s = at;
                while s > 0 && is_num(v[s - 1]) {
                    s -= 1;
                }
                let mut t = at;
                while t < v.len() && is_num(v[t]) {
                    t += 1;
                }
                v.splice(s..t, token.iter().copied());
            }
            8 => {
                // Two lines swapped: this one and the next.
                let (s, t) = line(&v);
                if t < v.len() {
                    let rest = &v[t..];
                    let u = rest
                        .iter()
                        .position(|&b| b == b'\n')
                        .map_or(v.len(), |i| t + i + 1);
                    let (a, b) = (v[s..t].to_vec(), v[t..u].to_vec());
                    v.splice(s..u, b.into_iter().chain(a));
                }
            }
            _ => {}
        }
    }
    v
}

/// Seconds per target (`SKYLUM_FUZZ_SECONDS`), instead of a number of inputs.
fn seconds() -> Option<f64> {
    std::env::var("SKYLUM_FUZZ_SECONDS")
        .ok()
        .and_then(|v| v.parse().ok())
}

/// Runs `check` on mutations of `seeds`: [`cases`] inputs, or batches of them for
/// [`seconds`] when that is set.
fn fuzz(target: &str, seeds: Vec<(String, Vec<u8>)>, check: impl Fn(&str, &[u8])) {
    let n = seeds.len();
    let strategy = (0..n, proptest::collection::vec(edit(), 0..12));
    let t0 = std::time::Instant::now();
    let mut done = 0u64;
    loop {
        // A fresh runner per batch: its random source is seeded anew, so batches differ.
        let mut runner = TestRunner::new(Config {
            cases: cases(),
            failure_persistence: None,
            ..Config::default()
        });
        let result = runner.run(&strategy, |(k, edits)| {
            let (name, seed) = &seeds[k];
            let input = mutate(seed, &edits);
            check(name, &input);
            Ok(())
        });
        if let Err(e) = result {
            panic!("fuzz {target}: {e}");
        }
        done += u64::from(cases());
        match seconds() {
            Some(s) if t0.elapsed().as_secs_f64() < s => continue,
            _ => break,
        }
    }
    println!(
        "fuzz {target}: {done} inputs in {:.1} s",
        t0.elapsed().as_secs_f64()
    );
}

fn text(input: &[u8]) -> String {
    String::from_utf8_lossy(input).into_owned()
}

#[test]
fn fuzz_weather_files() {
    let mut all = seeds("epw");
    all.extend(seeds("tmy3"));
    all.extend(seeds("wea"));
    fuzz("weather (EPW, TMY3, .wea)", all, |name, input| {
        let source = format!("fuzz/{name}");
        // Through the bounded line reader, as daymtx reads a file (bytes, not only UTF-8).
        match skylum::weather::read_from(&source, input, skylum::weather::ReadLimits::default()) {
            Ok(w) => {
                for r in &w.records {
                    for v in [r.dni_w_m2, r.dhi_w_m2, r.ghi_w_m2, r.dnv_lx]
                        .into_iter()
                        .flatten()
                    {
                        assert!(v.is_finite() && v >= 0.0, "{source}: a record of {v}");
                    }
                    assert!(r.hour.is_finite() && (1..=12).contains(&r.month));
                }
                assert!(w.site.latitude_deg.is_finite() && w.site.longitude_deg.is_finite());
            }
            Err(e) => {
                let m = e.to_string();
                assert!(m.contains(&source), "the error names no file: {m}");
            }
        }
    });
}

#[test]
fn fuzz_measured_csv() {
    fuzz("measured CSV", seeds("measured_csv"), |name, input| {
        let source = format!("fuzz/{name}");
        let opts = skylum::measured::csv::CsvOptions::default();
        match skylum::measured::csv::parse(&source, &text(input), &opts) {
            Ok(sky) => {
                for s in &sky.samples {
                    assert!(
                        s.luminance.is_finite(),
                        "{source}: luminance {}",
                        s.luminance
                    );
                    if let Some([x, y]) = s.chromaticity {
                        assert!(x.is_finite() && y.is_finite());
                    }
                }
            }
            Err(e) => {
                let m = e.to_string();
                assert!(m.contains(&source), "the error names no file: {m}");
            }
        }
    });
}

#[test]
fn fuzz_kider_files() {
    fuzz(
        "Kider spectra and captures",
        seeds("kider"),
        |name, input| {
            let source = format!("fuzz/{name}");
            let contents = text(input);
            match skylum::measured::kider::parse_spectrum(&source, &contents) {
                Ok(s) => {
                    assert!(s.values.iter().all(|v| v.is_finite()), "{source}");
                    assert!(s.start_nm.is_finite() && s.step_nm > 0.0, "{source}");
                }
                Err(e) => {
                    let m = e.to_string();
                    assert!(m.contains(&source), "the error names no file: {m}");
                }
            }
            // As one file of a capture, under its own (possibly mutated) name too.
            let mutated_name = text(&mutate(name.as_bytes(), &[]));
            let files = vec![
                (name.to_string(), contents.clone()),
                (mutated_name, contents),
            ];
            let opts = skylum::measured::kider::KiderOptions::default();
            if let Err(e) = skylum::capture::parse_capture("2013-05-27___12.00.00", &files, &opts) {
                assert!(!e.to_string().is_empty());
            }
        },
    );
}

#[test]
fn fuzz_model_specs() {
    fuzz("model specs", line_seeds("spec"), |_, input| {
        let spec = text(input);
        match skylum::models::Model::parse(&spec) {
            // What is accepted reads back as itself.
            Ok(m) => {
                let again = skylum::models::Model::parse(&m.spec()).unwrap_or_else(|e| {
                    panic!("{spec}: its canonical spec {} fails: {e}", m.spec())
                });
                assert_eq!(again.spec(), m.spec());
            }
            Err(e) => assert!(!e.to_string().is_empty()),
        }
    });
}

#[test]
fn fuzz_spectral_lists() {
    fuzz("--spectral lists", line_seeds("spectral"), |_, input| {
        let list = text(input);
        match skylum_render::options::wavelengths("--spectral", &list) {
            Ok(nms) => {
                assert!(!nms.is_empty() && nms.len() <= skylum_render::options::MAX_WAVELENGTHS);
                assert!(nms.iter().all(|v| v.is_finite() && *v > 0.0), "{list}");
            }
            Err(e) => assert!(e.message.starts_with("--spectral"), "{}", e.message),
        }
    });
}

#[test]
fn fuzz_http_heads() {
    fuzz(
        "HTTP request heads",
        seeds("http_head"),
        |_, input| match skylum_view::http::parse_head(input) {
            skylum_view::http::Head::Complete(request, head, body, _) => {
                assert!(head <= input.len() && body <= skylum_view::http::MAX_BODY);
                assert!(!request.method.is_empty());
            }
            skylum_view::http::Head::Refused(status, message) => {
                assert!((400..500).contains(&status), "{status}");
                assert!(!message.is_empty());
            }
            skylum_view::http::Head::Partial => {
                assert!(input.len() < skylum_view::http::MAX_HEAD);
            }
        },
    );
}

#[test]
fn fuzz_queries() {
    fuzz("query strings", line_seeds("query"), |_, input| {
        let q = text(input);
        match skylum_view::query::parse(&q) {
            // What is accepted reads back the same once written again with every byte but
            // the unreserved ones escaped (RFC 3986 section 2.3).
            Ok(pairs) => {
                let esc = |t: &str| -> String {
                    t.bytes()
                        .map(|b| {
                            if b.is_ascii_alphanumeric() || b"-._~".contains(&b) {
                                (b as char).to_string()
                            } else {
                                format!("%{b:02X}")
                            }
                        })
                        .collect()
                };
                let again: Vec<String> = pairs
                    .iter()
                    .map(|(k, v)| format!("{}={}", esc(k), esc(v)))
                    .collect();
                let back = skylum_view::query::parse(&again.join("&")).unwrap();
                let kept: Vec<_> = pairs.iter().filter(|(k, _)| !k.is_empty()).collect();
                let back: Vec<_> = back.iter().filter(|(k, _)| !k.is_empty()).collect();
                assert_eq!(kept, back, "{q}");
            }
            Err(e) => assert!(!e.message.is_empty()),
        }
    });
}
