//! Measured samples for identification: a CSV of time, joint positions and
//! torques, with joint velocities and accelerations optional, and the
//! velocities and accelerations estimated where they are absent.
//!
//! ```text
//! header   t, q1..qn, tau1..taun [, qd1..qdn, qdd1..qddn]   (any order, more columns ignored)
//! estimate q and tau low-passed without phase: a fourth-order Butterworth
//!          filter run forward, then backward (cutoff --cutoff, 10 Hz by default)
//!          qd, qdd by fourth-order central differences of the filtered q
//!          (second-order ones, twice, scaled qdd by 1 - (w dt)^2 / 3: 5e-4 at
//!          1.25 Hz sampled at 200 Hz, which a payload's inertias, a thousandth
//!          of the arm's, read as a 1 % bias); the first and
//!          last 3 fs / fc samples, where the filter settles, are dropped
//! lag      tau compared with the motion --torque-lag s earlier: tau(t + lag),
//!          linearly interpolated, against q(t) (samples it runs past are dropped)
//! sliding each joint's rows left out within --reversal-window s of a sign
//!          change (or a zero) of its qd: there the joint sticks (its friction
//!          anything within +-Fc, not Fc sgn(qd)), the sign of an estimated qd
//!          is uncertain, and the low-passed torque smears the Coulomb step
//!          over about 1 / fc each side while sgn(qd) in the regressor jumps;
//!          1 / fc by default where the low-pass ran, 0 (only the zeros) else;
//!          by default only on joints whose Coulomb friction a first fit over
//!          every row finds (Fc_j over 3 of its standard deviations and over
//!          the joint's torque noise): a
//!          joint without it neither sticks nor steps, and its rows at
//!          reversals, where qdd peaks, carry the most of the inertias
//! decimate every k-th sample kept, after the low-pass; by default, where the
//!          low-pass ran, k = floor(0.4 fs / fc): the kept rate is 2.5 times the
//!          cutoff, so the filtered noise is about white again and the standard
//!          deviations, which assume it white, hold (Gautier's decimation)
//! ```

use crate::identify::Observation;
use crate::noise::{sigma_above_cutoff, DataNoise, Gains};
use nalgebra::SVector;
use projdyn_input::{Error, Table};

/// The largest samples file read (bytes).
pub const MAX_CSV_BYTES: u64 = 512 << 20;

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
    /// How long (s) each side of a joint's velocity reversal its rows are
    /// left out of the fit; `None`: 1 / cutoff where qd is estimated, 0
    /// where it is given (module docs).
    pub reversal_window: Option<f64>,
}

