//! Integration tests of the Perez all-weather and Hosek-Wilkie models: run the `skylum` binary.

mod common;
use common::*;
use std::process::Output;

fn zenith_json(spec: &str, sun_zenith: &str) -> serde_json::Value {
    let out = skylum_in(
        &[
            "zenith",
            "--model",
            spec,
            "--sun-zenith",
            sun_zenith,
            "--format",
            "json",
        ],
        None,
    );
    assert!(out.status.success(), "{}", text(&out.stderr));
    serde_json::from_slice(&out.stdout).unwrap()
}

const DIRS: &str = "zenith_deg,azimuth_deg\n0,0\n45,180\n60,0\n85,90\n";

fn rows(out: &Output) -> Vec<Vec<String>> {
    text(&out.stdout)
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(String::from).collect())
        .collect()
}

#[test]
fn perez_relative_only_has_no_luminance() {
    let out = skylum_in(
        &[
            "eval",
            "--model",
            "perez:epsilon=3,delta=0.2",
            "--sun-zenith",
            "45",
        ],
        Some(DIRS),
    );
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert!(text(&out.stderr).is_empty(), "{}", text(&out.stderr));
    let r = rows(&out);
    assert_eq!(r.len(), 4);
    for row in &r {
        assert_eq!(row[3], "", "luminance column is empty: {row:?}");
        assert_eq!(row[5], "");
        assert!(row[4].parse::<f64>().unwrap() > 0.0);
    }
    assert_eq!(r[0][4].parse::<f64>().unwrap(), 1.0);
    // Bin 6 at epsilon 3 has a bright circumsolar region: toward the sun beats opposite it.
    let toward: f64 = r[2][4].parse().unwrap();
    let away: f64 = r[1][4].parse().unwrap();
    assert!(toward > 2.0 * away, "{toward} vs {away}");
}

