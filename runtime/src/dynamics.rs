//! Constrained direct dynamics and the constraint force (control.md §3, thesis
//! 2.10-2.16), evaluated once per state and shared by every law.
//!
//! ```text
//!   M qdd + h = Gamma - Gamma_c,  Jc qdd + Jcd qd = 0               (2.10)
//!   Mp qdd = P (Gamma - h) + Dp qd                                  (2.12)
//!     (a) Mp = P M + gamma (I - P),  Dp qd = gamma D qd   (default, gamma = 1)
//!     (b) Mp = M + P M - M P,        Dp qd = M D qd       (Aghili 2005)
//!   qdd     = inv(Mp) (P (Gamma - h) + Dp qd)                       (2.13)
//!   Gamma_c = (I - P)(Gamma - h) - (I - P) M qdd                    (2.14)
//!           = (I - P)(Gamma - h) - mu (P (Gamma - h) + Dp qd)       (2.15)
//!   mu      = (I - P) M inv(Mp)
//! ```
//!
//! Only inv(Mp) P and inv(Mp) Dp qd reach any result, so qdd, Gamma_c and
//! every controller torque are the same for both variants and any gamma.

use crate::constraint::{Constraint, ConstraintState};
use crate::error::ensure_finite;
use crate::kinematics::ToolKinematics;
use crate::linalg::Tolerance;
use crate::{Error, Projection, RobotModel};
use nalgebra::Const;
use nalgebra::{SMatrix, SVector};

/// Which constraint inertia matrix Mp (control.md §3) the dynamics use.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ConstraintInertia {
    /// (a) `Mp = P M + gamma (I - P)`, `Dp = gamma D`, any gamma != 0
    /// (Mistry and Righetti 2011 with gamma = 1).
    MistryRighetti {
        /// The scale of the constrained block; either sign, not zero.
        gamma: f64,
    },
    /// (b) `Mp = M + P M - M P`, `Dp = M D` (Aghili 2005).
    Aghili,
}

impl Default for ConstraintInertia {
    fn default() -> Self {
        ConstraintInertia::MistryRighetti { gamma: 1.0 }
    }
}

/// Numerical choices of the projected dynamics.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Options {
    /// Rank tolerance of every pseudo-inverse: Jc, and the solvability
    /// matrices of the underactuated laws.
    pub tolerance: Tolerance,
    /// Which Mp variant (the results do not depend on it).
    pub inertia: ConstraintInertia,
}

/// Everything control.md §2 and 3 define, at one state `(q, qd)` of one robot
/// under one constraint with `K` rows (Pinocchio's "data": computed once,
/// read by the controllers and the estimator).
///
/// ```
/// use nalgebra::Vector3;
/// use projdyn::{constraint::ToolPlane, ConstrainedDynamics, Options};
/// use projdyn_robots::phantom_omni::PhantomOmni;
///
/// let q = Vector3::new(0.0, 1.0, -0.5);
/// let floor = ToolPlane::z(-0.2);
/// let d = ConstrainedDynamics::<3, 1>::evaluate(&PhantomOmni, &floor, &q, &Vector3::zeros(), &Options::default())?;
/// let qdd = d.acceleration(&Vector3::zeros());      // falling, but along the floor
/// assert!((d.constraint.Jc * qdd).norm() < 1e-12);
/// # Ok::<(), projdyn::Error>(())
/// ```
#[allow(non_snake_case)]
#[derive(Clone, Copy, Debug)]
pub struct ConstrainedDynamics<const N: usize, const K: usize> {
    /// Tool pose, Jacobian and J-dot qd at this state.
    pub tool: ToolKinematics<N>,
    /// M(q) (n x n).
    pub M: SMatrix<f64, N, N>,
    /// h = b + g (n).
    pub h: SVector<f64, N>,
    /// phi, Jc, Jcd qd.
    pub constraint: ConstraintState<N, K>,
    /// P, pinv(Jc), rank.
    pub projection: Projection<N, K>,
    /// P, copied from `projection` for the formulas.
    pub P: SMatrix<f64, N, N>,
    /// I - P.
    pub I_minus_P: SMatrix<f64, N, N>,
    /// D qd = -pinv(Jc) Jcd qd (n).
    pub D_qd: SVector<f64, N>,
    /// Mp, the constraint inertia matrix (n x n, not symmetric).
    pub Mp: SMatrix<f64, N, N>,
    /// Dp qd (n).
    pub Dp_qd: SVector<f64, N>,
    /// inv(Mp).
    pub Mp_inv: SMatrix<f64, N, N>,
    /// mu = (I - P) M inv(Mp).
    pub mu: SMatrix<f64, N, N>,
    /// The rank tolerance Jc was decomposed with; the laws use it for
    /// their own pseudo-inverses.
    pub tolerance: Tolerance,
}

