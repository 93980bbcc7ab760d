//! Measured samples for identification: a CSV of time, joint positions and
//! torques, with joint velocities and accelerations optional, and the
//! velocities and accelerations estimated where they are absent.
//!
//! ```text
//! header   t, q1..qn, tau1..taun [, qd1..qdn, qdd1..qddn]   (any order, more columns ignored)
//! estimate q and tau low-passed without phase: a fourth-order Butterworth
//!          filter run forward, then backward (cutoff --cutoff, 10 Hz by default)
//!          qd, qdd by central differences of the filtered q; the first and
//!          last 3 fs / fc samples, where the filter settles, are dropped
//! lag      tau compared with the motion --torque-lag s earlier: tau(t + lag),
//!          linearly interpolated, against q(t) (samples it runs past are dropped)
//! decimate every k-th sample kept, after the low-pass; by default, where the
//!          low-pass ran, k = floor(0.4 fs / fc): the kept rate is 2.5 times the
//!          cutoff, so the filtered noise is about white again and the standard
//!          deviations, which assume it white, hold (Gautier's decimation)
//! ```

use crate::error::{Error, ErrorKind, Location};
use crate::identify::Observation;
use nalgebra::SVector;
use std::io::Read;
use std::path::Path;

/// The largest samples file read (bytes).
pub const MAX_CSV_BYTES: u64 = 512 << 20;

/// A samples file: its header and numeric rows.
#[derive(Clone, Debug, PartialEq)]
pub struct Table {
    /// The file as the user named it.
    pub file: String,
    /// Column names.
    pub header: Vec<String>,
    /// Rows, each as long as the header.
    pub rows: Vec<Vec<f64>>,
}

/// How velocities and accelerations are estimated and samples thinned.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Preparation {
    /// Low-pass cutoff (Hz) for estimated qd and qdd.
    pub cutoff: f64,
    /// Keep every `decimate`-th sample; `None`: floor(0.4 fs / fc) where
    /// qd and qdd are estimated, else every sample.
    pub decimate: Option<usize>,
    /// How long (s) the torque samples lag the motion they belong to;
    /// negative when they lead it, as a torque held from its sample's time
    /// over a control period T does (by T / 2).
    pub torque_lag: f64,
}

impl Default for Preparation {
    fn default() -> Self {
        Preparation {
            cutoff: 10.0,
            decimate: None,
            torque_lag: 0.0,
        }
    }
}

/// The samples identification fits, as prepared.
#[derive(Clone, Debug, PartialEq)]
pub struct Prepared<const N: usize> {
    /// Each kept sample's time (s).
    pub t: Vec<f64>,
    /// Each kept sample.
    pub observations: Vec<Observation<N>>,
    /// The decimation used.
    pub decimate: usize,
}

fn at_line(file: &str, line: usize, column: usize, message: String) -> Error {
    Error {
        location: Location {
            file: file.to_string(),
            line_col: Some((line, column)),
            ..Location::default()
        },
        kind: ErrorKind::Invalid { message },
    }
}

/// Reads a samples file (bounded in size).
///
/// # Errors
/// The file cannot be read, is too large, has no header or no rows, or a
/// row with a wrong field count or a field that is not a finite number
/// (named by line and column).
pub fn read_csv(path: &Path, display: &str, max_bytes: u64) -> Result<Table, Error> {
    let file = std::fs::File::open(path)
        .map_err(|e| Error::at(display, "", ErrorKind::Read(e.to_string())))?;
    let mut text = String::new();
    file.take(max_bytes + 1)
        .read_to_string(&mut text)
        .map_err(|e| Error::at(display, "", ErrorKind::Read(e.to_string())))?;
    if text.len() as u64 > max_bytes {
        return Err(Error::invalid(
            display,
            "",
            format!("is larger than {max_bytes} bytes"),
        ));
    }
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'));
    let Some((_, header_line)) = lines.next() else {
        return Err(Error::invalid(
            display,
            "",
            "is empty; the first line names the columns (t, q1.., tau1..)",
        ));
    };
    let header: Vec<String> = header_line
        .split(',')
        .map(|h| h.trim().to_string())
        .collect();
    let mut rows = Vec::new();
    for (index, line) in lines {
        let mut row = Vec::with_capacity(header.len());
        let mut column = 1;
        for field in line.split(',') {
            let value: f64 = field.trim().parse().map_err(|_| {
                at_line(
                    display,
                    index + 1,
                    column,
                    format!("`{}` is not a number", field.trim()),
                )
            })?;
            if !value.is_finite() {
                return Err(at_line(
                    display,
                    index + 1,
                    column,
                    format!("`{}` is not finite", field.trim()),
                ));
            }
            row.push(value);
            column += field.chars().count() + 1;
        }
        if row.len() != header.len() {
            return Err(at_line(
                display,
                index + 1,
                1,
                format!(
                    "has {} fields; the header names {}",
                    row.len(),
                    header.len()
                ),
            ));
        }
        rows.push(row);
    }
    if rows.is_empty() {
        return Err(Error::invalid(display, "", "has a header but no samples"));
    }
    Ok(Table {
        file: display.to_string(),
        header,
        rows,
    })
}

