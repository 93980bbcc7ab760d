//! No panic on the control path for any finite input (README, "What is checked"):
//! random states from everyday to 1e308, singular configurations included,
//! through the dynamics, every law, the estimator and a simulator step.
//! Results may be errors; they may not be panics or non-finite torques.

use nalgebra::Const;
use nalgebra::{SVector, Vector2, Vector3};
use projdyn::constraint::{Constraint, ToolPlane, ToolPoint};
use projdyn::control::Actuation;
use projdyn::estimation::ForceEstimate;
use projdyn::friction::JointFriction;
use projdyn::sim::{SimConfig, Simulator};
use projdyn::{ConstrainedDynamics, Error, Options, RobotModel};
use projdyn_robots::panda::Panda;
use projdyn_robots::phantom_omni::PhantomOmni;
use projdyn_tests::laws::{Laws, NAMES};
use proptest::prelude::*;
use std::f64::consts::FRAC_PI_2;

/// Finite values: ordinary, exact singular angles, zero and any normal float.
fn finite() -> impl Strategy<Value = f64> {
    prop_oneof![
        4 => -4.0..4.0,
        1 => Just(0.0),
        1 => Just(FRAC_PI_2),
        1 => Just(-FRAC_PI_2),
        1 => prop::num::f64::NORMAL,
    ]
}

fn vector<const N: usize>() -> impl Strategy<Value = SVector<f64, N>> {
    prop::collection::vec(finite(), N).prop_map(|v| SVector::from_column_slice(&v))
}

fn torque_ok<const N: usize>(result: Result<SVector<f64, N>, Error>) {
    if let Ok(tau) = result {
        assert!(tau.iter().all(|x| x.is_finite()), "non-finite torque {tau}");
    }
}

fn exercise<
    R: RobotModel<N> + Copy,
    C: Constraint<N, Rows = Const<K>> + Copy,
    const N: usize,
    const K: usize,
>(
    model: R,
    constraint: C,
    q: SVector<f64, N>,
    qd: SVector<f64, N>,
    target: SVector<f64, N>,
) {
    let Ok(d) =
        ConstrainedDynamics::<N, K>::evaluate(&model, &constraint, &q, &qd, &Options::default())
    else {
        return;
    };
    let laws = Laws::new(&d, N - 1, target, Vector2::new(target[0], target[1])).unwrap();
    for which in 0..NAMES.len() {
        torque_ok(laws.compute(which, &d));
    }
    let _ = ForceEstimate::from_torque(&d, &target);
    let _ = ForceEstimate::from_acceleration(&d, &target, &qd);

    let config = SimConfig {
        actuation: Actuation::with_passive(&[N - 1]).unwrap(),
        friction: Some([JointFriction::new(0.1, 0.5, 0.01); N]),
        ..SimConfig::default()
    };
    if let Ok(mut sim) = Simulator::<R, C, N, K>::with_velocity(model, constraint, q, qd, config) {
        if let Ok(report) = sim.step(&target) {
            assert!(report.plant.qdd.iter().all(|x| x.is_finite()));
            assert_eq!(report.applied[N - 1], 0.0);
        }
        assert!(
            sim.q().iter().all(|x| x.is_finite()),
            "a failed step must leave a finite state"
        );
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn phantom_on_a_plane_never_panics(q in vector::<3>(), qd in vector::<3>(), target in vector::<3>(), z in finite()) {
        exercise::<_, _, 3, 1>(PhantomOmni, ToolPlane::z(z), q, qd, target);
    }

    #[test]
    fn phantom_pinned_at_a_point_never_panics(q in vector::<3>(), qd in vector::<3>(), target in vector::<3>()) {
        exercise::<_, _, 3, 3>(PhantomOmni, ToolPoint::new(Vector3::new(0.132, 0.0, 0.0)), q, qd, target);
    }

    #[test]
    fn panda_on_a_plane_never_panics(q in vector::<7>(), qd in vector::<7>(), target in vector::<7>()) {
        exercise::<_, _, 7, 1>(Panda, ToolPlane::z(0.3), q, qd, target);
    }
}
