//! The `*_batch` functions (eight states per pass, one per SIMD lane) against
//! the scalar functions they repeat, on every bundled robot: each state's
//! result bit for bit, whatever the count of states (the last chunk of a
//! count that is not a multiple of eight repeats its last state), and a
//! slice of the wrong length refused with nothing written.
//!
//! Bit for bit, not to a tolerance: the body on lanes is the scalar body's
//! graph with the same operations in the same order, each lane rounding as
//! the scalar path does (this binary never changes the CPU path).

use projdyn::RobotModel;
use projdyn_tests::{load, Rng};

/// `count` random states of `file`'s robot: q in its joint range, qd and
/// qdd (or tau) of unit scale.
fn states<const N: usize>(file: &str, count: usize, seed: u64) -> [Vec<[f64; N]>; 3] {
    Rng::new(seed).states(&load(file), count, [1.0, 2.0, 5.0])
}

fn same_bits<const N: usize>(robot: &str, function: &str, i: usize, got: &[f64; N], want: &[f64]) {
    for (k, (g, w)) in got.iter().zip(want).enumerate() {
        assert_eq!(
            g.to_bits(),
            w.to_bits(),
            "{robot} {function}: state {i}, entry {k}: batch {g:e}, scalar {w:e}"
        );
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
                for i in 0..count {
                    let (q, qd, x) = (q[i].into(), qd[i].into(), x[i].into());
                    let want = model.inverse_dynamics(&q, &qd, &x);
                    same_bits($file, "inverse_dynamics", i, &tau[i], want.as_slice());
                    let want = model.forward_dynamics(&q, &qd, &x);
                    same_bits($file, "forward_dynamics", i, &qdd[i], want.as_slice());
                }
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
        }
    };
}

projdyn_robots::for_each_robot!(batch_tests);
