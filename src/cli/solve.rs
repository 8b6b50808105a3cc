//! `uavsec solve`: run the BCD for one or all schemes.

use super::args::SolveArgs;
use super::solution_json::{evaluated_asr, solution_json};
use super::{emit, print_json};
use crate::error::Result;
use crate::io::Provenance;
use crate::io::fbl_output::{put_summary_json, slots_json, targets_json, write_design_under};
use crate::io::finite::ensure_finite_value;
use crate::io::hdf5_file::{check_output_path, write_atomic, write_provenance};
use crate::io::results::write_solutions;
use crate::model::System;
use crate::model::fbl::FblTargets;
use crate::model::fbl_schedule::{FblSlot, FblSummary, design_slots, summarise};
use crate::scenario::Scenario;
use crate::solver::{BcdSettings, Solution, check_schemes_runnable};
use crate::study::{budget_notes, solve_all_observed};
use serde_json::{Value, json};
use std::collections::BTreeMap;
use std::fmt::Write;

/// Run `solve`.
pub(super) fn run(a: &SolveArgs) -> Result<i32> {
    // Coded packets are sent by simulate, validate and sweep; a scenario
    // file's [coding] section is accepted (it describes the scenario).
    if a.scenario.fixed.code.is_some() || a.scenario.fixed.code_backoff_db.is_some() {
        return Err(crate::error::Error::input(
            "--code, --code-backoff-db",
            "solve designs schedules and sends no packets; allowed with a code: simulate, validate, sweep",
        ));
    }
    let scenario = a.scenario.scenario()?;
    let sys = scenario.system()?;
    let r = scenario.geometry.eve_uncertainty_m;
    if let Some(path) = &a.output.output {
        check_output_path(path, a.output.force)?;
    }
    for note in budget_notes(&sys, &a.scheme.schemes) {
        eprintln!("uavsec: note: {note}");
    }
    let settings = BcdSettings::of_scenario(&scenario)?;
    check_schemes_runnable(&a.scheme.schemes, settings.fbl())?;
    // One tick per BCD iteration (the driver's observer hook), hidden off a terminal.
    let cap = (settings.max_iterations as u64).max(1);
    let bar = super::progress_bar(cap * a.scheme.schemes.len() as u64, "iterations", false);
    let sols = solve_all_observed(
        &sys,
        &a.scheme.schemes,
        settings,
        &scenario.eve_spec(),
        &|_| bar.inc(1),
    );
    bar.finish_and_clear();
    for s in &sols {
        ensure_finite_solution(s)?;
    }
    // Results go to stdout first: a run that loses the race for --output
    // (exit 2) has still reported them.
    let fbl = scenario
        .fbl
        .targets()
        .map(|t| (t, design_fbl(&sys, &sols, &t)));
    print_results(a, &scenario, &sys, &sols, fbl.as_ref())?;
    if let Some(path) = &a.output.output {
        let prov = Provenance::now(&scenario, 0, rayon::current_num_threads());
        write_atomic(path, a.output.force, |f| {
            write_provenance(f, &prov, "solve")?;
            let root = write_solutions(f, &sys, &sols, r)?;
            if let Some((t, per)) = &fbl {
                for (sol, (slots, summary)) in sols.iter().zip(per) {
                    write_design_under(&root, sol.scheme.name(), t, slots, summary)?;
                }
            }
            Ok(())
        })?;
    }
    Ok(0)
}

/// A solution's short-packet design world: per-slot values and summary.
pub(crate) type DesignFbl = (Vec<FblSlot>, FblSummary);

/// Each solution's short-packet design world: per-slot values and summary
/// (rates from the SINRs against the Eve model it was designed for).
pub(crate) fn design_fbl(sys: &System, sols: &[Solution], t: &FblTargets) -> Vec<DesignFbl> {
    sols.iter()
        .map(|s| {
            let slots = design_slots(&s.schedule, &s.scheme.system(sys), &*s.eve, t);
            let summary = summarise(&slots);
            (slots, summary)
        })
        .collect()
}

/// The short-packet block of the `solve` table (design world).
pub(crate) fn fbl_table(out: &mut String, t: &FblTargets, rows: &[(&str, f64, &FblSummary)]) {
    writeln!(
        out,
        "\nshort packets: n = {}, eps = {}, delta = {} (design world: LoS, the designed Eve)",
        t.blocklength, t.epsilon, t.delta
    )
    .ok();
    writeln!(
        out,
        "{:<8} {:>10} {:>10} {:>10} {:>10} {:>8}",
        "scheme", "ASR", "AST", "AIL", "BLER Bob", "silent"
    )
    .ok();
    let opt = |x: Option<f64>| x.map_or("-".to_string(), |v| format!("{v:.3e}"));
    for (name, asr, s) in rows {
        writeln!(
            out,
            "{:<8} {:>10.6} {:>10.6} {:>10} {:>10} {:>8}",
            name,
            asr,
            s.ast,
            opt(s.ail),
            opt(s.bler_bob),
            format!("{}/{}", s.silent_slots, s.slots)
        )
        .ok();
    }
}

