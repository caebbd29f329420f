//! Typed errors of the library.
//!
//! Every error caused by what a user supplied (a file, a field in it, a command-line
//! argument) is an [`Error::Input`] or one of the more specific input variants, and
//! names where the bad value came from, the field and what is wrong. The CLI maps
//! [`Error::exit_code`] to the process exit code: 2 for bad input, 4 for an environment
//! that refused a write (stdout closed or full, a disk full), 1 for an internal failure.

use std::path::PathBuf;

/// Where an input came from: a file, or the command line.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Source {
    File(PathBuf),
    CommandLine,
    /// Input built in code by a library user (no file behind it).
    Api,
}

impl std::fmt::Display for Source {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Source::File(p) => write!(f, "{}", p.display()),
            Source::CommandLine => write!(f, "command line"),
            Source::Api => write!(f, "input"),
        }
    }
}

impl From<&std::path::Path> for Source {
    fn from(p: &std::path::Path) -> Self {
        Source::File(p.to_path_buf())
    }
}

#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A file could not be read.
    #[error("{}: cannot read file: {message}", file.display())]
    Io { file: PathBuf, message: String },

    /// A value in a file or on the command line is malformed or out of range.
    #[error("{origin}: {field}: {message}")]
    Input {
        origin: Source,
        field: String,
        message: String,
    },

    /// Inverse kinematics could not place a pad centre on its target.
    #[error(
        "finger '{finger}': target ({:.6}, {:.6}, {:.6}) m is unreachable within the joint limits (residual {residual:.3e} m)",
        target[0], target[1], target[2]
    )]
    Unreachable {
        finger: String,
        target: [f64; 3],
        residual: f64,
    },

    /// A numerical failure with a named physical cause (singular configuration, a
    /// compliance matrix that is not positive definite, ...).
    #[error("{0}")]
    Numerical(String),

    /// An output file named on the command line (`--out`, `--csv`, `--plot`) cannot be
    /// written there: checked before any computation, so a bad path costs nothing.
    #[error("{option} {}: {message}", file.display())]
    Output {
        /// The command-line option that names the file.
        option: String,
        file: PathBuf,
        message: String,
    },

    /// The environment refused a write that the command line asked for: stdout closed
    /// (a pipe whose reader left) or full (`/dev/full`), a disk full while writing an
    /// output file. Not a bug and not bad input: exit code 4.
    #[error("{0}")]
    Environment(String),

    /// A computed quantity that would reach the output is not finite. The last line of
    /// defence behind input validation: the value is never printed, and the error names
    /// the output field and the input that produced it.
    #[error(
        "{input}: the result's {field} came out as {value}, not a finite number; it is not printed (the input leads to a degenerate computation)"
    )]
    NonFinite {
        /// The input file(s) of the run.
        input: String,
        /// Where in the output, e.g. `cells[0][1].alpha_max`.
        field: String,
        value: f64,
    },

    /// A bug: something the library should never produce.
    #[error("internal error: {0}")]
    Internal(String),
}

impl Error {
    /// Build an [`Error::Input`].
    pub fn input(
        source: impl Into<Source>,
        field: impl Into<String>,
        message: impl Into<String>,
    ) -> Self {
        Error::Input {
            origin: source.into(),
            field: field.into(),
            message: message.into(),
        }
    }

    /// Process exit code for this error: 2 for bad input (the user can fix it), 4 for
    /// the environment (stdout or a disk refused a write), 1 for an internal failure.
    pub fn exit_code(&self) -> i32 {
        match self {
            Error::Internal(_) => 1,
            Error::Environment(_) => 4,
            _ => 2,
        }
    }
}

pub type Result<T> = std::result::Result<T, Error>;
