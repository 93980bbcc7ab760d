//! One control step of every law family (evaluating the projected dynamics
//! at the state, then the law; on the Panda also tool pose tasks with a
//! posture) and one simulator step, frictionless and with stiction, on the
//! 3-joint PHANTOM and the 7-joint Panda, each under a plane. Run:
//! `cargo bench -p projdyn-tests --bench control`.

// criterion_group! defines undocumented functions; a set-up that fails
// should stop the run rather than time an error path.
#![allow(missing_docs, clippy::unwrap_used)]

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use nalgebra::{SVector, Vector1, Vector2};
use projdyn::constraint::{ToolPlane, Unconstrained};
use projdyn::estimation::ForceEstimate;
use projdyn::friction::JointFriction;
use projdyn::sim::{SimConfig, Simulator};
use projdyn::{ConstrainedDynamics, Options, RobotModel};
use projdyn_robots::panda::Panda;
use projdyn_robots::phantom_omni::PhantomOmni;
use projdyn_tests::laws::{Laws, NAMES};
use std::time::Duration;

fn bench_robot<R: RobotModel<N> + Copy, const N: usize>(
    c: &mut Criterion,
    model: R,
    q: SVector<f64, N>,
    passive: usize,
) {
    let qd = SVector::<f64, N>::repeat(0.1);
    let plane = ToolPlane::z(model.forward_kinematics(&q)[(2, 3)]);
    let options = Options::default();
    let evaluate = |q: &SVector<f64, N>| {
        ConstrainedDynamics::<N, 1>::evaluate(&model, &plane, q, &qd, &options).unwrap()
    };
    let d = evaluate(&q);
    let x_d = Vector2::new(d.tool.position().x + 0.01, d.tool.position().y);
    let laws = Laws::new(&d, passive, q + SVector::repeat(0.05), x_d).unwrap();
    let mut group = c.benchmark_group(format!("control_{}", model.name()));
    group.bench_function("evaluate", |b| b.iter(|| evaluate(black_box(&q))));
    for (which, name) in NAMES.iter().enumerate() {
        if !Laws::<N, 1>::applies(which) {
            continue;
        }
        // Every law must succeed at this state, or the figure would time an error path.
        laws.compute(which, &d).unwrap();
        group.bench_function(*name, |b| {
            b.iter(|| laws.compute(which, &evaluate(black_box(&q))))
        });
    }
    let gamma = d.constraint.Jc.transpose() * Vector1::new(-0.3);
    group.bench_function("estimate", |b| {
        b.iter(|| ForceEstimate::from_torque(&evaluate(black_box(&q)), &gamma))
    });
    let mut sim =
        Simulator::<R, ToolPlane, N, 1>::new(model, plane, q, SimConfig::default()).unwrap();
    let tau = laws.compute(0, &d).unwrap();
    group.bench_function("sim_step", |b| b.iter(|| sim.step(black_box(&tau))));
    // The free robot (k = 0), held against gravity: the unconstrained plant.
    let mut free =
        Simulator::<R, Unconstrained, N, 0>::new(model, Unconstrained, q, SimConfig::default())
            .unwrap();
    let hold = d.h;
    group.bench_function("sim_step_free", |b| {
        b.iter(|| {
            if free.time() > 0.2 {
                free = Simulator::<R, Unconstrained, N, 0>::new(
                    model,
                    Unconstrained,
                    q,
                    SimConfig::default(),
                )
                .unwrap();
            }
            free.step(black_box(&hold))
        })
    });
    // Every joint with viscous and Coulomb friction, half of them pushed past
    // their bound: each step sorts stuck from slipping joints (KKT solves
    // with joints held) and integrates with the modes held.
    let friction = [JointFriction::new(0.1, 0.5, 0.0); N];
    let config = SimConfig {
        friction: Some(friction),
        ..SimConfig::default()
    };
    let mut sim = Simulator::<R, ToolPlane, N, 1>::new(model, plane, q, config).unwrap();
    let hold = d.h + SVector::from_fn(|i, _| if i % 2 == 0 { 0.8 } else { 0.2 });
    group.bench_function("sim_step_friction", |b| {
        b.iter(|| {
            if sim.time() > 0.2 {
                sim = Simulator::<R, ToolPlane, N, 1>::new(model, plane, q, config).unwrap();
            }
            sim.step(black_box(&hold))
        })
    });
    group.finish();
}

fn control(c: &mut Criterion) {
    bench_robot(c, PhantomOmni, SVector::from([0.1, 1.0, -1.6]), 2);
    bench_robot(
        c,
        Panda,
        SVector::from([0.0, -0.3, 0.0, -2.0, 0.0, 1.8, 0.8]),
        3,
    );
}

criterion_group! {
    name = benches;
    config = Criterion::default().warm_up_time(Duration::from_millis(500)).measurement_time(Duration::from_secs(2));
    targets = control
}
criterion_main!(benches);
