//! Every figure of the review (Zotti, Wilkie & Purgathofer 2007), regenerated: Figs. 1, 3, 4, 5,
//! 6, 7 and the table of section 6, each as PNG (and SVG for line plots) with a CSV of the numbers
//! behind it, and an `index.html` that shows them with captions saying how they were made.
//!
//! Every choice the review leaves open is a field of [`FigureOptions`], and its value is printed
//! in the caption of each figure that uses it.

use crate::canvas::{save_text, Canvas, RenderError};
pub use crate::figure_files::Figure;
use crate::figure_files::{file_name, CsvTable, V};
use crate::plot::{LinePlot, Series};
use crate::scale::DecadeScale;
use crate::sheet::{Cell, Sheet};
use crate::skymap::{self, MapCounts, Quantity, ValueField};
use plotters::prelude::*;
use skylum::angles::{SkyDirection, Sun};
use skylum::diagnostics::DiagnosticLog;
use skylum::grid::{GridField, PixelGrid};
use skylum::integrate::Quadrature;
use skylum::models::cie::{Cie, CieType, ZenithSource};
use skylum::models::physical::tables::Tables;
use skylum::models::preetham::{CoefficientSet, Preetham};
use skylum::models::{Model, Sky};
use skylum::perez::PerezForm;
use skylum::projection::{Orientation, Projection};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// The choices behind the figures; each is printed in the captions.
#[derive(Debug, Clone, PartialEq)]
pub struct FigureOptions {
    /// Sun zenith angles of the sheet columns (Figs. 4-7), degrees.
    pub sun_zeniths_deg: Vec<f64>,
    /// Turbidities of the rows of Figs. 6 and 7 (the review: 1.6 to 10).
    pub turbidities: Vec<f64>,
    /// Diameter of each circle, pixels.
    pub circle_px: usize,
    /// Projection of the circles (the review: stereographic).
    pub projection: Projection,
    /// Turbidity of Fig. 3 (the review: 1.8), for Preetham and the physical sky.
    pub cut_turbidity: f64,
    /// Sun zenith of Fig. 3, degrees (the review: "a low sun"; its measured sky Fig. 2(c) is at 72).
    pub cut_sun_zenith_deg: f64,
    /// The band of CIE absolute luminance (Figs. 3 and 5, the table): Kittler & Darula eq. 12 with
    /// `Dv/Ev` from `.0` (minimum) to `.1` (maximum). The review takes "maximum and minimum
    /// recommended values" from Kittler & Darula 2006 ([`KD06_NOTE`]), whose values skylum could
    /// not find; the band is therefore a stated choice.
    pub cie_dv_ev: (f64, f64),
    /// Sun zenith angles of the section-6 table, degrees (the review: 15 < theta_s < 70).
    pub table_sun_zeniths_deg: Vec<f64>,
    /// Measured scans: with any, Fig. 2 is drawn and Fig. 3 gets the measured line of the scan
    /// nearest its sun zenith ([`crate::measured_maps`]).
    pub measured: Vec<skylum::measured::MeasuredSky>,
    /// Turbidity of Preetham, Hosek-Wilkie and the physical sky in the model sheets (the review:
    /// CIE type 12 is best
    /// approximated by Preetham with T = 2.3..2.5).
    pub models_turbidity: f64,
    /// Ground albedo of Hosek-Wilkie and of the physical sky in the model sheets.
    pub hosek_albedo: f64,
    /// Tables of physical atmospheres already at hand (a caller's cache, see
    /// [`FigureOptions::physical_models`]): a model sheet's physical sky takes the tables of its
    /// key from here instead of precomputing them (5 s on two cores).
    pub physical_tables: Vec<Arc<Tables>>,
}

impl Default for FigureOptions {
    fn default() -> Self {
        Self {
            sun_zeniths_deg: vec![15.0, 30.0, 45.0, 60.0, 75.0, 85.0],
            turbidities: vec![1.6, 1.8, 2.0, 2.4, 3.0, 4.0, 6.0, 10.0],
            circle_px: 110,
            projection: Projection::Stereographic,
            cut_turbidity: 1.8,
            cut_sun_zenith_deg: 72.0,
            cie_dv_ev: (0.05, 0.40),
            table_sun_zeniths_deg: (3..=14).map(|k| 5.0 * k as f64).collect(),
            measured: Vec::new(),
            models_turbidity: 2.4,
            hosek_albedo: 0.1,
            physical_tables: Vec::new(),
        }
    }
}

/// Why the CIE absolute band is a stated choice and not the review's values.
pub const KD06_NOTE: &str = "The review's band is Kittler & Darula 2006 (The method of aperture \
    meridians, Lighting Res. Technol. 38(2):109-122), its recommended maximum and minimum zenith \
    luminances per type; that paper is not open access, and no public page, package or code that \
    tabulates its values (or Lvz/Dv, Lz/Dv per type from CIE 215:2014) was found, so the band \
    Dv/Ev of Kittler & Darula's eq. 12 is a stated choice (option --cie-dv-ev).";

impl FigureOptions {
    /// The physical atmospheres whose tables the model sheets need (without tables), so that a
    /// caller can take them from a cache into [`FigureOptions::physical_tables`].
    pub fn physical_models(&self) -> Vec<skylum::models::physical::Physical> {
        let mut out: Vec<skylum::models::physical::Physical> = Vec::new();
        for absolute in [false, true] {
            for (_, m) in models_rows(self, absolute).0 {
                if let Model::Physical(p) = m {
                    if !out.iter().any(|q| q.table_key() == p.table_key()) {
                        out.push(p);
                    }
                }
            }
        }
        out
    }

    /// Circles the relative and the absolute sheets hold (each group is drawn with one colour
    /// scale, so all its circles are kept until the scale is known).
    pub fn circles_per_scale(&self) -> (usize, usize) {
        let n = self.sun_zeniths_deg.len();
        let t = self.turbidities.len();
        let (rel_models, abs_models) = models_sheet_sizes();
        (
            n * (16 + 2 * t + rel_models),
            n * (15 * 2 + 2 * t + abs_models),
        )
    }

    /// About the most memory [`render_all`] holds at once, bytes: the values of the larger group
    /// of sheets ([`ValueField`], 8 bytes a pixel) and twice the largest sheet picture (the
    /// canvas and its copy for the PNG encoder). A caller checks it against its limit before
    /// any work.
    pub fn peak_memory(&self) -> u64 {
        let g = grid(self);
        let px = (g.width * g.height) as u64;
        let (r, a) = self.circles_per_scale();
        let values = (r.max(a) as u64)
            .saturating_mul(px)
            .saturating_mul(ValueField::bytes_per_pixel() as u64);
        // The tallest sheet is Fig. 4 (16 rows) or a turbidity sheet; 8 px gaps, 300 px margins.
        let rows = 16.max(self.turbidities.len()) as u64;
        let cols = self.sun_zeniths_deg.len() as u64;
        let canvas = ((g.width as u64 + 8) * cols + 300)
            .saturating_mul((g.height as u64 + 8) * rows + 300)
            .saturating_mul(3);
        values.saturating_add(canvas.saturating_mul(2))
    }

