//! How much of a fit's torque residual the data's own noise explains.
//!
//! The noise is read from the signals themselves: what lies above the
//! low-pass cutoff of a motion band-limited below it is noise, and white
//! noise's share there is known from the filter. It then reaches the fit
//! as the preparation carries it: the torque through the low-pass, the
//! encoders through the low-pass and two differences into qdd, and from
//! there through the mass matrix.
//!
//! ```text
//! h = L delta                          the zero-phase low-pass's impulse response
//! g_high^2 = sum (delta - h)^2         white noise's share above the cutoff
//! sigma_x = 1.4826 median|x - L x| / g_high    (the median: friction's steps
//!                                      at reversals leave spikes, not noise)
//! g_tau^2 = sum h^2,  g_qdd^2 = sum (D D h)^2  (D: measured::derivative)
//! expected_j^2 = (g_tau sigma_tau_j)^2 + mean_s sum_k (M_jk(q_s) g_qdd sigma_q_k)^2
//! unexplained_j = sqrt(max(r_j^2 - expected_j^2, 0)),  r_j the fit's residual RMS
//! well above: r_j > 2 expected_j and unexplained_j > 1e-3 RMS(tau_j)
//! ```
//!
//! Noise that is not white (a drive that filters its torque, an encoder
//! quantised coarser than the motion's steps) is misread; the estimate
//! is for a warning, and the table shows its figures.

use crate::identify::Observation;
use crate::measured::{derivative, zero_phase_low_pass};
use crate::regressor::BaseRegressor;

/// Below this share of a joint's RMS torque, an unexplained residual is
/// the preparation's own error (qdd by differences), not worth a warning.
pub const NEGLIGIBLE_SHARE: f64 = 1e-3;

/// The noise of the measured signals and what of it the fit's samples carry.
#[derive(Clone, Debug, PartialEq)]
pub struct DataNoise {
    /// Each joint's torque noise sigma, as measured (before any filter).
    pub tau: Vec<f64>,
    /// Each joint's position noise sigma (zero where qd and qdd are given:
    /// their noise is not the encoders').
    pub q: Vec<f64>,
    /// The share of the torque noise the fit's torques carry (1 unfiltered).
    pub tau_gain: f64,
    /// qdd noise per unit of position noise (1/s^2; 0 where qdd is given).
    pub qdd_gain: f64,
}

/// A joint's fit residual beside what the noise explains of it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Explained {
    /// The fit's residual RMS.
    pub residual: f64,
    /// The residual the data's noise alone would leave.
    pub expected: f64,
    /// The RMS of the joint's torque over the samples.
    pub torque_rms: f64,
}

impl Explained {
    /// The part of the residual the noise does not explain.
    pub fn unexplained(&self) -> f64 {
        (self.residual.powi(2) - self.expected.powi(2))
            .max(0.0)
            .sqrt()
    }

    /// Whether the residual is well above the noise: twice what the noise
    /// explains, and its unexplained part more than a negligible share of
    /// the torque. (A fit biased on one joint spreads some of it to the
    /// others, up to 1.5 times their noise in the tests; twice is clear of that.)
    pub fn is_well_above_noise(&self) -> bool {
        self.residual > 2.0 * self.expected
            && self.unexplained() > NEGLIGIBLE_SHARE * self.torque_rms
    }
}

/// The white-noise sigma of `x` (a motion band-limited below the cutoff)
/// over the samples `range`, from what the low-pass `filtered` removed,
/// `high_gain` its [`Gains::high`]; `None` for fewer than 16 samples.
pub fn sigma_above_cutoff(
    x: &[f64],
    filtered: &[f64],
    range: std::ops::Range<usize>,
    high_gain: f64,
) -> Option<f64> {
    let mut removed: Vec<f64> = range
        .filter_map(|s| Some((x.get(s)? - filtered.get(s)?).abs()))
        .collect();
    if removed.len() < 16 {
        return None;
    }
    let middle = removed.len() / 2;
    let (_, median, _) = removed.select_nth_unstable_by(middle, f64::total_cmp);
    Some(1.4826 * *median / high_gain)
}

/// The zero-phase low-pass's impulse response at `cutoff`, centred.
fn impulse_response(cutoff: f64) -> (Vec<f64>, usize) {
    // Long enough for the response to have died out (it lasts about 3 / cutoff).
    let half = (12.0 / cutoff).ceil().min(1e6) as usize;
    let mut delta = vec![0.0; 2 * half + 1];
    delta[half] = 1.0;
    (zero_phase_low_pass(&delta, cutoff), half)
}

/// What the zero-phase low-pass does to white unit noise, from one
/// impulse response: its RMS above the cutoff (g_high), after the low-pass
/// (g_tau), and in qdd differentiated twice from it (g_qdd, 1/s^2).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Gains {
    /// g_high: above the cutoff.
    pub high: f64,
    /// g_tau: after the low-pass.
    pub low: f64,
    /// g_qdd: qdd from q low-passed, then twice [`derivative`].
    pub acceleration: f64,
}

