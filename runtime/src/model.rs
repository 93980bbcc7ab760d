//! The interface between a generated robot and the controllers.

use nalgebra::{Matrix4, SMatrix, SVector, Vector6};

/// M, b, g and friction at one state, as [`RobotModel::dynamics`] returns them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Dynamics<const N: usize> {
    /// M(q) (N x N), symmetric positive definite, the armature on its diagonal.
    pub mass_matrix: SMatrix<f64, N, N>,
    /// b(q, qd) = C(q, qd) qd (N).
    pub coriolis: SVector<f64, N>,
    /// g(q) (N).
    pub gravity: SVector<f64, N>,
    /// Joint friction(qd) (N), see [`RobotModel::friction`].
    pub friction: SVector<f64, N>,
}

impl<const N: usize> Dynamics<N> {
    /// Zero M, b, g and friction: what a batch's result slice starts as
    /// ([`crate::batch::Batched::dynamics_batch`]).
    #[must_use]
    pub fn zeros() -> Self {
        Dynamics {
            mass_matrix: SMatrix::zeros(),
            coriolis: SVector::zeros(),
            gravity: SVector::zeros(),
            friction: SVector::zeros(),
        }
    }

    /// M column by column (N N entries), then b, g and friction (N each):
    /// the order of a generated `dynamics_batch`'s entries. `K` must be
    /// N N + 3 N, which the compiler checks.
    #[must_use]
    pub fn from_entries<const K: usize>(entries: &[f64; K]) -> Self {
        const { assert!(K == N * N + 3 * N, "K must be N N + 3 N") };
        let vector = |part: usize| SVector::from_fn(|i, _| entries[N * N + part * N + i]);
        Dynamics {
            mass_matrix: SMatrix::from_fn(|i, j| entries[j * N + i]),
            coriolis: vector(0),
            gravity: vector(1),
            friction: vector(2),
        }
    }

    /// h = b + g + friction (spec section 1, with the joints' friction): the
    /// torque that holds the robot at qdd = 0, so M qdd + h = tau. Every
    /// runtime computation that needs h takes it from here.
    pub fn nonlinear_effects(&self) -> SVector<f64, N> {
        self.coriolis + self.gravity + self.friction
    }
}

/// The tool pose, J and J-dot qd at one state, as [`RobotModel::kinematics`] returns them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Kinematics<const N: usize> {
    /// Tool frame in the base frame, a homogeneous transform.
    pub pose: Matrix4<f64>,
    /// Geometric Jacobian (6 x N), rows as in [`RobotModel::jacobian`].
    pub jacobian: SMatrix<f64, 6, N>,
    /// J-dot qd (6).
    pub jacobian_dot_qd: Vector6<f64>,
}

