//! A year of skies as a sky matrix: one column per time step of a weather file, one row per
//! sky patch, as Radiance's `gendaymtx` makes it, so that `dctimestep` and `rmtxop` can multiply
//! it with a daylight-coefficient matrix.
//!
//! For each record ([`sky_matrix`]):
//!
//! 1. **The sun** at the record's instant ([`super::WeatherRecord::hour`]), by Radiance's own
//!    formulas ([`super::radiance_sun`], default) or NREL SPA ([`SolarPosition::Spa`]).
//! 2. **Night**: `dni + dhi <= 1e-4` (or the illuminances) gives a zero column, as in
//!    `gendaymtx`. A record without irradiance or illuminance gives a zero column too. Both are
//!    counted in the diagnostics, never NaN.
//! 3. **The Perez sky's indices** from `dni`, `dhi`, the sun zenith angle `Z` and the day of the
//!    year ([`crate::models::perez_allweather`]: clearness, brightness, the diffuse and direct
//!    luminous efficacies of Perez et al. 1990 with the precipitable water of the dew point).
//!    The dew point is the mean of the record's and the two before it, as `gendaymtx` takes it
//!    (11 deg C when the file has none). With [`Clamps::Radiance`] (default) skylum applies
//!    `gendaymtx`'s limits, each counted: `Z` at most 90 deg (the sun below the horizon is put
//!    on it) and at least 3 deg (`altitude >= 87 deg` "to keep the circumsolar region off the
//!    zenith"), clearness in `1..=11.9`, brightness in `0.01..=0.6`, a direct efficacy of at
//!    least 0, and `Delta >= 0.2` for the distribution when `1.065 < epsilon < 2.8`
//!    (`CalcPerezParam`). With [`Clamps::None`] only `Z <= 90 deg` is kept; a record whose
//!    diffuse efficacy or sky the model cannot reproduce (zero diffuse with direct light, a
//!    non-positive efficacy or integral) gets a zero column and a counted diagnostic.
//! 4. **The sky patches**: the mean of the distribution over each patch ([`crate::patches`]),
//!    negative values of the Perez function set to 0 (counted), scaled so that
//!    `sum_i L_i P_i = Dv`, with `P_i` the patch's projected solid angle: the diffuse horizontal
//!    illuminance of the matrix, computed as a daylight-coefficient pipeline computes it, is
//!    the weather file's. (`gendaymtx` samples each patch at its centre and normalises with
//!    `sum_i L_i Omega_i cos theta_i`, which differs from `sum_i L_i P_i` by the factor
//!    `cos(alpha / 2)`: 0.55 % for Tregenza, 0.04 % for MF:4.) Models other than Perez
//!    ([`SkyShape::Model`]) give the distribution; the level still comes from the hour's `Dv`.
//! 5. **The sun into the patches** ([`SunMode::Patches`]), as `gendaymtx` `AddDirect` does: the
//!    direct normal illuminance `Nv` shared among the 4 patches whose centres are nearest the
//!    sun, with weights `1 / (1.002 - cos(angle))`, each share divided by its patch's solid
//!    angle. Or left out ([`SunMode::None`], `gendaymtx -s`).
//! 6. **The ground** (patch 0): `(Dv + Nv sin(altitude)) / pi` times the ground reflectance, as
//!    `gendaymtx` has it (also with the sun left out, not with the sky left out).
//!
//! Units ([`OutputUnits`]): by default Radiance's visible radiance, W m^-2 sr^-1 = luminance /
//! 179 lm/W ([`WHITE_EFFICACY`]), what `gendaymtx` writes; or luminance, cd/m^2; or
//! `gendaymtx -O1`'s solar radiance (the irradiances times 179 lm/W in place of the
//! illuminances). R, G and B are equal unless a sky colour is given (`gendaymtx` multiplies
//! its sky by `0.96 1.004 1.118` unless told `-c 1 1 1`).

use super::radiance_sun::{self, SunAngles};
use super::{day_of_year, Weather};
use crate::angles::Sun;
use crate::diagnostics::{Diagnostic, DiagnosticKind, DiagnosticLog};
use crate::error::Error;
use crate::math::fastmath;
use crate::models::perez_allweather::{
    clearness_bin, coefficients, diffuse_efficacy, direct_efficacy, precipitable_water,
    sky_brightness, sky_clearness, Clamps, DEFAULT_DEW_POINT_C,
};
use crate::models::Model;
use crate::patches::{sky_means, PatchNodes, PatchRule, SkyPatches};
use crate::perez::PerezCoefficients;
use std::f64::consts::{FRAC_PI_2, PI};

