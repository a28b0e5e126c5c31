//! `skylum daymtx` and `skylum radiance` end to end: files written, read back, refusals.

mod common;

use common::{assert_bad, skylum, text};
use skylum_radiance::matrix::read_matrix;
use std::path::PathBuf;

fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("skylum-daymtx-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn wea() -> String {
    let mut s = String::from(
        "place Golden_USA\nlatitude 39.74\nlongitude 105.18\ntime_zone 105\nsite_elevation 1829\n\
         weather_data_file_units 1\n",
    );
    for h in 1..=24 {
        let t = h as f64 - 0.5;
        let day = (-((t - 12.3) / 3.5f64).powi(2)).exp();
        let (dni, dhi) = if (6..=19).contains(&h) {
            ((800.0 * day).round(), (30.0 + 120.0 * day).round())
        } else {
            (0.0, 0.0)
        };
        s.push_str(&format!("6 21 {t:.1} {dni} {dhi}\n"));
    }
    s
}

#[test]
fn every_format_reads_back_the_same_matrix() {
    let d = dir("formats");
    let w = d.join("golden.wea");
    std::fs::write(&w, wea()).unwrap();
    let mut mats = Vec::new();
    for f in ["ascii", "float", "double"] {
        let o = d.join(format!("sky.{f}.mtx"));
        let out = skylum(&[
            "daymtx",
            "--weather",
            w.to_str().unwrap(),
            "--format",
            f,
            "-o",
            o.to_str().unwrap(),
        ]);
        assert!(out.status.success(), "{}", text(&out.stderr));
        assert!(
            text(&out.stderr).contains("146x24"),
            "{}",
            text(&out.stderr)
        );
        let m = read_matrix(&std::fs::read(&o).unwrap()).unwrap();
        assert_eq!((m.rows, m.cols, m.ncomp), (146, 24, 3));
        assert!(m.header.iter().any(|l| l == &format!("FORMAT={f}")));
        assert!(m.header.iter().any(|l| l.starts_with("LATLONG= 39.74")));
        mats.push(m);
    }
    let f32s = |m: &skylum_radiance::matrix::Matrix| -> Vec<f32> {
        m.data.iter().map(|&v| v as f32).collect()
    };
    assert_eq!(f32s(&mats[0]), f32s(&mats[1]));
    assert_eq!(f32s(&mats[1]), f32s(&mats[2]));
    // Night columns are zero, noon is not.
    assert_eq!(mats[1].get(100, 0), [0.0; 3]);
    assert!(mats[1].get(100, 12)[0] > 0.0);
    // The night is reported, counted.
    let out = skylum(&[
        "daymtx",
        "--weather",
        w.to_str().unwrap(),
        "--patches",
        "reinhart:2",
        "--hours",
        "10..14",
        "--sky-only",
        "-o",
        "-",
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let m = read_matrix(&out.stdout).unwrap();
    assert_eq!((m.rows, m.cols), (578, 5));
    let all = skylum(&["daymtx", "--weather", w.to_str().unwrap(), "-o", "-"]);
    assert!(text(&all.stderr).contains("night"), "{}", text(&all.stderr));
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn every_io_mode_writes_the_same_file() {
    // Past the page cache (O_DIRECT, or its buffered fallback where the file system refuses
    // it), through it, and `auto` (buffered at this size): the same bytes, the same matrix,
    // and no temporary file left. An unknown mode is refused before any work.
    let d = dir("io");
    let w = d.join("golden.wea");
    std::fs::write(&w, wea()).unwrap();
    let ws = w.to_str().unwrap();
    let mut files = Vec::new();
    for mode in ["direct", "buffered", "auto"] {
        let o = d.join("sky.mtx");
        let os = o.to_str().unwrap();
        let out = skylum(&[
            "daymtx",
            "--weather",
            ws,
            "--patches",
            "reinhart:2",
            "--format",
            "float",
            "--io",
            mode,
            "-o",
            os,
        ]);
        assert!(out.status.success(), "{mode}: {}", text(&out.stderr));
        let bytes = std::fs::read(&o).unwrap();
        let m = read_matrix(&bytes).unwrap();
        assert_eq!((m.rows, m.cols), (578, 24), "{mode}");
        // The header names the command line (which differs); the values must not.
        files.push(m.data);
        let names: Vec<_> = std::fs::read_dir(&d)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names.len(), 2, "{mode}: {names:?}");
    }
    assert!(files[0] == files[1] && files[1] == files[2]);
    assert_bad(
        &skylum(&["daymtx", "--weather", ws, "--io", "fast", "-o", "-"]),
        &["--io fast", "auto, direct or buffered"],
    );
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn refusals_name_the_flag_or_the_line() {
    let d = dir("refusals");
    let w = d.join("golden.wea");
    std::fs::write(&w, wea()).unwrap();
    let ws = w.to_str().unwrap();
    let o = d.join("x.mtx");
    let os = o.to_str().unwrap();
    assert_bad(
        &skylum(&[
            "daymtx",
            "--weather",
            ws,
            "--patches",
            "reinhart:0",
            "-o",
            os,
        ]),
        &["--patches", "reinhart:N"],
    );
    assert_bad(
        &skylum(&["daymtx", "--weather", ws, "--format", "png", "-o", os]),
        &["--format png", "ascii, float or double"],
    );
    assert_bad(
        &skylum(&["daymtx", "--weather", ws, "--hours", "5..2", "-o", os]),
        &["--hours 5..2"],
    );
    assert_bad(
        &skylum(&["daymtx", "--weather", ws, "--hours", "1..99", "-o", os]),
        &["--hours 1..99", "24 records"],
    );
    assert_bad(
        &skylum(&["daymtx", "--weather", ws, "-o", "/nonexistent-dir/x.mtx"]),
        &["does not exist"],
    );
    let bad = wea().replace("6 21 12.5", "6 21 x");
    std::fs::write(&w, bad).unwrap();
    assert_bad(
        &skylum(&["daymtx", "--weather", ws, "-o", os]),
        &["golden.wea:19:", "hour"],
    );
    assert!(!o.exists());
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn radiance_scene_files() {
    let d = dir("scene");
    let o = d.join("sky.rad");
    let out = skylum(&[
        "radiance",
        "--model",
        "preetham:T=3",
        "--sun-zenith",
        "40",
        "--sun-azimuth",
        "200",
        "-o",
        o.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let rad = std::fs::read_to_string(&o).unwrap();
    assert!(rad.contains("void brightdata skyfunc"), "{rad}");
    assert!(rad.contains("sky.dat sky.cal"), "{rad}");
    assert!(rad.contains("solar source sun"), "{rad}");
    assert!(rad.contains("179"), "{rad}");
    let dat = std::fs::read_to_string(d.join("sky.dat")).unwrap();
    assert!(dat.starts_with("2\n0 90 91\n0 360 361\n"));
    assert!(std::fs::read_to_string(d.join("sky.cal"))
        .unwrap()
        .contains("skylum_azi"));
    assert_bad(
        &skylum(&[
            "radiance",
            "--model",
            "cie:type=12",
            "--sun-zenith",
            "40",
            "-o",
            o.to_str().unwrap(),
        ]),
        &["relative only", "Lz="],
    );
    assert_bad(
        &skylum(&[
            "radiance",
            "--model",
            "cie:type=12,Lz=5000",
            "--sun-zenith",
            "40",
            "-o",
            "x.png",
        ]),
        &[".rad"],
    );
    std::fs::remove_dir_all(&d).ok();
}
