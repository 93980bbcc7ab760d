//! Excitation trajectories for identification: a finite Fourier series per
//! joint (Swevers et al. 1997) whose coefficients are chosen to make the
//! base observation matrix well conditioned, within the robot's limits.
//!
//! ```text
//! q_j(t)  = q0_j + sum_k (a_jk / (w k)) sin(w k t) - (b_jk / (w k)) cos(w k t)
//! qd_j    = sum_k a_jk cos(w k t) + b_jk sin(w k t)
//! qdd_j   = sum_k w k (b_jk cos(w k t) - a_jk sin(w k t))      w = 2 pi f, k = 1..H
//! cost    = cond(W), W the base regressor stacked over one period
//! limits  position, speed and effort at 95 % of the robot's, and the tool's
//!         origin inside a box of the base frame where one is given (a table
//!         the arm stands on: a lower z), and the origins of the links asked
//!         for ([`Frames`]), on 4x the cost's grid
//! search  a (1+1) evolution strategy from a small feasible start: a step is
//!         kept if it stays within the limits and lowers the cost; the step
//!         size grows by 1.5 after a success and shrinks by 0.9 after a failure
//! ```
//!
//! Deterministic for a given seed.

use crate::identify::{base_observation_matrix, condition_number};
use crate::regressor::{BaseRegressor, Linear};
use nalgebra::SVector;
use projdyn::parameters::LinearInParameters;

/// The fundamental frequencies an excitation may have (Hz): a period from
/// 0.5 s to 100 s (a written trajectory of at most 10,000 rows at 100 Hz).
pub const FREQUENCY_RANGE: (f64, f64) = (0.01, 2.0);

/// The highest harmonic's frequency (Hz), harmonics x frequency: ten
/// samples of its period at a written trajectory's 100 Hz.
pub const MAX_HARMONIC_HZ: f64 = 10.0;

/// A condition number past this leaves base parameters unexcited: the
/// trajectory is refused rather than written.
pub const MAX_CONDITION: f64 = 1e8;

/// The trajectory's shape and the search's effort.
#[derive(Clone, Debug, PartialEq)]
pub struct ExciteOptions {
    /// Harmonics per joint.
    pub harmonics: usize,
    /// Fundamental frequency (Hz); the trajectory's period is its inverse.
    pub frequency: f64,
    /// Evolution-strategy steps.
    pub iterations: usize,
    /// Samples per period where the cost is evaluated.
    pub samples: usize,
    /// The search's seed.
    pub seed: u64,
    /// A box the tool's origin keeps inside, where given.
    pub workspace: Option<Workspace>,
    /// Links whose frame origins keep inside the box too (an elbow above
    /// the table), where given.
    pub links: Option<Frames>,
}

/// A serial chain's body frames, by numeric forward kinematics: for
/// bounding the origins of links other than the tool.
///
/// ```text
/// T_j = T_(j-1) placement_j motion_j(q_j)    motion: about the axis (revolute) or along it
/// origin of body j = translation of T_j
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Frames {
    /// Each joint, base to tip.
    pub joints: Vec<FrameJoint>,
    /// The bodies (1-based) whose origins are bounded.
    pub bounded: Vec<usize>,
}

/// One joint of [`Frames`].
#[derive(Clone, Debug, PartialEq)]
pub struct FrameJoint {
    /// Its name, for messages.
    pub name: String,
    /// parent_R_joint, row-major.
    pub rotation: [[f64; 3]; 3],
    /// The joint frame's origin in the parent body frame (m).
    pub translation: [f64; 3],
    /// Unit axis in the joint frame.
    pub axis: [f64; 3],
    /// A translation along the axis rather than a rotation about it.
    pub prismatic: bool,
}

impl Frames {
    /// The body frames of a robot file's chain, `links` (1-based; empty
    /// for all) bounded.
    ///
    /// # Errors
    /// A link past the chain's joints, as a message.
    #[cfg(feature = "jit")]
    pub fn of(chain: &projdyn_codegen::chain::Chain, links: &[usize]) -> Result<Frames, String> {
        let n = chain.dof();
        if let Some(&k) = links.iter().find(|&&k| k == 0 || k > n) {
            return Err(format!("link {k} is not one of the robot's links 1 to {n}"));
        }
        let joints = chain
            .bodies
            .iter()
            .map(|b| FrameJoint {
                name: b.name.clone(),
                rotation: b.placement.rotation,
                translation: b.placement.translation,
                axis: b.axis,
                prismatic: b.kind == projdyn_codegen::chain::JointKind::Prismatic,
            })
            .collect();
        let bounded = if links.is_empty() {
            (1..=n).collect()
        } else {
            links.to_vec()
        };
        Ok(Frames { joints, bounded })
    }

