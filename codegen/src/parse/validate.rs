//! Physical and naming checks on an evaluated robot.

use super::{Actuator, Error, ErrorKind, Limits, Location, Robot, Warning};
use nalgebra::{Matrix3, SymmetricEigen};

/// Rust keywords that cannot name a module or joint.
const KEYWORDS: &[&str] = &[
    "as", "async", "await", "break", "const", "continue", "crate", "dyn", "else", "enum", "extern",
    "false", "fn", "for", "gen", "if", "impl", "in", "let", "loop", "match", "mod", "move", "mut",
    "pub", "ref", "return", "self", "Self", "static", "struct", "super", "trait", "true", "type",
    "unsafe", "use", "where", "while", "abstract", "become", "box", "do", "final", "macro",
    "override", "priv", "try", "typeof", "unsized", "virtual", "yield", "pi",
];

/// Checks that `name` is a valid Rust identifier (and not `pi`, which expressions reserve).
pub(crate) fn check_identifier(name: &str) -> Result<(), ErrorKind> {
    let invalid = |reason: &str| ErrorKind::InvalidName {
        name: name.chars().take(MAX_NAME_LENGTH).collect(),
        reason: reason.to_string(),
    };
    if name.len() > MAX_NAME_LENGTH {
        return Err(invalid(&format!(
            "it is {} bytes long, past {MAX_NAME_LENGTH} (the name is shown cut there)",
            name.len()
        )));
    }
    let mut chars = name.chars();
    match chars.next() {
        None => return Err(invalid("it is empty")),
        Some(c) if !(c.is_ascii_alphabetic() || c == '_') => {
            return Err(invalid("it must start with a letter or `_`"))
        }
        _ => {}
    }
    if !chars.all(|c| c.is_ascii_alphanumeric() || c == '_') {
        return Err(invalid("use only ASCII letters, digits and `_`"));
    }
    if name == "_" || KEYWORDS.contains(&name) {
        return Err(invalid("it is a reserved word"));
    }
    Ok(())
}

/// The longest robot or joint name (bytes): a name is an identifier or a
/// label, and a long one costs the emitter and every message its length
/// many times over (a 15 MB URDF robot name took 3.2 GB).
pub(crate) const MAX_NAME_LENGTH: usize = 128;

/// Crates a generated module refers to by path: a robot module of that name
/// would shadow them.
const CRATE_NAMES: [&str; 5] = ["projdyn", "nalgebra", "std", "core", "alloc"];

/// Checks a robot name: an identifier, snake_case, not a crate the generated code names.
pub(crate) fn check_robot_name(name: &str) -> Result<(), ErrorKind> {
    check_identifier(name)?;
    let invalid = |reason: &str| ErrorKind::InvalidName {
        name: name.to_string(),
        reason: reason.to_string(),
    };
    if name.chars().any(|c| c.is_ascii_uppercase()) {
        return Err(invalid(
            "a robot name is snake_case (lowercase letters, digits and `_`)",
        ));
    }
    if CRATE_NAMES.contains(&name) {
        return Err(invalid("it is the name of a crate the generated code uses"));
    }
    Ok(())
}

/// Checks a joint's actuator and limits; the error names the field.
pub(crate) fn check_joint_data(
    actuator: &Actuator,
    limits: &Limits,
) -> Result<(), (&'static str, ErrorKind)> {
    check_coefficient_signs(actuator)?;
    check_joint_limits(actuator, limits)
}

/// Armature and friction coefficients not negative: physics, which an
/// identified model's parameters need not respect.
pub(crate) fn check_coefficient_signs(
    actuator: &Actuator,
) -> Result<(), (&'static str, ErrorKind)> {
    let friction = &actuator.friction;
    for (field, value) in [
        ("armature", actuator.armature),
        ("friction.viscous", friction.viscous),
        ("friction.coulomb", friction.coulomb),
    ] {
        if value < 0.0 {
            return Err((field, ErrorKind::NegativeCoefficient { value }));
        }
    }
    Ok(())
}

