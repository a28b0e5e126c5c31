//! Sky matrices of generated weather files: the patches give back each hour's diffuse
//! illuminance, a CIE overcast sky matches the closed-form patch integrals, the three file
//! formats with their conventions give the same matrix, and no column holds a NaN.

use skylum::models::perez_allweather::Clamps;
use skylum::models::Model;
use skylum::patches::SkyPatches;
use skylum::weather::sky_matrix::{
    sky_matrix, HourStatus, OutputUnits, SkyMatrix, SkyMatrixOptions, SkyShape, SunMode,
    WHITE_EFFICACY,
};
use skylum::weather::{read, Weather};

/// A few days of plausible hourly data: `(month, day, hour 1..=24, dni, dhi, dew point)`.
fn hours() -> Vec<(u32, u32, u32, f64, f64, f64)> {
    let mut out = Vec::new();
    for (k, &(mo, d)) in [(1u32, 15u32), (3, 21), (6, 21), (9, 2), (12, 20)]
        .iter()
        .enumerate()
    {
        for h in 1..=24u32 {
            let t = h as f64 - 0.5;
            let day = (-((t - 12.3) / 3.8).powi(2)).exp();
            let cloud = 0.5 + 0.45 * ((h as f64 * 1.7 + k as f64).sin());
            let (dni, dhi) = if (6..=19).contains(&h) {
                (
                    (900.0 * day * (1.0 - cloud)).round(),
                    (20.0 + 260.0 * day * cloud).round(),
                )
            } else {
                (0.0, 0.0)
            };
            out.push((mo, d, h, dni, dhi, 2.0 + 8.0 * (k as f64 - 2.0).abs()));
        }
    }
    out
}

const LAT: f64 = 39.74;
const LON: f64 = -105.18;
const TZ: f64 = -7.0;

fn epw() -> String {
    let mut s = format!(
        "LOCATION,Golden,CO,USA,generated,724666,{LAT},{LON},{TZ},1829.0\nDESIGN CONDITIONS,0\n\
         TYPICAL/EXTREME PERIODS,0\nGROUND TEMPERATURES,0\nHOLIDAYS/DAYLIGHT SAVINGS,No,0,0,0\n\
         COMMENTS 1,generated\nCOMMENTS 2,generated\nDATA PERIODS,1,1,Data,Sunday, 1/ 1,12/31\n"
    );
    for (mo, d, h, dni, dhi, td) in hours() {
        s.push_str(&format!(
            "2001,{mo},{d},{h},60,?,{:.1},{td:.1},50,83000,9999,9999,300,{:.0},{dni},{dhi},\
             999999,999999,999999,9999,180,2.0,5,5,20.0,77777,9,999999999,0,0.1,0,88,0,0,0\n",
            td + 8.0,
            dni * 0.5 + dhi
        ));
    }
    s
}

fn tmy3() -> String {
    let mut s = format!(
        "724666,\"GOLDEN\",CO,{TZ},{LAT},{LON},1829\nDate (MM/DD/YYYY),Time (HH:MM),\
         GHI (W/m^2),DNI (W/m^2),DHI (W/m^2),Dew-point (C)\n"
    );
    for (mo, d, h, dni, dhi, td) in hours() {
        s.push_str(&format!(
            "{mo:02}/{d:02}/2001,{h:02}:00,0,{dni},{dhi},{td:.1}\n"
        ));
    }
    s
}

/// The same data as `.wea` (no dew point there: compared with the default dew point).
fn wea() -> String {
    let mut s = format!(
        "place Golden_USA\nlatitude {LAT}\nlongitude {}\ntime_zone {}\nsite_elevation 1829\n\
         weather_data_file_units 1\n",
        -LON,
        -15.0 * TZ
    );
    for (mo, d, h, dni, dhi, _) in hours() {
        s.push_str(&format!("{mo} {d} {:.1} {dni} {dhi}\n", h as f64 - 0.5));
    }
    s
}

fn matrix(w: &Weather, p: &SkyPatches, o: &SkyMatrixOptions) -> SkyMatrix {
    sky_matrix(w, p, o, &|_| {}).unwrap()
}

