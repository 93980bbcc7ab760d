//! Forward kinematics, the geometric Jacobian and J-dot * qd.
//!
//! ```text
//! R_0i = R_0(i-1) E_i            p_0i = p_0(i-1) + R_0(i-1) p_i
//! tool:  R_0t = R_0n R_t         p_0t = p_0n + R_0n p_t
//! J_i  = [z_i x (p_0t - p_0i); z_i]   revolute,  z_i = R_0i axis_i
//!        [z_i; 0]                     prismatic
//! J-dot qd = [R_0n (vd_n + wd_n x p_t + w_n x (w_n x p_t)); R_0n wd_n]
//!            from the RNEA forward pass with qdd = 0 and no gravity
//! ```
//! (E_i, p_i: [`super::joints::LinkTransform`]; rows of J: linear, then angular, base frame.)

use super::joints::LinkTransform;
use super::rnea::forward_pass;
use super::spatial::{Mat3, Vec3};
use super::Inputs;
use crate::chain::Chain;
use crate::chain::JointKind;
use crate::graph::{Graph, Id};

/// A frame's pose in the base frame.
#[derive(Clone, Copy, Debug)]
pub struct Pose {
    /// base_R_frame.
    pub rotation: Mat3,
    /// Frame origin in base coordinates.
    pub origin: Vec3,
}

impl Pose {
    /// The 4x4 homogeneous matrix, row-major.
    pub fn homogeneous(&self, g: &mut Graph) -> [[Id; 4]; 4] {
        let (zero, one) = (g.zero(), g.constant(1.0));
        let r = &self.rotation;
        let p = &self.origin;
        [
            [r[0][0], r[0][1], r[0][2], p[0]],
            [r[1][0], r[1][1], r[1][2], p[1]],
            [r[2][0], r[2][1], r[2][2], p[2]],
            [zero, zero, zero, one],
        ]
    }
}

/// The base-frame pose of every body frame.
pub fn body_poses(g: &mut Graph, links: &[LinkTransform]) -> Vec<Pose> {
    let mut poses: Vec<Pose> = Vec::with_capacity(links.len());
    for (i, link) in links.iter().enumerate() {
        let pose = match poses.last() {
            None => Pose {
                rotation: link.rotation,
                origin: link.origin,
            },
            Some(parent) => {
                let offset = g.mat_vec(&parent.rotation, link.origin);
                Pose {
                    rotation: g.mat_mul(&parent.rotation, &link.rotation),
                    origin: g.add3(parent.origin, offset),
                }
            }
        };
        g.name3(pose.origin, &format!("p{}", i + 1));
        poses.push(pose);
    }
    poses
}

/// The tool frame's pose.
pub fn tool_pose(g: &mut Graph, chain: &Chain, poses: &[Pose]) -> Pose {
    let rotation = g.const33(chain.tool.rotation);
    let translation = g.const3(chain.tool.translation);
    let Some(last) = poses.last() else {
        return Pose {
            rotation,
            origin: translation,
        };
    };
    let offset = g.mat_vec(&last.rotation, translation);
    let origin = g.add3(last.origin, offset);
    Pose {
        rotation: g.mat_mul(&last.rotation, &rotation),
        origin: g.name3(origin, "tool"),
    }
}

/// The geometric Jacobian, one `[v; omega]` column per joint.
pub fn jacobian(g: &mut Graph, chain: &Chain, poses: &[Pose], tool: &Pose) -> Vec<[Id; 6]> {
    chain
        .bodies
        .iter()
        .zip(poses)
        .enumerate()
        .map(|(i, (body, pose))| {
            let axis = g.const3(body.axis);
            let z = g.mat_vec(&pose.rotation, axis);
            let z = g.name3(z, &format!("z{}", i + 1));
            let zero = g.zero();
            match body.kind {
                JointKind::Revolute => {
                    let arm = g.sub3(tool.origin, pose.origin);
                    let v = g.cross(z, arm);
                    [v[0], v[1], v[2], z[0], z[1], z[2]]
                }
                JointKind::Prismatic => [z[0], z[1], z[2], zero, zero, zero],
            }
        })
        .collect()
}

/// J-dot * qd: the tool's linear and angular acceleration when qdd = 0.
pub fn jacobian_dot_qd(
    g: &mut Graph,
    chain: &Chain,
    links: &[LinkTransform],
    poses: &[Pose],
    inputs: &Inputs,
) -> [Id; 6] {
    let zeros = vec![g.zero(); links.len()];
    let motions = forward_pass(g, chain, links, &inputs.qd, &zeros, false);
    let (Some(last), Some(pose)) = (motions.last(), poses.last()) else {
        return [g.zero(); 6];
    };
    let tool = g.const3(chain.tool.translation);
    let tangential = g.cross(last.wd, tool);
    let w_tool = g.cross(last.w, tool);
    let centripetal = g.cross(last.w, w_tool);
    let sum = g.add3(last.vd, tangential);
    let local = g.add3(sum, centripetal);
    let linear = g.mat_vec(&pose.rotation, local);
    let angular = g.mat_vec(&pose.rotation, last.wd);
    [
        linear[0], linear[1], linear[2], angular[0], angular[1], angular[2],
    ]
}
