//! What a task law may add for friction at rest (docs/control.md §5.6),
//! both off unless the scenario asks: the model's Coulomb friction at
//! joints the measurement shows at rest, and integral action on the task
//! error.
//!
//! ```text
//! at rest:   |qd_i| <= band (0: qd_i = 0):
//!            h_i += Fc_i (sgn(drive_i) - sgn(qd_i)),   drive = P (tau - h)
//!            and the law computed again from that h
//! integral:  z_i += e_i dt   where |e_i| <= zone (none while the last
//!                           command had a joint at its effort limit)
//!            z_i held to |Ki z_i| <= limit          xdd_des += Ki z
//! ```
//!
//! The model's h holds Fc sgn(qd) for a moving joint, but sgn(0) = 0: a
//! joint at rest gets no help against the Coulomb torque that holds it,
//! and a PD law stops wherever Kp e falls below it. Taking that joint's
//! friction as the Coulomb torque it will meet once it moves the way the
//! law drives it (the motion part of what the law commands beyond h), and
//! computing the law again with it, cancels that friction through the
//! law's own terms: the task part and, on a constraint, the compensation of
//! the contact force. The force estimate is made from the same h.

use crate::format::IntegralSpec;
use nalgebra::SVector;
use projdyn::friction::{sign, JointFriction};
use projdyn::ConstrainedDynamics;

/// At each joint at rest, |qd_i| <= `band` (0: qd_i = 0 exactly), the
/// Coulomb torque Fc_i sgn(drive_i) in place of the model's Fc_i sgn(qd_i),
/// drive = P (tau - h) (the torque `tau` spends on moving the arm, beyond
/// holding it): what to add to the model's h; `None` when it adds nothing.
/// A band lets a measured speed that noise keeps off zero count as rest.
pub(crate) fn friction_at_rest<const N: usize, const K: usize>(
    friction: &[JointFriction; N],
    band: f64,
    d: &ConstrainedDynamics<N, K>,
    tau: &SVector<f64, N>,
) -> Option<SVector<f64, N>> {
    let drive = d.P * (tau - d.h);
    let qd = d.qd();
    let rest = SVector::<f64, N>::from_fn(|i, _| match qd[i].abs() <= band {
        true => friction[i].coulomb * (sign(drive[i]) - sign(qd[i])),
        false => 0.0,
    });
    rest.iter().any(|v| *v != 0.0).then_some(rest)
}

/// Integral action on a task error of `M` axes, and the state it keeps
/// from step to step; nothing without a spec.
pub(crate) struct Integral<const N: usize, const M: usize> {
    spec: Option<IntegralSpec>,
    /// The integral of the task error, z (m s or rad s per axis).
    z: SVector<f64, M>,
    /// The last step's time, once there was one.
    last: Option<f64>,
    /// Whether the last command had a joint at its effort limit.
    saturated: bool,
    /// The model's effort limits (0 for none).
    effort: [f64; N],
}

impl<const N: usize, const M: usize> Integral<N, M> {
    /// Integral action as `spec` says (none for `None`); `effort` the
    /// limits at which it waits.
    pub(crate) fn new(spec: Option<IntegralSpec>, effort: [f64; N]) -> Self {
        Integral {
            spec,
            z: SVector::zeros(),
            last: None,
            saturated: false,
            effort,
        }
    }

    /// Ki z after integrating `error` since the last step (nothing at the
    /// first, nothing again at the same time): what to add to the
    /// reference's acceleration; zero without integral action.
    pub(crate) fn acceleration(&mut self, t: f64, error: &SVector<f64, M>) -> SVector<f64, M> {
        let dt = self.last.map_or(0.0, |last| (t - last).max(0.0));
        self.last = Some(t);
        let Some(spec) = self.spec else {
            return SVector::zeros();
        };
        if !self.saturated {
            for (z, e) in self.z.iter_mut().zip(error) {
                if e.abs() <= spec.zone {
                    *z += e * dt;
                }
            }
        }
        let bound = spec.limit / spec.ki;
        self.z = self.z.map(|v| v.clamp(-bound, bound));
        self.z * spec.ki
    }

    /// Notes the command `tau`: at a joint's effort limit, the next step
    /// does not integrate.
    pub(crate) fn commanded(&mut self, tau: &SVector<f64, N>) {
        self.saturated = tau
            .iter()
            .zip(&self.effort)
            .any(|(t, limit)| *limit > 0.0 && t.abs() >= *limit);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector2;

    #[test]
    fn the_integral_grows_by_the_error_and_stops_at_its_limit() {
        let spec = IntegralSpec {
            ki: 10.0,
            limit: 0.5,
            zone: f64::INFINITY,
        };
        let mut integral = Integral::<1, 2>::new(Some(spec), [0.0]);
        assert_eq!(
            integral.acceleration(0.0, &Vector2::new(1.0, -1.0)),
            Vector2::zeros()
        );
        let a = integral.acceleration(0.001, &Vector2::new(1.0, -2.0));
        assert!((a - Vector2::new(0.01, -0.02)).amax() < 1e-15);
        for k in 2..200 {
            integral.acceleration(0.001 * k as f64, &Vector2::new(1.0, -2.0));
        }
        assert_eq!(
            integral.acceleration(0.2, &Vector2::new(1.0, -2.0)),
            Vector2::new(0.5, -0.5)
        );
    }

    #[test]
    fn the_integral_waits_at_an_effort_limit_and_outside_its_zone() {
        let spec = IntegralSpec {
            ki: 1.0,
            limit: 10.0,
            zone: 2.0,
        };
        let mut integral = Integral::<1, 1>::new(Some(spec), [2.0]);
        integral.acceleration(0.0, &SVector::from([1.0]));
        integral.saturated = true;
        let held = integral.acceleration(1.0, &SVector::from([1.0]));
        assert_eq!(held, SVector::from([0.0]));
        integral.saturated = false;
        assert_eq!(
            integral.acceleration(2.0, &SVector::from([1.0])),
            SVector::from([1.0])
        );
    }
}
