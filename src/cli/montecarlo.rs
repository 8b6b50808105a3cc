//! Pieces shared by `simulate` and `validate`: the trial-count parser, the
//! schedules to simulate (solved or read back), and the simulator config.

use super::args::MonteCarloArgs;
use crate::error::{Error, Result};
use crate::io::results::read_schedules;
use crate::model::{Schedule, Tolerance, check_constraints};
use crate::scenario::Scenario;
use crate::sim::SimConfig;
use crate::sim::runner::MAX_THREADS;
use crate::solver::{Scheme, Solution, parse_schemes, solve_scheme_at};
use rayon::prelude::*;

/// Largest accepted `--trials` (symbols per slot).
pub const MAX_TRIALS: u64 = 1_000_000_000_000;

/// Parse `--trials`: an integer in 1..=1e12 written as `100000`, `1_000_000`,
/// `1e5` or `1e+5`; zero, negatives, fractions and non-numbers are rejected.
pub fn parse_trials(text: &str) -> Result<u64> {
    let bad = |why: &str| {
        Error::input(
            "--trials",
            format!(
                "{text:?} {why}; allowed: an integer in 1..=1e12 (e.g. 100000, 1_000_000, 1e5)"
            ),
        )
    };
    let t = text.trim().replace('_', "");
    if t.is_empty() || t.starts_with('-') || t.starts_with('+') {
        return Err(bad("is not a positive integer"));
    }
    if let Ok(v) = t.parse::<u64>() {
        return match v {
            0 => Err(bad("is zero")),
            v if v > MAX_TRIALS => Err(bad("is too large")),
            v => Ok(v),
        };
    }
    // A '+' is allowed only as the exponent's sign ("1e+3").
    let plus_ok = t
        .match_indices('+')
        .all(|(i, _)| i > 0 && matches!(t.as_bytes()[i - 1], b'e' | b'E'));
    let ok_chars = plus_ok
        && t.chars()
            .all(|c| c.is_ascii_digit() || matches!(c, '.' | 'e' | 'E' | '+'));
    let v: f64 = t.parse().map_err(|_| bad("is not a number"))?;
    if !ok_chars || !v.is_finite() {
        return Err(bad("is not a number"));
    }
    if v.fract() != 0.0 {
        return Err(bad("is not an integer"));
    }
    if v < 1.0 {
        return Err(bad("is zero"));
    }
    if v > MAX_TRIALS as f64 {
        return Err(bad("is too large"));
    }
    Ok(v as u64)
}

/// One schedule to simulate, with its solve when it was solved here.
pub struct Job {
    pub scheme: Scheme,
    pub schedule: Schedule,
    pub solution: Option<Solution>,
}

/// The schedules of `schemes`: solved now, or read from `--schedule` and checked.
pub fn jobs(sc: &Scenario, mc: &MonteCarloArgs, schemes: &str) -> Result<Vec<Job>> {
    let sys = sc.system()?;
    let wanted = parse_schemes(schemes)?;
    for note in wanted.iter().filter_map(|s| s.budget_note(&sys)) {
        eprintln!("uavsec: note: {note}");
    }
    match &mc.schedule {
        None => Ok(wanted
            .par_iter()
            .map(|&s| {
                let r = sc.geometry.eve_uncertainty_m;
                let sol = solve_scheme_at(&sys, s, (&sc.solver).into(), r);
                Job {
                    scheme: s,
                    schedule: sol.schedule.clone(),
                    solution: Some(sol),
                }
            })
            .collect()),
        Some(path) => {
            let all = read_schedules(path)?;
            let mut out = Vec::new();
            for s in wanted {
                let Some((_, sched)) = all.iter().find(|(k, _)| *k == s) else {
                    let have: Vec<&str> = all.iter().map(|(k, _)| k.name()).collect();
                    return Err(Error::input(
                        "--schedule",
                        format!(
                            "{} has no {s} schedule (it has {}); choose with --scheme",
                            path.display(),
                            have.join(", ")
                        ),
                    ));
                };
                if sched.len() != sys.slots {
                    return Err(Error::input(
                        "--schedule",
                        format!(
                            "{s} has {} slots but the scenario has {}; pass the scenario it was solved with",
                            sched.len(),
                            sys.slots
                        ),
                    ));
                }
                check_constraints(&s.system(&sys), sched, Tolerance::default()).map_err(|v| {
                    Error::input(
                        "--schedule",
                        format!("{s} schedule is not feasible for this scenario: {v}"),
                    )
                })?;
                out.push(Job {
                    scheme: s,
                    schedule: sched.clone(),
                    solution: None,
                });
            }
            Ok(out)
        }
    }
}

/// The simulator configuration from the scenario and the options.
pub fn sim_config(sc: &Scenario, mc: &MonteCarloArgs) -> Result<SimConfig> {
    if mc.batches < 2 {
        return Err(Error::input(
            "--batches",
            format!("{} is out of range; allowed: >= 2", mc.batches),
        ));
    }
    if let Some(t) = mc.threads
        && !(1..=MAX_THREADS).contains(&t)
    {
        return Err(Error::input(
            "--threads",
            format!("{t} is out of range; allowed: 1..={MAX_THREADS}"),
        ));
    }
    let trials = parse_trials(&mc.trials)?;
    if trials < 3 * mc.batches as u64 {
        return Err(Error::input(
            "--trials",
            format!(
                "{trials} is too few for {} batches; allowed: >= 3 x --batches = {}",
                mc.batches,
                3 * mc.batches as u64
            ),
        ));
    }
    Ok(SimConfig {
        trials,
        batches: mc.batches,
        threads: mc.threads,
        ..SimConfig::from_scenario(sc)
    })
}

#[cfg(test)]
mod tests {
    use super::parse_trials;

    #[test]
    fn trials_forms() {
        assert_eq!(parse_trials("1e5").unwrap(), 100_000);
        assert_eq!(parse_trials("100000").unwrap(), 100_000);
        assert_eq!(parse_trials("1_000_000").unwrap(), 1_000_000);
        assert_eq!(parse_trials("2.5e3").unwrap(), 2500);
        assert_eq!(parse_trials("1E7").unwrap(), 10_000_000);
        assert_eq!(parse_trials("1e+3").unwrap(), 1000);
        assert_eq!(parse_trials("1E+12").unwrap(), 1_000_000_000_000);
        for bad in [
            "0", "-5", "1.5", "0.5e1x", "1e-3", "abc", "", "inf", "nan", "-1e5", "1e13", "0e5",
            "1e+13", "+1e3", "1+e3", "1e++3", "1.5e+0", "1e+-3",
        ] {
            assert!(parse_trials(bad).is_err(), "{bad}");
        }
    }
}
