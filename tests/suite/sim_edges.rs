//! The simulator at the corners of the pinned input box (every gain and SNR in
//! [0, 1e15]) and beyond it: Ok with finite numbers inside, a typed input error
//! outside, never a panic or NaN.

use uavsec::error::Error;
use uavsec::model::{Schedule, SlotLink, System};
use uavsec::sim::JointEve;
use uavsec::sim::{
    ClosedForms, Criteria, EveMode, Modulation, SimConfig, simulate_schedule, validate_report,
};
use uavsec::test_support::sim::joint_eve::exp_e1;

use crate::common;
use common::corners::{finite_report, for_each_corner, schedule, system};

#[test]
fn corners_of_the_pinned_box_give_finite_results_and_pass_validation() {
    assert_eq!(for_each_corner(check_corner), 96);
}

fn check_corner(sys: &System, sched: &Schedule) {
    for m in [Modulation::Gaussian, Modulation::Qpsk] {
        let cfg = SimConfig {
            trials: 300,
            batches: 3,
            seed: 7,
            modulation: m,
            eve: EveMode::Both,
            mi_symbols_per_batch: 20,
            ..SimConfig::default()
        };
        let rep = finite_report(sys, sched, &cfg);
        if m == Modulation::Gaussian {
            // The verdict at each of the 96 corners at level 1e-5: over the whole test
            // P(any false failure) <= 96 x 1e-5 ~ 1e-3 (Bonferroni).
            let v = validate_report(
                sys,
                sched,
                &rep,
                &ClosedForms::default(),
                Criteria { family_alpha: 1e-5 },
            )
            .unwrap();
            assert!(v.pass, "{sys:?} {sched:?}: {v:?}");
        }
    }
}

#[test]
fn overflowing_gains_are_an_input_error_not_a_panic() {
    // The reproducer: Eve 1e-103 m from Bob, H = 1e-150 m.
    let sys = system(1e-150, [0.0, 0.0], [1e-103, 0.0], 1e8, 3.0, 1e-3);
    let sched = schedule(&sys, 1e-3, 1e-3, 0.5);
    for eve in [EveMode::Baseline, EveMode::Both] {
        let cfg = SimConfig {
            trials: 300,
            batches: 3,
            eve,
            ..SimConfig::default()
        };
        match simulate_schedule(&sys, &sched, &cfg, None) {
            Err(Error::Input { field, message }) => {
                assert_eq!(field, "channel");
                assert!(message.contains("slot 0"), "{message}");
            }
            other => panic!("{eve:?}: {other:?}"),
        }
    }
}

#[test]
fn exp_e1_limits_never_panic() {
    assert_eq!(exp_e1(0.0), f64::INFINITY);
    assert_eq!(exp_e1(f64::INFINITY), 0.0);
    assert!(exp_e1(-1.0).is_nan() && exp_e1(f64::NAN).is_nan());
    // f(x) = -euler - ln x + O(x ln x) as x -> 0; f(x) = 1/x - 1/x^2 + ... as x -> oo.
    let euler = 0.577_215_664_901_532_9;
    for x in [1e-300, 1e-100, 1e-20] {
        let f = exp_e1(x);
        assert!((f - (-euler - f64::ln(x))).abs() < 1e-12 * f, "{x}: {f}");
    }
    for x in [1e10, 1e100, 1e300] {
        let f = exp_e1(x);
        assert!((f * x - 1.0).abs() < 1e-9, "{x}: {f}");
    }
    // The joint Eve's averages stay finite as mu -> oo and match the limit.
    let link = SlotLink::new(1e-3, 1e-3, 0.5, 1e4, 1e4).unwrap();
    let mut je = JointEve::new(&link, 1.0);
    je.mu = f64::INFINITY;
    let (r_inf, s_inf) = (je.ergodic_rate(), je.ergodic_sinr());
    je.mu = 1e250;
    let (r_big, s_big) = (je.ergodic_rate(), je.ergodic_sinr());
    assert!(r_inf.is_finite() && s_inf.is_finite());
    assert!((r_inf - r_big).abs() < 1e-12 && (s_inf - s_big).abs() < 1e-12);
    // As mu -> oo the Eve removes the AN: E gamma_J -> a g3 / C.
    assert!((s_inf - je.a / je.c).abs() < 1e-12 * s_inf);
}
