//! The command line's one error type: a message and an exit status.

use std::fmt;

/// An error that ends the command: status 2 for bad input, 1 for a failure of the machine
/// (an unwritable output, a broken pipe).
#[derive(Debug)]
pub struct CliError {
    message: String,
    status: u8,
}

impl CliError {
    /// Bad input from the user (exit status 2).
    pub fn input(message: impl Into<String>) -> Self {
        Self {
            message: message.into(),
            status: 2,
        }
    }

    /// A failure while writing results (exit status 1).
    pub fn io(what: &str, e: std::io::Error) -> Self {
        Self {
            message: format!("{what}: {e}"),
            status: 1,
        }
    }

    /// The exit status.
    pub fn status(&self) -> u8 {
        self.status
    }
}

impl fmt::Display for CliError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl From<skylum::Error> for CliError {
    fn from(e: skylum::Error) -> Self {
        CliError::input(e.to_string())
    }
}
