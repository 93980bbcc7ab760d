//! One controller step and one simulator step allocate nothing: every law,
//! the estimator and the simulator, on a 3- and a 7-joint robot, counted by
//! a global allocator wrapper.

// A test without the harness is not `cfg(test)`, so clippy's test allowance
// does not reach it; a failed set-up here is a failed test.
#![allow(clippy::unwrap_used)]

use nalgebra::Const;
use nalgebra::{SVector, Vector2};
use projdyn::constraint::{Constraint, FixedJoint, ToolPlane};
use projdyn::control::Actuation;
use projdyn::estimation::ForceEstimate;
use projdyn::sim::{CurrentLimit, SimConfig, Simulator};
use projdyn::{ConstrainedDynamics, ConstraintInertia, Options, RobotModel};
use projdyn_robots::panda::Panda;
use projdyn_robots::phantom_omni::PhantomOmni;
use projdyn_tests::laws::{Laws, NAMES};
use stats_alloc::{Region, StatsAlloc, INSTRUMENTED_SYSTEM};
use std::alloc::System;
use std::process::ExitCode;

#[global_allocator]
static GLOBAL: &StatsAlloc<System> = &INSTRUMENTED_SYSTEM;

/// Allocations (and reallocations) made while running `step` 100 times.
fn allocations(mut step: impl FnMut()) -> usize {
    step(); // the first call may touch lazy statics of the standard library
    let region = Region::new(GLOBAL);
    for _ in 0..100 {
        step();
    }
    let change = region.change();
    change.allocations + change.reallocations
}

/// Keeps the optimiser from removing a computation whose result is unused.
fn consume<T>(value: T) {
    std::hint::black_box(value);
}

/// Every law and the estimator at one state of `model` under `constraint`.
fn control_path<
    R: RobotModel<N>,
    C: Constraint<N, Rows = Const<K>>,
    const N: usize,
    const K: usize,
>(
    model: &R,
    constraint: &C,
    q: SVector<f64, N>,
) -> Vec<(&'static str, usize)> {
    let qd = SVector::<f64, N>::repeat(0.1);
    let evaluate = |inertia| {
        let options = Options {
            inertia,
            ..Options::default()
        };
        ConstrainedDynamics::<N, K>::evaluate(model, constraint, &q, &qd, &options)
    };
    let d = evaluate(ConstraintInertia::default()).unwrap();
    let laws = Laws::new(
        &d,
        N - 1,
        q + SVector::repeat(0.05),
        Vector2::new(0.1, 0.05),
    )
    .unwrap();
    let mut rows = vec![
        (
            "evaluate (a)",
            allocations(|| consume(evaluate(ConstraintInertia::default()))),
        ),
        (
            "evaluate (b)",
            allocations(|| consume(evaluate(ConstraintInertia::Aghili))),
        ),
    ];
    for (which, name) in NAMES.iter().enumerate() {
        // The pose laws are new here; they must be counted on their working path.
        if which >= 8 && Laws::<N, K>::applies(which) {
            assert!(
                laws.compute(which, &d).is_ok(),
                "{name} fails here: the count would time an error path"
            );
        }
        rows.push((*name, allocations(|| consume(laws.compute(which, &d)))));
    }
    let gamma = d.constraint.Jc.transpose() * SVector::<f64, K>::repeat(-0.2);
    rows.push((
        "estimate",
        allocations(|| consume(ForceEstimate::from_torque(&d, &gamma))),
    ));
    rows
}

/// One simulator step with saturation, noise, the velocity filter and
/// friction (the arm held at rest, then slipping).
fn simulator_step<
    R: RobotModel<N>,
    C: Constraint<N, Rows = Const<K>>,
    const N: usize,
    const K: usize,
