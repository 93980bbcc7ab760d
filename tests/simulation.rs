//! The simulator: constraint drift over 10 s, agreement of its contact force
//! with the sensorless estimate, actuator saturation, the velocity filter
//! (started at rest or in motion), seeded encoder and torque measurement
//! noise, and singular or redundant constraint sets.

use nalgebra::Const;
use nalgebra::{SVector, Vector1, Vector3};
use projdyn::constraint::{Constraint, FixedJoint, ToolPlane, ToolPoint};
use projdyn::control::*;
use projdyn::estimation::ForceEstimate;
use projdyn::sim::{CurrentLimit, SimConfig, Simulator, VelocityFilter};
use projdyn::{ConstrainedDynamics, Options, RobotModel};
use projdyn_robots::panda::Panda;
use projdyn_robots::phantom_omni::PhantomOmni;
use std::f64::consts::{FRAC_PI_2, FRAC_PI_3, FRAC_PI_4};

/// Drives `sim` with a joint-space motion law toward `target` for `seconds`,
/// returning the largest |phi| seen.
fn drive<R: RobotModel<N>, C: Constraint<N, Rows = Const<K>>, const N: usize, const K: usize>(
    sim: &mut Simulator<R, C, N, K>,
    target: impl Fn(f64) -> SVector<f64, N>,
    seconds: f64,
) -> f64 {
    let law = JointMotion {
        gains: JointGains::uniform(20.0, 8.0),
        actuation: sim.config().actuation,
    };
    let mut worst: f64 = 0.0;
    while sim.time() < seconds {
        let d = sim.dynamics(&Options::default()).unwrap();
        let tau = law
            .compute(&d, &JointReference::hold(target(sim.time())))
            .unwrap();
        let report = sim.step(&tau).unwrap();
        assert!(report.plant.qdd.iter().all(|x| x.is_finite()));
        worst = worst.max(report.violation).max(sim.violation());
    }
    worst
}

#[test]
fn drift_stays_below_1e_9_over_10_s_on_the_phantom() {
    let q0 = Vector3::new(0.0, FRAC_PI_3, -2.0 * FRAC_PI_3);
    let mut sim =
        Simulator::<_, _, 3, 1>::new(PhantomOmni, ToolPlane::z(0.0), q0, SimConfig::default())
            .unwrap();
    let drift = drive(
        &mut sim,
        |t| Vector3::new(0.5 * t.sin(), 0.8 + 0.2 * t.cos(), -1.6),
        10.0,
    );
    assert!(drift < 1e-9, "drift {drift:.2e}");
}

#[test]
fn drift_stays_below_1e_9_over_10_s_on_the_panda_with_stacked_constraints() {
    let q0 = SVector::<f64, 7>::from([0.0, -0.3, 0.0, -2.0, 0.0, 1.8, 0.8]);
    let z0 = Panda.forward_kinematics(&q0)[(2, 3)];
    let constraint = (ToolPlane::z(z0), FixedJoint::<7>::new(2, 0.0).unwrap());
    let mut sim =
        Simulator::<_, _, 7, 2>::new(Panda, constraint, q0, SimConfig::default()).unwrap();
    let drift = drive(
        &mut sim,
        |t| q0 + SVector::<f64, 7>::repeat(0.3 * t.sin()),
        10.0,
    );
    assert!(drift < 1e-9, "drift {drift:.2e}");
}

#[test]
fn baumgarte_alone_keeps_the_drift_small() {
    let q0 = Vector3::new(0.0, FRAC_PI_3, -2.0 * FRAC_PI_3);
    let config = SimConfig {
        project: false,
        ..SimConfig::default()
    };
    let mut sim = Simulator::<_, _, 3, 1>::new(PhantomOmni, ToolPlane::z(0.0), q0, config).unwrap();
    let drift = drive(
        &mut sim,
        |t| Vector3::new(0.5 * t.sin(), 0.8 + 0.2 * t.cos(), -1.6),
        10.0,
    );
    assert!(drift < 1e-7, "drift {drift:.2e}");
}

