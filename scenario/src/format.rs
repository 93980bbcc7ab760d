//! The scenario file format (`scenarios/README.md` documents it for users):
//! serde structs for the YAML, then a validated [`Scenario`].
//!
//! Number fields take a number or an expression in `pi` (`pi/3`, `-2*pi/3`).

use crate::error::{Error, ErrorKind, Location};
use projdyn_codegen::parse::{expr, source, Scalar};
use serde::de::{self, Deserializer, Visitor};
use serde::Deserialize;
use std::fmt;
use std::path::Path;

/// One component of a reference: a constant, `A sin(w t + phase) + offset`,
/// or `solve` (a joint set so the reference satisfies a one-row constraint).
#[derive(Clone, Debug, PartialEq)]
enum RawSignal {
    Sine(RawSine),
    Scalar(Scalar),
}

impl<'de> Deserialize<'de> for RawSignal {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct SignalVisitor;
        impl<'de> Visitor<'de> for SignalVisitor {
            type Value = RawSignal;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str(
                    "a number, an expression, `solve`, or {amplitude, omega, offset, phase}",
                )
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<RawSignal, E> {
                Ok(RawSignal::Scalar(Scalar::Number(v)))
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<RawSignal, E> {
                Ok(RawSignal::Scalar(Scalar::Number(v as f64)))
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<RawSignal, E> {
                Ok(RawSignal::Scalar(Scalar::Number(v as f64)))
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<RawSignal, E> {
                Ok(RawSignal::Scalar(Scalar::Text(v.to_string())))
            }
            fn visit_map<A: de::MapAccess<'de>>(self, map: A) -> Result<RawSignal, A::Error> {
                // Deserialised as the struct, so a missing or unknown key is named.
                RawSine::deserialize(de::value::MapAccessDeserializer::new(map))
                    .map(RawSignal::Sine)
            }
        }
        deserializer.deserialize_any(SignalVisitor)
    }
}

/// A point: three numbers, or `start`.
#[derive(Clone, Debug, PartialEq)]
enum RawPoint {
    At(Vec<Scalar>),
    Named(String),
}

impl<'de> Deserialize<'de> for RawPoint {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct PointVisitor;
        impl<'de> Visitor<'de> for PointVisitor {
            type Value = RawPoint;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("[x, y, z] or `start`")
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<RawPoint, E> {
                Ok(RawPoint::Named(v.to_string()))
            }
            fn visit_seq<A: de::SeqAccess<'de>>(self, seq: A) -> Result<RawPoint, A::Error> {
                Vec::<Scalar>::deserialize(de::value::SeqAccessDeserializer::new(seq))
                    .map(RawPoint::At)
            }
        }
        deserializer.deserialize_any(PointVisitor)
    }
}

