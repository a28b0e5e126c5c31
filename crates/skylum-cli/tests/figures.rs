//! `skylum figures` and `skylum map`: files written, sizes announced, bad input refused.

mod common;
use common::*;

use std::path::{Path, PathBuf};

fn tmpdir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("skylum-fig-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Every `src="..."` and `href="..."` of an HTML text.
fn links(html: &str) -> Vec<(String, Option<(u32, u32)>)> {
    let mut out = Vec::new();
    for part in html.split('<').skip(1) {
        let attr = |name: &str| {
            part.split(&format!("{name}=\""))
                .nth(1)
                .and_then(|r| r.split('"').next())
                .map(str::to_string)
        };
        if let Some(src) = attr("src") {
            let w = attr("width").and_then(|v| v.parse().ok());
            let h = attr("height").and_then(|v| v.parse().ok());
            out.push((src, w.zip(h)));
        }
        if let Some(href) = attr("href") {
            out.push((href, None));
        }
    }
    out
}

#[test]
fn figures_writes_every_file_it_lists_and_pngs_have_the_announced_size() {
    let dir = tmpdir("all");
    let keep = dir.join("notes.txt");
    std::fs::write(&keep, "mine").unwrap();
    let out = skylum(&[
        "figures",
        "--out",
        dir.to_str().unwrap(),
        "--circle-size",
        "24",
        "--sun-zeniths",
        "30,70",
        "--turbidities",
        "1.6,2.4",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let html = std::fs::read_to_string(dir.join("index.html")).unwrap();
    let l = links(&html);
    assert!(l.len() >= 14, "{l:?}");
    let mut images = 0;
    for (name, size) in &l {
        let p = dir.join(name);
        assert!(p.is_file(), "index.html lists {name}, which is missing");
        if let Some((w, h)) = size {
            let img = image::open(&p).unwrap_or_else(|e| panic!("{name}: {e}"));
            assert_eq!((img.width(), img.height()), (*w, *h), "{name}");
            images += 1;
        }
    }
    assert_eq!(
        images, 9,
        "Figs. 1, 3, 4, 5, 6, 7, the table and two model sheets"
    );
    for id in [
        "fig1",
        "fig3",
        "fig4",
        "fig5",
        "fig6",
        "fig7",
        "table6",
        "models-relative",
        "models-absolute",
    ] {
        assert!(html.contains(&format!("id=\"{id}\"")), "{id}");
    }
    // Captions state the choices and count negative pixels (T = 1.6 has them).
    assert!(html.contains("Dv/Ev = 0.05..0.4"));
    assert!(html.contains("negative or invalid (red)"));
    // Text is escaped: the review's "<~ 1.25" must not open a tag.
    assert!(html.contains("&lt;~ 1.25") && !html.contains("<~"));
    assert!(html.contains("Hosek &amp; Wilkie"));
    assert!(
        std::fs::read_to_string(&keep).unwrap() == "mine",
        "existing files are never wiped"
    );
    // The CSV behind Fig. 1 has the published zenith value at T = 2, theta_s = 30.
    let csv = std::fs::read_to_string(dir.join("fig1-preetham-zenith-luminance.csv")).unwrap();
    let row = csv.lines().find(|r| r.starts_with("30,2.0,")).unwrap();
    let v: f64 = row.split(',').nth(2).unwrap().parse().unwrap();
    assert!((v - 5886.743).abs() < 1e-2, "{v}");
}

#[test]
fn figures_bad_input() {
    let dir = tmpdir("bad");
    let d = dir.to_str().unwrap();
    let check = |args: &[&str], needle: &str| {
        let out = skylum(args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: {err}");
        assert!(!err.contains("panicked"));
    };
    check(
        &["figures", "--out", d, "--projection", "mercator"],
        "invalid value 'mercator'",
    );
    check(
        &["figures", "--out", d, "--circle-size", "0"],
        "--circle-size 0",
    );
    check(&["figures", "--out", d, "--sun-zeniths", "30,95"], "0..=90");
    check(
        &["figures", "--out", d, "--cie-dv-ev", "0.5..0.1"],
        "MIN..MAX",
    );
    let file = dir.join("a-file");
    std::fs::write(&file, "x").unwrap();
    check(
        &["figures", "--out", file.to_str().unwrap()],
        "not a folder",
    );
    check(
        &["figures", "--out", file.join("sub").to_str().unwrap()],
        "cannot create",
    );
}

/// One small run shared by the tests that only read its files.
fn small_run() -> &'static Path {
    static DIR: std::sync::OnceLock<PathBuf> = std::sync::OnceLock::new();
    DIR.get_or_init(|| {
        let dir = tmpdir("small");
        let out = skylum(&[
            "figures",
            "--out",
            dir.to_str().unwrap(),
            "--circle-size",
            "24",
            "--sun-zeniths",
            "30,85",
            "--turbidities",
            "1.6,2.4",
        ]);
        assert!(out.status.success(), "{}", text(&out.stderr));
        dir
    })
}

fn csv_files(dir: &Path) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "csv"))
        .collect();
    v.sort();
    v
}

