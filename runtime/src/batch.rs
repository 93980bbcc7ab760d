//! Many states per call: a generated function's body run on four states at
//! once, one per SIMD lane (an AVX register of four, [`crate::lanes`]), for
//! sampling-based MPC, reinforcement learning, identification's observation
//! matrix and the Python batch API.
//!
//! ```text
//! layout     each argument a slice of states, [[f64; N]] (state i's q is q[i]);
//!            the result a slice of the same length, of the scalar
//!            function's result type ([f64; N], or Dynamics<N> for dynamics)
//! chunks     states 4i .. 4i + 3 are transposed into lanes: argument a's
//!            joint j becomes one Lanes<F> whose lane l is state 4i + l
//! body       the generated `Chunk` (the scalar function's graph with every
//!            input on lanes), inlined into the loop
//! last chunk short of four states repeats the last one; only the states
//!            given are written
//! path       chosen once per call (crate::fma::run): the whole loop is
//!            compiled for AVX2 and FMA where the CPU has them
//! ```
//!
//! Each state's result has the bits of the scalar function's on the same
//! path: the same operations in the same order, lane by lane.
//!
//! The derivatives' batches ([`inverse_dynamics_derivatives_batch`],
//! [`forward_dynamics_derivatives_batch`]) are loops over the scalar
//! function, for any [`RobotModel`]: a generated robot's derivatives
//! already run their tangents on the lanes.

use crate::error::Error;
use crate::fma::{Body, Path};
use crate::lanes::{Lanes, LANES};
use crate::model::{Dynamics, RobotModel};
use core::marker::PhantomData;
use nalgebra::SMatrix;

/// States per chunk: the lanes of one [`Lanes`].
///
/// Why one register and not two side by side (eight states, which the
/// batches took until contract 6): a body's values outnumber the 16 AVX
/// registers either way, and two registers a value doubled the spills and
/// the code without hiding latency. Measured on the Panda, one register
/// ran inverse dynamics 1.2-1.35x and `dynamics` 1.1x faster a state, and
/// forward dynamics 1-3 % slower (its divisions are the one chain two
/// registers overlapped); the PUMA 560 gained on all three.
pub const WIDTH: usize = LANES;

/// A generated function's body on lanes: `A` arguments of `N` entries in,
/// `K` entries out, each lane one state.
pub trait Chunk<const N: usize, const A: usize, const K: usize> {
    /// One state's result, as the scalar function returns it.
    type Output;

    /// One state's result from its `K` entries, in the order of
    /// [`Chunk::chunk`]'s.
    fn output(entries: &[f64; K]) -> Self::Output;

    /// The body on the CPU path `F` that `path` proves, on the [`WIDTH`]
    /// states of `rows` (each argument's states; the body makes lanes of
    /// each with [`Lanes::columns`]).
    fn chunk<const F: bool>(rows: [&[[f64; N]; WIDTH]; A], path: Path<F>) -> [Lanes<F>; K];
}

/// A robot's batch functions ([`batch`] over its generated bodies): what a
/// generated robot's unit struct implements beside `RobotModel`, for code
/// generic over robots (the Python package's batches).
pub trait Batched<const N: usize> {
    /// `tau[i]` = inverse dynamics at `q[i]`, `qd[i]`, `qdd[i]`.
    ///
    /// # Errors
    /// [`Error::BatchLength`] if a slice holds another count of states than `q`.
    fn inverse_dynamics_batch(
        &self,
        q: &[[f64; N]],
        qd: &[[f64; N]],
        qdd: &[[f64; N]],
        tau: &mut [[f64; N]],
    ) -> Result<(), Error>;

    /// `qdd[i]` = forward dynamics at `q[i]`, `qd[i]`, `tau[i]`.
    ///
    /// # Errors
    /// [`Error::BatchLength`] if a slice holds another count of states than `q`.
    fn forward_dynamics_batch(
        &self,
        q: &[[f64; N]],
        qd: &[[f64; N]],
        tau: &[[f64; N]],
        qdd: &mut [[f64; N]],
    ) -> Result<(), Error>;

    /// `dynamics[i]` = M, b, g and friction at `q[i]`, `qd[i]`.
    ///
    /// # Errors
    /// [`Error::BatchLength`] if a slice holds another count of states than `q`.
    fn dynamics_batch(
        &self,
        q: &[[f64; N]],
        qd: &[[f64; N]],
        dynamics: &mut [Dynamics<N>],
    ) -> Result<(), Error>;
}

