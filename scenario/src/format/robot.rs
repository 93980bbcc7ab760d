//! The scenario's `robot:` and `model:` fields: a bundled robot by name, a
//! robot file by its path (relative to the scenario's folder), or, for the
//! controller's model, the base parameters an identification wrote. The
//! files are parsed here, for their joints; they are compiled when the run
//! starts ([`crate::models`]).

use super::raw::{RawPerJoint, RawRobot, RawRobotSpec, RawScale};
use super::types::{ModelScale, ModelSource, RobotSource};
use crate::error::{Error, ErrorKind};
use projdyn_input::source;
use serde::Deserialize;
use std::path::Path;

/// The scenario's number reader (a number or an expression in `pi`), by field.
pub(super) type Number<'a> = dyn Fn(&str, &projdyn_input::Scalar) -> Result<f64, Error> + 'a;

/// A robot found: where from, and its joints.
pub(super) struct Resolved {
    pub(super) source: RobotSource,
    pub(super) joints: Vec<String>,
}

/// The plant of the scenario `file` (in `folder`), `robot:`.
pub(super) fn plant(raw: &RawRobot, file: &str, folder: &Path) -> Result<Resolved, Error> {
    let (name, tip) = match raw {
        RawRobot::Name(name) => (name.as_str(), None),
        RawRobot::Spec(spec) => plain_file(spec, file, "robot")?,
    };
    resolve(name, tip, file, folder, "robot")
}

/// The controller's model, `model:` (the plant's own without one).
pub(super) fn model(
    raw: Option<&RawRobot>,
    plant: &Resolved,
    file: &str,
    folder: &Path,
    number: &Number,
) -> Result<ModelSource, Error> {
    let (name, tip) = match raw {
        None => return Ok(ModelSource::Plant),
        Some(RawRobot::Spec(RawRobotSpec {
            identified: Some(identified),
            file: None,
            tip: None,
            scale: None,
        })) => return identified_model(identified, file, folder),
        Some(RawRobot::Spec(RawRobotSpec {
            scale: Some(scale),
            file: None,
            tip: None,
            identified: None,
        })) => return scaled_model(scale, plant.joints.len(), file, number),
        Some(RawRobot::Name(name)) => (name.as_str(), None),
        Some(RawRobot::Spec(spec)) => plain_file(spec, file, "model")?,
    };
    let model = resolve(name, tip, file, folder, "model")?;
    if model.joints.len() != plant.joints.len() {
        return Err(Error::invalid(
            file,
            "model",
            format!(
                "{} has {} joints, the plant {} has {}; a controller's model needs as many as the plant",
                model.source.label(),
                model.joints.len(),
                plant.source.label(),
                plant.joints.len()
            ),
        ));
    }
    Ok(ModelSource::Robot(model.source))
}

/// `{file, tip}`: a robot file and its tip (no `identified`).
fn plain_file<'a>(
    spec: &'a RawRobotSpec,
    file: &str,
    field: &str,
) -> Result<(&'a str, Option<&'a str>), Error> {
    let valid = if field == "model" {
        "`model: {file: robot.urdf, tip: link}`, `model: {identified: identified.yaml}` or `model: {scale: {mass: 1.1}}`"
    } else {
        "`robot: {file: robot.urdf, tip: link}` (an identified model is the controller's: `model:`)"
    };
    if spec.scale.is_some() {
        let what = if field == "model" {
            "scales the plant's own parameters, so it takes no file, tip or identified parameters beside it"
        } else {
            "takes no scale (a scaled model is the controller's: `model: {scale: ...}`)"
        };
        return Err(Error::invalid(
            file,
            field,
            format!("{what}; write {valid}"),
        ));
    }
    match (&spec.file, &spec.identified) {
        (Some(path), None) => Ok((path.as_str(), spec.tip.as_deref())),
        (file_given, identified) => {
            let what = match (file_given, identified) {
                (Some(_), Some(_)) if field == "model" => {
                    "gives both a robot file and identified parameters (`identified` replaces the plant's own; a file is another robot)"
                }
                (_, Some(_)) => "takes no identified parameters",
                _ => "names no robot file",
            };
            Err(Error::invalid(
                file,
                field,
                format!("{what}; write {valid}"),
            ))
        }
    }
}

/// A bundled robot's name, or a file (relative to `folder`).
fn resolve(
    name: &str,
    tip: Option<&str>,
    file: &str,
    folder: &Path,
    field: &str,
) -> Result<Resolved, Error> {
    let path = folder.join(name);
    let bundled = projdyn_robots::ROBOTS.contains(&name);
    let names_a_file = projdyn_jit::names_a_robot_file(name, &path);
    if bundled && tip.is_none() && !names_a_file {
        return Ok(Resolved {
            source: RobotSource::Bundled(name.to_string()),
            joints: bundled_joint_names(name),
        });
    }
    if bundled && !names_a_file {
        return Err(Error::invalid(
            file,
            field,
            format!(
                "`{name}` is a bundled robot, and a tip is for a URDF file; write `{field}: {name}` for its tool as its file sets it, or `{field}: {{file: path/to/robot.urdf, tip: link}}`"
            ),
        ));
    }
    if !names_a_file {
        return Err(Error::invalid(
            file,
            field,
            format!(
                "unknown robot `{name}`; bundled robots: {}; or a robot file's path (.yaml or .urdf, relative to the scenario's folder)",
                projdyn_robots::ROBOTS.join(", ")
            ),
        ));
    }
    if !path.is_file() {
        // Located at the scenario's field: the file named is not there to point at.
        return Err(Error::invalid(
            file,
            field,
            format!(
                "names the robot file `{}`, which is not a file",
                beside(file, name)
            ),
        ));
    }
    let loaded = projdyn_codegen::parse::load_chain(&path, &beside(file, name), tip)
        // The robot file's own location (file:line:col, joint, field).
        .map_err(|e| Error::from(projdyn_input::Error::from(e)))?;
    Ok(Resolved {
        joints: loaded.chain.bodies.iter().map(|b| b.name.clone()).collect(),
        source: RobotSource::File {
            display: name.to_string(),
            chain: std::sync::Arc::new(loaded.chain),
            warnings: loaded.warnings.iter().map(ToString::to_string).collect(),
        },
    })
}

