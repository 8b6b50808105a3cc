//! The `simulate` study: each design through the link-level Monte Carlo, and
//! the slot averages a report prints beside it.

use super::designs::Design;
use crate::error::Result;
use crate::model::System;
use crate::sim::rng::scheme_stream;
use crate::sim::{SimConfig, SimReport, SlotResult, simulate_schedule};

/// Simulate every design in turn (each on the whole pool), its random stream
/// keyed by its scheme's name (`sim::rng::scheme_stream`), so adding or
/// reordering schemes changes no scheme's numbers. `progress` gets the symbols
/// each finished work item added.
pub fn simulate_designs(
    sys: &System,
    designs: &[Design],
    cfg: &SimConfig,
    progress: Option<&(dyn Fn(u64) + Sync)>,
) -> Result<Vec<SimReport>> {
    cfg.check()?;
    designs
        .iter()
        .map(|d| {
            let c = SimConfig {
                stream: scheme_stream(d.scheme.name()),
                ..cfg.clone()
            };
            simulate_schedule(&d.scheme.system(sys), &d.schedule, &c, progress)
        })
        .collect()
}

/// The mean over slots of one per-slot quantity; None when a slot lacks it.
pub(crate) fn slot_mean(r: &SimReport, f: impl Fn(&SlotResult) -> Option<f64>) -> Option<f64> {
    let v: Option<Vec<f64>> = r.per_slot.iter().map(f).collect();
    v.map(|v| v.iter().sum::<f64>() / v.len().max(1) as f64)
}

/// Bit error rates averaged over slots, each as (Monte Carlo, theory); present
/// for QPSK and 16-QAM symbols only.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SlotAveragedBer {
    pub bob: (Option<f64>, Option<f64>),
    pub eve: (Option<f64>, Option<f64>),
    pub joint_eve: (Option<f64>, Option<f64>),
}

/// The slot-averaged BERs of a report (the slots weigh equally, as in the ASR).
pub fn slot_averaged_ber(r: &SimReport) -> SlotAveragedBer {
    SlotAveragedBer {
        bob: (
            slot_mean(r, |s| s.ber_b_empirical),
            slot_mean(r, |s| s.ber_b_analytic),
        ),
        eve: (
            slot_mean(r, |s| s.ber_e_empirical),
            slot_mean(r, |s| s.ber_e_analytic),
        ),
        joint_eve: (
            slot_mean(r, |s| s.ber_j_empirical),
            slot_mean(r, |s| s.ber_j_analytic),
        ),
    }
}
