//! Short packets under fading, one fading state per packet: Bob's mean block
//! error and Eve's average information leakage at fixed rates, by quadrature
//! over the gain laws (docs/fbl.md section 6). The integrands are smoothed
//! steps in the gain (width ~ 1/sqrt(n)); every integral is split at the
//! step's centre (where C(g) equals the rate) and graded geometrically
//! towards it, so the rule resolves any blocklength.

use super::fading::{GainRule, sinr_bob_fading, sinr_eve_fading};
use super::fbl::{block_error_at, leakage_at};
use super::joint_eve_fading::JointEve;
use super::link::SlotLink;
use super::quadrature::gauss_legendre;

/// Outer tensor nodes of weight below this are dropped (integrands are in [0, 1]).
const OUTER_WEIGHT_CUT: f64 = 1e-12;
/// Gauss-Legendre order of the graded sub-panels of the exponential law.
const EXP_ORDER: usize = 6;
/// Halvings of the graded sub-panels towards a step (the last sub-panel is
/// 2^-16 of the distance to the step: below any width 1/sqrt(n) matters at).
const HALVINGS: usize = 16;

/// The SINR at which C(g) = rate: g* = 2^rate - 1 (the step's centre).
pub fn step_sinr(rate: f64) -> f64 {
    rate.exp2() - 1.0
}

/// x with a c x / ((1-a) c x q + 1) = g (the common SINR form, docs/impairments.md
/// (R1)), or +inf when that SINR never reaches g; 0 when g <= 0.
pub fn sinr_form_inverse(a: f64, c: f64, q: f64, g: f64) -> f64 {
    if g <= 0.0 {
        return 0.0;
    }
    let den = c * (a - g * (1.0 - a) * q);
    if den > 0.0 { g / den } else { f64::INFINITY }
}

/// E[phi(X)] by `rule`, split at `cut` (graded towards it on both sides).
pub fn expect_split(rule: &GainRule, cut: f64, phi: impl Fn(f64) -> f64) -> f64 {
    if rule.is_los() {
        return phi(1.0);
    }
    if cut > 0.0 && cut.is_finite() {
        rule.expect_between(0.0, cut, &phi) + rule.expect_between(cut, f64::INFINITY, &phi)
    } else {
        rule.expect_between(0.0, f64::INFINITY, &phi)
    }
}

/// E over the rule's X of `inner(x)` by its nodes of weight >= OUTER_WEIGHT_CUT
/// (renormalised; nodes are in descending weight).
fn expect_outer(rule: &GainRule, inner: impl Fn(f64) -> f64) -> f64 {
    let (x, w) = rule.nodes();
    let (mut sum, mut mass) = (0.0, 0.0);
    for (&xi, &wi) in x
        .iter()
        .zip(w)
        .take_while(|&(_, &wi)| wi >= OUTER_WEIGHT_CUT)
    {
        sum += wi * inner(xi);
        mass += wi;
    }
    sum / mass
}

/// E over two independent X of the rule of `phi(x1, x3)` by the tensor
/// nodes whose weight product is >= OUTER_WEIGHT_CUT (renormalised).
fn expect_pairs(rule: &GainRule, phi: impl Fn(f64, f64) -> f64) -> f64 {
    let (x, w) = rule.nodes();
    let (mut sum, mut mass) = (0.0, 0.0);
    for (&x1, &w1) in x.iter().zip(w) {
        for (&x3, &w3) in x
            .iter()
            .zip(w)
            .take_while(|&(_, &w3)| w1 * w3 >= OUTER_WEIGHT_CUT)
        {
            sum += w1 * w3 * phi(x1, x3);
            mass += w1 * w3;
        }
    }
    sum / mass
}

/// Bob's mean block error at codeword rate `r_b` under the fading of x2 (by
/// `rule`, split at the step) and of x1 when the residual `rho` > 0 (by the
/// nodes of `outer`, the same law), one state per packet (F4, (R2)).
pub fn mean_block_error_fading(
    rule: &GainRule,
    outer: &GainRule,
    l: &SlotLink,
    rho: f64,
    r_b: f64,
    n: f64,
) -> f64 {
    let g2 = l.pb * l.h_ab;
    let g_star = step_sinr(r_b);
    let over_x2 = |x1: f64| {
        let q = (1.0 + rho * g2 * x1) / (g2 + 1.0);
        let cut = sinr_form_inverse(l.alpha, l.pa * l.h_ab, q, g_star);
        expect_split(rule, cut, |x2| {
            block_error_at(sinr_bob_fading(l, rho, x1, x2), r_b, n)
        })
    };
    if rho > 0.0 && !rule.is_los() {
        expect_outer(outer, over_x2)
    } else {
        over_x2(1.0)
    }
}

