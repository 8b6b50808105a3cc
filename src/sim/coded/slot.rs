//! Every slot of one schedule through coded packets (docs/coded-sim.md): the
//! rates at the designed SINRs (Bob's backed off), the MCS and packet bits, the
//! code built and checked before any work, then per slot batches of packets in
//! index order under the stop rule; slots run in parallel, each batch with its
//! own stream keyed by (seed, stream, slot, batch).

use super::code::PacketCode;
use super::hard::HardTally;
use super::packet::{PacketPlan, Workspace, run_packet};
use super::stats::wilson_interval;
use super::{BATCH_PACKETS, CodedConfig};
use crate::error::{Error, Result};
use crate::model::eve::EveModel;
use crate::model::fbl::{FblTargets, codeword_rate, design_slot_throughput, redundancy_rate};
use crate::model::mcs::{PacketBits, packet_bits};
use crate::model::{Schedule, System};
use crate::sim::analytic::simulated_link;
use crate::sim::chain::channel::{Channel, LosChannel};
use crate::sim::chain::fading::FadedChannel;
use crate::sim::config::SimConfig;
use crate::sim::ls_estimate::ls_cancels;
use crate::sim::qam::NrQam;
use crate::sim::rng::{item_streams, splitmix64};
use rayon::prelude::*;
use serde::Serialize;
use std::collections::BTreeMap;

/// What ended a slot's packets.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum StopReason {
    /// Bob reached `coding.max_block_errors` block errors.
    Errors,
    /// `coding.max_packets` packets were sent.
    Packets,
    /// No MCS fits or no secret bit is left: no packet sent.
    Silent,
}

/// One slot's coded results.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CodedSlot {
    /// R_B at Bob's designed SINR minus the backoff (bit per channel use).
    pub rate_codeword: f64,
    /// R_E at Eve's designed SINR.
    pub rate_redundancy: f64,
    /// The normal approximation's slot throughput at the designed SINRs (no backoff).
    pub throughput_fbl: f64,
    /// The MCS index, Q_m, R x 1024 (None: silent).
    pub mcs_index: Option<u8>,
    pub qm: Option<u8>,
    pub code_rate_x1024: Option<f64>,
    /// K, its coset (random) and secret bits, E.
    pub info_bits: u64,
    pub random_bits: u64,
    pub secret_bits: u64,
    pub coded_bits: u64,
    pub packets: u64,
    pub stop: StopReason,
    pub bob_block_errors: u64,
    pub bler_bob: Option<f64>,
    /// Wilson 95 % interval of Bob's BLER.
    pub bler_bob_ci95: Option<[f64; 2]>,
    /// Bit error rates on the secret bits.
    pub ber_bob: Option<f64>,
    pub ber_eve: Option<f64>,
    pub bler_eve: Option<f64>,
    pub ber_joint_eve: Option<f64>,
    pub bler_joint_eve: Option<f64>,
    pub mean_iterations_bob: Option<f64>,
    /// 0.5 (1 - BLER_B) S / n (0 when silent).
    pub throughput: f64,
    /// With `CodedConfig::hard_check`: the hard-decision tallies of Bob, the
    /// paper's Eve and the joint Eve (docs/coded-sim.md section 7).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub hard_check: Option<[HardTally; 3]>,
}

/// One scheme's coded results.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CodedReport {
    pub backoff_db: f64,
    /// Mean over all slots of the measured throughput.
    pub ast_coded: f64,
    /// The normal approximation's AST at the designed SINRs.
    pub ast_fbl: f64,
    /// Means over the sending slots (None when none sends or the Eve is not run).
    pub bler_bob: Option<f64>,
    pub ber_bob: Option<f64>,
    pub ber_eve: Option<f64>,
    pub bler_eve: Option<f64>,
    pub ber_joint_eve: Option<f64>,
    pub silent_slots: usize,
    /// Sending slots per MCS index.
    pub mcs_mix: BTreeMap<u8, usize>,
    pub packets: u64,
    pub seconds: f64,
    pub per_slot: Vec<CodedSlot>,
}

/// The stream of the coded packets of a scheme's stream (distinct from its
/// symbol-level Monte Carlo's).
pub(crate) fn coded_stream(stream: u64) -> u64 {
    splitmix64(stream ^ 0xC0DE_DC0D_ED00_0020)
}

/// A slot's plan: its rates and packet (None: silent).
struct SlotPlan {
    r_b: f64,
    r_e: f64,
    fbl: f64,
    bits: Option<(PacketBits, PacketCode)>,
}

