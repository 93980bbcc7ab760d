//! `projdyn identify ROBOT SAMPLES.csv`: the base parameters of a bundled
//! robot fitted to measured torques, written as YAML with a torque
//! prediction figure, and printed as a table.

use crate::error::Error;
use crate::identify::{identify, Fit, Observation};
use crate::measured::{observations, read_csv, Preparation, Table, MAX_CSV_BYTES};
use nalgebra::SVector;
use projdyn::parameters::LinearInParameters;
use std::fmt::Write;
use std::path::Path;

/// What `identify` writes and prints.
pub struct Identified {
    /// The printed table.
    pub table: String,
    /// `identified.yaml`.
    pub yaml: String,
    /// `prediction.png`.
    pub figure: Vec<u8>,
}

/// Fits bundled robot `robot` to the samples of `csv`.
///
/// # Errors
/// An unknown robot, a bad samples file, or samples that cannot be fitted
/// (all bad input).
pub fn run(
    robot: &str,
    csv: &Path,
    validation: Option<&Path>,
    preparation: &Preparation,
) -> Result<Identified, Error> {
    ensure_bundled(robot)?;
    let read = |path: &Path| read_csv(path, &path.display().to_string(), MAX_CSV_BYTES);
    let table = read(csv)?;
    let validation = validation.map(read).transpose()?;
    macro_rules! dispatch {
        ($module:ident, $type:ident, $file:literal) => {
            if robot == stringify!($module) {
                return fit_robot::<
                    _,
                    { projdyn_robots::$module::DOF },
                    { projdyn_robots::$module::STANDARD_PARAMETER_COUNT },
                    { projdyn_robots::$module::BASE_PARAMETER_COUNT },
                >(
                    &projdyn_robots::$module::$type,
                    &table,
                    validation.as_ref(),
                    preparation,
                );
            }
        };
    }
    projdyn_robots::for_each_robot!(dispatch);
    unreachable!("robot `{robot}` is bundled but not dispatched")
}

/// The bundled robots' names.
pub fn bundled_robots() -> Vec<&'static str> {
    let mut known = Vec::new();
    macro_rules! name {
        ($module:ident, $type:ident, $file:literal) => {
            known.push(stringify!($module));
        };
    }
    projdyn_robots::for_each_robot!(name);
    known
}

/// Ok for a bundled robot's name, else the error that lists them.
///
/// # Errors
/// An unknown robot (bad input).
pub fn ensure_bundled(robot: &str) -> Result<(), Error> {
    let known = bundled_robots();
    if known.contains(&robot) {
        return Ok(());
    }
    let message = format!("unknown robot; bundled robots: {}", known.join(", "));
    Err(Error::invalid(robot, "", message))
}

fn fit_robot<R, const N: usize, const P: usize, const B: usize>(
    model: &R,
    table: &Table,
    validation: Option<&Table>,
    preparation: &Preparation,
) -> Result<Identified, Error>
where
    R: LinearInParameters<N, P, B>,
{
    let prepared = observations::<N>(table, preparation)?;
    let (t, samples) = (&prepared.t, &prepared.observations);
    let fit =
        identify(model, samples).map_err(|e| Error::invalid(&table.file, "", e.to_string()))?;
    let theta = SVector::<f64, B>::from_iterator(fit.values.iter().copied());
    let measured: Vec<Vec<f64>> = samples
        .iter()
        .map(|o| o.tau.iter().copied().collect())
        .collect();
    let predict = |o: &Observation<N>| model.base_regressor(&o.q, &o.qd, &o.qdd) * theta;
    let predicted: Vec<Vec<f64>> = samples
        .iter()
        .map(|o| predict(o).iter().copied().collect())
        .collect();
    let validated = match validation {
        Some(other) => {
            let prepared = observations::<N>(other, preparation)?;
            Some(Validation {
                file: other.file.clone(),
                samples: prepared.observations.len(),
                rms: prediction_rms(&prepared.observations, predict),
            })
        }
        None => None,
    };
    let title = format!(
        "{}: measured and predicted torque ({} samples)",
        R::NAME,
        samples.len()
    );
    let figure = crate::plot::torque_prediction(&title, t, &measured, &predicted)
        .map_err(|e| Error::at(&table.file, "", crate::error::ErrorKind::Write(e)))?;
    let mut yaml = yaml(
        R::NAME,
        &table.file,
        samples.len(),
        preparation,
        prepared.decimate,
        &fit,
    );
    let mut table = printed(R::NAME, samples.len(), &fit);
    if let Some(v) = &validated {
        v.write(&mut table, &mut yaml);
    }
    Ok(Identified {
        table,
        yaml,
        figure,
    })
}

