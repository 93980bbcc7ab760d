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

/// One joint's friction parameters: `friction(qd) = viscous qd + coulomb
/// sgn(qd) + offset` (generated robots list theirs as `FRICTION`).
///
/// ```
/// use projdyn::friction::JointFriction;
/// let f = JointFriction { viscous: 0.1, coulomb: 0.5, offset: 0.0 };
/// assert_eq!(f.torque(-2.0), -0.7);
/// assert_eq!(f.torque(0.0), 0.0);
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct JointFriction {
    /// Fv (N m s/rad or N s/m), >= 0.
    pub viscous: f64,
    /// Fc (N m or N), >= 0: the most a joint at rest can resist.
    pub coulomb: f64,
    /// Fo (N m or N), a constant torque in either sign.
    pub offset: f64,
}

impl JointFriction {
    /// No friction.
    pub const NONE: JointFriction = JointFriction {
        viscous: 0.0,
        coulomb: 0.0,
        offset: 0.0,
    };

    /// Fv, Fc, Fo in that order (how generated `FRICTION` tables list them).
    #[must_use]
    pub const fn new(viscous: f64, coulomb: f64, offset: f64) -> Self {
        JointFriction {
            viscous,
            coulomb,
            offset,
        }
    }

    /// The friction torque at speed `qd` (sgn(0) = 0), as `friction(qd)` computes it.
    #[must_use]
    pub fn torque(&self, qd: f64) -> f64 {
        self.viscous * qd + self.coulomb * sign(qd) + self.offset
    }
}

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