#[test]
fn simulated_contact_force_equals_the_estimate_from_input_torques() {
    let q0 = Vector3::new(0.0, -FRAC_PI_4, FRAC_PI_2);
    let mut sim =
        Simulator::<_, _, 3, 1>::new(PhantomOmni, ToolPlane::z(0.0), q0, SimConfig::default())
            .unwrap();
    let law = JointMotion {
        gains: JointGains::uniform(20.0, 8.0),
        actuation: Actuation::full(),
    };
    while sim.time() < 2.0 {
        let t = sim.time();
        // The true state: the estimate's model and the plant agree exactly.
        let d = ConstrainedDynamics::<3, 1>::evaluate(
            &PhantomOmni,
            &ToolPlane::z(0.0),
            sim.q(),
            sim.qd(),
            &Options::default(),
        )
        .unwrap();
        let push = d.constraint.Jc.transpose() * Vector1::new(-0.3 - 0.2 * t.sin());
        let tau = law
            .compute(
                &d,
                &JointReference::hold(Vector3::new(0.4 * t.sin(), -FRAC_PI_4, FRAC_PI_2)),
            )
            .unwrap()
            + push;
        let report = sim.step(&tau).unwrap();
        let from_torque = ForceEstimate::from_torque(&d, &report.applied);
        let from_acceleration =
            ForceEstimate::from_acceleration(&d, &report.applied, &report.plant.qdd);
        let scale = report.plant.Gamma_c.amax().max(1e-3);
        assert!(
            (from_torque.Gamma_c - report.plant.Gamma_c).amax() < 1e-8 * scale,
            "t = {t}: 2.15 estimate"
        );
        assert!(
            (from_acceleration.Gamma_c - report.plant.Gamma_c).amax() < 1e-8 * scale,
            "t = {t}: 2.14 estimate"
        );
        assert!(
            (from_torque.lambda - report.plant.lambda).amax() < 1e-8 * scale,
            "t = {t}: lambda"
        );
        // The tool force is lambda along the plane normal.
        assert!(
            (from_torque.tool_force - Vector3::z() * report.plant.lambda[0]).amax() < 1e-8 * scale,
            "t = {t}: tool force"
        );
    }
}

#[test]
fn current_limit_clips_each_channel_then_scales_all_together() {
    let limit = CurrentLimit::phantom(Vector3::repeat(1.0)).unwrap();
    let scaled = limit.saturate(&Vector3::new(1.0, -1.5, 2.0));
    assert!((scaled - Vector3::new(1.0, -1.5, 1.6) * (2.2 / 4.1)).amax() < 1e-15);
    assert_eq!(
        limit.saturate(&Vector3::new(0.5, 0.5, 0.5)),
        Vector3::new(0.5, 0.5, 0.5)
    );
    // Torque constants convert torque to current and back.
    let limit = CurrentLimit::phantom(Vector3::new(0.1, 0.2, 0.2)).unwrap();
    let out = limit.saturate(&Vector3::new(0.5, 0.0, 0.0));
    assert!((out - Vector3::new(0.16, 0.0, 0.0)).amax() < 1e-15);
    assert!(CurrentLimit::phantom(Vector3::new(0.1, 0.0, 0.2)).is_err());
}

#[test]
fn simulator_applies_the_saturated_torque_and_zero_to_passive_joints() {
    let q0 = Vector3::new(0.0, FRAC_PI_3, -2.0 * FRAC_PI_3);
    let config = SimConfig {
        actuation: Actuation::with_passive(&[2]).unwrap(),
        current_limit: Some(CurrentLimit::phantom(Vector3::repeat(0.1)).unwrap()),
        ..SimConfig::default()
    };
    let mut sim = Simulator::<_, _, 3, 1>::new(PhantomOmni, ToolPlane::z(0.0), q0, config).unwrap();
    let report = sim.step(&Vector3::new(0.3, -0.05, 0.7)).unwrap();
    // 3 A and -0.5 A: channel clip to 1.6 A, sum 2.1 A <= 2.2 A; joint 3 is passive.
    assert!((report.applied - Vector3::new(0.16, -0.05, 0.0)).amax() < 1e-15);
    assert_eq!(report.applied[2], 0.0);
}

