//! A robot whose joint count is a run-time value, whichever way it came
//! in: [`DynRobot`], implemented by a loaded [`Robot`] and by a compiled-in
//! (generated) model wrapped in [`CompiledIn`], and [`DynBatched`] with its
//! batch forms. What a caller that names robots at run time holds: the
//! CLI's `eval` a `DynRobot`, the Python package a `DynBatched`.
//!
//! ```text
//! DynRobot::evaluate(function, [q, qd, qdd | tau], out)
//!   out   the parts of Function::parts one after the other, each laid out
//!         as its Part says (the tool pose row by row, the rest column by
//!         column); row_major() reorders them row by row
//! ```

use crate::error::Error;
use crate::robot::{check_arguments, Robot};
use nalgebra::SVector;
use projdyn::batch::Batched;
use projdyn::friction::JointFriction;
use projdyn::parameters::LinearInParameters;
use projdyn::payload::CarriesPayload;
use projdyn_codegen::functions::{Function, Part};

/// A robot's constants and every generated function, on slices.
pub trait DynRobot: Send + Sync {
    /// The robot's name.
    fn name(&self) -> &str;
    /// Degrees of freedom.
    fn dof(&self) -> usize;
    /// Joint names, base to tip.
    fn joint_names(&self) -> Vec<String>;
    /// (lower, upper) per joint (rad or m), infinite where none is given.
    fn position_limits(&self) -> Vec<(f64, f64)>;
    /// Speed limits (rad/s or m/s), infinite where none is given.
    fn velocity_limits(&self) -> Vec<f64>;
    /// Torque or force limits (N m or N), infinite where none is given.
    fn effort_limits(&self) -> Vec<f64>;
    /// Each joint's friction parameters.
    fn friction_parameters(&self) -> Vec<JointFriction>;
    /// Gravity in the base frame (m/s^2).
    fn gravity_acceleration(&self) -> [f64; 3];
    /// Names of the standard parameters, 14 per joint.
    fn standard_parameter_names(&self) -> Vec<String>;
    /// The standard parameters of the robot file.
    fn standard_parameters(&self) -> Vec<f64>;
    /// Names of the base parameters.
    fn base_parameter_names(&self) -> Vec<String>;
    /// The base parameters of the robot file.
    fn base_parameters(&self) -> Vec<f64>;
    /// Each base parameter as (standard index, coefficient) terms.
    fn base_parameter_combinations(&self) -> Vec<Vec<(usize, f64)>>;
    /// The parts of `function`'s result for this robot.
    fn parts(&self, function: Function) -> Vec<Part>;
    /// Evaluates `function` at `arguments` into `out` (the module's layout).
    ///
    /// # Errors
    /// A wrong argument count or length, a wrong `out` length, a function
    /// a loaded robot was loaded without.
    fn evaluate(
        &self,
        function: Function,
        arguments: &[&[f64]],
        out: &mut [f64],
    ) -> Result<(), Error>;
}

/// A [`DynRobot`] with the batch forms. Apart from `DynRobot`, so that a
/// caller that evaluates one state at a time (the CLI's `eval`) holds a
/// compiled-in robot without compiling its batch forms, which are compiled
/// where they are called (docs/generator.md).
pub trait DynBatched: DynRobot {
    /// Evaluates `function` at the states of `arguments` (each the states'
    /// entries state after state) into `out` (their results state after
    /// state) through the robot's batch form of it, on SIMD lanes (four
    /// states a pass, bundled or loaded). `None`
    /// where it has none, or where the lengths do not fit: the caller loops
    /// over [`DynRobot::evaluate`], which says why.
    fn evaluate_batch(
        &self,
        function: Function,
        arguments: &[&[f64]],
        out: &mut [f64],
    ) -> Option<()>;
}