/// The rigid-body model of an `N`-joint serial robot (spec section 1).
///
/// Units are SI; revolute joints in rad, prismatic joints in m. Frames: the
/// base frame for poses, Jacobians and their derivatives. Implementations are
/// allocation-free and never panic for finite inputs.
///
/// ```
/// use nalgebra::{Matrix4, SMatrix, SVector, Vector6};
/// use projdyn::RobotModel;
///
/// /// A point mass of 2 kg on a prismatic joint along z, gravity along -z.
/// struct Slider;
/// impl RobotModel<1> for Slider {
///     fn name(&self) -> &str { "slider" }
///     fn joint_names(&self) -> [&str; 1] { ["z"] }
///     fn forward_kinematics(&self, q: &SVector<f64, 1>) -> Matrix4<f64> {
///         Matrix4::new_translation(&nalgebra::Vector3::new(0.0, 0.0, q[0]))
///     }
///     fn jacobian(&self, _q: &SVector<f64, 1>) -> SMatrix<f64, 6, 1> {
///         SMatrix::from([[0.0, 0.0, 1.0, 0.0, 0.0, 0.0]])
///     }
///     fn jacobian_dot_qd(&self, _q: &SVector<f64, 1>, _qd: &SVector<f64, 1>) -> Vector6<f64> { Vector6::zeros() }
///     fn mass_matrix(&self, _q: &SVector<f64, 1>) -> SMatrix<f64, 1, 1> { SMatrix::from([[2.0]]) }
///     fn coriolis(&self, _q: &SVector<f64, 1>, _qd: &SVector<f64, 1>) -> SVector<f64, 1> { SVector::zeros() }
///     fn gravity(&self, _q: &SVector<f64, 1>) -> SVector<f64, 1> { SVector::from([2.0 * 9.81]) }
///     fn inverse_dynamics(&self, q: &SVector<f64, 1>, qd: &SVector<f64, 1>, qdd: &SVector<f64, 1>) -> SVector<f64, 1> {
///         self.mass_matrix(q) * qdd + self.coriolis(q, qd) + self.gravity(q)
///     }
/// }
///
/// let q = SVector::from([0.3]);
/// assert_eq!(Slider.nonlinear_effects(&q, &SVector::zeros())[0], 19.62);
/// ```
pub trait RobotModel<const N: usize> {
    /// The robot's name (its robot file's `name`): a method, not a
    /// constant, so a robot loaded at run time has one too.
    fn name(&self) -> &str;

    /// Joint names, base to tip.
    fn joint_names(&self) -> [&str; N];

    /// Tool frame in the base frame, a homogeneous transform.
    fn forward_kinematics(&self, q: &SVector<f64, N>) -> Matrix4<f64>;

    /// Geometric Jacobian J (6 x N): rows 0-2 the linear velocity of the tool
    /// origin, rows 3-5 the angular velocity, base frame.
    fn jacobian(&self, q: &SVector<f64, N>) -> SMatrix<f64, 6, N>;

    /// J-dot qd (6), the tool acceleration at qdd = 0, rows as in [`Self::jacobian`].
    fn jacobian_dot_qd(&self, q: &SVector<f64, N>, qd: &SVector<f64, N>) -> Vector6<f64>;

    /// Joint-space inertia matrix M(q) (N x N), symmetric positive definite.
    fn mass_matrix(&self, q: &SVector<f64, N>) -> SMatrix<f64, N, N>;

    /// Coriolis and centrifugal torques b(q, qd) = C(q, qd) qd, without gravity.
    fn coriolis(&self, q: &SVector<f64, N>, qd: &SVector<f64, N>) -> SVector<f64, N>;

    /// Gravity torques g(q).
    fn gravity(&self, q: &SVector<f64, N>) -> SVector<f64, N>;

    /// Joint friction viscous qd + coulomb sgn(qd) + offset, with sgn(0) = 0
    /// (N m, or N for prismatic joints); zero for a model without friction.
    fn friction(&self, _qd: &SVector<f64, N>) -> SVector<f64, N> {
        SVector::zeros()
    }

    /// The parameters behind [`Self::friction`], per joint, for a plant that
    /// models stiction ([`crate::sim`]); none for a model without friction.
    fn friction_parameters(&self) -> [crate::friction::JointFriction; N] {
        [crate::friction::JointFriction::NONE; N]
    }
    /// Position limits (lower, upper) per joint, rad or m; infinite where
    /// the robot file gives none.
    fn position_limits(&self) -> [(f64, f64); N] {
        [(f64::NEG_INFINITY, f64::INFINITY); N]
    }

    /// Speed limits per joint (rad/s or m/s); infinite where none is given.
    fn velocity_limits(&self) -> [f64; N] {
        [f64::INFINITY; N]
    }

    /// Torque or force limits per joint (N m or N); infinite where none is given.
    fn effort_limits(&self) -> [f64; N] {
        [f64::INFINITY; N]
    }

    /// Inverse dynamics tau = M(q) qdd + b(q, qd) + g(q) + friction(qd): the
    /// torque each joint's motor delivers.
    fn inverse_dynamics(
        &self,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        qdd: &SVector<f64, N>,
    ) -> SVector<f64, N>;