impl Table {
    pub(crate) fn column(&self, name: &str) -> Option<Vec<f64>> {
        let k = self.header.iter().position(|h| h == name)?;
        Some(self.rows.iter().map(|r| r[k]).collect())
    }

    pub(crate) fn required(&self, name: &str) -> Result<Vec<f64>, Error> {
        self.column(name).ok_or_else(|| {
            Error::invalid(
                &self.file,
                "",
                format!(
                    "has no column `{name}` (the header: {})",
                    self.header.join(", ")
                ),
            )
        })
    }

    /// Per joint, the columns `prefix1..prefix{count}`, or None if none
    /// is there and they are not `required`; some but not all is an error
    /// naming the first missing one.
    pub(crate) fn joint_columns(
        &self,
        prefix: &str,
        count: usize,
        required: bool,
    ) -> Result<Option<Vec<Vec<f64>>>, Error> {
        let present = (1..=count)
            .filter(|j| self.column(&format!("{prefix}{j}")).is_some())
            .count();
        if present == 0 && !required {
            return Ok(None);
        }
        (1..=count)
            .map(|j| self.required(&format!("{prefix}{j}")))
            .collect::<Result<Vec<_>, _>>()
            .map(Some)
    }

    /// [`Table::joint_columns`] for an `N`-joint robot.
    fn joints<const N: usize>(
        &self,
        prefix: &str,
        required: bool,
    ) -> Result<Option<[Vec<f64>; N]>, Error> {
        Ok(self.joint_columns(prefix, N, required)?.map(|columns| {
            let mut columns = columns.into_iter();
            std::array::from_fn(|_| columns.next().unwrap_or_default())
        }))
    }
}

/// The identification samples of `table` for an `N`-joint robot, and
/// their times.
///
/// # Errors
/// A missing column; times that do not increase uniformly where qd and qdd
/// must be estimated.
pub fn observations<const N: usize>(
    table: &Table,
    preparation: &Preparation,
) -> Result<Prepared<N>, Error> {
    let t = table.required("t")?;
    let q = table
        .joints::<N>("q", true)?
        .unwrap_or_else(|| std::array::from_fn(|_| Vec::new()));
    let tau = table
        .joints::<N>("tau", true)?
        .unwrap_or_else(|| std::array::from_fn(|_| Vec::new()));
    let given = (
        table.joints::<N>("qd", false)?,
        table.joints::<N>("qdd", false)?,
    );
    let (q, qd, qdd, tau, range, decimate) = match given {
        (Some(qd), Some(qdd)) => (q, qd, qdd, tau, 0..t.len(), 1),
        _ => {
            let dt = uniform_step(table, &t)?;
            let (fs, fc) = (1.0 / dt, preparation.cutoff);
            if !(fc > 0.0 && fc < 0.5 * fs) {
                return Err(Error::invalid(
                    &table.file,
                    "",
                    format!(
                        "--cutoff {fc} Hz must lie between 0 and half the sampling rate ({:.4} Hz)",
                        0.5 * fs
                    ),
                ));
            }
            let filtered = q.map(|x| zero_phase_low_pass(&x, fc / fs));
            let qd = filtered.clone().map(|x| differentiate(&t, &x));
            let qdd = qd.clone().map(|x| differentiate(&t, &x));
            let tau = tau.map(|x| zero_phase_low_pass(&x, fc / fs));
            // The Q = 1.31 section rings longest: e^-7 of a step is left after 3 / fc.
            let edge = (3.0 * fs / fc).ceil() as usize;
            let white = ((0.4 * fs / fc).floor() as usize).max(1);
            (
                filtered,
                qd,
                qdd,
                tau,
                edge.min(t.len())..t.len().saturating_sub(edge),
                white,
            )
        }
    };
    let lag = preparation.torque_lag;
    let tau = tau.map(|x| shifted(&t, &x, lag));
    let step = preparation.decimate.unwrap_or(decimate).max(1);
    let vector =
        |columns: &[Vec<f64>; N], s: usize| SVector::<f64, N>::from_fn(|j, _| columns[j][s]);
    let (first, last) = (t[0], t[t.len() - 1]);
    let kept: Vec<usize> = range
        .filter(|&s| (first..=last).contains(&(t[s] + lag)))
        .step_by(step)
        .collect();
    let observations = kept
        .iter()
        .map(|&s| Observation {
            q: vector(&q, s),
            qd: vector(&qd, s),
            qdd: vector(&qdd, s),
            tau: vector(&tau, s),
        })
        .collect();
    Ok(Prepared {
        t: kept.iter().map(|&s| t[s]).collect(),
        observations,
        decimate: step,
    })
}

