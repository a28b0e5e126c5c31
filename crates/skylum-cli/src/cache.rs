//! The physical-table cache as the command line uses it: [`skylum_render::cache`] (the one
//! policy of every front end) with a progress bar on standard error while tables are computed.

use crate::cli_error::CliError;
use skylum::models::physical::tables::Tables;
use skylum::models::physical::Physical;
use skylum::models::Model;
use skylum_render::cache::{self, CacheError};
use std::path::{Path, PathBuf};

pub use cache::dir;

impl From<CacheError> for CliError {
    fn from(e: CacheError) -> Self {
        CliError::io(&e.context, e.source)
    }
}

/// Writes `tables` for `model` into `dir`.
pub fn store(dir: &Path, model: &Physical, tables: &Tables) -> Result<PathBuf, CliError> {
    Ok(cache::store(dir, model, tables)?)
}

/// The model with its cached tables attached when they exist ([`cache::attach_if_cached`]).
pub fn attach_if_cached(model: Model) -> Model {
    cache::attach_if_cached(model, None)
}

/// The model with its tables, from the cache or computed with a progress bar and stored
/// ([`cache::prepare`]).
pub fn prepare(model: Model, explicit: Option<&Path>) -> Result<Model, CliError> {
    let bar = Bar::new();
    let out = cache::prepare(model, explicit, &mut |done, _| bar.set(done));
    bar.finish();
    Ok(out?)
}

/// Computes the tables of `p` with a progress bar.
pub fn compute(p: &Physical) -> Tables {
    let bar = Bar::new();
    let t = p.precompute(&mut |done, _| bar.set(done));
    bar.finish();
    t
}

/// Removes every tables file of the cache directory; returns how many.
pub fn clear(dir: &Path) -> Result<usize, CliError> {
    Ok(cache::clear(dir)?)
}

/// The progress bar of a precompute, drawn from its first step only.
struct Bar(std::cell::OnceCell<indicatif::ProgressBar>);

impl Bar {
    fn new() -> Self {
        Self(std::cell::OnceCell::new())
    }

    fn set(&self, done: usize) {
        let bar = self.0.get_or_init(|| {
            let bar = indicatif::ProgressBar::new(Tables::SUN_NODES as u64);
            bar.set_style(
                indicatif::ProgressStyle::with_template(
                    "skylum: precomputing the physical sky {bar:30} {pos}/{len} sun angles \
                     {elapsed}",
                )
                .expect("template"),
            );
            bar
        });
        bar.set_position(done as u64);
    }

    fn finish(&self) {
        if let Some(b) = self.0.get() {
            b.finish_and_clear();
        }
    }
}
