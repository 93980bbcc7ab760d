//! What each joint's motor adds to the rigid bodies: the armature (rotor
//! inertia seen at the joint) and friction.
//!
//! ```text
//! friction_i = Fv_i qd_i + Fc_i sgn(qd_i) + Fo_i          sgn(0) = 0
//! tau_i      = rnea_i(q, qd, qdd) + Ia_i qdd_i + friction_i
//! M_ii       = crba_ii(q) + Ia_i                           (crba.rs)
//! ```
//!
//! Zero coefficients fold away, so a chain without actuator data derives
//! exactly the graph it derived before they existed.

use crate::chain::Chain;
use crate::graph::{Graph, Id};

/// Friction torques (or forces) of every joint.
pub fn friction(g: &mut Graph, chain: &Chain, qd: &[Id]) -> Vec<Id> {
    chain
        .bodies
        .iter()
        .zip(qd)
        .map(|(body, &rate)| {
            let f = body.actuator.friction;
            let viscous = g.constant(f.viscous);
            let viscous = g.mul(viscous, rate);
            let coulomb = if f.coulomb == 0.0 {
                g.zero()
            } else {
                let coefficient = g.constant(f.coulomb);
                let direction = g.sign(rate);
                g.mul(coefficient, direction)
            };
            let offset = g.constant(f.offset);
            let sum = g.add(offset, coulomb);
            g.add(sum, viscous)
        })
        .collect()
}

/// The torque each motor delivers: the rigid bodies', the armature's, friction.
pub fn motor_torques(
    g: &mut Graph,
    chain: &Chain,
    rigid_body: &[Id],
    qdd: &[Id],
    friction: &[Id],
) -> Vec<Id> {
    chain
        .bodies
        .iter()
        .enumerate()
        .map(|(i, body)| {
            let armature = g.constant(body.actuator.armature);
            let rotor = g.mul(armature, qdd[i]);
            let with_rotor = g.add(rigid_body[i], rotor);
            g.add(with_rotor, friction[i])
        })
        .collect()
}