#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSine {
    amplitude: Scalar,
    omega: Scalar,
    #[serde(default)]
    offset: Option<Scalar>,
    #[serde(default)]
    phase: Option<Scalar>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawScenario {
    #[serde(default)]
    description: String,
    robot: String,
    #[serde(default)]
    constraint: Option<RawConstraint>,
    #[serde(default)]
    passive: Vec<usize>,
    controller: RawController,
    initial: RawInitial,
    #[serde(default)]
    reference: RawReference,
    #[serde(default)]
    force: Option<RawForce>,
    duration: Scalar,
    #[serde(default)]
    dt: Option<Scalar>,
    #[serde(default)]
    settle: Option<Scalar>,
    #[serde(default)]
    output_dt: Option<Scalar>,
    #[serde(default)]
    saturation: Option<RawSaturation>,
    #[serde(default)]
    noise: Option<RawNoise>,
    #[serde(default)]
    expect: RawExpect,
    #[serde(default)]
    thesis: Option<String>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawConstraint {
    #[serde(default)]
    plane: Option<RawPlane>,
    #[serde(default)]
    point: Option<RawPoint>,
    #[serde(default)]
    joint: Option<RawJoint>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawPlane {
    normal: Vec<Scalar>,
    offset: Scalar,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawJoint {
    index: usize,
    value: Scalar,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawController {
    law: String,
    #[serde(default)]
    kp: Option<Scalar>,
    #[serde(default)]
    kd: Option<Scalar>,
    #[serde(default)]
    force_gain: Option<Scalar>,
    #[serde(default)]
    task: Option<Vec<String>>,
    #[serde(default)]
    inertia: Option<String>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawInitial {
    q: Vec<Scalar>,
    #[serde(default)]
    qd: Option<Vec<Scalar>>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawReference {
    #[serde(default)]
    joints: Option<Vec<RawSignal>>,
    #[serde(default)]
    task: Option<Vec<RawSignal>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawForce {
    #[serde(default)]
    lambda: Option<Vec<Scalar>>,
    #[serde(default)]
    joint: Option<Vec<Scalar>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSaturation {
    torque_constant: Vec<Scalar>,
    #[serde(default)]
    channel: Option<Scalar>,
    #[serde(default)]
    total: Option<Scalar>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawNoise {
    #[serde(default)]
    encoder: Option<Scalar>,
    #[serde(default)]
    filter_wn: Option<Scalar>,
    #[serde(default)]
    seed: u64,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawExpect {
    #[serde(default)]
    position_error: Option<Scalar>,
    #[serde(default)]
    force_error: Option<Scalar>,
}

/// A value given as a number, or `start` (taken from the initial state).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Anchor {
    /// This value.
    Value(f64),
    /// Whatever the robot has at its initial state.
    Start,
}

/// The constraint of a scenario.
#[derive(Clone, Debug, PartialEq)]
pub enum ConstraintSpec {
    /// None: the free robot.
    None,
    /// The tool on the plane `normal . p = offset`.
    Plane {
        /// Plane normal (base frame).
        normal: [f64; 3],
        /// Offset (m) or `start`.
        offset: Anchor,
    },
    /// The tool at a point (m), or where it starts.
    Point(Option<[f64; 3]>),
    /// Joint `index` (0-based) held at a value.
    Joint {
        /// 0-based joint.
        index: usize,
        /// Value (rad or m) or `start`.
        value: Anchor,
    },
}

/// One reference component.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Signal {
    /// A constant.
    Constant(f64),
    /// `amplitude sin(omega t + phase) + offset`.
    Sine {
        /// A.
        amplitude: f64,
        /// w (rad/s).
        omega: f64,
        /// c.
        offset: f64,
        /// Phase (rad).
        phase: f64,
    },
    /// A joint solved so that the joint reference satisfies the (one-row) constraint.
    Solve,
}

impl Signal {
    /// Value, first and second time derivative at `t` (`Solve` gives zeros).
    pub fn at(&self, t: f64) -> [f64; 3] {
        match *self {
            Signal::Constant(c) => [c, 0.0, 0.0],
            Signal::Sine {
                amplitude,
                omega,
                offset,
                phase,
            } => {
                let (s, c) = (omega * t + phase).sin_cos();
                [
                    amplitude * s + offset,
                    amplitude * omega * c,
                    -amplitude * omega * omega * s,
                ]
            }
            Signal::Solve => [0.0; 3],
        }
    }
}

/// The control law families of `projdyn::control`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Law {
    /// `JointMotion` (spec 4.1, 4.4).
    JointMotion,
    /// `JointHybrid` (spec 4.3, 4.5).
    JointHybrid,
    /// `ForcePriority` (spec 4.6).
    ForcePriority,
    /// `TaskMotion` (spec 5.1, 5.2).
    TaskMotion,
    /// `TaskHybrid` (spec 5.3).
    TaskHybrid,
}

impl Law {
    const NAMES: [(&'static str, Law); 5] = [
        ("joint_motion", Law::JointMotion),
        ("joint_hybrid", Law::JointHybrid),
        ("force_priority", Law::ForcePriority),
        ("task_motion", Law::TaskMotion),
        ("task_hybrid", Law::TaskHybrid),
    ];

    /// The name used in scenario files.
    pub fn name(&self) -> &'static str {
        Self::NAMES
            .iter()
            .find(|(_, law)| law == self)
            .map_or("?", |(name, _)| name)
    }

    /// Whether the law works in task (tool) coordinates.
    pub fn is_task_space(&self) -> bool {
        matches!(self, Law::TaskMotion | Law::TaskHybrid)
    }

    /// Whether the law controls a contact force.
    pub fn controls_force(&self) -> bool {
        matches!(
            self,
            Law::JointHybrid | Law::ForcePriority | Law::TaskHybrid
        )
    }
}

/// The desired contact force.
#[derive(Clone, Debug, PartialEq)]
pub enum ForceSpec {
    /// lambda_d in constraint coordinates (k values; N for tool constraints).
    Lambda(Vec<f64>),
    /// Gamma_d in joint space (n values, N m).
    Joint(Vec<f64>),
}

/// A validated scenario.
#[derive(Clone, Debug, PartialEq)]
pub struct Scenario {
    /// The file stem.
    pub name: String,
    /// The file as given.
    pub file: String,
    /// What it replays.
    pub description: String,
    /// A generated robot's name.
    pub robot: String,
    /// The constraint.
    pub constraint: ConstraintSpec,
    /// Passive joints, 0-based.
    pub passive: Vec<usize>,
    /// The law.
    pub law: Law,
    /// Kp / G_P.
    pub kp: f64,
    /// Kd / G_D.
    pub kd: f64,
    /// G_f / K_f.
    pub force_gain: f64,
    /// Task axes (0 = x, 1 = y, 2 = z) for task laws.
    pub task_axes: Vec<usize>,
    /// Use Aghili's Mp (spec 3 (b)) instead of the default (a).
    pub aghili: bool,
    /// Initial q.
    pub q0: Vec<f64>,
    /// Initial qd.
    pub qd0: Vec<f64>,
    /// Joint reference (one per joint) for joint laws.
    pub joint_reference: Vec<Signal>,
    /// Task reference (one per task axis) for task laws.
    pub task_reference: Vec<Signal>,
    /// The desired force, for force laws.
    pub force: Option<ForceSpec>,
    /// Simulated time (s).
    pub duration: f64,
    /// Control period (s).
    pub dt: f64,
    /// Steady state starts here (s).
    pub settle: f64,
    /// Sampling of the CSV and plots (s), a multiple of `dt`.
    pub output_dt: f64,
    /// `(torque constants, channel A, total A)`.
    pub saturation: Option<(Vec<f64>, f64, f64)>,
    /// `(encoder noise std, filter wn, seed)`.
    pub noise: Option<(f64, Option<f64>, u64)>,
    /// Bound on the steady-state position error (rad or m).
    pub expect_position: Option<f64>,
    /// Bound on the steady-state force error (N m or N).
    pub expect_force: Option<f64>,
    /// What the thesis reports for this case.
    pub thesis: Option<String>,
}

/// Loads and validates a scenario; `display` is the path as the user gave it.
///
/// # Errors
/// An [`Error`] naming the file, line and column where known, and the field.
pub fn load(path: &Path, display: &str) -> Result<Scenario, Error> {
    let text = source::read_text(path, source::MAX_YAML_BYTES)
        .map_err(|reason| Error::at(display, "", ErrorKind::Read(reason)))?;
    let name = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    // A byte-order mark is not part of the document (editors on Windows write one).
    parse(
        text.strip_prefix('\u{feff}').unwrap_or(&text),
        display,
        &name,
    )
}

/// Parses and validates scenario text.
///
/// # Errors
/// As [`load`].
pub fn parse(text: &str, file: &str, name: &str) -> Result<Scenario, Error> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    if let Some(line_col) = source::too_deep(text) {
        let message = format!("brackets nest more than {} deep", source::MAX_NESTING);
        return Err(Error {
            location: Location {
                file: file.to_string(),
                line_col: Some(line_col),
                ..Location::default()
            },
            kind: ErrorKind::Yaml(message),
        });
    }
    let raw: RawScenario = serde_yaml::from_str(text).map_err(|e| {
        let (line_col, message) = source::yaml_error_parts(&e, text);
        Error {
            location: Location {
                file: file.to_string(),
                line_col,
                ..Location::default()
            },
            kind: ErrorKind::Yaml(message),
        }
    })?;
    Validator { file }.scenario(raw, name)
}

struct Validator<'a> {
    file: &'a str,
}

impl Validator<'_> {
    fn invalid(&self, field: &str, message: impl Into<String>) -> Error {
        Error::invalid(self.file, field, message)
    }

    fn number(&self, field: &str, scalar: &Scalar) -> Result<f64, Error> {
        let value = match scalar {
            Scalar::Number(x) => *x,
            Scalar::Text(text) => {
                let parsed = expr::parse(text).map_err(|reason| {
                    Error::at(
                        self.file,
                        field,
                        ErrorKind::Expression {
                            text: text.clone(),
                            reason,
                        },
                    )
                })?;
                parsed.evaluate(&mut |n: &str| {
                    if n == "pi" {
                        Ok(std::f64::consts::PI)
                    } else {
                        Err(Error::at(
                            self.file,
                            field,
                            ErrorKind::Expression {
                                text: text.clone(),
                                reason: format!("unknown name `{n}` (only pi is defined)"),
                            },
                        ))
                    }
                })?
            }
        };
        if value.is_finite() {
            Ok(value)
        } else {
            Err(self.invalid(field, format!("must be finite (got {value})")))
        }
    }

    fn non_negative(&self, field: &str, scalar: &Scalar) -> Result<f64, Error> {
        let value = self.number(field, scalar)?;
        if value < 0.0 {
            return Err(self.invalid(field, format!("must be >= 0 (got {value})")));
        }
        Ok(value)
    }

    fn positive(&self, field: &str, scalar: &Scalar) -> Result<f64, Error> {
        let value = self.number(field, scalar)?;
        if value <= 0.0 {
            return Err(self.invalid(field, format!("must be > 0 (got {value})")));
        }
        Ok(value)
    }

    fn numbers(
        &self,
        field: &str,
        scalars: &[Scalar],
        expected: usize,
        of: &str,
    ) -> Result<Vec<f64>, Error> {
        if scalars.len() != expected {
            return Err(self.invalid(
                field,
                format!("has {} values, {of} needs {expected}", scalars.len()),
            ));
        }
        scalars
            .iter()
            .enumerate()
            .map(|(i, s)| self.number(&format!("{field}[{i}]"), s))
            .collect()
    }

    fn anchor(&self, field: &str, scalar: &Scalar) -> Result<Anchor, Error> {
        match scalar {
            Scalar::Text(t) if t.trim() == "start" => Ok(Anchor::Start),
            other => Ok(Anchor::Value(self.number(field, other)?)),
        }
    }

    fn signal(&self, field: &str, raw: &RawSignal) -> Result<Signal, Error> {
        match raw {
            RawSignal::Scalar(Scalar::Text(t)) if t.trim() == "solve" => Ok(Signal::Solve),
            RawSignal::Scalar(s) => Ok(Signal::Constant(self.number(field, s)?)),
            RawSignal::Sine(sine) => Ok(Signal::Sine {
                amplitude: self.number(&format!("{field}.amplitude"), &sine.amplitude)?,
                omega: self.number(&format!("{field}.omega"), &sine.omega)?,
                offset: sine
                    .offset
                    .as_ref()
                    .map_or(Ok(0.0), |s| self.number(&format!("{field}.offset"), s))?,
                phase: sine
                    .phase
                    .as_ref()
                    .map_or(Ok(0.0), |s| self.number(&format!("{field}.phase"), s))?,
            }),
        }
    }

    fn signals(
        &self,
        field: &str,
        raw: &[RawSignal],
        expected: usize,
        of: &str,
    ) -> Result<Vec<Signal>, Error> {
        if raw.len() != expected {
            return Err(self.invalid(
                field,
                format!("has {} components, {of} needs {expected}", raw.len()),
            ));
        }
        raw.iter()
            .enumerate()
            .map(|(i, s)| self.signal(&format!("{field}[{i}]"), s))
            .collect()
    }

    fn scenario(&self, raw: RawScenario, name: &str) -> Result<Scenario, Error> {
        let dof = crate::run::dof(&raw.robot).ok_or_else(|| {
            self.invalid(
                "robot",
                format!(
                    "unknown robot `{}`; generated robots: {}",
                    raw.robot,
                    projdyn_robots::ROBOTS.join(", ")
                ),
            )
        })?;
        let robot_has = format!("{} ({dof} joints)", raw.robot);
        let constraint = self.constraint(raw.constraint.as_ref(), dof)?;
        let mut passive = vec![];
        for (i, &joint) in raw.passive.iter().enumerate() {
            if joint == 0 || joint > dof {
                return Err(self.invalid(
                    &format!("passive[{i}]"),
                    format!("joint {joint} does not exist; joints are 1 to {dof}"),
                ));
            }
            if passive.contains(&(joint - 1)) {
                return Err(self.invalid(
                    &format!("passive[{i}]"),
                    format!("joint {joint} is listed twice; name each passive joint once"),
                ));
            }
            passive.push(joint - 1);
        }
        let c = &raw.controller;
        let law = Law::NAMES
            .iter()
            .find(|(n, _)| *n == c.law)
            .map(|(_, l)| *l)
            .ok_or_else(|| {
                let names: Vec<_> = Law::NAMES.iter().map(|(n, _)| *n).collect();
                self.invalid(
                    "controller.law",
                    format!("unknown law `{}`; laws: {}", c.law, names.join(", ")),
                )
            })?;
        let kp =
            c.kp.as_ref()
                .map_or(Ok(0.0), |s| self.non_negative("controller.kp", s))?;
        let kd =
            c.kd.as_ref()
                .map_or(Ok(0.0), |s| self.non_negative("controller.kd", s))?;
        let force_gain = c
            .force_gain
            .as_ref()
            .map_or(Ok(0.0), |s| self.number("controller.force_gain", s))?;
        if force_gain.abs() >= 1.0 {
            return Err(self.invalid("controller.force_gain", format!("must lie in (-1, 1) for the sampled force loop to converge (got {force_gain}), spec 4.2")));
        }
        let aghili = match c.inertia.as_deref() {
            None | Some("mistry_righetti") => false,
            Some("aghili") => true,
            Some(other) => {
                return Err(self.invalid(
                    "controller.inertia",
                    format!("unknown `{other}`; use mistry_righetti or aghili"),
                ))
            }
        };
        let task_axes = self.task_axes(c, law)?;
        let q0 = self.numbers("initial.q", &raw.initial.q, dof, &robot_has)?;
        let qd0 = match &raw.initial.qd {
            Some(qd) => self.numbers("initial.qd", qd, dof, &robot_has)?,
            None => vec![0.0; dof],
        };
        let (joint_reference, task_reference) = self.references(
            &raw.reference,
            law,
            dof,
            &robot_has,
            &task_axes,
            &constraint,
        )?;
        let force = self.force(raw.force.as_ref(), law, dof, &constraint)?;
        let duration = self.positive("duration", &raw.duration)?;
        let dt = raw
            .dt
            .as_ref()
            .map_or(Ok(1e-3), |s| self.positive("dt", s))?;
        if dt > duration {
            return Err(self.invalid(
                "dt",
                format!("is longer than the duration ({dt} > {duration})"),
            ));
        }
        let settle = raw
            .settle
            .as_ref()
            .map_or(Ok(0.8 * duration), |s| self.non_negative("settle", s))?;
        if settle >= duration {
            return Err(self.invalid(
                "settle",
                format!("must come before the end of the run ({settle} >= {duration})"),
            ));
        }
        let output_dt = raw
            .output_dt
            .as_ref()
            .map_or(Ok(dt.max(0.005)), |s| self.positive("output_dt", s))?;
        if output_dt < dt {
            return Err(self.invalid(
                "output_dt",
                format!("must be at least dt ({output_dt} < {dt})"),
            ));
        }
        let saturation = match &raw.saturation {
            None => None,
            Some(s) => Some((
                self.numbers(
                    "saturation.torque_constant",
                    &s.torque_constant,
                    dof,
                    &robot_has,
                )?,
                s.channel
                    .as_ref()
                    .map_or(Ok(1.6), |x| self.positive("saturation.channel", x))?,
                s.total
                    .as_ref()
                    .map_or(Ok(2.2), |x| self.positive("saturation.total", x))?,
            )),
        };
        if let Some((kt, _, _)) = &saturation {
            if let Some(i) = kt.iter().position(|k| *k <= 0.0) {
                return Err(self.invalid(
                    &format!("saturation.torque_constant[{i}]"),
                    "must be > 0 (N m/A)",
                ));
            }
        }
        let noise = match &raw.noise {
            None => None,
            Some(n) => Some((
                n.encoder
                    .as_ref()
                    .map_or(Ok(0.0), |x| self.non_negative("noise.encoder", x))?,
                n.filter_wn
                    .as_ref()
                    .map(|x| self.positive("noise.filter_wn", x))
                    .transpose()?,
                n.seed,
            )),
        };
        Ok(Scenario {
            name: name.to_string(),
            file: self.file.to_string(),
            description: raw.description.trim().to_string(),
            robot: raw.robot,
            constraint,
            passive,
            law,
            kp,
            kd,
            force_gain,
            task_axes,
            aghili,
            q0,
            qd0,
            joint_reference,
            task_reference,
            force,
            duration,
            dt,
            settle,
            output_dt,
            saturation,
            noise,
            expect_position: raw
                .expect
                .position_error
                .as_ref()
                .map(|s| self.positive("expect.position_error", s))
                .transpose()?,
            expect_force: raw
                .expect
                .force_error
                .as_ref()
                .map(|s| self.positive("expect.force_error", s))
                .transpose()?,
            thesis: raw.thesis,
        })
    }

    fn constraint(&self, raw: Option<&RawConstraint>, dof: usize) -> Result<ConstraintSpec, Error> {
        let Some(raw) = raw else {
            return Ok(ConstraintSpec::None);
        };
        let given = [
            raw.plane.is_some(),
            raw.point.is_some(),
            raw.joint.is_some(),
        ]
        .iter()
        .filter(|x| **x)
        .count();
        if given != 1 {
            return Err(self.invalid(
                "constraint",
                format!(
                    "needs exactly one of plane, point, joint (got {given}); leave it out for none"
                ),
            ));
        }
        if let Some(plane) = &raw.plane {
            let n = self.numbers("constraint.plane.normal", &plane.normal, 3, "a normal")?;
            if n.iter().all(|x| *x == 0.0) {
                return Err(self.invalid("constraint.plane.normal", "must not be zero"));
            }
            return Ok(ConstraintSpec::Plane {
                normal: [n[0], n[1], n[2]],
                offset: self.anchor("constraint.plane.offset", &plane.offset)?,
            });
        }
        match &raw.point {
            Some(RawPoint::Named(name)) if name.trim() == "start" => {
                return Ok(ConstraintSpec::Point(None))
            }
            Some(RawPoint::Named(name)) => {
                return Err(self.invalid(
                    "constraint.point",
                    format!("`{name}` is not a point; give [x, y, z] or `start`"),
                ));
            }
            Some(RawPoint::At(point)) => {
                let p = self.numbers("constraint.point", point, 3, "a point")?;
                return Ok(ConstraintSpec::Point(Some([p[0], p[1], p[2]])));
            }
            None => {}
        }
        let Some(joint) = &raw.joint else {
            return Ok(ConstraintSpec::None);
        };
        if joint.index == 0 || joint.index > dof {
            return Err(self.invalid(
                "constraint.joint.index",
                format!(
                    "joint {} does not exist; joints are 1 to {dof}",
                    joint.index
                ),
            ));
        }
        Ok(ConstraintSpec::Joint {
            index: joint.index - 1,
            value: self.anchor("constraint.joint.value", &joint.value)?,
        })
    }

    fn task_axes(&self, c: &RawController, law: Law) -> Result<Vec<usize>, Error> {
        match (&c.task, law.is_task_space()) {
            (None, false) => Ok(vec![]),
            (Some(_), false) => Err(self.invalid(
                "controller.task",
                format!(
                    "only task laws take task axes; `{}` is a joint law",
                    law.name()
                ),
            )),
            (None, true) => Err(self.invalid(
                "controller.task",
                format!("`{}` needs the task axes, e.g. [x, y]", law.name()),
            )),
            (Some(axes), true) => {
                if !(2..=3).contains(&axes.len()) {
                    return Err(self.invalid(
                        "controller.task",
                        format!("needs 2 or 3 axes (got {})", axes.len()),
                    ));
                }
                axes.iter()
                    .map(|a| match a.as_str() {
                        "x" => Ok(0),
                        "y" => Ok(1),
                        "z" => Ok(2),
                        other => Err(self.invalid(
                            "controller.task",
                            format!("unknown axis `{other}`; axes are x, y, z"),
                        )),
                    })
                    .collect()
            }
        }
    }

    #[allow(clippy::type_complexity)]
    fn references(
        &self,
        raw: &RawReference,
        law: Law,
        dof: usize,
        robot_has: &str,
        task_axes: &[usize],
        constraint: &ConstraintSpec,
    ) -> Result<(Vec<Signal>, Vec<Signal>), Error> {
        if law.is_task_space() {
            if raw.joints.is_some() {
                return Err(self.invalid("reference.joints", "a task law follows reference.task"));
            }
            let task = raw.task.as_ref().ok_or_else(|| {
                self.invalid("reference.task", "missing: one signal per task axis")
            })?;
            let signals =
                self.signals("reference.task", task, task_axes.len(), "controller.task")?;
            if signals.contains(&Signal::Solve) {
                return Err(
                    self.invalid("reference.task", "`solve` applies to joint references only")
                );
            }
            return Ok((vec![], signals));
        }
        if raw.task.is_some() {
            return Err(self.invalid("reference.task", "a joint law follows reference.joints"));
        }
        let joints = match &raw.joints {
            Some(j) => self.signals("reference.joints", j, dof, robot_has)?,
            None => {
                return Err(self.invalid(
                    "reference.joints",
                    format!("missing: `{}` follows one signal per joint", law.name()),
                ))
            }
        };
        let solved = joints.iter().filter(|s| **s == Signal::Solve).count();
        let one_row = matches!(
            constraint,
            ConstraintSpec::Plane { .. } | ConstraintSpec::Joint { .. }
        );
        if solved > 1 || (solved == 1 && !one_row) {
            return Err(self.invalid(
                "reference.joints",
                "`solve` needs a one-row constraint (plane or joint) and at most one solved joint",
            ));
        }
        if let ConstraintSpec::Joint { index, .. } = constraint {
            let solved_joint = joints.iter().position(|s| *s == Signal::Solve);
            if solved_joint.is_some_and(|j| j != *index) {
                return Err(self.invalid(
                    "reference.joints",
                    format!(
                        "with joint {} held, `solve` can only stand for joint {}",
                        index + 1,
                        index + 1
                    ),
                ));
            }
        }
        Ok((joints, vec![]))
    }

    fn force(
        &self,
        raw: Option<&RawForce>,
        law: Law,
        dof: usize,
        constraint: &ConstraintSpec,
    ) -> Result<Option<ForceSpec>, Error> {
        let rows = match constraint {
            ConstraintSpec::None => 0,
            ConstraintSpec::Point(_) => 3,
            _ => 1,
        };
        let Some(raw) = raw else {
            if law.controls_force() {
                return Err(self.invalid(
                    "force",
                    format!(
                        "`{}` controls a contact force: give force.lambda or force.joint",
                        law.name()
                    ),
                ));
            }
            return Ok(None);
        };
        if !law.controls_force() {
            return Err(self.invalid(
                "force",
                format!("`{}` does not control a force", law.name()),
            ));
        }
        if rows == 0 {
            return Err(self.invalid("force", "a force law needs a constraint"));
        }
        match (&raw.lambda, &raw.joint) {
            (Some(l), None) => Ok(Some(ForceSpec::Lambda(self.numbers(
                "force.lambda",
                l,
                rows,
                "the constraint",
            )?))),
            (None, Some(j)) if law != Law::TaskHybrid => Ok(Some(ForceSpec::Joint(self.numbers(
                "force.joint",
                j,
                dof,
                "the robot",
            )?))),
            (None, Some(_)) => Err(self.invalid(
                "force.joint",
                "task_hybrid takes the force in constraint coordinates: force.lambda",
            )),
            _ => Err(self.invalid(
                "force",
                "give exactly one of lambda (constraint coordinates) or joint (N m per joint)",
            )),
        }
    }
}
