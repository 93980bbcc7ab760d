//! Holonomic constraints phi(q) = 0 (control.md §1) and their stacking.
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
//! configurations; the projection (control.md §2) is built for exactly that.
//!
//! The row count k is part of the constraint's type ([`Constraint::Rows`],
//! `Const<k>`; a tuple's is the sum of its members'). Every constrained
//! computation takes its `K` from there, so `K` is inferred from the
//! constraint you pass, and a `K` written that differs is a type error at
//! the line that writes it (checked by `cargo check`):
//!
//! ```
//! use projdyn::constraint::{FixedJoint, Rows, ToolPlane};
//! assert_eq!(Rows::<ToolPlane, 7>::K, 1);
//! assert_eq!(Rows::<(ToolPlane, FixedJoint<7>), 7>::K, 2);
//! ```
//!
//! ```
//! use nalgebra::Vector3;
//! use projdyn::{constraint::ToolPlane, ConstrainedDynamics, Options};
//! use projdyn_robots::phantom_omni::PhantomOmni;
//! // N from the robot, K from the constraint: ConstrainedDynamics<3, 1>.
//! let d = ConstrainedDynamics::evaluate(&PhantomOmni, &ToolPlane::z(0.0), &Vector3::zeros(), &Vector3::zeros(), &Options::default())?;
//! assert_eq!(d.constraint.Jc.nrows(), 1);
//! # Ok::<(), projdyn::Error>(())
//! ```
//!
//! ```compile_fail,E0271
//! use nalgebra::Vector3;
//! use projdyn::{constraint::ToolPlane, ConstrainedDynamics, Options};
//! use projdyn_robots::phantom_omni::PhantomOmni;
//! // A plane is one row, not two: `Rows == Const<2>` does not hold.
//! let d = ConstrainedDynamics::<3, 2>::evaluate(&PhantomOmni, &ToolPlane::z(0.0), &Vector3::zeros(), &Vector3::zeros(), &Options::default());
//! ```

mod joint;
mod plane;
mod point;

pub use joint::FixedJoint;
pub use plane::ToolPlane;
pub use point::ToolPoint;

use crate::kinematics::ToolKinematics;
use nalgebra::{Const, DimName, DimNameAdd, DimNameSum, RowSVector, SMatrix, SVector};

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

/// A holonomic constraint of an `N`-joint robot, k scalar equations.
///
/// ```
/// use projdyn::constraint::{Constraint, ConstraintRow};
/// use projdyn::kinematics::ToolKinematics;
/// use projdyn::nalgebra::{Const, RowSVector};
///
/// /// The tool's height and its x held (two rows).
/// struct HeightAndX { z: f64, x: f64 }
/// impl<const N: usize> Constraint<N> for HeightAndX {
///     type Rows = Const<2>;
///     fn row(&self, i: usize, tool: &ToolKinematics<N>) -> ConstraintRow<N> {
///         let axis = if i == 0 { 2 } else { 0 };
///         let target = if i == 0 { self.z } else { self.x };
///         ConstraintRow {
///             phi: tool.position()[axis] - target,
///             jacobian: RowSVector::from(tool.jacobian.row(axis)),
///             jacobian_dot_qd: tool.jacobian_dot_qd[axis],
///         }
///     }
/// }
/// ```
pub trait Constraint<const N: usize> {
    /// k, the number of scalar equations, as nalgebra's `Const<k>`.
    type Rows: DimName;

    /// Row `i < k` at the state `tool` was evaluated at.
    fn row(&self, i: usize, tool: &ToolKinematics<N>) -> ConstraintRow<N>;
}

/// The row count of a constraint type, `Rows::<C, N>::K`.
pub struct Rows<C, const N: usize>(core::marker::PhantomData<C>);

impl<C: Constraint<N>, const N: usize> Rows<C, N> {
    /// k.
    pub const K: usize = <C::Rows as DimName>::USIZE;
}

/// No constraint (k = 0): P = I, the free robot; the operational-space laws
/// then reduce to Khatib's (control.md §5).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Unconstrained;

impl<const N: usize> Constraint<N> for Unconstrained {
    type Rows = Const<0>;

    fn row(&self, _i: usize, _tool: &ToolKinematics<N>) -> ConstraintRow<N> {
        ConstraintRow {
            phi: 0.0,
            jacobian: RowSVector::zeros(),
            jacobian_dot_qd: 0.0,
        }
    }
}

impl<const N: usize, A: Constraint<N>, B: Constraint<N>> Constraint<N> for (A, B)
where
    A::Rows: DimNameAdd<B::Rows>,
{
    type Rows = DimNameSum<A::Rows, B::Rows>;

    fn row(&self, i: usize, tool: &ToolKinematics<N>) -> ConstraintRow<N> {
        let a = Rows::<A, N>::K;
        if i < a {
            self.0.row(i, tool)
        } else {
            self.1.row(i - a, tool)
        }
    }
}

impl<const N: usize, A: Constraint<N>, B: Constraint<N>, C: Constraint<N>> Constraint<N>
    for (A, B, C)
where
    A::Rows: DimNameAdd<B::Rows>,
    DimNameSum<A::Rows, B::Rows>: DimNameAdd<C::Rows>,
{
    type Rows = DimNameSum<DimNameSum<A::Rows, B::Rows>, C::Rows>;

    fn row(&self, i: usize, tool: &ToolKinematics<N>) -> ConstraintRow<N> {
        let (a, b) = (Rows::<A, N>::K, Rows::<B, N>::K);
        if i < a {
            self.0.row(i, tool)
        } else if i < a + b {
            self.1.row(i - a, tool)
        } else {
            self.2.row(i - a - b, tool)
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

impl<const N: usize, const K: usize> ConstraintState<N, K> {
    /// Stacks the `K` rows of `constraint` at the state of `tool`.
    pub fn evaluate<C: Constraint<N, Rows = Const<K>>>(
        constraint: &C,
        tool: &ToolKinematics<N>,
    ) -> Self {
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
