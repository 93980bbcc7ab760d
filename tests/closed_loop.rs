//! Closed loop on the PHANTOM Omni (the simulation cases of docs/thesis.md): each
//! controller family drives the constrained plant of `projdyn::sim` and
//! must settle within the stated bounds, fully actuated and with joint 2
//! or joint 3 passive.

use nalgebra::{SVector, Vector1, Vector2, Vector3};
use projdyn::constraint::{Constraint, ToolPlane};
use projdyn::control::*;
use projdyn::estimation::ForceEstimate;
use projdyn::sim::{SimConfig, Simulator};
use projdyn::{ConstrainedDynamics, Options, RobotModel};
use projdyn_robots::phantom_omni::PhantomOmni;
use std::f64::consts::{FRAC_PI_2, FRAC_PI_3, FRAC_PI_4, FRAC_PI_6};

const L1: f64 = 0.132;
const L2: f64 = 0.132;

/// Tool height of the PHANTOM (docs/phantom.md, "Kinematics": z = -(l1 s2 + l2 s23)).
fn height(q2: f64, q3: f64) -> f64 {
    -(L1 * q2.sin() + L2 * (q2 + q3).sin())
}

fn simulator<C: Constraint<3, Rows = nalgebra::Const<1>>>(
    constraint: C,
    q0: Vector3<f64>,
    passive: &[usize],
) -> Simulator<PhantomOmni, C, 3, 1> {
    let config = SimConfig {
        actuation: Actuation::with_passive(passive).unwrap(),
        ..SimConfig::default()
    };
    Simulator::new(PhantomOmni, constraint, q0, config).unwrap()
}

/// Steps `sim` for `seconds` with `torque(dynamics, t)`; returns the largest
/// value of `error(sim)` over the last `settled` seconds.
fn run<C: Constraint<3, Rows = nalgebra::Const<1>>>(
    sim: &mut Simulator<PhantomOmni, C, 3, 1>,
    seconds: f64,
    settled: f64,
    mut torque: impl FnMut(&ConstrainedDynamics<3, 1>, f64) -> SVector<f64, 3>,
    error: impl Fn(&Simulator<PhantomOmni, C, 3, 1>) -> f64,
) -> f64 {
    let mut worst: f64 = 0.0;
    while sim.time() < seconds {
        let d = sim.dynamics(&Options::default()).unwrap();
        let tau = torque(&d, sim.time());
        let report = sim.step(&tau).unwrap();
        for (i, applied) in report.applied.iter().enumerate() {
            if !sim_actuated(sim, i) {
                assert_eq!(*applied, 0.0, "passive joint {} received {applied}", i + 1);
            }
        }
        if sim.time() > seconds - settled {
            worst = worst.max(error(sim));
        }
    }
    worst
}

fn sim_actuated<C: Constraint<3, Rows = nalgebra::Const<1>>>(
    sim: &Simulator<PhantomOmni, C, 3, 1>,
    joint: usize,
) -> bool {
    sim.config().actuation.is_actuated(joint)
}

/// Spec 7.3 case 5.1.1: q0 = (0, pi/3, -pi/6) on the plane through the
/// start; q_d = (0.1 sin t, pi/4, q3*) with q3* solved onto the plane.
fn case_5_1_1(passive: &[usize], kp: f64, kd: f64, seconds: f64) -> f64 {
    let q0 = Vector3::new(0.0, FRAC_PI_3, -FRAC_PI_6);
    let z0 = height(q0[1], q0[2]);
    // l2 sin(q2 + q3) = -z0 - l1 sin(q2), the branch nearer q3 = 0.
    let q3_star = ((-z0 - L1 * FRAC_PI_4.sin()) / L2).asin() - FRAC_PI_4;
    assert!((height(FRAC_PI_4, q3_star) - z0).abs() < 1e-15);
    let mut sim = simulator(ToolPlane::z(z0), q0, passive);
    let law = JointMotion {
        gains: JointGains::uniform(kp, kd),
        actuation: Actuation::with_passive(passive).unwrap(),
    };
    let reference = |t: f64| JointReference {
        q: Vector3::new(0.1 * t.sin(), FRAC_PI_4, q3_star),
        qd: Vector3::new(0.1 * t.cos(), 0.0, 0.0),
        qdd: Vector3::new(-0.1 * t.sin(), 0.0, 0.0),
    };
    run(
        &mut sim,
        seconds,
        2.0,
        |d, t| law.compute(d, &reference(t)).unwrap(),
        |s| (reference(s.time()).q - s.q()).amax(),
    )
}