/// `x` at `t[s] + lag` for every sample s, linear between samples (held
/// at the ends: those samples are dropped by the caller).
fn shifted(t: &[f64], x: &[f64], lag: f64) -> Vec<f64> {
    let n = t.len();
    if lag == 0.0 || n < 2 {
        return x.to_vec();
    }
    t.iter()
        .map(|&ts| {
            let at = ts + lag;
            let k = t.partition_point(|&tk| tk <= at).clamp(1, n - 1);
            let (t0, t1) = (t[k - 1], t[k]);
            let w = ((at - t0) / (t1 - t0)).clamp(0.0, 1.0);
            x[k - 1] + w * (x[k] - x[k - 1])
        })
        .collect()
}

/// The sampling step, which the filter needs uniform (within 1 %).
fn uniform_step(table: &Table, t: &[f64]) -> Result<f64, Error> {
    if t.len() < 3 {
        return Err(Error::invalid(
            &table.file,
            "t",
            "needs at least 3 samples to estimate qd and qdd",
        ));
    }
    let dt = (t[t.len() - 1] - t[0]) / (t.len() - 1) as f64;
    for (i, pair) in t.windows(2).enumerate() {
        let step = pair[1] - pair[0];
        if !(step > 0.0 && (step - dt).abs() <= 0.01 * dt) {
            return Err(Error::invalid(
                &table.file,
                "t",
                format!("samples {} and {} are {step} s apart; estimating qd and qdd needs a uniform step ({dt} s), or give qd1.. and qdd1.. columns", i + 1, i + 2),
            ));
        }
    }
    Ok(dt)
}

/// A fourth-order Butterworth low-pass at `cutoff` (a fraction of the
/// sampling rate) run forward and backward: no phase lag, the magnitude
/// squared, 1 / (1 + (f / fc)^8). Fourth order because q is differentiated
/// twice: white encoder noise in qdd grows as f^4, which a second-order
/// filter run both ways (f^-4) would leave flat up to the Nyquist rate.
/// The ends are padded with the signal's point reflection so the filter
/// starts near its steady state.
pub fn zero_phase_low_pass(x: &[f64], cutoff: f64) -> Vec<f64> {
    let n = x.len();
    if n < 2 {
        return x.to_vec();
    }
    let pad = (3.0 / cutoff).ceil().min((n - 1) as f64) as usize;
    let mut signal = Vec::with_capacity(n + 2 * pad);
    signal.extend((1..=pad).rev().map(|i| 2.0 * x[0] - x[i]));
    signal.extend_from_slice(x);
    signal.extend((1..=pad).map(|i| 2.0 * x[n - 1] - x[n - 1 - i]));
    // The fourth-order Butterworth's two sections: Q = 1 / (2 cos(k pi / 8)), k = 1, 3.
    let sections = [1.0, 3.0].map(|k: f64| 0.5 / (k * std::f64::consts::PI / 8.0).cos());
    for _ in 0..2 {
        for q in sections {
            signal = biquad_low_pass(&signal, cutoff, q);
        }
        signal.reverse();
    }
    signal[pad..pad + n].to_vec()
}

/// One second-order low-pass section of quality `q` at `cutoff` (a
/// fraction of the sampling rate), by the bilinear transform with the
/// cutoff prewarped; started at rest on the signal's first value.
fn biquad_low_pass(signal: &[f64], cutoff: f64, q: f64) -> Vec<f64> {
    let k = (std::f64::consts::PI * cutoff).tan();
    let norm = 1.0 / (1.0 + k / q + k * k);
    let b0 = k * k * norm;
    let (b1, b2) = (2.0 * b0, b0);
    let a1 = 2.0 * (k * k - 1.0) * norm;
    let a2 = (1.0 - k / q + k * k) * norm;
    let start = signal.first().copied().unwrap_or(0.0);
    let (mut x1, mut x2, mut y1, mut y2) = (start, start, start, start);
    signal
        .iter()
        .map(|&x0| {
            let y0 = b0 * x0 + b1 * x1 + b2 * x2 - a1 * y1 - a2 * y2;
            (x2, x1, y2, y1) = (x1, x0, y1, y0);
            y0
        })
        .collect()
}

/// Central differences of `x` over the sample times `t` (which need not
/// be uniform), one-sided at the ends; zero for fewer than two samples.
pub fn differentiate(t: &[f64], x: &[f64]) -> Vec<f64> {
    let n = x.len().min(t.len());
    if n < 2 {
        return vec![0.0; x.len()];
    }
    (0..n)
        .map(|i| {
            let (a, b) = (i.saturating_sub(1), (i + 1).min(n - 1));
            (x[b] - x[a]) / (t[b] - t[a])
        })
        .collect()
}
