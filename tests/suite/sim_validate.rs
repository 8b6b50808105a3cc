//! The closed forms gamma_B, gamma_E against the signal-level simulation.

use crate::common;
use common::*;
use uavsec::model::{Schedule, SlotLink};
use uavsec::sim::{ClosedForms, Criteria, EveMode, validate_closed_forms, validate_report};

fn gamma_e_perturbed(l: &SlotLink) -> f64 {
    1.02 * l.sinr_eve()
}
fn gamma_b_perturbed(l: &SlotLink) -> f64 {
    1.02 * l.sinr_bob()
}

fn check_pass(schedule: &uavsec::model::Schedule, name: &str) {
    let sys = paper_system();
    let mut cfg = config(100_000);
    cfg.eve = EveMode::Baseline;
    let (v, rep) =
        validate_closed_forms(&sys, schedule, &cfg, &ClosedForms::default(), None).unwrap();
    assert!(v.pass, "{name}: {v:?}");
    // The validate verdict itself: P(a correct closed form fails) <= 1e-3 (docs/statistics.md).
    let (emp, se) = (
        rep.asr_signed_empirical.unwrap(),
        rep.asr_empirical_stderr.unwrap(),
    );
    assert!(se > 0.0);
    // False alarm: |z| >= 5 has probability 5.7e-7 for a normal z (per check).
    assert!(
        (emp - rep.asr_signed_analytic).abs() < 5.0 * se,
        "{name}: signed ASR {emp} +- {se} vs {}",
        rep.asr_signed_analytic
    );
    for r in &rep.per_slot {
        for x in [
            r.gamma_b_empirical,
            r.gamma_b_stderr,
            r.gamma_b_z,
            r.rate_b_empirical.unwrap(),
        ] {
            assert!(x.is_finite(), "{name}: slot {} has {x}", r.slot);
        }
    }
    // Injected 2 % perturbations must fail on the same report (at 1e5 symbols per
    // slot the pooled z of a 2 % error is about 40, far beyond any threshold).
    for forms in [
        ClosedForms {
            gamma_e: gamma_e_perturbed,
            ..ClosedForms::default()
        },
        ClosedForms {
            gamma_b: gamma_b_perturbed,
            ..ClosedForms::default()
        },
    ] {
        let bad = validate_report(&sys, schedule, &rep, &forms, Criteria::default()).unwrap();
        assert!(!bad.pass, "{name}: perturbed closed form passed: {bad:?}");
    }
}

#[test]
fn anera_passes_and_perturbed_forms_fail() {
    let sys = paper_system();
    check_pass(&anera(&sys), "ANERA");
}

#[test]
fn varied_schedule_passes_and_perturbed_forms_fail() {
    let sys = paper_system();
    let s = varied(&sys);
    check_pass(&s, "varied");
}

#[test]
fn zero_power_slot_has_zero_sinr_and_no_nan() {
    let sys = paper_system();
    let (x, y, mut pa, pb, mut alpha) = truncate(&anera(&sys), 4).into_parts();
    pa[1] = 0.0;
    alpha[2] = 0.0;
    let s = Schedule::new(x, y, pa, pb, alpha).unwrap();
    let rep = uavsec::sim::simulate_schedule(&sys, &s, &config(20_000), None).unwrap();
    // serde_json writes NaN as null: the only nulls allowed are the BER / MI
    // fields, which are None for Gaussian symbols, and the fading-only columns
    // (mse_b_: fading with LS-estimated cancellation only).
    let json = serde_json::to_value(&rep).unwrap();
    for row in json["per_slot"].as_array().unwrap() {
        for (k, v) in row.as_object().unwrap() {
            let allowed = k.starts_with("ber_")
                || k.starts_with("mi_")
                || k.starts_with("rsec_mi")
                || k.starts_with("secrecy_outage_")
                || k.starts_with("mse_b_")
                || ["rate_b_z", "rate_e_z"].contains(&k.as_str());
            assert!(!v.is_null() || allowed, "slot {}: {k} is null", row["slot"]);
        }
    }
    for k in [1, 2] {
        let r = &rep.per_slot[k];
        assert_eq!(r.gamma_b_analytic, 0.0);
        assert_eq!(r.gamma_e_analytic, 0.0);
        // Silent: no signal reaches either receiver, so the estimates are exactly 0.
        assert!(r.silent_bob && r.silent_eve);
        assert_eq!(r.gamma_b_empirical, 0.0);
        assert_eq!(r.gamma_e_empirical, Some(0.0));
        assert_eq!(r.gamma_b_stderr, 0.0);
        assert_eq!(r.rsec_signed_empirical, Some(0.0));
        assert_eq!(r.rsec_analytic, 0.0);
    }
    assert!(!rep.per_slot[0].silent_bob && !rep.per_slot[3].silent_eve);
}

#[test]
fn silent_slot_with_a_nonzero_closed_form_fails_exactly() {
    fn gamma_b_offset(l: &SlotLink) -> f64 {
        l.sinr_bob() + 1e-9
    }
    let sys = paper_system();
    let (x, y, mut pa, pb, alpha) = truncate(&anera(&sys), 4).into_parts();
    pa[1] = 0.0;
    let s = Schedule::new(x, y, pa, pb, alpha).unwrap();
    let mut cfg = config(3000);
    cfg.eve = EveMode::Baseline;
    let rep = uavsec::sim::simulate_schedule(&sys, &s, &cfg, None).unwrap();
    let forms = ClosedForms {
        gamma_b: gamma_b_offset,
        ..ClosedForms::default()
    };
    let v = validate_report(&sys, &s, &rep, &forms, Criteria::default()).unwrap();
    assert!(!v.pass);
    assert!(v.failures.iter().any(|f| f.contains("slot 1")), "{v:?}");
    assert_eq!(v.silent_excluded, 2);
}

#[test]
fn few_trials_pass_on_correct_closed_forms() {
    // 1e3 symbols per slot (20 per batch): the exact F test keeps its level.
    // False alarm: P(fail) <= 1e-3 (Bonferroni over the run's tests, docs/statistics.md).
    let sys = paper_system();
    let mut cfg = config(1000);
    cfg.eve = EveMode::Baseline;
    let (v, _) =
        validate_closed_forms(&sys, &varied(&sys), &cfg, &ClosedForms::default(), None).unwrap();
    assert!(v.pass, "{v:?}");
    assert!(v.rule.family_alpha <= 1e-3);
    assert_eq!(v.rule.tests, 2 * 100 - 2 + 2, "slot 3 is silent (Pa = 0)");
}
