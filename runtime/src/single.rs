//! Single precision: the value type `f32` of a generated body over values,
//! for a control computer whose FPU has no `f64` (a Cortex-M4F or M7 runs
//! `f32` in hardware and `f64` in software).
//!
//! The generated `inverse_dynamics_f32` and `forward_dynamics_f32` run the
//! same body as `inverse_dynamics` and `forward_dynamics` with `V = f32`:
//! every literal rounded to `f32` once (`filled`), every operation in
//! `f32`, the sines from an `f32` reduction and kernel below. Results
//! agree with the `f64` functions to `f32`'s precision scaled by the
//! problem's conditioning (`tests/single.rs` bounds both on every bundled
//! robot), not bit for bit with anything.
//!
//! ```text
//! k = round(x 2/pi)                      (the 1.5 2^23 shift; k mod 4 in the low bits)
//! r = x - k pi/2                         (pi/2 in three parts, Cody and Waite)
//! sin r, cos r on |r| <= pi/4            (Cephes' sinf and cosf kernels)
//! (sin x, cos x) = (sin r, cos r) rotated by k quarter turns
//! ```
//!
//! Within 2.5e-7 of the exact values for |x| <= [`LIMIT`] (unit test);
//! larger or non-finite angles go to the `f64` functions and are rounded.

// The constants keep Cephes' published decimal forms digit for digit.
#![allow(clippy::excessive_precision)]

/// Largest |x| reduced in `f32`: k pi/2's first two parts stay exact for
/// |k| < 2^13. Joint angles in radians never come close.
pub const LIMIT: f32 = 1.0e4;

/// 1.5 2^23: adding it rounds to an integer and leaves that integer in the low bits.
const SHIFTER: f32 = 12_582_912.0;

/// pi/2 = PIO2_1 + PIO2_2 + PIO2_3 (Cephes' DP1-DP3, doubled): the first
/// two have few enough bits that k times each is exact.
const PIO2_1: f32 = 1.570_312_5;
const PIO2_2: f32 = 4.837_512_969_970_703_125e-4;
const PIO2_3: f32 = 7.549_789_954_891_882_16e-8;

/// Cephes' `sinf` kernel: sin r = r + r z (S1 + z S2 + z^2 S3), z = r^2.
const S: [f32; 3] = [-1.666_665_461_1e-1, 8.332_160_873_6e-3, -1.951_529_589_1e-4];
/// Cephes' `cosf` kernel: cos r = 1 - z/2 + z^2 (C1 + z C2 + z^2 C3).
const C: [f32; 3] = [
    4.166_664_568_298_827e-2,
    -1.388_731_625_493_765e-3,
    2.443_315_711_809_948e-5,
];

/// A robot's single-precision functions: what a generated robot's unit
/// struct implements beside `RobotModel`, for code generic over robots.
pub trait SinglePrecision<const N: usize> {
    /// tau = inverse dynamics at (q, qd, qdd), in `f32`.
    fn inverse_dynamics_f32(&self, q: &[f32; N], qd: &[f32; N], qdd: &[f32; N]) -> [f32; N];

    /// qdd = forward dynamics at (q, qd, tau), in `f32`.
    fn forward_dynamics_f32(&self, q: &[f32; N], qd: &[f32; N], tau: &[f32; N]) -> [f32; N];
}

/// `a b + c`: one rounding when `F` (the fused path), two otherwise.
#[inline(always)]
#[must_use]
pub fn mul_add<const F: bool>(a: f32, b: f32, c: f32) -> f32 {
    if F {
        nalgebra::ComplexField::mul_add(a, b, c)
    } else {
        a * b + c
    }
}

/// `(sin x, cos x)` of every entry, on path `F`.
///
/// ```
/// let (s, c) = projdyn::single::sin_cos::<false, 2>([0.5, -2.0]);
/// assert!((s[0] - 0.5f32.sin()).abs() <= 2.5e-7);
/// assert!((c[1] - (-2.0f32).cos()).abs() <= 2.5e-7);
/// ```
#[inline(always)]
#[must_use]
pub fn sin_cos<const F: bool, const K: usize>(x: [f32; K]) -> ([f32; K], [f32; K]) {
    // As `trig::sin_cos`: every entry reduced without a branch (so the
    // angles run side by side on SIMD lanes), then f64's in place of those
    // past the limit.
    let mut sin = [0.0; K];
    let mut cos = [0.0; K];
    for k in 0..K {
        (sin[k], cos[k]) = reduced::<F>(x[k]);
    }
    for k in 0..K {
        if x[k].is_nan() || x[k].abs() > LIMIT {
            let (s, c) = crate::trig::sin_cos::<F, 1>([f64::from(x[k])]);
            (sin[k], cos[k]) = (s[0] as f32, c[0] as f32);
        }
    }
    (sin, cos)
}

