//! A joint trajectory from a CSV file: what a scenario's
//! `reference.trajectory` follows, e.g. the excitation `projdyn excite`
//! writes.
//!
//! ```text
//! file     t, q1..qn [, qd1..qdn] [, qdd1..qddn]    (t strictly increasing)
//! missing  qd, qdd: three-point differences of q (then of qd) in t
//! between  samples k, k+1: the quintic Hermite through q, qd, qdd at both,
//!          so q, qd and qdd are continuous and match the file at its samples
//! after    the last sample: `periodic` starts over from the first (t wraps
//!          modulo the span), otherwise the last q is held at rest
//! ```

use crate::error::Error;
use crate::measured::{read_csv, Table};
use std::path::Path;

/// The largest trajectory file read (bytes): about a million samples of a
/// 7-joint arm, some 200 MB in memory.
pub const MAX_TRAJECTORY_BYTES: u64 = 64 << 20;

/// Samples of a joint trajectory, per sample one value per joint: at least
/// two, at increasing times (what [`Trajectory::load`] checks).
#[derive(Clone, Debug, PartialEq)]
pub struct Trajectory {
    /// The file as the scenario names it.
    file: String,
    /// Sample times (s), strictly increasing.
    t: Vec<f64>,
    /// Joint positions at each sample.
    q: Vec<Vec<f64>>,
    /// Joint velocities at each sample (given or estimated).
    qd: Vec<Vec<f64>>,
    /// Joint accelerations at each sample (given or estimated).
    qdd: Vec<Vec<f64>>,
    /// Start over after the last sample instead of holding it.
    periodic: bool,
}

/// The quintic Hermite basis on s in [0, 1], coefficients of s^0..s^5, in
/// the order p0, h v0, h^2 a0, p1, h v1, h^2 a1.
const HERMITE: [[f64; 6]; 6] = [
    [1.0, 0.0, 0.0, -10.0, 15.0, -6.0],
    [0.0, 1.0, 0.0, -6.0, 8.0, -3.0],
    [0.0, 0.0, 0.5, -1.5, 1.5, -0.5],
    [0.0, 0.0, 0.0, 10.0, -15.0, 6.0],
    [0.0, 0.0, 0.0, -4.0, 7.0, -3.0],
    [0.0, 0.0, 0.0, 0.5, -1.0, 0.5],
];

/// A basis polynomial and its first two derivatives at s.
fn basis(c: &[f64; 6], s: f64) -> [f64; 3] {
    let mut out = [0.0; 3];
    for (k, ck) in c.iter().enumerate() {
        let k = k as i32;
        out[0] += ck * s.powi(k);
        if k >= 1 {
            out[1] += ck * f64::from(k) * s.powi(k - 1);
        }
        if k >= 2 {
            out[2] += ck * f64::from(k * (k - 1)) * s.powi(k - 2);
        }
    }
    out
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
        let extra = format!("q{}", dof + 1);
        if table.column(&extra).is_some() {
            return Err(Error::invalid(
                display,
                "",
                format!("has a column `{extra}`: the robot has {dof} joints (a trajectory for another robot?)"),
            ));
        }
        let q = per_sample(&table, "q", dof)?.ok_or_else(|| {
            Error::invalid(
                display,
                "",
                format!(
                    "has no column `q1` (the header: {})",
                    table.header.join(", ")
                ),
            )
        })?;
        let qd = per_sample(&table, "qd", dof)?.unwrap_or_else(|| differences(&t, &q));
        let qdd = per_sample(&table, "qdd", dof)?.unwrap_or_else(|| differences(&t, &qd));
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
    pub fn sample(&self, k: usize) -> Option<[&[f64]; 3]> {
        Some([self.q.get(k)?, self.qd.get(k)?, self.qdd.get(k)?])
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
            let k = after - 1;
            return [self.q[k].clone(), self.qd[k].clone(), self.qdd[k].clone()];
        }
        if after == 0 || after == n {
            // Before the first sample or after the last: its q, at rest.
            let q = self.q[after.min(n - 1)].clone();
            let rest = vec![0.0; q.len()];
            return [q, rest.clone(), rest];
        }
        let k = after - 1;
        let h = self.t[k + 1] - self.t[k];
        let s = (t - self.t[k]) / h;
        let b = HERMITE.map(|c| basis(&c, s));
        let joint = |j: usize| {
            let weights = [
                self.q[k][j],
                h * self.qd[k][j],
                h * h * self.qdd[k][j],
                self.q[k + 1][j],
                h * self.qd[k + 1][j],
                h * h * self.qdd[k + 1][j],
            ];
            let mut out = [0.0; 3];
            for (w, bi) in weights.iter().zip(&b) {
                for (o, d) in out.iter_mut().zip(bi) {
                    *o += w * d;
                }
            }
            [out[0], out[1] / h, out[2] / (h * h)]
        };
        let values: Vec<[f64; 3]> = (0..self.q[k].len()).map(joint).collect();
        [0, 1, 2].map(|d| values.iter().map(|v| v[d]).collect())
    }
}

/// Columns `prefix1..prefixN` as one row per sample; `None` when none of
/// them is there.
fn per_sample(table: &Table, prefix: &str, dof: usize) -> Result<Option<Vec<Vec<f64>>>, Error> {
    if table.column(&format!("{prefix}1")).is_none() {
        return Ok(None);
    }
    let columns = (1..=dof)
        .map(|j| table.required(&format!("{prefix}{j}")))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(Some(
        (0..table.rows.len())
            .map(|s| columns.iter().map(|c| c[s]).collect())
            .collect(),
    ))
}

/// Three-point derivative of per-sample rows over non-uniform `t`
/// (one-sided at the ends).
fn differences(t: &[f64], x: &[Vec<f64>]) -> Vec<Vec<f64>> {
    let n = t.len();
    (0..n)
        .map(|k| {
            let (a, b) = (k.saturating_sub(1), (k + 1).min(n - 1));
            let dt = t[b] - t[a];
            x[b].iter()
                .zip(&x[a])
                .map(|(xb, xa)| (xb - xa) / dt)
                .collect()
        })
        .collect()
}
