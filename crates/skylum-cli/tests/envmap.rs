//! `skylum envmap`: files a renderer can read, and exit status 2 with one message for bad input.

mod common;
use common::*;

fn tmp(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("skylum-envmap-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

#[test]
fn writes_exr_and_hdr_that_read_back() {
    let exr = tmp("sky.exr");
    let out = skylum(&[
        "envmap",
        "--model",
        "preetham:T=3",
        "--sun-zenith",
        "45",
        "--sun-azimuth",
        "90",
        "--sun",
        "--size",
        "256x128",
        "-o",
        exr.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let img = image::open(&exr).unwrap().to_rgb32f();
    assert_eq!(img.dimensions(), (256, 128));
    // The sun (azimuth 90 = east, at 3/4 of the width; zenith 45 deg = row 32) is the brightest
    // pixel, and the lower half is black.
    let (mut best, mut at) = (0f32, (0, 0));
    for (x, y, p) in img.enumerate_pixels() {
        if p.0[1] > best {
            best = p.0[1];
            at = (x, y);
        }
    }
    assert!(
        (at.0 as i64 - 192).abs() <= 1 && (at.1 as i64 - 32).abs() <= 1,
        "{at:?}"
    );
    assert_eq!(img.get_pixel(100, 100).0, [0.0; 3]);

    let hdr = tmp("cie.hdr");
    let out = skylum(&[
        "envmap",
        "--model",
        "cie:type=12,Dv=20000",
        "--sun-zenith",
        "30",
        "--layout",
        "fisheye",
        "--size",
        "64x64",
        "--white",
        "5500",
        "--units",
        "luminance",
        "-o",
        hdr.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let img = image::open(&hdr).unwrap().to_rgb32f();
    assert_eq!(img.dimensions(), (64, 64));
    // A 5500 K white is warm: red above blue at the zenith.
    let z = img.get_pixel(32, 32).0;
    assert!(z[0] > z[2], "{z:?}");
    let head = std::fs::read(&hdr).unwrap();
    let head = String::from_utf8_lossy(&head[..1500]);
    assert!(head.contains("SKYLUM_MODEL=cie:type=12,Dv=20000"), "{head}");
    assert!(head.contains("SKYLUM_UNITS=cd/m^2"), "{head}");
}

#[test]
fn bad_input_is_status_2_with_a_message() {
    let o = tmp("x.exr");
    let o = o.to_str().unwrap();
    let base = ["envmap", "--model", "preetham:T=3", "--sun-zenith", "40"];
    let with = |extra: &[&str]| {
        let mut a: Vec<&str> = base.to_vec();
        a.extend_from_slice(extra);
        skylum(&a)
    };
    assert_bad(
        &with(&["--size", "0x10", "-o", o]),
        &["--size 0x10", "32768"],
    );
    assert_bad(
        &with(&["--size", "40000x100", "-o", o]),
        &["--size", "32768"],
    );
    assert_bad(&with(&["--size", "big", "-o", o]), &["--size big", "WxH"]);
    assert_bad(
        &with(&["--layout", "cube", "-o", o]),
        &["--layout cube", "equirect, fisheye"],
    );
    assert_bad(&with(&["-o", "sky.png"]), &["sky.png", ".exr", ".hdr"]);
    assert_bad(
        &with(&["--layout", "fisheye", "--size", "64x32", "-o", o]),
        &["square"],
    );
    assert_bad(
        &with(&["--ground", "mirror", "-o", o]),
        &["--ground", "constant:ALBEDO"],
    );
    assert_bad(&with(&["--white", "2000", "-o", o]), &["--white", "CCT"]);
    let below = skylum(&[
        "envmap",
        "--model",
        "preetham:T=3",
        "--sun-zenith",
        "95",
        "-o",
        o,
    ]);
    assert_bad(&below, &["sun zenith", "0..=90"]);
    let cie = skylum(&[
        "envmap",
        "--model",
        "cie:type=12,Lz=5000",
        "--sun-zenith",
        "40",
        "--sun",
        "-o",
        o,
    ]);
    assert_bad(&cie, &["--sun-turbidity"]);
    let rel = skylum(&[
        "envmap",
        "--model",
        "cie:type=12",
        "--sun-zenith",
        "40",
        "--sun",
        "--sun-turbidity",
        "3",
        "-o",
        o,
    ]);
    assert_bad(&rel, &["absolute luminance"]);
    assert!(
        !std::path::Path::new(o).exists(),
        "nothing written for bad input"
    );
}
