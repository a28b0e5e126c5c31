//! Staging a run of many files (the figures, a report): written into a hidden folder inside the
//! output folder and moved into place together at the end.

use crate::error::RenderError;
use std::path::{Path, PathBuf};

/// The folder a run of several files (the figures, a report) writes into before its files are
/// moved to the output folder, all at once: a fresh folder `PREFIXPID-NANOS-K.partial` inside it,
/// removed when the run ends without [`Stage::commit`] (and, when the run was killed, by the
/// next run with the same prefix).
pub struct Stage {
    out: PathBuf,
    /// The staging folder: write the run's files here.
    pub dir: PathBuf,
    committed: bool,
}

impl Stage {
    /// A fresh staging folder in `out` (which must exist), stale ones of `prefix` removed.
    pub fn new(out: &Path, prefix: &'static str) -> Result<Self, RenderError> {
        remove_stale_stages(out, prefix);
        let nanos = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map(|d| d.as_nanos())
            .unwrap_or(0);
        let pid = std::process::id();
        for k in 0..100u32 {
            let dir = out.join(format!("{prefix}{pid}-{nanos}-{k}.partial"));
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
    pub fn commit(mut self, files: &[PathBuf]) -> Result<(), RenderError> {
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
fn remove_stale_stages(out: &Path, prefix: &str) {
    let Ok(entries) = std::fs::read_dir(out) else {
        return;
    };
    let proc = Path::new("/proc/self").exists();
    for e in entries.flatten() {
        let name = e.file_name().to_string_lossy().into_owned();
        let Some(rest) = name.strip_prefix(prefix) else {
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
