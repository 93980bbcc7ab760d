//! The simulator's joint friction and limits: a joint loaded within its
//! Coulomb bound stays exactly still and slides past it, a sliding joint
//! comes to rest and stays there, the energy balance holds with friction
//! taking its share, effort limits clamp the torque and leaving a position
//! or velocity limit is reported.

use nalgebra::Const;
use nalgebra::{Matrix4, SMatrix, SVector, Vector6};
use projdyn::constraint::{Constraint, ToolPlane, Unconstrained};
use projdyn::friction::JointFriction;
use projdyn::sim::{LimitKind, SimConfig, Simulator};
use projdyn::RobotModel;
use projdyn_robots::panda::Panda;
use projdyn_tests::fixtures::panda_urdf::{self, PandaUrdf};
use projdyn_tests::Rng;

const Q0: [f64; 7] = [0.0, -0.3, 0.0, -2.0, 0.0, 1.8, 0.8];

/// Only joint 2 has friction: Coulomb 2 N m, viscous 0.5 N m s/rad.
fn joint_2_friction() -> [JointFriction; 7] {
    let mut friction = [JointFriction::NONE; 7];
    friction[1] = JointFriction::new(0.5, 2.0, 0.0);
    friction
}

/// The Panda at rest at Q0, friction on joint 2 alone, and the torque that
/// compensates gravity exactly but for `load` N m taken off joint 2.
fn joint_2_loaded(load: f64) -> (Simulator<Panda, Unconstrained, 7, 0>, SVector<f64, 7>) {
    let q0 = SVector::from(Q0);
    let config = SimConfig {
        friction: Some(joint_2_friction()),
        ..SimConfig::default()
    };
    let sim = Simulator::new(Panda, Unconstrained, q0, config).unwrap();
    let mut command = Panda.gravity(&q0);
    command[1] -= load;
    (sim, command)
}

/// Joint 2's positions, one per step, under [`joint_2_loaded`] for `seconds`.
fn loaded_joint_2(load: f64, seconds: f64) -> Vec<f64> {
    let (mut sim, command) = joint_2_loaded(load);
    let mut q2 = vec![];
    while sim.time() < seconds {
        sim.step(&command).unwrap();
        q2.push(sim.q()[1]);
    }
    q2
}

#[test]
fn a_joint_loaded_below_its_coulomb_bound_stays_still_without_chattering() {
    let q2 = loaded_joint_2(1.9, 5.0);
    let drift = q2.iter().map(|q| (q - Q0[1]).abs()).fold(0.0, f64::max);
    // Stuck is a constraint row, so "still" is exact, not a small creep.
    assert_eq!(drift, 0.0, "drift over 5 s");
}

#[test]
fn a_joint_loaded_above_its_coulomb_bound_slides() {
    let q2 = loaded_joint_2(2.1, 0.3);
    let moved = (q2.last().unwrap() - Q0[1]).abs();
    assert!(moved > 1e-3, "moved {moved:e} rad in 0.3 s");
    // Pulled by 0.1 N m of net torque, it accelerates: it moved more in the
    // second half of the run than in the first.
    let half = q2[q2.len() / 2] - Q0[1];
    assert!((moved - half.abs()) > half.abs(), "{half} then {moved}");
}

#[test]
fn the_stuck_joint_holds_with_the_torque_that_keeps_it() {
    let (mut sim, command) = joint_2_loaded(1.5);
    let report = sim.step(&command).unwrap();
    assert!(
        (report.plant.friction[1] + 1.5).abs() < 1e-9,
        "{}",
        report.plant.friction
    );
    assert_eq!(report.dissipated, 0.0);
}

