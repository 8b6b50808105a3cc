//! The baseline trajectory: C1-C3 from the minimum time to 200 s, the point
//! above Bob reached exactly when the time allows, the straight line at T_min.

use crate::common;
use common::system_at;
use uavsec::model::{
    BaselineShape, Schedule, Tolerance, baseline_shape, baseline_trajectory, check_constraints,
    distance,
};
use uavsec::scenario::Scenario;

/// Independent reachability test: an integer j (hops to reach Bob) with
/// j d >= |w_i - B| and (N + 1 - j) d >= |B - w_f|.
fn can_hover(sys: &uavsec::model::System) -> bool {
    let d = sys.max_step();
    let d1 = distance(sys.start(), sys.bob());
    let d2 = distance(sys.bob(), sys.end());
    (1..=sys.slots()).any(|j| j as f64 * d >= d1 && (sys.slots() + 1 - j) as f64 * d >= d2)
}

#[test]
fn baseline_satisfies_mobility_from_minimum_time_to_200s() {
    let t_min = Scenario::paper().minimum_duration();
    let mut t = t_min;
    while t <= 200.0 {
        let sys = system_at(t);
        let traj = baseline_trajectory(&sys);
        assert_eq!(traj.len(), sys.slots());
        let s = Schedule::average_powers_on(&sys, &traj).unwrap();
        check_constraints(&sys, &s, Tolerance { rel: 1e-9 })
            .unwrap_or_else(|v| panic!("T = {t}: {v}"));
        t += 0.25;
    }
}

#[test]
fn reaches_point_above_bob_exactly_when_time_allows() {
    let mut first_hover = None;
    let t_min = Scenario::paper().minimum_duration();
    let mut t = t_min;
    while t <= 200.0 {
        let sys = system_at(t);
        let traj = baseline_trajectory(&sys);
        let over_bob = traj.iter().any(|w| distance(*w, sys.bob()) < 1e-9);
        assert_eq!(over_bob, can_hover(&sys), "T = {t}");
        assert_eq!(
            over_bob,
            baseline_shape(&sys) == BaselineShape::Hover,
            "T = {t}"
        );
        if over_bob && first_hover.is_none() {
            first_hover = Some(t);
        }
        t += 0.01;
    }
    // Table 1: 206.16 m to Bob and back; hovering needs ceil(206.16/d) <= 50: T >= 103.08 s.
    let t0 = first_hover.unwrap();
    assert!((103.0..103.2).contains(&t0), "first hover at {t0}");
}

#[test]
fn minimum_time_gives_the_straight_line_at_full_speed() {
    let t_min = Scenario::paper().minimum_duration();
    assert!((t_min - 400.0 * 100.0 / (101.0 * 4.0)).abs() < 1e-9);
    let sys = system_at(t_min);
    let traj = baseline_trajectory(&sys);
    let d = sys.max_step();
    for (k, w) in traj.iter().enumerate() {
        let want = [50.0, 200.0 - (k + 1) as f64 * d];
        assert!(distance(*w, want) < 1e-9, "slot {k}: {w:?} vs {want:?}");
    }
}

#[test]
fn midpoint_turn_uses_the_whole_time() {
    // Between T_min and the hover threshold the path length is exactly (N + 1) d.
    for t in [99.5, 100.0, 101.0, 102.0] {
        let sys = system_at(t);
        assert_eq!(baseline_shape(&sys), BaselineShape::MidpointTurn);
        let traj = baseline_trajectory(&sys);
        let mut len = distance(sys.start(), traj[0]) + distance(traj[sys.slots() - 1], sys.end());
        for k in 1..sys.slots() {
            len += distance(traj[k - 1], traj[k]);
        }
        let full = (sys.slots() + 1) as f64 * sys.max_step();
        // Chords cut the corner by at most one hop's worth.
        assert!(
            len <= full * (1.0 + 1e-12) && len >= full - sys.max_step(),
            "T = {t}: {len} vs {full}"
        );
    }
}
