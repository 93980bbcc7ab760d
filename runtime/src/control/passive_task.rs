//! A task with passive joints solved at the level of accelerations
//! (docs/control.md §5.5): among the torques that put nothing on the
//! passive joints and give the task its acceleration, the one whose joint
//! accelerations come nearest what the posture asks.
//!
//! ```text
//!   A     = inv(Mp) P                 qdd = A Gamma + c,   c = inv(Mp) (Dp qd - P h)
//!   Gamma = B t                       (nothing on the passive joints)
//!   T     = J A B,   s = xdd_des - Jd qd - J c          (the task: T t = s)
//!   t1    = argmin |R A B t|^2 over the t with T t = s       (the task alone)
//!         = t0 - Z pinv(C Z) C t0,   t0 = pinv(T) s,  Z = I - pinv(T) T,  C = R A B
//!   F     = ((I - P) - mu P) B        (the constraint force a torque B t adds)
//!   Zp    = Z (I - pinv(F Z) F Z)     (moves neither the task nor the contact)
//!   t     = t1 + Zp pinv(C Zp) (R A Gamma_0 - C t1)           (the posture)
//! ```
//!
//! `R` sets the metric of the acceleration error `A (Gamma - Gamma_0)`:
//! `L^T` with `M = L L^T` (kinetic energy, [`Compensation::InertiaWeighted`])
//! or `I` ([`Compensation::Acceleration`]). Like §5.4's posture, the second
//! stage changes neither the task acceleration nor the constraint force.
//! With every joint actuated and `R = L^T` the result is the
//! operational-space law of §5.1 and §5.4, `J^T F + N Gamma_0` on a free
//! arm. With passive joints it is a choice among the torques that zero
//! them, made by the accelerations they cause, where the thesis's (4.35)
//! picks the smallest null-space torque, which is cheapest on the light
//! links and so spins the wrist.
//!
//! Where `T` has no full row rank the actuated joints cannot give the task
//! its acceleration at all, and `compute` says so; [`coupling`] measures how
//! near that the arm is.

use super::Compensation;
use crate::dynamics::Projected;
use crate::linalg::{Svd, Tolerance};
use crate::Error;
use nalgebra::{Cholesky, SMatrix, SVector};

/// The torque of the acceleration-level solve above, passive entries zero.
///
/// # Errors
/// [`Error::Unsolvable`] when the actuated joints cannot give the task its
/// acceleration (the residual is the part of `s` they cannot reach, m/s^2
/// or rad/s^2), or the mass matrix is not positive definite.
#[allow(non_snake_case)]
pub(super) fn solve<const N: usize, const M: usize>(
    d: &Projected<'_, N>,
    compensation: Compensation,
    beta: &SVector<f64, N>,
    J: &SMatrix<f64, M, N>,
    s: &SVector<f64, M>,
    Gamma_0: &SVector<f64, N>,
) -> Result<SVector<f64, N>, Error> {
    let B = SMatrix::<f64, N, N>::from_diagonal(beta);
    let A = d.Mp_inv * d.P;
    let T = J * A * B;
    let T_svd = Svd::new(&T, &d.tolerance);
    let t0 = T_svd.pseudo_inverse() * s;
    let R = metric(d, compensation)?;
    let C = R * A * B;
    // Without the posture: the least acceleration the task leaves.
    let Z = SMatrix::<f64, N, N>::identity() - T_svd.row_space_projector();
    // Products with the projectors carry rounding noise where they vanish
    // in exact arithmetic; ranks are decided against the factor's own size,
    // so the least squares below never invert that noise into huge torques.
    let preference = relative_to(&C, &d.tolerance);
    let t1 = t0 - Z * (Svd::new(&(C * Z), &preference).pseudo_inverse() * (C * t0));
    // The posture, where it moves neither the task nor the contact force
    // (the constraint force a torque B t adds is ((I - P) - mu P) B t).
    let F = (d.I_minus_P - d.mu * d.P) * B;
    let FZ = F * Z;
    let Zp = Z - Z * Svd::new(&FZ, &relative_to(&F, &d.tolerance)).row_space_projector();
    let w = Svd::new(&(C * Zp), &preference).pseudo_inverse() * (R * (A * Gamma_0) - C * t1);
    let t = (t1 + Zp * w).component_mul(beta);
    // The task acceleration the torque gives, checked as computed: near a
    // rank loss of T, t0's rounding alone can miss it.
    let residual = (T * t - s).norm();
    if residual.is_nan() || residual > 1e-9 * (s.norm() + 1.0) {
        return Err(Error::Unsolvable {
            what: "task acceleration through the actuated joints' coupling to the passive ones",
            residual,
        });
    }
    Ok(t)
}

/// The smallest singular value of the task Jacobian the actuated joints
/// see, the passive ones moving as their zero torque makes them:
///
/// ```text
///   J* = J A B pinv(B A B),   A = inv(Mp) P      (free arm: J_a - J_p inv(M_pp) M_pa)
/// ```
///
/// the task acceleration (m/s^2, rad/s^2) a unit acceleration of the
/// actuated joints makes at least, in its worst direction; `J* = J` when
/// every joint is actuated. Zero where the coupling leaves a task
/// direction out of reach.
#[allow(non_snake_case)]
pub(super) fn coupling<const N: usize, const M: usize>(
    d: &Projected<'_, N>,
    beta: &SVector<f64, N>,
    J: &SMatrix<f64, M, N>,
) -> f64 {
    let B = SMatrix::<f64, N, N>::from_diagonal(beta);
    let A = d.Mp_inv * d.P;
    let A_aa = Svd::new(&(B * A * B), &d.tolerance).pseudo_inverse();
    let J_star = J * A * B * A_aa;
    let sigma = Svd::new(&J_star.transpose(), &d.tolerance);
    sigma
        .singular_values()
        .iter()
        .copied()
        .fold(f64::INFINITY, f64::min)
}

/// `tolerance` with its absolute floor raised to `rtol` times the largest
/// entry of `factor`: the rank of a product `factor * projector` decided
/// against `factor`.
fn relative_to<const R: usize, const C: usize>(
    factor: &SMatrix<f64, R, C>,
    tolerance: &Tolerance,
) -> Tolerance {
    Tolerance {
        atol: tolerance.atol.max(tolerance.rtol * factor.amax()),
        ..*tolerance
    }
}

/// R: `L^T` with `M = L L^T` (kinetic energy) or `I`.
#[allow(non_snake_case)]
fn metric<const N: usize>(
    d: &Projected<'_, N>,
    compensation: Compensation,
) -> Result<SMatrix<f64, N, N>, Error> {
    match compensation {
        Compensation::Acceleration | Compensation::MinimumNorm => Ok(SMatrix::identity()),
        Compensation::InertiaWeighted => {
            Cholesky::new(*d.M)
                .map(|c| c.l().transpose())
                .ok_or(Error::Unsolvable {
                    what: "mass matrix Cholesky factor (M not positive definite)",
                    residual: d.M.diagonal().min(),
                })
        }
    }
}
