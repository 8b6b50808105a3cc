//! Bob's SINR with LS-estimated AN cancellation: its analytic value at the
//! simulated block lengths and its (jackknifed) estimate from the slot's batches
//! (docs/impairments.md section 2, docs/statistics.md "Bob with LS-estimated
//! cancellation").

use super::config::SimConfig;
use super::estimators::RegressionAcc;
use crate::model::SlotLink;
use crate::model::impairments::BobSamplePowers;
use crate::scenario::Impairments;

/// Whether Bob estimates and cancels his AN in a slot of `l`: with LS-estimated
/// cancellation, when the schedule puts AN on his link (|c|^2 > 0: Pb > 0 and
/// alpha < 1); otherwise there is nothing to cancel and his sample is the
/// paper's (docs/impairments.md section 5).
pub(crate) fn ls_cancels(imp: &Impairments, l: &SlotLink) -> bool {
    imp.ls_block().is_some() && BobSamplePowers::of(l).an > 0.0
}

/// gamma_LS = a g1 / ((1-a) g1/(g2+1) + 1 + sigma^2/(L-1)) at a mean block length
/// `mean_block` = symbols / blocks >= 1 (docs/impairments.md eqs. (I6), (I8)); the
/// same operations as `model::impairments::sinr_bob_ls`, so a whole block length
/// gives its value bit for bit. 0 at `mean_block` = 1 (every sample absorbed).
pub fn sinr_bob_ls_mean_block(l: &SlotLink, mean_block: f64) -> f64 {
    let p = BobSamplePowers::of(l);
    if mean_block <= 1.0 {
        return 0.0;
    }
    p.signal / (p.noise + p.non_an() / (mean_block - 1.0))
}

/// The number of coherence blocks of a work item of `symbols` symbols (items
/// restart the blocks: the last one may be shorter than `coherence`).
pub fn item_blocks(symbols: u64, coherence: u64) -> u64 {
    symbols.div_ceil(coherence.max(1))
}

/// The slot's mean simulated block length, symbols / blocks over its work items
/// (`trials` split over `batches` as the runner splits them; docs/impairments.md (I8)).
pub(crate) fn slot_mean_block(cfg: &SimConfig) -> f64 {
    let nb = u64::from(cfg.batches.max(1));
    let (per, extra) = (cfg.trials / nb, cfg.trials % nb);
    let l = cfg.coherence_symbols;
    let blocks = extra * item_blocks(per + 1, l) + (nb - extra) * item_blocks(per, l);
    cfg.trials as f64 / blocks.max(1) as f64
}

/// `total` without the sums `part` (same centring).
fn without(total: &RegressionAcc, part: &RegressionAcc) -> RegressionAcc {
    RegressionAcc {
        n: total.n - part.n,
        c: total.c,
        syy: (total.syy - part.syy).max(0.0),
        sss: total.sss - part.sss,
        sys: total.sys - part.sys,
    }
}

/// Jackknife pseudo-values over the batches `accs` of the slot-pooled regression
/// SINR `theta(sum of all sums)`: `p_i = B theta - (B-1) theta_(-i)`. Their mean
/// removes the O(1/M) bias of theta (docs/statistics.md), their batch-means
/// standard error is the jackknife's. Empty for fewer than 2 batches.
pub fn jackknife_pseudo_values(accs: &[RegressionAcc]) -> Vec<f64> {
    let b = accs.len();
    if b < 2 {
        return Vec::new();
    }
    let total = accs[1..].iter().fold(accs[0], |t, a| t.merged(a));
    let theta = total.sinr();
    let bf = b as f64;
    accs.iter()
        .map(|a| bf * theta - (bf - 1.0) * without(&total, a).sinr())
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::impairments::{LsBlock, sinr_bob_ls};
    use crate::model::{Schedule, System, baseline_trajectory};
    use crate::scenario::Scenario;

    /// Without AN on Bob's link (Pb = 0, as TDPC, or alpha = 1) there is nothing
    /// to cancel: estimated cancellation gives the paper's numbers bit for bit.
    #[test]
    fn no_an_means_nothing_to_cancel() {
        let mut sc = Scenario::paper();
        sc.bob.an_cancellation = crate::scenario::impairments::AnCancellation::Estimated;
        sc.validate().unwrap();
        let imp = sc.impairments();
        let sys: System = sc.system().unwrap();
        let traj = baseline_trajectory(&sys);
        for sched in [
            Schedule::constant(&traj, sys.budget.pa_bar, 0.0, 0.6),
            Schedule::constant(&traj, sys.budget.pa_bar, sys.budget.pb_bar, 1.0),
        ] {
            let ideal = crate::scenario::Impairments::IDEAL;
            let (a, b) = (
                crate::sim::analytic::asr_analytic(&sys, &sched, &imp),
                crate::sim::analytic::asr_analytic(&sys, &sched, &ideal),
            );
            assert_eq!(a.to_bits(), b.to_bits());
            assert!(!ls_cancels(&imp, &sched.link(&sys, 0)));
        }
        let sched = Schedule::constant(&traj, sys.budget.pa_bar, sys.budget.pb_bar, 0.6);
        assert!(ls_cancels(&imp, &sched.link(&sys, 0)));
    }

    fn links() -> Vec<SlotLink> {
        let sys: System = Scenario::paper().system().unwrap();
        let traj = baseline_trajectory(&sys);
        let sched = Schedule::constant(&traj, sys.budget.pa_bar, sys.budget.pb_bar, 0.6);
        (0..sched.len()).map(|n| sched.link(&sys, n)).collect()
    }

    #[test]
    fn whole_blocks_give_eq_i6_bit_for_bit() {
        for l in links() {
            for block in [2u64, 3, 10, 100, 1000, 10_000_000] {
                let a = sinr_bob_ls_mean_block(&l, block as f64);
                let b = sinr_bob_ls(&l, LsBlock::new(block).unwrap());
                assert_eq!(a.to_bits(), b.to_bits());
            }
        }
    }

    #[test]
    fn mean_block_counts_the_truncated_blocks() {
        let cfg = |trials, batches, coherence_symbols| SimConfig {
            trials,
            batches,
            coherence_symbols,
            ..SimConfig::default()
        };
        assert_eq!(slot_mean_block(&cfg(100_000, 50, 100)), 100.0);
        // 2000 symbols per item: blocks of 3 are 666 x 3 + 1 x 2.
        assert_eq!(slot_mean_block(&cfg(100_000, 50, 3)), 2000.0 / 667.0);
        // Blocks longer than an item are cut to the item.
        assert_eq!(slot_mean_block(&cfg(100_000, 50, 10_000_000)), 2000.0);
        // 101 symbols over 2 items (51 + 50) in blocks of 10: 6 + 5 blocks.
        assert_eq!(slot_mean_block(&cfg(101, 2, 10)), 101.0 / 11.0);
    }
}
