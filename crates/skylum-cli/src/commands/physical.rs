//! `skylum physical`: the physical sky's precomputed tables (precompute, cache) and sweeps over
//! atmospheres for scale-out.

use crate::cache;
use crate::cli_error::CliError;
use crate::commands::{parse_model, print};
use skylum::angles::{SkyDirection, Sun};
use skylum::models::physical::atmosphere::BANDS;
use skylum::models::Model;
use std::fmt::Write as _;
use std::path::PathBuf;

#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(subcommand)]
    command: Command,
}

#[derive(clap::Subcommand, Debug)]
enum Command {
    /// Precompute an atmosphere's tables into the cache (every sun angle), and report the time,
    /// size and convergence.
    Precompute {
        /// The atmosphere, e.g. physical:aod=0.1,albedo=0.2.
        #[arg(long, value_name = "SPEC")]
        model: String,
        /// Cache directory (default: $SKYLUM_CACHE_DIR, $XDG_CACHE_HOME/skylum or
        /// ~/.cache/skylum).
        #[arg(long, value_name = "DIR")]
        cache_dir: Option<PathBuf>,
    },
    /// The cache: `dir` prints where it is, `clear` removes every tables file.
    Cache {
        /// dir | clear
        #[arg(value_parser = ["dir", "clear"])]
        action: String,
        /// Cache directory.
        #[arg(long, value_name = "DIR")]
        cache_dir: Option<PathBuf>,
    },
    /// Computes shard I of N of a sweep over sun zenith x aod x albedo into CSV files of
    /// spectral radiance (one file per atmosphere and sun, skipped when it exists already).
    Sweep {
        /// This shard and the number of shards, e.g. 3/16 (1-based).
        #[arg(long, value_name = "I/N")]
        shard: String,
        /// Output folder.
        #[arg(long, value_name = "DIR")]
        out: PathBuf,
        /// The other parameters of the atmosphere (aod and albedo are swept).
        #[arg(long, value_name = "SPEC", default_value = "physical")]
        model: String,
        /// Sun zenith angles, FROM..TO:STEP in degrees.
        #[arg(long, value_name = "DEG", default_value = "0..85:5")]
        sun_zenith: String,
        /// Aerosol optical depths at 550 nm, comma separated.
        #[arg(long, value_name = "LIST", default_value = "0,0.05,0.1,0.2,0.4,0.8")]
        aod: String,
        /// Ground albedos, comma separated.
        #[arg(long, value_name = "LIST", default_value = "0,0.1,0.3")]
        albedo: String,
        /// View zenith step of the output grid, degrees.
        #[arg(long, value_name = "DEG", default_value_t = 5.0)]
        view_step: f64,
        /// Azimuth (from the sun) step of the output grid, degrees.
        #[arg(long, value_name = "DEG", default_value_t = 10.0)]
        azimuth_step: f64,
        /// List this shard's jobs and exit.
        #[arg(long)]
        dry_run: bool,
        /// The sweep `physical-fast` is made from instead: one binary block per sun zenith node
        /// of its grid, every atmosphere node of its grid in each (`--model`, `--sun-zenith`,
        /// `--aod`, `--albedo` and the steps do not apply).
        #[arg(long, conflicts_with_all = ["model", "sun_zenith", "aod", "albedo", "view_step", "azimuth_step"])]
        fast: bool,
    },
    /// Makes physical-fast's data from its sweep (`sweep --fast`), deterministically: the same
    /// sweep gives the same bytes. With --check, compares each block the sweep folder holds
    /// with that block of a data file instead (exit status 1 on a difference).
    FastData {
        /// The sweep folder (`skylum physical sweep --fast --out DIR`).
        #[arg(long, value_name = "DIR")]
        sweep: PathBuf,
        /// The data file to write (every block of the sweep needed).
        #[arg(long, short, value_name = "FILE", required_unless_present = "check")]
        output: Option<PathBuf>,
        /// A data file to check the sweep's blocks against.
        #[arg(long, value_name = "FILE", conflicts_with = "output")]
        check: Option<PathBuf>,
    },
}

fn list(flag: &str, text: &str) -> Result<Vec<f64>, CliError> {
    text.split(',')
        .map(|s| {
            s.trim()
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| CliError::input(format!("--{flag} {text}: '{s}' is not a number")))
        })
        .collect()
}

