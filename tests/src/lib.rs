//! Shared helpers of the workspace tests and benchmarks: seeded random
//! states, the bundled robots' parsed models, conversions to the numeric
//! reference's dynamic types.

use nalgebra::{DMatrix, DVector, SVector};
use projdyn_codegen::parse::{JointKind, Robot};
use std::path::PathBuf;

/// The workspace root.
pub fn workspace() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .map(PathBuf::from)
        .unwrap_or_default()
}

/// Parses a bundled robot by its workspace-relative path (`robots/arm.yaml`).
///
/// # Panics
/// If the file does not parse; the bundled robots always do.
pub fn load(relative: &str) -> Robot {
    match projdyn_codegen::parse::load_robot(&workspace().join(relative), relative) {
        Ok((robot, _)) => robot,
        Err(e) => unreachable!("bundled robot does not parse: {e}"),
    }
}

/// A small seeded generator (SplitMix64): reproducible states without a dependency.
#[derive(Clone, Debug)]
pub struct Rng(u64);

impl Rng {
    /// A generator from a seed.
    pub fn new(seed: u64) -> Self {
        Rng(seed)
    }

    /// Uniform in [0, 1).
    pub fn unit(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in [lo, hi).
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }

    /// A joint-space vector: revolute in [-pi, pi], prismatic in [-0.3, 0.3] m, scaled.
    pub fn joint_vector<const N: usize>(&mut self, robot: &Robot, scale: f64) -> SVector<f64, N> {
        SVector::from_fn(|i, _| match robot.joints[i].kind {
            JointKind::Revolute => {
                scale * self.uniform(-std::f64::consts::PI, std::f64::consts::PI)
            }
            JointKind::Prismatic => scale * self.uniform(-0.3, 0.3),
        })
    }
}

/// A static vector as the reference's dynamic one.
pub fn dynamic<const N: usize>(v: &SVector<f64, N>) -> DVector<f64> {
    DVector::from_column_slice(v.as_slice())
}

/// Largest entrywise difference, relative to `max(1, largest reference entry)`.
pub fn relative_error(got: &[f64], reference: &[f64]) -> (f64, usize) {
    let scale = reference.iter().fold(1.0_f64, |m, x| m.max(x.abs()));
    got.iter()
        .zip(reference)
        .enumerate()
        .map(|(i, (a, b))| ((a - b).abs() / scale, i))
        .fold((0.0, 0), |best, e| if e.0 > best.0 { e } else { best })
}

/// A dynamic matrix's entries, column-major, like nalgebra's static ones.
pub fn entries(m: &DMatrix<f64>) -> Vec<f64> {
    m.as_slice().to_vec()
}
