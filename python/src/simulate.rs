//! `projdyn.simulate(path)`: a scenario file run by the same runner as
//! `projdyn simulate`, its time series as numpy arrays and its results-table
//! row as a dict.
//!
//! ```text
//! result["t"]          (k,)          the kept samples: one every output_dt,
//! result["q"], ...     (k, n | 3 ...)   at most 20,000 (a longer run keeps
//!                                        them at the coarser interval that
//!                                        gives 20,000, as its plots do)
//! result["summary"]    dict          the figures of the results table, its
//!                                    row as Markdown under "row"
//! ```

use numpy::{PyArray1, PyArrayMethods};
use projdyn_scenario::report::{table, Summary};
use projdyn_scenario::sample::Sample;
use projdyn_scenario::Recording;
use pyo3::exceptions::{PyFileNotFoundError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;

/// A sample's vector series, by the names the result gives them.
type Series = (&'static str, fn(&Sample) -> &[f64]);

/// Each vector series of a sample, as `series.csv` names them.
const SERIES: [Series; 16] = [
    ("q", |s| &s.q),
    ("qd", |s| &s.qd),
    ("q_d", |s| &s.q_d),
    ("qd_d", |s| &s.qd_d),
    ("x", |s| &s.x),
    ("x_d", |s| &s.x_d),
    ("task_error", |s| &s.task_error),
    ("tau", |s| &s.tau),
    ("gamma_c", |s| &s.gamma_c),
    ("gamma_c_hat", |s| &s.gamma_c_hat),
    ("gamma_d", |s| &s.gamma_d),
    ("lambda", |s| &s.lambda),
    ("lambda_d", |s| &s.lambda_d),
    ("tool_force", |s| &s.tool_force),
    ("tool_velocity", |s| &s.tool_velocity),
    ("null_space_torque", |s| &s.null_space_torque),
];

/// The kept samples' series `get` as a `(k, width)` array.
fn stacked<'py>(
    py: Python<'py>,
    samples: &[Sample],
    get: fn(&Sample) -> &[f64],
) -> PyResult<Bound<'py, PyAny>> {
    let width = samples.first().map_or(0, |s| get(s).len());
    let flat: Vec<f64> = samples
        .iter()
        .flat_map(|s| get(s).iter().copied())
        .collect();
    Ok(PyArray1::from_vec(py, flat)
        .reshape([samples.len(), width])?
        .into_any())
}

/// The results table's figures of a run, and its row.
fn summary<'py>(py: Python<'py>, recording: &Recording) -> PyResult<Bound<'py, PyDict>> {
    let s = Summary::of(recording);
    let out = PyDict::new(py);
    // The table's third line is this run's row.
    let row = table(std::slice::from_ref(&s))
        .lines()
        .nth(2)
        .unwrap_or_default()
        .to_string();
    out.set_item("name", &s.name)?;
    out.set_item("plant", &s.plant)?;
    out.set_item("model", &s.model)?;
    out.set_item("law", s.law)?;
    out.set_item("passive", &s.passive)?;
    out.set_item("unit", s.unit)?;
    out.set_item("max_error", s.max_error)?;
    out.set_item("steady_error", s.steady_position_error)?;
    out.set_item("steady_mean_error", s.steady_mean_error)?;
    out.set_item("final_error", s.final_error)?;
    out.set_item("steady_window", s.steady_window)?;
    out.set_item("steady_trend", s.steady_trend)?;
    out.set_item("steady_force_error", s.steady_force_error)?;
    out.set_item("steady_orientation_error", s.steady_orientation_error)?;
    out.set_item("peak_torque", s.peak_torque)?;
    out.set_item("met", s.bounds_met)?;
    out.set_item("failure", &s.failure)?;
    out.set_item("refusal", &s.refusal)?;
    out.set_item("missed", &s.missed)?;
    out.set_item("row", row)?;
    Ok(out)
}

/// Runs a scenario file (the scenario format of `projdyn simulate`,
/// scenarios/README.md) and returns its time series and summary: a dict
/// with `t` (k,) and `q`, `qd`, `q_d`, `qd_d`, `x`, `x_d`, `task_error`,
/// `tau`, `gamma_c`, `gamma_c_hat`, `gamma_d`, `lambda`, `lambda_d`,
/// `tool_force`, `tool_velocity` (vx, vy, vz, wx, wy, wz) and
/// `null_space_torque` (k, width; width 0 for a joint law) as series.csv
/// names them, `coupling` (k,) for a
/// task law with passive joints, and `summary`: the results table's figures
/// (`met`, `failure`, `refusal`, `missed`, the errors, the settle
/// window `steady_window` (from, to) in s and `steady_trend`, the worst
/// axis's largest error over the window's last half over its first half,
/// `peak_torque`) and its Markdown `row`. The kept samples are one every `output_dt`, at most
/// 20,000 (a longer run keeps them at the coarser interval that gives
/// 20,000). The run holds no GIL.
///
/// Raises FileNotFoundError for a missing file, ValueError for a scenario
/// the runner refuses (file, line:col, field) or a run that cannot go on
/// (the time and the reason).
#[pyfunction]
pub(crate) fn simulate(py: Python<'_>, path: PathBuf) -> PyResult<Bound<'_, PyDict>> {
    let display = path.to_string_lossy().into_owned();
    if !path.is_file() {
        return Err(PyFileNotFoundError::new_err(format!(
            "{display}: no such scenario file"
        )));
    }
    let recording = py
        .detach(|| {
            let scenario = projdyn_scenario::load(&path, &display)?;
            projdyn_scenario::run::run(&scenario, &mut |_| {})
        })
        .map_err(|e| PyValueError::new_err(e.to_string()))?;
    let out = PyDict::new(py);
    let samples = &recording.samples;
    let t: Vec<f64> = samples.iter().map(|s| s.t).collect();
    out.set_item("t", PyArray1::from_vec(py, t))?;
    for (name, get) in SERIES {
        out.set_item(name, stacked(py, samples, get)?)?;
    }
    if samples.iter().any(|s| s.coupling.is_some()) {
        let coupling: Vec<f64> = samples
            .iter()
            .map(|s| s.coupling.unwrap_or(f64::NAN))
            .collect();
        out.set_item("coupling", PyArray1::from_vec(py, coupling))?;
    }
    out.set_item("summary", summary(py, &recording)?)?;
    Ok(out)
}
