//! Grouping of inertial parameters (Khalil and Dombre, "Modeling,
//! Identification and Control of Robots", 14.5, generalised to any axis and
//! to prismatic joints): the part of a body's mass distribution that its own
//! joint cannot move is carried by the parent, so the recursions never see
//! it. The same rules run on numbers, before the parameters enter the graph
//! (every joint-space output is unchanged), and on linear combinations of
//! the standard parameters, where they derive the base parameters' grouping
//! ([`standard_combinations`]).
//!
//! ```text
//! body j on revolute joint j, axis a (its frame), parameters (m, h, I_o):
//!   invariant under rotation about a:  m,  c a,  lambda (1 - a a^T)
//!     d = the axis's largest component:   c = h_d / a_d   (zeroes h_d)
//!     k = another axis, the smaller |a_k|: lambda = I_kk / (1 - a_k^2)   (zeroes I_kk)
//!     (on z: MZ and YY, XXR = XX - YY: Khalil's rule)
//!   body j keeps:    m = 0,  h - c a,  I_o - lambda (1 - a a^T)
//! body j on prismatic joint j: its rotation is its parent's, so all of I_o
//!   is invariant:  body j keeps m, h and I_o = 0
//! the parent gains the invariant part (m, h_a, I_a) through the placement (R, p):
//!     m' = m,  h' = m p + R h_a,
//!     I' = R I_a R^T + m (|p|^2 1 - p p^T) + 2 (p . R h_a) 1 - p (R h_a)^T - (R h_a) p^T
//!   the first body's invariant part rides on the fixed base: it is dropped.
//! tip to base, so that what a body gains from its child is grouped again.
//!
//! on the symbols only (the armature is not a body parameter):
//!   first body, revolute about a:  torque (a^T I a + Ia) qdd: every rotational
//!     parameter and Ia group into the heaviest term of a^T I a (ZZ1 on z)
//!   joint j on e_k whose earlier rotations are all perpendicular to it
//!     (at most one revolute joint before it, at right angles through
//!     prismatic ones): omega_j . e_k = qd_j, so Iaj groups into I_kk,j
//! ```
//!
//! A grouped body can have m = 0 with h != 0: a set of parameters, not a
//! physical body, which is all the recursions (linear in m, h, I_o) need.

use crate::chain::JointKind;
use crate::chain::{Chain, Inertia};
use std::ops::{Add, Mul, Sub};

/// What the rules compute with: numbers, or linear combinations of the
/// standard parameters.
pub trait Value: Clone + Add<Output = Self> + Sub<Output = Self> + Mul<f64, Output = Self> {
    /// The zero of the kind of `self` (a combination's length).
    fn zero_like(&self) -> Self;
}

impl Value for f64 {
    fn zero_like(&self) -> Self {
        0.0
    }
}

/// A linear combination of the standard parameters: one coefficient each.
#[derive(Clone, Debug, PartialEq)]
pub struct Combination(pub Vec<f64>);

impl Combination {
    /// Standard parameter `k` of `count`.
    pub fn unit(k: usize, count: usize) -> Self {
        let mut c = vec![0.0; count];
        c[k] = 1.0;
        Combination(c)
    }
}

impl Add for Combination {
    type Output = Self;
    fn add(self, other: Self) -> Self {
        Combination(self.0.iter().zip(&other.0).map(|(a, b)| a + b).collect())
    }
}

impl Sub for Combination {
    type Output = Self;
    fn sub(self, other: Self) -> Self {
        Combination(self.0.iter().zip(&other.0).map(|(a, b)| a - b).collect())
    }
}

impl Mul<f64> for Combination {
    type Output = Self;
    fn mul(self, k: f64) -> Self {
        Combination(self.0.iter().map(|a| a * k).collect())
    }
}

impl Value for Combination {
    fn zero_like(&self) -> Self {
        Combination(vec![0.0; self.0.len()])
    }
}

/// Inertial parameters about a body's origin: m, h = m c, I_o.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OriginParameters<T = f64> {
    /// Mass.
    pub mass: T,
    /// First moment m c.
    pub first_moment: [T; 3],
    /// Rotational inertia about the body origin.
    pub rotational: [[T; 3]; 3],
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
    let plain = chain
        .bodies
        .iter()
        .map(|b| OriginParameters::of(&b.inertia))
        .collect();
    group(chain, plain)
}

/// The standard parameters' order within a joint's 14: XX XY XZ YY YZ ZZ,
/// MX MY MZ, M (then Ia Fv Fc Fo, which no rule moves).
const ROTATIONAL: [(usize, usize); 6] = [(0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2)];

