//! The `*_batch` functions (four states per pass, one per SIMD lane:
//! inverse and forward dynamics, and `dynamics`; the derivatives' loops of
//! `projdyn::batch`) against
//! the scalar functions they repeat, on every bundled robot: each state's
//! result bit for bit, whatever the count of states (the last chunk of a
//! count that is not a multiple of four repeats its last state), and a
//! slice of the wrong length refused with nothing written.
//!
//! Bit for bit, not to a tolerance: the body on lanes is the scalar body's
//! graph with the same operations in the same order, each lane rounding as
//! the scalar path does (this binary never changes the CPU path).

use nalgebra::SMatrix;
use projdyn::{batch, RobotModel};
use projdyn_tests::{load, Rng};

/// `count` random states of `file`'s robot: q in its joint range, qd and
/// qdd (or tau) of unit scale.
fn states<const N: usize>(file: &str, count: usize, seed: u64) -> [Vec<[f64; N]>; 3] {
    Rng::new(seed).states(&load(file), count, [1.0, 2.0, 5.0])
}

fn same_bits(robot: &str, function: &str, i: usize, got: &[f64], want: &[f64]) {
    assert_eq!(got.len(), want.len(), "{robot} {function}");
    for (k, (g, w)) in got.iter().zip(want).enumerate() {
        assert_eq!(
            g.to_bits(),
            w.to_bits(),
            "{robot} {function}: state {i}, entry {k}: batch {g:e}, scalar {w:e}"
        );
    }
}

/// The derivatives' batches against the scalar derivatives, state by
/// state, bit for bit.
fn derivative_batches<M: RobotModel<N>, const N: usize>(
    model: &M,
    file: &str,
    [q, qd, x]: [&[[f64; N]]; 3],
) {
    let zero = SMatrix::<f64, N, N>::zeros();
    let count = q.len();
    let [mut dq, mut dqd, mut dtau] = [0; 3].map(|_| vec![zero; count]);
    batch::inverse_dynamics_derivatives_batch(model, q, qd, x, &mut dq, &mut dqd).unwrap();
    for i in 0..count {
        let (a, b) = model.inverse_dynamics_derivatives(&q[i].into(), &qd[i].into(), &x[i].into());
        same_bits(
            file,
            "inverse_dynamics_derivatives dq",
            i,
            dq[i].as_slice(),
            a.as_slice(),
        );
        same_bits(
            file,
            "inverse_dynamics_derivatives dqd",
            i,
            dqd[i].as_slice(),
            b.as_slice(),
        );
    }
    batch::forward_dynamics_derivatives_batch(model, q, qd, x, &mut dq, &mut dqd, &mut dtau)
        .unwrap();
    for i in 0..count {
        let (a, b, c) =
            model.forward_dynamics_derivatives(&q[i].into(), &qd[i].into(), &x[i].into());
        for (part, got, want) in [
            ("dq", &dq[i], a),
            ("dqd", &dqd[i], b),
            ("dtau", &dtau[i], c),
        ] {
            let function = format!("forward_dynamics_derivatives {part}");
            same_bits(file, &function, i, got.as_slice(), want.as_slice());
        }
    }
    // A result slice one state short: named, and nothing written.
    if count > 0 {
        let mut short = vec![zero; count - 1];
        let mut full = vec![SMatrix::<f64, N, N>::repeat(2.5); count];
        let error =
            batch::inverse_dynamics_derivatives_batch(model, q, qd, x, &mut full, &mut short)
                .unwrap_err();
        assert!(
            matches!(error, projdyn::Error::BatchLength { argument: "dqd", expected, .. } if expected == count),
            "{file}: {error}"
        );
        assert!(full.iter().all(|m| m.iter().all(|v| *v == 2.5)), "{file}");
    }
}

macro_rules! batch_tests {
    ($robot:ident, $ty:ident, $file:literal) => {
        #[test]
        fn $robot() {
            use projdyn_robots::$robot as generated;
            const N: usize = generated::DOF;
            let model = generated::$ty;
            for count in [0, 1, 3, 4, 5, 1001] {
                let [q, qd, x] = states::<N>($file, count, 0xba7c + count as u64);
                let mut tau = vec![[f64::NAN; N]; count];
                generated::inverse_dynamics_batch(&q, &qd, &x, &mut tau).unwrap();
                let mut qdd = vec![[f64::NAN; N]; count];
                generated::forward_dynamics_batch(&q, &qd, &x, &mut qdd).unwrap();
                let mut dynamics = vec![projdyn::model::Dynamics::zeros(); count];
                generated::dynamics_batch(&q, &qd, &mut dynamics).unwrap();
                for i in 0..count {
                    let (q, qd, x) = (q[i].into(), qd[i].into(), x[i].into());
                    let want = model.inverse_dynamics(&q, &qd, &x);
                    same_bits($file, "inverse_dynamics", i, &tau[i], want.as_slice());
                    let want = model.forward_dynamics(&q, &qd, &x);
                    same_bits($file, "forward_dynamics", i, &qdd[i], want.as_slice());
                    let (got, want) = (&dynamics[i], model.dynamics(&q, &qd));
                    for (part, got, want) in [
                        ("M", got.mass_matrix.as_slice(), want.mass_matrix.as_slice()),
                        ("b", got.coriolis.as_slice(), want.coriolis.as_slice()),
                        ("g", got.gravity.as_slice(), want.gravity.as_slice()),
                        ("friction", got.friction.as_slice(), want.friction.as_slice()),
                    ] {
                        same_bits($file, &format!("dynamics {part}"), i, got, want);
                    }
                }
                derivative_batches(&model, $file, [&q, &qd, &x]);
            }
            // One state short in qd: named, and tau untouched.
            let [q, qd, x] = states::<N>($file, 6, 7);
            let mut tau = vec![[1.5; N]; 6];
            let error = generated::inverse_dynamics_batch(&q, &qd[..5], &x, &mut tau).unwrap_err();
            assert_eq!(
                error.to_string(),
                "qd holds 5 states where q holds 6: a batch's arguments and result hold one entry per state"
            );
            assert!(tau.iter().all(|t| *t == [1.5; N]));
            let error = generated::forward_dynamics_batch(&q, &qd, &x, &mut tau[..2]).unwrap_err();
            assert!(matches!(
                error,
                projdyn::Error::BatchLength { argument: "qdd", length: 2, expected: 6, .. }
            ));
            let mut dynamics = vec![projdyn::model::Dynamics::zeros(); 7];
            let error = generated::dynamics_batch(&q, &qd, &mut dynamics).unwrap_err();
            assert!(matches!(
                error,
                projdyn::Error::BatchLength { argument: "dynamics", length: 7, expected: 6, .. }
            ));
            assert!(dynamics.iter().all(|d| *d == projdyn::model::Dynamics::zeros()));
        }
    };
}

projdyn_robots::for_each_robot!(batch_tests);
