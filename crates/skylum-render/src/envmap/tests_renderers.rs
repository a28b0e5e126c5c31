//! The tests of what renderers take: pbrt-v4's equal-area layout, the sun as a light, spectral
//! channels.
use super::tests::{opts, sky, tmp};
use super::*;
use skylum::colour::cmf;

/// CIE Y of a linear sRGB pixel: the middle row of the inverse of [`XYZ_TO_SRGB`].
fn y_of(p: [f32; 3]) -> f64 {
    let m = skylum::colour::mat3_inverse(&XYZ_TO_SRGB).unwrap();
    (0..3).map(|k| m[1][k] * p[k] as f64).sum()
}

/// `sum Y Omega` over the whole map and `sum Y Omega cos Z` over the upper hemisphere.
fn integrals(map: &EnvMap, layout: Layout) -> (f64, f64) {
    let (w, h) = (map.width, map.height);
    let grid = layout.grid(w, h);
    let (mut all, mut horizontal) = (0.0, 0.0);
    for j in 0..h {
        for i in 0..w {
            let (sr, d) = match &grid {
                Some(g) => {
                    let (z, a) = g.angles(i, j).unwrap();
                    (pixel_solid_angle(g, i, j), unit(z, a))
                }
                None => (
                    equal_area_pixel_solid_angle(w),
                    equal_area_pixel_direction(w, i, j),
                ),
            };
            let y = y_of(map.at(i, j));
            all += y * sr;
            if d[2] > 0.0 {
                horizontal += y * sr * d[2];
            }
        }
    }
    (all, horizontal)
}

#[test]
fn equal_area_pixel_centres_go_to_the_sphere_and_back() {
    for n in [255usize, 256] {
        let mut worst = 0f64;
        for j in 0..n {
            for i in 0..n {
                let (u, v) = ((i as f64 + 0.5) / n as f64, (j as f64 + 0.5) / n as f64);
                let d = equal_area_to_direction(u, v);
                let norm = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
                assert!((norm - 1.0).abs() < 1e-14, "({i}, {j}): |d| = {norm}");
                let [u2, v2] = equal_area_from_direction(d);
                worst = worst.max((u2 - u).abs()).max((v2 - v).abs());
            }
        }
        assert!(worst < 1e-12, "n {n}: worst {worst:e}");
    }
}

/// The Jacobian of the mapping, `|d/du x d/dv|` by central differences, is `4 pi` wherever the
/// stencil does not straddle one of the mapping's folds (the axes, the horizon's diamond, the
/// edges), so every pixel holds `4 pi / N^2`.
#[test]
fn equal_area_pixels_have_equal_solid_angles() {
    let n = 64;
    let h = 1e-4;
    let mut worst = 0f64;
    let mut checked = 0;
    for j in 0..n {
        for i in 0..n {
            for (a, b) in [
                (0.25, 0.25),
                (0.75, 0.25),
                (0.25, 0.75),
                (0.75, 0.75),
                (0.5, 0.5),
            ] {
                let (u, v) = ((i as f64 + a) / n as f64, (j as f64 + b) / n as f64);
                let (up, vp) = (2.0 * u - 1.0, 2.0 * v - 1.0);
                let near = |x: f64| x.abs() < 4.0 * h;
                if near(up)
                    || near(vp)
                    || near(up.abs() + vp.abs() - 1.0)
                    || near(1.0 - up.abs())
                    || near(1.0 - vp.abs())
                {
                    continue;
                }
                // Central differences at h and h / 2, combined by Richardson's extrapolation
                // (error O(h^4)).
                let jac_at = |h: f64| {
                    let diff = |a: [f64; 3], b: [f64; 3]| -> [f64; 3] {
                        std::array::from_fn(|k| (a[k] - b[k]) / (2.0 * h))
                    };
                    let du = diff(
                        equal_area_to_direction(u + h, v),
                        equal_area_to_direction(u - h, v),
                    );
                    let dv = diff(
                        equal_area_to_direction(u, v + h),
                        equal_area_to_direction(u, v - h),
                    );
                    let c = [
                        du[1] * dv[2] - du[2] * dv[1],
                        du[2] * dv[0] - du[0] * dv[2],
                        du[0] * dv[1] - du[1] * dv[0],
                    ];
                    (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]).sqrt()
                };
                let jac = (4.0 * jac_at(h / 2.0) - jac_at(h)) / 3.0;
                // The pixel's solid angle if the Jacobian were this everywhere in it.
                let omega = jac / (n * n) as f64;
                worst = worst.max((omega / equal_area_pixel_solid_angle(n) - 1.0).abs());
                checked += 1;
            }
        }
    }
    eprintln!("equal-area Jacobian: worst relative deviation {worst:e} over {checked} points");
    assert!(checked > 5 * n * n * 9 / 10, "{checked} points checked");
    assert!(
        worst < 1e-9,
        "worst relative deviation from 4 pi / N^2: {worst:e}"
    );
}