/// `model: {scale: {...}}`: factors on the plant's parameters, each one
/// number or one per joint; mass > 0, the others >= 0, all finite.
fn scaled_model(
    raw: &RawScale,
    joints: usize,
    file: &str,
    number: &Number,
) -> Result<ModelSource, Error> {
    let mut parts = vec![];
    let mut factors = |name: &str, value: &Option<RawPerJoint>, positive: bool| {
        let field = format!("model.scale.{name}");
        let invalid = |message: String| Error::invalid(file, &field, message);
        let values: Vec<f64> = match value {
            None => return Ok(vec![1.0; joints]),
            Some(RawPerJoint::All(s)) => vec![number(&field, s)?; joints],
            Some(RawPerJoint::Each(list)) => {
                if list.len() != joints {
                    return Err(invalid(format!(
                        "has {} values; give one number for every joint or one per joint ({joints})",
                        list.len()
                    )));
                }
                list.iter()
                    .map(|s| number(&field, s))
                    .collect::<Result<_, _>>()?
            }
        };
        if let Some((i, v)) = values
            .iter()
            .enumerate()
            .find(|(_, v)| !v.is_finite() || **v < 0.0 || (positive && **v == 0.0))
        {
            let bound = if positive { "> 0" } else { ">= 0" };
            return Err(invalid(format!(
                "joint {}: {v} is not a factor; it must be finite and {bound}",
                i + 1
            )));
        }
        let shown = if values.iter().all(|v| *v == values[0]) {
            format!("{}", values[0])
        } else {
            "per joint".to_string()
        };
        if value.is_some() {
            parts.push(format!("{name} {shown}"));
        }
        Ok(values)
    };
    let scale = ModelScale {
        mass: factors("mass", &raw.mass, true)?,
        inertia: factors("inertia", &raw.inertia, false)?,
        friction: factors("friction", &raw.friction, false)?,
        armature: factors("armature", &raw.armature, false)?,
    };
    Ok(ModelSource::Scaled {
        label: format!("scaled ({})", parts.join(", ")),
        scale,
    })
}

/// A file the scenario `file` names, as messages show it: beside the
/// scenario as the user named that (an absolute path stays whole).
fn beside(file: &str, name: &str) -> String {
    Path::new(file)
        .parent()
        .unwrap_or(Path::new(""))
        .join(name)
        .display()
        .to_string()
}

/// A bundled robot's joint names.
fn bundled_joint_names(robot: &str) -> Vec<String> {
    macro_rules! names {
        ($module:ident, $type:ident, $file:literal) => {
            if robot == stringify!($module) {
                return projdyn_robots::$module::JOINT_NAMES
                    .iter()
                    .map(|n| n.to_string())
                    .collect();
            }
        };
    }
    projdyn_robots::for_each_robot!(names);
    vec![]
}

/// What `projdyn identify` writes (`identified.yaml`), the part read here.
#[derive(Deserialize)]
struct IdentifiedFile {
    base_parameters: Vec<IdentifiedParameter>,
}

#[derive(Deserialize)]
struct IdentifiedParameter {
    name: String,
    value: f64,
}

/// `model: {identified: identified.yaml}`: the base parameters, by name.
fn identified_model(name: &str, file: &str, folder: &Path) -> Result<ModelSource, Error> {
    let path = folder.join(name);
    let shown = beside(file, name);
    let text = source::read_text(&path, source::MAX_YAML_BYTES).map_err(|reason| {
        Error::invalid(file, "model.identified", format!("`{shown}`: {reason}"))
    })?;
    let parsed: IdentifiedFile = source::from_yaml(&text).map_err(|(line_col, message)| Error {
        location: projdyn_input::Location {
            file: shown.clone(),
            line_col,
            ..projdyn_input::Location::default()
        },
        kind: ErrorKind::Yaml(format!(
            "{message} (model.identified of {file} names the identified.yaml `projdyn identify` writes)"
        )),
    })?;
    if let Some(p) = parsed.base_parameters.iter().find(|p| !p.value.is_finite()) {
        return Err(Error::invalid(
            &shown,
            "base_parameters",
            format!("{} is {}; every value must be finite", p.name, p.value),
        ));
    }
    Ok(ModelSource::Identified {
        display: name.to_string(),
        base: parsed
            .base_parameters
            .into_iter()
            .map(|p| (p.name, p.value))
            .collect(),
    })
}
