//! `projdyn.Controller`: a scenario's controller (projdyn_scenario's
//! Controller: its model, constraint, law and force estimate) driving a
//! plant in Python, one step per call.
//!
//! ```text
//! Controller(robot, law, kp=..., ...)      the fields of a scenario file, as keywords
//! Controller.from_scenario("run.yaml")    a scenario file's controller
//! tau = ctrl(t, q, qd)                     each control step
//! ctrl.applied(tau_applied)                when the plant clipped the torque
//! ```

use crate::arrays::{self, StateIn};
use crate::robot::{Robot, Source};
use numpy::PyArray1;
use projdyn_scenario::Controller as ScenarioController;
use pyo3::exceptions::{PyFileNotFoundError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;
use std::sync::{Mutex, MutexGuard};

/// How errors name the keywords' scenario, which has no file.
const ORIGIN: &str = "projdyn.Controller";

/// A projected inverse-dynamics controller for any plant: the laws of the
/// scenario files (joint_motion, joint_hybrid, force_priority,
/// task_motion, task_hybrid; docs/controllers.md), the constraint's
/// projection and the force estimate inside.
///
/// `Controller(robot, law, *, kp, kd, q0, ...)` takes the fields of a
/// scenario file (scenarios/README.md) as keywords: those of its
/// `controller:` block (`law`, `kp`, `kd`, `force_gain`, `task`,
/// `inertia`, `compensation`, `posture`, `friction_compensation` (True,
/// or `{"rest_band": 0.002}` for a measured speed that noise keeps off
/// zero), `integral`), and `constraint`, `passive`,
/// `reference`, `force` and `model` as the file writes them (dicts and
/// lists; numbers or expressions in `pi`). `q0` is the start: the task's
/// orientation, the posture and a `start` anchor are taken there.
/// `robot` is the controller's model (a `projdyn.Robot`): a bundled
/// robot's generated code, or a loaded one as it was compiled (with the
/// parameters `Robot.with_base_parameters` gave it); `model` names
/// another in the scenario's words.
/// `Controller.from_scenario(path)` takes a scenario file's controller.
///
/// Each step, `tau = ctrl(t, q, qd)` gives the joint torque (N m or N;
/// zero on passive joints) for the measured state at `t` (s, the
/// reference's time). The next step's force estimate assumes the plant
/// applied it; `ctrl.applied(tau)` corrects that when the plant clipped it.
///
/// Raises ValueError for fields the scenario format refuses (naming the
/// field and what is valid), and from a call for a state of the wrong
/// shape, non-finite values, or a state the law has no solution for.
#[pyclass(module = "projdyn", frozen)]
pub(crate) struct Controller {
    inner: Mutex<ScenarioController>,
    dof: usize,
    law: String,
}

impl Controller {
    /// The controller of a parsed scenario.
    fn of(scenario: &projdyn_scenario::Scenario) -> PyResult<Self> {
        Controller::wrap(scenario, ScenarioController::new(scenario))
    }

    /// The scenario's controller, built.
    fn wrap(
        scenario: &projdyn_scenario::Scenario,
        built: Result<ScenarioController, projdyn_scenario::Error>,
    ) -> PyResult<Self> {
        let inner = built.map_err(value_error)?;
        Ok(Controller {
            dof: inner.dof(),
            law: scenario.law.name().to_string(),
            inner: Mutex::new(inner),
        })
    }

    /// The controller, whoever held it last (it never panics holding it).
    fn lock(&self) -> MutexGuard<'_, ScenarioController> {
        self.inner
            .lock()
            .unwrap_or_else(|poisoned| poisoned.into_inner())
    }
}

/// A scenario error as a ValueError; the keywords' scenario has no lines.
fn value_error(mut e: projdyn_scenario::Error) -> PyErr {
    if e.location.file == ORIGIN {
        e.location.line_col = None;
    }
    PyValueError::new_err(e.to_string())
}