mod nodes;

use nodes::*;

/// Radiance's luminous efficacy of white light, lm/W (`WHTEFFICACY` in `color.h`): radiance
/// in Radiance's RGB units is luminance / 179.
pub const WHITE_EFFICACY: f64 = 179.0;

/// Radiance's luminous solar constant, klx (`gendaymtx` `DC_SolarConstantL`), used only in the
/// illuminance-to-irradiance iteration.
const RADIANCE_SOLAR_CONSTANT_KLX: f64 = 127.5;

/// Where the sun's position comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SolarPosition {
    /// Radiance's `sun.c`, as `gendaymtx` (default: the two matrices have the same sun).
    #[default]
    Radiance,
    /// NREL SPA ([`crate::sun`]) with refraction at the site's elevation; the year of the record
    /// (2001, or 2000 when the file has a February 29, for files without one).
    Spa,
}

/// The units of the matrix.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum OutputUnits {
    /// Radiance visible radiance, W m^-2 sr^-1 (luminance / 179 lm/W), as `gendaymtx` writes.
    #[default]
    Radiance,
    /// Luminance, cd/m^2.
    Luminance,
    /// Solar radiance, W m^-2 sr^-1 (`gendaymtx -O1`: `Dv = 179 dhi`, `Nv = 179 dni`).
    Solar,
}

/// The sun in the matrix.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SunMode {
    /// Spread into the 4 nearest patches, as `gendaymtx` does.
    #[default]
    Patches,
    /// Left out (`gendaymtx -s`).
    None,
}

/// The distribution of each hour's sky.
#[derive(Debug, Clone, PartialEq, Default)]
pub enum SkyShape {
    /// The Perez all-weather sky of the hour's irradiances (as `gendaymtx`).
    #[default]
    Perez,
    /// Another model's distribution at the hour's sun, scaled to the hour's `Dv`.
    Model(Model),
}

/// How the Perez patch means are computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Kernel {
    /// Flat vectorised loops over the quadrature nodes, in chunks (default).
    #[default]
    Fast,
    /// The model's own per-direction code ([`crate::models::Sky::sample`] through
    /// [`crate::patches::sky_means`]): the same values, for checks and benchmarks.
    Plain,
}

/// Options of [`sky_matrix`].
#[derive(Debug, Clone, PartialEq)]
pub struct SkyMatrixOptions {
    /// The distribution.
    pub shape: SkyShape,
    /// Whether the sky patches are filled (`false`: `gendaymtx -d`, sun only; the ground is
    /// then zero too).
    pub sky: bool,
    /// The sun.
    pub sun: SunMode,
    /// Units.
    pub units: OutputUnits,
    /// `gendaymtx`'s limits, or none.
    pub clamps: Clamps,
    /// Solar position algorithm.
    pub solar_position: SolarPosition,
    /// Ground reflectance, R, G, B (default 0.2 each, as `gendaymtx -g`).
    pub ground_reflectance: [f64; 3],
    /// Sky colour, R, G, B (default 1 each; `gendaymtx`'s default is `0.96 1.004 1.118`).
    pub sky_colour: [f64; 3],
    /// Sun colour, R, G, B (default 1 each).
    pub sun_colour: [f64; 3],
    /// Records to use, 0-based half-open (`None`: all).
    pub records: Option<std::ops::Range<usize>>,
    /// Fast or plain evaluation of the Perez sky.
    pub kernel: Kernel,
}

impl Default for SkyMatrixOptions {
    fn default() -> Self {
        Self {
            shape: SkyShape::Perez,
            sky: true,
            sun: SunMode::Patches,
            units: OutputUnits::Radiance,
            clamps: Clamps::Radiance,
            solar_position: SolarPosition::Radiance,
            ground_reflectance: [0.2; 3],
            sky_colour: [1.0; 3],
            sun_colour: [1.0; 3],
            records: None,
            kernel: Kernel::Fast,
        }
    }
}

