//! Issue 18: Nakagami-m fading through the simulator and the command line
//! (docs/impairments.md section 6): `validate` passes at m = 0.5, 1, 3 and
//! fails a perturbed form, m = 1 equals Rician K = 0 in every analytic
//! number and both validate, the draws are reproducible whatever the thread
//! count, bad m and m with a K-factor exit 2 naming the fields, and
//! `simulate`, `validate` and `sweep` take `--nakagami-m` and
//! `channel.nakagami_m`.
//!
//! False alarms: each `validate_report` run has a family-wise false-alarm
//! probability <= 1e-3 (Bonferroni over its batch-means t tests,
//! docs/statistics.md "Block estimators under fading"); the passing tests
//! make 5 runs, so they fail spuriously with probability <= 5e-3 for a fresh
//! seed (the seeds are fixed, so the outcome is reproducible). The measured
//! rate (100 seeds per m) is the ignored test at the end.

use crate::cli_common::{self, assert_bad, bad_file, json, paper_with, uavsec};
use crate::common::*;
use uavsec::model::fading::{ErgodicRates, FadingSpec, GainRule, ergodic_rates};
use uavsec::model::{Schedule, SlotLink, System};
use uavsec::scenario::Impairments;
use uavsec::sim::{ClosedForms, Criteria, EveMode, SimConfig, simulate_schedule, validate_report};
use uavsec::test_support::sim::analytic::{asr_analytic, fading_rule, slot_analytic};

