//! Rician block fading in the simulator (issue 10): the estimates follow the
//! fading closed forms (validate passes at K = 0, 6, 15 dB), perturbed forms
//! fail, K -> inf reduces to the LoS numbers, the joint Eve and the outage
//! estimate work per block.
//!
//! False alarms: each `validate_report` run has a family-wise false-alarm
//! probability <= 1e-3 (Bonferroni over its batch-means t tests,
//! docs/statistics.md "Block estimators under fading"); the passing test makes
//! 6 runs, so it fails spuriously with probability <= 6e-3 for a fresh seed (the
//! seeds are fixed, so the outcome is reproducible). Every other z check uses
//! |z| < 5 under Student t(49): P(|t| > 5) < 1e-5 per check, stated beside it.

use crate::common;
use common::*;
use uavsec::model::fading::FadingSpec;
use uavsec::model::fading::{ErgodicRates, GainRule, ergodic_rates};
use uavsec::model::{Schedule, SlotLink};
use uavsec::scenario::Impairments;
use uavsec::sim::Modulation;
use uavsec::sim::{ClosedForms, Criteria, EveMode, SimConfig, simulate_schedule, validate_report};
use uavsec::test_support::sim::analytic::{
    asr_analytic, fading_rule, mean_sinrs, slot_analytic, slot_outage_analytic,
};

fn fading(k_db: f64) -> Impairments {
    Impairments {
        fading: FadingSpec::rician(10f64.powf(k_db / 10.0)).unwrap(),
        ..Impairments::IDEAL
    }
}

fn cfg(imp: Impairments, trials: u64, seed: u64) -> SimConfig {
    SimConfig {
        eve: EveMode::Baseline,
        impairments: imp,
        seed,
        ..config(trials)
    }
}

fn schedule() -> (uavsec::model::System, Schedule) {
    let sys = paper_system();
    let sched = truncate(&varied(&sys), 12);
    (sys, sched)
}

#[test]
fn validate_passes_under_fading_at_k_0_6_15() {
    let (sys, sched) = schedule();
    for (k_db, seed) in [(0.0, 1), (0.0, 2), (6.0, 3), (6.0, 4), (15.0, 5), (15.0, 6)] {
        let c = cfg(fading(k_db), 100_000, seed);
        let r = simulate_schedule(&sys, &sched, &c, None).unwrap();
        let v = validate_default(&sys, &sched, &r);
        assert!(v.pass, "K = {k_db} dB, seed {seed}: {:?}", v.failures);
        // Four t tests per non-silent slot, plus the two pooled ones.
        assert!(v.rule.tests > 2 * sched.len(), "{}", v.rule.tests);
    }
}

fn rates_x102(rule: &GainRule, l: &SlotLink, rho: f64) -> ErgodicRates {
    let r = ergodic_rates(rule, l, rho);
    ErgodicRates {
        bob: 1.02 * r.bob,
        eve: r.eve,
    }
}

fn sinrs_x102(rule: &GainRule, l: &SlotLink, rho: f64) -> (f64, f64) {
    let (b, e) = mean_sinrs(rule, l, rho);
    (b, 1.02 * e)
}

/// Power: at 1e5 symbols per slot one of the two 2 % errors passed on the
/// block-normal streams (issue 22) at this seed; 4e5 doubles every z.
#[test]
fn perturbed_fading_forms_fail() {
    let (sys, sched) = schedule();
    let r = simulate_schedule(&sys, &sched, &cfg(fading(6.0), 400_000, 7), None).unwrap();
    for forms in [
        ClosedForms {
            ergodic_rates: rates_x102,
            ..ClosedForms::default()
        },
        ClosedForms {
            mean_sinrs: sinrs_x102,
            ..ClosedForms::default()
        },
    ] {
        let v = validate_report(&sys, &sched, &r, &forms, Criteria::default()).unwrap();
        assert!(!v.pass, "a 2 % error must fail");
    }
}

/// K = 300 dB is the LoS channel to 1e-12 (rates, mean SINRs, asr_analytic).
#[test]
fn huge_k_gives_the_los_numbers() {
    let (sys, sched) = schedule();
    for rho in [0.0, 0.01] {
        let los = Impairments {
            an_residual: rho,
            ..Impairments::IDEAL
        };
        let k = Impairments {
            fading: FadingSpec::rician(1e30).unwrap(),
            ..los
        };
        let rule = fading_rule(&k).unwrap();
        for n in 0..sched.len() {
            let l = sched.link(&sys, n);
            let a = slot_analytic(&l, &los, None);
            let b = slot_analytic(&l, &k, Some(&rule));
            for (x, y) in [
                (a.gamma_b, b.gamma_b),
                (a.gamma_e, b.gamma_e),
                (a.rate_b, b.rate_b),
                (a.rate_e, b.rate_e),
                (a.rsec, b.rsec),
            ] {
                assert!((x - y).abs() <= 1e-12 * x.abs().max(1.0), "{x} vs {y}");
            }
        }
        let (x, y) = (
            asr_analytic(&sys, &sched, &los),
            asr_analytic(&sys, &sched, &k),
        );
        assert!((x - y).abs() <= 1e-12, "{x} vs {y}");
    }
}

