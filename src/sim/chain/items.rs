//! Every (slot, batch) work item of one run, over the slots' channels: the LoS
//! channel of the paper, or the faded one under a gain law
//! (docs/extending-sim.md; the runner in `sim::runner` reduces them).

use super::channel::{Channel, LosChannel};
use super::eves::{EveLink, EveOut, ExtraEves};
use super::fading::FadedChannel;
use super::monitor::ItemOut;
use super::receiver::Bob;
use super::{ItemPlan, run_item, run_item_eves};
use crate::model::{Schedule, SlotLink, System};
use crate::sim::config::SimConfig;
use crate::sim::ls_estimate::ls_cancels;
use crate::sim::monitors::{DynMonitor, SlotCtx, start_items};
use crate::sim::rng::item_streams;
use rayon::prelude::*;

/// Everything the work items of one run share.
pub(crate) struct Run<'a> {
    pub cfg: &'a SimConfig,
    pub links: &'a [SlotLink],
    /// Per slot: the secrecy-outage target (bit/s/Hz).
    pub targets: &'a [f64],
    /// The run's monitors and, per slot, their context.
    pub monitors: &'a [&'a dyn DynMonitor],
    pub ctxs: &'a [SlotCtx<'a>],
    /// Called with 0 as each work item starts and its symbols as it ends.
    pub progress: Option<&'a (dyn Fn(u64) + Sync)>,
    /// Per slot: the extra Eves' links (empty: the scenario's Eve only).
    pub eve_links: &'a [Vec<EveLink>],
}

impl Run<'_> {
    /// Every (slot, batch) work item over the slots' `channels`, in index order.
    fn items<C: Channel>(&self, channels: &[C]) -> Vec<(ItemOut, Vec<EveOut>)> {
        let cfg = self.cfg;
        let nb = cfg.batches as usize;
        let (per, extra) = (cfg.trials / nb as u64, cfg.trials % nb as u64);
        let rho = cfg.impairments.an_residual;
        (0..channels.len() * nb)
            .into_par_iter()
            .map(|i| {
                let (slot, batch) = (i / nb, i % nb);
                let plan = ItemPlan {
                    symbols: per + u64::from((batch as u64) < extra),
                    coherence: cfg.coherence_symbols,
                    modulation: cfg.modulation,
                    baseline: cfg.eve.baseline(),
                    joint: cfg.eve.joint(),
                    mi_symbols: cfg.mi_symbols_per_batch,
                    gamma_b: Bob::analytic_sinr(&self.links[slot], rho),
                    an_keep: 1.0 - rho.sqrt(),
                    gamma_e: self.links[slot].sinr_eve(),
                    an_residual: rho,
                    target_rate: self.targets[slot],
                    ls: ls_cancels(&cfg.impairments, &self.links[slot]),
                };
                if let Some(p) = self.progress {
                    // 0 as an item starts: a caller may stop the run here (unwinding).
                    p(0);
                }
                let global = cfg.first_batch + batch as u64;
                let mut st = item_streams(cfg.seed, cfg.stream, slot as u64, global);
                let mut mons = start_items(self.monitors, self.ctxs[slot]);
                let ch = &channels[slot];
                let links = self.eve_links.get(slot).map_or(&[][..], |l| &l[..]);
                let out = if links.is_empty() {
                    (run_item(ch, &plan, &mut mons, &mut st), Vec::new())
                } else {
                    let key = (cfg.seed, cfg.stream, slot as u64, global);
                    let fading = cfg.impairments.fading;
                    let mut x = ExtraEves::new(links, fading, key, &ch.reference());
                    let o = run_item_eves(ch, &plan, &mut mons, &mut x, &mut st);
                    (o, x.outs())
                };
                if let Some(p) = self.progress {
                    p(plan.symbols);
                }
                out
            })
            .collect()
    }
}

/// The LoS channel of every slot, or under fading the faded one (the LoS
/// path is the paper's exactly), and their work items, each with the extra
/// Eves' sums (empty without extra Eves).
pub(crate) fn run_channels(
    run: &Run,
    systems: &[System],
    sched: &Schedule,
) -> Vec<(ItemOut, Vec<EveOut>)> {
    let cfg = run.cfg;
    let (fc, g2g) = (cfg.carrier_hz, cfg.g2g_scale);
    let n = sched.len();
    let fading = cfg.impairments.fading;
    if !fading.is_faded() {
        return run.items(
            &(0..n)
                .map(|k| LosChannel::new(&systems[k], sched, k, fc, g2g))
                .collect::<Vec<_>>(),
        );
    }
    run.items(
        &(0..n)
            .map(|k| FadedChannel::new(&systems[k], sched, k, fc, g2g, fading))
            .collect::<Vec<_>>(),
    )
}
