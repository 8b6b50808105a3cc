//! Instantaneous SINRs under block fading of the three air-to-ground links
//! with fixed-gain forwarding, and the per-slot ergodic rates by any law's
//! [`GainRule`] (docs/impairments.md sections 3-4).

use super::GainRule;
use crate::model::impairments::sinr_bob_residual;
use crate::model::link::{SlotLink, secrecy_rate_from_sinr};

/// a c x / ((1-a) c x q + 1): the common form of both SINRs (docs/impairments.md eq. (R1)).
pub(crate) fn sinr_form(a: f64, c: f64, x: f64, q: f64) -> f64 {
    a * c * x / ((1.0 - a) * c * x * q + 1.0)
}

/// Instantaneous gamma_B = a Pa|h2|^2 / ((1-a) Pa|h2|^2 (1 + rho Pb|h1|^2)/(Pb h_ab + 1) + 1),
/// x1 = |h1|^2/h_ab, x2 = |h2|^2/h_ab (docs/impairments.md eq. (R2)).
pub fn sinr_bob_fading(l: &SlotLink, rho: f64, x1: f64, x2: f64) -> f64 {
    let g2 = l.pb * l.h_ab;
    sinr_form(
        l.alpha,
        l.pa * l.h_ab,
        x2,
        (1.0 + rho * g2 * x1) / (g2 + 1.0),
    )
}

/// Instantaneous gamma_E = a Pa|h3|^2 / ((1-a) Pa|h3|^2 (Pb|h1|^2 + 1)/(Pb h_ab + 1) + 1),
/// x1 = |h1|^2/h_ab, x3 = |h3|^2/h_ae (docs/impairments.md eq. (R3)).
pub fn sinr_eve_fading(l: &SlotLink, x1: f64, x3: f64) -> f64 {
    let g2 = l.pb * l.h_ab;
    sinr_form(l.alpha, l.pa * l.h_ae, x3, (1.0 + g2 * x1) / (g2 + 1.0))
}

/// E ln(1 + a c X / ((1-a) c X q(Y) + 1)), q(Y) = (1 + b Y)/(g2 + 1), X, Y i.i.d. by `rule`.
fn ergodic_ln(rule: &GainRule, a: f64, c: f64, b: f64, g2: f64) -> f64 {
    let (x, w) = rule.nodes();
    // Nodes are in descending weight: terms with w_x w_y < 1e-17 are dropped
    // (at most ~2e4 of them, each below 1e-17 times max ln(1+gamma)).
    let inner = |q: f64, cut: f64| -> f64 {
        x.iter()
            .zip(w)
            .take_while(|&(_, &wi)| wi >= cut)
            .map(|(&xi, &wi)| wi * ln_one_plus_sinr(a * c * xi, (1.0 - a) * c * xi * q))
            .sum()
    };
    if b == 0.0 {
        return inner(1.0 / (g2 + 1.0), 0.0);
    }
    x.iter()
        .zip(w)
        .map(|(&y, &wy)| wy * inner((1.0 + b * y) / (g2 + 1.0), 1e-17 / wy))
        .sum()
}

/// ln(1 + s / (i + 1)) = ln((i + 1 + s) / (i + 1)); ln of the ratio (cheaper)
/// unless the SINR is below 1e-3, where ln_1p keeps the relative accuracy.
#[inline]
pub(crate) fn ln_one_plus_sinr(s: f64, i: f64) -> f64 {
    let den = i + 1.0;
    if s > 1e-3 * den {
        ((den + s) / den).ln()
    } else {
        (s / den).ln_1p()
    }
}

/// E log2(1 + gamma_B) and E log2(1 + gamma_E) of one slot (bit/s/Hz without the 1/2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ErgodicRates {
    pub bob: f64,
    pub eve: f64,
}

/// The slot's ergodic log-rates under the rule's fading, residual rho (docs/impairments.md eq. (R5)).
pub fn ergodic_rates(rule: &GainRule, l: &SlotLink, rho: f64) -> ErgodicRates {
    let ln2 = std::f64::consts::LN_2;
    if rule.is_los() {
        return ErgodicRates {
            bob: sinr_bob_residual(l, rho).ln_1p() / ln2,
            eve: l.sinr_eve().ln_1p() / ln2,
        };
    }
    let g2 = l.pb * l.h_ab;
    ErgodicRates {
        bob: ergodic_ln(rule, l.alpha, l.pa * l.h_ab, rho * g2, g2) / ln2,
        eve: ergodic_ln(rule, l.alpha, l.pa * l.h_ae, g2, g2) / ln2,
    }
}

/// R[n] = 0.5 [E log2(1+gamma_B) - E log2(1+gamma_E)]^+ (docs/impairments.md eq. (R5));
/// the LoS rule gives the closed form `secrecy_rate_from_sinr(gamma_B(rho), gamma_E)`.
pub fn ergodic_secrecy_rate(rule: &GainRule, l: &SlotLink, rho: f64) -> f64 {
    if rule.is_los() {
        return secrecy_rate_from_sinr(sinr_bob_residual(l, rho), l.sinr_eve());
    }
    let r = ergodic_rates(rule, l, rho);
    (0.5 * (r.bob - r.eve)).max(0.0)
}
