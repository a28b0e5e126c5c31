//! `skylum compare --spectral` (issue 22): per-band and all-band log-RMS errors and Bruneton's
//! spectral RMSE, the same numbers as the library's, in text, CSV and JSON; bad combinations end
//! with status 2 before any work.

mod common;
use common::*;
use skylum::angles::Sun;
use skylum::fit::Measure;
use skylum::models::Model;
use skylum::spectral_error::{spectral_errors, SpectralTarget};

const A: &str = "preetham:T=3";
const B: &str = "preetham:T=5";

/// The library's errors of B against A's spectra on the equal-area grid of `grid` bands.
fn library(
    zenith: f64,
    nms: &[f64],
    grid: usize,
    m: Measure,
) -> skylum::spectral_error::SpectralErrors {
    let sun = Sun::from_degrees(zenith, 0.0).unwrap();
    let a = Model::parse(A).unwrap().sky(sun).unwrap();
    let b = Model::parse(B).unwrap().sky(sun).unwrap();
    let t = SpectralTarget::from_sky(A, &a, nms, grid).unwrap();
    spectral_errors(&t, &b, m).unwrap()
}

#[test]
fn json_holds_the_library_numbers() {
    let out = skylum(&[
        "compare",
        "--a",
        A,
        "--b",
        B,
        "--sun-zenith",
        "35",
        "--grid",
        "20",
        "--spectral",
        "400..700:100",
        "--error",
        "relative",
        "--format",
        "json",
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["error"], "relative");
    assert_eq!(
        v["wavelengths_nm"],
        serde_json::json!([400.0, 500.0, 600.0, 700.0])
    );
    let want = library(35.0, &[400.0, 500.0, 600.0, 700.0], 20, Measure::Relative);
    let row = &v["rows"][0];
    assert_eq!(row["count"], 1600);
    let bands = row["bands"].as_array().unwrap();
    assert_eq!(bands.len(), 4);
    for (b, w) in bands.iter().zip(&want.bands) {
        assert_eq!(b["nm"].as_f64().unwrap(), w.nm);
        assert_eq!(b["rms_log"].as_f64().unwrap(), w.error);
        assert_eq!(b["scale_k"].as_f64().unwrap(), w.scale);
        assert_eq!(b["rmse_mw"].as_f64().unwrap(), w.rmse_mw);
    }
    assert_eq!(row["all"]["rms_log"].as_f64().unwrap(), want.error);
    assert_eq!(row["all"]["rmse_mw"].as_f64().unwrap(), want.rmse_mw);
    assert!(
        want.error > 0.05 && (want.scale - 1.0).abs() > 0.05,
        "{want:?}"
    );
}

#[test]
fn text_and_csv_show_every_band_and_all() {
    let args = [
        "compare",
        "--a",
        A,
        "--b",
        B,
        "--sun-zenith",
        "20..40:20",
        "--grid",
        "16",
        "--spectral",
        "450,550,650",
    ];
    let out = skylum(&args);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let t = text(&out.stdout);
    assert!(
        t.contains("compared: spectral radiance") && t.contains("at 3 wavelengths, 450..650 nm"),
        "{t}"
    );
    assert!(
        t.contains("error: absolute") && t.contains("rmse: Bruneton 2017"),
        "{t}"
    );
    for (z, block) in [(20.0, 0), (40.0, 1)] {
        let want = library(z, &[450.0, 550.0, 650.0], 16, Measure::Absolute);
        let head = format!("sun_zenith {z} deg, sun_azimuth 0 deg: 1024 directions, 0 excluded");
        let at = t.find(&head).unwrap_or_else(|| panic!("{head} in {t}"));
        let lines: Vec<&str> = t[at..].lines().skip(2).take(4).collect();
        for (line, band) in lines.iter().zip(&want.bands) {
            let f: Vec<&str> = line.split_whitespace().collect();
            assert_eq!(f[0], band.nm.to_string());
            assert_eq!(f[1], format!("{:.6}", band.error), "block {block}: {line}");
            assert_eq!(f[3], format!("{:.3}", band.rmse_mw), "{line}");
        }
        let all: Vec<&str> = lines[3].split_whitespace().collect();
        assert_eq!(all[0], "all");
        assert_eq!(all[1], format!("{:.6}", want.error));
        assert_eq!(all[2], "1.000000");
    }
    let mut csv = args.to_vec();
    csv.extend(["--format", "csv", "--error", "zenith"]);
    let out = skylum(&csv);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let c = text(&out.stdout);
    let lines: Vec<&str> = c.lines().collect();
    assert_eq!(
        lines[0],
        "sun_zenith_deg,sun_azimuth_deg,band_nm,error,rms_log,scale_k,rmse_mw_m2_sr_nm,count,excluded,non_positive"
    );
    assert_eq!(lines.len(), 1 + 2 * 4, "{c}");
    let want = library(40.0, &[450.0, 550.0, 650.0], 16, Measure::Zenith);
    let last: Vec<&str> = lines[8].split(',').collect();
    assert_eq!(&last[..4], &["40", "0", "all", "zenith"]);
    assert_eq!(last[4].parse::<f64>().unwrap(), want.error);
    assert_eq!(last[6].parse::<f64>().unwrap(), want.rmse_mw);
}

#[test]
fn bad_combinations_end_before_any_work() {
    let run = |extra: &[&str]| {
        let mut a = vec!["compare", "--sun-zenith", "30"];
        a.extend_from_slice(extra);
        skylum(&a)
    };
    assert_bad_one_line(
        &run(&["--a", "cie:type=12", "--b", B, "--spectral", "400..700:10"]),
        &[
            "--a cie:type=12",
            "--spectral 400..700:10",
            "'cie' has no spectra",
            "physical",
        ],
    );
    assert_bad_one_line(
        &run(&[
            "--a",
            A,
            "--b",
            "hosek:T=3,albedo=0.1",
            "--spectral",
            "400..750:10",
        ]),
        &[
            "--b hosek:T=3,albedo=0.1",
            "--spectral 400..750:10",
            "730 nm",
            "320..720 nm",
            "'hosek'",
        ],
    );
    assert_bad_one_line(
        &run(&["--a", "physical", "--b", B, "--spectral", "350..400:10"]),
        &["--a physical", "350 nm", "360..830 nm"],
    );
    assert_bad_one_line(
        &run(&["--a", A, "--b", B, "--spectral", "500,450"]),
        &["--spectral 500,450", "450 nm comes after 500 nm"],
    );
    assert_bad_one_line(
        &run(&[
            "--a",
            A,
            "--b",
            B,
            "--spectral",
            "400..700:10",
            "--map",
            "/tmp/never-written.png",
        ]),
        &["--map with --spectral", "luminance ratio"],
    );
    assert_bad_one_line(
        &run(&[
            "--a",
            A,
            "--b",
            B,
            "--spectral",
            "360..830:0.1",
            "--grid",
            "200",
        ]),
        &[
            "--grid 200 with --spectral 360..830:0.1",
            "more than 20000000",
        ],
    );
    assert!(!std::path::Path::new("/tmp/never-written.png").exists());
}
