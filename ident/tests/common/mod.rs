//! What the identification tests share: reproducible noise and a
//! multi-sine trajectory.

#![allow(dead_code)] // each test binary uses its part

use nalgebra::SVector;

/// SplitMix64 with Box-Muller: reproducible uniform and Gaussian numbers.
pub struct Noise(pub u64);

impl Noise {
    /// Uniform in [0, 1).
    pub fn uniform(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Standard normal.
    pub fn gaussian(&mut self) -> f64 {
        let (u, v) = (self.uniform().max(1e-300), self.uniform());
        (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
    }
}

/// q, qd and qdd at one sample.
pub type State<const N: usize> = (SVector<f64, N>, SVector<f64, N>, SVector<f64, N>);

/// A plain multi-sine per joint: five harmonics of 0.25 Hz about `q0`,
/// amplitudes (up to `amplitude` / 2) and phases drawn from `rng`, sampled
/// at `rate` Hz.
pub fn multisine<const N: usize>(
    q0: [f64; N],
    amplitude: f64,
    rng: &mut Noise,
    samples: usize,
    rate: f64,
) -> Vec<State<N>> {
    let w = std::f64::consts::TAU * 0.25;
    let coefficients: Vec<[(f64, f64); 5]> = (0..N)
        .map(|_| {
            std::array::from_fn(|_| {
                (
                    amplitude * (rng.uniform() - 0.5),
                    std::f64::consts::TAU * rng.uniform(),
                )
            })
        })
        .collect();
    (0..samples)
        .map(|s| {
            let t = s as f64 / rate;
            let mut q = SVector::<f64, N>::from(q0);
            let (mut qd, mut qdd) = (SVector::<f64, N>::zeros(), SVector::<f64, N>::zeros());
            for j in 0..N {
                for (k, &(a, phase)) in coefficients[j].iter().enumerate() {
                    let wk = w * (k + 1) as f64;
                    let x = wk * t + phase;
                    q[j] += a / (k + 1) as f64 * x.sin();
                    qd[j] += a * w * x.cos();
                    qdd[j] -= a * w * wk * x.sin();
                }
            }
            (q, qd, qdd)
        })
        .collect()
}
