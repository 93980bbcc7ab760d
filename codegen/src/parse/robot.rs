//! The validated robot: a DH table with rigid-body parameters, every number
//! evaluated and checked.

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

/// What a joint's variable moves.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JointKind {
    /// The variable is added to theta (rad).
    Revolute,
    /// The variable is added to d (m).
    Prismatic,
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

/// Rigid-body parameters of the link a joint moves, in that link's DH frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Link {
    /// Mass (kg), zero or positive.
    pub mass: f64,
    /// Centre of mass (m) in the link frame.
    pub com: [f64; 3],
    /// Inertia tensor about the centre of mass (kg m^2), link-frame axes, symmetric PSD.
    pub inertia: [[f64; 3]; 3],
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

    /// The module's unit struct name: the robot name in UpperCamelCase, with
    /// `Robot` appended where that would be empty or shadow a name the module imports.
    pub fn type_name(&self) -> String {
        let camel: String = self
            .name
            .split('_')
            .filter(|part| !part.is_empty())
            .map(|part| {
                let mut chars = part.chars();
                chars
                    .next()
                    .map(|first| first.to_ascii_uppercase().to_string() + chars.as_str())
                    .unwrap_or_default()
            })
            .collect();
        const IMPORTED: [&str; 4] = ["Matrix4", "SMatrix", "SVector", "Vector6"];
        if camel.is_empty() || IMPORTED.contains(&camel.as_str()) {
            camel + "Robot"
        } else {
            camel
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn named(name: &str) -> Robot {
        Robot {
            name: name.to_string(),
            description: String::new(),
            convention: Convention::Modified,
            gravity: [0.0; 3],
            joints: Vec::new(),
            tool: None,
        }
    }

    #[test]
    fn type_names_are_upper_camel_case_and_never_shadow_imports() {
        assert_eq!(named("phantom_omni").type_name(), "PhantomOmni");
        assert_eq!(named("ur5e").type_name(), "Ur5e");
        assert_eq!(named("s_vector").type_name(), "SVectorRobot");
        assert_eq!(named("__").type_name(), "Robot");
    }
}
