//! The tool point on a plane: `phi = n . p(q) - offset` (one row; the
//! thesis's z-plane (5.2) and x-plane cases).

use super::{Constraint, ConstraintRow};
use crate::kinematics::ToolKinematics;
use crate::Error;
use nalgebra::Vector3;

/// The tool origin held on the plane `{p : n . p = offset}` (base frame, m).
///
/// ```
/// use projdyn::constraint::ToolPlane;
/// let floor = ToolPlane::z(0.0); // the thesis's z = const plane
/// let wall = ToolPlane::new([2.0, 0.0, 0.0].into(), 0.264)?; // x = 0.132 m
/// assert_eq!(wall.normal(), nalgebra::Vector3::x());
/// # Ok::<(), projdyn::Error>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ToolPlane {
    normal: Vector3<f64>,
    offset: f64,
}

impl ToolPlane {
    /// The plane `normal . p = offset`. Both sides are divided by |normal|;
    /// the sign of `normal` sets the sign of phi and of the multiplier.
    ///
    /// # Errors
    /// [`Error::Invalid`] if `normal` is zero or anything is not finite.
    pub fn new(normal: Vector3<f64>, offset: f64) -> Result<Self, Error> {
        // Scaled by its largest entry first, so a normal of 1e300s has a length.
        let scale = normal.amax();
        if !(scale.is_finite() && offset.is_finite()) || scale == 0.0 {
            return Err(Error::Invalid {
                what: "plane normal must be finite and non-zero",
            });
        }
        let length = (normal / scale).norm();
        Ok(ToolPlane {
            normal: normal / scale / length,
            offset: offset / scale / length,
        })
    }

    /// The horizontal plane `z = height` (phi = z - height).
    pub fn z(height: f64) -> Self {
        ToolPlane {
            normal: Vector3::z(),
            offset: height,
        }
    }

    /// The plane `x = value` (phi = x - value).
    pub fn x(value: f64) -> Self {
        ToolPlane {
            normal: Vector3::x(),
            offset: value,
        }
    }

    /// The unit normal.
    pub fn normal(&self) -> Vector3<f64> {
        self.normal
    }

    /// The offset along the unit normal: the plane is `normal() . p = offset()`.
    pub fn offset(&self) -> f64 {
        self.offset
    }
}

impl<const N: usize> Constraint<N> for ToolPlane {
    type Rows = nalgebra::Const<1>;

    fn row(&self, _i: usize, tool: &ToolKinematics<N>) -> ConstraintRow<N> {
        ConstraintRow {
            phi: self.normal.dot(&tool.position()) - self.offset,
            jacobian: self.normal.transpose() * tool.linear_jacobian(),
            jacobian_dot_qd: self.normal.dot(&tool.linear_jacobian_dot_qd()),
        }
    }
}

#[cfg(test)]
mod huge_normal {
    use super::*;

    #[test]
    fn a_huge_normal_is_normalised_not_overflowed() {
        let plane = ToolPlane::new(Vector3::new(1e300, 1e300, 0.0), 1e300);
        let expected = core::f64::consts::FRAC_1_SQRT_2;
        assert!(plane.is_ok_and(
            |p| (p.normal.x - expected).abs() < 1e-15 && (p.offset - expected).abs() < 1e-15
        ));
        assert!(ToolPlane::new(Vector3::zeros(), 0.0).is_err());
    }
}
