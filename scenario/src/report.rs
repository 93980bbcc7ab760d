//! What a run achieved, per axis (each joint of a joint law, each task axis
//! of a task law, each force component): the error from the first sample on
//! the reference on, the steady error's max and mean over the settle window
//! and its final value; the bounds the scenario expects; and the thesis's
//! numbers beside the same figures.

use crate::figures::Figures;
use crate::format::{
    Agreement, Comparison, ConstraintSpec, ForceSpec, Metric, ModelSource, Scenario,
};
use crate::record::Recording;

/// One thesis number beside ours.
#[derive(Clone, Debug, PartialEq)]
pub struct Compared {
    /// What is compared.
    pub comparison: Comparison,
    /// Our value of the same metric on the same axis (None: no such axis).
    pub ours: Option<f64>,
    /// Its unit.
    pub unit: &'static str,
    /// Whether ours relates to the thesis's as `comparison.agreement` says.
    pub holds: bool,
    /// What the thesis's number became here.
    pub verdict: Verdict,
}

/// What a thesis number became in the replay.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Verdict {
    /// Ours within the stated factor of the thesis's.
    Reproduced,
    /// Ours at most the thesis's (a bound, not the same value).
    WithinBound,
    /// Ours outside what would reproduce it.
    NotReproduced,
}

impl Verdict {
    /// As the comparison table writes it.
    pub fn name(self) -> &'static str {
        match self {
            Verdict::Reproduced => "reproduced",
            Verdict::WithinBound => "within the stated bound",
            Verdict::NotReproduced => "NOT reproduced",
        }
    }
}

impl Compared {
    fn of(comparison: &Comparison, figures: &Figures) -> Self {
        let axis = figures.axis(&comparison.axis);
        let ours = axis.map(|a| a.value(comparison.metric));
        let holds = ours.is_some_and(|v| match comparison.agreement {
            Agreement::UpperBound => v <= comparison.thesis,
            Agreement::Factor(f) => v <= comparison.thesis * f && v * f >= comparison.thesis,
            Agreement::Differs => v > comparison.thesis,
        });
        // A number the file says differs but came out at most the
        // thesis's is reproduced after all (and the file's claim fails).
        let verdict = match (comparison.agreement, holds) {
            (Agreement::Factor(_), true) => Verdict::Reproduced,
            (Agreement::UpperBound, true) => Verdict::WithinBound,
            (Agreement::Differs, false) if ours.is_some() => Verdict::WithinBound,
            _ => Verdict::NotReproduced,
        };
        Compared {
            comparison: comparison.clone(),
            ours,
            unit: axis.map_or("", |a| a.unit),
            holds,
            verdict,
        }
    }
}

/// The figures of one run, as the tables show them.
#[derive(Clone, Debug, PartialEq)]
pub struct Summary {
    /// Scenario name.
    pub name: String,
    /// The plant (a bundled robot's name or the file as the scenario names
    /// it, and its table where that is compliant).
    pub plant: String,
    /// The controller's model when it is not the plant's own.
    pub model: Option<String>,
    /// Law name.
    pub law: &'static str,
    /// Passive joints, 1-based.
    pub passive: Vec<usize>,
    /// Position error unit: rad for joint laws, m for task laws.
    pub unit: &'static str,
    /// Largest error from the first sample on the reference on, over the
    /// joints (joint laws) or linear task axes.
    pub max_error: f64,
    /// Largest position error from `settle` to the end.
    pub steady_position_error: f64,
    /// The settle window (s): from `settle` to the end of the run.
    pub steady_window: (f64, f64),
    /// The worst position axis's trend over the window: its max |e| over
    /// the last half over that of the first (below 1: still falling).
    pub steady_trend: Option<f64>,
    /// Largest mean position error over the settle window.
    pub steady_mean_error: f64,
    /// Largest position error at the end.
    pub final_error: f64,
    /// Largest force error from `settle` to the end (force laws only).
    pub steady_force_error: Option<f64>,
    /// That error over the largest desired force component (force laws
    /// with a nonzero desired force).
    pub force_error_share: Option<f64>,
    /// Whether the file bounds the force error (`expect.steady_force_error`).
    pub force_bounded: bool,
    /// Largest orientation error from `settle` to the end (rad; task laws with rotations).
    pub steady_orientation_error: Option<f64>,
    /// Largest |tau_i| over the run (N m).
    pub peak_torque: f64,
    /// `Some(true)` when every bound the scenario states holds and every
    /// thesis number agrees as stated; `Some(false)` also for a run that
    /// ended early ([`Summary::failure`]).
    pub bounds_met: Option<bool>,
    /// Why the run ended early: a joint out of range, a contact separating.
    pub failure: Option<String>,
    /// Why the run was refused before it started (docs/control.md §5.5).
    pub refusal: Option<String>,
    /// Whether the file expects that refusal (`expect.refused`).
    pub expect_refused: bool,
    /// Each `expect` bound the run missed: the figure, the bound, the axis.
    pub missed: Vec<String>,
    /// Whether any position axis came on its reference (else the run has
    /// no "max error on reference" to show).
    pub reached_reference: bool,
    /// What the thesis reports.
    pub thesis: Option<String>,
    /// The thesis's numbers beside ours.
    pub compared: Vec<Compared>,
    /// Every axis's figures.
    pub figures: Figures,
}