>(
    model: R,
    constraint: C,
    q: SVector<f64, N>,
) -> usize {
    let config = SimConfig {
        actuation: Actuation::with_passive(&[N - 1]).unwrap(),
        current_limit: Some(CurrentLimit::phantom(SVector::repeat(0.1)).unwrap()),
        encoder_noise: 1e-5,
        velocity_filter: Some(200.0),
        substeps: 2,
        friction: Some([projdyn::friction::JointFriction::new(0.1, 0.02, 0.0); N]),
        ..SimConfig::default()
    };
    let mut sim = Simulator::<R, C, N, K>::new(model, constraint, q, config).unwrap();
    let command = SVector::<f64, N>::repeat(0.01);
    allocations(|| assert!(sim.step(&command).is_ok()))
}

fn main() -> ExitCode {
    let omni_q = nalgebra::Vector3::new(0.1, 1.0, -1.6);
    let panda_q = SVector::<f64, 7>::from([0.0, -0.3, 0.0, -2.0, 0.0, 1.8, 0.8]);
    let panda_z = Panda.forward_kinematics(&panda_q)[(2, 3)];
    let omni_z = PhantomOmni.forward_kinematics(&omni_q)[(2, 3)];
    let panda_constraint = (ToolPlane::z(panda_z), FixedJoint::<7>::new(2, 0.0).unwrap());

    // The counter itself must see an allocation, or every zero below is vacuous.
    let boxed = allocations(|| consume(Box::new(1u64)));
    if boxed != 100 {
        eprintln!("allocation: FAILED: the counter saw {boxed} allocations of 100 boxes");
        return ExitCode::FAILURE;
    }
    let mut rows: Vec<(String, usize)> = vec![];
    let mut add = |robot: &str, list: Vec<(&'static str, usize)>| {
        rows.extend(
            list.into_iter()
                .map(|(what, n)| (format!("{robot}: {what}"), n)),
        );
    };
    add(
        "phantom_omni",
        control_path::<_, _, 3, 1>(&PhantomOmni, &ToolPlane::z(omni_z), omni_q),
    );
    add(
        "panda",
        control_path::<_, _, 7, 2>(&Panda, &panda_constraint, panda_q),
    );
    add(
        "phantom_omni",
        vec![(
            "simulator step",
            simulator_step::<_, _, 3, 1>(PhantomOmni, ToolPlane::z(omni_z), omni_q),
        )],
    );
    add(
        "panda",
        vec![(
            "simulator step",
            simulator_step::<_, _, 7, 2>(Panda, panda_constraint, panda_q),
        )],
    );
    // A batch of 13 states (one whole chunk, one short one), in place.
    let states = vec![[0.3; 7]; 13];
    let mut out = vec![[0.0; 7]; 13];
    let mut dynamics = vec![projdyn::model::Dynamics::zeros(); 13];
    let (mut dq, mut dqd) = (vec![Default::default(); 13], vec![Default::default(); 13]);
    add(
        "panda",
        vec![
            (
                "inverse_dynamics_batch",
                allocations(|| {
                    let r = projdyn_robots::panda::inverse_dynamics_batch(
                        &states, &states, &states, &mut out,
                    );
                    assert!(r.is_ok());
                }),
            ),
            (
                "forward_dynamics_batch",
                allocations(|| {
                    let r = projdyn_robots::panda::forward_dynamics_batch(
                        &states, &states, &states, &mut out,
                    );
                    assert!(r.is_ok());
                }),
            ),
            (
                "dynamics_batch",
                allocations(|| {
                    let r = projdyn_robots::panda::dynamics_batch(&states, &states, &mut dynamics);
                    assert!(r.is_ok());
                }),
            ),
            (
                "inverse_dynamics_derivatives_batch",
                allocations(|| {
                    let r = projdyn::batch::inverse_dynamics_derivatives_batch(
                        &Panda, &states, &states, &states, &mut dq, &mut dqd,
                    );
                    assert!(r.is_ok());
                }),
            ),
        ],
    );

    let failures: Vec<_> = rows.iter().filter(|(_, n)| *n > 0).collect();
    for (what, n) in &rows {
        println!("{what:48} {n} allocations in 100 calls");
    }
    if failures.is_empty() {
        println!("allocation: ok ({} paths allocate nothing)", rows.len());
        ExitCode::SUCCESS
    } else {
        eprintln!("allocation: FAILED: {} paths allocate", failures.len());
        ExitCode::FAILURE
    }
}
