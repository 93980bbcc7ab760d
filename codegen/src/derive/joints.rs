//! The configuration-dependent transform of each body: parent_R_body and the
//! body origin in the parent frame, from the placement and the joint motion.

use super::spatial::{Mat3, Vec3};
use super::Inputs;
use crate::chain::{Body, Chain};
use crate::graph::Graph;
use crate::parse::JointKind;

/// The transform from body i's parent frame to body i, as graph nodes.
#[derive(Clone, Copy, Debug)]
pub struct LinkTransform {
    /// parent_R_body.
    pub rotation: Mat3,
    /// Body origin in parent coordinates.
    pub origin: Vec3,
    /// The joint axis in body coordinates.
    pub axis: Vec3,
}

/// Rotation about a unit axis by the angle whose sine and cosine are given.
/// A coordinate axis gives the elementary rotation; any other Rodrigues' formula.
fn axis_rotation(g: &mut Graph, axis: [f64; 3], s: crate::graph::Id, c: crate::graph::Id) -> Mat3 {
    let one = g.constant(1.0);
    let one_minus_c = g.sub(one, c);
    let k = g.const3(axis);
    let mut r = [[g.zero(); 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            // R = c I + s [k]x + (1 - c) k k^T
            let outer = g.mul(k[i], k[j]);
            let mut entry = g.mul(one_minus_c, outer);
            if i == j {
                entry = g.add(entry, c);
            }
            let skew = match (i, j) {
                (0, 1) => Some((-1.0, 2)),
                (0, 2) => Some((1.0, 1)),
                (1, 0) => Some((1.0, 2)),
                (1, 2) => Some((-1.0, 0)),
                (2, 0) => Some((-1.0, 1)),
                (2, 1) => Some((1.0, 0)),
                _ => None,
            };
            if let Some((sign, index)) = skew {
                let coefficient = g.constant(sign * axis[index]);
                let term = g.mul(coefficient, s);
                entry = g.add(entry, term);
            }
            r[i][j] = entry;
        }
    }
    // On a coordinate axis, k k^T is 0/1 and (1 - c) k_i k_i + c would leave `1 - (1 - c)`;
    // write the exact elementary rotation instead.
    if axis.iter().filter(|x| **x != 0.0).count() == 1 {
        for i in 0..3 {
            let along = axis[i] != 0.0;
            r[i][i] = if along { one } else { c };
        }
    }
    r
}

fn body_transform(g: &mut Graph, body: &Body, index: usize, inputs: &Inputs) -> LinkTransform {
    let placement_rotation = g.const33(body.placement.rotation);
    let placement_origin = g.const3(body.placement.translation);
    let axis = g.const3(body.axis);
    match body.kind {
        JointKind::Revolute => {
            let (s, c) = inputs.sin_cos(g, index);
            let motion = axis_rotation(g, body.axis, s, c);
            let rotation = g.mat_mul(&placement_rotation, &motion);
            LinkTransform {
                rotation,
                origin: placement_origin,
                axis,
            }
        }
        JointKind::Prismatic => {
            let slide = g.scale3(inputs.q[index], axis);
            let offset = g.mat_vec(&placement_rotation, slide);
            let origin = g.add3(placement_origin, offset);
            LinkTransform {
                rotation: placement_rotation,
                origin,
                axis,
            }
        }
    }
}

/// The transform of every body, base to tip.
pub fn link_transforms(g: &mut Graph, chain: &Chain, inputs: &Inputs) -> Vec<LinkTransform> {
    chain
        .bodies
        .iter()
        .enumerate()
        .map(|(i, body)| body_transform(g, body, i, inputs))
        .collect()
}
