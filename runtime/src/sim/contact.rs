//! Compliant contacts of the tool point: a plane (what a real table does
//! where the ideal constraint of control.md §3 holds the tool on the
//! surface exactly) and a point (a fixture that holds the tool with some
//! give). The plant feels them as a force; a controller may still project
//! onto the ideal constraint.
//!
//! ```text
//!   depth  d = offset - n . p   (> 0: the tool is in the surface),  d' = -n . v
//!   normal      Fn  = max(0, k d + c d')        a spring and damper that only push
//!   tangential  Ft* = -k (p_t - a) - c v_t      a spring to the anchor a, the point
//!                                               of the surface the tool sticks to
//!               Ft  = Ft*                       |Ft*| <= mu Fn: it sticks
//!                     mu Fn Ft* / |Ft*|         otherwise it slides, and a is
//!                                               dragged behind it (after each substep)
//!   on the tool F = Fn n + Ft;  the joints feel Jv^T F
//! ```
//!
//! The anchor is held over a substep, as the joints' friction modes are, so
//! the force is continuous within one. Out of contact there is no anchor;
//! the first substep in contact sets it where the tool entered. Stored
//! energy, k d^2 / 2 + k |p_t - a|^2 / 2, never grows by the anchor's move
//! (the spring only shortens), so the contact can only take energy.

use crate::constraint::ToolPlane;
use crate::Error;
use nalgebra::Vector3;

/// A compliant contact of the tool: on a plane, or held at a point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Contact {
    /// A surface that pushes, with Coulomb friction.
    Plane(PlaneContact),
    /// A spring and damper holding the tool at a point.
    Point(PointContact),
}

impl Contact {
    /// The force on the tool at `(p, v)`, a plane's friction spring
    /// anchored at `anchor`.
    pub fn force(
        &self,
        p: &Vector3<f64>,
        v: &Vector3<f64>,
        anchor: Option<&Vector3<f64>>,
    ) -> ContactForce {
        match self {
            Contact::Plane(c) => c.force(p, v, anchor),
            Contact::Point(c) => c.force(p, v),
        }
    }

    /// A plane's friction anchor after a substep ending at `(p, v)` (a
    /// point has none).
    pub fn next_anchor(
        &self,
        p: &Vector3<f64>,
        v: &Vector3<f64>,
        anchor: Option<&Vector3<f64>>,
    ) -> Option<Vector3<f64>> {
        match self {
            Contact::Plane(c) => c.next_anchor(p, v, anchor),
            Contact::Point(_) => None,
        }
    }

    /// The energy the contact's springs hold (J).
    pub fn stored_energy(&self, p: &Vector3<f64>, anchor: Option<&Vector3<f64>>) -> f64 {
        match self {
            Contact::Plane(c) => c.stored_energy(p, anchor),
            Contact::Point(c) => c.stored_energy(p),
        }
    }
}

impl From<PlaneContact> for Contact {
    fn from(c: PlaneContact) -> Self {
        Contact::Plane(c)
    }
}

impl From<PointContact> for Contact {
    fn from(c: PointContact) -> Self {
        Contact::Point(c)
    }
}

/// The tool held at a point by a spring and a damper, both ways:
/// F = -k (p - point) - c v. No friction: nothing slides.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointContact {
    point: Vector3<f64>,
    stiffness: f64,
    damping: f64,
}

impl PointContact {
    /// The tool held at `point` (m, base frame) with stiffness `k` (N/m,
    /// > 0) and damping `c` (N s/m, >= 0).
    ///
    /// # Errors
    /// [`Error::Invalid`] for a stiffness that is not positive, a negative
    /// damping, or anything not finite.
    pub fn new(point: Vector3<f64>, k: f64, c: f64) -> Result<Self, Error> {
        let finite = k.is_finite() && c.is_finite() && point.iter().all(|x| x.is_finite());
        if !(finite && k > 0.0 && c >= 0.0) {
            return Err(Error::Invalid {
                what: "a point contact needs stiffness > 0 and damping >= 0, all finite",
            });
        }
        Ok(PointContact {
            point,
            stiffness: k,
            damping: c,
        })
    }

    /// The force on the tool at `p` with velocity `v`; `normal` is its size
    /// and `depth` 0 (the tool is always held).
    pub fn force(&self, p: &Vector3<f64>, v: &Vector3<f64>) -> ContactForce {
        let force = -(p - self.point) * self.stiffness - v * self.damping;
        ContactForce {
            force,
            normal: force.norm(),
            sticking: true,
            depth: 0.0,
        }
    }

