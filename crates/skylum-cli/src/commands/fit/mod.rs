//! `skylum fit`: the parameters of a model that fit a sky best (a measured scan, a folder of
//! Kider captures, or a model).
//!
//! Everything that can be checked is checked before the fitting starts (the target of every sun
//! angle, output names, folders and sizes); the pictures of all targets are written as one
//! all-or-nothing set ([`skylum_render::output::OutputSet`]) after every fit has succeeded.

use crate::cli_error::CliError;
use crate::commands::numbered;
use crate::measured_io::{self, MeasuredArgs};
use crate::sun_args::{degrees, SunRangeArgs};
use clap::ValueEnum;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use skylum::angles::Sun;
use skylum::fit::physical::AodSearch;
use skylum::fit::{fit_model, Candidate, Fit, Measure, Search, Target};
use skylum::models::physical::Physical;
use skylum::models::{FitLevel, FitScan, FitSearch, FitSpace, Model};
use skylum_render::output::OutputSet;
use std::fmt::Write as _;

mod pictures;
mod spectral;
use pictures::pictures;
use spectral::{spectral_grid, spectral_of, spectral_target, spectral_text, spectral_value};

#[derive(clap::Args, Debug)]
pub struct Args {
    /// The model to fit, any the catalogue declares fittable (`skylum models` says what each
    /// varies): preetham (T), preetham-cie (T, CIE 2003 Perez form), cie (type and Lz), perez
    /// (clearness bin, Delta and Dv), hosek (T and albedo), physical (aod; see --physical-fit);
    /// or all: each of them, ranked by the error.
    #[arg(long, value_name = "MODEL|all", value_parser = fit_model_name)]
    model: String,
    /// With --model physical: the atmosphere whose aod is fitted (its other parameters stay,
    /// unless freed by --physical-fit).
    #[arg(long, value_name = "SPEC", default_value = "physical")]
    physical_base: String,
    /// With --model physical or physical-fast: the parameters fitted, aod always among them:
    /// aod, alpha (over 0..2.5), ssa (0.6..1; physical-fast 0.75..1), albedo (0..0.5). More than
    /// aod: a coordinate descent, each about 30 solves of the atmosphere (0.4 s of CPU each; a
    /// fraction of a millisecond for physical-fast) per round.
    #[arg(
        long,
        value_name = "KEY,...",
        value_delimiter = ',',
        default_value = "aod"
    )]
    physical_fit: Vec<String>,
    /// What to fit to: a measured scan (a CSV file or a Kider et al. 2014 capture directory), a
    /// folder of Kider captures (each fitted; see --kider-azimuth-offset day), or a model spec
    /// (e.g. cie:type=12,Lz=5000), evaluated on the equal-area grid.
    #[arg(long, value_name = "SPEC|PATH")]
    to: String,
    #[command(flatten)]
    sun: SunRangeArgs,
    #[command(flatten)]
    measured: MeasuredArgs,
    /// With a measured scan that carries its own sun (its time, or a sun in the file): let
    /// --sun-zenith/--sun-azimuth or --lat/--lon/--time replace it (with a warning) instead of
    /// refusing the conflict.
    #[arg(long = "override-sun")]
    override_sun: bool,
    /// Which error to minimise, E = sqrt(sum w ln^2(L / (k M)) / sum w) with w the solid angle:
    /// relative (k free: the shape only), absolute (k = 1, cd/m^2 against cd/m^2), zenith (both
    /// skies divided by their own zenith luminance, k = 1: how the review compares relative
    /// maps), both (absolute and relative), or all three.
    #[arg(long, value_enum, default_value_t = Which::Both)]
    error: Which,
    /// Search parameters whose sky is invalid too (a negative factor such as Preetham's
    /// F(0, theta_s) <= 0, a gradation diverging at the horizon, a non-positive zenith
    /// luminance). By default only valid skies are searched, and a note says when the invalid
    /// region would fit better.
    #[arg(long = "allow-invalid")]
    allow_invalid: bool,
    /// Bands in cos Z of the equal-area grid for a model target (1..=2000; 4 N^2 cells).
    #[arg(long, value_name = "N", default_value_t = Target::DEFAULT_BANDS)]
    grid: usize,
    /// Most sun angles of a --sun-zenith range (each is one fit).
    #[arg(long = "max-sun-angles", value_name = "N", default_value_t = MAX_SUN_ANGLES)]
    max_sun_angles: usize,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Text)]
    format: Format,
    /// Draw the residual target / (k model) of the best fit (the last error fitted) as a
    /// stereographic map to this PNG: dots for a measured scan, pixels for a model target. With
    /// several targets, one file each, named FILE-z<zenith>.png.
    #[arg(long = "residual-map", value_name = "FILE.png")]
    residual_map: Option<std::path::PathBuf>,
    /// Draw the solar-vertical cut of the best fit against the target to this PNG or SVG
    /// (measured samples within 12 deg of azimuth of the solar vertical).
    #[arg(long, value_name = "FILE.png|FILE.svg")]
    cut: Option<std::path::PathBuf>,
    /// Diameter of the residual map, pixels.
    #[arg(long = "map-size", value_name = "PX", default_value_t = 400)]
    map_size: usize,
    /// Also hold each best fit's spectra against the target's at these wavelengths (nm), e.g.
    /// 400..700:10 or 450,550,650 (increasing, each once): a measured capture's spectra read in
    /// full, or a model target's; the log-RMS error of the fit's own error per band and over
    /// all bands, with Bruneton's (2017) spectral RMSE in mW m^-2 sr^-1 nm^-1 beside it (see
    /// `compare --spectral`). For models with spectra (physical, physical-fast, preetham,
    /// preetham-cie, hosek); with --model all the others are listed without.
    #[arg(long, value_name = "RANGE")]
    spectral: Option<String>,
}

