//! One error type for the whole tool, mapped to the exit codes of the README.

use std::fmt;

/// Exit status of a run stopped by its environment: an output that could not
/// be written (disk full, I/O error).
pub const EXIT_ENVIRONMENT: i32 = 4;

/// Everything that can go wrong, by whose fault it is.
#[derive(Debug, Clone, PartialEq)]
pub enum Error {
    /// Bad input: a field out of range, a file that cannot be read or parsed.
    /// `field` names the offending field (dotted TOML path or CLI flag).
    Input { field: String, message: String },
    /// A numerical or internal failure that is not the user's fault.
    Internal(String),
    /// The environment failed: a write error (disk full, I/O error, quota)
    /// on an output file. Not the input's fault and not a bug (README, exit 4).
    Environment(String),
}

impl Error {
    /// A bad-input error for `field`.
    pub fn input(field: impl Into<String>, message: impl Into<String>) -> Self {
        Error::Input {
            field: field.into(),
            message: message.into(),
        }
    }

    /// An internal error.
    pub fn internal(message: impl Into<String>) -> Self {
        Error::Internal(message.into())
    }

    /// An environment (write) error.
    pub fn environment(message: impl Into<String>) -> Self {
        Error::Environment(message.into())
    }

    /// Process exit status: 2 for bad input or usage, 1 for internal errors,
    /// 4 for a failed write (the README's exit-status table).
    pub fn exit_code(&self) -> i32 {
        match self {
            Error::Input { .. } => 2,
            Error::Internal(_) => 1,
            Error::Environment(_) => EXIT_ENVIRONMENT,
        }
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::Input { field, message } => write!(f, "invalid `{field}`: {message}"),
            Error::Internal(m) => write!(f, "internal error: {m}"),
            Error::Environment(m) => {
                write!(f, "write failed (the environment, not the input): {m}")
            }
        }
    }
}

impl std::error::Error for Error {}

/// Result alias used across the crate.
pub type Result<T> = std::result::Result<T, Error>;

/// A number for a message: as Rust prints it when that is short (at most 17
/// characters), else in short scientific form (`1e-300`, not 300 digits).
pub fn short_num(x: f64) -> String {
    let plain = format!("{x}");
    if plain.len() <= 17 {
        plain
    } else {
        format!("{x:e}")
    }
}
