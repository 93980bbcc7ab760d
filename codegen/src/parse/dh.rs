//! The DH front end: a Denavit-Hartenberg table as a [`Chain`].
//!
//! ```text
//! modified (Craig):  T_i = T_(i-1) Rx(alpha) Tx(a) Rz(theta) Tz(d) . motion(q_i about/along z)
//!                    body i frame = DH frame i
//! standard (Spong):  T_i = T_(i-1) motion(q_i) . Rz(theta) Tz(d) Tx(a) Rx(alpha)
//!                    body i frame = T_(i-1) motion(q_i), so the row of joint i becomes
//!                    the placement of joint i+1 and link i's data moves back by it
//! ```
//! Revolute motion Rz(q) commutes with Tz(d) and prismatic Tz(q) with Rz(theta),
//! which is what lets both conventions put the motion last or first.

use super::{Convention, DhRow, Robot};
use crate::chain::{Body, Chain, Inertia, Origin, Placement};
use crate::graph::trig::sin_cos;

fn rot_x(angle: f64) -> Placement {
    let (s, c) = sin_cos(angle);
    Placement {
        rotation: [[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]],
        translation: [0.0; 3],
    }
}

fn rot_z(angle: f64) -> Placement {
    let (s, c) = sin_cos(angle);
    Placement {
        rotation: [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]],
        translation: [0.0; 3],
    }
}

fn translate(translation: [f64; 3]) -> Placement {
    Placement {
        rotation: Placement::IDENTITY.rotation,
        translation,
    }
}

/// The constant transform of one DH row in the given convention.
pub fn row_transform(row: &DhRow, convention: Convention) -> Placement {
    match convention {
        Convention::Modified => rot_x(row.alpha)
            .then(&translate([row.a, 0.0, 0.0]))
            .then(&rot_z(row.theta))
            .then(&translate([0.0, 0.0, row.d])),
        Convention::Standard => rot_z(row.theta)
            .then(&translate([0.0, 0.0, row.d]))
            .then(&translate([row.a, 0.0, 0.0]))
            .then(&rot_x(row.alpha)),
    }
}

/// The chain a DH robot describes; `source` names the file in generated docs.
pub fn chain_from_dh(robot: &Robot, source: &str) -> Chain {
    let convention = robot.convention;
    let rows: Vec<Placement> = robot
        .joints
        .iter()
        .map(|j| row_transform(&j.dh, convention))
        .collect();
    let tool = robot
        .tool
        .map(|t| row_transform(&t, convention))
        .unwrap_or(Placement::IDENTITY);
    let bodies = robot.joints.iter().enumerate().map(|(i, joint)| {
        let link = Inertia {
            mass: joint.link.mass,
            com: joint.link.com,
            about_com: joint.link.inertia,
        };
        let (placement, inertia) = match convention {
            Convention::Modified => (rows[i], link),
            Convention::Standard => {
                let placement = if i == 0 {
                    Placement::IDENTITY
                } else {
                    rows[i - 1]
                };
                (placement, link.moved(&rows[i]))
            }
        };
        Body {
            name: joint.name.clone(),
            kind: joint.kind,
            placement,
            axis: [0.0, 0.0, 1.0],
            inertia,
            actuator: joint.actuator,
            limits: joint.limits.unwrap_or_default(),
        }
    });
    let bodies: Vec<Body> = bodies.collect();
    let tool = match (convention, rows.last()) {
        (Convention::Standard, Some(last)) => last.then(&tool),
        _ => tool,
    };
    Chain {
        name: robot.name.clone(),
        description: robot.description.clone(),
        source: source.to_string(),
        origin: Origin::Dh(convention.name()),
        bodies,
        tool,
        gravity: robot.gravity,
    }
}