/// What happened to one column.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum HourStatus {
    /// A sky was computed.
    Sky,
    /// Night (`dni + dhi <= 1e-4`): zero.
    Night,
    /// No irradiance or illuminance in the record: zero.
    Missing,
    /// The model cannot reproduce the hour's light: zero.
    Irreproducible,
}

/// One column's source and outcome.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Column {
    /// Line of the record in the weather file.
    pub line: usize,
    /// Month, day, hour of the record.
    pub month: u32,
    /// Day of the month.
    pub day: u32,
    /// Decimal hour of the sun's instant, local standard time.
    pub hour: f64,
    /// The sun (possibly below the horizon).
    pub sun: SunAngles,
    /// Outcome.
    pub status: HourStatus,
    /// Diffuse horizontal illuminance the sky patches hold, lx (0 for a zero column).
    pub dv: f64,
    /// Direct normal illuminance of the sun, lx.
    pub nv: f64,
}

/// A sky matrix: `rows()` patches (the ground first) by `cols()` time steps.
#[derive(Debug, Clone)]
pub struct SkyMatrix {
    patches: SkyPatches,
    /// Grey values of the columns with light, `[slot][patch]`: patch 0 the ground before its
    /// reflectance.
    grey: Vec<f32>,
    /// Each column's slot in `grey`, or [`DARK`] for a column that is zero throughout (night,
    /// no data).
    slot: Vec<u32>,
    /// One column of zeros, what [`SkyMatrix::column_parts`] gives for a dark column.
    zeros: Vec<f32>,
    /// The sun's share per column: up to 4 (patch, value) pairs.
    sun: Vec<[(u32, f32); 4]>,
    columns: Vec<Column>,
    sky_colour: [f32; 3],
    sun_colour: [f32; 3],
    ground: [f32; 3],
    units: OutputUnits,
    /// Findings, one entry per kind with a count and the first record.
    pub diagnostics: DiagnosticLog,
}

impl SkyMatrix {
    /// Number of rows (patches, the ground included).
    pub fn rows(&self) -> usize {
        self.patches.len()
    }

    /// Number of columns (time steps).
    pub fn cols(&self) -> usize {
        self.columns.len()
    }

    /// The patches.
    pub fn patches(&self) -> &SkyPatches {
        &self.patches
    }

    /// The units.
    pub fn units(&self) -> OutputUnits {
        self.units
    }

    /// Each column's record and outcome.
    pub fn columns(&self) -> &[Column] {
        &self.columns
    }

    /// R, G, B of patch `row` at time step `col`.
    #[inline]
    pub fn get(&self, row: usize, col: usize) -> [f32; 3] {
        let g = self.grey_column(col)[row];
        if row == 0 {
            return [g * self.ground[0], g * self.ground[1], g * self.ground[2]];
        }
        let mut s = 0.0f32;
        for &(p, v) in &self.sun[col] {
            if p as usize == row {
                s += v;
            }
        }
        let (a, b) = (self.sky_colour, self.sun_colour);
        [
            g * a[0] + s * b[0],
            g * a[1] + s * b[1],
            g * a[2] + s * b[2],
        ]
    }

    /// The grey values of column `col` (patch 0 the ground before its reflectance, then the
    /// sky without colour and without the sun), the sun's shares `(patch, value)` in it, and
    /// the colours `(sky, sun, ground)`: what [`SkyMatrix::get`] combines.
    pub fn column_parts(&self, col: usize) -> ColumnParts<'_> {
        (
            self.grey_column(col),
            &self.sun[col],
            [self.sky_colour, self.sun_colour, self.ground],
        )
    }

    /// Whether column `col` is zero throughout without being computed (night, or a record
    /// without irradiance or illuminance): what a writer may skip.
    pub fn is_dark(&self, col: usize) -> bool {
        self.slot[col] == DARK
    }

    /// The grey sky value (no sun, no colour) of patch `row` at `col`.
    pub fn sky_value(&self, row: usize, col: usize) -> f32 {
        self.grey_column(col)[row]
    }

    fn grey_column(&self, col: usize) -> &[f32] {
        let n = self.patches.len();
        match self.slot[col] {
            DARK => &self.zeros,
            s => &self.grey[s as usize * n..(s as usize + 1) * n],
        }
    }
}

/// The slot of a dark column ([`SkyMatrix::is_dark`]).
const DARK: u32 = u32::MAX;

