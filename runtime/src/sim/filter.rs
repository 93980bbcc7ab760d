//! Velocity from encoder positions: the second-order filter of control.md §7.
//!
//! ```text
//!   v(s) = wn^2 s / (s^2 + 2 zeta wn s + wn^2) q(s)
//!   Tustin, s = c (1 - z^-1)/(1 + z^-1), c = 2/T:
//!   a0 y[k] = wn^2 c (x[k] - x[k-2]) - a1 y[k-1] - a2 y[k-2]
//!   a0 = c^2 + 2 zeta wn c + wn^2, a1 = 2 (wn^2 - c^2), a2 = c^2 - 2 zeta wn c + wn^2
//! ```
//!
//! A ramp of slope v gives v, a constant gives 0, and frequencies well
//! above wn are attenuated relative to a true derivative.

use crate::Error;
use nalgebra::SVector;

/// A per-channel second-order differentiating filter, discretised by Tustin.
///
/// ```
/// use nalgebra::Vector1;
/// use projdyn::sim::VelocityFilter;
/// let mut f = VelocityFilter::new(60.0, 0.707, 1e-3, &Vector1::new(0.0))?;
/// let mut v = 0.0;
/// for k in 1..=2000 {
///     v = f.update(&Vector1::new(0.5 * k as f64 * 1e-3))[0]; // a ramp of 0.5 rad/s
/// }
/// assert!((v - 0.5).abs() < 1e-9);
/// # Ok::<(), projdyn::Error>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VelocityFilter<const N: usize> {
    b0: f64,
    a1: f64,
    a2: f64,
    x1: SVector<f64, N>,
    x2: SVector<f64, N>,
    y1: SVector<f64, N>,
    y2: SVector<f64, N>,
}

impl<const N: usize> VelocityFilter<N> {
    /// A filter of natural frequency `wn` (rad/s) and damping `zeta`
    /// sampled every `dt` s, at rest at the position `initial`.
    ///
    /// # Errors
    /// [`Error::Invalid`] unless `wn`, `zeta` and `dt` are positive and finite.
    pub fn new(wn: f64, zeta: f64, dt: f64, initial: &SVector<f64, N>) -> Result<Self, Error> {
        Self::moving(wn, zeta, dt, initial, &SVector::zeros())
    }

    /// A filter as [`VelocityFilter::new`], in its steady state on a ramp
    /// through `position` at `velocity`: its first output is `velocity`
    /// instead of a transient from zero (a run that starts in motion).
    ///
    /// # Errors
    /// As [`VelocityFilter::new`].
    pub fn moving(
        wn: f64,
        zeta: f64,
        dt: f64,
        position: &SVector<f64, N>,
        velocity: &SVector<f64, N>,
    ) -> Result<Self, Error> {
        if ![wn, zeta, dt].iter().all(|x| x.is_finite() && *x > 0.0) {
            return Err(Error::Invalid {
                what: "filter wn, zeta and dt must be positive and finite",
            });
        }
        let c = 2.0 / dt;
        let a0 = c * c + 2.0 * zeta * wn * c + wn * wn;
        Ok(VelocityFilter {
            b0: wn * wn * c / a0,
            a1: 2.0 * (wn * wn - c * c) / a0,
            a2: (c * c - 2.0 * zeta * wn * c + wn * wn) / a0,
            // The ramp's last two samples and outputs: b0 (2 v dt) = (1 + a1 + a2) v.
            x1: *position,
            x2: position - velocity * dt,
            y1: *velocity,
            y2: *velocity,
        })
    }

    /// Feeds the next sample and returns the filtered derivative.
    pub fn update(&mut self, x: &SVector<f64, N>) -> SVector<f64, N> {
        let y = (x - self.x2) * self.b0 - self.y1 * self.a1 - self.y2 * self.a2;
        self.x2 = self.x1;
        self.x1 = *x;
        self.y2 = self.y1;
        self.y1 = y;
        y
    }
}
