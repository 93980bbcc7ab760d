//! The scenario YAML as serde reads it: every field optional where the
//! format allows, unknown fields refused, numbers as written ([`Scalar`]).

use projdyn_input::Scalar;
use serde::de::{self, Deserializer, Visitor};
use serde::Deserialize;
use std::fmt;

/// One component of a reference: a constant, `A sin(w t + phase) + offset`,
/// `solve` (a joint set so the reference satisfies a one-row constraint) or
/// `start` (the joint's value at the start, held).
#[derive(Clone, Debug, PartialEq)]
pub(super) enum RawSignal {
    Map(Box<RawSignalMap>),
    Scalar(Scalar),
}

impl<'de> Deserialize<'de> for RawSignal {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct SignalVisitor;
        impl<'de> Visitor<'de> for SignalVisitor {
            type Value = RawSignal;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str(
                    "a number, an expression, `solve`, `start`, {amplitude, omega, offset, phase} or {move, duration, from, at, profile}",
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
                // Deserialised as the struct, so an unknown key is named;
                // keys of a sine and a move mixed are refused here too, so
                // the error has the map's line and column.
                let map = RawSignalMap::deserialize(de::value::MapAccessDeserializer::new(map))?;
                match map.mixed_keys() {
                    Some(message) => Err(de::Error::custom(message)),
                    None => Ok(RawSignal::Map(Box::new(map))),
                }
            }
        }
        deserializer.deserialize_any(SignalVisitor)
    }
}

/// A point: three numbers, or `start`.
#[derive(Clone, Debug, PartialEq)]
pub(super) enum RawPoint {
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

/// A signal written as a map: a sine (`amplitude`, `omega`, `offset`,
/// `phase`) or a move (`move`, `duration`, `from`, `at`, `profile`); which
/// keys go together is checked in validation, naming the field.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawSignalMap {
    #[serde(default)]
    pub(super) amplitude: Option<Scalar>,
    #[serde(default)]
    pub(super) omega: Option<Scalar>,
    #[serde(default)]
    pub(super) offset: Option<Scalar>,
    #[serde(default)]
    pub(super) phase: Option<Scalar>,
    #[serde(default, rename = "move")]
    pub(super) to: Option<RawPerJoint>,
    #[serde(default)]
    pub(super) duration: Option<RawPerJoint>,
    #[serde(default)]
    pub(super) from: Option<Scalar>,
    #[serde(default)]
    pub(super) at: Option<Scalar>,
    #[serde(default)]
    pub(super) profile: Option<String>,
}

