//! `skylum daymtx`: a year of skies from a weather file as a Radiance sky matrix, interchangeable
//! with `gendaymtx`'s (one column per time step, one row per patch, the ground first).

use crate::cli_error::CliError;
use crate::commands::warn;
use crate::direct_io::{DirectWriter, IoMode};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use skylum::weather::sky_matrix::{sky_matrix, HourStatus, OutputUnits, SkyShape};
use skylum_radiance::matrix::{MatrixFormat, MatrixHeader};
use skylum_render::options::SkyMatrixArgs;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::Instant;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// The weather file: EnergyPlus .epw, TMY3 .csv or Radiance .wea (told apart by content).
    #[arg(long, value_name = "FILE")]
    weather: PathBuf,
    /// Sky patches: tregenza (145 + ground) or reinhart:N (MF:N; reinhart:4 has 2305 + ground).
    #[arg(long, value_name = "P", default_value = "tregenza")]
    patches: String,
    /// The sky's distribution: perez (the all-weather sky of each hour's irradiances, as
    /// gendaymtx), or any model spec (e.g. cie:type=16), scaled to each hour's diffuse
    /// illuminance.
    #[arg(long, value_name = "SPEC", default_value = "perez")]
    model: String,
    /// Only the sky (no sun in the patches; gendaymtx -s).
    #[arg(long, conflicts_with = "sun_only")]
    sky_only: bool,
    /// Only the sun (no sky, no ground; gendaymtx -d).
    #[arg(long)]
    sun_only: bool,
    /// Records to use, 1-based and inclusive: N, or FROM..TO (e.g. 1..24 for January 1st).
    #[arg(long, value_name = "RANGE")]
    hours: Option<String>,
    /// Units: radiance (W m^-2 sr^-1 = cd/m^2 / 179, as gendaymtx), luminance (cd/m^2), or
    /// solar (gendaymtx -O1).
    #[arg(long, value_name = "U", default_value = "radiance")]
    output_units: String,
    /// Matrix format: ascii, float or double (as gendaymtx -of / -od).
    #[arg(long, value_name = "F", default_value = "ascii")]
    format: String,
    /// Ground reflectance: one value or R,G,B (gendaymtx -g).
    #[arg(long, value_name = "RHO", default_value = "0.2")]
    ground_reflectance: String,
    /// Sky colour R,G,B (gendaymtx -c; gendaymtx's default is 0.96,1.004,1.118).
    #[arg(long, value_name = "R,G,B", default_value = "1,1,1")]
    sky_colour: String,
    /// gendaymtx's limits on the Perez sky (radiance) or the model as published (none).
    #[arg(long, value_name = "C", default_value = "radiance")]
    clamps: String,
    /// Solar position: radiance (Radiance's sun.c, as gendaymtx) or spa (NREL SPA).
    #[arg(long, value_name = "A", default_value = "radiance")]
    solar_position: String,
    /// The output matrix file, or - for standard output.
    #[arg(short = 'o', long = "output", value_name = "FILE")]
    output: PathBuf,
    /// How the file is written: auto (past the page cache, O_DIRECT, from 64 MiB: a Reinhart
    /// MF:4 year), direct (so whatever the size) or buffered (through the page cache). Where
    /// the file system refuses O_DIRECT the write is buffered.
    #[arg(long, value_name = "MODE", default_value = "auto")]
    io: String,
}

// The weather readers bound a line as `eval` bounds its input lines (one limit for both).
const _: () = assert!(skylum::weather::MAX_LINE_BYTES == crate::directions::MAX_LINE_BYTES);

fn check_output(path: &Path) -> Result<(), CliError> {
    if path == Path::new("-") {
        return Ok(());
    }
    skylum_render::output::check_output("-o", path).map_err(CliError::input)
}

