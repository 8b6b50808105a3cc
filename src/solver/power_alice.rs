//! Sub-problem (P2): Alice's power by one SCA step (paper eqs. (14)-(16)).
//!
//! Per slot the rate ln(1+gamma_B) - ln(1+gamma_E) is concave minus concave in
//! x = Pa. The Eve term ln(1+gamma_E) = ln(1 + x h_e) - ln(1 + (1-a) x h_e) is
//! replaced by its tangent at the current Pa0 (an over-estimate, so the
//! surrogate is a global lower bound, tight at Pa0). The Bob term is
//! ln(A + B x) - ln(A + D x), A = 1 + g2, B = h (1 + a g2), D = (1 - a) h,
//! with A(B - D) = A a h (1 + g2) >= 0. The surrogate is concave and separable;
//! its KKT condition A(B - D)/((A+Bx)(A+Dx)) = A_n + mu is a quadratic per slot,
//! and mu (the multiplier of C5) is found by bisection.

use super::multiplier::{Allocation, BracketFailure, allocate_average_power, kkt_root};
use crate::model::eve::{EveModel, Nominal};
use crate::model::{Schedule, SlotLink, System};

/// Slope of the Eve term d/dPa ln(1 + gamma_E) at `pa` (the paper's A_n).
pub fn eve_term_slope(pa: f64, alpha: f64, h_ae: f64) -> f64 {
    h_ae / (1.0 + pa * h_ae) - (1.0 - alpha) * h_ae / (1.0 + (1.0 - alpha) * pa * h_ae)
}

/// Coefficients (A, B, D) of 1 + gamma_B = (A + B Pa) / (A + D Pa) in one slot.
pub fn alice_power_coefficients(pb: f64, alpha: f64, h_ab: f64) -> [f64; 3] {
    let g2 = pb * h_ab;
    [1.0 + g2, h_ab * (1.0 + alpha * g2), (1.0 - alpha) * h_ab]
}

/// The (P2) surrogate of one slot at `pa`, expanded at `pa0` (nats):
/// ln(1+gamma_B(pa)) - [ln(1+gamma_E(pa0)) + A_n (pa - pa0)].
pub fn alice_power_surrogate(link: &SlotLink, pa0: f64, pa: f64) -> f64 {
    let at = |p: f64| SlotLink { pa: p, ..*link };
    let eve0 = at(pa0).one_plus_sinr_eve().ln();
    at(pa).one_plus_sinr_bob().ln() - eve0 - eve_term_slope(pa0, link.alpha, link.h_ae) * (pa - pa0)
}

fn alice_response(c: [f64; 3], slope: f64, mu: f64) -> f64 {
    let [a, b, d] = c;
    let k = a * (b - d);
    let price = slope + mu;
    if k <= 0.0 {
        return 0.0; // alpha = 0 or no link: Alice's power buys nothing.
    }
    if price <= 0.0 {
        return f64::INFINITY;
    }
    kkt_root(b * d, a * (b + d), a * a - k / price)
}

/// Solve (P2) at the schedule's current Pa (the SCA expansion point), paper's Eve.
pub fn optimize_alice_power(sys: &System, sched: &Schedule) -> Result<Allocation, BracketFailure> {
    optimize_alice_power_against(sys, &Nominal, sched)
}

/// Solve (P2) at the schedule's current Pa with Eve's gains from `eve`.
pub(crate) fn optimize_alice_power_against(
    sys: &System,
    eve: &dyn EveModel,
    sched: &Schedule,
) -> Result<Allocation, BracketFailure> {
    let data: Vec<([f64; 3], f64)> = (0..sched.len())
        .map(|n| {
            let l = eve.slot_link(sched, sys, n);
            (
                alice_power_coefficients(l.pb, l.alpha, l.h_ab),
                eve_term_slope(l.pa, l.alpha, l.h_ae),
            )
        })
        .collect();
    let b = sys.budget;
    // At mu_max every slot's marginal utility at 0, k/a^2 - slope, is <= mu.
    let mu_max = data
        .iter()
        .map(|&([a, bb, d], _)| a * (bb - d) / (a * a))
        .fold(0.0, f64::max);
    allocate_average_power(sched.len(), b.pa_bar, b.pa_hat, mu_max, |n, mu| {
        alice_response(data[n].0, data[n].1, mu)
    })
}