impl Summary {
    /// The figures of `recording`.
    pub fn of(recording: &Recording) -> Self {
        let s = &recording.scenario;
        let figures = &recording.figures;
        let worst = |metric| figures.worst(metric, false).unwrap_or(0.0);
        let steady_position_error = worst(Metric::SteadyError);
        let max_error = worst(Metric::MaxError);
        let steady_force_error = figures.forces.iter().map(|f| f.steady_max).reduce(f64::max);
        let steady_orientation_error = figures.worst(Metric::SteadyError, true);
        let compared: Vec<Compared> = s.compare.iter().map(|c| Compared::of(c, figures)).collect();
        let missed = missed_bounds(s, figures);
        let checks: Vec<bool> = [
            s.expect_position.map(|b| steady_position_error <= b),
            s.expect_max.map(|b| max_error <= b),
            s.expect_force.zip(steady_force_error).map(|(b, e)| e <= b),
            s.expect_orientation
                .zip(steady_orientation_error)
                .map(|(b, e)| e <= b),
            recording.failure.as_ref().map(|_| false),
            figures
                .saturation
                .map(|w| w.seconds <= s.expect_saturation + 1e-9),
            // Refused as the file expects, or run as it expects.
            (recording.refusal.is_some() || s.expect_refused)
                .then_some(recording.refusal.is_some() == s.expect_refused),
        ]
        .into_iter()
        .flatten()
        .chain(compared.iter().map(|c| c.holds))
        .collect();
        Summary {
            name: s.name.clone(),
            plant: match (&s.contact, &s.constraint) {
                (Some(c), ConstraintSpec::Point(_)) => format!(
                    "{} held by a compliant point (k {})",
                    s.robot.label(),
                    c.stiffness
                ),
                (Some(c), _) => format!(
                    "{} on a compliant table (mu {})",
                    s.robot.label(),
                    c.friction
                ),
                (None, _) => s.robot.label().to_string(),
            },
            model: (s.model != ModelSource::Plant).then(|| s.model.label().to_string()),
            law: s.law.name(),
            passive: s.passive.iter().map(|j| j + 1).collect(),
            unit: if s.law.is_task_space() { "m" } else { "rad" },
            max_error,
            steady_position_error,
            steady_window: (s.settle, s.duration),
            steady_trend: figures.steady_trend(),
            steady_mean_error: worst(Metric::SteadyMeanError),
            final_error: worst(Metric::FinalError),
            steady_force_error,
            force_error_share: steady_force_error.zip(desired_force(s)).map(|(e, d)| e / d),
            force_bounded: s.expect_force.is_some(),
            steady_orientation_error,
            peak_torque: figures.peak_torque,
            bounds_met: (!checks.is_empty()).then(|| checks.iter().all(|c| *c)),
            failure: recording.failure.clone(),
            refusal: recording.refusal.clone(),
            expect_refused: s.expect_refused,
            missed,
            reached_reference: figures
                .axes
                .iter()
                .any(|a| !a.rotation && a.max_on_reference.is_some()),
            thesis: s.thesis.clone(),
            compared,
            figures: figures.clone(),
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

/// Trend ratios (last half over first) beyond which the window's error
/// counts as still falling or as rising.
const FALLING: f64 = 0.5;
const RISING: f64 = 2.0;

/// The steady cell's window and trend: `15-20 s, falling x0.21` (the last
/// half's max 0.21 times the first half's), `flat`, or `rising x3.1`; no
/// trend where the error is at the rounding level.
fn window(s: &Summary) -> String {
    let (from, to) = s.steady_window;
    let exact = projdyn_input::number::exact;
    let ratio = |r: f64| {
        if r.is_finite() {
            format!(" x{}", projdyn_input::number::shown(r, 2))
        } else {
            String::new()
        }
    };
    let trend = match s.steady_trend {
        _ if s.steady_position_error < 1e-12 => String::new(),
        Some(r) if r <= FALLING => format!(", falling{}", ratio(r)),
        Some(r) if r >= RISING => format!(", rising{}", ratio(r)),
        Some(_) => ", flat".to_string(),
        None => String::new(),
    };
    format!("{}-{} s{trend}", exact(from), exact(to))
}

fn error(value: f64) -> String {
    at_rounding_level(value, format!("{value:.2e}"))
}

/// The peak torque cell: N m, and the largest share of an effort limit
/// with its joint where the robot has limits.
fn peak(s: &Summary) -> String {
    let torque = format!("{} N m", projdyn_input::number::shown(s.peak_torque, 3));
    match s.figures.peak_effort {
        Some((fraction, joint)) => {
            format!(
                "{torque} ({:.0} % of joint {}'s limit)",
                fraction * 100.0,
                joint + 1
            )
        }
        None => torque,
    }
}

/// The `expect` bounds `s`'s run missed, each as "figure value > bound on
/// axis" (the worst axis).
fn missed_bounds(s: &Scenario, figures: &Figures) -> Vec<String> {
    let worst = |metric: Metric, rotations: bool| {
        figures
            .axes
            .iter()
            .filter(|a| a.rotation == rotations)
            .map(|a| (a.value(metric), a.label.as_str(), a.unit))
            .max_by(|a, b| a.0.total_cmp(&b.0))
    };
    let force = figures
        .forces
        .iter()
        .map(|a| (a.steady_max, a.label.as_str(), a.unit))
        .max_by(|a, b| a.0.total_cmp(&b.0));
    [
        (
            "steady error",
            s.expect_position,
            worst(Metric::SteadyError, false),
        ),
        (
            "max error on reference",
            s.expect_max,
            worst(Metric::MaxError, false),
        ),
        ("steady force error", s.expect_force, force),
        (
            "steady orientation error",
            s.expect_orientation,
            worst(Metric::SteadyError, true),
        ),
    ]
    .into_iter()
    .filter_map(|(what, bound, worst)| {
        let (bound, (value, axis, unit)) = (bound?, worst?);
        (value > bound).then(|| format!("{what} {value:.2e} {unit} > {bound:e} on {axis}"))
    })
    .chain(figures.saturation.and_then(|w| {
        (w.seconds > s.expect_saturation + 1e-9).then(|| {
            format!(
                "joint {} at its effort limit for {:.3} s from t = {:.3} s, more than {} s",
                w.joint + 1,
                w.seconds,
                w.from,
                s.expect_saturation
            )
        })
    }))
    .collect()
}

/// The results table (Markdown) of several runs: one row per run, each
/// figure the worst over the run's axes (the comparison table has them per axis).
pub fn table(summaries: &[Summary]) -> String {
    let mut out = String::from(
        "| scenario | plant / controller's model | law | passive | max error on reference | steady error: max, mean, final | steady orientation error | steady force error | peak torque | bounds | thesis reports |\n\
         |---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for s in summaries {
        let mut passive = if s.passive.is_empty() {
            "-".to_string()
        } else {
            s.passive
                .iter()
                .map(|p| p.to_string())
                .collect::<Vec<_>>()
                .join(", ")
        };
        // Where it fell, when; a flat coupling's least is rounding noise.
        if let Some(c) = &s.figures.coupling {
            passive.push_str(&if c.least < 0.99 * c.start {
                format!(
                    " (coupling {:.2}, least {:.2} at {:.2} s)",
                    c.start, c.least, c.least_at
                )
            } else {
                format!(" (coupling {:.2})", c.start)
            });
        }
        // A run that ended early, or never started, has no steady state.
        let steady_or_none = |e: String| {
            if s.failure.is_some() || s.refusal.is_some() {
                "-".to_string()
            } else {
                e
            }
        };
        let steady = steady_or_none(format!(
            "{}, {}, {} {} ({})",
            error(s.steady_position_error),
            error(s.steady_mean_error),
            error(s.final_error),
            s.unit,
            window(s)
        ));
        let orientation = s.steady_orientation_error.map_or("-".to_string(), |e| {
            steady_or_none(format!("{} rad", error(e)))
        });
        let force = s.steady_force_error.map_or("-".to_string(), |e| {
            steady_or_none(at_rounding_level(e, format!("{e:.1e}")))
        });
        let (not_reproduced, unheld) = (not_reproduced(s), unheld_force(s));
        let bounds = match (&s.failure, s.bounds_met) {
            (Some(why), _) => format!("FAILED ({why})"),
            (None, Some(true)) if s.refusal.is_some() => {
                format!(
                    "refused, as expected ({})",
                    s.refusal.as_deref().unwrap_or("")
                )
            }
            (None, Some(false)) if s.refusal.is_some() => {
                format!("REFUSED ({})", s.refusal.as_deref().unwrap_or(""))
            }
            (None, Some(false)) if s.expect_refused => {
                "MISSED (expected a refusal at the start; the run started)".to_string()
            }
            // Every bound held, but a thesis number is not reproduced
            // (as the file states): not "met".
            (None, Some(true)) if not_reproduced.is_some() => format!(
                "NOT reproduced, as stated ({})",
                not_reproduced.unwrap_or_default()
            ),
            // Every stated bound held, but a force law left the force far
            // from its reference where the file bounds no force.
            (None, Some(true)) if unheld.is_some() => format!(
                "force NOT held ({:.0} % of the desired; the file bounds no force)",
                100.0 * unheld.unwrap_or_default()
            ),
            (None, Some(true)) => "met".to_string(),
            (None, Some(false)) if !s.missed.is_empty() => {
                format!("MISSED ({})", s.missed.join("; "))
            }
            (None, Some(false)) => "MISSED".to_string(),
            (None, None) => "-".to_string(),
        };
        // A refused run took no step: it has no figures.
        let (max_error, peak_torque) = if s.refusal.is_some() {
            ("-".to_string(), "-".to_string())
        } else if !s.reached_reference && !s.figures.axes.is_empty() {
            ("not reached".to_string(), peak(s))
        } else {
            (format!("{} {}", error(s.max_error), s.unit), peak(s))
        };
        // The plant alone when the controller models it exactly.
        let robots = match &s.model {
            Some(model) => format!("{} / {model}", s.plant),
            None => s.plant.clone(),
        };
        out.push_str(&format!(
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n",
            s.name,
            robots.replace('|', "\\|"),
            s.law,
            passive,
            max_error,
            steady,
            orientation,
            force,
            peak_torque,
            bounds,
            s.thesis.as_deref().unwrap_or("-").replace('|', "\\|"),
        ));
    }
    out
}

/// The share of the desired force a run's steady force error is, when it
/// exceeds [`FORCE_HELD`] and no `expect` bound covers the force.
fn unheld_force(s: &Summary) -> Option<f64> {
    s.force_error_share
        .filter(|share| *share > FORCE_HELD && !s.force_bounded)
}

/// The steady force error, as a share of the desired force, above which a
/// run without a force bound is not shown as met.
pub const FORCE_HELD: f64 = 0.1;

/// The largest |component| of the scenario's desired force (lambda_d or
/// Gamma_d), if any is nonzero.
fn desired_force(s: &Scenario) -> Option<f64> {
    let values = match &s.force {
        Some(ForceSpec::Lambda(v) | ForceSpec::Joint(v)) => v,
        None => return None,
    };
    let largest = values.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    (largest > 0.0).then_some(largest)
}

/// The thesis's numbers a run does not reproduce, as "metric axis, ...".
fn not_reproduced(s: &Summary) -> Option<String> {
    let names: Vec<String> = s
        .compared
        .iter()
        .filter(|c| c.verdict == Verdict::NotReproduced)
        .map(|c| format!("{} {}", c.comparison.metric.name(), c.comparison.axis))
        .collect();
    (!names.is_empty()).then(|| names.join(", "))
}

/// The thesis's numbers beside ours (Markdown), one row per number; empty
/// when no run states any.
pub fn comparison_table(summaries: &[Summary]) -> String {
    let rows: Vec<String> = summaries
        .iter()
        .flat_map(|s| {
            s.compared.iter().map(move |c| {
                let k = &c.comparison;
                let ours = c.ours.map_or("no such axis".to_string(), |v| {
                    format!("{} {}", error(v), c.unit)
                });
                let agreement = match k.agreement {
                    Agreement::UpperBound => "at most the thesis's".to_string(),
                    Agreement::Factor(f) => format!("within {f}x"),
                    Agreement::Differs => "not reproduced".to_string(),
                };
                let why = if k.why.is_empty() {
                    String::new()
                } else {
                    format!(" ({})", k.why)
                };
                format!(
                    "| {} | {} {} | {} | {:.3e} {} | {}{} | {} |\n",
                    s.name,
                    k.metric.name(),
                    k.axis,
                    ours,
                    k.thesis,
                    c.unit,
                    agreement,
                    why.replace('|', "\\|"),
                    match (c.verdict, c.holds) {
                        (v, true) => v.name().to_string(),
                        (v, false) => format!("{}; the file expects otherwise", v.name()),
                    },
                )
            })
        })
        .collect();
    if rows.is_empty() {
        return String::new();
    }
    let mut out = String::from(
        "| scenario | metric | ours | thesis | expected | verdict |\n|---|---|---|---|---|---|\n",
    );
    out.extend(rows);
    out
}
