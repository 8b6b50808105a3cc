//! Sub-problem (P4): the AN split alpha, slot by slot, in closed form.
//!
//! Per slot maximise ln(1 + gamma_B(a)) - ln(1 + gamma_E(a)) over a in [0, 1]
//! with g1 = Pa h_ab, g2 = Pb h_ab, g3 = Pa h_ae. The stationary point is
//! (model.md "Structure of the subproblems", correcting the paper's eq. (24),
//! which misses the +g3 term):
//!
//!   inner = (1+g2)(1+g1+g2)(g3(1+g2) - g1) / (g2 g3),
//!   a* = 1 if inner <= 0, else clip((1+g1+g2)/g1 - sqrt(inner)/g1, 0, 1).

use crate::model::eve::EveModel;
use crate::model::{Schedule, SlotLink, System};

/// The optimal split of one slot (corrected eq. (24)); `None` when alpha has
/// no effect on the rate (Pa = 0 or no link to Bob).
pub fn optimal_alpha(g1: f64, g2: f64, g3: f64) -> Option<f64> {
    if g1 <= 0.0 {
        return None;
    }
    if g2 <= 0.0 {
        // No AN to forward: the rate is ln((1+g1)/(1+g3)) + ln((1+u g3)/(1+u g1)),
        // u = 1 - a, monotone in u with the sign of g3 - g1.
        return Some(if g3 > g1 { 0.0 } else { 1.0 });
    }
    if g3 <= 0.0 {
        return Some(1.0);
    }
    let s = 1.0 + g1 + g2;
    let inner = (1.0 + g2) * s * (g3 * (1.0 + g2) - g1) / (g2 * g3);
    if inner <= 0.0 {
        return Some(1.0);
    }
    Some((s / g1 - inner.sqrt() / g1).clamp(0.0, 1.0))
}

/// Per-slot signed rate ln(1+gamma_B) - ln(1+gamma_E) (nats) at split `a`.
pub fn rate_in_alpha(g1: f64, g2: f64, g3: f64, a: f64) -> f64 {
    let l = SlotLink {
        pa: g1,
        pb: g2,
        alpha: a,
        h_ab: 1.0,
        h_ae: g3 / g1.max(f64::MIN_POSITIVE),
    };
    if g1 <= 0.0 {
        return 0.0;
    }
    l.one_plus_sinr_bob().ln() - l.one_plus_sinr_eve().ln()
}

/// Solve (P4) with Eve's gains from `eve`: the optimal alpha of every slot.
///
/// Two ties are broken so that no slot is shut for good (alpha = 0 makes
/// Alice's power worthless to P2, and Pa = 0 makes alpha worthless to P4):
/// where Pa = 0, alpha has no effect and is chosen optimal for the average
/// power Pa_bar; where the optimum is alpha = 0 (no split gives a positive
/// rate, so the true rate is 0 for every alpha), alpha = 1 is used instead.
pub(crate) fn optimize_alpha_against(
    sys: &System,
    eve: &dyn EveModel,
    sched: &Schedule,
) -> Vec<f64> {
    (0..sched.len())
        .map(|n| {
            let l = eve.slot_link(sched, sys, n);
            let pa = if l.pa > 0.0 { l.pa } else { sys.budget.pa_bar };
            match optimal_alpha(pa * l.h_ab, l.pb * l.h_ab, pa * l.h_ae) {
                Some(a) if a > 0.0 => a,
                Some(_) => 1.0,
                None => sched.alpha[n],
            }
        })
        .collect()
}
