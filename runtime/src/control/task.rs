//! Operational-space control of the tool (control.md §5, thesis 4.22-4.39): any
//! subset of its six motion axes, with an optional joint posture in the
//! null space of the task.
//!
//! ```text
//!   S (m x 6): one row per task axis, [d 0] linear or [0 d] angular (base frame)
//!   e   = S [p_d - p; log(R_d R^T)]        J = S J_tool,  Jd qd = S (J-dot qd)_tool
//!   xdd_des  = xdd_d + Kd (xd_d - J qd) + Kp e                                 (4.31)
//!   Lambda_c = inv(J inv(Mp) P J^T)                                            (4.29)
//!   F        = Lambda_c (xdd_des - Jd qd + J inv(Mp) (P h - Dp qd))
//!   motion:  Gamma = J^T F                                 => xdd = xdd_des    (4.30)
//!   passive: JT# = Lambda_c J inv(Mp) P,  N = I - J^T JT#
//!            Gamma = (I - N pinv((I - B) N)(I - B)) J^T F                      (4.35)
//!   hybrid:  Gamma_par = P J^T F,  zeta = F_d + K_f (F_d - pinv(Jc^T) Gamma_c_hat)
//!            Gamma = (I + H)(Gamma_par + Gamma_perp(Jc^T zeta))                (4.36-4.39)
//!   posture: N_P = P N,  Q = (I + mu) N_P,  X = (I - B) Q
//!            Gamma_0 = M (Kq (q_post - q) - Dq qd) + h + Gamma_user
//!            Gamma += Q (I - pinv(X) X) Gamma_0
//! ```
//!
//! The task must be free of the constraint: m <= n - r, e.g. (x, y) on a
//! z-plane. Otherwise Lambda_c does not exist and `compute` says so.
//!
//! The posture term moves neither the task nor the contact: N_P = P N
//! commutes with P (P N_P = N_P P = N_P, since JT# P = JT#) and
//! J inv(Mp) N_P = 0, so it accelerates only along the constraint and
//! never along the task; the (I + mu) part adds the constraint-space torque
//! that cancels the contact force N_P Gamma_0 would cause (mu N_P, the same
//! compensation as control.md §4.2's Gamma_perp). With passive joints it is cut to
//! the part of range(Q) that needs no passive torque (I - pinv(X) X).

use super::force::constraint_torque;
use super::{passive_task, Actuation, Compensation, Controller};
use crate::dynamics::Projected;
use crate::error::ensure_finite;
use crate::kinematics::{orientation_error, ToolKinematics};
use crate::linalg::Svd;
use crate::{ConstrainedDynamics, Error};
use nalgebra::{Matrix3, SMatrix, SVector, Vector3};

/// One task coordinate: a direction (base frame) of the tool origin's
/// linear motion, or of the tool's angular motion.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TaskAxis {
    /// x_i = d . p, the tool origin along d (m).
    Linear(Vector3<f64>),
    /// Rotation about d (rad): the error is d . log(R_d R^T), the velocity d . omega.
    Angular(Vector3<f64>),
}

/// The task coordinates: `M` axes of the tool's motion in the base frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TaskSpace<const M: usize> {
    /// S (m x 6), one unit row per axis: [d 0] linear, [0 d] angular.
    selection: SMatrix<f64, M, 6>,
    /// Which rows are angular.
    angular: [bool; M],
}

#[allow(non_snake_case)]
impl<const M: usize> TaskSpace<M> {
    /// The tool origin along the given directions (normalised): a position task.
    ///
    /// # Errors
    /// [`Error::Invalid`] for a zero or non-finite direction.
    pub fn new(directions: [Vector3<f64>; M]) -> Result<Self, Error> {
        Self::rows(directions.map(TaskAxis::Linear))
    }

