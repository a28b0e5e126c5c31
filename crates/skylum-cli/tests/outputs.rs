//! Outputs a user can trust (issue 10) for eval, zenith, models, sun, cie-types: strict CSV,
//! numbers at a stated precision, JSON that tells "not available" from NaN, bounded and careful
//! input, messages that name what is wrong and what is valid.

mod common;
use common::*;
use std::io::Write;
use std::process::{Command, Stdio};

const DIRS: &str = "zenith_deg,azimuth_deg\n0,0\n30,180\n60,0\n85,90\n90,270\n";

fn eval(model: &str, extra: &[&str], input: &str) -> std::process::Output {
    let mut args = vec!["eval", "--model", model, "--sun-zenith", "30"];
    args.extend(extra);
    skylum_in(&args, Some(input))
}

/// Parses CSV strictly: a header, every row exactly as wide, RFC 4180 quoting; every field a
/// number, NaN/inf/-inf, or empty.
fn strict_csv(s: &str) -> (Vec<String>, Vec<Vec<String>>) {
    let mut r = csv::ReaderBuilder::new()
        .flexible(false)
        .trim(csv::Trim::None)
        .from_reader(s.as_bytes());
    let header: Vec<String> = r.headers().unwrap().iter().map(String::from).collect();
    let rows: Vec<Vec<String>> = r
        .records()
        .map(|rec| rec.unwrap().iter().map(String::from).collect())
        .collect();
    for row in &rows {
        for f in row {
            assert!(
                f.is_empty() || f.parse::<f64>().is_ok(),
                "field '{f}' is not a number in {s}"
            );
        }
    }
    (header, rows)
}

#[test]
fn every_csv_eval_writes_parses_strictly() {
    for model in [
        "preetham:T=2.4",
        "preetham-cie:T=3,coefficients=code",
        "preetham:T=1e308",
        "cie:type=12",
        "cie:type=12,Lz=5000",
        "cie:type=12,Dv=20000,zenith=kd",
        "perez:epsilon=3,delta=0.2,Dv=20000",
    ] {
        for sun in ["30", "90"] {
            let out = skylum_in(&["eval", "--model", model, "--sun-zenith", sun], Some(DIRS));
            assert_eq!(out.status.code(), Some(0), "{model}: {}", text(&out.stderr));
            let (h, rows) = strict_csv(&text(&out.stdout));
            assert_eq!(
                h,
                [
                    "zenith_deg",
                    "azimuth_deg",
                    "gamma_deg",
                    "luminance",
                    "relative",
                    "x",
                    "y"
                ]
            );
            assert_eq!(rows.len(), 5, "{model}");
        }
    }
}

#[test]
fn numbers_at_a_stated_precision() {
    // Sun zenith 30, view zenith 30 opposite: gamma is 60 deg (main printed 59.99999999999999).
    let one = "zenith_deg,azimuth_deg\n30,180\n";
    let out = eval("preetham:T=2.4", &[], one);
    let (_, rows) = strict_csv(&text(&out.stdout));
    assert_eq!(rows[0][2], "60");
    assert_eq!(rows[0][0], "30");
    // 8 significant digits by default.
    let digits = |s: &str| {
        let mantissa = s.split(['e', 'E']).next().unwrap();
        let d: String = mantissa.chars().filter(|c| c.is_ascii_digit()).collect();
        d.trim_start_matches('0').trim_end_matches('0').len()
    };
    assert!(digits(&rows[0][3]) <= 8, "{}", rows[0][3]);
    let out = eval("preetham:T=2.4", &["--precision", "full"], one);
    let (_, full) = strict_csv(&text(&out.stdout));
    assert_eq!(full[0][2], "59.99999999999999");
    let out = eval("preetham:T=2.4", &["--precision", "3"], one);
    let (_, three) = strict_csv(&text(&out.stdout));
    assert!(digits(&three[0][3]) <= 3, "{}", three[0][3]);
    let a: f64 = full[0][3].parse().unwrap();
    let b: f64 = three[0][3].parse().unwrap();
    assert!((a - b).abs() <= 0.005 * a, "{a} vs {b}");
    // Input columns are echoed exactly, whatever the precision.
    let out = eval(
        "preetham:T=2.4",
        &["--precision", "2"],
        "zenith_deg,azimuth_deg\n12.3456789,0.1\n",
    );
    let (_, rows) = strict_csv(&text(&out.stdout));
    assert_eq!(
        (rows[0][0].as_str(), rows[0][1].as_str()),
        ("12.3456789", "0.1")
    );
    for bad in ["0", "18", "many"] {
        // No input: the option is refused before anything is read.
        let out = skylum(&[
            "eval",
            "--model",
            "preetham:T=2.4",
            "--sun-zenith",
            "30",
            "--precision",
            bad,
        ]);
        assert_bad(&out, &["--precision", "1..=17", "full"]);
    }
    // zenith and sun take it too.
    let z = skylum(&[
        "zenith",
        "--model",
        "preetham:T=2.4",
        "--sun-zenith",
        "30",
        "--precision",
        "4",
    ]);
    assert!(
        text(&z.stdout).contains("7739 cd/m^2"),
        "{}",
        text(&z.stdout)
    );
}