fn nakagami(m: f64) -> Impairments {
    Impairments {
        fading: FadingSpec::nakagami(m).unwrap(),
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

fn schedule() -> (System, Schedule) {
    let sys = paper_system();
    let sched = truncate(&varied(&sys), 12);
    (sys, sched)
}

#[test]
fn validate_passes_under_nakagami_at_m_half_1_3() {
    let (sys, sched) = schedule();
    for (m, seed) in [(0.5, 11), (1.0, 12), (3.0, 13)] {
        let r = simulate_schedule(&sys, &sched, &cfg(nakagami(m), 100_000, seed), None).unwrap();
        let v = validate_default(&sys, &sched, &r);
        assert!(v.pass, "m = {m}, seed {seed}: {:?}", v.failures);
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

#[test]
fn perturbed_form_fails_under_nakagami() {
    let (sys, sched) = schedule();
    let r = simulate_schedule(&sys, &sched, &cfg(nakagami(2.0), 100_000, 14), None).unwrap();
    let forms = ClosedForms {
        ergodic_rates: rates_x102,
        ..ClosedForms::default()
    };
    let v = validate_report(&sys, &sched, &r, &forms, Criteria::default()).unwrap();
    assert!(!v.pass, "a 2 % error must fail");
}

/// m = 1 is Rayleigh: every slot's analytic values and asr_analytic equal
/// Rician K = 0's to 1e-10, with and without a residual; both validate.
#[test]
fn m_1_is_rician_k_0_in_the_simulator() {
    let (sys, sched) = schedule();
    for rho in [0.0, 0.01] {
        let (n, k) = (
            Impairments {
                an_residual: rho,
                ..nakagami(1.0)
            },
            Impairments {
                an_residual: rho,
                fading: FadingSpec::rician(0.0).unwrap(),
                ..Impairments::IDEAL
            },
        );
        let (a, b) = (
            asr_analytic(&sys, &sched, &n),
            asr_analytic(&sys, &sched, &k),
        );
        assert!((a - b).abs() < 1e-10, "asr_analytic {a} vs {b}");
        let (rn, rk) = (fading_rule(&n).unwrap(), fading_rule(&k).unwrap());
        for slot in 0..sched.len() {
            let l = sched.link(&sys, slot);
            let (x, y) = (
                slot_analytic(&l, &n, Some(&rn)),
                slot_analytic(&l, &k, Some(&rk)),
            );
            for (u, v) in [
                (x.gamma_b, y.gamma_b),
                (x.gamma_e, y.gamma_e),
                (x.rate_b, y.rate_b),
                (x.rate_e, y.rate_e),
                (x.rsec, y.rsec),
            ] {
                assert!(
                    (u - v).abs() <= 1e-10 * v.abs().max(1.0),
                    "slot {slot}: {u} vs {v}"
                );
            }
        }
    }
    for (imp, seed) in [
        (nakagami(1.0), 15),
        (
            Impairments {
                fading: FadingSpec::rician(0.0).unwrap(),
                ..Impairments::IDEAL
            },
            15,
        ),
    ] {
        let r = simulate_schedule(&sys, &sched, &cfg(imp, 100_000, seed), None).unwrap();
        let v = validate_default(&sys, &sched, &r);
        assert!(v.pass, "{:?}", v.failures);
    }
}

/// Same seed -> bit-identical estimates whatever the thread count.
#[test]
fn nakagami_draws_are_reproducible() {
    let (sys, sched) = schedule();
    let run = |threads: usize| {
        let c = cfg(nakagami(0.7), 20_000, 5);
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| simulate_schedule(&sys, &sched, &c, None).unwrap())
    };
    let (a, b) = (run(1), run(2));
    assert_eq!(
        a.asr_empirical.unwrap().to_bits(),
        b.asr_empirical.unwrap().to_bits()
    );
    for (x, y) in a.per_slot.iter().zip(&b.per_slot) {
        assert_eq!(x.gamma_b_empirical.to_bits(), y.gamma_b_empirical.to_bits());
        assert_eq!(
            x.gamma_e_empirical.map(f64::to_bits),
            y.gamma_e_empirical.map(f64::to_bits)
        );
    }
    // And another m draws another channel.
    let c = simulate_schedule(&sys, &sched, &cfg(nakagami(3.0), 20_000, 5), None).unwrap();
    assert_ne!(
        a.asr_empirical.unwrap().to_bits(),
        c.asr_empirical.unwrap().to_bits()
    );
}

#[test]
fn bad_m_and_two_laws_exit_2_naming_the_fields() {
    let _serial = cli_common::hdf5_serial();
    for (args, needles) in [
        (
            vec!["--nakagami-m", "0.49"],
            vec!["--nakagami-m", "channel.nakagami_m", "0.5", "10000"],
        ),
        (
            vec!["--nakagami-m", "nan"],
            vec!["--nakagami-m", "channel.nakagami_m"],
        ),
        (
            vec!["--nakagami-m", "inf"],
            vec!["--nakagami-m", "channel.nakagami_m"],
        ),
        (
            vec!["--nakagami-m", "2", "--rician-k-db", "6"],
            vec!["channel.rician_k_db", "channel.nakagami_m"],
        ),
    ] {
        for cmd in ["simulate", "validate"] {
            let mut a = vec![cmd, "--trials", "300", "--quiet"];
            a.extend(&args);
            assert_bad(uavsec(&a), &needles);
        }
    }
    assert_bad(
        uavsec(&["sweep", "--nakagami-m", "0.2", "--dry-run"]),
        &["--nakagami-m", "channel.nakagami_m", "0.5"],
    );
    let m =
        |v: &str| paper_with(|t| t.replace("[channel]", &format!("[channel]\nnakagami_m = {v}")));
    bad_file(&m("0.3"), &["channel.nakagami_m", "0.5"]);
    bad_file(&m("nan"), &["channel.nakagami_m"]);
    let both = paper_with(|t| t.replace("[channel]", "[channel]\nnakagami_m = 2\nrician_k_db = 6"));
    bad_file(&both, &["channel.rician_k_db", "channel.nakagami_m"]);
    // Short coherence blocks are refused under Nakagami as under Rician.
    let short = paper_with(|t| {
        t.replace("[channel]", "[channel]\nnakagami_m = 2")
            .replace("coherence_symbols = 100", "coherence_symbols = 2")
    });
    assert!(short.contains("coherence_symbols = 2"));
    bad_file(
        &short,
        &["simulation.coherence_symbols", "channel.nakagami_m"],
    );
}

#[test]
fn simulate_validate_and_sweep_take_nakagami_m() {
    let _serial = cli_common::hdf5_serial();
    let v = json(&[
        "simulate",
        "--trials",
        "2000",
        "--batches",
        "10",
        "--json",
        "--quiet",
        "--nakagami-m",
        "2",
    ]);
    assert_eq!(v["impairments"]["nakagami_m"].as_f64(), Some(2.0));
    assert!(v["impairments"]["rician_k"].is_null());
    assert!(
        v["impairments_text"]
            .as_str()
            .unwrap()
            .contains("Nakagami-m")
    );
    let s = &v["schemes"][0];
    assert!(s["asr_analytic"].as_f64() < s["asr_ideal"].as_f64());
    assert!(s["secrecy_outage_analytic"].as_f64().unwrap().is_finite());
    let out = uavsec(&[
        "validate",
        "--trials",
        "1e5",
        "--quiet",
        "--nakagami-m",
        "1",
    ]);
    cli_common::assert_ok(&out);
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("sweep.h5");
    let out = uavsec(&[
        "sweep",
        "--axis",
        "channel.nakagami_m=1,4",
        "--scheme",
        "ANERA",
        "--slots",
        "20",
        "--trials",
        "600",
        "--quiet",
        "--output",
        path.to_str().unwrap(),
    ]);
    cli_common::assert_ok(&out);
    let path2 = dir.path().join("sweep2.h5");
    let out = uavsec(&[
        "sweep",
        "--nakagami-m",
        "2",
        "--scheme",
        "ANERA",
        "--slots",
        "20",
        "--trials",
        "600",
        "--quiet",
        "--output",
        path2.to_str().unwrap(),
    ]);
    cli_common::assert_ok(&out);
}

/// `validate_report` at a family level alpha = 0.05 on 100 independent seeds
/// per m under Nakagami-m fading (40 slots of the `varied` schedule, 1e5
/// symbols per slot, 20 blocks per batch), as for Rician: the fraction of
/// failed runs must be near or below alpha (docs/impairments.md section 6).
#[test]
#[ignore = "measurement (about 10 minutes): run with --ignored --nocapture"]
fn false_alarm_rate_under_nakagami() {
    let sys = paper_system();
    let sched = truncate(&varied(&sys), 40);
    let crit = Criteria { family_alpha: 0.05 };
    for (m, runs) in [(0.5, 100u64), (1.0, 100), (3.0, 100)] {
        let mut worst = std::collections::BTreeMap::new();
        let failed = (0..runs)
            .filter(|&s| {
                let r = simulate_schedule(&sys, &sched, &cfg(nakagami(m), 100_000, 9100 + s), None)
                    .unwrap();
                let v = validate_report(&sys, &sched, &r, &ClosedForms::default(), crit).unwrap();
                if !v.pass {
                    *worst.entry(v.worst_quantity.clone()).or_insert(0) += 1;
                }
                !v.pass
            })
            .count();
        println!("  failed runs by smallest-p quantity: {worst:?}");
        println!("m = {m}: {failed} of {runs} runs failed at alpha = 0.05");
        // X ~ Binomial(100, <= 0.05): P(X >= 17.5) < 1e-5.
        assert!(
            (failed as f64) < 0.125 * runs as f64 + 5.0,
            "m = {m}: {failed}"
        );
    }
}
