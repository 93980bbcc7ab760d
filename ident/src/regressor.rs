//! What identification reads of a model: its base regressor, at a width
//! known at run time, so that a robot compiled in (`LinearInParameters`,
//! whose parameter counts are types) and a robot loaded at run time (whose
//! base parameter count is a number) are identified by the same code.

use nalgebra::SVector;
use projdyn::parameters::LinearInParameters;
use projdyn::payload::CarriesPayload;
use projdyn::RobotModel;

/// A model's base regressor Y_b (N x B), B known at run time.
pub trait BaseRegressor<const N: usize>: RobotModel<N> {
    /// The base parameters' names; B is their count.
    fn base_names(&self) -> Vec<String>;

    /// The base parameters of the model's own file.
    fn base_values(&self) -> Vec<f64>;

    /// The model file's standard parameters (14 per joint,
    /// [`projdyn::parameters`] order).
    fn standard_values(&self) -> Vec<f64>;

    /// Each base parameter as `(standard index, coefficient)` terms.
    fn base_combinations(&self) -> Vec<Vec<(usize, f64)>>;

    /// Y_b at (q, qd, qdd), written column by column into `out` (N B entries).
    fn fill_base_regressor(
        &self,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        qdd: &SVector<f64, N>,
        out: &mut [f64],
    );
}

/// A model whose payload regressor Y_p (N x 10, [`projdyn::payload`]) is
/// known: a payload on its tool can be fitted ([`crate::payload`]).
pub trait PayloadRegressor<const N: usize>: RobotModel<N> {
    /// Y_p at (q, qd, qdd), written column by column into `out` (10 N entries).
    fn fill_payload_regressor(
        &self,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        qdd: &SVector<f64, N>,
        out: &mut [f64],
    );
}

impl<R, const N: usize, const P: usize, const B: usize> PayloadRegressor<N> for Linear<'_, R, P, B>
where
    R: LinearInParameters<N, P, B> + CarriesPayload<N>,
{
    fn fill_payload_regressor(
        &self,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        qdd: &SVector<f64, N>,
        out: &mut [f64],
    ) {
        out.copy_from_slice(self.0.payload_regressor(q, qd, qdd).as_slice());
    }
}

impl<M, F, const N: usize> PayloadRegressor<N> for WithBase<M, F>
where
    M: CarriesPayload<N>,
{
    fn fill_payload_regressor(
        &self,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        qdd: &SVector<f64, N>,
        out: &mut [f64],
    ) {
        out.copy_from_slice(self.model.payload_regressor(q, qd, qdd).as_slice());
    }
}

/// A compiled-in model, its parameter counts as types, as a [`BaseRegressor`].
#[derive(Clone, Copy, Debug)]
pub struct Linear<'a, R, const P: usize, const B: usize>(pub &'a R);

/// `RobotModel<N>` for a wrapper whose field `$field` is the model.
macro_rules! robot_model_through {
    ($field:tt) => {
        fn name(&self) -> &str {
            self.$field.name()
        }
        fn joint_names(&self) -> [&str; N] {
            self.$field.joint_names()
        }
        fn forward_kinematics(&self, q: &SVector<f64, N>) -> nalgebra::Matrix4<f64> {
            self.$field.forward_kinematics(q)
        }
        fn jacobian(&self, q: &SVector<f64, N>) -> nalgebra::SMatrix<f64, 6, N> {
            self.$field.jacobian(q)
        }
        fn jacobian_dot_qd(
            &self,
            q: &SVector<f64, N>,
            qd: &SVector<f64, N>,
        ) -> nalgebra::Vector6<f64> {
            self.$field.jacobian_dot_qd(q, qd)
        }
        fn mass_matrix(&self, q: &SVector<f64, N>) -> nalgebra::SMatrix<f64, N, N> {
            self.$field.mass_matrix(q)
        }
        fn coriolis(&self, q: &SVector<f64, N>, qd: &SVector<f64, N>) -> SVector<f64, N> {
            self.$field.coriolis(q, qd)
        }
        fn gravity(&self, q: &SVector<f64, N>) -> SVector<f64, N> {
            self.$field.gravity(q)
        }
        fn friction(&self, qd: &SVector<f64, N>) -> SVector<f64, N> {
            self.$field.friction(qd)
        }
        fn friction_parameters(&self) -> [projdyn::friction::JointFriction; N] {
            self.$field.friction_parameters()
        }
        fn position_limits(&self) -> [(f64, f64); N] {
            self.$field.position_limits()
        }
        fn velocity_limits(&self) -> [f64; N] {
            self.$field.velocity_limits()
        }
        fn effort_limits(&self) -> [f64; N] {
            self.$field.effort_limits()
        }
        fn inverse_dynamics(
            &self,
            q: &SVector<f64, N>,
            qd: &SVector<f64, N>,
            qdd: &SVector<f64, N>,
        ) -> SVector<f64, N> {
            self.$field.inverse_dynamics(q, qd, qdd)
        }
    };
}

