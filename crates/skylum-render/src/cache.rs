//! The on-disk cache of the physical sky's precomputed tables: one policy for every front end
//! (the command line, `skylum view` and the Python package call these same functions).
//!
//! The library has no I/O: it gives the tables' bytes ([`Tables::to_bytes`]) keyed by every
//! parameter and its table version ([`Physical::table_key`]); this module keeps them as files
//! named by the FNV-1a 64 hash of the key, in the platform's cache directory:
//! `$SKYLUM_CACHE_DIR` if set, else `$XDG_CACHE_HOME/skylum`, else `~/.cache/skylum` (Linux and
//! other Unix), `~/Library/Caches/skylum` (macOS), `%LOCALAPPDATA%\skylum` (Windows). A file of
//! another key or version is not used (the key is checked inside the file too); files are
//! written atomically (temporary name, rename).
//!
//! The policy: a command that evaluates one sun ([`attach_if_cached`]) takes an atmosphere's
//! tables when they are in the cache and solves its sun directly otherwise; a command that
//! evaluates many suns ([`prepare`]) computes the tables when missing and stores them.

use skylum::models::physical::tables::{fnv1a64, Tables};
use skylum::models::physical::Physical;
use skylum::models::Model;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// The environment variable that moves the cache.
pub const ENV: &str = "SKYLUM_CACHE_DIR";

/// A cache operation that failed: what was being done and the I/O error.
#[derive(Debug)]
pub struct CacheError {
    /// What was being done, e.g. `creating the cache directory /x`.
    pub context: String,
    /// The error.
    pub source: std::io::Error,
}

impl std::fmt::Display for CacheError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}: {}", self.context, self.source)
    }
}

impl std::error::Error for CacheError {}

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

/// Writes `tables` for `model` into `dir` (created if missing); returns the file.
pub fn store(dir: &Path, model: &Physical, tables: &Tables) -> Result<PathBuf, CacheError> {
    std::fs::create_dir_all(dir).map_err(|e| CacheError {
        context: format!("creating the cache directory {}", dir.display()),
        source: e,
    })?;
    let path = file(dir, model);
    let bytes = tables.to_bytes();
    crate::output::write_atomically(&path, |tmp| {
        std::fs::write(tmp, &bytes).map_err(|e| e.to_string())
    })
    .map_err(|e| CacheError {
        context: "writing the physical tables".into(),
        source: std::io::Error::other(e.to_string()),
    })?;
    Ok(path)
}

/// The model with its cached tables (in [`dir`]`(explicit)`) attached when they exist (a
/// physical model; any other model is returned as it is).
pub fn attach_if_cached(model: Model, explicit: Option<&Path>) -> Model {
    match model {
        Model::Physical(p) if !p.has_tables() => {
            let t = dir(explicit).and_then(|d| load(&d, &p));
            match t {
                Some(t) => Model::Physical(p.clone().with_tables(t).unwrap_or(p)),
                None => Model::Physical(p),
            }
        }
        m => m,
    }
}

/// The model with its tables: from the cache, or computed (`progress(done, total)` per sun
/// angle) and stored there. For commands that evaluate the atmosphere at many sun angles.
pub fn prepare(
    model: Model,
    explicit: Option<&Path>,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<Model, CacheError> {
    let Model::Physical(p) = model else {
        return Ok(model);
    };
    if p.has_tables() {
        return Ok(Model::Physical(p));
    }
    let d = dir(explicit);
    let invalid = |e: skylum::Error| CacheError {
        context: "attaching the physical tables".into(),
        source: std::io::Error::other(e.to_string()),
    };
    if let Some(t) = d.as_deref().and_then(|d| load(d, &p)) {
        return Ok(Model::Physical(p.with_tables(t).map_err(invalid)?));
    }
    let t = p.precompute(progress);
    if let Some(d) = &d {
        store(d, &p, &t)?;
    }
    Ok(Model::Physical(
        p.with_tables(Arc::new(t)).map_err(invalid)?,
    ))
}

/// Removes every tables file of the cache directory; returns how many.
pub fn clear(dir: &Path) -> Result<usize, CacheError> {
    let entries = match std::fs::read_dir(dir) {
        Ok(e) => e,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(0),
        Err(e) => {
            return Err(CacheError {
                context: format!("reading {}", dir.display()),
                source: e,
            })
        }
    };
    let mut n = 0;
    for e in entries.flatten() {
        let name = e.file_name().to_string_lossy().into_owned();
        if name.starts_with("physical-") && name.ends_with(".bin") {
            std::fs::remove_file(e.path()).map_err(|err| CacheError {
                context: format!("removing {}", e.path().display()),
                source: err,
            })?;
            n += 1;
        }
    }
    Ok(n)
}
