//! More of issue 24 through the binary: a measured CSV that contradicts itself or has rows wider
//! than its header, numbers echoed as written (`1e308`, not 309 digits), reversed wavelengths in
//! a Kider capture (item 9), and the temporary files of killed runs removed by the next run
//! writing into the same folder (item 8).
//!
//! `SKYLUM_HOSTILE_BIN=/path/to/skylum` runs the cases against another binary (to see them
//! fail on an older one); by default they run the one this package builds.

mod common;
use common::*;
use std::path::Path;
use std::process::{Command, Output, Stdio};

fn run(args: &[&str]) -> Output {
    Command::new(hostile_bin())
        .args(args)
        .stdin(Stdio::null())
        .output()
        .expect("run skylum")
}

fn fit_cie(to: &str) -> Output {
    run(&["fit", "--model", "cie", "--to", to])
}

const HEADER: &str = "zenith_deg,azimuth_deg,luminance\n";
const ROWS: &str = "0,0,5000\n30,0,6000\n60,180,9000\n";

#[test]
fn two_conflicting_sun_zenith_lines_are_refused_with_both_lines() {
    let d = TempDir::new("hostile-more", "conflict");
    let f = d.file(
        "conf.csv",
        &format!("# sun_zenith: 40\n# sun_zenith: 60\n{HEADER}{ROWS}"),
    );
    assert_bad(
        &fit_cie(&f),
        &["conf.csv:2: sun_zenith = 60 conflicts with sun_zenith = 40 at line 1"],
    );
    // The same value twice is no conflict.
    let same = d.file(
        "same.csv",
        &format!("# sun_zenith: 40\n# sun_zenith: 40\n{HEADER}{ROWS}"),
    );
    let out = fit_cie(&same);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
}

#[test]
fn a_row_with_more_fields_than_the_header_is_refused_with_its_line() {
    let d = TempDir::new("hostile-more", "wide");
    let f = d.file(
        "wide.csv",
        &format!("# sun_zenith: 30\n{HEADER}0,0,5000\n30,0,6000,7\n60,180,9000\n"),
    );
    assert_bad(
        &fit_cie(&f),
        &["wide.csv:4: 4 fields, more than the 3 columns of the header (line 2)"],
    );
}

#[test]
fn a_huge_luminance_is_echoed_as_1e308() {
    let d = TempDir::new("hostile-more", "huge");
    let f = d.file(
        "huge.csv",
        &format!("# sun_zenith: 30\n{HEADER}0,0,5000\n30,0,1e308\n60,180,9000\n"),
    );
    let out = fit_cie(&f);
    assert_bad(
        &out,
        &["huge.csv:4: luminance = 1e308 cd/m^2 is not plausible"],
    );
    assert!(
        !text(&out.stderr).contains("0000000000"),
        "{}",
        text(&out.stderr)
    );
}

#[test]
fn reversed_kider_wavelengths_are_named_plainly() {
    let d = TempDir::new("hostile-more", "kider");
    let cap = "2013-05-27___12.00.00";
    let spectrum = |nms: &mut dyn Iterator<Item = u32>| {
        let mut s = String::from("Wavelength\tx.asd.rad\n");
        for nm in nms {
            s.push_str(&format!("{nm}\t0.01\n"));
        }
        s
    };
    d.file(
        &format!("{cap}_-_0____0___90.asd.rad.txt"),
        &spectrum(&mut (350..=2500).rev()),
    );
    d.file(
        &format!("{cap}_-_1____0___30.asd.rad.txt"),
        &spectrum(&mut (350..=2500)),
    );
    let out = fit_cie(d.0.to_str().unwrap());
    assert_bad(
        &out,
        &["_-_0____0___90.asd.rad.txt:3: wavelengths must increase: 2499 nm after 2500 nm at line 2"],
    );
    assert!(
        !text(&out.stderr).contains("regular grid"),
        "{}",
        text(&out.stderr)
    );
}

const WEA: &str = "place Golden_USA\nlatitude 39.74\nlongitude 105.18\ntime_zone 105\n\
                   site_elevation 1829\nweather_data_file_units 1\n\
                   6 21 11.5 600 100\n6 21 12.5 700 120\n";

