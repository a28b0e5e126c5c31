//! The error of writing a picture or a file, below the canvas and the writers that both use it.

use std::path::Path;

/// An error writing a picture: the file and what went wrong.
#[derive(Debug)]
pub struct RenderError {
    /// What failed, with the path.
    pub message: String,
}

impl std::fmt::Display for RenderError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for RenderError {}

impl RenderError {
    /// An error about `path`.
    pub fn at(path: &Path, what: impl std::fmt::Display) -> Self {
        Self {
            message: format!("{}: {what}", path.display()),
        }
    }
}
