//! The library's errors as Python exceptions: bad input is `InputError` (a
//! `ValueError`) with the CLI's message and `.field` naming the field; an
//! internal failure (or a Rust panic) is `InternalError` (a `RuntimeError`).

use pyo3::create_exception;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;

create_exception!(
    uavsec,
    InputError,
    PyValueError,
    "Bad input: the message is the CLI's (`invalid `FIELD`: ... allowed: ...`); `.field` names the field (dotted scenario name or argument)."
);
create_exception!(
    uavsec,
    InternalError,
    PyRuntimeError,
    "A numerical or internal failure that is not the input's fault (the CLI's exit 1), or a Rust panic."
);

/// The Python argument of a CLI flag the library names in an error.
const ARGUMENTS: [(&str, &str); 6] = [
    ("--trials", "trials"),
    ("--batches", "batches"),
    ("--threads", "threads"),
    ("--scheme", "schemes"),
    ("--schedule", "schedules"),
    ("--output", "output"),
];

/// `e` as its Python exception (the message is the CLI's; `.field` the
/// dotted scenario field, or the Python argument for a CLI flag).
pub fn to_py(py: Python<'_>, e: uavsec::Error) -> PyErr {
    match &e {
        uavsec::Error::Input { field, .. } => {
            // A sweep axis is a key of `axes`: its field alone.
            let field = field.strip_prefix("--axis ").unwrap_or(field);
            let f = ARGUMENTS
                .iter()
                .find(|(flag, _)| *flag == field)
                .map_or(field, |(_, arg)| arg);
            input_error(py, f, &e.to_string())
        }
        uavsec::Error::Internal(_) => InternalError::new_err(e.to_string()),
        // A write that failed (disk full, I/O error): the environment's, as the CLI's exit 4.
        uavsec::Error::Environment(_) => pyo3::exceptions::PyOSError::new_err(e.to_string()),
    }
}

/// An `InputError` with `message` whose `.field` is `field`.
pub fn input_error(py: Python<'_>, field: &str, message: &str) -> PyErr {
    let err = InputError::new_err(message.to_string());
    // Setting an attribute on a fresh exception instance cannot fail.
    let _ = err.value(py).setattr("field", field);
    err
}

/// An `InputError` for `field` in the library's wording.
pub fn invalid(py: Python<'_>, field: &str, message: &str) -> PyErr {
    to_py(py, uavsec::Error::input(field, message))
}
