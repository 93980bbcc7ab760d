//! `projdyn identify ROBOT SAMPLES.csv`: the base parameters of a bundled
//! robot fitted to measured torques, written as YAML with a torque
//! prediction figure, and printed as a table.

use crate::error::Error;
use crate::identify::{identify, Fit};
use crate::measured::{observations, read_csv, Preparation};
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
pub fn run(robot: &str, csv: &Path, preparation: &Preparation) -> Result<Identified, Error> {
    ensure_bundled(robot)?;
    let display = csv.display().to_string();
    let table = read_csv(csv, &display)?;
    macro_rules! dispatch {
        ($module:ident, $type:ident, $file:literal) => {
            if robot == stringify!($module) {
                return fit_robot::<
                    _,
                    { projdyn_robots::$module::DOF },
                    { projdyn_robots::$module::STANDARD_PARAMETER_COUNT },
                    { projdyn_robots::$module::BASE_PARAMETER_COUNT },
                >(&projdyn_robots::$module::$type, &table, preparation);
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
    table: &crate::measured::Table,
    preparation: &Preparation,
) -> Result<Identified, Error>
where
    R: LinearInParameters<N, P, B>,
{
    let (t, samples) = observations::<N>(table, preparation)?;
    let fit =
        identify(model, &samples).map_err(|e| Error::invalid(&table.file, "", e.to_string()))?;
    let theta = SVector::<f64, B>::from_iterator(fit.values.iter().copied());
    let measured: Vec<Vec<f64>> = samples
        .iter()
        .map(|o| o.tau.iter().copied().collect())
        .collect();
    let predicted: Vec<Vec<f64>> = samples
        .iter()
        .map(|o| {
            (model.base_regressor(&o.q, &o.qd, &o.qdd) * theta)
                .iter()
                .copied()
                .collect()
        })
        .collect();
    let title = format!(
        "{}: measured and predicted torque ({} samples)",
        R::NAME,
        samples.len()
    );
    let figure = crate::plot::torque_prediction(&title, &t, &measured, &predicted)
        .map_err(|e| Error::at(&table.file, "", crate::error::ErrorKind::Write(e)))?;
    Ok(Identified {
        table: printed(R::NAME, samples.len(), &fit),
        yaml: yaml(R::NAME, &table.file, samples.len(), preparation, &fit),
        figure,
    })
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

fn yaml(robot: &str, file: &str, samples: usize, preparation: &Preparation, fit: &Fit) -> String {
    let mut out = format!(
        "# projdyn identify: base parameters by weighted least squares\nrobot: {robot}\nsamples_file: {file:?}\nsamples: {samples}\ncutoff_hz: {}\ndecimate: {}\ncondition_number: {:e}\nbase_parameters:\n",
        preparation.cutoff, preparation.decimate, fit.condition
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
