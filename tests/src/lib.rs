//! Shared helpers of the workspace tests and benchmarks: seeded random
//! states, the bundled robots' parsed models, conversions to the numeric
//! reference's dynamic types.

use nalgebra::{DMatrix, DVector, SVector};

/// Robots generated for the tests alone (`tests/fixtures/`), not bundled.
pub mod fixtures {
    include!(concat!(env!("OUT_DIR"), "/fixtures.rs"));
}
use projdyn_codegen::chain::{Chain, JointKind};
use projdyn_codegen::parse::Robot;
use std::path::PathBuf;

/// The workspace root.
pub fn workspace() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .map(PathBuf::from)
        .unwrap_or_default()
}

/// A fresh, empty folder for one test's files, `target/cli-scratch/<name>`
/// in the workspace: what an earlier run left there is removed first.
///
/// # Errors
/// The folder cannot be made.
pub fn scratch(name: &str) -> std::io::Result<PathBuf> {
    let dir = workspace().join("target").join("cli-scratch").join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir)?;
    Ok(dir)
}

/// Reads a bundled robot's chain by its workspace-relative path (`robots/arm.yaml`).
///
/// # Panics
/// If the file does not parse; the bundled robots always do.
pub fn load(relative: &str) -> Chain {
    match projdyn_codegen::parse::load_chain(&workspace().join(relative), relative, None) {
        Ok(loaded) => loaded.chain,
        Err(e) => unreachable!("bundled robot does not parse: {e}"),
    }
}

/// A bundled robot (or fixture) generated from its workspace-relative path,
/// once per test binary: the tests that read its source or its operation
/// counts share one generation.
///
/// # Panics
/// If the file does not generate; the bundled robots always do.
pub fn generated(relative: &str) -> &'static projdyn_codegen::Generated {
    use std::collections::HashMap;
    use std::sync::{Mutex, OnceLock};
    static CACHE: OnceLock<Mutex<HashMap<String, &'static projdyn_codegen::Generated>>> =
        OnceLock::new();
    let cache = CACHE.get_or_init(Mutex::default);
    let mut cache = cache
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner);
    if let Some(generated) = cache.get(relative) {
        return generated;
    }
    let options = projdyn_codegen::Options::default();
    let generated =
        match projdyn_codegen::generate_file(&workspace().join(relative), relative, &options) {
            Ok(generated) => Box::leak(Box::new(generated)),
            Err(e) => unreachable!("bundled robot does not generate: {e}"),
        };
    cache.insert(relative.to_string(), generated);
    generated
}

/// Parses a bundled DH-form robot's table (`robots/arm.yaml`), for tests of
/// the DH front end and of printed equations that name DH parameters.
///
/// # Panics
/// If the file does not parse as a DH table.
pub fn load_dh(relative: &str) -> Robot {
    match projdyn_codegen::parse::load_robot(&workspace().join(relative), relative) {
        Ok((robot, _)) => robot,
        Err(e) => unreachable!("bundled DH robot does not parse: {e}"),
    }
}

/// The tests' seeded generator: the runtime's one generator
/// ([`projdyn::sim::SplitMix64`]) with the joint-space draws the tests need.
#[derive(Clone, Debug)]
pub struct Rng(projdyn::sim::SplitMix64);

impl Rng {
    /// A generator from a seed.
    pub fn new(seed: u64) -> Self {
        Rng(projdyn::sim::SplitMix64(seed))
    }

    /// Uniform in [0, 1).
    pub fn unit(&mut self) -> f64 {
        self.0.unit()
    }

    /// A standard normal sample.
    pub fn gaussian(&mut self) -> f64 {
        self.0.gaussian()
    }

    /// Uniform in [lo, hi).
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0.uniform(lo, hi)
    }

    /// A joint-space vector: revolute in [-pi, pi], prismatic in [-0.3, 0.3] m, scaled.
    pub fn joint_vector<const N: usize>(&mut self, chain: &Chain, scale: f64) -> SVector<f64, N> {
        SVector::from_fn(|i, _| match chain.bodies[i].kind {
            JointKind::Revolute => {
                scale * self.uniform(-std::f64::consts::PI, std::f64::consts::PI)
            }
            JointKind::Prismatic => scale * self.uniform(-0.3, 0.3),
        })
    }

    /// `count` states of `chain` laid out as a batch takes them: one
    /// [`joint_vector`](Rng::joint_vector) per state and argument, argument
    /// `k` scaled by `scales[k]` (q, qd and qdd or tau).
    pub fn states<const N: usize>(
        &mut self,
        chain: &Chain,
        count: usize,
        scales: [f64; 3],
    ) -> [Vec<[f64; N]>; 3] {
        scales.map(|scale| {
            (0..count)
                .map(|_| self.joint_vector::<N>(chain, scale).into())
                .collect()
        })
    }
}