/// Item 6 and 15 of issue 10: every CSV parses with a strict reader (every row as wide as the
/// header, quotes balanced), and every column head carries its unit (or is a label).
fn check_csvs(dir: &Path, expect: usize) {
    let files = csv_files(dir);
    assert_eq!(files.len(), expect, "{files:?}");
    let labels = [
        "row",
        "half",
        "model",
        "scan",
        "bad",
        "turbidity",
        "cie_type",
    ];
    let units = ["_deg", "_cd_m2", "_sr", "_ratio"];
    for f in files {
        let mut r = csv::ReaderBuilder::new()
            .flexible(false)
            .from_path(&f)
            .unwrap();
        let header = r.headers().unwrap().clone();
        for h in &header {
            assert!(
                labels.contains(&h) || units.iter().any(|u| h.ends_with(u)),
                "{}: column '{h}' has no unit",
                f.display()
            );
        }
        let mut rows = 0;
        for rec in r.records() {
            let rec = rec.unwrap_or_else(|e| panic!("{}: {e}", f.display()));
            assert_eq!(rec.len(), header.len(), "{}", f.display());
            rows += 1;
        }
        assert!(rows > 0, "{}", f.display());
    }
}

#[test]
fn every_csv_parses_strictly_and_its_columns_carry_units() {
    check_csvs(small_run(), 9);
    // The model specs hold commas: they are quoted, one field each.
    let mut r = csv::ReaderBuilder::new()
        .flexible(false)
        .from_path(small_run().join("models-absolute.csv"))
        .unwrap();
    let specs: Vec<String> = r.records().map(|rec| rec.unwrap()[3].to_string()).collect();
    assert!(
        specs.iter().any(|s| s.starts_with("cie:type=12,")),
        "{specs:?}"
    );
}

/// The caption text of one figure of index.html.
fn figure_html<'a>(html: &'a str, id: &str) -> &'a str {
    let start = html
        .find(&format!("<figure id=\"{id}\""))
        .unwrap_or_else(|| panic!("no figure {id}"));
    let end = html[start..].find("</figure>").unwrap() + start;
    &html[start..end]
}

/// The colour scale a sheet's caption states, e.g. "% of zenith from 10^-1 to 10^5".
fn stated_scale(fig: &str) -> String {
    let at = fig.find("decade scale ").expect("a scale in the caption") + "decade scale ".len();
    let rest = &fig[at..];
    let end = rest.find([',', ';']).unwrap();
    rest[..end].to_string()
}