/// Copies `entries` (as `parts` lay them out) into `out` (as many
/// entries), every part row by row: the order of a C array of the part's
/// shape.
pub fn row_major(parts: &[Part], entries: &[f64], out: &mut [f64]) {
    let (mut from, mut to) = (entries, out);
    for part in parts {
        let len = part.len().min(from.len()).min(to.len());
        let (mine, others) = from.split_at(len);
        let (target, rest) = std::mem::take(&mut to).split_at_mut(len);
        (from, to) = (others, rest);
        if part.row_major || part.cols == 1 || part.rows == 1 {
            target.copy_from_slice(mine);
        } else {
            for (k, slot) in target.iter_mut().enumerate() {
                let (r, c) = (k / part.cols, k % part.cols);
                *slot = mine.get(c * part.rows + r).copied().unwrap_or(f64::NAN);
            }
        }
    }
}

impl DynBatched for Robot {
    fn evaluate_batch(
        &self,
        function: Function,
        arguments: &[&[f64]],
        out: &mut [f64],
    ) -> Option<()> {
        Robot::evaluate_batch(self, function, arguments, out).ok()
    }
}

impl DynRobot for Robot {
    fn name(&self) -> &str {
        Robot::name(self)
    }
    fn dof(&self) -> usize {
        Robot::dof(self)
    }
    fn joint_names(&self) -> Vec<String> {
        Robot::joint_names(self).to_vec()
    }
    fn position_limits(&self) -> Vec<(f64, f64)> {
        Robot::position_limits(self)
    }
    fn velocity_limits(&self) -> Vec<f64> {
        Robot::velocity_limits(self)
    }
    fn effort_limits(&self) -> Vec<f64> {
        Robot::effort_limits(self)
    }
    fn friction_parameters(&self) -> Vec<JointFriction> {
        Robot::friction_parameters(self).to_vec()
    }
    fn gravity_acceleration(&self) -> [f64; 3] {
        Robot::gravity_acceleration(self)
    }
    fn standard_parameter_names(&self) -> Vec<String> {
        Robot::standard_parameter_names(self).to_vec()
    }
    fn standard_parameters(&self) -> Vec<f64> {
        Robot::standard_parameters(self).to_vec()
    }
    fn base_parameter_names(&self) -> Vec<String> {
        Robot::base_parameter_names(self).to_vec()
    }
    fn base_parameters(&self) -> Vec<f64> {
        Robot::base_parameters(self).to_vec()
    }
    fn base_parameter_combinations(&self) -> Vec<Vec<(usize, f64)>> {
        Robot::base_parameter_combinations(self).to_vec()
    }
    fn parts(&self, function: Function) -> Vec<Part> {
        Robot::parts(self, function)
    }
    fn evaluate(
        &self,
        function: Function,
        arguments: &[&[f64]],
        out: &mut [f64],
    ) -> Result<(), Error> {
        Robot::evaluate(self, function, arguments, out)
    }
}

/// A compiled-in model (a generated robot's unit struct) as a [`DynRobot`]:
/// `N` joints, `P` standard and `B` base parameters, as its module's
/// `DOF`, `STANDARD_PARAMETER_COUNT` and `BASE_PARAMETER_COUNT`.
#[derive(Clone, Copy, Debug, Default)]
pub struct CompiledIn<M, const N: usize, const P: usize, const B: usize>(pub M);

