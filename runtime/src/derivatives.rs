//! The last step of the generated `forward_dynamics_derivatives`, kept out
//! of its closed form.
//!
//! ```text
//! d qdd / d q = -M^-1 (d tau / d q)     at qdd = forward_dynamics(q, qd, tau)
//! d qdd / d qd = -M^-1 (d tau / d qd)
//! ```
//!
//! The generated body computes d tau at that qdd and M^-1 in closed form;
//! the two products are `2 N^3` multiply-adds that, written out as
//! straight-line code too, made the Panda's body longer than the CPU's
//! instruction cache holds (1.6 us against 0.8 us with the products here).
//! As loops over static sizes they unroll and vectorise in the body that
//! inlines them, on its CPU path.

use crate::fma::mul_add;
use nalgebra::SMatrix;

/// `(-(M^-1 dq), -(M^-1 dqd), M^-1)` from the derivatives of inverse
/// dynamics (`dq`, `dqd`) and `M^-1`, its multiply-adds fused when `F`.
///
/// ```
/// use projdyn::nalgebra::Matrix2;
/// let m_inverse = Matrix2::new(2.0, 1.0, 1.0, 3.0);
/// let (dq, dqd, _) = projdyn::derivatives::forward_from_inverse::<false, 2>((
///     Matrix2::identity(),
///     Matrix2::new(1.0, 0.0, 1.0, 0.0),
///     m_inverse,
/// ));
/// assert_eq!(dq, -m_inverse);
/// assert_eq!(dqd, Matrix2::new(-3.0, 0.0, -4.0, 0.0));
/// ```
#[inline(always)]
#[must_use]
#[allow(clippy::type_complexity)]
pub fn forward_from_inverse<const F: bool, const N: usize>(
    (dq, dqd, m_inverse): (SMatrix<f64, N, N>, SMatrix<f64, N, N>, SMatrix<f64, N, N>),
) -> (SMatrix<f64, N, N>, SMatrix<f64, N, N>, SMatrix<f64, N, N>) {
    (
        negated_product::<F, N>(&m_inverse, &dq),
        negated_product::<F, N>(&m_inverse, &dqd),
        m_inverse,
    )
}

/// -(a b), column by column: each column of the result a sum of a's
/// columns, which the compiler runs in SIMD lanes down the rows.
#[inline(always)]
fn negated_product<const F: bool, const N: usize>(
    a: &SMatrix<f64, N, N>,
    b: &SMatrix<f64, N, N>,
) -> SMatrix<f64, N, N> {
    let mut out = SMatrix::<f64, N, N>::zeros();
    for j in 0..N {
        for k in 0..N {
            let factor = -b[(k, j)];
            for i in 0..N {
                out[(i, j)] = mul_add::<F>(a[(i, k)], factor, out[(i, j)]);
            }
        }
    }
    out
}
