//! The URDF front end: the serial chain from a URDF file's root link to a tip
//! link, as a [`Chain`].
//!
//! ```text
//! root link --j1--> link --j2 (fixed)--> link --j3--> ... --> tip link
//!   movable joints on the path (revolute, continuous, prismatic): one body each,
//!     placement = the fixed origins since the previous body, then the joint's origin
//!     body frame = the joint's child link frame
//!   fixed joints on the path: their origins fold into the next placement (or the tool)
//!   every other joint: locked at zero; the links it carries ride on their parent
//!   tool = the tip link's frame in the last body frame
//! ```
//!
//! URDF conventions (ROS's specification): `<origin xyz rpy>` places the child
//! frame in the parent frame, rotation Rz(yaw) Ry(pitch) Rx(roll); the axis is
//! in the joint frame (default x); `<inertial><origin>` places the inertia frame,
//! in which `<inertia>` is given about the centre of mass. Elements the
//! dynamics does not use (visual, collision, transmission, gazebo, ros2_control
//! and any other) are never read.

use super::validate::{
    in_range, indefinite_beyond_rounding, inertia_error, triangle_violation, MAX_ANGLE,
    MAX_INERTIA, MAX_LENGTH, MAX_MASS, MAX_RATE_LIMIT,
};
use super::{Error, ErrorKind, Location, Warning};
use crate::chain::{
    Actuator, Body, Chain, Friction, Inertia, JointKind, Limits, Origin, Placement,
};
use crate::graph::trig::sin_cos;
use roxmltree::{Document, Node};
use std::collections::{HashMap, HashSet};

/// The namespaces of xacro macros (both are common in ROS packages), which
/// must be expanded before a URDF is read.
const XACRO: [&str; 2] = ["http://www.ros.org/wiki/xacro", "http://ros.org/wiki/xacro"];

/// What a URDF joint does.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum JointType {
    Revolute,
    Continuous,
    Prismatic,
    Fixed,
}

/// One `<link>`: its inertia in the link frame (zero without `<inertial>`).
struct Link {
    name: String,
    inertia: Inertia,
    /// The error its inertia raises on its own, if it is not positive
    /// semi-definite: an error only if the body it is merged into is not
    /// either ([`Reader::check_merged`]).
    indefinite: Option<Error>,
}

/// One `<joint>`, with link indices.
struct Joint<'a> {
    name: String,
    node: Node<'a, 'a>,
    kind: JointType,
    parent: usize,
    child: usize,
    origin: Placement,
    axis: [f64; 3],
    limits: Limits,
    friction: Friction,
    mimic: bool,
}

/// The chain a URDF file describes, and the warnings its inertias raised.
#[derive(Debug)]
pub struct UrdfChain {
    /// The chain, named after `<robot name>` (made a snake_case identifier).
    pub chain: Chain,
    /// Warnings (inertias that break the triangle inequality).
    pub warnings: Vec<Warning>,
}

/// Reads the chain from the root link to `tip` (or to the only leaf link when
/// `tip` is `None`). `file` names the URDF in messages.
///
/// # Errors
/// XML syntax, a structure that is not a tree, unknown links, unsupported
/// joints on the path, malformed or non-finite numbers, non-PSD inertias.
pub fn chain_from_urdf(text: &str, file: &str, tip: Option<&str>) -> Result<UrdfChain, Error> {
    let options = roxmltree::ParsingOptions {
        allow_dtd: true,
        ..Default::default()
    };
    let document = Document::parse_with_options(text, options).map_err(|e| Error {
        location: Location {
            file: file.to_string(),
            line_col: Some((e.pos().row as usize, e.pos().col as usize)),
            ..Location::default()
        },
        kind: ErrorKind::Xml(xml_message(&e)),
    })?;
    let reader = Reader {
        document: &document,
        file,
    };
    reader.chain(tip)
}

/// roxmltree's message without the position it appends (the location carries it).
fn xml_message(error: &roxmltree::Error) -> String {
    let message = error.to_string();
    match message.rfind(" at ") {
        Some(cut) if message[cut + 4..].contains(':') => message[..cut].to_string(),
        _ => message,
    }
}

