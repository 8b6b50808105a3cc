//! The C1-C8 checker on what `Schedule::new` refuses and so only the crate
//! can build (moved from tests/suite/constraints.rs, assertions unchanged): alpha
//! outside [0, 1] (C4), negative powers (C6, C8), NaN, and the message.

use super::*;
use crate::model::baseline_trajectory;
use crate::scenario::Scenario;

fn feasible() -> (System, Schedule) {
    let sys = Scenario::paper().system().unwrap();
    let traj = baseline_trajectory(&sys);
    let s = Schedule::constant(&traj, sys.budget.pa_bar, sys.budget.pb_bar, sys.alpha_bar);
    (sys, s)
}

fn violation(sys: &System, s: &Schedule) -> Violation {
    check_constraints(sys, s, Tolerance::default()).expect_err("should be infeasible")
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * b.abs().max(1e-12)
}

#[test]
fn out_of_domain_values_are_named_with_slot_and_amount() {
    let (sys, base) = feasible();

    // C4: alpha out of [0, 1], both sides.
    let mut s = base.clone();
    s.alpha[7] = 1.25;
    let v = violation(&sys, &s);
    assert_eq!((v.constraint, v.slot), (Constraint::C4, Some(7)));
    assert!(close(v.amount, 0.25));
    s.alpha[7] = 0.5;
    s.alpha[3] = -0.5;
    let v = violation(&sys, &s);
    assert_eq!((v.constraint, v.slot), (Constraint::C4, Some(3)));
    assert!(close(v.amount, 0.5));

    // C6 below 0.
    let mut s = base.clone();
    s.pa[4] = -1e-4;
    let v = violation(&sys, &s);
    assert_eq!((v.constraint, v.slot), (Constraint::C6, Some(4)));
    assert!(close(v.amount, 1e-4));

    // C8 below 0.
    let mut s = base.clone();
    s.pb[99] = -2e-4;
    let v = violation(&sys, &s);
    assert_eq!((v.constraint, v.slot), (Constraint::C8, Some(99)));
    assert!(close(v.amount, 2e-4));

    // NaN is a violation, not a pass.
    let mut s = base.clone();
    s.pb[5] = f64::NAN;
    assert_eq!(violation(&sys, &s).constraint, Constraint::C7);
    // The message names constraint, slot and amount.
    let text = violation(&sys, &{
        let mut s = base.clone();
        s.alpha[7] = 1.25;
        s
    })
    .to_string();
    assert!(
        text.contains("C4") && text.contains("slot 7") && text.contains("2.500e-1"),
        "{text}"
    );
}
