//! The configuration-dependent transform of each body: parent_R_body and the
//! body origin in the parent frame, from the placement and the joint motion.

use super::spatial::{Mat3, Vec3};
use super::Inputs;
use crate::chain::JointKind;
use crate::chain::{Body, Chain};
use crate::graph::{Graph, Id};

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

/// Rotation about a unit axis by the angle whose sine and cosine are given:
/// `R = k k^T + c (I - k k^T) + s [k]x` (Rodrigues), with the coefficients of
/// `c` and `s` folded at generation time. On a coordinate axis they are 0 and
/// +-1, so the graph reduces it to the elementary rotation with no special case.
fn axis_rotation(g: &mut Graph, k: [f64; 3], s: Id, c: Id) -> Mat3 {
    let skew = [[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]];
    let mut r = [[g.zero(); 3]; 3];
    for (i, row) in r.iter_mut().enumerate() {
        for (j, entry) in row.iter_mut().enumerate() {
            let outer = k[i] * k[j];
            let identity = if i == j { 1.0 } else { 0.0 };
            let constant = g.constant(outer);
            let c_coefficient = g.constant(identity - outer);
            let s_coefficient = g.constant(skew[i][j]);
            let c_term = g.mul(c_coefficient, c);
            let s_term = g.mul(s_coefficient, s);
            let sum = g.add(constant, c_term);
            *entry = g.add(sum, s_term);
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