struct Reader<'a> {
    document: &'a Document<'a>,
    file: &'a str,
}

impl<'a> Reader<'a> {
    fn error(&self, node: Node, element: Option<String>, field: &str, kind: ErrorKind) -> Error {
        let position = self.document.text_pos_at(node.range().start);
        Error {
            location: Location {
                file: self.file.to_string(),
                line_col: Some((position.row as usize, position.col as usize)),
                element,
                field: (!field.is_empty()).then(|| field.to_string()),
                ..Location::default()
            },
            kind,
        }
    }

    fn chain(&self, tip: Option<&str>) -> Result<UrdfChain, Error> {
        let robot = self.document.root_element();
        if robot.tag_name().name() != "robot" {
            let kind = ErrorKind::NotUrdf {
                found: robot.tag_name().name().to_string(),
            };
            return Err(self.error(robot, None, "", kind));
        }
        if let Some(macro_node) = robot.descendants().find(|n| {
            n.is_element()
                && n.tag_name()
                    .namespace()
                    .is_some_and(|ns| XACRO.contains(&ns))
        }) {
            let kind = ErrorKind::XacroNotExpanded {
                element: macro_node.tag_name().name().to_string(),
            };
            return Err(self.error(macro_node, None, "", kind));
        }
        let mut warnings = Vec::new();
        let links = self.links(robot, &mut warnings)?;
        let joints = self.joints(robot, &links)?;
        let tree = Tree::new(self, robot, &links, &joints)?;
        let tip_index = tree.tip(self, robot, &links, tip)?;
        let path = tree.path_to(&joints, tip_index);
        let (chain, carriers) = self.assemble(robot, &links, &joints, &tree, &path, tip_index)?;
        self.check_merged(&links, &chain, &carriers, &mut warnings)?;
        Ok(UrdfChain { chain, warnings })
    }

    fn name_of(&self, node: Node, what: &str) -> Result<String, Error> {
        node.attribute("name").map(str::to_string).ok_or_else(|| {
            let kind = ErrorKind::MissingAttribute {
                attribute: "name".to_string(),
            };
            self.error(node, Some(what.to_string()), "", kind)
        })
    }

    fn links(&self, robot: Node, warnings: &mut Vec<Warning>) -> Result<Vec<Link>, Error> {
        let mut links: Vec<Link> = Vec::new();
        // Names looked up, not searched: a file of 200,000 links took 137 s.
        let mut seen: HashSet<String> = HashSet::new();
        for node in robot.children().filter(|n| n.has_tag_name("link")) {
            let name = self.name_of(node, "link")?;
            let element = Some(format!("link `{name}`"));
            if !seen.insert(name.clone()) {
                let kind = ErrorKind::DuplicateName {
                    what: "link",
                    name: name.clone(),
                };
                return Err(self.error(node, element, "name", kind));
            }
            let (inertia, indefinite) = match child(node, "inertial") {
                None => (Inertia::ZERO, None),
                Some(inertial) => self.inertial(inertial, &element, warnings)?,
            };
            links.push(Link {
                name,
                inertia,
                indefinite,
            });
        }
        Ok(links)
    }