/// The PID of a process that has exited (and been reaped): not alive.
fn a_gone_pid() -> u32 {
    let mut child = Command::new("true").spawn().expect("run true");
    let pid = child.id();
    child.wait().unwrap();
    pid
}

/// Temporary names of killed runs (their process gone) in the folder of `-o`: removed by the
/// next run; a live process's, other names and other files are kept.
fn stale_temps_are_removed_by(d: &TempDir, output: &str, args: &[&str]) {
    let gone = a_gone_pid();
    let stale = [
        format!(".{output}.{gone}-0-0badf00d.skylum-tmp"),
        format!(".{output}.4294967-12-00000000.skylum-tmp"),
        ".another.png.4294967-0-12345678.skylum-tmp".to_string(),
    ];
    let kept = [
        // pid 1 is alive in every PID namespace.
        format!(".{output}.1-0-0badf00d.skylum-tmp"),
        format!(".{output}.skylum-tmp"),
        format!("{output}.4294967-0-0badf00d.skylum-tmp"),
        "notes.txt".to_string(),
    ];
    for n in stale.iter().chain(&kept) {
        d.file(n, "partial");
    }
    let out = run(args);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let mut want: Vec<String> = kept.to_vec();
    want.push(output.to_string());
    want.extend(d.entries().into_iter().filter(|e| e.ends_with(".wea")));
    want.sort();
    assert_eq!(d.entries(), want, "gone pid {gone}");
}

#[cfg(target_os = "linux")]
#[test]
fn a_killed_daymtx_temporary_file_is_removed_by_the_next_run() {
    let d = TempDir::new("hostile-more", "stale-daymtx");
    let w = d.file("year.wea", WEA);
    let o = d.path("k.mtx");
    stale_temps_are_removed_by(&d, "k.mtx", &["daymtx", "--weather", &w, "-o", &o]);
}

#[cfg(target_os = "linux")]
#[test]
fn a_killed_map_temporary_file_is_removed_by_the_next_run() {
    let d = TempDir::new("hostile-more", "stale-map");
    let o = d.path("m.png");
    stale_temps_are_removed_by(
        &d,
        "m.png",
        &[
            "map",
            "--model",
            "cie:type=12,Lz=5000",
            "--sun-zenith",
            "30",
            "--size",
            "32",
            "-o",
            &o,
        ],
    );
}

/// A real run killed with SIGKILL while writing leaves its temporary file; the next run into
/// the folder removes it (when the kill came too early or too late to leave one, the later run
/// must still leave nothing but its output).
#[cfg(target_os = "linux")]
#[test]
fn a_run_killed_with_sigkill_leaves_nothing_after_the_next_run() {
    let d = TempDir::new("hostile-more", "sigkill");
    let mut year = String::from(
        "place Golden_USA\nlatitude 39.74\nlongitude 105.18\ntime_zone 105\n\
         site_elevation 1829\nweather_data_file_units 1\n",
    );
    let days = [31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31];
    for (m, n) in days.iter().enumerate() {
        for day in 1..=*n {
            for h in 0..24 {
                year.push_str(&format!("{} {day} {h}.5 500 100\n", m + 1));
            }
        }
    }
    let w = d.file("year.wea", &year);
    let o = d.path("k.mtx");
    let args = [
        "daymtx",
        "--patches",
        "reinhart:4",
        "--weather",
        &w,
        "-o",
        &o,
    ];
    let mut child = Command::new(hostile_bin())
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let temp = |d: &TempDir| d.entries().into_iter().any(|e| e.ends_with(".skylum-tmp"));
    let t = std::time::Instant::now();
    while !temp(&d) && t.elapsed().as_secs() < 20 {
        if child.try_wait().unwrap().is_some() {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    std::thread::sleep(std::time::Duration::from_millis(100));
    child.kill().ok();
    child.wait().unwrap();
    let left = d.entries();
    let out = run(&args);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    assert_eq!(
        d.entries(),
        ["k.mtx", "year.wea"],
        "left by the killed run: {left:?}"
    );
    assert!(Path::new(&o).is_file());
}