    /// Checks what can be checked before any work: the lists are not empty. The message names
    /// the option to change. (Memory: see [`Self::peak_memory`].)
    pub fn check(&self) -> Result<(), String> {
        if self.sun_zeniths_deg.is_empty() {
            return Err("--sun-zeniths: expected one or more angles in 0..=90 deg".into());
        }
        if self.turbidities.is_empty() {
            return Err("--turbidities: expected one or more turbidities >= 1".into());
        }
        Ok(())
    }
}

/// Renders every figure into `out` (which must exist) and writes `index.html`. `progress` is
/// called with (done, total, what) as the work proceeds.
///
/// All or nothing: every file is written into a fresh folder inside `out`
/// (`.skylum-figures-PID-N.partial`, unique per run) and moved into `out` only when all are
/// done, `index.html` last. A run that fails or is killed leaves the files of the previous run
/// as they were (a killed run's partial folder is removed by the next run).
pub fn render_all(
    out: &Path,
    opts: &FigureOptions,
    progress: &(dyn Fn(usize, usize, &str) + Sync),
) -> Result<Vec<Figure>, RenderError> {
    opts.check().map_err(|e| RenderError { message: e })?;
    let stage = Stage::new(out)?;
    let dir = stage.dir.clone();
    let n_sun = opts.sun_zeniths_deg.len();
    let (rel, abs) = opts.circles_per_scale();
    let total = 1 + usize::from(!opts.measured.is_empty()) + 1 + rel + abs + 1 + n_sun;
    let done = std::sync::atomic::AtomicUsize::new(0);
    let tick = |what: &str, n: usize| {
        let d = done.fetch_add(n, std::sync::atomic::Ordering::Relaxed) + n;
        progress(d.min(total), total, what);
    };
    let mut figs = Vec::new();
    figs.push(fig1(&dir)?);
    tick("Fig. 1", 1);
    if !opts.measured.is_empty() {
        figs.push(crate::measured_maps::fig2(
            &dir,
            &opts.measured,
            opts.projection,
            opts.circle_px,
        )?);
        tick("Fig. 2", 1);
    }
    figs.push(fig3(&dir, opts)?);
    tick("Fig. 3", 1);
    // One colour scale for all relative sheets, one for all absolute ones: compute each group,
    // then draw it.
    let mut tables = opts.physical_tables.clone();
    let relative = [
        compute_sheet(opts, fig4_spec(), &|| tick("Fig. 4", 1)),
        compute_sheet(opts, fig67_spec(opts, false), &|| tick("Fig. 6", 1)),
        compute_sheet(
            opts,
            with_physical_tables(models_spec(opts, false), &mut tables)?,
            &|| tick("models", 1),
        ),
    ];
    let [f4, f6, mr] = finish_group(&dir, opts, relative, "relative")?;
    let absolute = [
        compute_sheet(opts, fig5_spec(opts), &|| tick("Fig. 5", 1)),
        compute_sheet(opts, fig67_spec(opts, true), &|| tick("Fig. 7", 1)),
        compute_sheet(
            opts,
            with_physical_tables(models_spec(opts, true), &mut tables)?,
            &|| tick("models", 1),
        ),
    ];
    let [f5, f7, ma] = finish_group(&dir, opts, absolute, "absolute")?;
    figs.extend([f4, f5, f6, f7]);
    figs.push(table6(&dir, opts)?);
    tick("table", n_sun + 1);
    figs.extend([mr, ma]);
    write_index(&dir, opts, &figs)?;
    let mut files: Vec<PathBuf> = figs
        .iter()
        .flat_map(|f| std::iter::once(f.image.clone()).chain(f.files.iter().cloned()))
        .collect();
    files.push(dir.join("index.html"));
    stage.commit(&files)?;
    let moved = |p: &PathBuf| out.join(p.file_name().unwrap_or_default());
    for f in &mut figs {
        f.image = moved(&f.image);
        f.files = f.files.iter().map(moved).collect();
    }
    Ok(figs)
}

// ---------------------------------------------------------------------------------------------
// Writing: the staging folder and the CSV writer.

/// The folder a run writes into before its files are moved to the output folder.
struct Stage {
    out: PathBuf,
    dir: PathBuf,
    committed: bool,
}

/// Prefix of staging folders inside the output folder.
pub const STAGE_PREFIX: &str = ".skylum-figures-";

impl Stage {
    fn new(out: &Path) -> Result<Self, RenderError> {
        remove_stale_stages(out);
        let nanos = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map(|d| d.as_nanos())
            .unwrap_or(0);
        let pid = std::process::id();
        for k in 0..100u32 {
            let dir = out.join(format!("{STAGE_PREFIX}{pid}-{nanos}-{k}.partial"));
            match std::fs::create_dir(&dir) {
                Ok(()) => {
                    return Ok(Self {
                        out: out.to_path_buf(),
                        dir,
                        committed: false,
                    })
                }
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => continue,
                Err(e) => return Err(RenderError::at(out, format!("cannot write: {e}"))),
            }
        }
        Err(RenderError::at(
            out,
            "cannot create a unique staging folder",
        ))
    }

    /// Moves `files` (inside the staging folder) into the output folder in order; the caller
    /// puts index.html last.
    fn commit(mut self, files: &[PathBuf]) -> Result<(), RenderError> {
        for f in files {
            let name = f.file_name().unwrap_or_default();
            let target = self.out.join(name);
            std::fs::rename(f, &target)
                .map_err(|e| RenderError::at(&target, format!("cannot write: {e}")))?;
        }
        self.committed = true;
        let _ = std::fs::remove_dir_all(&self.dir);
        Ok(())
    }
}

impl Drop for Stage {
    fn drop(&mut self) {
        if !self.committed {
            let _ = std::fs::remove_dir_all(&self.dir);
        }
    }
}

/// Removes staging folders that killed runs left in `out`: those whose process no longer runs
/// (checked through /proc where there is one; elsewhere those older than a day).
fn remove_stale_stages(out: &Path) {
    let Ok(entries) = std::fs::read_dir(out) else {
        return;
    };
    let proc = Path::new("/proc/self").exists();
    for e in entries.flatten() {
        let name = e.file_name().to_string_lossy().into_owned();
        let Some(rest) = name.strip_prefix(STAGE_PREFIX) else {
            continue;
        };
        if !name.ends_with(".partial") {
            continue;
        }
        let pid = rest.split('-').next().unwrap_or("");
        let stale = if proc {
            pid != std::process::id().to_string() && !Path::new("/proc").join(pid).exists()
        } else {
            e.metadata()
                .and_then(|m| m.modified())
                .ok()
                .and_then(|t| t.elapsed().ok())
                .is_some_and(|age| age.as_secs() > 86_400)
        };
        if stale {
            let _ = std::fs::remove_dir_all(e.path());
        }
    }
}

fn sun(z: f64) -> Sun {
    Sun::from_degrees(z, 0.0).expect("figure sun angles lie in 0..=90")
}

fn preetham(t: f64, form: PerezForm) -> Preetham {
    Preetham::new(t, CoefficientSet::Paper, form).expect("figure turbidities are >= 1")
}

fn cie(t: u8, z: ZenithSource) -> Cie {
    Cie::new(t, z, skylum::models::cie::solar_constant::CIE85_KLX)
        .expect("figure CIE parameters are valid")
}