#[test]
fn velocity_filter_passes_ramps_rejects_constants_and_attenuates_high_frequencies() {
    let dt = 1e-3;
    let wn = 2.0 * std::f64::consts::PI * 20.0;
    let mut constant = VelocityFilter::new(wn, 0.707, dt, &Vector1::new(0.7)).unwrap();
    let mut ramp = VelocityFilter::new(wn, 0.707, dt, &Vector1::new(0.0)).unwrap();
    let mut fast = VelocityFilter::new(wn, 0.707, dt, &Vector1::new(0.0)).unwrap();
    let w_fast = 10.0 * wn;
    let (mut peak, mut last_ramp, mut last_constant) = (0.0_f64, 0.0, 1.0);
    for k in 1..=4000 {
        let t = k as f64 * dt;
        last_constant = constant.update(&Vector1::new(0.7))[0];
        last_ramp = ramp.update(&Vector1::new(0.25 * t))[0];
        let v = fast.update(&Vector1::new(1e-3 * (w_fast * t).sin()))[0];
        if t > 1.0 {
            peak = peak.max(v.abs());
        }
    }
    assert_eq!(last_constant, 0.0);
    assert!((last_ramp - 0.25).abs() < 1e-9, "ramp slope {last_ramp}");
    // A true derivative has amplitude 1e-3 w_fast; the filter passes well under a fifth of it.
    assert!(
        peak < 0.2 * 1e-3 * w_fast,
        "peak {peak} vs {}",
        1e-3 * w_fast
    );
    assert!(VelocityFilter::new(-1.0, 0.7, dt, &Vector1::new(0.0)).is_err());
}

#[test]
fn a_velocity_filter_started_in_motion_reads_the_motion_from_its_first_sample() {
    let (dt, wn, v) = (1e-3, 150.0, 0.9);
    let mut moving =
        VelocityFilter::moving(wn, 0.707, dt, &Vector1::new(0.3), &Vector1::new(v)).unwrap();
    let mut at_rest = VelocityFilter::new(wn, 0.707, dt, &Vector1::new(0.3)).unwrap();
    let mut worst_at_rest = 0.0_f64;
    for k in 1..=200 {
        let q = Vector1::new(0.3 + v * k as f64 * dt);
        let read = moving.update(&q)[0];
        assert!((read - v).abs() < 1e-12, "sample {k}: {read}");
        worst_at_rest = worst_at_rest.max((at_rest.update(&q)[0] - v).abs());
    }
    // The filter started at rest kicks: its first output is far from v.
    assert!(worst_at_rest > 0.5 * v, "{worst_at_rest}");
}

fn noisy_run(seed: u64) -> Vec<f64> {
    let q0 = Vector3::new(0.0, FRAC_PI_3, -2.0 * FRAC_PI_3);
    let config = SimConfig {
        encoder_noise: 1e-4,
        velocity_filter: Some(150.0),
        seed,
        ..SimConfig::default()
    };
    let mut sim = Simulator::<_, _, 3, 1>::new(PhantomOmni, ToolPlane::z(0.0), q0, config).unwrap();
    let law = JointMotion {
        gains: JointGains::uniform(20.0, 5.0),
        actuation: Actuation::full(),
    };
    let mut trace = Vec::new();
    for _ in 0..500 {
        let tau = law
            .compute(
                &sim.dynamics(&Options::default()).unwrap(),
                &JointReference::hold(Vector3::new(0.2, 1.0, -1.8)),
            )
            .unwrap();
        sim.step(&tau).unwrap();
        trace.extend(sim.q().iter().chain(sim.measurement().qd.iter()));
    }
    trace
}

#[test]
fn noise_is_deterministic_for_a_seed() {
    let (a, b, c) = (noisy_run(7), noisy_run(7), noisy_run(8));
    assert_eq!(a, b);
    assert_ne!(a, c);
    assert!(a.iter().all(|x| x.is_finite()));
}

#[test]
fn fixed_tool_point_on_a_3_joint_arm_runs_without_nan_through_singular_states() {
    // k = 3 on n = 3: the arm is pinned (P = 0) and, stretched out, Jc has rank 2.
    for q0 in [
        Vector3::new(0.0, FRAC_PI_3, -2.0 * FRAC_PI_3),
        Vector3::new(0.3, 0.4, 0.0),
    ] {
        let point = ToolPoint::new(
            PhantomOmni
                .forward_kinematics(&q0)
                .fixed_view::<3, 1>(0, 3)
                .into_owned(),
        );
        let mut sim =
            Simulator::<_, _, 3, 3>::new(PhantomOmni, point, q0, SimConfig::default()).unwrap();
        let d = sim.dynamics(&Options::default()).unwrap();
        assert_eq!(d.projection.rank, if q0[2] == 0.0 { 2 } else { 3 });
        let drift = drive(&mut sim, |t| Vector3::new(t.sin(), 1.0, -1.0), 2.0);
        assert!(sim.q().iter().chain(sim.qd().iter()).all(|x| x.is_finite()));
        if q0[2] != 0.0 {
            assert!(drift < 1e-9, "drift {drift:.2e}");
        } else {
            // Stretched out, the elbow may bend to first order (Jc has rank 2) but not to
            // second: no constraint force can stop that drift, it stays bounded.
            assert!(drift < 1e-2, "drift {drift:.2e}");
        }
    }
}