#[allow(non_snake_case)]
impl<const N: usize, const K: usize> ConstrainedDynamics<N, K> {
    /// Evaluates the model and the constraint at `(q, qd)`.
    ///
    /// # Errors
    /// [`Error::NonFinite`] for a NaN or infinite state or model output,
    /// [`Error::Invalid`] for gamma = 0, [`Error::Unsolvable`] if Mp is
    /// numerically singular (it is invertible in exact arithmetic).
    pub fn evaluate<M: RobotModel<N>, C: Constraint<N, Rows = Const<K>>>(
        model: &M,
        constraint: &C,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        options: &Options,
    ) -> Result<Self, Error> {
        if !options.tolerance.is_valid() {
            return Err(Error::Invalid {
                what: "the rank tolerance (rtol, atol) must be finite and not negative",
            });
        }
        ensure_finite("q", q.iter())?;
        ensure_finite("qd", qd.iter())?;
        let tool = ToolKinematics::evaluate(model, q, qd);
        let dynamics = model.dynamics(q, qd);
        let M = dynamics.mass_matrix;
        let h = dynamics.nonlinear_effects();
        let constraint = ConstraintState::<N, K>::evaluate(constraint, &tool);
        ensure_finite("the model's M", M.iter())?;
        ensure_finite("the model's h = b + g + friction", h.iter())?;
        ensure_finite(
            "constraint",
            constraint
                .Jc
                .iter()
                .chain(constraint.Jcd_qd.iter())
                .chain(constraint.phi.iter()),
        )?;
        ensure_finite("tool kinematics", tool.pose.iter())?;
        let projection = Projection::new(&constraint.Jc, &options.tolerance);
        Self::assemble(tool, M, h, constraint, projection, options)
    }

    fn assemble(
        tool: ToolKinematics<N>,
        M: SMatrix<f64, N, N>,
        h: SVector<f64, N>,
        constraint: ConstraintState<N, K>,
        projection: Projection<N, K>,
        options: &Options,
    ) -> Result<Self, Error> {
        let P = projection.P;
        let I_minus_P = projection.complement();
        let D_qd = projection.D_qd(&constraint.Jcd_qd);
        let (Mp, Dp_qd) = match options.inertia {
            ConstraintInertia::MistryRighetti { gamma } => {
                if gamma == 0.0 || !gamma.is_finite() {
                    return Err(Error::Invalid {
                        what: "constraint inertia gamma must be finite and non-zero",
                    });
                }
                (P * M + I_minus_P * gamma, D_qd * gamma)
            }
            ConstraintInertia::Aghili => (M + P * M - M * P, M * D_qd),
        };
        let Mp_inv = Mp.try_inverse().ok_or(Error::Unsolvable {
            what: "constraint inertia matrix Mp",
            residual: 0.0,
        })?;
        ensure_finite("constraint inertia inverse", Mp_inv.iter())?;
        Ok(ConstrainedDynamics {
            tool,
            M,
            h,
            constraint,
            projection,
            P,
            I_minus_P,
            D_qd,
            Mp,
            Dp_qd,
            Mp_inv,
            mu: I_minus_P * M * Mp_inv,
            tolerance: options.tolerance,
        })
    }

