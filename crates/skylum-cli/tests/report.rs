//! `skylum report`: every model fitted to every capture, written all at once; the same bytes on
//! a rerun; strict CSVs; a killed run leaves the previous report whole; bad input refused with
//! status 2 before any work; the README's table and image current.

mod common;
use common::*;
use std::collections::BTreeMap;
use std::path::Path;

/// Two synthetic Kider captures (CIE type 12 skies for the suns of their times, SPA at the
/// scanner, with flat spectra, sample 0 spoilt) in
/// `root/captures`; its path.
fn captures(root: &TempDir) -> String {
    let dir = root.0.join("captures");
    write_kider_capture(&dir.join("2013-05-27___12.00.00"), 24.8445, 0.5);
    write_kider_capture(&dir.join("2013-05-27___15.00.00"), 32.2154, 0.5);
    dir.to_str().unwrap().to_string()
}

/// Every file of a folder (hidden ones too) with its bytes.
fn files(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    std::fs::read_dir(dir)
        .unwrap()
        .flatten()
        .filter(|e| e.path().is_file())
        .map(|e| {
            (
                e.file_name().to_string_lossy().into_owned(),
                std::fs::read(e.path()).unwrap(),
            )
        })
        .collect()
}

/// Reads a CSV strictly: the header given, every row as long, every `numeric` column a finite
/// number or empty. Its rows.
fn strict_csv(path: &Path, header: &[&str], numeric: &[&str]) -> Vec<Vec<String>> {
    let mut r = csv::ReaderBuilder::new()
        .flexible(false)
        .from_path(path)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let h: Vec<String> = r.headers().unwrap().iter().map(String::from).collect();
    assert_eq!(h, header, "{}", path.display());
    let cols: Vec<usize> = numeric
        .iter()
        .map(|n| header.iter().position(|h| h == n).unwrap())
        .collect();
    let mut rows = Vec::new();
    for (i, rec) in r.records().enumerate() {
        let rec = rec.unwrap_or_else(|e| panic!("{} row {}: {e}", path.display(), i + 2));
        let row: Vec<String> = rec.iter().map(String::from).collect();
        for &c in &cols {
            let v = &row[c];
            assert!(
                v.is_empty() || v.parse::<f64>().is_ok_and(f64::is_finite),
                "{} row {} column {}: {v:?}",
                path.display(),
                i + 2,
                header[c]
            );
        }
        rows.push(row);
    }
    rows
}

const MODELS: &str = "preetham,cie,perez,hosek,physical-fast";

