//! What a run achieved: position and force errors, peak torque, the bounds
//! the scenario expects, and the table that sets them beside the thesis.

use crate::format::{Law, Scenario};
use crate::record::{Recording, Sample};

/// The figures of one run.
#[derive(Clone, Debug, PartialEq)]
pub struct Summary {
    /// Scenario name.
    pub name: String,
    /// Law name.
    pub law: &'static str,
    /// Passive joints, 1-based.
    pub passive: Vec<usize>,
    /// Position error unit: rad for joint laws, m for task laws.
    pub unit: &'static str,
    /// Largest position error over the run.
    pub max_position_error: f64,
    /// Largest position error from `settle` to the end.
    pub steady_position_error: f64,
    /// Largest force error from `settle` to the end (force laws only).
    pub steady_force_error: Option<f64>,
    /// Largest orientation error from `settle` to the end (rad; task laws with rotations).
    pub steady_orientation_error: Option<f64>,
    /// Largest |tau_i| over the run (N m).
    pub peak_torque: f64,
    /// `Some(true)` when every bound the scenario states holds; `Some(false)`
    /// also for a run that ended early ([`Summary::failure`]).
    pub bounds_met: Option<bool>,
    /// Why the run ended early: a joint out of range, a contact separating.
    pub failure: Option<String>,
    /// What the thesis reports.
    pub thesis: Option<String>,
}

/// |e| over the task axes that are (`angular`) or are not rotations.
fn task_error(axes: &[usize], s: &Sample, angular: bool) -> f64 {
    axes.iter()
        .zip(&s.task_error)
        .filter(|(a, _)| (**a >= 3) == angular)
        .map(|(_, e)| e * e)
        .sum::<f64>()
        .sqrt()
}

fn position_error(law: Law, axes: &[usize], s: &Sample) -> f64 {
    if law.is_task_space() {
        task_error(axes, s, false)
    } else {
        s.q.iter()
            .zip(&s.q_d)
            .map(|(q, q_d)| (q - q_d).abs())
            .fold(0.0, f64::max)
    }
}

fn force_error(law: Law, lambda_d: Option<&[f64]>, s: &Sample) -> f64 {
    match (law, lambda_d) {
        (Law::TaskHybrid, Some(l)) => s
            .lambda
            .iter()
            .zip(l)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max),
        _ => s
            .gamma_c
            .iter()
            .zip(&s.gamma_d)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max),
    }
}

/// Errors and peaks of a run, gathered step by step (every step counts,
/// not only the samples a recording keeps).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Figures {
    /// Largest position error over the run.
    pub max_position_error: f64,
    /// Largest position error from `settle` on.
    pub steady_position_error: f64,
    /// Largest force error from `settle` on.
    pub steady_force_error: f64,
    /// Largest |tau_i| over the run.
    pub peak_torque: f64,
    /// Largest |tau_i| of a passive joint over the run (0 when the law holds).
    pub peak_passive_torque: f64,
    /// Largest orientation error |e| of the angular task axes from `settle` on (rad).
    pub steady_orientation_error: f64,
}

impl Figures {
    /// Takes one step's sample into the figures.
    pub fn add(&mut self, s: &Scenario, sample: &Sample) {
        let lambda_d = match &s.force {
            Some(crate::format::ForceSpec::Lambda(l)) => Some(l.as_slice()),
            _ => None,
        };
        let position = position_error(s.law, &s.task_axes, sample);
        self.max_position_error = self.max_position_error.max(position);
        if sample.t >= s.settle {
            self.steady_position_error = self.steady_position_error.max(position);
            let orientation = task_error(&s.task_axes, sample, true);
            self.steady_orientation_error = self.steady_orientation_error.max(orientation);
            if s.law.controls_force() {
                let force = force_error(s.law, lambda_d, sample);
                self.steady_force_error = self.steady_force_error.max(force);
            }
        }
        let peak = sample.tau.iter().fold(0.0, |m: f64, t| m.max(t.abs()));
        self.peak_torque = self.peak_torque.max(peak);
        for &joint in &s.passive {
            let passive = sample.tau.get(joint).map_or(0.0, |t| t.abs());
            self.peak_passive_torque = self.peak_passive_torque.max(passive);
        }
    }
}

