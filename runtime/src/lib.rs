//! projdyn: projected inverse-dynamics control of constrained and
//! underactuated manipulators (spec `projected-control.md`), for any robot
//! that implements [`RobotModel`].
//!
//! The robots themselves come from `projdyn-codegen`, which turns a DH robot
//! description into closed-form Rust implementing [`RobotModel`].
//!
//! | module | spec | what |
//! |---|---|---|
//! | [`model`] | 1 | the robot interface |
//! | [`constraint`] | 1 | phi(q) = 0: plane, point, fixed joint, stacks |
//! | [`projection`] | 2 | P, pinv(Jc), D qd |
//! | [`dynamics`] | 3 | Mp, mu, constrained qdd, Gamma_c |
//! | [`control`] | 4, 5 | joint- and operational-space laws, passive joints |
//! | [`estimation`] | 6 | sensorless constraint force |
//! | [`sim`] | 3, 7.4 | constrained plant, RK4, actuators, filter, noise |
//! | [`trig`], [`fma`], [`friction`] | | for generated code: sin and cos of all joint angles at once; `a * b + c`, fused on the CPU path that has FMA; Coulomb friction's sign |
//!
//! Every computation here is on static nalgebra sizes: nothing allocates,
//! nothing panics on finite input, and NaN input gives [`Error::NonFinite`].

#![no_std]

pub mod constraint;
pub mod control;
pub mod dynamics;
mod error;
pub mod estimation;
pub mod fma;
pub mod friction;
pub mod kinematics;
pub mod linalg;
pub mod model;
pub mod projection;
pub mod sim;
pub mod trig;

/// The README's examples, compiled and run as doctests.
#[cfg(doctest)]
#[doc = include_str!("../../README.md")]
pub struct ReadmeExamples;

/// The nalgebra this crate is built on (0.33), whose static types every
/// generated function takes and returns. Generated code names it through
/// this path, so a crate that uses another nalgebra version (or none)
/// compiles generated robots all the same.
pub use nalgebra;

pub use dynamics::{ConstrainedDynamics, ConstraintInertia, Options};
pub use error::Error;
pub use model::RobotModel;
pub use projection::Projection;
