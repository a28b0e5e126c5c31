use super::*;
use crate::capture::parse_capture;
use crate::measured::kider::{AzimuthOffset, KiderAzimuth, KiderOptions};
use crate::models::Model;

fn sky(spec: &str, zenith_deg: f64, azimuth_deg: f64) -> Sky {
    Model::parse(spec)
        .unwrap()
        .sky(Sun::from_degrees(zenith_deg, azimuth_deg).unwrap())
        .unwrap()
}

#[test]
fn log_rms_is_the_fit_error() {
    // The luminance error of `fit::score`, recomputed through `log_rms` from the same target
    // and `Sky::sample`: the two definitions are one.
    use crate::fit::{score, Target};
    let a = sky("cie:type=7,Lz=6000", 35.0, 120.0);
    let b = sky("preetham:T=4", 35.0, 120.0);
    let t = Target::from_sky("a", &a, 16);
    for measure in [Measure::Absolute, Measure::Relative, Measure::Zenith] {
        let pairs: Vec<(f64, f64)> = t
            .directions
            .iter()
            .zip(&t.luminance)
            .zip(&t.weights)
            .map(|((d, l), w)| {
                let s = b.sample(d);
                let m = match measure {
                    Measure::Zenith => s.relative * t.zenith.unwrap(),
                    _ => s.luminance.unwrap(),
                };
                ((l / m).ln(), *w)
            })
            .collect();
        let (e, k) = log_rms(&pairs, measure == Measure::Relative);
        let s = score(&t, &b, measure);
        assert!(
            (e - s.error).abs() < 1e-9 * s.error,
            "{measure:?}: {e} vs {s:?}"
        );
        assert!(
            (k - s.scale).abs() < 1e-9 * s.scale,
            "{measure:?}: {k} vs {s:?}"
        );
        assert!(e > 0.05, "{e}");
    }
    assert_eq!(
        log_rms(&[(f64::NAN, 1.0), (0.0, 1.0)], true).0,
        f64::INFINITY
    );
    assert_eq!(log_rms(&[], false).0, f64::INFINITY);
}

#[test]
fn a_target_twice_the_model_in_closed_form() {
    // The target is the model's own spectra times 2: r = ln 2 everywhere, so the absolute
    // error is ln 2 in every band and over all; with the free scale it is 0 at k = 2; each sky
    // divided by its own zenith gives 0; Bruneton's RMSE is the RMS of the model's radiance
    // (|2 M - M| = M), unweighted.
    let m = sky("preetham:T=3", 50.0, 200.0);
    let nms = [380.0, 455.5, 560.0, 700.0];
    let mut t = SpectralTarget::from_sky("m", &m, &nms, 12).unwrap();
    let model = t.spectra.clone();
    for v in t.spectra.iter_mut().flatten() {
        *v *= 2.0;
    }
    for v in t.zenith.iter_mut().flatten() {
        *v *= 2.0;
    }
    let abs = spectral_errors(&t, &m, Measure::Absolute).unwrap();
    let l2 = 2f64.ln();
    assert!((abs.error - l2).abs() < 1e-12, "{abs:?}");
    assert!(abs
        .bands
        .iter()
        .all(|b| (b.error - l2).abs() < 1e-12 && b.scale == 1.0));
    let rel = spectral_errors(&t, &m, Measure::Relative).unwrap();
    assert!(
        rel.error < 1e-12 && (rel.scale - 2.0).abs() < 1e-12,
        "{rel:?}"
    );
    assert!(rel
        .bands
        .iter()
        .all(|b| b.error < 1e-12 && (b.scale - 2.0).abs() < 1e-12));
    let zen = spectral_errors(&t, &m, Measure::Zenith).unwrap();
    assert!(zen.error < 1e-12, "{zen:?}");
    let n = model.len() as f64;
    for (k, b) in abs.bands.iter().enumerate() {
        let rms = (model.iter().map(|v| v[k] * v[k]).sum::<f64>() / n).sqrt();
        assert!(
            (b.rmse_mw - 1e3 * rms).abs() < 1e-9 * b.rmse_mw,
            "{b:?} {rms}"
        );
        assert_eq!(b.nm, nms[k]);
    }
    let all = (model.iter().flatten().map(|v| v * v).sum::<f64>() / (n * 4.0)).sqrt();
    assert!((abs.rmse_mw - 1e3 * all).abs() < 1e-9 * abs.rmse_mw);
    assert_eq!(
        (abs.directions, abs.excluded, abs.non_positive),
        (576, 0, 0)
    );
    // The same sky against itself: nothing.
    let same = SpectralTarget::from_sky("m", &m, &nms, 12).unwrap();
    for measure in [Measure::Absolute, Measure::Relative, Measure::Zenith] {
        let e = spectral_errors(&same, &m, measure).unwrap();
        assert!(e.error < 1e-12 && e.rmse_mw == 0.0, "{e:?}");
    }
}

