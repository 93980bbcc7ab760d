//! Joint-space hybrid motion/force control (control.md §4.3 and 4.5, thesis 4.11-4.12, 4.21).
//!
//! ```text
//!   Gamma_hyb = Gamma_par + Gamma_perp
//!             = h + mu Dp qd + (I + mu) P M u_p + u_F      => qdd = u_p, Gamma_c = u_F
//!   Gamma     = (I + H) Gamma_hyb                          (passive joints)
//! ```
//!
//! With passive joints only the force component in range(I - P) and
//! range(B), Pi u_F with Pi = (I + H)(I - P), is kept (control.md §4.5); on the
//! PHANTOM with one plane and one passive joint Pi = 0: motion only.

use super::force::{constraint_torque, force_command};
use super::{Controller, JointMotion, JointReference};
use crate::error::ensure_finite;
use crate::{ConstrainedDynamics, Error};
use nalgebra::SVector;

/// What [`JointHybrid`] tracks.
#[allow(non_snake_case)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointHybridReference<const N: usize> {
    /// The motion reference (on the constraint manifold).
    pub motion: JointReference<N>,
    /// Gamma_d, the desired generalized constraint force (n).
    pub Gamma_d: SVector<f64, N>,
    /// Gamma_c_hat, the measured or estimated constraint force (n).
    pub Gamma_c_hat: SVector<f64, N>,
}

/// Hybrid motion/force control: the motion law of [`JointMotion`] in null(Jc),
/// force control in range(Jc^T).
///
/// ```
/// use nalgebra::Vector3;
/// use projdyn::control::*;
/// use projdyn::{constraint::ToolPlane, ConstrainedDynamics, Options};
/// use projdyn_robots::phantom_omni::PhantomOmni;
///
/// let q = Vector3::new(0.0, -std::f64::consts::FRAC_PI_4, std::f64::consts::FRAC_PI_2);
/// let d = ConstrainedDynamics::<3, 1>::evaluate(&PhantomOmni, &ToolPlane::z(0.0), &q, &Vector3::zeros(), &Options::default())?;
/// let law = JointHybrid { motion: JointMotion { gains: JointGains::uniform(40.0, 1.0), actuation: Actuation::full() }, G_f: 0.7 };
/// let Gamma_d = Vector3::new(0.0, 0.1, 0.05); // = Jc^T lambda with lambda = -0.536 N
/// let reference = JointHybridReference { motion: JointReference::hold(q), Gamma_d, Gamma_c_hat: Gamma_d };
/// let tau = law.compute(&d, &reference)?;
/// assert!((d.constraint_force(&tau) - Gamma_d).norm() < 1e-12);
/// # Ok::<(), projdyn::Error>(())
/// ```
#[allow(non_snake_case)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointHybrid<const N: usize> {
    /// The motion part: gains and which joints are passive.
    pub motion: JointMotion<N>,
    /// G_f, the force-error gain; |G_f| < 1.
    pub G_f: f64,
}

#[allow(non_snake_case)]
impl<const N: usize, const K: usize> Controller<N, K> for JointHybrid<N> {
    type Reference = JointHybridReference<N>;

    fn compute(
        &self,
        dynamics: &ConstrainedDynamics<N, K>,
        reference: &JointHybridReference<N>,
    ) -> Result<SVector<f64, N>, Error> {
        reference.motion.ensure_finite()?;
        ensure_finite(
            "force reference",
            reference.Gamma_d.iter().chain(&reference.Gamma_c_hat),
        )?;
        let u_p = self
            .motion
            .acceleration_command(dynamics, &reference.motion);
        let Gamma_par = JointMotion::motion_torque(dynamics, &u_p);
        let u_F = force_command(
            dynamics,
            &reference.Gamma_d,
            &reference.Gamma_c_hat,
            self.G_f,
        );
        let Gamma_hyb = Gamma_par + constraint_torque(dynamics, &Gamma_par, &u_F);
        self.motion.actuation.compensate(dynamics, &Gamma_hyb)
    }
}
