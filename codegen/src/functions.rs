//! The functions the generator makes, as data: each one's name, arguments,
//! meaning, the derivation stages it needs and the graph nodes of its
//! result. The emitter (Rust source) and any other back end read this one
//! table, so a function is added in one place.
//!
//! | function | arguments | result | stages |
//! |---|---|---|---|
//! | forward_kinematics | q | 4 x 4 tool pose | kinematics |
//! | jacobian | q | 6 x n | kinematics |
//! | jacobian_dot_qd | q, qd | 6 | kinematics |
//! | mass_matrix | q | n x n | dynamics |
//! | coriolis, gravity, friction | q, qd / q / qd | n | dynamics |
//! | dynamics | q, qd | M, b, g, friction | dynamics |
//! | kinematics | q, qd | pose, J, J-dot qd | kinematics |
//! | inverse_dynamics | q, qd, qdd | n | dynamics |
//! | mass_matrix_inverse | q | n x n | forward |
//! | forward_dynamics | q, qd, tau | n | forward |
//! | jacobian_derivative | q, qd | 6 x n | jacobian_derivative |
//! | inverse_dynamics_derivatives | q, qd, qdd | 2 of n x n | inverse_derivatives |
//! | forward_dynamics_derivatives | q, qd, tau | 3 of n x n | forward_derivatives |
//! | regressor, base_regressor, payload_regressor | q, qd, qdd | n x P, n x B, n x 10 | parameters |

use crate::derive::derivatives::{OnLanes, Seed};
use crate::derive::{Derivation, Stages};
use crate::graph::Id;

/// One entry of a function's result: a node's value, or one lane of it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Entry {
    /// The node.
    pub node: Id,
    /// The lane, for a node on lanes (a node on none is the same in all).
    pub lane: Option<usize>,
}

impl From<Id> for Entry {
    fn from(node: Id) -> Self {
        Entry { node, lane: None }
    }
}

/// One generated function.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
#[non_exhaustive]
pub enum Function {
    /// The tool pose.
    ForwardKinematics,
    /// The geometric Jacobian.
    Jacobian,
    /// J-dot qd.
    JacobianDotQd,
    /// M(q).
    MassMatrix,
    /// b(q, qd).
    Coriolis,
    /// g(q).
    Gravity,
    /// Joint friction.
    Friction,
    /// M, b, g and friction in one pass.
    Dynamics,
    /// Pose, J and J-dot qd in one pass.
    Kinematics,
    /// tau(q, qd, qdd).
    InverseDynamics,
    /// M(q)^-1.
    MassMatrixInverse,
    /// qdd(q, qd, tau).
    ForwardDynamics,
    /// J-dot.
    JacobianDerivative,
    /// d tau / d q, d tau / d qd.
    InverseDynamicsDerivatives,
    /// d qdd / d q, d qdd / d qd, d qdd / d tau.
    ForwardDynamicsDerivatives,
    /// Y(q, qd, qdd).
    Regressor,
    /// Y_b(q, qd, qdd).
    BaseRegressor,
    /// Y_p(q, qd, qdd).
    PayloadRegressor,
}

/// One part of a function's result: a matrix (a vector is one column) and
/// how its entries lie in [`Function::outputs`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Part {
    /// Its name (`pose`, `mass_matrix`, `dq` ...).
    pub name: &'static str,
    /// Rows.
    pub rows: usize,
    /// Columns.
    pub cols: usize,
    /// Whether its entries come row by row (the tool pose) rather than
    /// column by column (everything else).
    pub row_major: bool,
    /// Whether it is a vector (tau, g, J-dot qd ...), not a matrix that
    /// happens to have one column (a 1-joint robot's mass matrix): how a
    /// caller with n-dimensional arrays shapes it.
    pub vector: bool,
}

impl Part {
    const fn columns(name: &'static str, rows: usize, cols: usize) -> Part {
        Part {
            name,
            rows,
            cols,
            row_major: false,
            vector: false,
        }
    }