impl Gains {
    /// The gains of the low-pass at `cutoff` (a fraction of the sampling
    /// rate) for samples every `dt` s.
    pub fn of(cutoff: f64, dt: f64) -> Self {
        let (h, centre) = impulse_response(cutoff);
        let rms = |x: &[f64]| x.iter().map(|v| v * v).sum::<f64>().sqrt();
        let sum: f64 = h.iter().map(|v| v * v).sum();
        Gains {
            high: (1.0 - 2.0 * h[centre] + sum).max(f64::MIN_POSITIVE).sqrt(),
            low: sum.sqrt(),
            acceleration: rms(&derivative(&derivative(&h, dt), dt)),
        }
    }
}

/// Each joint's fit residual `residual_rms` beside what `noise` explains,
/// over the fit's `samples` (the mass matrix from `model`).
pub fn explained<R: BaseRegressor<N>, const N: usize>(
    model: &R,
    samples: &[Observation<N>],
    residual_rms: &[f64],
    noise: &DataNoise,
) -> Vec<Explained> {
    let count = samples.len().max(1) as f64;
    // mean_s sum_k (M_jk sigma_qdd_k)^2, on at most 1,000 of the samples:
    // a noise figure needs no more.
    let step = samples.len().div_ceil(1000).max(1);
    let mut through_mass = [0.0; N];
    let mut used = 0.0;
    if noise.qdd_gain > 0.0 {
        for o in samples.iter().step_by(step) {
            let m = model.mass_matrix(&o.q);
            for (j, sum) in through_mass.iter_mut().enumerate() {
                *sum += (0..N)
                    .map(|k| (m[(j, k)] * noise.qdd_gain * noise.q[k]).powi(2))
                    .sum::<f64>();
            }
            used += 1.0;
        }
    }
    (0..N)
        .map(|j| {
            let torque = noise.tau_gain * noise.tau[j];
            let encoders = if used > 0.0 {
                through_mass[j] / used
            } else {
                0.0
            };
            Explained {
                residual: residual_rms[j],
                expected: (torque * torque + encoders).sqrt(),
                torque_rms: (samples.iter().map(|o| o.tau[j].powi(2)).sum::<f64>() / count).sqrt(),
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::measured::zero_phase_low_pass;

    /// Gaussian noise by Box-Muller over SplitMix64.
    fn gaussian(seed: u64, n: usize) -> Vec<f64> {
        let mut state = seed;
        let mut uniform = move || {
            state = state.wrapping_add(0x9e37_79b9_7f4a_7c15);
            let mut z = state;
            z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
            ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
        };
        (0..n)
            .map(|_| {
                let (u, v) = (uniform().max(1e-300), uniform());
                (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
            })
            .collect()
    }

    #[test]
    fn the_noise_on_a_slow_motion_is_read_from_above_the_cutoff() {
        // 1 kHz, a 0.5 Hz sine of amplitude 10 and 0.05 of white noise; a 10 Hz cutoff.
        let (fs, cutoff) = (1000.0, 10.0 / 1000.0);
        let noise = gaussian(7, 20_000);
        let x: Vec<f64> = (0..20_000)
            .map(|k| 10.0 * (std::f64::consts::TAU * 0.5 * k as f64 / fs).sin() + 0.05 * noise[k])
            .collect();
        let filtered = zero_phase_low_pass(&x, cutoff);
        let gains = Gains::of(cutoff, 1.0 / fs);
        let sigma = sigma_above_cutoff(&x, &filtered, 1000..19_000, gains.high).unwrap();
        assert!((sigma / 0.05 - 1.0).abs() < 0.03, "sigma {sigma}");
        // What the low-pass lets through of the noise: as g_tau says.
        let passed: Vec<f64> = (1000..19_000)
            .map(|k| filtered[k] - 10.0 * (std::f64::consts::TAU * 0.5 * k as f64 / fs).sin())
            .collect();
        let rms = (passed.iter().map(|v| v * v).sum::<f64>() / passed.len() as f64).sqrt();
        let predicted = 0.05 * gains.low;
        assert!(
            (rms / predicted - 1.0).abs() < 0.15,
            "{rms} through the filter, predicted {predicted}"
        );
    }

    #[test]
    fn the_acceleration_gain_is_what_two_differences_of_filtered_noise_give() {
        let (dt, cutoff) = (1e-3, 0.01);
        let noise = gaussian(3, 40_000);
        let qdd = derivative(&derivative(&zero_phase_low_pass(&noise, cutoff), dt), dt);
        let middle = &qdd[2000..38_000];
        let rms = (middle.iter().map(|v| v * v).sum::<f64>() / middle.len() as f64).sqrt();
        let gain = Gains::of(cutoff, dt).acceleration;
        assert!((rms / gain - 1.0).abs() < 0.1, "{rms} against {gain}");
    }

    #[test]
    fn a_residual_is_well_above_the_noise_only_when_most_of_it_is_unexplained() {
        let at = |residual, expected| Explained {
            residual,
            expected,
            torque_rms: 10.0,
        };
        assert!(!at(0.05, 0.05).is_well_above_noise());
        assert!(!at(0.07, 0.05).is_well_above_noise());
        assert!(!at(0.095, 0.05).is_well_above_noise());
        assert!(at(0.12, 0.05).is_well_above_noise());
        // Noise-free data: a residual of rounding or of the differences is no warning.
        assert!(!at(5e-3, 0.0).is_well_above_noise());
        assert!(at(0.12, 0.05).unexplained() > 0.1);
    }
}
