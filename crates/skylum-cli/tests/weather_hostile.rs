//! `skylum daymtx` against hostile weather files (issue 24, items 2, 3, 4, 7 and 9): endless and
//! binary inputs are refused at their first line with little memory, implausible irradiances
//! never reach the matrix as `inf`, a file of many bad rows is named as a weather file, and
//! hours out of order, repeated hours, cut TMY3 rows, TMY3 headers without DNI/DHI, off-hour
//! TMY3 times, EPW years mixed within a month and February 29 of 2001 are refused with the line.
//!
//! `SKYLUM_HOSTILE_BIN=/path/to/skylum` runs the cases against another binary (to see them
//! fail on an older one); by default they run the one this package builds.

mod common;
use common::*;
use std::io::Read;
use std::path::Path;
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

/// How long a refusal may take: the fixed readers answer in milliseconds; the old ones read
/// `/dev/zero` for ever.
const PATIENCE: Duration = Duration::from_secs(20);

/// Runs skylum with `args`, killing it after [`PATIENCE`] (then the test fails).
fn run(args: &[&str]) -> Output {
    let mut child = Command::new(hostile_bin())
        .args(args)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("run skylum");
    // Drain the pipes on threads so that a chatty child does not block.
    let mut so = child.stdout.take().expect("piped");
    let mut se = child.stderr.take().expect("piped");
    let out_t = std::thread::spawn(move || {
        let mut v = Vec::new();
        so.read_to_end(&mut v).ok();
        v
    });
    let err_t = std::thread::spawn(move || {
        let mut v = Vec::new();
        se.read_to_end(&mut v).ok();
        v
    });
    let start = Instant::now();
    let status = loop {
        if let Some(s) = child.try_wait().expect("wait") {
            break s;
        }
        if start.elapsed() > PATIENCE {
            child.kill().ok();
            child.wait().ok();
            panic!("skylum {args:?} still running after {PATIENCE:?}: killed");
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    Output {
        status,
        stdout: out_t.join().unwrap(),
        stderr: err_t.join().unwrap(),
    }
}

/// `daymtx --weather FILE -o OUT` under a memory limit of 256 MiB.
fn daymtx(weather: &str, out: &str) -> Output {
    run(&[
        "--memory-limit",
        "256MiB",
        "daymtx",
        "--weather",
        weather,
        "-o",
        out,
    ])
}

const WEA: &str = "place Golden_USA\nlatitude 39.74\nlongitude 105.18\ntime_zone 105\n\
                   site_elevation 1829\nweather_data_file_units 1\n";

const TMY3_SITE: &str = "724666,\"GOLDEN\",CO,-7.0,39.74,-105.18,1829\n";
const TMY3_NAMES: &str = "Date (MM/DD/YYYY),Time (HH:MM),GHI (W/m^2),DNI (W/m^2),DHI (W/m^2),\
                          Dew-point (C)\n";

/// A TMY3 file of June 21 with the given header names and rows after the first daylight ones.
fn tmy3(names: &str, extra: &str) -> String {
    let mut s = format!("{TMY3_SITE}{names}");
    for h in 1..=11 {
        let (dni, dhi) = if h >= 7 { (600, 120) } else { (0, 0) };
        s.push_str(&format!("06/21/2001,{h:02}:00,0,{dni},{dhi},5.0\n"));
    }
    s.push_str(extra);
    s
}

fn epw_header() -> String {
    "LOCATION,Golden,CO,USA,generated,724666,39.74,-105.18,-7.0,1829.0\nDESIGN CONDITIONS,0\n\
     TYPICAL/EXTREME PERIODS,0\nGROUND TEMPERATURES,0\nHOLIDAYS/DAYLIGHT SAVINGS,No,0,0,0\n\
     COMMENTS 1,generated\nCOMMENTS 2,generated\nDATA PERIODS,1,1,Data,Sunday, 1/ 1,12/31\n"
        .to_string()
}

fn epw_row(y: i32, mo: u32, d: u32, h: u32, dni: u32, dhi: u32) -> String {
    format!(
        "{y},{mo},{d},{h},60,?,15.0,5.0,50,83000,9999,9999,300,0,{dni},{dhi},\
         999999,999999,999999,9999,180,2.0,5,5,20.0,77777,9,999999999,0,0.1,0,88,0,0,0\n"
    )
}

// Item 2: read line by line, within a line length and the memory limit.

#[test]
fn dev_zero_is_refused_at_line_one() {
    let d = TempDir::new("weather-hostile", "zero");
    let t = Instant::now();
    let out = daymtx("/dev/zero", &d.path("x.mtx"));
    assert_bad(&out, &["/dev/zero:1:", "longer than 65536 bytes"]);
    assert!(t.elapsed() < Duration::from_secs(5), "{:?}", t.elapsed());
    assert!(!Path::new(&d.path("x.mtx")).exists());
}

#[test]
fn dev_urandom_is_refused_at_line_one() {
    let d = TempDir::new("weather-hostile", "urandom");
    let out = daymtx("/dev/urandom", &d.path("x.mtx"));
    // A random first line is almost surely not UTF-8; if it happens to be, it is no header.
    assert_bad(&out, &["/dev/urandom:1:"]);
}

#[test]
fn a_sparse_file_of_nul_bytes_is_refused_at_line_one() {
    let d = TempDir::new("weather-hostile", "sparse");
    let p = d.0.join("sparse.epw");
    // 2 GiB of NUL bytes without a block on disk (where the file system makes holes).
    std::fs::File::create(&p).unwrap().set_len(2 << 30).unwrap();
    let t = Instant::now();
    let out = daymtx(p.to_str().unwrap(), &d.path("x.mtx"));
    assert_bad(&out, &["sparse.epw:1:", "longer than 65536 bytes"]);
    assert!(t.elapsed() < Duration::from_secs(5), "{:?}", t.elapsed());
}

#[test]
fn more_lines_than_the_memory_limit_holds_are_refused() {
    let d = TempDir::new("weather-hostile", "lines");
    let mut t = WEA.to_string();
    for h in 0..24 {
        t.push_str(&format!("6 21 {h}.5 0 0\n"));
    }
    let w = d.file("day.wea", &t);
    let out = run(&[
        "--memory-limit",
        "1KiB",
        "daymtx",
        "--weather",
        &w,
        "-o",
        &d.path("x.mtx"),
    ]);
    assert_bad(&out, &["day.wea: more than", "lines", "--memory-limit"]);
}

// Item 3: no implausible irradiance reaches the matrix.

#[test]
fn a_huge_wea_irradiance_is_refused_not_written_as_inf() {
    let d = TempDir::new("weather-hostile", "wea-huge");
    let w = d.file("huge.wea", &format!("{WEA}1 1 8.5 0 0\n1 1 9.5 1e308 80\n"));
    let out = daymtx(&w, "-");
    assert_bad(
        &out,
        &[
            "huge.wea:8: direct = 1e308 W/m^2 is not plausible",
            "0..=2734 W/m^2",
        ],
    );
    assert!(!text(&out.stdout).contains("inf"));
}

#[test]
fn a_huge_tmy3_dni_or_dhi_is_refused_not_written_as_inf() {
    let d = TempDir::new("weather-hostile", "tmy3-huge");
    for (row, needle) in [
        (
            "06/21/2001,12:00,0,1e40,120,5.0\n",
            "t.csv:14: DNI = 1e40 W/m^2",
        ),
        (
            "06/21/2001,12:00,0,600,1e40,5.0\n",
            "t.csv:14: DHI = 1e40 W/m^2",
        ),
    ] {
        let w = d.file("t.csv", &tmy3(TMY3_NAMES, row));
        let out = daymtx(&w, "-");
        assert_bad(&out, &[needle, "not plausible"]);
        assert!(!text(&out.stdout).contains("inf"));
    }
    // Up to the bound the matrix is finite.
    let w = d.file(
        "t.csv",
        &tmy3(TMY3_NAMES, "06/21/2001,12:00,0,1400,2700,5.0\n"),
    );
    let out = daymtx(&w, "-");
    assert!(out.status.success(), "{}", text(&out.stderr));
    let m = text(&out.stdout);
    assert!(!m.contains("inf") && !m.contains("nan"), "{m}");
}

// Item 4: the message of many bad rows names the weather file.

#[test]
fn many_bad_rows_are_problems_of_the_weather_file() {
    let d = TempDir::new("weather-hostile", "many");
    let mut t = WEA.to_string();
    for h in 0..24 {
        t.push_str(&format!("6 21 {h}.5 x 0\n"));
    }
    let w = d.file("bad.wea", &t);
    let out = daymtx(&w, &d.path("x.mtx"));
    assert_bad(
        &out,
        &[
            &format!("24 problems in the weather file {w}:"),
            "bad.wea:7: direct",
        ],
    );
    assert!(!text(&out.stderr).contains("measured sky"));
}

// Item 7: duplicate and unsorted hours.

#[test]
fn repeated_and_unsorted_hours_are_refused_in_every_format() {
    let d = TempDir::new("weather-hostile", "order");
    let w = d.file(
        "d.wea",
        &format!("{WEA}6 21 11.5 1 1\n6 21 12.5 1 1\n6 21 12.5 1 1\n"),
    );
    assert_bad(
        &daymtx(&w, &d.path("x.mtx")),
        &["d.wea:9: hour 6 21 12.5 repeats line 8"],
    );
    let w = d.file("u.wea", &format!("{WEA}6 21 12.5 1 1\n6 21 11.5 1 1\n"));
    assert_bad(
        &daymtx(&w, &d.path("x.mtx")),
        &["u.wea:8: hour 6 21 11.5 precedes line 7"],
    );
    let w = d.file(
        "d.csv",
        &tmy3(TMY3_NAMES, "06/21/2001,11:00,0,600,120,5.0\n"),
    );
    assert_bad(
        &daymtx(&w, &d.path("x.mtx")),
        &["d.csv:14: hour 06/21/2001 11:00 repeats line 13"],
    );
    let w = d.file("u.csv", &tmy3(TMY3_NAMES, "06/21/2001,03:00,0,0,0,5.0\n"));
    assert_bad(
        &daymtx(&w, &d.path("x.mtx")),
        &["u.csv:14: hour 06/21/2001 03:00 precedes line 13"],
    );
    let mut e = epw_header();
    e += &epw_row(2001, 6, 21, 12, 600, 120);
    e += &epw_row(2001, 6, 21, 12, 600, 120);
    let w = d.file("d.epw", &e);
    assert_bad(
        &daymtx(&w, &d.path("x.mtx")),
        &["d.epw:10: hour 12 of 6/21 repeats line 9"],
    );
    let mut e = epw_header();
    e += &epw_row(2001, 6, 21, 12, 600, 120);
    e += &epw_row(2001, 6, 20, 13, 600, 120);
    let w = d.file("u.epw", &e);
    assert_bad(
        &daymtx(&w, &d.path("x.mtx")),
        &["u.epw:10: hour 13 of 6/20 precedes line 9"],
    );
    assert!(!Path::new(&d.path("x.mtx")).exists());
}

// Item 9: TMY3 and EPW files that used to be accepted.

#[test]
fn a_tmy3_header_without_dni_or_dhi_is_refused_at_line_two() {
    let d = TempDir::new("weather-hostile", "tmy3-head");
    for (names, needle) in [
        (
            "Date (MM/DD/YYYY),Time (HH:MM),GHI (W/m^2),ETR (W/m^2),DHI (W/m^2),Dew-point (C)\n",
            "missing column DNI",
        ),
        (
            "Date (MM/DD/YYYY),Time (HH:MM),GHI (W/m^2),DNI (W/m2),DHI (W/m^2),Dew-point (C)\n",
            "missing column DNI",
        ),
        (
            "Date (MM/DD/YYYY),Time (HH:MM),GHI (W/m^2),DNI (W/m^2),ETR (W/m^2),Dew-point (C)\n",
            "missing column DHI",
        ),
        (
            "Date (MM/DD/YYYY),Time (HH:MM),DNI (W/m^2),DNI (W/m^2),DHI (W/m^2),Dew-point (C)\n",
            "column DNI named twice",
        ),
    ] {
        let w = d.file("h.csv", &tmy3(names, ""));
        assert_bad(&daymtx(&w, &d.path("x.mtx")), &["h.csv:2: ", needle]);
    }
}

#[test]
fn a_cut_tmy3_row_and_off_hour_times_are_refused() {
    let d = TempDir::new("weather-hostile", "tmy3-rows");
    let w = d.file("c.csv", &tmy3(TMY3_NAMES, "06/21/2001,12:00,0,600,120\n"));
    assert_bad(
        &daymtx(&w, &d.path("x.mtx")),
        &["c.csv:14: 5 fields: expected 6"],
    );
    for time in ["24:30", "12:30"] {
        let w = d.file(
            "t.csv",
            &tmy3(TMY3_NAMES, &format!("06/21/2001,{time},0,600,120,5.0\n")),
        );
        assert_bad(
            &daymtx(&w, &d.path("x.mtx")),
            &[
                &format!("t.csv:14: time = '{time}'"),
                "01:00..24:00, on the hour",
            ],
        );
    }
}

#[test]
fn epw_years_mixed_within_a_month_and_feb_29_of_2001_are_refused() {
    let d = TempDir::new("weather-hostile", "epw-years");
    let mut e = epw_header();
    e += &epw_row(2001, 6, 21, 12, 600, 120);
    e += &epw_row(1995, 6, 21, 13, 600, 120);
    let w = d.file("m.epw", &e);
    assert_bad(
        &daymtx(&w, &d.path("x.mtx")),
        &[
            "m.epw:10: hour 13 of 6/21: year 1995 differs from year 2001",
            "same month",
        ],
    );
    let mut e = epw_header();
    e += &epw_row(2001, 2, 28, 24, 0, 0);
    e += &epw_row(2001, 2, 29, 1, 0, 0);
    let w = d.file("l.epw", &e);
    assert_bad(
        &daymtx(&w, &d.path("x.mtx")),
        &["l.epw:10: date 2/29/2001 is not valid", "not a leap year"],
    );
    // A typical year's months from different years are fine, and so is 2/29 of a leap year.
    let mut e = epw_header();
    e += &epw_row(2004, 2, 29, 12, 600, 120);
    e += &epw_row(1998, 3, 1, 12, 600, 120);
    let w = d.file("ok.epw", &e);
    let out = daymtx(&w, &d.path("x.mtx"));
    assert!(out.status.success(), "{}", text(&out.stderr));
}
