//! A robot loaded at run time: its file parsed, its functions derived from
//! the same expression graph as the generated modules, and compiled to
//! machine code in memory, all at load.

use crate::code::{Code, Compiled, MAX_PARTS};
use crate::compile::{compile, Compilation};
use crate::error::Error;
use nalgebra::DMatrix;
use projdyn::friction::JointFriction;
use projdyn_codegen::chain::Chain;
use projdyn_codegen::derive::base::BaseParameters;
use projdyn_codegen::derive::regressor::with_standard_parameters;
use projdyn_codegen::derive::{derive_only, Stages};
use projdyn_codegen::functions::{Function, Part};
use projdyn_codegen::parse::{load_chain, Warning};
use std::path::Path;

/// How a part is named in a length error.
const PART_NAMES: [&str; 4] = ["part 1", "part 2", "part 3", "part 4"];

/// The most joints a loaded robot may have: the generator's own bound.
pub const MAX_DOF: usize = projdyn_codegen::chain::MAX_JOINTS;

/// How to load a robot file.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct LoadOptions {
    /// The tip link of a `.urdf` file given directly (robot YAML names its own).
    pub tip: Option<String>,
    /// Refuse the file if it raises a warning (an inertia breaking the
    /// triangle inequality, a CAD placeholder inertia).
    pub strict: bool,
    /// The functions to compile; empty: every function.
    pub functions: Vec<Function>,
    /// Also compile the batch forms of inverse and forward dynamics and of
    /// `dynamics` (four states a call, [`Robot::evaluate_batch`]), for a caller with many
    /// states at once (the Python package); off, a load compiles less.
    pub batches: bool,
}

/// A robot loaded from its file at run time, with every function the
/// generator emits compiled in memory.
///
/// ```
/// use projdyn_codegen::functions::Function;
/// use projdyn_jit::{LoadOptions, Robot};
/// let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../robots/planar_2r.yaml");
/// let robot = Robot::load(path.as_ref(), "planar_2r.yaml", &LoadOptions::default())?;
/// let q = [0.3, -0.2];
/// let mut tau = [0.0; 2];
/// robot.evaluate(Function::InverseDynamics, &[&q, &[0.0; 2], &[0.0; 2]], &mut tau)?;
/// let g = robot.matrices(Function::Gravity, &[&q])?;
/// assert!((tau[0] - g[0][0]).abs() < 1e-12);
/// # Ok::<(), projdyn_jit::Error>(())
/// ```
#[derive(Debug)]
pub struct Robot {
    chain: Chain,
    joint_names: Vec<String>,
    friction: Vec<JointFriction>,
    standard_parameter_names: Vec<String>,
    standard_parameters: Vec<f64>,
    base_parameter_names: Vec<String>,
    base: BaseParameters,
    warnings: Vec<Warning>,
    /// Each function's code by [`Function::index`]. Declared before the
    /// code: fields drop in order, so every function pointer is gone
    /// before the memory it points into is freed.
    functions: Vec<Option<Compiled>>,
    /// Each batch form's code, likewise (`compile::BATCHED`).
    batches: Vec<Option<Compiled>>,
    report: Compilation,
    /// Held for its `Drop`, which frees the compiled code.
    _code: Code,
}

/// States a batch call lays out at a time (`Robot::evaluate_batch`).
const BLOCK: usize = 64;

/// Whether `name` (as a user wrote it, `path` where it resolves) names a
/// robot file rather than a bundled robot: it has a folder or a robot
/// file's extension (`.yaml`, `.yml`, `.urdf`), or is a file that exists.
/// The rule the CLI and the scenario runner share.
pub fn names_a_robot_file(name: &str, path: &Path) -> bool {
    name.contains('/')
        || name.contains(std::path::MAIN_SEPARATOR)
        || Path::new(name)
            .extension()
            .is_some_and(|e| e == "yaml" || e == "yml" || e == "urdf")
        || path.is_file()
}

