//! Force-priority control with passive joints (control.md §4.6; derived, not in
//! the thesis; used for its force-only experiments E4 and E5).
//!
//! ```text
//!   Gamma_c = W Gamma + c0                          (2.15, rearranged)
//!   W       = I - P - mu P
//!   c0      = -(I - P) h + mu (P h - Dp qd)
//!   Gamma   = B [pinv(W B)(u_F - c0) + (I - pinv(W B) W B) Gamma_free]
//! ```
//!
//! The passive joints get exactly zero (the leading B), the constraint
//! force is u_F when W B reaches it, and Gamma_free (any torque, e.g. a
//! joint-1 motion law) acts only in the directions that leave the force alone.
//!
//! Near a state where the actuated joints lose their hold on the force
//! (W B's r-th singular value goes to zero while W's does not: for the
//! PHANTOM on a table with joint 3 passive, where Jc inv(M) e2 = 0), pinv(W B)
//! grows without bound and so would the torque. The law refuses instead:
//! below `min_authority` = sigma_r(W B) / sigma_r(W) it returns
//! `Error::Unsolvable` with that ratio as the residual.

use super::force::force_command;
use super::{Actuation, Controller};
use crate::error::ensure_finite;
use crate::linalg::Svd;
use crate::{ConstrainedDynamics, Error};
use nalgebra::{SMatrix, SVector};

/// What [`ForcePriority`] tracks.
#[allow(non_snake_case)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ForcePriorityReference<const N: usize> {
    /// Gamma_d, the desired generalized constraint force (n).
    pub Gamma_d: SVector<f64, N>,
    /// Gamma_c_hat, the measured or estimated constraint force (n).
    pub Gamma_c_hat: SVector<f64, N>,
    /// A secondary torque, projected onto what leaves the force unchanged.
    pub Gamma_free: SVector<f64, N>,
}

/// Constraint-force control first, with any set of passive joints.
///
/// ```
/// use nalgebra::Vector3;
/// use projdyn::control::*;
/// use projdyn::{constraint::ToolPlane, ConstrainedDynamics, Options};
/// use projdyn_robots::phantom_omni::PhantomOmni;
///
/// let q = Vector3::new(0.0, -std::f64::consts::FRAC_PI_4, std::f64::consts::FRAC_PI_2);
/// let d = ConstrainedDynamics::<3, 1>::evaluate(&PhantomOmni, &ToolPlane::z(0.0), &q, &Vector3::zeros(), &Options::default())?;
/// let law = ForcePriority::new(0.7, Actuation::with_passive(&[1])?);
/// let Gamma_d = Vector3::new(0.0, 0.1, 0.05);
/// let reference = ForcePriorityReference { Gamma_d, Gamma_c_hat: Gamma_d, Gamma_free: Vector3::zeros() };
/// let tau = law.compute(&d, &reference)?;
/// assert_eq!(tau[1], 0.0);
/// assert!((d.constraint_force(&tau) - Gamma_d).norm() < 1e-12);
/// # Ok::<(), projdyn::Error>(())
/// ```
#[allow(non_snake_case)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ForcePriority<const N: usize> {
    /// G_f, the force-error gain; |G_f| < 1.
    pub G_f: f64,
    /// Which joints are passive.
    pub actuation: Actuation<N>,
    /// The smallest authority sigma_r(W B) / sigma_r(W) the law acts with
    /// ([`ForcePriority::DEFAULT_MIN_AUTHORITY`] is 0.05: at most 20 times
    /// the torque full actuation would need).
    pub min_authority: f64,
}

#[allow(non_snake_case)]
impl<const N: usize> ForcePriority<N> {
    /// The default `min_authority`.
    pub const DEFAULT_MIN_AUTHORITY: f64 = 0.05;

    /// The law with gain `G_f` and the default authority guard.
    pub fn new(G_f: f64, actuation: Actuation<N>) -> Self {
        ForcePriority {
            G_f,
            actuation,
            min_authority: Self::DEFAULT_MIN_AUTHORITY,
        }
    }

    /// sigma_r(W B) / sigma_r(W), r = rank(Jc): how much of the force the
    /// actuated joints still reach in their weakest direction (1 with every
    /// joint actuated, 0 where a force direction is lost).
    pub fn authority<const K: usize>(&self, dynamics: &ConstrainedDynamics<N, K>) -> f64 {
        let W = Self::W(dynamics);
        let r = dynamics.projection.rank;
        let weakest = |m: &SMatrix<f64, N, N>| {
            let mut sigma = *Svd::new(m, &dynamics.tolerance).singular_values();
            sigma.as_mut_slice().sort_by(|a, b| b.total_cmp(a));
            if r == 0 {
                1.0
            } else {
                sigma[r - 1]
            }
        };
        let full = weakest(&W);
        if full == 0.0 {
            return 0.0;
        }
        weakest(&(W * self.actuation.B())) / full
    }
    /// W = I - P - mu P, the map from torque to constraint force (control.md §4.6).
    pub fn W<const K: usize>(dynamics: &ConstrainedDynamics<N, K>) -> SMatrix<f64, N, N> {
        dynamics.I_minus_P - dynamics.mu * dynamics.P
    }

    /// c0 = -(I - P) h + mu (P h - Dp qd), the constraint force at zero torque.
    pub fn c0<const K: usize>(dynamics: &ConstrainedDynamics<N, K>) -> SVector<f64, N> {
        let d = dynamics;
        -(d.I_minus_P * d.h) + d.mu * (d.P * d.h - d.Dp_qd)
    }
}

#[allow(non_snake_case)]
impl<const N: usize, const K: usize> Controller<N, K> for ForcePriority<N> {
    type Reference = ForcePriorityReference<N>;

    fn compute(
        &self,
        dynamics: &ConstrainedDynamics<N, K>,
        reference: &ForcePriorityReference<N>,
    ) -> Result<SVector<f64, N>, Error> {
        let r = reference;
        ensure_finite(
            "force reference",
            r.Gamma_d.iter().chain(&r.Gamma_c_hat).chain(&r.Gamma_free),
        )?;
        // A NaN bound would turn the guard off (every comparison false).
        if !(self.min_authority.is_finite() && self.min_authority >= 0.0) {
            return Err(Error::Invalid {
                what: "ForcePriority::min_authority must be finite and not negative",
            });
        }
        let authority = self.authority(dynamics);
        if authority.is_nan() || authority < self.min_authority {
            return Err(Error::Unsolvable {
                what: "constraint force near a singularity of W B (the actuated joints barely reach it; authority as residual)",
                residual: authority,
            });
        }
        let B = self.actuation.B();
        let WB = Self::W(dynamics) * B;
        let WB_pinv = Svd::new(&WB, &dynamics.tolerance).pseudo_inverse();
        let target =
            force_command(dynamics, &r.Gamma_d, &r.Gamma_c_hat, self.G_f) - Self::c0(dynamics);
        let free = (SMatrix::<f64, N, N>::identity() - WB_pinv * WB) * r.Gamma_free;
        let Gamma = B * (WB_pinv * target + free);
        ensure_finite("torque", Gamma.iter())?;
        let residual = (WB * WB_pinv * target - target).norm();
        if residual > self.actuation.relative_residual * target.norm() + 1e-12 {
            return Err(Error::Unsolvable {
                what: "constraint force with these passive joints",
                residual,
            });
        }
        Ok(Gamma)
    }
}