fn grid(opts: &FigureOptions) -> PixelGrid {
    PixelGrid::sky_map(opts.projection, Orientation::sun_right(0.0), opts.circle_px)
}

fn fmt_list(v: &[f64]) -> String {
    v.iter()
        .map(|x| x.to_string())
        .collect::<Vec<_>>()
        .join(", ")
}

/// Signed angle along the solar vertical: negative towards the antisolar horizon.
fn vertical_direction(s_deg: f64) -> SkyDirection {
    let (z, a) = if s_deg < 0.0 {
        (-s_deg, 180.0)
    } else {
        (s_deg, 0.0)
    };
    SkyDirection::from_degrees(z, a).expect("cut directions lie on the hemisphere")
}

/// A coarse direction grid for the CSV behind a sheet: zenith 0..90 step 5, azimuth from the sun
/// 0..180 step 10 (the skies are symmetric about the solar meridian).
fn csv_directions() -> Vec<SkyDirection> {
    let mut v = Vec::new();
    for i in 0..=18 {
        for k in 0..=18 {
            v.push(SkyDirection::from_degrees(5.0 * i as f64, 10.0 * k as f64).expect("grid"));
        }
    }
    v
}

/// Diagnostics of many skies, each line naming its sky: `"{sky}, sun zenith {z} deg: {line}"`,
/// with the sun zeniths of identical findings of one sky merged into one line.
#[derive(Debug, Default)]
struct DiagLines {
    order: Vec<(String, String)>,
    zeniths: std::collections::HashMap<(String, String), Vec<f64>>,
}

impl DiagLines {
    fn add(&mut self, sky: &str, sun_zenith_deg: f64, log: &DiagnosticLog) {
        for line in log.lines() {
            let key = (sky.to_string(), line);
            let z = self.zeniths.entry(key.clone()).or_default();
            if z.is_empty() {
                self.order.push(key);
            }
            if !z.contains(&sun_zenith_deg) {
                z.push(sun_zenith_deg);
            }
        }
    }

    fn lines(self) -> Vec<String> {
        self.order
            .iter()
            .map(|k| {
                let (sky, line) = k;
                format!(
                    "{sky}, sun zenith {} deg: {line}",
                    fmt_list(&self.zeniths[k])
                )
            })
            .collect()
    }
}

// ---------------------------------------------------------------------------------------------
// Fig. 1: Preetham zenith luminance over sun zenith and turbidity.

/// Preetham's zenith luminance Yz (eqs. (1)-(2) of the review), paper coefficients.
fn yz(t: f64, sz_deg: f64) -> f64 {
    preetham(t, PerezForm::Original).zenith_luminance(sz_deg.to_radians())
}

/// Points of the zero contour Yz = 0 inside `[x0, x1] x [t0, t1]`: sign changes along both
/// axes on a grid of `nx x nt` intervals, each refined by bisection.
fn zero_contour(
    (x0, x1): (f64, f64),
    (t0, t1): (f64, f64),
    (nx, nt): (usize, usize),
) -> Vec<(f64, f64)> {
    let bisect = |f: &dyn Fn(f64) -> f64, mut a: f64, mut b: f64| {
        for _ in 0..60 {
            let m = 0.5 * (a + b);
            if (f(a) < 0.0) == (f(m) < 0.0) {
                a = m;
            } else {
                b = m;
            }
        }
        0.5 * (a + b)
    };
    let (dx, dt) = ((x1 - x0) / nx as f64, (t1 - t0) / nt as f64);
    let mut contour = Vec::new();
    for k in 0..=nt {
        let t = t0 + dt * k as f64;
        let f = |sz: f64| yz(t, sz);
        for i in 0..nx {
            let (a, b) = (x0 + dx * i as f64, x0 + dx * (i + 1) as f64);
            if (f(a) < 0.0) != (f(b) < 0.0) {
                contour.push((bisect(&f, a, b), t));
            }
        }
    }
    for i in 0..=nx {
        let sz = x0 + dx * i as f64;
        let f = |t: f64| yz(t, sz);
        for k in 0..nt {
            let (a, b) = (t0 + dt * k as f64, t0 + dt * (k + 1) as f64);
            if (f(a) < 0.0) != (f(b) < 0.0) {
                contour.push((sz, bisect(&f, a, b)));
            }
        }
    }
    contour
}

/// One panel of Fig. 1: Yz as cells of `(dx, dt)` centred on a grid over the ranges, the zero
/// contour as single black pixels (so that it never hides the cells it separates).
#[allow(clippy::too_many_arguments)]
fn fig1_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    caption: &str,
    xr: (f64, f64),
    tr: (f64, f64),
    (dx, dt): (f64, f64),
    scale: &DecadeScale,
    contour: &[(f64, f64)],
    mark: Option<((f64, f64), (f64, f64))>,
) -> Result<(), String> {
    let mut chart = ChartBuilder::on(area)
        .caption(caption, (crate::canvas::FONT, 16))
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(50)
        .build_cartesian_2d(xr.0..xr.1, tr.0..tr.1)
        .map_err(|e| e.to_string())?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc("sun zenith angle theta_s [deg]")
        .y_desc("turbidity T")
        .label_style((crate::canvas::FONT, 13))
        .axis_desc_style((crate::canvas::FONT, 14))
        .draw()
        .map_err(|e| e.to_string())?;
    let nx = ((xr.1 - xr.0) / dx).round() as usize;
    let nt = ((tr.1 - tr.0) / dt).round() as usize;
    let cells = (0..=nt)
        .flat_map(|j| (0..=nx).map(move |i| (i, j)))
        .map(|(i, j)| {
            let (x, t) = (xr.0 + dx * i as f64, tr.0 + dt * j as f64);
            let c = scale.rgb(yz(t, x));
            Rectangle::new(
                [
                    ((x - dx / 2.0).max(xr.0), (t - dt / 2.0).max(tr.0)),
                    ((x + dx / 2.0).min(xr.1), (t + dt / 2.0).min(tr.1)),
                ],
                RGBColor(c[0], c[1], c[2]).filled(),
            )
        });
    chart.draw_series(cells).map_err(|e| e.to_string())?;
    chart
        .draw_series(contour.iter().map(|&p| Pixel::new(p, BLACK)))
        .map_err(|e| e.to_string())?;
    if let Some(((a, b), (c, d))) = mark {
        chart
            .draw_series(std::iter::once(Rectangle::new(
                [(a, c), (b, d)],
                RGBColor(40, 40, 40).stroke_width(1),
            )))
            .map_err(|e| e.to_string())?;
    }
    Ok(())
}

/// The region of Fig. 1 shown enlarged: the review's low-turbidity negative region
/// (T <= 1.1 at theta_s <= 12.5 deg) is a sliver of the full plot.
const FIG1_ZOOM: ((f64, f64), (f64, f64)) = ((0.0, 30.0), (1.0, 1.3));

