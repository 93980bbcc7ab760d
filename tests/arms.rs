//! Closed loop on redundant arms (the Panda, 7 joints; the PUMA 560, 6):
//! tool pose tasks with angular axes and a posture in the null space, free
//! and with the tool on a table, converging in task and posture.

use nalgebra::Const;
use nalgebra::{Rotation3, SVector, Vector3};
use projdyn::constraint::{Constraint, ToolPlane, Unconstrained};
use projdyn::control::*;
use projdyn::kinematics::{orientation_error, ToolKinematics};
use projdyn::sim::{SimConfig, Simulator};
use projdyn::{Options, RobotModel};
use projdyn_robots::panda::Panda;
use projdyn_robots::puma560::Puma560;

const PANDA_Q0: [f64; 7] = [0.0, -0.3, 0.0, -2.0, 0.0, 1.8, 0.8];

/// Runs `law` toward `reference` for `seconds`; the final simulator.
fn settle<R, C, const N: usize, const K: usize, const M: usize>(
    mut sim: Simulator<R, C, N, K>,
    law: &TaskMotion<N, M>,
    reference: &TaskReference<M>,
    seconds: f64,
) -> Simulator<R, C, N, K>
where
    R: RobotModel<N>,
    C: Constraint<N, Rows = Const<K>>,
{
    while sim.time() < seconds {
        let d = sim.dynamics(&Options::default()).unwrap();
        let tau = law.compute(&d, reference).unwrap();
        let report = sim.step(&tau).unwrap();
        assert!(
            report.limit.is_none(),
            "t = {}: {:?}",
            sim.time(),
            report.limit
        );
    }
    sim
}

fn tool<R: RobotModel<N>, const N: usize>(model: &R, q: &SVector<f64, N>) -> ToolKinematics<N> {
    ToolKinematics::evaluate(model, q, &SVector::zeros())
}

/// Point 2 of "Driving real arms": the tool moves on a table to a target
/// while its axis turns normal to it (rotation about the normal left free).
#[test]
fn the_panda_holds_the_tool_normal_to_a_table_while_moving_on_it() {
    let q0 = SVector::from(PANDA_Q0);
    let start = tool(&Panda, &q0);
    let table = ToolPlane::z(start.position().z);
    let sim = Simulator::<_, _, 7, 1>::new(Panda, table, q0, SimConfig::default()).unwrap();
    let law = TaskMotion {
        task: TaskSpace::axes([0, 1, 3, 4]).unwrap(),
        gains: TaskGains::uniform(49.0, 14.0),
        actuation: Actuation::full(),
        posture: Some(Posture::hold(q0, 16.0, 8.0)),
    };
    let down = *Rotation3::from_euler_angles(std::f64::consts::PI, 0.0, 0.0).matrix();
    let target = start.position().xy() + nalgebra::Vector2::new(-0.06, 0.08);
    let reference =
        TaskReference::hold(SVector::from([target.x, target.y, 0.0, 0.0])).with_orientation(down);
    let sim = settle(sim, &law, &reference, 5.0);
    let end = tool(&Panda, sim.q());
    assert!(
        (end.position().xy() - target).norm() < 1e-6,
        "{}",
        end.position()
    );
    assert!((end.position().z - start.position().z).abs() < 1e-9);
    // The tool's axis is the table's normal, pointing into it.
    let axis = end.rotation() * Vector3::z();
    assert!((axis + Vector3::z()).norm() < 1e-6, "tool axis {axis}");
    let e = orientation_error(&down, &end.rotation());
    assert!(e.xy().norm() < 1e-6, "{e}");
    assert!(sim.qd().norm() < 1e-5, "at rest: {}", sim.qd());
}