#[test]
fn joint_motion_tracks_case_5_1_1a_fully_actuated() {
    let error = case_5_1_1(&[], 15.0, 10.0, 10.0);
    assert!(
        error < 1e-5,
        "max joint error over the last 2 s: {error:.2e} rad"
    );
}

#[test]
fn joint_motion_tracks_case_5_1_1b_with_joint_3_passive() {
    // Spec 7.3: below 1e-3 rad in 20 s with tau3 = 0.
    let error = case_5_1_1(&[2], 10.0, 10.0, 20.0);
    assert!(
        error < 1e-3,
        "max joint error over the last 2 s: {error:.2e} rad"
    );
}

#[test]
fn joint_motion_tracks_case_5_1_1c_with_joint_2_passive() {
    let error = case_5_1_1(&[1], 10.0, 5.0, 20.0);
    assert!(
        error < 1e-3,
        "max joint error over the last 2 s: {error:.2e} rad"
    );
}

/// Spec 7.3 case 5.1.2: z = 0 plane from (0, pi/3, -2pi/3), tool to (0.152, 0.1).
fn case_5_1_2(passive: &[usize], kp: f64, kd: f64, seconds: f64) -> f64 {
    let q0 = Vector3::new(0.0, FRAC_PI_3, -2.0 * FRAC_PI_3);
    let mut sim = simulator(ToolPlane::z(0.0), q0, passive);
    let law = TaskMotion {
        task: TaskSpace::axes([0, 1]).unwrap(),
        gains: TaskGains::uniform(kp, kd),
        actuation: Actuation::with_passive(passive).unwrap(),
        posture: None,
    };
    let target = TaskReference::hold(Vector2::new(0.152, 0.1));
    run(
        &mut sim,
        seconds,
        1.0,
        |d, _| law.compute(d, &target).unwrap(),
        |s| {
            let p = s.tool_position();
            (p.xy() - target.x).norm().max(p.z.abs())
        },
    )
}

#[test]
fn task_motion_reaches_case_5_1_2a_with_the_thesis_gains() {
    let error = case_5_1_2(&[], 0.5, 0.3, 60.0);
    assert!(
        error < 1e-4,
        "tool error over the last second: {error:.2e} m"
    );
}

#[test]
fn task_motion_reaches_case_5_1_2b_with_joint_3_passive() {
    // Spec 7.3: |x - x_d| < 1e-4 m after 60 s, z = 0, tau3 = 0.
    let error = case_5_1_2(&[2], 0.1, 0.5, 60.0);
    assert!(
        error < 1e-4,
        "tool error over the last second: {error:.2e} m"
    );
}

#[test]
fn task_motion_holds_case_5_2a_on_the_x_plane_with_joint_3_passive() {
    // x = 0.132 plane from x0; tool to z = 0.03 (y held at 0), Kp 15, Kd 5.
    let q0 = Vector3::new(0.0, FRAC_PI_3, -2.0 * FRAC_PI_3);
    let mut sim = simulator(ToolPlane::x(0.132), q0, &[2]);
    let law = TaskMotion {
        task: TaskSpace::axes([1, 2]).unwrap(),
        gains: TaskGains::uniform(15.0, 5.0),
        actuation: Actuation::with_passive(&[2]).unwrap(),
        posture: None,
    };
    let target = TaskReference::hold(Vector2::new(0.0, 0.03));
    let error = run(
        &mut sim,
        10.0,
        1.0,
        |d, _| law.compute(d, &target).unwrap(),
        |s| {
            let p = s.tool_position();
            (Vector2::new(p.y, p.z) - target.x)
                .norm()
                .max((p.x - 0.132).abs())
        },
    );
    assert!(
        error < 1e-5,
        "tool error over the last second: {error:.2e} m"
    );
    assert!(
        sim.q()[0].abs() < 1e-6,
        "q1 should stay at q1(0): {}",
        sim.q()[0]
    );
}

