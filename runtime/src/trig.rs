//! Sines and cosines of all joint angles at once, for generated code.
//!
//! Every generated function starts by taking sin and cos of its joint angles
//! (six to fourteen libm calls for a 7-joint arm, a third of the Panda's
//! inverse dynamics). Taking them together in one branch-free loop lets the
//! compiler run the angles side by side in SIMD lanes.
//!
//! ```text
//! k = round(x 2/pi)                      (the 1.5 2^52 shift; k mod 4 in the low bits)
//! r = x - k pi/2                         (pi/2 in two parts, Cody and Waite)
//! sin r, cos r on |r| <= pi/4            (fdlibm's kernels __kernel_sin, __kernel_cos)
//! (sin x, cos x) = (sin r, cos r) rotated by k quarter turns
//! ```
//!
//! Within 1 ulp of 1 of libm for |x| <= [`LIMIT`] (within 1.2e-16 absolutely,
//! and exact in relative terms near zero); larger or non-finite angles go
//! to libm, so the result is libm's there. An angle gets the same bits
//! whichever call and batch it is in, so functions sharing a graph node agree
//! exactly.

// The constants keep fdlibm's published decimal forms digit for digit.
#![allow(clippy::excessive_precision)]

use crate::fma::mul_add;
use core::ops::{Add, Mul, Neg, Sub};
use nalgebra::ComplexField;

/// Largest |x| reduced here; beyond it k (pi/2) would lose bits, and libm's
/// full reduction takes over. Joint angles in radians never come close.
pub const LIMIT: f64 = 1.0e5;

/// 1.5 2^52: adding it rounds to an integer and leaves that integer in the low bits.
pub const SHIFTER: f64 = 6_755_399_441_055_744.0;

// pi/2 = PIO2_1 + PIO2_1T to about 2^-86 (fdlibm's pio2_1, pio2_1t): PIO2_1
// has 33 significant bits, so k * PIO2_1 and x - k * PIO2_1 are exact for
// |k| < 2^20, and k * PIO2_1T errs by 1e-26 k: absolute errors stay below
// 1e-20 at LIMIT. (fdlibm adds a third part only where the cancellation
// leaves r tiny, to keep its relative accuracy; here absolute is what counts.)
/// pi/2's leading 33 bits.
pub const PIO2_1: f64 = 1.570_796_326_734_125_614_17;
/// pi/2 - PIO2_1.
pub const PIO2_1T: f64 = 6.077_100_506_506_192_249_32e-11;

/// fdlibm's minimax coefficients for sin on [-pi/4, pi/4]: sin r = r + r z (S1 + z S2 + ... + z^5 S6), z = r^2
/// (public so that the run-time compiler emits the same kernel, `projdyn-jit`'s `trig`).
pub const SIN: [f64; 6] = [S1, S2, S3, S4, S5, S6];
/// fdlibm's minimax coefficients for cos on [-pi/4, pi/4]: cos r = 1 - z/2 + z^2 (C1 + z C2 + ... + z^5 C6).
pub const COS: [f64; 6] = [C1, C2, C3, C4, C5, C6];

const S1: f64 = -1.666_666_666_666_663_243_48e-1;
const S2: f64 = 8.333_333_333_322_489_461_24e-3;
const S3: f64 = -1.984_126_982_985_794_931_34e-4;
const S4: f64 = 2.755_731_370_707_006_767_89e-6;
const S5: f64 = -2.505_076_025_340_686_341_95e-8;
const S6: f64 = 1.589_690_995_211_550_102_21e-10;
const C1: f64 = 4.166_666_666_666_660_190_37e-2;
const C2: f64 = -1.388_888_888_887_410_957_49e-3;
const C3: f64 = 2.480_158_728_947_672_941_78e-5;
const C4: f64 = -2.755_731_435_139_066_330_35e-7;
const C5: f64 = 2.087_572_321_298_174_827_90e-9;
const C6: f64 = -1.135_964_755_778_819_482_65e-11;

/// `(sin x, cos x)` of every entry, entry by entry; `F` picks the fused or
/// plain multiply-adds ([`crate::fma`]), and generated code passes its own.
/// Always inlined, so that it compiles with the features of its caller.
///
/// ```
/// let (sin, cos) = projdyn::trig::sin_cos::<false, _>([0.0, 0.5, -2.0]);
/// assert_eq!((sin[0], cos[0]), (0.0, 1.0));
/// assert!((sin[1] - 0.5_f64.sin()).abs() <= f64::EPSILON);
/// assert!((cos[2] - (-2.0_f64).cos()).abs() <= f64::EPSILON);
/// ```
#[inline(always)]
#[must_use]
pub fn sin_cos<const F: bool, const N: usize>(x: [f64; N]) -> ([f64; N], [f64; N]) {
    let mut sin = [0.0; N];
    let mut cos = [0.0; N];
    // Fixed-width chunks without branches vectorise whatever N is (a loop over
    // an odd N does not); the last chunk repeats the last angle.
    for start in (0..N).step_by(LANES) {
        let chunk = core::array::from_fn(|lane| x[(start + lane).min(N - 1)]);
        let (s, c) = reduced_lanes::<F>(chunk);
        let width = LANES.min(N - start);
        sin[start..start + width].copy_from_slice(&s[..width]);
        cos[start..start + width].copy_from_slice(&c[..width]);
    }
    libm_past_limit(&x, &mut sin, &mut cos);
    (sin, cos)
}