/// Each standard parameter's column of the regressor times what, after the
/// rules: `Y theta = sum_k Y_k (combination_k . theta)`, one combination
/// per standard parameter (zero for one the rules group into others; its
/// column is theirs). The base parameters start from these.
pub fn standard_combinations(chain: &Chain) -> Vec<Combination> {
    let count = 14 * chain.bodies.len();
    let unit = |k: usize| Combination::unit(k, count);
    let symbolic = (0..chain.bodies.len())
        .map(|j| symbolic_body(14 * j, count))
        .collect();
    let grouped = group(chain, symbolic);
    let mut combinations: Vec<Combination> = grouped
        .into_iter()
        .enumerate()
        .flat_map(|(j, body)| {
            let mut out: Vec<Combination> = ROTATIONAL
                .iter()
                .map(|&(r, c)| body.rotational[r][c].clone())
                .collect();
            out.extend(body.first_moment.iter().cloned());
            out.push(body.mass);
            out.extend((10..14).map(|k| unit(14 * j + k)));
            out
        })
        .collect();
    first_body(chain, &mut combinations);
    for j in 1..chain.bodies.len() {
        armature(chain, j, &mut combinations);
    }
    combinations
}

/// A body whose parameters are the symbols `offset..offset + 10` of
/// `count`, in the standard order XX XY XZ YY YZ ZZ MX MY MZ M.
pub(crate) fn symbolic_body(offset: usize, count: usize) -> OriginParameters<Combination> {
    let at = |k: usize| Combination::unit(offset + k, count);
    OriginParameters {
        mass: at(9),
        first_moment: [at(6), at(7), at(8)],
        rotational: [
            [at(0), at(1), at(2)],
            [at(1), at(3), at(4)],
            [at(2), at(4), at(5)],
        ],
    }
}

/// Offset of the armature Ia within a joint's 14 standard parameters.
const ARMATURE: usize = 10;

/// Moves combination `from` into `into` times `factor`: parameter `from`'s
/// column is `factor` times `into`'s.
fn merge(combinations: &mut [Combination], from: usize, into: usize, factor: f64) {
    let zero = combinations[from].zero_like();
    let moved = std::mem::replace(&mut combinations[from], zero);
    combinations[into] = combinations[into].clone() + moved * factor;
}

/// The first body on a revolute joint turns about a fixed axis a: its
/// torque is (a^T I a + Ia) qdd, so each rotational parameter's column is
/// its weight in a^T I a (a_r a_c, twice off the diagonal) times qdd e1,
/// and the armature's is qdd e1. All group into the heaviest (ZZ1 on z:
/// ZZ1R = ZZ1 + Ia1 + ...).
fn first_body(chain: &Chain, combinations: &mut [Combination]) {
    let Some(body) = chain.bodies.first() else {
        return;
    };
    if body.kind != JointKind::Revolute {
        return;
    }
    let a = body.axis;
    let weights = ROTATIONAL.map(|(r, c)| if r == c { 1.0 } else { 2.0 } * a[r] * a[c]);
    let heaviest = (0..6)
        .reduce(|best, i| {
            if weights[i].abs() >= weights[best].abs() {
                i
            } else {
                best
            }
        })
        .unwrap_or(5);
    for i in (0..6).filter(|&i| i != heaviest) {
        merge(combinations, i, heaviest, weights[i] / weights[heaviest]);
    }
    merge(combinations, ARMATURE, heaviest, 1.0 / weights[heaviest]);
}

/// A later joint j on a coordinate axis e_k whose angular velocity along
/// e_k is qd_j alone (every earlier rotation perpendicular to it: at most
/// one earlier revolute joint, at right angles through only prismatic
/// joints): I_kk's column is then qd_j's inertia column qdd_j e_j, the
/// armature's, and the armature groups into it (ZZ2R = ZZ2 + Ia2 + ...).
fn armature(chain: &Chain, j: usize, combinations: &mut [Combination]) {
    let body = &chain.bodies[j];
    let Some(k) = (0..3).find(|&k| body.axis[k].abs() > 1.0 - 1e-12) else {
        return;
    };
    if body.kind != JointKind::Revolute {
        return;
    }
    // The axis in each earlier body's frame, back through fixed rotations.
    let rotate = |r: &[[f64; 3]; 3], v: [f64; 3]| -> [f64; 3] {
        std::array::from_fn(|i| (0..3).map(|l| r[i][l] * v[l]).sum())
    };
    let mut v = rotate(&body.placement.rotation, body.axis);
    let mut rotations = 0;
    for earlier in chain.bodies[..j].iter().rev() {
        if earlier.kind == JointKind::Revolute {
            let along: f64 = (0..3).map(|i| earlier.axis[i] * v[i]).sum();
            rotations += 1;
            if rotations > 1 || along.abs() > 1e-12 {
                return;
            }
        }
        v = rotate(&earlier.placement.rotation, v);
    }
    let diagonal = ROTATIONAL.iter().position(|&rc| rc == (k, k)).unwrap_or(0);
    merge(combinations, 14 * j + ARMATURE, 14 * j + diagonal, 1.0);
}