    const fn vector(name: &'static str, rows: usize) -> Part {
        Part {
            vector: true,
            ..Part::columns(name, rows, 1)
        }
    }

    /// Entries.
    pub fn len(&self) -> usize {
        self.rows * self.cols
    }

    /// Whether it has no entries.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// The trait a generated function is a method of.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Trait {
    /// `projdyn::RobotModel`.
    Robot,
    /// `projdyn::parameters::LinearInParameters`.
    Parameters,
    /// `projdyn::payload::CarriesPayload`.
    Payload,
}

impl Function {
    /// Every function, in emission order.
    pub const ALL: [Function; 18] = [
        Function::ForwardKinematics,
        Function::Jacobian,
        Function::JacobianDotQd,
        Function::MassMatrix,
        Function::Coriolis,
        Function::Gravity,
        Function::Friction,
        Function::Dynamics,
        Function::Kinematics,
        Function::InverseDynamics,
        Function::MassMatrixInverse,
        Function::ForwardDynamics,
        Function::JacobianDerivative,
        Function::InverseDynamicsDerivatives,
        Function::ForwardDynamicsDerivatives,
        Function::Regressor,
        Function::BaseRegressor,
        Function::PayloadRegressor,
    ];

    /// Its name, as generated code and the runtime's traits spell it.
    pub fn name(self) -> &'static str {
        match self {
            Function::ForwardKinematics => "forward_kinematics",
            Function::Jacobian => "jacobian",
            Function::JacobianDotQd => "jacobian_dot_qd",
            Function::MassMatrix => "mass_matrix",
            Function::Coriolis => "coriolis",
            Function::Gravity => "gravity",
            Function::Friction => "friction",
            Function::Dynamics => "dynamics",
            Function::Kinematics => "kinematics",
            Function::InverseDynamics => "inverse_dynamics",
            Function::MassMatrixInverse => "mass_matrix_inverse",
            Function::ForwardDynamics => "forward_dynamics",
            Function::JacobianDerivative => "jacobian_derivative",
            Function::InverseDynamicsDerivatives => "inverse_dynamics_derivatives",
            Function::ForwardDynamicsDerivatives => "forward_dynamics_derivatives",
            Function::Regressor => "regressor",
            Function::BaseRegressor => "base_regressor",
            Function::PayloadRegressor => "payload_regressor",
        }
    }

    /// Its position in [`Function::ALL`], for tables indexed by function.
    pub fn index(self) -> usize {
        self as usize
    }

    /// The function named `name`.
    pub fn from_name(name: &str) -> Option<Function> {
        Function::ALL.into_iter().find(|f| f.name() == name)
    }

    /// Its argument vectors, in order: `q`, `qd`, `qdd`, `tau`.
    pub fn arguments(self) -> &'static [&'static str] {
        match self {
            Function::ForwardKinematics
            | Function::Jacobian
            | Function::MassMatrix
            | Function::Gravity
            | Function::MassMatrixInverse => &["q"],
            Function::Friction => &["qd"],
            Function::JacobianDotQd
            | Function::Coriolis
            | Function::Dynamics
            | Function::Kinematics
            | Function::JacobianDerivative => &["q", "qd"],
            Function::ForwardDynamics | Function::ForwardDynamicsDerivatives => &["q", "qd", "tau"],
            Function::InverseDynamics
            | Function::InverseDynamicsDerivatives
            | Function::Regressor
            | Function::BaseRegressor
            | Function::PayloadRegressor => &["q", "qd", "qdd"],
        }
    }

    /// What it computes, with sizes, frames and units: the first line of its doc.
    pub fn summary(self) -> &'static str {
        match self {
            Function::ForwardKinematics => "Tool frame in the base frame, a 4x4 homogeneous transform (m).",
            Function::Jacobian => "Geometric Jacobian J(q) (6 x DOF): rows 0-2 the linear velocity of the tool origin, rows 3-5 the angular velocity, base frame.",
            Function::JacobianDotQd => "J-dot(q, qd) * qd (6): the tool's linear and angular acceleration at qdd = 0, base frame.",
            Function::MassMatrix => "Joint-space inertia matrix M(q) (DOF x DOF), symmetric positive definite, each joint's armature on its diagonal.",
            Function::Coriolis => "Coriolis and centrifugal torques b(q, qd) = C(q, qd) qd (DOF), without gravity.",
            Function::Gravity => "Gravity torques g(q) (DOF).",
            Function::Friction => "Joint friction viscous qd + coulomb sgn(qd) + offset (DOF), sgn(0) = 0: N m (N for prismatic joints).",
            Function::Dynamics => "M(q), b(q, qd), g(q) and friction(qd) in one pass, sharing every common subexpression: what a controller needs each sample.",
            Function::Kinematics => "The tool pose, J(q) and J-dot qd in one pass, sharing every common subexpression.",
            Function::InverseDynamics => "Inverse dynamics tau = M(q) qdd + b(q, qd) + g(q) + friction(qd) (DOF): the joint torques (N m) or forces (N) the motors deliver.",
            Function::MassMatrixInverse => "The inverse of the joint-space inertia matrix, M(q)^-1 (DOF x DOF), symmetric positive definite.",
            Function::ForwardDynamics => "Forward dynamics qdd(q, qd, tau) (DOF): the joint accelerations with M(q) qdd + b(q, qd) + g(q) + friction(qd) = tau.",
            Function::JacobianDerivative => "J-dot(q, qd) (6 x DOF), the time derivative of the geometric Jacobian: rows as in `jacobian`, base frame; J-dot qd is `jacobian_dot_qd`.",
            Function::InverseDynamicsDerivatives => "The derivatives of inverse dynamics (d tau / d q, d tau / d qd), each DOF x DOF, column j the derivative by joint j: friction's viscous part included, its Coulomb part's derivative zero (it is away from qd = 0, where sgn jumps). d tau / d qdd is M(q).",
            Function::ForwardDynamicsDerivatives => "The derivatives of forward dynamics (d qdd / d q, d qdd / d qd, d qdd / d tau = M(q)^-1), each DOF x DOF, column j the derivative by joint j (by tau_j for the last), at qdd = forward_dynamics(q, qd, tau); friction as in `inverse_dynamics_derivatives`.",
            Function::Regressor => "The regressor Y(q, qd, qdd) (DOF x STANDARD_PARAMETER_COUNT): `regressor * STANDARD_PARAMETERS` is `inverse_dynamics`, column k the torques per unit of standard parameter k (`STANDARD_PARAMETER_NAMES`).",
            Function::BaseRegressor => "The base regressor (DOF x BASE_PARAMETER_COUNT), the columns of `regressor` for the base parameters: `base_regressor * BASE_PARAMETERS` is `inverse_dynamics`, and stacked over exciting states it has full column rank.",
            Function::PayloadRegressor => "The payload's regressor Y_p(q, qd, qdd) (DOF x 10): the joint torques of a rigid body fixed to the tool frame, per unit of each of its parameters XXp, XYp, XZp, YYp, YZp, ZZp (inertia about the tool origin, tool axes), MXp, MYp, MZp (first moment m c, tool frame), Mp (mass); `projdyn::payload::WithPayload` adds Y_p pi to inverse dynamics.",
        }
    }

    /// How it is derived, for its doc: "by `algorithm`".
    pub fn algorithm(self) -> &'static str {
        match self {
            Function::ForwardKinematics => "forward recursion of body poses",
            Function::Jacobian => "base-frame joint axes, z_i x (p_tool - p_i) for revolute joints",
            Function::JacobianDotQd => "Newton-Euler forward pass with qdd = 0 and no gravity",
            Function::MassMatrix => "composite-rigid-body algorithm",
            Function::Coriolis => "recursive Newton-Euler with qdd = 0 and no gravity",
            Function::Gravity => "recursive Newton-Euler with qd = qdd = 0",
            Function::Friction => "each joint's friction coefficients",
            Function::Dynamics => "the composite-rigid-body algorithm and recursive Newton-Euler on one expression graph",
            Function::Kinematics => "the forward recursion of body poses and the Newton-Euler forward pass on one expression graph",
            Function::InverseDynamics => "recursive Newton-Euler",
            Function::MassMatrixInverse => "the composite-rigid-body algorithm and a symbolic LDL^T of M, inverted through its factors",
            Function::ForwardDynamics => "the composite-rigid-body algorithm, recursive Newton-Euler and a symbolic LDL^T solve of M",
            Function::JacobianDerivative => "forward-mode differentiation of the Jacobian along qd",
            Function::InverseDynamicsDerivatives => "forward-mode differentiation of the recursive Newton-Euler expression graph",
            Function::ForwardDynamicsDerivatives => "the forward-mode derivatives of recursive Newton-Euler at qdd = forward_dynamics and M^-1 by a symbolic LDL^T of M, in closed form, then the products -M^-1 d tau by `projdyn::derivatives::forward_from_inverse` (2 DOF^3 multiply-adds, not in the count below)",
            Function::Regressor => "forward-mode differentiation of recursive Newton-Euler by its inertial, armature and friction parameters as symbols",
            Function::BaseRegressor => "the regressor's columns of the base parameters",
            Function::PayloadRegressor => "recursive Newton-Euler with the payload's parameters as symbols on the last body, differentiated by them",
        }
    }

    /// The trait whose method of the same name calls it.
    pub fn method_of(self) -> Trait {
        match self {
            Function::Regressor | Function::BaseRegressor => Trait::Parameters,
            Function::PayloadRegressor => Trait::Payload,
            _ => Trait::Robot,
        }
    }

    /// The derivation stages its result needs.
    pub fn stages(self) -> Stages {
        let mut stages = Stages::NONE;
        match self {
            Function::ForwardKinematics
            | Function::Jacobian
            | Function::JacobianDotQd
            | Function::Kinematics => stages.kinematics = true,
            Function::MassMatrix
            | Function::Coriolis
            | Function::Gravity
            | Function::Friction
            | Function::Dynamics
            | Function::InverseDynamics => stages.dynamics = true,
            Function::MassMatrixInverse | Function::ForwardDynamics => stages.forward = true,
            Function::JacobianDerivative => stages.jacobian_derivative = true,
            // On lanes too: what `entries` takes where it is shorter.
            Function::InverseDynamicsDerivatives => {
                stages.inverse_derivatives = true;
                stages.lanes = true;
            }
            Function::ForwardDynamicsDerivatives => {
                stages.forward_derivatives = true;
                stages.lanes = true;
            }
            Function::Regressor | Function::BaseRegressor | Function::PayloadRegressor => {
                stages.parameters = true;
                stages.regressor_lanes = true;
            }
        }
        stages.with_prerequisites()
    }

    /// The parts of its result, in output order, for a robot of `dof`
    /// joints with `standard` standard and `base` base parameters. Every
    /// function's outputs are these parts' entries one after the other,
    /// except `forward_dynamics_derivatives`, whose outputs are d tau / d q
    /// and d tau / d qd at qdd = forward dynamics and M^-1, from which a back
    /// end forms its three parts (d qdd = -M^-1 d tau).
    pub fn parts(self, dof: usize, standard: usize, base: usize) -> Vec<Part> {
        let n = dof;
        let pose = Part {
            row_major: true,
            ..Part::columns("pose", 4, 4)
        };
        let vector = |name| Part::vector(name, n);
        let square = |name| Part::columns(name, n, n);
        match self {
            Function::ForwardKinematics => vec![pose],
            Function::Jacobian => vec![Part::columns("jacobian", 6, n)],
            Function::JacobianDotQd => vec![Part::vector("jacobian_dot_qd", 6)],
            Function::JacobianDerivative => vec![Part::columns("jacobian_derivative", 6, n)],
            Function::MassMatrix => vec![square("mass_matrix")],
            Function::MassMatrixInverse => vec![square("mass_matrix_inverse")],
            Function::Coriolis => vec![vector("coriolis")],
            Function::Gravity => vec![vector("gravity")],
            Function::Friction => vec![vector("friction")],
            Function::InverseDynamics => vec![vector("tau")],
            Function::ForwardDynamics => vec![vector("qdd")],
            Function::Dynamics => vec![
                square("mass_matrix"),
                vector("coriolis"),
                vector("gravity"),
                vector("friction"),
            ],
            Function::Kinematics => vec![
                pose,
                Part::columns("jacobian", 6, n),
                Part::vector("jacobian_dot_qd", 6),
            ],
            Function::InverseDynamicsDerivatives => vec![square("dtau_dq"), square("dtau_dqd")],
            Function::ForwardDynamicsDerivatives => {
                vec![square("dqdd_dq"), square("dqdd_dqd"), square("dqdd_dtau")]
            }
            Function::Regressor => vec![Part::columns("regressor", n, standard)],
            Function::BaseRegressor => vec![Part::columns("base_regressor", n, base)],
            Function::PayloadRegressor => vec![Part::columns("payload_regressor", n, 10)],
        }
    }

    /// The graph nodes of its result, in the order the result lays them
    /// out: the tool pose row by row, every other matrix column by column,
    /// the parts of a combined result one after the other. None when the
    /// derivation did not build its stages.
    pub fn outputs(self, derivation: &Derivation) -> Option<Vec<Id>> {
        let out = &derivation.outputs;
        let columns = |m: &[Vec<Id>]| m.concat();
        Some(match self {
            Function::ForwardKinematics => out.kinematics.as_ref()?.forward_kinematics.concat(),
            Function::Jacobian => out.kinematics.as_ref()?.jacobian.concat(),
            Function::JacobianDotQd => out.kinematics.as_ref()?.jacobian_dot_qd.to_vec(),
            // M and M^-1 are symmetric: row by row is column by column.
            Function::MassMatrix => columns(&out.dynamics.as_ref()?.mass_matrix),
            Function::Coriolis => out.dynamics.as_ref()?.coriolis.clone(),
            Function::Gravity => out.dynamics.as_ref()?.gravity.clone(),
            Function::Friction => out.dynamics.as_ref()?.friction.clone(),
            Function::Dynamics => {
                let d = out.dynamics.as_ref()?;
                [
                    columns(&d.mass_matrix),
                    d.coriolis.clone(),
                    d.gravity.clone(),
                    d.friction.clone(),
                ]
                .concat()
            }
            Function::Kinematics => {
                let k = out.kinematics.as_ref()?;
                [
                    k.forward_kinematics.concat(),
                    k.jacobian.concat(),
                    k.jacobian_dot_qd.to_vec(),
                ]
                .concat()
            }
            Function::InverseDynamics => out.dynamics.as_ref()?.inverse_dynamics.clone(),
            Function::MassMatrixInverse => columns(&out.forward.as_ref()?.mass_matrix_inverse),
            Function::ForwardDynamics => out.forward.as_ref()?.forward_dynamics.clone(),
            Function::JacobianDerivative => out.jacobian_derivative.as_ref()?.concat(),
            Function::InverseDynamicsDerivatives => {
                let d = out.inverse_derivatives.as_ref()?;
                [d.dq.concat(), d.dqd.concat()].concat()
            }
            Function::ForwardDynamicsDerivatives => {
                let d = out.forward_derivatives.as_ref()?;
                let inverse = columns(&out.forward.as_ref()?.mass_matrix_inverse);
                [d.dtau_dq.concat(), d.dtau_dqd.concat(), inverse].concat()
            }
            Function::Regressor => out.parameters.as_ref()?.regressor.concat(),
            Function::BaseRegressor => {
                let p = out.parameters.as_ref()?;
                p.base
                    .columns
                    .iter()
                    .flat_map(|&k| p.regressor[k].iter().copied())
                    .collect()
            }
            Function::PayloadRegressor => out.parameters.as_ref()?.payload_regressor.concat(),
        })
    }

    /// What one lane of its tangent programs is, where [`Function::entries`]
    /// puts them on lanes.
    pub fn lane_meaning(self) -> &'static str {
        match self {
            Function::Regressor => "the column of one standard parameter",
            Function::BaseRegressor => "the column of one base parameter",
            Function::PayloadRegressor => "the column of one payload parameter",
            _ => "the derivative by one joint coordinate",
        }
    }

    /// The entries of its result, in output order: its [`Function::outputs`],
    /// or, for the two derivative functions and the three regressors,
    /// where the derivation built their columns on lanes and they take
    /// fewer instructions so, lanes of the tangent programs
    /// ([`crate::derive::derivatives::grouped`]). `lane_cost`: the
    /// instructions a back end spends on one operation on four lanes (the
    /// emitter 1, one AVX instruction; Cranelift's 128-bit vectors 2). The
    /// derivatives on lanes at cost 1: every bundled robot but the planar
    /// 2R; at cost 2: the Panda.
    pub fn entries(self, derivation: &Derivation, lane_cost: usize) -> Option<Vec<Entry>> {
        let outputs = self.outputs(derivation)?;
        let n = derivation.inputs.q.len();
        let lanes = derivation.outputs.lanes.as_ref();
        // Each column's seed, in output order (a column without one, M^-1
        // of the forward derivatives, is its nodes).
        let (tangents, seeds): (_, Vec<Seed>) = match self {
            Function::InverseDynamicsDerivatives | Function::ForwardDynamicsDerivatives => {
                let tangents = match self {
                    Function::InverseDynamicsDerivatives => lanes.and_then(|l| l.inverse.as_ref()),
                    _ => lanes.and_then(|l| l.forward.as_ref()),
                };
                let seeds = (0..n).map(Seed::Q).chain((0..n).map(Seed::Qd)).collect();
                (tangents, seeds)
            }
            Function::Regressor => {
                let count = derivation.outputs.parameters.as_ref()?.regressor.len();
                let tangents = lanes.and_then(|l| l.regressor.as_ref());
                (tangents, (0..count).map(Seed::Parameter).collect())
            }
            Function::BaseRegressor => {
                let base = &derivation.outputs.parameters.as_ref()?.base;
                let tangents = lanes.and_then(|l| l.base_regressor.as_ref());
                (
                    tangents,
                    base.columns.iter().copied().map(Seed::Parameter).collect(),
                )
            }
            Function::PayloadRegressor => {
                let count = derivation
                    .outputs
                    .parameters
                    .as_ref()?
                    .payload_regressor
                    .len();
                let tangents = lanes.and_then(|l| l.payload_regressor.as_ref());
                (tangents, (0..count).map(Seed::Parameter).collect())
            }
            _ => (None, vec![]),
        };
        let columns: Vec<Entry> = outputs.iter().copied().map(Entry::from).collect();
        let Some(tangents) = tangents else {
            return Some(columns);
        };
        let on_lanes = lane_entries(tangents, &outputs, n, &seeds);
        let cost = |entries: &[Entry]| {
            let nodes: Vec<Id> = entries.iter().map(|e| e.node).collect();
            let (all, on_lanes) = derivation.graph.count_split(&nodes);
            all.total() + lane_cost.saturating_sub(1) * on_lanes.total()
        };
        Some(if cost(&on_lanes) < cost(&columns) {
            on_lanes
        } else {
            columns
        })
    }
}

