//! The on-disk cache of the physical sky's precomputed tables.
//!
//! The library has no I/O: it gives the tables' bytes ([`Tables::to_bytes`]) keyed by every
//! parameter and its table version ([`Physical::table_key`]); this module keeps them as files
//! named by the FNV-1a 64 hash of the key, in the platform's cache directory:
//! `$SKYLUM_CACHE_DIR` if set, else `$XDG_CACHE_HOME/skylum`, else `~/.cache/skylum` (Linux and
//! other Unix), `~/Library/Caches/skylum` (macOS), `%LOCALAPPDATA%\skylum` (Windows). A file of
//! another key or version is not used (the key is checked inside the file too); files are
//! written atomically (temporary name, rename).

use crate::cli_error::CliError;
use skylum::models::physical::tables::{fnv1a64, Tables};
use skylum::models::physical::Physical;
use skylum::models::Model;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// The environment variable that moves the cache.
pub const ENV: &str = "SKYLUM_CACHE_DIR";

/// The cache directory: `explicit` (a `--cache-dir`), else the environment and the platform's
/// convention; `None` when no home directory is known.
pub fn dir(explicit: Option<&Path>) -> Option<PathBuf> {
    if let Some(p) = explicit {
        return Some(p.to_path_buf());
    }
    let var = |k: &str| {
        std::env::var_os(k)
            .filter(|v| !v.is_empty())
            .map(PathBuf::from)
    };
    if let Some(p) = var(ENV) {
        return Some(p);
    }
    if cfg!(windows) {
        return var("LOCALAPPDATA").map(|p| p.join("skylum"));
    }
    if cfg!(target_os = "macos") {
        return var("HOME").map(|p| p.join("Library/Caches/skylum"));
    }
    var("XDG_CACHE_HOME")
        .map(|p| p.join("skylum"))
        .or_else(|| var("HOME").map(|p| p.join(".cache/skylum")))
}

/// The file of an atmosphere's tables.
pub fn file(dir: &Path, model: &Physical) -> PathBuf {
    dir.join(format!(
        "physical-{:016x}.bin",
        fnv1a64(model.table_key().as_bytes())
    ))
}

/// The cached tables of `model`, if a valid file is there.
pub fn load(dir: &Path, model: &Physical) -> Option<Arc<Tables>> {
    let bytes = std::fs::read(file(dir, model)).ok()?;
    Tables::from_bytes(&bytes, &model.table_key())
        .ok()
        .map(Arc::new)
}

/// Writes `tables` for `model` into `dir` (created if missing).
pub fn store(dir: &Path, model: &Physical, tables: &Tables) -> Result<PathBuf, CliError> {
    std::fs::create_dir_all(dir).map_err(|e| {
        CliError::io(
            &format!("creating the cache directory {}", dir.display()),
            e,
        )
    })?;
    let path = file(dir, model);
    let bytes = tables.to_bytes();
    skylum_render::canvas::write_atomically(&path, |tmp| {
        std::fs::write(tmp, &bytes).map_err(|e| e.to_string())
    })
    .map_err(|e| {
        CliError::io(
            "writing the physical tables",
            std::io::Error::other(e.to_string()),
        )
    })?;
    Ok(path)
}

/// The model with its cached tables attached when they exist (a physical model; any other
/// model is returned as it is).
pub fn attach_if_cached(model: Model) -> Model {
    match model {
        Model::Physical(p) if !p.has_tables() => {
            let t = dir(None).and_then(|d| load(&d, &p));
            match t {
                Some(t) => Model::Physical(p.clone().with_tables(t).unwrap_or(p)),
                None => Model::Physical(p),
            }
        }
        m => m,
    }
}

/// The model with its tables: from the cache, or computed (with a progress bar on standard
/// error) and stored there. For commands that evaluate the atmosphere at many sun angles.
pub fn prepare(model: Model, explicit: Option<&Path>) -> Result<Model, CliError> {
    let Model::Physical(p) = model else {
        return Ok(model);
    };
    if p.has_tables() {
        return Ok(Model::Physical(p));
    }
    let d = dir(explicit);
    if let Some(t) = d.as_deref().and_then(|d| load(d, &p)) {
        return Ok(Model::Physical(p.with_tables(t)?));
    }
    let t = compute(&p);
    if let Some(d) = &d {
        store(d, &p, &t)?;
    }
    Ok(Model::Physical(p.with_tables(Arc::new(t))?))
}

/// Computes the tables of `p` with a progress bar.
pub fn compute(p: &Physical) -> Tables {
    let bar = indicatif::ProgressBar::new(Tables::SUN_NODES as u64);
    bar.set_style(
        indicatif::ProgressStyle::with_template(
            "skylum: precomputing the physical sky {bar:30} {pos}/{len} sun angles {elapsed}",
        )
        .expect("template"),
    );
    let t = p.precompute(&mut |done, _| bar.set_position(done as u64));
    bar.finish_and_clear();
    t
}

/// Removes every tables file of the cache directory; returns how many.
pub fn clear(dir: &Path) -> Result<usize, CliError> {
    let entries = match std::fs::read_dir(dir) {
        Ok(e) => e,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(0),
        Err(e) => return Err(CliError::io(&format!("reading {}", dir.display()), e)),
    };
    let mut n = 0;
    for e in entries.flatten() {
        let name = e.file_name().to_string_lossy().into_owned();
        if name.starts_with("physical-") && name.ends_with(".bin") {
            std::fs::remove_file(e.path())
                .map_err(|err| CliError::io(&format!("removing {}", e.path().display()), err))?;
            n += 1;
        }
    }
    Ok(n)
}
