//! projdyn: projected inverse-dynamics control of constrained and
//! underactuated manipulators, for any robot that implements [`RobotModel`].
//!
//! The robots themselves come from `projdyn-codegen`, which turns a DH robot
//! description into closed-form Rust implementing [`RobotModel`].

#![cfg_attr(not(test), no_std)]

pub mod model;

pub use model::RobotModel;
