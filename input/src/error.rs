//! A problem with an input file that is not a robot file (a scenario, a
//! samples CSV, a trajectory) or with an output: where, and what.

use crate::location::{one_line, shortened, Location};

/// A file that cannot be read or used, or an output that cannot be written.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{}", one_line(&format!("{location}: {kind}")))]
pub struct Error {
    /// Where: file, line and column, field.
    pub location: Location,
    /// What.
    pub kind: ErrorKind,
}

/// What is wrong.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ErrorKind {
    /// A file or folder could not be read.
    #[error("{0}")]
    Read(String),
    /// An output could not be written.
    #[error("{0}")]
    Write(String),
    /// YAML syntax, a wrong type, or an unknown, duplicated or missing field.
    #[error("{0}")]
    Yaml(String),
    /// A number expression that does not parse or names something unknown.
    #[error("malformed expression `{}`: {reason}", shortened(text))]
    Expression {
        /// The expression as written.
        text: String,
        /// What the parser expected.
        reason: String,
    },
    /// A value outside its domain.
    #[error("{message}")]
    Invalid {
        /// What is wrong and what would be valid.
        message: String,
    },
}

impl Error {
    /// An error at `field` of `file`.
    pub fn at(file: &str, field: &str, kind: ErrorKind) -> Self {
        Error {
            location: Location::field(file, field),
            kind,
        }
    }

    /// An [`ErrorKind::Invalid`] at `field` of `file`.
    pub fn invalid(file: &str, field: &str, message: impl Into<String>) -> Self {
        Self::at(
            file,
            field,
            ErrorKind::Invalid {
                message: message.into(),
            },
        )
    }

    /// An [`ErrorKind::Invalid`] at line `line`, column `column` of `file`.
    pub fn at_line(file: &str, line: usize, column: usize, message: impl Into<String>) -> Self {
        Error {
            location: Location::line_col(file, line, column),
            kind: ErrorKind::Invalid {
                message: message.into(),
            },
        }
    }

    /// Whether the problem is with the input (exit code 2) rather than the disk.
    pub fn is_bad_input(&self) -> bool {
        !matches!(self.kind, ErrorKind::Write(_))
    }
}