/// Why `tip` does not belong with the robot file at `path`, if it does not
/// (a tip is for a `.urdf` file: it chooses where the chain ends; one given
/// with robot YAML would be ignored).
pub fn tip_refusal(path: &Path, tip: Option<&str>) -> Option<&'static str> {
    let urdf = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("urdf"));
    (tip.is_some() && !urdf).then_some("robot YAML names its own tip (`tip:` in its URDF form)")
}

impl Robot {
    /// Loads a robot file (robot YAML of either form, or a `.urdf` with
    /// `options.tip`) and compiles its functions. `display` names the file
    /// in messages.
    ///
    /// # Errors
    /// Any problem with the file, as the generator reports it (file,
    /// line:col, joint, field); with `strict`, its first warning; a chain
    /// whose numbers overflow f64; a failure of the compiler.
    pub fn load(path: &Path, display: &str, options: &LoadOptions) -> Result<Robot, Error> {
        let loaded = load_chain(path, display, options.tip.as_deref())?;
        if options.strict {
            if let Some(warning) = loaded.warnings.first() {
                return Err(Error::Robot(warning.clone().into()));
            }
        }
        let mut robot = Robot::from_chain(loaded.chain, options)?;
        robot.warnings = loaded.warnings;
        Ok(robot)
    }

    /// Compiles the functions of a chain (built by a front end, or in code).
    ///
    /// # Errors
    /// A chain `projdyn_codegen::chain::check::check` refuses, one whose
    /// numbers overflow f64, or a failure of the compiler.
    pub fn from_chain(chain: Chain, options: &LoadOptions) -> Result<Robot, Error> {
        projdyn_codegen::chain::check::check(&chain)?;
        Robot::build(chain, options)
    }

    /// A checked chain's functions compiled.
    fn build(chain: Chain, options: &LoadOptions) -> Result<Robot, Error> {
        let wanted: Vec<Function> = if options.functions.is_empty() {
            Function::ALL.to_vec()
        } else {
            options.functions.clone()
        };
        // The parameter constants come from the parameters stage, which is
        // built even when no regressor is asked for. The regressors keep
        // their columns: loaded on lanes, the Panda's payload regressor ran
        // 1.2x slower than in columns (BENCHMARKS.md), and deriving their
        // lanes took 13 of the Panda's 86 ms.
        let stages = Stages {
            regressor_lanes: false,
            ..wanted.iter().fold(
                Stages {
                    parameters: true,
                    ..Stages::NONE
                },
                |s, f| s.union(f.stages()),
            )
        };
        let derivation = derive_only(&chain, stages);
        let parameters = derivation.outputs.parameters.as_ref();
        let standard_parameters = parameters.map(|p| p.standard.clone()).unwrap_or_default();
        let standard_parameter_names =
            projdyn_codegen::derive::regressor::standard_parameter_names(chain.dof());
        let base = parameters.map_or(
            BaseParameters {
                columns: vec![],
                combinations: vec![],
                values: vec![],
                by_rules: true,
            },
            |p| p.base.clone(),
        );
        let base_parameter_names = base.names(&standard_parameter_names);
        let (code, compiled, batched, report) =
            compile(&chain, &derivation, &wanted, options.batches)?;
        let by_index = |compiled: Vec<(Function, Compiled)>| {
            let mut all: Vec<Option<Compiled>> = Function::ALL.iter().map(|_| None).collect();
            for (function, code) in compiled {
                all[function.index()] = Some(code);
            }
            all
        };
        let (functions, batches) = (by_index(compiled), by_index(batched));
        Ok(Robot {
            joint_names: chain.bodies.iter().map(|b| b.name.clone()).collect(),
            friction: chain
                .bodies
                .iter()
                .map(|b| {
                    let f = &b.actuator.friction;
                    JointFriction::new(f.viscous, f.coulomb, f.offset)
                })
                .collect(),
            chain,
            standard_parameter_names,
            standard_parameters,
            base_parameter_names,
            base,
            warnings: Vec::new(),
            functions,
            batches,
            report,
            _code: code,
        })
    }

