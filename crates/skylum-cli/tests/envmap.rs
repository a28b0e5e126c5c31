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

fn run_ok(args: &[&str]) -> std::process::Output {
    let out = skylum(args);
    assert!(out.status.success(), "{}", text(&out.stderr));
    out
}

/// The header of an EXR: every attribute's name, in file order.
fn exr_attribute_names(bytes: &[u8]) -> Vec<String> {
    let mut names = Vec::new();
    let mut k = 8;
    while bytes[k] != 0 {
        let end = k + bytes[k..].iter().position(|&b| b == 0).unwrap();
        names.push(String::from_utf8_lossy(&bytes[k..end]).into_owned());
        let t = end + 1 + bytes[end + 1..].iter().position(|&b| b == 0).unwrap();
        let size = i32::from_le_bytes(bytes[t + 1..t + 5].try_into().unwrap()) as usize;
        k = t + 5 + size;
    }
    names
}

#[test]
fn same_command_same_bytes() {
    // Issue 10 item 14: the EXR attribute order varied from run to run; now the header is in
    // name order and every byte repeats. The same for HDR, and for each compression.
    for (name, extra) in [
        ("r.exr", vec![]),
        ("r-zip.exr", vec!["--compression", "zip"]),
        ("r-piz.exr", vec!["--compression", "piz"]),
        ("r.hdr", vec![]),
    ] {
        let p = tmp(name);
        let mut runs = Vec::new();
        for _ in 0..2 {
            let mut a = vec![
                "envmap",
                "--model",
                "preetham:T=2.5",
                "--sun-zenith",
                "50",
                "--sun-azimuth",
                "135",
                "--sun",
                "--size",
                "256x128",
                "-o",
                p.to_str().unwrap(),
            ];
            a.extend_from_slice(&extra);
            run_ok(&a);
            runs.push(std::fs::read(&p).unwrap());
        }
        assert!(runs[0] == runs[1], "{name}: two runs wrote different bytes");
        if name.ends_with(".exr") {
            let names = exr_attribute_names(&runs[0]);
            let mut sorted = names.clone();
            sorted.sort();
            assert_eq!(names, sorted, "attributes in name order");
            assert!(names.contains(&"skylum.model".to_string()), "{names:?}");
        }
    }
}

#[test]
fn non_finite_pixels_are_refused() {
    // Issue 10 item 11: preetham:T=1e308 wrote 49,152 NaN/inf pixels of 98,304 with status 0.
    // Now refused, status 2, nothing written: in absolute units its zenith luminance (inf) is
    // no scale, and in relative units the pixels themselves are not numbers.
    let p = tmp("nan.exr");
    let o = p.to_str().unwrap();
    let base = [
        "envmap",
        "--model",
        "preetham:T=1e308",
        "--sun-zenith",
        "40",
    ];
    let mut a = base.to_vec();
    a.extend_from_slice(&["--size", "256x128", "-o", o]);
    assert_bad(&skylum(&a), &["absolute scale", "zenith luminance is NaN"]);
    a.extend_from_slice(&["--units", "relative"]);
    assert_bad(&skylum(&a), &["not a finite number", "nothing was written"]);
    assert!(!p.exists());
    let h = tmp("nan.hdr");
    let mut a = base.to_vec();
    a.extend_from_slice(&["--units", "relative", "-o", h.to_str().unwrap()]);
    assert_bad(&skylum(&a), &["not a finite number"]);
    assert!(!h.exists());
    // No temporary file is left behind either.
    let left: Vec<_> = std::fs::read_dir(p.parent().unwrap())
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().contains("nan."))
        .collect();
    assert!(left.is_empty(), "{left:?}");
}

/// The value at the zenith of an equirect EXR (grey encoding): the mean of the top row, a ring
/// round the zenith (the first-order gradient across it cancels).
fn zenith_value(path: &std::path::Path) -> f32 {
    let img = image::open(path).unwrap().to_rgb32f();
    let w = img.width();
    (0..w).map(|i| img.get_pixel(i, 0).0[1]).sum::<f32>() / w as f32
}

