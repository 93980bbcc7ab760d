//! Every generated function agrees with the numeric reference on 1000 random
//! states of every bundled robot (DH and URDF, with and without armature and
//! friction), and the one-pass `dynamics` carries the same friction.

use crate::assert_close;
use nalgebra::SVector;
use projdyn::RobotModel;
use projdyn_codegen::reference;
use projdyn_tests::{dynamic, entries, load, Rng};

const STATES: u64 = 1000;
const TOLERANCE: f64 = 1e-10;

fn check_agreement<const N: usize, R: RobotModel<N>>(model: R, file: &str) {
    let robot = load(file);
    let mut rng = Rng::new(0x5eed);
    for state in 0..STATES {
        let q: SVector<f64, N> = rng.joint_vector(&robot, 1.0);
        let qd: SVector<f64, N> = rng.joint_vector(&robot, 0.7);
        let qdd: SVector<f64, N> = rng.joint_vector(&robot, 1.5);
        let (dq, dqd, dqdd) = (dynamic(&q), dynamic(&qd), dynamic(&qdd));
        let name = model.name();
        let fk = reference::forward_kinematics(&robot, &dq);
        assert_close!(
            name,
            "forward_kinematics",
            state,
            model.forward_kinematics(&q).as_slice(),
            fk.as_slice(),
            TOLERANCE
        );
        let j = reference::jacobian(&robot, &dq);
        assert_close!(
            name,
            "jacobian",
            state,
            model.jacobian(&q).as_slice(),
            &entries(&j),
            TOLERANCE
        );
        let jdqd = reference::jacobian_dot_qd(&robot, &dq, &dqd);
        assert_close!(
            name,
            "jacobian_dot_qd",
            state,
            model.jacobian_dot_qd(&q, &qd).as_slice(),
            jdqd.as_slice(),
            TOLERANCE
        );
        let m = reference::mass_matrix(&robot, &dq);
        assert_close!(
            name,
            "mass_matrix",
            state,
            model.mass_matrix(&q).as_slice(),
            &entries(&m),
            TOLERANCE
        );
        let b = reference::coriolis(&robot, &dq, &dqd);
        assert_close!(
            name,
            "coriolis",
            state,
            model.coriolis(&q, &qd).as_slice(),
            b.as_slice(),
            TOLERANCE
        );
        let g = reference::gravity(&robot, &dq);
        assert_close!(
            name,
            "gravity",
            state,
            model.gravity(&q).as_slice(),
            g.as_slice(),
            TOLERANCE
        );
        let friction = reference::friction(&robot, &dqd);
        assert_close!(
            name,
            "friction",
            state,
            model.friction(&qd).as_slice(),
            friction.as_slice(),
            TOLERANCE
        );
        let tau = reference::inverse_dynamics(&robot, &dq, &dqd, &dqdd);
        assert_close!(
            name,
            "inverse_dynamics",
            state,
            model.inverse_dynamics(&q, &qd, &qdd).as_slice(),
            tau.as_slice(),
            TOLERANCE
        );
        assert_close!(
            name,
            "dynamics.friction",
            state,
            model.dynamics(&q, &qd).friction.as_slice(),
            friction.as_slice(),
            TOLERANCE
        );
    }
}

macro_rules! agreement_tests {
    ($robot:ident, $ty:ident, $file:literal) => {
        #[test]
        fn $robot() {
            use projdyn_robots::$robot as generated;
            check_agreement::<{ generated::DOF }, _>(generated::$ty, $file);
        }
    };
}

projdyn_robots::for_each_robot!(agreement_tests);
