//! The study calls: each checks its arguments (raising `InputError` before
//! any work), runs the study the CLI runs (`uavsec::study`, `uavsec::sweep`)
//! through [`crate::run::run`], and returns the CLI's JSON object as text.

use crate::errors::{invalid, to_py};
use crate::run::{Ctl, run};
use crate::scenario::PyScenario;
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use serde_json::json;
use std::collections::BTreeMap;
use uavsec::cli::{
    SimulateRun, fbl_settings, fbl_worlds, simulate_json, solve_json, validate_json,
};
use uavsec::io::ensure_finite_value;
use uavsec::model::Schedule;
use uavsec::scenario::Scenario;
use uavsec::scenario::limits::MAX_TARGET_STDERR;
use uavsec::sim::config::{
    DEFAULT_BATCHES, DEFAULT_MAX_TRIALS, MAX_THREADS, MAX_TRIALS,
};
use uavsec::sim::{EveMode, Modulation, SimConfig};
use uavsec::solver::{Scheme, Solution, parse_schemes};
use uavsec::study::{
    Design, GivenSchedules, budget_notes, designs_from_schedules, solve_all, solve_designs,
    validate_designs, validation_config,
};

/// A schedule handed in from Python: scheme name and x, y (m), pa, pb (W), alpha.
type GivenSchedule = (String, Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>);

/// The schemes of the comma list `text` (or `all`), each at most once.
pub(crate) fn schemes_of(py: Python<'_>, text: &str) -> PyResult<Vec<Scheme>> {
    let schemes = parse_schemes(text).map_err(|e| match e {
        uavsec::Error::Input { message, .. } => invalid(py, "schemes", &message),
        e => to_py(py, e),
    })?;
    for (k, s) in schemes.iter().enumerate() {
        if schemes[..k].contains(s) {
            return Err(invalid(
                py,
                "schemes",
                &format!("{s} is listed twice; allowed: each scheme at most once"),
            ));
        }
    }
    Ok(schemes)
}

/// `threads` checked as `--threads` is: None (one per core) or 1..=MAX_THREADS.
pub(crate) fn threads_of(py: Python<'_>, threads: Option<i64>) -> PyResult<Option<usize>> {
    match threads {
        None => Ok(None),
        Some(n) if n >= 1 && n <= MAX_THREADS as i64 => Ok(Some(n as usize)),
        Some(n) => Err(invalid(
            py,
            "threads",
            &format!("{n} is out of range; allowed: an integer in 1..={MAX_THREADS}"),
        )),
    }
}

/// `trials` (symbols per slot) checked as `--trials` is: an integer in 1..=1e12.
pub(crate) fn trials_of(py: Python<'_>, trials: f64) -> PyResult<u64> {
    symbols_of(py, "trials", trials)
}

/// A symbol count `field` checked as `--trials` / `--max-trials` are: an
/// integer in 1..=1e12.
fn symbols_of(py: Python<'_>, field: &str, n: f64) -> PyResult<u64> {
    if n.is_finite() && n.fract() == 0.0 && n >= 1.0 && n <= MAX_TRIALS as f64 {
        Ok(n as u64)
    } else {
        Err(invalid(
            py,
            field,
            &format!("{n} is not allowed; allowed: an integer in 1..=1e12 (e.g. 100_000, 1e5)"),
        ))
    }
}

/// The symbols per slot of a call without a precision target (the CLI's `--trials` default).
const DEFAULT_PY_TRIALS: u64 = 100_000;

/// How much to simulate, as given: `trials`, or `target_stderr` (with an
/// optional `max_trials`); neither: the scenario's `simulation.target_stderr`
/// if set, else 100 000 symbols per slot (docs/statistics.md, precision target).
#[derive(Clone, Copy)]
struct Amount {
    trials: Option<f64>,
    target_stderr: Option<f64>,
    max_trials: Option<f64>,
}

