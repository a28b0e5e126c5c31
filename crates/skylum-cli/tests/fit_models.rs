//! `skylum fit` over every model the catalogue declares fittable: Hosek-Wilkie and Perez
//! recovered from targets they made, `--model all` ranked, Kider sample 0 left out by default
//! (`--bad none` keeps it), bad input refused before any work, and the shared Kider captures
//! (skipped when absent).

mod common;
use common::*;
use std::path::{Path, PathBuf};

/// The spec on the line of `label` (e.g. `best:`) of the first fit in a text output.
fn line_spec(s: &str, label: &str) -> String {
    let line = s
        .lines()
        .find(|l| l.trim_start().starts_with(label))
        .unwrap_or_else(|| panic!("no '{label}' in {s}"));
    line.trim_start()[label.len()..]
        .split_whitespace()
        .next()
        .unwrap()
        .to_string()
}

fn value(spec: &str, key: &str) -> f64 {
    spec.split(':')
        .nth(1)
        .unwrap()
        .split(',')
        .find_map(|kv| kv.strip_prefix(&format!("{key}=")))
        .unwrap_or_else(|| panic!("no {key} in {spec}"))
        .parse()
        .unwrap()
}

fn json(out: &std::process::Output) -> serde_json::Value {
    assert!(out.status.success(), "{}", text(&out.stderr));
    serde_json::from_slice(&out.stdout).unwrap()
}

