//! Four `f64` lanes: the tangents of the generated derivatives, four seeds
//! at a time, and the values of a batch body, four states at a time
//! ([`crate::batch`]).
//!
//! Forward-mode differentiation repeats one tangent program per seed (d / d
//! q_j, d / d qd_j). The generated derivatives run it once per group of four
//! seeds instead, each lane a seed: a tangent is a [`Lanes`], and a value
//! that no seed moves stays an `f64`, broadcast where it meets a tangent.
//!
//! `F` is the body's CPU path ([`crate::fma`]). On the fused path of an
//! x86-64 CPU each operation is one AVX instruction on a 256-bit register
//! (`vaddpd`, `vfmadd..pd`); elsewhere it is four scalar ones, which round
//! exactly alike. LLVM does not make vectors of four separate scalars that
//! live in registers, so the AVX path is written with the intrinsics. A
//! `Lanes<true>` is made only from a [`Path<true>`], the proof that the
//! fused path runs in this process (so AVX2 and FMA are there), and from
//! other `Lanes<true>`: this module's `unsafe` rests on that.
//!
//! ```
//! use projdyn::fma::Path;
//! use projdyn::lanes::{mul_add, Lanes};
//! let seed = Lanes::unit(2, Path::plain());
//! let tangent = 3.0 * seed + mul_add(2.0, seed, 1.0);
//! assert_eq!(tangent[2], 6.0);
//! assert_eq!(tangent[0], 1.0);
//! ```

use crate::broadcast::{self, Vector as _};
use crate::fma::Path;
use core::ops::{Add, Div, Index, Mul, Neg, Sub};

pub use crate::broadcast::Operands;

/// How many seeds one pass of a tangent program carries.
pub const LANES: usize = 4;

/// Four `f64` lanes on CPU path `F` (aligned as a 256-bit register).
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C, align(32))]
pub struct Lanes<const F: bool>([f64; LANES]);

impl<const F: bool> Lanes<F> {
    /// 1 in lane `lane` (modulo [`LANES`]), 0 in the others: the seed of
    /// that lane, on the path `path` proves.
    #[inline(always)]
    #[must_use]
    pub const fn unit(lane: usize, path: Path<F>) -> Self {
        let _ = path;
        let mut lanes = [0.0; LANES];
        lanes[lane % LANES] = 1.0;
        Lanes(lanes)
    }

    /// The lanes as an array.
    #[inline(always)]
    #[must_use]
    pub const fn to_array(self) -> [f64; LANES] {
        self.0
    }

    /// `lanes` as they are, on the path `path` proves.
    #[inline(always)]
    #[must_use]
    pub const fn from_array(lanes: [f64; LANES], path: Path<F>) -> Self {
        let _ = path;
        Lanes(lanes)
    }

    /// Lane l = `rows[l][j]`: one column of four rows, on the path `path`
    /// proves; on the AVX path assembled in a register.
    #[inline(always)]
    #[must_use]
    pub fn column<const N: usize>(rows: [&[f64; N]; LANES], j: usize, path: Path<F>) -> Self {
        let [a, b, c, d] = rows.map(|row| row.get(j).copied().unwrap_or(f64::NAN));
        #[cfg(target_arch = "x86_64")]
        if F {
            return avx::set(a, b, c, d);
        }
        Lanes::from_array([a, b, c, d], path)
    }

    /// Each column of four rows (a batch's states), lane l of column j
    /// being `rows[l][j]`, on the path `path` proves. Built in registers
    /// ([`Lanes::column`]): values stored entry by entry and loaded whole
    /// would stall the load on every column.
    #[inline(always)]
    #[must_use]
    pub fn columns<const N: usize>(rows: &[[f64; N]; LANES], path: Path<F>) -> [Self; N] {
        let mut out = [Lanes::filled(0.0, path); N];
        for (j, column) in out.iter_mut().enumerate() {
            *column = Lanes::column(rows.each_ref(), j, path);
        }
        out
    }

    /// `value` in every lane, on the path `path` proves: a constant entry
    /// of a result computed on lanes.
    #[inline(always)]
    #[must_use]
    pub const fn filled(value: f64, path: Path<F>) -> Self {
        let _ = path;
        Lanes([value; LANES])
    }
}

impl<const F: bool> broadcast::Vector for Lanes<F> {
    #[inline(always)]
    fn splat(self, value: f64) -> Self {
        Lanes([value; LANES])
    }
}

/// `(sin x, cos x)` of every lane of every value, each lane with the bits
/// [`crate::trig::sin_cos`] gives it: the same reduction and kernels, on
/// lanes; an angle past [`crate::trig::LIMIT`] or NaN is libm's.
#[inline(always)]
#[must_use]
pub fn sin_cos<const F: bool, const K: usize>(x: [Lanes<F>; K]) -> ([Lanes<F>; K], [Lanes<F>; K]) {
    let mut sin = x;
    let mut cos = x;
    for k in 0..K {
        let (s, c) = crate::trig::reduced::<F, Lanes<F>>(x[k]);
        (sin[k], cos[k]) = libm_past_limit(x[k], s, c);
    }
    (sin, cos)
}

