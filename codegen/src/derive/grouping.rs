//! Grouping of inertial parameters (Khalil and Dombre, "Modeling,
//! Identification and Control of Robots", 14.5): the part of a body's mass
//! distribution that its own joint cannot move is carried by the parent, so
//! the recursions never see it. Done numerically, before the parameters
//! enter the graph; every joint-space output is unchanged.
//!
//! ```text
//! body j on revolute joint j, axis a (its frame), parameters (m, h, I_o):
//!   invariant under rotation about a:  m,  (a . h) a,  lambda (1 - a a^T)
//!     lambda = I_o's entry on the following axis (x -> I_yy, y -> I_zz, z -> I_yy)
//!              when a is a coordinate axis, else 0
//!   body j keeps:    m = 0,  h - (a . h) a,  I_o - lambda (1 - a a^T)
//!   parent gains, through the placement (R, p) of joint j:
//!     m' = m,  h' = m p + R h_a,
//!     I' = R I_a R^T + m (|p|^2 1 - p p^T) + 2 (p . R h_a) 1 - p (R h_a)^T - (R h_a) p^T
//!   the first body's invariant part rides on the fixed base: it is dropped.
//! tip to base, so that what a body gains from its child is grouped again.
//! ```
//!
//! Prismatic joints keep their parameters. The grouped body can have m = 0
//! with h != 0: a set of parameters, not a physical body, which is all the
//! recursions (linear in m, h, I_o) need.

use crate::chain::{Chain, Inertia};
use crate::parse::JointKind;

/// Inertial parameters about a body's origin: m, h = m c, I_o (numbers).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OriginParameters {
    /// Mass.
    pub mass: f64,
    /// First moment m c.
    pub first_moment: [f64; 3],
    /// Rotational inertia about the body origin.
    pub rotational: [[f64; 3]; 3],
}

impl OriginParameters {
    /// Lifts an inertia about the COM to the body origin: I_o = I_c + m (|c|^2 1 - c c^T).
    pub fn of(inertia: &Inertia) -> Self {
        let (m, c) = (inertia.mass, inertia.com);
        let c2: f64 = c.iter().map(|x| x * x).sum();
        let mut rotational = [[0.0; 3]; 3];
        for i in 0..3 {
            for j in 0..3 {
                let parallel_axis = if i == j { c2 } else { 0.0 } - c[i] * c[j];
                rotational[i][j] = inertia.about_com[i][j] + m * parallel_axis;
            }
        }
        OriginParameters {
            mass: m,
            first_moment: c.map(|x| m * x),
            rotational,
        }
    }
}

/// Every body's parameters about its origin, grouped.
pub fn grouped_parameters(chain: &Chain) -> Vec<OriginParameters> {
    let mut parameters: Vec<OriginParameters> = chain
        .bodies
        .iter()
        .map(|b| OriginParameters::of(&b.inertia))
        .collect();
    for j in (0..chain.bodies.len()).rev() {
        let body = &chain.bodies[j];
        if body.kind != JointKind::Revolute {
            continue;
        }
        let invariant = split_invariant(&mut parameters[j], body.axis);
        if j > 0 {
            let moved = moved_to_parent(
                &invariant,
                &body.placement.rotation,
                &body.placement.translation,
            );
            add(&mut parameters[j - 1], &moved);
        }
    }
    parameters
}

/// Removes from `p` the part invariant under rotation about `axis` and returns it.
fn split_invariant(p: &mut OriginParameters, axis: [f64; 3]) -> OriginParameters {
    let along: f64 = (0..3).map(|i| axis[i] * p.first_moment[i]).sum();
    let h_axis = axis.map(|a| along * a);
    // On a coordinate axis, lambda is the diagonal entry the code zeroes:
    // I_yy for x, I_zz for y, I_yy for z (any entry off the axis works).
    let lambda = match axis {
        [x, y, z] if x.abs() == 1.0 && y == 0.0 && z == 0.0 => p.rotational[1][1],
        [x, y, z] if y.abs() == 1.0 && x == 0.0 && z == 0.0 => p.rotational[2][2],
        [x, y, z] if z.abs() == 1.0 && x == 0.0 && y == 0.0 => p.rotational[1][1],
        _ => 0.0,
    };
    let mut rotational = [[0.0; 3]; 3];
    for (i, row) in rotational.iter_mut().enumerate() {
        for (k, entry) in row.iter_mut().enumerate() {
            let identity = if i == k { 1.0 } else { 0.0 };
            *entry = lambda * (identity - axis[i] * axis[k]);
            p.rotational[i][k] -= *entry;
        }
    }
    let invariant = OriginParameters {
        mass: p.mass,
        first_moment: h_axis,
        rotational,
    };
    p.mass = 0.0;
    for (h, a) in p.first_moment.iter_mut().zip(h_axis) {
        *h -= a;
    }
    invariant
}

