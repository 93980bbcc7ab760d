//! Inverse dynamics as linear in the standard parameters (Khalil and Dombre,
//! ch. 14): tau = Y(q, qd, qdd) theta.
//!
//! ```text
//! theta_j = (XXj, XYj, XZj, YYj, YZj, ZZj,  inertia about the origin of
//!                                            body frame j, its axes
//!            MXj, MYj, MZj,                 first moment m c
//!            Mj,                            mass
//!            Iaj,                           armature
//!            Fvj, Fcj, Foj)                 viscous, Coulomb, offset friction
//! tau = rnea(theta symbolic) + Ia qdd + Fv qd + Fc sgn(qd) + Fo
//! Y column k = d tau / d theta_k           (forward mode; tau is linear in
//!                                            theta, so no theta is left in Y)
//! ```
//!
//! The body frame is the chain's (`crate::chain`): for a DH table the link
//! frame of the convention, for a URDF file the frame of the joint that moves
//! the link. The parameters are not grouped: that is what the base
//! parameters (base.rs) do, for every robot, from Y itself.

use super::derivatives::{self, OnLanes, Seed};
use super::grouping::{moved_to_parent, symbolic_body, Combination};
use super::joints::LinkTransform;
use super::rnea::{self, OriginInertia};
use super::Inputs;
use crate::chain::{Chain, Friction, Inertia};
use crate::graph::{diff, Graph, Id, SymbolSource};

/// Standard parameters per joint.
pub const PER_JOINT: usize = 14;

/// Their names, joint number appended (`XX1`, ..., `Fo7`).
pub const NAMES: [&str; PER_JOINT] = [
    "XX", "XY", "XZ", "YY", "YZ", "ZZ", "MX", "MY", "MZ", "M", "Ia", "Fv", "Fc", "Fo",
];

/// The standard parameters of `chain`, joint by joint, in [`NAMES`] order:
/// the robot file's values.
pub fn standard_parameters(chain: &Chain) -> Vec<f64> {
    chain
        .bodies
        .iter()
        .flat_map(|body| {
            let o = super::grouping::OriginParameters::of(&body.inertia);
            let (i, h) = (o.rotational, o.first_moment);
            let f = body.actuator.friction;
            [
                i[0][0],
                i[0][1],
                i[0][2],
                i[1][1],
                i[1][2],
                i[2][2],
                h[0],
                h[1],
                h[2],
                o.mass,
                body.actuator.armature,
                f.viscous,
                f.coulomb,
                f.offset,
            ]
        })
        .collect()
}

/// `chain` with its standard parameters replaced by `values` (in
/// [`standard_parameters`] order): the inverse of that map, so a model
/// built from identified or perturbed parameters is a chain like any other.
///
/// ```text
/// per body:  m = M,  c = (MX, MY, MZ) / m,  I_c = I_o - m (|c|^2 1 - c c^T)
/// ```
///
/// The values need not be physical (an identified set seldom is exactly).
///
/// # Errors
/// A wrong count; a non-finite value; a first moment on a body of zero
/// mass (no centre of mass holds it), each naming the joint (1-based).
pub fn with_standard_parameters(chain: &Chain, values: &[f64]) -> Result<Chain, String> {
    let expected = chain.bodies.len() * PER_JOINT;
    if values.len() != expected {
        return Err(format!(
            "{} standard parameters given; the chain has {expected} ({PER_JOINT} per joint)",
            values.len()
        ));
    }
    let mut out = chain.clone();
    for (j, (body, p)) in out
        .bodies
        .iter_mut()
        .zip(values.chunks(PER_JOINT))
        .enumerate()
    {
        let joint = format!("joint {} ({})", j + 1, body.name);
        if let Some(k) = p.iter().position(|x| !x.is_finite()) {
            return Err(format!("{joint}: {}{} is {}", NAMES[k], j + 1, p[k]));
        }
        let (m, h) = (p[9], [p[6], p[7], p[8]]);
        let com = if m != 0.0 {
            h.map(|x| x / m)
        } else if h.iter().all(|x| *x == 0.0) {
            [0.0; 3]
        } else {
            return Err(format!(
                "{joint}: a first moment ({}, {}, {}) kg m on a body of zero mass",
                h[0], h[1], h[2]
            ));
        };
        let rotational = [[p[0], p[1], p[2]], [p[1], p[3], p[4]], [p[2], p[4], p[5]]];
        let c2: f64 = com.iter().map(|x| x * x).sum();
        body.inertia = Inertia {
            mass: m,
            com,
            about_com: std::array::from_fn(|a| {
                std::array::from_fn(|b| {
                    let parallel_axis = if a == b { c2 } else { 0.0 } - com[a] * com[b];
                    rotational[a][b] - m * parallel_axis
                })
            }),
        };
        body.actuator.armature = p[10];
        body.actuator.friction = Friction {
            viscous: p[11],
            coulomb: p[12],
            offset: p[13],
        };
    }
    Ok(out)
}

