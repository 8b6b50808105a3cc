//! Issue 17 item 7: LS-estimated AN cancellation under Rician fading
//! (docs/impairments.md eqs. (I9)-(I10), docs/statistics.md "Bob with
//! LS-estimated cancellation under fading"): the ergodic closed forms against
//! brute-force gain draws, `validate` passing at K = 0, 6, 15 dB, perturbed
//! forms failing, and the CLI no longer refusing the combination.
//!
//! False alarms: the brute-force checks are 27 z-scores with the sample
//! standard deviation of 2e5 i.i.d. draws, |z| < 5 each (normal: 5.7e-7),
//! family-wise <= 1.6e-5. Each `validate_report` run has a family-wise
//! false-alarm probability <= 1e-3 (Bonferroni over its batch-means t tests);
//! the passing test makes 6 runs: <= 6e-3 for a fresh seed (seeds are fixed).

use crate::cli_common;
use crate::common;
use cli_common::{assert_ok, uavsec};
use common::draws::{db, rician_coefficient};
use common::*;
use rand::SeedableRng;
use rand_xoshiro::Xoshiro256PlusPlus;
use uavsec::model::SlotLink;
use uavsec::model::fading::FadingSpec;
use uavsec::model::fading::GainRule;
use uavsec::model::rician_ls::{LsErgodic, ergodic_bob_ls, sinr_bob_ls_fading};
use uavsec::scenario::Impairments;
use uavsec::scenario::impairments::AnCancellation;
use uavsec::sim::{ClosedForms, Criteria, EveMode, SimConfig, simulate_schedule, validate_report};

fn imp(k_db: f64, l: u64) -> Impairments {
    Impairments {
        fading: FadingSpec::rician(db(k_db)).unwrap(),
        an_cancellation: AnCancellation::Estimated,
        ls_block_symbols: l,
        ..Impairments::IDEAL
    }
}

fn cfg(k_db: f64, l: u64, trials: u64, seed: u64) -> SimConfig {
    SimConfig {
        eve: EveMode::Baseline,
        coherence_symbols: l,
        impairments: imp(k_db, l),
        seed,
        ..config(trials)
    }
}

/// Mean and standard error of `f(x2)` over `n` draws of the normalised Rician power.
fn brute(k: f64, n: usize, seed: u64, f: impl Fn(f64) -> f64) -> (f64, f64) {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    let v: Vec<f64> = (0..n)
        .map(|_| f(rician_coefficient(&mut rng, k).norm_sqr()))
        .collect();
    let m = v.iter().sum::<f64>() / n as f64;
    let var = v.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / (n as f64 - 1.0);
    (m, (var / n as f64).sqrt())
}

#[test]
fn ergodic_ls_forms_match_brute_force_gain_draws() {
    let sys = paper_system();
    let sched = varied(&sys);
    let l = sched.link(&sys, 40);
    let mut seed = 1;
    for k_db in [0.0, 6.0, 15.0] {
        let rule = GainRule::rician(db(k_db)).unwrap();
        for len in [2.0, 10.0, 100.0] {
            let e = ergodic_bob_ls(&rule, &l, len);
            let g = |x: f64| sinr_bob_ls_fading(&l, x, len);
            for (name, ana, f) in [
                ("sinr", e.sinr, &(|x: f64| g(x)) as &dyn Fn(f64) -> f64),
                ("rate", e.rate, &|x: f64| (1.0 + g(x)).log2()),
                ("mse", e.mse, &|x: f64| 1.0 / (1.0 + g(x))),
            ] {
                seed += 1;
                let (m, se) = brute(db(k_db), 200_000, seed, f);
                let z = (m - ana) / se;
                // |z| < 5: false alarm 5.7e-7 per check (module docs).
                assert!(
                    z.abs() < 5.0,
                    "K {k_db} dB, L {len}, {name}: {m} +- {se} vs {ana}"
                );
            }
        }
    }
}

#[test]
fn validate_passes_under_fading_with_estimated_cancellation_at_k_0_6_15() {
    let sys = paper_system();
    let sched = truncate(&varied(&sys), 12);
    for (k_db, seed) in [(0.0, 1), (0.0, 2), (6.0, 3), (6.0, 4), (15.0, 5), (15.0, 6)] {
        let c = cfg(k_db, 100, 100_000, seed);
        let r = simulate_schedule(&sys, &sched, &c, None).unwrap();
        let v = validate_report(
            &sys,
            &sched,
            &r,
            &ClosedForms::default(),
            Criteria::default(),
        )
        .unwrap();
        assert!(v.pass, "K = {k_db} dB, seed {seed}: {:?}", v.failures);
        // Bob's MSE test is in the family: present in every slot where he cancels.
        assert!(r.per_slot.iter().any(|s| s.mse_b_z.is_some()));
        // Where Bob cancels, the outage event (R6) (true-coefficient
        // cancellation) does not apply: not reported there.
        for s in r.per_slot.iter().filter(|s| s.mse_b_analytic.is_some()) {
            assert!(s.secrecy_outage_analytic.is_none());
            assert!(s.secrecy_outage_empirical.is_none());
        }
    }
}