impl Default for Preparation {
    fn default() -> Self {
        Preparation {
            cutoff: 10.0,
            decimate: None,
            torque_lag: 0.0,
            reversal_window: None,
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
    /// Per kept sample, whether each joint's row is away from its
    /// velocity reversals (module docs).
    pub sliding: Vec<[bool; N]>,
    /// Whether the window was given (`--reversal-window`): then every
    /// joint's rows near reversals are left out, else only those of joints
    /// whose Coulomb friction the data shows ([`crate::identify_prepared`]).
    pub window_given: bool,
    /// The decimation used.
    pub decimate: usize,
    /// The measured signals' noise, where it can be read (a uniform
    /// sampling step and enough samples): [`crate::noise`].
    pub noise: Option<DataNoise>,
}

/// Per-joint columns of a table, for an `N`-joint robot.
trait JointColumns {
    /// [`Table::joint_columns`] for an `N`-joint robot.
    fn joints<const N: usize>(
        &self,
        prefix: &str,
        required: bool,
    ) -> Result<Option<[Vec<f64>; N]>, Error>;
}

impl JointColumns for Table {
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
    in_time_order(table, &t)?;
    no_more_joints(table, N)?;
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
    let estimated = !matches!(given, (Some(_), Some(_)));
    let (q, qd, qdd, tau, coulomb, range, decimate, noise) = match given {
        (Some(qd), Some(qdd)) => {
            let noise = given_noise(table, &t, &tau, preparation.cutoff);
            let coulomb = qd
                .clone()
                .map(|x| x.iter().map(|v| projdyn::friction::sign(*v)).collect());
            (q, qd, qdd, tau, coulomb, 0..t.len(), 1, noise)
        }
        _ => {
            let dt = uniform_step(table, &t)?;
            let (fs, fc) = (1.0 / dt, preparation.cutoff);
            if !(fc > 0.0 && fc < 0.5 * fs) {
                return Err(Error::invalid(
                    &table.file,
                    "",
                    format!(
                        "--cutoff {} Hz must lie between 0 and half the sampling rate ({} Hz)",
                        projdyn_input::number::exact(fc),
                        projdyn_input::number::shown(0.5 * fs, 4)
                    ),
                ));
            }
            let cutoff = fc / fs;
            let filtered = q.clone().map(|x| zero_phase_low_pass(&x, cutoff));
            let qd = filtered.clone().map(|x| derivative(&x, dt));
            let qdd = qd.clone().map(|x| derivative(&x, dt));
            let filtered_tau = tau.clone().map(|x| zero_phase_low_pass(&x, cutoff));
            // The Coulomb step as the low-passed torque sees it.
            let coulomb = qd.clone().map(|x| {
                let sign: Vec<f64> = x.iter().map(|v| projdyn::friction::sign(*v)).collect();
                zero_phase_low_pass(&sign, cutoff)
            });
            // The Q = 1.31 section rings longest: e^-7 of a step is left after 3 / fc.
            let edge = (3.0 * fs / fc).ceil() as usize;
            let white = ((0.4 * fs / fc).floor() as usize).max(1);
            let range = edge.min(t.len())..t.len().saturating_sub(edge);
            let gains = Gains::of(cutoff, dt);
            let sigmas = |raw: &[Vec<f64>; N], low: &[Vec<f64>; N]| -> Option<Vec<f64>> {
                (0..N)
                    .map(|j| sigma_above_cutoff(&raw[j], &low[j], range.clone(), gains.high))
                    .collect()
            };
            let noise = sigmas(&tau, &filtered_tau)
                .zip(sigmas(&q, &filtered))
                .map(|(tau, q)| DataNoise {
                    tau,
                    q,
                    tau_gain: gains.low,
                    qdd_gain: gains.acceleration,
                });
            (
                filtered,
                qd,
                qdd,
                filtered_tau,
                coulomb,
                range,
                white,
                noise,
            )
        }
    };
    let lag = preparation.torque_lag;
    let tau = tau.map(|x| shifted(&t, &x, lag));
    let window = preparation.reversal_window.unwrap_or(if estimated {
        1.0 / preparation.cutoff
    } else {
        0.0
    });
    let sliding = qd.clone().map(|x| away_from_reversals(&t, &x, window));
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
            coulomb: vector(&coulomb, s),
        })
        .collect();
    Ok(Prepared {
        t: kept.iter().map(|&s| t[s]).collect(),
        sliding: kept
            .iter()
            .map(|&s| std::array::from_fn(|j| sliding[j][s]))
            .collect(),
        window_given: preparation.reversal_window.is_some(),
        observations,
        decimate: step,
        noise,
    })
}

/// The derivative of `x` sampled every `dt` s: fourth-order central
/// differences, (x[k-2] - 8 x[k-1] + 8 x[k+1] - x[k+2]) / (12 dt), whose
/// error on a sinusoid is (w dt)^4 / 30 of it; second-order ones next to
/// the ends and one-sided at them (samples the filter's edges drop).
pub fn derivative(x: &[f64], dt: f64) -> Vec<f64> {
    let n = x.len();
    if n < 2 {
        return vec![0.0; n];
    }
    (0..n)
        .map(|k| {
            if k >= 2 && k + 2 < n {
                (x[k - 2] - 8.0 * x[k - 1] + 8.0 * x[k + 1] - x[k + 2]) / (12.0 * dt)
            } else {
                let (a, b) = (k.saturating_sub(1), (k + 1).min(n - 1));
                (x[b] - x[a]) / ((b - a) as f64 * dt)
            }
        })
        .collect()
}