#[test]
fn no_absolute_scale_is_never_labelled_absolute() {
    // Issue 10 item 11: cie:type=12,Dv=20000,zenith=kd at sun zenith 90 has Lz = NaN; the map
    // held the pixels of Lz = 1 labelled W m^-2 sr^-1. Now refused in absolute units, and
    // written in relative units on request.
    let p = tmp("kd.exr");
    let o = p.to_str().unwrap();
    let base = [
        "envmap",
        "--model",
        "cie:type=12,Dv=20000,zenith=kd",
        "--sun-zenith",
        "90",
        "--size",
        "64x32",
        "--encoding",
        "grey",
        "-o",
        o,
    ];
    assert_bad(&skylum(&base), &["absolute scale", "--units relative"]);
    let mut a = base.to_vec();
    a.extend_from_slice(&["--units", "luminance"]);
    assert_bad(&skylum(&a), &["absolute scale"]);
    assert!(!p.exists());
    let mut a = base.to_vec();
    a.extend_from_slice(&["--units", "relative"]);
    run_ok(&a);
    let bytes = std::fs::read(&p).unwrap();
    let t = String::from_utf8_lossy(&bytes);
    assert!(t.contains("relative to the zenith luminance"), "units");
    assert!(!t.contains("W m^-2 sr^-1"), "no absolute label");
    // The top row is 2.8 deg from the zenith: within 2 % of 1.
    let z = zenith_value(&p);
    assert!((z - 1.0).abs() < 0.02, "{z}");
}

#[test]
fn relative_sky_units_and_header_agree() {
    // Issue 10 item 18: cie:type=12 (relative only) with --units radiance stored zenith = 1/683
    // under "relative to the zenith luminance". Now a relative sky is written in relative units
    // (zenith 1) by default, and radiance or luminance units for it are refused.
    let p = tmp("rel.exr");
    let o = p.to_str().unwrap();
    let base = [
        "envmap",
        "--model",
        "cie:type=12",
        "--sun-zenith",
        "40",
        "--size",
        "512x256",
        "--encoding",
        "grey",
        "-o",
        o,
    ];
    run_ok(&base);
    let z = zenith_value(&p);
    assert!((z - 1.0).abs() < 2e-3, "zenith {z}, expected 1 (relative)");
    let t = String::from_utf8_lossy(&std::fs::read(&p).unwrap()).into_owned();
    assert!(t.contains("Y = 1 at the zenith"));
    for u in ["radiance", "luminance"] {
        let mut a = base.to_vec();
        a.extend_from_slice(&["--units", u]);
        assert_bad(
            &skylum(&a),
            &["relative luminance only", "--units relative"],
        );
    }
    // An absolute sky in relative units: zenith 1 as well, whatever its Lz.
    let mut a = base.to_vec();
    a[2] = "cie:type=12,Lz=8000";
    a.extend_from_slice(&["--units", "relative"]);
    run_ok(&a);
    let z = zenith_value(&p);
    assert!((z - 1.0).abs() < 2e-3, "zenith {z}");
    let t = String::from_utf8_lossy(&std::fs::read(&p).unwrap()).into_owned();
    assert!(
        t.contains("luminance / 8.000000e3 cd/m^2"),
        "the scale is stated"
    );
}