/// Sets `cfg.trials`, `cfg.target_stderr` and `cfg.max_trials` from `a` by
/// the CLI's rule (`cli::precision`): `trials` and `target_stderr` are
/// exclusive, `max_trials` needs a target.
fn apply_amount(py: Python<'_>, sc: &Scenario, a: Amount, cfg: &mut SimConfig) -> PyResult<()> {
    if a.trials.is_some() && a.target_stderr.is_some() {
        return Err(invalid(
            py,
            "trials, target_stderr",
            "are exclusive: give a trial count or a precision target, not both",
        ));
    }
    let target = match a.target_stderr {
        Some(x) if x > 0.0 && x <= MAX_TARGET_STDERR => Some(x),
        Some(x) => {
            return Err(invalid(
                py,
                "target_stderr",
                &format!(
                    "{x} is out of range; allowed: a finite number in (0, {MAX_TARGET_STDERR}]"
                ),
            ));
        }
        None if a.trials.is_none() => sc.simulation.target_stderr,
        None => None,
    };
    if a.max_trials.is_some() && target.is_none() {
        return Err(invalid(
            py,
            "max_trials, target_stderr",
            "max_trials bounds a precision-target run; allowed: with target_stderr (or simulation.target_stderr) only",
        ));
    }
    cfg.target_stderr = target;
    cfg.max_trials = match a.max_trials {
        Some(n) => symbols_of(py, "max_trials", n)?,
        None => DEFAULT_MAX_TRIALS,
    };
    cfg.trials = match a.trials {
        Some(n) => trials_of(py, n)?,
        None => DEFAULT_PY_TRIALS,
    };
    Ok(())
}

/// The progress total of a Monte-Carlo call: the symbols of a fixed run, or
/// the bound `max_trials` per slot of a precision-target run (which may stop earlier).
fn symbols_bound(cfg: &SimConfig, slots: usize, designs: usize) -> u64 {
    let per_slot = cfg.target_stderr.map_or(cfg.trials, |_| cfg.max_trials);
    per_slot
        .saturating_mul(slots as u64)
        .saturating_mul(designs as u64)
}

/// The last guard before output, as `solve`'s: every number of `s` is finite.
fn ensure_finite_solution(s: &Solution) -> uavsec::Result<()> {
    let asr = [s.asr, s.seconds, s.asr_ideal, s.asr_worst_case];
    let fields: BTreeMap<&str, &[f64]> = BTreeMap::from([
        ("asr_and_seconds", &asr[..]),
        ("history", &s.history[..]),
        ("x", s.schedule.x()),
        ("y", s.schedule.y()),
        ("pa", s.schedule.pa()),
        ("pb", s.schedule.pb()),
        ("alpha", s.schedule.alpha()),
    ]);
    ensure_finite_value(&format!("{} solution", s.scheme.name()), &fields)
}

/// The schedule of `s` as a dict of numpy arrays `x`, `y` (m), `pa`, `pb` (W), `alpha`.
fn schedule_arrays<'py>(py: Python<'py>, s: &Schedule) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let (x, y, pa, pb, alpha) = s.clone().into_parts();
    for (k, v) in [("x", x), ("y", y), ("pa", pa), ("pb", pb), ("alpha", alpha)] {
        d.set_item(k, PyArray1::from_vec(py, v))?;
    }
    Ok(d)
}

/// Solve `schemes` (comma list or `all`) on `scenario` as `uavsec solve
/// --json --per-slot` does: returns (the CLI's JSON text, each scheme's
/// schedule as numpy arrays, the budget notes the CLI prints on stderr).
#[pyfunction]
#[pyo3(signature = (scenario, schemes, threads=None, progress=None))]
pub fn solve<'py>(
    py: Python<'py>,
    scenario: &PyScenario,
    schemes: &str,
    threads: Option<i64>,
    progress: Option<&Bound<'py, PyAny>>,
) -> PyResult<(String, Vec<Bound<'py, PyDict>>, Vec<String>)> {
    let schemes = schemes_of(py, schemes)?;
    let threads = threads_of(py, threads)?;
    let sc = scenario.inner.clone();
    let sys = sc.system().map_err(|e| to_py(py, e))?;
    let settings = uavsec::solver::BcdSettings::of_scenario(&sc).map_err(|e| to_py(py, e))?;
    uavsec::solver::check_schemes_runnable(&schemes, settings.fbl()).map_err(|e| to_py(py, e))?;
    let notes = budget_notes(&sys, &schemes);
    let spec = sc.eve_spec();
    let sols = run(py, threads, progress, move |ctl: &Ctl| {
        ctl.set_total(schemes.len() as u64);
        let sols = solve_all(&sys, &schemes, settings, &spec);
        for s in &sols {
            ensure_finite_solution(s)?;
        }
        ctl.advance(sols.len() as u64);
        let v = solve_json(&sc, &sys, &sols, true);
        Ok((v.to_string(), sols))
    })?;
    let arrays = sols
        .1
        .iter()
        .map(|s| schedule_arrays(py, &s.schedule))
        .collect::<PyResult<Vec<_>>>()?;
    Ok((sols.0, arrays, notes))
}

