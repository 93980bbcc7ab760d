//! Inverse dynamics as linear in the inertial and friction parameters:
//! tau = Y(q, qd, qdd) theta (Khalil and Dombre, ch. 14), what parameter
//! identification fits.
//!
//! Standard parameters, 14 per joint j, in this order:
//!
//! | name | meaning |
//! |---|---|
//! | XXj XYj XZj YYj YZj ZZj | inertia about the origin of body frame j, its axes (kg m^2) |
//! | MXj MYj MZj | first moment m c in body frame j (kg m) |
//! | Mj | mass (kg) |
//! | Iaj | armature, the rotor inertia seen at the joint (kg m^2, or kg) |
//! | Fvj Fcj Foj | viscous, Coulomb and offset friction (N m s/rad, N m, N m; N for prismatic joints) |
//!
//! Body frame j is the chain's: for a DH table the link frame of its
//! convention, for a URDF file the frame of the joint that moves the link.
//! The base parameters are the combinations of standard parameters that the
//! joint torques determine; `base_regressor * base_parameters` is inverse
//! dynamics too, and the base regressor has full column rank.

use crate::RobotModel;
use nalgebra::{SMatrix, SVector};

/// A model whose inverse dynamics is linear in `P` standard parameters
/// (`P = 14 N`), `B` of them identifiable combinations (base parameters).
/// Generated robots implement it.
pub trait LinearInParameters<const N: usize, const P: usize, const B: usize>:
    RobotModel<N>
{
    /// `XX1`, `XY1`, ..., `Fo{N}`, in the order of the table above.
    fn standard_parameter_names(&self) -> [&str; P];

    /// The robot file's standard parameters.
    fn standard_parameters(&self) -> [f64; P];

    /// Y(q, qd, qdd) (N x P): `regressor * standard_parameters` is
    /// [`RobotModel::inverse_dynamics`].
    fn regressor(
        &self,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        qdd: &SVector<f64, N>,
    ) -> SMatrix<f64, N, P>;

    /// The base parameters' names: a standard parameter's, with `R` when
    /// others are regrouped into it (`ZZ1R`).
    fn base_parameter_names(&self) -> [&str; B];

    /// Each base parameter as `(standard index, coefficient)` terms.
    fn base_parameter_combinations(&self) -> [&[(usize, f64)]; B];

    /// The base parameters of the robot file's standard parameters.
    fn base_parameters(&self) -> [f64; B];

    /// The columns of Y for the base parameters (N x B):
    /// `base_regressor * base_parameters` is [`RobotModel::inverse_dynamics`].
    fn base_regressor(
        &self,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        qdd: &SVector<f64, N>,
    ) -> SMatrix<f64, N, B>;

    /// The base parameters of any standard parameters, by
    /// [`Self::base_parameter_combinations`].
    fn base_parameters_of(&self, standard: &[f64; P]) -> [f64; B] {
        self.base_parameter_combinations().map(|terms| {
            terms
                .iter()
                .map(|&(k, c)| c * standard.get(k).copied().unwrap_or(f64::NAN))
                .sum()
        })
    }
}
