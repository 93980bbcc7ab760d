//! Recursive Newton-Euler in body frames (Luh, Walker and Paul 1980), with the
//! body's first moment h = m c and inertia about the body origin I_o, so that
//! each body's wrench is linear in its inertial parameters (m, h, I_o).
//!
//! ```text
//! forward, i = 1..n (parent values p, base: w = wd = 0, vd = -gravity):
//!   wp_i = E_i^T w_p
//!   w_i  = wp_i + a_i qd_i                          (revolute; prismatic: w_i = wp_i)
//!   wd_i = E_i^T wd_p + wp_i x a_i qd_i + a_i qdd_i (revolute; prismatic: E_i^T wd_p)
//!   U_i  = [wd_i]x + [w_i]x [w_i]x                  (v -> wd x v + w x (w x v))
//!   vd_i = E_i^T (vd_p + U_p p_i)
//!          + 2 w_i x a_i qd_i + a_i qdd_i           (prismatic only)
//!   F_i  = m vd_i + U_i h
//!   N_i  = I_o wd_i + w_i x (I_o w_i) + h x vd_i    (Euler's part from U's entries)
//! backward, i = n..1:
//!   f_i = F_i + E_(i+1) f_(i+1)
//!   n_i = N_i + E_(i+1) n_(i+1) + p_(i+1) x (E_(i+1) f_(i+1))
//!   tau_i = a_i . n_i (revolute), a_i . f_i (prismatic)
//! ```
//!
//! | symbol   | meaning                                            |
//! |----------|----------------------------------------------------|
//! | E_i, p_i | parent_R_body and body origin in the parent frame  |
//! | a_i      | joint axis in the body frame                       |
//! | w, wd    | angular velocity and acceleration (body frame)     |
//! | U        | Khalil's acceleration operator: one matrix serves the body's own F and its child's vd |
//! | vd       | linear acceleration of the body origin             |
//! | f, n     | force and moment the parent exerts, about the origin |

use super::grouping::OriginParameters;
use super::joints::LinkTransform;
use super::spatial::{Mat3, Vec3};
use crate::chain::Chain;
use crate::chain::JointKind;
use crate::graph::{Graph, Id};

/// Velocity and acceleration of one body, in its frame.
#[derive(Clone, Copy, Debug)]
pub struct BodyMotion {
    /// Angular velocity.
    pub w: Vec3,
    /// Angular acceleration.
    pub wd: Vec3,
    /// Linear acceleration of the body origin (minus gravity, when included).
    pub vd: Vec3,
}

/// Inertial parameters about the body origin: m, h = m c, I_o.
#[derive(Clone, Copy, Debug)]
pub struct OriginInertia {
    /// Mass.
    pub mass: Id,
    /// First moment of mass, m c.
    pub first_moment: Vec3,
    /// Rotational inertia about the body origin (symmetric).
    pub rotational: Mat3,
}

/// The graph constants of a body's (grouped) parameters; [`super::derive`]
/// calls it once per body, the single place where inertial parameters enter
/// the graph.
pub fn origin_inertia(g: &mut Graph, parameters: &OriginParameters) -> OriginInertia {
    OriginInertia {
        mass: g.constant(parameters.mass),
        first_moment: g.const3(parameters.first_moment),
        rotational: g.const33(parameters.rotational),
    }
}