/// `sin` and `cos` with libm's values in the lanes whose angle is past the
/// reduction's range ([`crate::trig::libm_past_limit`]); one test of the
/// four lanes when none is, the common case.
#[inline(always)]
pub(crate) fn libm_past_limit<const F: bool>(
    angles: Lanes<F>,
    sin: Lanes<F>,
    cos: Lanes<F>,
) -> (Lanes<F>, Lanes<F>) {
    if !any_past_limit(angles) {
        return (sin, cos);
    }
    let (mut s, mut c) = (sin.0, cos.0);
    crate::trig::libm_past_limit(&angles.0, &mut s, &mut c);
    (Lanes(s), Lanes(c))
}

/// Whether any lane is [`crate::trig::past_limit`]: on the AVX path one
/// compare of the four lanes and one move of its mask, not four lanes taken
/// out one by one (a third of the time of a batch's sines, measured).
#[inline(always)]
pub(crate) fn any_past_limit<const F: bool>(angles: Lanes<F>) -> bool {
    #[cfg(target_arch = "x86_64")]
    if F {
        return avx::any_past_limit(angles);
    }
    angles.0.iter().any(|&a| crate::trig::past_limit(a))
}

impl<const F: bool> crate::trig::Real<F> for Lanes<F> {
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
        #[cfg(target_arch = "x86_64")]
        if F {
            return avx::rotate(shifted, s, c);
        }
        let mut out = (s, c);
        for l in 0..LANES {
            let (sl, cl) = <f64 as crate::trig::Real<F>>::rotate(shifted.0[l], s.0[l], c.0[l]);
            (out.0 .0[l], out.1 .0[l]) = (sl, cl);
        }
        out
    }
}

/// sgn of each lane, sgn(0) = 0 and NaN kept ([`crate::friction::sign`]).
#[inline(always)]
#[must_use]
pub fn sign<const F: bool>(x: Lanes<F>) -> Lanes<F> {
    Lanes(x.0.map(crate::friction::sign))
}

impl Lanes<false> {
    /// Lanes of the plain path from an array.
    #[must_use]
    pub const fn new(lanes: [f64; LANES]) -> Self {
        Lanes(lanes)
    }
}

impl<const F: bool> Index<usize> for Lanes<F> {
    type Output = f64;

    #[inline(always)]
    fn index(&self, lane: usize) -> &f64 {
        &self.0[lane]
    }
}

/// `x y + c` lane by lane, one rounding each on the fused path `F`
/// ([`crate::fma::mul_add`]); at least one operand is [`Lanes`].
#[inline(always)]
#[must_use]
pub fn mul_add<const F: bool, X, Y, C>(x: X, y: Y, c: C) -> Lanes<F>
where
    (X, Y, C): Operands<Lanes<F>>,
{
    let [x, y, c] = broadcast::on_lanes(x, y, c);
    #[cfg(target_arch = "x86_64")]
    if F {
        return avx::mul_add(x, y, c);
    }
    let (x, y, c) = (x.0, y.0, c.0);
    Lanes(core::array::from_fn(|k| {
        crate::fma::mul_add::<F>(x[k], y[k], c[k])
    }))
}

/// `Lanes op Lanes`, lane by lane (`f64` operands: [`broadcast`]).
macro_rules! lane_operator {
    ($trait:ident, $method:ident, $op:tt, $avx:ident) => {
        impl<const F: bool> $trait for Lanes<F> {
            type Output = Self;

            #[inline(always)]
            fn $method(self, other: Self) -> Self {
                #[cfg(target_arch = "x86_64")]
                if F {
                    return avx::$avx(self, other);
                }
                let (a, b) = (self.0, other.0);
                Lanes([a[0] $op b[0], a[1] $op b[1], a[2] $op b[2], a[3] $op b[3]])
            }
        }
    };
}

lane_operator!(Add, add, +, add);
lane_operator!(Sub, sub, -, sub);
lane_operator!(Mul, mul, *, mul);
lane_operator!(Div, div, /, div);
broadcast::f64_operators!(Lanes);

impl<const F: bool> Neg for Lanes<F> {
    type Output = Self;

    #[inline(always)]
    fn neg(self) -> Self {
        // 0 - x would turn -0 into +0; flipping the sign is what -x does.
        let a = self.0;
        Lanes([-a[0], -a[1], -a[2], -a[3]])
    }
}

