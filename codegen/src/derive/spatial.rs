//! 3-vectors and 3x3 matrices of graph nodes, and the few operations the
//! recursions need. Zeros and ones fold in the graph, so a DH frame's sparse
//! rotation costs only its non-trivial entries.

use crate::graph::{Graph, Id};

/// A 3-vector of nodes.
pub type Vec3 = [Id; 3];
/// A row-major 3x3 matrix of nodes.
pub type Mat3 = [[Id; 3]; 3];

impl Graph {
    /// A constant vector.
    pub fn const3(&mut self, v: [f64; 3]) -> Vec3 {
        v.map(|x| self.constant(x))
    }

    /// A constant matrix.
    pub fn const33(&mut self, m: [[f64; 3]; 3]) -> Mat3 {
        m.map(|row| self.const3(row))
    }

    /// `a + b`.
    pub fn add3(&mut self, a: Vec3, b: Vec3) -> Vec3 {
        [0, 1, 2].map(|i| self.add(a[i], b[i]))
    }

    /// `a - b`.
    pub fn sub3(&mut self, a: Vec3, b: Vec3) -> Vec3 {
        [0, 1, 2].map(|i| self.sub(a[i], b[i]))
    }

    /// `s a`.
    pub fn scale3(&mut self, s: Id, a: Vec3) -> Vec3 {
        a.map(|x| self.mul(s, x))
    }

    /// `a . b`.
    pub fn dot3(&mut self, a: Vec3, b: Vec3) -> Id {
        self.dot(&a, &b)
    }

    /// `a x b`.
    pub fn cross(&mut self, a: Vec3, b: Vec3) -> Vec3 {
        [(1, 2), (2, 0), (0, 1)].map(|(i, j)| {
            let x = self.mul(a[i], b[j]);
            let y = self.mul(a[j], b[i]);
            self.sub(x, y)
        })
    }

    /// `m v`.
    pub fn mat_vec(&mut self, m: &Mat3, v: Vec3) -> Vec3 {
        m.map(|row| self.dot(&row, &v))
    }

    /// `acc + m v`, each row the chain `acc_i + m_i0 v_0 + m_i1 v_1 + m_i2 v_2`,
    /// so that the emitter fuses every product into the running sum
    /// (`mul_add`) where `acc + m v` would add two finished sums.
    pub fn add_mat_vec(&mut self, acc: Vec3, m: &Mat3, v: Vec3) -> Vec3 {
        [0, 1, 2].map(|i| {
            (0..3).fold(acc[i], |sum, k| {
                let product = self.mul(m[i][k], v[k]);
                self.add(sum, product)
            })
        })
    }

    /// `acc + a x b`, each row the chain `acc_i + a_j b_k - a_k b_j` (as
    /// [`Graph::add_mat_vec`]).
    pub fn add_cross(&mut self, acc: Vec3, a: Vec3, b: Vec3) -> Vec3 {
        [(0, 1, 2), (1, 2, 0), (2, 0, 1)].map(|(i, j, k)| {
            let plus = self.mul(a[j], b[k]);
            let minus = self.mul(a[k], b[j]);
            let sum = self.add(acc[i], plus);
            self.sub(sum, minus)
        })
    }

    /// `m^T v`.
    pub fn mat_t_vec(&mut self, m: &Mat3, v: Vec3) -> Vec3 {
        [0, 1, 2].map(|j| {
            let column = [m[0][j], m[1][j], m[2][j]];
            self.dot(&column, &v)
        })
    }

    /// `a b`.
    pub fn mat_mul(&mut self, a: &Mat3, b: &Mat3) -> Mat3 {
        [0, 1, 2].map(|i| {
            [0, 1, 2].map(|j| {
                let column = [b[0][j], b[1][j], b[2][j]];
                self.dot(&a[i], &column)
            })
        })
    }

    /// `a b a^T` for symmetric `b`, computing only the upper triangle.
    pub fn congruence(&mut self, a: &Mat3, b: &Mat3) -> Mat3 {
        let ab = self.mat_mul(a, b);
        let mut out = [[self.zero(); 3]; 3];
        for i in 0..3 {
            for j in i..3 {
                out[i][j] = self.dot(&ab[i], &a[j]);
                out[j][i] = out[i][j];
            }
        }
        out
    }

    /// `a + b` entrywise.
    pub fn add33(&mut self, a: &Mat3, b: &Mat3) -> Mat3 {
        [0, 1, 2].map(|i| self.add3(a[i], b[i]))
    }

    /// Names the three entries `{prefix}_x`, `_y`, `_z`.
    pub fn name3(&mut self, v: Vec3, prefix: &str) -> Vec3 {
        for (id, axis) in v.iter().zip(["x", "y", "z"]) {
            self.name(*id, format!("{prefix}_{axis}"));
        }
        v
    }
}