/// Whether `x` is outside the reduction's range: past [`LIMIT`], or NaN.
#[inline(always)]
pub(crate) fn past_limit(x: f64) -> bool {
    x.is_nan() || x.abs() > LIMIT
}

/// libm's sine and cosine in place of the reduced ones wherever the angle
/// is [`past_limit`]; the one fallback of both forms of `sin_cos` (scalar,
/// [`crate::lanes`]).
#[inline(always)]
pub(crate) fn libm_past_limit(x: &[f64], sin: &mut [f64], cos: &mut [f64]) {
    for ((&x, s), c) in x.iter().zip(sin.iter_mut()).zip(cos.iter_mut()) {
        if past_limit(x) {
            (*s, *c) = ComplexField::sin_cos(x);
        }
    }
}

/// Angles evaluated side by side.
const LANES: usize = 4;

/// [`reduced`] on each lane.
#[inline(always)]
fn reduced_lanes<const F: bool>(x: [f64; LANES]) -> ([f64; LANES], [f64; LANES]) {
    let mut sin = [0.0; LANES];
    let mut cos = [0.0; LANES];
    for lane in 0..LANES {
        (sin[lane], cos[lane]) = reduced::<F, f64>(x[lane]);
    }
    (sin, cos)
}

/// The arithmetic of the reduction and the kernels, on one `f64` or on
/// four lanes ([`crate::lanes`]), so that a lane rounds exactly as the
/// scalar does: the same operations in the same order, on path `F`.
pub(crate) trait Real<const F: bool>:
    Copy + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> + Neg<Output = Self>
{
    /// `c` as a value of this kind (`self` vouches for the path).
    fn constant(self, c: f64) -> Self;
    /// `x y + c`, fused on path `F`.
    fn fma(x: Self, y: Self, c: Self) -> Self;
    /// (sin x, cos x) from those of r = x - k pi/2, `shifted` holding k in
    /// its low bits: odd quadrants swap sine and cosine; quadrants 2 and 3
    /// negate the sine, 1 and 2 the cosine.
    fn rotate(shifted: Self, sin: Self, cos: Self) -> (Self, Self);
}

impl<const F: bool> Real<F> for f64 {
    #[inline(always)]
    fn constant(self, c: f64) -> f64 {
        c
    }

    #[inline(always)]
    fn fma(x: f64, y: f64, c: f64) -> f64 {
        mul_add::<F>(x, y, c)
    }

    #[inline(always)]
    fn rotate(shifted: f64, s: f64, c: f64) -> (f64, f64) {
        let quadrant = shifted.to_bits();
        // Done on bits to stay branch-free.
        let swap = (quadrant & 1).wrapping_neg();
        let (s, c) = (s.to_bits(), c.to_bits());
        let (s, c) = ((s & !swap) | (c & swap), (c & !swap) | (s & swap));
        let sin_sign = (quadrant & 2) << 62;
        let cos_sign = (quadrant.wrapping_add(1) & 2) << 62;
        (f64::from_bits(s ^ sin_sign), f64::from_bits(c ^ cos_sign))
    }
}

/// Sine and cosine by reduction to [-pi/4, pi/4], valid for |x| <= [`LIMIT`].
#[inline(always)]
pub(crate) fn reduced<const F: bool, T: Real<F>>(x: T) -> (T, T) {
    let shifted = T::fma(
        x,
        x.constant(core::f64::consts::FRAC_2_PI),
        x.constant(SHIFTER),
    );
    let k = shifted - x.constant(SHIFTER);
    let r = T::fma(-k, x.constant(PIO2_1T), T::fma(-k, x.constant(PIO2_1), x));
    let (s, c) = (kernel_sin::<F, T>(r), kernel_cos::<F, T>(r));
    T::rotate(shifted, s, c)
}

/// sin r for |r| <= pi/4 (fdlibm's `__kernel_sin` coefficients).
#[inline(always)]
fn kernel_sin<const F: bool, T: Real<F>>(r: T) -> T {
    // S1 + S2 z + .. + S6 z^5 by Estrin's scheme: three pairs side by side,
    // eight dependent steps from r instead of Horner's ten.
    let k = |c: f64| r.constant(c);
    let z = r * r;
    let z2 = z * z;
    let z4 = z2 * z2;
    let p = T::fma(
        z4,
        T::fma(k(S6), z, k(S5)),
        T::fma(z2, T::fma(k(S4), z, k(S3)), T::fma(k(S2), z, k(S1))),
    );
    T::fma(r * z, p, r)
}

