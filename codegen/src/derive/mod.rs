//! Symbolic derivation: every quantity of a robot as nodes of one graph.
//!
//! | output                | algorithm                                   | file          |
//! |-----------------------|---------------------------------------------|---------------|
//! | forward_kinematics    | forward recursion of body poses             | kinematics.rs |
//! | jacobian              | geometric Jacobian from base-frame axes     | kinematics.rs |
//! | jacobian_dot_qd       | RNEA forward pass with qdd = 0, no gravity  | kinematics.rs |
//! | (parameters)          | grouping of what a joint cannot move        | grouping.rs   |
//! | mass_matrix           | composite-rigid-body algorithm              | crba.rs       |
//! | coriolis, gravity, id | recursive Newton-Euler                      | rnea.rs       |
//! | friction              | viscous, Coulomb and offset per joint       | actuator.rs   |
//! | mass_matrix_inverse, forward_dynamics | symbolic LDL^T of M           | ldl.rs        |
//! | inverse_dynamics_derivatives | forward-mode differentiation of tau | derivatives.rs |
//! | forward_dynamics_derivatives | -M^-1 d tau at qdd = forward dynamics | derivatives.rs |
//! | jacobian_derivative   | J differentiated along qd (J-dot)           | derivatives.rs |
//! | regressor             | tau differentiated by symbolic parameters   | regressor.rs  |
//! | (base parameters)     | independent columns of Y at random states   | base.rs       |
//! | payload_regressor     | a tool-frame body's torques, by parameter   | regressor.rs  |
//!
//! The armature enters M's diagonal (crba.rs) and inverse dynamics; friction
//! enters inverse dynamics; b and g are the rigid bodies' alone.
//!
//! The functions share the graph, so a subexpression two of them need is one
//! node; the emitter gives each function only the nodes it reaches.

pub mod actuator;
pub mod base;
pub mod crba;
pub mod derivatives;
pub mod grouping;
pub mod joints;
pub mod kinematics;
pub mod ldl;
pub mod regressor;
pub mod rnea;
pub mod spatial;

use crate::chain::Chain;
use crate::graph::{Graph, Id, SymbolSource};

/// The symbols of the joint state and the sines and cosines of revolute angles.
#[derive(Clone, Debug)]
pub struct Inputs {
    /// Joint positions q1..qn.
    pub q: Vec<Id>,
    /// Joint velocities qd1..qdn.
    pub qd: Vec<Id>,
    /// Joint accelerations qdd1..qddn.
    pub qdd: Vec<Id>,
    /// Joint torques tau1..taun (forward dynamics' input; made after every
    /// other node, so the rest of the graph is numbered as without it).
    pub tau: Vec<Id>,
}

/// The symbols `name1..namen` of the argument vector `name`.
fn input_vector(g: &mut Graph, name: &'static str, n: usize) -> Vec<Id> {
    (0..n)
        .map(|i| {
            let source = SymbolSource::Input {
                vector: name,
                index: i,
            };
            g.symbol(&format!("{name}{}", i + 1), source)
        })
        .collect()
}

impl Inputs {
    /// Creates the input symbols of an `n`-joint robot (tau empty until
    /// [`Inputs::add_torques`]).
    pub fn new(g: &mut Graph, n: usize) -> Self {
        Inputs {
            q: input_vector(g, "q", n),
            qd: input_vector(g, "qd", n),
            qdd: input_vector(g, "qdd", n),
            tau: vec![],
        }
    }

    /// Creates tau1..taun.
    pub fn add_torques(&mut self, g: &mut Graph) {
        self.tau = input_vector(g, "tau", self.q.len());
    }

    /// `(sin q_i, cos q_i)`, named `s{i+1}` and `c{i+1}`.
    pub fn sin_cos(&self, g: &mut Graph, i: usize) -> (Id, Id) {
        let s = g.sin(self.q[i]);
        let c = g.cos(self.q[i]);
        (
            g.name(s, format!("s{}", i + 1)),
            g.name(c, format!("c{}", i + 1)),
        )
    }
}

/// The outputs of every generated function, as graph nodes.
#[derive(Clone, Debug)]
pub struct Outputs {
    /// Tool pose, row-major 4x4.
    pub forward_kinematics: [[Id; 4]; 4],
    /// 6 x n geometric Jacobian, one column (6 entries) per joint.
    pub jacobian: Vec<[Id; 6]>,
    /// J-dot * qd (6).
    pub jacobian_dot_qd: [Id; 6],
    /// Mass matrix, row-major n x n, symmetric by construction.
    pub mass_matrix: Vec<Vec<Id>>,
    /// Coriolis and centrifugal torques b (n).
    pub coriolis: Vec<Id>,
    /// Gravity torques g (n).
    pub gravity: Vec<Id>,
    /// Joint friction (n).
    pub friction: Vec<Id>,
    /// Inverse dynamics tau (n), friction included.
    pub inverse_dynamics: Vec<Id>,
    /// M^-1, row-major n x n, symmetric by construction.
    pub mass_matrix_inverse: Vec<Vec<Id>>,
    /// Forward dynamics qdd(q, qd, tau) (n).
    pub forward_dynamics: Vec<Id>,
    /// d tau / d q, one column (n entries) per joint.
    pub inverse_dynamics_dq: Vec<Vec<Id>>,
    /// d tau / d qd, one column per joint.
    pub inverse_dynamics_dqd: Vec<Vec<Id>>,
    /// d tau / d q at qdd = forward_dynamics, one column per joint
    /// (d qdd / d q is -M^-1 times it).
    pub dtau_dq_at_forward_dynamics: Vec<Vec<Id>>,
    /// d tau / d qd at qdd = forward_dynamics, one column per joint.
    pub dtau_dqd_at_forward_dynamics: Vec<Vec<Id>>,
    /// J-dot = sum_j dJ/dq_j qd_j, one column (6 entries) per joint.
    pub jacobian_derivative: Vec<[Id; 6]>,
    /// The regressor Y(q, qd, qdd), one column (n entries) per standard parameter.
    pub regressor: Vec<Vec<Id>>,
    /// The payload's regressor Y_p(q, qd, qdd), one column per payload parameter.
    pub payload_regressor: Vec<Vec<Id>>,
}

