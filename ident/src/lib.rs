//! projdyn-ident: a robot's parameters from measured motion and torques,
//! for any model that is linear in its parameters
//! ([`projdyn::parameters::LinearInParameters`]: a generated robot, or one
//! loaded at run time).
//!
//! | module | what |
//! |---|---|
//! | [`excite`] | excitation trajectories optimised for the condition number |
//! | [`measured`] | the samples CSV as observations; qd and qdd estimated by a zero-phase low-pass |
//! | [`regressor`] | [`BaseRegressor`]: the base regressor at a width known at run time, for compiled-in and loaded robots alike |
//! | [`identify`](mod@identify) | base parameters by weighted least squares (Gautier), with deviations |
//! | [`payload`] | a payload's ten parameters on the tool, the robot known |
//! | [`noise`] | the data's own noise, read above the low-pass cutoff, beside the fit's residual |
//! | [`physical`] | the physically consistent standard parameters nearest a fit (log-Cholesky) |

pub mod excite;
pub mod identify;
pub mod measured;
pub mod noise;
pub mod payload;
pub mod physical;
pub mod regressor;

pub use identify::{
    identify, identify_base, identify_prepared, identify_sliding, Fit, IdentifyError, Observation,
};
pub use regressor::{BaseRegressor, Linear, Parameters, PayloadRegressor, WithBase};
