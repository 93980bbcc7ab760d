//! The general kinematic model the derivations work on: a serial chain of
//! bodies, each placed by a fixed transform from its parent and moved by one
//! joint along or about an axis of that placed frame.
//!
//! ```text
//! parent body frame --placement (R, p)--> joint frame --motion(q, axis)--> body frame
//! ```
//!
//! A DH table is one way to fill it ([`crate::derive::dh`]); URDF is another.
//! Inertial data is held about the centre of mass in the body frame.

use crate::parse::JointKind;

/// A fixed rigid transform: `rotation` maps child coordinates to parent ones,
/// `translation` is the child origin in the parent frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Placement {
    /// Row-major rotation matrix, parent_R_child.
    pub rotation: [[f64; 3]; 3],
    /// Child origin in parent coordinates (m).
    pub translation: [f64; 3],
}

impl Placement {
    /// The identity transform.
    pub const IDENTITY: Placement = Placement {
        rotation: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
        translation: [0.0; 3],
    };

    /// `self * other`: first `self`, then `other` in the frame `self` reaches.
    #[allow(clippy::needless_range_loop)] // index notation mirrors the matrix product
    pub fn then(&self, other: &Placement) -> Placement {
        let r = &self.rotation;
        let mut rotation = [[0.0; 3]; 3];
        let mut translation = self.translation;
        for i in 0..3 {
            for j in 0..3 {
                rotation[i][j] = (0..3).map(|k| r[i][k] * other.rotation[k][j]).sum();
            }
            translation[i] += (0..3).map(|k| r[i][k] * other.translation[k]).sum::<f64>();
        }
        Placement {
            rotation,
            translation,
        }
    }
}

/// Inertial parameters of a body, in its body frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Inertia {
    /// Mass (kg).
    pub mass: f64,
    /// Centre of mass (m).
    pub com: [f64; 3],
    /// Rotational inertia about the centre of mass (kg m^2).
    pub about_com: [[f64; 3]; 3],
}

/// One body and the joint that moves it.
#[derive(Clone, Debug, PartialEq)]
pub struct Body {
    /// The joint's name.
    pub name: String,
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// Transform from the parent body frame to the joint frame.
    pub placement: Placement,
    /// Unit joint axis in the joint frame (and body frame: the motion keeps it).
    pub axis: [f64; 3],
    /// Inertial parameters in the body frame.
    pub inertia: Inertia,
}

/// A serial chain from the fixed base to the tool.
#[derive(Clone, Debug, PartialEq)]
pub struct Chain {
    /// Bodies from base to tip.
    pub bodies: Vec<Body>,
    /// Tool frame relative to the last body frame.
    pub tool: Placement,
    /// Gravity in the base frame (m/s^2).
    pub gravity: [f64; 3],
}
