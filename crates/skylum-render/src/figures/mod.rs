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
    let stage = new_stage(out)?;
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

/// Prefix of the figures' staging folders inside the output folder ([`crate::stage::Stage`]).
pub const STAGE_PREFIX: &str = ".skylum-figures-";

/// The figures' staging folder in `out`.
fn new_stage(out: &Path) -> Result<crate::stage::Stage, RenderError> {
    crate::stage::Stage::new(out, STAGE_PREFIX)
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

mod fig1;
mod fig3;
mod index;
mod sheets;
mod table6;

use fig1::*;
use fig3::*;
use index::*;
use sheets::*;
use table6::*;

#[cfg(test)]
mod tests;