#[test]
fn one_colour_scale_for_all_relative_sheets_and_one_for_all_absolute_ones() {
    let html = std::fs::read_to_string(small_run().join("index.html")).unwrap();
    let rel: Vec<String> = ["fig4", "fig6", "models-relative"]
        .iter()
        .map(|id| stated_scale(figure_html(&html, id)))
        .collect();
    let abs: Vec<String> = ["fig5", "fig7", "models-absolute"]
        .iter()
        .map(|id| stated_scale(figure_html(&html, id)))
        .collect();
    assert!(rel.iter().all(|s| s == &rel[0]), "{rel:?}");
    assert!(abs.iter().all(|s| s == &abs[0]), "{abs:?}");
    assert!(rel[0].starts_with("% of zenith") && abs[0].starts_with("cd/m^2"));
}

#[test]
fn fig1_shows_the_low_turbidity_negative_region() {
    let dir = small_run();
    let img = image::open(dir.join("fig1-preetham-zenith-luminance.png"))
        .unwrap()
        .to_rgb8();
    // The enlargement below the main plot (from y = 560) shows T 1..1.3, theta_s 0..30 deg,
    // where Yz < 0 for T <= 1.1 at theta_s <= 12.5 deg: thousands of red pixels, not a line.
    let red = (0..img.width())
        .flat_map(|x| (560..img.height()).map(move |y| (x, y)))
        .filter(|&(x, y)| img.get_pixel(x, y).0 == [230, 0, 0])
        .count();
    assert!(red > 3000, "{red} red pixels in the enlargement");
    let html = std::fs::read_to_string(dir.join("index.html")).unwrap();
    assert!(figure_html(&html, "fig1").contains("T &lt;= 1.1"));
}

#[test]
fn index_html_keeps_aspect_ratios_and_says_how_to_get_fig2() {
    let html = std::fs::read_to_string(small_run().join("index.html")).unwrap();
    assert!(html.contains("img{max-width:100%;height:auto}"), "CSS");
    let skipped = html
        .split("id=\"fig2-skipped\"")
        .nth(1)
        .expect("a line about the skipped Fig. 2");
    let line = &skipped[..skipped.find("</p>").unwrap()];
    assert!(line.contains("--measured"), "{line}");
    assert!(line.contains("sky-measurements-2014"), "{line}");
}

#[test]
fn per_sun_angle_diagnostics_name_their_sky_and_sun_angle() {
    let html = std::fs::read_to_string(small_run().join("index.html")).unwrap();
    let mut n = 0;
    for block in html.split("Model diagnostics:<ul>").skip(1) {
        let block = &block[..block.find("</ul>").unwrap()];
        for li in block.split("<li>").skip(1) {
            assert!(li.contains("sun zenith "), "{li}");
            assert!(!li.contains("1 more directions"), "{li}");
            n += 1;
        }
    }
    assert!(n > 5, "{n} diagnostics");
    // Sky-level findings are not counted as directions.
    assert!(!html.contains("is haze, not a clear sky (Zotti et al. 2007, section 3) [haze] (and"));
}

/// The legend box of a plotters SVG and the texts inside it: each must carry the width it was
/// laid out with, and that width must end inside the box.
#[test]
fn fig3_svg_legend_text_fits_its_box() {
    let svg = std::fs::read_to_string(small_run().join("fig3-solar-vertical-cut.svg")).unwrap();
    let num = |tag: &str, a: &str| -> f64 {
        tag.split(&format!(" {a}=\""))
            .nth(1)
            .and_then(|r| r.split('"').next())
            .and_then(|v| v.parse().ok())
            .unwrap_or_else(|| panic!("{a} in {tag}"))
    };
    let rect = svg
        .split("<rect")
        .filter(|r| r.contains("fill=\"none\" stroke=\"#000000\""))
        .last()
        .expect("the legend's border");
    let (x, y, w, h) = (
        num(rect, "x"),
        num(rect, "y"),
        num(rect, "width"),
        num(rect, "height"),
    );
    let mut inside = 0;
    for t in svg.split("<text").skip(1) {
        let (tx, ty) = (num(t, "x"), num(t, "y"));
        if !(tx > x && tx < x + w && ty > y && ty < y + h) {
            continue;
        }
        inside += 1;
        let len = num(t, "textLength");
        assert!(
            tx + len <= x + w,
            "text ends at {} past the box's {}",
            tx + len,
            x + w
        );
    }
    assert_eq!(
        inside, 7,
        "seven legend entries (the physical sky and physical-fast are the sixth and seventh)"
    );
}