fn fig1(out: &Path) -> Result<Figure, RenderError> {
    let png = out.join("fig1-preetham-zenith-luminance.png");
    let csv = out.join("fig1-preetham-zenith-luminance.csv");
    let (nx, ny) = (181usize, 191usize); // sun zenith 0..90 step 0.5; T 1..20 step 0.1
    let mut table = CsvTable::new(&["sun_zenith_deg", "turbidity", "zenith_luminance_cd_m2"]);
    let mut values = Vec::with_capacity(nx * ny);
    for j in 0..ny {
        let t = 1.0 + 0.1 * j as f64;
        for i in 0..nx {
            let sz = 0.5 * i as f64;
            let v = yz(t, sz);
            values.push(v);
            table.row(&[V::F(sz), V::S(&format!("{t:.1}")), V::F(v)]);
        }
    }
    let negative = values.iter().filter(|v| **v < 0.0).count();
    let (zx, zt) = FIG1_ZOOM;
    let (zdx, zdt) = (0.25, 0.0025);
    let zoom_negative = {
        let (mut n, mut all) = (0usize, 0usize);
        let mut x = zx.0;
        while x <= zx.1 + 1e-9 {
            let mut t = zt.0;
            while t <= zt.1 + 1e-9 {
                all += 1;
                n += usize::from(yz(t, x) < 0.0);
                t += zdt;
            }
            x += zdx;
        }
        (n, all)
    };
    let scale = DecadeScale::fitting(values.iter().copied(), (2, 5));
    let contour = zero_contour((0.0, 90.0), (1.0, 20.0), (900, 1900));
    let zoom_contour = zero_contour(zx, zt, (600, 300));
    let (w, h) = (820usize, 880usize);
    let mut rgb = vec![255u8; w * h * 3];
    {
        crate::canvas::ensure_font();
        let root =
            crate::text::TextBackend(BitMapBackend::with_buffer(&mut rgb, (w as u32, h as u32)))
                .into_drawing_area();
        let (left, _) = root.split_horizontally(w as u32 - 150);
        let (top, bottom) = left.split_vertically(560);
        fig1_panel(
            &top,
            "Fig. 1: Preetham zenith luminance Yz (eq. 1), negative in red",
            (0.0, 90.0),
            (1.0, 20.0),
            (0.5, 0.1),
            &scale,
            &contour,
            Some(FIG1_ZOOM),
        )
        .map_err(|e| RenderError::at(&png, e))?;
        fig1_panel(
            &bottom,
            "enlarged: T 1..1.3, theta_s 0..30 deg (the box above)",
            zx,
            zt,
            (zdx, zdt),
            &scale,
            &zoom_contour,
            None,
        )
        .map_err(|e| RenderError::at(&png, e))?;
        root.present().map_err(|e| RenderError::at(&png, e))?;
    }
    let mut canvas = Canvas {
        width: w,
        height: h,
        rgb,
    };
    skymap::colour_bar(
        &mut canvas,
        w as i64 - 130,
        60,
        22,
        380,
        &scale,
        Quantity::Luminance,
    );
    canvas.save_png(&png)?;
    table.save(&csv)?;
    Ok(Figure {
        id: "fig1".into(),
        title: "Fig. 1: Preetham zenith luminance".into(),
        image: png,
        files: vec![csv.clone()],
        caption: format!(
            "Zenith luminance Yz of Preetham et al. (1999), eqs. (1)-(2) of the review, in cd/m^2 \
             (paper coefficients), over sun zenith 0..90 deg (step 0.5) and turbidity 1..20 \
             (step 0.1). Logarithmic decade scale; negative values in red ({negative} of {} grid \
             cells); the black line is the zero contour Yz = 0 (sign changes refined by bisection, \
             drawn one pixel wide). The lower panel enlarges T 1..1.3 at theta_s 0..30 deg (steps \
             0.0025 and 0.25), where the review's low-turbidity negative region (T <= 1.1, \
             theta_s <= 12.5 deg) lies: {} of its {} cells are negative. The model was fitted for \
             T = 2..6 only.",
            nx * ny,
            zoom_negative.0,
            zoom_negative.1
        ),
        size: (w, h),
        diagnostics: vec![],
        warnings: table.warning(&csv, "").into_iter().collect(),
        table_html: None,
    })
}

// ---------------------------------------------------------------------------------------------
// Fig. 3: a cut through the solar vertical.

