//! A loaded robot with its joint count as a type: `projdyn::RobotModel<N>`
//! (and the payload and parameter traits), so every controller, the
//! simulator and identification run on it unchanged.
//!
//! ```
//! use projdyn::RobotModel;
//! use projdyn_jit::{LoadOptions, Robot};
//! let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../robots/phantom_omni.yaml");
//! let robot = Robot::load(path.as_ref(), "phantom_omni.yaml", &LoadOptions::default())?;
//! let phantom = robot.into_typed::<3>()?;
//! let q = nalgebra::Vector3::new(0.0, 1.0471975511965976, -2.0943951023931953);
//! assert!((phantom.forward_kinematics(&q)[(0, 3)] - 0.132).abs() < 1e-12);
//! # Ok::<(), projdyn_jit::Error>(())
//! ```

use crate::error::Error;
use crate::robot::Robot;
use nalgebra::{Matrix4, SMatrix, SVector, Vector3, Vector6};
use projdyn::friction::JointFriction;
use projdyn::model::{Dynamics, Kinematics};
use projdyn::parameters::LinearInParameters;
use projdyn::payload::CarriesPayload;
use projdyn::RobotModel;
use projdyn_codegen::functions::Function;
use std::sync::Arc;

/// The joint counts [`with_joint_count!`](crate::with_joint_count) turns
/// into a type: 1 to 12. Each count is one copy, in the binary, of whatever
/// its caller runs on a `Typed<N>` (the CLI's and the scenario runner's
/// loops), so the bound is set by build time, not by the loader
/// ([`crate::MAX_DOF`]).
pub const MAX_TYPED_DOF: usize = 12;

/// Runs `$body` with `$n` a `const usize` equal to `$dof` when it is 1 to
/// [`MAX_TYPED_DOF`], else `$other`: the one match from a joint count known
/// at run time to the type `Typed<N>` needs.
///
/// ```
/// fn joints<const N: usize>() -> usize { N }
/// let dof = 7;
/// let n = projdyn_jit::with_joint_count!(dof, N => joints::<N>(), _ => 0);
/// assert_eq!(n, 7);
/// assert_eq!(projdyn_jit::with_joint_count!(13, N => joints::<N>(), _ => 0), 0);
/// ```
#[macro_export]
macro_rules! with_joint_count {
    ($dof:expr, $n:ident => $body:expr, _ => $other:expr) => {
        $crate::with_joint_count!(@arms $dof, $n, $body, $other, 1 2 3 4 5 6 7 8 9 10 11 12)
    };
    (@arms $dof:expr, $n:ident, $body:expr, $other:expr, $($k:literal)*) => {
        match $dof {
            $($k => {
                const $n: usize = $k;
                $body
            })*
            _ => $other,
        }
    };
}

/// A loaded robot of `N` joints, with `P` standard and `B` base parameters
/// for identification (`Robot::into_typed_parameters`); `P = B = 0` when
/// only the dynamics are wanted (`Robot::into_typed`). Cloning shares the
/// compiled code.
///
/// A function the robot was loaded without ([`crate::LoadOptions::functions`])
/// returns NaN in every entry, which the controllers and the simulator
/// refuse (`projdyn::Error::NonFinite`).
#[derive(Clone, Debug)]
pub struct Typed<const N: usize, const P: usize = 0, const B: usize = 0> {
    robot: Arc<Robot>,
}

impl Robot {
    /// This robot as a `RobotModel<N>`.
    ///
    /// # Errors
    /// [`Error::Dof`] unless the robot has `N` joints.
    pub fn into_typed<const N: usize>(self) -> Result<Typed<N>, Error> {
        Typed::new(Arc::new(self))
    }

    /// This robot as a `LinearInParameters<N, P, B>` too.
    ///
    /// # Errors
    /// [`Error::Dof`] unless the robot has `N` joints, [`Error::Length`]
    /// unless it has `P` standard and `B` base parameters.
    pub fn into_typed_parameters<const N: usize, const P: usize, const B: usize>(
        self,
    ) -> Result<Typed<N, P, B>, Error> {
        Typed::new(Arc::new(self))
    }
}

impl<const N: usize, const P: usize, const B: usize> Typed<N, P, B> {
    /// The robot as a typed model.
    ///
    /// # Errors
    /// As [`Robot::into_typed_parameters`] (with `P = B = 0`, only the joint count is checked).
    pub fn new(robot: Arc<Robot>) -> Result<Self, Error> {
        if robot.dof() != N {
            return Err(Error::Dof {
                expected: N,
                dof: robot.dof(),
            });
        }
        let counts = [
            ("standard parameters", P, robot.standard_parameters().len()),
            ("base parameters", B, robot.base_parameters().len()),
        ];
        for (what, expected, got) in counts {
            if expected != 0 && expected != got {
                return Err(Error::Length {
                    what,
                    expected,
                    got,
                });
            }
        }
        Ok(Typed { robot })
    }

