//! Integration tests: run the `skylum` binary.

mod common;
use common::*;

const DIRS: &str = "zenith_deg,azimuth_deg\n0,0\n45,180\n60,0\n";

fn tmp(name: &str, contents: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("skylum-cli-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, contents).unwrap();
    p
}

#[test]
fn eval_on_a_file_and_on_stdin_agree() {
    let p = tmp("dirs.csv", DIRS);
    let a = skylum_in(
        &[
            "eval",
            "--model",
            "preetham:T=2.4",
            "--sun-zenith",
            "30",
            "--directions",
            p.to_str().unwrap(),
        ],
        None,
    );
    let b = skylum_in(
        &["eval", "--model", "preetham:T=2.4", "--sun-zenith", "30"],
        Some(DIRS),
    );
    assert!(a.status.success(), "{}", text(&a.stderr));
    assert_eq!(a.stdout, b.stdout);
    let out = text(&a.stdout);
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(
        lines[0],
        "zenith_deg,azimuth_deg,gamma_deg,luminance,relative,x,y"
    );
    assert_eq!(lines.len(), 4);
    // The zenith row: gamma = sun zenith, relative = 1, luminance = Yz from eqs. (1)-(2).
    let z: Vec<f64> = lines[1].split(',').map(|v| v.parse().unwrap()).collect();
    assert!((z[2] - 30.0).abs() < 1e-9);
    assert!((z[4] - 1.0).abs() < 1e-12);
    let t: f64 = 2.4;
    let chi = (4.0 / 9.0 - t / 120.0) * (std::f64::consts::PI - 2.0 * 30f64.to_radians());
    let yz = ((4.0453 * t - 4.9710) * chi.tan() - 0.2155 * t + 2.4192) * 1000.0;
    assert!((z[3] - yz).abs() < 1e-6 * yz, "{} vs {yz}", z[3]);
    // Toward the sun at 60 deg zenith vs opposite: brighter near the sun.
    let row = |i: usize| -> Vec<f64> { lines[i].split(',').map(|v| v.parse().unwrap()).collect() };
    assert!(row(3)[3] > row(2)[3]);
    assert!((row(2)[2] - 75.0).abs() < 1e-9, "gamma opposite the sun");
    assert!(
        text(&a.stderr).is_empty(),
        "no warnings inside the fit: {}",
        text(&a.stderr)
    );
}

#[test]
fn eval_json_holds_the_same_numbers() {
    let csv = skylum_in(
        &[
            "eval",
            "--model",
            "preetham-cie:T=3",
            "--sun-zenith",
            "50",
            "--sun-azimuth",
            "120",
        ],
        Some(DIRS),
    );
    let json = skylum_in(
        &[
            "eval",
            "--model",
            "preetham-cie:T=3",
            "--sun-zenith",
            "50",
            "--sun-azimuth",
            "120",
            "--format",
            "json",
        ],
        Some(DIRS),
    );
    assert!(json.status.success());
    let v: serde_json::Value = serde_json::from_slice(&json.stdout).unwrap();
    assert_eq!(v["model"], "preetham-cie:T=3");
    let samples = v["samples"].as_array().unwrap();
    assert_eq!(samples.len(), 3);
    let csv_text = text(&csv.stdout);
    for (row, s) in csv_text.lines().skip(1).zip(samples) {
        let f: Vec<f64> = row.split(',').map(|x| x.parse().unwrap()).collect();
        assert_eq!(f[3], s["luminance"].as_f64().unwrap());
        assert_eq!(f[4], s["relative"].as_f64().unwrap());
        assert_eq!(f[6], s["y"].as_f64().unwrap());
    }
}

#[test]
fn diagnostics_are_warnings_and_the_data_still_comes_out() {
    let out = skylum_in(
        &["eval", "--model", "preetham:T=12", "--sun-zenith", "90"],
        Some(DIRS),
    );
    assert!(out.status.success());
    let err = text(&out.stderr);
    assert!(err.contains("warning"), "{err}");
    assert!(err.contains("non-positive-zenith-luminance"), "{err}");
    assert!(err.contains("haze"), "{err}");
    assert_eq!(text(&out.stdout).lines().count(), 4);
    let z = skylum_in(
        &["zenith", "--model", "preetham:T=12", "--sun-zenith", "90"],
        None,
    );
    assert!(z.status.success());
    assert!(text(&z.stdout).contains("-166.8"), "{}", text(&z.stdout));
}

#[test]
fn zenith_reports_luminance_and_chromaticity() {
    let out = skylum_in(
        &[
            "zenith",
            "--model",
            "preetham:T=2",
            "--sun-zenith",
            "30",
            "--format",
            "json",
        ],
        None,
    );
    assert!(out.status.success(), "{}", text(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    // models.md section 3: T = 2, theta_s = 30 -> 5.886743 kcd/m^2, x 0.251421, y 0.255924.
    assert!((v["luminance"].as_f64().unwrap() - 5886.743).abs() < 1e-3);
    assert!((v["x"].as_f64().unwrap() - 0.251421).abs() < 1e-6);
    assert!((v["y"].as_f64().unwrap() - 0.255924).abs() < 1e-6);
    assert_eq!(v["diagnostics"].as_array().unwrap().len(), 0);
}

#[test]
fn models_lists_every_model_with_parameters() {
    let out = skylum_in(&["models"], None);
    assert!(out.status.success());
    let s = text(&out.stdout);
    for n in [
        "preetham",
        "preetham-cie",
        "T ",
        "coefficients",
        "paper | code",
        ">= 1",
    ] {
        assert!(s.contains(n), "missing {n}");
    }
    let j = skylum_in(&["models", "--format", "json"], None);
    let v: serde_json::Value = serde_json::from_slice(&j.stdout).unwrap();
    assert!(v.as_array().unwrap().len() >= 2);
}

#[test]
fn bad_models_and_parameters() {
    let z =
        |model: &str, sz: &str| skylum_in(&["zenith", "--model", model, "--sun-zenith", sz], None);
    assert_bad(
        &z("nosuch:T=2", "30"),
        &["unknown model 'nosuch'", "preetham"],
    );
    assert_bad(
        &z("preetham:T=2,Q=1", "30"),
        &["no parameter 'Q'", "T, coefficients"],
    );
    assert_bad(&z("preetham", "30"), &["needs parameter 'T'"]);
    assert_bad(&z("preetham:T=0.9", "30"), &["preetham:T", ">= 1"]);
    assert_bad(&z("preetham:T=NaN", "30"), &["preetham:T", ">= 1"]);
    assert_bad(&z("preetham:T=inf", "30"), &["preetham:T"]);
    assert_bad(&z("preetham:T=abc", "30"), &["preetham:T", "a number"]);
    assert_bad(
        &z("preetham:T=2,coefficients=old", "30"),
        &["coefficients", "paper, code"],
    );
    assert_bad(&z("preetham:T=2", "91"), &["sun zenith", "0..=90"]);
    assert_bad(&z("preetham:T=2", "-1"), &["sun zenith", "0..=90"]);
    assert_bad(&z("preetham:T=2", "nan"), &["sun zenith"]);
    assert_bad(
        &skylum_in(&["zenith", "--model", "preetham:T=2"], None),
        &["--sun-zenith"],
    );
}

#[test]
fn bad_csv_names_file_and_line() {
    let p = tmp(
        "bad.csv",
        "zenith_deg,azimuth_deg\n10,0\n95,0\nx,1\n20,nan\n",
    );
    let out = skylum_in(
        &[
            "eval",
            "--model",
            "preetham:T=2",
            "--sun-zenith",
            "30",
            "--directions",
            p.to_str().unwrap(),
        ],
        None,
    );
    let f = p.display().to_string();
    assert_bad(
        &out,
        &[
            &format!("{f}:3"),
            "view zenith",
            &format!("{f}:4"),
            &format!("{f}:5"),
            "3 bad rows",
        ],
    );
    assert!(out.stdout.is_empty(), "nothing written on bad input");
    let out = skylum_in(
        &["eval", "--model", "preetham:T=2", "--sun-zenith", "30"],
        Some("zen,az\n1,2\n"),
    );
    assert_bad(&out, &["<stdin>:1", "zenith_deg", "azimuth_deg"]);
    let out = skylum_in(
        &["eval", "--model", "preetham:T=2", "--sun-zenith", "30"],
        Some("zenith_deg,azimuth_deg\n1\n"),
    );
    assert_bad(&out, &["<stdin>:2"]);
    let out = skylum_in(
        &[
            "eval",
            "--model",
            "preetham:T=2",
            "--sun-zenith",
            "30",
            "--directions",
            "/nonexistent/d.csv",
        ],
        None,
    );
    assert_bad(&out, &["/nonexistent/d.csv", "cannot open"]);
}

#[test]
fn cie_relative_only_leaves_luminance_empty() {
    let out = skylum_in(
        &[
            "eval",
            "--model",
            "cie:type=12",
            "--sun-zenith",
            "30",
            "--precision",
            "full",
        ],
        Some("zenith_deg,azimuth_deg\n45,180\n"),
    );
    assert!(out.status.success(), "{}", text(&out.stderr));
    let s = text(&out.stdout);
    let row: Vec<&str> = s.lines().nth(1).unwrap().split(',').collect();
    assert_eq!(row[3], "");
    assert!((row[4].parse::<f64>().unwrap() - 0.45445243068520).abs() < 1e-12);
    assert_eq!((row[5], row[6]), ("", ""));
}

#[test]
fn cie_absolute_from_lz_dv_and_tv() {
    let lum = |spec: &str| -> f64 {
        let out = skylum_in(
            &[
                "zenith",
                "--model",
                spec,
                "--sun-zenith",
                "45",
                "--format",
                "json",
                "--precision",
                "full",
            ],
            None,
        );
        assert!(out.status.success(), "{spec}: {}", text(&out.stderr));
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        v["luminance"].as_f64().unwrap()
    };
    assert_eq!(lum("cie:type=12,Lz=5000"), 5000.0);
    // Type 16: Dv = (7 pi / 9) Lz.
    let lz = lum("cie:type=16,Dv=20000");
    assert!(
        (lz - 20000.0 * 9.0 / (7.0 * std::f64::consts::PI)).abs() < 1e-6,
        "{lz}"
    );
    // models.md worked example: type 12, altitude 45, Tv = 3 -> 3.60 kcd/m^2.
    assert!((lum("cie:type=12,Tv=3") - 3600.0).abs() < 5.0);
    let kd = lum("cie:type=12,Dv=17470,zenith=kd");
    assert!((kd - 3600.0).abs() < 10.0, "{kd}");
}

#[test]
fn cie_types_table() {
    let out = skylum_in(&["cie-types"], None);
    assert!(out.status.success());
    let s = text(&out.stdout);
    assert!(s.contains("V-4") && s.contains("CIE Standard Clear Sky, low luminance turbidity"));
    assert!(s.contains("Moon & Spencer"));
    assert!(s.contains("not sourced"));
    let j = skylum_in(&["cie-types", "--format", "json"], None);
    let v: serde_json::Value = serde_json::from_slice(&j.stdout).unwrap();
    assert_eq!(v.as_array().unwrap().len(), 16);
    assert_eq!(v[11]["kittler_darula"]["A1"], 1.036);
}

#[test]
fn cie_bad_input() {
    let z = |model: &str| skylum_in(&["zenith", "--model", model, "--sun-zenith", "30"], None);
    assert_bad(&z("cie:type=0"), &["cie:type", "1..=16"]);
    assert_bad(&z("cie:type=17"), &["cie:type", "1..=16"]);
    assert_bad(&z("cie:type=2.5"), &["cie:type", "integer"]);
    assert_bad(&z("cie"), &["needs parameter 'type'"]);
    assert_bad(
        &z("cie:type=12,Lz=5000,Dv=20000"),
        &["Lz and Dv", "at most one"],
    );
    assert_bad(&z("cie:type=12,Dv=-5"), &["cie:Dv", "> 0"]);
    assert_bad(&z("cie:type=12,Lz=0"), &["cie:Lz", "> 0"]);
    assert_bad(&z("cie:type=3,Tv=3"), &["Tv", "11, 12 and 13"]);
    assert_bad(&z("cie:type=16,DvEv=0.2"), &["type 16"]);
    assert_bad(&z("cie:type=12,zenith=kd"), &["zenith=", "Dv="]);
}

#[test]
fn cie_kittler_darula_out_of_range_is_a_warning() {
    let out = skylum_in(
        &["zenith", "--model", "cie:type=12,Tv=3", "--sun-zenith", "5"],
        None,
    );
    assert!(out.status.success());
    assert!(text(&out.stderr).contains("formula-outside-range"));
}