    /// `<inertial>`: mass, and the inertia about the centre of mass in the
    /// inertial frame, expressed in the link frame; and the error of an
    /// inertia that is not positive semi-definite, for [`Reader::check_merged`].
    fn inertial(
        &self,
        node: Node,
        element: &Option<String>,
        warnings: &mut Vec<Warning>,
    ) -> Result<(Inertia, Option<Error>), Error> {
        let origin = self.origin(node, element, "inertial.origin")?;
        let mass_node = self.required_child(node, "mass", element, "inertial")?;
        let mass = self.number(mass_node, "value", element, "inertial.mass.value")?;
        if mass < 0.0 {
            let kind = ErrorKind::NegativeMass { mass };
            return Err(self.error(mass_node, element.clone(), "inertial.mass.value", kind));
        }
        in_range(mass, "a mass", MAX_MASS, "kg")
            .map_err(|kind| self.error(mass_node, element.clone(), "inertial.mass.value", kind))?;
        let inertia_node = self.required_child(node, "inertia", element, "inertial")?;
        let mut entries = [0.0; 6];
        for (entry, attribute) in entries
            .iter_mut()
            .zip(["ixx", "iyy", "izz", "ixy", "ixz", "iyz"])
        {
            let field = format!("inertial.inertia.{attribute}");
            *entry = self.number(inertia_node, attribute, element, &field)?;
            in_range(*entry, "an inertia", MAX_INERTIA, "kg m^2")
                .map_err(|kind| self.error(inertia_node, element.clone(), &field, kind))?;
        }
        let [ixx, iyy, izz, ixy, ixz, iyz] = entries;
        let about_com = [[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]];
        let field = "inertial.inertia";
        let mut indefinite = None;
        match inertia_error(&about_com) {
            Some(kind @ ErrorKind::NotPositiveSemiDefinite { .. }) => {
                indefinite = Some(self.error(inertia_node, element.clone(), field, kind));
            }
            Some(kind) => return Err(self.error(inertia_node, element.clone(), field, kind)),
            None => {}
        }
        // An indefinite inertia breaks the triangle inequality too; one warning says it.
        if let Some(kind) = triangle_violation(&about_com).filter(|_| indefinite.is_none()) {
            let error = self.error(inertia_node, element.clone(), field, kind);
            warnings.push(Warning {
                location: error.location,
                kind: error.kind,
            });
        }
        let in_inertial_frame = Inertia {
            mass,
            com: [0.0; 3],
            about_com,
        };
        Ok((in_inertial_frame.moved(&origin), indefinite))
    }

    fn required_child(
        &self,
        node: Node<'a, 'a>,
        tag: &str,
        element: &Option<String>,
        field: &str,
    ) -> Result<Node<'a, 'a>, Error> {
        child(node, tag).ok_or_else(|| {
            let kind = ErrorKind::MissingElement {
                element: tag.to_string(),
            };
            self.error(node, element.clone(), field, kind)
        })
    }

    /// An attribute of numbers separated by white space.
    fn numbers<const N: usize>(
        &self,
        node: Node,
        attribute: &str,
        element: &Option<String>,
        field: &str,
    ) -> Result<Option<[f64; N]>, Error> {
        let Some(text) = node.attribute(attribute) else {
            return Ok(None);
        };
        let fail = |kind| self.error(node, element.clone(), field, kind);
        let malformed = || {
            fail(ErrorKind::MalformedNumbers {
                text: text.to_string(),
                expected: N,
            })
        };
        let mut out = [0.0; N];
        let mut words = text.split_whitespace();
        for entry in out.iter_mut() {
            let word = words.next().ok_or_else(malformed)?;
            *entry = word.parse::<f64>().map_err(|_| malformed())?;
            if !entry.is_finite() {
                return Err(fail(ErrorKind::NonFinite { value: *entry }));
            }
        }
        if words.next().is_some() {
            return Err(malformed());
        }
        Ok(Some(out))
    }

    /// A required single-number attribute.
    fn number(
        &self,
        node: Node,
        attribute: &str,
        element: &Option<String>,
        field: &str,
    ) -> Result<f64, Error> {
        self.optional_number(node, attribute, element, field)?
            .ok_or_else(|| {
                let kind = ErrorKind::MissingAttribute {
                    attribute: attribute.to_string(),
                };
                self.error(node, element.clone(), field, kind)
            })
    }

    fn optional_number(
        &self,
        node: Node,
        attribute: &str,
        element: &Option<String>,
        field: &str,
    ) -> Result<Option<f64>, Error> {
        Ok(self
            .numbers::<1>(node, attribute, element, field)?
            .map(|[x]| x))
    }

