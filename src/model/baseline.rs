//! The paper's "best effort" baseline trajectory (section "Numerical results";
//! model.md "Mobility and the baseline trajectory").
//!
//! The path is the polyline w_i -> M -> w_f flown at full speed from both ends:
//! waypoint n (1-based) sits at arc length n d_max from w_i while that is on the
//! first leg, at arc length (N + 1 - n) d_max from w_f while that is on the
//! second leg, and at M otherwise (hovering). M is the point above Bob when
//! |w_i - B| + |B - w_f| <= (N + 1) d_max; otherwise it is the midway turn on the
//! segment w_i -> B for which the polyline is exactly (N + 1) d_max long, so
//! w_f is reached at the end. At the minimum time M = w_i: the straight line.

use super::system::{Point, System, distance};

/// Which shape the baseline takes for the given mission time.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BaselineShape {
    /// Some waypoint is exactly above Bob (fly, hover, fly).
    Hover,
    /// The path goes through the point above Bob, but no waypoint lands on it.
    CornerCut,
    /// Not enough time to reach the point above Bob: turn midway.
    MidpointTurn,
}

fn lerp(a: Point, b: Point, t: f64) -> Point {
    [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])]
}

/// Point at arc length `s` from `a` towards `b` (clamped to the segment).
fn along(a: Point, b: Point, s: f64) -> Point {
    let l = distance(a, b);
    if l <= 0.0 {
        a
    } else {
        lerp(a, b, (s / l).clamp(0.0, 1.0))
    }
}

/// The turn point M of the baseline (see module docs).
pub(crate) fn baseline_turn_point(sys: &System) -> Point {
    let bob = sys.bob;
    let total = (sys.slots as f64 + 1.0) * sys.max_step();
    let d1 = distance(sys.start, bob);
    if d1 + distance(bob, sys.end) <= total {
        return bob;
    }
    // f(L) = L + |w_i + L u - w_f| is non-decreasing in L; f(0) = |w_i - w_f| <= total.
    let f = |l: f64| l + distance(along(sys.start, bob, l), sys.end);
    let (mut lo, mut hi) = (0.0, d1);
    if f(lo) >= total {
        return sys.start;
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if f(mid) <= total {
            lo = mid;
        } else {
            hi = mid;
        }
        if hi - lo <= 1e-13 * d1.max(1.0) {
            break;
        }
    }
    along(sys.start, bob, lo)
}

/// The baseline trajectory w[1..N] (0-based in the returned vector).
pub fn baseline_trajectory(sys: &System) -> Vec<Point> {
    let n = sys.slots;
    let d = sys.max_step();
    let m = baseline_turn_point(sys);
    let d1 = distance(sys.start, m);
    let d2 = distance(m, sys.end);
    (1..=n)
        .map(|k| {
            let from_start = k as f64 * d;
            let to_end = (n + 1 - k) as f64 * d;
            if from_start < d1 {
                along(sys.start, m, from_start)
            } else if to_end < d2 {
                along(sys.end, m, to_end)
            } else {
                m
            }
        })
        .collect()
}

/// Which shape the baseline has: Hover iff some integer j has j d >= D1 and
/// (N + 1 - j) d >= D2, with D1, D2 the distances via the point above Bob.
pub fn baseline_shape(sys: &System) -> BaselineShape {
    let d = sys.max_step();
    let d1 = distance(sys.start, sys.bob);
    let d2 = distance(sys.bob, sys.end);
    let total = (sys.slots as f64 + 1.0) * d;
    if d1 + d2 > total {
        return BaselineShape::MidpointTurn;
    }
    // The hover waypoint j must be a real one (1 <= j <= N), so at least one
    // hop on each side even when the start or end is above Bob.
    let k1 = (d1 / d).ceil().max(1.0);
    let k2 = (d2 / d).ceil().max(1.0);
    if k1 + k2 <= sys.slots as f64 + 1.0 {
        BaselineShape::Hover
    } else {
        BaselineShape::CornerCut
    }
}