/// The fused path's operations on x86-64, one AVX instruction each. Each
/// takes `Lanes<true>` in fact (the callers branch on `F`); a `Lanes<true>`
/// exists only where AVX2 and FMA do (the module's doc).
#[cfg(target_arch = "x86_64")]
#[allow(unsafe_code)]
mod avx {
    use super::Lanes;
    use core::arch::x86_64::{
        __m256d, _mm256_add_epi64, _mm256_add_pd, _mm256_and_si256, _mm256_andnot_pd,
        _mm256_blendv_pd, _mm256_castpd_si256, _mm256_castsi256_pd, _mm256_cmp_pd,
        _mm256_cmpeq_epi64, _mm256_div_pd, _mm256_fmadd_pd, _mm256_movemask_pd, _mm256_mul_pd,
        _mm256_set1_epi64x, _mm256_set1_pd, _mm256_set_pd, _mm256_slli_epi64, _mm256_sub_pd,
        _mm256_xor_pd, _CMP_NLE_UQ,
    };

    #[inline(always)]
    fn vector<const F: bool>(lanes: Lanes<F>) -> __m256d {
        // SAFETY: [f64; 4] and __m256d are both 32 bytes of four f64s.
        unsafe { core::mem::transmute::<[f64; 4], __m256d>(lanes.0) }
    }

    #[inline(always)]
    fn lanes<const F: bool>(vector: __m256d) -> Lanes<F> {
        // SAFETY: as in `vector`.
        Lanes(unsafe { core::mem::transmute::<__m256d, [f64; 4]>(vector) })
    }

    macro_rules! binary {
        ($name:ident, $intrinsic:ident) => {
            #[inline(always)]
            pub fn $name<const F: bool>(a: Lanes<F>, b: Lanes<F>) -> Lanes<F> {
                // SAFETY: called with F = true only, whose lanes exist only
                // where the CPU has AVX2 and FMA (the module's doc).
                lanes(unsafe { $intrinsic(vector(a), vector(b)) })
            }
        };
    }

    /// Lanes (a, b, c, d), built in a register.
    #[inline(always)]
    pub fn set<const F: bool>(a: f64, b: f64, c: f64, d: f64) -> Lanes<F> {
        // SAFETY: as in `binary!`.
        lanes(unsafe { _mm256_set_pd(d, c, b, a) })
    }

    binary!(add, _mm256_add_pd);
    binary!(sub, _mm256_sub_pd);
    binary!(mul, _mm256_mul_pd);
    binary!(div, _mm256_div_pd);

    #[inline(always)]
    pub fn mul_add<const F: bool>(x: Lanes<F>, y: Lanes<F>, c: Lanes<F>) -> Lanes<F> {
        // SAFETY: as in `binary!`.
        lanes(unsafe { _mm256_fmadd_pd(vector(x), vector(y), vector(c)) })
    }

    /// Whether any lane's |x| is past `trig::LIMIT` or NaN: "not |x| <=
    /// LIMIT", unordered (NaN) compares true.
    #[inline(always)]
    pub fn any_past_limit<const F: bool>(x: Lanes<F>) -> bool {
        // SAFETY: as in `binary!`.
        unsafe {
            let magnitude = _mm256_andnot_pd(_mm256_set1_pd(-0.0), vector(x));
            let limit = _mm256_set1_pd(crate::trig::LIMIT);
            _mm256_movemask_pd(_mm256_cmp_pd::<_CMP_NLE_UQ>(magnitude, limit)) != 0
        }
    }