    /// Any mix of linear and angular axes (directions normalised).
    ///
    /// ```
    /// use nalgebra::Vector3;
    /// use projdyn::control::{TaskAxis, TaskSpace};
    /// // On a z-plane: move in x and y, keep the tool's axis along the normal.
    /// let task = TaskSpace::rows([
    ///     TaskAxis::Linear(Vector3::x()),
    ///     TaskAxis::Linear(Vector3::y()),
    ///     TaskAxis::Angular(Vector3::x()),
    ///     TaskAxis::Angular(Vector3::y()),
    /// ])?;
    /// assert!(task.has_orientation());
    /// # Ok::<(), projdyn::Error>(())
    /// ```
    ///
    /// # Errors
    /// [`Error::Invalid`] for a zero or non-finite direction.
    pub fn rows(axes: [TaskAxis; M]) -> Result<Self, Error> {
        let mut selection = SMatrix::<f64, M, 6>::zeros();
        let mut angular = [false; M];
        for (i, axis) in axes.iter().enumerate() {
            let (d, offset) = match axis {
                TaskAxis::Linear(d) => (d, 0),
                TaskAxis::Angular(d) => (d, 3),
            };
            // Scaled by its largest entry first, so huge entries have a length.
            let scale = d.amax();
            if !scale.is_finite() || scale == 0.0 {
                return Err(Error::Invalid {
                    what: "task direction must be finite and non-zero",
                });
            }
            let unit = d / scale;
            let unit = unit / unit.norm();
            for (j, value) in unit.iter().enumerate() {
                selection[(i, offset + j)] = *value;
            }
            angular[i] = offset == 3;
        }
        Ok(TaskSpace { selection, angular })
    }

    /// The base-frame axes `axes`: 0, 1, 2 the tool origin along x, y, z;
    /// 3, 4, 5 rotation about x, y, z. `[0, 1]` is (x, y); `[0, 1, 2, 3, 4, 5]` the whole pose.
    ///
    /// # Errors
    /// [`Error::Invalid`] for an axis above 5.
    pub fn axes(axes: [usize; M]) -> Result<Self, Error> {
        let mut rows = [TaskAxis::Linear(Vector3::x()); M];
        for (row, &axis) in rows.iter_mut().zip(&axes) {
            let mut d = Vector3::zeros();
            *row = match axis {
                0..=2 => {
                    d[axis] = 1.0;
                    TaskAxis::Linear(d)
                }
                3..=5 => {
                    d[axis - 3] = 1.0;
                    TaskAxis::Angular(d)
                }
                _ => return Err(Error::Invalid {
                    what: "task axis must be 0, 1, 2 (x, y, z) or 3, 4, 5 (rotation about x, y, z)",
                }),
            };
        }
        Self::rows(rows)
    }

    /// Whether any axis is angular (the reference's orientation is read).
    pub fn has_orientation(&self) -> bool {
        self.angular.iter().any(|a| *a)
    }

    /// Whether row `i` is an angular axis.
    pub fn is_angular(&self, i: usize) -> bool {
        self.angular.get(i).copied().unwrap_or(false)
    }

    /// S (m x 6).
    pub fn selection(&self) -> &SMatrix<f64, M, 6> {
        &self.selection
    }

    /// The linear coordinates d . p of the tool origin; angular rows, which
    /// have no coordinate, read 0 (their error comes from [`Self::error`]).
    pub fn position<const N: usize, const K: usize>(
        &self,
        d: &ConstrainedDynamics<N, K>,
    ) -> SVector<f64, M> {
        self.position_at(&d.tool)
    }

    /// [`Self::position`] of the tool kinematics `tool`.
    fn position_at<const N: usize>(&self, tool: &ToolKinematics<N>) -> SVector<f64, M> {
        let p = tool.position();
        SVector::from_fn(|i, _| {
            if self.angular[i] {
                0.0
            } else {
                self.selection.fixed_view::<1, 3>(i, 0).dot(&p.transpose())
            }
        })
    }

    /// e = S [p_d - p; log(R_d R^T)]: linear rows x_d - d . p, angular rows
    /// d . log(R_d R^T) with R_d the reference's orientation.
    pub fn error<const N: usize, const K: usize>(
        &self,
        d: &ConstrainedDynamics<N, K>,
        reference: &TaskReference<M>,
    ) -> SVector<f64, M> {
        self.error_at(&d.tool, reference)
    }

    /// [`Self::error`] of the tool kinematics `tool`.
    fn error_at<const N: usize>(
        &self,
        tool: &ToolKinematics<N>,
        reference: &TaskReference<M>,
    ) -> SVector<f64, M> {
        let linear = reference.x - self.position_at(tool);
        if !self.has_orientation() {
            return linear;
        }
        let rotation = orientation_error(&reference.orientation, &tool.rotation());
        SVector::from_fn(|i, _| {
            if self.angular[i] {
                self.selection
                    .fixed_view::<1, 3>(i, 3)
                    .dot(&rotation.transpose())
            } else {
                linear[i]
            }
        })
    }

