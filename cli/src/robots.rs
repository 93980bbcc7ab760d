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

/// Whether `robot` names a robot file rather than a bundled robot: it has
/// a folder or a robot file's extension, or is a file that exists.
pub(crate) fn is_robot_file(robot: &str) -> bool {
    let path = std::path::Path::new(robot);
    robot.contains('/')
        || robot.contains(std::path::MAIN_SEPARATOR)
        || path
            .extension()
            .is_some_and(|e| e == "yaml" || e == "yml" || e == "urdf")
        || path.is_file()
}