/// The simulator configuration of a `simulate`/`validate` call, checked.
struct McArgs {
    sc: Scenario,
    cfg: SimConfig,
    schemes: Vec<Scheme>,
    given: Option<GivenSchedules>,
    threads: Option<usize>,
}

#[allow(clippy::too_many_arguments)]
fn mc_args(
    py: Python<'_>,
    scenario: &PyScenario,
    amount: Amount,
    schemes: &str,
    schedules: Option<Vec<GivenSchedule>>,
    eve: &str,
    modulation: &str,
    batches: Option<i64>,
    threads: Option<i64>,
) -> PyResult<McArgs> {
    let sc = scenario.inner.clone();
    let schemes = schemes_of(py, schemes)?;
    let threads = threads_of(py, threads)?;
    let batches = match batches {
        None => DEFAULT_BATCHES,
        Some(b) => u32::try_from(b).map_err(|_| {
            invalid(
                py,
                "batches",
                &format!("{b} is out of range; allowed: an integer >= 2"),
            )
        })?,
    };
    let mut cfg = SimConfig {
        batches,
        threads,
        ..SimConfig::from_scenario(&sc)
    };
    apply_amount(py, &sc, amount, &mut cfg)?;
    cfg.eve = match eve {
        "baseline" => EveMode::Baseline,
        "joint" => EveMode::Joint,
        "both" => EveMode::Both,
        _ => {
            return Err(invalid(
                py,
                "eve",
                &format!("{eve:?}; allowed: baseline, joint, both"),
            ));
        }
    };
    cfg.modulation = match modulation {
        "gaussian" => Modulation::Gaussian,
        "qpsk" => Modulation::Qpsk,
        "16qam" => Modulation::Qam16,
        _ => {
            return Err(invalid(
                py,
                "modulation",
                &format!("{modulation:?}; allowed: gaussian, qpsk, 16qam"),
            ));
        }
    };
    cfg.check().map_err(|e| to_py(py, e))?;
    let given = match schedules {
        None => None,
        Some(list) => {
            let mut out = Vec::new();
            for (name, x, y, pa, pb, alpha) in list {
                let scheme: Scheme = name.parse().map_err(|e| match e {
                    uavsec::Error::Input { message, .. } => invalid(py, "schedules", &message),
                    e => to_py(py, e),
                })?;
                let s = Schedule::new(x, y, pa, pb, alpha).map_err(|e| match e {
                    uavsec::Error::Input { field, message } => {
                        invalid(py, &format!("schedules ({name}.{field})"), &message)
                    }
                    e => to_py(py, e),
                })?;
                out.push((scheme, s));
            }
            Some(GivenSchedules {
                field: "schedules".into(),
                origin: "the schedules given".into(),
                schedules: out,
            })
        }
    };
    Ok(McArgs {
        sc,
        cfg,
        schemes,
        given,
        threads,
    })
}

/// The designs of a call: solved now, or the given schedules checked.
fn designs_of(a: &McArgs) -> uavsec::Result<Vec<Design>> {
    match &a.given {
        None => solve_designs(&a.sc, &a.schemes),
        Some(g) => designs_from_schedules(&a.sc, &a.schemes, g),
    }
}

