//! A move: a reference component that goes from where it starts through
//! via points to its target, each segment in its own time, then holds the
//! target. What `reference.joints` and `reference.task` take beside
//! constants and sines, `{move: [via, ..., target], duration: ...}`.
//!
//! ```text
//! t <= at        holds `from` at rest (the joint's or the tool's start
//!                value unless given)
//! quintic        each segment the quintic Hermite (hermite.rs) between its
//!                points, zero acceleration at every point, at rest at both
//!                ends of the move; at a via point the mean of the two
//!                segments' slopes when they agree in sign, else at rest
//!                (Craig's heuristic): q, qd and qdd continuous
//! trapezoid      each segment from rest to rest: constant acceleration for
//!                a third of it, the cruise at 1.5 times its mean speed,
//!                constant deceleration (the Robotics Toolbox's default
//!                trapezoid): q and qd continuous, qdd steps
//! after the end  holds the target at rest
//! ```

use crate::hermite;

/// How a move's segments are shaped.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Profile {
    /// Quintic segments, through the via points without stopping.
    Quintic,
    /// Trapezoidal speed, stopping at each via point.
    Trapezoid,
}

impl Profile {
    /// The profile's name in a scenario file.
    pub fn name(self) -> &'static str {
        match self {
            Profile::Quintic => "quintic",
            Profile::Trapezoid => "trapezoid",
        }
    }
}

/// A point-to-point move with via points (what the module's doc shows).
#[derive(Clone, Debug, PartialEq)]
pub struct Move {
    /// Where it starts; `None` until the run resolves it to the joint's
    /// (or the tool's) value at the start ([`Move::from_start`]), and
    /// taken as the first point until then.
    pub from: Option<f64>,
    /// The via points, then the target: at least one.
    pub points: Vec<f64>,
    /// Each segment's duration (s, > 0), one per point.
    pub durations: Vec<f64>,
    /// When the first segment starts (s from the start of the run).
    pub at: f64,
    /// The segments' shape.
    pub profile: Profile,
}

impl Move {
    /// The move from `start` when its file gave no `from`.
    pub fn from_start(&self, start: f64) -> Move {
        Move {
            from: self.from.or(Some(start)),
            ..self.clone()
        }
    }

    /// When the move reaches its target (s).
    pub fn end(&self) -> f64 {
        self.at + self.durations.iter().sum::<f64>()
    }

    /// The points the move goes through, its start first.
    fn point(&self, i: usize) -> f64 {
        match i {
            0 => self.from.unwrap_or(self.points[0]),
            _ => self.points[i - 1],
        }
    }

    /// The velocity at point `i` of a quintic move (0 is its start).
    fn velocity(&self, i: usize) -> f64 {
        if i == 0 || i == self.points.len() {
            return 0.0;
        }
        let slope = |k: usize| (self.point(k + 1) - self.point(k)) / self.durations[k];
        let (before, after) = (slope(i - 1), slope(i));
        if before * after > 0.0 {
            (before + after) / 2.0
        } else {
            0.0
        }
    }

    /// Value, first and second time derivative at `t` (s).
    pub fn at(&self, t: f64) -> [f64; 3] {
        // Not after the start (a NaN time included): the start, at rest.
        if t.is_nan() || t <= self.at {
            return [self.point(0), 0.0, 0.0];
        }
        let mut t0 = self.at;
        for (k, &h) in self.durations.iter().enumerate() {
            if t < t0 + h {
                let (p0, p1) = (self.point(k), self.point(k + 1));
                return match self.profile {
                    Profile::Quintic => hermite::combine(
                        &hermite::at((t - t0) / h),
                        h,
                        [p0, self.velocity(k), 0.0],
                        [p1, self.velocity(k + 1), 0.0],
                    ),
                    Profile::Trapezoid => {
                        let [q, qd, qdd] = trapezoid(p1 - p0, h, t - t0);
                        [p0 + q, qd, qdd]
                    }
                };
            }
            t0 += h;
        }
        [self.point(self.points.len()), 0.0, 0.0]
    }
}

