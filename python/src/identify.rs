//! `projdyn.identify` and `projdyn.excite`: projdyn-ident on numpy arrays,
//! for a bundled robot or one loaded from its file.
//!
//! ```text
//! excite(robot, ...)               -> dict: the Fourier coefficients, cond(W), one period sampled
//! identify(robot, t, q, tau, ...)  -> dict: base parameters, deviations, cond(W), residuals
//! identify_payload(robot, t, q, tau, ...) -> dict: a payload's ten parameters, mass, centre
//! ```
//!
//! Both run without the GIL: the fit and the search are the long parts.

use crate::robot::{Robot, Source};
use numpy::{PyArray1, PyArrayMethods};
use projdyn_ident::excite::{excite_base, ExciteOptions, Frames, Workspace};
use projdyn_ident::measured::{observations, Preparation};
use projdyn_ident::noise::{explained, Explained};
use projdyn_ident::payload::{identify_payload_prepared, PayloadFit};
use projdyn_ident::physical::{consistent, Consistent};
use projdyn_ident::{identify_prepared, BaseRegressor, Fit, Linear, PayloadRegressor};
use projdyn_input::Table;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// How errors name the arrays identify is given.
const ORIGIN: &str = "projdyn.identify";

/// Work generic over the robot's joint count, given its base regressor.
trait WithModel: Send {
    type Out: Send;
    fn run<R: BaseRegressor<N> + PayloadRegressor<N>, const N: usize>(
        self,
        model: &R,
    ) -> Result<Self::Out, String>;
}

/// Runs `work` with the robot of `source` as a `BaseRegressor<N>`.
fn with_base_regressor<W: WithModel>(source: &Source, work: W) -> Result<W::Out, String> {
    match source {
        Source::Bundled(name) => {
            macro_rules! pick {
                ($module:ident, $type:ident, $file:literal) => {
                    if name == stringify!($module) {
                        let model = Linear::<
                            _,
                            { projdyn_robots::$module::STANDARD_PARAMETER_COUNT },
                            { projdyn_robots::$module::BASE_PARAMETER_COUNT },
                        >(&projdyn_robots::$module::$type);
                        return work.run::<_, { projdyn_robots::$module::DOF }>(&model);
                    }
                };
            }
            projdyn_robots::for_each_robot!(pick);
            Err(format!("unknown bundled robot `{name}`"))
        }
        Source::File { compiled, .. } => {
            let dof = compiled.dof();
            projdyn_jit::with_joint_count!(dof, N => {
                let model = projdyn_ident::regressor::loaded::<N>(compiled).map_err(|e| e.to_string())?;
                work.run::<_, N>(&model)
            }, _ => Err(format!(
                "{} has {dof} joints; identification takes robots of at most {}",
                compiled.name(),
                projdyn_jit::MAX_TYPED_DOF
            )))
        }
    }
}

/// A fit of the samples in `table`.
struct Fitting {
    table: Table,
    preparation: Preparation,
    /// Also the physically consistent parameters nearest the fit.
    physical: bool,
}

/// The fit and the times of the samples it kept.
struct Fitted {
    consistent: Option<Consistent>,
    fit: Fit,
    t: Vec<f64>,
    decimate: usize,
    /// Each joint's residual beside the samples' noise, where it was read.
    explained: Option<Vec<Explained>>,
}

impl WithModel for Fitting {
    type Out = Fitted;
    fn run<R: BaseRegressor<N> + PayloadRegressor<N>, const N: usize>(
        self,
        model: &R,
    ) -> Result<Fitted, String> {
        let prepared =
            observations::<N>(&self.table, &self.preparation).map_err(|e| e.to_string())?;
        let fit = identify_prepared(model, &prepared).map_err(|e| {
            // A sample by its time: its index counts the samples kept.
            match e.sample().and_then(|s| prepared.t.get(s)) {
                Some(t) => format!("{ORIGIN}: at t = {t} s, {e}"),
                None => format!("{ORIGIN}: {e}"),
            }
        })?;
        let explained = prepared
            .noise
            .as_ref()
            .map(|noise| explained(model, &prepared.observations, &fit.residual_rms, noise));
        let consistent = match self.physical {
            true => Some(consistent(model, &fit).map_err(|e| format!("{ORIGIN}: {e}"))?),
            false => None,
        };
        Ok(Fitted {
            consistent,
            fit,
            t: prepared.t,
            decimate: prepared.decimate,
            explained,
        })
    }
}

