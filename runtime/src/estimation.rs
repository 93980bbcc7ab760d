//! Sensorless constraint-force estimation from the input torques (control.md §6).
//!
//! ```text
//!   with acceleration (2.14):  Gamma_c_hat = (I - P)(Gamma - h - M qdd_f)
//!   without (2.15):            Gamma_c_hat = (I - P)(Gamma - h) - mu (P (Gamma - h) + Dp qd)
//!   lambda_hat = pinv(Jc^T) Gamma_c_hat,   F_hat = pinv(J_lin^T) Gamma_c_hat
//! ```
//!
//! Feed the torque actually applied (after saturation) and, for the 2.15
//! form, the state it was applied at: an estimate from the same model and
//! sample as the command only returns the command (control.md §6), so a force loop
//! uses the previous sample's estimate.

use crate::ConstrainedDynamics;
use nalgebra::{SVector, Vector3};

/// An estimated contact force in three coordinates.
#[allow(non_snake_case)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ForceEstimate<const N: usize, const K: usize> {
    /// Gamma_c_hat, the generalized constraint force (n, N m or N).
    pub Gamma_c: SVector<f64, N>,
    /// lambda_hat, the min-norm multiplier (k; N for tool constraints).
    pub lambda: SVector<f64, K>,
    /// F_hat, the force at the tool origin, base frame (N), min-norm.
    pub tool_force: Vector3<f64>,
}

#[allow(non_snake_case)]
impl<const N: usize, const K: usize> ForceEstimate<N, K> {
    /// The estimate from the applied torque at the state of `dynamics` (2.15).
    ///
    /// ```
    /// use nalgebra::Vector3;
    /// use projdyn::{constraint::ToolPlane, estimation::ForceEstimate, ConstrainedDynamics, Options};
    /// use projdyn_robots::phantom_omni::PhantomOmni;
    ///
    /// let q = Vector3::new(0.0, -std::f64::consts::FRAC_PI_4, std::f64::consts::FRAC_PI_2);
    /// let d = ConstrainedDynamics::<3, 1>::evaluate(&PhantomOmni, &ToolPlane::z(0.0), &q, &Vector3::zeros(), &Options::default())?;
    /// // Unpowered on the floor: the robot rests on it with its weight (lambda < 0, control.md §3).
    /// let at_rest = ForceEstimate::from_torque(&d, &Vector3::zeros());
    /// assert!(at_rest.lambda[0] < 0.0 && at_rest.tool_force.z < 0.0);
    /// # Ok::<(), projdyn::Error>(())
    /// ```
    pub fn from_torque(dynamics: &ConstrainedDynamics<N, K>, Gamma: &SVector<f64, N>) -> Self {
        Self::from_generalized(dynamics, dynamics.constraint_force(Gamma))
    }

    /// The estimate from the applied torque and a filtered acceleration (2.14).
    pub fn from_acceleration(
        dynamics: &ConstrainedDynamics<N, K>,
        Gamma: &SVector<f64, N>,
        qdd: &SVector<f64, N>,
    ) -> Self {
        Self::from_generalized(
            dynamics,
            dynamics.constraint_force_from_acceleration(Gamma, qdd),
        )
    }

    fn from_generalized(dynamics: &ConstrainedDynamics<N, K>, Gamma_c: SVector<f64, N>) -> Self {
        ForceEstimate {
            Gamma_c,
            lambda: dynamics.multiplier(&Gamma_c),
            tool_force: dynamics.tool_force(&Gamma_c),
        }
    }
}