#[test]
fn perez_with_dv_is_absolute_and_consistent() {
    let out = skylum_in(
        &[
            "eval",
            "--model",
            "perez:epsilon=3,delta=0.2,Dv=20000",
            "--sun-zenith",
            "45",
            "--format",
            "json",
            "--precision",
            "full",
        ],
        Some(DIRS),
    );
    assert!(out.status.success(), "{}", text(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["model"], "perez:epsilon=3,delta=0.2,Dv=20000");
    let lz = v["zenith_luminance"].as_f64().unwrap();
    // A clear-ish sky of 20 klx diffuse: zenith luminance of a few kcd/m^2 (Lz/Dv ~ 0.1-0.4 sr^-1).
    assert!(lz > 0.05 * 20000.0 && lz < 0.5 * 20000.0, "{lz}");
    for s in v["samples"].as_array().unwrap() {
        let (l, r) = (
            s["luminance"].as_f64().unwrap(),
            s["relative"].as_f64().unwrap(),
        );
        assert!((l - lz * r).abs() <= 1e-9 * l.abs(), "{l} vs {lz} x {r}");
    }
}

#[test]
fn perez_from_irradiance_hand_case() {
    // dni 600, dhi 150 W/m^2, day 172, sun zenith 30: epsilon 4.479977 (bin 6), Delta 0.130845,
    // Dv = 150 x 141.42026 lm/W = 21213.04 lx (see the library's hand computation). The zenith
    // luminance is Dv over the integral of the relative sky, which the integration tests of the
    // library check; here: the CLI carries the spec and a plausible value through.
    let v = zenith_json("perez:dni=600,dhi=150,doy=172", "30");
    assert_eq!(v["model"], "perez:dni=600,dhi=150,doy=172");
    let lz = v["luminance"].as_f64().unwrap();
    assert!(lz > 0.1 * 21213.04 && lz < 0.5 * 21213.04, "{lz}");
    assert!(v["diagnostics"].as_array().unwrap().is_empty(), "{v}");
    // The same sky from illuminances. Direct efficacy of bin 6 (Perez et al. 1990 eq. 8):
    // 107.19 - 1.25 x 2.003709 - 1.51 exp(5.73 x 0.5235988 - 5) - 26.73 x 0.130845
    // = 100.983487 lm/W, so dnv = 600 x 100.983487 = 60590.092 lx, dhv = 21213.039 lx. Inverting
    // the efficacies must give back epsilon and Delta, and so the same zenith luminance.
    let w = zenith_json("perez:dnv=60590.092,dhv=21213.039,doy=172", "30");
    let lw = w["luminance"].as_f64().unwrap();
    assert!((lw - lz).abs() / lz < 1e-6, "{lw} vs {lz}");
}

#[test]
fn perez_outside_the_paper_warns_and_radiance_clamps_are_opt_in() {
    let plain = skylum_in(
        &[
            "zenith",
            "--model",
            "perez:epsilon=1.7,delta=0.1",
            "--sun-zenith",
            "20",
        ],
        None,
    );
    assert!(plain.status.success());
    let err = text(&plain.stderr);
    assert!(
        err.contains("warning") && err.contains("[non-finite]"),
        "{err}"
    );
    let clamped = skylum_in(
        &[
            "zenith",
            "--model",
            "perez:epsilon=1.7,delta=0.1,clamps=radiance",
            "--sun-zenith",
            "20",
        ],
        None,
    );
    assert!(clamped.status.success());
    let err = text(&clamped.stderr);
    assert!(err.contains("clamps=radiance: Delta raised"), "{err}");
    assert!(!err.contains("[non-finite]"), "{err}");
    assert!(text(&clamped.stdout).contains("perez:epsilon=1.7,delta=0.1,clamps=radiance"));
}

#[test]
fn hosek_zenith_matches_the_reference_vector() {
    // T 2, albedo 0, elevation 30 deg, the zenith (theta 0, gamma 60 deg): XYZ of the
    // reference's XYZ set = 2.56379027 2.61725567 5.7029077, from an independent numpy
    // implementation of ArHosekSkyModel.c v1.4a (see crates/skylum/src/models/hosek/tests.rs).
    // L = 683 Y; before skylum had the XYZ set it was 683 (0.2126 R + 0.7152 G + 0.0722 B) of
    // the RGB set, 1765.3 cd/m^2.
    let want = 683.0 * 2.61725567;
    let v = zenith_json("hosek:T=2,albedo=0", "60");
    let l = v["luminance"].as_f64().unwrap();
    assert!((l - want).abs() / want < 1e-5, "{l} vs {want}");
    let (x, y) = (v["x"].as_f64().unwrap(), v["y"].as_f64().unwrap());
    let sum = 2.56379027 + 2.61725567 + 5.7029077;
    assert!(
        (x - 2.56379027 / sum).abs() < 1e-6 && (y - 2.61725567 / sum).abs() < 1e-6,
        "a blue zenith: {x} {y}"
    );
}

#[test]
fn hosek_eval_has_colour_and_symmetry() {
    let dirs = "zenith_deg,azimuth_deg\n50,30\n50,-30\n0,0\n";
    let out = skylum_in(
        &[
            "eval",
            "--model",
            "hosek:T=3,albedo=0.1",
            "--sun-zenith",
            "40",
        ],
        Some(dirs),
    );
    assert!(out.status.success(), "{}", text(&out.stderr));
    let r = rows(&out);
    let f = |i: usize, j: usize| r[i][j].parse::<f64>().unwrap();
    for j in [3, 4, 5, 6] {
        assert!(
            (f(0, j) - f(1, j)).abs() <= 1e-5 * f(0, j).abs(),
            "column {j}"
        );
    }
    assert_eq!(f(2, 4), 1.0);
}

#[test]
fn models_lists_both_with_the_clamps_option() {
    let out = skylum_in(&["models"], None);
    assert!(out.status.success());
    let s = text(&out.stdout);
    assert!(s.contains("perez\n") && s.contains("hosek\n"), "{s}");
    assert!(s.contains("clamps") && s.contains("radiance"));
    assert!(s.contains("discontinuous"));
    let out = skylum_in(&["models", "--format", "json"], None);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let perez = v
        .as_array()
        .unwrap()
        .iter()
        .find(|m| m["name"] == "perez")
        .unwrap();
    let keys: Vec<&str> = perez["parameters"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["key"].as_str().unwrap())
        .collect();
    for k in [
        "epsilon", "delta", "Dv", "dni", "dhi", "dnv", "dhv", "doy", "Td", "clamps",
    ] {
        assert!(keys.contains(&k), "{k} in {keys:?}");
    }
}

#[test]
fn bad_input_is_exit_status_2_with_a_message() {
    let z = |spec: &str| skylum_in(&["zenith", "--model", spec, "--sun-zenith", "30"], None);
    assert_bad_one_line(
        &z("perez:epsilon=0.9,delta=0.2"),
        &["perez:epsilon", ">= 1"],
    );
    assert_bad_one_line(&z("perez:epsilon=2,delta=-0.1"), &["perez:delta", "> 0"]);
    assert_bad_one_line(&z("perez:dni=-10,dhi=100,doy=172"), &["perez:dni", "0..="]);
    assert_bad_one_line(&z("perez:dni=100,dhi=-10,doy=172"), &["perez:dhi", "> 0"]);
    assert_bad_one_line(&z("perez:dnv=100,dhv=-10,doy=172"), &["perez:dhv", "> 0"]);
    // 1367 W/m^2 x E0(172) = 1322.49 W/m^2.
    assert_bad_one_line(
        &z("perez:dni=1350,dhi=100,doy=172"),
        &["perez:dni", "1322.49", "W/m^2"],
    );
    assert_bad_one_line(&z("perez:dnv=150000,dhv=100,doy=172"), &["perez:dnv", "lx"]);
    assert_bad_one_line(
        &z("perez:epsilon=2,delta=0.2,dni=100,dhi=50"),
        &["describe the sky twice"],
    );
    assert_bad_one_line(&z("perez:epsilon=2,delta=0.2,Td=10"), &["Td="]);
    assert_bad_one_line(&z("perez:dni=100,dhi=50"), &["doy"]);
    assert_bad_one_line(&z("perez:dni=100,dhi=50,doy=0"), &["perez:doy", "1..=366"]);
    assert_bad_one_line(
        &z("perez:epsilon=2,delta=0.2,clamps=gendaylit"),
        &["none, radiance"],
    );
    assert_bad_one_line(&z("perez:epsilon=2,delta=0.2,T=3"), &["'T'", "epsilon"]);
    assert_bad_one_line(&z("hosek:T=11,albedo=0.1"), &["hosek:T", "1..=10"]);
    assert_bad_one_line(&z("hosek:T=0.5,albedo=0.1"), &["hosek:T", "1..=10"]);
    assert_bad_one_line(&z("hosek:T=3,albedo=1.5"), &["hosek:albedo", "0..=1"]);
    assert_bad_one_line(&z("hosek:T=3,albedo=nan"), &["hosek:albedo"]);
    assert_bad_one_line(&z("hosek:T=3"), &["albedo"]);
    assert_bad_one_line(
        &skylum_in(
            &[
                "zenith",
                "--model",
                "hosek:T=3,albedo=0.1",
                "--sun-zenith",
                "95",
            ],
            None,
        ),
        &["sun zenith", "0..=90"],
    );
}
