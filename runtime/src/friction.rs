//! Joint friction as generated robots compute it (Khalil and Dombre's
//! identification model):
//!
//! ```text
//! friction_i(qd_i) = Fv_i qd_i + Fc_i sgn(qd_i) + Fo_i,   sgn(0) = 0
//! ```
//!
//! Fv is viscous (N m s/rad), Fc Coulomb (N m), Fo a constant offset (N m);
//! N s/m, N, N for prismatic joints. The Coulomb term is discontinuous at
//! qd = 0, where it is taken as zero; its derivative is zero elsewhere.

/// sgn(x): 1 for x > 0, -1 for x < 0, 0 for zero (either sign), NaN for NaN.
///
/// ```
/// assert_eq!(projdyn::friction::sign(0.3), 1.0);
/// assert_eq!(projdyn::friction::sign(-2.0), -1.0);
/// assert_eq!(projdyn::friction::sign(0.0), 0.0);
/// ```
#[inline(always)]
#[must_use]
pub fn sign(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        // 0 for +-0, NaN for NaN: a non-finite input stays visible.
        x * 0.0
    }
}
