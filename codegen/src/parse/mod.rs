//! The front ends: from a robot file to the [`Chain`] every later stage reads.
//!
//! ```text
//! robot.yaml (DH form)   --YAML, expressions, validate--> Robot --dh--> Chain
//! robot.yaml (URDF form) --YAML, expressions--> urdf: file, tip, overrides --urdf--> Chain
//! robot.urdf             ------------------------------------------------urdf--> Chain
//! ```
//!
//! YAML is deserialized into raw types (syntax, types, unknown, duplicate and
//! missing fields, with line and column), every number expression is
//! evaluated, then the physics is validated.

pub mod dh;
mod error;
pub use projdyn_input::expr;
mod robot;
pub use projdyn_input::source;
pub mod urdf;
pub(crate) mod validate;

pub use error::{one_line, shortened, Error, ErrorKind, Location, Warning};
pub use projdyn_input::Scalar;
pub use robot::{Actuator, Convention, DhRow, Friction, Joint, JointKind, Limits, Link, Robot};

use crate::chain::Chain;
use std::path::PathBuf;

use expr::{Expr, Scope, ScopeError};
use serde::de::{self, Deserializer, Visitor};
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::Path;

/// Reads and validates a DH-form robot file. `display` is how the file is named in messages.
pub fn load_robot(path: &Path, display: &str) -> Result<(Robot, Vec<Warning>), Error> {
    parse_robot(&read(path, display, source::MAX_YAML_BYTES)?, display)
}

/// Parses and validates DH-form robot YAML. `file` names the source in messages.
pub fn parse_robot(text: &str, file: &str) -> Result<(Robot, Vec<Warning>), Error> {
    let raw: RawRobot = source::from_yaml(text).map_err(|e| yaml_error(e, file))?;
    let robot = Evaluator::new(file, &raw.parameters.0)?.robot(raw)?;
    let warnings = validate::validate(&robot, file)?;
    Ok((robot, warnings))
}

/// A robot file read into its chain.
#[derive(Clone, Debug)]
pub struct Loaded {
    /// The chain.
    pub chain: Chain,
    /// Allowed but suspicious input.
    pub warnings: Vec<Warning>,
    /// Every file the chain was read from (the robot file, and the URDF it
    /// names), for build scripts' `rerun-if-changed`.
    pub inputs: Vec<PathBuf>,
}

/// Reads any robot file: a `.urdf` file (with `tip`, or its only leaf link),
/// or robot YAML in the DH or the URDF form. `display` names it in messages.
///
/// # Errors
/// Any problem with the file, or with the URDF file it names.
pub fn load_chain(path: &Path, display: &str, tip: Option<&str>) -> Result<Loaded, Error> {
    let is_urdf = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("urdf") || e.eq_ignore_ascii_case("xml"));
    let limit = if is_urdf {
        source::MAX_URDF_BYTES
    } else {
        source::MAX_YAML_BYTES
    };
    let text = read(path, display, limit)?;
    if is_urdf {
        let urdf = urdf::chain_from_urdf(&text, display, tip)?;
        return Ok(Loaded {
            chain: urdf.chain,
            warnings: urdf.warnings,
            inputs: vec![path.to_path_buf()],
        });
    }
    if !names_urdf(&text) {
        let (robot, warnings) = parse_robot(&text, display)?;
        return Ok(Loaded {
            chain: dh::chain_from_dh(&robot, display),
            warnings,
            inputs: vec![path.to_path_buf()],
        });
    }
    let raw: RawUrdfRobot = source::from_yaml(&text).map_err(|e| yaml_error(e, display))?;
    let urdf_path = path.parent().unwrap_or(Path::new("")).join(&raw.urdf);
    // Beside the robot file as named, unless it is absolute.
    let urdf_display = match display.rfind('/') {
        Some(cut) if !Path::new(&raw.urdf).is_absolute() => {
            format!("{}/{}", &display[..cut], raw.urdf)
        }
        _ => raw.urdf.clone(),
    };
    let urdf_text =
        source::read_text(&urdf_path, source::MAX_URDF_BYTES).map_err(|reason| Error {
            location: Location {
                file: display.to_string(),
                field: Some("urdf".to_string()),
                ..Location::default()
            },
            kind: ErrorKind::Io(format!("`{urdf_display}`: {reason}")),
        })?;
    let urdf = urdf::chain_from_urdf(&urdf_text, &urdf_display, Some(&raw.tip))?;
    let mut evaluator = Evaluator::new(display, &raw.parameters.0)?;
    let chain = evaluator.urdf_robot(&raw, urdf.chain)?;
    validate::check_robot_name(&chain.name).map_err(|kind| evaluator.error("name", kind))?;
    Ok(Loaded {
        chain,
        warnings: urdf.warnings,
        inputs: vec![path.to_path_buf(), urdf_path],
    })
}

