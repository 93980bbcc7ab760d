//! Forward dynamics and the inverse mass matrix by a symbolic LDL^T
//! factorisation of M: the factorisation is done once on the expression
//! graph, so the generated code is the factorisation's own arithmetic,
//! specialised to M's structure (a structural zero of M folds away with
//! every product it enters), with no pivoting, loops or branches.
//!
//! ```text
//!   M = L D L^T,  L unit lower triangular, D = diag(d), d_j > 0 (M is SPD)
//!   d_j     = M_jj - sum_{k<j} L_jk^2 d_k
//!   L_ij    = (M_ij - sum_{k<j} L_ik L_jk d_k) / d_j                 i > j
//!   forward dynamics:  M qdd = tau - b - g - friction
//!     L y = r,  z = y / d,  L^T qdd = z
//!   inverse:  M^-1 = L^-T D^-1 L^-1,  X = L^-1 (unit lower):
//!     X_ij = -sum_{j<=k<i} L_ik X_kj,   (M^-1)_ij = sum_{k>=max(i,j)} X_ki X_kj / d_k
//! ```
//!
//! Each d_j is divided once (1/d_j is a named node); every other step is a
//! product or a sum, so the op counts are those of a dense LDL^T at most.

// The loops follow the formulas' indices, i, j and k, as printed above.
#![allow(clippy::needless_range_loop)]

use crate::graph::{Graph, Id};

/// The factors of a symmetric positive definite matrix.
pub struct Ldl {
    /// L, row-major, unit lower triangular (the diagonal and above unused).
    l: Vec<Vec<Id>>,
    /// 1 / d_j.
    d_inv: Vec<Id>,
}

/// Factorises `m` (n x n, row-major, symmetric; only its lower half is read).
pub fn factorise(g: &mut Graph, m: &[Vec<Id>]) -> Ldl {
    let n = m.len();
    let zero = g.zero();
    let mut l = vec![vec![zero; n]; n];
    let mut d = vec![zero; n];
    let mut d_inv = vec![zero; n];
    for j in 0..n {
        // d_j = M_jj - sum_k L_jk (L_jk d_k)
        let mut dj = m[j][j];
        for k in 0..j {
            let ljk_dk = g.mul(l[j][k], d[k]);
            let term = g.mul(l[j][k], ljk_dk);
            dj = g.sub(dj, term);
        }
        d[j] = dj;
        let one = g.constant(1.0);
        let inverse = g.div(one, dj);
        d_inv[j] = g.name(inverse, format!("d_inv{}", j + 1));
        for i in j + 1..n {
            let mut s = m[i][j];
            for k in 0..j {
                let ljk_dk = g.mul(l[j][k], d[k]);
                let term = g.mul(l[i][k], ljk_dk);
                s = g.sub(s, term);
            }
            l[i][j] = g.mul(s, d_inv[j]);
        }
    }
    Ldl { l, d_inv }
}

impl Ldl {
    /// x with M x = r.
    pub fn solve(&self, g: &mut Graph, r: &[Id]) -> Vec<Id> {
        let n = r.len();
        let mut y = r.to_vec();
        for i in 0..n {
            for k in 0..i {
                let term = g.mul(self.l[i][k], y[k]);
                y[i] = g.sub(y[i], term);
            }
        }
        let mut x: Vec<Id> = (0..n).map(|i| g.mul(y[i], self.d_inv[i])).collect();
        for i in (0..n).rev() {
            for k in i + 1..n {
                let term = g.mul(self.l[k][i], x[k]);
                x[i] = g.sub(x[i], term);
            }
        }
        x
    }

    /// M^-1, row-major, symmetric by construction.
    pub fn inverse(&self, g: &mut Graph) -> Vec<Vec<Id>> {
        let n = self.d_inv.len();
        let (zero, one) = (g.zero(), g.constant(1.0));
        // X = L^-1, unit lower triangular.
        let mut x = vec![vec![zero; n]; n];
        for i in 0..n {
            x[i][i] = one;
            for j in 0..i {
                let mut s = zero;
                for k in j..i {
                    let term = g.mul(self.l[i][k], x[k][j]);
                    s = g.add(s, term);
                }
                x[i][j] = g.neg(s);
            }
        }
        let mut inverse = vec![vec![zero; n]; n];
        for i in 0..n {
            for j in 0..=i {
                let mut s = zero;
                for k in i..n {
                    let xkj_d = g.mul(x[k][j], self.d_inv[k]);
                    let term = g.mul(x[k][i], xkj_d);
                    s = g.add(s, term);
                }
                inverse[i][j] = s;
                inverse[j][i] = s;
            }
        }
        inverse
    }
}