    /// The loaded robot.
    pub fn robot(&self) -> &Robot {
        &self.robot
    }

    /// `function` at `arguments`, each part of its result written into
    /// the slice of `parts` at its position; NaN everywhere if it cannot be
    /// evaluated.
    fn fill(&self, function: Function, arguments: &[&SVector<f64, N>], parts: &mut [&mut [f64]]) {
        let mut slices: [&[f64]; 3] = [&[]; 3];
        for (slice, argument) in slices.iter_mut().zip(arguments) {
            *slice = argument.as_slice();
        }
        let arguments = &slices[..arguments.len().min(3)];
        // The compiled function without the robot's named checks (the code
        // checks every length itself): those are for callers with slices of
        // any length, and here they cost as much as a short function.
        let called = self.robot.compiled(function).is_some_and(|compiled| {
            self.robot
                .call_parts(function, compiled, arguments, parts)
                .is_ok()
        });
        if !called {
            for part in parts.iter_mut() {
                part.fill(f64::NAN);
            }
        }
    }

    /// A result of one part, an R x C matrix.
    fn matrix<const R: usize, const C: usize>(
        &self,
        function: Function,
        arguments: &[&SVector<f64, N>],
    ) -> SMatrix<f64, R, C> {
        let mut m = SMatrix::<f64, R, C>::zeros();
        self.fill(function, arguments, &mut [m.as_mut_slice()]);
        m
    }

    /// A result of `K` square matrices, each N x N.
    fn squares<const K: usize>(
        &self,
        function: Function,
        arguments: &[&SVector<f64, N>],
    ) -> [SMatrix<f64, N, N>; K] {
        let mut out = [SMatrix::<f64, N, N>::zeros(); K];
        {
            let mut parts: [&mut [f64]; K] = [(); K].map(|_| &mut [][..]);
            for (part, m) in parts.iter_mut().zip(out.iter_mut()) {
                *part = m.as_mut_slice();
            }
            self.fill(function, arguments, &mut parts);
        }
        out
    }

    /// The tool pose: its 16 entries come row by row.
    fn pose(entries: &[f64; 16]) -> Matrix4<f64> {
        Matrix4::from_row_slice(entries)
    }
}

impl<const N: usize, const P: usize, const B: usize> RobotModel<N> for Typed<N, P, B> {
    fn name(&self) -> &str {
        self.robot.name()
    }

    fn joint_names(&self) -> [&str; N] {
        std::array::from_fn(|i| self.robot.joint_names()[i].as_str())
    }

    fn forward_kinematics(&self, q: &SVector<f64, N>) -> Matrix4<f64> {
        let mut out = [0.0; 16];
        self.fill(Function::ForwardKinematics, &[q], &mut [&mut out]);
        Self::pose(&out)
    }

    fn jacobian(&self, q: &SVector<f64, N>) -> SMatrix<f64, 6, N> {
        self.matrix(Function::Jacobian, &[q])
    }

    fn jacobian_dot_qd(&self, q: &SVector<f64, N>, qd: &SVector<f64, N>) -> Vector6<f64> {
        self.matrix(Function::JacobianDotQd, &[q, qd])
    }

    fn mass_matrix(&self, q: &SVector<f64, N>) -> SMatrix<f64, N, N> {
        self.matrix(Function::MassMatrix, &[q])
    }

    fn coriolis(&self, q: &SVector<f64, N>, qd: &SVector<f64, N>) -> SVector<f64, N> {
        self.matrix(Function::Coriolis, &[q, qd])
    }

    fn gravity(&self, q: &SVector<f64, N>) -> SVector<f64, N> {
        self.matrix(Function::Gravity, &[q])
    }

    fn friction(&self, qd: &SVector<f64, N>) -> SVector<f64, N> {
        self.matrix(Function::Friction, &[qd])
    }

    fn friction_parameters(&self) -> [JointFriction; N] {
        std::array::from_fn(|i| self.robot.friction_parameters()[i])
    }

    fn position_limits(&self) -> [(f64, f64); N] {
        let limits = self.robot.position_limits();
        std::array::from_fn(|i| limits[i])
    }

    fn velocity_limits(&self) -> [f64; N] {
        let limits = self.robot.velocity_limits();
        std::array::from_fn(|i| limits[i])
    }

    fn effort_limits(&self) -> [f64; N] {
        let limits = self.robot.effort_limits();
        std::array::from_fn(|i| limits[i])
    }