/// A payload fit of the samples in `table`.
struct PayloadFitting(Fitting);

impl WithModel for PayloadFitting {
    type Out = (PayloadFit, Vec<f64>);
    fn run<R: BaseRegressor<N> + PayloadRegressor<N>, const N: usize>(
        self,
        model: &R,
    ) -> Result<Self::Out, String> {
        let Fitting {
            table, preparation, ..
        } = self.0;
        let prepared = observations::<N>(&table, &preparation).map_err(|e| e.to_string())?;
        let fit = identify_payload_prepared(model, &prepared).map_err(|e| {
            match e.sample().and_then(|s| prepared.t.get(s)) {
                Some(t) => format!("{ORIGIN}: at t = {t} s, {e}"),
                None => format!("{ORIGIN}: {e}"),
            }
        })?;
        Ok((fit, prepared.t))
    }
}

/// An array argument as `(rows, columns)` entries in C order, checked to
/// have `rows` rows (any count when `None`) of `columns` entries.
fn matrix(
    name: &str,
    array: &crate::arrays::ArrayIn<'_>,
    rows: Option<usize>,
    columns: usize,
) -> PyResult<(usize, Vec<f64>)> {
    let view = array.as_array();
    let shape = view.shape().to_vec();
    let k = match shape[..] {
        [k, n] if n == columns && rows.is_none_or(|r| r == k) => k,
        [k] if columns == 1 && rows.is_none_or(|r| r == k) => k,
        _ => {
            let want = match (rows, columns) {
                (Some(r), 1) => format!("({r},)"),
                (Some(r), c) => format!("({r}, {c})"),
                (None, 1) => "(k,)".to_string(),
                (None, c) => format!("(k, {c})"),
            };
            return Err(PyValueError::new_err(format!(
                "{name} has shape {shape:?}; expected {want}"
            )));
        }
    };
    Ok((k, view.iter().copied().collect()))
}