impl RawSignalMap {
    /// What is wrong with the keys given together, if anything: a move's
    /// keys beside a sine's, or a sine without its amplitude or omega.
    fn mixed_keys(&self) -> Option<String> {
        let sine = [
            ("amplitude", self.amplitude.is_some()),
            ("omega", self.omega.is_some()),
            ("offset", self.offset.is_some()),
            ("phase", self.phase.is_some()),
        ];
        let moving = [
            ("duration", self.duration.is_some()),
            ("from", self.from.is_some()),
            ("at", self.at.is_some()),
            ("profile", self.profile.is_some()),
        ];
        let first =
            |keys: &[(&'static str, bool)]| keys.iter().find(|(_, given)| *given).map(|(k, _)| *k);
        if self.to.is_some() {
            return first(&sine).map(|key| {
                format!("`{key}` is a sine's; a move is {{move, duration, from, at, profile}}")
            });
        }
        if let Some(key) = first(&moving) {
            return Some(format!(
                "`{key}` is a move's, and a move needs `move: [via points..., target]`; a sine is {{amplitude, omega, offset, phase}}"
            ));
        }
        let missing = match (&self.amplitude, &self.omega) {
            (None, _) => "amplitude",
            (_, None) => "omega",
            _ => return None,
        };
        Some(format!(
            "a sine needs `{missing}`: {{amplitude, omega, offset, phase}} is amplitude sin(omega t + phase) + offset; a move is {{move, duration, from, at, profile}}"
        ))
    }
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawScenario {
    #[serde(default)]
    pub(super) description: String,
    #[serde(default)]
    pub(super) angles: Option<String>,
    pub(super) robot: RawRobot,
    #[serde(default)]
    pub(super) model: Option<RawRobot>,
    #[serde(default)]
    pub(super) constraint: Option<RawConstraint>,
    #[serde(default)]
    pub(super) passive: Vec<usize>,
    pub(super) controller: RawController,
    #[serde(default)]
    pub(super) initial: Option<RawInitial>,
    #[serde(default)]
    pub(super) reference: RawReference,
    #[serde(default)]
    pub(super) force: Option<RawForce>,
    pub(super) duration: Scalar,
    #[serde(default)]
    pub(super) dt: Option<Scalar>,
    #[serde(default)]
    pub(super) settle: Option<Scalar>,
    #[serde(default)]
    pub(super) output_dt: Option<Scalar>,
    #[serde(default)]
    pub(super) saturation: Option<RawSaturation>,
    #[serde(default)]
    pub(super) noise: Option<RawNoise>,
    #[serde(default)]
    pub(super) plant: Option<RawPlant>,
    #[serde(default)]
    pub(super) expect: RawExpect,
    #[serde(default)]
    pub(super) thesis: Option<RawThesis>,
}

/// A robot: a bundled robot's name or a robot file's path, or a mapping
/// with the file and its URDF tip, or (a controller's model only) the
/// base parameters `projdyn identify` wrote.
#[derive(Debug, Deserialize)]
#[serde(untagged)]
pub(super) enum RawRobot {
    Name(String),
    Spec(RawRobotSpec),
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawRobotSpec {
    #[serde(default)]
    pub(super) file: Option<String>,
    #[serde(default)]
    pub(super) tip: Option<String>,
    #[serde(default)]
    pub(super) identified: Option<String>,
    #[serde(default)]
    pub(super) scale: Option<RawScale>,
}

/// The plant's parameters scaled for the controller's model: each a
/// number for every link, or one per joint.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawScale {
    #[serde(default)]
    pub(super) mass: Option<RawPerJoint>,
    #[serde(default)]
    pub(super) inertia: Option<RawPerJoint>,
    #[serde(default)]
    pub(super) friction: Option<RawPerJoint>,
    #[serde(default)]
    pub(super) armature: Option<RawPerJoint>,
}

/// What the thesis reports: its words, or its words and its numbers.
#[derive(Debug, Deserialize)]
#[serde(untagged)]
pub(super) enum RawThesis {
    Text(String),
    Numbers(RawThesisNumbers),
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawThesisNumbers {
    pub(super) reports: String,
    #[serde(default)]
    pub(super) compare: Vec<RawComparison>,
}

/// One number of the thesis beside the same metric of the run.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawComparison {
    pub(super) metric: String,
    pub(super) axis: String,
    pub(super) value: Scalar,
    #[serde(default)]
    pub(super) upper_bound: bool,
    #[serde(default)]
    pub(super) factor: Option<Scalar>,
    #[serde(default)]
    pub(super) differs: bool,
    #[serde(default)]
    pub(super) why: Option<String>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawConstraint {
    #[serde(default)]
    pub(super) plane: Option<RawPlane>,
    #[serde(default)]
    pub(super) point: Option<RawPoint>,
    #[serde(default)]
    pub(super) joint: Option<RawJoint>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawPlane {
    pub(super) normal: Vec<Scalar>,
    pub(super) offset: Scalar,
    #[serde(default)]
    pub(super) unilateral: bool,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawJoint {
    pub(super) index: usize,
    pub(super) value: Scalar,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawController {
    pub(super) law: String,
    #[serde(default)]
    pub(super) kp: Option<Scalar>,
    #[serde(default)]
    pub(super) kd: Option<Scalar>,
    #[serde(default)]
    pub(super) force_gain: Option<Scalar>,
    #[serde(default)]
    pub(super) task: Option<Vec<String>>,
    #[serde(default)]
    pub(super) inertia: Option<String>,
    #[serde(default)]
    pub(super) compensation: Option<String>,
    #[serde(default)]
    pub(super) posture: Option<RawPosture>,
    #[serde(default)]
    pub(super) integral: Option<RawIntegral>,
    #[serde(default)]
    pub(super) friction_compensation: Option<RawFrictionCompensation>,
}

/// `true`, `false`, or `{rest_band: speed}`.
#[derive(Debug, Deserialize)]
#[serde(untagged)]
pub(super) enum RawFrictionCompensation {
    Flag(bool),
    Band(RawRestBand),
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawRestBand {
    pub(super) rest_band: Scalar,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawIntegral {
    pub(super) ki: Scalar,
    pub(super) limit: Scalar,
    #[serde(default)]
    pub(super) zone: Option<Scalar>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawPosture {
    pub(super) q: RawPoint,
    pub(super) kp: Scalar,
    pub(super) kd: Scalar,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawInitial {
    pub(super) q: Vec<Scalar>,
    #[serde(default)]
    pub(super) qd: Option<Vec<Scalar>>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawReference {
    #[serde(default)]
    pub(super) joints: Option<Vec<RawSignal>>,
    #[serde(default)]
    pub(super) task: Option<Vec<RawSignal>>,
    #[serde(default)]
    pub(super) orientation: Option<RawOrientation>,
    #[serde(default)]
    pub(super) trajectory: Option<RawTrajectory>,
}

/// A trajectory file: `file.csv`, or `{file: file.csv, periodic: true}`.
#[derive(Debug, Deserialize)]
#[serde(untagged)]
pub(super) enum RawTrajectory {
    File(String),
    Given(RawTrajectoryFile),
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawTrajectoryFile {
    pub(super) file: String,
    #[serde(default)]
    pub(super) periodic: bool,
}

/// `start`, or `{rpy: [roll, pitch, yaw]}`, or `{quaternion: [w, x, y, z]}`.
#[derive(Debug, Deserialize)]
#[serde(untagged)]
pub(super) enum RawOrientation {
    Named(String),
    Given(RawRotation),
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawRotation {
    #[serde(default)]
    pub(super) rpy: Option<Vec<Scalar>>,
    #[serde(default)]
    pub(super) quaternion: Option<Vec<Scalar>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawPlant {
    #[serde(default)]
    pub(super) friction: Option<RawPlantFriction>,
    #[serde(default)]
    pub(super) limits: Option<bool>,
    #[serde(default)]
    pub(super) contact: Option<RawContact>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawContact {
    pub(super) stiffness: Scalar,
    pub(super) damping: Scalar,
    #[serde(default)]
    pub(super) friction: Option<Scalar>,
}

/// `model`, `none`, or one `{viscous, coulomb, offset}` per joint.
#[derive(Debug, Deserialize)]
#[serde(untagged)]
pub(super) enum RawPlantFriction {
    Named(String),
    Joints(Vec<RawJointFriction>),
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawJointFriction {
    #[serde(default)]
    pub(super) viscous: Option<Scalar>,
    #[serde(default)]
    pub(super) coulomb: Option<Scalar>,
    #[serde(default)]
    pub(super) offset: Option<Scalar>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawForce {
    #[serde(default)]
    pub(super) lambda: Option<Vec<Scalar>>,
    #[serde(default)]
    pub(super) joint: Option<Vec<Scalar>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawSaturation {
    pub(super) torque_constant: Vec<Scalar>,
    #[serde(default)]
    pub(super) channel: Option<Scalar>,
    #[serde(default)]
    pub(super) total: Option<Scalar>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawNoise {
    #[serde(default)]
    pub(super) encoder: Option<Scalar>,
    #[serde(default)]
    pub(super) filter_wn: Option<Scalar>,
    #[serde(default)]
    pub(super) torque: Option<RawPerJoint>,
    #[serde(default)]
    pub(super) seed: u64,
}

/// One number for every joint, or one per joint (or per segment of a move).
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(untagged)]
pub(super) enum RawPerJoint {
    Each(Vec<Scalar>),
    All(Scalar),
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawExpect {
    #[serde(default, alias = "position_error")]
    pub(super) steady_error: Option<Scalar>,
    #[serde(default)]
    pub(super) max_error: Option<Scalar>,
    #[serde(default, alias = "force_error")]
    pub(super) steady_force_error: Option<Scalar>,
    #[serde(default, alias = "orientation_error")]
    pub(super) steady_orientation_error: Option<Scalar>,
    #[serde(default)]
    pub(super) refused: bool,
    #[serde(default)]
    pub(super) saturation: Option<Scalar>,
}
