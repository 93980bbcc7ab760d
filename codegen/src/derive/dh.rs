//! Denavit-Hartenberg tables as chains.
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

use crate::chain::{Body, Chain, Inertia, Placement};
use crate::graph::trig::sin_cos;
use crate::parse::{Convention, DhRow, Robot};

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

/// Expresses inertial data given in frame `to` in frame `from`, where `transform` maps `to` into `from`.
fn moved_inertia(inertia: &Inertia, transform: &Placement) -> Inertia {
    let r = &transform.rotation;
    let mut com = transform.translation;
    let mut about_com = [[0.0; 3]; 3];
    for i in 0..3 {
        com[i] += (0..3).map(|k| r[i][k] * inertia.com[k]).sum::<f64>();
        for j in 0..3 {
            about_com[i][j] = (0..3)
                .flat_map(|k| (0..3).map(move |l| (k, l)))
                .map(|(k, l)| r[i][k] * inertia.about_com[k][l] * r[j][l])
                .sum();
        }
    }
    Inertia {
        mass: inertia.mass,
        com,
        about_com,
    }
}

/// The chain a DH robot describes.
pub fn chain_from_dh(robot: &Robot) -> Chain {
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
                (placement, moved_inertia(&link, &rows[i]))
            }
        };
        Body {
            name: joint.name.clone(),
            kind: joint.kind,
            placement,
            axis: [0.0, 0.0, 1.0],
            inertia,
        }
    });
    let bodies: Vec<Body> = bodies.collect();
    let tool = match (convention, rows.last()) {
        (Convention::Standard, Some(last)) => last.then(&tool),
        _ => tool,
    };
    Chain {
        bodies,
        tool,
        gravity: robot.gravity,
    }
}
