//! The quintic Hermite segment: the one polynomial of degree 5 with given
//! value, first and second derivative at both ends of an interval. What a
//! trajectory file's samples and a move's points are joined by.
//!
//! ```text
//! p(s) = sum_i w_i b_i(s),  s = (t - t0) / h in [0, 1]
//! w    = p0, h v0, h^2 a0, p1, h v1, h^2 a1
//! ```

/// The quintic Hermite basis on s in [0, 1], coefficients of s^0..s^5, in
/// the order p0, h v0, h^2 a0, p1, h v1, h^2 a1.
const HERMITE: [[f64; 6]; 6] = [
    [1.0, 0.0, 0.0, -10.0, 15.0, -6.0],
    [0.0, 1.0, 0.0, -6.0, 8.0, -3.0],
    [0.0, 0.0, 0.5, -1.5, 1.5, -0.5],
    [0.0, 0.0, 0.0, 10.0, -15.0, 6.0],
    [0.0, 0.0, 0.0, -4.0, 7.0, -3.0],
    [0.0, 0.0, 0.0, 0.5, -1.0, 0.5],
];

/// A basis polynomial and its first two derivatives at s.
fn basis(c: &[f64; 6], s: f64) -> [f64; 3] {
    let mut out = [0.0; 3];
    for (k, ck) in c.iter().enumerate() {
        let k = k as i32;
        out[0] += ck * s.powi(k);
        if k >= 1 {
            out[1] += ck * f64::from(k) * s.powi(k - 1);
        }
        if k >= 2 {
            out[2] += ck * f64::from(k * (k - 1)) * s.powi(k - 2);
        }
    }
    out
}

/// The basis at fraction `s` of a segment, each with its two derivatives
/// in s: what [`combine`] weighs, computed once for many joints.
pub(crate) fn at(s: f64) -> [[f64; 3]; 6] {
    HERMITE.map(|c| basis(&c, s))
}

/// Value, first and second time derivative at the fraction whose basis is
/// `b`, of the segment of duration `h` from `start` to `end` (each value,
/// velocity, acceleration).
pub(crate) fn combine(b: &[[f64; 3]; 6], h: f64, start: [f64; 3], end: [f64; 3]) -> [f64; 3] {
    let weights = [
        start[0],
        h * start[1],
        h * h * start[2],
        end[0],
        h * end[1],
        h * h * end[2],
    ];
    let mut out = [0.0; 3];
    for (w, bi) in weights.iter().zip(b) {
        for (o, d) in out.iter_mut().zip(bi) {
            *o += w * d;
        }
    }
    [out[0], out[1] / h, out[2] / (h * h)]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_segment_takes_its_end_conditions() {
        let (start, end, h) = ([0.3, -1.2, 4.0], [1.1, 0.7, -2.5], 0.8);
        for (s, want) in [(0.0, start), (1.0, end)] {
            let got = combine(&at(s), h, start, end);
            for (g, w) in got.iter().zip(want) {
                assert!((g - w).abs() < 1e-12, "s = {s}: {got:?} against {want:?}");
            }
        }
    }
}
