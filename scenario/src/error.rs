//! Errors about a scenario file, in the robot files' form: the file, the
//! line and column where known, the field, what is wrong and what is valid.

pub use projdyn_input::Location;

/// A scenario that cannot be loaded or run.
#[derive(Debug, thiserror::Error)]
#[error("{}", projdyn_input::one_line(&format!("{location}: {kind}")))]
pub struct Error {
    /// Where: file, line and column, field.
    pub location: Location,
    /// What.
    pub kind: ErrorKind,
}

/// What is wrong with a scenario.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ErrorKind {
    /// A scenario file or folder could not be read.
    #[error("{0}")]
    Read(String),
    /// An output could not be written.
    #[error("{0}")]
    Write(String),
    /// YAML syntax, a wrong type, or an unknown, duplicated or missing field.
    #[error("{0}")]
    Yaml(String),
    /// A number expression that does not parse or names something unknown.
    #[error("malformed expression `{}`: {reason}", projdyn_input::shortened(text))]
    Expression {
        /// The expression as written.
        text: String,
        /// What the parser expected.
        reason: String,
    },
    /// A field whose value is outside its domain.
    #[error("{message}")]
    Invalid {
        /// What is wrong and what would be valid.
        message: String,
    },
    /// The simulation stopped: the runtime's error at a time.
    #[error("simulation stopped at t = {t} s: {error}")]
    Simulation {
        /// Simulated time of the failure (s).
        t: f64,
        /// The runtime's error.
        error: projdyn::Error,
    },
}

impl Error {
    /// An error at `field` of `file`.
    pub fn at(file: &str, field: &str, kind: ErrorKind) -> Self {
        Error {
            location: Location {
                file: file.to_string(),
                field: (!field.is_empty()).then(|| field.to_string()),
                ..Location::default()
            },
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

    /// Whether the problem is with the input (exit code 2) rather than the run or the disk.
    pub fn is_bad_input(&self) -> bool {
        matches!(
            self.kind,
            ErrorKind::Read(_)
                | ErrorKind::Yaml(_)
                | ErrorKind::Expression { .. }
                | ErrorKind::Invalid { .. }
        )
    }
}

impl From<projdyn_input::Error> for Error {
    fn from(e: projdyn_input::Error) -> Self {
        use projdyn_input::ErrorKind as Input;
        let kind = match e.kind {
            Input::Read(m) => ErrorKind::Read(m),
            Input::Write(m) => ErrorKind::Write(m),
            Input::Yaml(m) => ErrorKind::Yaml(m),
            Input::Expression { text, reason } => ErrorKind::Expression { text, reason },
            Input::Invalid { message } => ErrorKind::Invalid { message },
            // A kind added later is still a problem with the input file.
            other => ErrorKind::Invalid {
                message: other.to_string(),
            },
        };
        Error {
            location: e.location,
            kind,
        }
    }
}
