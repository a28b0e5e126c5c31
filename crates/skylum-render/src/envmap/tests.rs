//! The environment maps' tests.
use super::*;
use skylum::models::Model;

pub(super) fn sky(spec: &str, sz: f64, sa: f64) -> Sky {
    Model::parse(spec)
        .unwrap()
        .sky(Sun::from_degrees(sz, sa).unwrap())
        .unwrap()
}

pub(super) fn opts(layout: Layout, w: usize, h: usize) -> EnvMapOptions {
    EnvMapOptions {
        layout,
        width: w,
        height: h,
        ground: Ground::Black,
        white: White::D65,
        units: Units::Radiance,
        encoding: Encoding::LinearSrgb,
        include_sky: true,
    }
}

pub(super) fn tmp(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("skylum-envmap-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

/// The direct evaluation at a pixel: Sky::sample, XYZ, the encoding, the units.
fn direct(sky: &Sky, grid: &PixelGrid, i: usize, j: usize, o: &EnvMapOptions) -> [f64; 3] {
    let d = grid.direction(i, j).unwrap();
    let s = sky.sample(&d);
    let lum = s.luminance.unwrap_or(s.relative);
    let [x, y] = s.chromaticity.unwrap_or(o.white.chromaticity());
    Encoder::new(o.units, o.encoding).encode(xyy_to_xyz(x, y, lum))
}

#[test]
fn exr_read_back_holds_the_direct_evaluation() {
    // An EXR written by skylum, read back through the image crate, holds the values
    // of a direct evaluation at sampled pixels.
    let sky = sky("preetham:T=2.5", 40.0, 135.0);
    let o = opts(Layout::Equirect, 256, 128);
    let map = render(&sky, "preetham:T=2.5", None, &o).unwrap();
    let p = tmp("sky.exr");
    write_exr(&map, &p, Compression::None, |_, _| {}).unwrap();
    let back = image::open(&p).unwrap().to_rgb32f();
    assert_eq!(back.dimensions(), (256, 128));
    let grid = o.layout.grid(256, 128).unwrap();
    for (i, j) in [(0, 0), (17, 3), (128, 32), (200, 50), (255, 63)] {
        let want = direct(&sky, &grid, i, j, &o);
        let got = back.get_pixel(i as u32, j as u32).0;
        for k in 0..3 {
            let rel = (got[k] as f64 - want[k]).abs() / want[k].abs().max(1e-30);
            assert!(
                rel < 1e-6,
                "pixel ({i}, {j}) channel {k}: {} vs {}",
                got[k],
                want[k]
            );
        }
    }
    // Below the horizon: black.
    assert_eq!(back.get_pixel(10, 100).0, [0.0; 3]);
    // The metadata is in the file.
    let bytes = std::fs::read(&p).unwrap();
    let text = String::from_utf8_lossy(&bytes);
    assert!(text.contains("skylum.model") && text.contains("preetham:T=2.5"));
    assert!(text.contains("skylum.units") && text.contains("683 lm/W"));
    assert!(text.contains("skylum.layout") && text.contains("north"));
}

#[test]
fn hdr_read_back_is_within_rgbe_precision() {
    let sky = sky("cie:type=12,Lz=5000", 30.0, 90.0);
    let mut o = opts(Layout::Equirect, 128, 64);
    o.units = Units::Luminance;
    let map = render(&sky, "cie:type=12,Lz=5000", None, &o).unwrap();
    let p = tmp("sky.hdr");
    write_hdr(&map, &p, |_, _| {}).unwrap();
    let back = image::open(&p).unwrap().to_rgb32f();
    assert_eq!(back.dimensions(), (128, 64));
    let grid = o.layout.grid(128, 64).unwrap();
    for (i, j) in [(5, 2), (64, 16), (100, 30)] {
        let want = direct(&sky, &grid, i, j, &o);
        let got = back.get_pixel(i as u32, j as u32).0;
        let m = want.iter().cloned().fold(0.0, f64::max);
        for k in 0..3 {
            // RGBE keeps 8 bits of mantissa relative to the largest channel.
            assert!(
                (got[k] as f64 - want[k]).abs() < m / 128.0,
                "{got:?} {want:?}"
            );
        }
    }
    let head = String::from_utf8_lossy(&std::fs::read(&p).unwrap()[..2048]).into_owned();
    assert!(head.starts_with("#?RADIANCE\n"));
    assert!(head.contains("SKYLUM_MODEL=cie:type=12,Lz=5000"));
    assert!(head.contains("SKYLUM_WHITE=D65"));
}

#[test]
fn sun_energy_is_radiance_times_solid_angle() {
    // The disc's energy in the map, sum (pixel - sky) x pixel solid angle, matches its
    // radiance times its solid angle; at a fine and at a coarse resolution, at a high sun.
    for (w, h, sz) in [(2048, 1024, 40.0), (64, 32, 40.0), (512, 256, 0.1)] {
        let s = Sun::from_degrees(sz, 135.0).unwrap();
        let sky = Model::parse("preetham:T=3").unwrap().sky(s).unwrap();
        let disc = SunDisc::preetham(s, 3.0).unwrap();
        let mut o = opts(Layout::Equirect, w, h);
        o.encoding = Encoding::Grey;
        o.units = Units::Luminance;
        let plain = render(&sky, "preetham:T=3", None, &o).unwrap();
        let lit = render(&sky, "preetham:T=3", Some(&disc), &o).unwrap();
        let grid = o.layout.grid(w, h).unwrap();
        let mut energy = 0.0;
        for j in 0..h {
            for i in 0..w {
                let d = lit.at(i, j)[1] as f64 - plain.at(i, j)[1] as f64;
                if d != 0.0 {
                    energy += d * pixel_solid_angle(&grid, i, j);
                }
            }
        }
        let want = disc.luminance() * disc.solid_angle();
        // The sky behind the disc is replaced: below 1e-4 of the disc's energy here; f32
        // pixels add ~1e-7.
        assert!(
            (energy / want - 1.0).abs() < 2e-4,
            "{w}x{h}: {energy} vs {want}"
        );
    }
}

#[test]
fn a_setting_sun_is_cut_by_the_horizon() {
    // Sun centre 0.1 deg above the horizon, radius 0.2667 deg: part of the disc is below.
    let s = Sun::from_degrees(89.9, 200.0).unwrap();
    let sky = Model::parse("preetham:T=3").unwrap().sky(s).unwrap();
    let disc = SunDisc::preetham(s, 3.0).unwrap();
    let f = visible_fraction(&disc);
    // Circular segment: h = 0.1 + 0.2667 of the 0.5334 deg diameter is above.
    let (r, d) = (0.2667f64, 0.1f64);
    let seg = (r * r * (d / r).acos() - d * (r * r - d * d).sqrt()) / (PI * r * r);
    assert!((f - (1.0 - seg)).abs() < 2e-3, "{f} vs {}", 1.0 - seg);
    let mut o = opts(Layout::Equirect, 4096, 2048);
    o.encoding = Encoding::Grey;
    o.units = Units::Luminance;
    let plain = render(&sky, "preetham:T=3", None, &o).unwrap();
    let lit = render(&sky, "preetham:T=3", Some(&disc), &o).unwrap();
    let grid = o.layout.grid(4096, 2048).unwrap();
    let mut energy = 0.0;
    for j in 0..2048 {
        for i in 0..4096 {
            let d = lit.at(i, j)[1] as f64 - plain.at(i, j)[1] as f64;
            if d != 0.0 {
                assert!(j < 1024, "sun below the horizon at row {j}");
                energy += d * pixel_solid_angle(&grid, i, j);
            }
        }
    }
    // This dim setting sun (air mass ~36) is only a few times brighter than the sky it
    // covers, so the sky it replaces counts: add it back.
    let behind: f64 = sun_coverage(&grid, &disc)
        .iter()
        .map(|&(i, j, c)| c * plain.at(i, j)[1] as f64 * pixel_solid_angle(&grid, i, j))
        .sum();
    let want = disc.luminance() * disc.solid_angle() * f;
    let got = energy + behind;
    assert!(
        (got / want - 1.0).abs() < 2e-3,
        "{got} vs {want} (sky behind {behind})"
    );
}

#[test]
fn equirect_solid_angles_cover_the_sphere() {
    let g = Layout::Equirect.grid(64, 32).unwrap();
    let total: f64 = (0..32)
        .flat_map(|j| (0..64).map(move |i| (i, j)))
        .map(|(i, j)| pixel_solid_angle(&g, i, j))
        .sum();
    assert!((total - 2.0 * TAU).abs() < 1e-12, "{total}");
    let f = Layout::Fisheye.grid(256, 256).unwrap();
    let hemi: f64 = (0..256)
        .flat_map(|j| (0..256).map(move |i| (i, j)))
        .map(|(i, j)| pixel_solid_angle(&f, i, j))
        .sum();
    // Pixels cut by the horizon circle are counted whole or not at all.
    assert!((hemi / TAU - 1.0).abs() < 0.02, "{hemi}");
}

#[test]
fn layout_convention_north_centre_east_right() {
    let g = Layout::Equirect.grid(360, 180).unwrap();
    let (z, a) = g.angles(180, 45).unwrap();
    assert!((z.to_degrees() - 45.5).abs() < 1e-9);
    assert!(a.to_degrees().abs() < 1.0 || (a.to_degrees() - 360.0).abs() < 1.0);
    let (_, east) = g.angles(270, 45).unwrap();
    assert!(
        (east.to_degrees() - 90.5).abs() < 1e-9,
        "{}",
        east.to_degrees()
    );
}

#[test]
fn ground_is_lambertian_not_a_mirror() {
    let s = Sun::from_degrees(30.0, 0.0).unwrap();
    let sky = Model::parse("preetham:T=3").unwrap().sky(s).unwrap();
    let mut o = opts(Layout::Equirect, 64, 32);
    o.ground = Ground::Constant(0.2);
    o.encoding = Encoding::Grey;
    o.units = Units::Luminance;
    let map = render(&sky, "preetham:T=3", None, &o).unwrap();
    let e = horizontal_illuminance_xyz(&sky, None, White::D65.chromaticity())[1];
    let want = 0.2 * e / PI;
    // Every ground pixel holds the same value, the Lambertian one.
    for j in 16..32 {
        for i in 0..64 {
            assert!((map.at(i, j)[1] as f64 / want - 1.0).abs() < 1e-6);
        }
    }
    assert!(Ground::parse("constant:1.5").is_err());
    assert!(Ground::parse("mirror").is_err());
    assert_eq!(
        Ground::parse("constant:0.3").unwrap(),
        Ground::Constant(0.3)
    );
}

#[test]
fn fisheye_and_bad_options() {
    let sky = sky("preetham:T=2", 50.0, 200.0);
    let o = opts(Layout::Fisheye, 64, 64);
    let map = render(&sky, "preetham:T=2", None, &o).unwrap();
    assert_eq!(map.at(0, 0), [0.0; 3], "outside the circle");
    let grid = o.layout.grid(64, 64).unwrap();
    let want = direct(&sky, &grid, 32, 32, &o);
    let got = map.at(32, 32);
    assert!((got[1] as f64 / want[1] - 1.0).abs() < 1e-6);
    assert!(opts(Layout::Fisheye, 64, 32).check().is_err());
    assert!(opts(Layout::Equirect, 0, 32).check().is_err());
    assert!(opts(Layout::Equirect, 32769, 32).check().is_err());
    let rel = Model::parse("cie:type=5")
        .unwrap()
        .sky(Sun::from_degrees(30.0, 0.0).unwrap())
        .unwrap();
    let disc = SunDisc::preetham(Sun::from_degrees(30.0, 0.0).unwrap(), 3.0).unwrap();
    assert!(render(&rel, "cie:type=5", Some(&disc), &o).is_err());
}

#[test]
fn sun_alone() {
    let s = Sun::from_degrees(30.0, 0.0).unwrap();
    let sky = Model::parse("preetham:T=3").unwrap().sky(s).unwrap();
    let disc = SunDisc::preetham(s, 3.0).unwrap();
    let mut o = opts(Layout::Equirect, 128, 64);
    o.include_sky = false;
    o.ground = Ground::Constant(0.5);
    assert!(render(&sky, "preetham:T=3", None, &o).is_err());
    let map = render(&sky, "preetham:T=3", Some(&disc), &o).unwrap();
    // Zenith black, sun bright, ground lit by the sun alone.
    assert_eq!(map.at(10, 0), [0.0; 3]);
    let g = map.at(5, 50)[1] as f64;
    let want = 0.5 * horizontal_illuminance_xyz_sun(Some(&disc))[1] / PI / LUMINOUS_EFFICACY;
    // Linear sRGB G of a near-neutral colour is close to Y.
    assert!((g / want - 1.0).abs() < 0.1, "{g} vs {want}");
}

#[test]
fn exr_bytes_repeat_and_attributes_are_in_name_order() {
    let sky = sky("preetham:T=2.5", 40.0, 135.0);
    let o = opts(Layout::Equirect, 64, 32);
    let map = render(&sky, "preetham:T=2.5", None, &o).unwrap();
    let (a, b) = (tmp("rep-a.exr"), tmp("rep-b.exr"));
    write_exr(&map, &a, Compression::Zip, |_, _| {}).unwrap();
    write_exr(&map, &b, Compression::Zip, |_, _| {}).unwrap();
    let bytes = std::fs::read(&a).unwrap();
    assert_eq!(bytes, std::fs::read(&b).unwrap());
    let mut names = Vec::new();
    let mut k = 8;
    while bytes[k] != 0 {
        let end = k + bytes[k..].iter().position(|&c| c == 0).unwrap();
        names.push(String::from_utf8_lossy(&bytes[k..end]).into_owned());
        let t = end + 1 + bytes[end + 1..].iter().position(|&c| c == 0).unwrap();
        k = t + 5 + i32::from_le_bytes(bytes[t + 1..t + 5].try_into().unwrap()) as usize;
    }
    let mut sorted = names.clone();
    sorted.sort();
    assert_eq!(names, sorted);
    assert_eq!(names.len(), 8 + 1 + map.metadata.len(), "{names:?}");
}

/// A synthetic source that records the bands it is asked for.
struct Counting {
    w: usize,
    h: usize,
    calls: std::sync::Mutex<Vec<Range<usize>>>,
}

impl PixelRows for Counting {
    fn width(&self) -> usize {
        self.w
    }
    fn height(&self) -> usize {
        self.h
    }
    fn metadata(&self) -> &[(String, String)] {
        &[]
    }
    fn chromaticities(&self) -> Option<([[f64; 2]; 3], [f64; 2])> {
        None
    }
    fn rows(&self, rows: Range<usize>, out: &mut [[f32; 3]]) -> Result<DiagnosticLog, EnvMapError> {
        for (k, p) in out.iter_mut().enumerate() {
            let (i, j) = (k % self.w, rows.start + k / self.w);
            *p = [i as f32, j as f32, (i * j) as f32 * 0.5];
        }
        self.calls.lock().unwrap().push(rows);
        Ok(DiagnosticLog::new())
    }
}

#[test]
fn writers_stream_in_bounded_strips() {
    // A 32768 x 32768 map allocated 12.9 GB and aborted. The writers now
    // ask for at most 32 rows at a time and hold about STRIP_PIXELS pixels: here a 2048 x
    // 2048 source (4 Mpixel, 4 strips) is written in bands and reads back exactly.
    for c in [Compression::None, Compression::Zip, Compression::Piz] {
        let src = Counting {
            w: 2048,
            h: 2048,
            calls: Default::default(),
        };
        let p = tmp(&format!("stream-{}.exr", c.name()));
        write_exr(&src, &p, c, |_, _| {}).unwrap();
        let calls = src.calls.into_inner().unwrap();
        assert!(calls.iter().all(|r| r.len() <= 32), "{c:?}");
        assert_eq!(calls.iter().map(|r| r.len()).sum::<usize>(), 2048);
        let back = image::open(&p).unwrap().to_rgb32f();
        for (i, j) in [(0, 0), (2047, 0), (5, 1000), (2047, 2047), (1024, 1537)] {
            let want = [i as f32, j as f32, (i * j) as f32 * 0.5];
            assert_eq!(
                back.get_pixel(i as u32, j as u32).0,
                want,
                "{c:?} ({i}, {j})"
            );
        }
    }
    let src = Counting {
        w: 300,
        h: 7000,
        calls: Default::default(),
    };
    let p = tmp("stream.hdr");
    write_hdr(&src, &p, |_, _| {}).unwrap();
    assert!(src.calls.lock().unwrap().iter().all(|r| r.len() <= 32));
    assert_eq!(
        image::open(&p).unwrap().to_rgb32f().dimensions(),
        (300, 7000)
    );
}

#[test]
fn a_non_finite_pixel_is_refused_and_nothing_written() {
    let s = sky("preetham:T=2.5", 40.0, 135.0);
    let o = opts(Layout::Equirect, 64, 32);
    let mut map = render(&s, "preetham:T=2.5", None, &o).unwrap();
    map.pixels[3 * 64 + 7][1] = f32::NAN;
    for (p, r) in [
        (
            tmp("nan.exr"),
            write_exr(&map, &tmp("nan.exr"), Compression::Rle, |_, _| {}),
        ),
        (tmp("nan.hdr"), write_hdr(&map, &tmp("nan.hdr"), |_, _| {})),
    ] {
        match r {
            Err(EnvMapError::NonFinite { i: 7, j: 3, .. }) => {}
            other => panic!("{other:?}"),
        }
        assert!(!p.exists());
    }
    // A sky whose values overflow: refused at render.
    let huge = sky("preetham:T=1e308", 40.0, 0.0);
    let mut o = opts(Layout::Equirect, 64, 32);
    assert!(matches!(
        render(&huge, "preetham:T=1e308", None, &o),
        Err(EnvMapError::Invalid(_))
    ));
    o.units = Units::Relative;
    assert!(matches!(
        render(&huge, "preetham:T=1e308", None, &o),
        Err(EnvMapError::NonFinite { .. })
    ));
}

#[test]
fn a_failed_write_is_a_write_error() {
    // A write that fails late is EnvMapError::Write (the CLI's status 1
    // through From<RenderError>), not a refusal of the input.
    let s = sky("preetham:T=2.5", 40.0, 135.0);
    let map = render(&s, "p", None, &opts(Layout::Equirect, 16, 8)).unwrap();
    let p = tmp("no-such-folder").join("x.exr");
    assert!(matches!(
        write_exr(&map, &p, Compression::Rle, |_, _| {}),
        Err(EnvMapError::Write(_))
    ));
    assert!(matches!(
        write_hdr(&map, &p.with_extension("hdr"), |_, _| {}),
        Err(EnvMapError::Write(_))
    ));
}

#[test]
fn units_follow_the_sky_scale() {
    let rel = sky("cie:type=12", 40.0, 0.0);
    let mut o = opts(Layout::Equirect, 64, 32);
    o.encoding = Encoding::Grey;
    for u in [Units::Radiance, Units::Luminance] {
        o.units = u;
        assert!(matches!(
            render(&rel, "cie:type=12", None, &o),
            Err(EnvMapError::Invalid(m)) if m.contains("relative luminance only")
        ));
    }
    // Sun on the horizon, Lz by Kittler & Darula's eq. 12: NaN, no absolute scale.
    let kd = sky("cie:type=12,Dv=20000,zenith=kd", 90.0, 0.0);
    assert!(matches!(kd.absolute_scale(), AbsoluteScale::Invalid { .. }));
    o.units = Units::Radiance;
    assert!(render(&kd, "kd", None, &o).is_err());
    o.units = Units::Relative;
    let m = render(&kd, "kd", None, &o).unwrap();
    assert!(m
        .metadata
        .iter()
        .any(|(k, v)| k == "units" && v.contains("relative")));
    // An absolute sky in relative units is its luminance map over Lz, the sun included.
    let s = Sun::from_degrees(30.0, 90.0).unwrap();
    let abs = Model::parse("preetham:T=3").unwrap().sky(s).unwrap();
    let disc = SunDisc::preetham(s, 3.0).unwrap();
    let lz = abs.zenith().luminance.unwrap();
    let mut o = opts(Layout::Equirect, 256, 128);
    o.ground = Ground::Constant(0.3);
    o.units = Units::Luminance;
    let lum = render(&abs, "p", Some(&disc), &o).unwrap();
    o.units = Units::Relative;
    let r = render(&abs, "p", Some(&disc), &o).unwrap();
    for (a, b) in lum.pixels.iter().zip(&r.pixels) {
        for k in 0..3 {
            let want = a[k] as f64 / lz;
            assert!(
                (b[k] as f64 - want).abs() <= 1e-6 * want.abs().max(1e-30),
                "{a:?} {b:?}"
            );
        }
    }
}

#[test]
fn a_d65_sky_is_neutral() {
    // One D65 for the sky's white and the encoding's.
    let sky = sky("cie:type=12,Lz=5000", 40.0, 0.0);
    let mut o = opts(Layout::Equirect, 64, 32);
    o.units = Units::Luminance;
    let map = render(&sky, "cie", None, &o).unwrap();
    for p in &map.pixels[..64 * 16] {
        assert!(
            (p[0] / p[1] - 1.0).abs() < 1e-6 && (p[2] / p[1] - 1.0).abs() < 1e-6,
            "{p:?}"
        );
    }
}

#[test]
fn rgbe_encoding() {
    assert_eq!(rgbe([0.0; 3]), [0; 4]);
    // 1.0 = 0.5 x 2^1: mantissa 128, exponent 129.
    assert_eq!(rgbe([1.0, 0.5, 0.25]), [128, 64, 32, 129]);
    assert_eq!(rgbe([-1.0, 0.0, 0.0]), [0; 4]);
}
