//! Actuated and passive joints (control.md §4.4), and the passive-joint
//! compensation every underactuated law ends with.
//!
//! ```text
//!   X     = (I - B)(I - P)
//!   H     = -(I - P) pinv(X) (I - B)                 (4.19)
//!   Gamma = (I + H) Gamma_in                         P Gamma = P Gamma_in
//!   residual = |(I - B) Gamma| = |(I - X pinv X)(I - B) Gamma_in|
//! ```
//!
//! The correction lies in range(I - P), so it changes only the constraint
//! force, never the motion; it is the min-norm one that zeroes the passive
//! joints, and it exists iff the residual vanishes.

use crate::linalg::Svd;
use crate::{ConstrainedDynamics, Error};
use nalgebra::{SMatrix, SVector};

/// How a task law with passive joints chooses its torque where the task
/// leaves a choice (docs/control.md §5.2 and §5.5). Joint laws and the
/// hybrid laws compensate through the constraint force (4.19), which moves
/// nothing, and do not read it.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Compensation {
    /// The thesis's (4.35): the smallest null-space torque that zeroes the
    /// passive joints, `-N pinv((I - B) N) (I - B) J^T F`, then the posture
    /// cut to what needs no passive torque. A torque norm is cheapest on the
    /// light links, so they take the largest accelerations.
    MinimumNorm,
    /// The torque, zero on the passive joints, that gives the task its
    /// acceleration with the joint accelerations nearest the posture's in
    /// the kinetic-energy metric `|.|_M` (§5.5). With every joint actuated
    /// it is the operational-space law itself.
    #[default]
    InertiaWeighted,
    /// As `InertiaWeighted`, every joint's acceleration weighted alike
    /// (`|.|`, rad/s^2 or m/s^2).
    Acceleration,
}

/// Which joints have a motor: B = diag(beta_i), beta_i = 1 actuated, 0 passive.
///
/// ```
/// use projdyn::control::Actuation;
/// let b = Actuation::<3>::with_passive(&[2])?; // joint 3 passive
/// assert_eq!(b.B().diagonal(), nalgebra::Vector3::new(1.0, 1.0, 0.0));
/// # Ok::<(), projdyn::Error>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Actuation<const N: usize> {
    actuated: [bool; N],
    /// A passive-torque residual above `relative_residual * |Gamma_in| +
    /// 1e-12` N m means the law has no solution (default 1e-8).
    pub relative_residual: f64,
    /// How a task law chooses its torque with passive joints ([`Compensation`]).
    pub compensation: Compensation,
}

impl<const N: usize> Default for Actuation<N> {
    fn default() -> Self {
        Actuation::full()
    }
}

#[allow(non_snake_case)]
impl<const N: usize> Actuation<N> {
    /// Every joint actuated (B = I).
    pub fn full() -> Self {
        Actuation {
            actuated: [true; N],
            relative_residual: 1e-8,
            compensation: Compensation::default(),
        }
    }

    /// The given joints (0-based) passive, the rest actuated.
    ///
    /// # Errors
    /// [`Error::JointOutOfRange`] for an index `>= N`, naming it and `N`.
    pub fn with_passive(passive: &[usize]) -> Result<Self, Error> {
        let mut actuation = Actuation::full();
        for &joint in passive {
            if joint >= N {
                return Err(Error::JointOutOfRange {
                    what: "passive joint",
                    index: joint,
                    joints: N,
                });
            }
            actuation.actuated[joint] = false;
        }
        Ok(actuation)
    }

    /// Whether joint `joint` (0-based) has a motor.
    pub fn is_actuated(&self, joint: usize) -> bool {
        self.actuated.get(joint).copied().unwrap_or(false)
    }

    /// Whether every joint has a motor.
    pub fn is_full(&self) -> bool {
        self.actuated.iter().all(|a| *a)
    }

    /// B = diag(beta) (n x n).
    pub fn B(&self) -> SMatrix<f64, N, N> {
        SMatrix::from_diagonal(&self.beta())
    }

    /// beta (n): 1 for actuated joints, 0 for passive ones.
    pub fn beta(&self) -> SVector<f64, N> {
        SVector::from_fn(|i, _| if self.actuated[i] { 1.0 } else { 0.0 })
    }

    /// I - B, the passive-joint selector.
    pub fn I_minus_B(&self) -> SMatrix<f64, N, N> {
        SMatrix::identity() - self.B()
    }

    /// Zeroes the passive entries of `torque` (what a passive joint receives).
    pub fn apply(&self, torque: &SVector<f64, N>) -> SVector<f64, N> {
        torque.component_mul(&self.beta())
    }

    /// H = -(I - P) pinv(X) (I - B), X = (I - B)(I - P) (4.19); zero for B = I.
    pub fn H<const K: usize>(&self, dynamics: &ConstrainedDynamics<N, K>) -> SMatrix<f64, N, N> {
        let I_minus_B = self.I_minus_B();
        let X = I_minus_B * dynamics.I_minus_P;
        -(dynamics.I_minus_P * Svd::new(&X, &dynamics.tolerance).pseudo_inverse() * I_minus_B)
    }

    /// Gamma = (I + H) Gamma_in: the passive joints compensated through the
    /// constraint force (control.md §4.4, 4.5).
    ///
    /// # Errors
    /// [`Error::Unsolvable`] with the passive-torque residual when no
    /// constraint force can zero the passive joints.
    pub fn compensate<const K: usize>(
        &self,
        dynamics: &ConstrainedDynamics<N, K>,
        Gamma_in: &SVector<f64, N>,
    ) -> Result<SVector<f64, N>, Error> {
        let Gamma = if self.is_full() {
            *Gamma_in
        } else {
            Gamma_in + self.H(dynamics) * Gamma_in
        };
        self.finish(Gamma, Gamma_in.norm())
    }

    /// Checks that the passive joints receive (numerically) nothing, then
    /// zeroes them exactly.
    pub(crate) fn finish(
        &self,
        Gamma: SVector<f64, N>,
        scale: f64,
    ) -> Result<SVector<f64, N>, Error> {
        crate::error::ensure_finite("torque", Gamma.iter())?;
        let residual = (Gamma - self.apply(&Gamma)).norm();
        if residual > self.relative_residual * scale + 1e-12 {
            return Err(Error::Unsolvable {
                what: "passive joint torque",
                residual,
            });
        }
        Ok(self.apply(&Gamma))
    }
}

#[cfg(test)]
mod tests {
    extern crate std;
    use super::*;
    use std::string::ToString;

    #[test]
    fn a_passive_joint_past_the_last_names_the_index_and_the_count() {
        let error = Actuation::<3>::with_passive(&[3]).map(|_| ()).unwrap_err();
        assert_eq!(
            error.to_string(),
            "passive joint index 3 (0-based) is past the last joint: this robot's 3 joints are 0 to 2 (1 to 3 in robot and scenario files)"
        );
    }
}