/// E3-like hybrid: z = 0 plane at (0, -pi/4, pi/2), q1 = 0.1 sin(0.4 pi t),
/// Gamma_d = (0, 0.1, 0.05) N m = Jc^T lambda (lambda = -0.536 N), the
/// force fed back from the previous sample's sensorless estimate.
#[test]
fn joint_hybrid_tracks_motion_and_force_with_estimated_feedback() {
    let q0 = Vector3::new(0.0, -FRAC_PI_4, FRAC_PI_2);
    let mut sim = simulator(ToolPlane::z(0.0), q0, &[]);
    let law = JointHybrid {
        motion: JointMotion {
            gains: JointGains::uniform(40.0, 5.0),
            actuation: Actuation::full(),
        },
        G_f: 0.7,
    };
    let gamma_d = Vector3::new(0.0, 0.1, 0.05);
    let w = 0.4 * std::f64::consts::PI;
    let motion = |t: f64| JointReference {
        q: Vector3::new(0.1 * (w * t).sin(), -FRAC_PI_4, FRAC_PI_2),
        qd: Vector3::new(0.1 * w * (w * t).cos(), 0.0, 0.0),
        qdd: Vector3::new(-0.1 * w * w * (w * t).sin(), 0.0, 0.0),
    };
    let mut estimate = Vector3::zeros();
    let (mut joint_error, mut force_error) = (0.0_f64, 0.0_f64);
    while sim.time() < 10.0 {
        let d = sim.dynamics(&Options::default()).unwrap();
        let reference = JointHybridReference {
            motion: motion(sim.time()),
            Gamma_d: gamma_d,
            Gamma_c_hat: estimate,
        };
        let tau = law.compute(&d, &reference).unwrap();
        let report = sim.step(&tau).unwrap();
        estimate = ForceEstimate::from_torque(&d, &report.applied).Gamma_c;
        if sim.time() > 8.0 {
            joint_error = joint_error.max((motion(sim.time()).q - sim.q()).amax());
            force_error = force_error.max((report.plant.Gamma_c - gamma_d).amax());
        }
    }
    assert!(joint_error < 1e-4, "joint error {joint_error:.2e} rad");
    assert!(force_error < 1e-6, "force error {force_error:.2e} N m");
}

/// Case 5.3b: hybrid operational-space control holding a set-point on the
/// z = 0 plane while pressing down with 0.1 N (Kp 55, Kd 10, K_f 0.8).
#[test]
fn task_hybrid_holds_position_and_contact_force() {
    let q0 = Vector3::new(0.0, FRAC_PI_3, -2.0 * FRAC_PI_3);
    let mut sim = simulator(ToolPlane::z(0.0), q0, &[]);
    let motion = TaskMotion {
        task: TaskSpace::axes([0, 1]).unwrap(),
        gains: TaskGains::uniform(55.0, 10.0),
        actuation: Actuation::full(),
        posture: None,
    };
    let law = TaskHybrid { motion, K_f: 0.8 };
    let (x_d, f_d) = (Vector2::new(0.15, 0.03), Vector1::new(-0.1));
    let mut estimate = Vector3::zeros();
    let (mut position_error, mut force_error) = (0.0_f64, 0.0_f64);
    while sim.time() < 5.0 {
        let d = sim.dynamics(&Options::default()).unwrap();
        let reference = TaskHybridReference {
            motion: TaskReference::hold(x_d),
            F_d: f_d,
            Gamma_c_hat: estimate,
        };
        let tau = law.compute(&d, &reference).unwrap();
        let report = sim.step(&tau).unwrap();
        estimate = ForceEstimate::from_torque(&d, &report.applied).Gamma_c;
        if sim.time() > 4.0 {
            position_error = position_error.max((sim.tool_position().xy() - x_d).norm());
            force_error = force_error.max((report.plant.lambda - f_d).amax());
        }
    }
    assert!(
        position_error < 1e-5,
        "position error {position_error:.2e} m"
    );
    assert!(force_error < 1e-6, "force error {force_error:.2e} N");
}