fn fig3(out: &Path, opts: &FigureOptions) -> Result<Figure, RenderError> {
    let stem = "fig3-solar-vertical-cut";
    let (png, svg, csv) = (
        out.join(format!("{stem}.png")),
        out.join(format!("{stem}.svg")),
        out.join(format!("{stem}.csv")),
    );
    let sz = opts.cut_sun_zenith_deg;
    let t = opts.cut_turbidity;
    let s = sun(sz);
    let pr = preetham(t, PerezForm::Original).at(s);
    let (lo, hi) = opts.cie_dv_ev;
    let cmax = cie(12, ZenithSource::DiffuseRatio(hi)).at(s);
    let cmin = cie(12, ZenithSource::DiffuseRatio(lo)).at(s);
    // The physical sky at the same turbidity (aod = (T - 1) tau_Rayleigh(550 nm)), solved for
    // this one sun.
    let al = opts.hosek_albedo;
    let phys_label = format!("physical T = {t}");
    let phys = Model::parse(&format!("physical:T={t},albedo={al}"))
        .and_then(|m| m.sky(s))
        .map_err(|e| RenderError {
            message: format!("fig3 ({phys_label}): {e}"),
        })?;
    let mut table = CsvTable::new(&[
        "angle_deg",
        "zenith_deg",
        "azimuth_from_sun_deg",
        "preetham_cd_m2",
        "cie12_max_cd_m2",
        "cie12_min_cd_m2",
        "preetham_over_cie12_max_ratio",
        "preetham_over_cie12_min_ratio",
        "physical_cd_m2",
    ]);
    let mut lines: [Vec<(f64, f64)>; 6] = Default::default();
    let mut log = DiagnosticLog::new();
    log.extend(pr.diagnostics());
    let mut phys_log = DiagnosticLog::new();
    phys_log.extend(phys.diagnostics());
    let mut cie_log = DiagnosticLog::new();
    for dv_ev in [hi, lo] {
        if let Ok(sky) = Model::Cie(cie(12, ZenithSource::DiffuseRatio(dv_ev))).sky(s) {
            cie_log.extend(sky.diagnostics());
        }
    }
    for k in 0..=360 {
        let a = -90.0 + 0.5 * k as f64;
        let d = vertical_direction(a);
        let p = pr.sample(&d).luminance.unwrap_or(f64::NAN);
        let mx = cmax.sample(&d).luminance.unwrap_or(f64::NAN);
        let mn = cmin.sample(&d).luminance.unwrap_or(f64::NAN);
        let ps = phys.sample(&d);
        let ph = ps.luminance.unwrap_or(f64::NAN);
        log.extend(skylum::diagnostics::check_sample(
            "preetham",
            &d,
            &pr.sample(&d),
        ));
        phys_log.extend(skylum::diagnostics::check_sample("physical", &d, &ps));
        table.row(&[
            V::F(a),
            V::F(a.abs()),
            V::F(if a < 0.0 { 180.0 } else { 0.0 }),
            V::F(p),
            V::F(mx),
            V::F(mn),
            V::F(p / mx),
            V::F(p / mn),
            V::F(ph),
        ]);
        for (l, v) in lines
            .iter_mut()
            .zip([p, mx, mn, 10.0 * p / mx, 10.0 * p / mn, ph])
        {
            l.push((a, v));
        }
    }
    let [lp, lmax, lmin, rmax, rmin, lphys] = lines;
    let plot = LinePlot {
        title: format!(
            "Fig. 3: solar vertical, Preetham T = {t} vs CIE type 12 and the physical sky, sun \
             zenith {sz} deg"
        ),
        x_label:
            "angle from the zenith along the solar vertical [deg] (negative: away from the sun)"
                .into(),
        y_label: "luminance [cd/m^2]; ratio x 10".into(),
        log_y: true,
        x_range: Some((-90.0, 90.0)),
        series: vec![
            Series {
                name: format!("Preetham T = {t}"),
                points: lp,
                colour: [0, 0, 0],
                dashed: false,
            },
            Series {
                name: format!("CIE 12 maximum (Dv/Ev = {hi})"),
                points: lmax,
                colour: [210, 30, 30],
                dashed: false,
            },
            Series {
                name: format!("CIE 12 minimum (Dv/Ev = {lo})"),
                points: lmin,
                colour: [30, 150, 30],
                dashed: false,
            },
            Series {
                name: phys_label.clone(),
                points: lphys,
                colour: [150, 60, 200],
                dashed: false,
            },
            Series {
                name: "Preetham / CIE max x 10".into(),
                points: rmax,
                colour: [210, 30, 30],
                dashed: true,
            },
            Series {
                name: "Preetham / CIE min x 10".into(),
                points: rmin,
                colour: [30, 150, 30],
                dashed: true,
            },
        ],
    };
    let mut plot = plot;
    let mut measured_note = String::new();
    if let Some(scan) = crate::measured_maps::nearest_scan(&opts.measured, sz) {
        let pts = crate::measured_maps::measured_cut_points(scan);
        let msz = scan
            .sun
            .map(|s| s.zenith().to_degrees())
            .unwrap_or(f64::NAN);
        measured_note = format!(
            " Blue: the measured scan {} (sun zenith {msz:.2} deg), its {} samples within {} deg of \
             azimuth of the solar vertical.",
            scan.name,
            pts.len(),
            crate::measured_maps::CUT_TOLERANCE_DEG
        );
        plot.series.push(Series {
            name: format!("measured {} (sun zenith {msz:.1} deg)", scan.name),
            points: pts,
            colour: [30, 60, 220],
            dashed: false,
        });
    }
    let size = (900u32, 560u32);
    plot.save_png(&png, size)?;
    plot.save_svg(&svg, size)?;
    table.save(&csv)?;
    let why = format!(
        " (the CIE 12 zenith luminance from Kittler & Darula eq. 12 at sun zenith {sz} deg is {} \
         cd/m^2, so the ratios to it are not finite)",
        cmax.zenith_luminance().unwrap_or(f64::NAN)
    );
    let warnings: Vec<String> = table.warning(&csv, &why).into_iter().collect();
    let mut diags = DiagLines::default();
    diags.add(&format!("Preetham T = {t}"), sz, &log);
    diags.add("CIE 12", sz, &cie_log);
    diags.add(&phys_label, sz, &phys_log);
    Ok(Figure {
        id: "fig3".into(),
        title: "Fig. 3: a cut through the solar vertical".into(),
        image: png,
        files: vec![svg, csv],
        caption: format!(
            "Luminance along the solar vertical (sun on the right, at +{sz} deg) for a very clear \
             sky: Preetham T = {t} (black), and CIE type 12 with its zenith luminance from \
             Kittler & Darula eq. 12 at Dv/Ev = {hi} (red, maximum) and {lo} (green, minimum); \
             purple: skylum's physical sky at the same turbidity (aerosol optical depth at 550 \
             nm (T - 1) times Rayleigh's, ground albedo {al} (--hosek-albedo), multiple \
             scattering solved to convergence for this sun), beyond the review; \
             dashed: Preetham / CIE x 10. Options: --cut-turbidity {t}, --cut-sun-zenith {sz}, \
             --cie-dv-ev {lo}..{hi}. {KD06_NOTE} Log scale; step 0.5 deg.{measured_note}"
        ),
        size: (size.0 as usize, size.1 as usize),
        diagnostics: diags.lines(),
        warnings,
        table_html: None,
    })
}

// ---------------------------------------------------------------------------------------------
// Sheets: Figs. 4-7 and the model sheets.

struct SheetSpec {
    id: &'static str,
    stem: &'static str,
    title: String,
    caption: String,
    quantity: Quantity,
    row_labels: Vec<String>,
    /// What the halves of a split circle show (upper, lower), for diagnostics and the CSV.
    half_labels: (String, String),
    /// Per row: (upper model, lower model), evaluated at each sun zenith.
    rows: Vec<(Model, Option<Model>)>,
}

/// A sheet computed but not yet drawn (its colour scale is chosen over its group).
struct SheetData {
    spec: SheetSpec,
    sheet: Sheet,
    table: CsvTable,
    diagnostics: Vec<String>,
}

fn compute_sheet(
    opts: &FigureOptions,
    spec: SheetSpec,
    tick: &(dyn Fn() + Sync),
) -> Result<SheetData, RenderError> {
    let g = grid(opts);
    let dirs = csv_directions();
    let mut table = CsvTable::new(&[
        "row",
        "sun_zenith_deg",
        "half",
        "model",
        "zenith_deg",
        "azimuth_from_sun_deg",
        "luminance_cd_m2",
        "relative_to_zenith_ratio",
    ]);
    let mut diags = DiagLines::default();
    let mut cells = Vec::new();
    for (label, (upper, lower)) in spec.row_labels.iter().zip(&spec.rows) {
        let mut row = Vec::new();
        for &sz in &opts.sun_zeniths_deg {
            let mut fields: Vec<ValueField> = Vec::new();
            for (half, m) in [
                (&spec.half_labels.0, Some(upper)),
                (&spec.half_labels.1, lower.as_ref()),
            ] {
                let Some(m) = m else { continue };
                let sky: Sky = m.sky(sun(sz)).map_err(|e| RenderError {
                    message: format!("{} ({label}, sun zenith {sz} deg): {e}", spec.id),
                })?;
                let spec_text = m.spec();
                for d in &dirs {
                    let smp = sky.sample(d);
                    table.row(&[
                        V::S(label),
                        V::F(sz),
                        V::S(half),
                        V::S(&spec_text),
                        V::F(d.zenith().to_degrees().round()),
                        V::F(d.azimuth().to_degrees().round()),
                        V::O(smp.luminance),
                        V::F(smp.relative),
                    ]);
                }
                let field: GridField = skymap::evaluate(&sky, g);
                let sky_name = if lower.is_some() {
                    format!("{label}, {half}")
                } else {
                    label.clone()
                };
                diags.add(&sky_name, sz, &field.diagnostics);
                fields.push(ValueField::of(&field, spec.quantity));
                tick();
            }
            let lower_f = if fields.len() > 1 { fields.pop() } else { None };
            let Some(upper_f) = fields.pop() else {
                continue;
            };
            row.push(Cell {
                upper: upper_f,
                lower: lower_f,
            });
        }
        cells.push(row);
    }
    let sheet = Sheet {
        title: spec.title.clone(),
        row_labels: spec.row_labels.clone(),
        column_labels: opts
            .sun_zeniths_deg
            .iter()
            .map(|z| format!("theta_s = {z}"))
            .collect(),
        cells,
        quantity: spec.quantity,
    };
    Ok(SheetData {
        spec,
        sheet,
        table,
        diagnostics: diags.lines(),
    })
}