    /// Each body's frame origin in the base frame at `q` (one per joint).
    pub fn origins(&self, q: &[f64]) -> Vec<[f64; 3]> {
        let mut rotation = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
        let mut origin = [0.0; 3];
        let mut out = Vec::with_capacity(self.joints.len());
        for (joint, &qj) in self.joints.iter().zip(q) {
            let rotate = |r: &[[f64; 3]; 3], v: [f64; 3]| -> [f64; 3] {
                std::array::from_fn(|i| (0..3).map(|k| r[i][k] * v[k]).sum())
            };
            let step = rotate(&rotation, joint.translation);
            origin = std::array::from_fn(|i| origin[i] + step[i]);
            rotation = product(&rotation, &joint.rotation);
            if joint.prismatic {
                let along = rotate(&rotation, joint.axis.map(|a| a * qj));
                origin = std::array::from_fn(|i| origin[i] + along[i]);
            } else {
                rotation = product(&rotation, &about(joint.axis, qj));
            }
            out.push(origin);
        }
        out
    }
}

fn product(a: &[[f64; 3]; 3], b: &[[f64; 3]; 3]) -> [[f64; 3]; 3] {
    std::array::from_fn(|i| std::array::from_fn(|j| (0..3).map(|k| a[i][k] * b[k][j]).sum()))
}

/// Rotation by `angle` about unit `axis` (Rodrigues).
fn about(axis: [f64; 3], angle: f64) -> [[f64; 3]; 3] {
    let (s, c) = angle.sin_cos();
    let [x, y, z] = axis;
    let t = 1.0 - c;
    [
        [c + x * x * t, x * y * t - z * s, x * z * t + y * s],
        [y * x * t + z * s, c + y * y * t, y * z * t - x * s],
        [z * x * t - y * s, z * y * t + x * s, c + z * z * t],
    ]
}

/// A box of the base frame (m): each axis from `lower` to `upper`, an
/// infinite bound leaving that side free (above a table: only a lower z).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Workspace {
    /// The lowest x, y, z.
    pub lower: [f64; 3],
    /// The highest x, y, z.
    pub upper: [f64; 3],
}

impl Workspace {
    /// Whether `p` lies inside (false for NaN).
    pub fn contains(&self, p: [f64; 3]) -> bool {
        (0..3).all(|i| p[i] >= self.lower[i] && p[i] <= self.upper[i])
    }
}

impl Default for ExciteOptions {
    fn default() -> Self {
        ExciteOptions {
            harmonics: 5,
            frequency: 0.1,
            iterations: 1500,
            samples: 100,
            seed: 1,
            workspace: None,
            links: None,
        }
    }
}

/// A finite Fourier series per joint.
#[derive(Clone, Debug, PartialEq)]
pub struct Excitation<const N: usize> {
    /// Fundamental frequency (Hz).
    pub frequency: f64,
    /// Offsets q0.
    pub offset: SVector<f64, N>,
    /// Sine coefficients a_jk (velocity amplitudes), `[joint][harmonic]`.
    pub a: Vec<Vec<f64>>,
    /// Cosine coefficients b_jk.
    pub b: Vec<Vec<f64>>,
    /// cond(W) over one period at the options' samples.
    pub condition: f64,
}

/// q, qd, qdd at a time.
pub type State<const N: usize> = (SVector<f64, N>, SVector<f64, N>, SVector<f64, N>);

impl<const N: usize> Excitation<N> {
    /// The trajectory at time `t` (s).
    pub fn at(&self, t: f64) -> State<N> {
        let w = std::f64::consts::TAU * self.frequency;
        let mut q = self.offset;
        let (mut qd, mut qdd) = (SVector::zeros(), SVector::zeros());
        for j in 0..N {
            for (k, (a, b)) in self.a[j].iter().zip(&self.b[j]).enumerate() {
                let wk = w * (k + 1) as f64;
                let (s, c) = (wk * t).sin_cos();
                q[j] += (a * s - b * c) / wk;
                qd[j] += a * c + b * s;
                qdd[j] += wk * (b * c - a * s);
            }
        }
        (q, qd, qdd)
    }

    /// One period's duration (s).
    pub fn period(&self) -> f64 {
        1.0 / self.frequency
    }
}

/// Why no excitation could be found.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ExciteError {
    /// Options outside their domain.
    #[error("{0}")]
    Options(String),
    /// Even the smallest start leaves the limits (the rest posture does).
    #[error("no trajectory about the middle of the joint ranges stays within the limits: {0}")]
    NoFeasibleStart(String),
    /// The best trajectory found still leaves base parameters unexcited.
    #[error("the best trajectory found has a condition number of {0:.3e} (over {max:.0e} leaves base parameters unexcited); give more harmonics, iterations or samples", max = MAX_CONDITION)]
    Unexcited(f64),
}

