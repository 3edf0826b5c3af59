//! Engine errors as Python exceptions: input errors are `EngineError` (a `ValueError`), a run
//! stopped by the blow-up guard is `UnstableError` (a `RuntimeError`), and checkpoint problems
//! are `CheckpointError` (an `OSError`).

use pyo3::exceptions::{PyOSError, PyRuntimeError, PyValueError};
use pyo3::prelude::*;
// pyo3's macro, which also records the exception for the type stub.
use pyo3_stub_gen::create_exception;

create_exception!(
    jointlab._core,
    EngineError,
    PyValueError,
    "Invalid input to the DEM engine."
);
create_exception!(
    jointlab._core,
    UnstableError,
    PyRuntimeError,
    "The blow-up guard stopped the run."
);
create_exception!(
    jointlab._core,
    CheckpointError,
    PyOSError,
    "A checkpoint could not be written or read."
);

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("EngineError", py.get_type::<EngineError>())?;
    m.add("UnstableError", py.get_type::<UnstableError>())?;
    m.add("CheckpointError", py.get_type::<CheckpointError>())?;
    Ok(())
}

pub fn to_py(e: dem2d::Error) -> PyErr {
    match e {
        dem2d::Error::Unstable { .. } => UnstableError::new_err(e.to_string()),
        dem2d::Error::Checkpoint { .. } => CheckpointError::new_err(e.to_string()),
        _ => EngineError::new_err(e.to_string()),
    }
}

/// A Python-side input error with the same exception type as engine input errors.
pub fn invalid(msg: impl Into<String>) -> PyErr {
    EngineError::new_err(msg.into())
}