/// Default of `--max-sun-angles`.
pub const MAX_SUN_ANGLES: usize = 200;

/// Azimuth tolerance for measured samples on the solar-vertical cut, degrees.
pub const CUT_TOLERANCE_DEG: f64 = 12.0;

/// Work (directions times models scored) above which a progress bar is shown: about 2 s.
const PROGRESS_WORK: f64 = 4e7;

struct TargetInfo {
    target: Target,
    note: String,
    /// The `bad` reasons of samples left out by default as known defects of the data.
    known_defects: Vec<String>,
    measured: Option<skylum::measured::MeasuredSky>,
    sky: Option<skylum::models::Sky>,
}

/// `--model`: a fittable model of the catalogue, or `all`.
fn fit_model_name(s: &str) -> Result<String, String> {
    let names = skylum::models::fittable_names();
    if s == ALL || names.contains(&s) {
        Ok(s.to_string())
    } else {
        Err(format!("expected one of {}, {ALL}", names.join(", ")))
    }
}

/// The word of `--model all`.
const ALL: &str = "all";

/// One model to fit: its name, the model whose other parameters are held, and its space.
struct Fitter {
    name: &'static str,
    base: Model,
    space: FitSpace,
}

impl Fitter {
    fn physical(&self) -> bool {
        self.space.search == FitSearch::Atmosphere
    }

    fn solved_level(&self) -> bool {
        matches!(self.space.level, FitLevel::Solved { .. })
    }
}

/// The models of `--model` (every fittable one for `all`, in catalogue order), their bases
/// (`--physical-base` for the physical sky) checked before any work.
fn fitters(args: &Args, physical: Option<&Physical>) -> Result<Vec<Fitter>, CliError> {
    let names: Vec<&'static str> = skylum::models::fittable_names()
        .into_iter()
        .filter(|n| args.model == ALL || *n == args.model)
        .collect();
    let mut out = Vec::new();
    for name in names {
        let base = match physical {
            Some(p) if name == "physical" => Model::Physical(p.clone()),
            _ => Model::fit_base(name)?,
        };
        let space = base
            .info()
            .fit
            .ok_or_else(|| CliError::input(format!("--model {name}: not fittable")))?;
        out.push(Fitter { name, base, space });
    }
    Ok(out)
}

