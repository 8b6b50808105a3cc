//! Empirical check of the `validate` decision rule's false-alarm probability
//! (docs/statistics.md "Checked empirically"). Slow: run with
//! `cargo test --release --test sim_false_alarm -- --ignored --nocapture`.
//! These tests draw many independent seeds; each asserts a binomial bound
//! whose own false-alarm probability is stated beside it.

use crate::common;
use common::*;
use uavsec::model::Schedule;
use uavsec::sim::{ClosedForms, Criteria, EveMode, SimConfig, simulate_schedule, validate_report};

/// Runs of `validate_report` at family level `alpha` over `seeds` seeds: the failures.
fn false_alarms(sched: &Schedule, trials: u64, alpha: f64, seeds: u64) -> (u64, u64) {
    let sys = paper_system();
    let mut fails = 0;
    let mut z_over_4 = 0;
    for seed in 0..seeds {
        let cfg = SimConfig {
            trials,
            batches: 50,
            seed: 1_000_003 * seed + 17,
            eve: EveMode::Baseline,
            ..SimConfig::default()
        };
        let rep = simulate_schedule(&sys, sched, &cfg, None).unwrap();
        let v = validate_report(
            &sys,
            sched,
            &rep,
            &ClosedForms::default(),
            Criteria {
                family_alpha: alpha,
            },
        )
        .unwrap();
        fails += u64::from(!v.pass);
        z_over_4 += rep
            .per_slot
            .iter()
            .flat_map(|r| [Some(r.gamma_b_z), r.gamma_e_z])
            .flatten()
            .filter(|z| z.abs() > 4.0)
            .count() as u64;
    }
    (fails, z_over_4)
}

/// Binomial(n, p) upper bound at which P(X > bound) < 1e-6 (Chernoff-style: mean + 5 sd + 5).
fn binomial_upper(n: u64, p: f64) -> f64 {
    let m = n as f64 * p;
    m + 5.0 * (m * (1.0 - p)).sqrt() + 5.0
}

#[test]
#[ignore = "slow: 400 independent validate runs"]
fn family_false_alarm_rate_is_at_most_alpha() {
    // At alpha = 0.05 per run the Bonferroni rule must fail at most 5 % of
    // correct runs. Bound: binomial(400, 0.05) + 5 sd + 5 (P(spurious) < 1e-6).
    let sys = paper_system();
    for (name, sched, trials) in [
        ("varied, 1e3 trials", truncate(&varied(&sys), 40), 1000),
        ("varied, 1e4 trials", truncate(&varied(&sys), 40), 10_000),
    ] {
        let (fails, z4) = false_alarms(&sched, trials, 0.05, 400);
        println!("{name}: {fails} of 400 runs failed at alpha = 0.05; {z4} |z| > 4 of 32000");
        assert!(
            (fails as f64) <= binomial_upper(400, 0.05),
            "{name}: {fails}"
        );
    }
}

#[test]
#[ignore = "slow: 400 independent validate runs"]
fn near_silent_slots_keep_the_false_alarm_rate() {
    // Pa so small that gamma x (symbols per batch) ~ 1e-6: the batch estimates are
    // pure noise, skewed like Exp(1) - 1. Same bound as above.
    let sys = paper_system();
    let (x, y, mut pa, pb, alpha) = truncate(&anera(&sys), 40).into_parts();
    for p in pa.iter_mut() {
        *p = 1e-13;
    }
    let s = Schedule::new(x, y, pa, pb, alpha).unwrap();
    let (fails, z4) = false_alarms(&s, 1000, 0.05, 400);
    println!("near-silent: {fails} of 400 runs failed at alpha = 0.05; {z4} |z| > 4 of 32000");
    assert!((fails as f64) <= binomial_upper(400, 0.05), "{fails}");
}
