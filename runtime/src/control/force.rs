//! Joint-space force control (control.md §4.2, thesis 4.9-4.10).
//!
//! ```text
//!   u_F        = (I - P)(Gamma_d + G_f (Gamma_d - Gamma_c_hat))
//!   Gamma_perp = (I - P) h + mu (Gamma_par - P h + Dp qd) + u_F
//!   Gamma      = Gamma_par + Gamma_perp     => Gamma_c = u_F, qdd unchanged
//! ```
//!
//! Gamma_par is whatever motion torque the force part completes (a motion
//! law's output, or zero for force control alone). With Gamma_c_hat from
//! the previous sample the force error follows e[k] = -G_f e[k-1]: it
//! converges iff |G_f| < 1.

use super::Controller;
use crate::error::ensure_finite;
use crate::{ConstrainedDynamics, Error};
use nalgebra::SVector;

/// The force command u_F = (I - P)(Gamma_d + G_f (Gamma_d - Gamma_c_hat)) (4.10).
///
/// Only the part of Gamma_d in range(I - P) is reachable (a Jc^T lambda_d);
/// the rest is projected away.
#[allow(non_snake_case)]
pub fn force_command<const N: usize, const K: usize>(
    dynamics: &ConstrainedDynamics<N, K>,
    Gamma_d: &SVector<f64, N>,
    Gamma_c_hat: &SVector<f64, N>,
    G_f: f64,
) -> SVector<f64, N> {
    dynamics.I_minus_P * (Gamma_d + (Gamma_d - Gamma_c_hat) * G_f)
}

/// Gamma_perp of (4.9) for the motion torque `Gamma_par` (its P part is
/// used) and a force command `u_F` in range(I - P).
#[allow(non_snake_case)]
pub(crate) fn constraint_torque<const N: usize, const K: usize>(
    dynamics: &ConstrainedDynamics<N, K>,
    Gamma_par: &SVector<f64, N>,
    u_F: &SVector<f64, N>,
) -> SVector<f64, N> {
    let d = dynamics;
    d.I_minus_P * d.h + d.mu * (d.P * Gamma_par - d.P * d.h + d.Dp_qd) + u_F
}

/// What [`JointForce`] tracks.
#[allow(non_snake_case)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointForceReference<const N: usize> {
    /// Gamma_d, the desired generalized constraint force (n), ideally Jc^T lambda_d.
    pub Gamma_d: SVector<f64, N>,
    /// Gamma_c_hat, the measured or estimated constraint force (n), e.g.
    /// [`crate::estimation::ForceEstimate`] from the previous sample.
    pub Gamma_c_hat: SVector<f64, N>,
    /// Gamma_par, the motion torque this force part completes (n).
    pub Gamma_par: SVector<f64, N>,
}

/// Joint-space force control on top of a given motion torque; every joint actuated.
///
/// ```
/// use nalgebra::Vector3;
/// use projdyn::control::{Controller, JointForce, JointForceReference};
/// use projdyn::{constraint::ToolPlane, ConstrainedDynamics, Options};
/// use projdyn_robots::phantom_omni::PhantomOmni;
///
/// let q = Vector3::new(0.0, -std::f64::consts::FRAC_PI_4, std::f64::consts::FRAC_PI_2);
/// let d = ConstrainedDynamics::<3, 1>::evaluate(&PhantomOmni, &ToolPlane::z(0.0), &q, &Vector3::zeros(), &Options::default())?;
/// let push = d.constraint.Jc.transpose() * nalgebra::Vector1::new(-0.5); // lambda_d = -0.5 N
/// let reference = JointForceReference { Gamma_d: push, Gamma_c_hat: push, Gamma_par: Vector3::zeros() };
/// let tau = JointForce { G_f: 0.7 }.compute(&d, &reference)?;
/// assert!((d.constraint_force(&tau) - push).norm() < 1e-12);
/// # Ok::<(), projdyn::Error>(())
/// ```
#[allow(non_snake_case)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointForce {
    /// G_f, the force-error gain; |G_f| < 1 for a stable sampled loop.
    pub G_f: f64,
}

#[allow(non_snake_case)]
impl<const N: usize, const K: usize> Controller<N, K> for JointForce {
    type Reference = JointForceReference<N>;

    fn compute(
        &self,
        dynamics: &ConstrainedDynamics<N, K>,
        reference: &JointForceReference<N>,
    ) -> Result<SVector<f64, N>, Error> {
        let r = reference;
        ensure_finite(
            "force reference",
            r.Gamma_d.iter().chain(&r.Gamma_c_hat).chain(&r.Gamma_par),
        )?;
        let u_F = force_command(dynamics, &r.Gamma_d, &r.Gamma_c_hat, self.G_f);
        let Gamma = dynamics.P * r.Gamma_par + constraint_torque(dynamics, &r.Gamma_par, &u_F);
        ensure_finite("torque", Gamma.iter())?;
        Ok(Gamma)
    }
}
