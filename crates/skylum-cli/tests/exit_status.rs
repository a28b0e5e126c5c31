//! The exit-status rule (README "Exit status and outputs", `skylum --help`), command by command:
//! bad input -> 2; an output that cannot be written -> 2 when it is found before the work (a
//! missing folder), 1 when standard output fails during it (`>/dev/full`); a reader that closes
//! standard output -> 0, quietly; a full standard error never makes skylum panic.

mod common;
use common::*;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

const SUN: &[&str] = &["--sun-zenith", "40"];

fn scratch() -> PathBuf {
    let d = std::env::temp_dir().join(format!("skylum-exit-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn dirs_file(d: &Path) -> String {
    let p = d.join("dirs.csv");
    let mut s = String::from("zenith_deg,azimuth_deg\n");
    for i in 0..2000 {
        s.push_str(&format!("{},{}\n", i % 90, i % 360));
    }
    std::fs::write(&p, s).unwrap();
    p.to_str().unwrap().to_string()
}

/// One command: a good run that prints to standard output (if it has one), a bad input, and an
/// output path in a missing folder (if it writes files).
struct Case {
    name: &'static str,
    good_stdout: Option<Vec<String>>,
    bad: Vec<String>,
    missing_folder: Option<Vec<String>>,
    good_file: Option<Vec<String>>,
}

fn v(args: &[&str]) -> Vec<String> {
    args.iter().map(|s| s.to_string()).collect()
}

fn cat(a: &[&str], b: &[&str]) -> Vec<String> {
    a.iter().chain(b).map(|s| s.to_string()).collect()
}

fn cases(d: &Path) -> Vec<Case> {
    let dirs = dirs_file(d);
    let wea = d.join("t.wea");
    std::fs::write(
        &wea,
        "place Ithaca\nlatitude 42.44\nlongitude 76.48\ntime_zone 75\nsite_elevation 100\n\
         weather_data_file_units 1\n6 21 12.5 600 150\n6 21 13.5 500 160\n",
    )
    .unwrap();
    let wea = wea.to_str().unwrap().to_string();
    let missing = d.join("no/such/folder");
    let m = |name: &str| missing.join(name).to_str().unwrap().to_string();
    let ok = |name: &str| d.join(name).to_str().unwrap().to_string();
    let scan = ok("scan.csv");
    std::fs::write(
        &scan,
        "# sun_zenith: 30\n# sun_azimuth: 0\nzenith_deg,azimuth_deg,luminance\n0,0,5000\n\
         45,0,9000\n45,180,4000\n80,90,6000\n",
    )
    .unwrap();
    vec![
        Case {
            name: "models",
            good_stdout: Some(v(&["models"])),
            bad: v(&["models", "--format", "xml"]),
            missing_folder: None,
            good_file: None,
        },
        Case {
            name: "cie-types",
            good_stdout: Some(v(&["cie-types"])),
            bad: v(&["cie-types", "--format", "xml"]),
            missing_folder: None,
            good_file: None,
        },
        Case {
            name: "zenith",
            good_stdout: Some(cat(&["zenith", "--model", "preetham:T=3"], SUN)),
            bad: cat(&["zenith", "--model", "preetham:t=3"], SUN),
            missing_folder: None,
            good_file: None,
        },
        Case {
            name: "eval",
            good_stdout: Some(cat(
                &["eval", "--model", "preetham:T=3", "--directions", &dirs],
                SUN,
            )),
            bad: cat(
                &["eval", "--model", "preetham:T=0.5", "--directions", &dirs],
                SUN,
            ),
            missing_folder: None,
            good_file: None,
        },
        Case {
            name: "sun",
            good_stdout: Some(v(&[
                "sun",
                "--lat",
                "40",
                "--lon",
                "-105",
                "--time",
                "2003-10-17T12:30:30-07:00",
            ])),
            bad: v(&[
                "sun",
                "--lat",
                "95",
                "--lon",
                "-105",
                "--time",
                "2003-10-17T12:30:30-07:00",
            ]),
            missing_folder: None,
            good_file: None,
        },
        Case {
            name: "compare",
            good_stdout: Some(cat(
                &["compare", "--a", "preetham:T=3", "--b", "cie:type=12"],
                SUN,
            )),
            bad: cat(
                &["compare", "--a", "preetham:T=3", "--b", "cie:type=99"],
                SUN,
            ),
            missing_folder: Some(cat(
                &[
                    "compare",
                    "--a",
                    "preetham:T=3",
                    "--b",
                    "cie:type=12",
                    "--map",
                    &m("r.png"),
                ],
                SUN,
            )),
            good_file: None,
        },
        Case {
            name: "fit",
            good_stdout: Some(cat(
                &["fit", "--model", "preetham", "--to", "cie:type=12"],
                SUN,
            )),
            bad: cat(&["fit", "--model", "nonsense", "--to", "cie:type=12"], SUN),
            missing_folder: Some(cat(
                &[
                    "fit",
                    "--model",
                    "preetham",
                    "--to",
                    "cie:type=12",
                    "--residual-map",
                    &m("r.png"),
                ],
                SUN,
            )),
            good_file: None,
        },
        Case {
            name: "map",
            good_stdout: None,
            bad: cat(
                &[
                    "map",
                    "--model",
                    "cie:type=12",
                    "--relative",
                    "--size",
                    "0",
                    "-o",
                    &ok("m.png"),
                ],
                SUN,
            ),
            missing_folder: Some(cat(
                &[
                    "map",
                    "--model",
                    "cie:type=12",
                    "--relative",
                    "--size",
                    "32",
                    "-o",
                    &m("m.png"),
                ],
                SUN,
            )),
            good_file: Some(cat(
                &[
                    "map",
                    "--model",
                    "cie:type=12",
                    "--relative",
                    "--size",
                    "32",
                    "-o",
                    &ok("m.png"),
                ],
                SUN,
            )),
        },
        Case {
            name: "envmap",
            good_stdout: None,
            bad: cat(
                &[
                    "envmap",
                    "--model",
                    "preetham:T=3",
                    "--size",
                    "0x0",
                    "-o",
                    &ok("e.exr"),
                ],
                SUN,
            ),
            missing_folder: Some(cat(
                &[
                    "envmap",
                    "--model",
                    "preetham:T=3",
                    "--size",
                    "64x32",
                    "-o",
                    &m("e.exr"),
                ],
                SUN,
            )),
            good_file: Some(cat(
                &[
                    "envmap",
                    "--model",
                    "preetham:T=3",
                    "--size",
                    "64x32",
                    "-o",
                    &ok("e.exr"),
                ],
                SUN,
            )),
        },
        Case {
            name: "daymtx",
            good_stdout: Some(v(&["daymtx", "--weather", &wea, "-o", "-"])),
            bad: v(&["daymtx", "--weather", &wea, "--patches", "bogus", "-o", "-"]),
            missing_folder: Some(v(&["daymtx", "--weather", &wea, "-o", &m("x.mtx")])),
            good_file: Some(v(&["daymtx", "--weather", &wea, "-o", &ok("x.mtx")])),
        },
        Case {
            name: "radiance",
            good_stdout: None,
            bad: cat(
                &[
                    "radiance",
                    "--model",
                    "cie:type=12,Dv=20000",
                    "--resolution",
                    "0",
                    "-o",
                    &ok("r.rad"),
                ],
                SUN,
            ),
            missing_folder: Some(cat(
                &[
                    "radiance",
                    "--model",
                    "cie:type=12,Dv=20000",
                    "-o",
                    &m("r.rad"),
                ],
                SUN,
            )),
            good_file: Some(cat(
                &[
                    "radiance",
                    "--model",
                    "cie:type=12,Dv=20000",
                    "-o",
                    &ok("r.rad"),
                ],
                SUN,
            )),
        },
        Case {
            name: "physical",
            good_stdout: Some(v(&["physical", "cache", "dir"])),
            bad: v(&["physical", "sweep", "--shard", "0/4", "--out", &ok("sweep")]),
            // a file, not a folder
            missing_folder: Some(v(&[
                "physical", "sweep", "--shard", "1/1000", "--out", &dirs,
            ])),
            good_file: None,
        },
        Case {
            name: "sunlight",
            good_stdout: Some(cat(&["sunlight", "--model", "physical"], SUN)),
            bad: cat(&["sunlight", "--model", "physical:aod=-1"], SUN),
            missing_folder: None,
            good_file: None,
        },
        Case {
            // A server: it runs until stopped (view_serves_and_stops_cleanly below); a bad
            // --bind is status 2 before it serves, and so is a busy port (a test below).
            name: "view",
            good_stdout: None,
            bad: v(&["view", "--bind", "not-an-address"]),
            missing_folder: None,
            good_file: None,
        },
        Case {
            name: "report",
            good_stdout: None,
            bad: v(&["report", "--measured", &m("scan.csv"), "--out", &ok("rep")]),
            // A file, not a folder.
            missing_folder: Some(v(&["report", "--measured", &scan, "--out", &dirs])),
            good_file: None,
        },
        Case {
            name: "figures",
            good_stdout: None,
            bad: v(&["figures", "--out", &ok("figs"), "--projection", "sideways"]),
            missing_folder: Some(v(&["figures", "--out", &dirs])), // a file, not a folder
            good_file: None,
        },
    ]
}

fn run_with(args: &[String], stdout: Stdio, stderr: Stdio) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_skylum"))
        .args(args)
        .env_remove("SKYLUM_MEMORY_LIMIT")
        .stdin(Stdio::null())
        .stdout(stdout)
        .stderr(stderr)
        .output()
        .unwrap()
}

fn no_panic(name: &str, out: &std::process::Output) {
    let err = text(&out.stderr);
    assert!(
        !err.contains("panicked") && out.status.code() != Some(101),
        "{name}: {err}"
    );
}

fn dev_full() -> Option<std::fs::File> {
    std::fs::OpenOptions::new()
        .write(true)
        .open("/dev/full")
        .ok()
}

#[test]
fn every_command_follows_the_exit_status_rule() {
    let d = scratch();
    let all = cases(&d);
    let names: Vec<&str> = all.iter().map(|c| c.name).collect();
    // Every subcommand of `skylum --help` is in the table.
    let help = text(&skylum(&["--help"]).stdout);
    let listed: Vec<&str> = help
        .split("Commands:")
        .nth(1)
        .unwrap()
        .split("Options:")
        .next()
        .unwrap()
        .lines()
        .filter_map(|l| l.split_whitespace().next())
        .filter(|w| *w != "help")
        .collect();
    for c in &listed {
        assert!(
            names.contains(c),
            "command {c} is not in the exit-status table"
        );
    }
    for c in &all {
        // Bad input: 2, one message naming what is wrong, nothing on standard output.
        let out = run_with(&c.bad, Stdio::piped(), Stdio::piped());
        assert_eq!(
            out.status.code(),
            Some(2),
            "{}: {}",
            c.name,
            text(&out.stderr)
        );
        assert!(text(&out.stderr).contains("error: "), "{}", c.name);
        assert!(out.stdout.is_empty(), "{}", c.name);
        no_panic(c.name, &out);
        if let Some(args) = &c.missing_folder {
            let out = run_with(args, Stdio::piped(), Stdio::piped());
            assert_eq!(
                out.status.code(),
                Some(2),
                "{}: {}",
                c.name,
                text(&out.stderr)
            );
            no_panic(c.name, &out);
        }
        if let Some(args) = &c.good_stdout {
            let out = run_with(args, Stdio::piped(), Stdio::piped());
            assert_eq!(
                out.status.code(),
                Some(0),
                "{}: {}",
                c.name,
                text(&out.stderr)
            );
            assert!(!out.stdout.is_empty(), "{}", c.name);
            if let Some(full) = dev_full() {
                // Standard output cannot be written: 1, with a message.
                let out = run_with(args, Stdio::from(full), Stdio::piped());
                assert_eq!(out.status.code(), Some(1), "{} >/dev/full", c.name);
                assert!(
                    text(&out.stderr).contains("writing to standard output"),
                    "{}: {}",
                    c.name,
                    text(&out.stderr)
                );
            }
            // The reader goes away before skylum writes: 0, and not a word.
            let mut child = Command::new(env!("CARGO_BIN_EXE_skylum"))
                .args(args)
                .stdin(Stdio::null())
                .stdout(Stdio::piped())
                .stderr(Stdio::piped())
                .spawn()
                .unwrap();
            drop(child.stdout.take());
            let out = child.wait_with_output().unwrap();
            let err = text(&out.stderr);
            assert_eq!(out.status.code(), Some(0), "{} | (closed): {err}", c.name);
            assert!(
                !err.contains("Broken pipe") && !err.contains("error"),
                "{}: {err}",
                c.name
            );
        }
        if let Some(full) = dev_full() {
            // A full standard error: the same status as ever, no panic.
            let out = run_with(&c.bad, Stdio::null(), Stdio::from(full));
            assert_eq!(out.status.code(), Some(2), "{} 2>/dev/full", c.name);
            for args in c.good_stdout.iter().chain(&c.good_file) {
                let out = run_with(args, Stdio::null(), Stdio::from(dev_full().unwrap()));
                assert_eq!(out.status.code(), Some(0), "{} 2>/dev/full", c.name);
            }
        }
    }
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn a_late_write_failure_of_map_is_status_1() {
    // The folder is there when the command starts and gone when the picture is written: the
    // check up front passes, the write fails late, so the status is 1 (on main it was 2: the
    // RenderError was mapped to an input error). The map takes long enough to remove the folder
    // meanwhile; on a machine so slow that the removal comes before the check (status 2, "does
    // not exist"), the attempt is repeated with a longer wait.
    for wait_ms in [150u64, 400, 1000] {
        let d = scratch().join(format!("late-{wait_ms}"));
        std::fs::create_dir_all(&d).unwrap();
        let png = d.join("m.png");
        let child = Command::new(env!("CARGO_BIN_EXE_skylum"))
            .args([
                "map",
                "--model",
                "cie:type=12,Lz=5000",
                "--sun-zenith",
                "40",
                "--size",
                "2000",
                "-o",
                png.to_str().unwrap(),
            ])
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        std::thread::sleep(std::time::Duration::from_millis(wait_ms));
        std::fs::remove_dir_all(&d).unwrap();
        let out = child.wait_with_output().unwrap();
        let err = text(&out.stderr);
        if out.status.code() == Some(2) && err.contains("does not exist") {
            continue;
        }
        assert_eq!(out.status.code(), Some(1), "{err}");
        assert!(err.contains("cannot write"), "{err}");
        return;
    }
    panic!("the folder was always removed before map checked it");
}

/// `skylum view`: the address as the first line of standard output, a page and an API that
/// answer, SIGINT and SIGTERM stop it with status 0; a busy port and an address that is not this
/// machine's are status 2 before anything is served.
#[test]
fn view_serves_and_stops_cleanly() {
    use std::io::{BufRead, Read, Write};
    for signal in ["-INT", "-TERM"] {
        let mut child = Command::new(env!("CARGO_BIN_EXE_skylum"))
            .args(["view", "--port", "0"])
            .stdin(Stdio::null())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        let mut first = String::new();
        std::io::BufReader::new(child.stdout.take().unwrap())
            .read_line(&mut first)
            .unwrap();
        let port: u16 = first
            .trim()
            .strip_prefix("http://127.0.0.1:")
            .and_then(|p| p.strip_suffix('/'))
            .unwrap_or_else(|| panic!("first line: {first:?}"))
            .parse()
            .unwrap();
        let mut c = std::net::TcpStream::connect(("127.0.0.1", port)).unwrap();
        write!(
            c,
            "GET /api/models HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\nConnection: close\r\n\r\n"
        )
        .unwrap();
        let mut reply = String::new();
        c.read_to_string(&mut reply).unwrap();
        assert!(reply.starts_with("HTTP/1.1 200"), "{reply}");
        // While it serves, the port is busy: a second server is refused with status 2.
        let busy = skylum(&["view", "--port", &port.to_string()]);
        assert_bad(&busy, &["--port", "in use"]);
        assert!(busy.stdout.is_empty());
        let killed = Command::new("kill")
            .args([signal, &child.id().to_string()])
            .status()
            .unwrap();
        assert!(killed.success());
        let out = child.wait_with_output().unwrap();
        assert_eq!(
            out.status.code(),
            Some(0),
            "{signal}: {}",
            text(&out.stderr)
        );
        assert!(
            text(&out.stderr).contains("stopped"),
            "{}",
            text(&out.stderr)
        );
    }
    assert_bad(
        &skylum(&["view", "--bind", "192.0.2.1"]),
        &["--bind 192.0.2.1", "not one of this machine's"],
    );
}
