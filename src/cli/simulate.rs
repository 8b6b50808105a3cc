//! `uavsec simulate`: solve (or read) the schedules, run the link-level Monte
//! Carlo, print a link-level-simulator style report, optionally write HDF5.

use super::args::{EveArg, SimulateArgs};
use super::montecarlo::{designs, sim_config};
use super::simulate_coded::{
    CodedRun, coded_table, modulations, put_coded_json, run_coded, write_coded_run,
};
use super::simulate_table::report_table;
use super::{emit, print_json, progress_bar};
use crate::error::Error;
use crate::error::Result;
use crate::io::Provenance;
use crate::io::fbl_output::{put_world_json, targets_json, write_design, write_world};
use crate::io::finite::ensure_finite_value;
use crate::io::hdf5_file::{check_output_path, group, write_atomic, write_provenance};
use crate::io::montecarlo_file::{DESIGN_NOTE, write_joint_eve_curve, write_report};
use crate::io::results::{write_convergence, write_schedule};
use crate::model::System;
use crate::scenario::Scenario;
use crate::sim::eves::{EVE_COLUMNS, EvesReport, SUMMARY_COLUMNS, WORST_COLUMNS};
use crate::sim::fbl::{FblRun, FblWorld, simulated_fbl};
use crate::sim::metrics::report_columns;
use crate::sim::rng::scheme_stream;
use crate::sim::{EveMode, SimConfig, SimReport};
use crate::study::{Design, joint_eve_curve, simulate_designs};
use serde_json::json;

/// Run `simulate`.
pub(super) fn run(a: &SimulateArgs) -> Result<i32> {
    let sc = a
        .scenario
        .scenario_with_schedule(a.mc.schedule.as_deref())?;
    let sc = a.mc.impairments.apply(sc)?;
    let sc = a.mc.monitors.apply(sc)?;
    let sys = sc.system()?;
    let mut cfg = sim_config(&sc, &a.mc)?;
    cfg.eve = match a.eve {
        EveArg::Baseline => EveMode::Baseline,
        EveArg::Joint => EveMode::Joint,
        EveArg::Both => EveMode::Both,
    };
    let (symbols, coded) = modulations(a, &sc)?;
    // Several Eves reach the uncoded, long-packet chain only (sim::eves).
    if coded.is_some() {
        sc.one_eve_only("the coded chain (coding.code)")?;
    }
    if sc.fbl.targets().is_some() {
        sc.one_eve_only("the short-packet evaluation (fbl.blocklength)")?;
    }
    cfg.modulation = symbols;
    // A coded packet may end in part of a coherence block (the chain draws a
    // block per L symbols and a shorter last one); the short-packet
    // predictions (F8) need whole blocks: a coded run omits them and says why.
    let (fbl, fbl_omitted) = match fbl_run(a, &sc, &cfg) {
        Err(Error::Input { field, message })
            if coded.is_some() && partial_last_block(&sc, &cfg) =>
        {
            (None, Some(format!("{field}: {message}")))
        }
        other => (other?, None),
    };
    if let Some(path) = &a.output.output {
        check_output_path(path, a.output.force)?;
    }
    let jobs = designs(&sc, &a.mc, &a.scheme.schemes)?;
    // A precision-target run's bar counts to its upper bound (--max-trials).
    let per_slot_bound = cfg.target_stderr.map_or(cfg.trials, |_| cfg.max_trials);
    let total = per_slot_bound * sys.slots as u64 * jobs.len() as u64;
    let bar = progress_bar(total, "symbols", a.mc.quiet || total < 20_000_000);
    let inc = |n: u64| bar.inc(n);
    let reports = simulate_designs(&sys, &jobs, &cfg, Some(&inc))?;
    bar.finish_and_clear();
    ensure_finite_value("simulate results", &reports)?;
    let coded = coded
        .map(|(c, t)| run_coded(&sc, &sys, &cfg, &jobs, &c, &t, a.code_backoff_search))
        .transpose()?
        .map(|c| CodedRun { fbl_omitted, ..c });
    if let Some(c) = &coded {
        ensure_finite_value("coded results", &c.reports)?;
    }
    let worlds = fbl
        .as_ref()
        .map(|run| fbl_worlds(run, &sc, &sys, &cfg, &jobs))
        .transpose()?;
    let done = Done {
        sys: &sys,
        cfg: &cfg,
        designs: &jobs,
        reports: &reports,
        fbl: worlds.as_deref(),
    };
    // Written after the results are printed: a run that loses the race for
    // --output (exit 2) has still reported them.
    if a.mc.json {
        let mut v = json_report(&done, a.per_slot);
        if let Some(c) = &coded {
            put_coded_json(&mut v, c, a.per_slot);
        }
        print_json(&v)?;
    } else {
        let mut out = report_table(&sys, &cfg, &jobs, &reports, a.per_slot);
        if let Some(w) = &worlds {
            fbl_table(&mut out, &jobs, w);
        }
        if let Some(c) = &coded {
            coded_table(&mut out, &jobs, c, a.per_slot);
        }
        emit(&out)?;
    }
    write_output(a, &sc, &done, coded.as_ref())?;
    Ok(0)
}