#[test]
fn non_finite_values_are_warned_on_stderr() {
    let dir = tmpdir("cut90");
    let out = skylum(&[
        "figures",
        "--out",
        dir.to_str().unwrap(),
        "--circle-size",
        "16",
        "--sun-zeniths",
        "30",
        "--turbidities",
        "2.4",
        "--cut-sun-zenith",
        "90",
    ]);
    let err = text(&out.stderr);
    assert!(out.status.success(), "{err}");
    let line = err
        .lines()
        .find(|l| l.contains("fig3-solar-vertical-cut.csv"))
        .unwrap_or_else(|| panic!("no warning about the Fig. 3 CSV: {err}"));
    assert!(
        line.contains("warning") && line.contains("non-finite"),
        "{line}"
    );
    assert!(line.contains("of 361 rows"), "{line}");
    let html = std::fs::read_to_string(dir.join("index.html")).unwrap();
    assert!(html.contains("non-finite values"));
    check_csvs(&dir, 9);
}

#[test]
fn help_shows_every_default_and_the_projections() {
    let out = skylum(&["figures", "--help"]);
    let help = text(&out.stdout);
    let d = skylum_render::figures::FigureOptions::default();
    let list = |v: &[f64]| {
        v.iter()
            .map(|x| x.to_string())
            .collect::<Vec<_>>()
            .join(",")
    };
    for needle in [
        format!("[default: {}]", list(&d.sun_zeniths_deg)),
        format!("[default: {}]", list(&d.turbidities)),
        format!("[default: {}]", d.circle_px),
        format!("[default: {}]", d.cut_turbidity),
        format!("[default: {}", d.cut_sun_zenith_deg),
        format!("[default: {}..{}]", d.cie_dv_ev.0, d.cie_dv_ev.1),
        format!("[default: {}]", d.models_turbidity),
        format!("[default: {}]", d.hosek_albedo),
        "[possible values: stereographic, equidistant, equisolid, equirect]".to_string(),
    ] {
        assert!(help.contains(&needle), "--help lacks '{needle}':\n{help}");
    }
    // Lists are echoed as typed.
    let dir = tmpdir("echo");
    let out = skylum(&[
        "figures",
        "--out",
        dir.to_str().unwrap(),
        "--turbidities",
        "0.5,2.0",
    ]);
    assert_bad(&out, &["--turbidities 0.5,2:"]);
    assert!(!text(&out.stderr).contains('['));
}

#[test]
fn sizes_and_folders_are_checked_before_any_work() {
    let dir = tmpdir("early");
    let t = std::time::Instant::now();
    let out = skylum(&[
        "figures",
        "--out",
        dir.join("new").to_str().unwrap(),
        "--circle-size",
        "2048",
    ]);
    assert_bad(&out, &["--circle-size 2048", "GiB", "--circle-size"]);
    assert!(t.elapsed().as_secs_f64() < 2.0, "{:?}", t.elapsed());
    assert!(
        !dir.join("new").exists(),
        "nothing is created for refused options"
    );
    // A bad --out is refused before the measured skies are read.
    let file = dir.join("a-file");
    std::fs::write(&file, "x").unwrap();
    let out = skylum(&[
        "figures",
        "--out",
        file.to_str().unwrap(),
        "--measured",
        "/nonexistent/scan.csv",
    ]);
    assert_bad(&out, &["--out", "not a folder"]);
}

