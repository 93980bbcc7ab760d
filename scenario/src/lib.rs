//! projdyn-scenario: replays constrained-control scenarios on the generated
//! robots and shows them: a CSV of the time series, PNG plots in the style
//! of the thesis's figures, and a results table.
//!
//! | module | what |
//! |---|---|
//! | [`format`](mod@format) | the scenario YAML and its validation |
//! | [`run`] | robot, constraint and law dispatch; the simulation loop |
//! | [`record`] | the samples and their CSV |
//! | [`report`] | errors, peak torque, bounds, the results table |
//! | [`plot`] | the PNG figures |
//! | [`identify`] | base parameters from measured torques, weighted least squares |
//! | [`measured`] | the samples CSV; qd and qdd estimated by a zero-phase low-pass |
//! | [`trajectory`] | a joint trajectory from a CSV, interpolated: `reference.trajectory` |

pub mod error;
pub mod excite;
pub mod excite_command;
pub mod format;
pub mod identify;
pub mod identify_command;
pub mod measured;
pub mod plot;
pub mod record;
pub mod report;
pub mod run;
pub mod trajectory;

pub use error::{Error, ErrorKind};
pub use format::{load, Scenario};
pub use record::Recording;
pub use report::Summary;