    fn inverse_dynamics(
        &self,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        qdd: &SVector<f64, N>,
    ) -> SVector<f64, N> {
        self.matrix(Function::InverseDynamics, &[q, qd, qdd])
    }

    fn mass_matrix_inverse(&self, q: &SVector<f64, N>) -> SMatrix<f64, N, N> {
        self.matrix(Function::MassMatrixInverse, &[q])
    }

    fn forward_dynamics(
        &self,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        tau: &SVector<f64, N>,
    ) -> SVector<f64, N> {
        self.matrix(Function::ForwardDynamics, &[q, qd, tau])
    }

    fn jacobian_derivative(&self, q: &SVector<f64, N>, qd: &SVector<f64, N>) -> SMatrix<f64, 6, N> {
        self.matrix(Function::JacobianDerivative, &[q, qd])
    }

    fn forward_dynamics_derivatives(
        &self,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        tau: &SVector<f64, N>,
    ) -> (SMatrix<f64, N, N>, SMatrix<f64, N, N>, SMatrix<f64, N, N>) {
        let [a, b, c] = self.squares(Function::ForwardDynamicsDerivatives, &[q, qd, tau]);
        (a, b, c)
    }

    fn inverse_dynamics_derivatives(
        &self,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        qdd: &SVector<f64, N>,
    ) -> (SMatrix<f64, N, N>, SMatrix<f64, N, N>) {
        let [a, b] = self.squares(Function::InverseDynamicsDerivatives, &[q, qd, qdd]);
        (a, b)
    }

    fn dynamics(&self, q: &SVector<f64, N>, qd: &SVector<f64, N>) -> Dynamics<N> {
        let mut d: Dynamics<N> = Dynamics {
            mass_matrix: SMatrix::<f64, N, N>::zeros(),
            coriolis: SVector::<f64, N>::zeros(),
            gravity: SVector::<f64, N>::zeros(),
            friction: SVector::<f64, N>::zeros(),
        };
        let mut parts = [
            d.mass_matrix.as_mut_slice(),
            d.coriolis.as_mut_slice(),
            d.gravity.as_mut_slice(),
            d.friction.as_mut_slice(),
        ];
        self.fill(Function::Dynamics, &[q, qd], &mut parts);
        d
    }

    fn kinematics(&self, q: &SVector<f64, N>, qd: &SVector<f64, N>) -> Kinematics<N> {
        let mut pose = [0.0; 16];
        let mut jacobian = SMatrix::<f64, 6, N>::zeros();
        let mut jacobian_dot_qd = Vector6::zeros();
        let mut parts = [
            &mut pose[..],
            jacobian.as_mut_slice(),
            jacobian_dot_qd.as_mut_slice(),
        ];
        self.fill(Function::Kinematics, &[q, qd], &mut parts);
        Kinematics {
            pose: Self::pose(&pose),
            jacobian,
            jacobian_dot_qd,
        }
    }
}

impl<const N: usize, const P: usize, const B: usize> CarriesPayload<N> for Typed<N, P, B> {
    fn payload_regressor(
        &self,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        qdd: &SVector<f64, N>,
    ) -> SMatrix<f64, N, 10> {
        self.matrix(Function::PayloadRegressor, &[q, qd, qdd])
    }

    fn gravity_acceleration(&self) -> Vector3<f64> {
        Vector3::from(self.robot.gravity_acceleration())
    }
}

impl<const N: usize, const P: usize, const B: usize> LinearInParameters<N, P, B>
    for Typed<N, P, B>
{
    fn standard_parameter_names(&self) -> [&str; P] {
        std::array::from_fn(|i| self.robot.standard_parameter_names()[i].as_str())
    }

    fn standard_parameters(&self) -> [f64; P] {
        std::array::from_fn(|i| self.robot.standard_parameters()[i])
    }

    fn regressor(
        &self,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        qdd: &SVector<f64, N>,
    ) -> SMatrix<f64, N, P> {
        self.matrix(Function::Regressor, &[q, qd, qdd])
    }

    fn base_parameter_names(&self) -> [&str; B] {
        std::array::from_fn(|i| self.robot.base_parameter_names()[i].as_str())
    }

    fn base_parameter_combinations(&self) -> [&[(usize, f64)]; B] {
        std::array::from_fn(|i| self.robot.base_parameter_combinations()[i].as_slice())
    }

    fn base_parameters(&self) -> [f64; B] {
        std::array::from_fn(|i| self.robot.base_parameters()[i])
    }

    fn base_regressor(
        &self,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        qdd: &SVector<f64, N>,
    ) -> SMatrix<f64, N, B> {
        self.matrix(Function::BaseRegressor, &[q, qd, qdd])
    }
}
