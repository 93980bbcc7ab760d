//! Operational-space control of the tool position (spec 5, thesis 4.22-4.39).
//!
//! ```text
//!   x = S p(q), J = S J_lin, Jd qd = S (J-dot qd)_lin      S: the task directions (m x 3)
//!   xdd_des  = xdd_d + Kd (xd_d - xd) + Kp (x_d - x)                           (4.31)
//!   Lambda_c = inv(J inv(Mp) P J^T)                                            (4.29)
//!   F        = Lambda_c (xdd_des - Jd qd + J inv(Mp) (P h - Dp qd))
//!   motion:  Gamma = J^T F                                 => xdd = xdd_des    (4.30)
//!   passive: JT# = Lambda_c J inv(Mp) P,  N = I - J^T JT#
//!            Gamma = (I - N pinv((I - B) N)(I - B)) J^T F                      (4.35)
//!   hybrid:  Gamma_par = P J^T F,  zeta = F_d + K_f (F_d - pinv(Jc^T) Gamma_c_hat)
//!            Gamma = (I + H)(Gamma_par + Gamma_perp(Jc^T zeta))                (4.36-4.39)
//! ```
//!
//! The task must be free of the constraint: m <= n - r, e.g. (x, y) on a
//! z-plane. Otherwise Lambda_c does not exist and `compute` says so.

use super::force::constraint_torque;
use super::{Actuation, Controller};
use crate::error::ensure_finite;
use crate::linalg::Svd;
use crate::{ConstrainedDynamics, Error};
use nalgebra::{SMatrix, SVector, Vector3};

/// The task coordinates: `M` directions in the base frame; x_i = d_i . p
/// for the tool origin p. Orientation tasks are not covered.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TaskSpace<const M: usize> {
    /// S (m x 3), one unit direction per row.
    selection: SMatrix<f64, M, 3>,
}

#[allow(non_snake_case)]
impl<const M: usize> TaskSpace<M> {
    /// The task along the given directions (normalised).
    ///
    /// # Errors
    /// [`Error::Invalid`] for a zero or non-finite direction.
    pub fn new(directions: [Vector3<f64>; M]) -> Result<Self, Error> {
        let mut selection = SMatrix::<f64, M, 3>::zeros();
        for (i, d) in directions.iter().enumerate() {
            // Scaled by its largest entry first, so huge entries have a length.
            let scale = d.amax();
            if !scale.is_finite() || scale == 0.0 {
                return Err(Error::Invalid {
                    what: "task direction must be finite and non-zero",
                });
            }
            let unit = d / scale;
            selection.set_row(i, &(unit / unit.norm()).transpose());
        }
        Ok(TaskSpace { selection })
    }

    /// The base-frame axes `axes` (0 = x, 1 = y, 2 = z), e.g. `[0, 1]` for (x, y).
    ///
    /// # Errors
    /// [`Error::Invalid`] for an axis above 2.
    pub fn axes(axes: [usize; M]) -> Result<Self, Error> {
        let mut directions = [Vector3::zeros(); M];
        for (d, &axis) in directions.iter_mut().zip(&axes) {
            if axis > 2 {
                return Err(Error::Invalid {
                    what: "task axis must be 0 (x), 1 (y) or 2 (z)",
                });
            }
            d[axis] = 1.0;
        }
        Self::new(directions)
    }

    /// x = S p, the task coordinates of a tool position.
    pub fn position<const N: usize, const K: usize>(
        &self,
        d: &ConstrainedDynamics<N, K>,
    ) -> SVector<f64, M> {
        self.selection * d.tool.position()
    }

    /// J = S J_lin (m x n).
    pub fn J<const N: usize, const K: usize>(
        &self,
        d: &ConstrainedDynamics<N, K>,
    ) -> SMatrix<f64, M, N> {
        self.selection * d.tool.linear_jacobian()
    }

    /// Jd qd = S (J-dot qd)_lin (m).
    pub fn Jd_qd<const N: usize, const K: usize>(
        &self,
        d: &ConstrainedDynamics<N, K>,
    ) -> SVector<f64, M> {
        self.selection * d.tool.linear_jacobian_dot_qd()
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

/// A task-space reference: position, velocity, acceleration (m, m/s, m/s^2).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TaskReference<const M: usize> {
    /// x_d.
    pub x: SVector<f64, M>,
    /// xd_d.
    pub xd: SVector<f64, M>,
    /// xdd_d.
    pub xdd: SVector<f64, M>,
}

impl<const M: usize> TaskReference<M> {
    /// A set-point: hold `x` at rest.
    pub fn hold(x: SVector<f64, M>) -> Self {
        TaskReference {
            x,
            xd: SVector::zeros(),
            xdd: SVector::zeros(),
        }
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
/// let law = TaskMotion { task: TaskSpace::axes([0, 1])?, gains: TaskGains::uniform(0.1, 0.5), actuation: Actuation::with_passive(&[2])? };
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
        let x = self.task.position(d);
        let xd = self.task.J(d) * d.qd();
        reference.xdd
            + self.gains.kd.component_mul(&(reference.xd - xd))
            + self.gains.kp.component_mul(&(reference.x - x))
    }