#[test]
fn a_d65_sky_is_encoded_neutral() {
    // Issue 10 item 18: the sky's D65 (0.31272, 0.32903) and the encoding's (0.3127, 0.3290)
    // differed, so a D65 sky came out R, G, B = 1.00004, 1.00001, 0.99973 (x Y). Now one D65:
    // every pixel of a luminance-only sky has R = G = B to 1e-6.
    let p = tmp("d65.exr");
    run_ok(&[
        "envmap",
        "--model",
        "cie:type=12,Lz=5000",
        "--sun-zenith",
        "40",
        "--size",
        "128x64",
        "--white",
        "D65",
        "--units",
        "luminance",
        "-o",
        p.to_str().unwrap(),
    ]);
    let img = image::open(&p).unwrap().to_rgb32f();
    for (x, y, px) in img.enumerate_pixels().filter(|(_, y, _)| *y < 32) {
        let [r, g, b] = px.0;
        assert!(
            (r / g - 1.0).abs() < 1e-6 && (b / g - 1.0).abs() < 1e-6,
            "({x}, {y}): {:?}",
            px.0
        );
    }
}

#[test]
fn compression_choices_read_back() {
    // Issue 10 item 18: --compression none|rle|zips|zip|piz|pxr24. The lossless ones read back
    // exactly as the uncompressed file, pxr24 within its 24-bit rounding.
    let run = |c: &str| -> (image::Rgb32FImage, u64) {
        let p = tmp(&format!("c-{c}.exr"));
        run_ok(&[
            "envmap",
            "--model",
            "preetham:T=3",
            "--sun-zenith",
            "45",
            "--sun",
            "--size",
            "256x128",
            "--compression",
            c,
            "-o",
            p.to_str().unwrap(),
        ]);
        let size = std::fs::metadata(&p).unwrap().len();
        (image::open(&p).unwrap().to_rgb32f(), size)
    };
    let (plain, plain_size) = run("none");
    for c in ["rle", "zips", "zip", "piz"] {
        let (img, size) = run(c);
        assert!(
            img == plain,
            "{c}: pixels differ from the uncompressed file"
        );
        assert!(size < plain_size, "{c}: {size} vs {plain_size} bytes");
    }
    let (img, _) = run("pxr24");
    for (a, b) in img.pixels().zip(plain.pixels()) {
        for k in 0..3 {
            let (x, y) = (a.0[k], b.0[k]);
            assert!((x - y).abs() <= y.abs() * 3.1e-5, "{x} vs {y}");
        }
    }
    let o = tmp("bad.exr");
    let o = o.to_str().unwrap();
    let base = ["envmap", "--model", "preetham:T=3", "--sun-zenith", "40"];
    let mut a = base.to_vec();
    a.extend_from_slice(&["--compression", "lzw", "-o", o]);
    assert_bad(
        &skylum(&a),
        &["--compression lzw", "none, rle, zips, zip, piz, pxr24"],
    );
    let h = tmp("bad.hdr");
    let mut a = base.to_vec();
    a.extend_from_slice(&["--compression", "zip", "-o", h.to_str().unwrap()]);
    assert_bad(&skylum(&a), &["--compression zip", ".exr"]);
}

#[test]
fn output_problems_are_found_before_work() {
    // Issue 10 items 7 and 10: an output in a missing folder was found only when writing, after
    // the render, with status 1; now it is status 2 before any work, like every bad input.
    let missing = tmp("no-such-folder").join("sky.exr");
    let base = ["envmap", "--model", "preetham:T=3", "--sun-zenith", "40"];
    let mut a = base.to_vec();
    a.extend_from_slice(&["-o", missing.to_str().unwrap()]);
    assert_bad(&skylum(&a), &["-o", "does not exist"]);
    let dir = tmp("a-folder.exr");
    std::fs::create_dir_all(&dir).unwrap();
    let mut a = base.to_vec();
    a.extend_from_slice(&["-o", dir.to_str().unwrap()]);
    assert_bad(&skylum(&a), &["is a folder"]);
}

#[test]
fn memory_is_bounded_and_checked_before_work() {
    // Issue 10 item 9: --size 32768x32768 was accepted, allocated 12.9 GB and aborted. The map is
    // now written in strips: its need (about 86 MB on 2 threads) is far below the default limit, and a limit
    // below it is honoured before any work, with status 2 and the estimate.
    let p = tmp("huge.exr");
    let out = skylum(&[
        "envmap",
        "--model",
        "preetham:T=3",
        "--sun-zenith",
        "40",
        "--size",
        "32768x32768",
        "--memory-limit",
        "20M",
        "-o",
        p.to_str().unwrap(),
    ]);
    assert_bad(
        &out,
        &["--size 32768x32768", "needs about 86 MB", "--memory-limit"],
    );
    assert!(!p.exists());
}