/// Draws a group of sheets with one colour scale, the smallest that holds every value of all
/// of them (so that the same colour means the same value on every sheet of the group).
fn finish_group<const N: usize>(
    out: &Path,
    opts: &FigureOptions,
    group: [Result<SheetData, RenderError>; N],
    what: &str,
) -> Result<[Figure; N], RenderError> {
    let mut data = Vec::with_capacity(N);
    for d in group {
        data.push(d?);
    }
    let scale = Sheet::common_scale(data.iter().map(|d| &d.sheet));
    let members: Vec<String> = data.iter().map(|d| d.spec.id.to_string()).collect();
    let figs = data
        .into_iter()
        .map(|d| finish_sheet(out, opts, d, &scale, what, &members))
        .collect::<Result<Vec<_>, _>>()?;
    figs.try_into()
        .map_err(|_| RenderError::at(out, "sheet group of the wrong size"))
}

fn finish_sheet(
    out: &Path,
    opts: &FigureOptions,
    mut data: SheetData,
    scale: &DecadeScale,
    what: &str,
    members: &[String],
) -> Result<Figure, RenderError> {
    let spec = data.spec;
    let png = out.join(format!("{}.png", spec.stem));
    let csv = out.join(format!("{}.csv", spec.stem));
    let (canvas, counts): (Canvas, MapCounts) = data.sheet.draw(scale);
    canvas.save_png(&png)?;
    data.table.save(&csv)?;
    Ok(Figure {
        id: spec.id.into(),
        title: spec.title,
        image: png,
        files: vec![csv.clone()],
        caption: format!(
            "{} {} projection, sun on the right horizon, looking up; circles {} px; columns: sun \
             zenith {} deg; logarithmic decade scale {} from 10^{} to 10^{}, the one scale of \
             every {what} sheet ({}), so equal colours are equal values across them; {}. The CSV \
             holds every circle's values at zenith 0..90 deg step 5 and azimuth from the sun \
             0..180 deg step 10.",
            spec.caption,
            opts.projection.name(),
            opts.circle_px,
            fmt_list(&opts.sun_zeniths_deg),
            spec.quantity.unit(),
            scale.lo,
            scale.hi,
            members.join(", "),
            counts.caption()
        ),
        size: (canvas.width, canvas.height),
        diagnostics: data.diagnostics,
        warnings: data.table.warning(&csv, "").into_iter().collect(),
        table_html: None,
    })
}

fn cie_row_label(t: &CieType) -> String {
    format!("type {} ({})", t.number, t.group_label())
}

fn fig4_spec() -> SheetSpec {
    let types = &skylum::models::cie::CIE_TYPES;
    SheetSpec {
        id: "fig4",
        stem: "fig4-cie-relative",
        title: "Fig. 4: the 16 CIE 2003 standard general skies, relative luminance".into(),
        caption: "Relative luminance (percent of the zenith) of the 16 CIE 2003 / ISO 15469 \
                  standard general skies, one row per type (16: Moon & Spencer)."
            .into(),
        quantity: Quantity::RelativePercent,
        row_labels: types.iter().map(cie_row_label).collect(),
        half_labels: ("whole".into(), String::new()),
        rows: types
            .iter()
            .map(|t| (Model::Cie(cie(t.number, ZenithSource::Relative)), None))
            .collect(),
    }
}

fn fig5_spec(opts: &FigureOptions) -> SheetSpec {
    let types = &skylum::models::cie::CIE_TYPES[..15];
    let (lo, hi) = opts.cie_dv_ev;
    SheetSpec {
        id: "fig5",
        stem: "fig5-cie-absolute",
        title: format!(
            "Fig. 5: CIE skies 1-15, absolute luminance (upper: Dv/Ev = {hi}, lower: {lo})"
        ),
        caption: format!(
            "Absolute luminance (cd/m^2) of CIE types 1-15; the zenith luminance is Kittler & \
             Darula's eq. 12 with Dv/Ev = {hi} in each upper half (maximum) and {lo} in each \
             lower half (minimum) (option --cie-dv-ev {lo}..{hi}). {KD06_NOTE} Several of the \
             eq. 12 coefficients are themselves not sourced, see `skylum cie-types`."
        ),
        quantity: Quantity::Luminance,
        row_labels: types.iter().map(cie_row_label).collect(),
        half_labels: (
            format!("upper half (Dv/Ev = {hi})"),
            format!("lower half (Dv/Ev = {lo})"),
        ),
        rows: types
            .iter()
            .map(|t| {
                (
                    Model::Cie(cie(t.number, ZenithSource::DiffuseRatio(hi))),
                    Some(Model::Cie(cie(t.number, ZenithSource::DiffuseRatio(lo)))),
                )
            })
            .collect(),
    }
}

fn fig67_spec(opts: &FigureOptions, absolute: bool) -> SheetSpec {
    let (id, stem, what, quantity) = if absolute {
        (
            "fig7",
            "fig7-preetham-absolute",
            "absolute luminance (cd/m^2)",
            Quantity::Luminance,
        )
    } else {
        (
            "fig6",
            "fig6-preetham-relative",
            "relative luminance (percent of the zenith)",
            Quantity::RelativePercent,
        )
    };
    SheetSpec {
        id,
        stem,
        title: format!(
            "Fig. {}: Preetham, {what}; upper eq. (4), lower eq. (5)",
            if absolute { 7 } else { 6 }
        ),
        caption: format!(
            "Preetham et al. (1999) {what}, one row per turbidity T = {} (paper coefficients); \
             each upper half uses the Perez function eq. (4) as published, each lower half the \
             review's trial variant with the CIE form eq. (5).",
            fmt_list(&opts.turbidities)
        ),
        quantity,
        row_labels: opts
            .turbidities
            .iter()
            .map(|t| format!("T = {t}"))
            .collect(),
        half_labels: (
            "upper half (eq. 4)".into(),
            "lower half (eq. 5, CIE form)".into(),
        ),
        rows: opts
            .turbidities
            .iter()
            .map(|&t| {
                (
                    Model::Preetham(preetham(t, PerezForm::Original)),
                    Some(Model::Preetham(preetham(t, PerezForm::Cie2003))),
                )
            })
            .collect(),
    }
}

// ---------------------------------------------------------------------------------------------
// Beyond the review: Preetham, Hosek-Wilkie and the CIE clear sky side by side.

