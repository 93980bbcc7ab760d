//! The tool's pose, Jacobian and J-dot qd at one state, computed once and
//! shared by the constraints and the operational-space laws.

use crate::RobotModel;
use nalgebra::{Matrix3, Matrix4, Rotation3, SMatrix, SVector, UnitQuaternion, Vector3, Vector6};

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

    /// Tool orientation R (3 x 3, base frame): the pose's rotation block.
    pub fn rotation(&self) -> Matrix3<f64> {
        self.pose.fixed_view::<3, 3>(0, 0).into_owned()
    }
}

/// The rotation that takes the orientation `R` to `R_d`, as a rotation
/// vector in the base frame: `log(R_d R^T)` = axis * angle, angle in [0, pi].
///
/// Computed through the unit quaternion of `R_d R^T` (Shepperd's method in
/// nalgebra), so it has no Euler-angle singularity and stays exact near
/// pi, where the matrix logarithm's skew part vanishes. For a small error
/// it is the familiar `(R_d R^T - R R_d^T)^vee / 2` to first order.
///
/// ```
/// use nalgebra::{Matrix3, Rotation3, Vector3};
/// let r = Matrix3::identity();
/// let r_d = *Rotation3::from_scaled_axis(Vector3::new(0.0, 0.0, 3.0)).matrix();
/// let e = projdyn::kinematics::orientation_error(&r_d, &r);
/// assert!((e - Vector3::new(0.0, 0.0, 3.0)).norm() < 1e-12);
/// ```
#[allow(non_snake_case)]
pub fn orientation_error(R_d: &Matrix3<f64>, R: &Matrix3<f64>) -> Vector3<f64> {
    let error = Rotation3::from_matrix_unchecked(R_d * R.transpose());
    let quaternion = UnitQuaternion::from_rotation_matrix(&error);
    // q and -q are the same rotation; w >= 0 picks the angle in [0, pi].
    let (w, v) = if quaternion.w < 0.0 {
        (-quaternion.w, -quaternion.imag())
    } else {
        (quaternion.w, quaternion.imag())
    };
    let s = v.norm();
    if s < 1e-300 {
        return v * 2.0;
    }
    v * (2.0 * nalgebra::RealField::atan2(s, w) / s)
}