#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq)]
enum Which {
    Relative,
    Absolute,
    Zenith,
    Both,
    All,
}

#[derive(Clone, Copy, Debug, ValueEnum)]
enum Format {
    Text,
    Json,
}

/// The targets: one per sun for a model spec, one per scan for measured data.
fn targets(args: &Args) -> Result<Vec<TargetInfo>, CliError> {
    if measured_io::exists(&args.to) {
        let given: Option<Sun> = if args.sun.sun_zenith.is_some()
            || args.sun.sun_azimuth.is_some()
            || args.sun.place.any()
        {
            let suns = args.sun.suns()?;
            if suns.len() != 1 {
                return Err(CliError::input(
                    "a measured scan has one sun: give --sun-zenith as one angle, not a range",
                ));
            }
            Some(suns[0])
        } else {
            None
        };
        let p = std::path::Path::new(&args.to);
        let folder = p.is_dir() && !skylum_render::measured_io::is_capture(p);
        if !folder {
            measured_io::check_sun_conflict(&args.to, given, &args.sun.place, args.override_sun)?;
        } else if given.is_some() {
            return Err(CliError::input(format!(
                "{}: a folder of captures, each with its own sun (its time): leave out --sun-zenith/--lat/--lon/--time",
                args.to
            )));
        }
        let skies = if folder {
            measured_io::load_all(&args.to, &args.measured, None, &args.sun.place)?
        } else {
            vec![measured_io::load(
                &args.to,
                &args.measured,
                given,
                &args.sun.place,
            )?]
        };
        let mut out = Vec::new();
        for sky in skies {
            let mut notes = sky.notes.clone();
            let t = Target::from_measured(&sky).map_err(|e| {
                CliError::input(format!(
                    "{}: {e}; give --sun-zenith or --lat/--lon/--time",
                    sky.name
                ))
            })?;
            notes.insert(
                0,
                format!(
                    "measured scan {}: {} samples used, {} left out (flagged bad or zero luminance); weights = exact nearest-sample (spherical Voronoi) solid angles",
                    sky.name,
                    t.directions.len(),
                    t.excluded
                ),
            );
            let known_defects = sky
                .samples
                .iter()
                .filter_map(|s| s.bad.as_deref())
                .filter(|b| b.contains(skylum::measured::kider::KNOWN_DEFECT))
                .map(String::from)
                .collect();
            out.push(TargetInfo {
                target: t,
                note: notes.join("\n  "),
                known_defects,
                measured: Some(sky),
                sky: None,
            });
        }
        return Ok(out);
    }
    let model = Model::parse(&args.to).map_err(|e| {
        CliError::input(format!(
            "--to {}: not a file or directory, and not a model spec: {e}",
            args.to
        ))
    })?;
    if !(1..=2000).contains(&args.grid) {
        return Err(CliError::input(format!(
            "--grid {}: expected 1..=2000 bands",
            args.grid
        )));
    }
    let suns = args.sun.suns()?;
    if suns.len() > args.max_sun_angles {
        return Err(CliError::input(format!(
            "--sun-zenith {}: {} sun angles, more than --max-sun-angles {} (each is one fit on {} directions); use a coarser step, or raise --max-sun-angles",
            args.sun.sun_zenith.as_deref().unwrap_or(""),
            suns.len(),
            args.max_sun_angles,
            4 * args.grid * args.grid
        )));
    }
    // The grid's directions and their samples are held per target: bound the memory.
    let per = (4 * args.grid * args.grid) as u64
        * (std::mem::size_of::<skylum::angles::SkyDirection>() as u64 + 24);
    crate::limits::check_memory(
        &format!(
            "--grid {}: the fit targets of {} sun angles",
            args.grid,
            suns.len()
        ),
        per.saturating_mul(suns.len() as u64),
    )?;
    let mut out = Vec::new();
    for sun in suns {
        let sky = model.sky(sun)?;
        let t = Target::from_sky(model.spec(), &sky, args.grid);
        if t.directions.is_empty() {
            return Err(CliError::input(format!(
                "--to {} at sun zenith {} deg: no direction with a positive luminance to fit to",
                model.spec(),
                degrees(sun.zenith())
            )));
        }
        let note = format!(
            "model {} on {} equal-area cells ({} bands), weights = solid angle{}",
            model.spec(),
            4 * args.grid * args.grid,
            args.grid,
            if t.absolute { "" } else { "; relative only" }
        );
        out.push(TargetInfo {
            target: t,
            note,
            known_defects: Vec::new(),
            measured: None,
            sky: Some(sky),
        });
    }
    Ok(out)
}