fn read(path: &Path, display: &str, limit: u64) -> Result<String, Error> {
    source::read_text(path, limit).map_err(|reason| Error {
        location: Location {
            file: display.to_string(),
            ..Location::default()
        },
        kind: ErrorKind::Io(reason),
    })
}

/// Whether robot YAML is in the URDF form (it has a top-level `urdf` key).
/// Text that is not a YAML map is not: the DH parser reports what is wrong.
fn names_urdf(text: &str) -> bool {
    #[derive(Deserialize)]
    struct Probe {
        #[serde(default)]
        urdf: Option<de::IgnoredAny>,
    }
    // from_yaml checks the nesting first: serde_yaml alone takes quadratic
    // time in it (100,000 levels: 67 s), and a file too deep is the DH
    // route's error to report.
    source::from_yaml::<Probe>(text).is_ok_and(|probe| probe.urdf.is_some())
}

/// A YAML problem of `file`, at the place [`source::from_yaml`] found it.
fn yaml_error((line_col, message): (Option<(usize, usize)>, String), file: &str) -> Error {
    Error {
        location: Location {
            file: file.to_string(),
            line_col,
            ..Location::default()
        },
        kind: ErrorKind::Yaml(message),
    }
}

/// A map whose keys must be unique (plain maps keep the last duplicate):
/// `parameters`, and the URDF form's `joints` overrides.
#[derive(Debug)]
struct UniqueMap<V>(BTreeMap<String, V>);

impl<V> Default for UniqueMap<V> {
    fn default() -> Self {
        UniqueMap(BTreeMap::new())
    }
}

/// What a [`UniqueMap`]'s entries are, for its messages.
trait Entry {
    /// `parameter`, `joint override`.
    const WHAT: &'static str;
    /// What the map holds, for serde's "expected ...".
    const EXPECTING: &'static str;
}

impl Entry for Scalar {
    const WHAT: &'static str = "parameter";
    const EXPECTING: &'static str = "a map of parameter names to numbers or expressions";
}

impl Entry for RawOverride {
    const WHAT: &'static str = "joint";
    const EXPECTING: &'static str = "a map of URDF joint names to their overrides";
}

/// `parameters`: names to numbers or expressions.
type Parameters = UniqueMap<Scalar>;

impl<'de, V: Deserialize<'de> + Entry> Deserialize<'de> for UniqueMap<V> {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct MapVisitor<V>(std::marker::PhantomData<V>);
        impl<'de, V: Deserialize<'de> + Entry> Visitor<'de> for MapVisitor<V> {
            type Value = UniqueMap<V>;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str(V::EXPECTING)
            }
            fn visit_map<A: de::MapAccess<'de>>(
                self,
                mut map: A,
            ) -> Result<UniqueMap<V>, A::Error> {
                let mut out = BTreeMap::new();
                while let Some((name, value)) = map.next_entry::<String, V>()? {
                    if out.insert(name.clone(), value).is_some() {
                        return Err(de::Error::custom(format!("duplicate {} `{name}`", V::WHAT)));
                    }
                }
                Ok(UniqueMap(out))
            }
        }
        deserializer.deserialize_map(MapVisitor(std::marker::PhantomData))
    }
}

/// `inertia`: six numbers `[ixx, iyy, izz, ixy, ixz, iyz]` or a 3x3 matrix.
#[derive(Debug)]
enum RawInertia {
    Flat(Vec<Scalar>),
    Matrix(Vec<Vec<Scalar>>),
}

impl<'de> Deserialize<'de> for RawInertia {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let value = serde_yaml::Value::deserialize(deserializer)?;
        let expected = "six numbers [ixx, iyy, izz, ixy, ixz, iyz] or a 3x3 matrix";
        let invalid = || de::Error::custom(format!("invalid inertia: expected {expected}"));
        let serde_yaml::Value::Sequence(items) = &value else {
            return Err(invalid());
        };
        if items.iter().all(|item| item.is_sequence()) {
            serde_yaml::from_value(value)
                .map(RawInertia::Matrix)
                .map_err(|_| invalid())
        } else {
            serde_yaml::from_value(value)
                .map(RawInertia::Flat)
                .map_err(|_| invalid())
        }
    }
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawRobot {
    name: String,
    #[serde(default)]
    description: String,
    convention: RawConvention,
    #[serde(default)]
    gravity: Option<Vec<Scalar>>,
    #[serde(default)]
    parameters: Parameters,
    joints: Vec<RawJoint>,
    #[serde(default)]
    tool: Option<RawDh>,
}

