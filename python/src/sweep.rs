//! `sweep` (the CLI's sweep file, written by the io layer the CLI uses) and
//! what the Python layer asks of the library: metric units, scheme names, and
//! a panic for the tests.

use crate::calls::{schemes_of, threads_of, trials_of};
use crate::errors::{invalid, to_py};
use crate::run::{Ctl, run};
use crate::scenario::PyScenario;
use pyo3::prelude::*;
use std::collections::BTreeMap;
use std::path::PathBuf;
use uavsec::sim::SimConfig;
use uavsec::sim::{REPORT_METRICS, SLOT_METRICS};
use uavsec::solver::Scheme;

/// Run a sweep as `uavsec sweep [--axis FIELD=v1,v2,..]... --scheme S
/// [--trials K] --output PATH` does, writing PATH (created exclusively).
/// `axes` are (dotted field, comma list of values) in grid order.
#[pyfunction]
#[pyo3(signature = (scenario, axes, schemes, output, trials=None, threads=None, progress=None))]
#[allow(clippy::too_many_arguments)]
pub fn sweep<'py>(
    py: Python<'py>,
    scenario: &PyScenario,
    axes: Vec<(String, String)>,
    schemes: &str,
    output: PathBuf,
    trials: Option<f64>,
    threads: Option<i64>,
    progress: Option<&Bound<'py, PyAny>>,
) -> PyResult<()> {
    use uavsec::io::SweepWriter;
    use uavsec::io::{create_sweep_output, sweep_header};
    use uavsec::sweep::{Axis, Grid, SweepPlan, parse_axis};
    let base = scenario.inner.clone();
    let schemes = schemes_of(py, schemes)?;
    let threads = threads_of(py, threads)?;
    let mut grid_axes = Vec::new();
    for (field, text) in &axes {
        let values = parse_axis(field, text).map_err(|e| to_py(py, e))?;
        grid_axes.push(Axis {
            field: field.clone(),
            flag: "--axis".into(),
            values,
        });
    }
    if grid_axes.is_empty() {
        return Err(invalid(
            py,
            "axes",
            "is empty; allowed: at least one {field: values} (e.g. {\"power.p_ave_dbm\": [0, 5]})",
        ));
    }
    let mc = match trials {
        None => None,
        Some(t) => Some(SimConfig {
            trials: trials_of(py, t)?,
            threads,
            ..SimConfig::from_scenario(&base)
        }),
    };
    let grid = Grid {
        axes: grid_axes,
        schemes,
    };
    let plan = SweepPlan::new(base, grid, mc, (0, 1)).map_err(|e| to_py(py, e))?;
    // The output's checks (exclusive creation) before any work.
    let target = create_sweep_output(&output, false, &plan).map_err(|e| to_py(py, e))?;
    run(py, threads, progress, move |ctl: &Ctl| {
        let h = sweep_header(&plan);
        let pending = plan.shard_points();
        ctl.set_total(pending.len() as u64);
        // Each point durable before its `done` flag, as the CLI's sweep writes it.
        let mut writer = SweepWriter::new(target.file, &output, &h)?;
        let res = plan.run(&pending, |r| {
            if ctl.stopped() {
                return Err(uavsec::Error::internal("stopped"));
            }
            writer.write_point(&r)?;
            ctl.count(1);
            Ok(())
        });
        // A stop is reported as one (KeyboardInterrupt), not as its error.
        ctl.check();
        res?;
        writer.finish()
    })
}

/// Unit and meaning of every Monte-Carlo column by its CLI name: the per-slot
/// columns and the per-scheme summaries (`uavsec::sim::metrics`), then the
/// monitors' columns.
#[pyfunction]
pub fn metric_units() -> BTreeMap<&'static str, (&'static str, &'static str)> {
    let mut m = BTreeMap::new();
    for s in SLOT_METRICS {
        m.insert(s.name, (s.unit, s.meaning));
    }
    for r in REPORT_METRICS {
        m.insert(r.name, (r.unit, r.meaning));
    }
    // The registered monitors' columns (`uavsec::sim::monitors`), declared once.
    for (_, c) in uavsec::sim::monitors::registered_columns() {
        m.insert(c.name, (c.unit, c.doc));
    }
    m
}

/// The names of every scheme (the paper's five first; `all` means those five).
#[pyfunction]
pub fn scheme_names() -> (Vec<&'static str>, Vec<&'static str>) {
    (
        Scheme::ALL.iter().map(|s| s.name()).collect(),
        Scheme::REGISTERED.iter().map(|s| s.name()).collect(),
    )
}

/// A Rust panic inside a long call (for the tests: it must arrive as a Python exception).
#[pyfunction]
pub fn panic_for_test(py: Python<'_>) -> PyResult<()> {
    run(py, Some(1), None, |_: &Ctl| -> uavsec::Result<()> {
        panic!("panic_for_test")
    })
}
