//! `projdyn.Robot`: a robot file compiled in memory at load, or a bundled
//! robot's generated code; its constants as properties, every generated
//! function as a method of the same name.

use crate::arrays::{self, ArrayIn, StateIn, States};
use numpy::{PyArray1, PyArrayMethods};
use projdyn_jit::compile::BATCHED;
use projdyn_jit::dynamic::row_major;
use projdyn_jit::{CompiledIn, DynBatched, Function, LoadOptions, Part};
use pyo3::exceptions::{PyFileNotFoundError, PyUserWarning, PyValueError};
use pyo3::prelude::*;
use std::path::PathBuf;
use std::sync::Arc;

/// Batches at least this large are computed with the GIL released; a
/// single state is faster without the hand-over.
const DETACH_FROM: usize = 16;

/// States per thread per GIL release in a batch: the group's arguments are
/// copied into buffers reused from group to group (for a 7-joint arm, 344
/// KiB per thread: they stay in cache and are not faulted in again).
const GROUP_PER_THREAD: usize = 2048;

/// The fewest states a thread is given: fewer are not worth its start.
const MIN_PER_THREAD: usize = 512;

/// The most threads a batch is split across.
const MAX_THREADS: usize = 8;

/// A robot: its joints, limits, friction and parameters, and every function
/// the generator emits (numpy float64 in and out; a `(dof,)` argument gives
/// one result, a `(k, dof)` argument k results stacked on a leading axis).
///
/// `Robot(path, tip=None)` loads a robot file and compiles its functions
/// in memory: robot YAML (a DH table, or the URDF form naming a URDF file
/// and its tip), or a `.urdf` file with `tip`, the link where the chain
/// ends. It raises FileNotFoundError for a missing file and ValueError for
/// a file the generator refuses (the message names the file, line:col,
/// joint and field); what the generator allows but warns about (an
/// inertia that breaks the triangle inequality) is a UserWarning.
/// `Robot.bundled(name)` gives a bundled robot's generated code instead.
///
/// Units: rad and N m for revolute joints, m and N for prismatic ones;
/// positions in m, every vector and matrix in the base frame.
#[pyclass(module = "projdyn", frozen)]
pub(crate) struct Robot {
    model: Arc<dyn DynBatched>,
    /// Where it came from, as a scenario's `robot:` names it.
    source: Source,
}

/// A robot's origin: a bundled robot's name, or its file (absolute) and tip.
#[derive(Clone, Debug)]
pub(crate) enum Source {
    Bundled(String),
    File {
        path: PathBuf,
        tip: Option<String>,
        /// The compiled robot itself, for what needs its typed form
        /// (identification's base regressor).
        compiled: Arc<projdyn_jit::Robot>,
    },
}

impl Robot {
    /// Where the robot came from.
    pub(crate) fn source(&self) -> &Source {
        &self.source
    }

    /// The joint count.
    pub(crate) fn joint_count(&self) -> usize {
        self.model.dof()
    }

    /// The robot as a scenario's `robot:` field names it: the bundled
    /// robot's name, or `{file, tip}`.
    pub(crate) fn scenario_field<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        match &self.source {
            Source::Bundled(name) => Ok(name.into_pyobject(py)?.into_any()),
            Source::File { path, tip, .. } => {
                let spec = pyo3::types::PyDict::new(py);
                spec.set_item("file", path.to_string_lossy())?;
                if let Some(tip) = tip {
                    spec.set_item("tip", tip)?;
                }
                Ok(spec.into_any())
            }
        }
    }
}

/// The argument `name` as `count` finite values of `kind` ("base" or
/// "standard") parameters; `layout` says what the count is.
fn parameter_values(
    array: &ArrayIn<'_>,
    name: &str,
    count: usize,
    kind: &str,
    layout: &str,
) -> PyResult<Vec<f64>> {
    let view = array.as_array();
    if view.shape() != [count] {
        return Err(PyValueError::new_err(format!(
            "{name} has shape {}; expected ({count},), {layout}",
            arrays::shape_text(view.shape())
        )));
    }
    let values: Vec<f64> = view.iter().copied().collect();
    if let Some((i, v)) = values.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(PyValueError::new_err(format!(
            "{name}[{i}] is {v}; every {kind} parameter must be finite"
        )));
    }
    Ok(values)
}