/// The forward pass: every body's motion for the given joint rates.
pub fn forward_pass(
    g: &mut Graph,
    chain: &Chain,
    links: &[LinkTransform],
    qd: &[Id],
    qdd: &[Id],
    with_gravity: bool,
) -> Vec<BodyMotion> {
    let zero = g.zero();
    let gravity = if with_gravity {
        chain.gravity.map(|x| -x)
    } else {
        [0.0; 3]
    };
    let mut parent = BodyMotion {
        w: [zero; 3],
        wd: [zero; 3],
        vd: g.const3(gravity),
    };
    let mut motions = Vec::with_capacity(links.len());
    for (i, (body, link)) in chain.bodies.iter().zip(links).enumerate() {
        let e = &link.rotation;
        let wp = g.mat_t_vec(e, parent.w);
        let wdp = g.mat_t_vec(e, parent.wd);
        let origin_acc = {
            let u = acceleration_operator(g, &parent);
            let total = g.add_mat_vec(parent.vd, &u, link.origin);
            g.mat_t_vec(e, total)
        };
        let rate = g.scale3(qd[i], link.axis);
        let accel = g.scale3(qdd[i], link.axis);
        let motion = match body.kind {
            JointKind::Revolute => {
                let w = g.add3(wp, rate);
                let coupling = g.cross(wp, rate);
                let wd_sum = g.add3(wdp, coupling);
                BodyMotion {
                    w,
                    wd: g.add3(wd_sum, accel),
                    vd: origin_acc,
                }
            }
            JointKind::Prismatic => {
                let coriolis = g.cross(wp, rate);
                let two = g.constant(2.0);
                let coriolis = g.scale3(two, coriolis);
                let vd_sum = g.add3(origin_acc, coriolis);
                BodyMotion {
                    w: wp,
                    wd: wdp,
                    vd: g.add3(vd_sum, accel),
                }
            }
        };
        let k = i + 1;
        g.name3(motion.w, &format!("w{k}"));
        g.name3(motion.wd, &format!("wd{k}"));
        g.name3(motion.vd, &format!("vd{k}"));
        motions.push(motion);
        parent = motion;
    }
    motions
}

/// U = [wd]x + [w]x [w]x, so that U v = wd x v + w x (w x v): the
/// acceleration, relative to the body origin, of a point at v. Built from the
/// six products w_i w_j once, and shared (by hash-consing) between the body's
/// force and its child's origin acceleration.
fn acceleration_operator(g: &mut Graph, motion: &BodyMotion) -> Mat3 {
    let ([wx, wy, wz], [ax, ay, az]) = (motion.w, motion.wd);
    let xx = g.mul(wx, wx);
    let yy = g.mul(wy, wy);
    let zz = g.mul(wz, wz);
    let xy = g.mul(wx, wy);
    let xz = g.mul(wx, wz);
    let yz = g.mul(wy, wz);
    let diagonal = |g: &mut Graph, a: Id, b: Id| {
        let sum = g.add(a, b);
        g.neg(sum)
    };
    [
        [diagonal(g, yy, zz), g.sub(xy, az), g.add(xz, ay)],
        [g.add(xy, az), diagonal(g, xx, zz), g.sub(yz, ax)],
        [g.sub(xz, ay), g.add(yz, ax), diagonal(g, xx, yy)],
    ]
}

/// The wrench (F, N) body `motion` needs, about its origin.
fn body_wrench(g: &mut Graph, inertia: &OriginInertia, motion: &BodyMotion) -> (Vec3, Vec3) {
    let h = inertia.first_moment;
    let linear = g.scale3(inertia.mass, motion.vd);
    let u = acceleration_operator(g, motion);
    let force = g.add_mat_vec(linear, &u, h);
    let euler = euler_moment(g, &inertia.rotational, motion, &u);
    let moment = g.add_cross(euler, h, motion.vd);
    (force, moment)
}

/// Euler's moment I wd + w x (I w), written with the entries of U and the
/// products w_j w_k that U is built from. For each cyclic (i, j, k):
///
/// ```text
/// N_i = I_ii wd_i + I_ik U_ji - I_ij U_ki + I_jk (w_j^2 - w_k^2) + (I_kk - I_jj) w_j w_k
/// ```
///
/// The off-diagonal products of I w pair with wd into U's entries
/// (I_ik (w_i w_j + wd_k) = I_ik U_ji), which the body's force computes
/// anyway: five products a row instead of the eight of I wd, I w and the
/// cross product.
fn euler_moment(g: &mut Graph, inertia: &Mat3, motion: &BodyMotion, u: &Mat3) -> Vec3 {
    let (w, wd) = (motion.w, motion.wd);
    [(0, 1, 2), (1, 2, 0), (2, 0, 1)].map(|(i, j, k)| {
        let spin = g.mul(inertia[i][i], wd[i]);
        let along_k = g.mul(inertia[i][k], u[j][i]);
        let along_j = g.mul(inertia[i][j], u[k][i]);
        let jj = g.mul(w[j], w[j]);
        let kk = g.mul(w[k], w[k]);
        let squares = g.sub(jj, kk);
        let across = g.mul(inertia[j][k], squares);
        let jk = g.mul(w[j], w[k]);
        let difference = g.sub(inertia[k][k], inertia[j][j]);
        let gyroscopic = g.mul(difference, jk);
        let sum = g.add(spin, along_k);
        let sum = g.sub(sum, along_j);
        let sum = g.add(sum, across);
        g.add(sum, gyroscopic)
    })
}

