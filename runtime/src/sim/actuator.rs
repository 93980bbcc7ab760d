//! The PHANTOM's "smart" current saturation (control.md §7, thesis 6.1b).
//!
//! ```text
//!   i_j = Gamma_j / kt_j
//!   1. clip each channel to [-channel, channel]           (1.6 A)
//!   2. if sum |i_j| > total, scale all by total / sum      (2.2 A, signs kept)
//!   Gamma_j = kt_j i_j
//! ```

use crate::Error;
use nalgebra::SVector;

/// Motor currents limited per channel and in total, all channels scaled together.
///
/// ```
/// use nalgebra::Vector3;
/// use projdyn::sim::CurrentLimit;
/// let limit = CurrentLimit::phantom(Vector3::repeat(1.0))?; // 1 N m/A
/// let out = limit.saturate(&Vector3::new(1.0, -1.5, 2.0));
/// assert!((out - Vector3::new(1.0, -1.5, 1.6) * (2.2 / 4.1)).norm() < 1e-15);
/// # Ok::<(), projdyn::Error>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CurrentLimit<const N: usize> {
    torque_constant: SVector<f64, N>,
    channel: f64,
    total: f64,
}

impl<const N: usize> CurrentLimit<N> {
    /// Limits of `channel` A per joint and `total` A summed, with torque
    /// constants `torque_constant` (N m/A, or N/A for prismatic joints).
    ///
    /// # Errors
    /// [`Error::Invalid`] unless every constant and limit is positive and finite.
    pub fn new(torque_constant: SVector<f64, N>, channel: f64, total: f64) -> Result<Self, Error> {
        let positive = |x: f64| x.is_finite() && x > 0.0;
        if !(torque_constant.iter().all(|k| positive(*k)) && positive(channel) && positive(total)) {
            return Err(Error::Invalid {
                what: "torque constants and current limits must be positive and finite",
            });
        }
        Ok(CurrentLimit {
            torque_constant,
            channel,
            total,
        })
    }

    /// The thesis's limits: 1.6 A a channel, 2.2 A in total.
    ///
    /// # Errors
    /// As [`CurrentLimit::new`].
    pub fn phantom(torque_constant: SVector<f64, N>) -> Result<Self, Error> {
        Self::new(torque_constant, 1.6, 2.2)
    }

    /// The torque the motors deliver for the command `torque`.
    pub fn saturate(&self, torque: &SVector<f64, N>) -> SVector<f64, N> {
        let current = torque
            .component_div(&self.torque_constant)
            .map(|i| i.clamp(-self.channel, self.channel));
        let sum: f64 = current.iter().map(|i| i.abs()).sum();
        let scale = if sum > self.total {
            self.total / sum
        } else {
            1.0
        };
        (current * scale).component_mul(&self.torque_constant)
    }
}
