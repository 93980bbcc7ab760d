//! Eight `f64` lanes as two [`Lanes`] side by side: the values of a batch
//! body, eight states at a time ([`crate::batch`]).
//!
//! Why two and not one: a body of inverse or forward dynamics is a long
//! chain of dependent steps (the recursions out along the arm and back).
//! On one [`Lanes`] the CPU waits on that chain; with two halves each
//! operation is two independent instructions, and the chain of one half
//! runs while the other's waits. Each lane rounds exactly as
//! [`Lanes`] (and so the scalar code) does.

use crate::broadcast::{self, Vector as _};
use crate::fma::Path;
use crate::lanes::{self, Lanes, LANES};

pub use crate::broadcast::Operands;
use core::ops::{Add, Div, Mul, Neg, Sub};

/// States per chunk of a batch: the lanes of one [`Wide`].
pub const WIDTH: usize = 2 * LANES;

/// Eight `f64` lanes on CPU path `F`: lanes 0-3 the first half, 4-7 the second.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Wide<const F: bool>([Lanes<F>; 2]);

impl<const F: bool> Wide<F> {
    /// `lanes` as they are, on the path `path` proves.
    #[inline(always)]
    #[must_use]
    pub fn from_array(lanes: [f64; WIDTH], path: Path<F>) -> Self {
        let [a, b, c, d, e, f, g, h] = lanes;
        Wide([
            Lanes::from_array([a, b, c, d], path),
            Lanes::from_array([e, f, g, h], path),
        ])
    }

    /// Each column of eight rows (a batch's states), lane l of column j
    /// being `rows[l][j]`, on the path `path` proves. Built in registers
    /// ([`Lanes::column`]): values stored entry by entry and loaded whole
    /// would stall the load on every column.
    #[inline(always)]
    #[must_use]
    pub fn columns<const N: usize>(rows: &[[f64; N]; WIDTH], path: Path<F>) -> [Self; N] {
        let [a, b, c, d, e, f, g, h] = rows;
        let (low, high) = ([a, b, c, d], [e, f, g, h]);
        let mut out = [Wide::filled(0.0, path); N];
        for (j, column) in out.iter_mut().enumerate() {
            *column = Wide([Lanes::column(low, j, path), Lanes::column(high, j, path)]);
        }
        out
    }

    /// `value` in every lane, on the path `path` proves: a constant entry
    /// of a result computed on lanes.
    #[inline(always)]
    #[must_use]
    pub fn filled(value: f64, path: Path<F>) -> Self {
        Wide([Lanes::filled(value, path); 2])
    }

    /// The lanes as an array.
    #[inline(always)]
    #[must_use]
    pub fn to_array(self) -> [f64; WIDTH] {
        let ([a, b, c, d], [e, f, g, h]) = (self.0[0].to_array(), self.0[1].to_array());
        [a, b, c, d, e, f, g, h]
    }

    /// `f` on each half.
    #[inline(always)]
    fn halves(self, f: impl Fn(Lanes<F>) -> Lanes<F>) -> Self {
        Wide([f(self.0[0]), f(self.0[1])])
    }
}

impl<const F: bool> broadcast::Vector for Wide<F> {
    #[inline(always)]
    fn splat(self, value: f64) -> Self {
        Wide([self.0[0].splat(value); 2])
    }
}

/// `x y + c` lane by lane, one rounding each on the fused path `F`
/// ([`lanes::mul_add`] on each half).
#[inline(always)]
#[must_use]
pub fn mul_add<const F: bool, X, Y, C>(x: X, y: Y, c: C) -> Wide<F>
where
    (X, Y, C): Operands<Wide<F>>,
{
    let [x, y, c] = broadcast::on_lanes(x, y, c);
    Wide([
        lanes::mul_add(x.0[0], y.0[0], c.0[0]),
        lanes::mul_add(x.0[1], y.0[1], c.0[1]),
    ])
}

/// `Wide op Wide`, half by half (`f64` operands: [`broadcast`]).
macro_rules! wide_operator {
    ($trait:ident, $method:ident) => {
        impl<const F: bool> $trait for Wide<F> {
            type Output = Self;

            #[inline(always)]
            fn $method(self, other: Self) -> Self {
                Wide([self.0[0].$method(other.0[0]), self.0[1].$method(other.0[1])])
            }
        }
    };
}