    /// F and Lambda_c of (4.29) for the task acceleration `xdd_des`.
    fn task_force<const K: usize>(
        &self,
        d: &ConstrainedDynamics<N, K>,
        xdd_des: &SVector<f64, M>,
    ) -> Result<TaskForce<N, M>, Error> {
        let J = self.task.J(d);
        let Mp_inv_P = d.Mp_inv * d.P;
        let svd = Svd::new(&(J * Mp_inv_P * J.transpose()), &d.tolerance);
        if svd.rank() < M {
            return Err(Error::Unsolvable {
                what: "task inertia (task not free of the constraint, m > n - r, or singular)",
                residual: svd.smallest_kept(),
            });
        }
        let Lambda_c = svd.pseudo_inverse();
        let F = Lambda_c * (xdd_des - self.task.Jd_qd(d) + J * d.Mp_inv * (d.P * d.h - d.Dp_qd));
        Ok(TaskForce { J, Lambda_c, F })
    }

    /// The dynamically consistent null-space projector `N = I - J^T JT#`,
    /// `JT# = Lambda_c J inv(Mp) P` (spec 5.2): torques `N Gamma_0` never
    /// change the task acceleration.
    ///
    /// # Errors
    /// [`Error::Unsolvable`] if the task inertia does not exist (see [`Controller::compute`]).
    pub fn null_space_projector<const K: usize>(
        &self,
        d: &ConstrainedDynamics<N, K>,
    ) -> Result<SMatrix<f64, N, N>, Error> {
        let force = self.task_force(d, &SVector::zeros())?;
        Ok(Self::null_space(d, &force.J, &force.Lambda_c))
    }

    fn null_space<const K: usize>(
        d: &ConstrainedDynamics<N, K>,
        J: &SMatrix<f64, M, N>,
        Lambda_c: &SMatrix<f64, M, M>,
    ) -> SMatrix<f64, N, N> {
        let JT_sharp = Lambda_c * J * d.Mp_inv * d.P;
        SMatrix::<f64, N, N>::identity() - J.transpose() * JT_sharp
    }

    /// The null-space compensation of the passive joints (4.34-4.35).
    fn compensate_null_space<const K: usize>(
        &self,
        d: &ConstrainedDynamics<N, K>,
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
}

impl<const N: usize, const M: usize, const K: usize> Controller<N, K> for TaskMotion<N, M> {
    type Reference = TaskReference<M>;

    fn compute(
        &self,
        dynamics: &ConstrainedDynamics<N, K>,
        reference: &TaskReference<M>,
    ) -> Result<SVector<f64, N>, Error> {
        ensure_finite(
            "task reference",
            reference
                .x
                .iter()
                .chain(&reference.xd)
                .chain(&reference.xdd),
        )?;
        let xdd_des = self.acceleration_command(dynamics, reference);
        let force = self.task_force(dynamics, &xdd_des)?;
        self.compensate_null_space(dynamics, &force)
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
/// let motion = TaskMotion { task: TaskSpace::axes([0, 1])?, gains: TaskGains::uniform(55.0, 10.0), actuation: Actuation::full() };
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
        ensure_finite(
            "task reference",
            r.motion.x.iter().chain(&r.motion.xd).chain(&r.motion.xdd),
        )?;
        ensure_finite("force reference", r.F_d.iter().chain(&r.Gamma_c_hat))?;
        let xdd_des = self.motion.acceleration_command(d, &r.motion);
        let force = self.motion.task_force(d, &xdd_des)?;
        let Gamma_par = d.P * force.J.transpose() * force.F;
        let zeta = r.F_d + (r.F_d - d.multiplier(&r.Gamma_c_hat)) * self.K_f;
        let u_F = d.I_minus_P * d.constraint.Jc.transpose() * zeta;
        let Gamma_hyb = Gamma_par + constraint_torque(d, &Gamma_par, &u_F);
        self.motion.actuation.compensate(d, &Gamma_hyb)
    }
}
