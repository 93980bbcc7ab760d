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

/// Which parts of the derivation to build. Each function needs some
/// ([`crate::functions::Function::stages`]); a stage brings the stages it
/// builds on ([`Stages::with_prerequisites`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Stages {
    /// The tool pose, J and J-dot qd.
    pub kinematics: bool,
    /// M, b, g, friction and inverse dynamics.
    pub dynamics: bool,
    /// M^-1 and forward dynamics (needs dynamics).
    pub forward: bool,
    /// d tau / d q and d tau / d qd (needs dynamics).
    pub inverse_derivatives: bool,
    /// d tau at qdd = forward dynamics (needs forward and inverse derivatives).
    pub forward_derivatives: bool,
    /// J-dot (needs kinematics).
    pub jacobian_derivative: bool,
    /// The regressors and the standard and base parameters.
    pub parameters: bool,
    /// The derivative stages built also as tangent programs on lanes
    /// ([`derivatives::on_lanes`]): what a generated module emits and a
    /// loaded model compiles, where shorter than the per-coordinate columns
    /// (`functions::Function::entries`).
    pub lanes: bool,
    /// The regressors' columns built also as tangent programs on lanes
    /// ([`regressor::on_lanes`]; needs parameters): what a generated
    /// module emits where shorter. A loaded model does without them.
    pub regressor_lanes: bool,
}

impl Stages {
    /// Nothing but the joint transforms.
    pub const NONE: Stages = Stages {
        kinematics: false,
        dynamics: false,
        forward: false,
        inverse_derivatives: false,
        forward_derivatives: false,
        jacobian_derivative: false,
        parameters: false,
        lanes: false,
        regressor_lanes: false,
    };

    /// Every stage: what a generated module holds.
    pub const ALL: Stages = Stages {
        kinematics: true,
        dynamics: true,
        forward: true,
        inverse_derivatives: true,
        forward_derivatives: true,
        jacobian_derivative: true,
        parameters: true,
        lanes: true,
        regressor_lanes: true,
    };

    /// These stages and every stage they build on.
    pub fn with_prerequisites(mut self) -> Stages {
        self.inverse_derivatives |= self.forward_derivatives;
        self.forward |= self.forward_derivatives;
        self.dynamics |= self.forward || self.inverse_derivatives;
        self.kinematics |= self.jacobian_derivative;
        self.parameters |= self.regressor_lanes;
        self
    }

    /// The stages of either.
    pub fn union(self, other: Stages) -> Stages {
        Stages {
            kinematics: self.kinematics || other.kinematics,
            dynamics: self.dynamics || other.dynamics,
            forward: self.forward || other.forward,
            inverse_derivatives: self.inverse_derivatives || other.inverse_derivatives,
            forward_derivatives: self.forward_derivatives || other.forward_derivatives,
            jacobian_derivative: self.jacobian_derivative || other.jacobian_derivative,
            parameters: self.parameters || other.parameters,
            lanes: self.lanes || other.lanes,
            regressor_lanes: self.regressor_lanes || other.regressor_lanes,
        }
    }
}

/// The kinematics stage's outputs.
#[derive(Clone, Debug)]
pub struct KinematicsOutputs {
    /// Tool pose, row-major 4x4.
    pub forward_kinematics: [[Id; 4]; 4],
    /// 6 x n geometric Jacobian, one column (6 entries) per joint.
    pub jacobian: Vec<[Id; 6]>,
    /// J-dot * qd (6).
    pub jacobian_dot_qd: [Id; 6],
}

/// The dynamics stage's outputs.
#[derive(Clone, Debug)]
pub struct DynamicsOutputs {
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
}

/// The forward stage's outputs.
#[derive(Clone, Debug)]
pub struct ForwardOutputs {
    /// M^-1, row-major n x n, symmetric by construction.
    pub mass_matrix_inverse: Vec<Vec<Id>>,
    /// Forward dynamics qdd(q, qd, tau) (n).
    pub forward_dynamics: Vec<Id>,
}

/// The derivatives of inverse dynamics.
#[derive(Clone, Debug)]
pub struct InverseDerivatives {
    /// d tau / d q, one column (n entries) per joint.
    pub dq: Vec<Vec<Id>>,
    /// d tau / d qd, one column per joint.
    pub dqd: Vec<Vec<Id>>,
}

/// The derivatives of inverse dynamics at qdd = forward dynamics.
#[derive(Clone, Debug)]
pub struct ForwardDerivatives {
    /// d tau / d q at qdd = forward_dynamics, one column per joint
    /// (d qdd / d q is -M^-1 times it).
    pub dtau_dq: Vec<Vec<Id>>,
    /// d tau / d qd at qdd = forward_dynamics, one column per joint.
    pub dtau_dqd: Vec<Vec<Id>>,
}

