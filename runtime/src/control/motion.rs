//! Joint-space motion (control.md §4.1, thesis 4.6-4.7) with passive joints (control.md §4.4, thesis 4.19).
//!
//! ```text
//!   u_p       = P (qdd_d + G_D (qd_d - qd) + G_P (q_d - q)) + D qd
//!   Gamma_par = P (h + M u_p)                       => qdd = u_p
//!   Gamma     = (I + H) Gamma_par                   (passive joints)
//! ```
//!
//! u_p is constraint-consistent by construction, (I - P) u_p = D qd, so
//! the robot's acceleration is exactly u_p. Only the tangential part of
//! the error is controlled: q_d should lie on the constraint manifold.

use super::{Actuation, Controller};
use crate::error::ensure_finite;
use crate::{ConstrainedDynamics, Error};
use nalgebra::SVector;

/// Diagonal joint-space PD gains G_P (1/s^2) and G_D (1/s).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointGains<const N: usize> {
    /// G_P, per joint.
    pub kp: SVector<f64, N>,
    /// G_D, per joint.
    pub kd: SVector<f64, N>,
}

impl<const N: usize> JointGains<N> {
    /// The same G_P and G_D on every joint (the thesis's choice).
    pub fn uniform(kp: f64, kd: f64) -> Self {
        JointGains {
            kp: SVector::repeat(kp),
            kd: SVector::repeat(kd),
        }
    }
}

/// A joint-space reference: position, velocity and acceleration.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointReference<const N: usize> {
    /// q_d (rad or m).
    pub q: SVector<f64, N>,
    /// qd_d.
    pub qd: SVector<f64, N>,
    /// qdd_d.
    pub qdd: SVector<f64, N>,
}

impl<const N: usize> JointReference<N> {
    /// A set-point: hold `q` at rest.
    pub fn hold(q: SVector<f64, N>) -> Self {
        JointReference {
            q,
            qd: SVector::zeros(),
            qdd: SVector::zeros(),
        }
    }

    pub(crate) fn ensure_finite(&self) -> Result<(), Error> {
        ensure_finite(
            "joint reference",
            self.q.iter().chain(&self.qd).chain(&self.qdd),
        )
    }
}

/// Joint-space motion control of a constrained, possibly underactuated robot.
///
/// ```
/// use nalgebra::Vector3;
/// use projdyn::control::{Actuation, Controller, JointGains, JointMotion, JointReference};
/// use projdyn::{constraint::ToolPlane, ConstrainedDynamics, Options};
/// use projdyn_robots::phantom_omni::PhantomOmni;
///
/// let q = Vector3::new(0.0, 1.0, -0.5);
/// let floor = ToolPlane::z(-0.2);
/// let d = ConstrainedDynamics::<3, 1>::evaluate(&PhantomOmni, &floor, &q, &Vector3::zeros(), &Options::default())?;
/// let law = JointMotion { gains: JointGains::uniform(15.0, 10.0), actuation: Actuation::with_passive(&[2])? };
/// let tau = law.compute(&d, &JointReference::hold(Vector3::new(0.1, 1.0, -0.5)))?;
/// assert_eq!(tau[2], 0.0);
/// # Ok::<(), projdyn::Error>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointMotion<const N: usize> {
    /// G_P and G_D.
    pub gains: JointGains<N>,
    /// Which joints are passive.
    pub actuation: Actuation<N>,
}

#[allow(non_snake_case)]
impl<const N: usize> JointMotion<N> {
    /// The constraint-consistent acceleration command u_p (4.7).
    pub fn acceleration_command<const K: usize>(
        &self,
        dynamics: &ConstrainedDynamics<N, K>,
        reference: &JointReference<N>,
    ) -> SVector<f64, N> {
        let e = reference.q - dynamics.q();
        let ed = reference.qd - dynamics.qd();
        let tangential =
            reference.qdd + self.gains.kd.component_mul(&ed) + self.gains.kp.component_mul(&e);
        dynamics.P * tangential + dynamics.D_qd
    }

    /// Gamma_par = P (h + M u_p) (4.6), the torque that gives qdd = u_p.
    pub fn motion_torque<const K: usize>(
        dynamics: &ConstrainedDynamics<N, K>,
        u_p: &SVector<f64, N>,
    ) -> SVector<f64, N> {
        dynamics.P * (dynamics.h + dynamics.M * u_p)
    }
}

impl<const N: usize, const K: usize> Controller<N, K> for JointMotion<N> {
    type Reference = JointReference<N>;

    fn compute(
        &self,
        dynamics: &ConstrainedDynamics<N, K>,
        reference: &JointReference<N>,
    ) -> Result<SVector<f64, N>, Error> {
        reference.ensure_finite()?;
        let u_p = self.acceleration_command(dynamics, reference);
        let gamma_par = Self::motion_torque(dynamics, &u_p);
        self.actuation.compensate(dynamics, &gamma_par)
    }
}