#[test]
fn refusals_name_the_model_and_its_range() {
    let p = sky("preetham:T=3", 30.0, 0.0);
    let cie = sky("cie:type=12,Lz=5000", 30.0, 0.0);
    let t = SpectralTarget::from_sky("p", &p, &[450.0, 550.0], 6).unwrap();
    let e = spectral_errors(&t, &cie, Measure::Relative)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("'cie' has luminance only") && e.contains("preetham"),
        "{e}"
    );
    let e = SpectralTarget::from_sky("p", &p, &[500.0, 900.0], 6)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("900 nm") && e.contains("300..=830 nm") && e.contains("'preetham'"),
        "{e}"
    );
    for (bad, needle) in [
        (&[][..], "at least one wavelength"),
        (&[500.0, 450.0][..], "450 nm comes after 500 nm"),
        (&[500.0, 500.0][..], "each once"),
        (&[f64::NAN][..], "finite positive"),
    ] {
        let e = SpectralTarget::from_sky("p", &p, bad, 6)
            .unwrap_err()
            .to_string();
        assert!(e.contains(needle), "{bad:?}: {e}");
    }
    // Another sun.
    let q = sky("preetham:T=3", 31.0, 0.0);
    let e = spectral_errors(&t, &q, Measure::Absolute)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("sun of model preetham") && e.contains("zenith 30 deg"),
        "{e}"
    );
    // Too many values.
    let e = SpectralTarget::from_sky("p", &p, &[450.0; 2], 3000)
        .unwrap_err()
        .to_string();
    assert!(e.contains("at most 20000000 values"), "{e}");
    // The zenith measure without a zenith spectrum.
    let mut nz = t.clone();
    nz.zenith = None;
    let e = spectral_errors(&nz, &p, Measure::Zenith)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("no usable sample within 1 deg of the zenith"),
        "{e}"
    );
}

#[cfg(feature = "hosek")]
#[test]
fn hosek_is_refused_outside_its_data() {
    let h = sky("hosek:T=3,albedo=0.1", 30.0, 0.0);
    let t = SpectralTarget::from_sky("h", &h, &[400.0, 720.0], 6).unwrap();
    assert!(spectral_errors(&t, &h, Measure::Absolute).unwrap().error < 1e-12);
    let e = SpectralTarget::from_sky("h", &h, &[400.0, 730.0], 6)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("730 nm") && e.contains("320..=720 nm") && e.contains("'hosek'"),
        "{e}"
    );
    let p = sky("preetham:T=3", 30.0, 0.0);
    let tp = SpectralTarget::from_sky("p", &p, &[400.0, 730.0], 6).unwrap();
    let e = spectral_errors(&tp, &h, Measure::Absolute)
        .unwrap_err()
        .to_string();
    assert!(e.contains("730 nm") && e.contains("'hosek'"), "{e}");
}

/// A capture in the Kider layout (rings of 32, 24, 16, 8 and the zenith) whose every file holds
/// `factor` times `sky`'s spectrum at each integer wavelength of 350..=800 nm, the file azimuth
/// counter-clockwise with offset 0 (`azimuth = -file azimuth`).
fn capture_of(sky: &Sky, factor: f64) -> Vec<(String, String)> {
    let cap = "2013-05-27___12.00.00";
    let nms: Vec<f64> = (350..=800).map(f64::from).collect();
    let mut files = Vec::new();
    let mut idx = 0;
    for (alt, n) in [
        (12.1151, 32usize),
        (33.749, 24),
        (53.3665, 16),
        (71.9187, 8),
        (90.0, 1),
    ] {
        for j in 0..n {
            let file_az = 360.0 * j as f64 / n as f64;
            let d = SkyDirection::from_degrees(90.0 - alt, (360.0 - file_az) % 360.0).unwrap();
            let v = sky.spectral_radiance(&d, &nms).unwrap();
            let mut text = format!("Wavelength\t{cap}_-_{idx}.asd.rad\r\n");
            for (nm, v) in nms.iter().zip(v) {
                text.push_str(&format!("{nm}\t {:.15E} \r\n", factor * v));
            }
            files.push((
                format!("{cap}_-_{idx}____{file_az}___{alt}.asd.rad.txt"),
                text,
            ));
            idx += 1;
        }
    }
    files
}

