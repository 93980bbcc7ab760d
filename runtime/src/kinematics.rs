//! The tool's pose, Jacobian and J-dot qd at one state, computed once and
//! shared by the constraints and the operational-space laws.

use crate::RobotModel;
use nalgebra::{Matrix4, SMatrix, SVector, Vector3, Vector6};

/// Tool kinematics at `(q, qd)`, base frame (see [`RobotModel::jacobian`] for the row order).
#[derive(Clone, Copy, Debug)]
pub struct ToolKinematics<const N: usize> {
    /// Joint positions the quantities were evaluated at.
    pub q: SVector<f64, N>,
    /// Joint velocities the quantities were evaluated at.
    pub qd: SVector<f64, N>,
    /// Tool frame, a homogeneous transform.
    pub pose: Matrix4<f64>,
    /// Geometric Jacobian J (6 x N): linear rows 0-2, angular rows 3-5.
    pub jacobian: SMatrix<f64, 6, N>,
    /// J-dot qd (6), rows as in `jacobian`.
    pub jacobian_dot_qd: Vector6<f64>,
}

impl<const N: usize> ToolKinematics<N> {
    /// Evaluates the model's forward kinematics, Jacobian and J-dot qd ([`RobotModel::kinematics`]).
    pub fn evaluate<M: RobotModel<N>>(
        model: &M,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
    ) -> Self {
        let k = model.kinematics(q, qd);
        ToolKinematics {
            q: *q,
            qd: *qd,
            pose: k.pose,
            jacobian: k.jacobian,
            jacobian_dot_qd: k.jacobian_dot_qd,
        }
    }

    /// Tool origin in the base frame (m).
    pub fn position(&self) -> Vector3<f64> {
        Vector3::new(self.pose[(0, 3)], self.pose[(1, 3)], self.pose[(2, 3)])
    }

    /// Linear-velocity rows of the Jacobian (3 x N).
    pub fn linear_jacobian(&self) -> SMatrix<f64, 3, N> {
        self.jacobian.fixed_rows::<3>(0).into_owned()
    }

    /// Linear part of J-dot qd (3), the tool-origin acceleration at qdd = 0.
    pub fn linear_jacobian_dot_qd(&self) -> Vector3<f64> {
        self.jacobian_dot_qd.fixed_rows::<3>(0).into_owned()
    }
}
