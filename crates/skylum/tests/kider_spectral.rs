//! Measured spectra read in full (issue 22): luminance pinned bit for bit to its values before
//! the spectra were exposed, and the shared Kider et al. 2014 captures (not in the repository;
//! the data test is skipped without them) read at any wavelength.

use skylum::capture::parse_capture;
use skylum::fit::Measure;
use skylum::measured::kider::{
    luminance_and_chromaticity, parse_spectrum, AzimuthOffset, KiderAzimuth, KiderOptions,
};
use skylum::models::Model;
use skylum::spectral_error::{spectral_errors, SpectralTarget};
use std::path::Path;

/// The luminance of a synthetic ramp `0.01 + 1e-5 (nm - 350)` W m^-2 sr^-1 nm^-1 over
/// 350..=2500 nm, as the reader computed it before this change (commit 39a782b's
/// `luminance_and_chromaticity`, whose code this change leaves as it was).
#[test]
fn luminance_of_a_synthetic_spectrum_is_pinned() {
    let mut f = String::from("Wavelength\tx.asd.rad\r\n");
    for nm in 350..=2500 {
        f.push_str(&format!(
            "{nm}\t {:.15E} \r\n",
            0.01 + 1e-5 * (nm as f64 - 350.0)
        ));
    }
    let s = parse_spectrum("f", &f).unwrap();
    let (y, c) = luminance_and_chromaticity("f", &s).unwrap();
    assert_eq!(y.to_bits(), 0x408b99de81537c03, "{y}");
    let [x, yc] = c.unwrap();
    assert_eq!((x, yc), (0.34552511862211915, 0.34225464058979793));
    // The spectrum is kept whole.
    assert_eq!(
        (s.start_nm, s.end_nm(), s.values.len()),
        (350.0, 2500.0, 2151)
    );
}

const CAPTURE: &str = "/work/shared/data/kider2014/2013-05-27___12.00.00";

fn read(dir: &Path, bad: Vec<usize>) -> (skylum::measured::MeasuredSky, Vec<(String, String)>) {
    let mut files = Vec::new();
    for e in std::fs::read_dir(dir).unwrap() {
        let e = e.unwrap();
        let name = e.file_name().to_string_lossy().into_owned();
        if name.ends_with(".asd.rad.txt") {
            files.push((name, std::fs::read_to_string(e.path()).unwrap()));
        }
    }
    let opts = KiderOptions {
        azimuth: KiderAzimuth {
            counter_clockwise: true,
            offset: AzimuthOffset::Fixed(0.0),
        },
        bad_samples: bad,
        ..KiderOptions::default()
    };
    let name = dir.file_name().unwrap().to_string_lossy().into_owned();
    (parse_capture(&name, &files, &opts).unwrap(), files)
}

#[test]
fn the_shared_capture_is_read_in_full() {
    let dir = Path::new(CAPTURE);
    if !dir.is_dir() {
        return; // skipped: the shared captures are not on this machine
    }
    let (sky, files) = read(dir, vec![0]);
    assert_eq!(sky.samples.len(), 81);
    // Luminance bit for bit as before (commit 39a782b), zenith about 3840 cd/m^2 (README).
    let pinned = [
        (0usize, 0x40a5ea961ff35bacu64),
        (10, 0x40af324a738729f9),
        (40, 0x40b3e636eb6d73c1),
        (80, 0x40ae037bac43872c),
    ];
    for (i, bits) in pinned {
        let s = &sky.samples[i];
        assert_eq!(s.luminance.to_bits(), bits, "{}: {}", s.origin, s.luminance);
    }
    assert!((sky.samples[80].luminance - 3841.74).abs() < 0.01);
    // Every direction keeps its 2151 values, 350..=2500 nm, as the file has them.
    for s in &sky.samples {
        let sp = s.spectrum.as_ref().unwrap();
        assert_eq!(
            (sp.start_nm, sp.step_nm, sp.values.len()),
            (350.0, 1.0, 2151)
        );
        let name = s.origin.rsplit('/').next().unwrap();
        let text = &files.iter().find(|f| f.0 == name).unwrap().1;
        let row = |nm: u32| -> f64 {
            let line = text
                .lines()
                .find(|l| l.split_whitespace().next() == Some(&nm.to_string()))
                .unwrap();
            line.split_whitespace().nth(1).unwrap().parse().unwrap()
        };
        let v = s.spectral_radiance(&[550.0, 550.5, 1600.0]).unwrap();
        assert_eq!(v[0], row(550));
        assert_eq!(v[1], 0.5 * row(550) + 0.5 * row(551));
        assert_eq!(v[2], row(1600));
    }
    // A spectral target on Bruneton's grid (360 + 11.75 j nm within 360..=720): sample 0 out.
    let nms: Vec<f64> = (0..31).map(|j| 360.0 + 11.75 * j as f64).collect();
    let t = SpectralTarget::from_measured(&sky, &nms).unwrap();
    assert_eq!((t.directions.len(), t.excluded), (80, 1));
    assert_eq!(
        t.zenith.as_ref().unwrap()[0],
        sky.samples[80].spectral_radiance(&[360.0]).unwrap()[0]
    );
    let model = Model::parse("preetham:T=2.5")
        .unwrap()
        .sky(sky.sun.unwrap())
        .unwrap();
    for m in [Measure::Absolute, Measure::Relative, Measure::Zenith] {
        let e = spectral_errors(&t, &model, m).unwrap();
        assert!(
            e.error.is_finite() && e.error > 0.0 && e.rmse_mw > 0.0,
            "{e:?}"
        );
        assert_eq!((e.bands.len(), e.non_positive), (31, 0));
    }
}