    /// `<origin xyz rpy>` of `node`, identity where absent.
    fn origin(
        &self,
        node: Node,
        element: &Option<String>,
        field: &str,
    ) -> Result<Placement, Error> {
        let Some(origin) = child(node, "origin") else {
            return Ok(Placement::IDENTITY);
        };
        let xyz = self.numbers::<3>(origin, "xyz", element, &format!("{field}.xyz"))?;
        for value in xyz.iter().flatten() {
            in_range(*value, "a length", MAX_LENGTH, "m").map_err(|kind| {
                self.error(origin, element.clone(), &format!("{field}.xyz"), kind)
            })?;
        }
        let rpy = self.numbers::<3>(origin, "rpy", element, &format!("{field}.rpy"))?;
        Ok(Placement {
            rotation: rpy_rotation(rpy.unwrap_or([0.0; 3])),
            translation: xyz.unwrap_or([0.0; 3]),
        })
    }

    fn joints(&self, robot: Node<'a, 'a>, links: &[Link]) -> Result<Vec<Joint<'a>>, Error> {
        let mut joints: Vec<Joint> = Vec::new();
        let index: HashMap<&str, usize> = links
            .iter()
            .enumerate()
            .map(|(i, l)| (l.name.as_str(), i))
            .collect();
        let mut seen: HashSet<String> = HashSet::new();
        for node in robot.children().filter(|n| n.has_tag_name("joint")) {
            let name = self.name_of(node, "joint")?;
            let element = Some(format!("joint `{name}`"));
            if !seen.insert(name.clone()) {
                let kind = ErrorKind::DuplicateName {
                    what: "joint",
                    name: name.clone(),
                };
                return Err(self.error(node, element, "name", kind));
            }
            let kind = self.joint_type(node, &element)?;
            let parent = self.link_reference(node, "parent", &index, &element)?;
            let child_link = self.link_reference(node, "child", &index, &element)?;
            let origin = self.origin(node, &element, "origin")?;
            let axis = self.axis(node, kind, &element)?;
            let limits = self.limits(node, kind, &element)?;
            let friction = self.friction(node, &element)?;
            joints.push(Joint {
                name,
                node,
                kind,
                parent,
                child: child_link,
                origin,
                axis,
                limits,
                friction,
                mimic: child(node, "mimic").is_some(),
            });
        }
        Ok(joints)
    }

    fn joint_type(&self, node: Node, element: &Option<String>) -> Result<JointType, Error> {
        let fail = |kind| self.error(node, element.clone(), "type", kind);
        let text = node.attribute("type").ok_or_else(|| {
            fail(ErrorKind::MissingAttribute {
                attribute: "type".to_string(),
            })
        })?;
        match text {
            "revolute" => Ok(JointType::Revolute),
            "continuous" => Ok(JointType::Continuous),
            "prismatic" => Ok(JointType::Prismatic),
            "fixed" => Ok(JointType::Fixed),
            "floating" | "planar" => Err(fail(ErrorKind::UnsupportedJoint {
                kind: text.to_string(),
            })),
            other => Err(fail(ErrorKind::UnknownJointType {
                kind: other.to_string(),
            })),
        }
    }

    fn link_reference(
        &self,
        node: Node,
        role: &'static str,
        index: &HashMap<&str, usize>,
        element: &Option<String>,
    ) -> Result<usize, Error> {
        let field = format!("{role}.link");
        let Some(reference) = child(node, role) else {
            let kind = ErrorKind::MissingElement {
                element: role.to_string(),
            };
            return Err(self.error(node, element.clone(), "", kind));
        };
        let name = reference.attribute("link").ok_or_else(|| {
            let kind = ErrorKind::MissingAttribute {
                attribute: "link".to_string(),
            };
            self.error(reference, element.clone(), &field, kind)
        })?;
        index.get(name).copied().ok_or_else(|| {
            let kind = ErrorKind::UnknownLink {
                name: name.to_string(),
            };
            self.error(reference, element.clone(), &field, kind)
        })
    }

    /// The unit axis of a movable joint (default x), in the joint frame.
    fn axis(
        &self,
        node: Node,
        kind: JointType,
        element: &Option<String>,
    ) -> Result<[f64; 3], Error> {
        let Some(axis) = child(node, "axis") else {
            return Ok([1.0, 0.0, 0.0]);
        };
        let xyz = self
            .numbers::<3>(axis, "xyz", element, "axis.xyz")?
            .unwrap_or([1.0, 0.0, 0.0]);
        if kind == JointType::Fixed {
            return Ok(xyz);
        }
        let mut norm = xyz.iter().map(|x| x * x).sum::<f64>().sqrt();
        // 0 0 1e300 and 0 0 1e-300 are directions too, whose squares
        // overflow or vanish: scaled by the largest component first.
        let largest = xyz.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
        let xyz = if !(norm > 1e-150 && norm < 1e150) && largest > 0.0 && largest.is_finite() {
            let scaled = xyz.map(|x| x / largest);
            norm = scaled.iter().map(|x| x * x).sum::<f64>().sqrt();
            scaled
        } else {
            xyz
        };
        if !(norm > 0.0 && norm.is_finite()) {
            let kind = ErrorKind::ZeroAxis;
            return Err(self.error(axis, element.clone(), "axis.xyz", kind));
        }
        // A unit axis stays exactly as written, so coordinate axes keep their zeros.
        Ok(if norm == 1.0 {
            xyz
        } else {
            xyz.map(|x| x / norm)
        })
    }

    /// `<limit lower upper velocity effort>`: position limits for revolute and
    /// prismatic joints (a continuous joint has none); a velocity or effort of
    /// zero means none was given.
    fn limits(
        &self,
        node: Node,
        kind: JointType,
        element: &Option<String>,
    ) -> Result<Limits, Error> {
        let Some(limit) = child(node, "limit") else {
            return Ok(Limits::default());
        };
        let value = |attribute: &str| {
            let field = format!("limit.{attribute}");
            self.optional_number(limit, attribute, element, &field)
        };
        let (lower, upper) = match kind {
            JointType::Revolute | JointType::Prismatic => (
                Some(value("lower")?.unwrap_or(0.0)),
                Some(value("upper")?.unwrap_or(0.0)),
            ),
            _ => (None, None),
        };
        if let (Some(lower), Some(upper)) = (lower, upper) {
            if lower > upper {
                let kind = ErrorKind::InvertedLimits { lower, upper };
                return Err(self.error(limit, element.clone(), "limit", kind));
            }
            for (attribute, v) in [("lower", lower), ("upper", upper)] {
                in_range(v, "a position limit", MAX_ANGLE, "rad or m").map_err(|kind| {
                    self.error(limit, element.clone(), &format!("limit.{attribute}"), kind)
                })?;
            }
        }
        let positive = |attribute: &str| -> Result<Option<f64>, Error> {
            match value(attribute)? {
                Some(v) if v < 0.0 => {
                    let field = format!("limit.{attribute}");
                    let kind = ErrorKind::NonPositiveLimit { value: v };
                    Err(self.error(limit, element.clone(), &field, kind))
                }
                Some(v) if v > 0.0 => {
                    let (what, unit) = if attribute == "effort" {
                        ("an effort limit", "N m or N")
                    } else {
                        ("a velocity limit", "rad/s or m/s")
                    };
                    in_range(v, what, MAX_RATE_LIMIT, unit)
                        .map(|()| Some(v))
                        .map_err(|kind| {
                            self.error(limit, element.clone(), &format!("limit.{attribute}"), kind)
                        })
                }
                _ => Ok(None),
            }
        };
        Ok(Limits {
            lower,
            upper,
            velocity: positive("velocity")?,
            effort: positive("effort")?,
        })
    }

    /// `<dynamics damping friction>`: viscous and Coulomb friction.
    fn friction(&self, node: Node, element: &Option<String>) -> Result<Friction, Error> {
        let Some(dynamics) = child(node, "dynamics") else {
            return Ok(Friction::default());
        };
        let coefficient = |attribute: &str| -> Result<f64, Error> {
            let field = format!("dynamics.{attribute}");
            match self.optional_number(dynamics, attribute, element, &field)? {
                Some(v) if v < 0.0 => {
                    let kind = ErrorKind::NegativeCoefficient { value: v };
                    Err(self.error(dynamics, element.clone(), &field, kind))
                }
                Some(v) => in_range(v, "a friction coefficient", MAX_INERTIA, "(SI)")
                    .map(|()| v)
                    .map_err(|kind| self.error(dynamics, element.clone(), &field, kind)),
                None => Ok(0.0),
            }
        };
        Ok(Friction {
            viscous: coefficient("damping")?,
            coulomb: coefficient("friction")?,
            offset: 0.0,
        })
    }

    /// A link whose own inertia is not positive semi-definite is refused
    /// only if it matters: merged into a moving body, that body's inertia
    /// must be positive semi-definite to rounding (its smallest principal
    /// moment no more than `INDEFINITE_ROUNDING` of its largest below zero);
    /// fixed to the base, it moves with no joint. Either way it is named in
    /// a warning. (CAD exports give placeholder links such inertias: the
    /// TIAGo's antennas, 1 mg with eigenvalue -3.5e-8 kg m^2.)
    fn check_merged(
        &self,
        links: &[Link],
        chain: &Chain,
        carriers: &[Option<usize>],
        warnings: &mut Vec<Warning>,
    ) -> Result<(), Error> {
        for (link, carrier) in links.iter().zip(carriers) {
            let Some(error) = &link.indefinite else {
                continue;
            };
            let ErrorKind::NotPositiveSemiDefinite { eigenvalue } = error.kind else {
                continue;
            };
            let carrier = match carrier {
                None => "it is fixed to the base and moves with no joint".to_string(),
                Some(body) => {
                    let body = &chain.bodies[*body];
                    if indefinite_beyond_rounding(&body.inertia.about_com).is_some() {
                        return Err(error.clone());
                    }
                    format!(
                        "merged into the body of joint `{}`, whose inertia is positive semi-definite to rounding",
                        body.name
                    )
                }
            };
            warnings.push(Warning {
                location: error.location.clone(),
                kind: ErrorKind::NegligibleIndefiniteInertia {
                    eigenvalue,
                    carrier,
                },
            });
        }
        Ok(())
    }

    /// The chain along `path` (joint indices, root to tip): bodies, their
    /// inertia with everything rigidly attached, the tool; and each link's
    /// carrier, the body it was merged into (None: the fixed base).
    fn assemble(
        &self,
        robot: Node,
        links: &[Link],
        joints: &[Joint],
        tree: &Tree,
        path: &[usize],
        tip: usize,
    ) -> Result<(Chain, Vec<Option<usize>>), Error> {
        let mut on_path = vec![false; joints.len()];
        for &j in path {
            on_path[j] = true;
        }
        let mut bodies: Vec<Body> = Vec::new();
        let mut pending = Placement::IDENTITY;
        for &j in path {
            let joint = &joints[j];
            let kind = match joint.kind {
                JointType::Fixed => {
                    pending = pending.then(&joint.origin);
                    continue;
                }
                JointType::Revolute | JointType::Continuous => JointKind::Revolute,
                JointType::Prismatic => JointKind::Prismatic,
            };
            if joint.mimic {
                let element = Some(format!("joint `{}`", joint.name));
                return Err(self.error(joint.node, element, "mimic", ErrorKind::MimicOnPath));
            }
            bodies.push(Body {
                name: joint.name.clone(),
                kind,
                placement: pending.then(&joint.origin),
                axis: joint.axis,
                inertia: Inertia::ZERO,
                actuator: Actuator {
                    armature: 0.0,
                    friction: joint.friction,
                },
                limits: joint.limits,
            });
            pending = Placement::IDENTITY;
        }
        let robot_name = robot.attribute("name").unwrap_or_default();
        if bodies.is_empty() {
            let element = Some(format!("link `{}`", links[tip].name));
            return Err(self.error(robot, element, "", ErrorKind::NoJoints));
        }
        if bodies.len() > crate::chain::MAX_JOINTS {
            let element = Some(format!("link `{}`", links[tip].name));
            let kind = ErrorKind::TooManyJoints {
                count: bodies.len(),
            };
            return Err(self.error(robot, element, "", kind));
        }
        let mut carriers = vec![None; links.len()];
        for (link, body, frame) in tree.carriers(joints, &on_path) {
            carriers[link] = body;
            if let Some(body) = body {
                let inertia = &mut bodies[body].inertia;
                *inertia = inertia.combined(&links[link].inertia.moved(&frame));
            }
        }
        let chain = Chain {
            name: identifier(robot_name),
            description: format!(
                "URDF robot `{robot_name}`, from link `{}` to link `{}`",
                links[tree.root].name, links[tip].name
            ),
            source: self.file.to_string(),
            origin: Origin::Urdf {
                file: self.file.to_string(),
                tip: links[tip].name.clone(),
            },
            bodies,
            tool: pending,
            gravity: [0.0, 0.0, -9.81],
        };
        Ok((chain, carriers))
    }
}

