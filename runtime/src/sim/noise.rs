//! Seeded randomness, deterministic on every platform: [`SplitMix64`], the
//! one generator of projdyn (the simulator's noise, and every test's random
//! states), and [`Gaussian`] measurement noise on it by the Box-Muller
//! transform.

use nalgebra::{ComplexField, SVector};

/// SplitMix64 (Steele, Lea and Flood 2014): 64 bits of state, any value a
/// seed, every output a bijection of the state.
///
/// ```
/// use projdyn::sim::noise::SplitMix64;
/// let mut rng = SplitMix64(7);
/// let x = rng.uniform(-1.0, 1.0);
/// assert!((-1.0..1.0).contains(&x));
/// assert_eq!(SplitMix64(7).uniform(-1.0, 1.0), x);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SplitMix64(pub u64);

impl SplitMix64 {
    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1), on a grid of 2^-53.
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in [lo, hi).
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }

    /// A standard normal sample: one Box-Muller pair's cosine (the sine
    /// is dropped; [`Gaussian`] keeps it).
    pub fn gaussian(&mut self) -> f64 {
        let (u, v) = (self.unit().max(1e-300), self.unit());
        ComplexField::sqrt(-2.0 * ComplexField::ln(u))
            * ComplexField::cos(core::f64::consts::TAU * v)
    }
}

/// A reproducible stream of standard normal samples.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Gaussian {
    state: SplitMix64,
    spare: Option<f64>,
}

impl Gaussian {
    /// The stream for `seed`.
    pub fn new(seed: u64) -> Self {
        Gaussian {
            state: SplitMix64(seed),
            spare: None,
        }
    }

    fn uniform(&mut self) -> f64 {
        // In (0, 1]: never 0, so the logarithm below is finite.
        ((self.state.next_u64() >> 11) as f64 + 1.0) / (1u64 << 53) as f64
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