/// The posture's target is consistent with the task's (both from one q*),
/// so the arm must reach q* itself: task and posture converge.
fn converges_in_task_and_posture<R, const N: usize, const M: usize>(
    model: R,
    axes: [usize; M],
    q_star: SVector<f64, N>,
    offset: SVector<f64, N>,
) where
    R: RobotModel<N> + Copy,
{
    let target = tool(&model, &q_star);
    let task = TaskSpace::axes(axes).unwrap();
    let mut x = SVector::<f64, M>::zeros();
    for (i, axis) in axes.iter().enumerate() {
        if *axis < 3 {
            x[i] = target.position()[*axis];
        }
    }
    let reference = TaskReference::hold(x).with_orientation(target.rotation());
    let law = TaskMotion {
        task,
        gains: TaskGains::uniform(49.0, 14.0),
        actuation: Actuation::full(),
        posture: Some(Posture::hold(q_star, 25.0, 10.0)),
    };
    let q0 = q_star + offset;
    let sim = Simulator::<_, _, N, 0>::new(model, Unconstrained, q0, SimConfig::default()).unwrap();
    let sim = settle(sim, &law, &reference, 8.0);
    let end = tool(&model, sim.q());
    let position = (end.position() - target.position()).norm();
    let rotation = orientation_error(&target.rotation(), &end.rotation()).norm();
    assert!(
        position < 1e-6 && rotation < 1e-6,
        "{}: task error {position:e} m, {rotation:e} rad",
        model.name()
    );
    let posture = (sim.q() - q_star).amax();
    assert!(
        posture < 1e-5,
        "{}: posture error {posture:e} rad",
        model.name()
    );
}

#[test]
fn a_7_joint_arm_converges_in_pose_and_posture() {
    let q_star = SVector::from([0.3, -0.4, 0.2, -2.1, 0.1, 1.7, 0.6]);
    let offset = SVector::from([-0.1, 0.1, -0.15, 0.1, 0.1, -0.1, 0.2]);
    converges_in_task_and_posture(Panda, [0, 1, 2, 3, 4, 5], q_star, offset);
    converges_in_task_and_posture(Panda, [0, 1, 2], q_star, offset);
}

#[test]
fn a_6_joint_arm_converges_in_pointing_and_posture() {
    let q_star = SVector::from([0.2, 0.6, -1.1, 0.1, -0.7, 0.3]);
    let offset = SVector::from([-0.1, 0.1, -0.1, 0.15, 0.1, -0.1]);
    converges_in_task_and_posture(Puma560, [0, 1, 2, 3, 4], q_star, offset);
}

/// Without a posture the spare joints of a 5-axis task on the Panda are
/// undamped: the wrist spins up (as the issue found); with one they stay.
#[test]
fn without_a_posture_the_spare_joints_drift_and_with_one_they_hold() {
    let q0 = SVector::from(PANDA_Q0);
    let start = tool(&Panda, &q0);
    let reference = TaskReference::hold(SVector::from([
        start.position().x,
        start.position().y,
        start.position().z,
        0.0,
        0.0,
    ]))
    .with_orientation(start.rotation());
    let run = |posture: Option<Posture<7>>| {
        let config = SimConfig {
            limits: false,
            ..SimConfig::default()
        };
        let mut sim = Simulator::<_, _, 7, 0>::new(Panda, Unconstrained, q0, config).unwrap();
        let law = TaskMotion {
            task: TaskSpace::axes([0, 1, 2, 3, 4]).unwrap(),
            gains: TaskGains::uniform(25.0, 10.0),
            actuation: Actuation::full(),
            posture,
        };
        while sim.time() < 2.0 {
            let tau = law
                .compute(&sim.dynamics(&Options::default()).unwrap(), &reference)
                .unwrap();
            sim.step(&tau).unwrap();
        }
        (sim.q() - q0).amax()
    };
    let drift = run(None);
    let held = run(Some(Posture::hold(q0, 16.0, 8.0)));
    assert!(drift > 0.1, "free null space drifted only {drift} rad");
    assert!(held < 1e-9, "posture let the joints move {held} rad");
}