    /// M(q)^-1 (N x N). The default inverts [`Self::mass_matrix`] by
    /// Cholesky; generated robots override it with a closed form (a symbolic
    /// LDL^T).
    ///
    /// Where M is not positive definite (a model whose joint moves no mass
    /// and has no armature) there is no inverse: every entry is NaN, never a
    /// partial result, so the finiteness checks of the controllers and the
    /// simulator ([`crate::Error::NonFinite`]) catch it at the first use.
    fn mass_matrix_inverse(&self, q: &SVector<f64, N>) -> SMatrix<f64, N, N> {
        self.mass_matrix(q)
            .cholesky()
            .map_or(SMatrix::repeat(f64::NAN), |c| c.inverse())
    }
    /// Forward dynamics: qdd with M(q) qdd + b + g + friction(qd) = tau. The
    /// default solves with [`Self::dynamics`] by Cholesky; generated robots
    /// override it with a closed form. Every entry NaN where M is not
    /// positive definite, as [`Self::mass_matrix_inverse`].
    fn forward_dynamics(
        &self,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        tau: &SVector<f64, N>,
    ) -> SVector<f64, N> {
        let d = self.dynamics(q, qd);
        d.mass_matrix
            .cholesky()
            .map_or(SVector::repeat(f64::NAN), |c| {
                c.solve(&(tau - d.nonlinear_effects()))
            })
    }
    /// J-dot(q, qd) (6 x N), the time derivative of [`Self::jacobian`]; J-dot
    /// qd is [`Self::jacobian_dot_qd`]. The default takes central
    /// differences of J along qd; generated robots override it with the
    /// exact closed form.
    fn jacobian_derivative(&self, q: &SVector<f64, N>, qd: &SVector<f64, N>) -> SMatrix<f64, 6, N> {
        let h = 1e-6 / qd.amax().max(1.0);
        (self.jacobian(&(q + qd * h)) - self.jacobian(&(q - qd * h))) / (2.0 * h)
    }
    /// The derivatives of forward dynamics at (q, qd, tau): (d qdd / d q,
    /// d qdd / d qd, d qdd / d tau = M^-1), from qdd = forward_dynamics and
    /// d qdd = -M^-1 d tau at that qdd (differentiating M qdd + h = tau).
    /// The default composes [`Self::forward_dynamics`],
    /// [`Self::inverse_dynamics_derivatives`] and [`Self::mass_matrix_inverse`];
    /// generated robots override it with one closed form sharing their
    /// subexpressions.
    #[allow(clippy::type_complexity)]
    fn forward_dynamics_derivatives(
        &self,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        tau: &SVector<f64, N>,
    ) -> (SMatrix<f64, N, N>, SMatrix<f64, N, N>, SMatrix<f64, N, N>) {
        let qdd = self.forward_dynamics(q, qd, tau);
        let (dq, dqd) = self.inverse_dynamics_derivatives(q, qd, &qdd);
        let m_inverse = self.mass_matrix_inverse(q);
        (-(m_inverse * dq), -(m_inverse * dqd), m_inverse)
    }
    /// (d tau / d q, d tau / d qd) of [`Self::inverse_dynamics`] (each N x N,
    /// column j the derivative by joint j; d tau / d qdd is M). Friction's
    /// Coulomb term contributes nothing (its derivative is zero away from
    /// qd = 0). The default takes central differences (step 1e-6 scaled to
    /// each coordinate, about 1e-9 relative); generated robots override it
    /// with the exact closed form.
    fn inverse_dynamics_derivatives(
        &self,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        qdd: &SVector<f64, N>,
    ) -> (SMatrix<f64, N, N>, SMatrix<f64, N, N>) {
        let difference = |vary_q: bool| {
            SMatrix::<f64, N, N>::from_fn(|i, j| {
                let x = if vary_q { q[j] } else { qd[j] };
                let h = 1e-6 * x.abs().max(1.0);
                let shifted = |delta: f64| {
                    let (mut q, mut qd) = (*q, *qd);
                    if vary_q {
                        q[j] += delta;
                    } else {
                        qd[j] += delta;
                    }
                    self.inverse_dynamics(&q, &qd, qdd)[i]
                };
                (shifted(h) - shifted(-h)) / (2.0 * h)
            })
        };
        (difference(true), difference(false))
    }
    /// M, b, g and friction together. Generated robots override this with one
    /// function sharing the subexpressions of all of them, cheaper than the calls.
    fn dynamics(&self, q: &SVector<f64, N>, qd: &SVector<f64, N>) -> Dynamics<N> {
        Dynamics {
            mass_matrix: self.mass_matrix(q),
            coriolis: self.coriolis(q, qd),
            gravity: self.gravity(q),
            friction: self.friction(qd),
        }
    }

