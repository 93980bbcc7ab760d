//! The time series of a run and its CSV form. Every control step feeds the
//! run's figures ([`Figures`]); every output sample (one every `output_dt`)
//! goes to a [`RowSink`] as it is made (the CLI streams it into
//! `series.csv`); only the samples the plots show (at most [`MAX_ROWS`]) are
//! kept, so a run's memory is bounded whatever its length.

use crate::figures::Figures;
use crate::format::{Scenario, AXIS_NAMES};
pub use crate::sample::Sample;
use std::fmt::Write;

/// The most control steps one run may take (duration / dt): 10^7 is 2.8 hours
/// at 1 kHz, and about 30 minutes of computing for a 7-joint arm.
pub const MAX_STEPS: usize = 10_000_000;

/// The most samples a run keeps in memory, for its plots (a figure is 1000
/// pixels wide). A run whose `output_dt` would give more keeps them at the
/// coarser interval that gives this many; its CSV still has every row.
pub const MAX_ROWS: usize = 20_000;

/// Takes each output sample of a run as it is made, with the recording so
/// far (whose [`Recording::csv_header`] names the columns).
pub type RowSink<'a> = dyn FnMut(&Recording, &Sample) + 'a;

/// A run of a scenario.
#[derive(Clone, Debug, PartialEq)]
pub struct Recording {
    /// What was run.
    pub scenario: Scenario,
    /// Joints.
    pub dof: usize,
    /// Constraint rows.
    pub rows: usize,
    /// The kept samples, one every `stride` steps, in time order.
    pub samples: Vec<Sample>,
    /// Steps between kept samples.
    pub stride: usize,
    /// Steps between output samples (`output_dt / dt`).
    pub output_stride: usize,
    /// Steps taken.
    pub steps: usize,
    /// Errors and peaks over every step.
    pub figures: Figures,
    /// Why the run ended before its duration, if it did (a joint out of
    /// range, a unilateral contact separating).
    pub failure: Option<String>,
    /// Where the start was moved to when `initial.q` was off the constraint.
    pub projected_start: Option<Vec<f64>>,
    /// What the law would do at the start with passive joints (task laws).
    pub forecast: Option<crate::passive::Forecast>,
    /// Why the run was refused before its first step (docs/control.md §5.5).
    pub refusal: Option<String>,
}

impl Recording {
    /// An empty recording of a run of `steps` steps.
    pub fn new(scenario: &Scenario, dof: usize, rows: usize, steps: usize) -> Self {
        let output = ((scenario.output_dt / scenario.dt).round() as usize).max(1);
        let stride = output.max(steps.div_ceil(MAX_ROWS));
        Recording {
            scenario: scenario.clone(),
            dof,
            rows,
            samples: Vec::with_capacity(steps.div_ceil(stride)),
            stride,
            output_stride: output,
            steps: 0,
            figures: Figures::new(scenario, dof, rows),
            failure: None,
            projected_start: None,
            forecast: None,
            refusal: None,
        }
    }

    /// Takes one step's sample: into the figures always, to `rows` once
    /// every `output_stride` steps, into the kept samples once every `stride`.
    pub fn push(&mut self, rows: &mut RowSink, sample: Sample) {
        self.figures.add(&self.scenario, &sample);
        if self.steps % self.output_stride == 0 {
            rows(self, &sample);
        }
        if self.steps % self.stride == 0 {
            self.samples.push(sample);
        }
        self.steps += 1;
    }

    /// The samples written out.
    pub fn output_samples(&self) -> impl Iterator<Item = &Sample> {
        self.samples.iter()
    }

    /// The CSV header: `t`, then each quantity per joint or axis, 1-based.
    pub fn csv_header(&self) -> String {
        let joints = |name: &str| {
            (1..=self.dof)
                .map(|i| format!("{name}{i}"))
                .collect::<Vec<_>>()
        };
        let mut columns = vec!["t".to_string()];
        for name in [
            "q",
            "qd",
            "q_d",
            "qd_d",
            "tau",
            "gamma_c",
            "gamma_c_hat",
            "gamma_d",
        ] {
            columns.extend(joints(name));
        }
        columns.extend(["x", "y", "z"].map(String::from));
        columns.extend(
            self.scenario
                .linear_axes()
                .map(|a| format!("{}_d", AXIS_NAMES[a])),
        );
        columns.extend(
            self.scenario
                .task_axes
                .iter()
                .map(|a| format!("e_{}", AXIS_NAMES[*a])),
        );
        columns.extend((1..=self.rows).map(|i| format!("lambda{i}")));
        columns.extend((1..=self.rows).map(|i| format!("lambda_d{i}")));
        columns.extend(["fx", "fy", "fz"].map(String::from));
        columns.extend(["vx", "vy", "vz", "wx", "wy", "wz"].map(String::from));
        if !self.scenario.task_axes.is_empty() {
            columns.extend(joints("tau_null"));
        }
        if self.scenario.reports_coupling() {
            columns.push("coupling".to_string());
        }
        columns.join(",")
    }

    /// One sample as a CSV line (with its line break), columns as in the header.
    pub fn csv_row(sample: &Sample) -> String {
        let s = sample;
        let mut fields = vec![s.t];
        for v in [
            &s.q,
            &s.qd,
            &s.q_d,
            &s.qd_d,
            &s.tau,
            &s.gamma_c,
            &s.gamma_c_hat,
            &s.gamma_d,
        ] {
            fields.extend(v);
        }
        fields.extend(s.x);
        fields.extend(&s.x_d);
        fields.extend(&s.task_error);
        fields.extend(&s.lambda);
        fields.extend(&s.lambda_d);
        fields.extend(s.tool_force);
        fields.extend(s.tool_velocity);
        fields.extend(&s.null_space_torque);
        fields.extend(s.coupling);
        let line: Vec<String> = fields.iter().map(|v| format!("{v:.9e}")).collect();
        let mut out = line.join(",");
        out.push('\n');
        out
    }

    /// The kept samples as CSV (every output sample when the run kept them
    /// all, as every run of at most [`MAX_ROWS`] output samples does).
    pub fn csv(&self) -> String {
        let mut out = self.csv_header();
        out.push('\n');
        for s in self.output_samples() {
            let _ = write!(out, "{}", Self::csv_row(s));
        }
        out
    }
}