/// Fits the robot's base parameters to measured torques (weighted least
/// squares, Gautier 1990; the method of `projdyn identify`): `t` (k,) in s,
/// uniformly spaced unless `qd` and `qdd` are given; `q`, `tau` (k, dof)
/// in rad or m and N m or N. Without `qd` and `qdd` they are estimated by a
/// zero-phase low-pass at `cutoff` Hz and the samples decimated (every
/// `decimate`-th; by default floor(0.4 fs / cutoff)); `torque_lag` (s) is
/// how long the torque samples lag the motion they belong to. Each joint's
/// samples within `reversal_window` s of a sign change of its qd are left
/// out (its friction sticks there); by default 1 / cutoff where qd is
/// estimated, only on joints whose Coulomb friction a first fit finds.
///
/// Returns a dict: `names` and `values` of the base parameters (in the
/// robot's `base_parameter_names` order), `std_dev` (each value's standard
/// deviation, its units) and `relative_std_dev` (the same over the value's
/// magnitude, in %, as `projdyn identify` prints it), `condition` (of the weighted
/// observation matrix), `joint_sigma` and `residual_rms` per joint (N m),
/// `t` of the samples kept and `decimate`. With `physical=True` (as
/// `projdyn identify --physical`), also `physical`: a dict of the
/// physically consistent standard parameters nearest the fit, `standard`
/// (standard_parameter_count,) in `standard_parameter_names` order (every
/// body's pseudo-inertia positive definite, armature and friction
/// positive; the robot file's values decide what the data cannot see),
/// their `base` parameters, `chi_squared` (their distance from the fit in
/// its own measure; the robot file's: `file_chi_squared`), `steps` and
/// `converged`; `robot.with_standard_parameters(physical["standard"])` is
/// that robot. Raises ValueError naming the
/// argument or the sample (by its time) for bad shapes, non-finite values,
/// too few samples or motion that does not excite every base parameter.
#[pyfunction]
#[pyo3(signature = (robot, t, q, tau, *, qd=None, qdd=None, cutoff=10.0, decimate=None, torque_lag=0.0, reversal_window=None, physical=false))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn identify<'py>(
    py: Python<'py>,
    robot: PyRef<'py, Robot>,
    t: crate::arrays::ArrayIn<'py>,
    q: crate::arrays::ArrayIn<'py>,
    tau: crate::arrays::ArrayIn<'py>,
    qd: Option<crate::arrays::ArrayIn<'py>>,
    qdd: Option<crate::arrays::ArrayIn<'py>>,
    cutoff: f64,
    decimate: Option<usize>,
    torque_lag: f64,
    reversal_window: Option<f64>,
    physical: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let mut fitting = samples_fitting(
        &robot,
        (t, q, tau, qd, qdd),
        Preparation {
            cutoff,
            decimate,
            torque_lag,
            reversal_window,
        },
    )?;
    fitting.physical = physical;
    let source = robot.source().clone();
    let fitted = py
        .detach(|| with_base_regressor(&source, fitting))
        .map_err(|e| PyValueError::new_err(e.replace("--cutoff", "cutoff")))?;
    let out = PyDict::new(py);
    let fit = fitted.fit;
    out.set_item("std_dev", PyArray1::from_vec(py, fit.std_dev()))?;
    out.set_item("names", fit.names)?;
    out.set_item("values", PyArray1::from_vec(py, fit.values))?;
    out.set_item(
        "relative_std_dev",
        PyArray1::from_vec(py, fit.relative_std_dev),
    )?;
    out.set_item("condition", fit.condition)?;
    out.set_item("joint_sigma", PyArray1::from_vec(py, fit.joint_sigma))?;
    out.set_item("residual_rms", PyArray1::from_vec(py, fit.residual_rms))?;
    let left_out: Vec<u64> = fit.left_out.iter().map(|&n| n as u64).collect();
    let left_out_count = left_out.len();
    out.set_item("left_out", PyArray1::from_vec(py, left_out))?;
    // NaN where the samples' noise could not be read (a non-uniform step).
    let (expected, well_above): (Vec<f64>, Vec<bool>) = match &fitted.explained {
        Some(e) => e
            .iter()
            .map(|e| (e.expected, e.is_well_above_noise()))
            .unzip(),
        None => (0..left_out_count).map(|_| (f64::NAN, false)).unzip(),
    };
    out.set_item("explained_by_noise", PyArray1::from_vec(py, expected))?;
    out.set_item("well_above_noise", PyArray1::from_vec(py, well_above))?;
    out.set_item("t", PyArray1::from_vec(py, fitted.t))?;
    out.set_item("decimate", fitted.decimate)?;
    if let Some(c) = fitted.consistent {
        let physical = PyDict::new(py);
        physical.set_item("standard", PyArray1::from_vec(py, c.standard))?;
        physical.set_item("base", PyArray1::from_vec(py, c.base))?;
        physical.set_item("chi_squared", c.chi_squared)?;
        physical.set_item("file_chi_squared", c.file_chi_squared)?;
        physical.set_item("steps", c.steps)?;
        physical.set_item("converged", c.converged)?;
        out.set_item("physical", physical)?;
    }
    Ok(out)
}

/// The arrays t, q, tau (qd, qdd) of `identify`.
type SampleArrays<'py> = (
    crate::arrays::ArrayIn<'py>,
    crate::arrays::ArrayIn<'py>,
    crate::arrays::ArrayIn<'py>,
    Option<crate::arrays::ArrayIn<'py>>,
    Option<crate::arrays::ArrayIn<'py>>,
);