/// `q` expressed in the frame where its frame sits at `p` with orientation `r`.
#[allow(clippy::needless_range_loop)] // index notation mirrors the formulas
fn moved_to_parent(q: &OriginParameters, r: &[[f64; 3]; 3], p: &[f64; 3]) -> OriginParameters {
    let m = q.mass;
    let rh: [f64; 3] = [0, 1, 2].map(|i| (0..3).map(|k| r[i][k] * q.first_moment[k]).sum());
    let p2: f64 = p.iter().map(|x| x * x).sum();
    let p_rh: f64 = (0..3).map(|i| p[i] * rh[i]).sum();
    let mut rotational = [[0.0; 3]; 3];
    for i in 0..3 {
        for k in 0..3 {
            let rir: f64 = (0..3)
                .map(|a| {
                    (0..3)
                        .map(|b| r[i][a] * q.rotational[a][b] * r[k][b])
                        .sum::<f64>()
                })
                .sum();
            let identity = if i == k { 1.0 } else { 0.0 };
            rotational[i][k] = rir + m * (p2 * identity - p[i] * p[k]) + 2.0 * p_rh * identity
                - p[i] * rh[k]
                - rh[i] * p[k];
        }
    }
    OriginParameters {
        mass: m,
        first_moment: [0, 1, 2].map(|i| m * p[i] + rh[i]),
        rotational,
    }
}

fn add(target: &mut OriginParameters, extra: &OriginParameters) {
    target.mass += extra.mass;
    for i in 0..3 {
        target.first_moment[i] += extra.first_moment[i];
        for k in 0..3 {
            target.rotational[i][k] += extra.rotational[i][k];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::chain::{Actuator, Body, Limits, Origin, Placement};
    use crate::derive::{joints, rnea, Inputs};
    use crate::graph::Graph;

    /// A 4-body chain with tilted, non-coordinate axes, off-axis COMs, full
    /// inertias and a prismatic joint: the cases DH chains never produce.
    fn tilted_chain() -> Chain {
        let axes = [
            [0.0, 0.6, 0.8],
            [1.0, 0.0, 0.0],
            [0.48, 0.6, 0.64],
            [0.0, 0.0, 1.0],
        ];
        let kinds = [
            JointKind::Revolute,
            JointKind::Revolute,
            JointKind::Prismatic,
            JointKind::Revolute,
        ];
        let (c, s) = (0.3f64.cos(), 0.3f64.sin());
        let bodies = (0..4)
            .map(|i| Body {
                name: format!("b{i}"),
                kind: kinds[i],
                placement: Placement {
                    rotation: [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]],
                    translation: [0.1 * i as f64, 0.2, -0.05],
                },
                axis: axes[i],
                inertia: Inertia {
                    mass: 1.0 + i as f64,
                    com: [0.05, -0.02 * i as f64, 0.1],
                    about_com: [
                        [0.03, 0.002, -0.001],
                        [0.002, 0.02, 0.003],
                        [-0.001, 0.003, 0.025],
                    ],
                },
                actuator: Actuator::default(),
                limits: Limits::default(),
            })
            .collect();
        Chain {
            name: "tilted".into(),
            description: String::new(),
            source: "tilted".into(),
            origin: Origin::Dh("modified"),
            bodies,
            tool: Placement::IDENTITY,
            gravity: [0.3, -1.0, -9.81],
        }
    }

    #[test]
    fn grouped_parameters_give_the_same_torques_on_tilted_axes() {
        let chain = tilted_chain();
        let mut g = Graph::new();
        let inputs = Inputs::new(&mut g, 4);
        let links = joints::link_transforms(&mut g, &chain, &inputs);
        let as_graph = |g: &mut Graph, list: &[OriginParameters]| {
            list.iter()
                .map(|p| rnea::origin_inertia(g, p))
                .collect::<Vec<_>>()
        };
        let plain: Vec<OriginParameters> = chain
            .bodies
            .iter()
            .map(|b| OriginParameters::of(&b.inertia))
            .collect();
        let grouped = grouped_parameters(&chain);
        assert_eq!(
            grouped[3].mass, 0.0,
            "the last revolute body's mass moves to its parent"
        );
        let (plain, grouped) = (as_graph(&mut g, &plain), as_graph(&mut g, &grouped));
        let tau_plain = rnea::rnea(
            &mut g,
            &chain,
            &links,
            &plain,
            &inputs.qd,
            &inputs.qdd,
            true,
        );
        let tau_grouped = rnea::rnea(
            &mut g,
            &chain,
            &links,
            &grouped,
            &inputs.qd,
            &inputs.qdd,
            true,
        );
        for state in 0..20 {
            let values: Vec<f64> = (0..12)
                .map(|k| ((k * 7 + state * 13) % 17) as f64 / 5.0 - 1.6)
                .collect();
            let v = g.evaluate(&values);
            for (a, b) in tau_plain.iter().zip(&tau_grouped) {
                let (a, b) = (v[a.index()], v[b.index()]);
                assert!(
                    (a - b).abs() <= 1e-12 * a.abs().max(1.0),
                    "state {state}: {a} vs {b}"
                );
            }
        }
    }
}
