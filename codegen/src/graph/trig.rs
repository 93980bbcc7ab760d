//! Exact sine and cosine at multiples of pi/2.
//!
//! A DH twist of `-pi/2` evaluates to the nearest double, whose cosine is
//! 6e-17, not 0. Snapping such angles keeps the zeros of a DH table exact, so
//! the graph can drop every term they multiply.

use std::f64::consts::FRAC_PI_2;

/// How far from a multiple of pi/2 (in units of pi/2) an angle still counts as one.
const SNAP: f64 = 1e-12;

/// `(sin x, cos x)`, exact when `x` is a multiple of pi/2.
pub fn sin_cos(x: f64) -> (f64, f64) {
    let quarter_turns = x / FRAC_PI_2;
    let nearest = quarter_turns.round();
    if (quarter_turns - nearest).abs() < SNAP {
        match nearest.rem_euclid(4.0) as u8 {
            0 => (0.0, 1.0),
            1 => (1.0, 0.0),
            2 => (0.0, -1.0),
            _ => (-1.0, 0.0),
        }
    } else {
        x.sin_cos()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn sin_half_pi_folds_to_one() {
        assert_eq!(sin_cos(FRAC_PI_2), (1.0, 0.0));
        assert_eq!(sin_cos(-FRAC_PI_2), (-1.0, 0.0));
        assert_eq!(sin_cos(PI), (0.0, -1.0));
        assert_eq!(sin_cos(3.0 * FRAC_PI_2), (-1.0, 0.0));
        assert_eq!(sin_cos(0.0), (0.0, 1.0));
    }

    #[test]
    fn other_angles_keep_their_values() {
        let (s, c) = sin_cos(0.3);
        assert_eq!((s, c), 0.3_f64.sin_cos());
    }
}