wide_operator!(Add, add);
wide_operator!(Sub, sub);
wide_operator!(Mul, mul);
wide_operator!(Div, div);
broadcast::f64_operators!(Wide);

impl<const F: bool> Neg for Wide<F> {
    type Output = Self;

    #[inline(always)]
    fn neg(self) -> Self {
        self.halves(|h| -h)
    }
}

impl<const F: bool> crate::trig::Real<F> for Wide<F> {
    #[inline(always)]
    fn constant(self, c: f64) -> Self {
        self.splat(c)
    }

    #[inline(always)]
    fn fma(x: Self, y: Self, c: Self) -> Self {
        mul_add(x, y, c)
    }

    #[inline(always)]
    fn rotate(shifted: Self, s: Self, c: Self) -> (Self, Self) {
        let rotate = <Lanes<F> as crate::trig::Real<F>>::rotate;
        let (s0, c0) = rotate(shifted.0[0], s.0[0], c.0[0]);
        let (s1, c1) = rotate(shifted.0[1], s.0[1], c.0[1]);
        (Wide([s0, s1]), Wide([c0, c1]))
    }
}

/// `(sin x, cos x)` of every lane of every value, each lane with the bits
/// [`crate::trig::sin_cos`] gives it (as [`lanes::sin_cos`]).
#[inline(always)]
#[must_use]
pub fn sin_cos<const F: bool, const K: usize>(x: [Wide<F>; K]) -> ([Wide<F>; K], [Wide<F>; K]) {
    let mut sin = x;
    let mut cos = x;
    for k in 0..K {
        let (s, c) = crate::trig::reduced::<F, Wide<F>>(x[k]);
        for h in 0..2 {
            (sin[k].0[h], cos[k].0[h]) = lanes::libm_past_limit(x[k].0[h], s.0[h], c.0[h]);
        }
    }
    (sin, cos)
}

/// sgn of each lane, sgn(0) = 0 and NaN kept ([`crate::friction::sign`]).
#[inline(always)]
#[must_use]
pub fn sign<const F: bool>(x: Wide<F>) -> Wide<F> {
    x.halves(lanes::sign)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every operation and the sines on eight lanes are those of the two
    /// halves' [`Lanes`], bit for bit, on both paths.
    #[test]
    fn each_half_is_its_lanes() {
        fn check<const F: bool>(path: Path<F>) {
            let a = [1.5, -2.0, 0.25, 8.0, 3.0, 1e5 + 1.0, f64::NAN, -0.0];
            let b = [3.0, 0.5, -4.0, 2.0, -1.0, 0.7, 2.0, 5.0];
            let (wa, wb) = (Wide::from_array(a, path), Wide::from_array(b, path));
            let half = |x: [f64; WIDTH], h: usize| {
                Lanes::from_array(core::array::from_fn(|l| x[4 * h + l]), path)
            };
            let (s, c) = sin_cos([wa]);
            for h in 0..2 {
                let (la, lb) = (half(a, h), half(b, h));
                let (ls, lc) = lanes::sin_cos([la]);
                let pairs = [
                    (mul_add(wa, wb, 0.25), lanes::mul_add(la, lb, 0.25)),
                    (wa / wb - 2.0 * wa, la / lb - 2.0 * la),
                    (-wa * wb + 1.0, -la * lb + 1.0),
                    (sign(wa), lanes::sign(la)),
                    (s[0], ls[0]),
                    (c[0], lc[0]),
                ];
                for (k, (wide, four)) in pairs.iter().enumerate() {
                    for l in 0..LANES {
                        let (w, f) = (wide.to_array()[4 * h + l], four.to_array()[l]);
                        // A NaN's sign is not kept by the compiler's folds.
                        let same = w.to_bits() == f.to_bits() || (w.is_nan() && f.is_nan());
                        assert!(same, "operation {k}, lane {l} of half {h}: {w:e} {f:e}");
                    }
                }
            }
        }
        check(Path::plain());
        if let Some(path) = Path::<true>::fused() {
            check(path);
        }
    }
}