/// The slots' plans at Bob's designed SINR minus the backoff, every code built
/// once to check K and E (an input error naming the field before any work).
fn plan_slots(
    sys: &System,
    sched: &Schedule,
    eve: &dyn EveModel,
    coded: &CodedConfig,
    t: &FblTargets,
) -> Result<Vec<SlotPlan>> {
    let n = t.blocklength as u64;
    let back = 10f64.powf(-coded.backoff_db / 10.0);
    (0..sched.len())
        .map(|k| {
            let l = eve.slot_link(sched, sys, k);
            let (gb, ge) = (l.sinr_bob(), l.sinr_eve());
            let (r_b, r_e) = (codeword_rate(gb * back, t), redundancy_rate(ge, t));
            let bits = match packet_bits(r_b, r_e, n, coded.qm) {
                None => None,
                Some(p) => Some((
                    p,
                    PacketCode::new(
                        p.info as usize,
                        p.coded as usize,
                        &format!("fbl.blocklength (slot {k}, MCS {})", p.mcs.index),
                    )?,
                )),
            };
            Ok(SlotPlan {
                r_b,
                r_e,
                fbl: design_slot_throughput(gb, ge, t),
                bits,
            })
        })
        .collect()
}

/// Simulate the coded packets of every slot of `sched` (designed for `sys`
/// against `eve`; simulated in `cfg.impairments`' world, as the symbol-level
/// Monte Carlo). `cfg.stream` keys the streams.
pub fn simulate_coded(
    sys: &System,
    sched: &Schedule,
    eve: &dyn EveModel,
    cfg: &SimConfig,
    coded: &CodedConfig,
    t: &FblTargets,
) -> Result<CodedReport> {
    coded.check()?;
    sched.validate()?;
    let plans = plan_slots(sys, sched, eve, coded, t)?;
    let start = std::time::Instant::now();
    let imp = &cfg.impairments;
    let systems: Vec<System> = (0..sched.len())
        .map(|k| imp.simulated_system_at(sys, sched.position(k)))
        .collect();
    let (fc, g2g) = (cfg.carrier_hz, cfg.g2g_scale);
    let run = |k: usize| -> CodedSlot {
        let plan = &plans[k];
        let ls = ls_cancels(imp, &simulated_link(sys, sched, imp, k));
        if imp.fading.is_faded() {
            run_slot(
                &FadedChannel::new(&systems[k], sched, k, fc, g2g, imp.fading),
                plan,
                k,
                ls,
                cfg,
                coded,
                t,
            )
        } else {
            run_slot(
                &LosChannel::new(&systems[k], sched, k, fc, g2g),
                plan,
                k,
                ls,
                cfg,
                coded,
                t,
            )
        }
    };
    let per_slot: Vec<CodedSlot> = match cfg.threads {
        Some(th) => rayon::ThreadPoolBuilder::new()
            .num_threads(th)
            .build()
            .map_err(|e| Error::internal(format!("thread pool: {e}")))?
            .install(|| (0..sched.len()).into_par_iter().map(run).collect()),
        None => (0..sched.len()).into_par_iter().map(run).collect(),
    };
    Ok(summarise(
        coded.backoff_db,
        per_slot,
        start.elapsed().as_secs_f64(),
    ))
}

/// The mean of `f` over the slots that have it (None when none has).
fn mean_of(slots: &[CodedSlot], f: impl Fn(&CodedSlot) -> Option<f64>) -> Option<f64> {
    let v: Vec<f64> = slots.iter().filter_map(f).collect();
    (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64)
}

fn summarise(backoff_db: f64, per_slot: Vec<CodedSlot>, seconds: f64) -> CodedReport {
    let n = per_slot.len().max(1) as f64;
    let mut mcs_mix = BTreeMap::new();
    for s in &per_slot {
        if let Some(i) = s.mcs_index {
            *mcs_mix.entry(i).or_insert(0) += 1;
        }
    }
    CodedReport {
        backoff_db,
        ast_coded: per_slot.iter().map(|s| s.throughput).sum::<f64>() / n,
        ast_fbl: per_slot.iter().map(|s| s.throughput_fbl).sum::<f64>() / n,
        bler_bob: mean_of(&per_slot, |s| s.bler_bob),
        ber_bob: mean_of(&per_slot, |s| s.ber_bob),
        ber_eve: mean_of(&per_slot, |s| s.ber_eve),
        bler_eve: mean_of(&per_slot, |s| s.bler_eve),
        ber_joint_eve: mean_of(&per_slot, |s| s.ber_joint_eve),
        silent_slots: per_slot
            .iter()
            .filter(|s| s.stop == StopReason::Silent)
            .count(),
        mcs_mix,
        packets: per_slot.iter().map(|s| s.packets).sum(),
        seconds,
        per_slot,
    }
}

