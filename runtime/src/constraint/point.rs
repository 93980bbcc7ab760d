//! The tool point fixed in space: `phi = p(q) - target` (three rows; on a
//! 3-joint arm this pins the robot and is singular where the arm is).

use super::{Constraint, ConstraintRow};
use crate::kinematics::ToolKinematics;
use nalgebra::Vector3;

/// The tool origin held at `target` (base frame, m).
///
/// ```
/// use projdyn::constraint::{Constraint, ToolPoint};
/// let pin = ToolPoint::new([0.132, 0.0, 0.0].into());
/// assert_eq!(projdyn::constraint::Rows::<ToolPoint, 3>::K, 3);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ToolPoint {
    /// The point the tool is held at.
    pub target: Vector3<f64>,
}

impl ToolPoint {
    /// The tool held at `target`.
    pub fn new(target: Vector3<f64>) -> Self {
        ToolPoint { target }
    }
}

impl<const N: usize> Constraint<N> for ToolPoint {
    type Rows = nalgebra::Const<3>;

    fn row(&self, i: usize, tool: &ToolKinematics<N>) -> ConstraintRow<N> {
        ConstraintRow {
            phi: tool.pose[(i, 3)] - self.target[i],
            jacobian: tool.jacobian.row(i).into_owned(),
            jacobian_dot_qd: tool.jacobian_dot_qd[i],
        }
    }
}
