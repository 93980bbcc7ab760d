//! The single-precision functions (`inverse_dynamics_f32`,
//! `forward_dynamics_f32`: the `f64` functions' body run on `f32`) against
//! the `f64` functions, on every bundled robot at 1,000 random states, the
//! reference taken at the `f32` inputs themselves:
//!
//! - inverse dynamics to `f32`'s precision: |tau32 - tau| within 2e-6 of
//!   the scale of the torques (1 + the largest |tau| of the robot's states;
//!   measured 1.2e-7 to 1.9e-7 of it, a bit over `f32::EPSILON`);
//! - forward dynamics by its backward error, which the conditioning of M
//!   does not scale: the `f64` inverse dynamics of the `f32` accelerations
//!   gives back tau within 2e-5 of the same scale (measured 2e-7 to 6e-6).

use projdyn::single::SinglePrecision;
use projdyn::RobotModel;
use projdyn_tests::{load, Rng};

/// `count` random states of `file`'s robot, rounded to `f32`: q in its
/// joint range, qd and qdd (or tau) of unit scale.
fn states<const N: usize>(file: &str, count: usize) -> [Vec<[f32; N]>; 3] {
    Rng::new(0x51f3)
        .states(&load(file), count, [1.0, 2.0, 5.0])
        .map(|states| states.iter().map(|s| s.map(|x| x as f32)).collect())
}

fn wide<const N: usize>(x: &[f32; N]) -> nalgebra::SVector<f64, N> {
    nalgebra::SVector::from(x.map(f64::from))
}

/// The largest |a - b| over the entries, and the largest |b|.
fn error_and_scale<const N: usize>(a: &[f32; N], b: &nalgebra::SVector<f64, N>) -> (f64, f64) {
    a.iter().zip(b.iter()).fold((0.0, 0.0), |(e, s), (a, b)| {
        (e.max((f64::from(*a) - b).abs()), s.max(b.abs()))
    })
}

macro_rules! single_tests {
    ($robot:ident, $ty:ident, $file:literal) => {
        #[test]
        fn $robot() {
            use projdyn_robots::$robot as generated;
            const N: usize = generated::DOF;
            let model = generated::$ty;
            let [q, qd, x] = states::<N>($file, 1000);
            let (mut id_error, mut fd_residual, mut scale) = (0.0f64, 0.0f64, 0.0f64);
            for i in 0..q.len() {
                let (q64, qd64, x64) = (wide(&q[i]), wide(&qd[i]), wide(&x[i]));
                let tau = generated::inverse_dynamics_f32(&q[i], &qd[i], &x[i]);
                let (e, s) = error_and_scale(&tau, &model.inverse_dynamics(&q64, &qd64, &x64));
                id_error = id_error.max(e);
                scale = scale.max(s);
                // x as a torque: the f32 accelerations must give it back.
                let qdd = SinglePrecision::forward_dynamics_f32(&model, &q[i], &qd[i], &x[i]);
                assert!(qdd.iter().all(|a| a.is_finite()), "{}: state {i}", $file);
                let back = model.inverse_dynamics(&q64, &qd64, &wide(&qdd));
                let (r, s) = error_and_scale(&x[i], &back);
                fd_residual = fd_residual.max(r);
                scale = scale.max(s);
            }
            let bound = 2e-5 * (1.0 + scale);
            let id_bound = 0.1 * bound;
            assert!(
                id_error <= id_bound,
                "{}: inverse dynamics off by {id_error:e} (bound {id_bound:e})",
                $file
            );
            assert!(
                fd_residual <= bound,
                "{}: forward dynamics' torques off by {fd_residual:e} (bound {bound:e})",
                $file
            );
        }
    };
}

projdyn_robots::for_each_robot!(single_tests);