/// Error counts of one receiver over a slot.
#[derive(Default, Clone, Copy)]
struct Counts {
    blocks: u64,
    bits: u64,
    iterations: u64,
}

impl Counts {
    fn add(&mut self, e: &super::packet::RxErrors) {
        self.blocks += u64::from(e.block_error);
        self.bits += e.secret_bit_errors;
        self.iterations += u64::from(e.iterations);
    }
}

/// One slot: batches of [`BATCH_PACKETS`] packets in index order until Bob has
/// `max_block_errors` block errors or `max_packets` packets were sent.
fn run_slot<C: Channel>(
    ch: &C,
    plan: &SlotPlan,
    slot: usize,
    ls: bool,
    cfg: &SimConfig,
    coded: &CodedConfig,
    t: &FblTargets,
) -> CodedSlot {
    let mut out = CodedSlot {
        rate_codeword: plan.r_b,
        rate_redundancy: plan.r_e,
        throughput_fbl: plan.fbl,
        mcs_index: None,
        qm: None,
        code_rate_x1024: None,
        info_bits: 0,
        random_bits: 0,
        secret_bits: 0,
        coded_bits: 0,
        packets: 0,
        stop: StopReason::Silent,
        bob_block_errors: 0,
        bler_bob: None,
        bler_bob_ci95: None,
        ber_bob: None,
        ber_eve: None,
        bler_eve: None,
        ber_joint_eve: None,
        bler_joint_eve: None,
        mean_iterations_bob: None,
        throughput: 0.0,
        hard_check: None,
    };
    let Some((bits, code)) = &plan.bits else {
        return out;
    };
    let (bits, mut code) = (*bits, code.clone());
    // Q_m of a table row is 2, 4, 6 or 8.
    let Some(qam) = NrQam::new(bits.mcs.qm as usize) else {
        return out;
    };
    let pp = PacketPlan {
        coherence: cfg.coherence_symbols,
        an_keep: 1.0 - cfg.impairments.an_residual.sqrt(),
        ls,
        baseline: cfg.eve.baseline(),
        joint: cfg.eve.joint(),
        secret: bits.secret as usize,
        max_iterations: coded.max_iterations,
        hard: coded.hard_check,
    };
    let stream = coded_stream(cfg.stream);
    let mut ws = Workspace::default();
    let (mut bob, mut eve, mut joint) = (Counts::default(), Counts::default(), Counts::default());
    let mut hard = [HardTally::default(); 3];
    let mut packets = 0u64;
    let mut batch = 0u64;
    let stop = loop {
        if packets >= coded.max_packets {
            break StopReason::Packets;
        }
        let m = BATCH_PACKETS.min(coded.max_packets - packets);
        let mut st = item_streams(cfg.seed, stream, slot as u64, batch);
        for _ in 0..m {
            let o = run_packet(ch, &pp, &mut code, &qam, &mut ws, &mut st);
            bob.add(&o.bob);
            eve.add(&o.eve);
            joint.add(&o.joint);
            for (h, x) in hard.iter_mut().zip(&o.hard) {
                h.add(x);
            }
        }
        packets += m;
        batch += 1;
        if bob.blocks >= coded.max_block_errors {
            break StopReason::Errors;
        }
    };
    let (pk, sb) = (packets as f64, (packets * bits.secret) as f64);
    let bler = bob.blocks as f64 / pk;
    let (lo, hi) = wilson_interval(bob.blocks, packets);
    out.mcs_index = Some(bits.mcs.index);
    out.qm = Some(bits.mcs.qm);
    out.code_rate_x1024 = Some(bits.mcs.rate_x1024());
    out.info_bits = bits.info;
    out.random_bits = bits.random;
    out.secret_bits = bits.secret;
    out.coded_bits = bits.coded;
    out.packets = packets;
    out.stop = stop;
    out.bob_block_errors = bob.blocks;
    out.bler_bob = Some(bler);
    out.bler_bob_ci95 = Some([lo, hi]);
    out.ber_bob = Some(bob.bits as f64 / sb);
    out.mean_iterations_bob = Some(bob.iterations as f64 / pk);
    if pp.baseline {
        out.ber_eve = Some(eve.bits as f64 / sb);
        out.bler_eve = Some(eve.blocks as f64 / pk);
    }
    if pp.joint {
        out.ber_joint_eve = Some(joint.bits as f64 / sb);
        out.bler_joint_eve = Some(joint.blocks as f64 / pk);
    }
    out.throughput = 0.5 * (1.0 - bler) * bits.secret as f64 / t.blocklength;
    out.hard_check = coded.hard_check.then_some(hard);
    out
}