#[test]
fn a_report_is_whole_strict_and_the_same_on_a_rerun() {
    let root = TempDir::new("report", "whole");
    let caps = captures(&root);
    let out = root.path("out");
    let run = || {
        skylum(&[
            "report",
            "--measured",
            &caps,
            "--out",
            &out,
            "--models",
            MODELS,
        ])
    };
    let first = run();
    assert_eq!(first.status.code(), Some(0), "{}", text(&first.stderr));
    let err = text(&first.stderr);
    assert!(
        err.contains("wrote the report of 2 captures and 5 models"),
        "{err}"
    );
    let a = files(Path::new(&out));
    for f in [
        "index.html",
        "summary.csv",
        "medians.csv",
        "fits.csv",
        "spectral.csv",
        "medians.md",
        "report.json",
        "2013-05-27___12.00.00-residual-cie.png",
        "2013-05-27___15.00.00-vertical.svg",
        "2013-05-27___15.00.00-almucantar.svg",
        "2013-05-27___12.00.00-spectrum-3.svg",
    ] {
        assert!(a.contains_key(f), "{f} missing from {:?}", a.keys());
    }
    assert!(!a.keys().any(|k| k.starts_with('.')), "{:?}", a.keys());
    // Every picture the page shows is there.
    let html = String::from_utf8(a["index.html"].clone()).unwrap();
    for part in html.split("src=\"").skip(1) {
        let name = &part[..part.find('"').unwrap()];
        assert!(a.contains_key(name), "{name}");
    }
    let second = run();
    assert_eq!(second.status.code(), Some(0), "{}", text(&second.stderr));
    let b = files(Path::new(&out));
    assert_eq!(a.keys().collect::<Vec<_>>(), b.keys().collect::<Vec<_>>());
    for (k, v) in &a {
        assert!(*v == b[k], "{k} differs on the rerun");
    }
    // Strict CSVs, with what they must hold.
    let dir = Path::new(&out);
    let summary = strict_csv(
        &dir.join("summary.csv"),
        &[
            "capture",
            "sun_zenith_deg",
            "model",
            "rank",
            "best",
            "spec_relative",
            "relative",
            "zenith",
            "absolute",
            "spectral_relative",
            "rmse_mw",
            "note",
        ],
        &[
            "sun_zenith_deg",
            "rank",
            "best",
            "relative",
            "zenith",
            "absolute",
            "spectral_relative",
            "rmse_mw",
        ],
    );
    assert_eq!(summary.len(), 10);
    for cap in ["2013-05-27___12.00.00", "2013-05-27___15.00.00"] {
        let rows: Vec<_> = summary.iter().filter(|r| r[0] == cap).collect();
        assert_eq!(rows.iter().filter(|r| r[4] == "1").count(), 1, "{cap}");
        // The target is a CIE type 12 sky: the CIE fit finds it (the best, error ~0).
        let cie = rows.iter().find(|r| r[2] == "cie").unwrap();
        assert_eq!(cie[4], "1", "{cie:?}");
        assert!(cie[5].starts_with("cie:type=12,"), "{cie:?}");
        assert!(cie[6].parse::<f64>().unwrap() < 1e-3, "{cie:?}");
        // Spectral errors where a model has spectra, a note where it has not.
        for r in &rows {
            let spectral = ["preetham", "hosek", "physical-fast"].contains(&r[2].as_str());
            assert_eq!(!r[9].is_empty(), spectral, "{r:?}");
            assert_eq!(r[11].contains("luminance only"), !spectral, "{r:?}");
        }
    }
    let medians = strict_csv(
        &dir.join("medians.csv"),
        &[
            "model",
            "captures",
            "best_for",
            "relative",
            "zenith",
            "absolute",
            "spectral_relative",
            "rmse_mw",
        ],
        &[
            "captures",
            "best_for",
            "relative",
            "zenith",
            "absolute",
            "spectral_relative",
            "rmse_mw",
        ],
    );
    assert_eq!(medians.len(), 5);
    let fits = strict_csv(
        &dir.join("fits.csv"),
        &[
            "capture",
            "model",
            "measure",
            "spec",
            "error",
            "scale",
            "at_edge",
            "runner_up",
            "runner_up_error",
            "note",
        ],
        &["error", "scale", "at_edge", "runner_up_error"],
    );
    assert_eq!(fits.len(), 2 * 5 * 3);
    let spectral = strict_csv(
        &dir.join("spectral.csv"),
        &[
            "capture", "model", "measure", "spec", "nm", "error", "rmse_mw",
        ],
        &["nm", "error", "rmse_mw"],
    );
    // Bruneton's 31 wavelengths, 2 captures, 3 spectral models, relative and absolute fits.
    assert_eq!(spectral.len(), 31 * 2 * 3 * 2);
    let json: serde_json::Value = serde_json::from_slice(&a["report.json"]).unwrap();
    assert_eq!(json["captures"].as_array().unwrap().len(), 2);
    assert_eq!(json["captures"][0]["known_defects_left_out"], 1);
}

#[test]
fn a_killed_report_leaves_the_previous_one_whole() {
    let root = TempDir::new("report", "killed");
    let caps = captures(&root);
    let out = root.path("out");
    let ok = skylum(&[
        "report",
        "--measured",
        &caps,
        "--out",
        &out,
        "--models",
        "cie,perez",
    ]);
    assert_eq!(ok.status.code(), Some(0), "{}", text(&ok.stderr));
    let before = files(Path::new(&out));
    // The physical sky's fits take seconds: killed in the middle of them.
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_skylum"))
        .args([
            "report",
            "--measured",
            &caps,
            "--out",
            &out,
            "--models",
            "physical,cie",
        ])
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    std::thread::sleep(std::time::Duration::from_millis(700));
    child.kill().unwrap();
    child.wait().unwrap();
    assert_eq!(
        files(Path::new(&out)),
        before,
        "the previous report changed"
    );
    // The next run clears the killed run's staging folder.
    let again = skylum(&[
        "report",
        "--measured",
        &caps,
        "--out",
        &out,
        "--models",
        "cie,perez",
    ]);
    assert_eq!(again.status.code(), Some(0), "{}", text(&again.stderr));
    let hidden: Vec<_> = std::fs::read_dir(&out)
        .unwrap()
        .flatten()
        .filter(|e| e.file_name().to_string_lossy().starts_with('.'))
        .collect();
    assert!(hidden.is_empty(), "{hidden:?}");
    assert_eq!(files(Path::new(&out)), before);
}

