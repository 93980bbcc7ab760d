//! The composite-rigid-body algorithm (Walker and Orin 1982) for M(q).
//!
//! ```text
//! backward, i = n..2: composite of body i moved into frame i-1 and added:
//!   m'  = m
//!   h'  = E h + m p
//!   I'  = E I E^T - m [p]^2 - [p][E h] - [E h][p]
//! column j: the wrench that gives the composite j unit joint-j acceleration
//!   revolute:  n = I_j a_j,  f = a_j x h_j      prismatic: n = h_j x a_j,  f = m_j a_j
//!   M_jj = a_j . n (or a_j . f); then, for i = j-1..1:
//!   f <- E_(i+1) f,  n <- E_(i+1) n + p_(i+1) x f,  M_ij = M_ji = a_i . n (or a_i . f)
//! ```
//! Only the upper triangle is computed; M is symmetric by construction.

use super::joints::LinkTransform;
use super::rnea::OriginInertia;
use super::spatial::{Mat3, Vec3};
use crate::chain::Chain;
use crate::chain::JointKind;
use crate::graph::{Graph, Id};

/// `[v]x` as a matrix of nodes.
fn skew(g: &mut Graph, v: Vec3) -> Mat3 {
    let zero = g.zero();
    let minus = v.map(|x| g.neg(x));
    [
        [zero, minus[2], v[1]],
        [v[2], zero, minus[0]],
        [minus[1], v[0], zero],
    ]
}

/// The composite inertia `child` (in its own frame) expressed in the parent frame.
fn moved_to_parent(g: &mut Graph, child: &OriginInertia, link: &LinkTransform) -> OriginInertia {
    let e = &link.rotation;
    let p = link.origin;
    let rotated_h = g.mat_vec(e, child.first_moment);
    let m_p = g.scale3(child.mass, p);
    let first_moment = g.add3(rotated_h, m_p);
    let rotated = g.congruence(e, &child.rotational);
    let p_x = skew(g, p);
    let h_x = skew(g, rotated_h);
    let mut rotational = rotated;
    for r in 0..3 {
        for c in r..3 {
            // -m [p]^2 - [p][h] - [h][p], entry (r, c)
            let p2 = g.dot(&p_x[r], &[p_x[0][c], p_x[1][c], p_x[2][c]]);
            let ph = g.dot(&p_x[r], &[h_x[0][c], h_x[1][c], h_x[2][c]]);
            let hp = g.dot(&h_x[r], &[p_x[0][c], p_x[1][c], p_x[2][c]]);
            let m_p2 = g.mul(child.mass, p2);
            let cross_terms = g.add(ph, hp);
            let correction = g.add(m_p2, cross_terms);
            rotational[r][c] = g.sub(rotated[r][c], correction);
            rotational[c][r] = rotational[r][c];
        }
    }
    OriginInertia {
        mass: child.mass,
        first_moment,
        rotational,
    }
}

fn add_inertia(g: &mut Graph, a: &OriginInertia, b: &OriginInertia) -> OriginInertia {
    OriginInertia {
        mass: g.add(a.mass, b.mass),
        first_moment: g.add3(a.first_moment, b.first_moment),
        rotational: g.add33(&a.rotational, &b.rotational),
    }
}

/// The composite inertia of every subtree, each in its root body's frame.
fn composite_inertias(
    g: &mut Graph,
    inertias: &[OriginInertia],
    links: &[LinkTransform],
) -> Vec<OriginInertia> {
    let mut composite = inertias.to_vec();
    for i in (1..composite.len()).rev() {
        let moved = moved_to_parent(g, &composite[i], &links[i]);
        composite[i - 1] = add_inertia(g, &composite[i - 1], &moved);
    }
    composite
}

/// The joint-space inertia matrix, row-major; `inertias[i]` is body i's origin inertia.
pub fn mass_matrix(
    g: &mut Graph,
    chain: &Chain,
    links: &[LinkTransform],
    inertias: &[OriginInertia],
) -> Vec<Vec<Id>> {
    let n = chain.bodies.len();
    let composite = composite_inertias(g, inertias, links);
    let zero = g.zero();
    let mut m = vec![vec![zero; n]; n];
    let project = |g: &mut Graph, i: usize, f: Vec3, moment: Vec3| match chain.bodies[i].kind {
        JointKind::Revolute => g.dot3(links[i].axis, moment),
        JointKind::Prismatic => g.dot3(links[i].axis, f),
    };
    for j in 0..n {
        let a = links[j].axis;
        let c = &composite[j];
        let (mut f, mut moment) = match chain.bodies[j].kind {
            JointKind::Revolute => (g.cross(a, c.first_moment), g.mat_vec(&c.rotational, a)),
            JointKind::Prismatic => (g.scale3(c.mass, a), g.cross(c.first_moment, a)),
        };
        let armature = g.constant(chain.bodies[j].actuator.armature);
        let rigid = project(g, j, f, moment);
        m[j][j] = g.add(rigid, armature);
        for i in (0..j).rev() {
            let link = &links[i + 1];
            f = g.mat_vec(&link.rotation, f);
            let rotated = g.mat_vec(&link.rotation, moment);
            let lever = g.cross(link.origin, f);
            moment = g.add3(rotated, lever);
            m[i][j] = project(g, i, f, moment);
            m[j][i] = m[i][j];
        }
    }
    // m12 reads well up to nine joints; past that the indices need a separator.
    let separator = if n < 10 { "" } else { "_" };
    for (i, row) in m.iter().enumerate() {
        for (j, &id) in row.iter().enumerate().skip(i) {
            g.name(id, format!("m{}{separator}{}", i + 1, j + 1));
        }
    }
    m
}
