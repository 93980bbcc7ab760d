//! Seeded Gaussian measurement noise: SplitMix64 and the Box-Muller
//! transform, deterministic on every platform.

use nalgebra::{ComplexField, SVector};

/// A reproducible stream of standard normal samples.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Gaussian {
    state: u64,
    spare: Option<f64>,
}

impl Gaussian {
    /// The stream for `seed`.
    pub fn new(seed: u64) -> Self {
        Gaussian {
            state: seed,
            spare: None,
        }
    }

    fn uniform(&mut self) -> f64 {
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        // In (0, 1]: never 0, so the logarithm below is finite.
        ((z >> 11) as f64 + 1.0) / (1u64 << 53) as f64
    }

    /// The next standard normal sample.
    pub fn sample(&mut self) -> f64 {
        if let Some(x) = self.spare.take() {
            return x;
        }
        let radius = ComplexField::sqrt(-2.0 * ComplexField::ln(self.uniform()));
        let angle = core::f64::consts::TAU * self.uniform();
        self.spare = Some(radius * ComplexField::sin(angle));
        radius * ComplexField::cos(angle)
    }

    /// A vector of independent samples scaled by `std`.
    pub fn vector<const N: usize>(&mut self, std: f64) -> SVector<f64, N> {
        SVector::from_fn(|_, _| std * self.sample())
    }
}