fn range(flag: &str, text: &str) -> Result<Vec<f64>, CliError> {
    let bad = || {
        CliError::input(format!(
            "--{flag} {text}: expected FROM..TO:STEP in degrees"
        ))
    };
    let (r, step) = text.split_once(':').ok_or_else(bad)?;
    let (a, b) = r.split_once("..").ok_or_else(bad)?;
    let p = |s: &str| s.trim().parse::<f64>().ok().filter(|v| v.is_finite());
    let (a, b, s) = (
        p(a).ok_or_else(bad)?,
        p(b).ok_or_else(bad)?,
        p(step).ok_or_else(bad)?,
    );
    if s <= 0.0 || b < a {
        return Err(bad());
    }
    let n = ((b - a) / s + 1e-9).floor() as usize;
    Ok((0..=n).map(|i| a + i as f64 * s).collect())
}

pub fn run(args: Args) -> Result<(), CliError> {
    match args.command {
        Command::FastData {
            sweep,
            output,
            check,
        } => fast_data(&sweep, output.as_deref(), check.as_deref()),
        Command::Precompute { model, cache_dir } => {
            let m = parse_model(&model)?;
            let Model::Physical(p) = &m else {
                return Err(CliError::input(format!(
                    "--model {model}: precompute is for the physical model"
                )));
            };
            let dir = cache::dir(cache_dir.as_deref()).ok_or_else(|| {
                CliError::input("no cache directory: set --cache-dir or SKYLUM_CACHE_DIR")
            })?;
            let t0 = std::time::Instant::now();
            let tables = cache::compute(p);
            let secs = t0.elapsed().as_secs_f64();
            let path = cache::store(&dir, p, &tables)?;
            let (conv, orders) = tables.convergence();
            print(&format!(
                "model {}\ntables {}\nprecompute {secs:.1} s, {} bytes, {} sun angles, \
                 converged {conv}, at most {orders} orders\n",
                p.spec(),
                path.display(),
                tables.byte_len(),
                tables.sun_zeniths().len()
            ))
        }
        Command::Cache { action, cache_dir } => {
            let dir = cache::dir(cache_dir.as_deref()).ok_or_else(|| {
                CliError::input("no cache directory: set --cache-dir or SKYLUM_CACHE_DIR")
            })?;
            if action == "dir" {
                return print(&format!("{}\n", dir.display()));
            }
            let n = cache::clear(&dir)?;
            print(&format!(
                "removed {n} tables file(s) from {}\n",
                dir.display()
            ))
        }
        Command::Sweep {
            shard,
            out,
            model,
            sun_zenith,
            aod,
            albedo,
            view_step,
            azimuth_step,
            dry_run,
            fast,
        } => {
            let bad_shard = || {
                CliError::input(format!(
                    "--shard {shard}: expected I/N with 1 <= I <= N, e.g. 3/16"
                ))
            };
            let (i, n) = shard.split_once('/').ok_or_else(bad_shard)?;
            let (i, n): (usize, usize) = (
                i.trim().parse().map_err(|_| bad_shard())?,
                n.trim().parse().map_err(|_| bad_shard())?,
            );
            if n == 0 || i == 0 || i > n {
                return Err(bad_shard());
            }
            if fast {
                return fast_sweep(i, n, &out, dry_run);
            }
            let base = match parse_model(&model)? {
                Model::Physical(p) => p,
                _ => {
                    return Err(CliError::input(format!(
                        "--model {model}: sweep is for the physical model"
                    )))
                }
            };
            let suns = range("sun-zenith", &sun_zenith)?;
            if let Some(z) = suns.iter().find(|z| !(0.0..=90.0).contains(*z)) {
                return Err(CliError::input(format!(
                    "--sun-zenith: {z} deg is outside 0..=90"
                )));
            }
            let aods = list("aod", &aod)?;
            let albedos = list("albedo", &albedo)?;
            if !(view_step > 0.0
                && view_step <= 90.0
                && azimuth_step > 0.0
                && azimuth_step <= 180.0)
            {
                return Err(CliError::input(
                    "--view-step in 0..=90 and --azimuth-step in 0..=180 (degrees, > 0)",
                ));
            }
            // Validate every atmosphere before any work.
            let mut atmospheres = Vec::new();
            for &a in &aods {
                for &g in &albedos {
                    let spec = format!(
                        "physical:aod={a},alpha={},ssa={},g={},ozone={},albedo={g},altitude={}",
                        base.params().alpha,
                        base.params().ssa,
                        base.params().g,
                        base.params().ozone,
                        base.params().altitude
                    );
                    atmospheres.push(parse_model(&spec)?);
                }
            }
            // Jobs in a fixed order; job k belongs to shard (k mod N) + 1.
            let mut jobs = Vec::new();
            for m in &atmospheres {
                for &z in &suns {
                    jobs.push((m, z));
                }
            }
            let mine: Vec<_> = jobs
                .iter()
                .enumerate()
                .filter(|(k, _)| k % n == i - 1)
                .map(|(_, j)| *j)
                .collect();
            let name = |m: &Model, z: f64| {
                let Model::Physical(p) = m else {
                    unreachable!()
                };
                format!(
                    "sweep-aod{}-albedo{}-sun{z}.csv",
                    p.params().aod,
                    p.params().albedo
                )
            };
            if dry_run {
                let mut s = String::new();
                for (m, z) in &mine {
                    let _ = writeln!(s, "{}\t{}", name(m, *z), m.spec());
                }
                return print(&s);
            }
            // A path that cannot be the output folder is the user's to fix (status 2, before any
            // work); a failure to create a folder that could be one is the machine's (status 1).
            if out.exists() && !out.is_dir() {
                return Err(CliError::input(format!(
                    "--out {}: is a file; give a folder (it is created when missing)",
                    out.display()
                )));
            }
            std::fs::create_dir_all(&out)
                .map_err(|e| CliError::io(&format!("creating --out {}", out.display()), e))?;
            let bar = indicatif::ProgressBar::new(mine.len() as u64);
            let views = range("view-step", &format!("0..90:{view_step}"))?;
            let azis = range("azimuth-step", &format!("0..180:{azimuth_step}"))?;
            for (m, z) in mine {
                let path = out.join(name(m, z));
                if path.exists() {
                    bar.inc(1);
                    continue;
                }
                let sky = m.sky(Sun::from_degrees(z, 0.0)?)?;
                let mut s = format!("# model: {}\n# sun_zenith: {z}\n", m.spec());
                s.push_str("zenith_deg,azimuth_deg,luminance,x,y");
                for b in BANDS {
                    let _ = write!(s, ",L_{}", b.0);
                }
                s.push('\n');
                for &v in &views {
                    for &a in &azis {
                        let d = SkyDirection::from_degrees(v, a)?;
                        let smp = sky.sample(&d);
                        let c = smp.chromaticity.unwrap_or([f64::NAN; 2]);
                        let _ = write!(
                            s,
                            "{v},{a},{},{},{}",
                            smp.luminance.unwrap_or(f64::NAN),
                            c[0],
                            c[1]
                        );
                        for l in crate::spectral_args::values(&sky, &d, &BANDS.map(|b| b.0)) {
                            let _ = write!(s, ",{l}");
                        }
                        s.push('\n');
                    }
                }
                skylum_render::canvas::save_text(&path, &s).map_err(|e| {
                    CliError::io("writing a sweep file", std::io::Error::other(e.to_string()))
                })?;
                bar.inc(1);
            }
            bar.finish_and_clear();
            Ok(())
        }
    }
}

