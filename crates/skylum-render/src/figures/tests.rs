//! The figures' tests.
use super::*;

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("skylum-figures-unit-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn csv_rows_are_quoted_and_non_finite_values_counted() {
    let d = scratch("csv");
    let p = d.join("t.csv");
    let mut t = CsvTable::new(&["model", "value_ratio", "other_ratio"]);
    t.row(&[V::S("cie:type=12,Lz=5000"), V::F(1.5), V::O(None)]);
    t.row(&[V::S("say \"hi\""), V::F(f64::INFINITY), V::F(f64::NAN)]);
    let w = t.warning(&p, " (why)").unwrap();
    assert!(
        w.contains("value_ratio (1 of 2 rows), other_ratio (1 of 2 rows) (why)"),
        "{w}"
    );
    t.save(&p).unwrap();
    let text = std::fs::read_to_string(&p).unwrap();
    assert_eq!(
        text,
        "model,value_ratio,other_ratio\n\"cie:type=12,Lz=5000\",1.5,\n\"say \"\"hi\"\"\",inf,NaN\n"
    );
    let mut ok = CsvTable::new(&["a_deg"]);
    ok.row(&[V::F(3.0)]);
    assert!(ok.warning(&p, "").is_none());
    // A row of the wrong width is refused when the table is written.
    let mut bad = CsvTable::new(&["a_deg", "b_deg"]);
    bad.row(&[V::F(1.0)]);
    assert!(bad.save(&d.join("bad.csv")).is_err());
    assert!(!d.join("bad.csv").exists());
    std::fs::remove_dir_all(d).unwrap();
}

#[test]
fn peak_memory_grows_with_the_circles_and_bounds_what_is_held() {
    let mut o = FigureOptions::default();
    let base = o.peak_memory();
    // Default: the absolute group (6 sun angles x (30 + 16 + 5) circles of 110 px) at 8 bytes
    // a pixel, about 30 MB, plus twice the tallest sheet.
    let (_, a) = o.circles_per_scale();
    let values = (a * 110 * 110 * 8) as u64;
    assert!(base > values && base < values + 40_000_000, "{base}");
    o.circle_px = 2048;
    assert!(o.peak_memory() > 8 << 30, "{}", o.peak_memory());
    o.circle_px = 220;
    let four = o.peak_memory();
    assert!((3.5..4.5).contains(&(four as f64 / base as f64)));
    assert!(FigureOptions {
        turbidities: vec![],
        ..FigureOptions::default()
    }
    .check()
    .unwrap_err()
    .starts_with("--turbidities"));
}

#[test]
fn diagnostics_name_their_sky_and_merge_sun_zeniths() {
    let mut d = DiagLines::default();
    let sky = Model::parse("preetham:T=1.6").unwrap();
    for z in [30.0, 60.0] {
        let s = sky.sky(sun(z)).unwrap();
        let mut log = DiagnosticLog::new();
        log.extend(s.diagnostics());
        d.add("T = 1.6, upper half", z, &log);
    }
    let lines = d.lines();
    let fitted: Vec<&String> = lines
        .iter()
        .filter(|l| l.contains("outside-fitted-range"))
        .collect();
    assert_eq!(fitted.len(), 1, "{lines:?}");
    assert!(
        fitted[0].starts_with("T = 1.6, upper half, sun zenith 30, 60 deg: "),
        "{}",
        fitted[0]
    );
    // Findings whose numbers differ per sun angle stay apart, each with its angle.
    assert!(lines
        .iter()
        .filter(|l| l.contains("negative-factor"))
        .all(|l| l.contains("sun zenith 30 deg:") || l.contains("sun zenith 60 deg:")));
}

#[test]
fn the_model_sheets_count_the_rows_they_draw() {
    let o = FigureOptions::default();
    let (r, a) = models_sheet_sizes();
    assert_eq!(models_spec(&o, false).rows.len(), r);
    assert_eq!(models_spec(&o, true).rows.len(), a);
    let (rel, abs) = o.circles_per_scale();
    let n = o.sun_zeniths_deg.len();
    let t = o.turbidities.len();
    assert_eq!(rel, n * (16 + 2 * t + r));
    assert_eq!(abs, n * (30 + 2 * t + a));
}

#[test]
fn a_stage_shows_nothing_until_committed_and_cleans_up() {
    let d = scratch("stage");
    std::fs::write(d.join("index.html"), "old").unwrap();
    {
        let s = new_stage(&d).unwrap();
        save_text(&s.dir.join("index.html"), "new").unwrap();
        assert_eq!(
            std::fs::read_to_string(d.join("index.html")).unwrap(),
            "old"
        );
        // dropped: a failed run
    }
    let names = |d: &Path| {
        let mut v: Vec<String> = std::fs::read_dir(d)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    };
    assert_eq!(names(&d), ["index.html"]);
    let s = new_stage(&d).unwrap();
    let a = s.dir.join("a.csv");
    let i = s.dir.join("index.html");
    save_text(&a, "a").unwrap();
    save_text(&i, "new").unwrap();
    s.commit(&[a, i]).unwrap();
    assert_eq!(names(&d), ["a.csv", "index.html"]);
    assert_eq!(
        std::fs::read_to_string(d.join("index.html")).unwrap(),
        "new"
    );
    // A folder left by a killed run (a process that no longer exists) is removed by the next.
    if Path::new("/proc/self").exists() {
        let stale = d.join(format!("{STAGE_PREFIX}4294967-1-0.partial"));
        std::fs::create_dir(&stale).unwrap();
        drop(new_stage(&d).unwrap());
        assert!(!stale.exists());
    }
    std::fs::remove_dir_all(d).unwrap();
}
