//! Bob's LS-estimated AN cancellation in the simulator (docs/impairments.md
//! section 2, docs/statistics.md "Bob with LS-estimated cancellation"): the
//! jackknifed estimate follows gamma_LS of (I6) at the simulated block lengths
//! (validate passes), a perturbed gamma_LS fails, the analytic counterpart is
//! the one of `sim::analytic` bit for bit, and Bob's hard decisions are absent.
//!
//! False alarms: `validate_report` bounds the probability that a correct closed
//! form fails a run by its family-wise budget (Bonferroni over the run's tests,
//! 1e-3 per run; Bob's per-slot test is the jackknife z against Student t with
//! B - 1 df, whose mean is unbiased to < 0.02 standard errors, measured in
//! tests/suite/ls_cancellation_bias.rs). The tests below expecting a pass make 8 runs,
//! 6 with >= 20 blocks per batch (false-alarm rate <= 1e-3 each) and 2 with
//! fewer (measured up to about 2e-3, docs/statistics.md): a spurious failure has
//! probability <= 1e-2 for a fresh seed (the seeds are fixed, so the outcome is
//! reproducible).

use crate::common;
use common::*;
use uavsec::model::{Schedule, SlotLink, System};
use uavsec::scenario::Impairments;
use uavsec::scenario::impairments::AnCancellation;
use uavsec::sim::{
    ClosedForms, Criteria, EveMode, Modulation, SimConfig, SimReport, simulate_schedule,
    validate_report,
};
use uavsec::test_support::sim::analytic::asr_analytic;
use uavsec::test_support::sim::ls_estimate::sinr_bob_ls_mean_block;

fn ls(l: u64) -> Impairments {
    Impairments {
        an_cancellation: AnCancellation::Estimated,
        ls_block_symbols: l,
        ..Impairments::IDEAL
    }
}

fn cfg(trials: u64, l: u64, seed: u64) -> SimConfig {
    SimConfig {
        eve: EveMode::Both,
        coherence_symbols: l,
        impairments: ls(l),
        seed,
        ..config(trials)
    }
}

fn perfect_b(l: &SlotLink, _: f64) -> f64 {
    l.sinr_bob()
}

fn two_percent(l: &SlotLink, lbar: f64) -> f64 {
    1.02 * sinr_bob_ls_mean_block(l, lbar)
}

fn run(sys: &System, s: &Schedule, c: &SimConfig) -> SimReport {
    simulate_schedule(sys, s, c, None).unwrap()
}

#[test]
fn validate_passes_with_gamma_ls_and_fails_when_perturbed() {
    let sys = paper_system();
    let sched = truncate(&varied(&sys), 40);
    for l in [2u64, 10, 100] {
        for seed in [11u64, 12] {
            // The paper's Eve, as `uavsec validate` runs it (the joint Eve's block
            // SINR estimator needs blocks of >= 3 symbols).
            let c = SimConfig {
                eve: EveMode::Baseline,
                ..cfg(100_000, l, seed)
            };
            let rep = run(&sys, &sched, &c);
            let ok = ClosedForms::default();
            let v = validate_report(&sys, &sched, &rep, &ok, Criteria::default()).unwrap();
            assert!(v.pass, "L = {l}, seed {seed}: {:?}", v.failures);
            // gamma_LS replaced by the perfect-cancellation gamma_B, or off by 2 %.
            for (name, f) in [
                ("gamma_B", perfect_b as fn(&SlotLink, f64) -> f64),
                ("2 %", two_percent),
            ] {
                let bad = ClosedForms {
                    gamma_b_ls: f,
                    ..ClosedForms::default()
                };
                let v = validate_report(&sys, &sched, &rep, &bad, Criteria::default()).unwrap();
                assert!(!v.pass, "L = {l}, seed {seed}: {name} passed");
            }
        }
    }
}

#[test]
fn truncated_blocks_use_their_mean_length() {
    // 200 symbols per batch: blocks of 3 are 66 x 3 + 1 x 2 (mean 200/67), and a
    // block longer than the batch is the batch (mean 200).
    let sys = paper_system();
    let sched = truncate(&anera(&sys), 30);
    for (l, lbar) in [(3u64, 200.0 / 67.0), (10_000_000, 200.0)] {
        let rep = run(&sys, &sched, &cfg(10_000, l, 5));
        for (n, r) in rep.per_slot.iter().enumerate() {
            let g = sinr_bob_ls_mean_block(&sched.link(&sys, n), lbar);
            assert_eq!(r.gamma_b_analytic.to_bits(), g.to_bits(), "slot {n}");
        }
        let v = validate_report(
            &sys,
            &sched,
            &rep,
            &ClosedForms::default(),
            Criteria::default(),
        );
        if l == 3 {
            let v = v.unwrap();
            assert!(v.pass, "L = {l}: {:?}", v.failures);
        } else {
            // One block per batch: validate refuses it (its false-alarm rate is
            // established from 20 blocks per batch on, docs/statistics.md).
            let e = v.unwrap_err().to_string();
            assert!(e.contains("blocks per batch"), "{e}");
        }
    }
}