/// `skylum physical sweep --fast`: this shard's blocks of the `physical-fast` sweep (block k
/// goes to shard k mod N + 1), each written whole to a temporary name and renamed, so that an
/// interrupted shard leaves no partial block; existing blocks are skipped.
fn fast_sweep(i: usize, n: usize, out: &std::path::Path, dry_run: bool) -> Result<(), CliError> {
    use skylum::models::physical_fast::{grid::Grid, sweep::SweepBlock};
    let grid = Grid::get();
    let mine: Vec<usize> = (0..grid.sun_zeniths_deg.len())
        .filter(|k| k % n == i - 1)
        .collect();
    if dry_run {
        let mut s = String::new();
        for &k in &mine {
            let _ = writeln!(
                s,
                "{}	sun zenith {} deg",
                SweepBlock::file_name(k),
                grid.sun_zeniths_deg[k]
            );
        }
        return print(&s);
    }
    if out.exists() && !out.is_dir() {
        return Err(CliError::input(format!(
            "--out {}: is a file; give a folder (it is created when missing)",
            out.display()
        )));
    }
    std::fs::create_dir_all(out)
        .map_err(|e| CliError::io(&format!("creating --out {}", out.display()), e))?;
    for k in mine {
        let path = out.join(SweepBlock::file_name(k));
        if path.exists() {
            continue;
        }
        let t0 = std::time::Instant::now();
        let bar = indicatif::ProgressBar::new(0);
        let block = SweepBlock::compute(k, &mut |d, t| {
            bar.set_length(t as u64);
            bar.set_position(d as u64);
        })?;
        bar.finish_and_clear();
        let tmp = out.join(format!(".{}.partial", SweepBlock::file_name(k)));
        std::fs::write(&tmp, block.to_bytes())
            .and_then(|_| std::fs::rename(&tmp, &path))
            .map_err(|e| {
                let _ = std::fs::remove_file(&tmp);
                CliError::io(&format!("writing {}", path.display()), e)
            })?;
        crate::say!(
            "{}: sun zenith {} deg, {:.1} s, at most {} orders, converged {}",
            path.display(),
            grid.sun_zeniths_deg[k],
            t0.elapsed().as_secs_f64(),
            block.orders,
            block.converged
        );
    }
    Ok(())
}