/// Sine and cosine by reduction to [-pi/4, pi/4], for |x| <= [`LIMIT`].
#[inline(always)]
fn reduced<const F: bool>(x: f32) -> (f32, f32) {
    let shifted = mul_add::<F>(x, core::f32::consts::FRAC_2_PI, SHIFTER);
    let k = shifted - SHIFTER;
    let r = mul_add::<F>(-k, PIO2_1, x);
    let r = mul_add::<F>(-k, PIO2_2, r);
    let r = mul_add::<F>(-k, PIO2_3, r);
    let z = r * r;
    let sin = mul_add::<F>(r * z, mul_add::<F>(mul_add::<F>(S[2], z, S[1]), z, S[0]), r);
    let q = mul_add::<F>(mul_add::<F>(C[2], z, C[1]), z, C[0]);
    let cos = mul_add::<F>(z * z, q, mul_add::<F>(-0.5, z, 1.0));
    rotate(shifted, sin, cos)
}

/// (sin x, cos x) from those of r = x - k pi/2, `shifted` holding k in its
/// low bits: odd quadrants swap sine and cosine; quadrants 2 and 3 negate
/// the sine, 1 and 2 the cosine (as `trig`'s `f64` rotation).
#[inline(always)]
fn rotate(shifted: f32, sin: f32, cos: f32) -> (f32, f32) {
    let quadrant = shifted.to_bits();
    let (sin, cos) = if quadrant & 1 == 1 {
        (cos, sin)
    } else {
        (sin, cos)
    };
    let sin_sign = (quadrant & 2) << 30;
    let cos_sign = (quadrant.wrapping_add(1) & 2) << 30;
    (
        f32::from_bits(sin.to_bits() ^ sin_sign),
        f32::from_bits(cos.to_bits() ^ cos_sign),
    )
}

/// sgn x, with sgn(0) = 0 and NaN kept (as [`crate::friction::sign`]).
#[inline(always)]
#[must_use]
pub fn sign(x: f32) -> f32 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        x * 0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::ComplexField;

    /// The largest difference from `f64`'s sine and cosine over `[lo, hi]`.
    fn worst_error<const F: bool>(lo: f64, hi: f64, samples: usize) -> f64 {
        let mut rng = crate::sim::SplitMix64(0x51f3_2c0d);
        let mut worst: f64 = 0.0;
        for _ in 0..samples {
            let x = rng.uniform(lo, hi) as f32;
            let (s, c) = sin_cos::<F, 1>([x]);
            let (s64, c64) = ComplexField::sin_cos(f64::from(x));
            worst = worst
                .max((f64::from(s[0]) - s64).abs())
                .max((f64::from(c[0]) - c64).abs());
        }
        worst
    }

    fn check<const F: bool>() {
        for (lo, hi) in [(-7.0, 7.0), (-100.0, 100.0), (-1e4, 1e4)] {
            let worst = worst_error::<F>(lo, hi, 200_000);
            assert!(worst <= 2.5e-7, "[{lo}, {hi}]: {worst:e}");
        }
        // Near zero the sine keeps its relative accuracy; at 0 and -0, 0 and 1.
        for x in [1e-30f32, -3e-20, 2e-9, -1e-5, 0.0, -0.0] {
            let (s, c) = sin_cos::<F, 1>([x]);
            assert!((s[0] - x).abs() <= f32::EPSILON * x.abs(), "{x}");
            assert_eq!(c[0], 1.0, "{x}");
        }
        // Past the limit and non-finite: f64's, rounded.
        let (s, c) = sin_cos::<F, 3>([3e6, f32::NAN, f32::INFINITY]);
        let (s64, c64) = ComplexField::sin_cos(3e6f64);
        assert_eq!((s[0], c[0]), (s64 as f32, c64 as f32));
        assert!(s[1].is_nan() && c[1].is_nan() && s[2].is_nan() && c[2].is_nan());
    }

    #[test]
    fn sines_are_within_2_5e_7_of_f64_s_on_both_paths() {
        check::<false>();
        check::<true>();
    }

    #[test]
    fn sign_is_that_of_f64() {
        for x in [2.0f32, -0.5, 0.0, -0.0] {
            assert_eq!(f64::from(sign(x)), crate::friction::sign(f64::from(x)));
        }
        assert!(sign(f32::NAN).is_nan());
    }
}