/// The fit's torque prediction on other samples: its error per joint.
struct Validation {
    file: String,
    samples: usize,
    rms: Vec<f64>,
}

impl Validation {
    /// Appends the prediction errors to the printed table and the YAML.
    fn write(&self, table: &mut String, yaml: &mut String) {
        let _ = write!(
            table,
            "\nprediction on {} ({} samples):\n\n| joint | prediction error RMS |\n|---|---|\n",
            self.file, self.samples
        );
        let _ = write!(
            yaml,
            "validation:\n  samples_file: {:?}\n  samples: {}\n  joints:\n",
            self.file, self.samples
        );
        for (j, rms) in self.rms.iter().enumerate() {
            let _ = writeln!(table, "| {} | {rms:.4e} |", j + 1);
            let _ = writeln!(
                yaml,
                "    - {{ joint: {}, prediction_rms: {rms:e} }}",
                j + 1
            );
        }
    }
}

/// Per joint, the RMS of measured minus predicted torque over `samples`.
fn prediction_rms<const N: usize>(
    samples: &[Observation<N>],
    predict: impl Fn(&Observation<N>) -> SVector<f64, N>,
) -> Vec<f64> {
    let mut sum = [0.0; N];
    for o in samples {
        for (s, e) in sum.iter_mut().zip((o.tau - predict(o)).iter()) {
            *s += e * e;
        }
    }
    let n = samples.len().max(1) as f64;
    sum.iter().map(|s| (s / n).sqrt()).collect()
}

fn printed(robot: &str, samples: usize, fit: &Fit) -> String {
    let mut out = format!(
        "{robot}: {} base parameters from {samples} samples; condition number of W {:.3e}\n\n| parameter | value | relative std dev |\n|---|---|---|\n",
        fit.names.len(),
        fit.condition
    );
    for ((name, value), deviation) in fit.names.iter().zip(&fit.values).zip(&fit.relative_std_dev) {
        let _ = writeln!(out, "| {name} | {value:.6e} | {deviation:.3} % |");
    }
    out.push_str("\n| joint | noise sigma | residual RMS |\n|---|---|---|\n");
    for (j, (sigma, rms)) in fit.joint_sigma.iter().zip(&fit.residual_rms).enumerate() {
        let _ = writeln!(out, "| {} | {sigma:.4e} | {rms:.4e} |", j + 1);
    }
    out
}

fn yaml(
    robot: &str,
    file: &str,
    samples: usize,
    preparation: &Preparation,
    decimate: usize,
    fit: &Fit,
) -> String {
    let mut out = format!(
        "# projdyn identify: base parameters by weighted least squares\nrobot: {robot}\nsamples_file: {file:?}\nsamples: {samples}\ncutoff_hz: {}\ndecimate: {decimate}\ntorque_lag_s: {}\ncondition_number: {:e}\nbase_parameters:\n",
        preparation.cutoff, preparation.torque_lag, fit.condition
    );
    for ((name, value), deviation) in fit.names.iter().zip(&fit.values).zip(&fit.relative_std_dev) {
        let deviation = if deviation.is_finite() {
            format!("{deviation:e}")
        } else {
            ".inf".to_string()
        };
        let _ = writeln!(
            out,
            "  - {{ name: {name}, value: {value:e}, relative_std_dev_percent: {deviation} }}"
        );
    }
    out.push_str("joints:\n");
    for (j, (sigma, rms)) in fit.joint_sigma.iter().zip(&fit.residual_rms).enumerate() {
        let _ = writeln!(
            out,
            "  - {{ joint: {}, noise_sigma: {sigma:e}, residual_rms: {rms:e} }}",
            j + 1
        );
    }
    out
}
