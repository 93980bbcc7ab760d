//! Singular value decomposition by one-sided Jacobi (Hestenes) rotations.
//!
//! ```text
//!   A V = W            rotate pairs of columns of A until they are orthogonal
//!   sigma_j = |w_j|    the singular values, u_j = w_j / sigma_j
//!   A = U S V^T        so pinv(A) = sum over sigma_j > tol of v_j w_j^T / sigma_j^2
//! ```
//!
//! Chosen over bidiagonalisation because it is short, needs no trait bounds
//! beyond the static sizes, and computes small singular values to high
//! relative accuracy, which is what the rank decision of control.md §2 rests on.
//! Reference: J. Demmel, K. Veselic, "Jacobi's method is more accurate than
//! QR", SIAM J. Matrix Anal. Appl. 13(4), 1992.

use nalgebra::{ComplexField, SMatrix, SVector};

/// The rank tolerance of control.md §2: a singular value counts when it exceeds
/// `max(atol, rtol * sigma_max)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tolerance {
    /// Relative tolerance (default `1e-10`).
    pub rtol: f64,
    /// Absolute tolerance in the matrix's own units (default `1e-12`).
    pub atol: f64,
}

impl Default for Tolerance {
    fn default() -> Self {
        Tolerance {
            rtol: 1e-10,
            atol: 1e-12,
        }
    }
}

impl Tolerance {
    /// Whether both tolerances are finite and not negative (a NaN `rtol`
    /// would drop out of the threshold's `max` unnoticed).
    pub fn is_valid(&self) -> bool {
        self.rtol.is_finite() && self.atol.is_finite() && self.rtol >= 0.0 && self.atol >= 0.0
    }

    /// The threshold for a matrix whose largest singular value is `sigma_max`.
    pub fn threshold(&self, sigma_max: f64) -> f64 {
        self.atol.max(self.rtol * sigma_max)
    }
}

/// Sweeps after which the rotation stops even if not converged; Jacobi
/// converges quadratically, so well-scaled matrices need 5 to 8.
const MAX_SWEEPS: usize = 40;

/// The SVD `A = U S V^T` of an `R x C` matrix, kept as `W = A V = U S`.
#[derive(Clone, Copy, Debug)]
pub struct Svd<const R: usize, const C: usize> {
    /// `A V`: orthogonal columns whose norms are the singular values.
    w: SMatrix<f64, R, C>,
    /// Right singular vectors, one per column.
    v: SMatrix<f64, C, C>,
    /// `sigma_j = |w_j|`, in column order (not sorted).
    sigma: SVector<f64, C>,
    /// Singular values above the tolerance count toward the rank.
    threshold: f64,
}

impl<const R: usize, const C: usize> Svd<R, C> {
    /// Decomposes `a`. Finite input is the caller's duty: NaN entries give
    /// NaN factors (checked upstream), never a panic or an endless loop.
    pub fn new(a: &SMatrix<f64, R, C>, tolerance: &Tolerance) -> Self {
        let mut w = *a;
        let mut v = SMatrix::<f64, C, C>::identity();
        for _ in 0..MAX_SWEEPS {
            if !sweep(&mut w, &mut v) {
                break;
            }
        }
        let sigma = SVector::<f64, C>::from_fn(|j, _| w.column(j).norm());
        let sigma_max = sigma.iter().fold(0.0_f64, |m, s| m.max(*s));
        Svd {
            w,
            v,
            sigma,
            threshold: tolerance.threshold(sigma_max),
        }
    }

    /// The singular values, unsorted.
    pub fn singular_values(&self) -> &SVector<f64, C> {
        &self.sigma
    }

    /// The number of singular values above the tolerance.
    pub fn rank(&self) -> usize {
        self.sigma.iter().filter(|s| **s > self.threshold).count()
    }

    /// Smallest singular value that counts toward the rank (`0` for rank 0).
    pub fn smallest_kept(&self) -> f64 {
        let smallest = self
            .kept()
            .map(|j| self.sigma[j])
            .fold(f64::INFINITY, f64::min);
        if smallest.is_finite() {
            smallest
        } else {
            0.0
        }
    }

    /// Indices of the singular values that count toward the rank.
    fn kept(&self) -> impl Iterator<Item = usize> + '_ {
        (0..C).filter(|&j| self.sigma[j] > self.threshold)
    }

    /// The Moore-Penrose pseudo-inverse `pinv(A)` (C x R).
    pub fn pseudo_inverse(&self) -> SMatrix<f64, C, R> {
        let mut pinv = SMatrix::<f64, C, R>::zeros();
        for j in self.kept() {
            let s2 = self.sigma[j] * self.sigma[j];
            pinv += self.v.column(j) * (self.w.column(j).transpose() / s2);
        }
        pinv
    }

    /// The orthogonal projector onto the row space of A, `pinv(A) A = V1 V1^T` (C x C).
    pub fn row_space_projector(&self) -> SMatrix<f64, C, C> {
        let mut p = SMatrix::<f64, C, C>::zeros();
        for j in self.kept() {
            p += self.v.column(j) * self.v.column(j).transpose();
        }
        p
    }

    /// The orthogonal projector onto the column space of A, `A pinv(A) = U1 U1^T` (R x R).
    pub fn column_space_projector(&self) -> SMatrix<f64, R, R> {
        let mut p = SMatrix::<f64, R, R>::zeros();
        for j in self.kept() {
            let u = self.w.column(j) / self.sigma[j];
            p += u * u.transpose();
        }
        p
    }
}

