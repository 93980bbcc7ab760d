//! A payload on the tool from measured motion and torques, the robot's own
//! parameters known (its file's, or an identified robot file's).
//!
//! ```text
//! y = tau - tau_robot(q, qd, qdd)          what the robot alone does not explain
//! W = [Y_p(x_1); ...; Y_p(x_S)]            the payload regressor (projdyn::payload)
//! pi = the weighted least squares of identify (module docs), 10 parameters:
//!      XXp XYp XZp YYp YZp ZZp (inertia about the tool origin, tool axes),
//!      MXp MYp MZp (m c, tool frame), Mp (kg)
//! c = (MXp, MYp, MZp) / Mp,  I_c = I_o - Mp ([c]^T [c])   (parallel axes)
//! ```
//!
//! The motion must turn the tool about every axis and accelerate it along
//! each, as a 6- or 7-joint arm's excitation does; a 3-joint arm's cannot
//! separate all ten, which the fit refuses by name.

use crate::identify::{check_samples, fit_rows, Fit, IdentifyError, Observation};
use crate::regressor::PayloadRegressor;
use nalgebra::{DMatrix, DVector, Matrix3, Vector3};

/// The payload parameters' names, in the order of [`projdyn::payload`].
pub const NAMES: [&str; 10] = [
    "XXp", "XYp", "XZp", "YYp", "YZp", "ZZp", "MXp", "MYp", "MZp", "Mp",
];

/// A fitted payload: the ten parameters with their deviations, and the
/// body they describe.
#[derive(Clone, Debug, PartialEq)]
pub struct PayloadFit {
    /// The fit of the ten parameters ([`NAMES`]).
    pub fit: Fit,
    /// The payload they make.
    pub payload: projdyn::payload::Payload,
}

impl PayloadFit {
    /// The centre of mass in the tool frame (m): first moment over mass.
    pub fn com(&self) -> Vector3<f64> {
        self.payload.first_moment / self.payload.mass
    }

    /// The inertia about the centre of mass, tool axes (kg m^2).
    pub fn inertia_about_com(&self) -> Matrix3<f64> {
        let c = self.com();
        let parallel_axis = Matrix3::identity() * c.norm_squared() - c * c.transpose();
        self.payload.inertia - parallel_axis * self.payload.mass
    }
}

/// [`identify_payload`] on prepared samples: each joint's rows near its
/// reversals left out where the window was given (the robot's friction is
/// its file's, so no first fit decides it).
///
/// # Errors
/// As [`identify_payload`].
pub fn identify_payload_prepared<R: PayloadRegressor<N>, const N: usize>(
    model: &R,
    prepared: &crate::measured::Prepared<N>,
) -> Result<PayloadFit, IdentifyError> {
    let samples = &prepared.observations;
    if prepared.window_given {
        identify_payload(model, samples, &prepared.sliding)
    } else {
        identify_payload(model, samples, &vec![[true; N]; samples.len()])
    }
}

/// Fits a payload on `model`'s tool to `samples`, each joint's rows where
/// `sliding[s][j]`.
///
/// # Errors
/// As [`crate::identify`]: too few samples, non-finite values, or motion
/// that does not excite all ten parameters (named).
pub fn identify_payload<R: PayloadRegressor<N>, const N: usize>(
    model: &R,
    samples: &[Observation<N>],
    sliding: &[[bool; N]],
) -> Result<PayloadFit, IdentifyError> {
    check_samples(samples, NAMES.len())?;
    let mut w = DMatrix::zeros(samples.len() * N, NAMES.len());
    let mut y = DVector::zeros(samples.len() * N);
    let mut block = vec![0.0; N * NAMES.len()];
    for (s, o) in samples.iter().enumerate() {
        model.fill_payload_regressor(&o.q, &o.qd, &o.qdd, &mut block);
        for c in 0..NAMES.len() {
            for r in 0..N {
                w[(s * N + r, c)] = block[c * N + r];
            }
        }
        let robot = model.inverse_dynamics(&o.q, &o.qd, &o.qdd);
        y.rows_mut(s * N, N).copy_from(&(o.tau - robot));
    }
    let names = NAMES.iter().map(|n| n.to_string()).collect();
    let fit = fit_rows(w, y, sliding, names)?;
    let v = &fit.values;
    let payload = projdyn::payload::Payload {
        mass: v[9],
        first_moment: Vector3::new(v[6], v[7], v[8]),
        inertia: Matrix3::new(v[0], v[1], v[2], v[1], v[3], v[4], v[2], v[4], v[5]),
    };
    Ok(PayloadFit { fit, payload })
}
