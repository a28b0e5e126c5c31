//! Per-band spectral errors of model skies against one Kider et al. 2014 capture (issue 22).
//!
//! ```text
//! cargo run --release -p skylum --example kider_spectral -- [CAPTURE_DIR] [SPEC ...]
//! ```
//!
//! Defaults: the shared capture `/work/shared/data/kider2014/2013-05-27___12.00.00`, and the
//! models `physical:aod=0.0549` (the aerosol depth `skylum fit --model physical --bad 0` finds
//! for that capture with the absolute error) and `hosek:T=2.53,albedo=0.1` (the turbidity
//! Bruneton's clear-sky-models gives Preetham and Hosek-Wilkie, `Turbidity = 2.53` in its
//! `atmosphere/atmosphere.h`). The capture is read as `skylum fit` reads it: file azimuth
//! counter-clockwise, the offset fitted jointly with the CIE skies, sample 0 (which reads low)
//! flagged bad. The wavelengths are Bruneton's: `360 + 11.75 j` nm within 360..=720 nm, 31 of
//! them. For each model it prints, per band and over all bands, the three log-RMS errors of
//! [`skylum::spectral_error`] (absolute; relative with its free scale k; zenith-normalised) and
//! Bruneton's spectral RMSE in mW m^-2 sr^-1 nm^-1.

use skylum::capture::parse_capture;
use skylum::fit::Measure;
use skylum::measured::kider::KiderOptions;
use skylum::models::Model;
use skylum::spectral_error::{spectral_errors, SpectralTarget};
use std::path::Path;
use std::process::ExitCode;

const DEFAULT_CAPTURE: &str = "/work/shared/data/kider2014/2013-05-27___12.00.00";
const DEFAULT_MODELS: [&str; 2] = ["physical:aod=0.0549", "hosek:T=2.53,albedo=0.1"];

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("kider_spectral: {e}");
            ExitCode::from(2)
        }
    }
}

fn run() -> Result<(), String> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let dir = args.first().map(String::as_str).unwrap_or(DEFAULT_CAPTURE);
    let specs: Vec<&str> = if args.len() > 1 {
        args[1..].iter().map(String::as_str).collect()
    } else {
        DEFAULT_MODELS.to_vec()
    };
    let models = specs
        .iter()
        .map(|s| Model::parse(s).map_err(|e| format!("{s}: {e}")))
        .collect::<Result<Vec<_>, _>>()?;
    let path = Path::new(dir);
    let mut files = Vec::new();
    for e in std::fs::read_dir(path).map_err(|e| format!("{dir}: {e}"))? {
        let e = e.map_err(|e| format!("{dir}: {e}"))?;
        let name = e.file_name().to_string_lossy().into_owned();
        if name.ends_with(".asd.rad.txt") {
            let text = std::fs::read_to_string(e.path()).map_err(|e| format!("{name}: {e}"))?;
            files.push((name, text));
        }
    }
    let capture = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| dir.to_string());
    let opts = KiderOptions {
        bad_samples: vec![0],
        ..KiderOptions::default()
    };
    let sky = parse_capture(&capture, &files, &opts).map_err(|e| e.to_string())?;
    let sun = sky.sun.ok_or("the capture has no sun")?;
    let nms: Vec<f64> = (0..31).map(|j| 360.0 + 11.75 * j as f64).collect();
    let target = SpectralTarget::from_measured(&sky, &nms).map_err(|e| e.to_string())?;
    println!("capture: {capture}");
    for n in &sky.notes {
        println!("  {n}");
    }
    println!(
        "  sun zenith {:.4} deg, azimuth {:.4} deg; {} directions, {} left out (sample 0 flagged bad)",
        sun.zenith().to_degrees(),
        sun.azimuth().to_degrees(),
        target.directions.len(),
        target.excluded
    );
    println!("wavelengths: 360 + 11.75 j nm, j = 0..=30 (Bruneton 2017's within 360..=720 nm)");
    for m in &models {
        let s = m.sky(sun).map_err(|e| format!("{}: {e}", m.spec()))?;
        let err = |measure| spectral_errors(&target, &s, measure).map_err(|e| e.to_string());
        let (abs, rel, zen) = (
            err(Measure::Absolute)?,
            err(Measure::Relative)?,
            err(Measure::Zenith)?,
        );
        println!("\nmodel: {}", m.spec());
        println!("band_nm   absolute  relative  k         zenith    rmse_mW");
        for (k, nm) in nms.iter().enumerate() {
            println!(
                "{:<9} {:<9.4} {:<9.4} {:<9.4} {:<9.4} {:.2}",
                nm,
                abs.bands[k].error,
                rel.bands[k].error,
                rel.bands[k].scale,
                zen.bands[k].error,
                abs.bands[k].rmse_mw
            );
        }
        println!(
            "{:<9} {:<9.4} {:<9.4} {:<9.4} {:<9.4} {:.2}",
            "all", abs.error, rel.error, rel.scale, zen.error, abs.rmse_mw
        );
    }
    Ok(())
}