/// cos r for |r| <= pi/4 (fdlibm's `__kernel_cos` coefficients).
#[inline(always)]
fn kernel_cos<const F: bool, T: Real<F>>(r: T) -> T {
    // 1 - z/2 + z^2 (C1 + .. + C6 z^5), the polynomial by Estrin's scheme, and
    // 1 - z/2 split so that its rounding error is added back.
    let k = |c: f64| r.constant(c);
    let z = r * r;
    let z2 = z * z;
    let z4 = z2 * z2;
    let q = T::fma(
        z4,
        T::fma(k(C6), z, k(C5)),
        T::fma(z2, T::fma(k(C4), z, k(C3)), T::fma(k(C2), z, k(C1))),
    );
    let half = k(0.5) * z;
    let one_minus_half = k(1.0) - half;
    one_minus_half + T::fma(z2, q, (k(1.0) - one_minus_half) - half)
}

#[cfg(test)]
mod tests {
    use super::*;
    use core::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};

    /// Each test runs on both paths: plain (`F = false`) and fused.
    macro_rules! on_both_paths {
        ($($name:ident => $check:ident;)*) => {$(
            #[test]
            fn $name() {
                $check::<false>();
                $check::<true>();
            }
        )*};
    }

    on_both_paths! {
        agrees_with_libm_to_an_ulp_of_one_over_joint_ranges => over_joint_ranges;
        small_angles_keep_their_relative_accuracy => small_angles;
        quadrant_boundaries_hold_the_signs_of_libm => quadrant_boundaries;
        large_and_non_finite_angles_are_libm_s => large_and_non_finite;
        zero_gives_exactly_zero_and_one => zero;
        every_entry_of_an_odd_count_is_filled => odd_count;
        an_angle_gets_the_same_bits_in_any_batch => same_bits_in_any_batch;
    }

    fn worst_error<const F: bool>(lo: f64, hi: f64, samples: usize) -> f64 {
        let mut rng = crate::sim::SplitMix64(0x9e37_79b9_7f4a_7c15);
        let mut worst: f64 = 0.0;
        for _ in 0..samples {
            let x = [rng.uniform(lo, hi)];
            let (s, c) = sin_cos::<F, 1>(x);
            let (s_libm, c_libm) = ComplexField::sin_cos(x[0]);
            worst = worst.max((s[0] - s_libm).abs()).max((c[0] - c_libm).abs());
        }
        worst
    }

    fn over_joint_ranges<const F: bool>() {
        assert!(worst_error::<F>(-2.0 * PI, 2.0 * PI, 200_000) <= 1.2e-16);
        assert!(worst_error::<F>(-1e3, 1e3, 200_000) <= 1.2e-16);
        assert!(worst_error::<F>(-LIMIT, LIMIT, 200_000) <= 1.2e-16);
    }

    fn small_angles<const F: bool>() {
        for x in [1e-300, -3e-200, 1e-20, 2e-9, -1e-5] {
            let (s, c) = sin_cos::<F, 1>([x]);
            assert!(
                (s[0] - ComplexField::sin(x)).abs() <= f64::EPSILON * x.abs(),
                "{x}"
            );
            assert_eq!(c[0], ComplexField::cos(x), "{x}");
        }
    }

    fn quadrant_boundaries<const F: bool>() {
        let mut x = -8.0 * FRAC_PI_2;
        while x <= 8.0 * FRAC_PI_2 {
            for offset in [-1e-9, 0.0, 1e-9, FRAC_PI_4] {
                let angle = x + offset;
                let (s, c) = sin_cos::<F, 1>([angle]);
                assert!(
                    (s[0] - ComplexField::sin(angle)).abs() <= 1.2e-16,
                    "sin {angle}"
                );
                assert!(
                    (c[0] - ComplexField::cos(angle)).abs() <= 1.2e-16,
                    "cos {angle}"
                );
            }
            x += FRAC_PI_2;
        }
    }

    fn large_and_non_finite<const F: bool>() {
        let x = [LIMIT * 1.5, -1e300, f64::INFINITY, f64::NAN, 0.25];
        let (s, c) = sin_cos::<F, 5>(x);
        for i in 0..2 {
            assert_eq!((s[i], c[i]), ComplexField::sin_cos(x[i]));
        }
        assert!(s[2].is_nan() && c[2].is_nan() && s[3].is_nan() && c[3].is_nan());
        assert!((s[4] - ComplexField::sin(0.25)).abs() <= f64::EPSILON);
    }

    fn zero<const F: bool>() {
        assert_eq!(sin_cos::<F, 4>([0.0; 4]), ([0.0; 4], [1.0; 4]));
        assert_eq!(sin_cos::<F, 4>([-0.0; 4]).1, [1.0; 4]);
    }

    fn odd_count<const F: bool>() {
        let x = [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7];
        let (s, c) = sin_cos::<F, 7>(x);
        for i in 0..7 {
            assert!((s[i] - ComplexField::sin(x[i])).abs() <= 1.2e-16);
            assert!((c[i] - ComplexField::cos(x[i])).abs() <= 1.2e-16);
        }
    }

    fn same_bits_in_any_batch<const F: bool>() {
        let alone = sin_cos::<F, 1>([0.7]);
        let (s, c) = sin_cos::<F, 5>([0.1, 0.2, 0.3, 0.4, 0.7]);
        assert_eq!((alone.0[0], alone.1[0]), (s[4], c[4]));
    }
}