    /// k |p - point|^2 / 2 (J).
    pub fn stored_energy(&self, p: &Vector3<f64>) -> f64 {
        0.5 * self.stiffness * (p - self.point).norm_squared()
    }
}

/// The tool on a compliant plane with Coulomb friction (see the module).
///
/// ```
/// use nalgebra::Vector3;
/// use projdyn::{constraint::ToolPlane, sim::PlaneContact};
/// let table = PlaneContact::new(ToolPlane::z(0.0), 2000.0, 20.0, 0.2)?;
/// // 1 mm in, at rest, stuck 0.1 mm from its anchor: 2 N up, 0.2 N back.
/// let f = table.force(&Vector3::new(1e-4, 0.0, -1e-3), &Vector3::zeros(), Some(&Vector3::zeros()));
/// assert!((f.normal - 2.0).abs() < 1e-12 && (f.force.x + 0.2).abs() < 1e-12 && f.sticking);
/// # Ok::<(), projdyn::Error>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlaneContact {
    plane: ToolPlane,
    stiffness: f64,
    damping: f64,
    friction: f64,
}

/// The contact's force on the tool at one state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactForce {
    /// F on the tool (N, base frame): the normal and the friction force.
    pub force: Vector3<f64>,
    /// Fn >= 0 (N), the normal part.
    pub normal: f64,
    /// Whether the friction force is within mu Fn, the tool held at its
    /// anchor (false out of contact and while sliding).
    pub sticking: bool,
    /// d (m): how far the tool is in the surface; negative above it.
    pub depth: f64,
}

impl PlaneContact {
    /// The tool on `plane`, whose normal points to the free side, with
    /// stiffness `k` (N/m, > 0), damping `c` (N s/m, >= 0), both normal and
    /// tangential, and Coulomb coefficient `mu` (>= 0).
    ///
    /// # Errors
    /// [`Error::Invalid`] for a stiffness that is not positive, a negative
    /// damping or coefficient, or anything not finite.
    pub fn new(plane: ToolPlane, k: f64, c: f64, mu: f64) -> Result<Self, Error> {
        let finite = k.is_finite() && c.is_finite() && mu.is_finite();
        if !(finite && k > 0.0 && c >= 0.0 && mu >= 0.0) {
            return Err(Error::Invalid {
                what: "a contact needs stiffness > 0, damping >= 0 and friction coefficient >= 0, all finite",
            });
        }
        Ok(PlaneContact {
            plane,
            stiffness: k,
            damping: c,
            friction: mu,
        })
    }

    /// The surface.
    pub fn plane(&self) -> &ToolPlane {
        &self.plane
    }

    /// The force on the tool at position `p` and velocity `v` (base frame),
    /// the friction spring anchored at `anchor` (none: no friction yet).
    pub fn force(
        &self,
        p: &Vector3<f64>,
        v: &Vector3<f64>,
        anchor: Option<&Vector3<f64>>,
    ) -> ContactForce {
        let n = self.plane.normal();
        let depth = self.plane.offset() - n.dot(p);
        let normal = (self.stiffness * depth - self.damping * n.dot(v)).max(0.0);
        if depth <= 0.0 || normal == 0.0 {
            return ContactForce {
                force: Vector3::zeros(),
                normal: 0.0,
                sticking: false,
                depth,
            };
        }
        let (tangential, sticking) = match anchor {
            Some(a) => self.friction_force(normal, p, v, a),
            None => (Vector3::zeros(), false),
        };
        ContactForce {
            force: n * normal + tangential,
            normal,
            sticking,
            depth,
        }
    }

    /// Ft and whether it sticks: the anchor spring, capped at mu Fn.
    fn friction_force(
        &self,
        normal: f64,
        p: &Vector3<f64>,
        v: &Vector3<f64>,
        anchor: &Vector3<f64>,
    ) -> (Vector3<f64>, bool) {
        let trial =
            -(self.tangential(&(p - anchor)) * self.stiffness) - self.tangential(v) * self.damping;
        let bound = self.friction * normal;
        let size = trial.norm();
        if size <= bound {
            (trial, true)
        } else {
            (trial * (bound / size), false)
        }
    }

    /// Where the friction spring is anchored after a substep that ends at
    /// `(p, v)`: none out of contact; where the tool is on entering; else
    /// the old anchor, dragged toward the tool until the spring is within
    /// mu Fn (the slide).
    pub fn next_anchor(
        &self,
        p: &Vector3<f64>,
        v: &Vector3<f64>,
        anchor: Option<&Vector3<f64>>,
    ) -> Option<Vector3<f64>> {
        let contact = self.force(p, v, anchor);
        if contact.normal == 0.0 {
            return None;
        }
        let on_surface = p + self.plane.normal() * contact.depth;
        let Some(a) = anchor else {
            return Some(on_surface);
        };
        let stretch = self.tangential(&(p - a));
        let reach = self.friction * contact.normal / self.stiffness;
        let length = stretch.norm();
        if length <= reach {
            return Some(*a);
        }
        Some(on_surface - stretch * (reach / length))
    }