    /// J = S J_tool (m x n).
    pub fn J<const N: usize, const K: usize>(
        &self,
        d: &ConstrainedDynamics<N, K>,
    ) -> SMatrix<f64, M, N> {
        self.J_at(&d.tool)
    }

    /// [`Self::J`] of the tool kinematics `tool`.
    fn J_at<const N: usize>(&self, tool: &ToolKinematics<N>) -> SMatrix<f64, M, N> {
        self.selection * tool.jacobian
    }

    /// Jd qd = S (J-dot qd)_tool (m).
    pub fn Jd_qd<const N: usize, const K: usize>(
        &self,
        d: &ConstrainedDynamics<N, K>,
    ) -> SVector<f64, M> {
        self.Jd_qd_at(&d.tool)
    }

    /// [`Self::Jd_qd`] of the tool kinematics `tool`.
    fn Jd_qd_at<const N: usize>(&self, tool: &ToolKinematics<N>) -> SVector<f64, M> {
        self.selection * tool.jacobian_dot_qd
    }
}

/// Diagonal task-space PD gains Kp (1/s^2) and Kd (1/s).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TaskGains<const M: usize> {
    /// Kp, per task coordinate.
    pub kp: SVector<f64, M>,
    /// Kd, per task coordinate.
    pub kd: SVector<f64, M>,
}

impl<const M: usize> TaskGains<M> {
    /// The same Kp and Kd on every coordinate.
    pub fn uniform(kp: f64, kd: f64) -> Self {
        TaskGains {
            kp: SVector::repeat(kp),
            kd: SVector::repeat(kd),
        }
    }
}

/// A task-space reference, one entry per task axis: position, velocity and
/// acceleration (m, m/s, m/s^2 on linear axes; rad/s, rad/s^2 on angular
/// ones), and the tool orientation R_d that angular axes hold.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TaskReference<const M: usize> {
    /// x_d on linear axes (m). Angular axes have no coordinate: their
    /// entries are not read (their error is d . log(R_d R^T)); keep them 0.
    pub x: SVector<f64, M>,
    /// xd_d: d . v_d on linear axes, d . omega_d on angular ones.
    pub xd: SVector<f64, M>,
    /// xdd_d, likewise.
    pub xdd: SVector<f64, M>,
    /// R_d, the desired tool orientation (base frame), read by angular axes.
    pub orientation: Matrix3<f64>,
}

impl<const M: usize> TaskReference<M> {
    /// A set-point: hold `x` at rest (orientation R_d = I).
    pub fn hold(x: SVector<f64, M>) -> Self {
        TaskReference {
            x,
            xd: SVector::zeros(),
            xdd: SVector::zeros(),
            orientation: Matrix3::identity(),
        }
    }

    /// The same reference with the desired orientation `R_d`.
    #[must_use]
    pub fn with_orientation(self, orientation: Matrix3<f64>) -> Self {
        TaskReference {
            orientation,
            ..self
        }
    }

    fn ensure_finite(&self) -> Result<(), Error> {
        ensure_finite(
            "task reference",
            self.x
                .iter()
                .chain(&self.xd)
                .chain(&self.xdd)
                .chain(&self.orientation),
        )
    }
}

/// A joint posture for the null space of a task (control.md §5.4): Gamma_0 =
/// M (Kq (q_post - q) - Dq qd) + h + Gamma_user, applied through Q so it
/// never changes the task acceleration or the contact force.
///
/// The h in Gamma_0 is what the task force leaves of b + g in the null
/// space: without it the spare joints would sag under gravity and drift
/// with the Coriolis torques; with it a free arm's acceleration is the
/// textbook J# (xdd_des - Jd qd) + (I - J# J) u, J# the dynamically
/// consistent inverse, u the posture's PD.
///
/// ```
/// use nalgebra::SVector;
/// use projdyn::control::Posture;
/// let home = SVector::<f64, 7>::from([0.0, -0.3, 0.0, -2.0, 0.0, 1.8, 0.8]);
/// let posture = Posture::hold(home, 25.0, 10.0);
/// assert_eq!(posture.torque, SVector::<f64, 7>::zeros());
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Posture<const N: usize> {
    /// q_post, the preferred joint positions (rad or m).
    pub q: SVector<f64, N>,
    /// Kq (1/s^2), per joint.
    pub kp: SVector<f64, N>,
    /// Dq (1/s), per joint: damps the motion the task leaves free.
    pub kd: SVector<f64, N>,
    /// Gamma_user (N m), a torque of the user's own added to Gamma_0.
    pub torque: SVector<f64, N>,
}

