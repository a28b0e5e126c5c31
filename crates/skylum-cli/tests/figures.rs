//! `skylum figures` and `skylum map`: files written, sizes announced, bad input refused.

mod common;
use common::*;

use std::path::{Path, PathBuf};

fn tmpdir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("skylum-fig-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Every `src="..."` and `href="..."` of an HTML text.
fn links(html: &str) -> Vec<(String, Option<(u32, u32)>)> {
    let mut out = Vec::new();
    for part in html.split('<').skip(1) {
        let attr = |name: &str| {
            part.split(&format!("{name}=\""))
                .nth(1)
                .and_then(|r| r.split('"').next())
                .map(str::to_string)
        };
        if let Some(src) = attr("src") {
            let w = attr("width").and_then(|v| v.parse().ok());
            let h = attr("height").and_then(|v| v.parse().ok());
            out.push((src, w.zip(h)));
        }
        if let Some(href) = attr("href") {
            out.push((href, None));
        }
    }
    out
}

#[test]
fn figures_writes_every_file_it_lists_and_pngs_have_the_announced_size() {
    let dir = tmpdir("all");
    let keep = dir.join("notes.txt");
    std::fs::write(&keep, "mine").unwrap();
    let out = skylum(&[
        "figures",
        "--out",
        dir.to_str().unwrap(),
        "--circle-size",
        "24",
        "--sun-zeniths",
        "30,70",
        "--turbidities",
        "1.6,2.4",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let html = std::fs::read_to_string(dir.join("index.html")).unwrap();
    let l = links(&html);
    assert!(l.len() >= 14, "{l:?}");
    let mut images = 0;
    for (name, size) in &l {
        let p = dir.join(name);
        assert!(p.is_file(), "index.html lists {name}, which is missing");
        if let Some((w, h)) = size {
            let img = image::open(&p).unwrap_or_else(|e| panic!("{name}: {e}"));
            assert_eq!((img.width(), img.height()), (*w, *h), "{name}");
            images += 1;
        }
    }
    assert_eq!(
        images, 9,
        "Figs. 1, 3, 4, 5, 6, 7, the table and two model sheets"
    );
    for id in [
        "fig1",
        "fig3",
        "fig4",
        "fig5",
        "fig6",
        "fig7",
        "table6",
        "models-relative",
        "models-absolute",
    ] {
        assert!(html.contains(&format!("id=\"{id}\"")), "{id}");
    }
    // Captions state the choices and count negative pixels (T = 1.6 has them).
    assert!(html.contains("Dv/Ev = 0.05..0.4"));
    assert!(html.contains("negative or invalid (red)"));
    // Text is escaped: the review's "<~ 1.25" must not open a tag.
    assert!(html.contains("&lt;~ 1.25") && !html.contains("<~"));
    assert!(html.contains("Hosek &amp; Wilkie"));
    assert!(
        std::fs::read_to_string(&keep).unwrap() == "mine",
        "existing files are never wiped"
    );
    // The CSV behind Fig. 1 has the published zenith value at T = 2, theta_s = 30.
    let csv = std::fs::read_to_string(dir.join("fig1-preetham-zenith-luminance.csv")).unwrap();
    let row = csv.lines().find(|r| r.starts_with("30,2.0,")).unwrap();
    let v: f64 = row.split(',').nth(2).unwrap().parse().unwrap();
    assert!((v - 5886.743).abs() < 1e-2, "{v}");
}

#[test]
fn figures_bad_input() {
    let dir = tmpdir("bad");
    let d = dir.to_str().unwrap();
    let check = |args: &[&str], needle: &str| {
        let out = skylum(args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: {err}");
        assert!(!err.contains("panicked"));
    };
    check(
        &["figures", "--out", d, "--projection", "mercator"],
        "unknown projection",
    );
    check(
        &["figures", "--out", d, "--circle-size", "0"],
        "--circle-size 0",
    );
    check(&["figures", "--out", d, "--sun-zeniths", "30,95"], "0..=90");
    check(
        &["figures", "--out", d, "--cie-dv-ev", "0.5..0.1"],
        "MIN..MAX",
    );
    let file = dir.join("a-file");
    std::fs::write(&file, "x").unwrap();
    check(
        &["figures", "--out", file.to_str().unwrap()],
        "not a folder",
    );
    check(
        &["figures", "--out", file.join("sub").to_str().unwrap()],
        "cannot create",
    );
}

#[test]
fn map_writes_a_png_and_refuses_bad_input() {
    let dir = tmpdir("map");
    let png = dir.join("m.png");
    let out = skylum(&[
        "map",
        "--model",
        "preetham:T=3",
        "--sun-zenith",
        "40",
        "--lower",
        "preetham-cie:T=3",
        "--size",
        "64",
        "-o",
        png.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(image::open(&png).is_ok());
    let bad = |args: &[&str], needle: &str| {
        let out = skylum(args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{err}");
        assert!(err.contains(needle), "{err}");
    };
    let p = png.to_str().unwrap();
    bad(
        &[
            "map",
            "--model",
            "cie:type=12",
            "--sun-zenith",
            "40",
            "-o",
            p,
        ],
        "--relative",
    );
    bad(
        &[
            "map",
            "--model",
            "cie:type=12",
            "--sun-zenith",
            "40",
            "--relative",
            "--size",
            "0",
            "-o",
            p,
        ],
        "--size 0",
    );
    bad(
        &[
            "map",
            "--model",
            "cie:type=12",
            "--sun-zenith",
            "40",
            "--relative",
            "--projection",
            "x",
            "-o",
            p,
        ],
        "unknown projection",
    );
    bad(
        &[
            "map",
            "--model",
            "cie:type=12",
            "--sun-zenith",
            "40",
            "--relative",
            "-o",
            "/tmp/x.jpg",
        ],
        ".png",
    );
    let unwritable = Path::new("/nonexistent-dir/m.png");
    bad(
        &[
            "map",
            "--model",
            "cie:type=12",
            "--sun-zenith",
            "40",
            "--relative",
            "-o",
            unwritable.to_str().unwrap(),
        ],
        "does not exist",
    );
}