    /// The energy the contact's springs hold (J).
    pub fn stored_energy(&self, p: &Vector3<f64>, anchor: Option<&Vector3<f64>>) -> f64 {
        let depth = self.plane.offset() - self.plane.normal().dot(p);
        if depth <= 0.0 {
            return 0.0;
        }
        let stretch = anchor.map_or(0.0, |a| self.tangential(&(p - a)).norm_squared());
        0.5 * self.stiffness * (depth * depth + stretch)
    }

    /// The part of `x` along the surface.
    fn tangential(&self, x: &Vector3<f64>) -> Vector3<f64> {
        let n = self.plane.normal();
        x - n * n.dot(x)
    }
}

#[cfg(test)]
mod laws {
    use super::*;

    fn table() -> PlaneContact {
        PlaneContact::new(ToolPlane::z(0.0), 2000.0, 20.0, 0.2).unwrap()
    }

    #[test]
    fn the_surface_pushes_and_never_pulls() {
        let c = table();
        let still = Vector3::zeros();
        let pressed = c.force(&Vector3::new(0.0, 0.0, -1e-3), &still, None);
        assert_eq!(pressed.force, Vector3::new(0.0, 0.0, 2.0));
        // Leaving fast: the damper would pull; the contact lets go instead.
        let leaving = c.force(
            &Vector3::new(0.0, 0.0, -1e-3),
            &Vector3::new(0.0, 0.0, 1.0),
            None,
        );
        assert_eq!((leaving.normal, leaving.force), (0.0, Vector3::zeros()));
        let above = c.force(&Vector3::new(0.0, 0.0, 1e-3), &still, Some(&still));
        assert_eq!((above.normal, above.depth), (0.0, -1e-3));
    }

    #[test]
    fn friction_is_the_spring_within_mu_fn_and_mu_fn_beyond() {
        let c = table();
        let a = Vector3::zeros();
        let v = Vector3::zeros();
        // Fn = 2 N, mu Fn = 0.4 N: 0.1 mm of stretch is 0.2 N (sticks), 1 mm would be 2 N.
        let held = c.force(&Vector3::new(1e-4, 0.0, -1e-3), &v, Some(&a));
        assert!(held.sticking && (held.force.x + 0.2).abs() < 1e-12);
        let slid = c.force(&Vector3::new(0.0, 1e-3, -1e-3), &v, Some(&a));
        assert!(!slid.sticking);
        assert!((slid.force.y + 0.4).abs() < 1e-12 && slid.force.x == 0.0);
        // The slide drags the anchor to where the spring holds mu Fn.
        let p = Vector3::new(0.0, 1e-3, -1e-3);
        let next = c.next_anchor(&p, &v, Some(&a)).unwrap();
        assert!((next - Vector3::new(0.0, 8e-4, 0.0)).norm() < 1e-15);
        let after = c.force(&p, &v, Some(&next));
        assert!((after.force.y + 0.4).abs() < 1e-12);
        // The move only shortens the spring.
        assert!(c.stored_energy(&p, Some(&next)) < c.stored_energy(&p, Some(&a)));
    }

    #[test]
    fn a_point_holds_the_tool_both_ways() {
        let c = PointContact::new(Vector3::new(0.1, 0.0, 0.2), 1000.0, 10.0).unwrap();
        let f = c.force(&Vector3::new(0.1, 1e-3, 0.2), &Vector3::new(0.0, 0.0, -0.1));
        assert!(
            (f.force - Vector3::new(0.0, -1.0, 1.0)).norm() < 1e-12,
            "{}",
            f.force
        );
        assert!((c.stored_energy(&Vector3::new(0.1, 1e-3, 0.2)) - 5e-4).abs() < 1e-15);
        assert!(PointContact::new(Vector3::zeros(), 0.0, 1.0).is_err());
        assert!(PointContact::new(Vector3::zeros(), 1.0, -1.0).is_err());
    }

    #[test]
    fn a_bad_contact_is_refused() {
        let plane = ToolPlane::z(0.0);
        for (k, c, mu) in [
            (0.0, 1.0, 0.1),
            (1.0, -1.0, 0.1),
            (1.0, 1.0, -0.1),
            (f64::NAN, 1.0, 0.1),
        ] {
            assert!(PlaneContact::new(plane, k, c, mu).is_err());
        }
    }
}