#[test]
fn fading_report_columns() {
    let (sys, sched) = schedule();
    let c = SimConfig {
        eve: EveMode::Both,
        ..cfg(fading(6.0), 20_000, 8)
    };
    let r = simulate_schedule(&sys, &sched, &c, None).unwrap();
    // The joint Eve: Monte Carlo always, analytic by eq. (R7) under fading.
    assert!(r.asr_joint_eve_analytic.is_some());
    assert!(r.asr_joint_eve_empirical.is_some());
    assert!(r.secrecy_outage_analytic.is_some() && r.secrecy_outage_empirical.is_some());
    assert!(
        r.asr_analytic < r.asr_ideal,
        "{} {}",
        r.asr_analytic,
        r.asr_ideal
    );
    for s in &r.per_slot {
        assert!(s.lsq_b.symbols == 0, "no pooled F statistic under fading");
        assert!(s.rate_b_z.is_some() && s.rate_e_z.is_some());
        assert!(s.gamma_j_analytic.is_some() && s.rate_j_analytic.is_some());
    }
    // The joint Eve's per-block estimate against the mean over the drawn blocks
    // of log2(1 + gamma_J(block coefficients)): unbiased given the draws, so
    // the pooled z over the non-silent slots is t-like; |z| < 5 fails
    // spuriously with probability < 1e-5 (the stderr also carries the channel
    // variation, which only makes the check conservative).
    let (mut d, mut v) = (0.0, 0.0);
    for s in r.per_slot.iter().filter(|s| !s.silent_eve) {
        d += s.rate_j_empirical.unwrap() - s.rate_j_conditional.unwrap();
        v += s.rate_j_stderr.unwrap().powi(2);
    }
    let z = d / v.sqrt();
    assert!(z.abs() < 5.0, "joint Eve per block: z = {z}");
}

#[test]
fn finite_alphabets_under_fading_print_no_biased_rate() {
    let (sys, sched) = schedule();
    let c = SimConfig {
        modulation: Modulation::Qpsk,
        ..cfg(fading(6.0), 6_000, 9)
    };
    let r = simulate_schedule(&sys, &sched, &c, None).unwrap();
    assert!(r.asr_empirical.is_none() && r.asr_signed_empirical.is_none());
    for s in &r.per_slot {
        assert!(s.rate_b_empirical.is_none() && s.rate_e_empirical.is_none());
        assert!(s.ber_b_analytic.is_none() && s.ber_b_empirical.is_some());
        assert!(s.gamma_b_empirical.is_finite());
    }
}

/// The fraction of blocks in outage against the analytic probability, pooled
/// over the slots; |z| < 5 (t(49)-like, P < 1e-5).
#[test]
fn outage_estimate_matches_the_analytic_probability() {
    let (sys, sched) = schedule();
    let imp = Impairments {
        target_rate: Some(0.3),
        ..fading(3.0)
    };
    let r = simulate_schedule(&sys, &sched, &cfg(imp, 50_000, 10), None).unwrap();
    let rule = fading_rule(&imp).unwrap();
    let (mut d, mut v) = (0.0, 0.0);
    for (n, s) in r.per_slot.iter().enumerate() {
        let p = slot_outage_analytic(&rule, &sched.link(&sys, n), 0.0, 0.3);
        assert_eq!(p.to_bits(), s.secrecy_outage_analytic.unwrap().to_bits());
        d += s.secrecy_outage_empirical.unwrap() - p;
        v += s.secrecy_outage_stderr.unwrap().powi(2);
    }
    assert!(v > 0.0);
    let z = d / v.sqrt();
    assert!(z.abs() < 5.0, "outage: z = {z}");
}

#[test]
fn fading_is_reproducible_whatever_the_thread_count() {
    let (sys, sched) = schedule();
    let run = |t: usize| {
        let c = SimConfig {
            threads: Some(t),
            ..cfg(fading(6.0), 3_000, 11)
        };
        let r = simulate_schedule(&sys, &sched, &c, None).unwrap();
        serde_json::to_string(&r.per_slot).unwrap()
    };
    assert_eq!(run(1), run(2));
}