/// The rows of the model sheets, `(label, model)`: one more model is one more entry here (its
/// count goes into [`models_sheet_sizes`] through this same list). A model that cannot be built
/// (e.g. Hosek-Wilkie without the `hosek` feature) is left out with a note.
fn models_rows(opts: &FigureOptions, absolute: bool) -> (Vec<(String, Model)>, String) {
    let t = opts.models_turbidity;
    let al = opts.hosek_albedo;
    let (lo, hi) = opts.cie_dv_ev;
    let mut rows: Vec<(String, Model)> = vec![(
        format!("Preetham T = {t}"),
        Model::Preetham(preetham(t, PerezForm::Original)),
    )];
    let mut note = String::new();
    match Model::parse(&format!("hosek:T={t},albedo={al}")) {
        Ok(m) => rows.push((format!("Hosek-Wilkie T = {t}"), m)),
        Err(e) => note = format!(" Hosek-Wilkie is not shown: {e}."),
    }
    match Model::parse(&format!("physical:T={t},albedo={al}")) {
        Ok(m) => rows.push((format!("physical T = {t}"), m)),
        Err(e) => note.push_str(&format!(" The physical sky is not shown: {e}.")),
    }
    if absolute {
        rows.push((
            format!("CIE 12, Dv/Ev {hi}"),
            Model::Cie(cie(12, ZenithSource::DiffuseRatio(hi))),
        ));
        rows.push((
            format!("CIE 12, Dv/Ev {lo}"),
            Model::Cie(cie(12, ZenithSource::DiffuseRatio(lo))),
        ));
        rows.push((
            format!("CIE 13, Dv/Ev {hi}"),
            Model::Cie(cie(13, ZenithSource::DiffuseRatio(hi))),
        ));
    } else {
        rows.push((
            "CIE 12 (V-4)".into(),
            Model::Cie(cie(12, ZenithSource::Relative)),
        ));
        rows.push((
            "CIE 13 (V-5)".into(),
            Model::Cie(cie(13, ZenithSource::Relative)),
        ));
    }
    (rows, note)
}

/// The sheet with the tables of each physical atmosphere in it precomputed once
/// ([`skylum::models::physical::Physical::precompute`]) and kept in `memo` for the next sheet:
/// one precomputation for every sun of both model sheets instead of a solve per sun.
fn with_physical_tables(
    mut spec: SheetSpec,
    memo: &mut Vec<Arc<Tables>>,
) -> Result<SheetSpec, RenderError> {
    for (m, _) in &mut spec.rows {
        let Model::Physical(p) = m else { continue };
        if p.has_tables() {
            continue;
        }
        let key = p.table_key();
        let tables = match memo.iter().find(|t| t.key() == key) {
            Some(t) => t.clone(),
            None => {
                let t = Arc::new(p.precompute(&mut |_, _| {}));
                memo.push(t.clone());
                t
            }
        };
        *p = p.clone().with_tables(tables).map_err(|e| RenderError {
            message: format!("{}: {e}", spec.id),
        })?;
    }
    Ok(spec)
}

/// Rows of the relative and the absolute model sheet.
fn models_sheet_sizes() -> (usize, usize) {
    let o = FigureOptions::default();
    (
        models_rows(&o, false).0.len(),
        models_rows(&o, true).0.len(),
    )
}

fn models_spec(opts: &FigureOptions, absolute: bool) -> SheetSpec {
    let t = opts.models_turbidity;
    let al = opts.hosek_albedo;
    let (lo, hi) = opts.cie_dv_ev;
    let (rows, note) = models_rows(opts, absolute);
    let (id, stem, quantity, what) = if absolute {
        (
            "models-absolute",
            "models-absolute",
            Quantity::Luminance,
            "absolute luminance (cd/m^2)",
        )
    } else {
        (
            "models-relative",
            "models-relative",
            Quantity::RelativePercent,
            "relative luminance (percent of the zenith)",
        )
    };
    SheetSpec {
        id,
        stem,
        title: format!("Preetham, Hosek-Wilkie, the physical sky and the CIE clear skies, {what}"),
        caption: format!(
            "Beyond the review: the model that replaced Preetham's in rendering (Hosek & \
             Wilkie 2012, built to answer the review's findings; RGB data of the hw-skymodel \
             crate, luminance = 683 x Rec. 709 Y) and skylum's physically based spectral sky \
             (multiple scattering solved to convergence, its aerosol optical depth at 550 nm \
             (T - 1) times Rayleigh's, other parameters at their defaults, its tables \
             precomputed once for all suns) next to Preetham at the same turbidity T = {t} \
             (option --models-turbidity; ground albedo {al} for Hosek-Wilkie and the physical \
             sky, --hosek-albedo) and the CIE clear skies 12 and 13{}.{note}",
            if absolute {
                format!(" with Kittler & Darula eq. 12 at Dv/Ev = {lo}..{hi}")
            } else {
                String::new()
            }
        ),
        quantity,
        row_labels: rows.iter().map(|(l, _)| l.clone()).collect(),
        half_labels: ("whole".into(), String::new()),
        rows: rows.into_iter().map(|(_, m)| (m, None)).collect(),
    }
}

// ---------------------------------------------------------------------------------------------
// The table of section 6.

