//! The C1-C8 checker names the first violated constraint, its slot and the
//! amount, for a violation of each constraint injected into a feasible schedule.

use uavsec::model::{
    Constraint, Schedule, Tolerance, Violation, baseline_trajectory, check_constraints, distance,
};
use uavsec::scenario::Scenario;

fn feasible() -> (uavsec::model::System, Schedule) {
    let sys = Scenario::paper().system().unwrap();
    let traj = baseline_trajectory(&sys);
    let s = Schedule::constant(&traj, sys.budget.pa_bar, sys.budget.pb_bar, sys.alpha_bar);
    (sys, s)
}

fn violation(sys: &uavsec::model::System, s: &Schedule) -> Violation {
    check_constraints(sys, s, Tolerance::default()).expect_err("should be infeasible")
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * b.abs().max(1e-12)
}

#[test]
fn feasible_schedule_passes() {
    let (sys, s) = feasible();
    check_constraints(&sys, &s, Tolerance::default()).unwrap();
}

#[test]
fn each_constraint_is_named_with_slot_and_amount() {
    let (sys, base) = feasible();
    let d = sys.max_step();
    let b = sys.budget;
    let n = sys.slots;

    // C1: first waypoint too far from the start.
    let mut s = base.clone();
    s.x[0] = sys.start[0] + 2.0 * d;
    s.y[0] = sys.start[1];
    let v = violation(&sys, &s);
    assert_eq!((v.constraint, v.slot), (Constraint::C1, Some(0)));
    assert!(close(v.amount, d));

    // C2: a hop in the middle too long (moving waypoint 40 breaks hop 39 -> 40 first).
    let mut s = base.clone();
    s.x[40] += 3.0 * d;
    let v = violation(&sys, &s);
    assert_eq!((v.constraint, v.slot), (Constraint::C2, Some(39)));
    let hop = distance(s.position(39), s.position(40));
    assert!(close(v.amount, hop - d));

    // C3: the last waypoint held at the one before, two full hops from the end.
    let mut s = base.clone();
    s.x[n - 1] = s.x[n - 2];
    s.y[n - 1] = s.y[n - 2];
    let v = violation(&sys, &s);
    assert_eq!((v.constraint, v.slot), (Constraint::C3, Some(n - 1)));
    assert!(close(v.amount, d), "{} vs {d}", v.amount);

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

    // C5: Alice's average power above Pa_bar (every slot within the peak).
    let mut s = base.clone();
    s.pa.iter_mut().for_each(|p| *p = 1.1 * b.pa_bar);
    let v = violation(&sys, &s);
    assert_eq!((v.constraint, v.slot), (Constraint::C5, None));
    assert!(close(v.amount, 0.1 * b.pa_bar));

    // C6: one slot above the peak, compensated elsewhere so C5 holds.
    let mut s = base.clone();
    s.pa[10] = b.pa_hat * 1.5;
    s.pa[11..22].iter_mut().for_each(|p| *p = 0.0); // keeps the mean at Pa_bar
    let v = violation(&sys, &s);
    assert_eq!((v.constraint, v.slot), (Constraint::C6, Some(10)));
    assert!(close(v.amount, 0.5 * b.pa_hat));
    let mut s = base.clone();
    s.pa[4] = -1e-4;
    let v = violation(&sys, &s);
    assert_eq!((v.constraint, v.slot), (Constraint::C6, Some(4)));
    assert!(close(v.amount, 1e-4));

    // C7 and C8 for Bob.
    let mut s = base.clone();
    s.pb.iter_mut().for_each(|p| *p = 1.2 * b.pb_bar);
    let v = violation(&sys, &s);
    assert_eq!((v.constraint, v.slot), (Constraint::C7, None));
    assert!(close(v.amount, 0.2 * b.pb_bar));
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