#[test]
fn patches_give_back_the_diffuse_illuminance() {
    let w = read("g.epw", &epw()).unwrap();
    for spec in ["tregenza", "reinhart:2", "reinhart:4"] {
        let p = SkyPatches::parse(spec).unwrap();
        let half_row = 0.5 * p.row_height();
        for units in [OutputUnits::Radiance, OutputUnits::Luminance] {
            let o = SkyMatrixOptions {
                units,
                sun: SunMode::None,
                ..Default::default()
            };
            let m = matrix(&w, &p, &o);
            let k = if units == OutputUnits::Radiance {
                WHITE_EFFICACY
            } else {
                1.0
            };
            let mut skies = 0;
            for (c, col) in m.columns().iter().enumerate() {
                if col.status != HourStatus::Sky {
                    assert!((0..m.rows()).all(|r| m.get(r, c) == [0.0; 3]));
                    continue;
                }
                skies += 1;
                // Exactly, with each patch's projected solid angle (what rcontrib computes).
                let e: f64 = (1..m.rows())
                    .map(|i| m.sky_value(i, c) as f64 * k * p.patch(i).projected_solid_angle)
                    .sum();
                assert!(
                    (e / col.dv - 1.0).abs() < 1e-5,
                    "{spec} col {c}: {e} vs {}",
                    col.dv
                );
                // With solid angle x cosine at the patch centre: within cos(alpha/2) of it
                // (0.55 % for Tregenza's 12 deg rows, 0.15 % for MF:2, 0.04 % for MF:4).
                let e2: f64 = (1..m.rows())
                    .map(|i| {
                        let q = p.patch(i);
                        m.sky_value(i, c) as f64 * k * q.solid_angle * q.centre_vector()[2]
                    })
                    .sum();
                let rel = e2 / col.dv - 1.0;
                let bound = 1.0 / half_row.cos() - 1.0 + 2e-4;
                assert!(rel.abs() < bound, "{spec} col {c}: {rel}");
                if spec != "tregenza" {
                    assert!(rel.abs() < 0.005, "{spec} col {c}: {rel}");
                }
            }
            assert!(skies > 40, "{skies}");
        }
    }
}

#[test]
fn overcast_model_patches_match_closed_form_integrals() {
    // CIE type 16 (Moon & Spencer): L ~ 1 + 2 sin(altitude); over a patch a0..a1 of width
    // dphi, int L d omega ~ dphi [(sin a1 - sin a0) + (sin^2 a1 - sin^2 a0)], and
    // int L cos d omega ~ dphi [(s1^2 - s0^2) / 2 + 2 (s1^3 - s0^3) / 3].
    let w = read("g.epw", &epw()).unwrap();
    let p = SkyPatches::tregenza();
    let o = SkyMatrixOptions {
        shape: SkyShape::Model(Model::parse("cie:type=16").unwrap()),
        sun: SunMode::None,
        units: OutputUnits::Luminance,
        ..Default::default()
    };
    let m = matrix(&w, &p, &o);
    let mean = |i: usize| {
        let q = p.patch(i);
        let (s0, s1) = (q.altitude.0.sin(), q.altitude.1.sin());
        q.azimuth_width * ((s1 - s0) + (s1 * s1 - s0 * s0)) / q.solid_angle
    };
    let norm: f64 = (1..p.len())
        .map(|i| mean(i) * p.patch(i).projected_solid_angle)
        .sum();
    let c = m
        .columns()
        .iter()
        .position(|c| c.status == HourStatus::Sky)
        .unwrap();
    let dv = m.columns()[c].dv;
    for i in 1..p.len() {
        let want = dv * mean(i) / norm;
        let got = m.sky_value(i, c) as f64;
        assert!(
            (got / want - 1.0).abs() < 2e-6,
            "patch {i}: {got} vs {want}"
        );
    }
}