#[test]
fn two_parallel_planes_run_like_one() {
    let q0 = Vector3::new(0.0, FRAC_PI_3, -2.0 * FRAC_PI_3);
    let twice = (
        ToolPlane::z(0.0),
        ToolPlane::new(Vector3::new(0.0, 0.0, 2.0), 0.0).unwrap(),
    );
    let mut redundant =
        Simulator::<_, _, 3, 2>::new(PhantomOmni, twice, q0, SimConfig::default()).unwrap();
    let mut single =
        Simulator::<_, _, 3, 1>::new(PhantomOmni, ToolPlane::z(0.0), q0, SimConfig::default())
            .unwrap();
    let target = |t: f64| Vector3::new(0.3 * t.sin(), 1.2, -2.0);
    drive(&mut redundant, target, 2.0);
    drive(&mut single, target, 2.0);
    assert!(
        (redundant.q() - single.q()).amax() < 1e-9,
        "{} vs {}",
        redundant.q(),
        single.q()
    );
}

#[test]
fn simulator_rejects_bad_settings_and_non_finite_commands() {
    let q0 = Vector3::new(0.0, FRAC_PI_3, -2.0 * FRAC_PI_3);
    for config in [
        SimConfig {
            dt: 0.0,
            ..SimConfig::default()
        },
        SimConfig {
            dt: f64::NAN,
            ..SimConfig::default()
        },
        SimConfig {
            substeps: 0,
            ..SimConfig::default()
        },
        SimConfig {
            encoder_noise: -1.0,
            ..SimConfig::default()
        },
    ] {
        assert!(Simulator::<_, _, 3, 1>::new(PhantomOmni, ToolPlane::z(0.0), q0, config).is_err());
    }
    let mut sim =
        Simulator::<_, _, 3, 1>::new(PhantomOmni, ToolPlane::z(0.0), q0, SimConfig::default())
            .unwrap();
    assert!(sim.step(&Vector3::new(f64::NAN, 0.0, 0.0)).is_err());
    assert_eq!(sim.time(), 0.0, "a refused step leaves the state alone");
}

/// Found by `no_panic`: a plane out of reach (z = 1e307) made the start's
/// projection overflow and the simulator began from a NaN state.
#[test]
fn r3_unreachable_constraint_at_the_start_is_an_error() {
    let q0 = Vector3::new(0.0, -1.0932186492725842, -3.3353815212632147);
    let far = Simulator::<_, _, 3, 1>::new(
        PhantomOmni,
        ToolPlane::z(1.0763659656350748e307),
        q0,
        SimConfig::default(),
    );
    assert!(far.is_err());
    let out_of_reach =
        Simulator::<_, _, 3, 1>::new(PhantomOmni, ToolPlane::z(5.0), q0, SimConfig::default());
    assert!(
        matches!(out_of_reach, Err(projdyn::Error::Unsolvable { .. })),
        "{:?}",
        out_of_reach.err()
    );
}

/// Spec 3: the floor pushes while lambda <= 0; lifting the tool makes the
/// bilateral plant pull, which the report flags.
#[test]
fn a_pulling_contact_is_reported_as_separating() {
    let q0 = Vector3::new(0.0, -FRAC_PI_4, FRAC_PI_2);
    let mut sim =
        Simulator::<_, _, 3, 1>::new(PhantomOmni, ToolPlane::z(0.0), q0, SimConfig::default())
            .unwrap();
    let resting = sim.step(&Vector3::zeros()).unwrap();
    assert!(resting.plant.lambda[0] < 0.0 && !resting.separating());
    let d = sim.dynamics(&Options::default()).unwrap();
    // Gravity compensation plus an upward pull of 0.5 N at the tool: Gamma = h + Jc^T (+0.5).
    let lift = d.h + d.constraint.Jc.transpose() * Vector1::new(0.5);
    let lifting = sim.step(&lift).unwrap();
    assert!(
        lifting.plant.lambda[0] > 0.4 && lifting.separating(),
        "{}",
        lifting.plant.lambda
    );
}

