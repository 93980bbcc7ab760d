//! Sampled signals: derivatives over sample times that need not be uniform
//! (a trajectory file's velocities, identification's estimated qd and qdd).

/// Central differences of `x` over the sample times `t` (which need not
/// be uniform), one-sided at the ends; zero for fewer than two samples.
pub fn differentiate(t: &[f64], x: &[f64]) -> Vec<f64> {
    let n = x.len().min(t.len());
    if n < 2 {
        return vec![0.0; x.len()];
    }
    (0..n)
        .map(|i| {
            let (a, b) = (i.saturating_sub(1), (i + 1).min(n - 1));
            (x[b] - x[a]) / (t[b] - t[a])
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn central_differences_are_exact_on_a_parabola_inside_and_one_sided_at_the_ends() {
        // Uneven steps: the central difference of t^2 over [t(i-1), t(i+1)]
        // is t(i-1) + t(i+1), exact for a parabola whatever the steps.
        let t = [0.0, 0.1, 0.3, 0.6, 1.0];
        let x: Vec<f64> = t.iter().map(|t| t * t).collect();
        let d = differentiate(&t, &x);
        for i in 1..4 {
            assert!(
                (d[i] - (t[i - 1] + t[i + 1])).abs() < 1e-12,
                "{i}: {}",
                d[i]
            );
        }
        assert!((d[0] - 0.1).abs() < 1e-12);
        assert!((d[4] - 1.6).abs() < 1e-12);
    }

    #[test]
    fn fewer_than_two_samples_have_zero_derivative() {
        assert_eq!(differentiate(&[0.0], &[3.0]), vec![0.0]);
        assert!(differentiate(&[], &[]).is_empty());
    }
}
