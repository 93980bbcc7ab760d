//! projdyn-robots: the closed-form models of every robot in `robots/`,
//! generated at build time by `projdyn-codegen` (see `build.rs`).
//!
//! Each robot is a module named after its YAML `name`, with `DOF`,
//! `JOINT_NAMES`, the limit constants, the dynamics functions and a unit struct that
//! implements [`projdyn::RobotModel`]. Adding a YAML file adds a module.
//!
//! ```
//! use projdyn::RobotModel;
//! use projdyn_robots::phantom_omni::{self, PhantomOmni};
//! let q = nalgebra::SVector::<f64, { phantom_omni::DOF }>::new(0.0, 1.0471975511965976, -2.0943951023931953);
//! let tool = PhantomOmni.forward_kinematics(&q);
//! assert!((tool[(0, 3)] - 0.132).abs() < 1e-12);
//! ```

// The index: projdyn_codegen::build::INDEX_FILE, a name no robot module can take.
include!(concat!(env!("OUT_DIR"), "/robot-index.rs"));
