//! uavsec from Python (issue 21): the scenario, and the calls of the study
//! layer the CLI makes (`solve`, `simulate`, `validate`, `sweep`), returning
//! the CLI's JSON objects (the same serialiser, so the same bits) and the
//! schedules as numpy arrays. The pure-Python layer (`uavsec/__init__.py`)
//! turns them into `Solution`s and xarray Datasets.

mod calls;
mod errors;
mod run;
mod scenario;
mod sweep;

use pyo3::prelude::*;

/// The native half of the `uavsec` package (use `uavsec`, not this module).
#[pymodule]
fn _uavsec(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("InputError", py.get_type::<errors::InputError>())?;
    m.add("InternalError", py.get_type::<errors::InternalError>())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_class::<scenario::PyScenario>()?;
    m.add_function(wrap_pyfunction!(calls::solve, m)?)?;
    m.add_function(wrap_pyfunction!(calls::simulate, m)?)?;
    m.add_function(wrap_pyfunction!(calls::validate, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::metric_units, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::scheme_names, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::panic_for_test, m)?)?;
    Ok(())
}