#[test]
fn json_tells_not_available_from_not_a_number() {
    let out = eval("preetham:T=1e308", &["--format", "json"], DIRS);
    assert_eq!(out.status.code(), Some(0));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["model"], "preetham:T=1e308", "specs echo as typed");
    assert_eq!(v["zenith_luminance"], "NaN");
    let s = &v["samples"][0];
    assert_eq!(s["luminance"], "NaN");
    assert_eq!(s["x"], "inf");
    let out = eval("cie:type=12", &["--format", "json"], DIRS);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(v["zenith_luminance"].is_null());
    assert!(v["samples"][1]["luminance"].is_null());
    assert!(v["samples"][1]["relative"].is_number());
    // Keys in the order of the CSV columns.
    let t = text(&out.stdout);
    let row = t.lines().find(|l| l.contains("\"gamma_deg\"")).unwrap();
    let pos = |k: &str| row.find(&format!("\"{k}\"")).unwrap();
    assert!(pos("zenith_deg") < pos("azimuth_deg") && pos("relative") < pos("x"));
    // No rows: still valid JSON.
    let out = eval(
        "cie:type=12",
        &["--format", "json"],
        "zenith_deg,azimuth_deg\n",
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["samples"].as_array().unwrap().len(), 0);
}

#[test]
fn comments_blank_lines_and_a_bom_are_not_rows() {
    for input in [
        "zenith_deg,azimuth_deg\n10,0\n# a last comment without newline",
        "zenith_deg,azimuth_deg\n10,0\n   \n\t\n",
        "\u{feff}zenith_deg,azimuth_deg\n10,0\n",
        "# made by hand\n\nzenith_deg , azimuth_deg\r\n10,0\r\n  # indented\n",
    ] {
        let out = eval("preetham:T=2.4", &[], input);
        assert_eq!(
            out.status.code(),
            Some(0),
            "{input:?}: {}",
            text(&out.stderr)
        );
        let (_, rows) = strict_csv(&text(&out.stdout));
        assert_eq!(rows.len(), 1, "{input:?}");
    }
    let out = eval(
        "preetham:T=2.4",
        &[],
        "zenith_deg,azimuth_deg\n10,0\n\n95,0\n",
    );
    assert_bad(&out, &["<stdin>:4", "1 bad row"]);
}

#[test]
fn endless_input_ends_at_the_bound() {
    // /dev/zero: no newline ever; main grew without bound.
    if std::path::Path::new("/dev/zero").exists() {
        let out = skylum(&[
            "eval",
            "--model",
            "preetham:T=2.4",
            "--sun-zenith",
            "30",
            "--directions",
            "/dev/zero",
        ]);
        assert_bad(&out, &["/dev/zero:1", "longer than 65536 bytes"]);
    }
    // An endless stream of good rows on standard input (`yes 10,0 | skylum eval ...`).
    let mut child = Command::new(env!("CARGO_BIN_EXE_skylum"))
        .args([
            "eval",
            "--model",
            "preetham:T=2.4",
            "--sun-zenith",
            "30",
            "--max-rows",
            "5000",
        ])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut stdin = child.stdin.take().unwrap();
    let feeder = std::thread::spawn(move || {
        let _ = stdin.write_all(b"zenith_deg,azimuth_deg\n");
        let chunk = "10,0\n".repeat(1000);
        while stdin.write_all(chunk.as_bytes()).is_ok() {}
    });
    let out = child.wait_with_output().unwrap();
    feeder.join().unwrap();
    assert_bad(&out, &["<stdin>", "more than 5000 lines", "--max-rows"]);
    assert!(out.stdout.is_empty());
    // The same through the memory limit.
    let many = format!("zenith_deg,azimuth_deg\n{}", "1,2\n".repeat(2000));
    let out = skylum_in(
        &[
            "eval",
            "--model",
            "preetham:T=2.4",
            "--sun-zenith",
            "30",
            "--memory-limit",
            "16K",
        ],
        Some(&many),
    );
    assert_bad(&out, &["memory limit", "--memory-limit"]);
}

