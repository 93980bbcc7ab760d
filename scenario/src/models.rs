//! The robots of a run, compiled in memory (projdyn-jit) where the
//! generated code does not have them: a plant from a robot file, and the
//! controller's model when the scenario gives it one of its own (another
//! file, or identified base parameters on the plant's file).
//!
//! ```text
//! plant:       bundled -> generated code        file -> compiled
//! controller:  none -> the plant itself         file -> compiled
//!              identified -> the plant's file, its parameters replaced (Robot::with_base_parameters)
//!              scale -> the plant's file, its links' mass, inertia, friction, armature scaled
//! ```

use crate::error::Error;
use crate::format::{ModelScale, ModelSource, RobotSource, Scenario};
use projdyn_codegen::chain::Chain;
use projdyn_jit::{Function, LoadOptions, Robot};
use std::path::Path;
use std::sync::Arc;

/// What the simulator and the controllers call: every function but the
/// derivatives and the regressors (their stages are the long ones to
/// derive and compile).
fn run_functions() -> Vec<Function> {
    Function::ALL
        .into_iter()
        .filter(|f| {
            let stages = f.stages();
            !(stages.inverse_derivatives || stages.forward_derivatives || stages.parameters)
        })
        .collect()
}

/// The plant compiled from its file; `None` for a bundled robot, which
/// runs its generated code.
///
/// # Errors
/// A robot file that does not load or compile (`robot`).
pub(crate) fn plant(s: &Scenario) -> Result<Option<Arc<Robot>>, Error> {
    match &s.robot {
        RobotSource::Bundled(_) => Ok(None),
        file => compile(s, file, "robot").map(Some),
    }
}

/// The controller's model compiled; `None` when it is the plant's own.
///
/// # Errors
/// A file that does not load or compile; base parameters that are not
/// the plant's (their names, their count), or that make no robot (`model`).
pub(crate) fn controller(
    s: &Scenario,
    plant: Option<&Arc<Robot>>,
) -> Result<Option<Arc<Robot>>, Error> {
    match &s.model {
        ModelSource::Plant => Ok(None),
        ModelSource::Robot(robot) => compile(s, robot, "model").map(Some),
        ModelSource::Identified { display, base } => {
            let plant = match plant {
                Some(plant) => plant.clone(),
                None => compile(s, &s.robot, "model")?,
            };
            identified(&plant, display, base, s).map(|r| Some(Arc::new(r)))
        }
        ModelSource::Scaled { scale, .. } => {
            let (chain, display) = chain_of(s, &s.robot, "model")?;
            compile_chain(scaled(chain, scale), &display, s, "model").map(Some)
        }
    }
}

/// `chain` with each link's mass, rotational inertia, friction and
/// armature multiplied by its factor (the centres of mass stay).
fn scaled(mut chain: Chain, scale: &ModelScale) -> Chain {
    for (i, body) in chain.bodies.iter_mut().enumerate() {
        let factor = |f: &[f64]| f.get(i).copied().unwrap_or(1.0);
        body.inertia.mass *= factor(&scale.mass);
        for row in &mut body.inertia.about_com {
            for value in row {
                *value *= factor(&scale.inertia);
            }
        }
        body.actuator.armature *= factor(&scale.armature);
        let friction = &mut body.actuator.friction;
        friction.viscous *= factor(&scale.friction);
        friction.coulomb *= factor(&scale.friction);
        friction.offset *= factor(&scale.friction);
    }
    chain
}

/// `plant` with the base parameters `base`, checked against its own names.
fn identified(
    plant: &Robot,
    display: &str,
    base: &[(String, f64)],
    s: &Scenario,
) -> Result<Robot, Error> {
    let expected = plant.base_parameter_names();
    let invalid = |message: String| Error::invalid(&s.file, "model.identified", message);
    if base.len() != expected.len() {
        return Err(invalid(format!(
            "{display} has {} base parameters, the plant {} has {}: identified for another robot?",
            base.len(),
            s.robot.label(),
            expected.len()
        )));
    }
    if let Some(((name, _), want)) = base
        .iter()
        .zip(expected)
        .find(|((name, _), want)| name != *want)
    {
        return Err(invalid(format!(
            "{display} names the base parameter `{name}` where the plant {} has `{want}`: identified for another robot?",
            s.robot.label()
        )));
    }
    let values: Vec<f64> = base.iter().map(|(_, v)| *v).collect();
    plant
        .with_base_parameters(&values)
        .map_err(|e| invalid(format!("{display}: {e}")))
}

/// A robot compiled with the functions a run calls.
fn compile(s: &Scenario, robot: &RobotSource, field: &str) -> Result<Arc<Robot>, Error> {
    let (chain, display) = chain_of(s, robot, field)?;
    compile_chain(chain, &display, s, field)
}

/// The chain of `robot`: read when the scenario was loaded (a file), or
/// from the file a bundled robot was generated from; and how to name it.
fn chain_of(s: &Scenario, robot: &RobotSource, field: &str) -> Result<(Chain, String), Error> {
    match robot {
        RobotSource::File { chain, display, .. } => Ok((Chain::clone(chain), display.clone())),
        RobotSource::Bundled(name) => {
            let file = projdyn_robots::ROBOT_FILES
                .iter()
                .find(|(n, _)| n == name)
                .map(|(_, f)| Path::new(f).to_path_buf())
                .unwrap_or_default();
            if !file.is_file() {
                return Err(Error::invalid(
                    &s.file,
                    field,
                    format!(
                        "the bundled robot {name}'s file ({}) is not on this machine, and rebuilding its model needs it; name the robot file instead (`robot: path/to/{name}.yaml`)",
                        file.display()
                    ),
                ));
            }
            let display = file.display().to_string();
            let loaded = projdyn_codegen::parse::load_chain(&file, &display, None)
                .map_err(|e| Error::from(projdyn_input::Error::from(e)))?;
            Ok((loaded.chain, display))
        }
    }
}

/// `chain` compiled with the functions a run calls.
fn compile_chain(
    chain: Chain,
    display: &str,
    s: &Scenario,
    field: &str,
) -> Result<Arc<Robot>, Error> {
    let options = LoadOptions {
        functions: run_functions(),
        ..LoadOptions::default()
    };
    let loaded = Robot::from_chain(chain, &options).map_err(|e| match e {
        // The robot file's own location (file:line:col, joint, field), kept whole.
        projdyn_jit::Error::Robot(e) => Error::from(projdyn_input::Error::from(e)),
        other => Error::invalid(&s.file, field, format!("{display}: {other}")),
    })?;
    Ok(Arc::new(loaded))
}