fn read_back(files: &[(String, String)], bad: Vec<usize>) -> MeasuredSky {
    // Written to disk and read back as a front end reads a capture.
    let dir = std::env::temp_dir().join(format!(
        "skylum-spectral-{}-{}",
        std::process::id(),
        bad.len()
    ));
    let cap = dir.join("2013-05-27___12.00.00");
    std::fs::create_dir_all(&cap).unwrap();
    for (name, text) in files {
        std::fs::write(cap.join(name), text).unwrap();
    }
    let mut read = Vec::new();
    for e in std::fs::read_dir(&cap).unwrap() {
        let e = e.unwrap();
        read.push((
            e.file_name().to_string_lossy().into_owned(),
            std::fs::read_to_string(e.path()).unwrap(),
        ));
    }
    let _ = std::fs::remove_dir_all(&dir);
    let opts = KiderOptions {
        azimuth: KiderAzimuth {
            counter_clockwise: true,
            offset: AzimuthOffset::Fixed(0.0),
        },
        bad_samples: bad,
        sun: Some((40.0, 150.0)),
        ..KiderOptions::default()
    };
    parse_capture("2013-05-27___12.00.00", &read, &opts).unwrap()
}

#[test]
fn a_synthetic_capture_is_read_in_full() {
    let m = sky("preetham:T=3", 40.0, 150.0);
    let cap = read_back(&capture_of(&m, 1.5), vec![0]);
    assert_eq!(cap.samples.len(), 81);
    // Every spectrum is kept whole: 451 values, 350..=800 nm.
    for s in &cap.samples {
        let sp = s.spectrum.as_ref().unwrap();
        assert_eq!(
            (sp.start_nm, sp.step_nm, sp.values.len()),
            (350.0, 1.0, 451)
        );
        // Between two measured wavelengths: linear.
        let (lo, hi) = (sp.at_nm(455.0).unwrap(), sp.at_nm(456.0).unwrap());
        let mid = s.spectral_radiance(&[455.25]).unwrap()[0];
        assert!(
            (mid - (0.75 * lo + 0.25 * hi)).abs() <= 1e-15 * mid,
            "{mid} {lo} {hi}"
        );
    }
    let e = cap.samples[3]
        .spectral_radiance(&[500.0, 801.0])
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("801 nm") && e.contains("350..=800 nm") && e.contains("_-_3____"),
        "{e}"
    );
    // At integer wavelengths the target is 1.5 times the model (to the 16 digits written).
    let nms = [380.0, 450.0, 550.0, 650.0, 750.0];
    let t = SpectralTarget::from_measured(&cap, &nms).unwrap();
    assert_eq!((t.directions.len(), t.excluded), (80, 1));
    assert!(t.zenith.is_some());
    let w: f64 = t.weights.iter().sum();
    assert!((w - std::f64::consts::TAU).abs() < 1e-9, "{w}");
    let abs = spectral_errors(&t, &m, Measure::Absolute).unwrap();
    assert!((abs.error - 1.5f64.ln()).abs() < 1e-12, "{abs:?}");
    let rel = spectral_errors(&t, &m, Measure::Relative).unwrap();
    assert!(
        rel.error < 1e-12 && (rel.scale - 1.5).abs() < 1e-12,
        "{rel:?}"
    );
    assert!(spectral_errors(&t, &m, Measure::Zenith).unwrap().error < 1e-12);
    // Bruneton's RMSE: 0.5 times the RMS of the model over the 80 usable directions.
    let model: Vec<Vec<f64>> = t
        .directions
        .iter()
        .map(|d| m.spectral_radiance(d, &nms).unwrap())
        .collect();
    let rms = (model.iter().flatten().map(|v| v * v).sum::<f64>() / 400.0).sqrt();
    assert!(
        (abs.rmse_mw - 500.0 * rms).abs() < 1e-9 * abs.rmse_mw,
        "{abs:?} {rms}"
    );
    // Outside the measured range: refused, naming a sample and the range.
    let e = SpectralTarget::from_measured(&cap, &[500.0, 900.0])
        .unwrap_err()
        .to_string();
    assert!(e.contains("900 nm") && e.contains("350..=800 nm"), "{e}");
    // A luminance-only scan has no spectra.
    let mut lum = cap.clone();
    for s in &mut lum.samples {
        s.spectrum = None;
    }
    let e = SpectralTarget::from_measured(&lum, &[500.0])
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("luminance only") && e.contains("2013-05-27___12.00.00/"),
        "{e}"
    );
}