    /// This robot with other standard parameters (14 per joint, in
    /// [`Robot::standard_parameter_names`] order): same kinematics, same
    /// functions compiled, the dynamics of `standard`. How a controller's
    /// model is made to differ from the plant (perturbed, or identified).
    ///
    /// # Errors
    /// [`Error::Parameters`] for a wrong count, a non-finite value or a
    /// first moment on a massless body; as [`Robot::from_chain`].
    pub fn reparameterized(&self, standard: &[f64]) -> Result<Robot, Error> {
        let chain = with_standard_parameters(&self.chain, standard).map_err(Error::Parameters)?;
        let functions = Function::ALL
            .iter()
            .copied()
            .filter(|f| self.has(*f))
            .collect();
        let options = LoadOptions {
            functions,
            batches: self.batches.iter().any(Option::is_some),
            ..LoadOptions::default()
        };
        // An identified model's standard parameters need not be physical
        // (a base parameter's own one absorbs what the others leave): its
        // numbers are checked, not its masses and inertias.
        projdyn_codegen::chain::check::check_numbers(&chain)?;
        let mut robot = Robot::build(chain, &options)?;
        robot.warnings.clone_from(&self.warnings);
        Ok(robot)
    }

    /// This robot with the dynamics that base parameter values `base` give
    /// (in [`Robot::base_parameter_names`] order, as `projdyn identify`
    /// writes them): the parameters a fit cannot see keep the file's
    /// values, each base parameter's own one takes what makes its
    /// combination `base` ([`BaseParameters::standard_with`]). The
    /// dynamics are the identified model's exactly, its base parameters `base`.
    ///
    /// # Errors
    /// [`Error::Length`] for a wrong count; as [`Robot::reparameterized`].
    pub fn with_base_parameters(&self, base: &[f64]) -> Result<Robot, Error> {
        if base.len() != self.base.values.len() {
            return Err(Error::Length {
                what: "base parameters",
                expected: self.base.values.len(),
                got: base.len(),
            });
        }
        self.reparameterized(&self.base.standard_with(base, &self.standard_parameters))
    }

    /// This robot written back as robot files
    /// ([`projdyn_codegen::chain::write`]): the robot YAML, named `name`
    /// with `header` (comment lines) first, and the URDF it names,
    /// `urdf_name`, to be put beside it. Both front ends read them back as
    /// this robot's chain, its parameters included.
    pub fn robot_files(&self, name: &str, header: &str, urdf_name: &str) -> (String, String) {
        projdyn_codegen::chain::write::robot_files(&self.chain, name, header, urdf_name)
    }

    /// The robot's name (its file's `name`, or the URDF's robot name).
    pub fn name(&self) -> &str {
        &self.chain.name
    }

    /// Degrees of freedom.
    pub fn dof(&self) -> usize {
        self.chain.dof()
    }

    /// The chain it was compiled from.
    pub fn chain(&self) -> &Chain {
        &self.chain
    }

    /// Joint names, base to tip.
    pub fn joint_names(&self) -> &[String] {
        &self.joint_names
    }

    /// Position limits (lower, upper) per joint, rad or m; infinite where none is given.
    pub fn position_limits(&self) -> Vec<(f64, f64)> {
        self.chain
            .bodies
            .iter()
            .map(|b| {
                let l = &b.limits;
                (
                    l.lower.unwrap_or(f64::NEG_INFINITY),
                    l.upper.unwrap_or(f64::INFINITY),
                )
            })
            .collect()
    }

    /// Speed limits per joint (rad/s or m/s); infinite where none is given.
    pub fn velocity_limits(&self) -> Vec<f64> {
        let limit = |b: &projdyn_codegen::chain::Body| b.limits.velocity.unwrap_or(f64::INFINITY);
        self.chain.bodies.iter().map(limit).collect()
    }

    /// Torque or force limits per joint (N m or N); infinite where none is given.
    pub fn effort_limits(&self) -> Vec<f64> {
        let limit = |b: &projdyn_codegen::chain::Body| b.limits.effort.unwrap_or(f64::INFINITY);
        self.chain.bodies.iter().map(limit).collect()
    }

