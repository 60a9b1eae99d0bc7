//! hexapod from Python: the native module `hexapod._native`, which the
//! package `hexapod` (`python/hexapod/`) re-exports. Models and their batched
//! kinematics and dynamics (`model.rs`, on numpy arrays through `batch.rs`),
//! the typed exceptions (`errors.rs`) and scenario runs (`simulate.rs`).

mod batch;
mod errors;
mod model;
mod simulate;

use pyo3::prelude::*;

/// The native part of the `hexapod` package.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<model::PyModel>()?;
    m.add_function(wrap_pyfunction!(simulate::simulate_runs, m)?)?;
    errors::register(m)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