/// The link tree: each link's parent joint, and the root.
struct Tree {
    /// The joint whose child each link is.
    parent_joint: Vec<Option<usize>>,
    /// The joints leaving each link, in file order.
    children: Vec<Vec<usize>>,
    root: usize,
}

impl Tree {
    fn new(reader: &Reader, robot: Node, links: &[Link], joints: &[Joint]) -> Result<Tree, Error> {
        let mut parent_joint: Vec<Option<usize>> = vec![None; links.len()];
        let mut children = vec![Vec::new(); links.len()];
        for (j, joint) in joints.iter().enumerate() {
            if let Some(first) = parent_joint[joint.child] {
                let kind = ErrorKind::SeveralParents {
                    link: links[joint.child].name.clone(),
                    first: joints[first].name.clone(),
                };
                let element = Some(format!("joint `{}`", joint.name));
                return Err(reader.error(joint.node, element, "child.link", kind));
            }
            parent_joint[joint.child] = Some(j);
            children[joint.parent].push(j);
        }
        let roots: Vec<usize> = (0..links.len())
            .filter(|&l| parent_joint[l].is_none())
            .collect();
        let root = match roots.as_slice() {
            [root] => *root,
            [] if links.is_empty() => {
                return Err(reader.error(robot, None, "", ErrorKind::NoLinks))
            }
            [] => {
                let kind = ErrorKind::Cycle {
                    link: links[0].name.clone(),
                };
                return Err(reader.error(robot, None, "", kind));
            }
            several => {
                let kind = ErrorKind::SeveralRoots {
                    roots: quoted(several.iter().map(|&l| links[l].name.as_str())),
                };
                return Err(reader.error(robot, None, "", kind));
            }
        };
        let tree = Tree {
            parent_joint,
            children,
            root,
        };
        // With one root and one parent per link, a link the root cannot reach sits on a cycle.
        let mut reached = vec![false; links.len()];
        let mut stack = vec![root];
        while let Some(link) = stack.pop() {
            reached[link] = true;
            stack.extend(tree.children[link].iter().map(|&j| joints[j].child));
        }
        if let Some(lost) = reached.iter().position(|r| !r) {
            let kind = ErrorKind::Cycle {
                link: links[lost].name.clone(),
            };
            let joint = &joints[tree.parent_joint[lost].unwrap_or_default()];
            let element = Some(format!("joint `{}`", joint.name));
            return Err(reader.error(joint.node, element, "", kind));
        }
        Ok(tree)
    }

