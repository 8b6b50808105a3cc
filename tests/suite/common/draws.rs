//! Draws and comparisons shared by the model tests: the relative difference,
//! dB, CN(0, 1) and Rician draws, random links of the pinned box, and the
//! default quadrature rule next to the FINE one.

use num_complex::Complex64;
use rand::prelude::*;
use rand_distr::StandardNormal;
use uavsec::model::SlotLink;
use uavsec::model::fading::{GainRule, RuleLayout};

/// |a - b| / max(|a|, |b|), 0 when a == b (also for two zeros or infinities).
pub fn rel(a: f64, b: f64) -> f64 {
    if a == b {
        0.0
    } else {
        (a - b).abs() / a.abs().max(b.abs())
    }
}

/// dB to linear.
pub fn db(x: f64) -> f64 {
    10f64.powf(x / 10.0)
}

/// One CN(0, 1) draw.
pub fn cn(rng: &mut impl Rng) -> Complex64 {
    let (re, im): (f64, f64) = (rng.sample(StandardNormal), rng.sample(StandardNormal));
    Complex64::new(re, im) * std::f64::consts::FRAC_1_SQRT_2
}

/// h / sqrt(gain) = sqrt(K/(K+1)) e^{j theta} + sqrt(1/(K+1)) w, theta uniform
/// (docs/impairments.md section 3; K = +inf is the unit phasor, with no draw of w).
pub fn rician_coefficient(rng: &mut impl Rng, k: f64) -> Complex64 {
    let los = Complex64::from_polar(1.0, std::f64::consts::TAU * rng.random::<f64>());
    if k == f64::INFINITY {
        return los;
    }
    los * (k / (k + 1.0)).sqrt() + cn(rng) * (1.0 / (k + 1.0)).sqrt()
}

/// Random link with Pa = 1, gains h_ab then h_ae log-uniform over the pinned
/// box [1e-12, 1e15], Pb log-uniform over [10^log10_pb_min, 1], alpha uniform.
pub fn random_link(rng: &mut impl Rng, log10_pb_min: f64) -> SlotLink {
    let mut lu = |lo: f64, hi: f64| 10f64.powf(lo + (hi - lo) * rng.random::<f64>());
    let (h_ab, h_ae) = (lu(-12.0, 15.0), lu(-12.0, 15.0));
    SlotLink::new(1.0, lu(log10_pb_min, 0.0), rng.random(), h_ab, h_ae).unwrap()
}

/// The default Rician rule at K (linear) and the FINE one to judge it by.
pub fn default_and_fine(k: f64) -> (GainRule, GainRule) {
    (
        GainRule::rician(k).unwrap(),
        GainRule::rician_with_layout(k, RuleLayout::FINE).unwrap(),
    )
}

/// The linear K-factor of a Rician rule (+inf for LoS; panics for another law).
pub fn rule_k(rule: &uavsec::model::fading::GainRule) -> f64 {
    match rule.spec() {
        uavsec::model::fading::FadingSpec::Rician(r) => r.k(),
        uavsec::model::fading::FadingSpec::Los => f64::INFINITY,
        other => panic!("not a Rician rule: {other:?}"),
    }
}