/// (I6) at the mean gain (x2 = 1) instead of the expectation over x2.
fn at_mean_gain(rule: &GainRule, l: &SlotLink, len: f64) -> LsErgodic {
    let _ = rule;
    ergodic_bob_ls(&GainRule::rician(f64::INFINITY).unwrap(), l, len)
}

/// The per-sample "noise plus estimation error" form sigma^2 L/(L-1), i.e. the
/// block length L - 1 in (I6): wrong per docs/impairments.md (I4).
fn naive_block(rule: &GainRule, l: &SlotLink, len: f64) -> LsErgodic {
    ergodic_bob_ls(rule, l, len - 1.0)
}

#[test]
fn perturbed_ls_fading_forms_fail() {
    let sys = paper_system();
    let sched = truncate(&varied(&sys), 12);
    let r = simulate_schedule(&sys, &sched, &cfg(6.0, 10, 100_000, 7), None).unwrap();
    for (what, f) in [
        (
            "mean gain",
            at_mean_gain as fn(&GainRule, &SlotLink, f64) -> LsErgodic,
        ),
        ("L - 1", naive_block),
    ] {
        let forms = ClosedForms {
            ergodic_bob_ls: f,
            ..ClosedForms::default()
        };
        let v = validate_report(&sys, &sched, &r, &forms, Criteria::default()).unwrap();
        assert!(!v.pass, "{what} must fail");
    }
}

#[test]
fn the_cli_runs_estimated_cancellation_under_fading() {
    let out = uavsec(&[
        "simulate",
        "--an-cancellation",
        "estimated",
        "--rician-k-db",
        "15",
        "--slots",
        "10",
        "--trials",
        "5000",
        "--quiet",
    ]);
    assert_ok(&out);
    // Blocks must be whole under fading (L = 100 does not divide 3000 / 50 = 60).
    cli_common::refused(
        &[
            "simulate",
            "--an-cancellation",
            "estimated",
            "--rician-k-db",
            "6",
            "--slots",
            "5",
            "--trials",
            "3000",
            "--quiet",
        ],
        "simulation.coherence_symbols",
    );
}

/// `validate_report` at a family level alpha = 0.05 on independent seeds under
/// fading with LS-estimated cancellation (as `false_alarm_rate_of_the_ls_rule`
/// for the LoS channel): the fraction of failed runs must be near or below alpha.
#[test]
#[ignore = "measurement (a few minutes): run with --ignored --nocapture"]
fn false_alarm_rate_under_fading_with_ls() {
    let sys = paper_system();
    let sched = truncate(&varied(&sys), 40);
    let crit = Criteria { family_alpha: 0.05 };
    for (k_db, l, trials, runs) in [
        (0.0, 100u64, 100_000u64, 100u64),
        (6.0, 100, 100_000, 100),
        (15.0, 100, 100_000, 100),
        (6.0, 10, 10_000, 100),
    ] {
        let mut worst = std::collections::BTreeMap::new();
        let failed = (0..runs)
            .filter(|&s| {
                let c = cfg(k_db, l, trials, 9000 + s);
                let rep = simulate_schedule(&sys, &sched, &c, None).unwrap();
                let v = validate_report(&sys, &sched, &rep, &ClosedForms::default(), crit).unwrap();
                if !v.pass {
                    *worst.entry(v.worst_quantity.clone()).or_insert(0) += 1;
                }
                !v.pass
            })
            .count();
        println!("  failed runs by smallest-p quantity: {worst:?}");
        println!(
            "K = {k_db} dB, L = {l}, {trials} symbols/slot: {failed} of {runs} runs failed at alpha = 0.05"
        );
        // X ~ Binomial(100, <= 0.05): P(X >= 17.5) < 1e-5.
        assert!(
            (failed as f64) < 0.125 * runs as f64 + 5.0,
            "K = {k_db}: {failed}"
        );
    }
}

/// The solver-only `asr_analytic` (what `sweep` writes) is the simulator's, bit
/// for bit, under fading with estimated cancellation (one definition), and lies
/// below perfect cancellation's.
#[test]
fn asr_analytic_is_the_simulators_with_ls_under_fading() {
    let sys = paper_system();
    let sched = truncate(&varied(&sys), 12);
    let c = cfg(6.0, 100, 5000, 3);
    let r = simulate_schedule(&sys, &sched, &c, None).unwrap();
    let a = uavsec::test_support::sim::analytic::asr_analytic(&sys, &sched, &c.impairments);
    assert_eq!(a.to_bits(), r.asr_analytic.to_bits());
    let perfect = Impairments {
        an_cancellation: AnCancellation::Perfect,
        ..c.impairments
    };
    assert!(a < uavsec::test_support::sim::analytic::asr_analytic(&sys, &sched, &perfect));
}
