//! `uavsec validate`: the verdict on the closed forms of gamma_B and gamma_E.

use super::args::ValidateArgs;
use super::montecarlo::{jobs, sim_config};
use super::{EXIT_FAIL, emit, print_json, progress_bar};
use crate::error::Result;
use crate::io::finite::ensure_finite_value;
use crate::sim::{
    ClosedForms, Criteria, EveMode, SimConfig, Validation, simulate_schedule, validate_report,
};
use serde_json::json;
use std::fmt::Write;

/// Run `validate`: exit 0 when every checked schedule passes, 3 otherwise.
pub fn run(a: &ValidateArgs) -> Result<i32> {
    let sc = a
        .scenario
        .scenario_with_schedule(a.mc.schedule.as_deref())?;
    let sc = a.mc.impairments.apply(sc)?;
    let sys = sc.system()?;
    let cfg = SimConfig {
        eve: EveMode::Baseline,
        ..sim_config(&sc, &a.mc)?
    };
    cfg.check()?;
    crate::sim::validate::check_fading_batches(&cfg)?;
    let jobs = jobs(&sc, &a.mc, &a.scheme)?;
    let total = cfg.trials * sys.slots as u64 * jobs.len() as u64;
    let bar = progress_bar(total, "symbols", a.mc.quiet || total < 20_000_000);
    // The run's false-alarm budget 1e-3 is split evenly over the schemes checked.
    let run_alpha = Criteria::default().family_alpha;
    let criteria = Criteria {
        family_alpha: run_alpha / jobs.len().max(1) as f64,
    };
    let mut results = Vec::new();
    for job in &jobs {
        let c = SimConfig {
            stream: crate::sim::rng::scheme_stream(job.scheme.name()),
            ..cfg.clone()
        };
        let inc = |n: u64| bar.inc(n);
        let s = job.scheme.system(&sys);
        let report = simulate_schedule(&s, &job.schedule, &c, Some(&inc))?;
        let v = validate_report(
            &s,
            &job.schedule,
            &report,
            &ClosedForms::default(),
            criteria,
        )?;
        results.push((job.scheme, v));
    }
    bar.finish_and_clear();
    let verdicts: Vec<&Validation> = results.iter().map(|(_, v)| v).collect();
    ensure_finite_value("validate results", &verdicts)?;
    let pass = results.iter().all(|(_, v)| v.pass);
    let z_scores: usize = results.iter().map(|(_, v)| v.rule.tests).sum();
    if a.mc.json {
        let schemes: Vec<_> = results
            .iter()
            .map(|(s, v)| json!({"name": s.name(), "validation": v}))
            .collect();
        print_json(&json!({
            "pass": pass, "trials": cfg.trials, "batches": cfg.batches, "seed": cfg.seed,
            "decision_rule": {
                "family_false_alarm_probability": run_alpha,
                "per_scheme_false_alarm_probability": criteria.family_alpha,
                "tests": z_scores,
                "per_slot_test": if cfg.impairments.rician_k.is_some() {
                    format!("Rician fading: batch-means z of E gamma_B, E gamma_E, E log2(1+gamma_B), E log2(1+gamma_E), Student t with {} degrees of freedom", cfg.batches - 1)
                } else if cfg.impairments.ls_block().is_some() {
                    "gamma_B: jackknife batch-means z against gamma_LS, Student t with batches - 1 degrees of freedom (LS-estimated cancellation); gamma_E: exact, slot-pooled least-squares statistic, noncentral F(2, 2(M-1); 2 gamma S_ss) given the symbols".to_string()
                } else {
                    "exact: slot-pooled least-squares statistic, noncentral F(2, 2(M-1); 2 gamma S_ss) given the symbols".to_string()
                },
                "pooled_test": format!("z of the sum over slots, Student t with {} degrees of freedom (conservative)", cfg.batches - 1),
                "method": "Bonferroni: every p-value >= alpha_scheme / K, K = tests of the scheme, alpha_scheme = alpha / schemes; silent slot quantities checked exactly",
            },
            "schemes": schemes,
        }))?;
    } else {
        emit(&text_report(&cfg, run_alpha, z_scores, &results))?;
    }
    Ok(if pass { 0 } else { EXIT_FAIL })
}

/// The human-readable verdict.
fn text_report(
    cfg: &SimConfig,
    run_alpha: f64,
    z_scores: usize,
    results: &[(crate::solver::Scheme, Validation)],
) -> String {
    let mut o = String::new();
    writeln!(
        o,
        "closed forms of gamma_B (eq. 9) and gamma_E (eq. 10) against the Monte Carlo: {} symbols/slot, {} batches, seed {}",
        cfg.trials, cfg.batches, cfg.seed
    )
    .ok();
    if !cfg.impairments.is_ideal() {
        writeln!(
            o,
            "simulated world differs from the designed one: {}; the closed forms tested are the simulated world's (gamma_B(rho) or gamma_LS, Eve at her true position, under fading E gamma and E log2(1 + gamma) by quadrature)",
            cfg.impairments.describe()
        )
        .ok();
    }
    let per_slot = if cfg.impairments.rician_k.is_some() {
        "batch-means Student t per slot"
    } else if cfg.impairments.ls_block().is_some() {
        "per slot: jackknife z of gamma_B (LS-estimated cancellation, Student t) and exact F test of gamma_E"
    } else {
        "exact F test per slot"
    };
    writeln!(
        o,
        "decision rule: {z_scores} tests ({per_slot}, pooled z over slots), Bonferroni: every p >= alpha / K; P(a correct closed form fails this run) <= {run_alpha:e}"
    )
    .ok();
    let pass = results.iter().all(|(_, v)| v.pass);
    for (s, v) in results {
        writeln!(
            o,
            "{:<8} {}  smallest p = {:.2e} at slot {} ({}) of {} tests, level {:.2e}; worst |z| = {:.2}; pooled z gamma_B {:.2}, gamma_E {:.2} (rel. error {:.3} %, {:.3} %)",
            s.name(),
            if v.pass { "PASS" } else { "FAIL" },
            v.min_p_value,
            v.worst_slot,
            v.worst_quantity,
            v.rule.tests,
            v.rule.per_test_alpha,
            v.max_abs_z,
            v.pooled_z_gamma_b,
            v.pooled_z_gamma_e,
            100.0 * v.rel_err_gamma_b,
            100.0 * v.rel_err_gamma_e
        )
        .ok();
        if v.silent_excluded > 0 {
            writeln!(
                o,
                "         {} silent slot quantities (no signal: SINR exactly 0) checked exactly, not by z",
                v.silent_excluded
            )
            .ok();
        }
        for f in &v.failures {
            writeln!(o, "         {f}").ok();
        }
    }
    writeln!(o, "verdict: {}", if pass { "PASS" } else { "FAIL" }).ok();
    o
}