    /// Each joint's friction parameters.
    pub fn friction_parameters(&self) -> &[JointFriction] {
        &self.friction
    }

    /// Gravity in the base frame (m/s^2).
    pub fn gravity_acceleration(&self) -> [f64; 3] {
        self.chain.gravity
    }

    /// Names of the standard parameters, 14 per joint (`projdyn::parameters`).
    pub fn standard_parameter_names(&self) -> &[String] {
        &self.standard_parameter_names
    }

    /// The standard parameters of the robot file.
    pub fn standard_parameters(&self) -> &[f64] {
        &self.standard_parameters
    }

    /// Names of the base parameters (`R`: others regrouped into it).
    pub fn base_parameter_names(&self) -> &[String] {
        &self.base_parameter_names
    }

    /// The base parameters of the robot file.
    pub fn base_parameters(&self) -> &[f64] {
        &self.base.values
    }

    /// Each base parameter as (standard index, coefficient) terms, its own first.
    pub fn base_parameter_combinations(&self) -> &[Vec<(usize, f64)>] {
        &self.base.combinations
    }

    /// What the file raised that was allowed.
    pub fn warnings(&self) -> &[Warning] {
        &self.warnings
    }

    /// How long compiling took and how large each function came out.
    pub fn compilation(&self) -> &Compilation {
        &self.report
    }

    /// Whether `function` was compiled.
    pub fn has(&self, function: Function) -> bool {
        self.compiled(function).is_some()
    }

    /// The parts of `function`'s result for this robot.
    pub fn parts(&self, function: Function) -> Vec<Part> {
        function.parts(
            self.dof(),
            self.standard_parameters.len(),
            self.base.values.len(),
        )
    }

    /// Entries of `function`'s result: the sum of its parts'.
    pub fn output_len(&self, function: Function) -> usize {
        self.parts(function).iter().map(Part::len).sum()
    }

    /// The compiled code of `function`, if it was compiled.
    pub(crate) fn compiled(&self, function: Function) -> Option<&Compiled> {
        self.functions.get(function.index())?.as_ref()
    }

    /// Evaluates `function` at `arguments` (one slice of `dof` entries per
    /// argument, in `function.arguments()` order), writing its result's
    /// parts one after the other into `out`, each column by column (the
    /// tool pose row by row), as [`Function::parts`] lays them out.
    ///
    /// # Errors
    /// A function not compiled; a wrong argument count or length, or a
    /// wrong `out` length (each named with the length expected).
    pub fn evaluate(
        &self,
        function: Function,
        arguments: &[&[f64]],
        out: &mut [f64],
    ) -> Result<(), Error> {
        let compiled = self.check(function, arguments)?;
        let expected: usize = compiled.part_lengths().iter().sum();
        if out.len() != expected {
            return Err(Error::Length {
                what: "out",
                expected,
                got: out.len(),
            });
        }
        let mut parts: [&mut [f64]; crate::code::MAX_PARTS] = Default::default();
        let mut rest = out;
        let count = compiled.part_lengths().len();
        for (slot, &length) in parts.iter_mut().zip(compiled.part_lengths()) {
            let (mine, others) = std::mem::take(&mut rest).split_at_mut(length);
            *slot = mine;
            rest = others;
        }
        self.call_parts(function, compiled, arguments, &mut parts[..count])
    }

