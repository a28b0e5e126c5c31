//! The command line's commands agree with each other about a sky's sun, ground and spectra:
//! `skylum radiance` takes the sun and the ground albedo a model has (the physical sky had no
//! sun there, though `skylum sunlight` gives it one, and a ground of 0.2 under a sky computed
//! with albedo 0.1), and `eval --spectral` names the models that have spectra.

mod common;
use common::*;

fn dir(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("skylum-front-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The number after `key` in `text` (`key` then spaces, then the number).
fn number_after(text: &str, key: &str) -> f64 {
    let i = text
        .find(key)
        .unwrap_or_else(|| panic!("no '{key}' in {text}"))
        + key.len();
    text[i..]
        .split_whitespace()
        .next()
        .and_then(|w| w.trim_end_matches(',').parse().ok())
        .unwrap_or_else(|| panic!("no number after '{key}' in {text}"))
}

#[test]
fn radiance_scene_of_a_physical_sky_has_its_sun_and_its_ground() {
    let d = dir("radiance");
    let o = d.join("sky.rad");
    let out = skylum(&[
        "radiance",
        "--model",
        "physical:aod=0.1",
        "--sun-zenith",
        "30",
        "--resolution",
        "5",
        "-o",
        o.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let said = text(&out.stderr) + &text(&out.stdout);
    let rad = std::fs::read_to_string(&o).unwrap();
    assert!(rad.contains("solar source sun"), "{rad}");
    // The sun's direct normal illuminance is the one `skylum sunlight` reports.
    let sl = skylum(&[
        "sunlight",
        "--model",
        "physical:aod=0.1",
        "--sun-zenith",
        "30",
        "--format",
        "json",
    ]);
    assert!(sl.status.success(), "{}", text(&sl.stderr));
    let doc: serde_json::Value = serde_json::from_slice(&sl.stdout).unwrap();
    let dnv = doc["direct_normal"]["illuminance"].as_f64().unwrap();
    let said_dnv = number_after(&said, "sun");
    assert!((said_dnv / dnv - 1.0).abs() < 1e-4, "{said} vs {dnv}");
    // The ground reflects with the sky's own albedo, 0.1.
    assert!(rad.contains("reflectance 0.1 under"), "{rad}");
    // Given explicitly, the option wins.
    let out = skylum(&[
        "radiance",
        "--model",
        "physical:aod=0.1",
        "--sun-zenith",
        "30",
        "--resolution",
        "5",
        "--ground-reflectance",
        "0.3",
        "-o",
        o.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let rad = std::fs::read_to_string(&o).unwrap();
    assert!(rad.contains("reflectance 0.3 under"), "{rad}");
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn models_without_spectra_are_refused_with_the_models_that_have_them() {
    let out = skylum_in(
        &[
            "eval",
            "--model",
            "cie:type=12,Dv=20000",
            "--sun-zenith",
            "30",
            "--spectral",
            "550",
        ],
        None,
    );
    assert_bad(&out, &["--spectral", "cie", "has no spectra", "physical"]);
    // Outside a model's own range, with the range named.
    let out = skylum_in(
        &[
            "eval",
            "--model",
            "physical",
            "--sun-zenith",
            "30",
            "--spectral",
            "300",
        ],
        None,
    );
    assert_bad(&out, &["300 nm", "360..830"]);
}

/// `skylum eval` of a physical sky prints the same numbers whatever the cache holds: the
/// reproduction of the hostile-input campaign (zenith luminance 4993.546782535322 with no
/// cache, 4994.498537906989 once the atmosphere's tables were cached).
#[test]
fn eval_of_a_physical_sky_does_not_depend_on_the_cache() {
    let d = dir("cache-independence");
    let run = |cache: &std::path::Path| {
        use std::io::Write;
        let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_skylum"))
            .args([
                "eval",
                "--model",
                "physical:aod=0.2,alpha=1.1",
                "--sun-zenith",
                "37",
                "--precision",
                "full",
                "--spectral",
                "450,550,650",
            ])
            .env("SKYLUM_CACHE_DIR", cache)
            .stdin(std::process::Stdio::piped())
            .stdout(std::process::Stdio::piped())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        child
            .stdin
            .take()
            .unwrap()
            .write_all(b"zenith_deg,azimuth_deg\n0,0\n30,180\n80,45\n")
            .unwrap();
        let out = child.wait_with_output().unwrap();
        assert!(out.status.success(), "{}", text(&out.stderr));
        text(&out.stdout)
    };
    let cache = d.join("cache");
    let before = run(&cache);
    let pre = std::process::Command::new(env!("CARGO_BIN_EXE_skylum"))
        .args([
            "physical",
            "precompute",
            "--model",
            "physical:aod=0.2,alpha=1.1",
        ])
        .env("SKYLUM_CACHE_DIR", &cache)
        .output()
        .unwrap();
    assert!(pre.status.success(), "{}", text(&pre.stderr));
    assert!(std::fs::read_dir(&cache).unwrap().count() == 1);
    let after = run(&cache);
    assert_eq!(before, after);
    std::fs::remove_dir_all(&d).ok();
}