/// A well-conditioned excitation of `model` (module docs).
///
/// # Errors
/// [`ExciteError`] for options out of range or limits nothing satisfies.
pub fn excite<R, const N: usize, const P: usize, const B: usize>(
    model: &R,
    options: &ExciteOptions,
) -> Result<Excitation<N>, ExciteError>
where
    R: LinearInParameters<N, P, B>,
{
    excite_base(&Linear::<R, P, B>(model), options)
}

/// [`excite`] for any model with a base regressor ([`BaseRegressor`]):
/// a robot loaded at run time as well as a generated one.
///
/// # Errors
/// As [`excite`].
pub fn excite_base<R: BaseRegressor<N>, const N: usize>(
    model: &R,
    options: &ExciteOptions,
) -> Result<Excitation<N>, ExciteError> {
    check_options(options, model.base_names().len(), N)?;
    let limits = Limits::of(model, options.workspace, options.links.clone());
    let mut rng = options.seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) | 1;
    let mut gaussian = move || {
        // xorshift64* with Box-Muller.
        let mut uniform = || {
            rng ^= rng >> 12;
            rng ^= rng << 25;
            rng ^= rng >> 27;
            (rng.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
        };
        let (u, v) = (uniform().max(1e-300), uniform());
        (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
    };
    let h = options.harmonics;
    let mut best = Excitation {
        frequency: options.frequency,
        offset: limits.middle,
        a: vec![vec![0.0; h]; N],
        b: vec![vec![0.0; h]; N],
        condition: f64::INFINITY,
    };
    // A small random start, halved until it is within the limits.
    let mut scale = 0.2;
    let start: Vec<f64> = (0..2 * N * h).map(|_| gaussian()).collect();
    loop {
        let candidate = with_coefficients(&best, &start, scale);
        match limits.check(model, &candidate, 4 * options.samples) {
            Ok(()) => {
                best = candidate;
                break;
            }
            Err(reason) if scale < 1e-4 => return Err(ExciteError::NoFeasibleStart(reason)),
            Err(_) => scale *= 0.5,
        }
    }
    best.condition = condition(model, &best, options.samples);
    let mut coefficients: Vec<f64> = flatten(&best);
    let mut step = 0.3 * scale.max(0.05);
    for _ in 0..options.iterations {
        let trial: Vec<f64> = coefficients.iter().map(|c| c + step * gaussian()).collect();
        let candidate = with_coefficients(&best, &trial, 1.0);
        let better = limits.check(model, &candidate, 4 * options.samples).is_ok() && {
            let cost = condition(model, &candidate, options.samples);
            if cost < best.condition {
                best = Excitation {
                    condition: cost,
                    ..candidate
                };
                true
            } else {
                false
            }
        };
        if better {
            coefficients = trial;
            step *= 1.5;
        } else {
            step *= 0.9;
        }
        step = step.clamp(1e-4, 2.0);
    }
    // NaN (an overflowed regressor) is unexcited too.
    if best.condition.is_nan() || best.condition > MAX_CONDITION {
        return Err(ExciteError::Unexcited(best.condition));
    }
    Ok(best)
}

/// Options in their domain: a frequency in [`FREQUENCY_RANGE`], harmonics
/// up to [`MAX_HARMONIC_HZ`], more samples than base parameters (`b`
/// over `n` joints) and than twice the harmonics.
fn check_options(options: &ExciteOptions, b: usize, n: usize) -> Result<(), ExciteError> {
    let (low, high) = FREQUENCY_RANGE;
    let f = options.frequency;
    let h = options.harmonics;
    let problem = if !(low..=high).contains(&f) {
        Some(format!(
            "the frequency must be from {low} to {high} Hz (a period of {} s to {} s; got {f:.3e} Hz)",
            1.0 / high,
            1.0 / low
        ))
    } else if h == 0 || h as f64 * f > MAX_HARMONIC_HZ {
        Some(format!(
            "need 1 to {} harmonics at {f} Hz, the highest at most {MAX_HARMONIC_HZ} Hz (got {h})",
            (MAX_HARMONIC_HZ / f).floor()
        ))
    } else if options.samples * n <= b || options.samples <= 2 * h {
        Some(format!(
            "need more than {} samples a period (the base parameters over the joints, and twice the harmonics; got {})",
            b.div_ceil(n).max(2 * h),
            options.samples
        ))
    } else {
        None
    };
    problem.map_or(Ok(()), |p| Err(ExciteError::Options(p)))
}

fn flatten<const N: usize>(e: &Excitation<N>) -> Vec<f64> {
    e.a.iter().chain(&e.b).flatten().copied().collect()
}

fn with_coefficients<const N: usize>(
    base: &Excitation<N>,
    values: &[f64],
    scale: f64,
) -> Excitation<N> {
    let h = base.a.first().map_or(0, Vec::len);
    let row =
        |offset: usize, j: usize| (0..h).map(|k| scale * values[offset + j * h + k]).collect();
    Excitation {
        frequency: base.frequency,
        offset: base.offset,
        a: (0..N).map(|j| row(0, j)).collect(),
        b: (0..N).map(|j| row(N * h, j)).collect(),
        condition: f64::INFINITY,
    }
}

/// cond(W) of the base regressor over one period.
fn condition<R: BaseRegressor<N>, const N: usize>(
    model: &R,
    e: &Excitation<N>,
    samples: usize,
) -> f64 {
    let period = e.period();
    let states = (0..samples).map(|s| e.at(period * s as f64 / samples as f64));
    condition_number(&base_observation_matrix(model, states))
}

/// The limits an excitation keeps to, at 95 % of the robot's.
struct Limits<const N: usize> {
    lower: SVector<f64, N>,
    upper: SVector<f64, N>,
    middle: SVector<f64, N>,
    speed: SVector<f64, N>,
    effort: SVector<f64, N>,
    workspace: Option<Workspace>,
    links: Option<Frames>,
}

impl<const N: usize> Limits<N> {
    fn of<R: projdyn::RobotModel<N>>(
        model: &R,
        workspace: Option<Workspace>,
        links: Option<Frames>,
    ) -> Self {
        let position = model.position_limits();
        // A joint without a range swings within +-pi (revolute) of zero.
        let finite = |x: f64, default: f64| if x.is_finite() { x } else { default };
        let lower = SVector::from_fn(|j, _| finite(position[j].0, -std::f64::consts::PI));
        let upper = SVector::from_fn(|j, _| finite(position[j].1, std::f64::consts::PI));
        let middle = (lower + upper) / 2.0;
        let margin = (upper - lower) * 0.025;
        let speed = SVector::from_fn(|j, _| 0.95 * finite(model.velocity_limits()[j], 2.0));
        let effort = SVector::from_fn(|j, _| 0.95 * model.effort_limits()[j]);
        Limits {
            lower: lower + margin,
            upper: upper - margin,
            middle,
            speed,
            effort,
            workspace,
            links,
        }
    }

    /// Ok, or what the trajectory exceeds first.
    fn check<R: projdyn::RobotModel<N>>(
        &self,
        model: &R,
        e: &Excitation<N>,
        samples: usize,
    ) -> Result<(), String> {
        for s in 0..samples {
            let t = e.period() * s as f64 / samples as f64;
            let (q, qd, qdd) = e.at(t);
            for j in 0..N {
                // Written to fail on NaN, which every comparison passes.
                if !(q[j] >= self.lower[j] && q[j] <= self.upper[j]) {
                    return Err(format!(
                        "joint {} reaches {:.3} at t = {t:.2} s (range {:.3} to {:.3})",
                        j + 1,
                        q[j],
                        self.lower[j],
                        self.upper[j]
                    ));
                }
                if qd[j].is_nan() || qd[j].abs() > self.speed[j] {
                    return Err(format!(
                        "joint {} moves at {:.3} at t = {t:.2} s (limit {:.3})",
                        j + 1,
                        qd[j],
                        self.speed[j]
                    ));
                }
            }
            if let Some(workspace) = &self.workspace {
                let pose = model.forward_kinematics(&q);
                let p = [pose[(0, 3)], pose[(1, 3)], pose[(2, 3)]];
                if !workspace.contains(p) {
                    return Err(format!(
                        "the tool reaches ({:.3}, {:.3}, {:.3}) m at t = {t:.2} s, outside the box from {:?} to {:?} m",
                        p[0], p[1], p[2], workspace.lower, workspace.upper
                    ));
                }
                if let Some(frames) = &self.links {
                    let origins = frames.origins(q.as_slice());
                    for &body in &frames.bounded {
                        let Some(&p) = origins.get(body.wrapping_sub(1)) else {
                            continue;
                        };
                        if !workspace.contains(p) {
                            let name = frames.joints.get(body - 1).map_or("", |j| j.name.as_str());
                            return Err(format!(
                                "link {body} ({name})'s origin reaches ({:.3}, {:.3}, {:.3}) m at t = {t:.2} s, outside the box from {:?} to {:?} m",
                                p[0], p[1], p[2], workspace.lower, workspace.upper
                            ));
                        }
                    }
                }
            }
            let tau = model.inverse_dynamics(&q, &qd, &qdd);
            if let Some(j) = (0..N).find(|&j| tau[j].is_nan() || tau[j].abs() > self.effort[j]) {
                return Err(format!(
                    "joint {} needs {:.3} at t = {t:.2} s (limit {:.3})",
                    j + 1,
                    tau[j],
                    self.effort[j]
                ));
            }
        }
        Ok(())
    }
}
