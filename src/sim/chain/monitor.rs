//! The monitor modules: O(1)-memory accumulators of one work item (one batch of
//! one slot), merged by the reduction in index order (docs/statistics.md).

use crate::sim::estimators::{RegressionAcc, digamma};
use crate::sim::monitors::State;
use num_complex::Complex64;
use std::f64::consts::LN_2;

/// Regression SINR monitor of one receiver (estimator: `RegressionAcc::sinr`).
///
/// Over a channel constant for the slot (`Channel::SLOT_CONSTANT`), the sums pool
/// the whole batch (and the slot, for the exact least-squares test). Otherwise the
/// coefficient may change every coherence block: each block of >= 3 symbols gives
/// its own unbiased estimate, and the batch estimate is their symbol-weighted mean
/// (unbiased: the weights are fixed block lengths).
#[derive(Debug, Clone, Copy)]
pub struct Regression {
    /// The batch's pooled sums (slot-constant channel) or the current block's.
    pub acc: RegressionAcc,
    per_block: bool,
    /// Per-block mode: sum of n_k * estimate_k and of n_k.
    block_sum: f64,
    block_weight: f64,
}

impl Regression {
    /// Sums centred at `c` (the true signal coefficient of the first block).
    pub fn new(c: Complex64, per_block: bool) -> Self {
        Regression {
            acc: RegressionAcc::centred(c),
            per_block,
            block_sum: 0.0,
            block_weight: 0.0,
        }
    }
    /// Start a block whose signal coefficient is `c` (re-centres in per-block mode).
    #[inline(always)]
    pub(crate) fn begin_block(&mut self, c: Complex64) {
        if self.per_block {
            self.acc = RegressionAcc::centred(c);
        }
    }
    #[inline(always)]
    pub fn push(&mut self, y: Complex64, s: Complex64) {
        self.acc.push(y, s);
    }
    /// Close the block (per-block mode: fold its estimate into the batch's).
    #[inline]
    pub(crate) fn end_block(&mut self) {
        if self.per_block && self.acc.n >= 3 {
            let n = self.acc.n as f64;
            self.block_sum += n * self.acc.sinr();
            self.block_weight += n;
        }
    }
    /// The batch's unbiased SINR estimate.
    pub fn batch_sinr(&self) -> f64 {
        if !self.per_block {
            self.acc.sinr()
        } else if self.block_weight > 0.0 {
            self.block_sum / self.block_weight
        } else {
            0.0
        }
    }
    /// The batch's pooled sums, when the channel was slot-constant.
    pub fn pooled(&self) -> Option<&RegressionAcc> {
        (!self.per_block).then_some(&self.acc)
    }
}

/// The joint Eve's per-block MSE monitor (estimators in `sim::estimators` docs).
#[derive(Debug, Clone, Copy, Default)]
pub struct BlockMse {
    err: f64,
    /// Sum over blocks of M_k * unbiased rate estimate (bit).
    pub rate_sum: f64,
    /// Sum over blocks of M_k * unbiased SINR estimate.
    pub sinr_sum: f64,
    /// Sum of M_k * log2(1 + gamma_J(u_k)) (conditional analytic).
    pub cond_rate_sum: f64,
    /// Sum of M_k.
    pub weight: f64,
    /// Symbols of the blocks (>= 3 symbols) that enter `sinr_sum`.
    pub sinr_weight: f64,
}

impl BlockMse {
    #[inline(always)]
    pub(crate) fn begin_block(&mut self) {
        self.err = 0.0;
    }
    #[inline(always)]
    pub fn push(&mut self, e2: f64) {
        self.err += e2;
    }
    /// Close a block of `len` symbols whose true SINR was `gamma`.
    pub(crate) fn end_block(&mut self, len: u64, gamma: f64) {
        let mf = len as f64;
        let err = self.err.max(f64::MIN_POSITIVE);
        self.rate_sum += mf * (digamma(mf) - err.ln()) / LN_2;
        // (M - 1)/S - 1 is unbiased for M >= 2 but has infinite variance
        // below M = 3: short tail blocks enter the rate, not the SINR.
        if len >= 3 {
            self.sinr_sum += mf * ((mf - 1.0) / err - 1.0);
            self.sinr_weight += mf;
        }
        self.cond_rate_sum += mf * gamma.ln_1p() / LN_2;
        self.weight += mf;
    }
}

/// What one work item hands to the reduction (all sums, O(1) memory).
#[derive(Debug)]
pub struct ItemOut {
    pub symbols: u64,
    pub bob: Regression,
    pub eve: Regression,
    pub joint: BlockMse,
    /// Under fading: Bob's and the paper's Eve's per-block LMMSE rate monitors
    /// (empty on slot-constant channels).
    pub bob_rate: BlockMse,
    pub eve_rate: BlockMse,
    /// Under fading with LS-estimated cancellation: Bob's per-block LS sums.
    pub bob_ls_fading: LsFadingSums,
    /// Under fading: symbols of the blocks in secrecy outage (0 otherwise).
    pub outage_symbols: u64,
    /// Bit errors and bits at [Bob, baseline Eve, joint Eve].
    pub bit_errors: [u64; 3],
    pub bits: [u64; 3],
    /// Joint Eve: sum over blocks of bits_k * BER_theory(gamma_J(u_k)).
    pub joint_ber_theory_sum: f64,
    /// Finite-alphabet MI sample sums at [Bob, baseline Eve, joint Eve] and their count.
    pub mi_sum: [f64; 3],
    pub mi_count: [u64; 3],
    /// The states of the run's monitors (`sim::monitors`), in their order.
    pub monitors: Vec<State>,
}

/// Under Rician fading: Bob's per-block LS values (docs/statistics.md "Bob with
/// LS-estimated cancellation under fading"), sums over the item's blocks.
#[derive(Debug, Clone, Copy, Default)]
pub struct LsFadingSums {
    /// sum_k M_k gamma_LS,k, gamma_LS,k from the block's true gains (eq. (I9)).
    pub sinr_sum: f64,
    /// sum_k M_k log2(1 + gamma_LS,k).
    pub rate_sum: f64,
    /// sum_k ||e_k||^2: the squared errors of the block's LMMSE combiner
    /// `w = h / sigma^2` on the cancelled samples (eq. (I10)).
    pub err_sum: f64,
    /// sum_k M_k.
    pub weight: f64,
}