#[test]
fn bad_input_ends_with_status_2_before_any_work() {
    let root = TempDir::new("report", "bad");
    let caps = captures(&root);
    let empty = root.0.join("empty");
    std::fs::create_dir_all(&empty).unwrap();
    let out = root.path("out");
    let every_sample: String = (1..81).map(|i| i.to_string()).collect::<Vec<_>>().join(",");
    let one = format!("{caps}/2013-05-27___12.00.00");
    let missing = root.path("missing");
    let cases: Vec<(Vec<&str>, Vec<&str>)> = vec![
        (vec!["--measured", empty.to_str().unwrap()], vec!["empty"]),
        (
            vec!["--measured", &one, "--bad", &every_sample],
            vec!["no usable sample", "2013-05-27___12.00.00"],
        ),
        (
            vec!["--measured", &caps, "--models", "cie,nope"],
            vec!["--models nope", "hosek"],
        ),
        (
            vec![
                "--measured",
                &caps,
                "--models",
                "hosek",
                "--spectral",
                "300..800:10",
            ],
            vec!["--spectral", "hosek", "300"],
        ),
        (
            vec!["--measured", &missing],
            vec!["missing", "no such file"],
        ),
        (
            vec!["--measured", &caps, "--map-size", "10"],
            vec!["--map-size 10"],
        ),
    ];
    for (args, needles) in cases {
        let mut a = vec!["report", "--out", &out];
        a.extend(args.iter().copied());
        let o = skylum(&a);
        assert_bad(&o, &needles);
        assert!(!Path::new(&out).exists(), "{args:?} wrote {out}");
    }
    // --help shows every default.
    let h = text(&skylum(&["report", "--help"]).stdout);
    for d in [
        "[default: all]",
        "[default: relative]",
        "[default: 360..712.5:11.75]",
        "[default: 260]",
    ] {
        assert!(h.contains(d), "{d} in {h}");
    }
}

/// The README's report table and image are `report` output on the five shared Kider captures
/// (`/work/shared/data/kider2014`): `cargo run --release -p skylum-cli -- report --measured
/// /work/shared/data/kider2014 --out target/report`, then medians.md into the README and the
/// image into docs/. Ignored by default (about 30 s); `.ci/run` runs it; skipped without the
/// captures.
#[test]
#[ignore]
fn readme_report_is_current() {
    let shared = Path::new("/work/shared/data/kider2014");
    if !shared.is_dir() {
        return; // skipped: the shared captures are not on this machine
    }
    let root = TempDir::new("report", "readme");
    let out = root.path("out");
    let o = skylum(&[
        "report",
        "--measured",
        shared.to_str().unwrap(),
        "--out",
        &out,
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let repo = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let readme = std::fs::read_to_string(repo.join("README.md")).unwrap();
    let table = std::fs::read_to_string(Path::new(&out).join("medians.md")).unwrap();
    assert!(
        readme.contains(&table),
        "the README's report table is stale; it is now:\n{table}"
    );
    let name = "2013-05-27___12.00.00-residual-preetham.png";
    let fresh = std::fs::read(Path::new(&out).join(name)).unwrap();
    let docs = std::fs::read(repo.join("docs/report-residual-preetham.png")).unwrap();
    assert!(
        fresh == docs,
        "docs/report-residual-preetham.png is stale: copy {name} from the report"
    );
    assert!(readme.contains("](docs/report-residual-preetham.png)"));
}

/// `fit --spectral`: each best fit of a model with spectra is held against the capture's
/// measured spectra by the fit's own error (per band and over all bands, with Bruneton's RMSE);
/// with `--model all` the models without spectra are ranked without; a single model without
/// spectra, or a range outside a model's data, is refused before any fit.
#[test]
fn fit_spectral_holds_each_fit_against_the_measured_spectra() {
    let root = TempDir::new("report", "fitspectral");
    let caps = captures(&root);
    let one = format!("{caps}/2013-05-27___12.00.00");
    let o = skylum(&[
        "fit",
        "--model",
        "preetham",
        "--to",
        &one,
        "--spectral",
        "400..700:50",
        "--format",
        "json",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let fits = v["targets"][0]["fits"].as_array().unwrap();
    assert_eq!(fits.len(), 2);
    for f in fits {
        let s = &f["spectral"];
        assert_eq!(s["measure"], f["measure"], "{f}");
        assert_eq!(s["bands"].as_array().unwrap().len(), 7, "{s}");
        let e = s["error"].as_f64().unwrap();
        assert!(e.is_finite() && e > 0.0, "{s}");
        assert!(s["rmse_mw"].as_f64().unwrap() > 0.0, "{s}");
    }
    let o = skylum(&[
        "fit",
        "--model",
        "all",
        "--to",
        &one,
        "--spectral",
        "400..700:50",
        "--error",
        "relative",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let t = text(&o.stdout);
    let line = |m: &str| {
        t.lines()
            .find(|l| l.contains(&format!("  {m}:")))
            .unwrap()
            .to_string()
    };
    assert!(line("preetham").contains("spectral "), "{t}");
    assert!(line("hosek").contains("RMSE"), "{t}");
    assert!(!line("cie").contains("spectral"), "{t}");
    assert_bad(
        &skylum(&[
            "fit",
            "--model",
            "cie",
            "--to",
            &one,
            "--spectral",
            "400..700:50",
        ]),
        &["--model cie", "no spectra"],
    );
    assert_bad(
        &skylum(&[
            "fit",
            "--model",
            "hosek",
            "--to",
            &one,
            "--spectral",
            "300..700:50",
        ]),
        &["hosek", "300", "320..720"],
    );
}