impl<R, const N: usize, const P: usize, const B: usize> RobotModel<N> for Linear<'_, R, P, B>
where
    R: LinearInParameters<N, P, B>,
{
    robot_model_through!(0);
}

/// A model with its base regressor given beside it: for a robot whose base
/// parameter count is known only at run time (one loaded from its file).
pub struct WithBase<M, F> {
    model: M,
    parameters: Parameters,
    fill: F,
}

/// A model's parameters as its file gives them, counts known at run time.
#[derive(Clone, Debug, PartialEq)]
pub struct Parameters {
    /// The base parameters' names.
    pub base_names: Vec<String>,
    /// The base parameters' values.
    pub base_values: Vec<f64>,
    /// The standard parameters' values (14 per joint).
    pub standard_values: Vec<f64>,
    /// Each base parameter as `(standard index, coefficient)` terms.
    pub combinations: Vec<Vec<(usize, f64)>>,
}

impl<M, F> WithBase<M, F> {
    /// `model` with its `parameters` and `fill(q, qd, qdd, out)` writing
    /// Y_b column by column.
    pub fn new(model: M, parameters: Parameters, fill: F) -> Self {
        WithBase {
            model,
            parameters,
            fill,
        }
    }
}

impl<M, F, const N: usize> RobotModel<N> for WithBase<M, F>
where
    M: RobotModel<N>,
{
    robot_model_through!(model);
}

impl<M, F, const N: usize> BaseRegressor<N> for WithBase<M, F>
where
    M: RobotModel<N>,
    F: Fn(&SVector<f64, N>, &SVector<f64, N>, &SVector<f64, N>, &mut [f64]),
{
    fn base_names(&self) -> Vec<String> {
        self.parameters.base_names.clone()
    }

    fn base_values(&self) -> Vec<f64> {
        self.parameters.base_values.clone()
    }

    fn standard_values(&self) -> Vec<f64> {
        self.parameters.standard_values.clone()
    }

    fn base_combinations(&self) -> Vec<Vec<(usize, f64)>> {
        self.parameters.combinations.clone()
    }

    fn fill_base_regressor(
        &self,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        qdd: &SVector<f64, N>,
        out: &mut [f64],
    ) {
        (self.fill)(q, qd, qdd, out);
    }
}

impl<R, const N: usize, const P: usize, const B: usize> BaseRegressor<N> for Linear<'_, R, P, B>
where
    R: LinearInParameters<N, P, B>,
{
    fn base_names(&self) -> Vec<String> {
        self.0
            .base_parameter_names()
            .iter()
            .map(|n| n.to_string())
            .collect()
    }

    fn base_values(&self) -> Vec<f64> {
        self.0.base_parameters().to_vec()
    }

    fn standard_values(&self) -> Vec<f64> {
        self.0.standard_parameters().to_vec()
    }

    fn base_combinations(&self) -> Vec<Vec<(usize, f64)>> {
        self.0
            .base_parameter_combinations()
            .iter()
            .map(|terms| terms.to_vec())
            .collect()
    }

    fn fill_base_regressor(
        &self,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        qdd: &SVector<f64, N>,
        out: &mut [f64],
    ) {
        out.copy_from_slice(self.0.base_regressor(q, qd, qdd).as_slice());
    }
}

/// A robot compiled at run time (projdyn-jit) as a [`BaseRegressor`] of
/// `N` joints: its base parameters from its file, Y_b from its compiled
/// code (NaN in every entry if the call fails, which identification
/// refuses as non-finite).
///
/// # Errors
/// The robot has another joint count than `N`.
#[cfg(feature = "jit")]
pub fn loaded<const N: usize>(
    robot: &std::sync::Arc<projdyn_jit::Robot>,
) -> Result<impl BaseRegressor<N> + PayloadRegressor<N> + Send + Sync, projdyn_jit::Error> {
    let typed = projdyn_jit::Typed::<N>::new(robot.clone())?;
    let parameters = Parameters {
        base_names: robot.base_parameter_names().to_vec(),
        base_values: robot.base_parameters().to_vec(),
        standard_values: robot.standard_parameters().to_vec(),
        combinations: robot.base_parameter_combinations().to_vec(),
    };
    let code = robot.clone();
    let fill =
        move |q: &SVector<f64, N>, qd: &SVector<f64, N>, qdd: &SVector<f64, N>, out: &mut [f64]| {
            let arguments = [q.as_slice(), qd.as_slice(), qdd.as_slice()];
            if code
                .evaluate(projdyn_jit::Function::BaseRegressor, &arguments, out)
                .is_err()
            {
                out.fill(f64::NAN);
            }
        };
    Ok(WithBase::new(typed, parameters, fill))
}