/// The robot as loaded from its file (a bundled one's from the file it was
/// generated from): its path, tip and compiled code.
fn loaded_file(
    robot: &Robot,
    py: Python<'_>,
) -> PyResult<(PathBuf, Option<String>, Arc<projdyn_jit::Robot>)> {
    Ok(match &robot.source {
        Source::File {
            path,
            tip,
            compiled,
        } => (path.clone(), tip.clone(), compiled.clone()),
        Source::Bundled(name) => {
            let (path, file) = bundled_file(py, name)?;
            (path, None, file)
        }
    })
}

/// The robot loaded from its file ([`loaded_file`]): its chain and code.
pub(crate) fn file_of(py: Python<'_>, robot: &Robot) -> PyResult<Arc<projdyn_jit::Robot>> {
    Ok(loaded_file(robot, py)?.2)
}

/// `robot` remade from its file ([`loaded_file`]) by `make`, with the GIL released.
fn rebuilt(
    robot: &Robot,
    py: Python<'_>,
    make: impl FnOnce(&projdyn_jit::Robot) -> Result<projdyn_jit::Robot, projdyn_jit::Error> + Send,
) -> PyResult<Robot> {
    let (path, tip, file) = loaded_file(robot, py)?;
    let made = py
        .detach(|| make(&file))
        .map_err(|e| PyValueError::new_err(format!("{}: {e}", path.display())))?;
    let compiled = Arc::new(made);
    Ok(Robot {
        model: compiled.clone(),
        source: Source::File {
            path,
            tip,
            compiled,
        },
    })
}

/// A bundled robot's file (the path its build recorded), loaded and compiled.
fn bundled_file(py: Python<'_>, name: &str) -> PyResult<(PathBuf, Arc<projdyn_jit::Robot>)> {
    let path = projdyn_robots::ROBOT_FILES
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, f)| PathBuf::from(f))
        .unwrap_or_default();
    if !path.is_file() {
        return Err(PyValueError::new_err(format!(
            "the bundled robot {name}'s file ({}) is not on this machine, and new parameters need it; load the robot file instead: projdyn.Robot(\"path/to/{name}.yaml\")",
            path.display()
        )));
    }
    let display = path.display().to_string();
    let loaded = py
        .detach(|| projdyn_jit::Robot::load(&path, &display, &LoadOptions::default()))
        .map_err(|e| PyValueError::new_err(e.to_string()))?;
    Ok((path, Arc::new(loaded)))
}

/// A bundled robot's generated code by its module's name.
fn bundled_model(name: &str) -> Option<Arc<dyn DynBatched>> {
    macro_rules! pick {
        ($module:ident, $type:ident, $file:literal) => {
            if name == stringify!($module) {
                return Some(Arc::new(CompiledIn::<
                    _,
                    { projdyn_robots::$module::DOF },
                    { projdyn_robots::$module::STANDARD_PARAMETER_COUNT },
                    { projdyn_robots::$module::BASE_PARAMETER_COUNT },
                >(projdyn_robots::$module::$type)));
            }
        };
    }
    projdyn_robots::for_each_robot!(pick);
    None
}