/// Per sample, whether `qd` keeps its sign over `window` s each side: no
/// zero and no sign change between any two samples within it.
fn away_from_reversals(t: &[f64], qd: &[f64], window: f64) -> Vec<bool> {
    let n = qd.len().min(t.len());
    // A reversal at sample s: qd is zero there, or changes sign from s - 1 to s.
    let reversal: Vec<bool> = (0..n)
        .map(|s| qd[s] == 0.0 || (s > 0 && qd[s - 1] * qd[s] < 0.0))
        .collect();
    // The time of the nearest reversal at or before, and at or after, each sample.
    let mut before = vec![f64::NEG_INFINITY; n];
    let mut last = f64::NEG_INFINITY;
    for s in 0..n {
        if reversal[s] {
            last = t[s];
        }
        before[s] = last;
    }
    let mut next = f64::INFINITY;
    (0..n)
        .rev()
        .map(|s| {
            // A sign change lies between s - 1 and s: it reaches back to s - 1.
            if reversal[s] {
                next = if s > 0 && qd[s] != 0.0 {
                    t[s - 1]
                } else {
                    t[s]
                };
            }
            t[s] - before[s] > window && next - t[s] > window && !reversal[s]
        })
        .collect::<Vec<bool>>()
        .into_iter()
        .rev()
        .collect()
}