/// pbrt-v4's convention (`EqualAreaSquareToSphere`, and `imgtool makesky`, which fills pixel
/// `(x, y)` from `((x + 0.5) / N, (y + 0.5) / N)` with `+z` the zenith and a sun of elevation
/// `e` at `(0, cos e, sin e)`), values worked by hand from the formulas.
#[test]
fn equal_area_orientation_is_pbrt_v4s() {
    let close = |a: [f64; 3], b: [f64; 3]| (0..3).all(|k| (a[k] - b[k]).abs() < 1e-14);
    assert!(close(equal_area_to_direction(0.5, 0.5), [0.0, 0.0, 1.0]));
    assert!(close(equal_area_to_direction(1.0, 0.5), [1.0, 0.0, 0.0]));
    assert!(close(equal_area_to_direction(0.0, 0.5), [-1.0, 0.0, 0.0]));
    assert!(close(equal_area_to_direction(0.5, 1.0), [0.0, 1.0, 0.0]));
    assert!(close(equal_area_to_direction(0.5, 0.0), [0.0, -1.0, 0.0]));
    for (u, v) in [(0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (1.0, 1.0)] {
        assert!(close(equal_area_to_direction(u, v), [0.0, 0.0, -1.0]));
    }
    // u' = 1/2, v' = 0: r = 1/2, phi = 0, z = 3/4, x = r sqrt(2 - r^2) = sqrt(7) / 4.
    assert!(close(
        equal_area_to_direction(0.75, 0.5),
        [7f64.sqrt() / 4.0, 0.0, 0.75]
    ));
    // The diagonal u' = v' = 1/4: r = 1/2, phi = pi / 4.
    let s = 0.5 * 1.75f64.sqrt() * std::f64::consts::FRAC_1_SQRT_2;
    assert!(close(equal_area_to_direction(0.625, 0.625), [s, s, 0.75]));

    // A map: the sun north at elevation 30 deg is makesky's (0, cos 30, sin 30), below the centre;
    // east at elevation 30 deg is (cos 30, 0, sin 30), right of the centre.
    for (az, want) in [
        (0.0, [0.0, 30f64.to_radians().cos(), 0.5]),
        (90.0, [30f64.to_radians().cos(), 0.0, 0.5]),
    ] {
        let s = sky("preetham:T=2.5", 60.0, az);
        let disc = s.own_sun_disc().unwrap().unwrap();
        let n = 128;
        let map = render(&s, "p", Some(&disc), &opts(Layout::EqualArea, n, n)).unwrap();
        let k = (0..n * n)
            .max_by(|&a, &b| map.pixels[a][1].total_cmp(&map.pixels[b][1]))
            .unwrap();
        let d = equal_area_pixel_direction(n, k % n, k / n);
        let angle = (d[0] * want[0] + d[1] * want[1] + d[2] * want[2]).acos();
        // Within a pixel (sqrt(4 pi) / 128 = 1.6 deg).
        assert!(angle.to_degrees() < 1.6, "azimuth {az}: sun at {d:?}");
        if az == 0.0 {
            assert!(k / n > n / 2 && (k % n).abs_diff(n / 2) <= 1, "{k}");
        } else {
            assert!(k % n > n / 2 && (k / n).abs_diff(n / 2) <= 1, "{k}");
        }
    }
}

#[test]
fn equal_area_integrals_equal_the_equirect_maps() {
    for (spec, sz, ground) in [
        ("preetham:T=3", 35.0, Ground::Constant(0.2)),
        ("cie:type=7,Dv=15000", 60.0, Ground::Black),
    ] {
        let s = sky(spec, sz, 120.0);
        let disc = s
            .sun_disc_for(Some(3.0))
            .or_else(|_| s.sun_disc_for(None))
            .unwrap();
        let mut ea = opts(Layout::EqualArea, 512, 512);
        ea.ground = ground;
        let mut er = opts(Layout::Equirect, 1024, 512);
        er.ground = ground;
        let a = integrals(
            &render(&s, spec, Some(&disc), &ea).unwrap(),
            Layout::EqualArea,
        );
        let b = integrals(
            &render(&s, spec, Some(&disc), &er).unwrap(),
            Layout::Equirect,
        );
        eprintln!(
            "{spec}: equal-area / equirect: sphere {:.6}, horizontal {:.6}",
            a.0 / b.0,
            a.1 / b.1
        );
        for (x, y, what) in [(a.0, b.0, "sphere"), (a.1, b.1, "horizontal")] {
            assert!((x / y - 1.0).abs() < 1e-3, "{spec} {what}: {x} vs {y}");
        }
        // And the horizontal illuminance is the sky's and the sun's (lx = Y x 683).
        let e = horizontal_illuminance_xyz(&s, Some(&disc), White::D65.chromaticity())[1];
        assert!(
            (a.1 * LUMINOUS_EFFICACY / e - 1.0).abs() < 2e-3,
            "{spec}: {} vs {e}",
            a.1 * 683.0
        );
    }
}

#[test]
fn an_equal_area_map_is_square() {
    let e = opts(Layout::EqualArea, 512, 256).check().unwrap_err();
    assert!(e.contains("square") && e.contains("512x256"), "{e}");
    assert!(opts(Layout::EqualArea, 64, 64).check().is_ok());
}

/// The map with the disc gives the same light as the map without it plus the sun as a light,
/// on the horizontal and over the sphere, ground lit by the sun in both.
#[test]
fn the_sun_as_a_light_gives_the_same_total_light() {
    for (layout, w, h) in [(Layout::Equirect, 512, 256), (Layout::EqualArea, 256, 256)] {
        for sz in [30.0, 60.0, 89.9] {
            let s = sky("preetham:T=2.5", sz, 200.0);
            let disc = s.own_sun_disc().unwrap().unwrap();
            let mut o = opts(layout, w, h);
            o.ground = Ground::Constant(0.3);
            let with = render(&s, "p", Some(&disc), &o).unwrap();
            let without = EnvMapRenderer::with(&s, "p", SunMode::Light(&disc), &o, &[])
                .unwrap()
                .render()
                .unwrap();
            let light = SunLight::new(&s, &disc, &o).unwrap();
            let (a, ah) = integrals(&with, layout);
            let (b, bh) = integrals(&without, layout);
            let sun_y = y_of(light.irradiance.map(|c| c as f32));
            let cz = sz.to_radians().cos();
            eprintln!(
                "{layout:?} sun zenith {sz}: disc / (map + light): sphere {:.6}, horizontal {:.6}",
                a / (b + sun_y),
                ah / (bh + sun_y * cz)
            );
            // On the horizontal, the disc's pixels are weighted by the cosines of their centres,
            // not of the sun's: a discretisation of the map, a few 1e-3 at these sizes.
            assert!(
                (ah / (bh + sun_y * cz) - 1.0).abs() < 4e-3,
                "{layout:?} {sz}: horizontal {ah} vs {bh} + {}",
                sun_y * cz
            );
            assert!(
                (a / (b + sun_y) - 1.0).abs() < 1e-3,
                "{layout:?} {sz}: {a} vs {b} + {sun_y}"
            );
            // The light's own numbers agree with each other.
            assert!((sun_y * LUMINOUS_EFFICACY / light.normal_illuminance_lx - 1.0).abs() < 1e-6);
            let m = without
                .metadata
                .iter()
                .find(|(k, _)| k == "sun_disc")
                .unwrap();
            assert!(m.1.starts_with("not in the map"), "{}", m.1);
        }
    }
}

#[test]
fn the_sun_light_in_each_frame() {
    let s = sky("preetham:T=2.5", 60.0, 90.0); // east, elevation 30
    let disc = s.own_sun_disc().unwrap().unwrap();
    let l = SunLight::new(&s, &disc, &opts(Layout::Equirect, 64, 32)).unwrap();
    let c = 30f64.to_radians().cos();
    let close = |a: [f64; 3], b: [f64; 3]| (0..3).all(|k| (a[k] - b[k]).abs() < 1e-12);
    assert!(close(l.to_sun, [c, 0.0, 0.5]), "{:?}", l.to_sun);
    // Mitsuba: east is -x, up +y.
    assert!(close(l.to_sun_mitsuba(), [-c, 0.5, 0.0]));
    // Blender: east is -y.
    assert!(close(l.to_sun_blender(), [0.0, -c, 0.5]));
    let d = l.mitsuba_dict();
    assert_eq!(d["type"], "directional");
    assert!((d["direction"][0].as_f64().unwrap() - c).abs() < 1e-12); // travel: away from the sun
    assert!(l.mitsuba_xml().contains("<emitter type=\"directional\">"));
    assert!(l.pbrt_distant().starts_with("LightSource \"distant\""));
    assert!((l.blender_strength_w_m2() * 683.0 - l.normal_illuminance_lx).abs() < 1e-6);
    let j = l.to_json("sky.exr");
    assert_eq!(j["map"], "sky.exr");
    assert!(j["spectral"]["wavelength_nm"].as_array().unwrap().len() > 30);
    // Relative-only sky: refused.
    let rel = sky("cie:type=12", 60.0, 90.0);
    assert!(SunLight::new(&rel, &disc, &opts(Layout::Equirect, 64, 32)).is_err());
    // No sky and the sun as a light: nothing in the map.
    let mut o = opts(Layout::Equirect, 64, 32);
    o.include_sky = false;
    assert!(EnvMapRenderer::with(&s, "p", SunMode::Light(&disc), &o, &[]).is_err());
}

#[test]
fn spectral_channel_names_follow_fichet_2021() {
    assert_eq!(spectral_channel_name(380.0), "S0.380,000000nm");
    assert_eq!(spectral_channel_name(1000.25), "S0.1000,250000nm");
}

/// An EXR read back: width, height, the float channels (name, values) and the string attributes.
type ReadBack = (usize, usize, Vec<(String, Vec<f32>)>, Vec<(String, String)>);

/// Reads an EXR's float channels and string attributes through the `exr` crate.
fn read_exr(path: &Path) -> ReadBack {
    use exr::prelude::*;
    let img = read()
        .no_deep_data()
        .largest_resolution_level()
        .all_channels()
        .all_layers()
        .all_attributes()
        .from_file(path)
        .unwrap();
    let layer = &img.layer_data[0];
    let (w, h) = (layer.size.0, layer.size.1);
    let channels = layer
        .channel_data
        .list
        .iter()
        .map(|c| {
            let v = match &c.sample_data {
                FlatSamples::F32(v) => v.clone(),
                _ => panic!("not f32"),
            };
            (c.name.to_string(), v)
        })
        .collect();
    let attrs = layer
        .attributes
        .other
        .iter()
        .filter_map(|(k, v)| match v {
            AttributeValue::Text(t) => Some((k.to_string(), t.to_string())),
            _ => None,
        })
        .collect();
    (w, h, channels, attrs)
}

/// `683 sum S(lambda) ybar(lambda) d lambda` of the spectral channels against the luminance of
/// the RGB channels, pixel by pixel (the sky's, the sun's and the ground's).
fn check_spectral_luminance(spec: &str, sz: f64, layout: Layout, w: usize, h: usize) {
    let s = sky(spec, sz, 150.0);
    let disc = s.own_sun_disc().unwrap().unwrap();
    let nms: Vec<f64> = (0..=40).map(|k| 380.0 + 10.0 * k as f64).collect();
    let mut o = opts(layout, w, h);
    o.ground = Ground::Constant(0.25);
    let r = EnvMapRenderer::with(&s, spec, SunMode::Disc(&disc), &o, &nms).unwrap();
    let path = tmp(&format!("spectral-{}-{w}.exr", layout.name()));
    write_exr(&r, &path, Compression::Zip, |_, _| {}).unwrap();
    let (rw, rh, channels, attrs) = read_exr(&path);
    assert_eq!((rw, rh), (w, h));
    let get = |k: &str| attrs.iter().find(|a| a.0 == k).map(|a| a.1.clone());
    assert_eq!(get("spectralLayoutVersion").as_deref(), Some("1.0"));
    assert_eq!(get("emissiveUnits").as_deref(), Some("W.m^-2.sr^-1"));
    assert!(get("skylum.spectral")
        .unwrap()
        .contains("W m^-2 sr^-1 nm^-1"));
    let names: Vec<&str> = channels.iter().map(|c| c.0.as_str()).collect();
    assert_eq!(&names[..4], &["B", "G", "R", "S0.380,000000nm"]);
    assert_eq!(names.len(), 3 + nms.len());
    let chan = |n: &str| &channels.iter().find(|c| c.0 == n).unwrap().1;
    let (b, g, rr) = (chan("B"), chan("G"), chan("R"));
    let spectra: Vec<(&Vec<f32>, f64)> = nms
        .iter()
        .map(|&nm| (chan(&spectral_channel_name(nm)), cmf(nm)[1]))
        .collect();
    let mut worst = 0f64;
    let mut counted = 0;
    // The floor below which a pixel is black: 1e-6 of the median of the lit ones.
    let mut lit: Vec<f64> = (0..w * h)
        .map(|k| y_of([rr[k], g[k], b[k]]))
        .filter(|&y| y > 0.0)
        .collect();
    lit.sort_by(f64::total_cmp);
    let floor = 1e-6 * lit[lit.len() / 2];
    for k in 0..w * h {
        let y_rgb = y_of([rr[k], g[k], b[k]]);
        let y_spec: f64 = spectra.iter().map(|(c, yb)| c[k] as f64 * yb * 10.0).sum();
        if y_rgb > floor {
            worst = worst.max((y_spec / y_rgb - 1.0).abs());
            counted += 1;
        } else {
            assert!(y_spec.abs() <= floor, "pixel {k}: {y_spec} vs {y_rgb}");
        }
    }
    eprintln!("{spec} {layout:?}: spectral vs RGB luminance, worst pixel {worst:e} of {counted}");
    assert!(counted > w * h / 3, "{counted}");
    assert!(worst < 5e-3, "{spec} {layout:?}: worst {worst:e}");
}

#[test]
fn spectral_channels_integrate_to_the_rgb_luminance() {
    check_spectral_luminance("preetham:T=3", 40.0, Layout::Equirect, 128, 64);
    check_spectral_luminance("preetham:T=3", 70.0, Layout::EqualArea, 64, 64);
}

#[test]
fn spectral_channels_of_the_physical_sky() {
    check_spectral_luminance("physical:aod=0.1", 30.0, Layout::Equirect, 64, 32);
}

#[test]
fn spectral_channels_are_refused_where_they_cannot_be() {
    let o = opts(Layout::Equirect, 32, 16);
    let cie = sky("cie:type=12,Dv=20000", 40.0, 0.0);
    let e = EnvMapRenderer::with(&cie, "cie", SunMode::None, &o, &[550.0]).unwrap_err();
    assert!(e.to_string().contains("spectra"), "{e}");
    let p = sky("preetham:T=3", 40.0, 0.0);
    let e = EnvMapRenderer::with(&p, "p", SunMode::None, &o, &[900.0]).unwrap_err();
    assert!(e.to_string().contains("900"), "{e}");
    let mut l = o.clone();
    l.units = Units::Luminance;
    assert!(EnvMapRenderer::with(&p, "p", SunMode::None, &l, &[550.0]).is_err());
    // A Radiance HDR holds RGB only.
    let r = EnvMapRenderer::with(&p, "p", SunMode::None, &o, &[550.0]).unwrap();
    assert!(write_hdr(&r, &tmp("x.hdr"), |_, _| {}).is_err());
}
