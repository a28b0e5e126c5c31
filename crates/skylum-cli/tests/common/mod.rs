//! Helpers shared by the integration tests: run the `skylum` binary and check its refusals.
#![allow(dead_code)] // each test file uses its own subset

use std::io::Write;
use std::path::{Path, PathBuf};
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

/// The binary the hostile-input cases run: `$SKYLUM_HOSTILE_BIN` when set (to see a case fail
/// on an older build), else the one this package builds.
pub fn hostile_bin() -> String {
    std::env::var("SKYLUM_HOSTILE_BIN").unwrap_or_else(|_| env!("CARGO_BIN_EXE_skylum").into())
}

/// A scratch folder of the test (made empty, removed when dropped).
pub struct TempDir(pub PathBuf);

impl TempDir {
    /// `$TMPDIR/skylum-PREFIX-NAME-PID`, emptied.
    pub fn new(prefix: &str, name: &str) -> Self {
        let d = std::env::temp_dir().join(format!("skylum-{prefix}-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        TempDir(d)
    }

    /// The path of `name` inside, as text.
    pub fn path(&self, name: &str) -> String {
        self.0.join(name).to_str().unwrap().to_string()
    }

    /// Writes `content` to `name` inside; its path.
    pub fn file(&self, name: &str, content: &str) -> String {
        std::fs::write(self.0.join(name), content).unwrap();
        self.path(name)
    }

    /// The names inside, sorted.
    pub fn entries(&self) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(&self.0)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        std::fs::remove_dir_all(&self.0).ok();
    }
}

/// Writes a synthetic Kider et al. 2014 capture into `dir` (created; its name is the capture's,
/// e.g. `2013-05-27___12.00.00`): the scanner's 81 directions in its five rings, each a flat
/// spectrum over 350..=2500 nm scaled so that its luminance (683 lm/W x c x the sum of ybar over
/// the file's 1 nm samples, 106.856...) is that of `cie:type=12,Lz=4000` with the sun at zenith
/// `sun_zenith` deg, azimuth 142.97 deg; file azimuths counter-clockwise with an offset of
/// 10 deg; sample 0 (north, near the horizon) scaled by `sample0`.
pub fn write_kider_capture(dir: &Path, sun_zenith: f64, sample0: f64) {
    use skylum::angles::{SkyDirection, Sun};
    let cap = dir.file_name().unwrap().to_str().unwrap();
    std::fs::create_dir_all(dir).unwrap();
    let sun = Sun::from_degrees(sun_zenith, 142.97).unwrap();
    let sky = skylum::models::Model::parse("cie:type=12,Lz=4000")
        .unwrap()
        .sky(sun)
        .unwrap();
    let mut idx = 0;
    for (alt, n) in [
        (12.1151, 32usize),
        (33.749, 24),
        (53.3665, 16),
        (71.9187, 8),
        (90.0, 1),
    ] {
        for k in 0..n {
            let file_az = 360.0 * k as f64 / n as f64;
            let az = 10.0 - file_az; // counter-clockwise, offset 10
            let l = sky
                .sample(&SkyDirection::from_degrees(90.0 - alt, az).unwrap())
                .luminance
                .unwrap();
            let c = l / (683.0 * 106.856_426_277_88) * if idx == 0 { sample0 } else { 1.0 };
            let mut body = String::from("Wavelength\tx.asd.rad\r\n");
            for nm in 350..=2500 {
                body.push_str(&format!("{nm}\t {c:.12E} \r\n"));
            }
            std::fs::write(
                dir.join(format!("{cap}_-_{idx}____{file_az}___{alt}.asd.rad.txt")),
                body,
            )
            .unwrap();
            idx += 1;
        }
    }
}
