//! Helpers shared by the integration tests: run the `skylum` binary and check its refusals.
#![allow(dead_code)] // each test file uses its own subset

use std::io::Write;
use std::process::{Command, Output, Stdio};

/// Runs `skylum` with `args`, feeding `stdin` (or nothing) to its standard input.
pub fn skylum_in(args: &[&str], stdin: Option<&str>) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_skylum"))
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("run skylum");
    {
        let mut si = child.stdin.take().expect("stdin is piped");
        if let Some(s) = stdin {
            si.write_all(s.as_bytes()).expect("write stdin");
        }
    }
    child.wait_with_output().expect("wait for skylum")
}

/// Runs `skylum` with `args` and an empty standard input.
pub fn skylum(args: &[&str]) -> Output {
    skylum_in(args, None)
}

/// Bytes as text.
pub fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

/// Asserts exit status 2, an error message containing every `needle`, and no panic.
pub fn assert_bad(out: &Output, needles: &[&str]) {
    let err = text(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "stderr: {err}");
    assert!(
        !err.contains("panicked") && !err.contains("RUST_BACKTRACE"),
        "{err}"
    );
    for n in needles {
        assert!(err.contains(n), "missing '{n}' in: {err}");
    }
}

/// As [`assert_bad`], and the message is one line.
pub fn assert_bad_one_line(out: &Output, needles: &[&str]) {
    assert_bad(out, needles);
    let err = text(&out.stderr);
    assert_eq!(err.lines().count(), 1, "{err}");
}
