//! Eve away from her nominal position: at a known true position, and the
//! worst case over a horizontal disk of radius r around the nominal position
//! (docs/robust-eve.md).

use super::link::{SlotLink, distance_sq, g2g_mean_gain, los_gain};
use super::schedule::Schedule;
use super::system::{Point, System, distance};

/// The slot link with Alice-Eve gain h_ae at Eve's true position `eve`
/// (docs/robust-eve.md section 1); `eve = sys.eve` gives `SlotLink::at`.
pub fn link_with_eve_at(
    sys: &System,
    w: Point,
    pa: f64,
    pb: f64,
    alpha: f64,
    eve: Point,
) -> SlotLink {
    SlotLink {
        pa,
        pb,
        alpha,
        h_ab: los_gain(sys.gamma0, distance_sq(w, sys.bob, sys.height)),
        h_ae: los_gain(sys.gamma0, distance_sq(w, eve, sys.height)),
    }
}

/// Mean G2G gain gamma0 / d_be^eta with Eve at her true position `eve`.
pub fn g2g_mean_gain_at(sys: &System, eve: Point) -> f64 {
    g2g_mean_gain(sys.gamma0, distance(sys.bob, eve), sys.eta)
}

/// Per-slot secrecy rates of a schedule with Eve at `eve` (eq. (11) with h_ae there).
pub fn secrecy_rates_with_eve_at(s: &Schedule, sys: &System, eve: Point) -> Vec<f64> {
    (0..s.len())
        .map(|n| {
            link_with_eve_at(sys, s.position(n), s.pa[n], s.pb[n], s.alpha[n], eve).secrecy_rate()
        })
        .collect()
}

/// f(w) = max(||w - e|| - r, 0)^2: squared horizontal distance from the UAV to
/// the disk's nearest point (docs/robust-eve.md eq. (E1)); r = 0 gives ||w - e||^2 exactly.
pub fn disk_distance_sq(w: Point, e: Point, r: f64) -> f64 {
    if r == 0.0 {
        let dx = w[0] - e[0];
        let dy = w[1] - e[1];
        return dx * dx + dy * dy;
    }
    let d = (distance(w, e) - r).max(0.0);
    d * d
}

/// grad f(w) = 2 (||w-e|| - r)^+ (w - e) / ||w - e|| (0 inside the disk and at w = e).
pub fn disk_distance_sq_gradient(w: Point, e: Point, r: f64) -> Point {
    let d = distance(w, e);
    if d <= r || d == 0.0 {
        return [0.0, 0.0];
    }
    let k = 2.0 * (d - r) / d;
    [k * (w[0] - e[0]), k * (w[1] - e[1])]
}

/// Tangent of the convex f at w0 evaluated at w: f(w0) + grad f(w0) . (w - w0),
/// a global under-estimator of f (docs/robust-eve.md eq. (E3)).
pub fn disk_distance_sq_tangent(w: Point, w0: Point, e: Point, r: f64) -> f64 {
    let g = disk_distance_sq_gradient(w0, e, r);
    disk_distance_sq(w0, e, r) + g[0] * (w[0] - w0[0]) + g[1] * (w[1] - w0[1])
}

/// The worst-case point of the disk for a UAV at w: the point nearest to w
/// (the point under the UAV when w is inside the disk).
pub fn worst_case_eve_position(w: Point, e: Point, r: f64) -> Point {
    let d = distance(w, e);
    if d <= r {
        return w;
    }
    let t = r / d;
    [e[0] + t * (w[0] - e[0]), e[1] + t * (w[1] - e[1])]
}

/// h_ae,wc = gamma0 / (max(||w - e|| - r, 0)^2 + H^2) (docs/robust-eve.md eq. (E2)).
pub fn worst_case_eve_gain(sys: &System, w: Point, r: f64) -> f64 {
    los_gain(
        sys.gamma0,
        disk_distance_sq(w, sys.eve, r) + sys.height * sys.height,
    )
}

/// The slot link against the worst-case Eve of the disk of radius r.
pub fn worst_case_link(sys: &System, w: Point, pa: f64, pb: f64, alpha: f64, r: f64) -> SlotLink {
    if r == 0.0 {
        return SlotLink::at(sys, w, pa, pb, alpha);
    }
    SlotLink {
        h_ae: worst_case_eve_gain(sys, w, r),
        ..SlotLink::at(sys, w, pa, pb, alpha)
    }
}

/// Worst-case per-slot secrecy rates of a schedule over the disk of radius r.
pub fn worst_case_secrecy_rates(s: &Schedule, sys: &System, r: f64) -> Vec<f64> {
    (0..s.len())
        .map(|n| {
            worst_case_link(sys, s.position(n), s.pa[n], s.pb[n], s.alpha[n], r).secrecy_rate()
        })
        .collect()
}

/// Worst-case ASR (1/N) sum_n R_wc[n]; r = 0 is `Schedule::asr` bit for bit.
pub fn worst_case_asr(s: &Schedule, sys: &System, r: f64) -> f64 {
    if s.is_empty() {
        return 0.0;
    }
    worst_case_secrecy_rates(s, sys, r).iter().sum::<f64>() / s.len() as f64
}
