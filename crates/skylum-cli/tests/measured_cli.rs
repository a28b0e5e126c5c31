//! Integration tests of `skylum sun`, `compare`, `fit` and the measured-sky readers.

mod common;
use common::*;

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

/// Text with every run of blanks as one space (the text tables are aligned).
fn squeeze(s: &str) -> String {
    s.lines()
        .map(|l| l.split_whitespace().collect::<Vec<_>>().join(" "))
        .collect::<Vec<_>>()
        .join("\n")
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
    assert!(squeeze(&s).contains("algorithm: preetham"), "{s}");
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
        squeeze(&text(&z.stdout)).contains("sun: zenith 24.8"),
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

fn tmp_dir(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("skylum-measured-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn tmp_file(name: &str, contents: &str) -> String {
    let p = tmp_dir(name).join(name);
    std::fs::write(&p, contents).unwrap();
    p.to_str().unwrap().to_string()
}

#[test]
fn compare_known_ratio_and_formats() {
    let out = skylum(&[
        "compare",
        "--a",
        "cie:type=12,Lz=5000",
        "--b",
        "cie:type=12,Lz=2500",
        "--sun-zenith",
        "0..60:30",
        "--format",
        "csv",
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let s = text(&out.stdout);
    let rows: Vec<&str> = s.lines().skip(1).collect();
    assert_eq!(rows.len(), 3, "{s}");
    for r in rows {
        let f: Vec<&str> = r.split(',').collect();
        assert_eq!(f[2], "absolute");
        assert_eq!(f[3], "1", "the scale k of a non-relative comparison");
        for v in &f[4..10] {
            assert!((v.parse::<f64>().unwrap() - 2.0).abs() < 1e-12, "{r}");
        }
    }
    let rel = skylum(&[
        "compare",
        "--a",
        "preetham:T=3",
        "--b",
        "cie:type=12",
        "--sun-zenith",
        "40",
    ]);
    assert!(
        text(&rel.stdout).contains("luminance relative to each sky's zenith"),
        "{}",
        text(&rel.stdout)
    );
    let json = skylum(&[
        "compare",
        "--a",
        "cie:type=1",
        "--b",
        "cie:type=16",
        "--lat",
        "42.44",
        "--lon",
        "-76.48",
        "--time",
        "2013-05-27T12:00:00-04:00",
        "--format",
        "json",
    ]);
    let v: serde_json::Value = serde_json::from_slice(&json.stdout).unwrap();
    assert_eq!(v["rows"].as_array().unwrap().len(), 1);
    assert_bad(
        &skylum(&[
            "compare",
            "--a",
            "cie:type=17",
            "--b",
            "cie:type=1",
            "--sun-zenith",
            "30",
        ]),
        &["--a cie:type=17"],
    );
    assert_bad(
        &skylum(&[
            "compare",
            "--a",
            "cie:type=1",
            "--b",
            "cie:type=1",
            "--sun-zenith",
            "10..x",
        ]),
        &["--sun-zenith 10..x"],
    );
}

/// A CSV scan of a model: 4 rings and the zenith, values from the library.
fn model_scan(spec: &str, sun_zenith: f64, sun_azimuth: f64) -> String {
    use skylum::angles::{SkyDirection, Sun};
    let sky = skylum::models::Model::parse(spec)
        .unwrap()
        .sky(Sun::from_degrees(sun_zenith, sun_azimuth).unwrap())
        .unwrap();
    let mut s = format!("# sun_zenith: {sun_zenith}\n# sun_azimuth: {sun_azimuth}\naltitude_deg,azimuth_deg,luminance\n");
    for (alt, n) in [(12.0, 32), (34.0, 24), (53.0, 16), (72.0, 8), (90.0, 1)] {
        for k in 0..n {
            let az = 360.0 * k as f64 / n as f64;
            let l = sky
                .sample(&SkyDirection::from_degrees(90.0 - alt, az).unwrap())
                .luminance
                .unwrap();
            s.push_str(&format!("{alt},{az},{l}\n"));
        }
    }
    s
}

#[test]
fn fit_recovers_a_model_from_a_csv_scan_and_from_a_spec() {
    let p = tmp_file("scan.csv", &model_scan("preetham:T=3.1", 40.0, 200.0));
    let out = skylum(&["fit", "--model", "preetham", "--to", &p, "--format", "json"]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let fits = v["targets"][0]["fits"].as_array().unwrap();
    assert_eq!(fits.len(), 2);
    for f in fits {
        assert_eq!(f["best"]["spec"], "preetham:T=3.1", "{f}");
        assert!(f["best"]["error"].as_f64().unwrap() < 1e-4);
    }
    let p = tmp_file("cie.csv", &model_scan("cie:type=7,Lz=4000", 50.0, 90.0));
    let out = skylum(&["fit", "--model", "cie", "--to", &p]);
    let s = text(&out.stdout);
    assert!(s.contains("best:      cie:type=7,Lz=4000 "), "{s}");
    assert!(s.contains("runner-up: cie:type="), "{s}");
    // The printed spec is accepted by every command.
    let out = skylum(&[
        "fit",
        "--model",
        "preetham",
        "--to",
        "preetham:T=4.25",
        "--sun-zenith",
        "30",
    ]);
    let s = text(&out.stdout);
    assert!(s.contains("best:      preetham:T=4.25 "), "{s}");
    let out = skylum(&[
        "fit",
        "--model",
        "preetham-cie",
        "--to",
        "cie:type=12",
        "--sun-zenith",
        "30..60:15",
        "--grid",
        "30",
    ]);
    let s = text(&out.stdout);
    assert_eq!(s.matches("relative (k free):").count(), 3, "{s}");
    assert!(!s.contains("absolute (k = 1)"), "{s}");
}

#[test]
fn fit_reads_a_kider_capture() {
    // Spectra proportional to a CIE type 12 sky (flat spectrum, so Y = 683 c sum ybar), the sun
    // at 12:00 EDT at Cornell (SPA): azimuth about 143 deg.
    let dir = tmp_dir("kider").join("2013-05-27___12.00.00");
    write_kider_capture(&dir, 24.84, 1.0);
    let d = dir.to_str().unwrap();
    let out = skylum(&[
        "fit",
        "--model",
        "cie",
        "--to",
        d,
        "--kider-azimuth-offset",
        "10",
        "--bad",
        "0",
    ]);
    let s = text(&out.stdout);
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert!(s.contains("80 samples used, 1 left out"), "{s}");
    // The sun is the SPA's (zenith 24.8445), a little off the one the test sky was made with,
    // so Lz and the error are close to, not exactly, 4000 and 0.
    let best = s.lines().find(|l| l.contains("best:")).unwrap();
    assert!(
        best.contains("cie:type=12,Lz=399") || best.contains("cie:type=12,Lz=400"),
        "{s}"
    );
    assert!(best.contains("error 0.000"), "{s}");
    let auto = skylum(&["fit", "--model", "cie", "--to", d]);
    let s = text(&auto.stdout);
    assert!(s.contains("fitted jointly with the CIE skies"), "{s}");
    assert!(s.contains("deg statistical"), "{s}");
    assert!(s.contains("best:      cie:type=12"), "{s}");
}

#[test]
fn bad_measured_input_is_exit_2_with_file_and_line() {
    assert_bad(
        &skylum(&["fit", "--model", "cie", "--to", "/nonexistent/scan.csv"]),
        &["--to /nonexistent/scan.csv", "not a file or directory"],
    );
    let p = tmp_file(
        "nocol.csv",
        "# sun_zenith: 30\naltitude_deg,luminance\n30,100\n",
    );
    assert_bad(
        &skylum(&["fit", "--model", "cie", "--to", &p]),
        &["nocol.csv:2: missing column azimuth_deg"],
    );
    let p = tmp_file(
        "bad.csv",
        "# sun_zenith: 30\naltitude_deg,azimuth_deg,luminance\n30,0,100\n30,10,NaN\n40,0,-2\n-3,0,5\n30,0,7\n",
    );
    let out = skylum(&["fit", "--model", "cie", "--to", &p]);
    assert_bad(
        &out,
        &[
            "bad.csv:4:",
            "bad.csv:5:",
            "bad.csv:6:",
            "bad.csv:7: duplicate",
        ],
    );
    assert!(!text(&out.stderr).contains("bad.csv:3:"));
    let p = tmp_file(
        "time.csv",
        "# time: 2013-05-27T12:00:00-04:00\naltitude_deg,azimuth_deg,luminance\n30,0,100\n",
    );
    assert_bad(
        &skylum(&["fit", "--model", "cie", "--to", &p]),
        &["time.csv:1: a time needs a place"],
    );
    let p = tmp_file(
        "nosun.csv",
        "altitude_deg,azimuth_deg,luminance\n30,0,100\n",
    );
    assert_bad(
        &skylum(&["fit", "--model", "cie", "--to", &p]),
        &["no sun position"],
    );
    let ok = skylum(&["fit", "--model", "cie", "--to", &p, "--sun-zenith", "30"]);
    assert!(ok.status.success(), "{}", text(&ok.stderr));
}

fn png_size(path: &std::path::Path) -> (u32, u32) {
    let img = image::open(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    (img.width(), img.height())
}

#[test]
fn pictures_of_compare_fit_and_measured_maps() {
    let dir = tmp_dir("pictures");
    let m = dir.join("ratio.png");
    let out = skylum(&[
        "compare",
        "--a",
        "preetham:T=2.4",
        "--b",
        "cie:type=12",
        "--sun-zenith",
        "30..60:30",
        "--map",
        m.to_str().unwrap(),
        "--map-size",
        "120",
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    for z in ["30", "60"] {
        let f = dir.join(format!("ratio-z{z}.png"));
        let (w, h) = png_size(&f);
        assert!(w > 120 && h > 120, "{w}x{h}");
    }
    let scan = tmp_file("pic.csv", &model_scan("preetham:T=3.1", 40.0, 200.0));
    let res = dir.join("res.png");
    let cut = dir.join("cut.svg");
    let out = skylum(&[
        "fit",
        "--model",
        "cie",
        "--to",
        &scan,
        "--residual-map",
        res.to_str().unwrap(),
        "--cut",
        cut.to_str().unwrap(),
        "--map-size",
        "150",
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert!(png_size(&res).0 > 150);
    let svg = std::fs::read_to_string(&cut).unwrap();
    assert!(
        svg.contains("<svg") && svg.contains("solar vertical"),
        "{}",
        &svg[..200.min(svg.len())]
    );
    let map = dir.join("scan.png");
    let out = skylum(&[
        "map",
        "--measured",
        &scan,
        "--fill",
        "-o",
        map.to_str().unwrap(),
        "--size",
        "160",
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert!(
        text(&out.stderr).contains("81 samples, 0 flagged bad"),
        "{}",
        text(&out.stderr)
    );
    assert!(png_size(&map).0 > 160);
    assert_bad(
        &skylum(&[
            "map",
            "--measured",
            &scan,
            "-o",
            dir.join("x.jpg").to_str().unwrap(),
        ]),
        &["ending in .png"],
    );
    assert_bad(
        &skylum(&[
            "fit",
            "--model",
            "cie",
            "--to",
            &scan,
            "--cut",
            dir.join("c.txt").to_str().unwrap(),
        ]),
        &[".png or .svg"],
    );
}

#[test]
fn figures_with_a_measured_scan_add_fig2_and_the_measured_cut() {
    let dir = tmp_dir("figs");
    let scan = tmp_file("fig.csv", &model_scan("cie:type=12,Lz=3000", 70.0, 120.0));
    let out = skylum(&[
        "figures",
        "--out",
        dir.join("out").to_str().unwrap(),
        "--measured",
        &scan,
        "--sun-zeniths",
        "30",
        "--turbidities",
        "2",
        "--circle-size",
        "40",
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let o = dir.join("out");
    assert!(png_size(&o.join("fig2-measured.png")).0 > 120);
    let csv = std::fs::read_to_string(o.join("fig2-measured.csv")).unwrap();
    assert_eq!(csv.lines().count(), 82, "header + 81 samples");
    let html = std::fs::read_to_string(o.join("index.html")).unwrap();
    assert!(
        html.contains("fig2-measured.png"),
        "index.html lacks Fig. 2"
    );
    // Fig. 3 is drawn at the scan's sun zenith, with the measured line.
    assert!(
        html.contains("the measured scan"),
        "Fig. 3 caption lacks the measured line"
    );
    assert!(
        html.contains("sun zenith 70.00 deg") || html.contains("--cut-sun-zenith 70"),
        "{}",
        &html[..html.len().min(3000)]
    );
    assert_bad(
        &skylum(&[
            "figures",
            "--out",
            dir.join("o2").to_str().unwrap(),
            "--measured",
            "/nonexistent",
        ]),
        &["/nonexistent"],
    );
}

/// A map whose picture cannot be written after the work (here a `.png` link to `/dev/full`,
/// written in place as special files are) is a late failure, status 1, for a measured scan as
/// for a model; the device stays a device.
#[cfg(target_os = "linux")]
#[test]
fn a_late_map_write_failure_is_status_1() {
    let dir = tmp_dir("full-map");
    let png = dir.join("full.png");
    let _ = std::fs::remove_file(&png);
    std::os::unix::fs::symlink("/dev/full", &png).unwrap();
    let scan = tmp_file(
        "full-scan.csv",
        &model_scan("cie:type=12,Lz=4000", 40.0, 180.0),
    );
    let png = png.to_str().unwrap();
    for args in [
        vec!["map", "--measured", &scan, "-o", png],
        vec![
            "map",
            "--model",
            "cie:type=12,Lz=4000",
            "--sun-zenith",
            "40",
            "-o",
            png,
        ],
    ] {
        let out = skylum(&args);
        assert_eq!(
            out.status.code(),
            Some(1),
            "{args:?}: {}",
            text(&out.stderr)
        );
        assert!(
            text(&out.stderr).contains("full.png"),
            "{}",
            text(&out.stderr)
        );
    }
    use std::os::unix::fs::FileTypeExt;
    assert!(std::fs::metadata("/dev/full")
        .unwrap()
        .file_type()
        .is_char_device());
}
