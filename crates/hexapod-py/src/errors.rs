//! The exceptions: one base, `HexapodError` (a `ValueError`), and a class per
//! way a row or a file can fail, each with the row it names (`.row`).

use pyo3::prelude::*;

pyo3::create_exception!(
    hexapod,
    HexapodError,
    pyo3::exceptions::PyValueError,
    "Anything hexapod refuses: every other error derives from it."
);
pyo3::create_exception!(
    hexapod,
    InputError,
    HexapodError,
    "A value in a row is not usable: not finite, not a unit quaternion, a joint outside its range."
);
pyo3::create_exception!(
    hexapod,
    UnreachableError,
    HexapodError,
    "A leg cannot reach the pose (no real solution, or a PUS link at its serial singularity)."
);
pyo3::create_exception!(
    hexapod,
    NotConvergedError,
    HexapodError,
    "Forward kinematics found no pose for the joints (did not converge, met a singular Jacobian)."
);
pyo3::create_exception!(
    hexapod,
    SingularError,
    HexapodError,
    "The dynamics have no answer at this pose: a parallel singularity or a singular mass matrix."
);
pyo3::create_exception!(
    hexapod,
    OverflowError,
    HexapodError,
    "The result is not finite: the inputs overflow floating point."
);
pyo3::create_exception!(
    hexapod,
    ModelFileError,
    HexapodError,
    "A model file is not valid; the message names the file and the key."
);
pyo3::create_exception!(
    hexapod,
    ScenarioFileError,
    HexapodError,
    "A scenario file (or an override of it) is not valid; the message names the file and the key."
);

/// How a row failed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    Input,
    Unreachable,
    NotConverged,
    Singular,
    Overflow,
}

/// The exception for a row `row` that failed with `message`.
pub fn row_error(py: Python<'_>, kind: Kind, row: usize, message: &str) -> PyErr {
    let text = format!("row {row}: {message}");
    let err = match kind {
        Kind::Input => InputError::new_err(text),
        Kind::Unreachable => UnreachableError::new_err(text),
        Kind::NotConverged => NotConvergedError::new_err(text),
        Kind::Singular => SingularError::new_err(text),
        Kind::Overflow => OverflowError::new_err(text),
    };
    // best effort: the exception still says the row in its text
    let _ = err.value(py).setattr("row", row);
    err
}

/// Add the exception classes to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("HexapodError", py.get_type::<HexapodError>())?;
    m.add("InputError", py.get_type::<InputError>())?;
    m.add("UnreachableError", py.get_type::<UnreachableError>())?;
    m.add("NotConvergedError", py.get_type::<NotConvergedError>())?;
    m.add("SingularError", py.get_type::<SingularError>())?;
    m.add("OverflowError", py.get_type::<OverflowError>())?;
    m.add("ModelFileError", py.get_type::<ModelFileError>())?;
    m.add("ScenarioFileError", py.get_type::<ScenarioFileError>())?;
    Ok(())
}
