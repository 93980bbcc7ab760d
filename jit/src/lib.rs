//! projdyn-jit: a robot file loaded at run time, its functions compiled to
//! machine code in memory with Cranelift, from the same derivation and the
//! same expression graph as the generated modules.
//!
//! ```text
//! robot file --projdyn-codegen parse--> Chain --derive--> Graph + outputs
//!   --lower (one instruction per node)--> Cranelift IR --compile--> machine code
//! ```
//!
//! The build-time generator is the way to put a robot into a Rust crate
//! (`projdyn-robots`, or a user's `build.rs`); this crate is the way for
//! programs that cannot rebuild: the CLI with a robot file named on its
//! command line, the Python package, a controller whose model is chosen at
//! run time. No rustc, no C compiler, no file written. Every function is
//! compiled when the robot is loaded ([`Robot::load`]; [`LoadOptions::functions`]
//! narrows the set), so a call never waits on the compiler.
//!
//! | module | what |
//! |---|---|
//! | [`robot`] | [`Robot`]: the loaded robot, its constants, its functions on slices or nalgebra's dynamic types |
//! | [`dynamic`] | [`DynRobot`]: a loaded robot or a compiled-in one ([`CompiledIn`]) behind one interface, its joint count a run-time value; [`DynBatched`] with the batch forms |
//! | [`typed`] | [`Typed`]: a loaded robot as `projdyn::RobotModel<N>` (and the parameter and payload traits) |
//! | [`lower`] | one function of the graph as Cranelift IR |
//! | [`schedule`] | the order of a function's instructions: list scheduling with a register-pressure switch |
//! | [`trig`] | the runtime's batched sine and cosine as Cranelift IR, inline |
//! | [`compile`] | the host's instruction set, the module, the sizes |
//! | [`code`] | the one module with `unsafe`: calling and freeing compiled code |
//! | [`error`] | [`Error`] |

#![deny(unsafe_code)]

pub mod code;
pub mod compile;
pub mod dynamic;
pub mod error;
pub mod lower;
pub mod robot;
pub mod schedule;
pub mod trig;
pub mod typed;

pub use compile::Compilation;
pub use dynamic::{CompiledIn, DynBatched, DynRobot};
pub use error::Error;
pub use projdyn_codegen::functions::{Function, Part};
pub use robot::{names_a_robot_file, tip_refusal, LoadOptions, Robot, MAX_DOF};
pub use typed::{Typed, MAX_TYPED_DOF};

/// The two-ways-in page's example, compiled and run as a doctest.
#[cfg(doctest)]
#[doc = include_str!("../../docs/two-ways-in.md")]
pub struct TwoWaysIn;
