//! Errors that reach the user as one line: `file: key: reason`.
//!
//! A validator knows the key and the reason, not the file: it returns [`Error::Invalid`], and the
//! loader that read the file adds it once ([`Error::in_file`], [`InFile::in_file`]). A value given
//! on the command line is marked as such by the command line ([`InFile::on_command_line`]).

use std::fmt;
use std::path::{Path, PathBuf};

/// Every failure ridelab reports. `Display` is always a single line naming the file (or
/// argument) when known, the key or column, and what is wrong with it.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A value in an input file (or command-line argument) is missing, malformed or out of range.
    #[error("{}: {key}: {reason}", .file.display())]
    Input {
        /// File (or `--argument`) the value came from.
        file: PathBuf,
        /// Dotted key path, column name or `line N` locating the value.
        key: String,
        /// What is wrong, in words.
        reason: String,
    },
    /// A value is missing, malformed or out of range, before anyone has said where it came from:
    /// what a validator returns. The loader of the file turns it into [`Error::Input`]
    /// ([`Error::in_file`]); one that never meets a file (a value built in code) reads
    /// `key: reason`.
    #[error("{key}: {reason}")]
    Invalid {
        /// Dotted key path, column name or `line N` locating the value.
        key: String,
        /// What is wrong, in words.
        reason: String,
    },
    /// A file could not be read or written.
    #[error("{}: {action}: {source}", .file.display())]
    Io {
        /// The path.
        file: PathBuf,
        /// `read`, `write`, `create directory` ...
        action: &'static str,
        /// The operating system's reason.
        source: std::io::Error,
    },
    /// A computation failed in a way the inputs did not predict (solver diverged, state not finite).
    #[error("{context}: {reason}")]
    Numerical {
        /// Where it happened (time, body, quantity).
        context: String,
        /// What happened.
        reason: String,
    },
}

/// Where a value given on the command line comes from, in place of a file: an [`Error::Input`]
/// with this origin names the value by its key (`n`, `realisations`, `duration_s`), and the
/// command line maps the key to its flag.
pub const COMMAND_LINE: &str = "command line";

/// Result with ridelab's [`Error`].
pub type Result<T> = std::result::Result<T, Error>;

impl Error {
    /// An input error at `file`, `key`, with `reason`.
    pub fn input(file: impl AsRef<Path>, key: impl fmt::Display, reason: impl fmt::Display) -> Self {
        Error::Input { file: file.as_ref().to_path_buf(), key: key.to_string(), reason: one_line(&reason.to_string()) }
    }

    /// A value `key` that is wrong for `reason`, wherever it came from ([`Error::Invalid`]).
    pub fn invalid(key: impl fmt::Display, reason: impl fmt::Display) -> Self {
        Error::Invalid { key: key.to_string(), reason: one_line(&reason.to_string()) }
    }

    /// The error with `file` as the origin of an [`Error::Invalid`] ([`Error::Input`] at `file`);
    /// every other error already says where it is and is left as it is.
    pub fn in_file(self, file: impl AsRef<Path>) -> Self {
        match self {
            Error::Invalid { key, reason } => Error::Input { file: file.as_ref().to_path_buf(), key, reason },
            other => other,
        }
    }

    /// An input error about the command-line value `key` (origin [`COMMAND_LINE`]): the library
    /// names the value's key, never a flag; the command line turns the key into the flag that
    /// set it.
    pub fn argument(key: impl fmt::Display, reason: impl fmt::Display) -> Self {
        Error::input(COMMAND_LINE, key, reason)
    }

    /// A read failure of `file`.
    pub fn read(file: impl AsRef<Path>, source: std::io::Error) -> Self {
        Error::Io { file: file.as_ref().to_path_buf(), action: "cannot read", source }
    }

    /// A write failure of `file`.
    pub fn write(file: impl AsRef<Path>, source: std::io::Error) -> Self {
        Error::Io { file: file.as_ref().to_path_buf(), action: "cannot write", source }
    }

    /// The error with a path under `from` named under `to` instead: an output written in a
    /// staging directory is reported at the place the user asked for ([`crate::foundation::io::StagedDir::fill`]).
    pub fn relocated(self, from: &Path, to: &Path) -> Self {
        let moved = |file: PathBuf| match file.strip_prefix(from) {
            Ok(rest) if rest.as_os_str().is_empty() => to.to_path_buf(),
            Ok(rest) => to.join(rest),
            Err(_) => file,
        };
        match self {
            Error::Input { file, key, reason } => Error::Input { file: moved(file), key, reason },
            Error::Io { file, action, source } => Error::Io { file: moved(file), action, source },
            other => other,
        }
    }

    /// A numerical failure.
    pub fn numerical(context: impl fmt::Display, reason: impl fmt::Display) -> Self {
        Error::Numerical { context: context.to_string(), reason: one_line(&reason.to_string()) }
    }
}

/// [`Error::in_file`] on the error of a [`Result`].
pub trait InFile<T> {
    /// The result with `file` as the origin of an [`Error::Invalid`].
    fn in_file(self, file: impl AsRef<Path>) -> Result<T>;

    /// The result with the command line as the origin of an [`Error::Invalid`]: the value came
    /// from an argument ([`Error::argument`]), and the command line names its flag.
    fn on_command_line(self) -> Result<T>;
}

impl<T> InFile<T> for Result<T> {
    fn in_file(self, file: impl AsRef<Path>) -> Result<T> {
        self.map_err(|e| e.in_file(file))
    }

    fn on_command_line(self) -> Result<T> {
        self.in_file(COMMAND_LINE)
    }
}

/// Folds a possibly multi-line message into one line.
pub fn one_line(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// Checks that `value` is finite and inside `[lo, hi]`; `key` names it in the
/// [`Error::Invalid`].
pub fn check_range(key: &str, value: f64, lo: f64, hi: f64) -> Result<f64> {
    if !value.is_finite() {
        return Err(Error::invalid(key, format!("must be a finite number, got {value}")));
    }
    if value < lo || value > hi {
        return Err(Error::invalid(key, format!("must lie in [{lo}, {hi}], got {value}")));
    }
    Ok(value)
}

/// Checks that `value` is finite and strictly positive; `key` names it in the [`Error::Invalid`].
pub fn check_positive(key: &str, value: f64) -> Result<f64> {
    if !value.is_finite() || value <= 0.0 {
        return Err(Error::invalid(key, format!("must be a finite number > 0, got {value}")));
    }
    Ok(value)
}
