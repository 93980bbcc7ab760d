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
//! On lanes ([`on_lanes`]), what a generated module emits: the seeds in
//! joint order, (q1, qd1, q2, qd2), (q3, qd3, ..), [`LANES`] to a group, and
//! each group's tangent of tau as one directional derivative whose seeds are
//! lane symbols (1 in one lane, 0 in the others). Evaluated on lanes, lane k
//! of a group's tangent is d tau / d (its k-th seed). A group's tangent is
//! nonzero from its first joint on, so the grouping by joint keeps what the
//! per-coordinate passes skip, and the tangent program is written once per
//! group instead of once per seed. A seed whose column is 0 whatever the
//! state is left out. The Panda's d tau is 1,751 operations on 4 lanes and
//! 591 scalar ones, against 5,407 scalar ones in columns.
//!
//! Coulomb friction's sgn(qd) differentiates to 0: the derivatives hold away
//! from qd = 0, where it jumps.

use super::Inputs;
use crate::graph::{diff, Graph, Id, SymbolSource};
use std::collections::HashMap;

/// Seeds per group: the lanes of `projdyn::generated::Lanes`.
pub const LANES: usize = 4;

/// A coordinate a derivative is taken by.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Seed {
    /// q_j (0-based).
    Q(usize),
    /// qd_j (0-based).
    Qd(usize),
    /// Parameter k (0-based) of a regressor: its column k.
    Parameter(usize),
}

/// Derivatives as tangent programs on lanes: `groups[g]` seeds its lanes
/// with `seeds[g * LANES..]` and gives each output's tangent.
#[derive(Clone, Debug)]
pub struct OnLanes {
    /// The seeds, in lane order, [`LANES`] to a group: (q1, qd1, q2, qd2,
    /// ..) but those whose derivative is 0 whatever the state (q1 about a
    /// vertical axis); `None` for a lane no seed takes (a group left short).
    pub seeds: Vec<Option<Seed>>,
    /// Per group, one tangent node per output; lane k of group g's
    /// tangent of output i is d output_i / d `seeds[g * LANES + k]`.
    pub groups: Vec<Vec<Id>>,
}

impl OnLanes {
    /// The (group, lane) carrying seed `seed`.
    pub fn lane_of(&self, seed: Seed) -> Option<(usize, usize)> {
        let position = self.seeds.iter().position(|&s| s == Some(seed))?;
        Some((position / LANES, position % LANES))
    }
}

/// The tangents of `outputs` (functions of q and qd) on lanes, seeds in
/// joint order, those whose `columns` (d outputs / d q and d / d qd, as
/// [`inverse_dynamics`] gives them) are all 0 left out.
pub fn on_lanes(
    g: &mut Graph,
    outputs: &[Id],
    columns: (&Columns, &Columns),
    inputs: &Inputs,
) -> OnLanes {
    let zero = g.zero();
    let moves = |column: &Vec<Id>| column.iter().any(|&id| id != zero);
    let seeds: Vec<(Seed, Id)> = (0..inputs.q.len())
        .flat_map(|j| [(Seed::Q(j), inputs.q[j]), (Seed::Qd(j), inputs.qd[j])])
        .filter(|&(seed, _)| match seed {
            Seed::Q(j) => moves(&columns.0[j]),
            Seed::Qd(j) => moves(&columns.1[j]),
            Seed::Parameter(_) => false,
        })
        .collect();
    let groups: Vec<&[(Seed, Id)]> = seeds.chunks(LANES).collect();
    grouped(g, outputs, &groups)
}

/// The tangents of `outputs` on lanes, one group of at most [`LANES`]
/// seeds (each with the symbol it differentiates by) per entry of `groups`,
/// in the order given; the lanes a short group leaves are `None`.
pub fn grouped(g: &mut Graph, outputs: &[Id], groups: &[&[(Seed, Id)]]) -> OnLanes {
    let lanes: Vec<Id> = (0..LANES)
        .map(|lane| g.symbol(&format!("seed{}", lane + 1), SymbolSource::Lane { lane }))
        .collect();
    let mut seeds = Vec::with_capacity(groups.len() * LANES);
    let mut tangents = Vec::with_capacity(groups.len());
    for group in groups {
        let group = &group[..group.len().min(LANES)];
        let seeded: Vec<(Id, Id)> = group
            .iter()
            .zip(&lanes)
            .map(|(&(_, symbol), &lane)| (symbol, lane))
            .collect();
        tangents.push(diff::directional(g, outputs, &seeded));
        seeds.extend(group.iter().map(|&(seed, _)| Some(seed)));
        seeds.extend((group.len()..LANES).map(|_| None));
    }
    OnLanes {
        seeds,
        groups: tangents,
    }
}

