//! The time series of a run and its CSV form.

use crate::format::Scenario;
use std::fmt::Write;

/// One control sample: the state at `t`, what was wanted, what was applied
/// over `[t, t + dt)` and the contact force it produced.
#[derive(Clone, Debug, PartialEq)]
pub struct Sample {
    /// Time (s).
    pub t: f64,
    /// True joint positions.
    pub q: Vec<f64>,
    /// True joint velocities.
    pub qd: Vec<f64>,
    /// Desired joint positions (the state itself for task laws).
    pub q_d: Vec<f64>,
    /// Desired joint velocities.
    pub qd_d: Vec<f64>,
    /// Tool position (m, base frame).
    pub x: [f64; 3],
    /// Desired task coordinates (task laws).
    pub x_d: Vec<f64>,
    /// Applied torque (after saturation; passive joints 0).
    pub tau: Vec<f64>,
    /// Constraint force of the plant, Gamma_c = Jc^T lambda.
    pub gamma_c: Vec<f64>,
    /// Sensorless estimate of Gamma_c from the applied torque (spec 6).
    pub gamma_c_hat: Vec<f64>,
    /// The reachable desired force (I - P) Gamma_d (zero without a force law).
    pub gamma_d: Vec<f64>,
    /// The plant's multiplier lambda (k): the contact force in constraint
    /// coordinates (N for tool constraints; negative pushes on a floor).
    pub lambda: Vec<f64>,
    /// The desired multiplier, pinv(Jc^T) of the reachable desired force (k).
    pub lambda_d: Vec<f64>,
    /// The tool's force on the environment, pinv(J_lin^T) Gamma_c (N, base frame).
    pub tool_force: [f64; 3],
}

/// A run of a scenario.
#[derive(Clone, Debug, PartialEq)]
pub struct Recording {
    /// What was run.
    pub scenario: Scenario,
    /// Joints.
    pub dof: usize,
    /// Constraint rows.
    pub rows: usize,
    /// The samples, in time order.
    pub samples: Vec<Sample>,
}

impl Recording {
    /// An empty recording.
    pub fn new(scenario: &Scenario, dof: usize, rows: usize) -> Self {
        Recording {
            scenario: scenario.clone(),
            dof,
            rows,
            samples: vec![],
        }
    }

    /// The samples written out: one every `output_dt` of the scenario
    /// (errors and peaks are taken over all samples).
    pub fn output_samples(&self) -> impl Iterator<Item = &Sample> {
        let stride = ((self.scenario.output_dt / self.scenario.dt).round() as usize).max(1);
        self.samples.iter().step_by(stride)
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
                .task_axes
                .iter()
                .map(|a| format!("{}_d", ["x", "y", "z"][*a])),
        );
        columns.extend((1..=self.rows).map(|i| format!("lambda{i}")));
        columns.extend((1..=self.rows).map(|i| format!("lambda_d{i}")));
        columns.extend(["fx", "fy", "fz"].map(String::from));
        columns.join(",")
    }

    /// The whole series as CSV, one sample a line.
    pub fn csv(&self) -> String {
        let mut out = self.csv_header();
        out.push('\n');
        for s in self.output_samples() {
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
            fields.extend(&s.lambda);
            fields.extend(&s.lambda_d);
            fields.extend(s.tool_force);
            let line: Vec<String> = fields.iter().map(|v| format!("{v:.9e}")).collect();
            let _ = writeln!(out, "{}", line.join(","));
        }
        out
    }
}
