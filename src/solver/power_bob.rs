//! Sub-problem (P3): Bob's AN power, exactly (paper eq. (20), root clipped to
//! [0, Pb_hat] as model.md notes).
//!
//! Only Bob's term depends on Pb. Per slot, with x = Pb and g1 = Pa h_ab,
//! 1 + gamma_B = (A + B x) / (C + D x), A = 1 + g1, B = h (1 + a g1),
//! C = 1 + (1 - a) g1, D = h, which is concave in x since
//! K = BC - AD = h a (1 - a) g1^2 >= 0. The KKT condition K / ((A+Bx)(C+Dx)) = mu
//! is the quadratic BD x^2 + (AD + BC) x + AC - K/mu = 0; mu is found by bisection
//! on the average-power constraint C7.

use super::multiplier::{Allocation, BracketFailure, allocate_average_power, kkt_root};
use crate::model::{Schedule, System};

/// Coefficients (A, B, C, D) of 1 + gamma_B = (A + B Pb) / (C + D Pb) in one slot.
pub fn bob_power_coefficients(pa: f64, alpha: f64, h_ab: f64) -> [f64; 4] {
    let g1 = pa * h_ab;
    [
        1.0 + g1,
        h_ab * (1.0 + alpha * g1),
        1.0 + (1.0 - alpha) * g1,
        h_ab,
    ]
}

/// d/dPb ln(1 + gamma_B) = K / ((A + B x)(C + D x)).
pub fn bob_marginal_rate(c: [f64; 4], x: f64) -> f64 {
    let [a, b, cc, d] = c;
    (b * cc - a * d) / ((a + b * x) * (cc + d * x))
}

/// The unclipped KKT response of one slot to the multiplier mu.
fn bob_response(c: [f64; 4], mu: f64) -> f64 {
    let [a, b, cc, d] = c;
    let k = b * cc - a * d;
    if k <= 0.0 {
        return 0.0; // Pb has no effect in this slot (alpha = 0 or 1, or Pa = 0).
    }
    if mu <= 0.0 {
        return f64::INFINITY;
    }
    kkt_root(b * d, a * d + b * cc, a * cc - k / mu)
}

/// Solve (P3) for the schedule's trajectory, Pa and alpha.
pub fn optimize_bob_power(sys: &System, sched: &Schedule) -> Result<Allocation, BracketFailure> {
    let coef: Vec<[f64; 4]> = (0..sched.len())
        .map(|n| {
            let l = sched.link(sys, n);
            bob_power_coefficients(l.pa, l.alpha, l.h_ab)
        })
        .collect();
    let b = sys.budget;
    let mu_max = coef
        .iter()
        .map(|&c| bob_marginal_rate(c, 0.0))
        .fold(0.0, f64::max);
    allocate_average_power(sched.len(), b.pb_bar, b.pb_hat, mu_max, |n, mu| {
        bob_response(coef[n], mu)
    })
}