    fn leaves(&self) -> Vec<usize> {
        (0..self.children.len())
            .filter(|&l| self.children[l].is_empty())
            .collect()
    }

    /// The tip link: the one named, or the only leaf.
    fn tip(
        &self,
        reader: &Reader,
        robot: Node,
        links: &[Link],
        tip: Option<&str>,
    ) -> Result<usize, Error> {
        let leaves = quoted(self.leaves().into_iter().map(|l| links[l].name.as_str()));
        match tip {
            Some(name) => links.iter().position(|l| l.name == name).ok_or_else(|| {
                let kind = ErrorKind::TipNotFound {
                    tip: name.to_string(),
                    leaves,
                };
                reader.error(robot, None, "", kind)
            }),
            None => match self.leaves().as_slice() {
                [only] => Ok(*only),
                _ => Err(reader.error(robot, None, "", ErrorKind::NoTip { leaves })),
            },
        }
    }

    /// The joints from the root to `link`, root first.
    fn path_to(&self, joints: &[Joint], link: usize) -> Vec<usize> {
        let mut path = Vec::new();
        let mut current = link;
        while let Some(j) = self.parent_joint[current] {
            path.push(j);
            current = joints[j].parent;
        }
        path.reverse();
        path
    }

    /// Every link with the body that carries it (`None`: the fixed base) and
    /// the link frame in that body's frame, joints off the path at zero.
    fn carriers(
        &self,
        joints: &[Joint],
        on_path: &[bool],
    ) -> Vec<(usize, Option<usize>, Placement)> {
        let mut out = Vec::new();
        let mut stack = vec![(self.root, None::<usize>, Placement::IDENTITY, 0usize)];
        while let Some((link, body, frame, bodies_so_far)) = stack.pop() {
            out.push((link, body, frame));
            for &j in self.children[link].iter().rev() {
                let joint = &joints[j];
                let movable = joint.kind != JointType::Fixed;
                let next = if on_path[j] && movable {
                    (
                        joint.child,
                        Some(bodies_so_far),
                        Placement::IDENTITY,
                        bodies_so_far + 1,
                    )
                } else {
                    (joint.child, body, frame.then(&joint.origin), bodies_so_far)
                };
                stack.push(next);
            }
        }
        out
    }
}