#[test]
fn hosek_is_recovered_from_a_target_it_made() {
    let out = skylum(&[
        "fit",
        "--model",
        "hosek",
        "--to",
        "hosek:T=6.4,albedo=0.35",
        "--sun-zenith",
        "50",
        "--grid",
        "30",
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let s = text(&out.stdout);
    assert!(s.contains("model: hosek (T over 1..10"), "{s}");
    assert!(
        s.contains("absolute (k = 1):") && s.contains("relative (k free):"),
        "{s}"
    );
    let best = line_spec(&s, "best:");
    assert!((value(&best, "T") - 6.4).abs() < 2e-3, "{s}");
    assert!((value(&best, "albedo") - 0.35).abs() < 2e-3, "{s}");
    assert!(s.contains("runner-up:"), "{s}");
}

#[test]
fn perez_is_recovered_from_a_target_it_made_with_its_level() {
    let out = skylum(&[
        "fit",
        "--model",
        "perez",
        "--to",
        "perez:epsilon=3.5,delta=0.25,Dv=18000",
        "--sun-zenith",
        "35",
        "--grid",
        "30",
        "--format",
        "json",
    ]);
    let v = json(&out);
    let fits = v["targets"][0]["fits"].as_array().unwrap();
    // A solved level: absolute and relative are one fit.
    assert_eq!(fits.len(), 1, "{v}");
    let best = fits[0]["best"]["spec"].as_str().unwrap();
    assert_eq!(value(best, "epsilon"), 2.8, "{best}"); // bin 6 (2.8..4.5)
    assert!((value(best, "delta") - 0.25).abs() < 1e-3, "{best}");
    assert!((value(best, "Dv") / 18000.0 - 1.0).abs() < 1e-3, "{best}");
    let r = fits[0]["runner_up"]["spec"].as_str().unwrap();
    assert_ne!(value(r, "epsilon"), 2.8, "{r}");
    assert!(fits[0]["runner_up"]["error"].as_f64() > fits[0]["best"]["error"].as_f64());
}

#[test]
fn all_ranks_every_fittable_model_by_the_error() {
    let out = skylum(&[
        "fit",
        "--model",
        "all",
        "--to",
        "cie:type=12,Lz=5000",
        "--sun-zenith",
        "40",
        "--grid",
        "12",
        "--error",
        "relative",
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let s = text(&out.stdout);
    let ranked: Vec<&str> = s
        .lines()
        .filter(|l| {
            l.starts_with("    ") && l.trim_start().chars().next().unwrap().is_ascii_digit()
        })
        .collect();
    let models = text(&skylum(&["models", "--format", "json"]).stdout);
    let catalogue: serde_json::Value = serde_json::from_str(&models).unwrap();
    let fittable = catalogue
        .as_array()
        .unwrap()
        .iter()
        .filter(|m| !m["fit"].is_null())
        .count();
    assert_eq!(ranked.len(), fittable, "{s}");
    // One line each: rank, spec, error; ranks 1.. and errors ascending; CIE 12 first.
    let mut last = 0.0;
    for (k, l) in ranked.iter().enumerate() {
        let w: Vec<&str> = l.split_whitespace().collect();
        assert_eq!(w[0], (k + 1).to_string(), "{l}");
        assert_eq!(w[2], "error", "{l}");
        let e: f64 = w[3].parse().unwrap();
        assert!(e >= last, "{s}");
        last = e;
    }
    assert!(ranked[0].contains("cie:type=12,Lz=5000"), "{s}");
}

#[test]
fn all_in_json_is_an_array_in_rank_order() {
    let out = skylum(&[
        "fit",
        "--model",
        "all",
        "--to",
        "preetham:T=3.3",
        "--sun-zenith",
        "30",
        "--grid",
        "10",
        "--error",
        "zenith",
        "--format",
        "json",
    ]);
    let v = json(&out);
    assert_eq!(v["model"], "all");
    let ranking = v["targets"][0]["fits"][0]["ranking"].as_array().unwrap();
    assert_eq!(v["targets"][0]["fits"][0]["measure"], "zenith");
    assert_eq!(ranking.len(), v["models"].as_array().unwrap().len());
    for (k, r) in ranking.iter().enumerate() {
        assert_eq!(r["rank"], k + 1, "{r}");
    }
    assert_eq!(ranking[0]["model"], "preetham");
    assert!(ranking[0]["best"]["spec"]
        .as_str()
        .unwrap()
        .starts_with("preetham:T=3.3"));
    let errors: Vec<f64> = ranking
        .iter()
        .map(|r| r["best"]["error"].as_f64().unwrap())
        .collect();
    assert!(errors.windows(2).all(|w| w[0] <= w[1]), "{errors:?}");
}

#[test]
fn an_unknown_model_or_bad_list_is_refused_before_any_work() {
    let out = skylum(&[
        "fit",
        "--model",
        "sun",
        "--to",
        "cie:type=12",
        "--sun-zenith",
        "40",
    ]);
    assert_bad(&out, &["--model", "sun", "perez", "hosek", "all"]);
    let dir = synthetic_capture("bad-list");
    let d = dir.to_str().unwrap();
    let out = skylum(&["fit", "--model", "cie", "--to", d, "--bad", "none,3"]);
    assert_bad(&out, &["--bad", "none"]);
    let out = skylum(&["fit", "--model", "cie", "--to", d, "--bad", "zero"]);
    assert_bad(&out, &["--bad zero", "sample indices"]);
    let out = skylum(&[
        "fit",
        "--model",
        "perez",
        "--to",
        d,
        "--physical-fit",
        "aod,ssa",
    ]);
    assert_bad(&out, &["--physical-fit", "only with --model physical"]);
    let _ = std::fs::remove_dir_all(dir.parent().unwrap());
}

/// A Kider capture made from a CIE type 12 sky (flat spectra; azimuth offset 10 deg, counter-
/// clockwise), with sample 0 reading a third of the sky, as the real sample 0 reads wrong.
fn synthetic_capture(name: &str) -> PathBuf {
    let root =
        std::env::temp_dir().join(format!("skylum-fit-models-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&root);
    let dir = root.join("2013-05-27___12.00.00");
    write_kider_capture(&dir, 24.8445, 0.3);
    dir
}

#[test]
fn kider_sample_0_is_left_out_by_default_and_kept_by_bad_none() {
    let dir = synthetic_capture("sample0");
    let d = dir.to_str().unwrap();
    let fit = |extra: &[&str]| {
        let mut a = vec![
            "fit",
            "--model",
            "cie",
            "--to",
            d,
            "--kider-azimuth-offset",
            "10",
        ];
        a.extend_from_slice(extra);
        skylum(&a)
    };
    let default = fit(&[]);
    assert!(default.status.success(), "{}", text(&default.stderr));
    let s = text(&default.stdout);
    assert!(s.contains("80 samples used, 1 left out"), "{s}");
    assert!(
        s.contains("sample 0 left out by default") && s.contains("--bad none keeps it"),
        "{s}"
    );
    let e_default = value_after(&s, "error ");
    assert!(e_default < 1e-3, "{s}");
    // --bad 0 is what the default does.
    let explicit = text(&fit(&["--bad", "0"]).stdout);
    assert!(
        explicit.contains("80 samples used, 1 left out"),
        "{explicit}"
    );
    assert_eq!(line_spec(&explicit, "best:"), line_spec(&s, "best:"));
    // --bad none keeps it: 81 samples, and the wrong sample shows in the error.
    let kept = text(&fit(&["--bad", "none"]).stdout);
    assert!(kept.contains("81 samples used, 0 left out"), "{kept}");
    assert!(!kept.contains("left out by default"), "{kept}");
    assert!(
        value_after(&kept, "error ") > 10.0 * e_default.max(1e-4),
        "{kept}"
    );
    // JSON says which samples were left out by default.
    let j = json(&fit(&["--format", "json"]));
    let left = j["targets"][0]["left_out_by_default"].as_array().unwrap();
    assert_eq!(left.len(), 1, "{j}");
    assert!(left[0]
        .as_str()
        .unwrap()
        .starts_with("sample 0 left out by default"));
    let j = json(&fit(&["--format", "json", "--bad", "none"]));
    assert!(j["targets"][0]["left_out_by_default"]
        .as_array()
        .unwrap()
        .is_empty());
    let _ = std::fs::remove_dir_all(dir.parent().unwrap());
}

fn value_after(s: &str, key: &str) -> f64 {
    let line = s.lines().find(|l| l.contains("best:")).unwrap();
    let i = line.find(key).unwrap() + key.len();
    line[i..]
        .split_whitespace()
        .next()
        .unwrap()
        .parse()
        .unwrap()
}

/// The shared Kider et al. 2014 captures (`/work/shared/data/kider2014`; skipped without them).
fn shared() -> Option<&'static Path> {
    let p = Path::new("/work/shared/data/kider2014");
    p.is_dir().then_some(p)
}

#[test]
fn hosek_and_perez_fit_the_five_shared_captures() {
    let Some(root) = shared() else {
        return; // skipped: the shared captures are not on this machine
    };
    for model in ["hosek", "perez"] {
        let out = skylum(&[
            "fit",
            "--model",
            model,
            "--to",
            root.to_str().unwrap(),
            "--format",
            "json",
        ]);
        let v = json(&out);
        let targets = v["targets"].as_array().unwrap();
        assert_eq!(targets.len(), 5, "{v}");
        for t in targets {
            assert_eq!(t["left_out_by_default"].as_array().unwrap().len(), 1, "{t}");
            for f in t["fits"].as_array().unwrap() {
                let spec = f["best"]["spec"].as_str().unwrap();
                assert!(spec.starts_with(&format!("{model}:")), "{spec}");
                let e = f["best"]["error"].as_f64().unwrap();
                // Relative (or solved-level) fits of these clear skies are within 15 %.
                if f["measure"] != "absolute" || model == "perez" {
                    assert!(e > 0.0 && e < 0.15, "{} {spec} {e}", t["target"]);
                }
            }
        }
    }
}

#[test]
fn the_issue_s_cie_numbers_with_and_without_sample_0() {
    let Some(root) = shared() else {
        return; // skipped: the shared captures are not on this machine
    };
    let cap = root.join("2013-05-27___11.00.00");
    let c = cap.to_str().unwrap();
    let default = text(&skylum(&["fit", "--model", "cie", "--to", c]).stdout);
    let kept = text(&skylum(&["fit", "--model", "cie", "--to", c, "--bad", "none"]).stdout);
    // Issue 22: "the CIE fit's error is 0.123 with it, 0.117 without".
    assert!(
        (value_after(&default, "error ") - 0.117).abs() < 1e-3,
        "{default}"
    );
    assert!(
        (value_after(&kept, "error ") - 0.123).abs() < 1e-3,
        "{kept}"
    );
}
