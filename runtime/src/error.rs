//! The one error type of the control path: small, `Copy`, allocation-free.

use core::fmt;

/// Why a projected-dynamics computation returned no result.
///
/// Every runtime computation checks its inputs and its output: a NaN or an
/// infinity never leaves as a torque or an acceleration.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum Error {
    /// An input (state, reference, gain) or a result was NaN or infinite.
    NonFinite {
        /// Which quantity: `"q"`, `"qd"`, `"reference"`, `"torque"`, ...
        quantity: &'static str,
    },
    /// A constructor argument is out of its domain (a zero plane normal, a
    /// joint index past the last joint, a non-positive time step).
    Invalid {
        /// What is wrong and what would be valid.
        what: &'static str,
    },
    /// The law has no solution at this state, e.g. a passive joint that no
    /// active joint can compensate (spec 4.4), or a task the constrained robot
    /// cannot move in (spec 5.1).
    Unsolvable {
        /// Which law or matrix failed: `"passive torque"`, `"task inertia"`, ...
        what: &'static str,
        /// How far from solvable: the norm of the part that cannot be met
        /// (for passive joints the torque they would still receive, N m).
        residual: f64,
    },
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::NonFinite { quantity } => write!(f, "{quantity} is NaN or infinite"),
            Error::Invalid { what } => f.write_str(what),
            Error::Unsolvable { what, residual } => {
                write!(f, "{what} has no solution here (residual {residual:.3e})")
            }
        }
    }
}

impl core::error::Error for Error {}

/// `Ok(())` if every entry of `values` is finite, else [`Error::NonFinite`] naming `quantity`.
pub(crate) fn ensure_finite<'a>(
    quantity: &'static str,
    values: impl IntoIterator<Item = &'a f64>,
) -> Result<(), Error> {
    if values.into_iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(Error::NonFinite { quantity })
    }
}
