//! Bob with LS-estimated AN cancellation under Rician block fading
//! (docs/impairments.md section 2b): per block, given its gains, the SINR the
//! regression of the cancelled samples measures is (I6) with the block's
//! perfect-cancellation SINR, `gamma_LS = gamma_0 (L-1)/(L + gamma_0)`,
//! `gamma_0 = a g1 x2 / ((1-a) g1 x2/(g2+1) + 1)`; it depends on the Alice -> Bob
//! gain `x2` only, so its ergodic values are 1-D expectations over the rule.

use super::SlotLink;
use super::fading::{GainRule, ln_one_plus_sinr};
use std::f64::consts::LN_2;

/// Signal and interference-plus-noise of gamma_LS at Alice -> Bob gain `x2` and
/// block length `len` >= 1: gamma_LS = s / i with
/// `s = a g1 x2 (L-1)`, `i = L (1 + (1-a) g1 x2/(g2+1)) + a g1 x2`
/// (docs/impairments.md eq. (I9)); `s = 0` at L = 1 (the sample is absorbed).
fn ls_parts(l: &SlotLink, x2: f64, len: f64) -> (f64, f64) {
    let g1x = l.pa * l.h_ab * x2;
    let q = 1.0 / (l.pb * l.h_ab + 1.0);
    let sig = l.alpha * g1x;
    (
        sig * (len - 1.0),
        len * (1.0 + (1.0 - l.alpha) * g1x * q) + sig,
    )
}

/// gamma_LS of one block with Alice -> Bob gain `x2` and `len` symbols (eq. (I9)).
pub fn sinr_bob_ls_fading(l: &SlotLink, x2: f64, len: f64) -> f64 {
    let (s, i) = ls_parts(l, x2, len);
    s / i
}

/// Bob's ergodic values with LS-estimated cancellation, blocks of `len` symbols.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LsErgodic {
    /// E gamma_LS.
    pub sinr: f64,
    /// E log2(1 + gamma_LS) (bit/s/Hz without the 1/2).
    pub rate: f64,
    /// E [1 / (1 + gamma_LS)]: the mean per-symbol MSE of the block's LMMSE
    /// combiner on the cancelled samples (docs/statistics.md, eq. (I10)).
    pub mse: f64,
}

/// E gamma_LS, E log2(1 + gamma_LS), E 1/(1 + gamma_LS) over the rule's x2
/// (docs/impairments.md eq. (I9)); the LoS rule gives (I6) at L bit for bit in
/// the SINR.
pub fn ergodic_bob_ls(rule: &GainRule, l: &SlotLink, len: f64) -> LsErgodic {
    let (mut sinr, mut rate, mut mse) = (0.0, 0.0, 0.0);
    let (x, w) = rule.nodes();
    for (&xi, &wi) in x.iter().zip(w) {
        let (s, i) = ls_parts(l, xi, len);
        sinr += wi * (s / i);
        rate += wi * ln_one_plus_sinr(s, i - 1.0);
        mse += wi * (i / (i + s));
    }
    LsErgodic {
        sinr,
        rate: rate / LN_2,
        mse,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::impairments::{LsBlock, sinr_bob_ls};
    use crate::model::{Schedule, System, baseline_trajectory};
    use crate::scenario::Scenario;

    fn link() -> SlotLink {
        let sys: System = Scenario::paper().system().unwrap();
        let traj = baseline_trajectory(&sys);
        Schedule::constant(&traj, sys.budget.pa_bar, sys.budget.pb_bar, 0.6).link(&sys, 40)
    }

    /// At x2 = 1 the block form is (I6) (to rounding), and the LoS rule gives it.
    #[test]
    fn unit_gain_is_eq_i6() {
        let l = link();
        for len in [2u64, 3, 10, 100, 1000] {
            let a = sinr_bob_ls_fading(&l, 1.0, len as f64);
            let b = sinr_bob_ls(&l, LsBlock::new(len).unwrap());
            assert!((a - b).abs() <= 1e-13 * b, "{len}: {a} vs {b}");
            let e = ergodic_bob_ls(&GainRule::rician(f64::INFINITY).unwrap(), &l, len as f64);
            assert!((e.sinr - b).abs() <= 1e-13 * b);
            assert!((e.mse - 1.0 / (1.0 + b)).abs() <= 1e-13);
            assert!((e.rate - (1.0 + b).log2()).abs() <= 1e-13);
        }
        assert_eq!(sinr_bob_ls_fading(&l, 0.7, 1.0), 0.0);
    }
}
