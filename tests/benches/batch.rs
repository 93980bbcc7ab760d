//! The `*_batch` functions against the scalar ones, as a batch user calls
//! them: 1,024 distinct random states; the scalar function called once per
//! state through a function pointer, the batch function once for all of
//! them through a function pointer; the two alternating, the fastest of 100
//! passes each, in one run. Prints the table of BENCHMARKS.md, then the
//! single-precision functions (`*_f32`) against the `f64` ones, one state
//! a call through a function pointer, alternating the same way:
//!
//! `cargo bench -p projdyn-tests --bench batch`

// A failed set-up is a failed benchmark.
#![allow(clippy::unwrap_used, missing_docs)]

use nalgebra::SVector;
use projdyn::batch::Batched;
use projdyn::model::Dynamics;
use projdyn::single::SinglePrecision;
use projdyn::RobotModel;
use projdyn_tests::{load, Rng};
use std::hint::black_box;
use std::time::Instant;

const STATES: usize = 1024;
const PASSES: usize = 100;

/// The table: q, qd and qdd (or tau) of each state.
type Table<const N: usize> = [Vec<[f64; N]>; 3];

/// The results of a batch call: one vector, or one `Dynamics`, per state.
struct Results<const N: usize> {
    vectors: Vec<[f64; N]>,
    dynamics: Vec<Dynamics<N>>,
}

/// A batch function of a model: the table's slices of states in, one of
/// the results out.
type Batch<M, const N: usize> = fn(&M, &Table<N>, &mut Results<N>) -> Result<(), projdyn::Error>;

/// A scalar function of one state, one entry of its result kept.
type Scalar<M, const N: usize> =
    fn(&M, &SVector<f64, N>, &SVector<f64, N>, &SVector<f64, N>) -> f64;

fn table<const N: usize>(file: &str, seed: u64) -> Table<N> {
    Rng::new(seed).states(&load(file), STATES, [1.0, 0.7, 1.5])
}

/// Nanoseconds per state of one pass of a function of one state `S` (an
/// `SVector`, or an array of `f64` or `f32`) over `states`.
fn scalar_pass<M, S>(model: &M, f: fn(&M, &S, &S, &S) -> f64, states: &[Vec<S>; 3]) -> f64 {
    let f = black_box(f);
    let start = Instant::now();
    let mut sum = 0.0;
    for ((q, qd), x) in states[0].iter().zip(&states[1]).zip(&states[2]) {
        sum += f(black_box(model), black_box(q), black_box(qd), black_box(x));
    }
    black_box(sum);
    start.elapsed().as_nanos() as f64 / STATES as f64
}

/// Nanoseconds per state of one call of the batch function on the table.
fn batch_pass<M, const N: usize>(
    model: &M,
    f: Batch<M, N>,
    table: &Table<N>,
    out: &mut Results<N>,
) -> f64 {
    let f = black_box(f);
    let start = Instant::now();
    f(black_box(model), black_box(table), out).unwrap();
    black_box(&out.vectors);
    black_box(&out.dynamics);
    start.elapsed().as_nanos() as f64 / STATES as f64
}

fn compare<M: RobotModel<N> + Batched<N>, const N: usize>(model: M, file: &str) {
    let functions: [(&str, Scalar<M, N>, Batch<M, N>); 3] = [
        (
            "inverse_dynamics",
            |m, q, qd, x| m.inverse_dynamics(q, qd, x)[0],
            |m, [q, qd, x], out| m.inverse_dynamics_batch(q, qd, x, &mut out.vectors),
        ),
        (
            "forward_dynamics",
            |m, q, qd, x| m.forward_dynamics(q, qd, x)[0],
            |m, [q, qd, x], out| m.forward_dynamics_batch(q, qd, x, &mut out.vectors),
        ),
        (
            "dynamics",
            |m, q, qd, _| m.dynamics(q, qd).mass_matrix[0],
            |m, [q, qd, _], out| m.dynamics_batch(q, qd, &mut out.dynamics),
        ),
    ];
    let table = table::<N>(file, 0xba7c);
    let vectors: [Vec<SVector<f64, N>>; 3] =
        core::array::from_fn(|a| table[a].iter().map(|s| SVector::from(*s)).collect());
    let mut out = Results {
        vectors: vec![[0.0; N]; STATES],
        dynamics: vec![Dynamics::zeros(); STATES],
    };
    for (name, scalar, batch) in functions {
        let (mut best_scalar, mut best_batch) = (f64::INFINITY, f64::INFINITY);
        for _ in 0..PASSES {
            best_scalar = best_scalar.min(scalar_pass(&model, scalar, &vectors));
            best_batch = best_batch.min(batch_pass(&model, batch, &table, &mut out));
        }
        println!(
            "| {} | {name} | {best_scalar:.1} ns | {best_batch:.1} ns | {:.2}x |",
            model.name(),
            best_scalar / best_batch
        );
    }
}

/// A function of one state in `f64` or `f32`, one entry of its result kept.
type OneState<M, T, const N: usize> = fn(&M, &[T; N], &[T; N], &[T; N]) -> f64;

/// A function's name, its `f64` form and its `f32` form.
type Forms<M, const N: usize> = (&'static str, OneState<M, f64, N>, OneState<M, f32, N>);

/// The `*_f32` functions against the `f64` ones on the same states.
fn single<M: RobotModel<N> + SinglePrecision<N>, const N: usize>(model: M, file: &str) {
    let wide = table::<N>(file, 0x51f3);
    let narrow: [Vec<[f32; N]>; 3] =
        core::array::from_fn(|a| wide[a].iter().map(|s| s.map(|x| x as f32)).collect());
    let functions: [Forms<M, N>; 2] = [
        (
            "inverse_dynamics",
            |m, q, qd, x| m.inverse_dynamics(&(*q).into(), &(*qd).into(), &(*x).into())[0],
            |m, q, qd, x| f64::from(m.inverse_dynamics_f32(q, qd, x)[0]),
        ),
        (
            "forward_dynamics",
            |m, q, qd, x| m.forward_dynamics(&(*q).into(), &(*qd).into(), &(*x).into())[0],
            |m, q, qd, x| f64::from(m.forward_dynamics_f32(q, qd, x)[0]),
        ),
    ];
    for (name, double, float) in functions {
        let (mut best_double, mut best_float) = (f64::INFINITY, f64::INFINITY);
        for _ in 0..PASSES {
            best_double = best_double.min(scalar_pass(&model, double, &wide));
            best_float = best_float.min(scalar_pass(&model, float, &narrow));
        }
        println!(
            "| {} | {name} | {best_double:.1} ns | {best_float:.1} ns | {:.2}x |",
            model.name(),
            best_double / best_float
        );
    }
}

fn main() {
    println!(
        "\n{STATES} states, fastest of {PASSES} passes, per state; CPU path fused: {}\n",
        projdyn::fma::fused()
    );
    println!("| robot | function | scalar, per call | batch, per state | scalar / batch |");
    println!("|---|---|---|---|---|");
    compare(projdyn_robots::panda::Panda, "robots/panda.yaml");
    compare(projdyn_robots::puma560::Puma560, "robots/puma560.yaml");
    println!("\n| robot | function | f64, per call | f32, per call | f64 / f32 |");
    println!("|---|---|---|---|---|");
    single(projdyn_robots::panda::Panda, "robots/panda.yaml");
    single(projdyn_robots::puma560::Puma560, "robots/puma560.yaml");
}