/// `XX1`, `XY1`, ... for an `n`-joint chain.
pub fn standard_parameter_names(n: usize) -> Vec<String> {
    (1..=n)
        .flat_map(|j| NAMES.iter().map(move |name| format!("{name}{j}")))
        .collect()
}

/// The torques with the standard parameters as symbols, from which the
/// regressor's columns are taken: by parameter ([`regressor`]), or on lanes
/// ([`on_lanes`]).
#[derive(Clone, Debug)]
pub struct SymbolicTorques {
    /// The parameter symbols, [`standard_parameter_names`] order.
    pub theta: Vec<Id>,
    /// tau, linear in `theta`.
    pub tau: Vec<Id>,
}

/// The columns of Y (one per standard parameter, each `n` entries), and
/// the torques they come from.
pub fn regressor(
    g: &mut Graph,
    chain: &Chain,
    links: &[LinkTransform],
    inputs: &Inputs,
) -> (Vec<Vec<Id>>, SymbolicTorques) {
    let n = chain.bodies.len();
    let theta: Vec<Id> = standard_parameter_names(n)
        .iter()
        .map(|name| g.symbol(name, SymbolSource::Parameter))
        .collect();
    let inertias: Vec<OriginInertia> = theta
        .chunks(PER_JOINT)
        .map(|p| OriginInertia {
            rotational: [[p[0], p[1], p[2]], [p[1], p[3], p[4]], [p[2], p[4], p[5]]],
            first_moment: [p[6], p[7], p[8]],
            mass: p[9],
        })
        .collect();
    let rigid = rnea::rnea(g, chain, links, &inertias, &inputs.qd, &inputs.qdd, true);
    let tau: Vec<Id> = (0..n)
        .map(|i| {
            let p = &theta[i * PER_JOINT..(i + 1) * PER_JOINT];
            let (qd, qdd) = (inputs.qd[i], inputs.qdd[i]);
            let armature = g.mul(p[10], qdd);
            let viscous = g.mul(p[11], qd);
            let direction = g.sign(qd);
            let coulomb = g.mul(p[12], direction);
            g.sum(&[rigid[i], armature, viscous, coulomb, p[13]])
        })
        .collect();
    let columns = theta
        .iter()
        .map(|&parameter| diff::derivatives(g, &tau, parameter))
        .collect();
    (columns, SymbolicTorques { theta, tau })
}

