//! The fraction of coherence blocks with zero secrecy rate (docs/statistics.md
//! "Blocks with zero secrecy rate").
//!
//! Block k of a slot has zero secrecy rate when its secrecy rate evaluated
//! from its drawn coefficients, 0.5 [log2(1 + gamma_B,k) - log2(1 + gamma_E,k)]
//! (Bob cancelling his AN up to the residual rho, the paper's Eve in phase II;
//! `sim::outage::block_sinrs`), is below [`ZERO_RATE_BITS`] = 1e-9 bit/s/Hz:
//! zero up to rounding, the tie tolerance of the outage event
//! (`model::rician_outage::OUTAGE_TIE_BITS`), so it is the secrecy-outage event
//! at the target 2 x OUTAGE_TIE_BITS. The estimate of a slot is the mean over
//! its batches of each batch's fraction of blocks (every block counts once, a
//! short tail block too); the blocks are i.i.d. draws, so each batch's fraction
//! is unbiased for the per-block probability, the analytic counterpart:
//! P(rate < 1e-9) by eq. (R6) of docs/impairments.md under fading, and under
//! the paper's LoS channel (every block has the slot's gamma_B, gamma_E: the
//! G2G draw enters only the joint Eve) the 0/1 indicator of the closed forms.

use super::{BatchValues, Column, Monitor, Pool, Role, SlotCtx};
use crate::model::impairments::sinr_bob_residual;
use crate::model::rician_outage::{OUTAGE_TIE_BITS, rate_in_outage, secrecy_outage};
use crate::sim::chain::channel::Block;
use crate::sim::estimators::z_score;
use crate::sim::outage::block_sinrs;

/// A block's secrecy rate below this (bit/s/Hz) is zero.
pub(super) const ZERO_RATE_BITS: f64 = OUTAGE_TIE_BITS;

/// The outage target whose event is "rate < [`ZERO_RATE_BITS`]".
const TARGET: f64 = ZERO_RATE_BITS + OUTAGE_TIE_BITS;

/// Its name in `simulation.monitors` and `--monitor`.
pub(crate) const NAME: &str = "zero_rate_blocks";

/// The monitor (registered in `sim::monitors::REGISTRY` as [`NAME`]).
#[derive(Debug, Clone, Copy, Default)]
pub struct ZeroRateBlocks;

/// One item's counts, then the batch values of the merged items.
#[derive(Debug, Clone, Default)]
pub struct ZeroRateAcc {
    zero_blocks: u64,
    blocks: u64,
    batches: BatchValues,
}

const COLUMNS: [Column; 4] = [
    Column {
        name: "zero_rate_blocks_analytic",
        unit: "1",
        role: Role::Analytic,
        doc: "P(a block's secrecy rate < 1e-9 bit/s/Hz): under fading eq. (R6) at that target, under LoS the 0/1 indicator of the closed forms (docs/statistics.md \"Blocks with zero secrecy rate\")",
        scheme: Pool::Mean,
    },
    Column {
        name: "zero_rate_blocks_empirical",
        unit: "1",
        role: Role::Empirical,
        doc: "fraction of the slot's coherence blocks whose secrecy rate 0.5 [log2(1+gamma_B,k) - log2(1+gamma_E,k)] from the block's drawn coefficients (AN residual rho) is below 1e-9 bit/s/Hz, mean of the batches' fractions",
        scheme: Pool::Mean,
    },
    Column {
        name: "zero_rate_blocks_stderr",
        unit: "1",
        role: Role::Stderr,
        doc: "its batch-means standard error (per scheme: sqrt(sum se^2) / N)",
        scheme: Pool::StderrOfMean,
    },
    Column {
        name: "zero_rate_blocks_z",
        unit: "1",
        role: Role::Z,
        doc: "z-score of the fraction against its analytic value",
        scheme: Pool::Z {
            empirical: 1,
            analytic: 0,
            stderr: 2,
        },
    },
];

/// True when block `b` has zero secrecy rate (module docs).
pub(super) fn block_has_zero_rate(b: &Block, rho: f64) -> bool {
    let (gamma_b, gamma_e) = block_sinrs(b, rho);
    rate_in_outage(gamma_b, gamma_e, TARGET)
}

/// P(a block of the slot has zero secrecy rate) (module docs).
pub(super) fn zero_rate_probability(ctx: &SlotCtx) -> f64 {
    let rho = ctx.an_residual;
    match ctx.rule {
        Some(rule) => secrecy_outage(rule, ctx.link, rho, TARGET),
        None => {
            let zero = rate_in_outage(
                sinr_bob_residual(ctx.link, rho),
                ctx.link.sinr_eve(),
                TARGET,
            );
            f64::from(u8::from(zero))
        }
    }
}

impl Monitor for ZeroRateBlocks {
    type Acc = ZeroRateAcc;
    const OBSERVES_SYMBOLS: bool = false;

    fn columns(&self) -> &'static [Column] {
        &COLUMNS
    }
    fn start(&self, _ctx: &SlotCtx) -> ZeroRateAcc {
        ZeroRateAcc::default()
    }
    fn begin_block(&self, acc: &mut ZeroRateAcc, ctx: &SlotCtx, b: &Block, _len: u64) {
        acc.blocks += 1;
        acc.zero_blocks += u64::from(block_has_zero_rate(b, ctx.an_residual));
    }
    fn end_item(&self, acc: &mut ZeroRateAcc, _ctx: &SlotCtx) {
        if acc.blocks > 0 {
            let f = acc.zero_blocks as f64 / acc.blocks as f64;
            acc.batches.0.push(f);
        }
    }
    fn merge(&self, acc: &mut ZeroRateAcc, next: &ZeroRateAcc) {
        acc.zero_blocks += next.zero_blocks;
        acc.blocks += next.blocks;
        acc.batches.merge(&next.batches);
    }
    fn slot_values(&self, acc: &ZeroRateAcc, ctx: &SlotCtx) -> Vec<Option<f64>> {
        let p = zero_rate_probability(ctx);
        let st = acc.batches.mean_se();
        vec![
            Some(p),
            Some(st.mean),
            Some(st.stderr),
            Some(z_score(st.mean, p, st.stderr)),
        ]
    }
}
