//! The validated DH robot: a table with rigid-body parameters, actuators and
//! limits, every number evaluated and checked. [`super::dh`] turns it into the
//! [`crate::chain::Chain`] every later stage reads.

pub use crate::chain::{Actuator, Friction, JointKind, Limits};

/// The Denavit-Hartenberg convention of a table.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Convention {
    /// Craig: frame i from frame i-1 by Rx(alpha) Tx(a) Rz(theta) Tz(d); joint i about z_i.
    Modified,
    /// Spong: frame i from frame i-1 by Rz(theta) Tz(d) Tx(a) Rx(alpha); joint i about z_(i-1).
    Standard,
}

impl Convention {
    /// The name used in YAML.
    pub fn name(self) -> &'static str {
        match self {
            Convention::Modified => "modified",
            Convention::Standard => "standard",
        }
    }
}

/// One DH row: link length a (m), twist alpha (rad), offset d (m), angle theta (rad).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DhRow {
    /// Link length (m).
    pub a: f64,
    /// Link twist (rad).
    pub alpha: f64,
    /// Link offset (m); the variable of a prismatic joint is added.
    pub d: f64,
    /// Joint angle (rad); the variable of a revolute joint is added.
    pub theta: f64,
}

/// Rigid-body parameters of the link a joint moves, in that link's DH frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Link {
    /// Mass (kg), zero or positive.
    pub mass: f64,
    /// Centre of mass (m) in the link frame.
    pub com: [f64; 3],
    /// Inertia tensor about the centre of mass (kg m^2), link-frame axes, symmetric PSD.
    pub inertia: [[f64; 3]; 3],
    /// The file acknowledges that the inertia breaks the triangle inequality
    /// (`known_violations: [triangle_inequality]`), so it does not warn.
    pub known_triangle_violation: bool,
}

/// One joint: its DH row, the link it moves, its limits.
#[derive(Clone, Debug, PartialEq)]
pub struct Joint {
    /// A Rust identifier, unique in the robot.
    pub name: String,
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// The DH row of the chosen convention.
    pub dh: DhRow,
    /// Optional limits.
    pub limits: Option<Limits>,
    /// The moved link.
    pub link: Link,
    /// Armature and friction (zero where the file gives none).
    pub actuator: Actuator,
}

/// A validated serial robot.
#[derive(Clone, Debug, PartialEq)]
pub struct Robot {
    /// snake_case Rust identifier; the generated module's name.
    pub name: String,
    /// Free text.
    pub description: String,
    /// DH convention of every row, the tool's included.
    pub convention: Convention,
    /// Gravity acceleration in the base frame (m/s^2).
    pub gravity: [f64; 3],
    /// The joints from base to tip, at least one.
    pub joints: Vec<Joint>,
    /// Fixed tool frame after the last link frame, if any.
    pub tool: Option<DhRow>,
}

impl Robot {
    /// Degrees of freedom.
    pub fn dof(&self) -> usize {
        self.joints.len()
    }
}