/// The columns `parameters` (ascending) of a regressor as tangent programs
/// on lanes ([`derivatives::grouped`]): each column d tau / d theta_k is
/// one seed, but a column that is 0 whatever the state. The seeds go four
/// to a group in parameter order, a joint's in groups of their own: the
/// columns of a group share one pass of the backward recursion from their
/// link to the base. (Groups that ran on across joints made the Panda's
/// full regressor slower than its columns, BENCHMARKS.md.)
pub fn on_lanes(
    g: &mut Graph,
    torques: &SymbolicTorques,
    columns: &[Vec<Id>],
    parameters: impl IntoIterator<Item = usize>,
) -> OnLanes {
    let zero = g.zero();
    let seeds: Vec<(Seed, Id)> = parameters
        .into_iter()
        .filter(|&k| columns[k].iter().any(|&id| id != zero))
        .map(|k| (Seed::Parameter(k), torques.theta[k]))
        .collect();
    let joint = |seed: &(Seed, Id)| match seed.0 {
        Seed::Parameter(k) => k / PER_JOINT,
        Seed::Q(j) | Seed::Qd(j) => j,
    };
    let groups: Vec<&[(Seed, Id)]> = seeds
        .chunk_by(|a, b| joint(a) == joint(b))
        .flat_map(|joint| joint.chunks(derivatives::LANES))
        .collect();
    derivatives::grouped(g, &torques.tau, &groups)
}

/// The payload's 10 parameters, in the standard order of a body's first
/// ten: inertia about the tool-frame origin in tool axes, first moment m c
/// in the tool frame, mass.
pub const PAYLOAD_NAMES: [&str; 10] = [
    "XXp", "XYp", "XZp", "YYp", "YZp", "ZZp", "MXp", "MYp", "MZp", "Mp",
];

/// The columns of Y_p (10, each `n` entries): the joint torques of a rigid
/// payload fixed to the tool frame, per unit of each of its parameters;
/// and the torques they come from.
///
/// ```text
/// in the last body's frame, with the tool at (R, p) (grouping's transfer):
///   m' = m,  h' = m p + R h,
///   I' = R I R^T + m (|p|^2 1 - p p^T) + 2 (p . R h) 1 - p (R h)^T - (R h) p^T
/// tau_p = rnea with I', h', m' on the last body and nothing elsewhere
/// ```
pub fn payload_regressor(
    g: &mut Graph,
    chain: &Chain,
    links: &[LinkTransform],
    inputs: &Inputs,
) -> (Vec<Vec<Id>>, SymbolicTorques) {
    let n = chain.bodies.len();
    let pi: Vec<Id> = PAYLOAD_NAMES
        .iter()
        .map(|name| g.symbol(name, SymbolSource::Parameter))
        .collect();
    if n == 0 {
        let columns = vec![vec![]; PAYLOAD_NAMES.len()];
        return (
            columns,
            SymbolicTorques {
                theta: pi,
                tau: vec![],
            },
        );
    }
    // The payload as the last body sees it: the grouping's transfer through
    // the tool frame, on the payload's parameters as symbols.
    let payload = symbolic_body(0, PAYLOAD_NAMES.len());
    let moved = moved_to_parent(&payload, &chain.tool.rotation, &chain.tool.translation);
    let mut linear = |c: &Combination| {
        let coefficients: Vec<Id> = c.0.iter().map(|&k| g.constant(k)).collect();
        g.dot(&coefficients, &pi)
    };
    let mass = linear(&moved.mass);
    let first_moment = moved.first_moment.each_ref().map(&mut linear);
    let rotational = moved
        .rotational
        .each_ref()
        .map(|row| row.each_ref().map(&mut linear));
    let zero = g.zero();
    let nothing = OriginInertia {
        mass: zero,
        first_moment: [zero; 3],
        rotational: [[zero; 3]; 3],
    };
    let mut inertias = vec![nothing; n];
    inertias[n - 1] = OriginInertia {
        mass,
        first_moment,
        rotational,
    };
    let tau = rnea::rnea(g, chain, links, &inertias, &inputs.qd, &inputs.qdd, true);
    let columns = pi
        .iter()
        .map(|&parameter| diff::derivatives(g, &tau, parameter))
        .collect();
    (columns, SymbolicTorques { theta: pi, tau })
}
