//! The projected inverse-dynamics laws (control.md §4 and 5): each law is a type
//! whose `compute` turns one [`ConstrainedDynamics`] evaluation and a
//! reference into the joint torque Gamma.
//!
//! | type | control.md | thesis |
//! |---|---|---|
//! | [`JointMotion`] | 4.1, 4.4 | 4.6-4.7, 4.19 |
//! | [`JointForce`] | 4.2 | 4.9-4.10 |
//! | [`JointHybrid`] | 4.3, 4.5 | 4.11-4.12, 4.21 |
//! | [`ForcePriority`] | 4.6 | (derived, E4/E5) |
//! | [`TaskMotion`] | 5.1, 5.2 | 4.27-4.35 |
//! | [`TaskHybrid`] | 5.3 | 4.36-4.39 |
//! | [`Posture`] (in either task law) | 5.4 | (derived) |
//!
//! Passive joints are set per law by an [`Actuation`] (B = diag(beta));
//! with every joint actuated the underactuated laws reduce to the full ones.

mod actuation;
mod force;
mod force_priority;
mod hybrid;
mod motion;
mod passive_task;
mod task;

pub use actuation::{Actuation, Compensation};
pub use force::{force_command, JointForce, JointForceReference};
pub use force_priority::{ForcePriority, ForcePriorityReference};
pub use hybrid::{JointHybrid, JointHybridReference};
pub use motion::{JointGains, JointMotion, JointReference};
pub use task::{
    Posture, TaskAxis, TaskGains, TaskHybrid, TaskHybridReference, TaskMotion, TaskReference,
    TaskSpace,
};

use crate::{ConstrainedDynamics, Error};
use nalgebra::SVector;

/// A control law: one torque per sample from the dynamics at the measured
/// state and a reference.
pub trait Controller<const N: usize, const K: usize> {
    /// What the law tracks: joint or task set-points, forces, estimates.
    type Reference;

    /// The joint torque Gamma (n). Passive joints receive exactly zero.
    ///
    /// # Errors
    /// [`Error::NonFinite`] for NaN or infinite references or results,
    /// [`Error::Unsolvable`] when the law has no solution at this state.
    fn compute(
        &self,
        dynamics: &ConstrainedDynamics<N, K>,
        reference: &Self::Reference,
    ) -> Result<SVector<f64, N>, Error>;
}