/// `count` states through `function`: `arguments` hold the states'
/// entries state after state (one slice per argument), `values[p]` receives
/// part `p` of each state row by row (`count` times the part's length).
fn evaluate(
    model: &dyn DynBatched,
    function: Function,
    parts: &[Part],
    arguments: &[&[f64]],
    count: usize,
    values: &mut [&mut [f64]],
) -> Result<(), projdyn_jit::Error> {
    let n = model.dof();
    let mut entries = vec![0.0; parts.iter().map(Part::len).sum()];
    // State s's arguments (at most three).
    let given = arguments.len().min(3);
    let state = |s: usize| {
        let mut state: [&[f64]; 3] = [&[]; 3];
        for (slot, argument) in state.iter_mut().zip(arguments) {
            *slot = argument.get(s * n..(s + 1) * n).unwrap_or(&[]);
        }
        state
    };
    // One part laid out row by row already (a vector: tau, qdd, g) is
    // written in place, without the copy through `entries`.
    let in_place = match (parts, &mut *values) {
        ([part], [out]) if part.row_major || part.rows == 1 || part.cols == 1 => {
            Some((part.len(), out))
        }
        _ => None,
    };
    // Every state's arguments, for a batch form.
    let all: Vec<&[f64]> = arguments
        .iter()
        .map(|a| a.get(..count * n).unwrap_or(a))
        .collect();
    if let Some((len, out)) = in_place {
        // A bundled robot's batch form, four states a pass, where it has one.
        if len == n {
            if let Some(out) = out.get_mut(..count * n) {
                if model.evaluate_batch(function, &all, out).is_some() {
                    return Ok(());
                }
            }
        }
        for s in 0..count {
            let target = out.get_mut(s * len..(s + 1) * len).unwrap_or_default();
            model.evaluate(function, &state(s)[..given], target)?;
        }
        return Ok(());
    }
    // State s's entries, part by part, each row by row into `values`.
    let mut scatter = |s: usize, entries: &[f64]| {
        let mut rest = entries;
        for (part, out) in parts.iter().zip(values.iter_mut()) {
            let len = part.len();
            let (mine, others) = rest.split_at(len.min(rest.len()));
            let target = out.get_mut(s * len..(s + 1) * len).unwrap_or_default();
            row_major(std::slice::from_ref(part), mine, target);
            rest = others;
        }
    };
    // Several parts through a batch form (dynamics): every state's entries
    // at once, then scattered. Only a function that may have one gets the
    // buffer (a group's regressors would be megabytes).
    if BATCHED.contains(&function) && !entries.is_empty() {
        let mut batched = vec![0.0; count * entries.len()];
        if model.evaluate_batch(function, &all, &mut batched).is_some() {
            for (s, state_entries) in batched.chunks_exact(entries.len()).enumerate() {
                scatter(s, state_entries);
            }
            return Ok(());
        }
    }
    for s in 0..count {
        model.evaluate(function, &state(s)[..given], &mut entries)?;
        scatter(s, &entries);
    }
    Ok(())
}

/// Splits each part's output at `states` states: (the first states', the rest).
fn split_states<'a>(
    values: Vec<&'a mut [f64]>,
    parts: &[Part],
    states: usize,
) -> (Vec<&'a mut [f64]>, Vec<&'a mut [f64]>) {
    values
        .into_iter()
        .zip(parts)
        .map(|(v, part)| {
            let at = (states * part.len()).min(v.len());
            v.split_at_mut(at)
        })
        .unzip()
}

/// A batch through `function` with the GIL released, group by group: each
/// group's arguments are copied while the GIL is held (Python may change an
/// array once it is released) into buffers reused from group to group, then
/// computed without it, split across the machine's cores.
fn evaluate_detached(
    py: Python<'_>,
    model: &dyn DynBatched,
    function: Function,
    parts: &[Part],
    states: &States<'_>,
    values: &mut [Vec<f64>],
) -> Result<(), projdyn_jit::Error> {
    let n = model.dof();
    let count = states.count();
    let threads = std::thread::available_parallelism()
        .map_or(1, usize::from)
        .clamp(1, MAX_THREADS);
    let group = GROUP_PER_THREAD * threads;
    let mut buffers: Vec<Vec<f64>> = states
        .arguments
        .iter()
        .map(|_| Vec::with_capacity(group.min(count) * n))
        .collect();
    let mut rest: Vec<&mut [f64]> = values.iter_mut().map(Vec::as_mut_slice).collect();
    for start in (0..count).step_by(group) {
        let end = (start + group).min(count);
        for (buffer, argument) in buffers.iter_mut().zip(&states.arguments) {
            buffer.clear();
            buffer.extend_from_slice(argument.get(start * n..end * n).unwrap_or(&[]));
        }
        let (mut mine, others) = split_states(rest, parts, end - start);
        rest = others;
        let buffers = &buffers;
        py.detach(|| {
            let total = end - start;
            let size = total.div_ceil(threads).max(MIN_PER_THREAD);
            std::thread::scope(|scope| {
                let mut spawned = Vec::new();
                let mut first = 0;
                loop {
                    let last = (first + size).min(total);
                    let (mut head, tail) = split_states(mine, parts, last - first);
                    mine = tail;
                    let arguments: Vec<&[f64]> = buffers
                        .iter()
                        .map(|b| b.get(first * n..last * n).unwrap_or(&[]))
                        .collect();
                    let share = last - first;
                    if last == total {
                        // The last share runs on this thread.
                        let here = evaluate(model, function, parts, &arguments, share, &mut head);
                        return spawned
                            .into_iter()
                            .map(|job: std::thread::ScopedJoinHandle<'_, _>| {
                                job.join().unwrap_or(Err(projdyn_jit::Error::Internal))
                            })
                            .fold(here, Result::and);
                    }
                    spawned.push(scope.spawn(move || {
                        evaluate(model, function, parts, &arguments, share, &mut head)
                    }));
                    first = last;
                }
            })
        })?;
    }
    Ok(())
}