/// The samples' table and their preparation, the arrays checked.
fn samples_fitting(
    robot: &Robot,
    (t, q, tau, qd, qdd): SampleArrays<'_>,
    preparation: Preparation,
) -> PyResult<Fitting> {
    let n = robot.joint_count();
    let (k, t) = matrix("t", &t, None, 1)?;
    let mut columns = vec![("t", 1, t)];
    columns.push(("q", n, matrix("q", &q, Some(k), n)?.1));
    columns.push(("tau", n, matrix("tau", &tau, Some(k), n)?.1));
    match (qd, qdd) {
        (Some(qd), Some(qdd)) => {
            columns.push(("qd", n, matrix("qd", &qd, Some(k), n)?.1));
            columns.push(("qdd", n, matrix("qdd", &qdd, Some(k), n)?.1));
        }
        (None, None) => {}
        _ => {
            return Err(PyValueError::new_err(
                "give qd and qdd together, or neither (then both are estimated from q)",
            ))
        }
    }
    if preparation
        .reversal_window
        .is_some_and(|w| !(w.is_finite() && w >= 0.0))
    {
        return Err(PyValueError::new_err(
            "reversal_window must be a number of seconds from 0",
        ));
    }
    if preparation.decimate == Some(0) {
        return Err(PyValueError::new_err(
            "decimate is 0; give a whole number from 1",
        ));
    }
    let table = table_of(&columns, k)?;
    Ok(Fitting {
        table,
        preparation,
        physical: false,
    })
}

/// Fits the ten parameters of a payload on the robot's tool (the method of
/// `projdyn identify --payload`), the robot's own parameters as its file
/// has them: the torques the robot alone does not explain against the
/// payload regressor, by weighted least squares. Arguments as `identify`.
///
/// Returns a dict: `names` (XXp XYp XZp YYp YZp ZZp: inertia about the
/// tool origin, tool axes, kg m^2; MXp MYp MZp: first moment, kg m; Mp: kg),
/// `values`, `std_dev`, `mass` (kg), `com` (3,) (m, tool frame),
/// `inertia_about_com` (3, 3) (kg m^2, tool axes), `condition`,
/// `residual_rms` per joint and `t` of the samples kept. Raises ValueError
/// as `identify`, or for motion that does not excite all ten (named).
#[pyfunction]
#[pyo3(signature = (robot, t, q, tau, *, qd=None, qdd=None, cutoff=10.0, decimate=None, torque_lag=0.0, reversal_window=None))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn identify_payload<'py>(
    py: Python<'py>,
    robot: PyRef<'py, Robot>,
    t: crate::arrays::ArrayIn<'py>,
    q: crate::arrays::ArrayIn<'py>,
    tau: crate::arrays::ArrayIn<'py>,
    qd: Option<crate::arrays::ArrayIn<'py>>,
    qdd: Option<crate::arrays::ArrayIn<'py>>,
    cutoff: f64,
    decimate: Option<usize>,
    torque_lag: f64,
    reversal_window: Option<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let fitting = samples_fitting(
        &robot,
        (t, q, tau, qd, qdd),
        Preparation {
            cutoff,
            decimate,
            torque_lag,
            reversal_window,
        },
    )?;
    let source = robot.source().clone();
    let (fitted, t) = py
        .detach(|| with_base_regressor(&source, PayloadFitting(fitting)))
        .map_err(|e| PyValueError::new_err(e.replace("--cutoff", "cutoff")))?;
    let out = PyDict::new(py);
    let fit = &fitted.fit;
    out.set_item("names", fit.names.clone())?;
    out.set_item("values", PyArray1::from_vec(py, fit.values.clone()))?;
    out.set_item("std_dev", PyArray1::from_vec(py, fit.std_dev()))?;
    out.set_item("mass", fitted.payload.mass)?;
    out.set_item(
        "com",
        PyArray1::from_vec(py, fitted.com().as_slice().to_vec()),
    )?;
    let inertia = fitted.inertia_about_com();
    let rows: Vec<f64> = (0..3)
        .flat_map(|r| (0..3).map(move |c| inertia[(r, c)]))
        .collect();
    out.set_item(
        "inertia_about_com",
        PyArray1::from_vec(py, rows).reshape([3, 3])?,
    )?;
    out.set_item("condition", fit.condition)?;
    out.set_item(
        "residual_rms",
        PyArray1::from_vec(py, fit.residual_rms.clone()),
    )?;
    out.set_item("t", PyArray1::from_vec(py, t))?;
    Ok(out)
}

