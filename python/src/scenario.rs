//! `uavsec.Scenario`: a validated scenario, read from TOML or Table 1, and
//! changed field by field with the dotted names of `sweep --axis`.

use crate::errors::{invalid, to_py};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyString};
use std::path::PathBuf;
use uavsec::scenario::Scenario;
use uavsec::sweep::FieldValue;

/// A validated scenario (every field in range). Build one with
/// `Scenario.paper()`, `Scenario.from_toml(path)` or `Scenario.from_toml_text(text)`,
/// change it with `with_values`; it is immutable.
#[pyclass(name = "Scenario", module = "uavsec", frozen, eq)]
#[derive(Clone, PartialEq)]
pub struct PyScenario {
    pub inner: Scenario,
}

#[pymethods]
impl PyScenario {
    /// Table 1 of the paper (scenarios/paper.toml; T = 120 s, N = 100 slots).
    #[staticmethod]
    fn paper() -> Self {
        PyScenario {
            inner: Scenario::paper(),
        }
    }

    /// The scenario file at `path` (TOML; missing fields take Table 1's
    /// value, unknown keys are refused), validated. Raises `InputError`
    /// naming the field.
    #[staticmethod]
    fn from_toml(py: Python<'_>, path: PathBuf) -> PyResult<Self> {
        let s = uavsec::io::load_scenario(Some(&path)).map_err(|e| to_py(py, e))?;
        s.validate().map_err(|e| to_py(py, e))?;
        Ok(PyScenario { inner: s })
    }

    /// The scenario of the TOML text `text` (as a scenario file), validated.
    #[staticmethod]
    fn from_toml_text(py: Python<'_>, text: &str) -> PyResult<Self> {
        let s = uavsec::io::parse_scenario(text, "from_toml_text").map_err(|e| to_py(py, e))?;
        s.validate().map_err(|e| to_py(py, e))?;
        Ok(PyScenario { inner: s })
    }

    /// A new scenario with the fields of `values` set, e.g.
    /// `{"power.p_ave_dbm": 5.0, "geometry.eve_xy_m.x": 80.0}`: numbers by
    /// the dotted names of `uavsec sweep --axis` (the same code: every numeric
    /// field, pairs as `.x`/`.y`, optional ones such as `bob.an_residual_db`
    /// included; units are in the names), flags and names (`True`, `"ls"`) as
    /// `section.key` of a scenario file. Raises `InputError` naming the field.
    fn with_values(&self, py: Python<'_>, values: &Bound<'_, PyDict>) -> PyResult<Self> {
        let mut vals = Vec::new();
        for (k, v) in values.iter() {
            let key: String = k
                .extract()
                .map_err(|_| invalid(py, "values", "keys must be dotted field names (str)"))?;
            let fv = if v.is_instance_of::<PyBool>() {
                FieldValue::Flag(v.extract()?)
            } else if v.is_instance_of::<PyInt>() || v.is_instance_of::<PyFloat>() {
                FieldValue::Number(v.extract()?)
            } else if v.is_instance_of::<PyString>() {
                FieldValue::Name(v.extract()?)
            } else if let Ok(x) = v.extract::<f64>() {
                // numpy scalars and other numbers
                FieldValue::Number(x)
            } else {
                return Err(invalid(
                    py,
                    &key,
                    &format!(
                        "has a value of Python type {}; allowed: a number, a bool or a str",
                        v.get_type().name()?
                    ),
                ));
            };
            vals.push((key, fv));
        }
        let s = uavsec::sweep::with_values(&self.inner, &vals).map_err(|e| to_py(py, e))?;
        Ok(PyScenario { inner: s })
    }

    /// The scenario as TOML text (every field; reads back to an equal scenario).
    fn to_toml(&self) -> String {
        self.inner.to_toml()
    }

    fn __repr__(&self) -> String {
        let s = &self.inner;
        format!(
            "Scenario(T={} s, N={}, P_ave={} dBm, lambda={}, eve_xy_m={:?})",
            s.mobility.duration_s,
            s.mobility.slots,
            s.power.p_ave_dbm,
            s.power.lambda,
            s.geometry.eve_xy_m
        )
    }

    fn __reduce__(slf: &Bound<'_, Self>) -> PyResult<(Py<PyAny>, (String,))> {
        let py = slf.py();
        let ctor = py.get_type::<PyScenario>().getattr("from_toml_text")?;
        Ok((ctor.unbind(), (slf.get().inner.to_toml(),)))
    }
}
