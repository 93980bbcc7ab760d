//! `a * b + c` for generated code: one fused multiply-add instruction where
//! the compilation target has one, two rounded operations elsewhere.
//!
//! The generated dynamics are chains of products and sums, and on a CPU with
//! FMA (x86-64 built with `-C target-cpu=native` on Haswell and later, every
//! aarch64) fusing them halves the instructions and the latency of each chain.
//! Without FMA, [`mul_add`] is exactly `a * b + c`, so the default x86-64 build
//! rounds as the expression graph does; with it, each fused step rounds once
//! instead of twice (results move in the last bits, never further).

/// Whether this build fuses: the target has an FMA instruction (every
/// aarch64; x86-64 only when built for it, e.g. `-C target-cpu=native`).
pub const FUSED: bool = cfg!(any(target_feature = "fma", target_arch = "aarch64"));

/// `a * b + c`, fused where the target has FMA ([`FUSED`]).
///
/// ```
/// assert_eq!(projdyn::fma::mul_add(2.0, 3.0, 1.0), 7.0);
/// ```
#[inline(always)]
#[must_use]
pub fn mul_add(a: f64, b: f64, c: f64) -> f64 {
    // Without the instruction, `mul_add` would be a slow software fma.
    if FUSED {
        nalgebra::ComplexField::mul_add(a, b, c)
    } else {
        a * b + c
    }
}