/// Every joint with friction, set moving: it comes to rest and stays there.
#[test]
fn a_sliding_arm_comes_to_rest_and_stays_at_rest() {
    let q0 = SVector::from(Q0);
    let friction = [JointFriction::new(0.1, 1.0, 0.0); 7];
    let config = SimConfig {
        friction: Some(friction),
        ..SimConfig::default()
    };
    let qd0 = SVector::<f64, 7>::from([0.3, -0.2, 0.25, 0.2, -0.3, 0.2, 0.4]);
    let mut sim =
        Simulator::<_, _, 7, 0>::with_velocity(Panda, Unconstrained, q0, qd0, config).unwrap();
    let mut resting_since = None;
    let mut dissipated = 0.0;
    while sim.time() < 3.0 {
        let hold = Panda.gravity(sim.q());
        dissipated += sim.step(&hold).unwrap().dissipated;
        match (resting_since, sim.qd().amax() == 0.0) {
            (None, true) => resting_since = Some((sim.time(), *sim.q())),
            (Some((t, q)), still) => {
                assert!(
                    still,
                    "moved again at {} s after resting from {t} s",
                    sim.time()
                );
                assert!((sim.q() - q).amax() < 1e-12, "crept after {t} s");
            }
            (None, false) => {}
        }
    }
    let (t, _) = resting_since.expect("at rest within 3 s");
    assert!(t < 1.0, "rest at {t} s");
    let kinetic = 0.5 * qd0.dot(&(Panda.mass_matrix(&q0) * qd0));
    // Gravity is compensated but the arm moved, so the budget is only near.
    assert!(dissipated > 0.5 * kinetic, "{dissipated} of {kinetic} J");
}

/// The Panda without gravity, so its energy is the kinetic alone.
#[derive(Clone, Copy)]
struct Weightless;

impl RobotModel<7> for Weightless {
    fn name(&self) -> &str {
        "weightless_panda"
    }
    fn joint_names(&self) -> [&str; 7] {
        Panda.joint_names()
    }
    fn forward_kinematics(&self, q: &SVector<f64, 7>) -> Matrix4<f64> {
        Panda.forward_kinematics(q)
    }
    fn jacobian(&self, q: &SVector<f64, 7>) -> SMatrix<f64, 6, 7> {
        Panda.jacobian(q)
    }
    fn jacobian_dot_qd(&self, q: &SVector<f64, 7>, qd: &SVector<f64, 7>) -> Vector6<f64> {
        Panda.jacobian_dot_qd(q, qd)
    }
    fn mass_matrix(&self, q: &SVector<f64, 7>) -> SMatrix<f64, 7, 7> {
        Panda.mass_matrix(q)
    }
    fn coriolis(&self, q: &SVector<f64, 7>, qd: &SVector<f64, 7>) -> SVector<f64, 7> {
        Panda.coriolis(q, qd)
    }
    fn gravity(&self, _q: &SVector<f64, 7>) -> SVector<f64, 7> {
        SVector::zeros()
    }
    fn inverse_dynamics(
        &self,
        q: &SVector<f64, 7>,
        qd: &SVector<f64, 7>,
        qdd: &SVector<f64, 7>,
    ) -> SVector<f64, 7> {
        Panda.mass_matrix(q) * qdd + Panda.coriolis(q, qd)
    }
}

/// dT = sum Gamma . dq - dissipated over a run of random held torques,
/// free and on a plane (whose force does no work).
fn energy_balance<C: Constraint<7, Rows = Const<K>> + Copy, const K: usize>(
    constraint: C,
    friction: [JointFriction; 7],
) -> (f64, f64) {
    let q0 = SVector::from(Q0);
    let config = SimConfig {
        friction: Some(friction),
        substeps: 4,
        ..SimConfig::default()
    };
    let mut sim = Simulator::<_, _, 7, K>::new(Weightless, constraint, q0, config).unwrap();
    let kinetic = |sim: &Simulator<Weightless, C, 7, K>| {
        0.5 * sim.qd().dot(&(Weightless.mass_matrix(sim.q()) * sim.qd()))
    };
    let mut rng = Rng::new(7);
    let (mut work, mut dissipated, mut scale) = (0.0, 0.0, 0.0);
    while sim.time() < 2.0 {
        // A new random torque every 50 ms, with pauses where friction stops the arm.
        let step = (sim.time() / 0.05).round() as usize;
        let tau = if step % 4 == 3 {
            SVector::zeros()
        } else {
            SVector::<f64, 7>::from_fn(|_, _| rng.uniform(-3.0, 3.0))
        };
        for _ in 0..50 {
            let before = *sim.q();
            let report = sim.step(&tau).unwrap();
            let w = report.applied.dot(&(sim.q() - before));
            work += w;
            scale += w.abs();
            dissipated += report.dissipated;
        }
    }
    let balance = kinetic(&sim) - (work - dissipated);
    assert!(dissipated > 0.0);
    (balance.abs() / scale, dissipated / scale)
}

