//! A run's figures, gathered step by step: per axis (each joint of a joint
//! law, each task axis of a task law, each force component) the error from
//! the first sample on the reference on, the steady error's max and mean
//! over the settle window and its final value; and the torque peaks.

use crate::format::{ForceSpec, Law, Metric, Scenario, AXIS_NAMES};
use crate::sample::Sample;

/// An error counts as on its reference once it has crossed zero, or come
/// within this fraction of its first value (or of 1e-6 absolutely).
const ON_REFERENCE: f64 = 0.01;

/// One axis's figures, gathered step by step (every step counts, not only
/// the samples a recording keeps).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct AxisFigures {
    /// `e1`..., `x`, `rx`..., `f1`... or `lambda1`...
    pub label: String,
    /// rad, m, N m or N.
    pub unit: &'static str,
    /// Whether it is a rotation axis of a task.
    pub rotation: bool,
    /// The first error, once seen.
    first: Option<f64>,
    /// Whether the error has been on its reference yet.
    on_reference: bool,
    /// max |e| from the first sample on the reference on (None before it).
    pub max_on_reference: Option<f64>,
    /// max |e| over the settle window.
    pub steady_max: f64,
    /// max |e| over the settle window's last half: against `steady_max`,
    /// whether the error is still falling at the end (the trend).
    pub late_max: f64,
    /// max |e| over the settle window's first half.
    pub early_max: f64,
    steady_sum: f64,
    steady_count: usize,
    /// |e| at the last step.
    pub last: f64,
}

impl AxisFigures {
    fn new(label: String, unit: &'static str) -> Self {
        AxisFigures {
            label,
            unit,
            ..AxisFigures::default()
        }
    }

    fn add(&mut self, error: f64, window: Window) {
        let steady = window != Window::Before;
        let first = *self.first.get_or_insert(error);
        let crossed = error == 0.0 || error.signum() != first.signum();
        if !self.on_reference && (crossed || error.abs() <= 1e-6 + ON_REFERENCE * first.abs()) {
            self.on_reference = true;
        }
        if self.on_reference {
            let max = self.max_on_reference.unwrap_or(0.0).max(error.abs());
            self.max_on_reference = Some(max);
        }
        match window {
            Window::Before => {}
            Window::Early => self.early_max = self.early_max.max(error.abs()),
            Window::Late => self.late_max = self.late_max.max(error.abs()),
        }
        if steady {
            self.steady_max = self.steady_max.max(error.abs());
            self.steady_sum += error.abs();
            self.steady_count += 1;
        }
        self.last = error.abs();
    }

    /// The trend over the settle window: max |e| over its last half over
    /// max |e| over its first (1 where both are 0): below 1 the error is
    /// still falling when the run ends, above 1 it grows.
    pub fn trend(&self) -> f64 {
        if self.early_max == 0.0 {
            if self.late_max == 0.0 {
                1.0
            } else {
                f64::INFINITY
            }
        } else {
            self.late_max / self.early_max
        }
    }

    /// mean |e| over the settle window.
    pub fn steady_mean(&self) -> f64 {
        if self.steady_count == 0 {
            0.0
        } else {
            self.steady_sum / self.steady_count as f64
        }
    }

    /// The value of `metric` on this axis (max_error is 0 before the axis
    /// first reaches its reference).
    pub fn value(&self, metric: Metric) -> f64 {
        match metric {
            Metric::MaxError => self.max_on_reference.unwrap_or(0.0),
            Metric::SteadyError | Metric::SteadyForceError => self.steady_max,
            Metric::SteadyMeanError => self.steady_mean(),
            Metric::FinalError => self.last,
        }
    }
}

/// Where a sample falls: before the settle window, or in its first or last half.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Window {
    Before,
    Early,
    Late,
}

impl Window {
    fn of(s: &Scenario, t: f64) -> Self {
        if t < s.settle {
            Window::Before
        } else if t < 0.5 * (s.settle + s.duration) {
            Window::Early
        } else {
            Window::Late
        }
    }
}

/// A run's figures: per motion axis, per force component, and the torque peaks.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Figures {
    /// One per joint (joint laws) or task axis (task laws).
    pub axes: Vec<AxisFigures>,
    /// One per joint (`f1`...) or constraint row (`lambda1`..., task_hybrid), force laws only.
    pub forces: Vec<AxisFigures>,
    /// One per joint (`f_hat1`...), joint-space force laws only: the
    /// sensorless estimate's error, Gamma_c_hat - Gamma_d. The thesis had no
    /// force sensor: the force errors it reports are of its estimate.
    pub estimates: Vec<AxisFigures>,
    /// Largest |tau_i| over the run.
    pub peak_torque: f64,
    /// Largest |tau_i| of a passive joint over the run (0 when the law holds).
    pub peak_passive_torque: f64,
    /// The passive joints' coupling (task laws with passive joints): at the
    /// start, and its least value over the run with the time it fell to it.
    pub coupling: Option<CouplingFigures>,
    /// The largest applied |tau_j| / effort_j and its joint (0-based).
    pub peak_effort: Option<(f64, usize)>,
    /// The longest time a joint's command sat beyond its effort limit.
    pub saturation: Option<Saturation>,
    /// Per joint, since when its command has been beyond its limit.
    saturated_since: Vec<Option<f64>>,
}

/// A joint held at its effort limit: the command asked for more.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Saturation {
    /// The joint, 0-based.
    pub joint: usize,
    /// When it reached the limit (s).
    pub from: f64,
    /// For how long it stayed there (s).
    pub seconds: f64,
}

/// The coupling of [`Sample::coupling`] along a run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CouplingFigures {
    /// At the first step.
    pub start: f64,
    /// The least over the run.
    pub least: f64,
    /// When it was least (s).
    pub least_at: f64,
}