/// Limits ordered and positive, and every number of the joint's motor and
/// limits within its range.
pub(crate) fn check_joint_limits(
    actuator: &Actuator,
    limits: &Limits,
) -> Result<(), (&'static str, ErrorKind)> {
    if let (Some(lower), Some(upper)) = (limits.lower, limits.upper) {
        if lower > upper {
            return Err(("limits", ErrorKind::InvertedLimits { lower, upper }));
        }
    }
    for (field, value) in [
        ("limits.velocity", limits.velocity),
        ("limits.effort", limits.effort),
    ] {
        if let Some(value) = value.filter(|v| *v <= 0.0) {
            return Err((field, ErrorKind::NonPositiveLimit { value }));
        }
    }
    check_joint_ranges(actuator, limits)
}

/// The ranges of a joint's motor and limits, the same in both forms (a
/// URDF's own values and a robot file's overrides of them).
fn check_joint_ranges(
    actuator: &Actuator,
    limits: &Limits,
) -> Result<(), (&'static str, ErrorKind)> {
    let friction = &actuator.friction;
    let coefficients = [
        ("armature", actuator.armature, "an armature", "kg m^2"),
        (
            "friction.viscous",
            friction.viscous,
            "a friction coefficient",
            "(SI)",
        ),
        (
            "friction.coulomb",
            friction.coulomb,
            "a friction coefficient",
            "(SI)",
        ),
        (
            "friction.offset",
            friction.offset,
            "a friction coefficient",
            "(SI)",
        ),
    ];
    for (field, value, what, unit) in coefficients {
        in_range(value, what, MAX_INERTIA, unit).map_err(|kind| (field, kind))?;
    }
    let bounds = [
        (
            "limits.lower",
            limits.lower,
            "a position limit",
            MAX_ANGLE,
            "rad or m",
        ),
        (
            "limits.upper",
            limits.upper,
            "a position limit",
            MAX_ANGLE,
            "rad or m",
        ),
        (
            "limits.velocity",
            limits.velocity,
            "a velocity limit",
            MAX_RATE_LIMIT,
            "rad/s or m/s",
        ),
        (
            "limits.effort",
            limits.effort,
            "an effort limit",
            MAX_RATE_LIMIT,
            "N m or N",
        ),
    ];
    for (field, value, what, limit, unit) in bounds {
        if let Some(value) = value {
            in_range(value, what, limit, unit).map_err(|kind| (field, kind))?;
        }
    }
    Ok(())
}

/// Largest relative violation of symmetry or the triangle inequality that counts as rounding.
const ROUNDING: f64 = 1e-12;

/// Validates names, masses, inertias and limits; returns the warnings.
pub(super) fn validate(robot: &Robot, file: &str) -> Result<Vec<Warning>, Error> {
    let at = |joint: Option<usize>, field: &str| Location {
        file: file.to_string(),
        joint: joint.map(|i| (i + 1, robot.joints[i].name.clone())),
        field: (!field.is_empty()).then(|| field.to_string()),
        ..Location::default()
    };
    let fail = |joint, field: &str, kind| Error {
        location: at(joint, field),
        kind,
    };
    check_robot_name(&robot.name).map_err(|kind| fail(None, "name", kind))?;
    if robot.joints.is_empty() {
        return Err(fail(None, "joints", ErrorKind::NoJoints));
    }
    let mut warnings = Vec::new();
    for (i, joint) in robot.joints.iter().enumerate() {
        check_identifier(&joint.name).map_err(|kind| fail(Some(i), "name", kind))?;
        if let Some(first) = robot.joints[..i].iter().position(|j| j.name == joint.name) {
            let kind = ErrorKind::DuplicateJoint {
                name: joint.name.clone(),
                first: first + 1,
            };
            return Err(fail(Some(i), "name", kind));
        }
        if joint.link.mass < 0.0 {
            let kind = ErrorKind::NegativeMass {
                mass: joint.link.mass,
            };
            return Err(fail(Some(i), "link.mass", kind));
        }
        if let Some(kind) = inertia_error(&joint.link.inertia) {
            return Err(fail(Some(i), "link.inertia", kind));
        }
        if let Some(kind) = triangle_violation(&joint.link.inertia) {
            if !joint.link.known_triangle_violation {
                warnings.push(Warning {
                    location: at(Some(i), "link.inertia"),
                    kind,
                });
            }
        }
        check_joint_data(&joint.actuator, &joint.limits.unwrap_or_default())
            .map_err(|(field, kind)| fail(Some(i), field, kind))?;
        check_ranges(joint).map_err(|(field, kind)| fail(Some(i), field, kind))?;
        for (field, kind) in unit_warnings(joint) {
            warnings.push(Warning {
                location: at(Some(i), field),
                kind,
            });
        }
    }
    if let Some(tool) = &robot.tool {
        for (field, value) in [("tool.a", tool.a), ("tool.d", tool.d)] {
            in_range(value, "a length", MAX_LENGTH, "m").map_err(|kind| fail(None, field, kind))?;
        }
        for (field, value) in [("tool.alpha", tool.alpha), ("tool.theta", tool.theta)] {
            in_range(value, "an angle", MAX_ANGLE, "rad")
                .map_err(|kind| fail(None, field, kind))?;
        }
    }
    for value in robot.gravity {
        in_range(value, "gravity", MAX_GRAVITY, "m/s^2")
            .map_err(|kind| fail(None, "gravity", kind))?;
    }
    Ok(warnings)
}