/// The samples as the table identification reads: columns t, q1.., tau1..
/// (qd1.., qdd1..), one row per sample.
fn table_of(columns: &[(&str, usize, Vec<f64>)], k: usize) -> PyResult<Table> {
    let mut header = vec![];
    for (name, width, _) in columns {
        if *width == 1 && *name == "t" {
            header.push("t".to_string());
        } else {
            header.extend((1..=*width).map(|j| format!("{name}{j}")));
        }
    }
    let mut values = Vec::with_capacity(k * header.len());
    for row in 0..k {
        for (_, width, entries) in columns {
            values.extend_from_slice(&entries[row * width..(row + 1) * width]);
        }
    }
    Table::from_rows(ORIGIN, header, values).map_err(|e| PyValueError::new_err(e.to_string()))
}

/// The most samples of the period `excite` returns (a 7-joint arm's q, qd
/// and qdd at this count take 168 MB).
const MAX_EXCITATION_ROWS: usize = 1_000_000;

/// An excitation's search.
struct Search {
    options: ExciteOptions,
    dt: f64,
}

/// An excitation found, its coefficients and one period sampled.
struct Excited {
    frequency: f64,
    condition: f64,
    dof: usize,
    harmonics: usize,
    offset: Vec<f64>,
    a: Vec<f64>,
    b: Vec<f64>,
    t: Vec<f64>,
    /// q, qd, qdd of each sample, row after row.
    states: [Vec<f64>; 3],
}

impl WithModel for Search {
    type Out = Excited;
    fn run<R: BaseRegressor<N> + PayloadRegressor<N>, const N: usize>(
        self,
        model: &R,
    ) -> Result<Excited, String> {
        let e = excite_base(model, &self.options).map_err(|e| format!("projdyn.excite: {e}"))?;
        let rows = (e.period() / self.dt).round() as usize;
        let t: Vec<f64> = (0..rows).map(|i| i as f64 * self.dt).collect();
        let mut states: [Vec<f64>; 3] = Default::default();
        for &ti in &t {
            let (q, qd, qdd) = e.at(ti);
            for (out, v) in states.iter_mut().zip([q, qd, qdd]) {
                out.extend_from_slice(v.as_slice());
            }
        }
        Ok(Excited {
            frequency: e.frequency,
            condition: e.condition,
            dof: N,
            harmonics: self.options.harmonics,
            offset: e.offset.as_slice().to_vec(),
            a: e.a.concat(),
            b: e.b.concat(),
            t,
            states,
        })
    }
}

/// The box of `above` and `workspace`, checked: finite, each lower under its upper.
fn bounds(
    above: Option<f64>,
    workspace: Option<([f64; 3], [f64; 3])>,
) -> PyResult<Option<Workspace>> {
    if above.is_none() && workspace.is_none() {
        return Ok(None);
    }
    let (mut lower, upper) = workspace.unwrap_or(([f64::NEG_INFINITY; 3], [f64::INFINITY; 3]));
    if let Some((l, u)) = workspace {
        if !(0..3).all(|i| l[i].is_finite() && u[i].is_finite() && l[i] < u[i]) {
            return Err(PyValueError::new_err(format!(
                "workspace {l:?} to {u:?}: give finite (xmin, ymin, zmin), (xmax, ymax, zmax) in m, each min under its max"
            )));
        }
    }
    if let Some(z) = above {
        if !z.is_finite() {
            return Err(PyValueError::new_err(format!(
                "above = {z}; give a height in m"
            )));
        }
        lower[2] = lower[2].max(z);
    }
    Ok(Some(Workspace { lower, upper }))
}

/// `excite`'s `links`: "all", or link numbers from 1.
#[derive(FromPyObject)]
pub(crate) enum Links {
    /// Link numbers.
    Numbers(Vec<usize>),
    /// "all".
    Named(String),
}

/// The robot's body frames with `links` bounded.
fn link_frames(py: Python<'_>, robot: &Robot, links: Links) -> PyResult<Frames> {
    let numbers = match links {
        Links::Named(all) if all == "all" => vec![],
        Links::Named(other) => {
            return Err(PyValueError::new_err(format!(
                "links = {other:?}; give \"all\" or a list of link numbers from 1"
            )))
        }
        Links::Numbers(numbers) if numbers.is_empty() => {
            return Err(PyValueError::new_err(
                "links = []; give \"all\" or a list of link numbers from 1",
            ))
        }
        Links::Numbers(numbers) => numbers,
    };
    let file = crate::robot::file_of(py, robot)?;
    Frames::of(file.chain(), &numbers).map_err(|e| PyValueError::new_err(format!("links: {e}")))
}