    /// Tool pose, J and J-dot qd together; generated robots override it with one pass.
    fn kinematics(&self, q: &SVector<f64, N>, qd: &SVector<f64, N>) -> Kinematics<N> {
        Kinematics {
            pose: self.forward_kinematics(q),
            jacobian: self.jacobian(q),
            jacobian_dot_qd: self.jacobian_dot_qd(q, qd),
        }
    }

    /// h = b + g + friction, the torque that holds the robot at qdd = 0
    /// ([`Dynamics::nonlinear_effects`]).
    fn nonlinear_effects(&self, q: &SVector<f64, N>, qd: &SVector<f64, N>) -> SVector<f64, N> {
        self.dynamics(q, qd).nonlinear_effects()
    }
}

/// A borrowed model is the model, every function forwarded (the closed
/// forms a generated robot overrides the defaults with included): so
/// `&dyn RobotModel<N>` drives the simulator and the controllers, and one
/// copy of their code serves every robot of `N` joints, generated or
/// loaded at run time.
impl<R: RobotModel<N> + ?Sized, const N: usize> RobotModel<N> for &R {
    fn name(&self) -> &str {
        (**self).name()
    }
    fn joint_names(&self) -> [&str; N] {
        (**self).joint_names()
    }
    fn forward_kinematics(&self, q: &SVector<f64, N>) -> Matrix4<f64> {
        (**self).forward_kinematics(q)
    }
    fn jacobian(&self, q: &SVector<f64, N>) -> SMatrix<f64, 6, N> {
        (**self).jacobian(q)
    }
    fn jacobian_dot_qd(&self, q: &SVector<f64, N>, qd: &SVector<f64, N>) -> Vector6<f64> {
        (**self).jacobian_dot_qd(q, qd)
    }
    fn mass_matrix(&self, q: &SVector<f64, N>) -> SMatrix<f64, N, N> {
        (**self).mass_matrix(q)
    }
    fn coriolis(&self, q: &SVector<f64, N>, qd: &SVector<f64, N>) -> SVector<f64, N> {
        (**self).coriolis(q, qd)
    }
    fn gravity(&self, q: &SVector<f64, N>) -> SVector<f64, N> {
        (**self).gravity(q)
    }
    fn friction(&self, qd: &SVector<f64, N>) -> SVector<f64, N> {
        (**self).friction(qd)
    }
    fn friction_parameters(&self) -> [crate::friction::JointFriction; N] {
        (**self).friction_parameters()
    }
    fn position_limits(&self) -> [(f64, f64); N] {
        (**self).position_limits()
    }
    fn velocity_limits(&self) -> [f64; N] {
        (**self).velocity_limits()
    }
    fn effort_limits(&self) -> [f64; N] {
        (**self).effort_limits()
    }
    fn inverse_dynamics(
        &self,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        qdd: &SVector<f64, N>,
    ) -> SVector<f64, N> {
        (**self).inverse_dynamics(q, qd, qdd)
    }
    fn mass_matrix_inverse(&self, q: &SVector<f64, N>) -> SMatrix<f64, N, N> {
        (**self).mass_matrix_inverse(q)
    }
    fn forward_dynamics(
        &self,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        tau: &SVector<f64, N>,
    ) -> SVector<f64, N> {
        (**self).forward_dynamics(q, qd, tau)
    }
    fn jacobian_derivative(&self, q: &SVector<f64, N>, qd: &SVector<f64, N>) -> SMatrix<f64, 6, N> {
        (**self).jacobian_derivative(q, qd)
    }
    fn forward_dynamics_derivatives(
        &self,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        tau: &SVector<f64, N>,
    ) -> (SMatrix<f64, N, N>, SMatrix<f64, N, N>, SMatrix<f64, N, N>) {
        (**self).forward_dynamics_derivatives(q, qd, tau)
    }
    fn inverse_dynamics_derivatives(
        &self,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        qdd: &SVector<f64, N>,
    ) -> (SMatrix<f64, N, N>, SMatrix<f64, N, N>) {
        (**self).inverse_dynamics_derivatives(q, qd, qdd)
    }
    fn dynamics(&self, q: &SVector<f64, N>, qd: &SVector<f64, N>) -> Dynamics<N> {
        (**self).dynamics(q, qd)
    }
    fn kinematics(&self, q: &SVector<f64, N>, qd: &SVector<f64, N>) -> Kinematics<N> {
        (**self).kinematics(q, qd)
    }
    fn nonlinear_effects(&self, q: &SVector<f64, N>, qd: &SVector<f64, N>) -> SVector<f64, N> {
        (**self).nonlinear_effects(q, qd)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A joint that moves nothing: M = 0.
    struct Massless;

    impl RobotModel<2> for Massless {
        fn name(&self) -> &str {
            "massless"
        }
        fn joint_names(&self) -> [&str; 2] {
            ["a", "b"]
        }
        fn forward_kinematics(&self, _q: &SVector<f64, 2>) -> Matrix4<f64> {
            Matrix4::identity()
        }
        fn jacobian(&self, _q: &SVector<f64, 2>) -> SMatrix<f64, 6, 2> {
            SMatrix::zeros()
        }
        fn jacobian_dot_qd(&self, _q: &SVector<f64, 2>, _qd: &SVector<f64, 2>) -> Vector6<f64> {
            Vector6::zeros()
        }
        fn mass_matrix(&self, _q: &SVector<f64, 2>) -> SMatrix<f64, 2, 2> {
            SMatrix::from([[1.0, 0.0], [0.0, 0.0]])
        }
        fn coriolis(&self, _q: &SVector<f64, 2>, _qd: &SVector<f64, 2>) -> SVector<f64, 2> {
            SVector::zeros()
        }
        fn gravity(&self, _q: &SVector<f64, 2>) -> SVector<f64, 2> {
            SVector::zeros()
        }
        fn inverse_dynamics(
            &self,
            q: &SVector<f64, 2>,
            _qd: &SVector<f64, 2>,
            qdd: &SVector<f64, 2>,
        ) -> SVector<f64, 2> {
            self.mass_matrix(q) * qdd
        }
    }

    #[test]
    fn a_singular_mass_matrix_gives_nan_everywhere_not_a_partial_inverse() {
        let z = SVector::zeros();
        assert!(Massless.mass_matrix_inverse(&z).iter().all(|x| x.is_nan()));
        let qdd = Massless.forward_dynamics(&z, &z, &SVector::from([1.0, 1.0]));
        assert!(qdd.iter().all(|x| x.is_nan()));
        let (dq, dqd, dtau) = Massless.forward_dynamics_derivatives(&z, &z, &z);
        assert!(dq
            .iter()
            .chain(dqd.iter())
            .chain(dtau.iter())
            .all(|x| x.is_nan()));
    }
}
