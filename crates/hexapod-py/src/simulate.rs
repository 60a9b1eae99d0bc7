//! `hexapod.simulate(path, **overrides)`: run a scenario as `hexapod simulate`
//! does and hand back each run's summary and time series.

use std::path::PathBuf;

use std::sync::atomic::AtomicBool;

use hexapod_sim::{run_entry, Detail, Scenario};
use numpy::ndarray::Array2;
use numpy::IntoPyArray;
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};

use crate::errors::ScenarioFileError;

/// A Python value as a TOML value: numbers, booleans, strings and lists of them.
fn toml_value(key: &str, v: &Bound<'_, PyAny>) -> PyResult<toml::Value> {
    if v.is_instance_of::<PyBool>() {
        return Ok(toml::Value::Boolean(v.extract()?));
    }
    if v.is_instance_of::<PyInt>() {
        return Ok(toml::Value::Integer(v.extract()?));
    }
    if v.is_instance_of::<PyFloat>() {
        return Ok(toml::Value::Float(v.extract()?));
    }
    if v.is_instance_of::<PyString>() {
        return Ok(toml::Value::String(v.extract()?));
    }
    if v.is_instance_of::<PyList>() || v.is_instance_of::<PyTuple>() {
        let items: Vec<Bound<'_, PyAny>> = v.extract()?;
        return items
            .iter()
            .map(|x| toml_value(key, x))
            .collect::<PyResult<Vec<_>>>()
            .map(toml::Value::Array);
    }
    if let Ok(x) = v.extract::<f64>() {
        return Ok(toml::Value::Float(x));
    }
    Err(PyTypeError::new_err(format!(
        "{key}: expected a number, a bool, a string or a list of them, got {}",
        v.get_type().name()?
    )))
}

/// A run as it leaves the simulator: label, summary as JSON text, column
/// names, rows, values row after row.
type Recorded = (String, String, Vec<String>, usize, Vec<f64>);

/// A run as Python gets it: label, summary as JSON text, column names and
/// the (ticks, columns) array.
type RunOut<'py> = (
    String,
    String,
    Vec<String>,
    Bound<'py, numpy::PyArray2<f64>>,
);

/// Run every controller of the scenario at `path`, with `overrides` (key
/// path → value) set in its file first; returns, per run, its label, its
/// `summary.json` as text, and its time series as column names and a
/// (ticks, columns) array.
#[pyfunction]
#[pyo3(signature = (path, overrides = None))]
pub fn simulate_runs<'py>(
    py: Python<'py>,
    path: PathBuf,
    overrides: Option<&Bound<'py, PyDict>>,
) -> PyResult<Vec<RunOut<'py>>> {
    let mut set = Vec::new();
    if let Some(d) = overrides {
        for (k, v) in d.iter() {
            let key: String = k.extract()?;
            let value = toml_value(&key, &v)?;
            set.push((key, value));
        }
    }
    let scenario =
        Scenario::load_with(&path, &set).map_err(|e| ScenarioFileError::new_err(e.to_string()))?;
    let runs: Result<Vec<Recorded>, String> = py.detach(|| {
        scenario
            .controllers
            .iter()
            .map(|entry| {
                let run = run_entry(
                    &scenario,
                    entry,
                    Detail::Full,
                    &mut |_, _| {},
                    &AtomicBool::new(false),
                );
                let summary = &run.summary;
                let sink = run.records;
                let text = serde_json::to_string(summary).expect("a summary serialises");
                let rows = sink.rows();
                let (names, values) = sink.into_parts();
                Ok((entry.label.clone(), text, names, rows, values))
            })
            .collect()
    });
    let runs = runs.map_err(ScenarioFileError::new_err)?;
    runs.into_iter()
        .map(|(label, text, names, rows, values)| {
            let cols = names.len();
            let array = Array2::from_shape_vec((rows, cols), values)
                .expect("rows × columns")
                .into_pyarray(py);
            Ok((label, text, names, array))
        })
        .collect()
}