#[test]
fn analytic_is_the_one_definition_and_eve_is_unchanged() {
    let sys = paper_system();
    let sched = truncate(&anera(&sys), 30);
    for l in [2u64, 10, 100] {
        let same_blocks = SimConfig {
            eve: EveMode::Both,
            coherence_symbols: l,
            ..config(10_000)
        };
        let ideal = run(&sys, &sched, &same_blocks);
        let rep = run(&sys, &sched, &cfg(10_000, l, 12_345));
        // Whole blocks (200 symbols per batch): the solver-only asr_analytic.
        let a = asr_analytic(&sys, &sched, &ls(l));
        assert_eq!(a.to_bits(), rep.asr_analytic.to_bits(), "L = {l}");
        assert!(rep.asr_analytic < ideal.asr_analytic);
        assert_eq!(rep.asr_ideal.to_bits(), ideal.asr_ideal.to_bits());
        for (r, i) in rep.per_slot.iter().zip(&ideal.per_slot) {
            // The paper's Eve and the joint Eve do not benefit from Bob's estimate:
            // same analytic values, same draws (Bob's LS receiver draws nothing).
            assert_eq!(r.gamma_e_analytic.to_bits(), i.gamma_e_analytic.to_bits());
            assert_eq!(r.gamma_j_analytic, i.gamma_j_analytic);
            assert_eq!(r.gamma_e_empirical, i.gamma_e_empirical);
            assert_eq!(r.gamma_j_empirical, i.gamma_j_empirical);
            assert!(r.gamma_b_analytic <= i.gamma_b_analytic);
        }
    }
}

#[test]
fn bob_has_no_hard_decisions_with_ls_cancellation() {
    let sys = paper_system();
    let sched = truncate(&anera(&sys), 5);
    let c = SimConfig {
        modulation: Modulation::Qpsk,
        ..cfg(3000, 10, 1)
    };
    let rep = run(&sys, &sched, &c);
    for r in &rep.per_slot {
        assert!(r.ber_b_empirical.is_none() && r.ber_b_analytic.is_none() && r.mi_b.is_none());
        assert!(r.ber_e_empirical.is_some() && r.mi_e.is_some());
        assert!(r.rsec_mi.is_none());
        assert!(r.gamma_b_empirical.is_finite() && r.gamma_b_stderr > 0.0);
    }
}

#[test]
fn too_few_batches_or_inconsistent_blocks_are_refused() {
    let sys = paper_system();
    let sched = truncate(&anera(&sys), 3);
    let few = SimConfig {
        batches: 49,
        ..cfg(3000, 10, 1)
    };
    let e = simulate_schedule(&sys, &sched, &few, None).unwrap_err();
    assert!(e.to_string().contains("--batches"), "{e}");
    let mismatch = SimConfig {
        coherence_symbols: 20,
        ..cfg(3000, 10, 1)
    };
    let e = simulate_schedule(&sys, &sched, &mismatch, None).unwrap_err();
    assert!(e.to_string().contains("bob.an_cancellation"), "{e}");
}

/// `validate_report` at a family level alpha = 0.05 on independent seeds: the
/// fraction of failed runs must be near or below alpha (measured, printed).
#[test]
#[ignore = "measurement (~1 min in release): run with --ignored --nocapture"]
fn false_alarm_rate_of_the_ls_rule() {
    let sys = paper_system();
    let sched = truncate(&varied(&sys), 40);
    let crit = Criteria { family_alpha: 0.05 };
    for (l, trials, runs) in [
        (2u64, 10_000u64, 200u64),
        (10, 10_000, 200),
        (100, 10_000, 200),
        (100, 1000, 200),
        (100, 100_000, 100),
        (1000, 100_000, 100),
    ] {
        let mut worst = std::collections::BTreeMap::new();
        let failed = (0..runs)
            .filter(|&s| {
                let c = SimConfig {
                    eve: EveMode::Baseline,
                    ..cfg(trials, l, 5000 + s)
                };
                let rep = run(&sys, &sched, &c);
                let v = validate_report(&sys, &sched, &rep, &ClosedForms::default(), crit).unwrap();
                if !v.pass {
                    *worst.entry(v.worst_quantity.clone()).or_insert(0) += 1;
                }
                !v.pass
            })
            .count();
        println!("  failed runs by smallest-p quantity: {worst:?}");
        println!("L = {l}, {trials} symbols/slot: {failed} of {runs} runs failed at alpha = 0.05");
        // X ~ Binomial(runs, <= 0.05): P(X >= 0.125 runs + 5) < 1e-5 for 100 and 200 runs.
        assert!(
            (failed as f64) < 0.125 * runs as f64 + 5.0,
            "L = {l}: {failed}"
        );
    }
}