impl Robot {
    /// `function` at the arguments `given` (name, array), shaped for Python.
    fn call<'py>(
        &self,
        py: Python<'py>,
        function: Function,
        given: &[(&'static str, &StateIn<'py>)],
    ) -> PyResult<Bound<'py, PyAny>> {
        let dof = self.model.dof();
        let parts = self.model.parts(function);
        if let Some(entries) = arrays::one_state(dof, given) {
            return self.call_one(py, function, &parts, &entries);
        }
        // Anything else is read by numpy (`one_state` was tried above).
        let read = arrays::read(given)?;
        let states = arrays::states(dof, &read)?;
        let count = states.count();
        let mut values: Vec<Vec<f64>> = parts.iter().map(|p| vec![0.0; p.len() * count]).collect();
        let model = &*self.model;
        if count >= DETACH_FROM {
            evaluate_detached(py, model, function, &parts, &states, &mut values)
        } else {
            let arguments: Vec<&[f64]> = states.arguments.iter().map(|a| &**a).collect();
            let mut out: Vec<&mut [f64]> = values.iter_mut().map(Vec::as_mut_slice).collect();
            evaluate(model, function, &parts, &arguments, count, &mut out)
        }
        .map_err(|e| PyValueError::new_err(format!("{}: {e}", function.name())))?;
        arrays::results(py, &parts, states.batch, values)
    }

    /// `function` at one state, `entries` its arguments one after another
    /// (`arrays::one_state`'s): the path of a control loop's calls, with
    /// one buffer for the result and no copy of the arguments.
    fn call_one<'py>(
        &self,
        py: Python<'py>,
        function: Function,
        parts: &[Part],
        entries: &[f64],
    ) -> PyResult<Bound<'py, PyAny>> {
        let dof = self.model.dof().max(1);
        let mut arguments: [&[f64]; 3] = [&[]; 3];
        for (slot, argument) in arguments.iter_mut().zip(entries.chunks(dof)) {
            *slot = argument;
        }
        let given = (entries.len() / dof).min(arguments.len());
        let total: usize = parts.iter().map(Part::len).sum();
        let mut buffer = vec![0.0; 2 * total];
        let (module, rows) = buffer.split_at_mut(total);
        self.model
            .evaluate(function, &arguments[..given], module)
            .map_err(|e| PyValueError::new_err(format!("{}: {e}", function.name())))?;
        row_major(parts, module, rows);
        let mut results = Vec::with_capacity(parts.len());
        let mut rest: &[f64] = rows;
        for part in parts {
            let (mine, others) = rest.split_at(part.len().min(rest.len()));
            results.push(arrays::one_part(py, part, mine)?);
            rest = others;
        }
        arrays::single_or_tuple(py, results)
    }

    /// A vector of the robot's as a numpy array.
    fn vector<'py>(py: Python<'py>, values: Vec<f64>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_vec(py, values)
    }

    /// `rows` as a `(len, width)` numpy array.
    fn table<'py>(py: Python<'py>, rows: Vec<f64>, width: usize) -> PyResult<Bound<'py, PyAny>> {
        let len = rows.len() / width;
        Ok(PyArray1::from_vec(py, rows)
            .reshape([len, width])?
            .into_any())
    }
}