pub fn run(args: Args) -> Result<(), CliError> {
    // Every option is checked before the weather file is read or any sky computed.
    let (patches, opts) = skylum_render::options::sky_matrix(&SkyMatrixArgs {
        patches: &args.patches,
        model: &args.model,
        units: &args.output_units,
        clamps: &args.clamps,
        solar_position: &args.solar_position,
        ground_reflectance: &args.ground_reflectance,
        sky_colour: &args.sky_colour,
        sky_only: args.sky_only,
        sun_only: args.sun_only,
        hours: args.hours.as_deref(),
    })?;
    let units = opts.units;
    let format = MatrixFormat::parse(&args.format).ok_or_else(|| {
        CliError::input(format!(
            "--format {}: expected ascii, float or double",
            args.format
        ))
    })?;
    let io = IoMode::parse(&args.io).map_err(CliError::input)?;
    check_output(&args.output)?;
    let file = std::fs::File::open(&args.weather).map_err(|e| {
        CliError::input(format!(
            "--weather {}: cannot read: {e}",
            args.weather.display()
        ))
    })?;
    let source = args.weather.display().to_string();
    // Line by line, each line at most `MAX_LINE_BYTES` and the lines within the memory limit,
    // as `eval` reads its input (`directions`): `/dev/zero` or a binary file is refused at its
    // first line, an endless stream at the bound.
    let record_bytes = std::mem::size_of::<skylum::weather::WeatherRecord>() as u64;
    let limit = crate::limits::memory_limit();
    let limits = skylum::weather::ReadLimits {
        max_lines: usize::try_from(limit / record_bytes).unwrap_or(usize::MAX),
        hint: format!(
            "the records ({record_bytes} bytes each) would pass the memory limit of {}; raise it \
             with --memory-limit SIZE (or {}=SIZE), or split the file",
            crate::limits::format_bytes(limit),
            crate::limits::MEMORY_LIMIT_ENV
        ),
    };
    let weather = skylum::weather::read_from(
        &source,
        std::io::BufReader::with_capacity(1 << 16, file),
        limits,
    )
    .map_err(|e| CliError::input(e.to_string()))?;
    if let Some(r) = &opts.records {
        if r.end > weather.records.len() {
            return Err(CliError::input(format!(
                "--hours {}: {} has {} records",
                args.hours.as_deref().unwrap_or(""),
                source,
                weather.records.len()
            )));
        }
    }
    // A model at the sun of every hour: the physical sky's tables, from the cache or computed
    // once (19 suns) and cached, instead of two solves per hour (the same numbers either way).
    let mut opts = opts;
    if let SkyShape::Model(m) = &opts.shape {
        opts.shape = SkyShape::Model(crate::cache::prepare(m.clone(), None)?);
    }
    let start = Instant::now();
    let ncols = opts
        .records
        .as_ref()
        .map_or(weather.records.len(), |r| r.len());
    let bar = ProgressBar::with_draw_target(Some(ncols as u64), ProgressDrawTarget::stderr());
    bar.set_style(
        ProgressStyle::with_template("daymtx [{bar:40}] {pos}/{len} time steps")
            .expect("valid template")
            .progress_chars("=> "),
    );
    let m = sky_matrix(&weather, &patches, &opts, &|n| bar.inc(n as u64))?;
    bar.finish_and_clear();
    warn(&m.diagnostics);
    let argv: Vec<String> = std::env::args().collect();
    let s = &weather.site;
    let header = MatrixHeader {
        lines: vec![
            argv.join(" "),
            format!(
                "skylum daymtx: {} ({}, {}): lat {} N, lon {} E, time zone UTC{:+}, {} m; {} \
                 time steps x {} patches ({}; row 0 the ground)",
                source,
                weather.format.name(),
                s.name,
                s.latitude_deg,
                s.longitude_deg,
                s.time_zone_h,
                s.elevation_m,
                m.cols(),
                m.rows(),
                patches.name()
            ),
            format!(
                "skylum daymtx: units {}; patch values are means over each patch; sky {}; \
                 clamps {}; solar position {}",
                match units {
                    OutputUnits::Radiance =>
                        "Radiance visible radiance W m^-2 sr^-1 = cd/m^2 / 179 lm/W",
                    OutputUnits::Luminance => "luminance cd/m^2",
                    OutputUnits::Solar => "solar radiance W m^-2 sr^-1 (gendaymtx -O1)",
                },
                args.model,
                args.clamps,
                args.solar_position
            ),
        ],
        latlong: Some((s.latitude_deg, s.longitude_deg)),
    };
    // Unbuffered: the writer hands over blocks of about 2 MB.
    let write = |w: &mut (dyn Write + Send)| -> std::io::Result<()> {
        skylum_radiance::write_sky_matrix(w, &m, &header, format)
    };
    if args.output == Path::new("-") {
        match write(&mut std::io::stdout()) {
            Ok(()) => {}
            Err(e) => return Err(CliError::io("writing to standard output", e)),
        }
    } else {
        // About the matrix's size (as `write_sky_matrix` plans its blocks).
        let bytes = (m.rows() as u64) * (m.cols() as u64) * format.element_bytes() as u64;
        let direct = io.direct_for(bytes) && !skylum_render::output::is_special(&args.output);
        skylum_render::output::write_atomically(&args.output, |tmp| {
            if direct {
                let mut w = DirectWriter::create(tmp, true).map_err(|e| e.to_string())?;
                write(&mut w).map_err(|e| e.to_string())?;
                w.finish().map_err(|e| e.to_string())
            } else {
                let f = std::fs::File::create(tmp).map_err(|e| e.to_string())?;
                writeback_ahead(&f, write).map_err(|e| e.to_string())
            }
        })
        .map_err(|e| CliError::write(e.to_string()))?;
    }
    let count = |st: HourStatus| m.columns().iter().filter(|c| c.status == st).count();
    crate::say!(
        "{} {}x{} ({} skies, {} night, {} missing, {} not reproducible) in {:.2} s",
        if args.output == Path::new("-") {
            "wrote the matrix".to_string()
        } else {
            format!("wrote {}", args.output.display())
        },
        m.rows(),
        m.cols(),
        count(HourStatus::Sky),
        count(HourStatus::Night),
        count(HourStatus::Missing),
        count(HourStatus::Irreproducible),
        start.elapsed().as_secs_f64()
    );
    Ok(())
}