/// Byte-level mutations of a file's text, for the no-panic tests of the
/// front ends: 1 to 3 of a deleted range, a duplicated range, a range
/// replaced by junk (non-finite or huge numbers, quotes, brackets, keywords),
/// two bytes swapped.
pub fn mutate(text: &str, seed: u64) -> String {
    let mut rng = Rng::new(seed);
    let mut out = text.as_bytes().to_vec();
    let pick =
        |rng: &mut Rng, n: usize| ((rng.unit() * n as f64) as usize).min(n.saturating_sub(1));
    for _ in 0..1 + pick(&mut rng, 3) {
        let n = out.len();
        if n == 0 {
            break;
        }
        let start = pick(&mut rng, n);
        let end = (start + 1 + pick(&mut rng, 40)).min(n);
        match pick(&mut rng, 4) {
            0 => {
                out.drain(start..end);
            }
            1 => {
                let copy = out[start..end].to_vec();
                out.splice(start..start, copy);
            }
            2 => {
                const JUNK: [&[u8]; 14] = [
                    b"nan",
                    b"-1e400",
                    b"1e308",
                    b"-0.5",
                    b" ",
                    b"\"",
                    b"<",
                    b"0 0",
                    b"floating",
                    b"&amp;",
                    b"[[[[",
                    b"}",
                    b"pi/0",
                    b"\n  - ",
                ];
                let junk = JUNK[pick(&mut rng, JUNK.len())];
                out.splice(start..end, junk.iter().copied());
            }
            _ => out.swap(start, end - 1),
        }
    }
    String::from_utf8_lossy(&out).into_owned()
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

/// Every control law of the runtime, set up for one state with a reference
/// each: what the allocation test, the no-panic property and the control
/// benchmarks all run, so a new law is added to them in one place.
pub mod laws {
    use nalgebra::{SVector, Vector2};
    use projdyn::control::*;
    use projdyn::{ConstrainedDynamics, Error};

    /// The laws, in the order of [`NAMES`]; the last three are tool pose
    /// tasks (x, y and rotation about x and y) with a posture, which need
    /// five joints free of the constraint ([`Laws::applies`]).
    pub const NAMES: [&str; 11] = [
        "joint_motion",
        "joint_motion_passive",
        "joint_force",
        "joint_hybrid",
        "force_priority",
        "task_motion",
        "task_motion_passive",
        "task_hybrid",
        "task_pose_posture",
        "task_pose_posture_passive",
        "task_hybrid_pose_posture",
    ];

    /// The laws and their references.
    pub struct Laws<const N: usize, const K: usize> {
        motion: JointMotion<N>,
        motion_passive: JointMotion<N>,
        reference: JointReference<N>,
        force: JointForceReference<N>,
        hybrid: JointHybridReference<N>,
        priority: ForcePriority<N>,
        priority_reference: ForcePriorityReference<N>,
        task: TaskMotion<N, 2>,
        task_passive: TaskMotion<N, 2>,
        target: TaskReference<2>,
        task_force: TaskHybridReference<2, N, K>,
        pose: TaskMotion<N, 4>,
        pose_passive: TaskMotion<N, 4>,
        pose_target: TaskReference<4>,
        pose_force: TaskHybridReference<4, N, K>,
    }

    impl<const N: usize, const K: usize> Laws<N, K> {
        /// The laws at the state of `d`: joint `passive` unpowered where a law
        /// has passive joints, `q_d` the joint target, `x_d` the (x, y) tool target,
        /// the contact pushed with lambda = -0.3 on every constraint row.
        ///
        /// # Errors
        /// [`Error::Invalid`] for `passive >= N`.
        pub fn new(
            d: &ConstrainedDynamics<N, K>,
            passive: usize,
            q_d: SVector<f64, N>,
            x_d: Vector2<f64>,
        ) -> Result<Self, Error> {
            let gains = JointGains::uniform(15.0, 10.0);
            let under = Actuation::with_passive(&[passive])?;
            let gamma_d = d.constraint.Jc.transpose() * SVector::<f64, K>::repeat(-0.3);
            let reference = JointReference::hold(q_d);
            let task = TaskMotion {
                task: TaskSpace::axes([0, 1])?,
                gains: TaskGains::uniform(25.0, 10.0),
                actuation: Actuation::full(),
                posture: None,
            };
            let target = TaskReference::hold(x_d);
            let pose = TaskMotion {
                task: TaskSpace::axes([0, 1, 3, 4])?,
                gains: TaskGains::uniform(25.0, 10.0),
                actuation: Actuation::full(),
                posture: Some(Posture::hold(q_d, 16.0, 8.0)),
            };
            // The tool's orientation turned 0.1 rad about x and y.
            let tilt = nalgebra::Rotation3::from_scaled_axis(nalgebra::Vector3::new(0.1, 0.1, 0.0));
            let pose_target = TaskReference::hold(SVector::from([x_d.x, x_d.y, 0.0, 0.0]))
                .with_orientation(tilt.matrix() * d.tool.rotation());
            Ok(Laws {
                motion: JointMotion {
                    gains,
                    actuation: Actuation::full(),
                },
                motion_passive: JointMotion {
                    gains,
                    actuation: under,
                },
                reference,
                force: JointForceReference {
                    Gamma_d: gamma_d,
                    Gamma_c_hat: gamma_d * 0.9,
                    Gamma_par: SVector::zeros(),
                },
                hybrid: JointHybridReference {
                    motion: reference,
                    Gamma_d: gamma_d,
                    Gamma_c_hat: gamma_d * 0.9,
                },
                priority: ForcePriority::new(0.7, under),
                priority_reference: ForcePriorityReference {
                    Gamma_d: gamma_d,
                    Gamma_c_hat: gamma_d,
                    Gamma_free: SVector::zeros(),
                },
                task,
                task_passive: TaskMotion {
                    actuation: under,
                    posture: None,
                    ..task
                },
                target,
                task_force: TaskHybridReference {
                    motion: target,
                    F_d: SVector::repeat(-0.3),
                    Gamma_c_hat: gamma_d,
                },
                pose,
                pose_passive: TaskMotion {
                    actuation: under,
                    ..pose
                },
                pose_target,
                pose_force: TaskHybridReference {
                    motion: pose_target,
                    F_d: SVector::repeat(-0.3),
                    Gamma_c_hat: gamma_d,
                },
            })
        }

        /// Whether law `NAMES[which]` is meant for an `N`-joint robot under
        /// `K` rows: the pose tasks need m = 4 <= n - k.
        pub fn applies(which: usize) -> bool {
            which < 8 || N >= 4 + K
        }

        /// The torque of law `NAMES[which]` at the state of `d`.
        pub fn compute(
            &self,
            which: usize,
            d: &ConstrainedDynamics<N, K>,
        ) -> Result<SVector<f64, N>, Error> {
            match which {
                0 => self.motion.compute(d, &self.reference),
                1 => self.motion_passive.compute(d, &self.reference),
                2 => JointForce { G_f: 0.7 }.compute(d, &self.force),
                3 => JointHybrid {
                    motion: self.motion_passive,
                    G_f: 0.7,
                }
                .compute(d, &self.hybrid),
                4 => self.priority.compute(d, &self.priority_reference),
                5 => self.task.compute(d, &self.target),
                6 => self.task_passive.compute(d, &self.target),
                7 => TaskHybrid {
                    motion: self.task,
                    K_f: 0.8,
                }
                .compute(d, &self.task_force),
                8 => self.pose.compute(d, &self.pose_target),
                9 => self.pose_passive.compute(d, &self.pose_target),
                _ => TaskHybrid {
                    motion: self.pose,
                    K_f: 0.8,
                }
                .compute(d, &self.pose_force),
            }
        }
    }
}

/// Random general serial chains, for property tests and the scaling benchmark.
pub mod chains {
    use super::Rng;
    use nalgebra::{Matrix3, Rotation3, Unit, Vector3};
    use projdyn_codegen::chain::{
        Actuator, Body, Chain, Friction, Inertia, Limits, Origin, Placement,
    };
    use projdyn_codegen::parse::{
        dh::chain_from_dh, Convention, DhRow, Joint, JointKind, Link, Robot,
    };
    use std::f64::consts::FRAC_PI_2;

    fn random_angle(rng: &mut Rng) -> f64 {
        // Half the angles are exact multiples of pi/2, to exercise the folding.
        if rng.unit() < 0.5 {
            FRAC_PI_2 * (rng.uniform(-2.0, 2.99).floor())
        } else {
            rng.uniform(-3.1, 3.1)
        }
    }

    fn random_row(rng: &mut Rng) -> DhRow {
        DhRow {
            a: if rng.unit() < 0.4 {
                0.0
            } else {
                rng.uniform(-0.5, 0.5)
            },
            alpha: random_angle(rng),
            d: if rng.unit() < 0.4 {
                0.0
            } else {
                rng.uniform(-0.5, 0.5)
            },
            theta: if rng.unit() < 0.5 {
                0.0
            } else {
                random_angle(rng)
            },
        }
    }

    fn random_inertia(rng: &mut Rng) -> [[f64; 3]; 3] {
        let a = Matrix3::from_fn(|_, _| rng.uniform(-0.3, 0.3));
        let i = a * a.transpose() + Matrix3::identity() * 1e-3;
        [0, 1, 2].map(|r| [0, 1, 2].map(|c| i[(r, c)]))
    }

    /// A random robot of `n` joints from a seed.
    pub fn random_robot(seed: u64, n: usize) -> Robot {
        let mut rng = Rng::new(seed);
        // Their own stream, so the tables are those of the seeds before actuators existed.
        let mut actuators = Rng::new(seed ^ 0xac7_u64);
        let convention = if rng.unit() < 0.5 {
            Convention::Modified
        } else {
            Convention::Standard
        };
        let joints = (0..n)
            .map(|i| Joint {
                name: format!("j{}", i + 1),
                kind: if rng.unit() < 0.25 {
                    JointKind::Prismatic
                } else {
                    JointKind::Revolute
                },
                dh: random_row(&mut rng),
                limits: None,
                link: Link {
                    mass: rng.uniform(0.0, 5.0),
                    com: [0, 1, 2].map(|_| rng.uniform(-0.3, 0.3)),
                    inertia: random_inertia(&mut rng),
                    known_triangle_violation: false,
                },
                actuator: random_actuator(&mut actuators),
            })
            .collect();
        let tool = (rng.unit() < 0.7).then(|| random_row(&mut rng));
        let gravity = [0, 1, 2].map(|_| rng.uniform(-10.0, 10.0));
        Robot {
            name: "random".into(),
            description: String::new(),
            convention,
            gravity,
            joints,
            tool,
        }
    }

    /// Armature and friction on about half the joints, zero on the others.
    fn random_actuator(rng: &mut Rng) -> Actuator {
        if rng.unit() < 0.5 {
            return Actuator::default();
        }
        Actuator {
            armature: rng.uniform(0.0, 0.5),
            friction: Friction {
                viscous: rng.uniform(0.0, 1.0),
                coulomb: rng.uniform(0.0, 1.0),
                offset: rng.uniform(-0.5, 0.5),
            },
        }
    }

    /// A random rotation: about a random axis by a random angle, or a
    /// multiple of a quarter turn about a coordinate axis.
    fn random_rotation(rng: &mut Rng) -> [[f64; 3]; 3] {
        let axis = Vector3::from_fn(|_, _| rng.uniform(-1.0, 1.0));
        let r = Rotation3::from_axis_angle(&Unit::new_normalize(axis), rng.uniform(-3.1, 3.1));
        [0, 1, 2].map(|i| [0, 1, 2].map(|j| r[(i, j)]))
    }

    fn random_axis(rng: &mut Rng) -> [f64; 3] {
        if rng.unit() < 0.4 {
            let mut axis = [0.0; 3];
            axis[(rng.unit() * 3.0) as usize % 3] = if rng.unit() < 0.5 { 1.0 } else { -1.0 };
            return axis;
        }
        let v = Vector3::from_fn(|_, _| rng.uniform(-1.0, 1.0)).normalize();
        [v.x, v.y, v.z]
    }

    fn random_placement(rng: &mut Rng) -> Placement {
        Placement {
            rotation: if rng.unit() < 0.3 {
                Placement::IDENTITY.rotation
            } else {
                random_rotation(rng)
            },
            translation: [0, 1, 2].map(|_| rng.uniform(-0.4, 0.4)),
        }
    }

    /// A random chain in the general form a URDF gives: any placement, any
    /// unit axis, armature and friction on some joints.
    pub fn random_chain(seed: u64, n: usize) -> Chain {
        let mut rng = Rng::new(seed);
        let bodies = (0..n)
            .map(|i| Body {
                name: format!("j{}", i + 1),
                kind: if rng.unit() < 0.25 {
                    JointKind::Prismatic
                } else {
                    JointKind::Revolute
                },
                placement: random_placement(&mut rng),
                axis: random_axis(&mut rng),
                inertia: Inertia {
                    mass: rng.uniform(0.0, 5.0),
                    com: [0, 1, 2].map(|_| rng.uniform(-0.3, 0.3)),
                    about_com: random_inertia(&mut rng),
                },
                actuator: random_actuator(&mut rng),
                limits: Limits::default(),
            })
            .collect();
        Chain {
            name: "random".into(),
            description: String::new(),
            source: "random".into(),
            origin: Origin::Urdf {
                file: "random".into(),
                tip: "tip".into(),
            },
            bodies,
            tool: random_placement(&mut rng),
            gravity: [0, 1, 2].map(|_| rng.uniform(-10.0, 10.0)),
        }
    }

    /// The chain of [`random_robot`].
    pub fn random_dh_chain(seed: u64, n: usize) -> Chain {
        chain_from_dh(&random_robot(seed, n), "random")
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
    rng: &mut Rng,
    samples: usize,
    rate: f64,
) -> Vec<State<N>> {
    let w = std::f64::consts::TAU * 0.25;
    let coefficients: Vec<[(f64, f64); 5]> = (0..N)
        .map(|_| {
            std::array::from_fn(|_| {
                (
                    amplitude * (rng.unit() - 0.5),
                    std::f64::consts::TAU * rng.unit(),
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