/// Simulate as `uavsec simulate --json --per-slot` does: returns (the CLI's
/// JSON text, the budget notes).
#[pyfunction]
#[pyo3(signature = (scenario, trials, schemes, schedules=None, eve="both", modulation="gaussian", batches=None, threads=None, progress=None, target_stderr=None, max_trials=None))]
#[allow(clippy::too_many_arguments)]
pub fn simulate<'py>(
    py: Python<'py>,
    scenario: &PyScenario,
    trials: Option<f64>,
    schemes: &str,
    schedules: Option<Vec<GivenSchedule>>,
    eve: &str,
    modulation: &str,
    batches: Option<i64>,
    threads: Option<i64>,
    progress: Option<&Bound<'py, PyAny>>,
    target_stderr: Option<f64>,
    max_trials: Option<f64>,
) -> PyResult<(String, Vec<String>)> {
    let amount = Amount {
        trials,
        target_stderr,
        max_trials,
    };
    let a = mc_args(
        py, scenario, amount, schemes, schedules, eve, modulation, batches, threads,
    )?;
    let sys = a.sc.system().map_err(|e| to_py(py, e))?;
    let notes = match a.given {
        None => budget_notes(&sys, &a.schemes),
        Some(_) => Vec::new(),
    };
    let threads = a.threads;
    // The short-packet settings checked before any work, as the CLI does.
    let fbl = fbl_settings(&a.sc, &a.cfg).map_err(|e| to_py(py, e))?;
    let text = run(py, threads, progress, move |ctl: &Ctl| {
        let designs = designs_of(&a)?;
        let cfg = &a.cfg;
        ctl.set_total(symbols_bound(cfg, sys.slots(), designs.len()));
        let inc = |n: u64| ctl.advance(n);
        let reports = uavsec::study::simulate_designs(&sys, &designs, cfg, Some(&inc))?;
        ensure_finite_value("simulate results", &reports)?;
        let worlds = fbl
            .as_ref()
            .map(|run| fbl_worlds(run, &a.sc, &sys, cfg, &designs))
            .transpose()?;
        let done = SimulateRun {
            sys: &sys,
            cfg,
            designs: &designs,
            reports: &reports,
            fbl: worlds.as_deref(),
        };
        Ok(simulate_json(&done, true).to_string())
    })?;
    Ok((text, notes))
}

/// Validate as `uavsec validate --json` does: returns (the CLI's JSON text,
/// the per-slot Monte Carlo of every scheme as JSON text, the budget notes).
#[pyfunction]
#[pyo3(signature = (scenario, trials, schemes, schedules=None, eve="both", modulation="gaussian", batches=None, threads=None, progress=None, target_stderr=None, max_trials=None))]
#[allow(clippy::too_many_arguments)]
pub fn validate<'py>(
    py: Python<'py>,
    scenario: &PyScenario,
    trials: Option<f64>,
    schemes: &str,
    schedules: Option<Vec<GivenSchedule>>,
    eve: &str,
    modulation: &str,
    batches: Option<i64>,
    threads: Option<i64>,
    progress: Option<&Bound<'py, PyAny>>,
    target_stderr: Option<f64>,
    max_trials: Option<f64>,
) -> PyResult<(String, String, Vec<String>)> {
    let amount = Amount {
        trials,
        target_stderr,
        max_trials,
    };
    let a = mc_args(
        py, scenario, amount, schemes, schedules, eve, modulation, batches, threads,
    )?;
    let sys = a.sc.system().map_err(|e| to_py(py, e))?;
    // Checked before any solve, as the CLI does.
    let cfg = validation_config(&a.cfg).map_err(|e| to_py(py, e))?;
    let notes = match a.given {
        None => budget_notes(&sys, &a.schemes),
        Some(_) => Vec::new(),
    };
    let threads = a.threads;
    let out = run(py, threads, progress, move |ctl: &Ctl| {
        let designs = designs_of(&a)?;
        ctl.set_total(symbols_bound(&cfg, sys.slots(), designs.len()));
        let inc = |n: u64| ctl.advance(n);
        let study = validate_designs(&sys, &designs, &cfg, Some(&inc))?;
        let verdicts: Vec<_> = study.results.iter().map(|(_, v)| v).collect();
        ensure_finite_value("validate results", &verdicts)?;
        let per_slot: Vec<_> = study
            .results
            .iter()
            .zip(&study.reports)
            .map(|((s, _), r)| json!({"name": s.name(), "per_slot": r.per_slot}))
            .collect();
        Ok((
            validate_json(&study).to_string(),
            serde_json::Value::from(per_slot).to_string(),
        ))
    })?;
    Ok((out.0, out.1, notes))
}