/// Runs `write` on `file` while a thread of its own hands what has been written to the
/// kernel's writeback (Linux `sync_file_range(SYNC_FILE_RANGE_WRITE)`: started, not waited
/// for). Without it, ext4 starts the writeback of the whole file at the rename that replaces an
/// existing file (its `auto_da_alloc`, so that a replaced file is not left empty by a crash),
/// in this process and after everything else: about 0.1 s for a year at MF:4. Started as the
/// blocks come, that work runs beside the writing. Elsewhere just `write(file)`. For the
/// buffered writes (`--io buffered`, small matrices, special files).
fn writeback_ahead(
    file: &std::fs::File,
    write: impl FnOnce(&mut (dyn Write + Send)) -> std::io::Result<()>,
) -> std::io::Result<()> {
    #[cfg(target_os = "linux")]
    {
        use std::os::fd::AsRawFd;
        use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
        struct Counted<'a> {
            file: &'a std::fs::File,
            written: &'a AtomicU64,
            helper: std::thread::Thread,
        }
        impl Write for Counted<'_> {
            fn write(&mut self, b: &[u8]) -> std::io::Result<usize> {
                let n = (&mut &*self.file).write(b)?;
                self.written.fetch_add(n as u64, Ordering::Release);
                self.helper.unpark();
                Ok(n)
            }
            fn flush(&mut self) -> std::io::Result<()> {
                Ok(())
            }
        }
        let (written, done) = (AtomicU64::new(0), AtomicBool::new(false));
        let fd = file.as_raw_fd();
        std::thread::scope(|scope| {
            let helper = scope.spawn(|| {
                let mut started = 0u64;
                loop {
                    let last = done.load(Ordering::Acquire);
                    let upto = written.load(Ordering::Acquire);
                    if upto > started {
                        // SAFETY: `fd` is the open file borrowed for this scope; the call only
                        // starts writeback of the given range and touches no memory of ours.
                        // Its result is advice: a failure here changes nothing written.
                        unsafe {
                            libc::sync_file_range(
                                fd,
                                started as libc::off64_t,
                                (upto - started) as libc::off64_t,
                                libc::SYNC_FILE_RANGE_WRITE,
                            );
                        }
                        started = upto;
                    } else if last {
                        return;
                    } else {
                        std::thread::park();
                    }
                }
            });
            let mut w = Counted {
                file,
                written: &written,
                helper: helper.thread().clone(),
            };
            let r = write(&mut w);
            done.store(true, Ordering::Release);
            helper.thread().unpark();
            r
        })
    }
    #[cfg(not(target_os = "linux"))]
    {
        write(&mut &*file)
    }
}