/// The lanes stage's outputs: the derivatives and the regressors' columns
/// built as tangent programs.
#[derive(Clone, Debug)]
pub struct LaneOutputs {
    /// d tau / d (q, qd), if the inverse derivatives stage was built.
    pub inverse: Option<derivatives::OnLanes>,
    /// d tau / d (q, qd) at qdd = forward dynamics, if the forward
    /// derivatives stage was built.
    pub forward: Option<derivatives::OnLanes>,
    /// The regressor's inertial columns, if the parameters stage was built.
    pub regressor: Option<derivatives::OnLanes>,
    /// The base regressor's, grouped among themselves.
    pub base_regressor: Option<derivatives::OnLanes>,
    /// The payload regressor's columns, if the parameters stage was built.
    pub payload_regressor: Option<derivatives::OnLanes>,
}

/// The parameters stage's outputs.
#[derive(Clone, Debug)]
pub struct ParameterOutputs {
    /// The regressor Y(q, qd, qdd), one column (n entries) per standard parameter.
    pub regressor: Vec<Vec<Id>>,
    /// The payload's regressor Y_p(q, qd, qdd), one column per payload parameter.
    pub payload_regressor: Vec<Vec<Id>>,
    /// The standard parameters (the robot file's values, [`regressor::NAMES`] order).
    pub standard: Vec<f64>,
    /// The base parameters, from the regressor.
    pub base: base::BaseParameters,
    /// The torques the regressor's columns are taken from.
    pub torques: regressor::SymbolicTorques,
    /// The torques the payload regressor's are taken from.
    pub payload_torques: regressor::SymbolicTorques,
}

/// The outputs of each stage built, as graph nodes.
#[derive(Clone, Debug)]
pub struct Outputs {
    /// The kinematics stage.
    pub kinematics: Option<KinematicsOutputs>,
    /// The dynamics stage.
    pub dynamics: Option<DynamicsOutputs>,
    /// The forward stage.
    pub forward: Option<ForwardOutputs>,
    /// The inverse derivatives stage.
    pub inverse_derivatives: Option<InverseDerivatives>,
    /// The forward derivatives stage.
    pub forward_derivatives: Option<ForwardDerivatives>,
    /// J-dot = sum_j dJ/dq_j qd_j, one column (6 entries) per joint.
    pub jacobian_derivative: Option<Vec<[Id; 6]>>,
    /// The parameters stage.
    pub parameters: Option<ParameterOutputs>,
    /// The lanes stage.
    pub lanes: Option<LaneOutputs>,
}

/// A robot's graph with the outputs of the stages built.
#[derive(Clone, Debug)]
pub struct Derivation {
    /// The shared expression graph.
    pub graph: Graph,
    /// The input symbols.
    pub inputs: Inputs,
    /// The outputs.
    pub outputs: Outputs,
    /// The stages built.
    pub stages: Stages,
}

impl Derivation {
    /// The base parameters, if the parameters stage was built.
    pub fn base_parameters(&self) -> Option<&base::BaseParameters> {
        self.outputs.parameters.as_ref().map(|p| &p.base)
    }
}

/// Derives every function of a chain.
pub fn derive(chain: &Chain) -> Derivation {
    derive_only(chain, Stages::ALL)
}

