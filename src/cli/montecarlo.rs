//! Pieces shared by `simulate` and `validate`: the trial-count parser, the
//! designs to study (solved, or read from `--schedule`), and the simulator
//! configuration from the flags.

use super::args::{MonteCarloArgs, PrecisionArgs};
use crate::error::{Error, Result};
use crate::io::results::read_schedules;
use crate::scenario::Scenario;
use crate::sim::SimConfig;
use crate::sim::config::DEFAULT_TRIALS;
use crate::sim::config::MAX_TRIALS;
use crate::sim::cost::RunEstimate;
use crate::sim::precision::{DEFAULT_MAX_TRIALS, MAX_TARGET_STDERR};
use crate::solver::Scheme;
use crate::study::{Design, GivenSchedules, budget_notes, designs_from_schedules, solve_designs};

/// Parse `--trials`: an integer in 1..=1e12 written as `100000`, `1_000_000`,
/// `1e5` or `1e+5`; zero, negatives, fractions and non-numbers are rejected.
pub(super) fn parse_trials(text: &str) -> Result<u64> {
    parse_symbols("--trials", text)
}

/// Parse a symbol count of flag `field` (the forms of [`parse_trials`]).
pub(super) fn parse_symbols(field: &str, text: &str) -> Result<u64> {
    let bad = |why: &str| {
        Error::input(
            field,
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

/// The designs of `schemes` (budget notes on stderr first): solved now, or
/// read from `--schedule` and checked against the scenario.
pub(super) fn designs(
    sc: &Scenario,
    mc: &MonteCarloArgs,
    schemes: &[Scheme],
) -> Result<Vec<Design>> {
    for note in budget_notes(&sc.system()?, schemes) {
        eprintln!("uavsec: note: {note}");
    }
    // Before long work: an a-priori estimate (issue 17 item 9).
    let solved = if mc.schedule.is_some() {
        0
    } else {
        schemes.len()
    };
    let fading = sc.impairments().fading.is_faded();
    let threads = mc.threads.unwrap_or_else(rayon::current_num_threads);
    let trials = match &mc.trials {
        Some(t) => parse_trials(t)?,
        None => DEFAULT_TRIALS,
    };
    let est = RunEstimate::of(
        sc.mobility.slots as usize,
        solved,
        schemes.len(),
        trials,
        threads,
        fading,
    );
    // A precision-target run's size is known after its pilot only.
    if let Some(note) = est
        .long_run_note()
        .filter(|_| mc.precision.target_stderr.is_none())
    {
        eprintln!("uavsec: note: {note}");
    }
    match &mc.schedule {
        None => solve_designs(sc, schemes),
        Some(path) => {
            let given = GivenSchedules {
                field: "--schedule".into(),
                origin: path.display().to_string(),
                schedules: read_schedules(path)?,
            };
            designs_from_schedules(sc, schemes, &given)
        }
    }
}

/// The simulator configuration from the scenario and the flags, checked
/// (`SimConfig::check`: the one home of its limits) before any work.
pub(super) fn sim_config(sc: &Scenario, mc: &MonteCarloArgs) -> Result<SimConfig> {
    let (target_stderr, max_trials) = precision(sc, mc.trials.as_deref(), &mc.precision)?;
    let cfg = SimConfig {
        trials: match &mc.trials {
            Some(t) => parse_trials(t)?,
            None => DEFAULT_TRIALS,
        },
        batches: mc.batches,
        threads: mc.threads,
        target_stderr,
        max_trials,
        ..SimConfig::from_scenario(sc)
    };
    cfg.check()?;
    Ok(cfg)
}

/// Parse `--target-stderr`: a finite number in (0, MAX_TARGET_STDERR].
pub(super) fn parse_target_stderr(text: &str) -> Result<f64> {
    let bad = || {
        Error::input(
            "--target-stderr",
            format!(
                "{text:?} is out of range; allowed: a finite number in (0, {MAX_TARGET_STDERR}] (bit/s/Hz)"
            ),
        )
    };
    let x: f64 = text.trim().parse().map_err(|_| bad())?;
    if x > 0.0 && x <= MAX_TARGET_STDERR {
        Ok(x)
    } else {
        Err(bad())
    }
}

/// The precision target and `--max-trials` of the flags (the target of
/// `--target-stderr`, else the scenario's `simulation.target_stderr` unless
/// `--trials` is given): `--trials` with `--target-stderr` and `--max-trials`
/// without a target are refused (exit 2 naming both flags).
pub(super) fn precision(
    sc: &Scenario,
    trials: Option<&str>,
    p: &PrecisionArgs,
) -> Result<(Option<f64>, u64)> {
    if trials.is_some() && p.target_stderr.is_some() {
        return Err(Error::input(
            "--trials, --target-stderr",
            "are exclusive: give a trial count or a precision target, not both",
        ));
    }
    let target = match &p.target_stderr {
        Some(t) => Some(parse_target_stderr(t)?),
        None if trials.is_none() => sc.simulation.target_stderr,
        None => None,
    };
    let max_trials = match &p.max_trials {
        Some(t) => parse_symbols("--max-trials", t)?,
        None => DEFAULT_MAX_TRIALS,
    };
    if p.max_trials.is_some() && target.is_none() {
        return Err(Error::input(
            "--max-trials, --target-stderr",
            "--max-trials bounds a precision-target run; allowed: with --target-stderr (or simulation.target_stderr) only",
        ));
    }
    Ok((target, max_trials))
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