impl<const N: usize> Posture<N> {
    /// Toward `q` with the same Kq and Dq on every joint.
    pub fn hold(q: SVector<f64, N>, kp: f64, kd: f64) -> Self {
        Posture {
            q,
            kp: SVector::repeat(kp),
            kd: SVector::repeat(kd),
            torque: SVector::zeros(),
        }
    }

    /// No posture PD, a torque of the user's own: Gamma_0 = h + Gamma_user.
    pub fn torque(torque: SVector<f64, N>) -> Self {
        Posture {
            q: SVector::zeros(),
            kp: SVector::zeros(),
            kd: SVector::zeros(),
            torque,
        }
    }

    /// Gamma_0 = M (Kq (q_post - q) - Dq qd) + h + Gamma_user.
    #[allow(non_snake_case)]
    pub fn Gamma_0<const K: usize>(&self, d: &ConstrainedDynamics<N, K>) -> SVector<f64, N> {
        self.Gamma_0_at(&d.projected())
    }

    /// [`Self::Gamma_0`] of the projected dynamics `d`.
    #[allow(non_snake_case)]
    fn Gamma_0_at(&self, d: &Projected<'_, N>) -> SVector<f64, N> {
        let u = self.kp.component_mul(&(self.q - d.q())) - self.kd.component_mul(d.qd());
        d.M * u + d.h + self.torque
    }

    fn ensure_finite(&self) -> Result<(), Error> {
        ensure_finite(
            "posture reference",
            self.q
                .iter()
                .chain(&self.kp)
                .chain(&self.kd)
                .chain(&self.torque),
        )
    }
}

/// Operational-space motion control, fully actuated (4.30) or with passive
/// joints compensated through the null-space torque (4.35).
///
/// ```
/// use nalgebra::{Vector2, Vector3};
/// use projdyn::control::*;
/// use projdyn::{constraint::ToolPlane, ConstrainedDynamics, Options};
/// use projdyn_robots::phantom_omni::PhantomOmni;
///
/// let q = Vector3::new(0.0, std::f64::consts::FRAC_PI_3, -2.0 * std::f64::consts::FRAC_PI_3);
/// let d = ConstrainedDynamics::<3, 1>::evaluate(&PhantomOmni, &ToolPlane::z(0.0), &q, &Vector3::zeros(), &Options::default())?;
/// let law = TaskMotion { task: TaskSpace::axes([0, 1])?, gains: TaskGains::uniform(0.1, 0.5), actuation: Actuation::with_passive(&[2])?, posture: None };
/// let tau = law.compute(&d, &TaskReference::hold(Vector2::new(0.152, 0.1)))?;
/// assert_eq!(tau[2], 0.0);
/// # Ok::<(), projdyn::Error>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TaskMotion<const N: usize, const M: usize> {
    /// The task coordinates.
    pub task: TaskSpace<M>,
    /// Kp and Kd.
    pub gains: TaskGains<M>,
    /// Which joints are passive.
    pub actuation: Actuation<N>,
    /// The joint posture the task leaves free, if any.
    pub posture: Option<Posture<N>>,
}

/// The operational-space quantities of one sample.
#[allow(non_snake_case)]
struct TaskForce<const N: usize, const M: usize> {
    J: SMatrix<f64, M, N>,
    Lambda_c: SMatrix<f64, M, M>,
    F: SVector<f64, M>,
}

#[allow(non_snake_case)]
impl<const N: usize, const M: usize> TaskMotion<N, M> {
    /// xdd_des = xdd_d + Kd (xd_d - xd) + Kp (x_d - x) (4.31).
    pub fn acceleration_command<const K: usize>(
        &self,
        d: &ConstrainedDynamics<N, K>,
        reference: &TaskReference<M>,
    ) -> SVector<f64, M> {
        self.acceleration_command_at(&d.projected(), reference)
    }