impl<M, const N: usize, const P: usize, const B: usize> CompiledIn<M, N, P, B>
where
    M: LinearInParameters<N, P, B> + CarriesPayload<N>,
{
    /// `function` at `[a, b, c]` (the arguments in order, zeros past its
    /// own) into `out`, laid out as `Function::parts`; `None` if `out` has
    /// another length.
    fn write(
        &self,
        function: Function,
        [a, b, c]: [SVector<f64, N>; 3],
        out: &mut [f64],
    ) -> Option<()> {
        let m = &self.0;
        let pose = |p: nalgebra::Matrix4<f64>| p.transpose();
        match function {
            Function::ForwardKinematics => put(out, &[pose(m.forward_kinematics(&a)).as_slice()]),
            Function::Jacobian => put(out, &[m.jacobian(&a).as_slice()]),
            Function::JacobianDotQd => put(out, &[m.jacobian_dot_qd(&a, &b).as_slice()]),
            Function::MassMatrix => put(out, &[m.mass_matrix(&a).as_slice()]),
            Function::Coriolis => put(out, &[m.coriolis(&a, &b).as_slice()]),
            Function::Gravity => put(out, &[m.gravity(&a).as_slice()]),
            // Friction takes qd alone: its one argument is `a`.
            Function::Friction => put(out, &[m.friction(&a).as_slice()]),
            Function::Dynamics => put_dynamics(out, &m.dynamics(&a, &b)),
            Function::Kinematics => {
                let k = m.kinematics(&a, &b);
                put(
                    out,
                    &[
                        pose(k.pose).as_slice(),
                        k.jacobian.as_slice(),
                        k.jacobian_dot_qd.as_slice(),
                    ],
                )
            }
            Function::InverseDynamics => put(out, &[m.inverse_dynamics(&a, &b, &c).as_slice()]),
            Function::MassMatrixInverse => put(out, &[m.mass_matrix_inverse(&a).as_slice()]),
            Function::ForwardDynamics => put(out, &[m.forward_dynamics(&a, &b, &c).as_slice()]),
            Function::JacobianDerivative => put(out, &[m.jacobian_derivative(&a, &b).as_slice()]),
            Function::InverseDynamicsDerivatives => {
                let (x, y) = m.inverse_dynamics_derivatives(&a, &b, &c);
                put(out, &[x.as_slice(), y.as_slice()])
            }
            Function::ForwardDynamicsDerivatives => {
                let (x, y, z) = m.forward_dynamics_derivatives(&a, &b, &c);
                put(out, &[x.as_slice(), y.as_slice(), z.as_slice()])
            }
            Function::Regressor => put(out, &[m.regressor(&a, &b, &c).as_slice()]),
            Function::BaseRegressor => put(out, &[m.base_regressor(&a, &b, &c).as_slice()]),
            Function::PayloadRegressor => put(out, &[m.payload_regressor(&a, &b, &c).as_slice()]),
            // A function added to the table and not yet here: NaN, never a wrong number.
            _ => {
                out.fill(f64::NAN);
                Some(())
            }
        }
    }
}

/// Copies `parts` one after the other into `out`; `None` if their lengths
/// do not add up to its.
fn put(out: &mut [f64], parts: &[&[f64]]) -> Option<()> {
    let mut rest = out;
    for part in parts {
        let (mine, others) = std::mem::take(&mut rest).split_at_mut_checked(part.len())?;
        mine.copy_from_slice(part);
        rest = others;
    }
    rest.is_empty().then_some(())
}

/// `dynamics` at each state of `q`, `qd` through `model`'s batch form,
/// into `out` state after state as [`put_dynamics`] lays each out; `None`
/// where the lengths do not fit.
fn dynamics_batch<M: Batched<N>, const N: usize>(
    model: &M,
    q: &[[f64; N]],
    qd: &[[f64; N]],
    out: &mut [f64],
) -> Option<()> {
    let each = N * N + 3 * N;
    if out.len() != q.len() * each {
        return None;
    }
    let mut results = vec![projdyn::model::Dynamics::zeros(); q.len()];
    model.dynamics_batch(q, qd, &mut results).ok()?;
    for (result, slot) in results.iter().zip(out.chunks_exact_mut(each)) {
        put_dynamics(slot, result)?;
    }
    Some(())
}

/// One state's `dynamics` into `out` in [`DynRobot::evaluate`]'s layout:
/// M column by column, then b, g and friction; `None` if `out` has
/// another length.
fn put_dynamics<const N: usize>(out: &mut [f64], d: &projdyn::model::Dynamics<N>) -> Option<()> {
    put(
        out,
        &[
            d.mass_matrix.as_slice(),
            d.coriolis.as_slice(),
            d.gravity.as_slice(),
            d.friction.as_slice(),
        ],
    )
}

