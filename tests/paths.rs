//! The two CPU paths of the generated code (`projdyn::fma`), on every robot:
//!
//! - on the plain path the combined `dynamics` and `kinematics` return
//!   exactly what the separate functions do (they render the same graph
//!   nodes);
//! - on the fused path they agree to rounding instead, since a product one
//!   function also uses elsewhere is not fused there;
//! - the fused path agrees with the plain one to rounding.
//!
//! - the plain path agrees with the numeric reference, so the scalar code is
//!   checked directly on every CPU (the agreement tests see the default
//!   path, which is the fused one where the CPU has AVX2 and FMA).
//!
//! On a CPU without AVX2 and FMA both paths are the plain one and the
//! comparisons between them are equalities; the test says so on stderr.
//!
//! Its own test binary, and one test: the path is process-wide.

// A failed set-up is a failed test.
#![allow(clippy::unwrap_used, clippy::panic)]

use nalgebra::{SMatrix, SVector};
use projdyn::fma;
use projdyn::RobotModel;
use projdyn_codegen::reference;
use projdyn_tests::{dynamic, load, Rng};

/// Every output of the seven separate functions and the two combined ones.
struct Outputs {
    separate: Vec<Vec<f64>>,
    combined: Vec<Vec<f64>>,
}

fn entries<const R: usize, const C: usize>(m: &SMatrix<f64, R, C>) -> Vec<f64> {
    m.iter().copied().collect()
}

fn outputs<R: RobotModel<N>, const N: usize>(
    model: &R,
    q: &SVector<f64, N>,
    qd: &SVector<f64, N>,
) -> Outputs {
    let d = model.dynamics(q, qd);
    let k = model.kinematics(q, qd);
    Outputs {
        separate: vec![
            entries(&model.mass_matrix(q)),
            entries(&model.coriolis(q, qd)),
            entries(&model.gravity(q)),
            entries(&model.forward_kinematics(q)),
            entries(&model.jacobian(q)),
            entries(&model.jacobian_dot_qd(q, qd)),
        ],
        combined: vec![
            entries(&d.mass_matrix),
            entries(&d.coriolis),
            entries(&d.gravity),
            entries(&k.pose),
            entries(&k.jacobian),
            entries(&k.jacobian_dot_qd),
        ],
    }
}

const NAMES: [&str; 6] = ["M", "b", "g", "pose", "J", "Jd qd"];

/// The largest difference relative to the larger entry (floor 1).
fn relative(a: &[f64], b: &[f64]) -> f64 {
    let scale = a.iter().chain(b).fold(1.0f64, |m, x| m.max(x.abs()));
    a.iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
        / scale
}

fn check<R: RobotModel<N>, const N: usize>(model: R, file: &str) {
    let robot = load(file);
    let mut rng = Rng::new(0xc0b1);
    for state in 0..200 {
        let q: SVector<f64, N> = rng.joint_vector(&robot, 1.0);
        let qd: SVector<f64, N> = rng.joint_vector(&robot, 0.7);
        let qdd: SVector<f64, N> = rng.joint_vector(&robot, 1.5);
        fma::force_plain(false);
        let on_default = outputs(&model, &q, &qd);
        let derivatives = model.inverse_dynamics_derivatives(&q, &qd, &qdd);
        let tau = model.inverse_dynamics(&q, &qd, &qdd);
        let forward = model.forward_dynamics_derivatives(&q, &qd, &tau);
        fma::force_plain(true);
        let plain = outputs(&model, &q, &qd);
        let plain_tau = model.inverse_dynamics(&q, &qd, &qdd);
        let reference_tau =
            reference::inverse_dynamics(&robot, &dynamic(&q), &dynamic(&qd), &dynamic(&qdd));
        assert!(
            relative(plain_tau.as_slice(), reference_tau.as_slice()) <= 1e-10,
            "{}: state {state}: the plain path's inverse dynamics disagrees with the reference",
            model.name()
        );
        let plain_derivatives = model.inverse_dynamics_derivatives(&q, &qd, &qdd);
        let plain_forward = model.forward_dynamics_derivatives(&q, &qd, &tau);
        // Through M^-1 the rounding differences grow with cond(M).
        for (default, plain) in [
            (forward.0, plain_forward.0),
            (forward.1, plain_forward.1),
            (forward.2, plain_forward.2),
        ] {
            assert!(
                relative(&entries(&default), &entries(&plain)) <= 1e-10,
                "{}: state {state}: forward dynamics' derivatives' paths differ beyond rounding",
                model.name()
            );
        }
        // The long body of the derivatives runs through `fma::run`: its
        // paths agree to rounding too.
        for (default, plain) in [
            (derivatives.0, plain_derivatives.0),
            (derivatives.1, plain_derivatives.1),
        ] {
            assert!(
                relative(&entries(&default), &entries(&plain)) <= 1e-12,
                "{}: state {state}: the derivatives' paths differ beyond rounding",
                model.name()
            );
        }
        for (i, name) in NAMES.iter().enumerate() {
            let at = || format!("{}: state {state}: {name}", model.name());
            // A build that targets FMA has only the fused path: `plain` is
            // `on_default` there, and the checks of `on_default` cover it.
            if !fma::FUSED {
                assert_eq!(plain.combined[i], plain.separate[i], "{}: plain path", at());
            }
            assert!(
                relative(&on_default.combined[i], &on_default.separate[i]) <= 1e-13,
                "{}: default path",
                at()
            );
            assert!(
                relative(&on_default.separate[i], &plain.separate[i]) <= 1e-12,
                "{}: the paths differ beyond rounding",
                at()
            );
        }
    }
    fma::force_plain(false);
}

#[test]
fn both_paths_on_every_robot() {
    if !fma::detected() {
        eprintln!("note: this CPU lacks AVX2 + FMA: both paths are the plain one; only the plain path against the reference is a check here");
    }
    macro_rules! check_each {
        ($module:ident, $type:ident, $file:literal) => {
            check(projdyn_robots::$module::$type, $file);
        };
    }
    projdyn_robots::for_each_robot!(check_each);
}