/// The record's light, `(direct, diffuse, photometric)` (irradiances, else illuminances), or
/// why its column is zero: [`HourStatus::Missing`] or [`HourStatus::Night`]
/// (`direct + diffuse <= 1e-4`, as `gendaymtx`).
fn light(r: &super::WeatherRecord) -> Result<(f64, f64, bool), HourStatus> {
    let (dir, dif, photometric) = match (r.dni_w_m2, r.dhi_w_m2, r.dnv_lx, r.dhv_lx) {
        (Some(a), Some(b), _, _) => (a, b, false),
        (_, _, Some(a), Some(b)) => (a, b, true),
        _ => return Err(HourStatus::Missing),
    };
    if dir + dif <= 1e-4 {
        return Err(HourStatus::Night);
    }
    Ok((dir, dif, photometric))
}

/// What [`SkyMatrix::column_parts`] gives: grey values, the sun's shares, `[sky, sun, ground]`
/// colours.
pub type ColumnParts<'a> = (&'a [f32], &'a [(u32, f32); 4], [[f32; 3]; 3]);

/// The per-hour inputs after the sequential pass (dew point history, leap day).
struct HourInput {
    day_of_year: u32,
    dew_point_c: f64,
}

/// Counted findings with their first record.
#[derive(Default)]
struct Counts {
    kinds: Vec<(u8, usize, usize)>, // (what, count, first line)
}

const WHAT: [(&str, DiagnosticKind); 10] = [
    ("night: direct + diffuse <= 1e-4, column set to zero", DiagnosticKind::OutsideFittedRange),
    ("no irradiance or illuminance in the record (missing-value markers), column set to zero", DiagnosticKind::NonFinite),
    ("the sun is below the horizon but the record has daylight: the sky of a sun on the horizon (as gendaymtx)", DiagnosticKind::SunNearHorizon),
    ("direct normal irradiance above 20 W/m^2 with the sun below the horizon (gendaymtx: 'unusually bright')", DiagnosticKind::SunNearHorizon),
    ("clamps=radiance: sky clearness, brightness, sun zenith (3..90 deg) or the direct efficacy limited as gendaymtx limits them", DiagnosticKind::OutsideFittedRange),
    ("the Perez function is negative over part of a patch; set to 0 there (gendaymtx sets negative patch centres to 0)", DiagnosticKind::NegativeLuminance),
    ("the model cannot reproduce the hour's light (zero diffuse with direct light, a non-positive luminous efficacy or sky integral, or a sun the model refuses): column set to zero", DiagnosticKind::NegativeFactor),
    ("the sky integrates to zero: uniform sky (as gendaymtx)", DiagnosticKind::NegativeFactor),
    ("negative direct luminous efficacy (Perez et al. 1990 eq. 8): the sun left out", DiagnosticKind::NegativeFactor),
    ("illuminance to irradiance (Radiance CalcSkyParamFromIllum) used: the record has illuminances only", DiagnosticKind::FormulaOutsideRange),
];

impl Counts {
    fn add(&mut self, what: u8, line: usize) {
        self.add_n(what, 1, line);
    }
    /// `n` more of `what`, the first of them at `line`.
    fn add_n(&mut self, what: u8, n: usize, line: usize) {
        match self.kinds.iter_mut().find(|k| k.0 == what) {
            Some(k) => {
                k.1 += n;
                k.2 = k.2.min(line);
            }
            None => self.kinds.push((what, n, line)),
        }
    }
    fn merge(mut self, o: Counts) -> Counts {
        for (w, n, l) in o.kinds {
            self.add_n(w, n, l);
        }
        self
    }
}

