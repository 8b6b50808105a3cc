//! Bob's imperfect AN cancellation: a fixed residual fraction rho of the
//! forwarded AN power, and the least-squares estimated cancellation over a
//! coherence block of L symbols (docs/impairments.md, sections 1-2).

use super::link::{SlotLink, secrecy_rate_from_sinr};

/// 1 + gamma_B(rho), division-free form of docs/impairments.md eq. (I1):
/// gamma_B(rho) = a g1 / ((1-a) g1 (1 + rho g2) / (g2 + 1) + 1).
pub fn one_plus_sinr_bob_residual(l: &SlotLink, rho: f64) -> f64 {
    let g1 = l.pa * l.h_ab;
    let g2 = l.pb * l.h_ab;
    let a = l.alpha;
    // Multiply numerator and denominator of gamma_B(rho) by (g2 + 1).
    let den = (1.0 - a) * g1 * (1.0 + rho * g2) + g2 + 1.0;
    (den + a * g1 * (g2 + 1.0)) / den
}

/// gamma_B(rho) = a g1 (g2 + 1) / ((1-a) g1 (1 + rho g2) + g2 + 1) (docs/impairments.md eq. (I1)).
pub fn sinr_bob_residual(l: &SlotLink, rho: f64) -> f64 {
    let g1 = l.pa * l.h_ab;
    let g2 = l.pb * l.h_ab;
    let a = l.alpha;
    a * g1 * (g2 + 1.0) / ((1.0 - a) * g1 * (1.0 + rho * g2) + g2 + 1.0)
}

/// Secrecy rate 0.5 [log2(1 + gamma_B(rho)) - log2(1 + gamma_E)]^+ with a fixed residual rho.
pub fn secrecy_rate_residual(l: &SlotLink, rho: f64) -> f64 {
    secrecy_rate_from_sinr(sinr_bob_residual(l, rho), l.sinr_eve())
}

/// Powers of the terms in Bob's phase-II sample before cancellation
/// (docs/impairments.md section 2): y = c z + sqrt(a g1) s + m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BobSamplePowers {
    /// |c|^2 = (1-a) g1 g2 / (g2 + 1): the forwarded AN.
    pub an: f64,
    /// a g1: the information symbol.
    pub signal: f64,
    /// (1-a) g1 / (g2 + 1) + 1: Alice's forwarded noise plus Bob's own noise.
    pub noise: f64,
}

impl BobSamplePowers {
    /// The three powers of slot link `l` (N0 = 1).
    pub fn of(l: &SlotLink) -> Self {
        let g1 = l.pa * l.h_ab;
        let g2 = l.pb * l.h_ab;
        let a = l.alpha;
        BobSamplePowers {
            an: (1.0 - a) * g1 * g2 / (g2 + 1.0),
            signal: a * g1,
            noise: (1.0 - a) * g1 / (g2 + 1.0) + 1.0,
        }
    }

    /// sigma^2 = a g1 + (1-a) g1/(g2+1) + 1: everything Bob receives except the AN.
    pub fn non_an(&self) -> f64 {
        self.signal + self.noise
    }
}

/// A coherence block length L >= 2 for LS cancellation (with L = 1 the
/// estimate absorbs the whole sample).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct LsBlock(u64);

impl LsBlock {
    /// The block of `l` symbols, or None when l < 2.
    pub fn new(l: u64) -> Option<Self> {
        (l >= 2).then_some(LsBlock(l))
    }

    /// L as f64.
    pub fn symbols(self) -> f64 {
        self.0 as f64
    }
}

/// E|c_hat - c|^2 = sigma^2 / (L - 1): variance of the LS estimate of the AN
/// coefficient from one block (docs/impairments.md eq. (I3)).
pub fn ls_estimate_error_power(p: &BobSamplePowers, block: LsBlock) -> f64 {
    p.non_an() / (block.symbols() - 1.0)
}

/// E|y_k - c_hat z_k|^2 = sigma^2 (L - 1) / L: power per sample after LS
/// cancellation (docs/impairments.md eq. (I4); the estimate's error is
/// correlated with the sample it is subtracted from).
pub fn ls_residual_sample_power(p: &BobSamplePowers, block: LsBlock) -> f64 {
    let l = block.symbols();
    p.non_an() * (l - 1.0) / l
}

/// E[r_k s_k^*] = sqrt(a g1) (L - 1) / L: the signal amplitude that survives LS
/// cancellation (docs/impairments.md eq. (I5)).
pub fn ls_signal_amplitude(p: &BobSamplePowers, block: LsBlock) -> f64 {
    let l = block.symbols();
    p.signal.sqrt() * (l - 1.0) / l
}

/// gamma_LS = a g1 / ((1-a) g1/(g2+1) + 1 + sigma^2/(L-1)): the SINR that a
/// regression of the cancelled samples on s measures (docs/impairments.md eq. (I6)).
pub fn sinr_bob_ls(l: &SlotLink, block: LsBlock) -> f64 {
    let p = BobSamplePowers::of(l);
    p.signal / (p.noise + ls_estimate_error_power(&p, block))
}

/// Secrecy rate 0.5 [log2(1 + gamma_LS) - log2(1 + gamma_E)]^+ with LS cancellation.
pub fn secrecy_rate_ls(l: &SlotLink, block: LsBlock) -> f64 {
    secrecy_rate_from_sinr(sinr_bob_ls(l, block), l.sinr_eve())
}