/// One cyclic sweep over all column pairs; `false` once every pair is
/// orthogonal to rounding, i.e. nothing was rotated.
fn sweep<const R: usize, const C: usize>(
    w: &mut SMatrix<f64, R, C>,
    v: &mut SMatrix<f64, C, C>,
) -> bool {
    // Columns at rounding level of the whole matrix are zero for every
    // purpose (they sit far below any rank tolerance); rotating them only
    // stirs noise that never turns orthogonal.
    let negligible = (f64::EPSILON * w.norm()).powi(2);
    let mut rotated = false;
    for i in 0..C {
        for j in i + 1..C {
            let alpha = w.column(i).norm_squared();
            let beta = w.column(j).norm_squared();
            let gamma = w.column(i).dot(&w.column(j));
            if alpha <= negligible
                || beta <= negligible
                || gamma.abs() <= f64::EPSILON * ComplexField::sqrt(alpha * beta)
            {
                continue;
            }
            rotated = true;
            // The rotation that zeroes the (i, j) entry of W^T W (Rutishauser's form).
            let zeta = (beta - alpha) / (2.0 * gamma);
            let t = zeta.signum() / (zeta.abs() + ComplexField::sqrt(1.0 + zeta * zeta));
            let c = 1.0 / ComplexField::sqrt(1.0 + t * t);
            let s = c * t;
            rotate(w, i, j, c, s);
            rotate(v, i, j, c, s);
        }
    }
    rotated
}

/// Columns `(x_i, x_j) <- (c x_i - s x_j, s x_i + c x_j)`.
fn rotate<const R: usize, const C: usize>(
    m: &mut SMatrix<f64, R, C>,
    i: usize,
    j: usize,
    c: f64,
    s: f64,
) {
    for r in 0..R {
        let (a, b) = (m[(r, i)], m[(r, j)]);
        m[(r, i)] = c * a - s * b;
        m[(r, j)] = s * a + c * b;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix2x3, Matrix3, Matrix3x2, Vector2, Vector3};

    fn close<const R: usize, const C: usize>(
        a: &SMatrix<f64, R, C>,
        b: &SMatrix<f64, R, C>,
    ) -> f64 {
        (a - b).amax()
    }

    #[test]
    fn pseudo_inverse_satisfies_the_penrose_conditions() {
        let a = Matrix2x3::new(0.3, -1.2, 0.5, 2.0, 0.1, -0.7);
        let svd = Svd::new(&a, &Tolerance::default());
        let x = svd.pseudo_inverse();
        assert_eq!(svd.rank(), 2);
        assert!(close(&(a * x * a), &a) < 1e-14);
        assert!(close(&(x * a * x), &x) < 1e-14);
        assert!(close(&(a * x), &(a * x).transpose()) < 1e-14);
        assert!(close(&(x * a), &(x * a).transpose()) < 1e-14);
    }

    #[test]
    fn dependent_rows_lower_the_rank_and_keep_the_projector_exact() {
        // Two parallel constraint rows: rank 1, the projector is the one of either row.
        let a = Matrix2x3::new(0.0, -0.2, -0.1, 0.0, -0.4, -0.2);
        let svd = Svd::new(&a, &Tolerance::default());
        assert_eq!(svd.rank(), 1);
        let p = svd.row_space_projector();
        assert!(close(&(p * p), &p) < 1e-15);
        let row = a.row(0).transpose().normalize();
        assert!(close(&p, &(row * row.transpose())) < 1e-15);
    }

    #[test]
    fn rtol_decides_whether_a_nearly_dependent_row_counts() {
        // Spec 2: sigma_min = 7e-8 is rank 2 at rtol 1e-10 and rank 1 at rtol 1e-6.
        let (u1, u2) = (Vector2::new(0.6, 0.8), Vector2::new(-0.8, 0.6));
        let (v1, v2) = (Vector3::new(0.0, 0.6, 0.8), Vector3::new(1.0, 0.0, 0.0));
        let a = u1 * v1.transpose() * 0.25 + u2 * v2.transpose() * 7e-8;
        let fine = Svd::new(&a, &Tolerance::default());
        let coarse = Svd::new(
            &a,
            &Tolerance {
                rtol: 1e-6,
                atol: 1e-12,
            },
        );
        assert_eq!((fine.rank(), coarse.rank()), (2, 1));
        assert!((fine.smallest_kept() - 7e-8).abs() < 1e-20);
    }

    #[test]
    fn zero_matrix_has_rank_zero_and_zero_inverse() {
        let svd = Svd::new(&Matrix3x2::zeros(), &Tolerance::default());
        assert_eq!(svd.rank(), 0);
        assert_eq!(svd.pseudo_inverse(), nalgebra::Matrix2x3::zeros());
        assert_eq!(svd.smallest_kept(), 0.0);
    }

    #[test]
    fn square_invertible_matrix_gives_its_inverse() {
        let a = Matrix3::new(4.0, 1.0, 0.5, 1.0, 3.0, -0.2, 0.5, -0.2, 2.0);
        let svd = Svd::new(&a, &Tolerance::default());
        assert!(close(&(svd.pseudo_inverse() * a), &Matrix3::identity()) < 1e-14);
        assert!(close(&svd.column_space_projector(), &Matrix3::identity()) < 1e-14);
    }
}