/// The last guard before output: every number of the solution is finite.
fn ensure_finite_solution(s: &Solution) -> Result<()> {
    let asr = [s.asr, s.seconds, s.asr_ideal, s.asr_worst_case];
    let fields: BTreeMap<&str, &[f64]> = BTreeMap::from([
        ("asr_and_seconds", &asr[..]),
        ("history", &s.history[..]),
        ("x", &s.schedule.x[..]),
        ("y", &s.schedule.y[..]),
        ("pa", &s.schedule.pa[..]),
        ("pb", &s.schedule.pb[..]),
        ("alpha", &s.schedule.alpha[..]),
    ]);
    ensure_finite_value(&format!("{} solution", s.scheme.name()), &fields)
}

/// The `solve --json` object: the mission, each scheme's solution and, with
/// `fbl.blocklength`, its design-world short-packet summary (the one builder
/// of this object, also for the Python front).
pub fn solve_json(scenario: &Scenario, sys: &System, sols: &[Solution], per_slot: bool) -> Value {
    let r = scenario.geometry.eve_uncertainty_m;
    let fbl = scenario
        .fbl
        .targets()
        .map(|t| (t, design_fbl(sys, sols, &t)));
    results_json(sys, sols, r, fbl.as_ref(), per_slot)
}

/// The `solve --json` object from the solutions and their short-packet design worlds.
fn results_json(
    sys: &System,
    sols: &[Solution],
    r: f64,
    fbl: Option<&(FblTargets, Vec<DesignFbl>)>,
    per_slot: bool,
) -> Value {
    let mut schemes: Vec<_> = sols.iter().map(|s| solution_json(s, r, per_slot)).collect();
    let mut v = json!({
        "duration_s": sys.duration,
        "slots": sys.slots,
        "eve_uncertainty_m": r,
    });
    if let Some((t, per)) = fbl {
        v["fbl"] = targets_json(t);
        for (j, (slots, summary)) in schemes.iter_mut().zip(per) {
            put_summary_json(j, "", summary);
            if per_slot {
                j["fbl_per_slot"] = slots_json(slots);
            }
        }
    }
    v["schemes"] = json!(schemes);
    v
}

/// Print the solutions as JSON or as a table.
fn print_results(
    a: &SolveArgs,
    scenario: &Scenario,
    sys: &System,
    sols: &[Solution],
    fbl: Option<&(FblTargets, Vec<DesignFbl>)>,
) -> Result<()> {
    let r = scenario.geometry.eve_uncertainty_m;
    if a.json {
        return print_json(&results_json(sys, sols, r, fbl, a.per_slot));
    }
    let mut out = String::new();
    writeln!(
        out,
        "T = {} s, N = {}, P_ave = {:.3} mW, lambda = {}",
        sys.duration,
        sys.slots,
        sys.p_ave * 1e3,
        scenario.power.lambda
    )
    .ok();
    if r > 0.0 {
        writeln!(out, "Eve within r = {r} m of her nominal position").ok();
    }
    let wc_head = if r > 0.0 { "worst-case ASR" } else { "" };
    writeln!(
        out,
        "{:<8} {:>14} {:>14} {:<16} {:>10} {:<16} {:>9}",
        "scheme", "nominal ASR", wc_head, "designed for", "iterations", "stop", "seconds"
    )
    .ok();
    for s in sols {
        let (nominal, worst) = evaluated_asr(s, r);
        let wc = worst.map_or(String::new(), |w| format!("{w:.6}"));
        writeln!(
            out,
            "{:<8} {:>14.6} {:>14} {:<16} {:>10} {:<16} {:>9.3}",
            s.scheme.name(),
            nominal,
            wc,
            s.eve.name(),
            s.iterations,
            s.stop.label(),
            s.seconds
        )
        .ok();
        if let Some(why) = &s.stats.last_failure {
            eprintln!(
                "uavsec: {}: {} trajectory and {} power step(s) failed and were skipped (last: {why})",
                s.scheme, s.stats.trajectory_failures, s.stats.power_failures
            );
        }
    }
    if let Some((t, per)) = fbl {
        let rows: Vec<_> = sols
            .iter()
            .zip(per)
            .map(|(s, (_, summary))| (s.scheme.name(), s.asr, summary))
            .collect();
        fbl_table(&mut out, t, &rows);
    }
    if a.per_slot {
        write_per_slot(&mut out, sys, sols);
    }
    emit(&out)
}

/// The per-slot table of every solution (rates against the paper's Eve).
fn write_per_slot(out: &mut String, sys: &System, sols: &[Solution]) {
    for s in sols {
        writeln!(
            out,
            "\n{}: slot x (m) y (m) Pa (mW) Pb (mW) alpha R_sec",
            s.scheme
        )
        .ok();
        let sys_s = s.scheme.system(sys);
        let r = s.schedule.secrecy_rates(&sys_s);
        for (n, rate) in r.iter().enumerate() {
            writeln!(
                out,
                "{n:>4} {:>9.3} {:>9.3} {:>8.4} {:>8.4} {:>6.4} {:>8.5}",
                s.schedule.x[n],
                s.schedule.y[n],
                s.schedule.pa[n] * 1e3,
                s.schedule.pb[n] * 1e3,
                s.schedule.alpha[n],
                rate
            )
            .ok();
        }
    }
}