/// Distance covered, speed and acceleration at `tau` into a trapezoidal
/// move of `distance` in `h` seconds from rest to rest, its blends a third
/// of `h` each.
fn trapezoid(distance: f64, h: f64, tau: f64) -> [f64; 3] {
    let blend = h / 3.0;
    let speed = 1.5 * distance / h;
    let acceleration = speed / blend;
    if tau < blend {
        [
            acceleration * tau * tau / 2.0,
            acceleration * tau,
            acceleration,
        ]
    } else if tau < h - blend {
        [
            acceleration * blend * blend / 2.0 + speed * (tau - blend),
            speed,
            0.0,
        ]
    } else {
        let left = h - tau;
        [
            distance - acceleration * left * left / 2.0,
            acceleration * left,
            -acceleration,
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn through(profile: Profile) -> Move {
        Move {
            from: Some(0.2),
            points: vec![0.9, 1.4, -0.3],
            durations: vec![1.0, 0.5, 2.0],
            at: 0.5,
            profile,
        }
    }

    /// Central differences of the value and of the rate at `t`.
    fn differences(m: &Move, t: f64) -> [f64; 2] {
        let h = 1e-6;
        let (before, after) = (m.at(t - h), m.at(t + h));
        [
            (after[0] - before[0]) / (2.0 * h),
            (after[1] - before[1]) / (2.0 * h),
        ]
    }

    #[test]
    fn a_move_holds_its_start_before_and_its_target_after() {
        for profile in [Profile::Quintic, Profile::Trapezoid] {
            let m = through(profile);
            assert_eq!(m.at(0.0), [0.2, 0.0, 0.0]);
            assert_eq!(m.at(0.5), [0.2, 0.0, 0.0]);
            assert_eq!(m.at(f64::NAN), [0.2, 0.0, 0.0]);
            assert_eq!(m.end(), 4.0);
            assert_eq!(m.at(4.0), [-0.3, 0.0, 0.0]);
            assert_eq!(m.at(9.0), [-0.3, 0.0, 0.0]);
        }
    }

    #[test]
    fn a_move_passes_its_points_at_their_times() {
        for profile in [Profile::Quintic, Profile::Trapezoid] {
            let m = through(profile);
            for (t, p) in [(1.5, 0.9), (2.0, 1.4)] {
                let got = m.at(t)[0];
                assert!((got - p).abs() < 1e-12, "{profile:?} t = {t}: {got}");
            }
        }
    }

    #[test]
    fn rates_are_the_derivatives_and_continuous() {
        // Every millisecond, the joins included: the rate is the value's
        // derivative, and the acceleration the rate's where it is continuous.
        for profile in [Profile::Quintic, Profile::Trapezoid] {
            let m = through(profile);
            for k in 1..4000 {
                let t = k as f64 * 1e-3 + 1e-4;
                let [v, a] = differences(&m, t);
                let got = m.at(t);
                assert!(
                    (v - got[1]).abs() < 1e-6,
                    "{profile:?} t = {t}: {v} against {}",
                    got[1]
                );
                if profile == Profile::Quintic {
                    assert!((a - got[2]).abs() < 1e-4, "t = {t}: {a} against {}", got[2]);
                }
            }
            // Through the joins, the rate does not jump.
            for t in [0.5, 1.5, 2.0, 4.0] {
                let (before, after) = (m.at(t - 1e-9), m.at(t + 1e-9));
                assert!((before[1] - after[1]).abs() < 1e-6, "{profile:?} t = {t}");
            }
        }
    }

    #[test]
    fn a_quintic_through_a_via_point_keeps_going_where_the_slopes_agree() {
        let m = through(Profile::Quintic);
        // 0.2 -> 0.9 -> 1.4 rise in both segments: the mean slope, (0.7 + 1.0) / 2.
        assert!((m.at(1.5)[1] - 0.85).abs() < 1e-12);
        // 0.9 -> 1.4 -> -0.3 turns: at rest at the turn.
        assert_eq!(m.at(2.0)[1], 0.0);
        assert_eq!(m.at(2.0)[2], 0.0);
    }

    #[test]
    fn a_trapezoid_cruises_at_one_and_a_half_times_its_mean_speed() {
        let m = through(Profile::Trapezoid);
        // The first segment: 0.7 in 1 s, cruising from 1/3 s to 2/3 s into it.
        assert!((m.at(1.0)[1] - 1.05).abs() < 1e-12);
        assert_eq!(m.at(1.0)[2], 0.0);
        // At rest at a via point.
        assert!(m.at(1.5)[1].abs() < 1e-12);
    }

    #[test]
    fn an_unresolved_start_is_the_first_point_until_resolved() {
        let m = Move {
            from: None,
            ..through(Profile::Quintic)
        };
        assert_eq!(m.at(0.0)[0], 0.9);
        assert_eq!(m.from_start(0.2), through(Profile::Quintic));
        assert_eq!(through(Profile::Quintic).from_start(5.0).from, Some(0.2));
    }
}