/// A finished run: the designs and their reports.
pub struct Done<'a> {
    pub sys: &'a System,
    pub cfg: &'a SimConfig,
    pub designs: &'a [Design],
    pub reports: &'a [SimReport],
    /// The short-packet worlds (with fbl.blocklength), one per design.
    pub fbl: Option<&'a [FblWorld]>,
}

/// The short-packet evaluation's settings of a scenario (None without
/// fbl.blocklength), checked before any work: a packet over several fading
/// blocks must span whole blocks (docs/fbl.md; the error names both fields).
pub fn fbl_settings(sc: &Scenario, cfg: &SimConfig) -> Result<Option<FblRun>> {
    let Some(targets) = sc.fbl.targets() else {
        return Ok(None);
    };
    let run = FblRun {
        targets,
        coherence_symbols: cfg.coherence_symbols,
        seed: cfg.seed,
        stream: 0,
        joint: cfg.eve.joint(),
        g2g_scale: cfg.g2g_scale,
    };
    run.method(&cfg.impairments)?;
    Ok(Some(run))
}

/// Whether a packet of fbl.blocklength channel uses ends in part of a
/// coherence block (n > L, n not a multiple of L).
fn partial_last_block(sc: &Scenario, cfg: &SimConfig) -> bool {
    let l = cfg.coherence_symbols.max(1);
    sc.fbl
        .blocklength
        .is_some_and(|n| n > l && !n.is_multiple_of(l))
}

/// [`fbl_settings`], naming the flag too when `--blocklength` was given.
fn fbl_run(a: &SimulateArgs, sc: &Scenario, cfg: &SimConfig) -> Result<Option<FblRun>> {
    match fbl_settings(sc, cfg) {
        Err(Error::Input { field, message }) if a.scenario.fixed.blocklength.is_some() => {
            Err(Error::input(
                field.replace("fbl.blocklength", "--blocklength (fbl.blocklength)"),
                message,
            ))
        }
        other => other,
    }
}

/// Each design's short-packet simulated world (docs/fbl.md), its channel
/// draws keyed by the scheme's name.
pub fn fbl_worlds(
    run: &FblRun,
    sc: &Scenario,
    sys: &System,
    cfg: &SimConfig,
    jobs: &[Design],
) -> Result<Vec<FblWorld>> {
    let spec = sc.eve_spec();
    jobs.iter()
        .map(|d| {
            let run = FblRun {
                stream: scheme_stream(d.scheme.name()),
                ..*run
            };
            let eve = d.scheme.eve_model(&spec);
            let w = simulated_fbl(
                &d.scheme.system(sys),
                &d.schedule,
                &*eve,
                &cfg.impairments,
                &run,
            )?;
            w.ensure_finite(d.scheme.name())?;
            Ok(w)
        })
        .collect()
}

/// The short-packet block of the `simulate` table: the design world's AST
/// beside the simulated world's AST, Bob's block error and both Eves' AIL.
fn fbl_table(out: &mut String, jobs: &[Design], worlds: &[FblWorld]) {
    use std::fmt::Write;
    let Some(w0) = worlds.first() else { return };
    let t = w0.targets;
    let how = match w0.method {
        crate::sim::fbl::FblMethod::Quadrature => "closed forms by quadrature".to_string(),
        crate::sim::fbl::FblMethod::MonteCarlo { blocks, packets } => format!(
            "channel-draw Monte Carlo, {blocks} blocks per packet, {packets} packets per slot, +- 95% CI"
        ),
    };
    writeln!(
        out,
        "\nshort packets: n = {}, eps = {}, delta = {} (simulated world; {how})",
        t.blocklength, t.epsilon, t.delta
    )
    .ok();
    writeln!(
        out,
        "{:<8} {:>12} {:>12} {:>12} {:>12} {:>14} {:>8}",
        "scheme", "designed AST", "AST", "BLER Bob", "AIL Eve", "AIL joint Eve", "silent"
    )
    .ok();
    let opt = |x: Option<f64>| x.map_or("-".to_string(), |v| format!("{v:.3e}"));
    for (j, w) in jobs.iter().zip(worlds) {
        let s = &w.summary;
        let ci = w
            .ast_stderr
            .map_or(String::new(), |se| format!(" +- {:.5}", 1.96 * se));
        writeln!(
            out,
            "{:<8} {:>12.6} {:>12} {:>12} {:>12} {:>14} {:>8}",
            j.scheme.name(),
            w.design.ast,
            format!("{:.6}{ci}", s.ast),
            opt(s.bler_bob),
            opt(s.ail),
            opt(w.ail_joint),
            format!("{}/{}", s.silent_slots, s.slots)
        )
        .ok();
    }
}