/// Joint torques (forces for prismatic joints) for the given rates;
/// `inertias[i]` is body i's [`origin_inertia`].
pub fn rnea(
    g: &mut Graph,
    chain: &Chain,
    links: &[LinkTransform],
    inertias: &[OriginInertia],
    qd: &[Id],
    qdd: &[Id],
    with_gravity: bool,
) -> Vec<Id> {
    let motions = forward_pass(g, chain, links, qd, qdd, with_gravity);
    let n = chain.bodies.len();
    let zero = g.zero();
    let mut tau = vec![zero; n];
    // Wrench of the child on this body, expressed in the child frame; none past the tip.
    let mut child: Option<(Vec3, Vec3, usize)> = None;
    for i in (0..n).rev() {
        let (mut f, mut moment) = body_wrench(g, &inertias[i], &motions[i]);
        if let Some((fc, nc, c)) = child {
            let e = &links[c].rotation;
            let f_child = g.mat_vec(e, fc);
            f = g.add3(f, f_child);
            // The child's terms last in each chain: they arrive last.
            let with_lever = g.add_cross(moment, links[c].origin, f_child);
            moment = g.add_mat_vec(with_lever, e, nc);
        }
        let k = i + 1;
        g.name3(f, &format!("f{k}"));
        g.name3(moment, &format!("n{k}"));
        tau[i] = match chain.bodies[i].kind {
            JointKind::Revolute => g.dot3(links[i].axis, moment),
            JointKind::Prismatic => g.dot3(links[i].axis, f),
        };
        child = Some((f, moment, i));
    }
    tau
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::graph::SymbolSource;

    /// Euler's moment from U's entries equals I wd + w x (I w) computed
    /// directly, with the inertia as symbols (a full, non-diagonal tensor).
    #[test]
    fn euler_moment_is_i_wd_plus_w_cross_i_w() {
        let mut g = Graph::new();
        let symbol = |g: &mut Graph, name: String| g.symbol(&name, SymbolSource::Parameter);
        let w: Vec3 = [0, 1, 2].map(|i| symbol(&mut g, format!("w{i}")));
        let wd: Vec3 = [0, 1, 2].map(|i| symbol(&mut g, format!("wd{i}")));
        let upper: Vec<Id> = (0..6).map(|i| symbol(&mut g, format!("i{i}"))).collect();
        let entry = |i: usize, k: usize| upper[[[0, 1, 2], [1, 3, 4], [2, 4, 5]][i][k]];
        let inertia: Mat3 = [0, 1, 2].map(|i| [0, 1, 2].map(|k| entry(i, k)));
        let motion = BodyMotion { w, wd, vd: w };
        let u = acceleration_operator(&mut g, &motion);
        let euler = euler_moment(&mut g, &inertia, &motion, &u);
        for state in 0..50 {
            let values: Vec<f64> = (0..12)
                .map(|k| (((k * 31 + state * 17) % 23) as f64 - 11.0) / 7.0)
                .collect();
            let v = g.evaluate(&values);
            let (w, wd) = (&values[0..3], &values[3..6]);
            let i = |r: usize, c: usize| values[6 + [[0, 1, 2], [1, 3, 4], [2, 4, 5]][r][c]];
            let i_w: Vec<f64> = (0..3)
                .map(|r| (0..3).map(|c| i(r, c) * w[c]).sum())
                .collect();
            for (r, node) in euler.iter().enumerate() {
                let (a, b) = ((r + 1) % 3, (r + 2) % 3);
                let i_wd: f64 = (0..3).map(|c| i(r, c) * wd[c]).sum();
                let expected = i_wd + w[a] * i_w[b] - w[b] * i_w[a];
                let got = v[node.index()];
                assert!(
                    (got - expected).abs() <= 1e-12 * expected.abs().max(1.0),
                    "state {state}, row {r}: {got} vs {expected}"
                );
            }
        }
    }
}