/// The rules, tip to base.
pub fn group<T: Value>(
    chain: &Chain,
    mut parameters: Vec<OriginParameters<T>>,
) -> Vec<OriginParameters<T>> {
    for j in (0..chain.bodies.len()).rev() {
        let body = &chain.bodies[j];
        let invariant = match body.kind {
            JointKind::Revolute => split_rotation_invariant(&mut parameters[j], body.axis),
            JointKind::Prismatic => split_rotational(&mut parameters[j]),
        };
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

/// Which first-moment component and which diagonal inertia entry the
/// revolute rule zeroes for `axis`: the largest component d, and of the
/// others the one nearest perpendicular k (ties: the later axis, so z
/// gives Khalil's MZ and YY).
fn zeroed_components(axis: [f64; 3]) -> (usize, usize) {
    // The last index of the largest key (`>=` lets a later tie win).
    let last_largest = |among: &[usize], key: &dyn Fn(usize) -> f64| {
        among
            .iter()
            .copied()
            .reduce(|best, i| if key(i) >= key(best) { i } else { best })
            .unwrap_or(2)
    };
    let d = last_largest(&[0, 1, 2], &|i| axis[i].abs());
    let others: Vec<usize> = (0..3).filter(|&i| i != d).collect();
    let k = last_largest(&others, &|i| -axis[i].abs());
    (d, k)
}

/// Removes from `p` the part invariant under rotation about `axis` and returns it.
#[allow(clippy::needless_range_loop)] // index notation mirrors the formulas
fn split_rotation_invariant<T: Value>(
    p: &mut OriginParameters<T>,
    axis: [f64; 3],
) -> OriginParameters<T> {
    let (d, k) = zeroed_components(axis);
    let zero = p.mass.zero_like();
    let c = p.first_moment[d].clone() * (1.0 / axis[d]);
    let h_axis = axis.map(|a| c.clone() * a);
    let lambda = p.rotational[k][k].clone() * (1.0 / (1.0 - axis[k] * axis[k]));
    let rotational: [[T; 3]; 3] = std::array::from_fn(|i| {
        std::array::from_fn(|l| {
            let identity = if i == l { 1.0 } else { 0.0 };
            lambda.clone() * (identity - axis[i] * axis[l])
        })
    });
    for i in 0..3 {
        for l in 0..3 {
            p.rotational[i][l] = p.rotational[i][l].clone() - rotational[i][l].clone();
        }
        p.first_moment[i] = p.first_moment[i].clone() - h_axis[i].clone();
    }
    // Exactly zero, not the rounding of x - x (1 - a_k^2) / (1 - a_k^2).
    p.rotational[k][k] = zero.clone();
    p.first_moment[d] = zero.clone();
    let mass = std::mem::replace(&mut p.mass, zero);
    OriginParameters {
        mass,
        first_moment: h_axis,
        rotational,
    }
}

/// Removes a prismatic body's rotational inertia, all of which its parent can carry.
fn split_rotational<T: Value>(p: &mut OriginParameters<T>) -> OriginParameters<T> {
    let zero = p.mass.zero_like();
    let rotational = std::mem::replace(
        &mut p.rotational,
        std::array::from_fn(|_| std::array::from_fn(|_| zero.clone())),
    );
    OriginParameters {
        mass: zero.clone(),
        first_moment: std::array::from_fn(|_| zero.clone()),
        rotational,
    }
}

/// `q` expressed in the frame where its frame sits at `p` with orientation `r`.
pub(crate) fn moved_to_parent<T: Value>(
    q: &OriginParameters<T>,
    r: &[[f64; 3]; 3],
    p: &[f64; 3],
) -> OriginParameters<T> {
    let zero = q.mass.zero_like();
    let sum = |terms: &mut dyn Iterator<Item = T>| terms.fold(zero.clone(), |a, b| a + b);
    let m = q.mass.clone();
    let rh: [T; 3] =
        std::array::from_fn(|i| sum(&mut (0..3).map(|k| q.first_moment[k].clone() * r[i][k])));
    let p2: f64 = p.iter().map(|x| x * x).sum();
    let p_rh = sum(&mut (0..3).map(|i| rh[i].clone() * p[i]));
    let rotational = std::array::from_fn(|i| {
        std::array::from_fn(|k| {
            let identity = if i == k { 1.0 } else { 0.0 };
            let rir = sum(&mut (0..3)
                .flat_map(|a| (0..3).map(move |b| (a, b)))
                .map(|(a, b)| q.rotational[a][b].clone() * (r[i][a] * r[k][b])));
            rir + m.clone() * (p2 * identity - p[i] * p[k]) + p_rh.clone() * (2.0 * identity)
                - rh[k].clone() * p[i]
                - rh[i].clone() * p[k]
        })
    });
    OriginParameters {
        mass: m.clone(),
        first_moment: std::array::from_fn(|i| m.clone() * p[i] + rh[i].clone()),
        rotational,
    }
}

fn add<T: Value>(target: &mut OriginParameters<T>, extra: &OriginParameters<T>) {
    target.mass = target.mass.clone() + extra.mass.clone();
    for i in 0..3 {
        target.first_moment[i] = target.first_moment[i].clone() + extra.first_moment[i].clone();
        for k in 0..3 {
            target.rotational[i][k] =
                target.rotational[i][k].clone() + extra.rotational[i][k].clone();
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

    /// On revolute z joints 2 and 3, joint 3 placed by a modified DH row
    /// (a, alpha, d), the rules on symbols give Khalil and Dombre's closed
    /// forms (14.5.1): XXR3 = XX3 - YY3, and body 2 gains YY3, MZ3 and M3
    /// through the row. (Body 1, the first, groups further.)
    #[test]
    fn on_symbols_the_rules_are_khalils_for_a_modified_dh_joint() {
        let (a, alpha, d): (f64, f64, f64) = (0.3, 0.7, 0.2);
        let (s, c) = alpha.sin_cos();
        let mut chain = tilted_chain();
        chain.bodies.truncate(3);
        for body in &mut chain.bodies {
            (body.kind, body.axis) = (JointKind::Revolute, [0.0, 0.0, 1.0]);
        }
        chain.bodies[2].placement = Placement {
            rotation: [[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]],
            translation: [a, -d * s, d * c],
        };
        let grouped = standard_combinations(&chain);
        let names = ["XX", "XY", "XZ", "YY", "YZ", "ZZ", "MX", "MY", "MZ", "M"];
        let at = |name: &str, joint: usize| {
            14 * (joint - 1) + names.iter().position(|n| *n == name).unwrap_or(0)
        };
        let coefficient =
            |of: (&str, usize), on: (&str, usize)| grouped[at(of.0, of.1)].0[at(on.0, on.1)];
        let expected = [
            (("XX", 3), ("XX", 3), 1.0),
            (("XX", 3), ("YY", 3), -1.0),
            (("XY", 2), ("MZ", 3), a * s),
            (("XY", 2), ("M", 3), a * d * s),
            (("XZ", 2), ("MZ", 3), -a * c),
            (("XZ", 2), ("M", 3), -a * d * c),
            (("YZ", 2), ("YY", 3), c * s),
            (("YZ", 2), ("MZ", 3), 2.0 * d * c * s),
            (("YZ", 2), ("M", 3), d * d * c * s),
            (("ZZ", 2), ("YY", 3), s * s),
            (("ZZ", 2), ("MZ", 3), 2.0 * d * s * s),
            (("ZZ", 2), ("M", 3), d * d * s * s + a * a),
            (("MX", 2), ("M", 3), a),
            (("MY", 2), ("MZ", 3), -s),
            (("MY", 2), ("M", 3), -d * s),
        ];
        for (of, on, value) in expected {
            let got = coefficient(of, on);
            assert!(
                (got - value).abs() < 1e-15,
                "{of:?} on {on:?}: {got} vs {value}"
            );
        }
        for eliminated in [
            ("YY", 3),
            ("MZ", 3),
            ("M", 3),
            ("YY", 2),
            ("MZ", 2),
            ("M", 2),
        ] {
            assert!(
                grouped[at(eliminated.0, eliminated.1)]
                    .0
                    .iter()
                    .all(|&x| x == 0.0),
                "{eliminated:?}"
            );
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
