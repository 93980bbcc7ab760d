//! A joint or task trajectory from a CSV file: what a scenario's
//! `reference.trajectory` follows, e.g. the excitation `projdyn excite`
//! writes, or a path of the tool.
//!
//! ```text
//! file     t, q1..qn [, qd1..qdn] [, qdd1..qddn]    (t strictly increasing)
//!          t, x, y, z [, xd..] [, xdd..]             a task law's: its linear axes
//! missing  qd, qdd: three-point differences of q (then of qd) in t
//! between  samples k, k+1: the quintic Hermite through q, qd, qdd at both,
//!          so q, qd and qdd are continuous and match the file at its samples
//! after    the last sample: `periodic` starts over from the first (t wraps
//!          modulo the span), otherwise the last q is held at rest
//! ```

use crate::error::Error;
use crate::hermite;
use projdyn_input::signal::differentiate;
use projdyn_input::table::read_csv;
use projdyn_input::Table;
use std::path::Path;

/// The largest trajectory file read (bytes): about a million samples of a
/// 7-joint arm, some 200 MB in memory.
pub const MAX_TRAJECTORY_BYTES: u64 = 64 << 20;

/// The closest two samples may be (s).
pub const MIN_STEP: f64 = 1e-6;

/// The largest speed or acceleration a trajectory may give or imply
/// (rad/s, rad/s^2, or m for prismatic joints).
pub const MAX_RATE: f64 = 1e6;

/// What a trajectory file's columns are named: positions, rates and
/// accelerations, one per joint or task axis.
struct Columns {
    q: Vec<String>,
    qd: Vec<String>,
    qdd: Vec<String>,
}

/// Samples of a joint trajectory, one column of samples per joint: at
/// least two samples, at increasing times (what [`Trajectory::load`] checks).
#[derive(Clone, Debug, PartialEq)]
pub struct Trajectory {
    /// The file as the scenario names it.
    file: String,
    /// Sample times (s), strictly increasing.
    t: Vec<f64>,
    /// Joint positions, per joint per sample.
    q: Vec<Vec<f64>>,
    /// Joint velocities, per joint per sample (given or estimated).
    qd: Vec<Vec<f64>>,
    /// Joint accelerations, per joint per sample (given or estimated).
    qdd: Vec<Vec<f64>>,
    /// Start over after the last sample instead of holding it.
    periodic: bool,
}

impl Trajectory {
    /// Reads `path` (`display` as the scenario names it) for a robot of
    /// `dof` joints.
    ///
    /// # Errors
    /// The file's own errors (line and column), a missing `t` or `q`
    /// column, a `q` column past the robot's joints, fewer than two
    /// samples, or times that do not increase.
    pub fn load(path: &Path, display: &str, dof: usize, periodic: bool) -> Result<Self, Error> {
        let table = read_csv(path, display, MAX_TRAJECTORY_BYTES)?;
        let extra = format!("q{}", dof + 1);
        if table.has_column(&extra)? {
            return Err(Error::invalid(
                display,
                "",
                format!("has a column `{extra}`: the robot has {dof} joints (a trajectory for another robot?)"),
            ));
        }
        let name = |prefix: &str| (1..=dof).map(|j| format!("{prefix}{j}")).collect();
        let columns = Columns {
            q: name("q"),
            qd: name("qd"),
            qdd: name("qdd"),
        };
        Trajectory::from_table(&table, display, &columns, periodic)
    }

    /// Reads a task trajectory from `path`: `t` and the task's linear
    /// coordinates `axes` (of `x`, `y`, `z`: the tool's position in the
    /// base frame, m), optionally their rates `xd`.. and accelerations
    /// `xdd`..; interpolated as a joint trajectory is.
    ///
    /// # Errors
    /// As [`Trajectory::load`], for the axes' columns.
    pub fn load_task(
        path: &Path,
        display: &str,
        axes: &[&str],
        periodic: bool,
    ) -> Result<Self, Error> {
        let table = read_csv(path, display, MAX_TRAJECTORY_BYTES)?;
        let name = |suffix: &str| axes.iter().map(|a| format!("{a}{suffix}")).collect();
        let columns = Columns {
            q: name(""),
            qd: name("d"),
            qdd: name("dd"),
        };
        Trajectory::from_table(&table, display, &columns, periodic)
    }

