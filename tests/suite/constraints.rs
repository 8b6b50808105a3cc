//! The C1-C8 checker names the first violated constraint, its slot and the
//! amount, for a violation of each constraint injected into a feasible schedule.

use uavsec::model::{
    Constraint, Schedule, ScheduleParts, Tolerance, Violation, baseline_trajectory,
    check_constraints, distance,
};
use uavsec::scenario::Scenario;

fn feasible() -> (uavsec::model::System, Schedule) {
    let sys = Scenario::paper().system().unwrap();
    let traj = baseline_trajectory(&sys);
    let s = Schedule::average_powers_on(&sys, &traj).unwrap();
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

/// `base` with its per-slot fields edited by `edit`, rebuilt by `Schedule::new`.
fn edited(base: &Schedule, edit: impl FnOnce(&mut ScheduleParts)) -> Schedule {
    let mut parts = base.clone().into_parts();
    edit(&mut parts);
    let (x, y, pa, pb, alpha) = parts;
    Schedule::new(x, y, pa, pb, alpha).unwrap()
}

// Alpha outside [0, 1], negative powers and NaN cannot pass `Schedule::new`:
// the C4, C6 (below 0), C8 (below 0) and NaN cases of this checker are unit
// tests in src/model/schedule/tests.rs, on schedules built inside the crate.
#[test]
fn each_constraint_is_named_with_slot_and_amount() {
    let (sys, base) = feasible();
    let d = sys.max_step();
    let b = sys.budget();
    let n = sys.slots();

    // C1: first waypoint too far from the start.
    let s = edited(&base, |(x, y, ..)| {
        x[0] = sys.start()[0] + 2.0 * d;
        y[0] = sys.start()[1];
    });
    let v = violation(&sys, &s);
    assert_eq!((v.constraint, v.slot), (Constraint::C1, Some(0)));
    assert!(close(v.amount, d));

    // C2: a hop in the middle too long (moving waypoint 40 breaks hop 39 -> 40 first).
    let s = edited(&base, |(x, ..)| x[40] += 3.0 * d);
    let v = violation(&sys, &s);
    assert_eq!((v.constraint, v.slot), (Constraint::C2, Some(39)));
    let hop = distance(s.position(39), s.position(40));
    assert!(close(v.amount, hop - d));

    // C3: the last waypoint held at the one before, two full hops from the end.
    let s = edited(&base, |(x, y, ..)| {
        x[n - 1] = x[n - 2];
        y[n - 1] = y[n - 2];
    });
    let v = violation(&sys, &s);
    assert_eq!((v.constraint, v.slot), (Constraint::C3, Some(n - 1)));
    assert!(close(v.amount, d), "{} vs {d}", v.amount);

    // C5: Alice's average power above Pa_bar (every slot within the peak).
    let s = edited(&base, |(_, _, pa, ..)| {
        pa.iter_mut().for_each(|p| *p = 1.1 * b.pa_bar())
    });
    let v = violation(&sys, &s);
    assert_eq!((v.constraint, v.slot), (Constraint::C5, None));
    assert!(close(v.amount, 0.1 * b.pa_bar()));

    // C6: one slot above the peak, compensated elsewhere so C5 holds.
    let s = edited(&base, |(_, _, pa, ..)| {
        pa[10] = b.pa_hat() * 1.5;
        pa[11..22].iter_mut().for_each(|p| *p = 0.0); // keeps the mean at Pa_bar
    });
    let v = violation(&sys, &s);
    assert_eq!((v.constraint, v.slot), (Constraint::C6, Some(10)));
    assert!(close(v.amount, 0.5 * b.pa_hat()));

    // C7 for Bob.
    let s = edited(&base, |(_, _, _, pb, _)| {
        pb.iter_mut().for_each(|p| *p = 1.2 * b.pb_bar())
    });
    let v = violation(&sys, &s);
    assert_eq!((v.constraint, v.slot), (Constraint::C7, None));
    assert!(close(v.amount, 0.2 * b.pb_bar()));
}