/// The entries of a function whose `outputs` are columns of `rows` entries,
/// column c differentiating by `seeds[c]`: a column whose seed is on lanes
/// is that lane of its group's tangents, any other (a seed left out, whose
/// column is 0, one on no lane, or a column past `seeds`) its own nodes.
fn lane_entries(tangents: &OnLanes, outputs: &[Id], rows: usize, seeds: &[Seed]) -> Vec<Entry> {
    let mut entries = Vec::with_capacity(outputs.len());
    for (c, column) in outputs.chunks(rows.max(1)).enumerate() {
        match seeds.get(c).and_then(|&seed| tangents.lane_of(seed)) {
            Some((group, lane)) => {
                entries.extend(tangents.groups[group].iter().map(|&node| Entry {
                    node,
                    lane: Some(lane),
                }))
            }
            None => entries.extend(column.iter().copied().map(Entry::from)),
        }
    }
    entries
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_function_is_found_by_its_name() {
        for f in Function::ALL {
            assert_eq!(Function::from_name(f.name()), Some(f));
        }
        assert_eq!(Function::from_name("rnea"), None);
    }

    /// Lanes where they save instructions at the back end's cost of an
    /// operation on them: at cost 1 the derivatives and the regressors of
    /// the Panda and the PUMA 560; at cost 2 the Panda's derivatives and
    /// payload regressor only (the other regressors' columns and the
    /// PUMA's are shorter there).
    #[test]
    fn the_derivatives_and_regressors_take_lanes_where_they_are_shorter_at_the_given_cost() {
        use Function::*;
        for (robot, panda) in [("panda", true), ("puma560", false)] {
            let path = format!("{}/../robots/{robot}.yaml", env!("CARGO_MANIFEST_DIR"));
            let chain = crate::parse::load_chain(std::path::Path::new(&path), robot, None)
                .map(|loaded| loaded.chain)
                .unwrap();
            let derivation = crate::derive::derive(&chain);
            for (function, at_two) in [
                (InverseDynamicsDerivatives, panda),
                (ForwardDynamicsDerivatives, panda),
                (Regressor, false),
                (BaseRegressor, false),
                (PayloadRegressor, panda),
            ] {
                let on_lanes = |cost| {
                    let entries = function.entries(&derivation, cost).unwrap();
                    assert_eq!(entries.len(), function.outputs(&derivation).unwrap().len());
                    entries.iter().any(|e| e.lane.is_some())
                };
                assert!(on_lanes(1), "{robot} {}", function.name());
                assert_eq!(on_lanes(2), at_two, "{robot} {}", function.name());
            }
        }
    }

    #[test]
    fn every_function_has_as_many_outputs_as_its_parts_have_entries() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../robots/planar_2r.yaml");
        let chain = crate::parse::load_chain(std::path::Path::new(path), "planar_2r.yaml", None)
            .map(|loaded| loaded.chain)
            .unwrap();
        let derivation = crate::derive::derive(&chain);
        let base = derivation.base_parameters().map_or(0, |b| b.columns.len());
        for f in Function::ALL {
            let entries: usize = f.parts(2, 28, base).iter().map(Part::len).sum();
            assert_eq!(
                f.outputs(&derivation).map(|o| o.len()),
                Some(entries),
                "{}",
                f.name()
            );
        }
    }

    #[test]
    fn a_partial_derivation_has_what_it_was_asked_for_and_nothing_later() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../robots/planar_2r.yaml");
        let chain = crate::parse::load_chain(std::path::Path::new(path), "planar_2r.yaml", None)
            .map(|loaded| loaded.chain)
            .unwrap();
        let derivation = crate::derive::derive_only(&chain, Function::ForwardDynamics.stages());
        assert!(Function::ForwardDynamics.outputs(&derivation).is_some());
        assert!(Function::MassMatrix.outputs(&derivation).is_some());
        assert!(Function::Jacobian.outputs(&derivation).is_none());
        assert!(Function::Regressor.outputs(&derivation).is_none());
        assert!(Function::InverseDynamicsDerivatives
            .outputs(&derivation)
            .is_none());
    }
}