/// Write `--output`, if given: provenance, each scheme's schedule, convergence
/// and Monte-Carlo report, and the joint Eve's curve.
fn write_output(
    a: &SimulateArgs,
    sc: &Scenario,
    d: &Done,
    coded: Option<&super::simulate_coded::CodedRun>,
) -> Result<()> {
    let Some(path) = &a.output.output else {
        return Ok(());
    };
    let threads = d.reports.first().map(|r| r.threads).unwrap_or(1);
    // A precision-target run records its target in the scenario, and as trials
    // the largest main sample (each scheme's rounds are in its montecarlo group).
    let mut sc = sc.clone();
    sc.simulation.target_stderr = d.cfg.target_stderr;
    let trials = match d.cfg.target_stderr {
        None => d.cfg.trials,
        Some(_) => d.reports.iter().map(|r| r.config.trials).max().unwrap_or(0),
    };
    let prov = Provenance::now(&sc, trials, threads);
    let sc = &sc;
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
        if let Some(worlds) = d.fbl {
            for (job, w) in d.designs.iter().zip(worlds) {
                let g = root
                    .group(job.scheme.name())
                    .and_then(|g| g.group("montecarlo").map(|mc| (g, mc)))
                    .map_err(|e| Error::internal(format!("HDF5 {}: {e}", job.scheme.name())))?;
                let design: Vec<_> = crate::model::fbl_schedule::design_slots(
                    &job.schedule,
                    &job.scheme.system(d.sys),
                    &*job.scheme.eve_model(&sc.eve_spec()),
                    &w.targets,
                );
                write_design(&g.0, &w.targets, &design, &w.design)?;
                write_world(&g.1, w)?;
            }
        }
        if let Some(c) = coded {
            write_coded_run(&root, c, d.designs, d.fbl, sc.simulation.seed)?;
        }
        write_joint_eve_curve(f, &joint_eve_curve(d.sys, d.designs, d.reports))
    })
}

/// Several Eves' part of a scheme's JSON: positions and worst-Eve summaries,
/// with `per_slot` every Eve's and the worst Eve's per-slot columns.
pub(super) fn eves_json(e: &EvesReport, per_slot: bool) -> serde_json::Value {
    let mut v = json!({ "eve_xy_m": e.positions });
    for &(name, _, _, get) in SUMMARY_COLUMNS {
        v[name] = json!(get(e));
    }
    if per_slot {
        let cols = |r| -> serde_json::Value {
            EVE_COLUMNS
                .iter()
                .map(|c| (c.0.to_string(), json!((c.3)(r))))
                .collect()
        };
        v["per_eve"] = e
            .per_eve
            .iter()
            .map(|rows| rows.iter().map(cols).collect::<Vec<_>>())
            .collect();
        v["worst"] = e
            .worst
            .iter()
            .map(|w| -> serde_json::Value {
                WORST_COLUMNS
                    .iter()
                    .map(|c| (c.0.to_string(), json!((c.3)(w))))
                    .collect()
            })
            .collect();
    }
    v
}

/// The run as JSON: settings, then per scheme every report metric.
pub fn json_report(d: &Done, per_slot: bool) -> serde_json::Value {
    let schemes: Vec<_> = d
        .designs
        .iter()
        .zip(d.reports)
        .map(|(j, r)| {
            let mut v = json!({ "name": j.scheme.name() });
            for (name, unit, x) in report_columns(r) {
                // Without an uncertainty disk there is no worst case to report.
                if name == "asr_worst_case" && r.asr_worst_case.is_none() {
                    continue;
                }
                v[name] = match (unit, x) {
                    ("symbols", Some(x)) => json!(x as u64),
                    (_, x) => json!(x),
                };
            }
            v["symbols_per_second"] = json!(r.symbols as f64 / r.seconds.max(1e-12));
            if let Some(p) = &r.precision {
                v["precision"] = json!(p);
                v["precision"]["verdict"] = json!(p.verdict());
            }
            if per_slot {
                v["per_slot"] = json!(r.per_slot);
            }
            if let Some(e) = &r.eves {
                v["eves"] = eves_json(e, per_slot);
            }
            v
        })
        .collect();
    let mut schemes = schemes;
    if let Some(worlds) = d.fbl {
        for (v, w) in schemes.iter_mut().zip(worlds) {
            put_world_json(v, w, per_slot);
        }
    }
    let cfg = d.cfg;
    let mut out = json!({
        "trials": cfg.target_stderr.is_none().then_some(cfg.trials),
        "target_stderr": cfg.target_stderr,
        "max_trials": cfg.target_stderr.map(|_| cfg.max_trials),
        "seed": cfg.seed,
        "batches": cfg.batches,
        "modulation": cfg.modulation.cli_name(),
        "eve": cfg.eve.cli_name(),
        "monitors": cfg.monitors,
        "duration_s": d.sys.duration,
        "slots": d.sys.slots,
        "impairments": cfg.impairments,
        "impairments_text": cfg.impairments.describe(),
        "design_note": DESIGN_NOTE,
        "schemes": schemes,
    });
    if let Some(w) = d.fbl.and_then(|w| w.first()) {
        out["fbl"] = targets_json(&w.targets);
    }
    out
}
