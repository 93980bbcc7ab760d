//! The Python package `projdyn` (its Rust side, `projdyn._projdyn`): a
//! robot file loaded at run time (projdyn-jit) or a bundled robot
//! (projdyn-robots, compiled in), every generated function on numpy
//! arrays, one state or a batch of states per call.
//!
//! | module | what |
//! |---|---|
//! | [`robot`] | the `Robot` class: loading, the robot's constants, the functions |
//! | [`controller`] | the `Controller` class: a scenario's law driving any plant, one step per call |
//! | [`identify`](mod@identify) | `identify`, `identify_payload` and `excite`: projdyn-ident on numpy arrays |
//! | [`simulate`] | `simulate(path)`: a scenario file run, its series and results row |
//! | [`arrays`] | numpy in and out: shapes checked, batches, results shaped as the functions' parts |
//!
//! The Python side (`python/projdyn/__init__.py`) re-exports this module;
//! `python/projdyn/_projdyn.pyi` gives its types and docstrings.

mod arrays;
mod controller;
mod identify;
mod robot;
mod simulate;

use pyo3::prelude::*;

/// The names of the robots compiled into the package.
#[pyfunction]
fn bundled_robots() -> Vec<&'static str> {
    projdyn_robots::ROBOTS.to_vec()
}

/// The extension module.
#[pymodule]
fn _projdyn(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<robot::Robot>()?;
    m.add_class::<controller::Controller>()?;
    m.add_function(wrap_pyfunction!(bundled_robots, m)?)?;
    m.add_function(wrap_pyfunction!(simulate::simulate, m)?)?;
    m.add_function(wrap_pyfunction!(identify::identify, m)?)?;
    m.add_function(wrap_pyfunction!(identify::identify_payload, m)?)?;
    m.add_function(wrap_pyfunction!(identify::excite, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