impl<M, const N: usize, const P: usize, const B: usize> DynBatched for CompiledIn<M, N, P, B>
where
    M: LinearInParameters<N, P, B> + CarriesPayload<N> + Batched<N> + Send + Sync,
{
    fn evaluate_batch(
        &self,
        function: Function,
        arguments: &[&[f64]],
        out: &mut [f64],
    ) -> Option<()> {
        type Form<M, const N: usize> = fn(
            &M,
            &[[f64; N]],
            &[[f64; N]],
            &[[f64; N]],
            &mut [[f64; N]],
        ) -> Result<(), projdyn::Error>;
        // The flat slices seen as states in place: no copy in. The batch
        // form checks that they hold as many states as each other.
        let states = arguments
            .iter()
            .map(|flat| match flat.as_chunks::<N>() {
                (states, []) => Some(states),
                _ => None,
            })
            .collect::<Option<Vec<_>>>()?;
        if function == Function::Dynamics {
            let [q, qd] = states[..] else { return None };
            return dynamics_batch(&self.0, q, qd, out);
        }
        let form: Form<M, N> = match function {
            Function::InverseDynamics => M::inverse_dynamics_batch,
            Function::ForwardDynamics => M::forward_dynamics_batch,
            _ => return None,
        };
        let [a, b, c] = states[..] else { return None };
        let (results, []) = out.as_chunks_mut::<N>() else {
            return None;
        };
        form(&self.0, a, b, c, results).ok()?;
        Some(())
    }
}

impl<M, const N: usize, const P: usize, const B: usize> DynRobot for CompiledIn<M, N, P, B>
where
    M: LinearInParameters<N, P, B> + CarriesPayload<N> + Send + Sync,
{
    fn name(&self) -> &str {
        self.0.name()
    }
    fn dof(&self) -> usize {
        N
    }
    fn joint_names(&self) -> Vec<String> {
        self.0.joint_names().map(str::to_string).to_vec()
    }
    fn position_limits(&self) -> Vec<(f64, f64)> {
        self.0.position_limits().to_vec()
    }
    fn velocity_limits(&self) -> Vec<f64> {
        self.0.velocity_limits().to_vec()
    }
    fn effort_limits(&self) -> Vec<f64> {
        self.0.effort_limits().to_vec()
    }
    fn friction_parameters(&self) -> Vec<JointFriction> {
        self.0.friction_parameters().to_vec()
    }
    fn gravity_acceleration(&self) -> [f64; 3] {
        self.0.gravity_acceleration().into()
    }
    fn standard_parameter_names(&self) -> Vec<String> {
        self.0
            .standard_parameter_names()
            .map(str::to_string)
            .to_vec()
    }
    fn standard_parameters(&self) -> Vec<f64> {
        self.0.standard_parameters().to_vec()
    }
    fn base_parameter_names(&self) -> Vec<String> {
        self.0.base_parameter_names().map(str::to_string).to_vec()
    }
    fn base_parameters(&self) -> Vec<f64> {
        self.0.base_parameters().to_vec()
    }
    fn base_parameter_combinations(&self) -> Vec<Vec<(usize, f64)>> {
        self.0
            .base_parameter_combinations()
            .map(<[(usize, f64)]>::to_vec)
            .to_vec()
    }
    fn parts(&self, function: Function) -> Vec<Part> {
        function.parts(N, P, B)
    }
    fn evaluate(
        &self,
        function: Function,
        arguments: &[&[f64]],
        out: &mut [f64],
    ) -> Result<(), Error> {
        check_arguments(function, N, arguments)?;
        let vector = |k: usize| {
            arguments
                .get(k)
                .map_or_else(SVector::zeros, |a| SVector::from_column_slice(a))
        };
        self.write(function, [vector(0), vector(1), vector(2)], out)
            .ok_or_else(|| Error::Length {
                what: "out",
                expected: function.parts(N, P, B).iter().map(Part::len).sum(),
                got: out.len(),
            })
    }
}