fn child<'a>(node: Node<'a, 'a>, tag: &str) -> Option<Node<'a, 'a>> {
    node.children().find(|n| n.has_tag_name(tag))
}

/// Names for a message, at most [`LISTED`] of them and the count of the
/// rest (a file of 50,000 roots made a message of 500 KB).
fn quoted<'s>(names: impl Iterator<Item = &'s str>) -> String {
    let mut shown: Vec<String> = Vec::new();
    let mut more = 0;
    for n in names {
        if shown.len() < LISTED {
            shown.push(format!("`{n}`"));
        } else {
            more += 1;
        }
    }
    if more > 0 {
        shown.push(format!("and {more} more"));
    }
    shown.join(", ")
}

/// How many names a message lists.
const LISTED: usize = 20;

/// Rz(yaw) Ry(pitch) Rx(roll), exact at multiples of pi/2.
pub fn rpy_rotation([roll, pitch, yaw]: [f64; 3]) -> [[f64; 3]; 3] {
    let (sr, cr) = sin_cos(roll);
    let (sp, cp) = sin_cos(pitch);
    let (sy, cy) = sin_cos(yaw);
    [
        [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
        [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
        [-sp, cp * sr, cp * cr],
    ]
}

/// A URDF robot name as a snake_case Rust identifier: lower case, every other
/// character `_`, `robot_` before a leading digit, `robot` when nothing is left.
pub fn identifier(name: &str) -> String {
    let mut out: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() {
                c.to_ascii_lowercase()
            } else {
                '_'
            }
        })
        .collect();
    while out.contains("__") {
        out = out.replace("__", "_");
    }
    let out = out.trim_matches('_').to_string();
    match out.chars().next() {
        None => "robot".to_string(),
        Some(c) if c.is_ascii_digit() => format!("robot_{out}"),
        _ if super::validate::check_identifier(&out).is_err() => format!("{out}_robot"),
        _ => out,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rpy_of_a_quarter_turn_in_yaw_is_exact() {
        let r = rpy_rotation([0.0, 0.0, std::f64::consts::FRAC_PI_2]);
        assert_eq!(r, [[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]);
    }

    #[test]
    fn robot_names_become_snake_case_identifiers() {
        assert_eq!(identifier("UR5e"), "ur5e");
        assert_eq!(identifier("kuka-iiwa 7"), "kuka_iiwa_7");
        assert_eq!(identifier("6dof"), "robot_6dof");
        assert_eq!(identifier(""), "robot");
        assert_eq!(identifier("fn"), "fn_robot");
    }
}
