//! The joint Eve: LMMSE combining of her phase-I and phase-II observations.
//!
//! The closed forms (`JointEve`, `exp_e1`) and their derivation live in
//! `model::joint_eve_fading` (pure functions) and are re-exported here.

pub use crate::model::joint_eve_fading::{JointEve, exp_e1};
use num_complex::Complex64;

/// The LMMSE combiner of one block: `w = R^{-1} h` and `gamma_J = h^H w`, from
/// Eve's coefficients `c_s`, `c_z`, `d2 = 1 + |c_n|^2` (`model::joint_eve_fading`) and the
/// phase-I coefficient `v1 = sqrt(Pb) g_be`.
#[inline]
pub fn lmmse_combiner(
    c_s: Complex64,
    c_z: Complex64,
    d2: f64,
    v1: Complex64,
) -> ([Complex64; 2], f64) {
    let t = c_z.conj() * c_s / d2;
    let den = 1.0 + v1.norm_sqr() + c_z.norm_sqr() / d2;
    let w1 = -v1 * t / den;
    let w2 = c_s / d2 - c_z / d2 * t / den;
    let gamma = (c_s.conj() * w2).re.max(0.0);
    ([w1, w2], gamma)
}

/// The analytic ASR against the joint Eve: (1/N) sum_n 0.5 [log2(1 + gamma_B) -
/// E log2(1 + gamma_J)]^+ with the G2G mean gain of `sys` (its eta).
pub fn joint_eve_asr(sys: &crate::model::System, sched: &crate::model::Schedule) -> f64 {
    let mean_g = crate::model::link::g2g_mean_gain(
        sys.gamma0,
        crate::model::distance(sys.bob, sys.eve),
        sys.eta,
    );
    let n = sched.len().max(1) as f64;
    (0..sched.len())
        .map(|k| {
            let l = sched.link(sys, k);
            let rate_j = JointEve::new(&l, mean_g).ergodic_rate();
            (0.5 * (l.one_plus_sinr_bob().log2() - rate_j)).max(0.0)
        })
        .sum::<f64>()
        / n
}