/// The torque noise of samples whose qd and qdd are given (the fit's
/// torques unfiltered), read above `cutoff` Hz where the step is uniform.
fn given_noise<const N: usize>(
    table: &Table,
    t: &[f64],
    tau: &[Vec<f64>; N],
    cutoff: f64,
) -> Option<DataNoise> {
    let dt = uniform_step(table, t).ok()?;
    let cutoff = cutoff * dt;
    if !(cutoff > 0.0 && cutoff < 0.5) {
        return None;
    }
    let edge = (3.0 / cutoff).ceil() as usize;
    let range = edge.min(t.len())..t.len().saturating_sub(edge);
    let high_gain = Gains::of(cutoff, dt).high;
    let tau = tau
        .iter()
        .map(|x| sigma_above_cutoff(x, &zero_phase_low_pass(x, cutoff), range.clone(), high_gain))
        .collect::<Option<Vec<f64>>>()?;
    Some(DataNoise {
        tau,
        q: vec![0.0; N],
        tau_gain: 1.0,
        qdd_gain: 0.0,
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

/// Samples one after the other in time: a shuffled or repeated time
/// would be fitted silently wrong (the torque lag reads neighbours).
fn in_time_order(table: &Table, t: &[f64]) -> Result<(), Error> {
    match t
        .windows(2)
        .position(|pair| pair[1].partial_cmp(&pair[0]) != Some(std::cmp::Ordering::Greater)) {
        None => Ok(()),
        Some(i) => Err(Error::invalid(
            &table.file,
            "t",
            format!(
                "sample {} at {} s does not come after sample {} at {} s; samples must be in increasing time",
                i + 2,
                t[i + 1],
                i + 1,
                t[i]
            ),
        )),
    }
}

/// No column of a joint past the robot's `n`: a 3-joint file fitted as a
/// 2-joint robot would leave its third joint out silently.
fn no_more_joints(table: &Table, n: usize) -> Result<(), Error> {
    for prefix in ["q", "qd", "qdd", "tau"] {
        let extra = format!("{prefix}{}", n + 1);
        if table.header.contains(&extra) {
            return Err(Error::invalid(
                &table.file,
                &extra,
                format!("the robot has {n} joints, and the file has a column `{extra}`: samples of another robot?"),
            ));
        }
    }
    Ok(())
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

#[cfg(test)]
mod tests {
    use super::*;

    /// The amplitude of `filtered` against a unit sine of `f` (a fraction
    /// of the sampling rate), over the middle half where the ends have settled,
    /// and the largest gap between the filtered and the scaled input (phase).
    fn response(f: f64, cutoff: f64) -> (f64, f64) {
        let n = 4000;
        let x: Vec<f64> = (0..n)
            .map(|s| (2.0 * std::f64::consts::PI * f * s as f64).sin())
            .collect();
        let y = zero_phase_low_pass(&x, cutoff);
        let middle = n / 4..3 * n / 4;
        let gain = y[middle.clone()]
            .iter()
            .fold(0.0_f64, |m, v| m.max(v.abs()));
        let phase = middle
            .map(|s| (y[s] - gain * x[s]).abs())
            .fold(0.0, f64::max);
        (gain, phase)
    }

    #[test]
    fn the_zero_phase_butterworth_passes_halves_and_stops_as_its_squared_magnitude_says() {
        // |H|^2 = 1 / (1 + (f / fc)^8), run forward and backward.
        let cutoff = 0.02;
        for (f, expected) in [(0.002, 1.0), (0.02, 0.5), (0.04, 1.0 / 257.0)] {
            let (gain, phase) = response(f, cutoff);
            assert!(
                (gain - expected).abs() < 0.01,
                "f = {f}: gain {gain}, expected {expected}"
            );
            assert!(
                phase < 0.01,
                "f = {f}: the output lags or leads the input by {phase}"
            );
        }
    }

    #[test]
    fn rows_within_the_window_of_a_reversal_or_a_rest_are_left_out() {
        // 100 Hz; qd changes sign between samples 50 and 51, and is zero at 80.
        let t: Vec<f64> = (0..120).map(|s| s as f64 * 0.01).collect();
        let qd: Vec<f64> = (0..120)
            .map(|s| match s {
                80 => 0.0,
                s if s <= 50 => 1.0,
                _ => -1.0,
            })
            .collect();
        let sliding = away_from_reversals(&t, &qd, 0.055);
        let left_out: Vec<usize> = (0..120).filter(|&s| !sliding[s]).collect();
        // 0.055 s each side of the change (from sample 50 back, from 51 on)
        // and of the rest.
        let expected: Vec<usize> = (45..=56).chain(75..=85).collect();
        assert_eq!(left_out, expected);
        // No window: only the zero and the two samples of the change.
        let sliding = away_from_reversals(&t, &qd, 0.0);
        let left_out: Vec<usize> = (0..120).filter(|&s| !sliding[s]).collect();
        assert_eq!(left_out, vec![50, 51, 80]);
    }

    #[test]
    fn the_fourth_order_derivative_of_a_sine_is_exact_to_its_error_bound() {
        // 1.25 Hz at 200 Hz: (w dt)^4 / 30 = 7.7e-8 of the amplitude.
        let (w, dt) = (std::f64::consts::TAU * 1.25, 0.005);
        let x: Vec<f64> = (0..400).map(|k| (w * k as f64 * dt).sin()).collect();
        let d = derivative(&x, dt);
        for (k, dk) in d.iter().enumerate().take(398).skip(2) {
            let exact = w * (w * k as f64 * dt).cos();
            assert!((dk - exact).abs() < 1e-7 * w, "{k}: {dk} against {exact}");
        }
    }

    #[test]
    fn a_constant_passes_the_low_pass_unchanged_to_its_ends() {
        let y = zero_phase_low_pass(&[2.5; 500], 0.05);
        assert!(y.iter().all(|v| (v - 2.5).abs() < 1e-9), "{:?}", &y[..5]);
    }
}