    // What follows reads the dynamics as `Projected`, without the
    // constraint's row count: one copy per joint count and task axes.

    /// [`Self::acceleration_command`] of the projected dynamics `d`.
    fn acceleration_command_at(
        &self,
        d: &Projected<'_, N>,
        reference: &TaskReference<M>,
    ) -> SVector<f64, M> {
        let xd = self.task.J_at(d.tool) * d.qd();
        reference.xdd
            + self.gains.kd.component_mul(&(reference.xd - xd))
            + self
                .gains
                .kp
                .component_mul(&self.task.error_at(d.tool, reference))
    }

    /// F and Lambda_c of (4.29) for the task acceleration `xdd_des`.
    fn task_force(
        &self,
        d: &Projected<'_, N>,
        xdd_des: &SVector<f64, M>,
    ) -> Result<TaskForce<N, M>, Error> {
        let J = self.task.J_at(d.tool);
        let Mp_inv_P = d.Mp_inv * d.P;
        let svd = Svd::new(&(J * Mp_inv_P * J.transpose()), &d.tolerance);
        if svd.rank() < M {
            return Err(Error::Unsolvable {
                what: "task inertia (task not free of the constraint, m > n - r, or singular)",
                residual: svd.smallest_kept(),
            });
        }
        let Lambda_c = svd.pseudo_inverse();
        let F = Lambda_c
            * (xdd_des - self.task.Jd_qd_at(d.tool) + J * d.Mp_inv * (d.P * d.h - d.Dp_qd));
        Ok(TaskForce { J, Lambda_c, F })
    }

    /// The dynamically consistent null-space projector `N = I - J^T JT#`,
    /// `JT# = Lambda_c J inv(Mp) P` (control.md §5.2): torques `N Gamma_0` never
    /// change the task acceleration.
    ///
    /// # Errors
    /// [`Error::Unsolvable`] if the task inertia does not exist (see [`Controller::compute`]).
    pub fn null_space_projector<const K: usize>(
        &self,
        d: &ConstrainedDynamics<N, K>,
    ) -> Result<SMatrix<f64, N, N>, Error> {
        let d = d.projected();
        let force = self.task_force(&d, &SVector::zeros())?;
        Ok(Self::null_space(&d, &force.J, &force.Lambda_c))
    }

    fn null_space(
        d: &Projected<'_, N>,
        J: &SMatrix<f64, M, N>,
        Lambda_c: &SMatrix<f64, M, M>,
    ) -> SMatrix<f64, N, N> {
        let JT_sharp = Lambda_c * J * d.Mp_inv * d.P;
        SMatrix::<f64, N, N>::identity() - J.transpose() * JT_sharp
    }

    /// Q = (I + mu) P N, the map from a posture torque Gamma_0 to the torque
    /// that moves neither the task nor the contact force (module docs).
    fn posture_map(
        d: &Projected<'_, N>,
        J: &SMatrix<f64, M, N>,
        Lambda_c: &SMatrix<f64, M, M>,
    ) -> SMatrix<f64, N, N> {
        let N_P = d.P * Self::null_space(d, J, Lambda_c);
        N_P + d.mu * N_P
    }

    /// The posture's torque Q (I - pinv(X) X) Gamma_0, X = (I - B) Q: zero
    /// on passive joints, zero without a posture.
    fn posture_torque(
        &self,
        d: &Projected<'_, N>,
        force: &TaskForce<N, M>,
    ) -> Result<SVector<f64, N>, Error> {
        let Some(posture) = &self.posture else {
            return Ok(SVector::zeros());
        };
        posture.ensure_finite()?;
        let mut z = posture.Gamma_0_at(d);
        if !self.actuation.is_full() {
            let X = self.actuation.I_minus_B() * Self::posture_map(d, &force.J, &force.Lambda_c);
            let X_pinv = Svd::new(&X, &d.tolerance).pseudo_inverse();
            z -= X_pinv * (X * z);
        }
        // y = N_P z = P N z, applied as a vector twice over: N_P is
        // idempotent, so the second pass changes y only by the rounding of
        // the first, which an ill-conditioned Lambda_c would let reach the task.
        let mut y = d.P * z;
        for _ in 0..2 {
            y -= d.P * (force.J.transpose() * (force.Lambda_c * (force.J * (d.Mp_inv * y))));
        }
        // (I + mu) y; exactly zero on the passive joints (it is, to rounding).
        Ok(self.actuation.apply(&(y + d.mu * y)))
    }