/// An excitation trajectory for identification (the method of `projdyn
/// excite`): per joint a finite Fourier series of `harmonics` harmonics of
/// `frequency` Hz (Swevers 1997), its coefficients searched (`iterations`
/// steps of an evolution strategy, `seed`) for the smallest condition
/// number of the base observation matrix over `samples` points a period,
/// within 95 % of the position, speed and effort limits, and with the
/// tool's origin above `above` m (z, base frame) and inside `workspace`
/// (`(lower xyz, upper xyz)`, m) where given; `links` (`"all"`, or a list
/// of link numbers from 1) bounds those links' frame origins too (an elbow
/// above the table; a bundled robot's from its robot file).
///
/// Returns a dict: `frequency`, `period` (s), `condition`, `offset`
/// (dof,), `a` and `b` (dof, harmonics) (the sine and cosine coefficients
/// of qd, rad/s), and one period sampled every `dt` s: `t` (k,), `q`, `qd`,
/// `qdd` (k, dof). Raises ValueError for options out of range or a robot
/// whose limits no trajectory satisfies.
#[pyfunction]
#[pyo3(signature = (robot, *, harmonics=5, frequency=0.1, iterations=1500, samples=100, seed=1, dt=0.01, above=None, workspace=None, links=None))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn excite<'py>(
    py: Python<'py>,
    robot: PyRef<'py, Robot>,
    harmonics: usize,
    frequency: f64,
    iterations: usize,
    samples: usize,
    seed: u64,
    dt: f64,
    above: Option<f64>,
    workspace: Option<([f64; 3], [f64; 3])>,
    links: Option<Links>,
) -> PyResult<Bound<'py, PyDict>> {
    let bounded = bounds(above, workspace)?;
    let links = match (links, bounded.is_some()) {
        (None, _) => None,
        (Some(_), false) => {
            return Err(PyValueError::new_err(
                "links bounds link origins by the box: give above or workspace too",
            ))
        }
        (Some(links), true) => Some(link_frames(py, &robot, links)?),
    };
    if !(dt.is_finite() && dt > 0.0) {
        return Err(PyValueError::new_err(format!(
            "dt = {dt} s; give a positive step (s)"
        )));
    }
    let per_period = 1.0 / (frequency * dt);
    if per_period.is_finite() && per_period > MAX_EXCITATION_ROWS as f64 {
        return Err(PyValueError::new_err(format!(
            "dt = {dt} s gives {per_period:.3e} samples a period; at most {MAX_EXCITATION_ROWS} (raise dt)"
        )));
    }
    let search = Search {
        options: ExciteOptions {
            harmonics,
            frequency,
            iterations,
            samples,
            seed,
            workspace: bounded,
            links,
        },
        dt,
    };
    let source = robot.source().clone();
    let e = py
        .detach(|| with_base_regressor(&source, search))
        .map_err(PyValueError::new_err)?;
    let out = PyDict::new(py);
    let (n, h, k) = (e.dof, e.harmonics, e.t.len());
    out.set_item("frequency", e.frequency)?;
    out.set_item("period", 1.0 / e.frequency)?;
    out.set_item("condition", e.condition)?;
    out.set_item("offset", PyArray1::from_vec(py, e.offset))?;
    out.set_item("a", PyArray1::from_vec(py, e.a).reshape([n, h])?)?;
    out.set_item("b", PyArray1::from_vec(py, e.b).reshape([n, h])?)?;
    out.set_item("t", PyArray1::from_vec(py, e.t))?;
    let [q, qd, qdd] = e.states;
    for (name, values) in [("q", q), ("qd", qd), ("qdd", qdd)] {
        out.set_item(name, PyArray1::from_vec(py, values).reshape([k, n])?)?;
    }
    Ok(out)
}
