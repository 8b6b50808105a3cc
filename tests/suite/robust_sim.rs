//! The worst-case bound in the simulator (issue 11, docs/robust-eve.md
//! section 5): with Eve simulated at points on and inside the r = 25 m disk,
//! RJTDORA's empirical ASR is never below its worst-case ASR; with Eve at each
//! slot's worst point, the simulated closed forms are the worst-case rates and
//! the empirical ASR equals the worst-case ASR.
//!
//! False alarms (the estimators are sums of 100 slots x 50 batch means, so
//! their z-scores are normal to a good approximation): a one-sided check
//! z > -5 fails a correct bound with probability <= P(Z < -5) = 2.9e-7, a
//! two-sided |z| < 5 with 5.7e-7; over the 9 + 1 z-checks of this file the
//! family-wise false-alarm probability is <= 10 x 5.7e-7 < 6e-6.
//! `validate_report` spends its own family-wise budget of 1e-3 per run.

use crate::common;
use common::validate_default;
use uavsec::model::System;
use uavsec::model::eve_region::{secrecy_rates_with_eve_at, worst_case_asr};
use uavsec::scenario::{Impairments, Scenario};
use uavsec::sim::{EveMode, SimConfig, simulate_schedule};
use uavsec::solver::{Scheme, solve_scheme_at};

const R: f64 = 25.0;

fn rjtdora() -> (System, uavsec::model::Schedule) {
    let sc = Scenario::paper();
    let sys = sc.system().unwrap();
    let sol = solve_scheme_at(&sys, Scheme::Rjtdora, (&sc.solver).try_into().unwrap(), R);
    (sys, sol.schedule)
}

fn config(imp: Impairments) -> SimConfig {
    SimConfig {
        trials: 20_000,
        batches: 50,
        seed: 20_261_214,
        eve: EveMode::Baseline,
        impairments: imp,
        ..SimConfig::default()
    }
}

#[test]
fn empirical_asr_is_above_the_worst_case_on_and_inside_the_disk() {
    let (sys, sched) = rjtdora();
    let wc = worst_case_asr(&sched, &sys, R);
    let e = sys.eve();
    let s = R / 2f64.sqrt();
    // The centre, four points on the circle, two on the diagonal circle, two inside.
    let points = [
        [0.0, 0.0],
        [R, 0.0],
        [-R, 0.0],
        [0.0, R],
        [0.0, -R],
        [-s, s],
        [-s, -s],
        [-10.0, 5.0],
        [12.0, -8.0],
    ];
    for (k, d) in points.iter().enumerate() {
        let p = [e[0] + d[0], e[1] + d[1]];
        let imp = Impairments {
            eve_true_xy_m: Some(p),
            eve_uncertainty_m: R,
            ..Impairments::IDEAL
        };
        let mut cfg = config(imp);
        cfg.seed += k as u64;
        let r = simulate_schedule(&sys, &sched, &cfg, None).unwrap();
        assert_eq!(r.asr_worst_case, Some(wc));
        // The closed form at p is above the worst case (exact, no noise).
        let at_p: f64 = secrecy_rates_with_eve_at(&sched, &sys, p)
            .iter()
            .sum::<f64>()
            / sched.len() as f64;
        assert!(at_p >= wc - 1e-12, "{p:?}: {at_p} < {wc}");
        assert!((r.asr_analytic - at_p).abs() < 1e-12, "{p:?}");
        let (m, se) = (
            r.asr_signed_empirical.unwrap(),
            r.asr_empirical_stderr.unwrap(),
        );
        eprintln!(
            "Eve at {p:?}: closed form {at_p:.5}, MC {m:.5} +- {se:.5}, (MC - wc) / se = {:.1}",
            (m - wc) / se
        );
        // One-sided, false alarm <= 2.9e-7 (module doc).
        assert!(
            m >= wc - 5.0 * se,
            "Eve at {p:?}: empirical signed ASR {m} < worst case {wc} - 5 x {se}"
        );
    }
}

#[test]
fn at_the_per_slot_worst_point_the_empirical_asr_is_the_worst_case() {
    let (sys, sched) = rjtdora();
    let wc = worst_case_asr(&sched, &sys, R);
    let imp = Impairments {
        eve_uncertainty_m: R,
        eve_at_worst_point: true,
        ..Impairments::IDEAL
    };
    let r = simulate_schedule(&sys, &sched, &config(imp), None).unwrap();
    // The simulated closed forms are the worst-case rates slot by slot.
    let wc_slots = uavsec::model::eve_region::worst_case_secrecy_rates(&sched, &sys, R);
    for (row, w) in r.per_slot.iter().zip(&wc_slots) {
        assert!((row.rsec_analytic - w).abs() < 1e-12, "slot {}", row.slot);
    }
    assert!((r.asr_analytic - wc).abs() < 1e-12);
    // RJTDORA has no slot with a negative signed worst-case rate, so the signed
    // mean the estimate is compared with is the worst-case ASR itself.
    assert!((r.asr_signed_analytic - wc).abs() < 1e-12);
    let z = r.asr_z.unwrap();
    eprintln!(
        "worst point: MC {:?} vs worst case {wc:.5}, z = {z:.2}",
        r.asr_signed_empirical
    );
    // Two-sided, false alarm <= 5.7e-7 (module doc).
    assert!(
        z.abs() < 5.0,
        "z = {z}: {:?} vs {wc}",
        r.asr_signed_empirical
    );
    // The per-slot closed forms pass validate (family-wise false alarm <= 1e-3).
    let v = validate_default(&sys, &sched, &r);
    assert!(v.pass, "{:?}", v.failures);
}

#[test]
fn worst_point_with_a_zero_radius_is_the_paper_bit_for_bit() {
    let (sys, sched) = rjtdora();
    let ideal = simulate_schedule(&sys, &sched, &config(Impairments::IDEAL), None).unwrap();
    let imp = Impairments {
        eve_at_worst_point: true,
        ..Impairments::IDEAL
    };
    let r = simulate_schedule(&sys, &sched, &config(imp), None).unwrap();
    assert_eq!(r.asr_worst_case, None);
    assert_eq!(
        serde_json::to_string(&r.per_slot).unwrap(),
        serde_json::to_string(&ideal.per_slot).unwrap()
    );
}