/// The measures to fit for a target; refuses one the target cannot take. With a solved level
/// (`solved`) absolute is dropped beside relative (the two coincide).
fn measures_for(args: &Args, target: &Target, solved: bool) -> Result<Vec<Measure>, CliError> {
    let mut ms = match args.error {
        Which::Relative => vec![Measure::Relative],
        Which::Absolute => vec![Measure::Absolute],
        Which::Zenith => vec![Measure::Zenith],
        Which::Both => vec![Measure::Absolute, Measure::Relative],
        Which::All => vec![Measure::Absolute, Measure::Relative, Measure::Zenith],
    };
    let at = format!(
        "the target {} (sun zenith {} deg)",
        target.name,
        degrees(target.sun.zenith())
    );
    if !target.absolute && args.error == Which::Absolute {
        return Err(CliError::input(format!(
            "--error absolute: {at} is relative only; use --error relative or zenith"
        )));
    }
    if target.zenith.is_none() && args.error == Which::Zenith {
        return Err(CliError::input(format!(
            "--error zenith: {at} has no usable sample within {} deg of the zenith; use --error relative or absolute",
            skylum::fit::ZENITH_TOLERANCE_DEG
        )));
    }
    ms = skylum::fit::usable_measures(target, &ms, solved);
    Ok(ms)
}

/// The value of `key` in a spec (for the notes on a candidate).
fn spec_value(spec: &str, key: &str) -> Option<f64> {
    skylum::spec::Spec::parse(spec)
        .ok()?
        .params
        .iter()
        .find(|(k, _)| k == key)
        .and_then(|(_, v)| v.parse().ok())
}

fn candidate_text(c: &Candidate, f: &Fitter, measure: Measure, absolute: bool) -> String {
    let mut s = format!("{}  error {:.6}", c.model.spec(), c.score.error);
    if f.space.search == FitSearch::Scan {
        let continuous: Vec<_> = f
            .space
            .params
            .iter()
            .filter(|p| !p.scan.is_levels())
            .collect();
        let spec = c.model.spec();
        for p in &continuous {
            let Some(v) = spec_value(&spec, p.key) else {
                continue;
            };
            if v <= p.min || v >= p.max {
                let key = if continuous.len() > 1 {
                    format!("{} ", p.key)
                } else {
                    String::new()
                };
                let _ = write!(
                    s,
                    "  ({key}at the end of the search range {}..{})",
                    p.min, p.max
                );
            }
        }
        if absolute && measure == Measure::Relative && f.space.level == FitLevel::Own {
            let _ = write!(s, "  (luminance scale k = {:.4})", c.score.scale);
        }
    }
    s
}

fn label(f: &Fitter, m: Measure) -> String {
    match (f.space.level, m) {
        (FitLevel::Solved { key }, Measure::Zenith) => {
            format!("zenith-normalised (k = 1, {key} from the target's zenith luminance)")
        }
        (FitLevel::Solved { key }, _) => format!("fit ({key} free)"),
        (_, Measure::Absolute) => "absolute (k = 1)".into(),
        (_, Measure::Relative) => "relative (k free)".into(),
        (_, Measure::Zenith) => "zenith-normalised (each sky / its zenith, k = 1)".into(),
    }
}