#[pymethods]
impl Controller {
    /// Builds a controller from a scenario's fields (the class's doc says which).
    #[new]
    #[pyo3(signature = (robot, law, *, q0, kp=None, kd=None, force_gain=None, task=None,
        inertia=None, compensation=None, posture=None, friction_compensation=None,
        integral=None, constraint=None, passive=None, reference=None, force=None, model=None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        robot: PyRef<'_, Robot>,
        law: &str,
        q0: Bound<'_, PyAny>,
        kp: Option<Bound<'_, PyAny>>,
        kd: Option<Bound<'_, PyAny>>,
        force_gain: Option<Bound<'_, PyAny>>,
        task: Option<Bound<'_, PyAny>>,
        inertia: Option<Bound<'_, PyAny>>,
        compensation: Option<Bound<'_, PyAny>>,
        posture: Option<Bound<'_, PyAny>>,
        friction_compensation: Option<Bound<'_, PyAny>>,
        integral: Option<Bound<'_, PyAny>>,
        constraint: Option<Bound<'_, PyAny>>,
        passive: Option<Bound<'_, PyAny>>,
        reference: Option<Bound<'_, PyAny>>,
        force: Option<Bound<'_, PyAny>>,
        model: Option<Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        // A loaded robot is the model as it was compiled (identified
        // parameters included), unless `model` names another.
        let compiled = match (robot.source(), &model) {
            (Source::File { compiled, .. }, None) => Some(compiled.clone()),
            _ => None,
        };
        let block = PyDict::new(py);
        block.set_item("law", law)?;
        let keywords = [
            ("kp", kp),
            ("kd", kd),
            ("force_gain", force_gain),
            ("task", task),
            ("inertia", inertia),
            ("compensation", compensation),
            ("posture", posture),
            ("friction_compensation", friction_compensation),
            ("integral", integral),
        ];
        set_given(&block, keywords)?;
        let doc = PyDict::new(py);
        doc.set_item("robot", robot.scenario_field(py)?)?;
        doc.set_item("controller", block)?;
        let initial = PyDict::new(py);
        initial.set_item("q", q0)?;
        doc.set_item("initial", initial)?;
        let fields = [
            ("constraint", constraint),
            ("passive", passive),
            ("reference", reference),
            ("force", force),
            ("model", model),
        ];
        set_given(&doc, fields)?;
        // The runner's own field, unread by a controller.
        doc.set_item("duration", 1.0)?;
        let text = json_text(py, &doc)?;
        let scenario =
            projdyn_scenario::format::parse(&text, ORIGIN, "controller").map_err(value_error)?;
        match compiled {
            Some(model) => {
                let built = py.detach(|| ScenarioController::with_model(&scenario, model));
                Controller::wrap(&scenario, built)
            }
            None => Controller::of(&scenario),
        }
    }

    /// The controller of a scenario file (the format of `projdyn
    /// simulate`, scenarios/README.md): its model, constraint and law,
    /// started at its `initial.q`. Raises FileNotFoundError for a missing
    /// file, ValueError for one the runner refuses.
    #[staticmethod]
    fn from_scenario(path: PathBuf) -> PyResult<Self> {
        let display = path.to_string_lossy().into_owned();
        if !path.is_file() {
            return Err(PyFileNotFoundError::new_err(format!(
                "{display}: no such scenario file"
            )));
        }
        let scenario = projdyn_scenario::load(&path, &display).map_err(value_error)?;
        Controller::of(&scenario)
    }

    /// The joint torque (dof,) for the measured `q`, `qd` (dof,) at time
    /// `t` (s): N m on revolute joints, N on prismatic ones, zero on
    /// passive joints.
    fn __call__<'py>(
        &self,
        py: Python<'py>,
        t: f64,
        q: StateIn<'py>,
        qd: StateIn<'py>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        if !t.is_finite() {
            return Err(PyValueError::new_err(format!(
                "t is {t}; it must be finite"
            )));
        }
        arrays::with_states(self.dof, &[("q", &q), ("qd", &qd)], |states| {
            if states.batch.is_some() {
                return Err(PyValueError::new_err(format!(
                    "a controller takes one state: q and qd of shape ({},)",
                    self.dof
                )));
            }
            let mut controller = self.lock();
            let tau = controller
                .command(t, &states.arguments[0], &states.arguments[1])
                .map_err(|e| PyValueError::new_err(format!("t = {t} s: {e}")))?;
            Ok(PyArray1::from_slice(py, tau))
        })
    }

    /// The torque (dof,) the plant applied after the last call (its effort
    /// limits clipped it, or an actuator model changed it): the next force
    /// estimate is made from it instead of the commanded one.
    fn applied(&self, tau: StateIn<'_>) -> PyResult<()> {
        arrays::with_states(self.dof, &[("tau", &tau)], |states| {
            if states.batch.is_some() {
                return Err(PyValueError::new_err(format!(
                    "tau takes one torque of shape ({},)",
                    self.dof
                )));
            }
            self.lock().applied(&states.arguments[0]);
            Ok(())
        })
    }

    /// Gamma_c_hat (dof,): the constraint force (N m or N per joint)
    /// estimated at the last step, which a force law compensates next.
    #[getter]
    fn estimate<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.lock().estimate())
    }

    /// The start (dof,) the controller was built for (`initial.q`, or the
    /// `q0` keyword): the task's orientation, the posture and a `start`
    /// anchor were taken there.
    #[getter]
    fn q0<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.lock().scenario().q0)
    }

    /// The joint count: the length of q, qd and the torque.
    #[getter]
    fn dof(&self) -> usize {
        self.dof
    }

    /// The law, as the scenario format names it (`task_motion`, ...).
    #[getter]
    fn law(&self) -> &str {
        &self.law
    }

    fn __repr__(&self) -> String {
        format!("<projdyn.Controller {} ({} joints)>", self.law, self.dof)
    }
}

/// The keywords given (not `None`) as entries of `dict`.
fn set_given<'py, const K: usize>(
    dict: &Bound<'py, PyDict>,
    keywords: [(&str, Option<Bound<'py, PyAny>>); K],
) -> PyResult<()> {
    for (name, value) in keywords {
        if let Some(value) = value {
            dict.set_item(name, value)?;
        }
    }
    Ok(())
}

/// `doc` as JSON (which YAML reads), numpy arrays and scalars as lists
/// and numbers.
fn json_text(py: Python<'_>, doc: &Bound<'_, PyDict>) -> PyResult<String> {
    let json = py.import("json")?;
    let numpy = py.import("numpy")?;
    let asarray = numpy.getattr("asarray")?.unbind();
    let default = pyo3::types::PyCFunction::new_closure(
        py,
        None,
        None,
        move |args: &Bound<'_, pyo3::types::PyTuple>, _kwargs| -> PyResult<Py<PyAny>> {
            let value = args.get_item(0)?;
            let array = asarray.bind(args.py()).call1((value, "float64"))?;
            Ok(array.call_method0("tolist")?.unbind())
        },
    )?;
    let kwargs = PyDict::new(py);
    kwargs.set_item("default", default)?;
    json.call_method("dumps", (doc,), Some(&kwargs))?.extract()
}