/// Whether the force error of `s` is in constraint coordinates (lambda).
fn force_in_lambda(s: &Scenario) -> bool {
    s.law == Law::TaskHybrid && matches!(s.force, Some(ForceSpec::Lambda(_)))
}

impl Figures {
    /// The figures of a run of `s` on a robot of `dof` joints under `rows` constraint rows.
    pub fn new(s: &Scenario, dof: usize, rows: usize) -> Self {
        let axes = if s.law.is_task_space() {
            s.task_axes
                .iter()
                .map(|a| AxisFigures {
                    rotation: *a >= 3,
                    ..AxisFigures::new(AXIS_NAMES[*a].to_string(), if *a < 3 { "m" } else { "rad" })
                })
                .collect()
        } else {
            (1..=dof)
                .map(|i| AxisFigures::new(format!("e{i}"), "rad"))
                .collect()
        };
        // A joint-space force law also keeps its estimate's error per joint.
        let per_joint = |prefix: &str| {
            (1..=dof)
                .map(|i| AxisFigures::new(format!("{prefix}{i}"), "N m"))
                .collect()
        };
        let (forces, estimates) = match (s.law.controls_force(), force_in_lambda(s)) {
            (false, _) => (vec![], vec![]),
            (true, true) => (
                (1..=rows)
                    .map(|i| AxisFigures::new(format!("lambda{i}"), "N"))
                    .collect(),
                vec![],
            ),
            (true, false) => (per_joint("f"), per_joint("f_hat")),
        };
        Figures {
            axes,
            forces,
            estimates,
            ..Figures::default()
        }
    }

    /// Takes one step's sample into the figures.
    pub fn add(&mut self, s: &Scenario, sample: &Sample) {
        let steady = Window::of(s, sample.t);
        let errors: Vec<f64> = if s.law.is_task_space() {
            sample.task_error.clone()
        } else {
            sample
                .q_d
                .iter()
                .zip(&sample.q)
                .map(|(d, q)| d - q)
                .collect()
        };
        for (axis, e) in self.axes.iter_mut().zip(errors) {
            axis.add(e, steady);
        }
        let forces: Vec<f64> = if force_in_lambda(s) {
            let lambda_d = match &s.force {
                Some(ForceSpec::Lambda(l)) => l.as_slice(),
                _ => &[],
            };
            sample
                .lambda
                .iter()
                .zip(lambda_d)
                .map(|(a, b)| a - b)
                .collect()
        } else {
            sample
                .gamma_c
                .iter()
                .zip(&sample.gamma_d)
                .map(|(a, b)| a - b)
                .collect()
        };
        for (axis, e) in self.forces.iter_mut().zip(forces) {
            axis.add(e, steady);
        }
        let estimated = sample.gamma_c_hat.iter().zip(&sample.gamma_d);
        for (axis, (hat, d)) in self.estimates.iter_mut().zip(estimated) {
            axis.add(hat - d, steady);
        }
        let peak = sample.tau.iter().fold(0.0, |m: f64, t| m.max(t.abs()));
        self.peak_torque = self.peak_torque.max(peak);
        for &joint in &s.passive {
            let passive = sample.tau.get(joint).map_or(0.0, |t| t.abs());
            self.peak_passive_torque = self.peak_passive_torque.max(passive);
        }
        self.add_effort(s, sample);
        if let Some(value) = sample.coupling {
            let c = self.coupling.get_or_insert(CouplingFigures {
                start: value,
                least: value,
                least_at: sample.t,
            });
            if value < c.least {
                (c.least, c.least_at) = (value, sample.t);
            }
        }
    }

    /// The effort figures of one step: the peak applied fraction, and how
    /// long each joint's command has been clamped (with the limits on).
    fn add_effort(&mut self, s: &Scenario, sample: &Sample) {
        if self.saturated_since.len() != sample.effort_demand.len() {
            self.saturated_since = vec![None; sample.effort_demand.len()];
        }
        for (joint, demand) in sample.effort_demand.iter().enumerate() {
            let applied = if s.limits { demand.min(1.0) } else { *demand };
            if *demand > 0.0 && !self.peak_effort.is_some_and(|(peak, _)| applied <= peak) {
                self.peak_effort = Some((applied, joint));
            }
            let since = &mut self.saturated_since[joint];
            if !(s.limits && *demand > 1.0) {
                *since = None;
                continue;
            }
            let from = *since.get_or_insert(sample.t);
            // The command is held over the step, so the joint sits there until t + dt.
            let seconds = sample.t + s.dt - from;
            if !self.saturation.is_some_and(|w| seconds <= w.seconds) {
                self.saturation = Some(Saturation {
                    joint,
                    from,
                    seconds,
                });
            }
        }
    }

    /// The largest `metric` over the position axes (joints, or linear task
    /// axes: `rotations` false) or over the rotation axes.
    pub(crate) fn worst(&self, metric: Metric, rotations: bool) -> Option<f64> {
        self.axes
            .iter()
            .filter(|a| a.rotation == rotations)
            .map(|a| a.value(metric))
            .reduce(f64::max)
    }

    /// The trend of the position axis with the largest steady error (see
    /// [`AxisFigures::trend`]).
    pub fn steady_trend(&self) -> Option<f64> {
        self.axes
            .iter()
            .filter(|a| !a.rotation)
            .max_by(|a, b| a.steady_max.total_cmp(&b.steady_max))
            .map(AxisFigures::trend)
    }

    /// The axis `label`'s figures, motion or force.
    pub fn axis(&self, label: &str) -> Option<&AxisFigures> {
        self.axes
            .iter()
            .chain(&self.forces)
            .chain(&self.estimates)
            .find(|a| a.label == label)
    }
}