/// One fit. `aod` is the physical sky's search of this target (its solves shared between the
/// measures), present when the model is physical.
fn fit_one(
    f: &Fitter,
    target: &Target,
    m: Measure,
    search: &Search<'_>,
    aod: Option<&mut AodSearch<'_>>,
) -> Result<Fit, skylum::Error> {
    match aod {
        Some(aod) if f.physical() => aod.fit(m, search),
        _ => fit_model(target, &f.base, m, search),
    }
}

/// The base atmosphere of `--model physical` (checked before any work), and `--physical-fit`
/// checked too.
fn physical_base(args: &Args) -> Result<Option<Physical>, CliError> {
    if args.model != "physical" && args.model != "physical-fast" && args.model != ALL {
        if args.physical_fit != ["aod"] {
            return Err(CliError::input(format!(
                "--physical-fit {}: only with --model physical or physical-fast",
                args.physical_fit.join(",")
            )));
        }
        return Ok(None);
    }
    for k in &args.physical_fit {
        if skylum::fit::physical::free(k).is_none() {
            return Err(CliError::input(format!(
                "--physical-fit {k}: expected aod, alpha, ssa or albedo (comma-separated)"
            )));
        }
    }
    match crate::commands::parse_model(&args.physical_base)? {
        skylum::models::Model::Physical(p) => Ok(Some(p)),
        _ => Err(CliError::input(format!(
            "--physical-base {}: a physical model spec",
            args.physical_base
        ))),
    }
}

/// The physical parameters fitted, aod first, for the text output.
fn physical_fit_text(args: &Args, f: &Fitter) -> String {
    let p = |key: &str| f.space.param(key);
    let aod = p("aod").map_or((0.0, 2.0), |a| (a.min, a.max));
    let mut keys = vec![format!("aod at 550 nm over {}..{}", aod.0, aod.1)];
    for k in &args.physical_fit {
        if let Some(f) = p(k) {
            if f.key != "aod" {
                keys.push(format!("{} over {}..{}", f.key, f.min, f.max));
            }
        }
    }
    keys.join(", ")
}

/// Models scored per fit, for the progress bar (the model's estimate, [`FitSpace::evaluations`]:
/// its scan and refinements; for the physical sky, solves).
fn evaluations_per_fit(args: &Args, f: &Fitter) -> u64 {
    let seeded =
        args.physical_fit == ["aod"] && skylum::fit::physical::fast_twin(&f.base).is_some();
    if seeded {
        // Three solves and the vertex per minimum, seeded by physical-fast (rarely two minima).
        4
    } else {
        f.space.evaluations()
    }
}

/// What `--model` searches, for the text output's header.
fn search_text(args: &Args, f: &Fitter) -> String {
    if f.physical() {
        let base = match f.base {
            Model::Physical(_) => args.physical_base.clone(),
            _ => f.base.spec(),
        };
        format!(
            "{} ({} searched; the rest of {base})",
            f.name,
            physical_fit_text(args, f),
        )
    } else {
        format!("{} ({})", f.name, f.space.describe())
    }
}