/// The sky matrix of a weather file (module docs). `progress` is called with the number of
/// columns finished since its last call (from several threads).
///
/// ```
/// use skylum::patches::SkyPatches;
/// use skylum::weather::{read, sky_matrix::{sky_matrix, SkyMatrixOptions}};
/// let wea = "place Golden\nlatitude 39.74\nlongitude 105.18\ntime_zone 105\n\
///            site_elevation 1829\nweather_data_file_units 1\n6 21 12.5 850 110\n6 22 0.5 0 0\n";
/// let w = read("g.wea", wea).unwrap();
/// let p = SkyPatches::tregenza();
/// let m = sky_matrix(&w, &p, &SkyMatrixOptions::default(), &|_| {}).unwrap();
/// assert_eq!((m.rows(), m.cols()), (146, 2));
/// // The sky patches give back the hour's diffuse illuminance: sum L P = Dv (L in W/m^2/sr x 179).
/// let e: f64 = (1..146).map(|i| m.sky_value(i, 0) as f64 * 179.0 * p.patch(i).projected_solid_angle).sum();
/// assert!((e / m.columns()[0].dv - 1.0).abs() < 1e-5);
/// assert_eq!(m.get(10, 1), [0.0; 3]); // night
/// ```
pub fn sky_matrix(
    weather: &Weather,
    patches: &SkyPatches,
    opts: &SkyMatrixOptions,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<SkyMatrix, Error> {
    for (name, c) in [
        ("ground reflectance", opts.ground_reflectance),
        ("sky colour", opts.sky_colour),
        ("sun colour", opts.sun_colour),
    ] {
        for v in c {
            if !(v.is_finite() && v >= 0.0) {
                return Err(Error::out_of_range(
                    name,
                    v,
                    crate::error::Range::at_least(0.0, ""),
                ));
            }
        }
    }
    let all = 0..weather.records.len();
    let range = opts.records.clone().unwrap_or(all.clone());
    if range.start >= range.end || range.end > weather.records.len() {
        return Err(Error::Invalid {
            parameter: "hours".into(),
            value: format!("{}..{}", range.start + 1, range.end),
            expected: format!(
                "a non-empty range of records within 1..{} (the file has {} records)",
                weather.records.len(),
                weather.records.len()
            ),
        });
    }
    // Sequential pass over the whole file: leap day and the 3-record dew point (gendaymtx).
    let mut inputs = Vec::with_capacity(weather.records.len());
    let mut leap = 0;
    let mut hist: Option<[f64; 2]> = None;
    for r in &weather.records {
        let doy = if r.month == 2 && r.day == 29 {
            leap = 1;
            60
        } else {
            day_of_year(r.month, r.day) + leap
        };
        let td = match r.dew_point_c {
            Some(t) => {
                let h = hist.unwrap_or([t, t]);
                hist = Some([h[1], t]);
                (h[0] + h[1] + t) / 3.0
            }
            None => {
                hist = None;
                DEFAULT_DEW_POINT_C
            }
        };
        inputs.push(HourInput {
            day_of_year: doy,
            dew_point_c: td.clamp(-90.0, 40.0),
        });
    }
    let has_leap = leap == 1;
    let n = patches.len();
    let ncol = range.len();
    let rule = PatchRule::new(patches);
    let ctx = Ctx {
        weather,
        patches,
        rule: &rule,
        opts,
        has_leap,
    };
    // Only the columns with light are stored: a night column is zero throughout.
    let slot: Vec<u32> = {
        let mut next = 0u32;
        range
            .clone()
            .map(|k| {
                if light(&weather.records[k]).is_ok() {
                    next += 1;
                    next - 1
                } else {
                    DARK
                }
            })
            .collect()
    };
    let lit = slot.iter().filter(|&&s| s != DARK).count();
    let mut grey = vec![0f32; n * lit];
    let mut sun = vec![[(0u32, 0f32); 4]; ncol];
    let mut columns = Vec::with_capacity(ncol);
    for k in range.clone() {
        let r = &weather.records[k];
        columns.push(Column {
            line: r.line,
            month: r.month,
            day: r.day,
            hour: r.hour,
            sun: SunAngles {
                altitude: 0.0,
                azimuth: 0.0,
            },
            status: HourStatus::Night,
            dv: 0.0,
            nv: 0.0,
        });
    }
    // Each column's slice of `grey` (empty for a dark column, which `column` leaves alone).
    let mut outs: Vec<&mut [f32]> = Vec::with_capacity(ncol);
    let mut chunks = grey.chunks_mut(n.max(1));
    for &s in &slot {
        outs.push(if s == DARK {
            &mut []
        } else {
            chunks.next().unwrap_or_default()
        });
    }
    type Job<'a, 'b> = (
        (
            (&'b mut &'a mut [f32], &'b mut [(u32, f32); 4]),
            &'b mut Column,
        ),
        usize,
    );
    let work = |scratch: &mut Scratch, (((out, s), col), k): Job| {
        ctx.column(k, &inputs[k], out, s, col, scratch);
        progress(1);
        std::mem::take(&mut scratch.counts)
    };
    #[cfg(feature = "parallel")]
    let counts = {
        use rayon::prelude::*;
        outs.par_iter_mut()
            .zip(sun.par_iter_mut())
            .zip(columns.par_iter_mut())
            .zip(range.clone().into_par_iter())
            .with_min_len(16)
            .map_init(Scratch::default, work)
            .reduce(Counts::default, Counts::merge)
    };
    #[cfg(not(feature = "parallel"))]
    let counts = {
        let mut scratch = Scratch::default();
        outs.iter_mut()
            .zip(sun.iter_mut())
            .zip(columns.iter_mut())
            .zip(range.clone())
            .map(|x| work(&mut scratch, x))
            .fold(Counts::default(), Counts::merge)
    };
    drop(outs);
    let mut diagnostics = DiagnosticLog::new();
    let mut kinds = counts.kinds;
    kinds.sort();
    for (w, count, line) in kinds {
        let (msg, kind) = WHAT[w as usize];
        diagnostics.push(Diagnostic {
            kind,
            model: "daymtx",
            message: format!(
                "{msg}: {count} of {ncol} time steps (first at {}:{line})",
                weather.source
            ),
            direction: None,
        });
    }
    let f = |c: [f64; 3]| c.map(|v| v as f32);
    Ok(SkyMatrix {
        patches: patches.clone(),
        grey,
        slot,
        zeros: vec![0.0; n],
        sun,
        columns,
        sky_colour: f(if opts.sky { opts.sky_colour } else { [0.0; 3] }),
        sun_colour: f(opts.sun_colour),
        ground: f(if opts.sky {
            opts.ground_reflectance
        } else {
            [0.0; 3]
        }),
        units: opts.units,
        diagnostics,
    })
}

struct Ctx<'a> {
    weather: &'a Weather,
    patches: &'a SkyPatches,
    rule: &'a PatchRule,
    opts: &'a SkyMatrixOptions,
    has_leap: bool,
}

impl Ctx<'_> {
    fn sun_at(&self, k: usize, doy: u32) -> SunAngles {
        let r = &self.weather.records[k];
        let s = &self.weather.site;
        if self.opts.solar_position == SolarPosition::Spa {
            if let Some(a) = self.spa(k) {
                return a;
            }
        }
        radiance_sun::position(doy, r.hour, s.latitude_deg, s.longitude_deg, s.time_zone_h)
    }

    fn spa(&self, k: usize) -> Option<SunAngles> {
        use chrono::{Duration, FixedOffset, NaiveDate};
        let r = &self.weather.records[k];
        let s = &self.weather.site;
        let year = r.year.unwrap_or(if self.has_leap { 2000 } else { 2001 });
        let date = NaiveDate::from_ymd_opt(year, r.month, r.day)
            .or_else(|| NaiveDate::from_ymd_opt(2000, r.month, r.day))?;
        let off = FixedOffset::east_opt((s.time_zone_h * 3600.0).round() as i32)?;
        let t = date.and_hms_opt(0, 0, 0)? + Duration::milliseconds((r.hour * 3.6e6) as i64);
        let t = t.and_local_timezone(off).single()?;
        let c = crate::sun::SpaConditions {
            elevation_m: s.elevation_m.clamp(-500.0, 9000.0),
            ..Default::default()
        };
        let p = crate::sun::solar_position(
            s.latitude_deg,
            s.longitude_deg,
            &t,
            crate::sun::SunAlgorithm::Spa,
            &c,
        )
        .ok()?;
        Some(SunAngles {
            altitude: (90.0 - p.zenith_deg).to_radians(),
            azimuth: p.azimuth_deg.to_radians(),
        })
    }

    /// Fills one column; returns nothing, records what happened in `col` and `counts`.
    fn column(
        &self,
        k: usize,
        input: &HourInput,
        out: &mut [f32],
        sun_out: &mut [(u32, f32); 4],
        col: &mut Column,
        scratch: &mut Scratch,
    ) {
        let counts = &mut scratch.counts;
        let r = &self.weather.records[k];
        let line = r.line;
        let radiance = self.opts.clamps == Clamps::Radiance;
        let sun = self.sun_at(k, input.day_of_year);
        col.sun = sun;
        let (dir, dif, photometric) = match light(r) {
            Ok(l) => l,
            Err(status) => {
                col.status = status;
                counts.add(u8::from(status == HourStatus::Missing), line);
                return;
            }
        };
        let alt = sun.altitude;
        let sun_in_sky = alt > -(0.533f64 / 2.0).to_radians();
        if alt <= 0.0 {
            counts.add(2, line);
        }
        if !sun_in_sky
            && dir
                > if photometric {
                    20.0 * WHITE_EFFICACY
                } else {
                    20.0
                }
        {
            counts.add(3, line);
        }
        let mut clamped = false;
        let z = if alt <= 0.0 {
            FRAC_PI_2
        } else if radiance && alt >= 87f64.to_radians() {
            clamped = true;
            3f64.to_radians()
        } else {
            FRAC_PI_2 - alt
        };
        let w = precipitable_water(input.dew_point_c);
        let (eps, delta, dv, mut nv) = if photometric {
            counts.add(9, line);
            let (eps, delta) =
                gendaymtx_indices_from_illuminance(dir, dif, z, input.day_of_year, w);
            (eps, delta, dif, dir)
        } else {
            if dif <= 0.0 && !radiance {
                return self.irreproducible(col, counts, line);
            }
            let mut eps = if dif > 0.0 {
                sky_clearness(dif, dir, z)
            } else {
                f64::INFINITY
            };
            let mut delta = sky_brightness(dif, z, input.day_of_year.min(366) as u16);
            if radiance {
                let (e0, d0) = (eps, delta);
                eps = eps.clamp(1.0, 11.9);
                delta = delta.clamp(0.01, 0.6);
                clamped |= e0 != eps || d0 != delta;
            }
            let bin = clearness_bin(eps);
            let ed = diffuse_efficacy(bin, w, z, delta);
            let mut eb = direct_efficacy(bin, w, z, delta);
            if eb < 0.0 {
                if radiance {
                    clamped = true;
                } else if dir > 0.0 {
                    counts.add(8, line);
                }
                eb = 0.0;
            }
            if (ed.is_nan() || ed <= 0.0) && dif > 0.0 {
                return self.irreproducible(col, counts, line);
            }
            (eps, delta, dif * ed, dir * eb)
        };
        if clamped {
            counts.add(4, line);
        }
        let mut dv = dv;
        if self.opts.units == OutputUnits::Solar && !photometric {
            dv = dif * WHITE_EFFICACY;
            nv = dir * WHITE_EFFICACY;
        }
        let scale = match self.opts.units {
            OutputUnits::Luminance => 1.0,
            _ => 1.0 / WHITE_EFFICACY,
        };
        // Sky patches.
        let n = self.patches.len();
        if self.opts.sky && dv > 0.0 {
            let sv = SunAngles {
                altitude: FRAC_PI_2 - z,
                azimuth: sun.azimuth,
            }
            .vector();
            let means = &mut scratch.means;
            means.clear();
            means.resize(n, 0.0);
            let ok = match &self.opts.shape {
                SkyShape::Perez => {
                    let delta_dist = if radiance && eps > 1.065 && eps < 2.8 && delta < 0.2 {
                        0.2
                    } else {
                        delta
                    };
                    let (_, kf) = coefficients(z, eps, delta_dist);
                    let neg = match self.opts.kernel {
                        Kernel::Fast => perez_means(self.rule, &kf, sv, means, &mut scratch.nodes),
                        Kernel::Plain => {
                            plain_perez_means(self, z, sun.azimuth, eps, delta_dist, means)
                        }
                    };
                    if neg {
                        counts.add(5, line);
                    }
                    true
                }
                SkyShape::Model(m) => match Sun::new(z, sun.azimuth).and_then(|s| m.sky(s)) {
                    Ok(sky) => {
                        *means = sky_means(self.patches, self.rule, &sky);
                        let mut neg = false;
                        for v in means.iter_mut() {
                            if v.is_nan() || *v < 0.0 {
                                neg = true;
                                *v = 0.0;
                            }
                        }
                        if neg {
                            counts.add(5, line);
                        }
                        true
                    }
                    Err(_) => false,
                },
            };
            if !ok {
                return self.irreproducible(col, counts, line);
            }
            let mut norm: f64 = (1..n)
                .map(|i| means[i] * self.patches.patch(i).projected_solid_angle)
                .sum();
            if !(norm > 1e-300 && norm.is_finite()) {
                if !radiance {
                    return self.irreproducible(col, counts, line);
                }
                counts.add(7, line);
                means.iter_mut().for_each(|v| *v = 1.0);
                norm = PI;
            }
            let f = dv / norm * scale;
            for i in 1..n {
                out[i] = (means[i] * f) as f32;
            }
        }
        // Ground.
        out[0] = ((dv + if alt > 0.0 { nv * alt.sin() } else { 0.0 }) / PI * scale) as f32;
        // Sun.
        if self.opts.sun == SunMode::Patches && nv > 1e-4 {
            let sv = sun.vector();
            let mut near = [(-1.0f64, 0usize); 4];
            for (i, c) in self.rule.centres.iter().enumerate().skip(1) {
                let d = c[0] * sv[0] + c[1] * sv[1] + c[2] * sv[2];
                if d > near[3].0 {
                    let mut j = 3;
                    while j > 0 && d > near[j - 1].0 {
                        near[j] = near[j - 1];
                        j -= 1;
                    }
                    near[j] = (d, i);
                }
            }
            let wts = near.map(|(d, _)| 1.0 / (1.002 - d));
            let wtot: f64 = wts.iter().sum();
            for (slot, ((_, p), wt)) in sun_out.iter_mut().zip(near.iter().zip(wts)) {
                let v = wt * nv * scale / (wtot * self.patches.patch(*p).solid_angle);
                *slot = (*p as u32, v as f32);
            }
        }
        col.status = HourStatus::Sky;
        col.dv = if self.opts.sky { dv } else { 0.0 };
        col.nv = nv;
    }

    fn irreproducible(&self, col: &mut Column, counts: &mut Counts, line: usize) {
        col.status = HourStatus::Irreproducible;
        counts.add(6, line);
    }
}

