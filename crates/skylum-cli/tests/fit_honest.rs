//! Issue 10, section 1 and the fit/compare parts of items 7, 9, 12, 13 and 17: fits that stay in
//! the valid domain, the zenith-normalised error, the Kider azimuth offset, a capture's own sun,
//! checks before work, bounded ranges and sizes, and messages that say where.

mod common;
use common::*;
use std::path::{Path, PathBuf};

fn tmp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("skylum-fit-honest-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The number after `key` on the first line holding `key`.
fn after(out: &str, key: &str) -> f64 {
    let i = out
        .find(key)
        .unwrap_or_else(|| panic!("no '{key}' in {out}"));
    out[i + key.len()..]
        .split(|c: char| !(c.is_ascii_digit() || c == '.' || c == '-'))
        .next()
        .unwrap()
        .parse()
        .unwrap_or_else(|_| panic!("no number after '{key}' in {out}"))
}

#[test]
fn the_valid_domain_is_searched_unless_allow_invalid() {
    // Preetham T = 1.05 at sun zenith 30 deg has a gradation that diverges at the horizon.
    let args = [
        "fit",
        "--model",
        "preetham",
        "--to",
        "preetham:T=1.05",
        "--sun-zenith",
        "30",
        "--error",
        "absolute",
        "--grid",
        "30",
    ];
    let out = skylum(&args);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let s = text(&out.stdout);
    let best = after(&s, "best:      preetham:T=");
    assert!(best > 1.2, "{s}");
    assert!(
        s.contains("note: the invalid region would fit better: preetham:T=1.05 error 0.000000"),
        "{s}"
    );
    let mut all = args.to_vec();
    all.push("--allow-invalid");
    let out = skylum(&all);
    let s = text(&out.stdout);
    assert!(
        (after(&s, "best:      preetham:T=") - 1.05).abs() < 1e-3,
        "{s}"
    );
    assert!(!s.contains("invalid region would fit better"), "{s}");
}

#[test]
fn the_runner_up_is_a_distinct_interior_minimum() {
    // The relative fit to CIE 12 used to name T = 1 (the end of the range) as runner-up.
    let out = skylum(&[
        "fit",
        "--model",
        "preetham",
        "--to",
        "cie:type=12",
        "--sun-zenith",
        "40",
        "--error",
        "relative",
        "--grid",
        "30",
    ]);
    let s = text(&out.stdout);
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert!(!s.contains("runner-up: preetham:T=1 "), "{s}");
    assert!(!s.contains("at the end of the search range"), "{s}");
}

#[test]
fn the_zenith_error_in_fit_and_compare() {
    // Against CIE type 12 at sun zenith 20 deg the zenith-normalised error puts Preetham at
    // T ~ 3.0, the free-scale error at 2.57.
    let out = skylum(&[
        "fit",
        "--model",
        "preetham",
        "--to",
        "cie:type=12",
        "--sun-zenith",
        "20",
        "--error",
        "all",
        "--grid",
        "60",
    ]);
    let s = text(&out.stdout);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let i = s.find("zenith-normalised").unwrap_or_else(|| panic!("{s}"));
    assert!(
        (after(&s[i..], "best:      preetham:T=") - 3.0).abs() < 0.05,
        "{s}"
    );
    let j = s.find("relative (k free)").unwrap();
    assert!(
        (after(&s[j..], "best:      preetham:T=") - 2.57).abs() < 0.02,
        "{s}"
    );
    let help = text(&skylum(&["fit", "--help"]).stdout);
    assert!(
        help.contains("zenith") && help.contains("allow-invalid"),
        "{help}"
    );
    // compare: zenith-normalised and free-scale ratios.
    let c = skylum(&[
        "compare",
        "--a",
        "preetham:T=3",
        "--b",
        "cie:type=12,Lz=5000",
        "--sun-zenith",
        "20",
        "--error",
        "relative",
        "--format",
        "csv",
    ]);
    assert!(c.status.success(), "{}", text(&c.stderr));
    let csv = text(&c.stdout);
    assert!(
        csv.starts_with("sun_zenith_deg,sun_azimuth_deg,quantity,scale_k,"),
        "{csv}"
    );
    assert!(csv.contains(",relative,"), "{csv}");
    let z = skylum(&[
        "compare",
        "--a",
        "preetham:T=3",
        "--b",
        "cie:type=12,Lz=5000",
        "--sun-zenith",
        "20",
        "--error",
        "zenith",
    ]);
    assert!(text(&z.stdout).contains("relative to each sky's zenith"));
    assert_bad(
        &skylum(&[
            "compare",
            "--a",
            "preetham:T=3",
            "--b",
            "cie:type=12",
            "--sun-zenith",
            "20",
            "--error",
            "absolute",
        ]),
        &["--error absolute", "relative only"],
    );
}

fn scan_with_time(dir: &Path) -> String {
    let p = dir.join("timed.csv");
    let mut s = String::from(
        "# latitude: 42.443449\n# longitude: -76.481962\n# time: 2013-05-27T12:00:00-04:00\nzenith_deg,azimuth_deg,luminance\n",
    );
    for (k, (z, a)) in [
        (0.0, 0.0),
        (30.0, 0.0),
        (30.0, 120.0),
        (30.0, 240.0),
        (60.0, 60.0),
        (60.0, 180.0),
        (60.0, 300.0),
        (80.0, 0.0),
    ]
    .iter()
    .enumerate()
    {
        s.push_str(&format!("{z},{a},{}\n", 4000.0 + 100.0 * k as f64));
    }
    std::fs::write(&p, s).unwrap();
    p.display().to_string()
}

#[test]
fn a_captures_own_sun_wins_over_the_command_line() {
    let d = tmp_dir("own-sun");
    let p = scan_with_time(&d);
    assert_bad(
        &skylum(&["fit", "--model", "cie", "--to", &p, "--sun-zenith", "30"]),
        &["own sun", "--override-sun", "zenith 30.00 deg"],
    );
    let o = skylum(&[
        "fit",
        "--model",
        "cie",
        "--to",
        &p,
        "--sun-zenith",
        "30",
        "--override-sun",
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert!(
        text(&o.stderr).contains("overridden"),
        "{}",
        text(&o.stderr)
    );
    let png = d.join("m.png").display().to_string();
    assert_bad(
        &skylum(&["map", "--measured", &p, "--sun-zenith", "30", "-o", &png]),
        &["own sun"],
    );
    // Without a sun on the command line the scan's own is used.
    let ok = skylum(&["fit", "--model", "cie", "--to", &p]);
    assert!(ok.status.success(), "{}", text(&ok.stderr));
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn checks_come_before_the_work_and_nothing_is_left_half_written() {
    let d = tmp_dir("all-or-nothing");
    // r-z90.png is a folder: refused before any fit, and r-z0.png / r-z45.png are not written.
    std::fs::create_dir_all(d.join("r-z90.png")).unwrap();
    let r = d.join("r.png").display().to_string();
    let out = skylum(&[
        "fit",
        "--model",
        "cie",
        "--to",
        "preetham:T=3",
        "--sun-zenith",
        "0..90:45",
        "--grid",
        "20",
        "--residual-map",
        &r,
    ]);
    assert_bad(&out, &["r-z90.png", "folder"]);
    assert!(!d.join("r-z0.png").exists() && !d.join("r-z45.png").exists());
    let c = d.join("c.png").display().to_string();
    std::fs::create_dir_all(d.join("c-z90.png")).unwrap();
    let out = skylum(&[
        "compare",
        "--a",
        "preetham:T=3",
        "--b",
        "cie:type=12",
        "--sun-zenith",
        "0..90:45",
        "--map",
        &c,
    ]);
    assert_bad(&out, &["c-z90.png"]);
    assert!(!d.join("c-z0.png").exists());
    // A working run writes every file, and no temporary is left.
    let ok = skylum(&[
        "fit",
        "--model",
        "cie",
        "--to",
        "preetham:T=3",
        "--sun-zenith",
        "0..45:45",
        "--grid",
        "20",
        "--residual-map",
        &r,
    ]);
    assert!(ok.status.success(), "{}", text(&ok.stderr));
    let names: Vec<String> = std::fs::read_dir(&d)
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    assert!(names.contains(&"r-z0.png".to_string()) && names.contains(&"r-z45.png".to_string()));
    assert!(!names.iter().any(|n| n.contains("tmp")), "{names:?}");
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn absurd_ranges_and_sizes_are_refused_up_front() {
    assert_bad(
        &skylum(&[
            "compare",
            "--a",
            "preetham:T=3",
            "--b",
            "cie:type=12",
            "--sun-zenith",
            "0..90:0.01",
        ]),
        &["9001 sun angles", "--max-sun-angles 1000"],
    );
    let d = tmp_dir("sizes");
    let m = d.join("m.png").display().to_string();
    assert_bad(
        &skylum(&[
            "compare",
            "--a",
            "preetham:T=3",
            "--b",
            "cie:type=12",
            "--sun-zenith",
            "30",
            "--map",
            &m,
            "--map-size",
            "8192",
        ]),
        &["--map-size 8192", "--memory-limit"],
    );
    assert_bad(
        &skylum(&[
            "fit",
            "--model",
            "preetham",
            "--to",
            "cie:type=12",
            "--sun-zenith",
            "0..90:0.1",
        ]),
        &["901 sun angles", "--max-sun-angles"],
    );
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn messages_say_which_sun_angle_and_which_folder() {
    let d = tmp_dir("messages");
    // Every luminance zero: nothing to fit to, said with the sun angle.
    let p = d.join("dark.csv");
    std::fs::write(
        &p,
        "# sun_zenith: 30\nzenith_deg,azimuth_deg,luminance\n0,0,0\n45,90,0\n60,200,0\n",
    )
    .unwrap();
    let ps = p.display().to_string();
    assert_bad(
        &skylum(&["fit", "--model", "cie", "--to", &ps]),
        &["no usable direction", "sun zenith 30"],
    );
    // A folder of captures is not one capture: say so, do not blame the folder's name.
    let folder = d.join("captures");
    let cap = folder.join("2013-05-27___12.00.00");
    std::fs::create_dir_all(&cap).unwrap();
    std::fs::write(
        cap.join("2013-05-27___12.00.00_-_0____0.0___90.0.asd.rad.txt"),
        "Wavelength\tx\n380\t0.01\n",
    )
    .unwrap();
    let png = d.join("m.png").display().to_string();
    let out = skylum(&[
        "map",
        "--measured",
        &folder.display().to_string(),
        "-o",
        &png,
    ]);
    assert_bad(&out, &["a folder of 1 Kider captures"]);
    assert!(!text(&out.stderr).contains("capture name is not"));
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn measured_csv_edge_cases() {
    let d = tmp_dir("edges");
    let p = d.join("bom.csv");
    std::fs::write(
        &p,
        "\u{feff}# sun_zenith: 30\nzenith_deg,azimuth_deg,luminance\n0,0,5000\n  \t \n60,180,9000\n45,90,7000\n# last, no newline",
    )
    .unwrap();
    let ps = p.display().to_string();
    let ok = skylum(&["fit", "--model", "cie", "--to", &ps]);
    assert!(ok.status.success(), "{}", text(&ok.stderr));
    assert!(
        text(&ok.stdout).contains("3 samples used"),
        "{}",
        text(&ok.stdout)
    );
    let q = d.join("absurd.csv");
    std::fs::write(
        &q,
        "# sun_zenith: 30\nzenith_deg,azimuth_deg,luminance\n0,0,5000\n60,180,1e300\n",
    )
    .unwrap();
    assert_bad(
        &skylum(&["fit", "--model", "cie", "--to", &q.display().to_string()]),
        &["absurd.csv:4", "not plausible"],
    );
    let _ = std::fs::remove_dir_all(&d);
}

/// The shared Kider et al. 2014 captures (not in the repository; the test is skipped without
/// them): the fitted azimuth offset agrees within 1 deg with an exhaustive scan of the fit error
/// over the offset, and one offset of the day serves the four captures of 2013-05-27.
#[test]
fn kider_offset_on_the_shared_captures_agrees_with_an_exhaustive_scan() {
    let root = Path::new("/work/shared/data/kider2014");
    if !root.is_dir() {
        return; // skipped: the shared captures are not on this machine
    }
    use skylum::capture::{estimate_day_offset, estimate_offset, offset_error};
    use skylum::measured::kider::{AzimuthOffset, KiderAzimuth};
    let opts = skylum_render::measured_io::LoadOptions {
        kider_azimuth: KiderAzimuth {
            counter_clockwise: true,
            offset: AzimuthOffset::Fixed(0.0),
        },
        bad: vec![0],
        ..Default::default()
    };
    let all = skylum_render::measured_io::load_all(root, &opts).unwrap();
    assert!(all.len() >= 5);
    for sky in &all {
        let e = estimate_offset(sky).unwrap();
        let best = (0..3600)
            .map(|k| -180.0 + 0.1 * k as f64)
            .map(|d| (offset_error(sky, f64::to_radians(d)), d))
            .min_by(|a, b| a.0.total_cmp(&b.0))
            .unwrap();
        assert!(
            (best.1 - e.offset_deg).abs() < 1.0,
            "{}: {e:?} {best:?}",
            sky.name
        );
    }
    let day: Vec<_> = all
        .iter()
        .filter(|s| s.name.starts_with("2013-05-27"))
        .cloned()
        .collect();
    let d = estimate_day_offset(&day).unwrap();
    assert!(d.sigma_deg.is_finite());
}
