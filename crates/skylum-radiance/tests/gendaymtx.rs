//! skylum's sky matrix against Radiance's own `gendaymtx` on a generated weather file, patch by
//! patch. Needs the `gendaymtx` binary: `.ci/run` installs `pyradiance` (which ships Radiance's
//! binaries) into a throwaway venv and runs this test with `GENDAYMTX=/path/to/gendaymtx
//! cargo test -p skylum-radiance --release --test gendaymtx -- --ignored`.

use skylum::patches::SkyPatches;
use skylum::weather::read;
use skylum::weather::sky_matrix::{sky_matrix, SkyMatrixOptions, SunMode};
use skylum_radiance::matrix::read_matrix;

/// Ten days of plausible weather (one every five weeks), 240 hourly records.
fn epw() -> String {
    let (lat, lon, tz) = (39.74f64, -105.18f64, -7.0f64);
    let mut s = format!(
        "LOCATION,Golden,CO,USA,generated,724666,{lat},{lon},{tz},1829.0\nDESIGN CONDITIONS,0\n\
         TYPICAL/EXTREME PERIODS,0\nGROUND TEMPERATURES,0\nHOLIDAYS/DAYLIGHT SAVINGS,No,0,0,0\n\
         COMMENTS 1,generated\nCOMMENTS 2,generated\nDATA PERIODS,1,1,Data,Sunday, 1/ 1,12/31\n"
    );
    let starts = [0, 31, 59, 90, 120, 151, 181, 212, 243, 273, 304, 334];
    for k in 0..10u32 {
        let doy = 10 + 35 * k;
        let m = starts.iter().rposition(|&s| s < doy).unwrap();
        let d = doy - starts[m];
        let decl = 0.4093 * (std::f64::consts::TAU / 365.0 * (doy as f64 - 81.0)).sin();
        for h in 1..=24u32 {
            let st = h as f64 - 0.5 + (lon - 15.0 * tz) / 15.0;
            let ha = std::f64::consts::PI * (st - 12.0) / 12.0;
            let la = lat.to_radians();
            let salt = la.sin() * decl.sin() + la.cos() * decl.cos() * ha.cos();
            let cloud = 0.5 + 0.45 * (h as f64 * 1.3 + k as f64 * 0.7).sin();
            let (dni, dhi) = if salt > 0.01 {
                (
                    (1100.0 * (-0.14 / salt).exp() * (1.0 - cloud)).round(),
                    (15.0 + (60.0 + 200.0 * cloud) * salt.powf(0.6)).round(),
                )
            } else {
                (0.0, 0.0)
            };
            let td = -2.0 + 1.3 * k as f64;
            s.push_str(&format!(
                "2001,{},{d},{h},60,?,{:.1},{td:.1},50,83000,9999,9999,300,0,{dni},{dhi},\
                 999999,999999,999999,9999,180,2.0,5,5,20.0,77777,9,999999999,0,0.1,0,88,0,0,0\n",
                m + 1,
                td + 8.0
            ));
        }
    }
    s
}

#[test]
#[ignore = "needs Radiance's gendaymtx: GENDAYMTX=/path/to/gendaymtx (see .ci/run)"]
fn matches_gendaymtx_patch_by_patch() {
    let exe = std::env::var("GENDAYMTX").expect("set GENDAYMTX to Radiance's gendaymtx");
    let dir = std::env::temp_dir().join(format!("skylum-gendaymtx-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("golden.epw");
    let text = epw();
    std::fs::write(&file, &text).unwrap();
    let w = read("golden.epw", &text).unwrap();
    for mf in [1u32, 4] {
        let out = std::process::Command::new(&exe)
            .args(["-of", "-c", "1", "1", "1", "-s", "-m", &mf.to_string()])
            .arg(&file)
            .output()
            .expect("run gendaymtx");
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let g = read_matrix(&out.stdout).unwrap();
        let p = SkyPatches::reinhart(mf).unwrap();
        let opts = SkyMatrixOptions {
            sun: SunMode::None,
            ..Default::default()
        };
        let s = sky_matrix(&w, &p, &opts, &|_| {}).unwrap();
        assert_eq!((g.rows, g.cols), (s.rows(), s.cols()));
        let mut rel = Vec::new();
        for c in 0..s.cols() {
            // The ground: the same sun, efficacies and dew point, so equal to float rounding.
            let (a, b) = (s.get(0, c)[1] as f64, g.get(0, c)[1]);
            assert!(
                (a - b).abs() <= 1e-5 * b.max(1e-3),
                "MF {mf} col {c}: ground {a} vs {b}"
            );
            for r in 1..s.rows() {
                let (a, b) = (s.get(r, c)[1] as f64, g.get(r, c)[1]);
                assert_eq!(a == 0.0, b == 0.0, "MF {mf} ({r}, {c}): {a} vs {b}");
                if b > 0.0 {
                    rel.push(a / b - 1.0);
                }
            }
        }
        rel.sort_by(f64::total_cmp);
        let q = |f: f64| rel[((rel.len() - 1) as f64 * f) as usize];
        let over = rel.iter().filter(|r| r.abs() > 0.01).count() as f64 / rel.len() as f64;
        let offset = 1.0 / (0.5 * p.row_height()).cos() - 1.0;
        eprintln!(
            "MF {mf}: {} values, median {:+.3} %, 1..99 % {:+.3}..{:+.3} %, over 1 %: {:.2} % \
             (normalisation offset {:+.3} %)",
            rel.len(),
            100.0 * q(0.5),
            100.0 * q(0.01),
            100.0 * q(0.99),
            100.0 * over,
            100.0 * offset
        );
        // Median: the normalisation offset 1/cos(alpha/2) plus the curvature within patches.
        assert!(
            (q(0.5) - offset).abs() < 0.004,
            "MF {mf}: median {}",
            q(0.5)
        );
        if mf == 4 {
            assert!(
                q(0.01) > -0.01 && q(0.99) < 0.01,
                "MF 4: {} .. {}",
                q(0.01),
                q(0.99)
            );
            assert!(over < 0.01, "MF 4: {over}");
        }
    }
    std::fs::remove_dir_all(&dir).ok();
}
