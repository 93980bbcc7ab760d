//! What a generated body computes with: one state's `f64`, or four
//! states' [`Lanes`].
//!
//! Inverse and forward dynamics are generated once, as a body generic
//! over its value type (`inverse_dynamics_values::<F, V>`): the scalar
//! function runs it with `V = f64`, its `*_batch` chunk with `V = Lanes<F>`
//! (`dynamics_batch`'s chunk too; the scalar `dynamics` builds its result
//! in place, faster than from an array of entries). One text for both means one rounding for both: each
//! state of a batch has the bits of the scalar function by construction,
//! not by keeping two copies of the body alike. A body writes a literal
//! as `filled(0.5, path)` (its value in every lane) and calls every operation
//! through `V`, so it names no `f64` arithmetic the lanes would not
//! share, and another value type is another impl of [`Value`]: `f32`
//! ([`crate::single`]) is one.
//!
//! ```
//! use projdyn::fma::Path;
//! use projdyn::value::Value;
//! use projdyn::lanes::Lanes;
//!
//! fn body<const F: bool, V: Value<F>>(q: V, path: Path<F>) -> V {
//!     let filled = V::filled;
//!     let ([s], [c]) = V::sin_cos([q]);
//!     V::mul_add(filled(2.0, path), s, c)
//! }
//! let path = Path::plain();
//! let one = body(0.5, path);
//! let four = body(Lanes::filled(0.5, path), path);
//! assert_eq!(four.to_array(), [one; 4]);
//! ```

use crate::fma::Path;
use crate::lanes::{self, Lanes};
use core::ops::{Add, Div, Mul, Neg, Sub};

/// A value of a generated body on CPU path `F`: its arithmetic, a literal
/// as a value, the multiply-add, sgn and the sines of all angles at once,
/// each rounding as the `f64` functions of [`crate::fma`], [`crate::trig`]
/// and [`crate::friction`] do (on lanes, lane by lane).
pub trait Value<const F: bool>:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
{
    /// `value` as this type (in every lane), on the path `path` proves.
    fn filled(value: f64, path: Path<F>) -> Self;

    /// `x y + c`: one rounding on the fused path, `x * y + c` on the plain one.
    fn mul_add(x: Self, y: Self, c: Self) -> Self;

    /// `(sin x, cos x)` of every entry, as [`crate::trig::sin_cos`].
    fn sin_cos<const K: usize>(x: [Self; K]) -> ([Self; K], [Self; K]);

    /// sgn x, with sgn(0) = 0 and NaN kept ([`crate::friction::sign`]).
    fn sign(x: Self) -> Self;
}

impl<const F: bool> Value<F> for f64 {
    #[inline(always)]
    fn filled(value: f64, _: Path<F>) -> Self {
        value
    }

    #[inline(always)]
    fn mul_add(x: Self, y: Self, c: Self) -> Self {
        crate::fma::mul_add::<F>(x, y, c)
    }

    #[inline(always)]
    fn sin_cos<const K: usize>(x: [Self; K]) -> ([Self; K], [Self; K]) {
        crate::trig::sin_cos::<F, K>(x)
    }

    #[inline(always)]
    fn sign(x: Self) -> Self {
        crate::friction::sign(x)
    }
}

impl<const F: bool> Value<F> for Lanes<F> {
    #[inline(always)]
    fn filled(value: f64, path: Path<F>) -> Self {
        Lanes::filled(value, path)
    }

    #[inline(always)]
    fn mul_add(x: Self, y: Self, c: Self) -> Self {
        lanes::mul_add(x, y, c)
    }

    #[inline(always)]
    fn sin_cos<const K: usize>(x: [Self; K]) -> ([Self; K], [Self; K]) {
        lanes::sin_cos(x)
    }

    #[inline(always)]
    fn sign(x: Self) -> Self {
        lanes::sign(x)
    }
}

impl<const F: bool> Value<F> for f32 {
    /// `value` rounded to `f32` once.
    #[inline(always)]
    fn filled(value: f64, _: Path<F>) -> Self {
        value as f32
    }

    #[inline(always)]
    fn mul_add(x: Self, y: Self, c: Self) -> Self {
        crate::single::mul_add::<F>(x, y, c)
    }

    #[inline(always)]
    fn sin_cos<const K: usize>(x: [Self; K]) -> ([Self; K], [Self; K]) {
        crate::single::sin_cos::<F, K>(x)
    }

    #[inline(always)]
    fn sign(x: Self) -> Self {
        crate::single::sign(x)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A body run on four lanes gives each lane the bits it gives one
    /// `f64`, on both paths, for every operation of the trait.
    #[test]
    fn a_body_on_lanes_rounds_as_on_one_value() {
        fn body<const F: bool, V: Value<F>>(x: V, y: V, path: Path<F>) -> [V; 4] {
            let filled = V::filled;
            let ([s], [c]) = V::sin_cos([x]);
            [
                V::mul_add(x, y, filled(0.1, path)),
                (x - y) / (filled(3.0, path) * y) + -x,
                V::sign(y) * s,
                c,
            ]
        }
        fn check<const F: bool>(path: Path<F>) {
            let pairs = [
                ([1.5, -2.0, 0.25, 8.0], [3.0, 0.5, -4.0, 0.0]),
                ([3.0, 1e5 + 1.0, 0.1, -0.0], [-1.0, 0.7, 2.0, 5.0]),
            ];
            for (x, y) in pairs {
                check_lanes(x, y, path);
            }
        }
        fn check_lanes<const F: bool>(x: [f64; 4], y: [f64; 4], path: Path<F>) {
            let four = body(Lanes::from_array(x, path), Lanes::from_array(y, path), path);
            for lane in 0..4 {
                let one = body(x[lane], y[lane], path);
                for (k, (w, o)) in four.iter().zip(one).enumerate() {
                    let w = w.to_array()[lane];
                    assert_eq!(
                        w.to_bits(),
                        o.to_bits(),
                        "entry {k}, lane {lane}: {w:e} {o:e}"
                    );
                }
            }
        }
        check(Path::plain());
        if let Some(path) = Path::<true>::fused() {
            check(path);
        }
    }
}