#[test]
fn a_fifo_with_data_works() {
    let dir = std::env::temp_dir().join(format!("skylum-fifo-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let fifo = dir.join("dirs");
    let made = Command::new("mkfifo").arg(&fifo).status();
    if !made.is_ok_and(|s| s.success()) {
        return; // no mkfifo here
    }
    let path = fifo.clone();
    let writer = std::thread::spawn(move || {
        let mut f = std::fs::OpenOptions::new().write(true).open(path).unwrap();
        f.write_all(DIRS.as_bytes()).unwrap();
    });
    let out = skylum(&[
        "eval",
        "--model",
        "preetham:T=2.4",
        "--sun-zenith",
        "30",
        "--directions",
        fifo.to_str().unwrap(),
    ]);
    writer.join().unwrap();
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    assert_eq!(strict_csv(&text(&out.stdout)).1.len(), 5);
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn messages_name_what_is_wrong_and_what_is_valid() {
    let z = |spec: &str| skylum(&["zenith", "--model", spec, "--sun-zenith", "30"]);
    assert_bad_one_line(
        &z("preetham:t=2.4"),
        &["unknown parameter 't' (did you mean 'T'?)", "preetham"],
    );
    assert_bad_one_line(&z("cie:type=12,lz=5000"), &["'lz' (did you mean 'Lz'?)"]);
    assert_bad_one_line(
        &z("preetham:T=2,coeficients=code"),
        &["(did you mean 'coefficients'?)"],
    );
    assert_bad_one_line(
        &z("cie:type=12,Lz=NaN"),
        &["cie:Lz = NaN", "expected > 0 cd/m^2"],
    );
    assert_bad_one_line(&z("cie:type=12,Dv=-1"), &["cie:Dv = -1", "expected > 0 lx"]);
    assert_bad_one_line(&z("preetham:T=1e-300"), &["preetham:T = 1e-300"]);
    let time = "2003-10-17T12:30:30-07:00";
    let sun =
        |lat: &str, lon: &str, t: &str| skylum(&["sun", "--lat", lat, "--lon", lon, "--time", t]);
    assert_bad_one_line(&sun("95", "0", time), &["--lat", "-90..=90"]);
    assert_bad_one_line(&sun("40", "200", time), &["--lon", "-180..=180"]);
    assert_bad_one_line(&sun("40", "0", "noon"), &["--time noon", "RFC 3339"]);
    assert_bad_one_line(
        &skylum(&[
            "sun",
            "--lat",
            "40",
            "--lon",
            "0",
            "--time",
            time,
            "--elevation",
            "1e5",
        ]),
        &["--elevation", "-500..=9000"],
    );
    assert_bad_one_line(
        &skylum(&[
            "zenith",
            "--model",
            "preetham:T=3",
            "--lat",
            "40",
            "--lon",
            "500",
            "--time",
            time,
        ]),
        &["--lon", "-180..=180"],
    );
}

#[test]
fn kittler_darula_with_the_sun_on_the_horizon_is_flagged() {
    let z = |spec: &str| {
        skylum(&[
            "zenith",
            "--model",
            spec,
            "--sun-zenith",
            "90",
            "--format",
            "json",
        ])
    };
    // Tv = 3: 120 cd/m^2 (eq. 13's offset), outside the stated range: a warning, and JSON says so.
    let out = z("cie:type=12,Tv=3");
    assert_eq!(out.status.code(), Some(0));
    let err = text(&out.stderr);
    assert!(
        err.contains("below 90 deg") && err.contains("[formula-outside-range]"),
        "{err}"
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["luminance"], 120.0);
    assert_eq!(v["absolute_scale"], "invalid");
    // Dv with zenith=kd: Ev = 0, no zenith luminance (main: NaN, envmap showed Lz = 1).
    let out = z("cie:type=12,Dv=20000,zenith=kd");
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(v["luminance"].is_null());
    assert_eq!(v["absolute_scale"], "invalid");
    assert!(text(&out.stderr).contains("Ev = 0"));
    // The exact integral is valid there.
    let v: serde_json::Value = serde_json::from_slice(&z("cie:type=12,Dv=20000").stdout).unwrap();
    assert_eq!(v["absolute_scale"], "absolute");
    // map refuses an absolute map of an invalid scale, naming why.
    let png = std::env::temp_dir().join(format!("skylum-kd-{}.png", std::process::id()));
    let out = skylum(&[
        "map",
        "--model",
        "cie:type=12,Tv=3",
        "--sun-zenith",
        "90",
        "--size",
        "16",
        "-o",
        png.to_str().unwrap(),
    ]);
    assert_bad(
        &out,
        &["--model cie:type=12,Tv=3", "not valid", "--relative"],
    );
    assert!(!png.exists());
}

#[test]
fn zenith_prints_each_diagnostic_once() {
    let out = skylum(&["zenith", "--model", "preetham:T=12", "--sun-zenith", "89"]);
    assert_eq!(out.status.code(), Some(0));
    let all = text(&out.stdout) + &text(&out.stderr);
    for code in ["[haze]", "[sun-near-horizon]", "[outside-fitted-range]"] {
        assert_eq!(all.matches(code).count(), 1, "{code} in {all}");
    }
}

#[test]
fn text_tables_are_aligned() {
    // In each key/value report the values start in one column.
    for args in [
        vec!["zenith", "--model", "preetham:T=2.4", "--sun-zenith", "30"],
        vec![
            "sun",
            "--lat",
            "40",
            "--lon",
            "-105",
            "--time",
            "2003-10-17T12:30:30-07:00",
        ],
    ] {
        let s = text(&skylum(&args).stdout);
        let cols: Vec<usize> = s
            .lines()
            .map(|l| {
                let key_end = l.find(':').unwrap() + 1;
                key_end + l[key_end..].len() - l[key_end..].trim_start().len()
            })
            .collect();
        assert!(cols.windows(2).all(|w| w[0] == w[1]), "{s}");
    }
    // cie-types: every row of the table as wide as the header, columns at the same places.
    let s = text(&skylum(&["cie-types"]).stdout);
    let lines: Vec<&str> = s.lines().collect();
    let head = lines[1];
    let bars: Vec<usize> = head.match_indices('|').map(|(i, _)| i).collect();
    let rows: Vec<&str> = lines
        .iter()
        .copied()
        .filter(|l| {
            l.trim_start()
                .chars()
                .next()
                .is_some_and(|c| c.is_ascii_digit())
        })
        .collect();
    assert_eq!(rows.len(), 16);
    for r in rows {
        let b: Vec<usize> = r.match_indices('|').map(|(i, _)| i).collect();
        assert_eq!(b, bars, "{r}");
        assert_eq!(r.len(), head.len(), "{r}");
    }
    // models: each parameter row under the header's columns.
    let s = text(&skylum(&["models"]).stdout);
    let head = s
        .lines()
        .find(|l| l.trim_start().starts_with("key "))
        .unwrap();
    let unit_col = head.find("unit").unwrap();
    let t_row = s
        .lines()
        .find(|l| l.trim_start().starts_with("T "))
        .unwrap();
    assert_eq!(t_row.find('-').unwrap(), unit_col, "{head}\n{t_row}");
}

#[test]
fn help_shows_defaults_and_valid_values() {
    let h = |cmd: &str| text(&skylum(&[cmd, "--help"]).stdout);
    let eval = h("eval");
    for needle in [
        "[default: 8]",
        "[default: 10000000]",
        "[default: csv]",
        "[possible values: csv, json]",
        "NaN",
        "65536 bytes",
        "--memory-limit",
    ] {
        assert!(eval.contains(needle), "eval --help lacks {needle:?}");
    }
    let map = h("map");
    for needle in [
        "stereographic",
        "equisolid",
        "sun-right",
        "north-up",
        "1..=8192",
        "[default: 512]",
        "--memory-limit",
    ] {
        assert!(map.contains(needle), "map --help lacks {needle:?}");
    }
    let sun = h("sun");
    for needle in [
        "-90..=90",
        "-180..=180",
        "spa|preetham",
        "[default: 1013.25]",
    ] {
        assert!(sun.contains(needle), "sun --help lacks {needle:?}");
    }
    let zenith = h("zenith");
    assert!(
        zenith.contains("once, as warnings on standard error"),
        "{zenith}"
    );
    assert!(zenith.contains("text or json"), "{zenith}");
    let top = text(&skylum(&["--help"]).stdout);
    assert!(
        top.contains("SKYLUM_MEMORY_LIMIT") && top.contains("[default: 4GiB]"),
        "{top}"
    );
}
