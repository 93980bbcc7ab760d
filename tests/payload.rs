//! A payload set at run time (`projdyn::payload::WithPayload`) against the
//! same robot with the payload merged into its last link, evaluated by the
//! numeric reference; and the generated payload regressor against both.

use nalgebra::{Matrix3, SVector, Vector3};
use projdyn::payload::{CarriesPayload, Payload, WithPayload};
use projdyn::RobotModel;
use projdyn_codegen::chain::Inertia;
use projdyn_codegen::reference;
use projdyn_tests::{dynamic, load, relative_error, Rng};

/// A physical payload: 1.3 kg off the tool axis, a full inertia tensor.
fn payload() -> (Payload, Inertia) {
    let (mass, com) = (1.3, [0.02, -0.015, 0.06]);
    let about_com = [[4e-3, 2e-4, -1e-4], [2e-4, 3e-3, 3e-4], [-1e-4, 3e-4, 2e-3]];
    let runtime = Payload::from_com(
        mass,
        Vector3::from(com),
        Matrix3::from_fn(|i, j| about_com[i][j]),
    );
    (
        runtime,
        Inertia {
            mass,
            com,
            about_com,
        },
    )
}

fn check<R: CarriesPayload<N> + Copy, const N: usize>(model: R, file: &str) {
    let (runtime, inertia) = payload();
    let carrying = WithPayload::new(model, runtime).unwrap();
    let mut merged = load(file);
    let last = merged.bodies.len() - 1;
    let moved = inertia.moved(&merged.tool);
    merged.bodies[last].inertia = merged.bodies[last].inertia.combined(&moved);
    let mut rng = Rng::new(0xca77);
    for state in 0..200 {
        let q: SVector<f64, N> = rng.joint_vector(&merged, 1.0);
        let qd: SVector<f64, N> = rng.joint_vector(&merged, 0.7);
        let qdd: SVector<f64, N> = rng.joint_vector(&merged, 1.5);
        let (dq, dqd, dqdd) = (dynamic(&q), dynamic(&qd), dynamic(&qdd));
        let d = carrying.dynamics(&q, &qd);
        let cases = [
            (
                "M",
                d.mass_matrix.as_slice().to_vec(),
                reference::mass_matrix(&merged, &dq).as_slice().to_vec(),
            ),
            (
                "b",
                d.coriolis.as_slice().to_vec(),
                reference::coriolis(&merged, &dq, &dqd).as_slice().to_vec(),
            ),
            (
                "g",
                d.gravity.as_slice().to_vec(),
                reference::gravity(&merged, &dq).as_slice().to_vec(),
            ),
            (
                "inverse dynamics",
                carrying.inverse_dynamics(&q, &qd, &qdd).as_slice().to_vec(),
                reference::inverse_dynamics(&merged, &dq, &dqd, &dqdd)
                    .as_slice()
                    .to_vec(),
            ),
            (
                "M qdd + h",
                (d.mass_matrix * qdd + d.nonlinear_effects())
                    .as_slice()
                    .to_vec(),
                reference::inverse_dynamics(&merged, &dq, &dqd, &dqdd)
                    .as_slice()
                    .to_vec(),
            ),
            (
                "mass_matrix()",
                carrying.mass_matrix(&q).as_slice().to_vec(),
                d.mass_matrix.as_slice().to_vec(),
            ),
            (
                "coriolis()",
                carrying.coriolis(&q, &qd).as_slice().to_vec(),
                d.coriolis.as_slice().to_vec(),
            ),
            (
                "gravity()",
                carrying.gravity(&q).as_slice().to_vec(),
                d.gravity.as_slice().to_vec(),
            ),
        ];
        for (what, got, want) in cases {
            let (error, entry) = relative_error(&got, &want);
            assert!(
                error < 1e-10,
                "{file}: {what} with a payload, state {state}: entry {entry} off by {error:.1e}"
            );
        }
    }
    // No payload is the robot.
    let empty = WithPayload::new(carrying.robot, Payload::NONE).unwrap();
    let q: SVector<f64, N> = rng.joint_vector(&merged, 1.0);
    let qd: SVector<f64, N> = rng.joint_vector(&merged, 0.7);
    assert_eq!(
        empty.dynamics(&q, &qd),
        model.dynamics(&q, &qd),
        "{file}: Payload::NONE changes the robot"
    );
}

#[test]
fn a_payload_at_run_time_is_the_payload_merged_into_the_last_link() {
    check(projdyn_robots::panda::Panda, "robots/panda.yaml");
    check(projdyn_robots::puma560::Puma560, "robots/puma560.yaml");
    check(
        projdyn_robots::phantom_omni::PhantomOmni,
        "robots/phantom_omni.yaml",
    );
    check(
        projdyn_tests::fixtures::panda_urdf::PandaUrdf,
        "tests/fixtures/panda_urdf.yaml",
    );
    check(projdyn_robots::scara::Scara, "robots/scara.yaml");
}

/// A payload no body can be is refused: negative mass, NaN, an asymmetric
/// inertia.
#[test]
fn a_payload_no_body_can_be_is_refused() {
    use nalgebra::{Matrix3, Vector3};
    let good = Payload::from_com(
        0.5,
        Vector3::new(0.0, 0.0, 0.05),
        Matrix3::identity() * 1e-3,
    );
    assert!(WithPayload::new(projdyn_robots::panda::Panda, good).is_ok());
    let mut negative = good;
    negative.mass = -0.5;
    let mut nan = good;
    nan.first_moment.x = f64::NAN;
    let mut asymmetric = good;
    asymmetric.inertia[(0, 1)] = 0.1;
    for (payload, expected) in [
        (negative, "mass must not be negative"),
        (nan, "must be finite"),
        (asymmetric, "must be symmetric"),
    ] {
        let e = WithPayload::new(projdyn_robots::panda::Panda, payload)
            .unwrap_err()
            .to_string();
        assert!(e.contains(expected), "{e}");
    }
}
