//! The robots the CLI knows: the bundled ones, compiled in, by name; any
//! other robot file by its path, compiled at run time (projdyn-jit).

use projdyn_input::Error;

/// The bundled robots' names.
pub(crate) fn bundled_robots() -> Vec<&'static str> {
    let mut known = Vec::new();
    macro_rules! name {
        ($module:ident, $type:ident, $file:literal) => {
            known.push(stringify!($module));
        };
    }
    projdyn_robots::for_each_robot!(name);
    known
}

/// Ok for a bundled robot's name, else the error that lists them.
///
/// # Errors
/// An unknown robot (bad input).
pub(crate) fn ensure_bundled(robot: &str) -> Result<(), Error> {
    let known = bundled_robots();
    if known.contains(&robot) {
        return Ok(());
    }
    let message = format!("unknown robot; bundled robots: {}", known.join(", "));
    Err(Error::invalid(robot, "", message))
}

/// A `--tip` only where it means something: a `.urdf` file, whose chain
/// ends where the user says (robot YAML names its own, a bundled robot has
/// its tool).
///
/// # Errors
/// A tip for a bundled robot or a robot YAML file (it would be ignored).
pub(crate) fn check_tip(robot: &str, tip: Option<&str>) -> Result<(), Error> {
    let why = if is_robot_file(robot) {
        projdyn_jit::tip_refusal(robot.as_ref(), tip)
    } else {
        tip.map(|_| "a bundled robot has its tool")
    };
    match why {
        Some(why) => Err(Error::invalid(
            robot,
            "",
            format!("--tip is for a .urdf file; {why}"),
        )),
        None => Ok(()),
    }
}

/// Whether `robot` names a robot file rather than a bundled robot
/// ([`projdyn_jit::names_a_robot_file`], the path as given).
pub(crate) fn is_robot_file(robot: &str) -> bool {
    projdyn_jit::names_a_robot_file(robot, std::path::Path::new(robot))
}

/// The most joints a robot file may have for the commands that take its
/// joint count as a type (identify, excite): each count is one copy of
/// their code in the binary.
pub(crate) const MAX_LOADED_DOF: usize = projdyn_jit::MAX_TYPED_DOF;

/// The chain of the file a bundled robot was generated from, read (not
/// compiled): for what needs its bodies (a consistent fit written as a
/// robot file, link origins bounded).
///
/// # Errors
/// The file is not on this machine (the binary was built elsewhere), or
/// does not load.
pub(crate) fn bundled_chain(robot: &str) -> Result<projdyn_codegen::chain::Chain, Error> {
    let file = projdyn_robots::ROBOT_FILES
        .iter()
        .find(|(name, _)| *name == robot)
        .map(|(_, file)| *file)
        .unwrap_or_default();
    if !std::path::Path::new(file).is_file() {
        return Err(Error::invalid(
            robot,
            "",
            format!("the bundled robot's file ({file}) is not on this machine; name the robot file instead (path/to/{robot}.yaml)"),
        ));
    }
    let loaded =
        projdyn_codegen::parse::load_chain(file.as_ref(), file, None).map_err(Error::from)?;
    Ok(loaded.chain)
}

/// Says on standard error what `robot`'s file raised that is allowed (an
/// inertia that breaks the triangle inequality), as a build of it would.
pub(crate) fn warn_about(robot: &projdyn_jit::Robot) {
    for warning in robot.warnings() {
        eprintln!("warning: {warning}");
    }
}

/// A robot file loaded at run time (projdyn-jit), for a command.
pub(crate) fn load(
    robot: &str,
    tip: Option<&str>,
) -> Result<std::sync::Arc<projdyn_jit::Robot>, Error> {
    let options = projdyn_jit::LoadOptions {
        tip: tip.map(str::to_string),
        ..projdyn_jit::LoadOptions::default()
    };
    let loaded =
        projdyn_jit::Robot::load(robot.as_ref(), robot, &options).map_err(|e| match e {
            // The robot file's own location (file:line:col, joint, field), kept whole.
            projdyn_jit::Error::Robot(e) => Error::from(e),
            other => Error::invalid(robot, "", other.to_string()),
        })?;
    warn_about(&loaded);
    if loaded.dof() > MAX_LOADED_DOF {
        return Err(Error::invalid(
            robot,
            "",
            format!(
                "has {} joints; identify and excite take robot files of at most {MAX_LOADED_DOF}",
                loaded.dof()
            ),
        ));
    }
    Ok(std::sync::Arc::new(loaded))
}

/// A loaded robot of `N` joints as identification reads it: its model and
/// its base regressor, computed by its compiled code.
pub(crate) fn regressed<const N: usize>(
    robot: &std::sync::Arc<projdyn_jit::Robot>,
) -> Result<impl projdyn_ident::BaseRegressor<N> + projdyn_ident::PayloadRegressor<N>, Error> {
    projdyn_ident::regressor::loaded::<N>(robot)
        .map_err(|e| Error::invalid(robot.name(), "", e.to_string()))
}

/// Evaluates `$body` with `$model` the loaded robot `$robot` as a
/// `BaseRegressor<N>` and the constant `$n` its joint count (1 to
/// MAX_LOADED_DOF): `dispatch_loaded!(robot, model, N => f::<_, N>(&model))`.
macro_rules! dispatch_loaded {
    ($robot:expr, $model:ident, $n:ident => $body:expr) => {{
        let robot = $robot;
        projdyn_jit::with_joint_count!(robot.dof(), $n => {
            let $model = crate::robots::regressed::<$n>(&robot)?;
            $body
        }, _ => unreachable!("load() refuses robot files of more joints"))
    }};
}
pub(crate) use dispatch_loaded;