/// Case 5.3d: with joint 2 passive the hybrid law keeps the motion but
/// cannot set the force (Pi = 0, control.md §4.5), as the thesis found.
#[test]
fn task_hybrid_with_joint_2_passive_moves_but_loses_the_force() {
    let q0 = Vector3::new(0.0, FRAC_PI_3, -2.0 * FRAC_PI_3);
    let mut sim = simulator(ToolPlane::z(0.0), q0, &[1]);
    let actuation = Actuation::with_passive(&[1]).unwrap();
    let motion = TaskMotion {
        task: TaskSpace::axes([0, 1]).unwrap(),
        gains: TaskGains::uniform(25.0, 10.0),
        actuation,
        posture: None,
    };
    let law = TaskHybrid { motion, K_f: 0.8 };
    let (x_d, f_d) = (Vector2::new(0.15, 0.03), Vector1::new(-0.1));
    let mut lambda = 0.0;
    while sim.time() < 5.0 {
        let d = sim.dynamics(&Options::default()).unwrap();
        let pi = (nalgebra::Matrix3::identity() + actuation.H(&d)) * d.I_minus_P;
        assert!(pi.amax() < 1e-9, "Pi = {pi}");
        let reference = TaskHybridReference {
            motion: TaskReference::hold(x_d),
            F_d: f_d,
            Gamma_c_hat: Vector3::zeros(),
        };
        let report = sim.step(&law.compute(&d, &reference).unwrap()).unwrap();
        lambda = report.plant.lambda[0];
    }
    assert!(
        (sim.tool_position().xy() - x_d).norm() < 1e-4,
        "motion is kept"
    );
    assert!(
        (lambda - f_d[0]).abs() > 1e-3,
        "the force should not be controllable: lambda = {lambda}"
    );
}

/// Case E4: force-priority law with joint 2 passive; joint 1 held by a PD
/// torque in the law's free directions.
#[test]
fn force_priority_sets_the_contact_force_with_joint_2_passive() {
    let q0 = Vector3::new(0.0, -FRAC_PI_4, FRAC_PI_2);
    let mut sim = simulator(ToolPlane::z(0.0), q0, &[1]);
    let law = ForcePriority::new(0.7, Actuation::with_passive(&[1]).unwrap());
    let gamma_d = Vector3::new(0.0, 0.1, 0.05);
    let mut estimate = Vector3::zeros();
    let mut force_error = 0.0_f64;
    while sim.time() < 1.0 {
        let d = sim.dynamics(&Options::default()).unwrap();
        let hold = Vector3::new(-2.0 * d.q()[0] - 0.5 * d.qd()[0], 0.0, 0.0);
        let reference = ForcePriorityReference {
            Gamma_d: gamma_d,
            Gamma_c_hat: estimate,
            Gamma_free: hold,
        };
        let report = sim.step(&law.compute(&d, &reference).unwrap()).unwrap();
        estimate = ForceEstimate::from_torque(&d, &report.applied).Gamma_c;
        if sim.time() > 0.5 {
            let reachable = d.I_minus_P * gamma_d;
            force_error = force_error.max((report.plant.Gamma_c - reachable).amax());
        }
    }
    assert!(force_error < 1e-6, "force error {force_error:.2e} N m");
}

/// The robot model is what the generated code says: a sanity anchor for the cases above.
#[test]
fn phantom_start_of_case_5_1_2_is_x0() {
    let pose = PhantomOmni.forward_kinematics(&Vector3::new(0.0, FRAC_PI_3, -2.0 * FRAC_PI_3));
    assert!((pose.fixed_view::<3, 1>(0, 3) - Vector3::new(0.132, 0.0, 0.0)).norm() < 1e-15);
}

/// Spec 3: both constraint-inertia variants drive the same closed loop.
#[test]
fn aghili_and_mistry_righetti_variants_give_the_same_trajectory() {
    let q0 = Vector3::new(0.0, FRAC_PI_3, -FRAC_PI_6);
    let z0 = height(q0[1], q0[2]);
    let trajectory = |inertia: projdyn::ConstraintInertia| {
        let options = Options {
            inertia,
            ..Options::default()
        };
        let mut sim = simulator(ToolPlane::z(z0), q0, &[2]);
        let law = JointMotion {
            gains: JointGains::uniform(10.0, 10.0),
            actuation: Actuation::with_passive(&[2]).unwrap(),
        };
        let mut states = vec![];
        while sim.time() < 2.0 {
            let d = sim.dynamics(&options).unwrap();
            let tau = law
                .compute(&d, &JointReference::hold(Vector3::new(0.3, 1.2, -0.6)))
                .unwrap();
            sim.step(&tau).unwrap();
            states.push(*sim.q());
        }
        states
    };
    let a = trajectory(projdyn::ConstraintInertia::default());
    for other in [
        projdyn::ConstraintInertia::Aghili,
        projdyn::ConstraintInertia::MistryRighetti { gamma: -2.0 },
    ] {
        let b = trajectory(other);
        let gap = a
            .iter()
            .zip(&b)
            .map(|(x, y)| (x - y).amax())
            .fold(0.0, f64::max);
        assert!(gap < 1e-10, "{other:?}: trajectories differ by {gap:.2e}");
    }
}