    /// Evaluates `function` at many states through its batch form, four
    /// states a call on SIMD lanes (`inverse_dynamics`, `forward_dynamics`
    /// and `dynamics`, as a generated module's `*_batch` functions):
    /// `arguments` one slice per argument, the states' entries state after
    /// state (`count * dof` each), `out` their results state after state
    /// (`count * output_len`). Each state's result is [`Robot::evaluate`]'s
    /// to the last bit (the same operations, lane by lane); a last chunk of
    /// fewer than four states is filled up with its last state. Allocates
    /// two buffers a call, for 64 states laid out lane by lane and for one
    /// chunk's result.
    ///
    /// # Errors
    /// A function not compiled, or without a batch form (loaded without
    /// [`LoadOptions::batches`], or not one of the three); a wrong argument
    /// count; slices that are not `count` states of the lengths expected.
    pub fn evaluate_batch(
        &self,
        function: Function,
        arguments: &[&[f64]],
        out: &mut [f64],
    ) -> Result<(), Error> {
        let name = function.name();
        let compiled = match self.batches.get(function.index()) {
            Some(Some(compiled)) => compiled,
            _ if !self.has(function) => return Err(Error::NotCompiled { function: name }),
            _ => return Err(Error::NoBatch { function: name }),
        };
        let (n, len) = (self.dof(), self.output_len(function));
        let count = out.len() / len.max(1);
        if out.len() != count * len {
            return Err(Error::Length {
                what: "out",
                expected: count.max(1) * len,
                got: out.len(),
            });
        }
        check_arguments(function, count * n, arguments)?;
        let lanes = compiled.lanes();
        // The states of a block laid out lane by lane, then run chunk by
        // chunk: run as soon as laid out, each chunk's vector loads waited
        // for the scalar stores just made (store forwarding fails on a load
        // that spans two stores), and the batch was no faster than one state
        // a call.
        let chunk = lanes * n;
        let mut laid_out = vec![0.0; BLOCK * n * arguments.len()];
        let mut result = vec![0.0; lanes * len];
        for block in (0..count).step_by(BLOCK) {
            let states = BLOCK.min(count - block).div_ceil(lanes) * lanes;
            for (a, argument) in arguments.iter().enumerate() {
                let target = &mut laid_out[a * BLOCK * n..(a + 1) * BLOCK * n];
                for k in 0..states {
                    let s = (block + k).min(count - 1);
                    let (first, l) = (k / lanes * chunk, k % lanes);
                    for (i, &x) in argument[s * n..(s + 1) * n].iter().enumerate() {
                        target[first + i * lanes + l] = x;
                    }
                }
            }
            for first in (0..states).step_by(lanes) {
                let mut chunks: [&[f64]; 3] = [&[]; 3];
                for (a, slot) in chunks.iter_mut().enumerate().take(arguments.len()) {
                    let at = a * BLOCK * n + first / lanes * chunk;
                    *slot = &laid_out[at..at + chunk];
                }
                // Each part of the result lane by lane in its own stretch
                // of `result`, one after the other.
                let mut parts: [&mut [f64]; MAX_PARTS] = Default::default();
                let mut rest = result.as_mut_slice();
                for (slot, &length) in parts.iter_mut().zip(compiled.part_lengths()) {
                    let (mine, others) = std::mem::take(&mut rest).split_at_mut(lanes * length);
                    (*slot, rest) = (mine, others);
                }
                let used = compiled.part_lengths().len().min(MAX_PARTS);
                compiled
                    .call(&chunks[..arguments.len()], &mut parts[..used])
                    .ok_or(Error::Internal)?;
                // State l's entries, part after part: entry k of a part that
                // starts at `start` is at start + k * lanes + l.
                for l in 0..lanes.min(count - block - first) {
                    let s = block + first + l;
                    let mut entry = 0;
                    for &length in compiled.part_lengths() {
                        let start = lanes * entry;
                        for k in 0..length {
                            out[s * len + entry + k] = result[start + k * lanes + l];
                        }
                        entry += length;
                    }
                }
            }
        }
        Ok(())
    }