impl Summary {
    /// The figures of `recording`.
    pub fn of(recording: &Recording) -> Self {
        let s = &recording.scenario;
        let figures = &recording.figures;
        let max_position_error = figures.max_position_error;
        let steady_position_error = figures.steady_position_error;
        let steady_force_error = s.law.controls_force().then_some(figures.steady_force_error);
        let peak_torque = figures.peak_torque;
        let steady_orientation_error = s
            .task_axes
            .iter()
            .any(|a| *a >= 3)
            .then_some(figures.steady_orientation_error);
        let checks: Vec<bool> = [
            s.expect_position.map(|b| steady_position_error <= b),
            s.expect_force.zip(steady_force_error).map(|(b, e)| e <= b),
            s.expect_orientation
                .zip(steady_orientation_error)
                .map(|(b, e)| e <= b),
            recording.failure.as_ref().map(|_| false),
        ]
        .into_iter()
        .flatten()
        .collect();
        Summary {
            name: s.name.clone(),
            law: s.law.name(),
            passive: s.passive.iter().map(|j| j + 1).collect(),
            unit: if s.law.is_task_space() { "m" } else { "rad" },
            max_position_error,
            steady_position_error,
            steady_force_error,
            steady_orientation_error,
            peak_torque,
            bounds_met: (!checks.is_empty()).then(|| checks.iter().all(|c| *c)),
            failure: recording.failure.clone(),
            thesis: s.thesis.clone(),
        }
    }
}

/// Errors below 1e-12 are rounding, whose digits differ between machines
/// and builds: the table says so instead of printing them.
fn at_rounding_level(value: f64, text: String) -> String {
    if value < 1e-12 {
        "< 1e-12".to_string()
    } else {
        text
    }
}

/// The results table (Markdown) of several runs.
pub fn table(summaries: &[Summary]) -> String {
    let mut out = String::from(
        "| scenario | law | passive | max error | steady error | steady orientation error | steady force error | peak torque | bounds | thesis reports |\n\
         |---|---|---|---|---|---|---|---|---|---|\n",
    );
    for s in summaries {
        let passive = if s.passive.is_empty() {
            "-".to_string()
        } else {
            s.passive
                .iter()
                .map(|p| p.to_string())
                .collect::<Vec<_>>()
                .join(", ")
        };
        let force = s.steady_force_error.map_or("-".to_string(), |e| {
            at_rounding_level(e, format!("{e:.1e}"))
        });
        let error = |e: f64| at_rounding_level(e, format!("{e:.2e}"));
        let max = error(s.max_position_error);
        // A run that ended early has no steady state.
        let steady_or_none = |e: String| {
            if s.failure.is_some() {
                "-".to_string()
            } else {
                e
            }
        };
        let steady = steady_or_none(format!("{} {}", error(s.steady_position_error), s.unit));
        let orientation = s.steady_orientation_error.map_or("-".to_string(), |e| {
            steady_or_none(at_rounding_level(e, format!("{e:.2e} rad")))
        });
        let bounds = match (&s.failure, s.bounds_met) {
            (Some(why), _) => format!("FAILED ({why})"),
            (None, Some(true)) => "met".to_string(),
            (None, Some(false)) => "MISSED".to_string(),
            (None, None) => "-".to_string(),
        };
        out.push_str(&format!(
            "| {} | {} | {} | {} {} | {} | {} | {} | {:.3} N m | {} | {} |\n",
            s.name,
            s.law,
            passive,
            max,
            s.unit,
            steady,
            orientation,
            steady_or_none(force),
            s.peak_torque,
            bounds,
            s.thesis.as_deref().unwrap_or("-").replace('|', "\\|"),
        ));
    }
    out
}
