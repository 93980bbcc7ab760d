//! Holonomic constraints phi(q) = 0 (spec 1) and their stacking.
//!
//! A constraint is a list of scalar rows; row i gives
//!
//! ```text
//!   phi_i(q)            the violation (m or rad), zero on the manifold
//!   Jc_i = dphi_i/dq    one row of the constraint Jacobian (1 x n)
//!   (Jcd qd)_i          d(Jc_i)/dt qd, the acceleration term at qdd = 0
//! ```
//!
//! Stacking is a tuple: `(ToolPlane::z(0.0), FixedJoint::new(0, 0.0)?)` is
//! a 2-row constraint. Rows may be linearly dependent or vanish at singular
//! configurations; the projection (spec 2) is built for exactly that.
//!
//! The row count `K` of a constrained computation is a const generic chosen
//! where the dynamics are evaluated; it must equal [`Constraint::ROWS`],
//! which is checked when the code is compiled.

mod joint;
mod plane;
mod point;

pub use joint::FixedJoint;
pub use plane::ToolPlane;
pub use point::ToolPoint;

use crate::kinematics::ToolKinematics;
use nalgebra::{RowSVector, SMatrix, SVector};

/// One scalar constraint equation at one state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ConstraintRow<const N: usize> {
    /// phi_i(q), the violation.
    pub phi: f64,
    /// Jc_i = dphi_i/dq (1 x N).
    pub jacobian: RowSVector<f64, N>,
    /// (Jcd qd)_i.
    pub jacobian_dot_qd: f64,
}

/// A holonomic constraint of an `N`-joint robot, `ROWS` scalar equations.
pub trait Constraint<const N: usize> {
    /// The number of scalar equations k.
    const ROWS: usize;

    /// Row `i < ROWS` at the state `tool` was evaluated at.
    fn row(&self, i: usize, tool: &ToolKinematics<N>) -> ConstraintRow<N>;
}

/// No constraint (k = 0): P = I, the free robot; the operational-space laws
/// then reduce to Khatib's (spec 5).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Unconstrained;

impl<const N: usize> Constraint<N> for Unconstrained {
    const ROWS: usize = 0;

    fn row(&self, _i: usize, _tool: &ToolKinematics<N>) -> ConstraintRow<N> {
        ConstraintRow {
            phi: 0.0,
            jacobian: RowSVector::zeros(),
            jacobian_dot_qd: 0.0,
        }
    }
}

impl<const N: usize, A: Constraint<N>, B: Constraint<N>> Constraint<N> for (A, B) {
    const ROWS: usize = A::ROWS + B::ROWS;

    fn row(&self, i: usize, tool: &ToolKinematics<N>) -> ConstraintRow<N> {
        if i < A::ROWS {
            self.0.row(i, tool)
        } else {
            self.1.row(i - A::ROWS, tool)
        }
    }
}

impl<const N: usize, A: Constraint<N>, B: Constraint<N>, C: Constraint<N>> Constraint<N>
    for (A, B, C)
{
    const ROWS: usize = A::ROWS + B::ROWS + C::ROWS;

    fn row(&self, i: usize, tool: &ToolKinematics<N>) -> ConstraintRow<N> {
        if i < A::ROWS {
            self.0.row(i, tool)
        } else if i < A::ROWS + B::ROWS {
            self.1.row(i - A::ROWS, tool)
        } else {
            self.2.row(i - A::ROWS - B::ROWS, tool)
        }
    }
}

/// phi, Jc and Jcd qd of a whole constraint at one state (k = `K` rows).
#[allow(non_snake_case)]
#[derive(Clone, Copy, Debug)]
pub struct ConstraintState<const N: usize, const K: usize> {
    /// phi(q) (k).
    pub phi: SVector<f64, K>,
    /// Jc = dphi/dq (k x N).
    pub Jc: SMatrix<f64, K, N>,
    /// Jcd qd (k).
    pub Jcd_qd: SVector<f64, K>,
}

/// Compile-time check that a constraint has the row count `K` it is used with.
struct RowCount<C, const N: usize, const K: usize>(core::marker::PhantomData<C>);

impl<C: Constraint<N>, const N: usize, const K: usize> RowCount<C, N, K> {
    const MATCHES: () = assert!(
        C::ROWS == K,
        "the constraint's ROWS differs from the K it is evaluated with"
    );
}

impl<const N: usize, const K: usize> ConstraintState<N, K> {
    /// Stacks the `K` rows of `constraint` at the state of `tool`.
    pub fn evaluate<C: Constraint<N>>(constraint: &C, tool: &ToolKinematics<N>) -> Self {
        #[allow(clippy::let_unit_value)]
        let () = RowCount::<C, N, K>::MATCHES;
        let mut state = ConstraintState::<N, K> {
            phi: SVector::zeros(),
            Jc: SMatrix::zeros(),
            Jcd_qd: SVector::zeros(),
        };
        for i in 0..K {
            let row = constraint.row(i, tool);
            state.phi[i] = row.phi;
            state.Jc.set_row(i, &row.jacobian);
            state.Jcd_qd[i] = row.jacobian_dot_qd;
        }
        state
    }
}