/// The largest length (m) a robot file may give: past it, products of the
/// generated code leave f64's range long before anything physical is meant.
pub(crate) const MAX_LENGTH: f64 = 1e6;
/// The largest angle (rad): past it an angle has no digits left below a turn.
pub(crate) const MAX_ANGLE: f64 = 1e6;
/// The largest mass (kg).
pub(crate) const MAX_MASS: f64 = 1e9;
/// The largest inertia entry (kg m^2), armature or friction coefficient.
pub(crate) const MAX_INERTIA: f64 = 1e12;
/// The largest gravity component (m/s^2).
pub(crate) const MAX_GRAVITY: f64 = 1e6;
/// The largest velocity (rad/s, m/s) or effort (N m, N) limit.
pub(crate) const MAX_RATE_LIMIT: f64 = 1e12;

/// `value` within +-`limit`, else the error saying what the field holds.
pub(crate) fn in_range(
    value: f64,
    what: &'static str,
    limit: f64,
    unit: &'static str,
) -> Result<(), ErrorKind> {
    if value.abs() <= limit {
        Ok(())
    } else {
        Err(ErrorKind::OutOfRange {
            value,
            what,
            limit,
            unit,
        })
    }
}

/// Every number of a joint within the range a robot can have.
fn check_ranges(joint: &super::Joint) -> Result<(), (&'static str, ErrorKind)> {
    let dh = &joint.dh;
    let link = &joint.link;
    let checks: [(&'static str, f64, &'static str, f64, &'static str); 5] = [
        ("a", dh.a, "a length", MAX_LENGTH, "m"),
        ("d", dh.d, "a length", MAX_LENGTH, "m"),
        ("alpha", dh.alpha, "an angle", MAX_ANGLE, "rad"),
        ("theta", dh.theta, "an angle", MAX_ANGLE, "rad"),
        ("link.mass", link.mass, "a mass", MAX_MASS, "kg"),
    ];
    for (field, value, what, limit, unit) in checks {
        in_range(value, what, limit, unit).map_err(|kind| (field, kind))?;
    }
    for value in link.com {
        in_range(value, "a length", MAX_LENGTH, "m").map_err(|kind| ("link.com", kind))?;
    }
    for value in link.inertia.iter().flatten() {
        in_range(value.abs(), "an inertia", MAX_INERTIA, "kg m^2")
            .map_err(|kind| ("link.inertia", kind))?;
    }
    Ok(())
}

/// Values that are almost certainly a unit mistake, with what was probably meant.
fn unit_warnings(joint: &super::Joint) -> Vec<(&'static str, ErrorKind)> {
    use std::f64::consts::{FRAC_PI_2, TAU};
    let mut out = Vec::new();
    for (field, value) in [("alpha", joint.dh.alpha), ("theta", joint.dh.theta)] {
        if value.abs() > TAU {
            out.push((field, ErrorKind::LikelyDegrees { value }));
            continue;
        }
        let quarter_turns = value / FRAC_PI_2;
        let nearest = quarter_turns.round();
        let off = (quarter_turns - nearest).abs() * FRAC_PI_2;
        // Within 1e-4 rad of a multiple of pi/2, but not snapped to it.
        if off < 1e-4
            && crate::graph::trig::sin_cos(value)
                != crate::graph::trig::sin_cos(nearest * FRAC_PI_2)
        {
            out.push((
                field,
                ErrorKind::NearQuarterTurn {
                    value,
                    quarter_turns: nearest as i64,
                },
            ));
        }
    }
    for (field, value) in [("a", joint.dh.a), ("d", joint.dh.d)] {
        if value.abs() > 10.0 {
            out.push((field, ErrorKind::LikelyMillimetres { value }));
        }
    }
    if joint.link.mass > 1000.0 {
        out.push((
            "link.mass",
            ErrorKind::LikelyGrams {
                mass: joint.link.mass,
            },
        ));
    }
    let revolute = joint.kind == super::JointKind::Revolute;
    if let (true, Some(limits)) = (revolute, &joint.limits) {
        for (field, value) in [
            ("limits.lower", limits.lower),
            ("limits.upper", limits.upper),
        ] {
            if let Some(value) = value.filter(|v| v.abs() > TAU) {
                out.push((field, ErrorKind::LikelyDegrees { value }));
            }
        }
    }
    out
}

fn principal_moments(inertia: &[[f64; 3]; 3]) -> [f64; 3] {
    let matrix = Matrix3::from_fn(|r, c| inertia[r][c]);
    let mut moments: [f64; 3] = SymmetricEigen::new(matrix).eigenvalues.into();
    moments.sort_by(f64::total_cmp);
    moments
}

pub(super) fn inertia_error(inertia: &[[f64; 3]; 3]) -> Option<ErrorKind> {
    let scale = inertia
        .iter()
        .flatten()
        .fold(0.0_f64, |m, x| m.max(x.abs()));
    for (row, col) in [(0, 1), (0, 2), (1, 2)] {
        let (upper, lower) = (inertia[row][col], inertia[col][row]);
        if (upper - lower).abs() > ROUNDING * scale {
            return Some(ErrorKind::AsymmetricInertia {
                row: row + 1,
                col: col + 1,
                upper,
                lower,
            });
        }
    }
    let smallest = principal_moments(inertia)[0];
    (smallest < -ROUNDING * scale).then_some(ErrorKind::NotPositiveSemiDefinite {
        eigenvalue: smallest,
    })
}

/// How far below zero a body's smallest principal moment may lie, as a
/// fraction of its largest: the rounding of inertias printed to about six
/// significant digits, which CAD exports are.
pub(crate) const INDEFINITE_ROUNDING: f64 = 1e-6;

/// The smallest principal moment of a body's inertia (about its centre of
/// mass), if it lies below zero by more than [`INDEFINITE_ROUNDING`] of the largest.
pub(crate) fn indefinite_beyond_rounding(inertia: &[[f64; 3]; 3]) -> Option<f64> {
    let [smallest, _, largest] = principal_moments(inertia);
    (smallest < -INDEFINITE_ROUNDING * largest.max(0.0)).then_some(smallest)
}

pub(super) fn triangle_violation(inertia: &[[f64; 3]; 3]) -> Option<ErrorKind> {
    let moments = principal_moments(inertia);
    let [a, b, c] = moments;
    let sum_of_others = a + b;
    (c > sum_of_others + ROUNDING * c.abs()).then_some(ErrorKind::TriangleInequality {
        moments,
        larger: c,
        sum_of_others,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keywords_and_leading_digits_are_not_identifiers() {
        assert!(check_identifier("elbow_2").is_ok());
        assert!(check_identifier("2elbow").is_err());
        assert!(check_identifier("fn").is_err());
        assert!(check_identifier("el-bow").is_err());
        assert!(check_identifier("").is_err());
    }

    #[test]
    fn a_thin_rod_satisfies_the_triangle_inequality_at_equality() {
        let rod = [[0.0, 0.0, 0.0], [0.0, 1e-4, 0.0], [0.0, 0.0, 1e-4]];
        assert_eq!(triangle_violation(&rod), None);
        assert_eq!(inertia_error(&rod), None);
    }

    #[test]
    fn puma_link_one_breaks_the_triangle_inequality() {
        let link1 = [[0.0, 0.0, 0.0], [0.0, 0.35, 0.0], [0.0, 0.0, 0.0]];
        assert!(matches!(
            triangle_violation(&link1),
            Some(ErrorKind::TriangleInequality { larger, .. }) if larger == 0.35
        ));
    }

    #[test]
    fn an_indefinite_inertia_reports_its_negative_eigenvalue() {
        let bad = [[0.1, 0.2, 0.0], [0.2, 0.1, 0.0], [0.0, 0.0, 0.1]];
        assert!(matches!(
            inertia_error(&bad),
            Some(ErrorKind::NotPositiveSemiDefinite { eigenvalue }) if (eigenvalue + 0.1).abs() < 1e-12
        ));
    }
}
