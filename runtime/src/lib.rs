//! projdyn: projected inverse-dynamics control of constrained and
//! underactuated manipulators, for any robot that implements [`RobotModel`].
//! The laws, their equations, frames and sign conventions are written out
//! in the repository's `docs/control.md`; "spec N" in these docs is its
//! section N.
//!
//! The robots themselves come from `projdyn-codegen`, which turns a robot
//! file (a DH table or a URDF file) into closed-form Rust implementing
//! [`RobotModel`]: in this repository `projdyn-robots` holds every bundled
//! robot; a crate of its own calls `projdyn_codegen::build::generate_dir`
//! from its build script. Generated code names nalgebra through
//! [`nalgebra`](mod@nalgebra) (this crate's re-export), so use it too.
//!
//! # Quick start
//!
//! A 7-joint Panda holding a joint-space posture: evaluate the dynamics once a
//! sample, compute the law, step the simulator.
//!
//! ```
//! use projdyn::control::{Actuation, Controller, JointGains, JointMotion, JointReference};
//! use projdyn::constraint::Unconstrained;
//! use projdyn::nalgebra::SVector;
//! use projdyn::sim::{SimConfig, Simulator};
//! use projdyn::Options;
//! use projdyn_robots::panda::Panda;
//!
//! let q0 = SVector::<f64, 7>::from([0.0, -0.3, 0.0, -2.0, 0.0, 1.8, 0.8]);
//! let target = SVector::<f64, 7>::from([0.2, -0.2, 0.1, -1.8, 0.1, 1.6, 0.7]);
//! let config = SimConfig::default();
//! let mut sim = Simulator::new(Panda, Unconstrained, q0, config)?; // N = 7, K = 0, inferred
//! let law = JointMotion { gains: JointGains::uniform(100.0, 20.0), actuation: Actuation::full() };
//! let reference = JointReference::hold(target);
//! for _ in 0..2000 {
//!     // 2 s at 1 kHz
//!     let tau = law.compute(&sim.dynamics(&Options::default())?, &reference)?;
//!     sim.step(&tau)?;
//! }
//! assert!((sim.q() - target).norm() < 1e-3);
//! # Ok::<(), projdyn::Error>(())
//! ```
//!
//! | module | control.md | what |
//! |---|---|---|
//! | [`model`] | 1 | the robot interface |
//! | [`constraint`] | 1 | phi(q) = 0: plane, point, fixed joint, stacks |
//! | [`projection`] | 2 | P, pinv(Jc), D qd |
//! | [`dynamics`] | 3 | Mp, mu, constrained qdd, Gamma_c |
//! | [`control`] | 4, 5 | joint- and operational-space laws, passive joints |
//! | [`estimation`] | 6 | sensorless constraint force |
//! | [`sim`] | 3, 7 | constrained plant, RK4, actuators, filter, noise |
//! | [`parameters`] | | tau = Y theta: standard and base parameters, the regressors |
//! | [`payload`] | | a tool-frame payload set at run time ([`payload::WithPayload`]) |
//! | [`generated`] | | the runtime contract: every item generated code names, and its version |
//! | [`trig`], [`fma`], [`friction`], [`derivatives`] | | for generated code: sin and cos of all joint angles at once; `a * b + c`, fused on the CPU path that has FMA; Coulomb friction's sign; the products of forward dynamics' derivatives |
//! | [`value`], [`lanes`], [`batch`] | | for generated code: the value type a body is generic over (one `f64`, or four states on [`lanes::Lanes`]); the derivatives' four seeds on [`lanes::Lanes`] too; the `*_batch` loops |
//! | [`single`] | | for generated code: `f32` as that value type (the `*_f32` functions), its sines and multiply-add |
//!
//! Every computation here is on static nalgebra sizes: nothing allocates,
//! nothing panics on finite input, and NaN input gives [`Error::NonFinite`].

#![no_std]

pub mod batch;
mod broadcast;
pub mod constraint;
pub mod control;
pub mod derivatives;
pub mod dynamics;
mod error;
pub mod estimation;
pub mod fma;
pub mod friction;
pub mod generated;
pub mod kinematics;
pub mod lanes;
pub mod linalg;
pub mod model;
pub mod parameters;
pub mod payload;
pub mod projection;
pub mod sim;
pub mod single;
pub mod trig;
pub mod value;

/// The README's examples, compiled and run as doctests.
#[cfg(doctest)]
#[doc = include_str!("../../README.md")]
pub struct ReadmeExamples;

/// The controllers page's examples, compiled and run as doctests.
#[cfg(doctest)]
#[doc = include_str!("../../docs/controllers.md")]
pub struct ControllerExamples;

/// The nalgebra this crate is built on (0.33), whose static types every
/// generated function takes and returns. Generated code names it through
/// this path, so a crate that uses another nalgebra version (or none)
/// compiles generated robots all the same.
pub use nalgebra;

pub use dynamics::{ConstrainedDynamics, ConstraintInertia, Options};
pub use error::Error;
pub use model::RobotModel;
pub use projection::Projection;