/// A robot's graph with the outputs of every function.
#[derive(Clone, Debug)]
pub struct Derivation {
    /// The shared expression graph.
    pub graph: Graph,
    /// The input symbols.
    pub inputs: Inputs,
    /// The outputs.
    pub outputs: Outputs,
    /// The standard parameters (the robot file's values, [`regressor::NAMES`] order).
    pub standard_parameters: Vec<f64>,
    /// The base parameters, from the regressor.
    pub base_parameters: base::BaseParameters,
}

/// Derives every function of a chain.
pub fn derive(chain: &Chain) -> Derivation {
    let mut g = Graph::new();
    let n = chain.bodies.len();
    let mut inputs = Inputs::new(&mut g, n);
    let links = joints::link_transforms(&mut g, chain, &inputs);
    let poses = kinematics::body_poses(&mut g, &links);
    let tool = kinematics::tool_pose(&mut g, chain, &poses);
    let jacobian = kinematics::jacobian(&mut g, chain, &poses, &tool);
    let forward_kinematics = tool.homogeneous(&mut g);
    let jacobian_dot_qd = kinematics::jacobian_dot_qd(&mut g, chain, &links, &poses, &inputs);
    let inertias: Vec<rnea::OriginInertia> = grouping::grouped_parameters(chain)
        .iter()
        .map(|parameters| rnea::origin_inertia(&mut g, parameters))
        .collect();
    let mass_matrix = crba::mass_matrix(&mut g, chain, &links, &inertias);
    let zeros = vec![g.zero(); n];
    let (qd, qdd) = (&inputs.qd, &inputs.qdd);
    let gravity = rnea::rnea(&mut g, chain, &links, &inertias, &zeros, &zeros, true);
    let coriolis = rnea::rnea(&mut g, chain, &links, &inertias, qd, &zeros, false);
    let rigid_body = rnea::rnea(&mut g, chain, &links, &inertias, qd, qdd, true);
    let friction = actuator::friction(&mut g, chain, qd);
    let inverse_dynamics = actuator::motor_torques(&mut g, chain, &rigid_body, qdd, &friction);
    for (i, &id) in friction.iter().enumerate() {
        g.name(id, format!("friction{}", i + 1));
    }
    for (i, &id) in gravity.iter().enumerate() {
        g.name(id, format!("g{}", i + 1));
    }
    for (i, &id) in coriolis.iter().enumerate() {
        g.name(id, format!("b{}", i + 1));
    }
    for (i, &id) in inverse_dynamics.iter().enumerate() {
        g.name(id, format!("tau{}", i + 1));
    }
    // Forward dynamics last: its nodes come after everything above.
    inputs.add_torques(&mut g);
    let factors = ldl::factorise(&mut g, &mass_matrix);
    let mass_matrix_inverse = factors.inverse(&mut g);
    // h = b + g + friction from one Newton-Euler pass with qdd = 0: fewer
    // operations than the separate passes of b and g (Panda 1261 against 1365).
    let rigid_body_h = rnea::rnea(&mut g, chain, &links, &inertias, &inputs.qd, &zeros, true);
    let free: Vec<Id> = (0..n)
        .map(|i| {
            let h = g.add(rigid_body_h[i], friction[i]);
            g.sub(inputs.tau[i], h)
        })
        .collect();
    let forward_dynamics = factors.solve(&mut g, &free);
    let (inverse_dynamics_dq, inverse_dynamics_dqd) =
        derivatives::inverse_dynamics(&mut g, &inverse_dynamics, &inputs);
    let (dtau_dq_at_forward_dynamics, dtau_dqd_at_forward_dynamics) =
        derivatives::at_forward_dynamics(
            &mut g,
            (&inverse_dynamics_dq, &inverse_dynamics_dqd),
            &inputs,
            &forward_dynamics,
        );
    let jacobian_derivative = derivatives::jacobian(&mut g, &jacobian, &inputs);
    // The regressor last: its parameter symbols come after every input.
    let regressor = regressor::regressor(&mut g, chain, &links, &inputs);
    let payload_regressor = regressor::payload_regressor(&mut g, chain, &links, &inputs);
    let standard_parameters = regressor::standard_parameters(chain);
    let base_parameters = base::base_parameters(&g, &regressor, &standard_parameters, chain);
    Derivation {
        graph: g,
        inputs,
        standard_parameters,
        base_parameters,
        outputs: Outputs {
            forward_kinematics,
            jacobian,
            jacobian_dot_qd,
            mass_matrix,
            coriolis,
            gravity,
            friction,
            inverse_dynamics,
            mass_matrix_inverse,
            forward_dynamics,
            inverse_dynamics_dq,
            inverse_dynamics_dqd,
            dtau_dq_at_forward_dynamics,
            dtau_dqd_at_forward_dynamics,
            jacobian_derivative,
            regressor,
            payload_regressor,
        },
    }
}
