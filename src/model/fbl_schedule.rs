//! Short-packet metrics of a whole schedule (docs/fbl.md sections 3-5): the
//! rates (F3) of every slot from its designed SINRs, and the per-scheme
//! summaries AST (F7), AIL and the mean block error over the sending slots.

use super::eve::EveModel;
use super::fbl::{FblRates, FblTargets, block_error_at, fbl_rates, leakage_at, slot_throughput};
use super::schedule::Schedule;
use super::system::System;

/// One slot's short-packet values: its rates (fixed by the design), the mean
/// block error at Bob and the mean leakage at Eve in some world.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FblSlot {
    pub rates: FblRates,
    /// Bob's mean block error (F4); 1 - it is the share of packets decoded.
    pub block_error: f64,
    /// Eve's mean information leakage (F5).
    pub leakage: f64,
}

impl FblSlot {
    /// The slot's secrecy throughput 0.5 (1 - e) R_s, 0 when silent (F6).
    pub fn throughput(&self) -> f64 {
        slot_throughput(&self.rates, self.block_error)
    }
}

/// The per-scheme short-packet summary (docs/fbl.md section 5).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FblSummary {
    /// Average secrecy throughput: the mean of the slot throughputs over all
    /// slots (bit/s/Hz, F7).
    pub ast: f64,
    /// Average information leakage: the mean leakage over the sending slots
    /// (None when no slot sends).
    pub ail: Option<f64>,
    /// Bob's mean block error over the sending slots (None when no slot sends).
    pub bler_bob: Option<f64>,
    /// Slots with R_s <= 0 (no secret packet sent).
    pub silent_slots: usize,
    /// Slots in the schedule.
    pub slots: usize,
}

/// The mean of `v` over the slots that send (None when none sends).
pub fn mean_over_sending(slots: &[FblSlot], v: impl Fn(&FblSlot) -> f64) -> Option<f64> {
    let sending: Vec<f64> = slots.iter().filter(|s| s.rates.sends()).map(v).collect();
    (!sending.is_empty()).then(|| sending.iter().sum::<f64>() / sending.len() as f64)
}

/// The summary of per-slot values (AST over all slots, AIL and BLER over the
/// sending ones).
pub fn summarise(slots: &[FblSlot]) -> FblSummary {
    let n = slots.len().max(1) as f64;
    FblSummary {
        ast: slots.iter().map(FblSlot::throughput).sum::<f64>() / n,
        ail: mean_over_sending(slots, |s| s.leakage),
        bler_bob: mean_over_sending(slots, |s| s.block_error),
        silent_slots: slots.iter().filter(|s| !s.rates.sends()).count(),
        slots: slots.len(),
    }
}

/// The rates of every slot of `s` from its designed SINRs against `eve` (the
/// Eve model the schedule was designed against; F3).
pub fn design_rates(
    s: &Schedule,
    sys: &System,
    eve: &dyn EveModel,
    t: &FblTargets,
) -> Vec<FblRates> {
    (0..s.len())
        .map(|n| {
            let l = eve.slot_link(s, sys, n);
            fbl_rates(l.sinr_bob(), l.sinr_eve(), t)
        })
        .collect()
}

/// The design world (LoS, the designed Eve): every slot's rates, with its
/// block error and leakage evaluated by (F4), (F5) at the designed SINRs
/// (= eps and delta up to rounding, docs/fbl.md section 4).
pub fn design_slots(
    s: &Schedule,
    sys: &System,
    eve: &dyn EveModel,
    t: &FblTargets,
) -> Vec<FblSlot> {
    (0..s.len())
        .map(|n| {
            let l = eve.slot_link(s, sys, n);
            let (gb, ge) = (l.sinr_bob(), l.sinr_eve());
            let rates = fbl_rates(gb, ge, t);
            FblSlot {
                rates,
                block_error: block_error_at(gb, rates.codeword, t.blocklength),
                leakage: leakage_at(ge, rates.redundancy, t.blocklength),
            }
        })
        .collect()
}
