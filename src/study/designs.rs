//! The schedules a study simulates: solved here (in parallel), or given (read
//! from an earlier `solve` output) and checked against the scenario.

use crate::error::{Error, Result};
use crate::model::eve::EveSpec;
use crate::model::{Schedule, System, Tolerance, check_constraints};
use crate::scenario::Scenario;
use crate::solver::{
    BcdSettings, IterationState, Scheme, Solution, check_schemes_runnable, solve_scheme_observed,
};
use rayon::prelude::*;

/// One schedule to study, with its solve when it was solved here.
#[derive(Debug, Clone)]
pub struct Design {
    pub scheme: Scheme,
    pub schedule: Schedule,
    pub solution: Option<Solution>,
}

/// The notes a caller should show before solving `schemes` on `sys`: schemes
/// the budget makes degenerate but still solvable.
pub fn budget_notes(sys: &System, schemes: &[Scheme]) -> Vec<String> {
    schemes.iter().filter_map(|s| s.budget_note(sys)).collect()
}

/// Solve `schemes` on `sys` in parallel on the current pool (each solve is
/// deterministic, so the order of completion changes nothing), each against its
/// Eve model built from `spec` (`Scenario::eve_spec`).
pub fn solve_all(
    sys: &System,
    schemes: &[Scheme],
    settings: BcdSettings,
    spec: &EveSpec,
) -> Vec<Solution> {
    solve_all_observed(sys, schemes, settings, spec, &|_: &IterationState<'_>| {})
}

/// [`solve_all`] with `obs` called after every BCD iteration of every scheme
/// (from the pool's threads; the state names its scheme).
pub fn solve_all_observed(
    sys: &System,
    schemes: &[Scheme],
    settings: BcdSettings,
    spec: &EveSpec,
    obs: &(dyn Fn(&IterationState<'_>) + Sync),
) -> Vec<Solution> {
    schemes
        .par_iter()
        .map(|&s| {
            solve_scheme_observed(sys, s, settings, spec, &mut |st: &IterationState<'_>| {
                obs(st)
            })
        })
        .collect()
}

/// The designs of `schemes`, solved now on the scenario.
pub fn solve_designs(sc: &Scenario, schemes: &[Scheme]) -> Result<Vec<Design>> {
    let sys = sc.system()?;
    let settings = BcdSettings::of_scenario(sc)?;
    check_schemes_runnable(schemes, settings.fbl())?;
    Ok(solve_all(&sys, schemes, settings, &sc.eve_spec())
        .into_iter()
        .map(|sol| Design {
            scheme: sol.scheme,
            schedule: sol.schedule.clone(),
            solution: Some(sol),
        })
        .collect())
}

/// Schedules given from outside the study, e.g. read from a file.
#[derive(Debug, Clone)]
pub struct GivenSchedules {
    /// The input field they came through (e.g. `--schedule`), for errors.
    pub field: String,
    /// Where they came from (e.g. the file's path), for errors.
    pub origin: String,
    pub schedules: Vec<(Scheme, Schedule)>,
}

/// The designs of `schemes` taken from `given`: each must be present, have the
/// scenario's slots and satisfy C1-C8 for its scheme's budget; errors name
/// `given.field`.
pub fn designs_from_schedules(
    sc: &Scenario,
    schemes: &[Scheme],
    given: &GivenSchedules,
) -> Result<Vec<Design>> {
    let field = given.field.as_str();
    let sys = sc.system()?;
    let mut out = Vec::new();
    for &s in schemes {
        let Some((_, sched)) = given.schedules.iter().find(|(k, _)| *k == s) else {
            let have: Vec<&str> = given.schedules.iter().map(|(k, _)| k.name()).collect();
            return Err(Error::input(
                field,
                format!(
                    "{} has no {s} schedule (it has {}); choose with --scheme",
                    given.origin,
                    have.join(", ")
                ),
            ));
        };
        if sched.len() != sys.slots {
            return Err(Error::input(
                field,
                format!(
                    "{s} has {} slots but the scenario has {}; pass the scenario it was solved with",
                    sched.len(),
                    sys.slots
                ),
            ));
        }
        check_constraints(&s.system(&sys), sched, Tolerance::default()).map_err(|v| {
            Error::input(
                field,
                format!("{s} schedule is not feasible for this scenario: {v}"),
            )
        })?;
        out.push(Design {
            scheme: s,
            schedule: sched.clone(),
            solution: None,
        });
    }
    Ok(out)
}