/// Working space of [`perez_means`] and [`Ctx::column`], kept from one time step to the next
/// by each thread.
#[derive(Default)]
struct Scratch {
    /// Findings of the time step.
    counts: Counts,
    /// Patch means of the time step.
    means: Vec<f64>,
    /// What [`perez_means`] uses.
    nodes: NodeScratch,
}

/// Clearness and brightness from direct normal and diffuse horizontal illuminance, as Radiance
/// `gendaymtx` `CalcSkyParamFromIllum` does: irradiances = illuminances x 1367 / 127500, then up
/// to 5 steps of `Dh = Dv / diffuse efficacy`, `I = Nv / direct efficacy` (the direct efficacy
/// used only when above 0.1 lm/W) until both change by at most 10 W/m^2, clearness limited to
/// `1..=12` and brightness to `0.01..=0.6` after each step. (The Perez model's own conversion,
/// used by `perez:dnv=...,dhv=...`, iterates as Perez et al. 1990 intend, to convergence and
/// without the limits; the sky matrix follows Radiance so that its matrices match gendaymtx's.)
pub fn gendaymtx_indices_from_illuminance(
    dnv: f64,
    dhv: f64,
    z: f64,
    doy: u32,
    w: f64,
) -> (f64, f64) {
    let k = 1367.0 / (RADIANCE_SOLAR_CONSTANT_KLX * 1000.0);
    let (mut dh, mut i) = (dhv * k, dnv * k);
    let doy16 = doy.min(366) as u16;
    let limit = |dh: f64, i: f64| {
        let e = if dh > 0.0 {
            sky_clearness(dh, i, z)
        } else {
            12.0
        };
        (
            e.clamp(1.0, 12.0),
            sky_brightness(dh, z, doy16).clamp(0.01, 0.6),
        )
    };
    let (mut eps, mut del) = limit(dh, i);
    let (mut t1, mut t2) = (0.1, 0.1);
    let mut steps = 0;
    while ((dh - t1).abs() > 10.0 || (i - t2).abs() > 10.0) && steps != 5 {
        t1 = dh;
        t2 = i;
        steps += 1;
        let bin = clearness_bin(eps).min(8);
        dh = dhv / diffuse_efficacy(bin, w, z, del);
        let eb = direct_efficacy(bin, w, z, del).max(0.0);
        i = if eb > 0.1 { dnv / eb } else { eb };
        (eps, del) = limit(dh, i);
    }
    (eps, del)
}
