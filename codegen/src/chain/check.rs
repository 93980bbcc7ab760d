//! A chain checked, whatever built it: the front ends check their files'
//! fields where they are written (with line:col); this checks the chain
//! itself, so a chain built in code gets the same refusals
//! ([`crate::generate_chain`], `projdyn_jit::Robot::from_chain`), and it
//! sees what no single field shows: a joint that moves nothing.
//!
//! ```text
//! names     robot: snake_case identifier; joints: present, distinct, printable
//! numbers   finite and within the front ends' ranges (lengths, masses, inertias,
//!           gravity, armature, friction, limits)
//! frames    placements and the tool: rotations orthonormal with determinant +1
//! axes      unit vectors
//! inertias  symmetric, positive semi-definite to CAD rounding
//! M(q)      no zero diagonal entry: every joint moves mass or an armature
//! ```

use super::{Body, Chain, Placement, MAX_JOINTS};
use crate::parse::validate::{
    check_coefficient_signs, check_joint_limits, check_robot_name, in_range,
    indefinite_beyond_rounding, MAX_GRAVITY, MAX_INERTIA, MAX_LENGTH, MAX_MASS, MAX_NAME_LENGTH,
};
use crate::parse::{Error, ErrorKind, Location};
use nalgebra::DVector;

/// How far a rotation may be from orthonormal (its R R^T from I, entry by entry).
const ROTATION_TOLERANCE: f64 = 1e-9;

/// How far an axis's norm may be from 1.
const AXIS_TOLERANCE: f64 = 1e-9;

/// Refuses a chain the derivations cannot take or a robot cannot be
/// (module docs).
///
/// # Errors
/// The first problem, located by the chain's source, the joint (1-based,
/// with its name) and the field.
pub fn check(chain: &Chain) -> Result<(), Error> {
    check_numbers(chain)?;
    for (i, body) in chain.bodies.iter().enumerate() {
        check_physical(body).map_err(|(field, kind)| fail(chain, Some(i), field, kind))?;
    }
    if let Some(i) = joint_moving_nothing(chain) {
        return Err(fail(chain, Some(i), "link", ErrorKind::MovesNothing));
    }
    Ok(())
}

/// [`check`] without the physics: names, numbers, frames and axes, not
/// the signs of masses and the definiteness of inertias. A model that
/// reproduces identified base parameters has standard parameters of no
/// physical meaning, and is checked so.
///
/// # Errors
/// As [`check`].
pub fn check_numbers(chain: &Chain) -> Result<(), Error> {
    check_robot_name(&chain.name).map_err(|kind| fail(chain, None, "name", kind))?;
    if chain.bodies.is_empty() {
        return Err(fail(chain, None, "joints", ErrorKind::NoJoints));
    }
    if chain.bodies.len() > MAX_JOINTS {
        let kind = ErrorKind::TooManyJoints {
            count: chain.bodies.len(),
        };
        return Err(fail(chain, None, "joints", kind));
    }
    for value in chain.gravity {
        in_range(value, "gravity", MAX_GRAVITY, "m/s^2")
            .map_err(|kind| fail(chain, None, "gravity", kind))?;
    }
    check_placement(&chain.tool)
        .map_err(|(field, kind)| fail(chain, None, &format!("tool.{field}"), kind))?;
    for (i, body) in chain.bodies.iter().enumerate() {
        if let Some(first) = chain.bodies[..i].iter().position(|b| b.name == body.name) {
            let kind = ErrorKind::DuplicateJoint {
                name: body.name.clone(),
                first: first + 1,
            };
            return Err(fail(chain, Some(i), "name", kind));
        }
        check_body(body).map_err(|(field, kind)| fail(chain, Some(i), &field, kind))?;
    }
    Ok(())
}

/// The error at `joint` (0-based) and `field` of `chain`.
fn fail(chain: &Chain, joint: Option<usize>, field: &str, kind: ErrorKind) -> Error {
    Error {
        location: Location {
            file: chain.source.clone(),
            joint: joint.map(|i| (i + 1, chain.bodies[i].name.clone())),
            field: (!field.is_empty()).then(|| field.to_string()),
            ..Location::default()
        },
        kind,
    }
}

