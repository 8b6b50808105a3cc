//! `uavsec simulate`: solve (or read) the schedules, run the link-level Monte
//! Carlo, print a link-level-simulator style report, optionally write HDF5.

use super::args::{EveArg, ModulationArg, SimulateArgs};
use super::montecarlo::{designs, sim_config};
use super::simulate_table::report_table;
use super::{emit, print_json, progress_bar};
use crate::error::Result;
use crate::io::Provenance;
use crate::io::finite::ensure_finite_value;
use crate::io::hdf5_file::{check_output_path, group, write_atomic, write_provenance};
use crate::io::montecarlo_file::{DESIGN_NOTE, write_joint_eve_curve, write_report};
use crate::io::results::{write_convergence, write_schedule};
use crate::model::System;
use crate::scenario::Scenario;
use crate::sim::metrics::REPORT_METRICS;
use crate::sim::{EveMode, Modulation, SimConfig, SimReport};
use crate::study::{Design, joint_eve_curve, simulate_designs};
use serde_json::json;

/// Run `simulate`.
pub fn run(a: &SimulateArgs) -> Result<i32> {
    let sc = a
        .scenario
        .scenario_with_schedule(a.mc.schedule.as_deref())?;
    let sc = a.mc.impairments.apply(sc)?;
    let sys = sc.system()?;
    let mut cfg = sim_config(&sc, &a.mc)?;
    cfg.eve = match a.eve {
        EveArg::Baseline => EveMode::Baseline,
        EveArg::Joint => EveMode::Joint,
        EveArg::Both => EveMode::Both,
    };
    cfg.modulation = match a.modulation {
        ModulationArg::Gaussian => Modulation::Gaussian,
        ModulationArg::Qpsk => Modulation::Qpsk,
        ModulationArg::Qam16 => Modulation::Qam16,
    };
    if let Some(path) = &a.output.output {
        check_output_path(path, a.output.force)?;
    }
    let jobs = designs(&sc, &a.mc, &a.scheme.schemes)?;
    let total = cfg.trials * sys.slots as u64 * jobs.len() as u64;
    let bar = progress_bar(total, "symbols", a.mc.quiet || total < 20_000_000);
    let inc = |n: u64| bar.inc(n);
    let reports = simulate_designs(&sys, &jobs, &cfg, Some(&inc))?;
    bar.finish_and_clear();
    ensure_finite_value("simulate results", &reports)?;
    let done = Done {
        sys: &sys,
        cfg: &cfg,
        designs: &jobs,
        reports: &reports,
    };
    // Written after the results are printed: a run that loses the race for
    // --output (exit 2) has still reported them.
    if a.mc.json {
        print_json(&json_report(&done, a.per_slot))?;
    } else {
        emit(&report_table(&sys, &cfg, &jobs, &reports, a.per_slot))?;
    }
    write_output(a, &sc, &done)?;
    Ok(0)
}

/// A finished run: the designs and their reports.
pub struct Done<'a> {
    pub sys: &'a System,
    pub cfg: &'a SimConfig,
    pub designs: &'a [Design],
    pub reports: &'a [SimReport],
}

/// Write `--output`, if given: provenance, each scheme's schedule, convergence
/// and Monte-Carlo report, and the joint Eve's curve.
fn write_output(a: &SimulateArgs, sc: &Scenario, d: &Done) -> Result<()> {
    let Some(path) = &a.output.output else {
        return Ok(());
    };
    let threads = d.reports.first().map(|r| r.threads).unwrap_or(1);
    let prov = Provenance::now(sc, d.cfg.trials, threads);
    write_atomic(path, a.output.force, |f| {
        write_provenance(f, &prov, "simulate")?;
        let root = group(f, "schemes")?;
        for (job, r) in d.designs.iter().zip(d.reports) {
            let g = group(&root, job.scheme.name())?;
            write_schedule(&g, d.sys, job.scheme, &job.schedule)?;
            if let Some(sol) = &job.solution {
                write_convergence(&g, sol)?;
            }
            write_report(&g, r)?;
        }
        write_joint_eve_curve(f, &joint_eve_curve(d.sys, d.designs, d.reports))
    })
}

/// The run as JSON: settings, then per scheme every report metric.
pub fn json_report(d: &Done, per_slot: bool) -> serde_json::Value {
    let schemes: Vec<_> = d
        .designs
        .iter()
        .zip(d.reports)
        .map(|(j, r)| {
            let mut v = json!({ "name": j.scheme.name() });
            for m in REPORT_METRICS {
                // Without an uncertainty disk there is no worst case to report.
                if m.name == "asr_worst_case" && r.asr_worst_case.is_none() {
                    continue;
                }
                v[m.name] = match (m.unit, (m.get)(r)) {
                    ("symbols", Some(x)) => json!(x as u64),
                    (_, x) => json!(x),
                };
            }
            v["symbols_per_second"] = json!(r.symbols as f64 / r.seconds.max(1e-12));
            if per_slot {
                v["per_slot"] = json!(r.per_slot);
            }
            v
        })
        .collect();
    let cfg = d.cfg;
    json!({
        "trials": cfg.trials,
        "seed": cfg.seed,
        "batches": cfg.batches,
        "modulation": cfg.modulation.cli_name(),
        "eve": cfg.eve.cli_name(),
        "duration_s": d.sys.duration,
        "slots": d.sys.slots,
        "impairments": cfg.impairments,
        "impairments_text": cfg.impairments.describe(),
        "design_note": DESIGN_NOTE,
        "schemes": schemes,
    })
}
