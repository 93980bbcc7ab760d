//! The runtime contract of generated code: every item a generated robot
//! module names, here and nowhere else. projdyn-codegen writes its paths as
//! `projdyn::generated::<item>` and opens each module with a compile-time
//! check of [`CONTRACT`], so a module generated for another runtime fails to
//! compile with a message that says so, not with a missing item deep in a body.
//!
//! | item | what generated code does with it |
//! |---|---|
//! | [`Matrix4`], [`SMatrix`], [`SVector`], [`Vector3`], [`Vector6`] | argument and result types (nalgebra 0.33, whatever the user's crate uses) |
//! | [`RobotModel`], [`LinearInParameters`], [`CarriesPayload`] | the traits the robot's unit struct implements |
//! | [`Dynamics`], [`Kinematics`] | the results of `dynamics` and `kinematics`; `dynamics_batch`'s states by [`Dynamics::from_entries`] |
//! | [`JointFriction`], [`sign`] | the friction constants, and sgn with sgn(0) = 0 |
//! | [`run`], [`Body`], [`Path`], [`mul_add`] | the CPU path: the body run with fused multiply-adds where the CPU has them |
//! | [`sin_cos`] | every sine and cosine of a body in one call |
//! | [`Lanes`], [`lane_mul_add`] | the derivatives' tangents, four seeds at a time; a batch chunk's four states ([`Lanes::columns`]) |
//! | [`Value`] | the bodies of the batched functions, generic over one state (`f64`, or `f32` for the `*_f32` functions) or four ([`Lanes`]) |
//! | [`SinglePrecision`] | the trait of the `*_f32` functions |
//! | [`Batched`], [`Chunk`], [`batch`], [`WIDTH`], [`Error`] | the `*_batch` functions: four states at a time, one per lane |
//! | [`forward_from_inverse`] | the products -M^-1 d tau of `forward_dynamics_derivatives` |
//!
//! Changing what an item means, or removing one, raises [`CONTRACT`];
//! adding one does not (older modules do not name it).

/// The contract's version. A generated module asserts at compile time that
/// it equals the version it was generated for.
pub const CONTRACT: u32 = 6;

pub use crate::batch::{batch, Batched, Chunk, WIDTH};
pub use crate::derivatives::forward_from_inverse;
pub use crate::error::Error;
pub use crate::fma::{mul_add, run, Body, Path};
pub use crate::friction::{sign, JointFriction};
pub use crate::lanes::{mul_add as lane_mul_add, Lanes};
pub use crate::model::{Dynamics, Kinematics, RobotModel};
pub use crate::parameters::LinearInParameters;
pub use crate::payload::CarriesPayload;
pub use crate::single::SinglePrecision;
pub use crate::trig::sin_cos;
pub use crate::value::Value;
pub use nalgebra::{Matrix4, SMatrix, SVector, Vector3, Vector6};