/// Item 7: a killed run never leaves index.html missing, nor old and new files mixed.
#[test]
fn a_killed_run_leaves_the_previous_figures_whole() {
    let dir = tmpdir("kill");
    let d = dir.to_str().unwrap();
    let base = [
        "--circle-size",
        "40",
        "--sun-zeniths",
        "30,60",
        "--turbidities",
    ];
    let run = |out: &str, t: &str| {
        let mut a = vec!["figures", "--out", out];
        a.extend(base);
        a.push(t);
        let o = skylum(&a);
        assert!(o.status.success(), "{}", text(&o.stderr));
    };
    run(d, "2,3");
    let snapshot = |p: &Path| -> Vec<(String, Vec<u8>)> {
        let mut v: Vec<(String, Vec<u8>)> = std::fs::read_dir(p)
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.is_file())
            .map(|p| {
                (
                    p.file_name().unwrap().to_string_lossy().into_owned(),
                    std::fs::read(&p).unwrap(),
                )
            })
            .collect();
        v.sort();
        v
    };
    let old = snapshot(&dir);
    let newdir = tmpdir("kill-new");
    run(newdir.to_str().unwrap(), "2,4");
    let new = snapshot(&newdir);
    assert_ne!(old, new);
    for delay_ms in [150u64, 400, 700, 1000] {
        let mut a: Vec<&str> = vec!["figures", "--out", d];
        a.extend(base);
        a.push("2,4");
        let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_skylum"))
            .args(&a)
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::null())
            .spawn()
            .unwrap();
        std::thread::sleep(std::time::Duration::from_millis(delay_ms));
        let _ = child.kill();
        let _ = child.wait();
        let now = snapshot(&dir);
        assert!(
            now == old || now == new,
            "after a kill at {delay_ms} ms the folder holds neither the old nor the new set: {:?}",
            now.iter().map(|(n, _)| n).collect::<Vec<_>>()
        );
        if now == new {
            // The run finished before the kill: put the old set back for the next trial.
            run(d, "2,3");
        }
    }
    // A complete run afterwards removes what the killed runs left (their staging folders).
    run(d, "2,3");
    let hidden: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with('.'))
        .collect();
    assert!(hidden.is_empty(), "{hidden:?}");
    assert_eq!(snapshot(&dir), old);
}