#[test]
fn three_formats_three_conventions_one_matrix() {
    let p = SkyPatches::reinhart(2).unwrap();
    let o = SkyMatrixOptions::default();
    let e = matrix(&read("g.epw", &epw()).unwrap(), &p, &o);
    let t = matrix(&read("g.csv", &tmy3()).unwrap(), &p, &o);
    let mut epw_default_td = epw();
    // Dew point 99.9 = missing: the .wea has none either.
    epw_default_td = epw_default_td
        .lines()
        .map(|l| {
            let mut f: Vec<&str> = l.split(',').collect();
            if f.len() > 30 {
                f[7] = "99.9";
            }
            f.join(",")
        })
        .collect::<Vec<_>>()
        .join("\n");
    let e0 = matrix(&read("g.epw", &epw_default_td).unwrap(), &p, &o);
    let w = matrix(&read("g.wea", &wea()).unwrap(), &p, &o);
    assert_eq!(e.cols(), 120);
    for c in 0..e.cols() {
        for r in 0..e.rows() {
            assert_eq!(e.get(r, c), t.get(r, c), "EPW vs TMY3 at {r},{c}");
            assert_eq!(e0.get(r, c), w.get(r, c), "EPW vs WEA at {r},{c}");
        }
    }
}

#[test]
fn no_nan_and_irreproducible_hours_are_counted() {
    // Diffuse zero with direct light, and a sky with the sun below the horizon (after the last
    // day of `wea()`: the readers refuse hours out of time order).
    let mut t = wea();
    t.push_str("12 21 12.5 800 0\n12 21 23.5 0 30\n");
    let w = read("g.wea", &t).unwrap();
    let p = SkyPatches::tregenza();
    for clamps in [Clamps::Radiance, Clamps::None] {
        let o = SkyMatrixOptions {
            clamps,
            ..Default::default()
        };
        let m = matrix(&w, &p, &o);
        for c in 0..m.cols() {
            for r in 0..m.rows() {
                assert!(m.get(r, c).iter().all(|v| v.is_finite() && *v >= 0.0));
            }
        }
        let last = &m.columns()[m.cols() - 2];
        let lines = m.diagnostics.lines().join("\n");
        if clamps == Clamps::None {
            assert_eq!(last.status, HourStatus::Irreproducible);
            assert!(lines.contains("cannot reproduce"), "{lines}");
        } else {
            // gendaymtx: no sky, the sun alone.
            assert_eq!(last.status, HourStatus::Sky);
            assert_eq!(last.dv, 0.0);
            assert!(last.nv > 0.0);
        }
        assert!(lines.contains("night"), "{lines}");
        assert!(lines.contains("below the horizon"), "{lines}");
    }
}

#[test]
fn the_sun_goes_into_four_patches_with_its_illuminance() {
    let w = read("g.epw", &epw()).unwrap();
    let p = SkyPatches::reinhart(4).unwrap();
    let with = matrix(&w, &p, &SkyMatrixOptions::default());
    let without = matrix(
        &w,
        &p,
        &SkyMatrixOptions {
            sun: SunMode::None,
            ..Default::default()
        },
    );
    let mut n = 0;
    for (c, col) in with.columns().iter().enumerate() {
        if col.nv <= 0.0 {
            continue;
        }
        n += 1;
        let mut e = 0.0;
        let mut changed = 0;
        for r in 1..p.len() {
            let d = (with.get(r, c)[0] - without.get(r, c)[0]) as f64;
            if d != 0.0 {
                changed += 1;
                e += d * p.patch(r).solid_angle;
            }
        }
        assert!((1..=4).contains(&changed));
        assert!((e * WHITE_EFFICACY / col.nv - 1.0).abs() < 1e-4, "col {c}");
    }
    assert!(n > 20);
}

#[test]
fn fast_kernel_equals_the_plain_per_direction_path() {
    use skylum::weather::sky_matrix::Kernel;
    let w = read("g.epw", &epw()).unwrap();
    for spec in ["tregenza", "reinhart:4"] {
        let p = SkyPatches::parse(spec).unwrap();
        let fast = matrix(&w, &p, &SkyMatrixOptions::default());
        let plain = matrix(
            &w,
            &p,
            &SkyMatrixOptions {
                kernel: Kernel::Plain,
                ..Default::default()
            },
        );
        let mut worst = 0.0f64;
        for c in 0..fast.cols() {
            for r in 0..fast.rows() {
                let (a, b) = (fast.get(r, c)[1] as f64, plain.get(r, c)[1] as f64);
                if b > 0.0 {
                    worst = worst.max((a / b - 1.0).abs());
                } else {
                    assert_eq!(a, 0.0);
                }
            }
        }
        // f32 output: equal to its rounding.
        assert!(worst < 1e-6, "{spec}: {worst}");
    }
}