/// The paper's Eve's average information leakage at redundancy rate `r_e`
/// under the fading of x3 (by `rule`, split at the step) and x1 (by the nodes
/// of `outer`, the same law), one state per packet (F5, (R3)).
pub fn mean_leakage_fading(
    rule: &GainRule,
    outer: &GainRule,
    l: &SlotLink,
    r_e: f64,
    n: f64,
) -> f64 {
    let g2 = l.pb * l.h_ab;
    let g_star = step_sinr(r_e);
    let over_x3 = |x1: f64| {
        let q = (1.0 + g2 * x1) / (g2 + 1.0);
        let cut = sinr_form_inverse(l.alpha, l.pa * l.h_ae, q, g_star);
        expect_split(rule, cut, |x3| {
            leakage_at(sinr_eve_fading(l, x1, x3), r_e, n)
        })
    };
    if rule.is_los() {
        over_x3(1.0)
    } else {
        expect_outer(outer, over_x3)
    }
}

/// u with gamma_J(u) = g for the joint Eve `j` (gamma_J increases in u), or
/// +inf when she never reaches g; 0 when she reaches it at u = 0.
fn joint_step_u(j: &JointEve, g: f64) -> f64 {
    let den = j.a - g * j.c;
    if den <= 0.0 {
        return f64::INFINITY;
    }
    (g * j.d / den - 1.0).max(0.0)
}

/// E over u ~ Exp(mean `mu`) of phi(u), in q = e^{-u/mu} (uniform on (0, 1]),
/// split at the step `u_cut` and graded towards it (and towards q = 0, where
/// u runs off to infinity, when the step is beyond every representable q).
pub fn expect_exponential_split(mu: f64, u_cut: f64, phi: impl Fn(f64) -> f64) -> f64 {
    if mu <= 0.0 {
        return phi(0.0);
    }
    let (x, w) = gauss_legendre(EXP_ORDER);
    let u_of = |q: f64| -mu * q.ln();
    let panel = |lo: f64, hi: f64| -> f64 {
        let half = 0.5 * (hi - lo);
        x.iter()
            .zip(&w)
            .map(|(&xi, &wi)| half * wi * phi(u_of(lo + half * (xi + 1.0))))
            .sum()
    };
    // Sub-panels from `from` halving the distance to `to`.
    let graded = |from: f64, to: f64| -> f64 {
        let (mut a, mut s) = (from, 0.0);
        for _ in 0..HALVINGS {
            let b = 0.5 * (a + to);
            s += panel(a.min(b), a.max(b));
            a = b;
        }
        s + panel(a.min(to), a.max(to))
    };
    let q_cut = (-u_cut.max(0.0) / mu).exp();
    // Below MIN_POSITIVE the cut's panels would round nodes to q = 0 (u = inf);
    // the mass beyond such a step is below 1e-300.
    if !(f64::MIN_POSITIVE..1.0).contains(&q_cut) {
        return graded(1.0, 0.0);
    }
    // Below the cut, also graded towards q = 0 (u -> inf, where the integrand
    // approaches its limit like 1 / ln(1/q): not polynomial-like).
    let mid = 0.5 * q_cut;
    graded(1.0, q_cut) + graded(mid, q_cut) + graded(mid, 0.0)
}

/// The joint Eve's average information leakage at redundancy rate `r_e`:
/// over the Rayleigh G2G gain u = Pb |g_be|^2 (mean Pb `mean_g`) and, under
/// Rician fading, over x1 and x3; one state per packet (F5, docs/joint-eve.md).
pub fn mean_leakage_joint(
    rule: Option<&GainRule>,
    l: &SlotLink,
    mean_g: f64,
    r_e: f64,
    n: f64,
) -> f64 {
    let g_star = step_sinr(r_e);
    let over_u = |j: JointEve| {
        let cut = joint_step_u(&j, g_star);
        expect_exponential_split(j.mu, cut, |u| leakage_at(j.sinr(u), r_e, n))
    };
    match rule {
        Some(r) if !r.is_los() => {
            expect_pairs(r, |x1, x3| over_u(JointEve::with_fading(l, mean_g, x1, x3)))
        }
        _ => over_u(JointEve::new(l, mean_g)),
    }
}
