//! A chain built in code gets the refusals a robot file gets
//! (`generate_chain` checks the chain, not only its front ends), and any
//! chain with a joint that moves nothing is refused, naming the joint.

// Helpers unwrap: a failed set-up is a failed test.
#![allow(clippy::unwrap_used)]

use projdyn_codegen::chain::Chain;
use projdyn_codegen::generate_chain;
use projdyn_codegen::parse::{dh::chain_from_dh, parse_robot};

const ARM: &str = "name: arm
convention: modified
joints:
  - {name: j1, type: revolute, a: 0, alpha: 0, d: 0, theta: 0, limits: {lower: -1, upper: 1, effort: 10}, link: {mass: 1, com: [0.1, 0, 0], inertia: [0.01, 0.01, 0.01, 0, 0, 0]}}
  - {name: j2, type: revolute, a: 0.3, alpha: 0, d: 0, theta: 0, link: {mass: 1, com: [0.1, 0, 0], inertia: [0.01, 0.01, 0.01, 0, 0, 0]}}
";

fn arm() -> Chain {
    let (robot, _) = parse_robot(ARM, "arm.yaml").unwrap();
    chain_from_dh(&robot, "arm.yaml")
}

fn refused(chain: Chain) -> String {
    match generate_chain(chain) {
        Ok(_) => "accepted".to_string(),
        Err(e) => e.to_string(),
    }
}

#[test]
fn a_chain_built_in_code_is_checked_as_a_file_is() {
    type Mutation = (&'static str, fn(&mut Chain), &'static str);
    let cases: [Mutation; 16] = [
        ("no bodies", |c| c.bodies.clear(), "arm.yaml: joints: has no joints"),
        ("40 bodies", |c| {
            let body = c.bodies[1].clone();
            c.bodies = (0..40).map(|i| { let mut b = body.clone(); b.name = format!("j{i}"); b }).collect();
        }, "has 40 joints; projdyn generates chains of at most 16"),
        ("inf axis", |c| c.bodies[0].axis = [0.0, 0.0, f64::INFINITY], "joint 1 (j1): axis: has norm inf"),
        ("zero axis", |c| c.bodies[0].axis = [0.0; 3], "joint 1 (j1): axis: the axis is zero"),
        ("NaN placement", |c| c.bodies[1].placement.translation[0] = f64::NAN, "joint 2 (j2): placement.translation: is NaN"),
        ("not a rotation", |c| c.bodies[1].placement.rotation[0][1] = 0.5, "joint 2 (j2): placement.rotation: is not a rotation"),
        ("a reflection", |c| c.bodies[1].placement.rotation[2][2] = -1.0, "placement.rotation: is not a rotation (R R^T is 0.000e0 off the identity, det -1.000000)"),
        ("NaN gravity", |c| c.gravity[2] = f64::NAN, "arm.yaml: gravity: is NaN"),
        ("huge gravity", |c| c.gravity[0] = 1e300, "arm.yaml: gravity: is 1e300; gravity must be within +-1e6 m/s^2"),
        ("name 1abc", |c| c.name = "1abc".into(), "name: `1abc` is not a valid name: it must start with a letter"),
        ("name a b", |c| c.name = "a b".into(), "name: `a b` is not a valid name: use only ASCII letters"),
        ("name r#x", |c| c.name = "r#x".into(), "name: `r#x` is not a valid name: use only ASCII letters"),
        ("NaN effort", |c| c.bodies[0].limits.effort = Some(f64::NAN), "joint 1 (j1): limits.effort: is NaN"),
        ("negative mass", |c| c.bodies[1].inertia.mass = -1.0, "joint 2 (j2): link.mass: is negative (-1 kg)"),
        ("inverted limits", |c| c.bodies[0].limits.lower = Some(2.0), "joint 1 (j1): limits: "),
        ("a long name", |c| c.name = "a".repeat(100_000), "past 128"),
    ];
    assert!(generate_chain(arm()).is_ok());
    for (what, mutate, expected) in cases {
        let mut chain = arm();
        mutate(&mut chain);
        let message = refused(chain);
        assert!(message.contains(expected), "{what}: {message}");
        assert!(message.len() < 600, "{what}: one short line: {message}");
    }
}

/// A tip joint whose link has no mass (and no armature) has a zero row in
/// M: forward dynamics would divide by zero. A point mass on a revolute
/// joint's axis moves nothing that joint turns either.
#[test]
fn a_joint_that_moves_nothing_is_refused_by_name() {
    let massless_tip = ARM.replace(
        "a: 0.3, alpha: 0, d: 0, theta: 0, link: {mass: 1, com: [0.1, 0, 0], inertia: [0.01, 0.01, 0.01, 0, 0, 0]}",
        "a: 0.3, alpha: 0, d: 0, theta: 0, link: {mass: 0, com: [0, 0, 0], inertia: [0, 0, 0, 0, 0, 0]}",
    );
    let on_the_axis = ARM.replace(
        "a: 0.3, alpha: 0, d: 0, theta: 0, link: {mass: 1, com: [0.1, 0, 0], inertia: [0.01, 0.01, 0.01, 0, 0, 0]}",
        "a: 0.3, alpha: 0, d: 0, theta: 0, link: {mass: 2, com: [0, 0, 0.5], inertia: [0, 0, 0, 0, 0, 0]}",
    );
    for text in [massless_tip, on_the_axis] {
        assert_ne!(text, ARM);
        let (robot, _) = parse_robot(&text, "arm.yaml").unwrap();
        let message = refused(chain_from_dh(&robot, "arm.yaml"));
        assert!(
            message.starts_with(
                "arm.yaml: joint 2 (j2): link: the joint moves no mass and has no armature"
            ),
            "{message}"
        );
    }
    // An armature is enough.
    let with_armature = ARM.replace(
        "a: 0.3, alpha: 0, d: 0, theta: 0, link: {mass: 1, com: [0.1, 0, 0], inertia: [0.01, 0.01, 0.01, 0, 0, 0]}",
        "a: 0.3, alpha: 0, d: 0, theta: 0, armature: 0.001, link: {mass: 0, com: [0, 0, 0], inertia: [0, 0, 0, 0, 0, 0]}",
    );
    let (robot, _) = parse_robot(&with_armature, "arm.yaml").unwrap();
    assert!(generate_chain(chain_from_dh(&robot, "arm.yaml")).is_ok());
}