/// The measured torque: the applied torque plus noise of the configured
/// standard deviation per joint, which the joints do not receive (the
/// motion is that of a run without it) and which leaves the encoder noise
/// of the seed as it was.
#[test]
fn torque_noise_is_on_the_measurement_only_with_its_deviation_per_joint() {
    let q0 = Vector3::new(0.1, -0.6, 0.7);
    let run = |torque_noise: Vector3<f64>| {
        let config = SimConfig {
            encoder_noise: 1e-5,
            torque_noise,
            seed: 3,
            ..SimConfig::default()
        };
        let mut sim = Simulator::<_, _, 3, 0>::new(
            PhantomOmni,
            projdyn::constraint::Unconstrained,
            q0,
            config,
        )
        .unwrap();
        let mut rows = vec![];
        for k in 0..20_000 {
            let tau = Vector3::new(0.01, -0.02, 0.005) * (k as f64 * 1e-3).sin();
            let report = sim.step(&tau).unwrap();
            let m = sim.measurement();
            rows.push((*sim.q(), m.q, m.tau - report.applied));
        }
        rows
    };
    let sigma = Vector3::new(1e-3, 2e-3, 5e-4);
    let (quiet, noisy) = (run(Vector3::zeros()), run(sigma));
    let mut square = Vector3::zeros();
    for ((q, encoder, none), (q_noisy, encoder_noisy, error)) in quiet.iter().zip(&noisy) {
        assert_eq!(q, q_noisy, "the joints receive the applied torque");
        assert_eq!(encoder, encoder_noisy, "the encoder noise is the seed's");
        assert_eq!(*none, Vector3::zeros());
        square += error.component_mul(error);
    }
    let std = (square / noisy.len() as f64).map(f64::sqrt);
    for j in 0..3 {
        // 20,000 samples: the sample deviation within 3 % of sigma.
        assert!(
            (std[j] / sigma[j] - 1.0).abs() < 0.03,
            "joint {}: {}",
            j + 1,
            std[j]
        );
    }
}

/// The PHANTOM with effort limits a hand-written model might give.
struct BadLimits([f64; 3]);

impl RobotModel<3> for BadLimits {
    fn name(&self) -> &str {
        "bad_limits"
    }
    fn joint_names(&self) -> [&str; 3] {
        PhantomOmni.joint_names()
    }
    fn forward_kinematics(&self, q: &SVector<f64, 3>) -> nalgebra::Matrix4<f64> {
        PhantomOmni.forward_kinematics(q)
    }
    fn jacobian(&self, q: &SVector<f64, 3>) -> nalgebra::SMatrix<f64, 6, 3> {
        PhantomOmni.jacobian(q)
    }
    fn jacobian_dot_qd(&self, q: &SVector<f64, 3>, qd: &SVector<f64, 3>) -> nalgebra::Vector6<f64> {
        PhantomOmni.jacobian_dot_qd(q, qd)
    }
    fn mass_matrix(&self, q: &SVector<f64, 3>) -> nalgebra::SMatrix<f64, 3, 3> {
        PhantomOmni.mass_matrix(q)
    }
    fn coriolis(&self, q: &SVector<f64, 3>, qd: &SVector<f64, 3>) -> SVector<f64, 3> {
        PhantomOmni.coriolis(q, qd)
    }
    fn gravity(&self, q: &SVector<f64, 3>) -> SVector<f64, 3> {
        PhantomOmni.gravity(q)
    }
    fn inverse_dynamics(
        &self,
        q: &SVector<f64, 3>,
        qd: &SVector<f64, 3>,
        qdd: &SVector<f64, 3>,
    ) -> SVector<f64, 3> {
        PhantomOmni.inverse_dynamics(q, qd, qdd)
    }
    fn effort_limits(&self) -> [f64; 3] {
        self.0
    }
}

/// Effort limits that are negative or NaN are refused at the start (the
/// step's clamp would panic on them); infinite ones mean none.
#[test]
fn the_simulator_refuses_effort_limits_that_are_negative_or_nan() {
    let q0 = Vector3::new(0.0, FRAC_PI_3, -std::f64::consts::FRAC_PI_6);
    for limits in [[-1.0, 1.0, 1.0], [1.0, f64::NAN, 1.0], [1.0, 1.0, 0.0]] {
        let sim = Simulator::<_, _, 3, 1>::new(
            BadLimits(limits),
            ToolPlane::z(0.0),
            q0,
            SimConfig::default(),
        );
        let Err(e) = sim else {
            panic!("{limits:?} accepted")
        };
        assert!(
            e.to_string().contains("effort limits must be positive"),
            "{e}"
        );
    }
    let mut sim = Simulator::<_, _, 3, 1>::new(
        BadLimits([f64::INFINITY; 3]),
        ToolPlane::z(0.0),
        q0,
        SimConfig::default(),
    )
    .unwrap();
    sim.step(&Vector3::new(0.01, 0.02, 0.0)).unwrap();
}
