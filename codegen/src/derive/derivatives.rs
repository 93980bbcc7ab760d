//! The derivatives of the dynamics and of the Jacobian, by forward-mode
//! differentiation of their graphs (graph/diff.rs).
//!
//! ```text
//! d tau / d q_j, d tau / d qd_j     one forward pass over tau per coordinate
//! d qdd / d x  = -M^-1 d tau / d x  with qdd := forward_dynamics(q, qd, tau),
//!                                   x = q or qd (M qdd + h = tau
//!                                   differentiated with tau fixed); the
//!                                   product is taken at run time
//! d qdd / d tau = M^-1
//! J-dot        = sum_j dJ/dq_j qd_j the Jacobian along the motion
//! ```
//!
//! Coulomb friction's sgn(qd) differentiates to 0: the derivatives hold away
//! from qd = 0, where it jumps.

use super::Inputs;
use crate::graph::{diff, Graph, Id};
use std::collections::HashMap;

/// (d tau / d q, d tau / d qd) of `tau`, one column (n entries) per joint.
pub fn inverse_dynamics(g: &mut Graph, tau: &[Id], inputs: &Inputs) -> (Columns, Columns) {
    let mut column = |symbol: Id| diff::derivatives(g, tau, symbol);
    let dq = inputs.q.iter().map(|&q| column(q)).collect();
    let dqd = inputs.qd.iter().map(|&qd| column(qd)).collect();
    (dq, dqd)
}

/// Matrices as columns: entry `[j][i]` is row i of column j.
pub type Columns = Vec<Vec<Id>>;

/// (d tau / d q, d tau / d qd) at qdd = forward_dynamics(q, qd, tau), one
/// column per joint: `dtau` (from [`inverse_dynamics`]) with the qdd symbols
/// replaced by forward dynamics' nodes. The derivatives of forward dynamics
/// are -M^-1 times these; the generated function multiplies at run time
/// (`projdyn::derivatives::forward_from_inverse`).
pub fn at_forward_dynamics(
    g: &mut Graph,
    dtau: (&Columns, &Columns),
    inputs: &Inputs,
    forward_dynamics: &[Id],
) -> (Columns, Columns) {
    let at_forward_dynamics: HashMap<Id, Id> = inputs
        .qdd
        .iter()
        .copied()
        .zip(forward_dynamics.iter().copied())
        .collect();
    let mut column = |dtau: &Vec<Id>| g.substitute(dtau, &at_forward_dynamics);
    let dq = dtau.0.iter().map(&mut column).collect();
    let dqd = dtau.1.iter().map(&mut column).collect();
    (dq, dqd)
}

/// J-dot, one column (6 entries) per joint: each column of `jacobian`
/// differentiated along the motion, q_j moving at qd_j.
pub fn jacobian(g: &mut Graph, jacobian: &[[Id; 6]], inputs: &Inputs) -> Vec<[Id; 6]> {
    let seeds: Vec<(Id, Id)> = inputs
        .q
        .iter()
        .copied()
        .zip(inputs.qd.iter().copied())
        .collect();
    jacobian
        .iter()
        .map(|column| {
            let d = diff::directional(g, column, &seeds);
            [d[0], d[1], d[2], d[3], d[4], d[5]]
        })
        .collect()
}
