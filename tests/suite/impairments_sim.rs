//! Issue 10 in the simulator: Bob's fixed AN residual and Eve at her true
//! position. The estimates follow the closed forms of the simulated world
//! (validate passes), a perturbed closed form per impairment fails, and each
//! impairment reduces to the paper's numbers bit for bit.
//!
//! False alarms: `validate_report` bounds the probability that a correct
//! closed form fails a run by its family-wise budget (Bonferroni, 1e-3 per run,
//! docs/statistics.md); the tests below that expect a pass make 4 runs, so
//! they fail spuriously with probability <= 4e-3 in total for a fresh seed
//! (the seeds are fixed, so the outcome is reproducible).

use crate::common;
use common::*;
use uavsec::model::{SlotLink, impairments::sinr_bob_residual};
use uavsec::scenario::Impairments;
use uavsec::sim::{
    ClosedForms, Criteria, EveMode, SimConfig, SimReport, simulate_schedule, validate_report,
};

fn cfg_with(imp: Impairments) -> SimConfig {
    SimConfig {
        eve: EveMode::Both,
        impairments: imp,
        ..config(20_000)
    }
}

fn fingerprint(r: &SimReport) -> String {
    serde_json::to_string(&(&r.per_slot, r.asr_empirical, r.asr_joint_eve_empirical)).unwrap()
}

const RESIDUAL: Impairments = Impairments {
    an_residual: 0.01,
    eve_true_xy_m: None,
    ..Impairments::IDEAL
};
const MOVED: Impairments = Impairments {
    an_residual: 0.0,
    eve_true_xy_m: Some([80.0, 20.0]),
    ..Impairments::IDEAL
};

fn perturbed_residual(l: &SlotLink, rho: f64) -> f64 {
    sinr_bob_residual(l, 0.5 * rho)
}

#[test]
fn residual_and_moved_eve_pass_validate_and_perturbed_forms_fail() {
    let sys = paper_system();
    let sched = truncate(&varied(&sys), 24);
    let both = Impairments {
        an_residual: 0.001,
        eve_true_xy_m: Some([80.0, 20.0]),
        ..Impairments::IDEAL
    };
    for imp in [RESIDUAL, MOVED, both] {
        let r = simulate_schedule(&sys, &sched, &cfg_with(imp), None).unwrap();
        let v = validate_default(&sys, &sched, &r);
        assert!(v.pass, "{imp:?}: {:?}", v.failures);
        assert!((r.asr_ideal - sched.asr(&sys)).abs() < 1e-12);
        assert_ne!(r.asr_ideal, r.asr_analytic, "{imp:?}");
    }
    // A perturbed residual formula (half the residual) fails. On these slots
    // rho Pb h_ab is small at -20 dB (half of it moves gamma_B by ~0.3 %), so
    // the check uses a residual of 0.3 (-5.2 dB).
    let strong = Impairments {
        an_residual: 0.3,
        eve_true_xy_m: None,
        ..Impairments::IDEAL
    };
    let r = simulate_schedule(&sys, &sched, &cfg_with(strong), None).unwrap();
    let v = validate_default(&sys, &sched, &r);
    assert!(v.pass, "rho = 0.3: {:?}", v.failures);
    let forms = ClosedForms {
        gamma_b_residual: perturbed_residual,
        ..ClosedForms::default()
    };
    let v = validate_report(&sys, &sched, &r, &forms, Criteria::default()).unwrap();
    assert!(!v.pass, "half the residual was not detected: {v:?}");
    // Judging a moved-Eve run by the designed position fails. (Eve's SINR
    // saturates at alpha / (1 - alpha) at high SNR, so a move of 28 m changes it
    // by about 2 % on these slots; a move that takes her far away changes it by
    // a factor.)
    let far = Impairments {
        an_residual: 0.0,
        eve_true_xy_m: Some([600.0, -400.0]),
        ..Impairments::IDEAL
    };
    let mut r = simulate_schedule(&sys, &sched, &cfg_with(far), None).unwrap();
    r.config.impairments = Impairments::default();
    let v = validate_default(&sys, &sched, &r);
    assert!(!v.pass, "Eve's move was not detected");
}

#[test]
fn reductions_give_the_paper_numbers_bit_for_bit() {
    let sys = paper_system();
    let sched = truncate(&varied(&sys), 8);
    let ideal = simulate_schedule(&sys, &sched, &cfg_with(Impairments::default()), None).unwrap();
    // A residual of -inf dB is perfect cancellation; Eve's true position equal to
    // the designed one is the paper's geometry.
    for imp in [
        Impairments {
            an_residual: uavsec::model::units::db_to_linear(f64::NEG_INFINITY),
            eve_true_xy_m: None,
            ..Impairments::IDEAL
        },
        Impairments {
            an_residual: 0.0,
            eve_true_xy_m: Some(sys.eve()),
            ..Impairments::IDEAL
        },
    ] {
        let r = simulate_schedule(&sys, &sched, &cfg_with(imp), None).unwrap();
        assert_eq!(fingerprint(&r), fingerprint(&ideal), "{imp:?}");
        assert_eq!(r.asr_ideal, r.asr_analytic);
    }
}