#[pymethods]
impl Robot {
    /// Loads a robot file (the class's doc says how).
    #[new]
    #[pyo3(signature = (path, tip=None))]
    fn new(py: Python<'_>, path: PathBuf, tip: Option<String>) -> PyResult<Self> {
        let display = path.to_string_lossy().into_owned();
        if !path.is_file() {
            return Err(PyFileNotFoundError::new_err(format!(
                "{display}: no such robot file"
            )));
        }
        if let Some(why) = projdyn_jit::tip_refusal(&path, tip.as_deref()) {
            return Err(PyValueError::new_err(format!(
                "{display}: tip is for a .urdf file; {why}"
            )));
        }
        // Batches of inverse and forward dynamics run four states a call.
        let options = LoadOptions {
            tip: tip.clone(),
            batches: true,
            ..LoadOptions::default()
        };
        let loaded = py
            .detach(|| projdyn_jit::Robot::load(&path, &display, &options))
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        // What the file raised that is allowed (an inertia that breaks the
        // triangle inequality), as a UserWarning: a build of it says it too.
        for warning in loaded.warnings() {
            let message = std::ffi::CString::new(warning.to_string()).unwrap_or_default();
            PyErr::warn(py, &py.get_type::<PyUserWarning>(), &message, 1)?;
        }
        let compiled = Arc::new(loaded);
        Ok(Robot {
            model: compiled.clone(),
            source: Source::File {
                path: std::path::absolute(&path).unwrap_or_else(|_| path.clone()),
                tip,
                compiled,
            },
        })
    }

    /// A bundled robot (`projdyn.bundled_robots()` lists them): its
    /// generated code, compiled into the package.
    #[staticmethod]
    fn bundled(name: &str) -> PyResult<Self> {
        let model = bundled_model(name).ok_or_else(|| {
            PyValueError::new_err(format!(
                "unknown bundled robot `{name}`; the bundled robots: {}",
                projdyn_robots::ROBOTS.join(", ")
            ))
        })?;
        Ok(Robot {
            model,
            source: Source::Bundled(name.to_string()),
        })
    }

    fn __repr__(&self) -> String {
        let how = if self.is_bundled() {
            "bundled"
        } else {
            "loaded"
        };
        format!(
            "<projdyn.Robot {} ({} joints, {how})>",
            self.model.name(),
            self.model.dof()
        )
    }

    /// The robot's name.
    #[getter]
    fn name(&self) -> String {
        self.model.name().to_string()
    }

    /// Degrees of freedom.
    #[getter]
    fn dof(&self) -> usize {
        self.model.dof()
    }

    /// Whether this is a bundled robot's generated code (else a file
    /// compiled in memory).
    #[getter]
    fn is_bundled(&self) -> bool {
        matches!(self.source, Source::Bundled(_))
    }

    /// Joint names, base to tip.
    #[getter]
    fn joint_names(&self) -> Vec<String> {
        self.model.joint_names()
    }

