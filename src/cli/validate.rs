//! `uavsec validate`: the verdict on the closed forms of gamma_B and gamma_E.

use super::args::ValidateArgs;
use super::montecarlo::{jobs, sim_config};
use super::{EXIT_FAIL, emit, print_json, progress_bar};
use crate::error::Result;
use crate::sim::{ClosedForms, Criteria, EveMode, SimConfig, validate_closed_forms};
use serde_json::json;
use std::fmt::Write;

/// Run `validate`: exit 0 when every checked schedule passes, 3 otherwise.
pub fn run(a: &ValidateArgs) -> Result<i32> {
    let sc = a
        .scenario
        .scenario_with_schedule(a.mc.schedule.as_deref())?;
    let sys = sc.system()?;
    let cfg = SimConfig {
        eve: EveMode::Baseline,
        ..sim_config(&sc, &a.mc)?
    };
    let jobs = jobs(&sc, &a.mc, &a.scheme)?;
    let total = cfg.trials * sys.slots as u64 * jobs.len() as u64;
    let bar = progress_bar(total, "symbols", a.mc.quiet || total < 20_000_000);
    let mut results = Vec::new();
    for job in &jobs {
        let c = SimConfig {
            stream: job.scheme.index(),
            ..cfg.clone()
        };
        let inc = |n: u64| bar.inc(n);
        let (v, _) = validate_closed_forms(
            &job.scheme.system(&sys),
            &job.schedule,
            &c,
            &ClosedForms::default(),
            Some(&inc),
        )?;
        results.push((job.scheme, v));
    }
    bar.finish_and_clear();
    let pass = results.iter().all(|(_, v)| v.pass);
    let c = Criteria::default();
    if a.mc.json {
        let schemes: Vec<_> = results
            .iter()
            .map(|(s, v)| json!({"name": s.name(), "validation": v}))
            .collect();
        print_json(&json!({
            "pass": pass, "trials": cfg.trials, "seed": cfg.seed,
            "criteria": {"max_abs_z": c.max_abs_z, "max_rel_err": c.max_rel_err},
            "schemes": schemes,
        }))?;
    } else {
        let mut o = String::new();
        writeln!(
            o,
            "closed forms of gamma_B (eq. 9) and gamma_E (eq. 10) against the Monte Carlo: {} symbols/slot, seed {}",
            cfg.trials, cfg.seed
        )
        .ok();
        writeln!(
            o,
            "criteria: every |z| < {}, pooled relative error < {} %",
            c.max_abs_z,
            100.0 * c.max_rel_err
        )
        .ok();
        for (s, v) in &results {
            writeln!(
                o,
                "{:<8} {}  worst |z| = {:.2} at slot {} ({}), pooled rel. error gamma_B {:.3} %, gamma_E {:.3} %",
                s.name(),
                if v.pass { "PASS" } else { "FAIL" },
                v.max_abs_z,
                v.worst_slot,
                v.worst_quantity,
                100.0 * v.rel_err_gamma_b,
                100.0 * v.rel_err_gamma_e
            )
            .ok();
            for f in &v.failures {
                writeln!(o, "         {f}").ok();
            }
        }
        writeln!(o, "verdict: {}", if pass { "PASS" } else { "FAIL" }).ok();
        emit(&o)?;
    }
    Ok(if pass { 0 } else { EXIT_FAIL })
}