pub fn run(args: Args) -> Result<(), CliError> {
    // Output names, folders and sizes first: nothing below may fail on them after the work.
    if let Some(m) = &args.residual_map {
        crate::commands::check_png("--residual-map", m)?;
        crate::commands::map::check_size(args.map_size)?;
        crate::commands::map::check_map_memory("--map-size", args.map_size, 2)?;
    }
    if let Some(c) = &args.cut {
        crate::commands::check_output_file("--cut", c, &["png", "svg"])?;
    }
    let base = physical_base(&args)?;
    let fitters = fitters(&args, base.as_ref())?;
    let all = args.model == ALL;
    let nms = spectral_grid(&args, &fitters)?;
    let targets = targets(&args)?;
    let spectral_targets = match &nms {
        Some(nms) => targets
            .iter()
            .map(|t| spectral_target(&args, t, nms).map(Some))
            .collect::<Result<Vec<_>, _>>()?,
        None => targets.iter().map(|_| None).collect(),
    };
    // Every numbered picture name too (e.g. FILE-z90.png must not be a folder).
    let many = targets.len() > 1;
    for info in &targets {
        let z = degrees(info.target.sun.zenith());
        for (flag, p) in [("--residual-map", &args.residual_map), ("--cut", &args.cut)] {
            if let Some(p) = p {
                skylum_render::output::check_output(flag, &numbered(p, many, z))
                    .map_err(CliError::input)?;
            }
        }
    }
    // A solved level makes absolute and relative one fit; with `all` both are kept (ranked).
    let solved = !all && fitters.iter().all(Fitter::solved_level);
    let mut plan = Vec::new();
    for info in &targets {
        plan.push(measures_for(&args, &info.target, solved)?);
    }
    let per_fit: u64 = fitters.iter().map(|f| evaluations_per_fit(&args, f)).sum();
    let work: f64 = targets
        .iter()
        .zip(&plan)
        .map(|(i, ms)| {
            let n = i
                .target
                .directions
                .len()
                .min(skylum::fit::SCAN_DIRECTIONS * 4) as f64;
            n * ms.len() as f64 * per_fit as f64
        })
        .sum();
    let total_evals: u64 = plan.iter().map(|ms| ms.len() as u64).sum::<u64>() * per_fit;
    // The physical sky solves its atmosphere per candidate (about 0.4 s each): always a bar.
    let bar = if work > PROGRESS_WORK || base.is_some() {
        let b = ProgressBar::with_draw_target(Some(total_evals), ProgressDrawTarget::stderr());
        b.set_style(
            ProgressStyle::with_template(
                "fitting [{bar:40}] {pos}/{len} models scored, {elapsed} ({eta} left)",
            )
            .expect("valid template")
            .progress_chars("=> "),
        );
        Some(b)
    } else {
        None
    };
    let tick = || {
        if let Some(b) = &bar {
            if b.position() + 1 >= b.length().unwrap_or(0) {
                b.inc_length(10);
            }
            b.inc(1);
        }
    };
    let search = Search {
        allow_invalid: args.allow_invalid,
        on_evaluation: Some(&tick),
    };
    let mut text = String::new();
    let mut json = Vec::new();
    let model_text = if all {
        let mut t = format!(
            "all ({}), each fitted as --model NAME fits it and ranked by the error",
            fitters
                .iter()
                .map(|f| f.name)
                .collect::<Vec<_>>()
                .join(", ")
        );
        for f in &fitters {
            let _ = write!(t, "\n  {}", search_text(&args, f));
        }
        t
    } else {
        search_text(&args, &fitters[0])
    };
    let _ = writeln!(
        text,
        "model: {model_text}\nerror: E = sqrt(sum w ln^2(L / (k M)) / sum w), w = solid angle; absolute: k = 1; relative: k free (least squares in ln L); zenith: L / Lz against M / Mz, k = 1\nsearch: {}",
        if args.allow_invalid {
            "every parameter (--allow-invalid)"
        } else {
            "valid skies only (no negative factor, diverging gradation or non-positive zenith luminance; --allow-invalid searches everywhere)"
        }
    );
    // Per target, the fit drawn by --residual-map and --cut: the last error's (best) fit.
    let mut drawn: Vec<Option<Fit>> = Vec::new();
    let mut warnings = skylum::diagnostics::DiagnosticLog::new();
    for ((info, measures), st) in targets.iter().zip(&plan).zip(&spectral_targets) {
        let (target, note) = (&info.target, &info.note);
        let _ = writeln!(
            text,
            "\ntarget: {}\n  sun: zenith {} deg, azimuth {} deg\n  {note}",
            target.name,
            degrees(target.sun.zenith()),
            degrees(target.sun.azimuth())
        );
        let keys: Vec<&str> = args.physical_fit.iter().map(String::as_str).collect();
        // Each atmosphere model's own search of this target, its skies shared between measures.
        let mut aods: Vec<Option<AodSearch<'_>>> = fitters
            .iter()
            .map(|f| {
                if f.physical() {
                    AodSearch::for_model_with_free(target, &f.base, &keys)
                        .map(Some)
                        .map_err(CliError::from)
                } else {
                    Ok(None)
                }
            })
            .collect::<Result<_, _>>()?;
        let context = |e: skylum::Error| {
            CliError::input(format!(
                "{e} (target {}, sun zenith {} deg)",
                target.name,
                degrees(target.sun.zenith())
            ))
        };
        let mut fits_json = Vec::new();
        let mut last: Option<Fit> = None;
        for &m in measures {
            if !all {
                let fitter = &fitters[0];
                let f = fit_one(fitter, target, m, &search, aods[0].as_mut()).map_err(context)?;
                single_text(&mut text, &args, fitter, &f, m, target.absolute);
                if let Ok(sky) = skylum::fit::fitted_sky(&f.best.model, target.sun) {
                    warnings.extend(sky.diagnostics());
                }
                let mut v = skylum_render::json::fit_json(&f);
                if let Some(e) = st.as_ref().and_then(|st| spectral_of(st, &f, target.sun)) {
                    let _ = writeln!(text, "    {}", spectral_text(&e));
                    v["spectral"] = spectral_value(&e);
                }
                fits_json.push(v);
                last = Some(f);
                continue;
            }
            // Every model, ranked; a model that cannot be fitted to this target says why.
            let mut ranked: Vec<(&Fitter, Fit)> = Vec::new();
            let mut failed: Vec<(&Fitter, String)> = Vec::new();
            for (f, aod) in fitters.iter().zip(aods.iter_mut()) {
                match fit_one(f, target, m, &search, aod.as_mut()) {
                    Ok(fit) => ranked.push((f, fit)),
                    Err(e) => failed.push((f, e.to_string())),
                }
            }
            ranked.sort_by(|a, b| a.1.best.score.error.total_cmp(&b.1.best.score.error));
            let _ = writeln!(text, "  {}:", all_label(&fitters, m));
            let mut entries = Vec::new();
            for (rank, (f, fit)) in ranked.iter().enumerate() {
                let spectral = st.as_ref().and_then(|st| spectral_of(st, fit, target.sun));
                let _ = writeln!(
                    text,
                    "    {}  {}{}",
                    rank + 1,
                    candidate_text(&fit.best, f, m, target.absolute),
                    spectral
                        .as_ref()
                        .map(|e| format!("  {}", spectral_text(e)))
                        .unwrap_or_default()
                );
                if let Ok(sky) = skylum::fit::fitted_sky(&fit.best.model, target.sun) {
                    warnings.extend(sky.diagnostics());
                }
                let mut v = skylum_render::json::fit_json(fit);
                if let Some(e) = &spectral {
                    v["spectral"] = spectral_value(e);
                }
                v["rank"] = (rank + 1).into();
                v["model"] = f.name.into();
                entries.push(v);
            }
            for (f, why) in &failed {
                let _ = writeln!(text, "    -  {}: not fitted: {why}", f.name);
                entries.push(serde_json::json!({"model": f.name, "rank": null, "error": why}));
            }
            fits_json.push(serde_json::json!({
                "measure": m.name(),
                "ranking": entries,
            }));
            last = ranked.into_iter().next().map(|r| r.1);
        }
        json.push(serde_json::json!({
            "target": target.name,
            "sun_zenith_deg": degrees(target.sun.zenith()),
            "sun_azimuth_deg": degrees(target.sun.azimuth()),
            "samples": target.directions.len(),
            "excluded": target.excluded,
            "left_out_by_default": info.known_defects,
            "note": note,
            "fits": fits_json,
        }));
        drawn.push(last);
    }
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    crate::commands::warn(&warnings);
    // Every picture of every target, all or nothing.
    let mut set = OutputSet::new();
    let mut written = Vec::new();
    for (info, f) in targets.iter().zip(&drawn) {
        if let Some(f) = f {
            pictures(&args, info, f, many, &mut set, &mut written)?;
        }
    }
    set.commit()
        .map_err(|e| CliError::io("writing the pictures", std::io::Error::other(e.to_string())))?;
    for w in written {
        crate::say!("{w}");
    }
    let mut head = serde_json::json!({
        "model": args.model,
        "error": "sqrt(sum w ln^2(L/(k M)) / sum w), w = solid angle; absolute k = 1, relative k free, zenith: L/Lz against M/Mz with k = 1",
        "allow_invalid": args.allow_invalid,
        "targets": json,
    });
    if all {
        head["models"] = fitters.iter().map(|f| f.name).collect::<Vec<_>>().into();
    }
    let out = match args.format {
        Format::Text => text,
        Format::Json => serde_json::to_string_pretty(&head).expect("json") + "\n",
    };
    crate::commands::print(&out)
}