/// `skylum physical fast-data`.
fn fast_data(
    sweep: &std::path::Path,
    output: Option<&std::path::Path>,
    check: Option<&std::path::Path>,
) -> Result<(), CliError> {
    use skylum::models::physical_fast::{data::FastData, grid::Grid, make, sweep::SweepBlock};
    let n = Grid::get().sun_zeniths_deg.len();
    let read_block = |k: usize| -> Result<Option<make::DataBlock>, CliError> {
        let path = sweep.join(SweepBlock::file_name(k));
        if !path.exists() {
            return Ok(None);
        }
        let bytes = std::fs::read(&path)
            .map_err(|e| CliError::io(&format!("reading {}", path.display()), e))?;
        let b = SweepBlock::from_bytes(&bytes, &path.display().to_string())?;
        if b.sun != k {
            return Err(CliError::input(format!(
                "{}: holds block {}, not {k}",
                path.display(),
                b.sun
            )));
        }
        Ok(Some(make::DataBlock::from_sweep(&b)))
    };
    if !sweep.is_dir() {
        return Err(CliError::input(format!(
            "--sweep {}: not a folder",
            sweep.display()
        )));
    }
    if let Some(file) = check {
        let bytes = std::fs::read(file)
            .map_err(|e| CliError::io(&format!("reading --check {}", file.display()), e))?;
        let (header, ranges) = FastData::sections(&bytes, &file.display().to_string())?;
        let mut checked = 0;
        let mut report = String::new();
        for k in 0..n {
            let Some(b) = read_block(k)? else { continue };
            let same = FastData::block_section(&b) == bytes[ranges[k].clone()];
            let line = FastData::fit_line(k, &b);
            let same_line = header.lines().any(|l| l == line);
            let _ = writeln!(
                report,
                "block {k}: {} ({line})",
                if same && same_line {
                    "identical"
                } else {
                    "DIFFERENT"
                }
            );
            if !(same && same_line) {
                print(&report)?;
                return Err(CliError::write(format!(
                    "block {k} of {} differs from the block made from {}",
                    file.display(),
                    sweep.display()
                )));
            }
            checked += 1;
        }
        if checked == 0 {
            return Err(CliError::input(format!(
                "--sweep {}: no physical-fast sweep blocks in it",
                sweep.display()
            )));
        }
        return print(&report);
    }
    let output = output.expect("clap requires --output without --check");
    let mut blocks = Vec::with_capacity(n);
    for k in 0..n {
        match read_block(k)? {
            Some(b) => blocks.push(b),
            None => {
                return Err(CliError::input(format!(
                    "--sweep {}: block {k} ({}) is missing; run `skylum physical sweep --fast` \
                     for every shard first",
                    sweep.display(),
                    SweepBlock::file_name(k)
                )))
            }
        }
        crate::say!("{}", FastData::fit_line(k, &blocks[k]));
    }
    let bytes = make::data_from_blocks(&blocks)?;
    FastData::decode(&bytes, "the data just made")?;
    let tmp = output.with_extension("partial");
    std::fs::write(&tmp, &bytes)
        .and_then(|_| std::fs::rename(&tmp, output))
        .map_err(|e| {
            let _ = std::fs::remove_file(&tmp);
            CliError::io(&format!("writing {}", output.display()), e)
        })?;
    print(&format!("{}: {} bytes\n", output.display(), bytes.len()))
}
