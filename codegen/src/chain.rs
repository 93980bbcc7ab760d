//! The one model every stage after the front ends works on: a serial chain
//! of bodies, each placed by a fixed transform from its parent and moved by
//! one joint along or about an axis of that placed frame, with the joint's
//! actuator (armature, friction) and limits.
//!
//! ```text
//! parent body frame --placement (R, p)--> joint frame --motion(q, axis)--> body frame
//! ```
//!
//! The front ends fill it: a DH table ([`crate::parse::dh`]) or a URDF file
//! ([`crate::parse::urdf`]); [`write`] puts it back into robot files. The
//! derivations, the emitter and the numeric reference read nothing else.
//! Inertial data is held about the centre of mass in the body frame.

pub mod check;
pub mod write;

/// The most joints a chain may have, set from building a general chain
/// (offset links, full inertias, armature and friction on every joint) the
/// way `robots/` is built, as a library crate whose every function rustc
/// compiles (2 cores, 2026-12-22):
///
/// ```text
/// joints   module    debug build        release build
/// 12        2.5 MB
/// 16        4.6 MB   19 s, 1.0 GB       89 s, 1.3 GB
/// 24       11.6 MB   64 s, 1.9 GB      574 s, 5.3 GB (beside other builds)
/// 32       ~36 MB   722 s, 4.3 GB      (reported; not practical)
/// ```
///
/// Past 16 joints a build takes many minutes and gigabytes, and a control
/// loop calls functions of tens of thousands of operations: longer chains
/// are refused, not slowed to a crawl.
pub const MAX_JOINTS: usize = 16;

/// What a joint's variable moves.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JointKind {
    /// A rotation about the axis (rad).
    Revolute,
    /// A translation along the axis (m).
    Prismatic,
}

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

impl Inertia {
    /// No mass.
    pub const ZERO: Inertia = Inertia {
        mass: 0.0,
        com: [0.0; 3],
        about_com: [[0.0; 3]; 3],
    };

    /// The same body seen from the frame in which `transform` places this
    /// body's frame: centre of mass `R c + p`, inertia `R I R^T`.
    pub fn moved(&self, transform: &Placement) -> Inertia {
        let r = &transform.rotation;
        let mut com = transform.translation;
        let mut about_com = [[0.0; 3]; 3];
        for i in 0..3 {
            com[i] += (0..3).map(|k| r[i][k] * self.com[k]).sum::<f64>();
            for j in 0..3 {
                about_com[i][j] = (0..3)
                    .flat_map(|k| (0..3).map(move |l| (k, l)))
                    .map(|(k, l)| r[i][k] * self.about_com[k][l] * r[j][l])
                    .sum();
            }
        }
        Inertia {
            mass: self.mass,
            com,
            about_com,
        }
    }

    /// Two bodies fixed to each other, both given in the same frame: the
    /// masses add, the centre of mass is the weighted mean, and each inertia
    /// moves to it by the parallel-axis theorem.
    pub fn combined(&self, other: &Inertia) -> Inertia {
        let mass = self.mass + other.mass;
        if mass == 0.0 {
            // No centre of mass; a massless body's rotational inertia (a
            // rotor's, the PUMA's waist) is the same about every point.
            let about_com = std::array::from_fn(|i| {
                std::array::from_fn(|j| self.about_com[i][j] + other.about_com[i][j])
            });
            return Inertia {
                mass,
                com: [0.0; 3],
                about_com,
            };
        }
        let com: [f64; 3] =
            [0, 1, 2].map(|i| (self.mass * self.com[i] + other.mass * other.com[i]) / mass);
        let mut about_com = [[0.0; 3]; 3];
        for body in [self, other] {
            let d = [0, 1, 2].map(|i| body.com[i] - com[i]);
            let d2: f64 = d.iter().map(|x| x * x).sum();
            for (i, row) in about_com.iter_mut().enumerate() {
                for (j, entry) in row.iter_mut().enumerate() {
                    let identity = if i == j { 1.0 } else { 0.0 };
                    *entry += body.about_com[i][j] + body.mass * (d2 * identity - d[i] * d[j]);
                }
            }
        }
        Inertia {
            mass,
            com,
            about_com,
        }
    }
}