#[test]
fn fig2_discs_name_their_capture() {
    let dir = tmpdir("fig2");
    // Two scans with the same sky and sun: only their names tell the discs apart.
    let mut scan =
        String::from("# sun_zenith: 40\n# sun_azimuth: 0\nzenith_deg,azimuth_deg,luminance\n");
    scan.push_str("0,0,1000\n");
    for z in [20, 40, 60, 80] {
        for a in [0, 90, 180, 270] {
            scan.push_str(&format!("{z},{a},{}\n", 1000 + 10 * z + a));
        }
    }
    let (a, b) = (dir.join("capture-A.csv"), dir.join("capture-B.csv"));
    std::fs::write(&a, &scan).unwrap();
    std::fs::write(&b, &scan).unwrap();
    let out_dir = dir.join("out");
    let out = skylum(&[
        "figures",
        "--out",
        out_dir.to_str().unwrap(),
        "--circle-size",
        "16",
        "--sun-zeniths",
        "30",
        "--turbidities",
        "2.4",
        "--measured",
        a.to_str().unwrap(),
        "--measured",
        b.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let img = image::open(out_dir.join("fig2-measured.png"))
        .unwrap()
        .to_rgb8();
    // Discs are 320 px wide, 12 px apart, from x = 8; labels above them from y = 30.
    let label = |k: u32| {
        let x0 = 8 + k * (320 + 12);
        (30..52)
            .flat_map(|y| (x0..x0 + 300).map(move |x| (x, y)))
            .map(|(x, y)| img.get_pixel(x, y).0)
            .collect::<Vec<_>>()
    };
    let (l0, l1) = (label(0), label(1));
    assert!(l0.iter().any(|p| p[0] < 100), "the label has text");
    assert_ne!(
        l0, l1,
        "the two discs' labels must differ: they name their captures"
    );
    check_csvs(&out_dir, 10);
}

/// The pictures of the README and the pages under docs/ are `figures` output at the default
/// options, byte for byte (docs/figures.md, "The figures on these pages", says how to
/// regenerate them).
#[test]
fn readme_images_are_current() {
    let dir = tmpdir("readme");
    let out = skylum(&["figures", "--out", dir.to_str().unwrap()]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let docs = root.join("docs");
    let readme = std::fs::read_to_string(root.join("README.md")).unwrap();
    // Each page with the prefix its image links carry ("docs/" from the README, none within).
    let mut pages = vec![(readme.clone(), "](docs/")];
    for e in std::fs::read_dir(&docs).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "md") {
            pages.push((std::fs::read_to_string(&p).unwrap(), "]("));
        }
    }
    let mut n = 0;
    for (page, prefix) in &pages {
        for part in page.split(prefix).skip(1) {
            let name = &part[..part.find(')').unwrap()];
            if !name.ends_with(".png") || name == "view.png" || name.starts_with("report-") {
                // Links to pages, the viewer's screenshot (written by the browser test) and the
                // report's picture (`report` output, checked by tests/report.rs).
                continue;
            }
            let fresh = std::fs::read(dir.join(name)).unwrap_or_else(|e| panic!("{name}: {e}"));
            let in_docs = std::fs::read(docs.join(name)).unwrap_or_else(|e| panic!("{name}: {e}"));
            assert!(
                fresh == in_docs,
                "docs/{name} is stale: regenerate the images with `cargo run --release -p \
                 skylum-cli -- figures --out target/readme-figures && cp \
                 target/readme-figures/{{fig3-solar-vertical-cut,fig6-preetham-relative}}.png docs/`"
            );
            n += 1;
        }
    }
    assert!(n >= 3, "{n} images of figures on the pages");
    for (page, _) in &pages {
        assert!(!page.contains("shared/references"));
    }
}

#[test]
fn cie_types_names_no_file_outside_the_repository() {
    let out = skylum(&["cie-types"]);
    assert!(out.status.success());
    let t = text(&out.stdout);
    assert!(
        !t.contains("models.md") && !t.contains("references/"),
        "{t}"
    );
    assert!(
        t.contains("[R]") && t.contains("[S]"),
        "the status tags are explained"
    );
}

#[test]
fn map_writes_a_png_and_refuses_bad_input() {
    let dir = tmpdir("map");
    let png = dir.join("m.png");
    let out = skylum(&[
        "map",
        "--model",
        "preetham:T=3",
        "--sun-zenith",
        "40",
        "--lower",
        "preetham-cie:T=3",
        "--size",
        "64",
        "-o",
        png.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(image::open(&png).is_ok());
    let bad = |args: &[&str], needle: &str| {
        let out = skylum(args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{err}");
        assert!(err.contains(needle), "{err}");
    };
    let p = png.to_str().unwrap();
    bad(
        &[
            "map",
            "--model",
            "cie:type=12",
            "--sun-zenith",
            "40",
            "-o",
            p,
        ],
        "--relative",
    );
    bad(
        &[
            "map",
            "--model",
            "cie:type=12",
            "--sun-zenith",
            "40",
            "--relative",
            "--size",
            "0",
            "-o",
            p,
        ],
        "--size 0",
    );
    bad(
        &[
            "map",
            "--model",
            "cie:type=12",
            "--sun-zenith",
            "40",
            "--relative",
            "--projection",
            "x",
            "-o",
            p,
        ],
        "unknown projection",
    );
    bad(
        &[
            "map",
            "--model",
            "cie:type=12",
            "--sun-zenith",
            "40",
            "--relative",
            "-o",
            "/tmp/x.jpg",
        ],
        ".png",
    );
    let unwritable = Path::new("/nonexistent-dir/m.png");
    bad(
        &[
            "map",
            "--model",
            "cie:type=12",
            "--sun-zenith",
            "40",
            "--relative",
            "-o",
            unwritable.to_str().unwrap(),
        ],
        "does not exist",
    );
}