    /// The acceleration-level solve of docs/control.md §5.5, whatever the
    /// actuation: the torque, zero on the passive joints, that gives the task
    /// `xdd_des` with the joint accelerations nearest the posture's in the
    /// metric of [`Actuation::compensation`] ([`Compensation::MinimumNorm`]
    /// is read as [`Compensation::Acceleration`] here). [`Controller::compute`]
    /// takes it with passive joints unless the compensation is
    /// `MinimumNorm`; with every joint actuated, `InertiaWeighted` gives the
    /// law of §5.1 and §5.4 on a free arm.
    ///
    /// # Errors
    /// [`Error::Unsolvable`] when the actuated joints cannot give the task
    /// its acceleration; [`Error::NonFinite`] for a non-finite posture or result.
    pub fn compute_by_acceleration<const K: usize>(
        &self,
        d: &ConstrainedDynamics<N, K>,
        xdd_des: &SVector<f64, M>,
    ) -> Result<SVector<f64, N>, Error> {
        self.compute_by_acceleration_at(&d.projected(), xdd_des)
    }

    /// [`Self::compute_by_acceleration`] of the projected dynamics `d`.
    fn compute_by_acceleration_at(
        &self,
        d: &Projected<'_, N>,
        xdd_des: &SVector<f64, M>,
    ) -> Result<SVector<f64, N>, Error> {
        let J = self.task.J_at(d.tool);
        let s = xdd_des - self.task.Jd_qd_at(d.tool) + J * d.Mp_inv * (d.P * d.h - d.Dp_qd);
        let Gamma_0 = match &self.posture {
            Some(posture) => {
                posture.ensure_finite()?;
                posture.Gamma_0_at(d)
            }
            None => SVector::zeros(),
        };
        let beta = self.actuation.beta();
        let Gamma = passive_task::solve(d, self.actuation.compensation, &beta, &J, &s, &Gamma_0)?;
        self.actuation.finish(Gamma, Gamma.norm())
    }

    /// The coupling at this state (docs/control.md §5.5): the smallest
    /// singular value of `J* = J A B pinv(B A B)`, `A = inv(Mp) P`, the task
    /// Jacobian the actuated joints see with the passive ones moving as their
    /// zero torque makes them (`J_a - J_p inv(M_pp) M_pa` on a free arm; `J`
    /// when every joint is actuated). Zero where a task direction is out of
    /// the actuated joints' reach; compare it with the fully actuated arm's.
    pub fn coupling<const K: usize>(&self, d: &ConstrainedDynamics<N, K>) -> f64 {
        passive_task::coupling(&d.projected(), &self.actuation.beta(), &self.task.J(d))
    }

    /// The null-space compensation of the passive joints (4.34-4.35).
    fn compensate_null_space(
        &self,
        d: &Projected<'_, N>,
        force: &TaskForce<N, M>,
    ) -> Result<SVector<f64, N>, Error> {
        let Gamma_task = force.J.transpose() * force.F;
        if self.actuation.is_full() {
            return self.actuation.finish(Gamma_task, Gamma_task.norm());
        }
        let Nn = Self::null_space(d, &force.J, &force.Lambda_c);
        let I_minus_B = self.actuation.I_minus_B();
        let X_pinv = Svd::new(&(I_minus_B * Nn), &d.tolerance).pseudo_inverse();
        let Gamma = Gamma_task - Nn * X_pinv * I_minus_B * Gamma_task;
        self.actuation.finish(Gamma, Gamma_task.norm())
    }

    /// [`Controller::compute`], whatever the constraint's row count.
    #[allow(non_snake_case)]
    fn compute_at(
        &self,
        dynamics: &Projected<'_, N>,
        reference: &TaskReference<M>,
    ) -> Result<SVector<f64, N>, Error> {
        reference.ensure_finite()?;
        let xdd_des = self.acceleration_command_at(dynamics, reference);
        if !self.actuation.is_full() && self.actuation.compensation != Compensation::MinimumNorm {
            return self.compute_by_acceleration_at(dynamics, &xdd_des);
        }
        let force = self.task_force(dynamics, &xdd_des)?;
        let Gamma = self.compensate_null_space(dynamics, &force)?;
        let Gamma_post = self.posture_torque(dynamics, &force)?;
        let total = Gamma + Gamma_post;
        ensure_finite("torque", total.iter())?;
        Ok(total)
    }
}