/// A body's own numbers, or the field that is wrong.
fn check_body(body: &Body) -> Result<(), (String, ErrorKind)> {
    fn named(field: &'static str) -> impl Fn(ErrorKind) -> (String, ErrorKind) {
        move |kind| (field.to_string(), kind)
    }
    check_joint_name(&body.name).map_err(named("name"))?;
    check_placement(&body.placement)
        .map_err(|(field, kind)| (format!("placement.{field}"), kind))?;
    let norm = body.axis.iter().map(|x| x * x).sum::<f64>().sqrt();
    if norm == 0.0 {
        return Err(("axis".to_string(), ErrorKind::ZeroAxis));
    }
    let off = (norm - 1.0).abs();
    if off.is_nan() || off > AXIS_TOLERANCE {
        return Err(("axis".to_string(), ErrorKind::NotUnit { norm }));
    }
    let inertia = &body.inertia;
    in_range(inertia.mass, "a mass", MAX_MASS, "kg").map_err(named("link.mass"))?;
    for value in inertia.com {
        in_range(value, "a length", MAX_LENGTH, "m").map_err(named("link.com"))?;
    }
    for value in inertia.about_com.iter().flatten() {
        in_range(*value, "an inertia", MAX_INERTIA, "kg m^2").map_err(named("link.inertia"))?;
    }
    check_joint_limits(&body.actuator, &body.limits)
        .map_err(|(field, kind)| (field.to_string(), kind))
}

/// A body's mass, armature and friction not negative, its inertia
/// symmetric and positive semi-definite to CAD rounding.
fn check_physical(body: &Body) -> Result<(), (&'static str, ErrorKind)> {
    check_coefficient_signs(&body.actuator)?;
    let inertia = &body.inertia;
    if inertia.mass < 0.0 {
        return Err(("link.mass", ErrorKind::NegativeMass { mass: inertia.mass }));
    }
    let m = &inertia.about_com;
    let scale = m.iter().flatten().fold(0.0_f64, |s, x| s.max(x.abs()));
    for (row, col) in [(0, 1), (0, 2), (1, 2)] {
        let (upper, lower) = (m[row][col], m[col][row]);
        if (upper - lower).abs() > 1e-9 * scale {
            let kind = ErrorKind::AsymmetricInertia {
                row: row + 1,
                col: col + 1,
                upper,
                lower,
            };
            return Err(("link.inertia", kind));
        }
    }
    match indefinite_beyond_rounding(m) {
        Some(eigenvalue) => Err((
            "link.inertia",
            ErrorKind::NotPositiveSemiDefinite { eigenvalue },
        )),
        None => Ok(()),
    }
}

/// A joint's name: what a message and the generated JOINT_NAMES can show.
fn check_joint_name(name: &str) -> Result<(), ErrorKind> {
    let invalid = |reason: &str| ErrorKind::InvalidName {
        name: name.chars().take(MAX_NAME_LENGTH).collect(),
        reason: reason.to_string(),
    };
    if name.is_empty() {
        return Err(invalid("it is empty"));
    }
    if name.len() > MAX_NAME_LENGTH {
        return Err(invalid(&format!(
            "it is longer than {MAX_NAME_LENGTH} bytes"
        )));
    }
    if name.chars().any(char::is_control) {
        return Err(invalid("it holds a control character"));
    }
    // A DH joint's name is an identifier (its front end checks); a URDF's
    // may be any text, which the generated code writes as a string literal.
    Ok(())
}

/// A rigid transform: finite, within the length range, a proper rotation.
fn check_placement(p: &Placement) -> Result<(), (&'static str, ErrorKind)> {
    for value in p.translation {
        in_range(value, "a length", MAX_LENGTH, "m").map_err(|kind| ("translation", kind))?;
    }
    let r = &p.rotation;
    let mut deviation = 0.0_f64;
    for i in 0..3 {
        for j in 0..3 {
            let dot: f64 = (0..3).map(|k| r[i][k] * r[j][k]).sum();
            let expected = if i == j { 1.0 } else { 0.0 };
            deviation = deviation.max((dot - expected).abs());
        }
    }
    let det = r[0][0] * (r[1][1] * r[2][2] - r[1][2] * r[2][1])
        - r[0][1] * (r[1][0] * r[2][2] - r[1][2] * r[2][0])
        + r[0][2] * (r[1][0] * r[2][1] - r[1][1] * r[2][0]);
    if !(deviation <= ROTATION_TOLERANCE && det > 0.0) {
        return Err(("rotation", ErrorKind::NotARotation { deviation, det }));
    }
    Ok(())
}

/// The first joint whose diagonal entry of M(q) is zero at each of three
/// configurations: it moves no mass and has no armature, so M is singular
/// everywhere and forward dynamics and M^-1 divide by zero.
fn joint_moving_nothing(chain: &Chain) -> Option<usize> {
    let n = chain.dof();
    let mut zero_everywhere = vec![true; n];
    // Fixed configurations, away from the special angles 0 and pi/2.
    for k in 0..3 {
        let q = DVector::from_fn(n, |j, _| 0.3 + 0.7 * (k as f64) + 0.37 * (j as f64));
        let m = crate::reference::mass_matrix(chain, &q);
        let scale = (0..n).fold(0.0_f64, |s, j| s.max(m[(j, j)].abs()));
        for (j, zero) in zero_everywhere.iter_mut().enumerate() {
            // Rounding of the other entries, not physics, below this.
            *zero &= m[(j, j)] <= 1e-14 * scale;
        }
    }
    zero_everywhere.iter().position(|zero| *zero)
}
