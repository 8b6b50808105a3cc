//! `uavsec validate`: the verdict on the closed forms of gamma_B and gamma_E.

use super::args::ValidateArgs;
use super::montecarlo::{designs, sim_config};
use super::validate_coded::{coded_settings, coded_text, run_coded_check};
use super::{EXIT_FAIL, emit, print_json, progress_bar};
use crate::error::Result;
use crate::io::finite::ensure_finite_value;
use crate::sim::Validation;
use crate::study::{PerSlotTest, ValidateStudy, validate::validation_config, validate_designs};
use serde_json::json;
use std::fmt::Write;

/// Run `validate`: exit 0 when every checked schedule passes, 3 otherwise.
pub(super) fn run(a: &ValidateArgs) -> Result<i32> {
    let sc = a
        .scenario
        .scenario_with_schedule(a.mc.schedule.as_deref())?;
    let sc = a.mc.impairments.apply(sc)?;
    let sc = a.mc.monitors.apply(sc)?;
    let sys = sc.system()?;
    // Checked before any solve: the fading and LS rules on blocks per batch.
    let cfg = validation_config(&sim_config(&sc, &a.mc)?)?;
    let coded = coded_settings(a, &sc)?;
    let ds = designs(&sc, &a.mc, &a.scheme.schemes)?;
    // A precision-target run's bar counts to its upper bound (--max-trials).
    let per_slot_bound = cfg.target_stderr.map_or(cfg.trials, |_| cfg.max_trials);
    let total = per_slot_bound * sys.slots as u64 * ds.len() as u64;
    let bar = progress_bar(total, "symbols", a.mc.quiet || total < 20_000_000);
    let inc = |n: u64| bar.inc(n);
    let study = validate_designs(&sys, &ds, &cfg, Some(&inc))?;
    bar.finish_and_clear();
    let verdicts: Vec<&Validation> = study.results.iter().map(|(_, v)| v).collect();
    ensure_finite_value("validate results", &verdicts)?;
    let check = coded
        .map(|c| run_coded_check(&sc, &sys, &cfg, &ds, &c))
        .transpose()?;
    if let Some(c) = &check {
        ensure_finite_value("coded check", c)?;
    }
    let pass = study.pass && check.as_ref().is_none_or(|c| c.pass);
    if a.mc.json {
        let mut v = json_report(&study);
        if let Some(c) = &check {
            v["coded_check"] = serde_json::json!(c);
            v["pass"] = serde_json::json!(pass);
        }
        print_json(&v)?;
    } else {
        let mut o = text_report(&study);
        if let Some(c) = &check {
            coded_text(&mut o, c);
            writeln!(
                o,
                "verdict with the coded chain: {}",
                if pass { "PASS" } else { "FAIL" }
            )
            .ok();
        }
        emit(&o)?;
    }
    Ok(if pass { 0 } else { EXIT_FAIL })
}

/// The verdict as JSON, with the decision rule it was reached under.
pub fn json_report(st: &ValidateStudy) -> serde_json::Value {
    let cfg = &st.cfg;
    let per_slot_test = match st.per_slot_test {
        PerSlotTest::FadingBatchMeans => format!(
            "Rician fading: batch-means z of E gamma_B, E gamma_E, E log2(1+gamma_B), E log2(1+gamma_E), Student t with {} degrees of freedom",
            cfg.batches - 1
        ),
        PerSlotTest::LsJackknife => "gamma_B: jackknife batch-means z against gamma_LS, Student t with batches - 1 degrees of freedom (LS-estimated cancellation); gamma_E: exact, slot-pooled least-squares statistic, noncentral F(2, 2(M-1); 2 gamma S_ss) given the symbols".to_string(),
        PerSlotTest::ExactF => "exact: slot-pooled least-squares statistic, noncentral F(2, 2(M-1); 2 gamma S_ss) given the symbols".to_string(),
    };
    let schemes: Vec<_> = st
        .results
        .iter()
        .zip(&st.reports)
        .map(|((s, v), r)| {
            let mut j = json!({"name": s.name(), "validation": v});
            if let Some(p) = &r.precision {
                j["precision"] = json!(p);
                j["precision"]["verdict"] = json!(p.verdict());
            }
            j
        })
        .collect();
    json!({
        "pass": st.pass, "trials": cfg.target_stderr.is_none().then_some(cfg.trials),
        "target_stderr": cfg.target_stderr, "max_trials": cfg.target_stderr.map(|_| cfg.max_trials),
        "batches": cfg.batches, "seed": cfg.seed, "monitors": cfg.monitors,
        "decision_rule": {
            "family_false_alarm_probability": st.run_alpha,
            "per_scheme_false_alarm_probability": st.criteria.family_alpha,
            "tests": st.tests,
            "per_slot_test": per_slot_test,
            "pooled_test": format!("z of the sum over slots, Student t with {} degrees of freedom (conservative)", cfg.batches - 1),
            "method": "Bonferroni: every p-value >= alpha_scheme / K, K = tests of the scheme, alpha_scheme = alpha / schemes; silent slot quantities checked exactly",
        },
        "schemes": schemes,
    })
}

/// The human-readable verdict.
fn text_report(st: &ValidateStudy) -> String {
    let (cfg, run_alpha, z_scores, results) = (&st.cfg, st.run_alpha, st.tests, &st.results);
    let mut o = String::new();
    let trials = match cfg.target_stderr {
        None => format!("{} symbols/slot", cfg.trials),
        Some(x) => format!(
            "precision target: stderr of D <= {x:e} (a pilot sizes a fresh main sample, <= {:e} symbols/slot)",
            cfg.max_trials
        ),
    };
    writeln!(
        o,
        "closed forms of gamma_B (eq. 9) and gamma_E (eq. 10) against the Monte Carlo: {trials}, {} batches, seed {}",
        cfg.batches, cfg.seed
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
    let per_slot = match st.per_slot_test {
        PerSlotTest::FadingBatchMeans => "batch-means Student t per slot",
        PerSlotTest::LsJackknife => {
            "per slot: jackknife z of gamma_B (LS-estimated cancellation, Student t) and exact F test of gamma_E"
        }
        PerSlotTest::ExactF => "exact F test per slot",
    };
    writeln!(
        o,
        "decision rule: {z_scores} tests ({per_slot}, pooled z over slots), Bonferroni: every p >= alpha / K; P(a correct closed form fails this run) <= {run_alpha:e}"
    )
    .ok();
    for ((s, v), r) in results.iter().zip(&st.reports) {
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
        if let Some(p) = &r.precision {
            writeln!(
                o,
                "         precision: {} rounds, pilot {} symbols/slot (se {:.3e}), main {} symbols/slot, {} symbols used, se reached {:.3e}: {}",
                p.rounds, p.pilot_trials, p.pilot_stderr, p.main_trials, p.symbols, p.stderr, p.verdict()
            )
            .ok();
        }
    }
    writeln!(o, "verdict: {}", if st.pass { "PASS" } else { "FAIL" }).ok();
    o
}