impl<const N: usize, const M: usize, const K: usize> Controller<N, K> for TaskMotion<N, M> {
    type Reference = TaskReference<M>;

    fn compute(
        &self,
        dynamics: &ConstrainedDynamics<N, K>,
        reference: &TaskReference<M>,
    ) -> Result<SVector<f64, N>, Error> {
        self.compute_at(&dynamics.projected(), reference)
    }
}

/// What [`TaskHybrid`] tracks.
#[allow(non_snake_case)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TaskHybridReference<const M: usize, const N: usize, const K: usize> {
    /// The motion reference in the task coordinates.
    pub motion: TaskReference<M>,
    /// F_d, the desired contact force in constraint coordinates (k, the multiplier lambda_d).
    pub F_d: SVector<f64, K>,
    /// Gamma_c_hat, the measured or estimated constraint force (n).
    pub Gamma_c_hat: SVector<f64, N>,
}

/// Operational-space hybrid motion/force control (4.36-4.39), passive joints by (I + H).
///
/// ```
/// use nalgebra::{Vector1, Vector2, Vector3};
/// use projdyn::control::*;
/// use projdyn::{constraint::ToolPlane, ConstrainedDynamics, Options};
/// use projdyn_robots::phantom_omni::PhantomOmni;
///
/// let q = Vector3::new(0.0, std::f64::consts::FRAC_PI_3, -2.0 * std::f64::consts::FRAC_PI_3);
/// let d = ConstrainedDynamics::<3, 1>::evaluate(&PhantomOmni, &ToolPlane::z(0.0), &q, &Vector3::zeros(), &Options::default())?;
/// let motion = TaskMotion { task: TaskSpace::axes([0, 1])?, gains: TaskGains::uniform(55.0, 10.0), actuation: Actuation::full(), posture: None };
/// let law = TaskHybrid { motion, K_f: 0.8 };
/// let F_d = Vector1::new(-0.1); // push down with 0.1 N
/// let Gamma_c_hat = d.constraint.Jc.transpose() * F_d;
/// let reference = TaskHybridReference { motion: TaskReference::hold(Vector2::new(0.132, 0.0)), F_d, Gamma_c_hat };
/// let tau = law.compute(&d, &reference)?;
/// assert!((d.multiplier(&d.constraint_force(&tau)) - F_d).norm() < 1e-12);
/// # Ok::<(), projdyn::Error>(())
/// ```
#[allow(non_snake_case)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TaskHybrid<const N: usize, const M: usize> {
    /// The motion part: task, gains, passive joints.
    pub motion: TaskMotion<N, M>,
    /// K_f, the force-error gain; |K_f| < 1.
    pub K_f: f64,
}

#[allow(non_snake_case)]
impl<const N: usize, const M: usize, const K: usize> Controller<N, K> for TaskHybrid<N, M> {
    type Reference = TaskHybridReference<M, N, K>;

    fn compute(
        &self,
        d: &ConstrainedDynamics<N, K>,
        reference: &TaskHybridReference<M, N, K>,
    ) -> Result<SVector<f64, N>, Error> {
        let r = reference;
        r.motion.ensure_finite()?;
        ensure_finite("force reference", r.F_d.iter().chain(&r.Gamma_c_hat))?;
        let projected = d.projected();
        let xdd_des = self.motion.acceleration_command_at(&projected, &r.motion);
        let force = self.motion.task_force(&projected, &xdd_des)?;
        let Gamma_par = d.P * force.J.transpose() * force.F;
        let zeta = r.F_d + (r.F_d - d.multiplier(&r.Gamma_c_hat)) * self.K_f;
        let u_F = d.I_minus_P * d.constraint.Jc.transpose() * zeta;
        let Gamma_hyb = Gamma_par + constraint_torque(d, &Gamma_par, &u_F);
        let Gamma = self.motion.actuation.compensate(d, &Gamma_hyb)?
            + self.motion.posture_torque(&projected, &force)?;
        ensure_finite("torque", Gamma.iter())?;
        Ok(Gamma)
    }
}
