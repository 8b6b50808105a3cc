//! The closed forms gamma_B, gamma_E against the signal-level simulation.

mod common;
use common::*;
use uavsec::model::SlotLink;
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
    let (emp, se) = (
        rep.asr_empirical.unwrap(),
        rep.asr_empirical_stderr.unwrap(),
    );
    assert!(se > 0.0);
    assert!(
        (emp - rep.asr_analytic).abs() < 3.0 * se,
        "{name}: ASR {emp} +- {se} vs {}",
        rep.asr_analytic
    );
    for r in &rep.per_slot {
        for x in [
            r.gamma_b_empirical,
            r.gamma_b_stderr,
            r.gamma_b_z,
            r.rate_b_empirical,
        ] {
            assert!(x.is_finite(), "{name}: slot {} has {x}", r.slot);
        }
    }
    // Injected perturbations must fail on the same report.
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
    let mut s = truncate(&anera(&sys), 4);
    s.pa[1] = 0.0;
    s.alpha[2] = 0.0;
    let rep = uavsec::sim::simulate_schedule(&sys, &s, &config(20_000), None).unwrap();
    // serde_json writes NaN as null: the only nulls allowed are the BER / MI
    // fields, which are None for Gaussian symbols.
    let json = serde_json::to_value(&rep).unwrap();
    for row in json["per_slot"].as_array().unwrap() {
        for (k, v) in row.as_object().unwrap() {
            let allowed = k.starts_with("ber_") || k.starts_with("mi_") || k.starts_with("rsec_mi");
            assert!(!v.is_null() || allowed, "slot {}: {k} is null", row["slot"]);
        }
    }
    for k in [1, 2] {
        let r = &rep.per_slot[k];
        assert_eq!(r.gamma_b_analytic, 0.0);
        assert_eq!(r.gamma_e_analytic, 0.0);
        assert!(r.gamma_b_z.abs() < 5.0 && r.gamma_e_z.unwrap().abs() < 5.0);
        assert_eq!(r.rsec_analytic, 0.0);
    }
}
