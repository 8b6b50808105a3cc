//! The secrecy outage of a slot under the pinned Rician model: the analytic
//! probability per block and the per-block event of the Monte-Carlo estimate
//! (the fraction of blocks in outage: a binomial channel-draw estimate,
//! unbiased) (docs/impairments.md sections 3-4).

use super::chain::channel::Block;
use crate::model::SlotLink;
use crate::model::fading::GainRule;
use crate::model::rician_outage::{rate_in_outage, secrecy_outage};

/// P(0.5 [log2(1+gamma_B) - log2(1+gamma_E)] < target) per block with Bob's
/// residual rho (docs/impairments.md eq. (R6)); the LoS rule (`is_los`) gives
/// the 0/1 indicator of the closed forms. Ties within
/// [`crate::model::rician_outage::OUTAGE_TIE_BITS`] are not an outage.
pub fn slot_outage_analytic(rule: &GainRule, link: &SlotLink, rho: f64, target: f64) -> f64 {
    secrecy_outage(rule, link, rho, target)
}

/// Bob's and the paper's Eve's SINRs of one block from its coefficients (N0 = 1,
/// Bob keeps the fraction rho of his AN power; docs/impairments.md eqs. (R1)-(R3)):
/// gamma_B = a|h_b|^2 / (|h_b|^2 fwd^2 (1 + rho |k_z|^2) + 1),
/// gamma_E = a|h_e|^2 / (|h_e|^2 fwd^2 (1 + |k_z|^2) + 1), a = sa^2.
pub fn block_sinrs(b: &Block, rho: f64) -> (f64, f64) {
    let a = b.sa * b.sa;
    let f2 = b.fwd * b.fwd;
    let (kz2, hb2, he2) = (b.kz.norm_sqr(), b.hb.norm_sqr(), b.he.norm_sqr());
    let gamma_b = a * hb2 / (hb2 * f2 * (1.0 + rho * kz2) + 1.0);
    let gamma_e = a * he2 / (he2 * f2 * (1.0 + kz2) + 1.0);
    (gamma_b, gamma_e)
}

/// True when the block's secrecy rate is below the target (the event whose
/// probability [`slot_outage_analytic`] gives).
pub fn block_in_outage(b: &Block, rho: f64, target: f64) -> bool {
    let (gamma_b, gamma_e) = block_sinrs(b, rho);
    rate_in_outage(gamma_b, gamma_e, target)
}
