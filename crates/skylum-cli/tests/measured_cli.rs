//! Integration tests of `skylum sun`, `compare`, `fit` and the measured-sky readers.

use std::process::{Command, Output};

fn skylum(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_skylum"))
        .args(args)
        .output()
        .expect("run skylum")
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

/// Asserts exit status 2, a message containing every `needle`, and no panic.
fn assert_bad(out: &Output, needles: &[&str]) {
    let err = text(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "stderr: {err}");
    assert!(!err.contains("panicked"), "{err}");
    for n in needles {
        assert!(err.contains(n), "missing '{n}' in: {err}");
    }
}

fn value(out: &str, key: &str) -> f64 {
    let line = out
        .lines()
        .find(|l| l.starts_with(key))
        .unwrap_or_else(|| panic!("no '{key}' in {out}"));
    line[key.len()..]
        .split_whitespace()
        .next()
        .unwrap()
        .parse()
        .unwrap()
}

#[test]
fn sun_prints_the_spa_reference_case() {
    let out = skylum(&[
        "sun",
        "--lat",
        "39.742476",
        "--lon",
        "-105.1786",
        "--time",
        "2003-10-17T12:30:30-07:00",
        "--elevation",
        "1830.14",
        "--pressure",
        "820",
        "--temperature",
        "11",
        "--delta-t",
        "67",
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let s = text(&out.stdout);
    assert!((value(&s, "zenith:") - 50.11162).abs() < 1e-4, "{s}");
    assert!((value(&s, "azimuth:") - 194.34024).abs() < 1e-4, "{s}");
    let p = skylum(&[
        "sun",
        "--lat",
        "39.742476",
        "--lon",
        "-105.1786",
        "--time",
        "2003-10-17T12:30:30-07:00",
        "--algorithm",
        "preetham",
    ]);
    let s = text(&p.stdout);
    assert!(s.contains("algorithm: preetham"), "{s}");
    assert!((value(&s, "zenith:") - 50.11).abs() < 1.0, "{s}");
}

#[test]
fn sun_options_are_checked() {
    assert_bad(
        &skylum(&[
            "sun",
            "--lat",
            "95",
            "--lon",
            "0",
            "--time",
            "2003-10-17T12:30:30Z",
        ]),
        &["latitude"],
    );
    assert_bad(
        &skylum(&[
            "sun",
            "--lat",
            "40",
            "--lon",
            "0",
            "--time",
            "2003-10-17 12:30",
        ]),
        &["--time", "RFC 3339"],
    );
    // Every command with --sun-zenith takes --lat/--lon/--time instead.
    let z = skylum(&[
        "zenith",
        "--model",
        "preetham:T=3",
        "--lat",
        "42.44",
        "--lon",
        "-76.48",
        "--time",
        "2013-05-27T12:00:00-04:00",
    ]);
    assert!(z.status.success(), "{}", text(&z.stderr));
    assert!(
        text(&z.stdout).contains("sun: zenith 24.8"),
        "{}",
        text(&z.stdout)
    );
    assert_bad(
        &skylum(&[
            "zenith",
            "--model",
            "preetham:T=3",
            "--lat",
            "1",
            "--sun-zenith",
            "3",
        ]),
        &["not both"],
    );
    assert_bad(
        &skylum(&[
            "zenith",
            "--model",
            "preetham:T=3",
            "--time",
            "2013-05-27T12:00:00-04:00",
        ]),
        &["missing --lat, --lon"],
    );
    assert_bad(
        &skylum(&[
            "zenith",
            "--model",
            "preetham:T=3",
            "--lat",
            "42.44",
            "--lon",
            "-76.48",
            "--time",
            "2013-05-27T01:00:00-04:00",
        ]),
        &["below the horizon"],
    );
    assert_bad(
        &skylum(&["zenith", "--model", "preetham:T=3"]),
        &["--sun-zenith"],
    );
}
