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
        /// The first entry that is not finite (0-based; for a matrix,
        /// column-major), where known.
        entry: Option<usize>,
    },
    /// A joint index past the robot's last joint (indices in the Rust API are
    /// 0-based; robot and scenario files number joints from 1).
    JointOutOfRange {
        /// What the index was for: `"passive joint"`, ...
        what: &'static str,
        /// The index given (0-based).
        index: usize,
        /// The robot's joint count.
        joints: usize,
    },
    /// A constructor argument is out of its domain (a zero plane normal, a
    /// joint index past the last joint, a non-positive time step).
    Invalid {
        /// What is wrong and what would be valid.
        what: &'static str,
    },
    /// A batch's argument or result holds another count of states than its
    /// first argument ([`crate::batch`]).
    BatchLength {
        /// The argument or result: `"qd"`, `"tau"`, ...
        argument: &'static str,
        /// The states it holds.
        length: usize,
        /// The states the first argument holds.
        expected: usize,
        /// The first argument's name.
        first: &'static str,
    },
    /// The law has no solution at this state, e.g. a passive joint that no
    /// active joint can compensate (control.md §4.4), or a task the constrained robot
    /// cannot move in (control.md §5.1).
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
            Error::NonFinite {
                quantity,
                entry: None,
            } => write!(f, "{quantity} is NaN or infinite"),
            Error::NonFinite {
                quantity,
                entry: Some(i),
            } => write!(f, "{quantity} is NaN or infinite (entry {i}, 0-based)"),
            Error::JointOutOfRange {
                what,
                index,
                joints,
            } => write!(
                f,
                "{what} index {index} (0-based) is past the last joint: this robot's {joints} joints are 0 to {} (1 to {joints} in robot and scenario files)",
                joints.saturating_sub(1)
            ),
            Error::Invalid { what } => f.write_str(what),
            Error::BatchLength {
                argument,
                length,
                expected,
                first,
            } => write!(
                f,
                "{argument} holds {length} states where {first} holds {expected}: a batch's arguments and result hold one entry per state"
            ),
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
    match values.into_iter().position(|x| !x.is_finite()) {
        None => Ok(()),
        entry => Err(Error::NonFinite { quantity, entry }),
    }
}
