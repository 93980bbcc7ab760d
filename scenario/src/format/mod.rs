//! The scenario file format (`scenarios/README.md` documents it for users):
//!
//! ```text
//! text --raw (serde: syntax, types, unknown fields)--> RawScenario --validate--> Scenario
//! ```
//!
//! Number fields take a number or an expression in `pi` (`pi/3`, `-2*pi/3`).

mod raw;
mod robot;
mod types;
mod validate;

pub use types::*;

use crate::error::{Error, ErrorKind, Location};
use projdyn_input::source;
use raw::RawScenario;
use std::path::Path;
use validate::Validator;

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
    let folder = path.parent().unwrap_or(Path::new(""));
    parse_in(&text, display, &name, folder)
}

/// Parses and validates scenario text; a trajectory file it names is read
/// relative to `file`'s folder.
///
/// # Errors
/// As [`load`].
pub fn parse(text: &str, file: &str, name: &str) -> Result<Scenario, Error> {
    let folder = Path::new(file).parent().unwrap_or(Path::new(""));
    parse_in(text, file, name, folder)
}

/// The forms a field takes, for serde's "data did not match any variant
/// of untagged enum RawX" (the format's internal type names).
const FORMS: [(&str, &str); 7] = [
    ("RawRobot", "`robot:` and `model:` take a bundled robot's name, a robot file's path or {file: robot.urdf, tip: link} (model: also {identified: identified.yaml} or {scale: {mass, inertia, friction, armature}})"),
    ("RawTrajectory", "`trajectory` takes a CSV file's path or {file: path, periodic: true}"),
    ("RawOrientation", "`orientation` takes `start`, {rpy: [roll, pitch, yaw]} or {quaternion: [w, x, y, z]}"),
    ("RawPlantFriction", "`friction` takes `model`, `none` or one {viscous, coulomb, offset} per joint"),
    ("RawThesis", "`thesis` takes text, or {reports: text, compare: [...]}"),
    ("RawFrictionCompensation", "`friction_compensation` takes true, false or {rest_band: speed}"),
    ("RawPerJoint", "takes one number, or a list of numbers (one per joint, or a move's points and durations)"),
];

/// A YAML message without the format's internal type names.
fn in_the_files_words(message: &str) -> String {
    for (raw, forms) in FORMS {
        let serde = format!("data did not match any variant of untagged enum {raw}");
        if message.contains(&serde) {
            return message.replace(&serde, forms);
        }
    }
    message.to_string()
}

/// As [`parse`], trajectory files read relative to `folder`.
fn parse_in(text: &str, file: &str, name: &str, folder: &Path) -> Result<Scenario, Error> {
    let raw: RawScenario = source::from_yaml(text).map_err(|(line_col, message)| Error {
        location: Location {
            file: file.to_string(),
            line_col,
            ..Location::default()
        },
        kind: ErrorKind::Yaml(in_the_files_words(&message)),
    })?;
    let plant = robot::plant(&raw.robot, file, folder)?;
    let validator = Validator {
        file,
        folder,
        joints: &plant.joints,
    };
    let number = |field: &str, scalar: &projdyn_input::Scalar| validator.number(field, scalar);
    let model = robot::model(raw.model.as_ref(), &plant, file, folder, &number)?;
    validator.scenario(raw, name, plant.source, model)
}