fn table6(out: &Path, opts: &FigureOptions) -> Result<Figure, RenderError> {
    let csv = out.join("table6-preetham-cie-ratio.csv");
    let png = out.join("table6-preetham-cie-ratio.png");
    let svg = out.join("table6-preetham-cie-ratio.svg");
    let (lo, hi) = opts.cie_dv_ev;
    let pairs = [(10.0, 6u8, "> 2"), (5.0, 7, ">~ 1"), (2.9, 10, "<~ 1.25")];
    let q = Quadrature {
        zenith_panels: 12,
        azimuth_steps: 180,
    };
    let mut table = CsvTable::new(&[
        "turbidity",
        "cie_type",
        "sun_zenith_deg",
        "mean_preetham_over_cie_max_ratio",
        "mean_preetham_over_cie_min_ratio",
        "zenith_preetham_over_cie_max_ratio",
        "zenith_preetham_over_cie_min_ratio",
    ]);
    let mut series = Vec::new();
    let mut summary = Vec::new();
    let colours = [[200, 30, 30], [30, 110, 200], [30, 150, 30]];
    for ((t, ty, review), colour) in pairs.iter().zip(colours) {
        let (mut pmax, mut pmin) = (Vec::new(), Vec::new());
        let (mut all_max, mut all_min) = (Vec::new(), Vec::new());
        for &sz in &opts.table_sun_zeniths_deg {
            let s = sun(sz);
            let p = preetham(*t, PerezForm::Original).at(s);
            let cmax = cie(*ty, ZenithSource::DiffuseRatio(hi)).at(s);
            let cmin = cie(*ty, ZenithSource::DiffuseRatio(lo)).at(s);
            // Solid-angle weighted mean of Y_Pr / Y_CIE over the hemisphere:
            // int ratio d omega / 2 pi, with d omega = sin Z dZ d alpha; the quadrature weighs by
            // cos Z, so divide it out.
            let mean = |c: &skylum::models::cie::CieSky| {
                q.cos_weighted(0.0, |z, a| {
                    let d = SkyDirection::new(z, a).expect("node");
                    let r = p.sample(&d).luminance.unwrap_or(f64::NAN)
                        / c.sample(&d).luminance.unwrap_or(f64::NAN);
                    r / z.cos().max(1e-12)
                }) / std::f64::consts::TAU
            };
            let (mmax, mmin) = (mean(&cmax), mean(&cmin));
            let z = |c: &skylum::models::cie::CieSky| {
                p.zenith_luminance() / c.zenith_luminance().unwrap_or(f64::NAN)
            };
            table.row(&[
                V::F(*t),
                V::F(f64::from(*ty)),
                V::F(sz),
                V::F(mmax),
                V::F(mmin),
                V::F(z(&cmax)),
                V::F(z(&cmin)),
            ]);
            pmax.push((sz, mmax));
            pmin.push((sz, mmin));
            all_max.push(mmax);
            all_min.push(mmin);
        }
        let range = |v: &[f64]| {
            let (a, b) = v
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
                    (a.min(*x), b.max(*x))
                });
            format!("{a:.2}..{b:.2}")
        };
        summary.push(format!(
            "<tr><td>{t}</td><td>{ty}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
            html_escape(review),
            range(&all_max),
            range(&all_min)
        ));
        series.push(Series {
            name: format!("T = {t} / type {ty}, vs CIE max"),
            points: pmax,
            colour,
            dashed: false,
        });
        series.push(Series {
            name: format!("T = {t} / type {ty}, vs CIE min"),
            points: pmin,
            colour,
            dashed: true,
        });
    }
    let plot = LinePlot {
        title: "Section 6: Preetham / CIE luminance ratio, hemisphere mean".into(),
        x_label: "sun zenith angle [deg]".into(),
        y_label: "solid-angle weighted mean of Y_Pr / Y_CIE".into(),
        log_y: true,
        x_range: None,
        series,
    };
    plot.save_png(&png, (900, 520))?;
    plot.save_svg(&svg, (900, 520))?;
    table.save(&csv)?;
    Ok(Figure {
        id: "table6".into(),
        title: "Table of section 6: Preetham / CIE luminance ratio".into(),
        image: png,
        files: vec![svg, csv.clone()],
        caption: format!(
            "The review's comparison of Preetham with CIE skies of similar shape: (T = 10, type 6), \
             (T = 5, type 7), (T = 2.9, type 10) over sun zenith {} deg. Statistic: for each sun \
             angle, the solid-angle weighted mean over the hemisphere of Y_Preetham / Y_CIE \
             (Gauss-Legendre x trapezoid quadrature, 96 x 180 nodes), against the CIE sky with \
             Kittler & Darula eq. 12 at Dv/Ev = {hi} (max) and {lo} (min). {KD06_NOTE} With \
             the Dv/Ev = {hi} end of the band the ratios for (T = 10, type 6) stay below the \
             review's \"> 2\": its own values came from that unavailable table.",
            fmt_list(&opts.table_sun_zeniths_deg),
        ),
        table_html: Some(format!(
            "<table><tr><th>T</th><th>CIE type</th><th>review</th><th>range of mean ratio vs \
             max</th><th>vs min</th></tr>{}</table>",
            summary.join("")
        )),
        size: (900, 520),
        diagnostics: vec![],
        warnings: table.warning(&csv, "").into_iter().collect(),
    })
}

// ---------------------------------------------------------------------------------------------
// index.html

fn html_escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

fn write_index(out: &Path, opts: &FigureOptions, figs: &[Figure]) -> Result<(), RenderError> {
    let mut h = String::from(
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\
         <title>skylum: the figures of A Critical Review of the Preetham Skylight Model</title>\
         <style>body{font-family:sans-serif;max-width:1100px;margin:2em auto;padding:0 1em;color:#222}\
         figure{margin:2em 0;border-top:1px solid #ccc;padding-top:1em}img{max-width:100%;height:auto}\
         figcaption{margin-top:.5em;line-height:1.4}table{border-collapse:collapse;margin:.5em 0}\
         td,th{border:1px solid #bbb;padding:2px 8px}.diag{color:#8a4b00;font-size:90%}</style>\
         </head><body>\n<h1>The figures of <i>A Critical Review of the Preetham Skylight Model</i></h1>\n",
    );
    let _ = writeln!(
        h,
        "<p>Regenerated by skylum {} (Zotti, Wilkie &amp; Purgathofer, WSCG 2007). Options: sun \
         zenith columns {} deg; turbidity rows {}; circles {} px in {} projection; Fig. 3 at T = {} \
         and sun zenith {} deg; CIE absolute band Kittler &amp; Darula eq. 12 with Dv/Ev = {}..{}.</p>",
        env!("CARGO_PKG_VERSION"),
        fmt_list(&opts.sun_zeniths_deg),
        fmt_list(&opts.turbidities),
        opts.circle_px,
        opts.projection.name(),
        opts.cut_turbidity,
        opts.cut_sun_zenith_deg,
        opts.cie_dv_ev.0,
        opts.cie_dv_ev.1
    );
    if !figs.iter().any(|f| f.id == "fig2") {
        let _ = writeln!(
            h,
            "<p id=\"fig2-skipped\" class=\"diag\">Fig. 2 (measured skies) and the measured line \
             of Fig. 3 are not drawn: no measured skies were given. The review's measurements are \
             not public; the measured clear skies of Kider et al. 2014 are (spectral sky \
             radiance, Cornell University, Apache-2.0: https://github.com/spectralskylight/\
             sky-measurements-2014). Download a capture, e.g. \
             data/2013-05-27/RADIANCE/2013-05-27___12.00.00.7z, extract it (<code>7z x</code>) \
             and run <code>skylum figures --out DIR --measured PATH</code> with the capture \
             folder, or a folder of capture folders, as PATH.</p>"
        );
    }
    for f in figs {
        let _ = writeln!(
            h,
            "<figure id=\"{}\"><h2>{}</h2><img src=\"{}\" width=\"{}\" height=\"{}\" alt=\"{}\">\
             <figcaption>{} Files: {}.",
            f.id,
            html_escape(&f.title),
            file_name(&f.image),
            f.size.0,
            f.size.1,
            html_escape(&f.title),
            html_escape(&f.caption),
            f.files
                .iter()
                .map(|p| format!("<a href=\"{0}\">{0}</a>", file_name(p)))
                .collect::<Vec<_>>()
                .join(", ")
        );
        if let Some(t) = &f.table_html {
            h.push_str(t);
        }
        if !f.warnings.is_empty() {
            let _ = writeln!(h, "<div class=\"diag\">Warnings:<ul>");
            for d in &f.warnings {
                let _ = writeln!(h, "<li>{}</li>", html_escape(d));
            }
            let _ = writeln!(h, "</ul></div>");
        }
        if !f.diagnostics.is_empty() {
            let _ = writeln!(h, "<div class=\"diag\">Model diagnostics:<ul>");
            for d in &f.diagnostics {
                let _ = writeln!(h, "<li>{}</li>", html_escape(d));
            }
            let _ = writeln!(h, "</ul></div>");
        }
        let _ = writeln!(h, "</figcaption></figure>");
    }
    h.push_str("</body></html>\n");
    save_text(&out.join("index.html"), &h)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let d =
            std::env::temp_dir().join(format!("skylum-figures-unit-{name}-{}", std::process::id()));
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
            let s = Stage::new(&d).unwrap();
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
        let s = Stage::new(&d).unwrap();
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
            drop(Stage::new(&d).unwrap());
            assert!(!stale.exists());
        }
        std::fs::remove_dir_all(d).unwrap();
    }
}