/// The heading of one error's ranking with `--model all`.
fn all_label(fitters: &[Fitter], m: Measure) -> String {
    let solved: Vec<String> = fitters
        .iter()
        .filter_map(|f| match f.space.level {
            FitLevel::Solved { key } => Some(format!("{}'s {key}", f.name)),
            FitLevel::Own => None,
        })
        .collect();
    let free = if solved.is_empty() {
        String::new()
    } else {
        format!("; {} by least squares", solved.join(", "))
    };
    match m {
        Measure::Absolute => format!("absolute (k = 1{free}), ranked"),
        Measure::Relative => "relative (k free), ranked".into(),
        Measure::Zenith => "zenith-normalised (each sky / its zenith, k = 1), ranked".into(),
    }
}

/// The text of one fit of one model: its best candidate, the runner-up, the invalid region.
fn single_text(
    text: &mut String,
    args: &Args,
    fitter: &Fitter,
    f: &Fit,
    m: Measure,
    absolute: bool,
) {
    let _ = writeln!(text, "  {}:", label(fitter, m));
    let _ = writeln!(
        text,
        "    best:      {}{}",
        candidate_text(&f.best, fitter, m, absolute),
        if f.at_edge && !args.allow_invalid && f.best.model.name().starts_with("preetham") {
            "  (at the edge of the searched domain)"
        } else {
            ""
        }
    );
    match &f.runner_up {
        Some(r) => {
            let _ = writeln!(
                text,
                "    runner-up: {}",
                candidate_text(r, fitter, m, absolute)
            );
        }
        None if fitter.physical() && args.physical_fit.iter().any(|k| k != "aod") => {
            let _ = writeln!(
                text,
                "    runner-up: not searched ({} fitted together by coordinate descent)",
                physical_fit_text(args, fitter)
            );
        }
        None => {
            let over: Vec<&str> = fitter
                .space
                .default_params()
                .iter()
                .map(|p| p.key)
                .collect();
            let _ = writeln!(
                text,
                "    runner-up: none (no other local minimum of the error{})",
                match fitter.space.params.first().map(|p| p.scan) {
                    Some(FitScan::Levels(_)) if over.len() == 1 => String::new(),
                    _ => format!(" over {}", over.join(", ")),
                }
            );
        }
    }
    if let Some((c, why)) = &f.invalid_better {
        let _ = writeln!(
            text,
            "    note: the invalid region would fit better: {} error {:.6} ({why}); not searched without --allow-invalid",
            c.model.spec(),
            c.score.error
        );
    }
}