    /// `f64`'s `trig::Real::rotate` on each lane, on the bits in AVX2
    /// registers: the quadrant k is in the low bits of `shifted`.
    #[inline(always)]
    pub fn rotate<const F: bool>(
        shifted: Lanes<F>,
        s: Lanes<F>,
        c: Lanes<F>,
    ) -> (Lanes<F>, Lanes<F>) {
        // SAFETY: as in `binary!` (AVX2 for the 256-bit integer operations).
        unsafe {
            let quadrant = _mm256_castpd_si256(vector(shifted));
            let one = _mm256_set1_epi64x(1);
            let two = _mm256_set1_epi64x(2);
            // All ones in the lanes of an odd quadrant.
            let swap =
                _mm256_castsi256_pd(_mm256_cmpeq_epi64(_mm256_and_si256(quadrant, one), one));
            let (s, c) = (vector(s), vector(c));
            let (s, c) = (_mm256_blendv_pd(s, c, swap), _mm256_blendv_pd(c, s, swap));
            let sin_sign = _mm256_slli_epi64::<62>(_mm256_and_si256(quadrant, two));
            let cos_sign =
                _mm256_slli_epi64::<62>(_mm256_and_si256(_mm256_add_epi64(quadrant, one), two));
            (
                lanes(_mm256_xor_pd(s, _mm256_castsi256_pd(sin_sign))),
                lanes(_mm256_xor_pd(c, _mm256_castsi256_pd(cos_sign))),
            )
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn plain(lanes: [f64; 4]) -> Lanes<false> {
        Lanes::new(lanes)
    }

    #[test]
    fn each_operation_is_the_scalar_one_lane_by_lane() {
        let a = plain([1.5, -2.0, 0.25, 8.0]);
        let b = plain([3.0, 0.5, -4.0, 2.0]);
        for k in 0..LANES {
            assert_eq!((a + b)[k], a[k] + b[k]);
            assert_eq!((a - b)[k], a[k] - b[k]);
            assert_eq!((a * b)[k], a[k] * b[k]);
            assert_eq!((a / b)[k], a[k] / b[k]);
            assert_eq!((-a)[k], -a[k]);
            assert_eq!((2.0 - a)[k], 2.0 - a[k]);
            assert_eq!((a / 4.0)[k], a[k] / 4.0);
            assert_eq!(mul_add(a, 3.0, b)[k], a[k] * 3.0 + b[k]);
        }
    }

    #[test]
    fn the_fused_path_rounds_once_and_agrees_with_the_scalar_one() {
        let Some(path) = Path::<true>::fused() else {
            return;
        };
        // (1 + e)(1 - e) - 1 = -e^2 exactly, which the unfused product loses.
        let e = f64::EPSILON;
        let one = Lanes::unit(3, path);
        let fused = mul_add(one * (1.0 + e), 1.0 - e, -1.0);
        assert_eq!(fused[3], -e * e);
        let a = one * 1.5 + Lanes::unit(0, path) * -2.0;
        let b = a * a - 0.5;
        for k in 0..LANES {
            assert_eq!((a / b)[k], a[k] / b[k]);
            assert_eq!((a - b)[k], a[k] - b[k]);
            assert_eq!(mul_add(a, b, 0.25)[k], a[k].mul_add(b[k], 0.25));
        }
    }

    /// Each lane's sine and cosine has the bits of the scalar one, over
    /// joint ranges, quadrant boundaries, huge angles and NaN, on both paths.
    #[test]
    fn the_sines_of_lanes_are_the_scalar_sines_bit_for_bit() {
        fn check<const F: bool>(path: Path<F>) {
            let mut rng = crate::sim::SplitMix64(0x51c0);
            let special = [
                0.0,
                -0.0,
                core::f64::consts::FRAC_PI_4,
                1e5,
                -1e5 - 1.0,
                3e9,
                f64::NAN,
                f64::INFINITY,
            ];
            for round in 0..2000 {
                let angles: [f64; LANES] = core::array::from_fn(|l| match round {
                    0..=1 => special[4 * round + l],
                    _ => {
                        rng.uniform(-7.0, 7.0)
                            * if l == 3 {
                                0.5f64.powi((round % 40) as i32)
                            } else {
                                1.0
                            }
                    }
                });
                let (s, c) = sin_cos([Lanes::from_array(angles, path)]);
                let (s0, c0) = crate::trig::sin_cos::<F, LANES>(angles);
                for l in 0..LANES {
                    assert_eq!(s[0][l].to_bits(), s0[l].to_bits(), "sin {}", angles[l]);
                    assert_eq!(c[0][l].to_bits(), c0[l].to_bits(), "cos {}", angles[l]);
                }
            }
        }
        check(Path::plain());
        if let Some(path) = Path::<true>::fused() {
            check(path);
        }
    }

    /// The one test of four lanes says what the scalar test of each does,
    /// at the limit's edges and on every non-finite value, on both paths.
    #[test]
    fn any_lane_past_the_limit_is_the_scalar_test_of_each() {
        fn check<const F: bool>(path: Path<F>) {
            let limit = crate::trig::LIMIT;
            let edges = [
                limit,
                -limit,
                f64::from_bits(limit.to_bits() + 1),
                -f64::from_bits(limit.to_bits() + 1),
                f64::NAN,
                -f64::NAN,
                f64::INFINITY,
                f64::NEG_INFINITY,
                -0.0,
                1.0,
            ];
            for &edge in &edges {
                for lane in 0..LANES {
                    let mut angles = [0.5, -2.0, 3.0, 1e4];
                    angles[lane] = edge;
                    let expected = angles.iter().any(|&a| crate::trig::past_limit(a));
                    let got = any_past_limit(Lanes::from_array(angles, path));
                    assert_eq!(got, expected, "{edge:e} in lane {lane}");
                }
            }
        }
        check(Path::plain());
        if let Some(path) = Path::<true>::fused() {
            check(path);
        }
    }

    #[test]
    fn a_unit_seed_is_one_in_its_lane_only() {
        assert_eq!(
            Lanes::unit(1, Path::plain()).to_array(),
            [0.0, 1.0, 0.0, 0.0]
        );
    }
}