/// `on_lanes` with the qdd symbols replaced by forward dynamics' nodes: the
/// tangents of tau at qdd = forward dynamics (see [`at_forward_dynamics`]).
pub fn on_lanes_at_forward_dynamics(
    g: &mut Graph,
    tangents: &OnLanes,
    inputs: &Inputs,
    forward_dynamics: &[Id],
) -> OnLanes {
    let at_forward_dynamics = qdd_at(inputs, forward_dynamics);
    OnLanes {
        seeds: tangents.seeds.clone(),
        groups: tangents
            .groups
            .iter()
            .map(|group| g.substitute(group, &at_forward_dynamics))
            .collect(),
    }
}

/// Each qdd symbol's replacement: its node of forward dynamics.
fn qdd_at(inputs: &Inputs, forward_dynamics: &[Id]) -> HashMap<Id, Id> {
    inputs
        .qdd
        .iter()
        .copied()
        .zip(forward_dynamics.iter().copied())
        .collect()
}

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
    let at_forward_dynamics = qdd_at(inputs, forward_dynamics);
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::graph::Node;

    /// Each lane of each group, evaluated with its seed 1 and the others 0,
    /// is its seed's column (the same graph arithmetic, zeros added), on
    /// the Panda (d tau / d q1 = 0 is left out) and the PUMA 560, at qdd
    /// and at qdd = forward dynamics.
    #[test]
    fn each_lane_of_a_group_is_the_column_of_its_seed() {
        for robot in ["panda", "puma560"] {
            let path = format!("{}/../robots/{robot}.yaml", env!("CARGO_MANIFEST_DIR"));
            let chain = crate::parse::load_chain(std::path::Path::new(&path), robot, None)
                .map(|loaded| loaded.chain)
                .unwrap();
            let d = crate::derive::derive(&chain);
            let lanes = d.outputs.lanes.as_ref().unwrap();
            let inverse = d.outputs.inverse_derivatives.as_ref().unwrap();
            let forward = d.outputs.forward_derivatives.as_ref().unwrap();
            let pairs = [
                (lanes.inverse.as_ref().unwrap(), (&inverse.dq, &inverse.dqd)),
                (
                    lanes.forward.as_ref().unwrap(),
                    (&forward.dtau_dq, &forward.dtau_dqd),
                ),
            ];
            let g = &d.graph;
            let lane_symbols: Vec<(usize, usize)> = g
                .symbols()
                .iter()
                .enumerate()
                .filter_map(|(i, s)| match s.source {
                    SymbolSource::Lane { lane } => Some((i, lane)),
                    _ => None,
                })
                .collect();
            assert_eq!(lane_symbols.len(), LANES, "{robot}");
            for (tangents, (dq, dqd)) in pairs {
                let n = dq.len();
                for j in 0..n {
                    for (seed, column) in [(Seed::Q(j), &dq[j]), (Seed::Qd(j), &dqd[j])] {
                        let Some((group, lane)) = tangents.lane_of(seed) else {
                            assert!(column.iter().all(|&c| g.node(c) == Node::Const(0)));
                            continue;
                        };
                        let mut values: Vec<f64> = (0..g.symbols().len())
                            .map(|i| 0.3 + 0.17 * i as f64)
                            .collect();
                        for &(symbol, k) in &lane_symbols {
                            values[symbol] = if k == lane { 1.0 } else { 0.0 };
                        }
                        let at = g.evaluate(&values);
                        for (i, &c) in column.iter().enumerate() {
                            let (a, b) = (at[tangents.groups[group][i].index()], at[c.index()]);
                            assert!(
                                (a - b).abs() <= 1e-12 * (1.0 + b.abs()),
                                "{robot} {seed:?} row {i}: {a} against {b}"
                            );
                        }
                    }
                }
            }
        }
    }
}