    /// The trajectory of `table`'s columns.
    fn from_table(
        table: &Table,
        display: &str,
        columns: &Columns,
        periodic: bool,
    ) -> Result<Self, Error> {
        let t = table.required("t")?;
        if t.len() < 2 {
            return Err(Error::invalid(
                display,
                "t",
                "needs at least 2 samples to interpolate between",
            ));
        }
        if let Some(k) = t.windows(2).position(|w| w[1] <= w[0]) {
            return Err(Error::invalid(
                display,
                "t",
                format!(
                    "must increase: sample {} is at {} s, sample {} at {} s",
                    k + 1,
                    t[k],
                    k + 2,
                    t[k + 1]
                ),
            ));
        }
        // Closer samples make the interpolating quintic's coefficients
        // overflow (samples 1e-300 s apart surfaced as "h is NaN").
        if let Some(k) = t.windows(2).position(|w| w[1] - w[0] < MIN_STEP) {
            return Err(Error::invalid(
                display,
                "t",
                format!(
                    "samples {} and {} are {:e} s apart; a trajectory's samples must be at least {MIN_STEP:e} s apart",
                    k + 1,
                    k + 2,
                    t[k + 1] - t[k]
                ),
            ));
        }
        let derivative = |x: &Vec<Vec<f64>>| x.iter().map(|x| differentiate(&t, x)).collect();
        let q = table.columns(&columns.q, true)?.unwrap_or_default();
        let qd = table
            .columns(&columns.qd, false)?
            .unwrap_or_else(|| derivative(&q));
        let qdd = table
            .columns(&columns.qdd, false)?
            .unwrap_or_else(|| derivative(&qd));
        for (names, values) in [(&columns.qd, &qd), (&columns.qdd, &qdd)] {
            for (name, column) in names.iter().zip(values.iter()) {
                if let Some(k) = column.iter().position(|x| x.is_nan() || x.abs() > MAX_RATE) {
                    return Err(Error::invalid(
                        display,
                        name,
                        format!(
                            "is {:e} at sample {} (t = {} s), past {MAX_RATE:e}: no joint or tool moves so; is t in seconds?",
                            column[k],
                            k + 1,
                            t[k]
                        ),
                    ));
                }
            }
        }
        Ok(Trajectory {
            file: display.to_string(),
            t,
            q,
            qd,
            qdd,
            periodic,
        })
    }

    /// The file as the scenario names it.
    pub fn file(&self) -> &str {
        &self.file
    }

    /// The sample times (s).
    pub fn times(&self) -> &[f64] {
        &self.t
    }

    /// q, qd and qdd of sample `k`, as the file gives them or estimated.
    pub fn sample(&self, k: usize) -> Option<[Vec<f64>; 3]> {
        (k < self.t.len()).then(|| self.row(k))
    }

    /// q, qd and qdd of the first sample (there are always two or more).
    pub fn first(&self) -> [Vec<f64>; 3] {
        self.row(0)
    }

    /// Sample `k` (in range) across the joints.
    fn row(&self, k: usize) -> [Vec<f64>; 3] {
        [&self.q, &self.qd, &self.qdd].map(|x| x.iter().map(|joint| joint[k]).collect())
    }

    /// q, qd and qdd at time `t`.
    pub fn at(&self, t: f64) -> [Vec<f64>; 3] {
        let (n, first, last) = (self.t.len(), self.t[0], self.t[self.t.len() - 1]);
        let t = if self.periodic && t > last {
            first + (t - first).rem_euclid(last - first)
        } else {
            t
        };
        // Samples at or before t.
        let after = self.t.partition_point(|&tk| tk <= t);
        if after > 0 && self.t[after - 1] == t {
            return self.row(after - 1);
        }
        if after == 0 || after == n {
            // Before the first sample or after the last: its q, at rest.
            let [q, _, _] = self.row(after.min(n - 1));
            let rest = vec![0.0; q.len()];
            return [q, rest.clone(), rest];
        }
        let k = after - 1;
        let h = self.t[k + 1] - self.t[k];
        let s = (t - self.t[k]) / h;
        let b = hermite::at(s);
        let joint = |j: usize| {
            let (q, qd, qdd) = (&self.q[j], &self.qd[j], &self.qdd[j]);
            let sample = |k: usize| [q[k], qd[k], qdd[k]];
            hermite::combine(&b, h, sample(k), sample(k + 1))
        };
        let values: Vec<[f64; 3]> = (0..self.q.len()).map(joint).collect();
        [0, 1, 2].map(|d| values.iter().map(|v| v[d]).collect())
    }
}
