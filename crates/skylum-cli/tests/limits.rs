//! Sizes beyond the memory limit, and everything else `map` can check, are refused before any
//! work: at once, with status 2, and nothing written.

mod common;
use common::*;
use std::process::Command;
use std::time::{Duration, Instant};

fn scratch(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("skylum-limits-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Runs skylum and checks it refused within a second (no evaluation happened).
fn refused_at_once(args: &[&str], env: &[(&str, &str)], needles: &[&str]) {
    let t = Instant::now();
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_skylum"));
    cmd.args(args).env_remove("SKYLUM_MEMORY_LIMIT");
    for (k, v) in env {
        cmd.env(k, v);
    }
    let out = cmd.output().unwrap();
    assert!(
        t.elapsed() < Duration::from_secs(2),
        "{args:?} took {:?}",
        t.elapsed()
    );
    assert_bad_one_line(&out, needles);
}

#[test]
fn map_checks_everything_before_the_first_pixel() {
    let d = scratch("map");
    let png = d.join("m.png");
    let o = png.to_str().unwrap();
    let base = [
        "map",
        "--model",
        "cie:type=12,Lz=5000",
        "--sun-zenith",
        "40",
        "--size",
        "8192",
    ];
    let with = |extra: &[&'static str], o: &str| {
        let mut v: Vec<String> = base.iter().map(|s| s.to_string()).collect();
        v.extend(extra.iter().map(|s| s.to_string()));
        v.push("-o".into());
        v.push(o.into());
        v
    };
    let run = |v: Vec<String>, env: &[(&str, &str)], needles: &[&str]| {
        let refs: Vec<&str> = v.iter().map(|s| s.as_str()).collect();
        refused_at_once(&refs, env, needles);
    };
    // Today's main: 24 s and 3.2 GB before the bad lower model is noticed.
    run(
        with(&["--lower", "BAD", "--memory-limit", "64G"], o),
        &[],
        &["--lower BAD", "unknown model"],
    );
    run(
        with(&["--lower", "preetham:T=0.5", "--memory-limit", "64G"], o),
        &[],
        &["--lower preetham:T=0.5", "T"],
    );
    run(
        with(&["--lower", "cie:type=3", "--memory-limit", "64G"], o),
        &[],
        &["--lower cie:type=3", "relative only"],
    );
    // A missing folder: 18 s on today's main.
    let missing = d.join("no/such/m.png");
    run(
        with(&["--memory-limit", "64G"], missing.to_str().unwrap()),
        &[],
        &["-o", "does not exist"],
    );
    run(
        with(
            &["--memory-limit", "64G"],
            d.join("m.jpg").to_str().unwrap(),
        ),
        &[],
        &["-o", ".png"],
    );
    run(
        with(&["--orientation", "sideways"], o),
        &[],
        &["--orientation sideways", "sun-right, north-up"],
    );
    // The memory limit: 8192 px needs more than the default 4 GiB.
    run(
        with(&[], o),
        &[],
        &[
            "--size 8192: the map needs about",
            "--memory-limit",
            "SKYLUM_MEMORY_LIMIT",
        ],
    );
    run(
        with(&["--lower", "preetham:T=2.4"], o),
        &[],
        &["--size 8192: a split map of 2 skies"],
    );
    run(
        with(&[], o),
        &[("SKYLUM_MEMORY_LIMIT", "1G")],
        &["limit of 1.1 GB (1.0 GiB)"],
    );
    run(
        with(&["--memory-limit", "lots"], o),
        &[],
        &["--memory-limit lots", "not a size"],
    );
    run(
        with(&[], o),
        &[("SKYLUM_MEMORY_LIMIT", "12Q")],
        &["SKYLUM_MEMORY_LIMIT=12Q", "unit"],
    );
    let left: Vec<_> = std::fs::read_dir(&d).unwrap().collect();
    assert!(left.is_empty(), "{left:?}");
    std::fs::remove_dir_all(d).unwrap();
}

#[test]
fn a_raised_limit_lets_a_map_through() {
    let d = scratch("raised");
    let png = d.join("m.png");
    let args = [
        "map",
        "--model",
        "cie:type=12,Lz=5000",
        "--sun-zenith",
        "40",
        "--size",
        "300",
        "-o",
        png.to_str().unwrap(),
    ];
    let out = Command::new(env!("CARGO_BIN_EXE_skylum"))
        .args(args)
        .env("SKYLUM_MEMORY_LIMIT", "1M")
        .output()
        .unwrap();
    assert_bad(&out, &["--size 300: the map needs about"]);
    let out = Command::new(env!("CARGO_BIN_EXE_skylum"))
        .args(args)
        .arg("--memory-limit")
        .arg("100M")
        .env("SKYLUM_MEMORY_LIMIT", "1M")
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    assert!(png.exists());
    std::fs::remove_dir_all(d).unwrap();
}