    /// (dof, 2): each joint's lower and upper position limit (rad or m),
    /// infinite where the file gives none.
    #[getter]
    fn position_limits<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let flat = self
            .model
            .position_limits()
            .into_iter()
            .flat_map(|(lower, upper)| [lower, upper])
            .collect();
        Robot::table(py, flat, 2)
    }

    /// (dof,): each joint's speed limit (rad/s or m/s), infinite where none is given.
    #[getter]
    fn velocity_limits<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        Robot::vector(py, self.model.velocity_limits())
    }

    /// (dof,): each joint's torque or force limit (N m or N), infinite where none is given.
    #[getter]
    fn effort_limits<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        Robot::vector(py, self.model.effort_limits())
    }

    /// (dof, 3): each joint's friction coefficients viscous (N m s/rad),
    /// Coulomb (N m) and offset (N m), as `friction(qd)` = viscous qd +
    /// coulomb sgn(qd) + offset uses them (N s/m, N, N for prismatic joints).
    #[getter]
    fn friction_parameters<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let flat = self
            .model
            .friction_parameters()
            .into_iter()
            .flat_map(|f| [f.viscous, f.coulomb, f.offset])
            .collect();
        Robot::table(py, flat, 3)
    }

    /// (3,): gravity in the base frame (m/s^2).
    #[getter]
    fn gravity_acceleration<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        Robot::vector(py, self.model.gravity_acceleration().to_vec())
    }

    /// Names of the standard parameters, 14 per joint j: XXj, XYj, XZj, YYj,
    /// YZj, ZZj (inertia about the link frame's origin, kg m^2), MXj, MYj,
    /// MZj (first moment, kg m), Mj (kg), Iaj (armature), Fvj, Fcj, Foj
    /// (viscous, Coulomb friction, offset).
    #[getter]
    fn standard_parameter_names(&self) -> Vec<String> {
        self.model.standard_parameter_names()
    }

    /// The robot file's standard parameters, in `standard_parameter_names` order.
    #[getter]
    fn standard_parameters<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        Robot::vector(py, self.model.standard_parameters())
    }

    /// Names of the base parameters (a name ending in R: others regrouped into it).
    #[getter]
    fn base_parameter_names(&self) -> Vec<String> {
        self.model.base_parameter_names()
    }

    /// The robot file's base parameters, in `base_parameter_names` order.
    #[getter]
    fn base_parameters<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        Robot::vector(py, self.model.base_parameters())
    }

    /// Each base parameter as a list of (standard parameter index,
    /// coefficient): base = sum of coefficient * standard, its own first.
    #[getter]
    fn base_parameter_combinations(&self) -> Vec<Vec<(usize, f64)>> {
        self.model.base_parameter_combinations()
    }

    /// This robot with the base parameters `base` (base_parameter_count,),
    /// in `base_parameter_names` order, as `projdyn.identify` returns them
    /// in its "values": its dynamics are the identified ones exactly; the
    /// parameters a fit cannot see keep the file's values, each base
    /// parameter's own one takes what makes its combination `base`.
    /// Compiled in memory like `Robot(path)`; a bundled robot is rebuilt
    /// from its robot file. The result is an ordinary loaded robot: every
    /// function, identification, and a `projdyn.Controller`'s model.
    ///
    /// Raises ValueError for a shape other than (base_parameter_count,), a
    /// value that is not finite, or values that make no robot (a mass that
    /// is not positive once the hidden parameters are added back).
    fn with_base_parameters(&self, py: Python<'_>, base: ArrayIn<'_>) -> PyResult<Robot> {
        let count = self.model.base_parameters().len();
        let values =
            parameter_values(&base, "base", count, "base", "one value per base parameter")?;
        rebuilt(self, py, |file| file.with_base_parameters(&values))
    }

    /// This robot with the standard parameters `standard`
    /// (standard_parameter_count,), 14 per joint in
    /// `standard_parameter_names` order (the inertia about each body
    /// frame's origin, first moment, mass, armature, viscous, Coulomb and
    /// offset friction), as `projdyn.identify(..., physical=True)` returns
    /// them, or a file's perturbed: the same kinematics, their dynamics.
    /// Compiled in memory like `Robot(path)`; a bundled robot is rebuilt
    /// from its robot file.
    ///
    /// Raises ValueError for a shape other than (standard_parameter_count,),
    /// a value that is not finite, or a first moment on a body of zero mass.
    fn with_standard_parameters(&self, py: Python<'_>, standard: ArrayIn<'_>) -> PyResult<Robot> {
        let count = self.model.standard_parameters().len();
        let values = parameter_values(&standard, "standard", count, "standard", "14 per joint")?;
        rebuilt(self, py, |file| file.reparameterized(&values))
    }

    /// Writes this robot as a robot file that the CLI, the build-time
    /// generator and `Robot(path)` read as it is: the robot YAML at `path`
    /// (ending in `.yaml`; its `name` is the robot's) and the URDF it names
    /// beside it (the same name ending in `.urdf`), both written whole or
    /// not at all, the URDF first. A robot from
    /// `with_standard_parameters(identify(..., physical=True)["physical"]["standard"])`
    /// becomes a file a controller's model or `robots/` can take. Nothing
    /// else is touched.
    ///
    /// Raises ValueError for a path not ending in `.yaml`, OSError if a
    /// file cannot be written.
    fn write_robot_file(&self, py: Python<'_>, path: std::path::PathBuf) -> PyResult<()> {
        if path.extension().and_then(|e| e.to_str()) != Some("yaml") {
            return Err(PyValueError::new_err(format!(
                "{}: a robot file's path ends in .yaml (its URDF is written beside it)",
                path.display()
            )));
        }
        let urdf = path.with_extension("urdf");
        let urdf_name = urdf
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        let file = file_of(py, self)?;
        let header = "# written by projdyn (Robot.write_robot_file)\n";
        let (yaml, urdf_text) = file.robot_files(file.name(), header, &urdf_name);
        let write = |at: &std::path::Path, text: &str| {
            projdyn_input::write_atomically(at, text)
                .map_err(|e| pyo3::exceptions::PyOSError::new_err(format!("{}: {e}", at.display())))
        };
        write(&urdf, &urdf_text)?;
        write(&path, &yaml)
    }

    /// The names of the functions, as the methods are named.
    #[getter]
    fn functions(&self) -> Vec<&'static str> {
        Function::ALL.iter().map(|f| f.name()).collect()
    }

    /// Tool frame in the base frame (4, 4): a homogeneous transform, position in m.
    fn forward_kinematics<'py>(
        &self,
        py: Python<'py>,
        q: StateIn<'py>,
    ) -> PyResult<Bound<'py, PyAny>> {
        self.call(py, Function::ForwardKinematics, &[("q", &q)])
    }

    /// Geometric Jacobian J(q) (6, dof): rows 0-2 the linear velocity of the
    /// tool origin (m/s), rows 3-5 the angular velocity (rad/s), base frame.
    fn jacobian<'py>(&self, py: Python<'py>, q: StateIn<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.call(py, Function::Jacobian, &[("q", &q)])
    }

    /// J-dot(q, qd) qd (6,): the tool origin's linear (m/s^2) and angular
    /// (rad/s^2) acceleration at qdd = 0, base frame.
    fn jacobian_dot_qd<'py>(
        &self,
        py: Python<'py>,
        q: StateIn<'py>,
        qd: StateIn<'py>,
    ) -> PyResult<Bound<'py, PyAny>> {
        self.call(py, Function::JacobianDotQd, &[("q", &q), ("qd", &qd)])
    }

    /// J-dot(q, qd) (6, dof), the time derivative of the geometric Jacobian,
    /// rows as in `jacobian`, base frame.
    fn jacobian_derivative<'py>(
        &self,
        py: Python<'py>,
        q: StateIn<'py>,
        qd: StateIn<'py>,
    ) -> PyResult<Bound<'py, PyAny>> {
        self.call(py, Function::JacobianDerivative, &[("q", &q), ("qd", &qd)])
    }

    /// Joint-space inertia matrix M(q) (dof, dof), symmetric positive
    /// definite, each joint's armature on its diagonal.
    fn mass_matrix<'py>(&self, py: Python<'py>, q: StateIn<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.call(py, Function::MassMatrix, &[("q", &q)])
    }

    /// The inverse of the inertia matrix, M(q)^-1 (dof, dof).
    fn mass_matrix_inverse<'py>(
        &self,
        py: Python<'py>,
        q: StateIn<'py>,
    ) -> PyResult<Bound<'py, PyAny>> {
        self.call(py, Function::MassMatrixInverse, &[("q", &q)])
    }

    /// Coriolis and centrifugal torques b(q, qd) = C(q, qd) qd (dof,), without gravity.
    fn coriolis<'py>(
        &self,
        py: Python<'py>,
        q: StateIn<'py>,
        qd: StateIn<'py>,
    ) -> PyResult<Bound<'py, PyAny>> {
        self.call(py, Function::Coriolis, &[("q", &q), ("qd", &qd)])
    }

    /// Gravity torques g(q) (dof,).
    fn gravity<'py>(&self, py: Python<'py>, q: StateIn<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.call(py, Function::Gravity, &[("q", &q)])
    }

    /// Joint friction viscous qd + coulomb sgn(qd) + offset (dof,), sgn(0) = 0.
    fn friction<'py>(&self, py: Python<'py>, qd: StateIn<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.call(py, Function::Friction, &[("qd", &qd)])
    }

    /// (M, b, g, friction) in one pass: the inertia matrix (dof, dof), the
    /// Coriolis, gravity and friction torques (dof,) each.
    fn dynamics<'py>(
        &self,
        py: Python<'py>,
        q: StateIn<'py>,
        qd: StateIn<'py>,
    ) -> PyResult<Bound<'py, PyAny>> {
        self.call(py, Function::Dynamics, &[("q", &q), ("qd", &qd)])
    }

    /// (pose, J, J-dot qd) in one pass: as `forward_kinematics`, `jacobian`
    /// and `jacobian_dot_qd`.
    fn kinematics<'py>(
        &self,
        py: Python<'py>,
        q: StateIn<'py>,
        qd: StateIn<'py>,
    ) -> PyResult<Bound<'py, PyAny>> {
        self.call(py, Function::Kinematics, &[("q", &q), ("qd", &qd)])
    }

    /// Inverse dynamics tau = M(q) qdd + b(q, qd) + g(q) + friction(qd)
    /// (dof,): the joint torques (N m) or forces (N) the motors deliver.
    fn inverse_dynamics<'py>(
        &self,
        py: Python<'py>,
        q: StateIn<'py>,
        qd: StateIn<'py>,
        qdd: StateIn<'py>,
    ) -> PyResult<Bound<'py, PyAny>> {
        self.call(
            py,
            Function::InverseDynamics,
            &[("q", &q), ("qd", &qd), ("qdd", &qdd)],
        )
    }

    /// Forward dynamics qdd (dof,): the joint accelerations with
    /// M(q) qdd + b(q, qd) + g(q) + friction(qd) = tau.
    fn forward_dynamics<'py>(
        &self,
        py: Python<'py>,
        q: StateIn<'py>,
        qd: StateIn<'py>,
        tau: StateIn<'py>,
    ) -> PyResult<Bound<'py, PyAny>> {
        self.call(
            py,
            Function::ForwardDynamics,
            &[("q", &q), ("qd", &qd), ("tau", &tau)],
        )
    }

    /// (d tau / d q, d tau / d qd), each (dof, dof), column j the derivative
    /// by joint j; friction's Coulomb part has derivative zero. d tau / d qdd
    /// is `mass_matrix`.
    fn inverse_dynamics_derivatives<'py>(
        &self,
        py: Python<'py>,
        q: StateIn<'py>,
        qd: StateIn<'py>,
        qdd: StateIn<'py>,
    ) -> PyResult<Bound<'py, PyAny>> {
        self.call(
            py,
            Function::InverseDynamicsDerivatives,
            &[("q", &q), ("qd", &qd), ("qdd", &qdd)],
        )
    }

    /// (d qdd / d q, d qdd / d qd, d qdd / d tau = M^-1), each (dof, dof), at
    /// qdd = forward_dynamics(q, qd, tau).
    fn forward_dynamics_derivatives<'py>(
        &self,
        py: Python<'py>,
        q: StateIn<'py>,
        qd: StateIn<'py>,
        tau: StateIn<'py>,
    ) -> PyResult<Bound<'py, PyAny>> {
        self.call(
            py,
            Function::ForwardDynamicsDerivatives,
            &[("q", &q), ("qd", &qd), ("tau", &tau)],
        )
    }

    /// The regressor Y (dof, len(standard_parameters)): Y @ standard_parameters
    /// is inverse_dynamics.
    fn regressor<'py>(
        &self,
        py: Python<'py>,
        q: StateIn<'py>,
        qd: StateIn<'py>,
        qdd: StateIn<'py>,
    ) -> PyResult<Bound<'py, PyAny>> {
        self.call(
            py,
            Function::Regressor,
            &[("q", &q), ("qd", &qd), ("qdd", &qdd)],
        )
    }

    /// The base regressor (dof, len(base_parameters)): its product with
    /// base_parameters is inverse_dynamics.
    fn base_regressor<'py>(
        &self,
        py: Python<'py>,
        q: StateIn<'py>,
        qd: StateIn<'py>,
        qdd: StateIn<'py>,
    ) -> PyResult<Bound<'py, PyAny>> {
        self.call(
            py,
            Function::BaseRegressor,
            &[("q", &q), ("qd", &qd), ("qdd", &qdd)],
        )
    }

    /// The payload regressor (dof, 10): the torques of a rigid body fixed to
    /// the tool frame per unit of XX, XY, XZ, YY, YZ, ZZ (inertia about the
    /// tool origin, tool axes, kg m^2), MX, MY, MZ (first moment, kg m), M (kg).
    fn payload_regressor<'py>(
        &self,
        py: Python<'py>,
        q: StateIn<'py>,
        qd: StateIn<'py>,
        qdd: StateIn<'py>,
    ) -> PyResult<Bound<'py, PyAny>> {
        self.call(
            py,
            Function::PayloadRegressor,
            &[("q", &q), ("qd", &qd), ("qdd", &qdd)],
        )
    }
}
