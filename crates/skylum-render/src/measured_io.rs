//! Measured sky scans from disk: a CSV file, a Kider et al. 2014 capture directory, or a
//! directory of capture directories.
//!
//! The `skylum` crate parses text ([`skylum::measured::csv::parse`],
//! [`skylum::capture::parse_capture`]); this module opens the file, or walks the
//! directory and reads every `.asd.rad.txt` file in it. The command line and the Python package
//! both read scans through it. Errors are one message naming the file (and line).

use skylum::angles::Sun;
use skylum::measured::csv::CsvOptions;
use skylum::measured::kider::{KiderAzimuth, KiderOptions};
use skylum::measured::MeasuredSky;
use skylum::sun::SunAlgorithm;
use std::path::{Path, PathBuf};

/// How to read a scan.
#[derive(Debug, Clone, Default)]
pub struct LoadOptions {
    /// Kider data: the file azimuth's direction and offset.
    pub kider_azimuth: KiderAzimuth,
    /// Kider data: sample indices (from the file names) to flag bad.
    pub bad: Vec<usize>,
    /// Kider data: keep the samples known to be wrong in every capture
    /// ([`skylum::measured::kider::KNOWN_BAD_SAMPLES`]); by default (`false`) they are flagged
    /// bad, and a note of the scan says so. CSV files have no known defects.
    pub keep_known_defects: bool,
    /// A sun that replaces the scan's own (or the one from its place and time).
    pub sun: Option<Sun>,
    /// The algorithm for a sun from place and time.
    pub algorithm: SunAlgorithm,
}

/// The suffix of a Kider et al. 2014 spectral radiance file.
pub const KIDER_SUFFIX: &str = ".asd.rad.txt";

/// Whether `path` is a directory holding Kider files.
pub fn is_capture(path: &Path) -> bool {
    path.is_dir()
        && std::fs::read_dir(path)
            .map(|r| {
                r.flatten()
                    .any(|e| e.file_name().to_string_lossy().ends_with(KIDER_SUFFIX))
            })
            .unwrap_or(false)
}

/// Reads one scan from `path`: a Kider capture directory or a CSV file.
pub fn load(path: &Path, opts: &LoadOptions) -> Result<MeasuredSky, String> {
    let shown = path.display().to_string();
    let sun = opts
        .sun
        .map(|s| (s.zenith().to_degrees(), s.azimuth().to_degrees()));
    if path.is_dir() {
        let kopts = KiderOptions {
            azimuth: opts.kider_azimuth,
            bad_samples: opts.bad.clone(),
            known_defects: !opts.keep_known_defects,
            sun,
            algorithm: opts.algorithm,
            ..KiderOptions::default()
        };
        let mut files = Vec::new();
        let entries = std::fs::read_dir(path)
            .map_err(|e| format!("{shown}: cannot read the directory: {e}"))?;
        for entry in entries {
            let entry = entry.map_err(|e| format!("{shown}: {e}"))?;
            let name = entry.file_name().to_string_lossy().into_owned();
            if !name.ends_with(KIDER_SUFFIX) {
                continue;
            }
            let text = std::fs::read_to_string(entry.path())
                .map_err(|e| format!("{}: cannot read: {e}", entry.path().display()))?;
            files.push((name, text));
        }
        let capture = path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_else(|| shown.clone());
        return skylum::capture::parse_capture(&capture, &files, &kopts).map_err(|e| e.to_string());
    }
    if !opts.bad.is_empty() {
        return Err(
            "bad sample indices apply to Kider capture directories; in a CSV, flag samples \
             with a bad column"
                .into(),
        );
    }
    let text = std::fs::read_to_string(path).map_err(|e| format!("{shown}: cannot open: {e}"))?;
    let copts = CsvOptions {
        sun,
        algorithm: opts.algorithm,
        ..CsvOptions::default()
    };
    skylum::measured::csv::parse(&shown, &text, &copts).map_err(|e| e.to_string())
}

/// Every scan under `path`: the scan itself (a CSV file or a capture directory), or each
/// capture directory inside a directory that is not one itself, in name order.
pub fn load_all(path: &Path, opts: &LoadOptions) -> Result<Vec<MeasuredSky>, String> {
    if !path.is_dir() || is_capture(path) {
        return Ok(vec![load(path, opts)?]);
    }
    let mut subs: Vec<PathBuf> = std::fs::read_dir(path)
        .map_err(|e| format!("{}: {e}", path.display()))?
        .flatten()
        .map(|e| e.path())
        .filter(|q| is_capture(q))
        .collect();
    subs.sort();
    if subs.is_empty() {
        return Err(format!(
            "{}: no capture (no {KIDER_SUFFIX} files) in the folder or its subfolders",
            path.display()
        ));
    }
    subs.iter().map(|q| load(q, opts)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let d =
            std::env::temp_dir().join(format!("skylum-measured-io-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    #[test]
    fn a_csv_is_read_and_a_folder_without_captures_refused() {
        let d = scratch("csv");
        let f = d.join("scan.csv");
        std::fs::write(
            &f,
            "# sun_zenith: 40\nzenith_deg,azimuth_deg,luminance\n0,0,5000\n45,90,4000\n60,200,3000\n",
        )
        .unwrap();
        let s = load(&f, &LoadOptions::default()).unwrap();
        assert_eq!(s.samples.len(), 3);
        assert!((s.sun.unwrap().zenith().to_degrees() - 40.0).abs() < 1e-12);
        let all = load_all(&f, &LoadOptions::default()).unwrap();
        assert_eq!(all.len(), 1);
        let only_csv = scratch("only-csv");
        std::fs::write(only_csv.join("a.csv"), "x").unwrap();
        let e2 = load_all(&only_csv, &LoadOptions::default()).unwrap_err();
        assert!(e2.contains("no capture"), "{e2}");
        let bad = LoadOptions {
            bad: vec![0],
            ..LoadOptions::default()
        };
        assert!(load(&f, &bad).unwrap_err().contains("Kider"));
        let missing = load(&d.join("nope.csv"), &LoadOptions::default()).unwrap_err();
        assert!(missing.contains("nope.csv: cannot open"), "{missing}");
        let _ = std::fs::remove_dir_all(&d);
        let _ = std::fs::remove_dir_all(&only_csv);
    }
}