#[test]
fn energy_balances_with_friction_dissipating() {
    let viscous = [JointFriction::new(0.3, 0.0, 0.0); 7];
    let dry = [JointFriction::new(0.1, 0.4, 0.0); 7];
    for (label, friction) in [("viscous", viscous), ("viscous and Coulomb", dry)] {
        let (free, share) = energy_balance::<_, 0>(Unconstrained, friction);
        assert!(
            free < 1e-6,
            "{label}, free: balance off by {free:e} of the work"
        );
        assert!(share > 0.05, "{label}: friction took {share} of the work");
        let plane = ToolPlane::z(Panda.forward_kinematics(&SVector::from(Q0))[(2, 3)]);
        let (on_plane, _) = energy_balance::<_, 1>(plane, friction);
        assert!(
            on_plane < 1e-5,
            "{label}, on a plane: balance off by {on_plane:e}"
        );
    }
}

#[test]
fn the_generated_friction_table_is_what_friction_computes() {
    let mut rng = Rng::new(3);
    for _ in 0..100 {
        let qd = SVector::<f64, 7>::from_fn(|_, _| rng.uniform(-2.0, 2.0));
        let table = SVector::<f64, 7>::from_fn(|i, _| panda_urdf::FRICTION[i].torque(qd[i]));
        assert!((PandaUrdf.friction(&qd) - table).amax() < 1e-15);
    }
    assert_eq!(PandaUrdf.friction_parameters(), panda_urdf::FRICTION);
    assert_eq!(Panda.friction_parameters(), [JointFriction::NONE; 7]);
}

#[test]
fn effort_limits_clamp_the_applied_torque_unless_off() {
    let q0 = SVector::from(Q0);
    let command = SVector::<f64, 7>::from([500.0, -500.0, 1.0, 0.0, 50.0, 0.0, -50.0]);
    let mut sim =
        Simulator::<_, _, 7, 0>::new(Panda, Unconstrained, q0, SimConfig::default()).unwrap();
    let applied = sim.step(&command).unwrap().applied;
    assert_eq!(
        applied,
        SVector::from([87.0, -87.0, 1.0, 0.0, 12.0, 0.0, -12.0])
    );
    let off = SimConfig {
        limits: false,
        ..SimConfig::default()
    };
    let mut sim = Simulator::<_, _, 7, 0>::new(Panda, Unconstrained, q0, off).unwrap();
    assert_eq!(sim.step(&command).unwrap().applied, command);
}

#[test]
fn leaving_a_position_or_velocity_limit_is_reported() {
    let q0 = SVector::from(Q0);
    let mut sim =
        Simulator::<_, _, 7, 0>::new(Panda, Unconstrained, q0, SimConfig::default()).unwrap();
    // Joint 7 alone, pushed at its effort limit: it reaches 2.61 rad/s before 2.8973 rad.
    let mut command = Panda.gravity(&q0);
    command[6] += 12.0;
    let exit = loop {
        let report = sim.step(&command).unwrap();
        if let Some(exit) = report.limit {
            break exit;
        }
        assert!(sim.time() < 5.0, "no limit left in 5 s");
    };
    assert_eq!(exit.joint, 6);
    assert_eq!(exit.kind, LimitKind::Velocity);
    assert!(exit.value > 2.61 && exit.bound == 2.61, "{exit:?}");
    // Without the velocity limit in the way, a slow push leaves the position range.
    let mut sim = Simulator::<_, _, 7, 0>::with_velocity(
        Panda,
        Unconstrained,
        q0,
        SVector::from([0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 2.0]),
        SimConfig::default(),
    )
    .unwrap();
    let exit = loop {
        if let Some(exit) = sim.step(&Panda.gravity(sim.q())).unwrap().limit {
            break exit;
        }
        assert!(sim.time() < 5.0, "no limit left in 5 s");
    };
    assert_eq!((exit.joint, exit.kind), (6, LimitKind::Position));
    assert!(exit.value > exit.bound && exit.bound == 2.8973, "{exit:?}");
}
