//! The exit-status rule and streams: a closed standard output ends quietly with 0, a full or
//! closed standard error never makes skylum panic, `--help` states the rule.

mod common;
use common::*;
use std::io::{BufRead, BufReader, Write};
use std::process::{Command, Stdio};

fn many_directions(n: usize) -> String {
    let mut s = String::from("zenith_deg,azimuth_deg\n");
    for i in 0..n {
        s.push_str(&format!("{},{}\n", (i % 89) as f64, (i % 360) as f64));
    }
    s
}

#[test]
fn a_reader_that_closes_stdout_early_ends_the_run_quietly() {
    let mut child = Command::new(env!("CARGO_BIN_EXE_skylum"))
        .args(["eval", "--model", "cie:type=12", "--sun-zenith", "40"])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut stdin = child.stdin.take().unwrap();
    let feeder = std::thread::spawn(move || {
        let _ = stdin.write_all(many_directions(200_000).as_bytes());
    });
    {
        // `| head -1`: read one line, then close the pipe while skylum is still writing.
        let mut first = String::new();
        BufReader::new(child.stdout.take().unwrap())
            .read_line(&mut first)
            .unwrap();
        assert!(first.starts_with("zenith_deg,"), "{first}");
    }
    feeder.join().unwrap();
    let out = child.wait_with_output().unwrap();
    let err = text(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "stderr: {err}");
    assert!(
        !err.contains("Broken pipe") && !err.contains("panicked"),
        "{err}"
    );
}

#[test]
fn a_full_stderr_never_panics() {
    let full = std::fs::OpenOptions::new().write(true).open("/dev/full");
    let Ok(full) = full else {
        return; // not a Linux-like system: nothing to test
    };
    for (args, want) in [
        (vec!["eval", "--model", "nonsense", "--sun-zenith", "40"], 2),
        (
            vec!["zenith", "--model", "preetham:T=1.5", "--sun-zenith", "89"],
            0,
        ),
        (vec!["eval", "--bogus-flag"], 2),
    ] {
        let out = Command::new(env!("CARGO_BIN_EXE_skylum"))
            .args(&args)
            .stdin(Stdio::null())
            .stdout(Stdio::null())
            .stderr(full.try_clone().unwrap())
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(want), "{args:?}");
    }
}

#[test]
fn help_states_the_exit_status_rule() {
    let out = skylum(&["--help"]);
    assert_eq!(out.status.code(), Some(0));
    let help = text(&out.stdout);
    for needle in ["Exit status:", "  0  done", "  1  ", "  2  "] {
        assert!(help.contains(needle), "missing {needle:?} in {help}");
    }
}