/// Expected errors of a model against `preetham:T=2.5` at sun zenith 40 deg, azimuth 10 deg, in
/// the directions (zenith, azimuth) (0, 0), (30, 90), (60, 180), (75, 270), (45, 45) deg with
/// weights 0.3, 0.5, 0.7, 0.2, 0.4, at 400, 500, 600, 700 nm: per band and over all bands, each
/// `(absolute, relative, zenith)` log-RMS error, the relative scales, and Bruneton's RMSE (mW).
/// Source: an independent numpy computation (`errors.py`, outside the repository) from the
/// spectral radiance that `skylum eval --spectral 400,500,600,700 --precision full` printed for
/// the three models in those directions.
struct Expected {
    spec: &'static str,
    absolute: [f64; 5],
    relative: [f64; 5],
    zenith: [f64; 5],
    scales: [f64; 5],
    rmse_mw: [f64; 5],
}

fn check_against_numpy(x: &Expected) {
    let dirs: Vec<SkyDirection> = [
        (0.0, 0.0),
        (30.0, 90.0),
        (60.0, 180.0),
        (75.0, 270.0),
        (45.0, 45.0),
    ]
    .iter()
    .map(|&(z, a)| SkyDirection::from_degrees(z, a).unwrap())
    .collect();
    let weights = [0.3, 0.5, 0.7, 0.2, 0.4];
    let nms = [400.0, 500.0, 600.0, 700.0];
    let target = sky("preetham:T=2.5", 40.0, 10.0);
    let model = sky(x.spec, 40.0, 10.0);
    let t = SpectralTarget::from_sky_at("preetham:T=2.5", &target, &nms, &dirs, &weights).unwrap();
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs();
    for (measure, want) in [
        (Measure::Absolute, x.absolute),
        (Measure::Relative, x.relative),
        (Measure::Zenith, x.zenith),
    ] {
        let e = spectral_errors(&t, &model, measure).unwrap();
        for (b, w) in e.bands.iter().zip(&want) {
            assert!(
                close(b.error, *w),
                "{} {measure:?} {} nm: {} vs {w}",
                x.spec,
                b.nm,
                b.error
            );
        }
        assert!(
            close(e.error, want[4]),
            "{} {measure:?}: {} vs {}",
            x.spec,
            e.error,
            want[4]
        );
        for (b, r) in e.bands.iter().zip(&x.rmse_mw) {
            assert!(
                close(b.rmse_mw, *r),
                "{} {} nm: {} vs {r}",
                x.spec,
                b.nm,
                b.rmse_mw
            );
        }
        assert!(close(e.rmse_mw, x.rmse_mw[4]), "{}: {}", x.spec, e.rmse_mw);
        if measure == Measure::Relative {
            for (b, k) in e.bands.iter().zip(&x.scales) {
                assert!(
                    close(b.scale, *k),
                    "{} {} nm: k {} vs {k}",
                    x.spec,
                    b.nm,
                    b.scale
                );
            }
            assert!(close(e.scale, x.scales[4]));
        }
    }
}

#[test]
fn two_preetham_skies_against_numpy() {
    check_against_numpy(&Expected {
        spec: "preetham:T=6",
        absolute: [
            0.4213631304016377,
            0.5820367051109018,
            0.7701630436705691,
            0.7586369311818747,
            0.6490367325789792,
        ],
        relative: [
            0.3386186458456788,
            0.25513520999988154,
            0.19192688263640445,
            0.11238401157272328,
            0.31493175061442247,
        ],
        zenith: [
            0.5514870193064025,
            0.42334743780759737,
            0.31897868581291766,
            0.18792749042166873,
            0.3938353492326585,
        ],
        scales: [
            0.778203342852624,
            0.5926582156832786,
            0.4743236455699217,
            0.4722406818530813,
            0.5669358148901815,
        ],
        rmse_mw: [
            124.80443428057487,
            137.63861526944513,
            99.54885051770536,
            66.64593481551293,
            110.53527660459206,
        ],
    });
}

#[cfg(feature = "hosek")]
#[test]
fn hosek_against_preetham_and_numpy() {
    check_against_numpy(&Expected {
        spec: "hosek:T=4,albedo=0.1",
        absolute: [
            0.532086393072816,
            0.4383973319520439,
            0.3640641699081867,
            0.414974688995982,
            0.44160357297981595,
        ],
        relative: [
            0.20325467192729849,
            0.18858713930290422,
            0.1576160820884679,
            0.2708637789007231,
            0.22067323042521714,
        ],
        zenith: [
            0.29883357468084343,
            0.3256445097428649,
            0.2816628326601855,
            0.4412586311338658,
            0.34255984255838234,
        ],
        scales: [
            1.6351510092149064,
            1.4855148798868159,
            1.3884341686092743,
            1.3694144159648396,
            1.4659655526490005,
        ],
        rmse_mw: [
            93.40315550720527,
            55.46896031686204,
            22.854282168760562,
            17.20832098673413,
            56.168050397820885,
        ],
    });
}