/// Spec 4.2: with the previous sample's estimate the force error follows
/// e[k] = -G_f e[k-1] (the robot held still, so Jc barely moves).
#[test]
fn force_error_decays_by_minus_g_f_per_sample() {
    let q0 = Vector3::new(0.0, -FRAC_PI_4, FRAC_PI_2);
    let mut sim = simulator(ToolPlane::z(0.0), q0, &[]);
    let g_f = 0.7;
    let law = JointHybrid {
        motion: JointMotion {
            gains: JointGains::uniform(40.0, 10.0),
            actuation: Actuation::full(),
        },
        G_f: g_f,
    };
    let gamma_d = Vector3::new(0.0, 0.1, 0.05);
    let mut estimate = Vector3::zeros();
    let mut errors = vec![];
    for _ in 0..12 {
        let d = sim.dynamics(&Options::default()).unwrap();
        let reference = JointHybridReference {
            motion: JointReference::hold(q0),
            Gamma_d: gamma_d,
            Gamma_c_hat: estimate,
        };
        let report = sim.step(&law.compute(&d, &reference).unwrap()).unwrap();
        estimate = ForceEstimate::from_torque(&d, &report.applied).Gamma_c;
        errors.push(report.plant.Gamma_c - gamma_d);
    }
    for k in 1..errors.len() {
        let predicted = -errors[k - 1] * g_f;
        assert!(
            (errors[k] - predicted).amax() < 1e-9 + 1e-6 * errors[0].amax(),
            "sample {k}: {} vs {predicted}",
            errors[k]
        );
    }
    assert!(errors[11].amax() < 0.7f64.powi(11) * errors[0].amax() * 1.01);
}

/// Case E6: no constraint (P = I, Khatib's law), a 3-D tool target.
#[test]
fn unconstrained_task_motion_reaches_a_3_d_target() {
    use projdyn::constraint::Unconstrained;
    let q0 = Vector3::new(0.0, FRAC_PI_3, -2.0 * FRAC_PI_3);
    let mut sim =
        Simulator::<_, _, 3, 0>::new(PhantomOmni, Unconstrained, q0, SimConfig::default()).unwrap();
    let law = TaskMotion {
        task: TaskSpace::axes([0, 1, 2]).unwrap(),
        gains: TaskGains::uniform(25.0, 10.0),
        actuation: Actuation::full(),
        posture: None,
    };
    let target = TaskReference::hold(Vector3::new(0.132 + 0.02, 0.03, -0.035));
    while sim.time() < 5.0 {
        let d = sim.dynamics(&Options::default()).unwrap();
        assert_eq!(d.P, nalgebra::Matrix3::identity());
        sim.step(&law.compute(&d, &target).unwrap()).unwrap();
    }
    assert!(
        (sim.tool_position() - target.x).norm() < 1e-6,
        "{}",
        sim.tool_position()
    );
}

/// Settings that would switch a guard off silently are refused: a NaN
/// `min_authority` (every comparison with it is false) and NaN or negative
/// rank tolerances (a NaN `rtol` drops out of the threshold's max).
#[test]
fn nan_guards_and_tolerances_are_refused_not_ignored() {
    let q0 = Vector3::new(0.0, -FRAC_PI_4, FRAC_PI_2);
    let sim = simulator(ToolPlane::z(0.0), q0, &[1]);
    let d = sim.dynamics(&Options::default()).unwrap();
    let mut law = ForcePriority::new(0.7, Actuation::with_passive(&[1]).unwrap());
    let reference = ForcePriorityReference {
        Gamma_d: Vector3::new(0.0, 0.1, 0.05),
        Gamma_c_hat: Vector3::zeros(),
        Gamma_free: Vector3::zeros(),
    };
    assert!(law.compute(&d, &reference).is_ok());
    law.min_authority = f64::NAN;
    let e = law.compute(&d, &reference).unwrap_err().to_string();
    assert!(e.contains("min_authority must be finite"), "{e}");
    for (rtol, atol) in [(f64::NAN, 1e-12), (1e-10, -1.0), (f64::INFINITY, 1e-12)] {
        let options = Options {
            tolerance: projdyn::linalg::Tolerance { rtol, atol },
            ..Options::default()
        };
        let e = sim.dynamics(&options).unwrap_err().to_string();
        assert!(e.contains("rank tolerance"), "{rtol} {atol}: {e}");
    }
}