    /// Joint positions of this state.
    pub fn q(&self) -> &SVector<f64, N> {
        &self.tool.q
    }

    /// Joint velocities of this state.
    pub fn qd(&self) -> &SVector<f64, N> {
        &self.tool.qd
    }

    /// Constrained direct dynamics qdd = inv(Mp) (P (Gamma - h) + Dp qd) (2.13).
    pub fn acceleration(&self, Gamma: &SVector<f64, N>) -> SVector<f64, N> {
        self.Mp_inv * (self.P * (Gamma - self.h) + self.Dp_qd)
    }

    /// Constraint force without acceleration (2.15):
    /// Gamma_c = (I - P)(Gamma - h) - mu (P (Gamma - h) + Dp qd).
    pub fn constraint_force(&self, Gamma: &SVector<f64, N>) -> SVector<f64, N> {
        let free = Gamma - self.h;
        self.I_minus_P * free - self.mu * (self.P * free + self.Dp_qd)
    }

    /// Constraint force from a measured acceleration (2.14):
    /// Gamma_c = (I - P)(Gamma - h - M qdd).
    pub fn constraint_force_from_acceleration(
        &self,
        Gamma: &SVector<f64, N>,
        qdd: &SVector<f64, N>,
    ) -> SVector<f64, N> {
        self.I_minus_P * (Gamma - self.h - self.M * qdd)
    }

    /// The force at the tool origin (base frame, N) that produces the joint
    /// torques `Gamma_c`: the min-norm pinv(J_lin^T) Gamma_c (control.md §6).
    pub fn tool_force(&self, Gamma_c: &SVector<f64, N>) -> nalgebra::Vector3<f64> {
        let J_lin_T = self.tool.linear_jacobian().transpose();
        crate::linalg::Svd::new(&J_lin_T, &self.tolerance).pseudo_inverse() * Gamma_c
    }

    /// The min-norm multiplier lambda = pinv(Jc^T) Gamma_c (k).
    pub fn multiplier(&self, Gamma_c: &SVector<f64, N>) -> SVector<f64, K> {
        self.projection.multiplier(Gamma_c)
    }

    /// The part of these dynamics that has no constraint rows, borrowed.
    pub(crate) fn projected(&self) -> Projected<'_, N> {
        Projected {
            tool: &self.tool,
            M: &self.M,
            h: &self.h,
            P: &self.P,
            I_minus_P: &self.I_minus_P,
            Dp_qd: &self.Dp_qd,
            Mp_inv: &self.Mp_inv,
            mu: &self.mu,
            tolerance: self.tolerance,
        }
    }
}

/// What the task laws read of [`ConstrainedDynamics`]: every matrix n x n,
/// every vector n, the constraint present only through P, I - P, mu and
/// Dp qd. A law written over it is compiled once per joint count rather
/// than once per joint count and constraint row count, which is most of
/// the size of a program that runs every law on robots of 1 to 12 joints.
#[allow(non_snake_case)]
#[derive(Clone, Copy)]
pub(crate) struct Projected<'a, const N: usize> {
    pub(crate) tool: &'a ToolKinematics<N>,
    pub(crate) M: &'a SMatrix<f64, N, N>,
    pub(crate) h: &'a SVector<f64, N>,
    pub(crate) P: &'a SMatrix<f64, N, N>,
    pub(crate) I_minus_P: &'a SMatrix<f64, N, N>,
    pub(crate) Dp_qd: &'a SVector<f64, N>,
    pub(crate) Mp_inv: &'a SMatrix<f64, N, N>,
    pub(crate) mu: &'a SMatrix<f64, N, N>,
    pub(crate) tolerance: Tolerance,
}

impl<const N: usize> Projected<'_, N> {
    /// Joint positions of this state.
    pub(crate) fn q(&self) -> &SVector<f64, N> {
        &self.tool.q
    }

    /// Joint velocities of this state.
    pub(crate) fn qd(&self) -> &SVector<f64, N> {
        &self.tool.qd
    }
}