    /// [`Robot::evaluate`] with each part of the result in a slice of its
    /// own (`parts[k]` of `Function::parts(..)[k].len()` entries): what a
    /// caller with its own matrices passes, so nothing is copied.
    ///
    /// # Errors
    /// As [`Robot::evaluate`], with a part's length in place of `out`'s.
    pub fn evaluate_parts(
        &self,
        function: Function,
        arguments: &[&[f64]],
        parts: &mut [&mut [f64]],
    ) -> Result<(), Error> {
        let compiled = self.check(function, arguments)?;
        for (k, (part, &length)) in parts.iter().zip(compiled.part_lengths()).enumerate() {
            if part.len() != length {
                return Err(Error::Length {
                    what: PART_NAMES[k.min(PART_NAMES.len() - 1)],
                    expected: length,
                    got: part.len(),
                });
            }
        }
        if parts.len() != compiled.part_lengths().len() {
            return Err(Error::Arguments {
                function: function.name(),
                expected: compiled.part_lengths().len(),
                got: parts.len(),
            });
        }
        self.call_parts(function, compiled, arguments, parts)
    }

    /// The compiled function, its arguments checked.
    fn check(&self, function: Function, arguments: &[&[f64]]) -> Result<&Compiled, Error> {
        let compiled = self.compiled(function).ok_or(Error::NotCompiled {
            function: function.name(),
        })?;
        check_arguments(function, self.dof(), arguments)?;
        Ok(compiled)
    }

    /// Runs `compiled` (the code of `function`, its arguments checked) and
    /// finishes what the code leaves to Rust (the forward dynamics
    /// derivatives' products with M^-1).
    pub(crate) fn call_parts(
        &self,
        function: Function,
        compiled: &Compiled,
        arguments: &[&[f64]],
        parts: &mut [&mut [f64]],
    ) -> Result<(), Error> {
        compiled.call(arguments, parts).ok_or(Error::Internal)?;
        if function == Function::ForwardDynamicsDerivatives {
            // The parts are d tau at qdd = forward dynamics and M^-1: the
            // products -M^-1 d tau follow here, in place, column by column.
            let n = self.dof();
            let (dtau, inverse) = parts.split_at_mut(2);
            let inverse = &*inverse[0];
            let mut column = [0.0; MAX_DOF];
            for part in dtau.iter_mut() {
                for j in 0..n {
                    let tau_j = &mut part[j * n..(j + 1) * n];
                    for (i, c) in column.iter_mut().enumerate().take(n) {
                        *c = -(0..n).map(|k| inverse[k * n + i] * tau_j[k]).sum::<f64>();
                    }
                    tau_j.copy_from_slice(&column[..n]);
                }
            }
        }
        Ok(())
    }

    /// [`Robot::evaluate`] into nalgebra matrices, one per part (vectors as
    /// one column).
    ///
    /// # Errors
    /// As [`Robot::evaluate`].
    pub fn matrices(
        &self,
        function: Function,
        arguments: &[&[f64]],
    ) -> Result<Vec<DMatrix<f64>>, Error> {
        let mut out = vec![0.0; self.output_len(function)];
        self.evaluate(function, arguments, &mut out)?;
        let mut rest = out.as_slice();
        Ok(self
            .parts(function)
            .iter()
            .map(|part| {
                let (mine, others) = rest.split_at(part.len());
                rest = others;
                if part.row_major {
                    DMatrix::from_row_slice(part.rows, part.cols, mine)
                } else {
                    DMatrix::from_column_slice(part.rows, part.cols, mine)
                }
            })
            .collect())
    }
}

/// Ok when `arguments` are what `function` takes for a robot of `dof`
/// joints: one slice of `dof` entries per argument, in
/// `function.arguments()` order.
///
/// # Errors
/// [`Error::Arguments`] for another count, [`Error::Length`] naming the
/// argument of another length.
pub(crate) fn check_arguments(
    function: Function,
    dof: usize,
    arguments: &[&[f64]],
) -> Result<(), Error> {
    let names = function.arguments();
    if arguments.len() != names.len() {
        return Err(Error::Arguments {
            function: function.name(),
            expected: names.len(),
            got: arguments.len(),
        });
    }
    for (argument, name) in arguments.iter().zip(names) {
        if argument.len() != dof {
            return Err(Error::Length {
                what: name,
                expected: dof,
                got: argument.len(),
            });
        }
    }
    Ok(())
}
