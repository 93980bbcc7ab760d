//! `projdyn excite ROBOT`: an optimised excitation trajectory of a bundled
//! robot, as a CSV of t, q, qd and qdd at 100 Hz over one period.

use crate::error::Error;
use crate::excite::{excite, Excitation, ExciteOptions};
use projdyn::parameters::LinearInParameters;
use std::fmt::Write;

/// The CSV and the printed summary.
pub struct Excited {
    /// `t,q1..,qd1..,qdd1..` rows.
    pub csv: String,
    /// What the command prints.
    pub summary: String,
}

/// Rows per second of the written trajectory.
pub const RATE: f64 = 100.0;

/// Optimises an excitation of bundled robot `robot`.
///
/// # Errors
/// An unknown robot, or options or limits that allow no trajectory (bad input).
pub fn run(robot: &str, options: &ExciteOptions) -> Result<Excited, Error> {
    crate::identify_command::ensure_bundled(robot)?;
    macro_rules! dispatch {
        ($module:ident, $type:ident, $file:literal) => {
            if robot == stringify!($module) {
                return excite_robot::<
                    _,
                    { projdyn_robots::$module::DOF },
                    { projdyn_robots::$module::STANDARD_PARAMETER_COUNT },
                    { projdyn_robots::$module::BASE_PARAMETER_COUNT },
                >(&projdyn_robots::$module::$type, robot, options);
            }
        };
    }
    projdyn_robots::for_each_robot!(dispatch);
    unreachable!("robot `{robot}` is bundled but not dispatched")
}

fn excite_robot<R, const N: usize, const P: usize, const B: usize>(
    model: &R,
    robot: &str,
    options: &ExciteOptions,
) -> Result<Excited, Error>
where
    R: LinearInParameters<N, P, B>,
{
    let e = excite(model, options).map_err(|e| Error::invalid(robot, "", e.to_string()))?;
    Ok(Excited {
        csv: csv(&e),
        summary: format!(
            "{}: {} harmonics at {} Hz, one period of {} s; condition number of the base observation matrix {:.1} ({} samples a period)\n",
            R::NAME,
            options.harmonics,
            options.frequency,
            e.period(),
            e.condition,
            options.samples
        ),
    })
}

fn csv<const N: usize>(e: &Excitation<N>) -> String {
    let names = |prefix: &str| (1..=N).map(|j| format!(",{prefix}{j}")).collect::<String>();
    let mut out = format!("t{}{}{}\n", names("q"), names("qd"), names("qdd"));
    let rows = (e.period() * RATE).round() as usize;
    for s in 0..=rows {
        let t = s as f64 / RATE;
        let (q, qd, qdd) = e.at(t);
        let _ = write!(out, "{t}");
        for x in q.iter().chain(qd.iter()).chain(qdd.iter()) {
            let _ = write!(out, ",{x}");
        }
        out.push('\n');
    }
    out
}
