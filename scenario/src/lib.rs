//! projdyn-scenario: replays constrained-control scenarios on the generated
//! robots and shows them: a CSV of the time series, PNG plots in the style
//! of the thesis's figures, and a results table. The `projdyn` command line
//! (projdyn-cli) runs it as `projdyn simulate`.
//!
//! | module | what |
//! |---|---|
//! | [`format`](mod@format) | the scenario YAML and its validation |
//! | [`moves`] | point-to-point moves through via points (quintic, trapezoid): a reference component |
//! | [`trajectory`] | a joint trajectory from a CSV, interpolated: `reference.trajectory` |
//! | `models` | the plant and the controller's model compiled from their files where needed |
//! | `law` | the scenario's law ready to step: its reference, the runtime's law, the desired values |
//! | `steady` | what a task law may add for friction at rest: integral action, Coulomb compensation |
//! | [`controller`] | model, constraint, law and force estimate as one object, for the simulator or any plant |
//! | [`run`] | the plant and the simulation loop around the controller |
//! | [`sample`] | one control sample |
//! | [`record`] | the samples kept and their CSV |
//! | [`figures`] | per-axis errors and torque peaks, step by step |
//! | [`report`] | bounds, the thesis's numbers beside ours, the results table |
//! | [`plot`] | the PNG figures |
//!
//! ```text
//! format -> models -> law -> controller -> run -> sample -> record, figures -> report, plot
//! ```

pub mod controller;
pub mod error;
pub mod figures;
pub mod format;
mod hermite;
mod law;
mod models;
pub mod moves;
pub mod passive;
pub mod plot;
pub mod record;
pub mod report;
pub mod run;
pub mod sample;
mod steady;
pub mod trajectory;

pub use controller::Controller;
pub use error::{Error, ErrorKind};
pub use format::{load, Scenario};
pub use record::Recording;
pub use report::Summary;