#[derive(Debug, Deserialize)]
#[serde(rename_all = "lowercase")]
enum RawConvention {
    Modified,
    Standard,
}

#[derive(Debug, Deserialize)]
#[serde(rename_all = "lowercase")]
enum RawKind {
    Revolute,
    Prismatic,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawDh {
    a: Scalar,
    alpha: Scalar,
    d: Scalar,
    theta: Scalar,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawJoint {
    name: String,
    #[serde(rename = "type")]
    kind: RawKind,
    a: Scalar,
    alpha: Scalar,
    d: Scalar,
    theta: Scalar,
    #[serde(default)]
    limits: Option<RawLimits>,
    link: RawLink,
    #[serde(default)]
    armature: Option<Scalar>,
    #[serde(default)]
    friction: Option<RawFriction>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFriction {
    #[serde(default)]
    viscous: Option<Scalar>,
    #[serde(default)]
    coulomb: Option<Scalar>,
    #[serde(default)]
    offset: Option<Scalar>,
}

/// The URDF form: a URDF file, its tip link, and what URDF cannot say.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawUrdfRobot {
    name: String,
    #[serde(default)]
    description: String,
    urdf: String,
    tip: String,
    #[serde(default)]
    gravity: Option<Vec<Scalar>>,
    #[serde(default)]
    parameters: Parameters,
    #[serde(default)]
    joints: UniqueMap<RawOverride>,
}

/// Per-joint overrides of the URDF form, by URDF joint name.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawOverride {
    #[serde(default)]
    armature: Option<Scalar>,
    #[serde(default)]
    friction: Option<RawFriction>,
    #[serde(default)]
    limits: Option<RawLimits>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawLimits {
    #[serde(default)]
    lower: Option<Scalar>,
    #[serde(default)]
    upper: Option<Scalar>,
    #[serde(default)]
    velocity: Option<Scalar>,
    #[serde(default)]
    effort: Option<Scalar>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawLink {
    mass: Scalar,
    com: Vec<Scalar>,
    inertia: RawInertia,
    #[serde(default)]
    known_violations: Vec<KnownViolation>,
}

/// What a file may acknowledge about published parameters it keeps.
#[derive(Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
enum KnownViolation {
    TriangleInequality,
}

/// Evaluates raw fields in the parameter scope, naming each failing field.
struct Evaluator<'a> {
    file: &'a str,
    scope: Scope,
    joint: Option<(usize, String)>,
}

impl<'a> Evaluator<'a> {
    fn new(file: &'a str, parameters: &BTreeMap<String, Scalar>) -> Result<Self, Error> {
        let mut evaluator = Evaluator {
            file,
            scope: Scope::default(),
            joint: None,
        };
        let mut definitions = BTreeMap::new();
        for (name, scalar) in parameters {
            let field = format!("parameters.{name}");
            validate::check_identifier(name).map_err(|kind| evaluator.error(&field, kind))?;
            definitions.insert(name.clone(), evaluator.parse_scalar(scalar, &field)?);
        }
        evaluator.scope = Scope::new(definitions);
        for name in parameters.keys() {
            let field = format!("parameters.{name}");
            let value = evaluator
                .scope
                .value(name)
                .map_err(|e| evaluator.scope_error(e, &field, &text_of(&parameters[name])))?;
            evaluator.finite(value, &field)?;
        }
        Ok(evaluator)
    }

    fn error(&self, field: &str, kind: ErrorKind) -> Error {
        Error {
            location: Location {
                file: self.file.to_string(),
                joint: self.joint.clone(),
                field: Some(field.to_string()),
                ..Location::default()
            },
            kind,
        }
    }

    fn scope_error(&self, error: ScopeError, field: &str, text: &str) -> Error {
        let kind = match error {
            ScopeError::Unknown(name) => ErrorKind::UnknownParameter {
                name,
                text: text.to_string(),
                defined: self.scope.defined_names(),
            },
            ScopeError::Circular(cycle) => ErrorKind::CircularParameter {
                cycle: cycle.join(" -> "),
            },
            ScopeError::TooDeep(chain) => ErrorKind::ParameterChain {
                chain: chain.join(" -> "),
            },
        };
        self.error(field, kind)
    }

    fn parse_scalar(&self, scalar: &Scalar, field: &str) -> Result<Expr, Error> {
        match scalar {
            Scalar::Number(x) => Ok(Expr::Number(*x)),
            Scalar::Text(text) => expr::parse(text).map_err(|reason| {
                self.error(
                    field,
                    ErrorKind::MalformedExpression {
                        text: text.clone(),
                        reason,
                    },
                )
            }),
        }
    }

    fn finite(&self, value: f64, field: &str) -> Result<f64, Error> {
        if value.is_finite() {
            Ok(value)
        } else {
            Err(self.error(field, ErrorKind::NonFinite { value }))
        }
    }

    fn number(&mut self, scalar: &Scalar, field: &str) -> Result<f64, Error> {
        let expr = self.parse_scalar(scalar, field)?;
        let value = self
            .scope
            .evaluate(&expr)
            .map_err(|e| self.scope_error(e, field, &text_of(scalar)))?;
        self.finite(value, field)
    }

    fn vector<const N: usize>(&mut self, items: &[Scalar], field: &str) -> Result<[f64; N], Error> {
        if items.len() != N {
            let kind = ErrorKind::WrongLength {
                got: items.len(),
                expected: N.to_string(),
            };
            return Err(self.error(field, kind));
        }
        let mut out = [0.0; N];
        for (i, item) in items.iter().enumerate() {
            out[i] = self.number(item, &format!("{field}[{i}]"))?;
        }
        Ok(out)
    }

    /// One DH row, `[a, alpha, d, theta]`, fields named with `prefix`.
    fn dh(&mut self, [a, alpha, d, theta]: [&Scalar; 4], prefix: &str) -> Result<DhRow, Error> {
        Ok(DhRow {
            a: self.number(a, &format!("{prefix}a"))?,
            alpha: self.number(alpha, &format!("{prefix}alpha"))?,
            d: self.number(d, &format!("{prefix}d"))?,
            theta: self.number(theta, &format!("{prefix}theta"))?,
        })
    }

    fn optional(&mut self, scalar: &Option<Scalar>, field: &str) -> Result<Option<f64>, Error> {
        scalar.as_ref().map(|s| self.number(s, field)).transpose()
    }

    fn inertia(&mut self, raw: &RawInertia) -> Result<[[f64; 3]; 3], Error> {
        const FIELD: &str = "link.inertia";
        match raw {
            RawInertia::Flat(items) => {
                if items.len() != 6 {
                    let kind = ErrorKind::WrongLength {
                        got: items.len(),
                        expected: "6 ([ixx, iyy, izz, ixy, ixz, iyz]) or a 3x3 matrix".to_string(),
                    };
                    return Err(self.error(FIELD, kind));
                }
                let [ixx, iyy, izz, ixy, ixz, iyz] = self.vector::<6>(items, FIELD)?;
                Ok([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]])
            }
            RawInertia::Matrix(rows) => {
                if rows.len() != 3 {
                    let kind = ErrorKind::WrongLength {
                        got: rows.len(),
                        expected: "3 rows of 3".to_string(),
                    };
                    return Err(self.error(FIELD, kind));
                }
                let mut out = [[0.0; 3]; 3];
                for (r, row) in rows.iter().enumerate() {
                    out[r] = self.vector::<3>(row, &format!("{FIELD}[{r}]"))?;
                }
                Ok(out)
            }
        }
    }

    fn joint(&mut self, index: usize, raw: &RawJoint) -> Result<Joint, Error> {
        self.joint = Some((index + 1, raw.name.clone()));
        let dh = self.dh([&raw.a, &raw.alpha, &raw.d, &raw.theta], "")?;
        let limits = match &raw.limits {
            None => None,
            Some(l) => Some(self.limits(l, Limits::default())?),
        };
        let actuator = self.actuator(&raw.armature, &raw.friction, Actuator::default())?;
        let link = Link {
            mass: self.number(&raw.link.mass, "link.mass")?,
            com: self.vector::<3>(&raw.link.com, "link.com")?,
            inertia: self.inertia(&raw.link.inertia)?,
            known_triangle_violation: raw
                .link
                .known_violations
                .contains(&KnownViolation::TriangleInequality),
        };
        let kind = match raw.kind {
            RawKind::Revolute => JointKind::Revolute,
            RawKind::Prismatic => JointKind::Prismatic,
        };
        self.joint = None;
        Ok(Joint {
            name: raw.name.clone(),
            kind,
            dh,
            limits,
            link,
            actuator,
        })
    }

    /// Limits as written, each absent one taken from `base`.
    fn limits(&mut self, raw: &RawLimits, base: Limits) -> Result<Limits, Error> {
        Ok(Limits {
            lower: self.optional(&raw.lower, "limits.lower")?.or(base.lower),
            upper: self.optional(&raw.upper, "limits.upper")?.or(base.upper),
            velocity: self
                .optional(&raw.velocity, "limits.velocity")?
                .or(base.velocity),
            effort: self.optional(&raw.effort, "limits.effort")?.or(base.effort),
        })
    }

    /// Armature and friction as written, each absent one taken from `base`.
    fn actuator(
        &mut self,
        armature: &Option<Scalar>,
        friction: &Option<RawFriction>,
        base: Actuator,
    ) -> Result<Actuator, Error> {
        let mut actuator = base;
        if let Some(value) = self.optional(armature, "armature")? {
            actuator.armature = value;
        }
        if let Some(f) = friction {
            let current = actuator.friction;
            actuator.friction = Friction {
                viscous: self
                    .optional(&f.viscous, "friction.viscous")?
                    .unwrap_or(current.viscous),
                coulomb: self
                    .optional(&f.coulomb, "friction.coulomb")?
                    .unwrap_or(current.coulomb),
                offset: self
                    .optional(&f.offset, "friction.offset")?
                    .unwrap_or(current.offset),
            };
        }
        Ok(actuator)
    }

    /// The URDF chain with the robot file's name, gravity and overrides.
    fn urdf_robot(&mut self, raw: &RawUrdfRobot, mut chain: Chain) -> Result<Chain, Error> {
        if let Some(items) = &raw.gravity {
            chain.gravity = self.vector::<3>(items, "gravity")?;
            for value in chain.gravity {
                validate::in_range(value, "gravity", validate::MAX_GRAVITY, "m/s^2")
                    .map_err(|kind| self.error("gravity", kind))?;
            }
        }
        for (name, overrides) in &raw.joints.0 {
            let Some(index) = chain.bodies.iter().position(|b| &b.name == name) else {
                let joints: Vec<String> = chain
                    .bodies
                    .iter()
                    .map(|b| format!("`{}`", b.name))
                    .collect();
                let kind = ErrorKind::UnknownOverride {
                    name: name.clone(),
                    joints: joints.join(", "),
                };
                return Err(self.error(&format!("joints.{name}"), kind));
            };
            self.joint = Some((index + 1, name.clone()));
            let body = &mut chain.bodies[index];
            body.actuator =
                self.actuator(&overrides.armature, &overrides.friction, body.actuator)?;
            if let Some(limits) = &overrides.limits {
                body.limits = self.limits(limits, body.limits)?;
            }
            validate::check_joint_data(&body.actuator, &body.limits)
                .map_err(|(field, kind)| self.error(field, kind))?;
            self.joint = None;
        }
        chain.name = raw.name.clone();
        chain.description = if raw.description.is_empty() {
            chain.description
        } else {
            raw.description.clone()
        };
        chain.source = self.file.to_string();
        Ok(chain)
    }

    fn robot(mut self, raw: RawRobot) -> Result<Robot, Error> {
        if raw.joints.len() > crate::chain::MAX_JOINTS {
            let kind = ErrorKind::TooManyJoints {
                count: raw.joints.len(),
            };
            return Err(self.error("joints", kind));
        }
        let gravity = match &raw.gravity {
            Some(items) => self.vector::<3>(items, "gravity")?,
            None => [0.0, 0.0, -9.81],
        };
        let joints = raw
            .joints
            .iter()
            .enumerate()
            .map(|(i, j)| self.joint(i, j))
            .collect::<Result<Vec<_>, _>>()?;
        let tool = match &raw.tool {
            Some(t) => Some(self.dh([&t.a, &t.alpha, &t.d, &t.theta], "tool.")?),
            None => None,
        };
        Ok(Robot {
            name: raw.name,
            description: raw.description,
            convention: match raw.convention {
                RawConvention::Modified => Convention::Modified,
                RawConvention::Standard => Convention::Standard,
            },
            gravity,
            joints,
            tool,
        })
    }
}

fn text_of(scalar: &Scalar) -> String {
    match scalar {
        Scalar::Number(x) => x.to_string(),
        Scalar::Text(text) => text.clone(),
    }
}