/// Runs `C` on every state: `output[i]` is the function of
/// `arguments[0][i], arguments[1][i], ..`. `names` name the arguments and
/// the output, for the error.
///
/// # Errors
/// [`Error::BatchLength`] if an argument or the output holds another count
/// of states than the first argument; nothing is written then.
#[inline]
pub fn batch<C, const N: usize, const A: usize, const K: usize>(
    names: ([&'static str; A], &'static str),
    arguments: [&[[f64; N]]; A],
    output: &mut [C::Output],
) -> Result<(), Error>
where
    C: Chunk<N, A, K>,
{
    let lengths = arguments.iter().map(|a| a.len()).chain([output.len()]);
    let names_in_order = names.0.iter().copied().chain([names.1]);
    same_lengths(names_in_order.zip(lengths))?;
    crate::fma::run::<Batch<C, N, A, K>, _>((arguments, output));
    Ok(())
}

/// Checks that every slice of `named` (name, states) holds as many states
/// as the first.
///
/// # Errors
/// [`Error::BatchLength`] naming the first that does not.
fn same_lengths(named: impl IntoIterator<Item = (&'static str, usize)>) -> Result<(), Error> {
    let mut named = named.into_iter();
    let Some((first, states)) = named.next() else {
        return Ok(());
    };
    match named.find(|(_, length)| *length != states) {
        Some((argument, length)) => Err(Error::BatchLength {
            argument,
            length,
            expected: states,
            first,
        }),
        None => Ok(()),
    }
}

/// `(dq[i], dqd[i])` = `model`'s
/// [`RobotModel::inverse_dynamics_derivatives`] at `q[i]`, `qd[i]`,
/// `qdd[i]`: one state a call of the scalar function, whose tangents
/// already fill the SIMD lanes (four seeds at a time in a generated
/// robot). On lanes of states its body would be its columns four times
/// over; this loop adds only the length check and the results' copies.
///
/// # Errors
/// [`Error::BatchLength`] if a slice holds another count of states than
/// `q`; nothing is written then.
pub fn inverse_dynamics_derivatives_batch<M: RobotModel<N>, const N: usize>(
    model: &M,
    q: &[[f64; N]],
    qd: &[[f64; N]],
    qdd: &[[f64; N]],
    dq: &mut [SMatrix<f64, N, N>],
    dqd: &mut [SMatrix<f64, N, N>],
) -> Result<(), Error> {
    same_lengths([
        ("q", q.len()),
        ("qd", qd.len()),
        ("qdd", qdd.len()),
        ("dq", dq.len()),
        ("dqd", dqd.len()),
    ])?;
    let states = q.iter().zip(qd).zip(qdd);
    for (((q, qd), qdd), (dq, dqd)) in states.zip(dq.iter_mut().zip(dqd)) {
        (*dq, *dqd) =
            model.inverse_dynamics_derivatives(&(*q).into(), &(*qd).into(), &(*qdd).into());
    }
    Ok(())
}

/// `(dq[i], dqd[i], dtau[i])` = `model`'s
/// [`RobotModel::forward_dynamics_derivatives`] at `q[i]`, `qd[i]`,
/// `tau[i]`, one state a call as in [`inverse_dynamics_derivatives_batch`].
///
/// # Errors
/// [`Error::BatchLength`] if a slice holds another count of states than
/// `q`; nothing is written then.
#[allow(clippy::too_many_arguments)]
pub fn forward_dynamics_derivatives_batch<M: RobotModel<N>, const N: usize>(
    model: &M,
    q: &[[f64; N]],
    qd: &[[f64; N]],
    tau: &[[f64; N]],
    dq: &mut [SMatrix<f64, N, N>],
    dqd: &mut [SMatrix<f64, N, N>],
    dtau: &mut [SMatrix<f64, N, N>],
) -> Result<(), Error> {
    same_lengths([
        ("q", q.len()),
        ("qd", qd.len()),
        ("tau", tau.len()),
        ("dq", dq.len()),
        ("dqd", dqd.len()),
        ("dtau", dtau.len()),
    ])?;
    let states = q.iter().zip(qd).zip(tau);
    let results = dq.iter_mut().zip(dqd).zip(dtau);
    for (((q, qd), tau), ((dq, dqd), dtau)) in states.zip(results) {
        (*dq, *dqd, *dtau) =
            model.forward_dynamics_derivatives(&(*q).into(), &(*qd).into(), &(*tau).into());
    }
    Ok(())
}

/// The loop over chunks as a [`Body`], so that [`crate::fma::run`] compiles
/// it, and the chunk's body inlined into it, for the fused path.
struct Batch<C, const N: usize, const A: usize, const K: usize>(PhantomData<C>);

impl<'a, 'b, C, const N: usize, const A: usize, const K: usize>
    Body<([&'a [[f64; N]]; A], &'b mut [C::Output])> for Batch<C, N, A, K>
where
    C: Chunk<N, A, K>,
{
    type Output = ();

    #[inline(always)]
    fn run<const F: bool>(
        (arguments, output): ([&'a [[f64; N]]; A], &'b mut [C::Output]),
        path: Path<F>,
    ) {
        let states = output.len();
        let whole = states / WIDTH;
        // Whole chunks read in place and written in place: fixed-size
        // copies, no calls, no branch between them.
        for index in 0..whole {
            let range = index * WIDTH..(index + 1) * WIDTH;
            let mut rows = [&[[0.0; N]; WIDTH]; A];
            for (row, argument) in rows.iter_mut().zip(&arguments) {
                if let Ok(chunk) = <&[[f64; N]; WIDTH]>::try_from(&argument[range.clone()]) {
                    *row = chunk;
                }
            }
            let results = on_chunk::<C, F, N, A, K>(rows, path);
            for (out, entries) in output[range].iter_mut().zip(&results) {
                *out = C::output(entries);
            }
        }
        // The last, short chunk: the last state again past the end.
        let rest = states - whole * WIDTH;
        if rest > 0 {
            let start = whole * WIDTH;
            let mut padded = [[[0.0; N]; WIDTH]; A];
            for (copy, argument) in padded.iter_mut().zip(&arguments) {
                for (l, row) in copy.iter_mut().enumerate() {
                    *row = argument[start + l.min(rest - 1)];
                }
            }
            let rows: [&[[f64; N]; WIDTH]; A] = core::array::from_fn(|a| &padded[a]);
            let results = on_chunk::<C, F, N, A, K>(rows, path);
            for (out, entries) in output[start..].iter_mut().zip(&results) {
                *out = C::output(entries);
            }
        }
    }
}

/// One chunk of [`WIDTH`] states: transposed into lanes, run, transposed back.
#[inline(always)]
fn on_chunk<C, const F: bool, const N: usize, const A: usize, const K: usize>(
    rows: [&[[f64; N]; WIDTH]; A],
    path: Path<F>,
) -> [[f64; K]; WIDTH]
where
    C: Chunk<N, A, K>,
{
    let values = C::chunk::<F>(rows, path);
    let mut by_state = [[0.0; K]; WIDTH];
    for (k, value) in values.iter().enumerate() {
        let value = value.to_array();
        for l in 0..WIDTH {
            by_state[l][k] = value[l];
        }
    }
    by_state
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lanes::mul_add;

    /// x y + sin(x) of two arguments of two entries each: out = [q0 qd0 + sin q0, q1 qd1].
    struct Sample;

    impl Chunk<2, 2, 2> for Sample {
        type Output = [f64; 2];

        fn output(entries: &[f64; 2]) -> [f64; 2] {
            *entries
        }

        #[inline(always)]
        fn chunk<const F: bool>([q, qd]: [&[[f64; 2]; WIDTH]; 2], path: Path<F>) -> [Lanes<F>; 2] {
            let (q, qd) = (Lanes::columns(q, path), Lanes::columns(qd, path));
            let (s, _) = crate::lanes::sin_cos([q[0]]);
            [mul_add(q[0], qd[0], s[0]), q[1] * qd[1]]
        }
    }

    fn states(count: usize, scale: f64) -> std::vec::Vec<[f64; 2]> {
        (0..count)
            .map(|i| [scale * i as f64, 1.0 - 0.5 * i as f64])
            .collect()
    }

    extern crate std;

    #[test]
    fn every_state_of_a_batch_gets_its_own_result_whatever_the_count() {
        for count in [0, 1, 3, 8, 9, 17] {
            let (q, qd) = (states(count, 0.3), states(count, -1.1));
            let mut out = std::vec![[f64::NAN; 2]; count];
            batch::<Sample, 2, 2, 2>((["q", "qd"], "out"), [&q, &qd], &mut out).unwrap();
            for i in 0..count {
                let s = crate::trig::sin_cos::<false, 1>([q[i][0]]).0[0];
                let first = q[i][0] * qd[i][0] + s;
                assert!(
                    (out[i][0] - first).abs() <= 1e-15 * (1.0 + first.abs()),
                    "{count} {i}"
                );
                assert_eq!(out[i][1], q[i][1] * qd[i][1], "{count} {i}");
            }
        }
    }

    #[test]
    fn a_slice_of_another_length_is_named_and_nothing_is_written() {
        let (q, qd) = (states(5, 0.3), states(4, 0.2));
        let mut out = std::vec![[7.0; 2]; 5];
        let error = batch::<Sample, 2, 2, 2>((["q", "qd"], "out"), [&q, &qd], &mut out);
        assert_eq!(
            error,
            Err(Error::BatchLength {
                argument: "qd",
                length: 4,
                expected: 5,
                first: "q"
            })
        );
        assert!(out.iter().all(|o| *o == [7.0; 2]));
        let mut short = std::vec![[7.0; 2]; 6];
        let error = batch::<Sample, 2, 2, 2>((["q", "qd"], "out"), [&q, &q], &mut short);
        assert!(matches!(
            error,
            Err(Error::BatchLength {
                argument: "out",
                length: 6,
                ..
            })
        ));
    }
}