/// The physical sky's own sun: drawn alone (`--no-sky`) in luminance units, the map's
/// horizontal illuminance, `sum Y Omega cos Z` over the pixels (exact equirectangular pixel solid
/// angles), is `skylum sunlight`'s direct normal illuminance times `cos theta_s`; a Preetham
/// turbidity for it is refused.
#[test]
fn physical_sun_disc_carries_the_models_direct_beam() {
    let exr = tmp("physical-sun.exr");
    let (w, h) = (1024u32, 512u32);
    let out = skylum(&[
        "envmap",
        "--model",
        "physical:aod=0.1",
        "--sun-zenith",
        "40",
        "--sun",
        "--no-sky",
        "--units",
        "luminance",
        "--size",
        "1024x512",
        "-o",
        exr.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let img = image::open(&exr).unwrap().to_rgb32f();
    let mut e = 0.0f64;
    for (_, y, p) in img.enumerate_pixels() {
        let (z0, z1) = (
            y as f64 * std::f64::consts::PI / h as f64,
            (y as f64 + 1.0) * std::f64::consts::PI / h as f64,
        );
        let omega = std::f64::consts::TAU / w as f64 * (z0.cos() - z1.cos());
        let lum = 0.2126 * p.0[0] as f64 + 0.7152 * p.0[1] as f64 + 0.0722 * p.0[2] as f64;
        e += lum * omega * (0.5 * (z0 + z1)).cos();
    }
    let sl = skylum(&[
        "sunlight",
        "--model",
        "physical:aod=0.1",
        "--sun-zenith",
        "40",
    ]);
    let text = String::from_utf8_lossy(&sl.stdout);
    let line = text.lines().find(|l| l.contains("direct_normal")).unwrap();
    let lx: f64 = line
        .split_whitespace()
        .rev()
        .nth(1)
        .unwrap()
        .parse()
        .unwrap();
    let want = lx * 40f64.to_radians().cos();
    assert!(
        (e / want - 1.0).abs() < 0.01,
        "map {e} lx, sunlight {want} lx"
    );

    let out = skylum(&[
        "envmap",
        "--model",
        "physical:aod=0.1",
        "--sun-zenith",
        "40",
        "--sun",
        "--sun-turbidity",
        "3",
        "-o",
        tmp("physical-sun-t.exr").to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--sun-turbidity"));
}

/// Issue 23: what renderers take. Bad combinations end with status 2 and one message, before any
/// work (nothing written).
#[test]
fn renderer_options_refused_before_work() {
    let out = tmp("refused.exr");
    let hdr = tmp("refused.hdr");
    let o = out.to_str().unwrap();
    let h = hdr.to_str().unwrap();
    let base = ["envmap", "--model", "preetham:T=3", "--sun-zenith", "40"];
    for (extra, output, want) in [
        (
            &["--layout", "equal-area", "--size", "512x256"][..],
            o,
            "square",
        ),
        (&["--spectral", "380..780:10"][..], h, "RGB only"),
        (&["--spectral", "200..780:10"][..], o, "200"),
        (
            &["--spectral", "550", "--units", "luminance"][..],
            o,
            "radiance",
        ),
        (&["--sun", "light", "--no-sky"][..], o, "nothing"),
        (&["--sun", "moon"][..], o, "disc"),
        (&["--layout", "octahedral"][..], o, "equal-area"),
    ] {
        let mut args: Vec<&str> = base.to_vec();
        args.extend_from_slice(extra);
        args.extend_from_slice(&["-o", output]);
        let r = skylum(&args);
        assert_eq!(r.status.code(), Some(2), "{extra:?}: {}", text(&r.stderr));
        assert!(
            text(&r.stderr).contains(want),
            "{extra:?}: {}",
            text(&r.stderr)
        );
        assert!(!out.exists() && !hdr.exists(), "{extra:?} wrote a file");
    }
    // A model without spectra.
    let r = skylum(&[
        "envmap",
        "--model",
        "cie:type=12,Dv=20000",
        "--sun-zenith",
        "40",
        "--spectral",
        "550",
        "-o",
        o,
    ]);
    assert_eq!(r.status.code(), Some(2));
    assert!(
        text(&r.stderr).contains("no spectra"),
        "{}",
        text(&r.stderr)
    );
}

#[test]
fn sun_light_writes_the_map_without_the_sun_and_its_sidecar() {
    let bare = tmp("bare.exr");
    let disc = tmp("disc.exr");
    let common = [
        "envmap",
        "--model",
        "preetham:T=3",
        "--sun-zenith",
        "45",
        "--sun-azimuth",
        "90",
        "--size",
        "256x128",
    ];
    let run = |extra: &[&str], path: &std::path::Path| {
        let mut a: Vec<&str> = common.to_vec();
        a.extend_from_slice(extra);
        a.extend_from_slice(&["-o", path.to_str().unwrap()]);
        let r = skylum(&a);
        assert!(r.status.success(), "{}", text(&r.stderr));
    };
    run(&["--sun", "light"], &bare);
    run(&["--sun"], &disc);
    let sidecar: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(bare.with_extension("sun.json")).unwrap())
            .unwrap();
    assert_eq!(sidecar["map"], "bare.exr");
    assert_eq!(sidecar["mitsuba"]["dict"]["type"], "directional");
    assert!(sidecar["mitsuba"]["xml"]
        .as_str()
        .unwrap()
        .contains("irradiance"));
    assert!(sidecar["pbrt"]["distant"]
        .as_str()
        .unwrap()
        .contains("distant"));
    // East in skylum's frame is -x in Mitsuba's.
    let m = &sidecar["direction_to_sun"]["mitsuba"];
    assert!(m[0].as_f64().unwrap() < -0.7 && m[2].as_f64().unwrap().abs() < 1e-12);
    // The maps differ by the disc: the brightest pixel of the bare map is sky.
    let a = image::open(&bare).unwrap().to_rgb32f();
    let b = image::open(&disc).unwrap().to_rgb32f();
    let max = |img: &image::Rgb32FImage| img.pixels().map(|p| p.0[1]).fold(0f32, f32::max);
    assert!(max(&b) > 1e3 * max(&a), "{} vs {}", max(&b), max(&a));
    assert!(!disc.with_extension("sun.json").exists());
}

#[test]
fn equal_area_and_spectral_maps_read_back() {
    let path = tmp("ea.exr");
    let r = skylum(&[
        "envmap",
        "--model",
        "preetham:T=3",
        "--sun-zenith",
        "30",
        "--layout",
        "equal-area",
        "--size",
        "64x64",
        "--spectral",
        "400..700:50",
        "--sun",
        "-o",
        path.to_str().unwrap(),
    ]);
    assert!(r.status.success(), "{}", text(&r.stderr));
    let img = image::open(&path).unwrap().to_rgb32f();
    assert_eq!(img.dimensions(), (64, 64));
    // The zenith at the centre is lit, the corners (the nadir) are black.
    assert!(img.get_pixel(32, 32).0[1] > 0.0);
    assert_eq!(img.get_pixel(0, 0).0, [0.0; 3]);
    let bytes = std::fs::read(&path).unwrap();
    let has = |s: &str| bytes.windows(s.len()).any(|w| w == s.as_bytes());
    assert!(has("S0.400,000000nm") && has("S0.700,000000nm") && has("spectralLayoutVersion"));
    assert!(has("skylum.renderers"));
}