/// Joint friction, `viscous * qd + coulomb * sgn(qd) + offset` with sgn(0) = 0
/// (Khalil and Dombre's identification model). N m s/rad, N m, N m for a
/// revolute joint; N s/m, N, N for a prismatic one.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Friction {
    /// Viscous coefficient.
    pub viscous: f64,
    /// Coulomb (dry) friction magnitude.
    pub coulomb: f64,
    /// Constant offset.
    pub offset: f64,
}

/// What the joint's motor adds to the rigid body: the rotor inertia seen at
/// the joint (kg m^2, kg for prismatic) on M's diagonal, and friction.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Actuator {
    /// I_rotor * ratio^2.
    pub armature: f64,
    /// Joint friction.
    pub friction: Friction,
}

/// Optional joint limits; position in rad or m, velocity and effort in SI units.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Limits {
    /// Lowest position.
    pub lower: Option<f64>,
    /// Highest position.
    pub upper: Option<f64>,
    /// Largest speed magnitude.
    pub velocity: Option<f64>,
    /// Largest torque or force magnitude.
    pub effort: Option<f64>,
}

/// One body and the joint that moves it.
#[derive(Clone, Debug, PartialEq)]
pub struct Body {
    /// The joint's name, as the robot file gives it.
    pub name: String,
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// Transform from the parent body frame to the joint frame.
    pub placement: Placement,
    /// Unit joint axis in the joint frame (and body frame: the motion keeps it).
    pub axis: [f64; 3],
    /// Inertial parameters in the body frame.
    pub inertia: Inertia,
    /// Armature and friction.
    pub actuator: Actuator,
    /// Limits (absent where the file gives none).
    pub limits: Limits,
}

/// Which front end a chain came from, for summaries and docs.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Origin {
    /// A DH table of the named convention (`modified` or `standard`).
    Dh(&'static str),
    /// A URDF file, as the robot file names it, and the tip link.
    Urdf {
        /// The URDF file, as named in messages.
        file: String,
        /// The link the chain ends at.
        tip: String,
    },
}

impl Origin {
    /// One word for summaries: `modified`, `standard` or `urdf`.
    pub fn name(&self) -> &'static str {
        match self {
            Origin::Dh(convention) => convention,
            Origin::Urdf { .. } => "urdf",
        }
    }
}

/// A serial chain from the fixed base to the tool.
#[derive(Clone, Debug, PartialEq)]
pub struct Chain {
    /// snake_case identifier: the generated module's name.
    pub name: String,
    /// Free text.
    pub description: String,
    /// The robot file, as named in messages and generated docs.
    pub source: String,
    /// The front end it came from.
    pub origin: Origin,
    /// Bodies from base to tip.
    pub bodies: Vec<Body>,
    /// Tool frame relative to the last body frame.
    pub tool: Placement,
    /// Gravity in the base frame (m/s^2).
    pub gravity: [f64; 3],
}

impl Chain {
    /// Degrees of freedom.
    pub fn dof(&self) -> usize {
        self.bodies.len()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn two_point_masses_combine_about_their_midpoint() {
        let point = |x: f64| Inertia {
            mass: 1.0,
            com: [x, 0.0, 0.0],
            about_com: [[0.0; 3]; 3],
        };
        let both = point(-1.0).combined(&point(1.0));
        assert_eq!(both.mass, 2.0);
        assert_eq!(both.com, [0.0; 3]);
        assert_eq!(both.about_com[1][1], 2.0);
        assert_eq!(both.about_com[2][2], 2.0);
        assert_eq!(both.about_com[0][0], 0.0);
    }

    /// A rotor without mass (the PUMA's waist: only Izz) keeps its inertia
    /// when a massless link, such as a URDF's tool frame, rides on it.
    #[test]
    fn a_massless_rotor_keeps_its_inertia_beside_a_massless_link() {
        let mut rotor = Inertia::ZERO;
        rotor.about_com[2][2] = 0.35;
        let both = rotor.combined(&Inertia::ZERO);
        assert_eq!(both.mass, 0.0);
        assert_eq!(both.about_com[2][2], 0.35);
    }
}
