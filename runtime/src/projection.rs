//! Projection operators of control.md §2 (thesis 2.2-2.9).
//!
//! ```text
//!   Jc^T = W V^T (one-sided Jacobi SVD, linalg::Svd), V1 = kept columns
//!   P        = I - V1 V1^T          = I - pinv(Jc) Jc     (2.8)
//!   I - P    = pinv(Jc) Jc          projector onto range(Jc^T)
//!   D qd     = -pinv(Jc) Jcd qd     (2.9; D only ever multiplies qd)
//! ```
//!
//! P is formed from V1 rather than as I - pinv(Jc) Jc: both are equal in
//! exact arithmetic, but only the first stays idempotent to rounding near a
//! singular Jc (control.md §2).
//!
//! | name | symbol | size |
//! |---|---|---|
//! | `P` | P | n x n |
//! | `Jc_pinv` | pinv(Jc) | n x k |
//! | `rank` | r | - |

use crate::linalg::{Svd, Tolerance};
use nalgebra::{SMatrix, SVector};

/// The projector P onto null(Jc) and the pseudo-inverse of Jc (control.md §2).
///
/// ```
/// use nalgebra::{Matrix3, RowVector3, SMatrix};
/// use projdyn::{linalg::Tolerance, Projection};
/// // Two copies of the same row: rank 1, P as for one row.
/// let jc = SMatrix::<f64, 2, 3>::from_rows(&[RowVector3::new(0.0, -0.2, -0.1); 2]);
/// let p = Projection::new(&jc, &Tolerance::default());
/// assert_eq!(p.rank, 1);
/// assert!((p.P * p.P - p.P).amax() < 1e-15 && (jc * p.P).amax() < 1e-15);
/// ```
#[allow(non_snake_case)]
#[derive(Clone, Copy, Debug)]
pub struct Projection<const N: usize, const K: usize> {
    /// P = I - pinv(Jc) Jc (n x n), symmetric and idempotent.
    pub P: SMatrix<f64, N, N>,
    /// pinv(Jc) (n x k).
    pub Jc_pinv: SMatrix<f64, N, K>,
    /// r = rank(Jc) at the tolerance; r < k for redundant rows.
    pub rank: usize,
}

#[allow(non_snake_case)]
impl<const N: usize, const K: usize> Projection<N, K> {
    /// The projection for the constraint Jacobian `Jc` (k x n).
    pub fn new(Jc: &SMatrix<f64, K, N>, tolerance: &Tolerance) -> Self {
        let svd = Svd::new(&Jc.transpose(), tolerance);
        Projection {
            P: SMatrix::identity() - svd.column_space_projector(),
            Jc_pinv: svd.pseudo_inverse().transpose(),
            rank: svd.rank(),
        }
    }

    /// I - P, the projector onto range(Jc^T) (the constraint-force directions).
    pub fn complement(&self) -> SMatrix<f64, N, N> {
        SMatrix::identity() - self.P
    }

    /// D qd = -pinv(Jc) Jcd qd (2.9). Along admissible motion (I - P) qdd = D qd (2.7).
    pub fn D_qd(&self, Jcd_qd: &SVector<f64, K>) -> SVector<f64, N> {
        -(self.Jc_pinv * Jcd_qd)
    }

    /// The min-norm multiplier lambda = pinv(Jc^T) Gamma_c (control.md §2, 6).
    pub fn multiplier(&self, Gamma_c: &SVector<f64, N>) -> SVector<f64, K> {
        self.Jc_pinv.transpose() * Gamma_c
    }
}