/// Derives the stages `wanted` asks for (and those they build on). The
/// nodes are made in one fixed order, so a stage's nodes are numbered the
/// same whatever else is built before it, and [`derive()`] makes the graph it
/// always made.
pub fn derive_only(chain: &Chain, wanted: Stages) -> Derivation {
    let stages = wanted.with_prerequisites();
    let mut g = Graph::new();
    let n = chain.bodies.len();
    let mut inputs = Inputs::new(&mut g, n);
    let links = joints::link_transforms(&mut g, chain, &inputs);
    let kinematics = stages.kinematics.then(|| {
        let poses = kinematics::body_poses(&mut g, &links);
        let tool = kinematics::tool_pose(&mut g, chain, &poses);
        let jacobian = kinematics::jacobian(&mut g, chain, &poses, &tool);
        let forward_kinematics = tool.homogeneous(&mut g);
        let jacobian_dot_qd = kinematics::jacobian_dot_qd(&mut g, chain, &links, &poses, &inputs);
        KinematicsOutputs {
            forward_kinematics,
            jacobian,
            jacobian_dot_qd,
        }
    });
    let inertias: Vec<rnea::OriginInertia> = if stages.dynamics {
        grouping::grouped_parameters(chain)
            .iter()
            .map(|parameters| rnea::origin_inertia(&mut g, parameters))
            .collect()
    } else {
        vec![]
    };
    let zeros = vec![g.zero(); n];
    let dynamics = stages.dynamics.then(|| {
        let mass_matrix = crba::mass_matrix(&mut g, chain, &links, &inertias);
        let (qd, qdd) = (&inputs.qd, &inputs.qdd);
        let gravity = rnea::rnea(&mut g, chain, &links, &inertias, &zeros, &zeros, true);
        let coriolis = rnea::rnea(&mut g, chain, &links, &inertias, qd, &zeros, false);
        let rigid_body = rnea::rnea(&mut g, chain, &links, &inertias, qd, qdd, true);
        let friction = actuator::friction(&mut g, chain, qd);
        let inverse_dynamics = actuator::motor_torques(&mut g, chain, &rigid_body, qdd, &friction);
        for (prefix, ids) in [
            ("friction", &friction),
            ("g", &gravity),
            ("b", &coriolis),
            ("tau", &inverse_dynamics),
        ] {
            for (i, &id) in ids.iter().enumerate() {
                g.name(id, format!("{prefix}{}", i + 1));
            }
        }
        DynamicsOutputs {
            mass_matrix,
            coriolis,
            gravity,
            friction,
            inverse_dynamics,
        }
    });
    // Forward dynamics after the rest of the dynamics: tau's symbols, and
    // every node from them on, come after everything above.
    let forward = match (&dynamics, stages.forward) {
        (Some(d), true) => {
            inputs.add_torques(&mut g);
            let factors = ldl::factorise(&mut g, &d.mass_matrix);
            let mass_matrix_inverse = factors.inverse(&mut g);
            // h = b + g + friction from one Newton-Euler pass with qdd = 0: fewer
            // operations than the separate passes of b and g (Panda 1261 against 1365).
            let rigid_body_h =
                rnea::rnea(&mut g, chain, &links, &inertias, &inputs.qd, &zeros, true);
            let free: Vec<Id> = (0..n)
                .map(|i| {
                    let h = g.add(rigid_body_h[i], d.friction[i]);
                    g.sub(inputs.tau[i], h)
                })
                .collect();
            let forward_dynamics = factors.solve(&mut g, &free);
            Some(ForwardOutputs {
                mass_matrix_inverse,
                forward_dynamics,
            })
        }
        _ => None,
    };
    let inverse_derivatives = match (&dynamics, stages.inverse_derivatives) {
        (Some(d), true) => {
            let (dq, dqd) = derivatives::inverse_dynamics(&mut g, &d.inverse_dynamics, &inputs);
            Some(InverseDerivatives { dq, dqd })
        }
        _ => None,
    };
    let forward_derivatives = match (&inverse_derivatives, &forward, stages.forward_derivatives) {
        (Some(d), Some(f), true) => {
            let (dtau_dq, dtau_dqd) = derivatives::at_forward_dynamics(
                &mut g,
                (&d.dq, &d.dqd),
                &inputs,
                &f.forward_dynamics,
            );
            Some(ForwardDerivatives { dtau_dq, dtau_dqd })
        }
        _ => None,
    };
    let jacobian_derivative = match (&kinematics, stages.jacobian_derivative) {
        (Some(k), true) => Some(derivatives::jacobian(&mut g, &k.jacobian, &inputs)),
        _ => None,
    };
    // The regressor last: its parameter symbols come after every input.
    let parameters = stages.parameters.then(|| {
        let (regressor, torques) = regressor::regressor(&mut g, chain, &links, &inputs);
        let (payload_regressor, payload_torques) =
            regressor::payload_regressor(&mut g, chain, &links, &inputs);
        let standard = regressor::standard_parameters(chain);
        let base = base::base_parameters(&g, &regressor, &standard, chain);
        ParameterOutputs {
            regressor,
            payload_regressor,
            standard,
            base,
            torques,
            payload_torques,
        }
    });
    // The lanes last, so that every other stage is numbered as without them.
    let lanes = (stages.lanes || stages.regressor_lanes).then(|| {
        let inverse = match (stages.lanes, &dynamics, &inverse_derivatives) {
            (true, Some(d), Some(columns)) => Some(derivatives::on_lanes(
                &mut g,
                &d.inverse_dynamics,
                (&columns.dq, &columns.dqd),
                &inputs,
            )),
            _ => None,
        };
        let forward = match (&inverse, &forward, stages.forward_derivatives) {
            (Some(tangents), Some(f), true) => Some(derivatives::on_lanes_at_forward_dynamics(
                &mut g,
                tangents,
                &inputs,
                &f.forward_dynamics,
            )),
            _ => None,
        };
        // Only the inertial parameters (a joint's first ten) on lanes: the
        // armature's and friction's columns are one entry each (qdd_j, qd_j,
        // sgn qd_j, 1).
        let inertial = |k: &usize| k % regressor::PER_JOINT < 10;
        let with_lanes = parameters.as_ref().filter(|_| stages.regressor_lanes);
        let regressors = with_lanes.map(|p| {
            let all = (0..p.regressor.len()).filter(inertial);
            let base = p.base.columns.iter().copied().filter(inertial);
            let payload = 0..p.payload_regressor.len();
            [
                regressor::on_lanes(&mut g, &p.torques, &p.regressor, all),
                regressor::on_lanes(&mut g, &p.torques, &p.regressor, base),
                regressor::on_lanes(&mut g, &p.payload_torques, &p.payload_regressor, payload),
            ]
        });
        let [regressor, base_regressor, payload_regressor] = match regressors {
            Some(r) => r.map(Some),
            None => [None, None, None],
        };
        LaneOutputs {
            inverse,
            forward,
            regressor,
            base_regressor,
            payload_regressor,
        }
    });
    Derivation {
        graph: g,
        inputs,
        stages,
        outputs: Outputs {
            kinematics,
            dynamics,
            forward,
            inverse_derivatives,
            forward_derivatives,
            jacobian_derivative,
            parameters,
            lanes,
        },
    }
}
