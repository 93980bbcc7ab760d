//! One control step of every law family (evaluating the projected dynamics
//! at the state, then the law) and one simulator step, on the 3-joint
//! PHANTOM and the 7-joint Panda, each under a plane. Run:
//! `cargo bench -p projdyn-tests --bench control`.

// criterion_group! defines undocumented functions; a set-up that fails
// should stop the run rather than time an error path.
#![allow(missing_docs, clippy::unwrap_used)]

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use nalgebra::{SVector, Vector1, Vector2};
use projdyn::constraint::ToolPlane;
use projdyn::control::*;
use projdyn::estimation::ForceEstimate;
use projdyn::sim::{SimConfig, Simulator};
use projdyn::{ConstrainedDynamics, Options, RobotModel};
use projdyn_robots::panda::Panda;
use projdyn_robots::phantom_omni::PhantomOmni;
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
    let gamma_d = d.constraint.Jc.transpose() * Vector1::new(-0.3);
    let reference = JointReference::hold(q + SVector::repeat(0.05));
    let gains = JointGains::uniform(15.0, 10.0);
    let under = Actuation::with_passive(&[passive]).unwrap();
    let motion = JointMotion {
        gains,
        actuation: Actuation::full(),
    };
    let motion_passive = JointMotion {
        gains,
        actuation: under,
    };
    let force = JointForce { G_f: 0.7 };
    let force_reference = JointForceReference {
        Gamma_d: gamma_d,
        Gamma_c_hat: gamma_d * 0.9,
        Gamma_par: SVector::zeros(),
    };
    let hybrid = JointHybrid { motion, G_f: 0.7 };
    let hybrid_reference = JointHybridReference {
        motion: reference,
        Gamma_d: gamma_d,
        Gamma_c_hat: gamma_d * 0.9,
    };
    let priority = ForcePriority {
        G_f: 0.7,
        actuation: under,
    };
    let priority_reference = ForcePriorityReference {
        Gamma_d: gamma_d,
        Gamma_c_hat: gamma_d,
        Gamma_free: SVector::zeros(),
    };
    let x = Vector2::new(d.tool.position().x + 0.01, d.tool.position().y);
    let task = TaskMotion {
        task: TaskSpace::axes([0, 1]).unwrap(),
        gains: TaskGains::uniform(25.0, 10.0),
        actuation: Actuation::full(),
    };
    let task_passive = TaskMotion {
        actuation: under,
        ..task
    };
    let task_hybrid = TaskHybrid {
        motion: task,
        K_f: 0.8,
    };
    let task_hybrid_reference = TaskHybridReference {
        motion: TaskReference::hold(x),
        F_d: Vector1::new(-0.1),
        Gamma_c_hat: gamma_d,
    };
    // Every law must succeed at this state, or the figures would time an error path.
    motion_passive.compute(&d, &reference).unwrap();
    priority.compute(&d, &priority_reference).unwrap();
    task_passive.compute(&d, &TaskReference::hold(x)).unwrap();

    let mut group = c.benchmark_group(format!("control_{}", R::NAME));
    group.bench_function("evaluate", |b| b.iter(|| evaluate(black_box(&q))));
    group.bench_function("joint_motion", |b| {
        b.iter(|| motion.compute(&evaluate(black_box(&q)), &reference))
    });
    group.bench_function("joint_motion_passive", |b| {
        b.iter(|| motion_passive.compute(&evaluate(black_box(&q)), &reference))
    });
    group.bench_function("joint_force", |b| {
        b.iter(|| force.compute(&evaluate(black_box(&q)), &force_reference))
    });
    group.bench_function("joint_hybrid", |b| {
        b.iter(|| hybrid.compute(&evaluate(black_box(&q)), &hybrid_reference))
    });
    group.bench_function("force_priority", |b| {
        b.iter(|| priority.compute(&evaluate(black_box(&q)), &priority_reference))
    });
    group.bench_function("task_motion", |b| {
        b.iter(|| task.compute(&evaluate(black_box(&q)), &TaskReference::hold(x)))
    });
    group.bench_function("task_motion_passive", |b| {
        b.iter(|| task_passive.compute(&evaluate(black_box(&q)), &TaskReference::hold(x)))
    });
    group.bench_function("task_hybrid", |b| {
        b.iter(|| task_hybrid.compute(&evaluate(black_box(&q)), &task_hybrid_reference))
    });
    group.bench_function("estimate", |b| {
        b.iter(|| ForceEstimate::from_torque(&evaluate(black_box(&q)), &gamma_d))
    });
    let mut sim =
        Simulator::<R, ToolPlane, N, 1>::new(model, plane, q, SimConfig::default()).unwrap();
    let tau = motion.compute(&d, &reference).unwrap();
    group.bench_function("sim_step", |b| b.iter(|| sim.step(black_box(&tau))));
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
