//! The fastest of 300 batches of 200 calls of the generated dynamics and
//! their derivatives, per robot: a figure a noisy machine disturbs less
//! than criterion's median, for the long bodies whose times swing with a
//! neighbour's load (BENCHMARKS.md).
//!
//! ```sh
//! cargo run --release -p projdyn-tests --example fastest
//! ```
use projdyn::nalgebra::SVector;
use projdyn::parameters::LinearInParameters;
use projdyn_robots::{panda::Panda, puma560::Puma560};
use std::hint::black_box;
use std::time::Instant;

/// The fastest batch's time per call, ns.
fn min_ns<T>(mut f: impl FnMut() -> T) -> f64 {
    let mut best = f64::INFINITY;
    for _ in 0..300 {
        let start = Instant::now();
        for _ in 0..200 {
            black_box(f());
        }
        best = best.min(start.elapsed().as_nanos() as f64 / 200.0);
    }
    best
}

/// One line of figures for a robot, at a fixed state away from singularities.
fn run<R: LinearInParameters<N, P, B>, const N: usize, const P: usize, const B: usize>(m: R) {
    let q = SVector::from_fn(|i, _| 0.3 - 0.2 * i as f64);
    let qd = SVector::from_fn(|i, _| 0.5 - 0.15 * i as f64);
    let qdd = SVector::from_fn(|i, _| -0.4 + 0.1 * i as f64);
    let tau = m.inverse_dynamics(&q, &qd, &qdd);
    let idd =
        min_ns(|| m.inverse_dynamics_derivatives(black_box(&q), black_box(&qd), black_box(&qdd)));
    let fdd =
        min_ns(|| m.forward_dynamics_derivatives(black_box(&q), black_box(&qd), black_box(&tau)));
    let fd = min_ns(|| m.forward_dynamics(black_box(&q), black_box(&qd), black_box(&tau)));
    let mi = min_ns(|| m.mass_matrix_inverse(black_box(&q)));
    let id = min_ns(|| m.inverse_dynamics(black_box(&q), black_box(&qd), black_box(&qdd)));
    let dy = min_ns(|| m.dynamics(black_box(&q), black_box(&qd)));
    let jd = min_ns(|| m.jacobian_derivative(black_box(&q), black_box(&qd)));
    let y = min_ns(|| m.regressor(black_box(&q), black_box(&qd), black_box(&qdd)));
    let yb = min_ns(|| m.base_regressor(black_box(&q), black_box(&qd), black_box(&qdd)));
    println!(
        "{}: inverse_dynamics_derivatives {idd:.0} ns, forward_dynamics_derivatives {fdd:.0} ns, forward_dynamics {fd:.0} ns, mass_matrix_inverse {mi:.0} ns, inverse_dynamics {id:.0} ns, dynamics {dy:.0} ns, jacobian_derivative {jd:.0} ns, regressor {y:.0} ns, base_regressor {yb:.0} ns",
        m.name()
    );
}

fn main() {
    for _ in 0..2 {
        run(Panda);
        run(Puma560);
    }
}
