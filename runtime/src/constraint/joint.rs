//! A joint held at a value: `phi = q_j - value` (one row, Jc = e_j^T).

use super::{Constraint, ConstraintRow};
use crate::kinematics::ToolKinematics;
use crate::Error;
use nalgebra::RowSVector;

/// Joint `joint` (0-based) of an `N`-joint robot held at `value` (rad or m).
///
/// ```
/// use projdyn::constraint::FixedJoint;
/// let brake = FixedJoint::<3>::new(0, 0.0)?;
/// assert!(FixedJoint::<3>::new(3, 0.0).is_err()); // joints are 0, 1, 2
/// # Ok::<(), projdyn::Error>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FixedJoint<const N: usize> {
    joint: usize,
    value: f64,
}

impl<const N: usize> FixedJoint<N> {
    /// Holds joint `joint` (0-based) at `value`.
    ///
    /// # Errors
    /// [`Error::JointOutOfRange`] if `joint >= N`, naming it and `N`;
    /// [`Error::Invalid`] if `value` is not finite.
    pub fn new(joint: usize, value: f64) -> Result<Self, Error> {
        if joint >= N {
            return Err(Error::JointOutOfRange {
                what: "fixed joint",
                index: joint,
                joints: N,
            });
        }
        if !value.is_finite() {
            return Err(Error::Invalid {
                what: "fixed joint value must be finite",
            });
        }
        Ok(FixedJoint { joint, value })
    }
}

impl<const N: usize> Constraint<N> for FixedJoint<N> {
    type Rows = nalgebra::Const<1>;

    fn row(&self, _i: usize, tool: &ToolKinematics<N>) -> ConstraintRow<N> {
        let mut jacobian = RowSVector::zeros();
        jacobian[self.joint] = 1.0;
        ConstraintRow {
            phi: tool.q[self.joint] - self.value,
            jacobian,
            jacobian_dot_qd: 0.0,
        }
    }
}
