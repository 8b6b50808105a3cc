//! Short packets in the simulated world (docs/fbl.md sections 6-7): the
//! design's rates (F3) met by every impairment of the world (Rician fading,
//! residual AN, estimated cancellation, Eve moved or at the disk's worst
//! point), and the joint Eve as a second view of Eve. One fading state per
//! packet (n <= L, or a receiver that does not fade): closed forms by
//! quadrature; a packet over n / L coherence blocks: a channel-draw Monte
//! Carlo with its standard error.

use super::analytic::{bob_sinr_analytic, simulated_link};
pub(crate) use super::fbl_mc::{SlotWorldRef, fbl_rng, monte_carlo_slot};
use crate::error::{Error, Result};
use crate::model::eve::EveModel;
use crate::model::fading::{GainRule, RuleLayout};
use crate::model::fbl::{FblRates, FblTargets};
use crate::model::fbl_fading::{mean_block_error_fading, mean_leakage_fading, mean_leakage_joint};
use crate::model::fbl_schedule::{FblSlot, FblSummary, design_rates, summarise};
use crate::model::link::g2g_mean_gain;
use crate::model::{Schedule, System, distance};
use crate::scenario::Impairments;
use rayon::prelude::*;

/// Packets per slot of the channel-draw Monte Carlo (fewer when a packet spans
/// many blocks: at most [`MC_STATES_PER_SLOT`] fading states per slot).
pub(crate) const MC_PACKETS: u64 = 2000;
/// Fading states drawn per slot at most by the Monte Carlo.
pub(crate) const MC_STATES_PER_SLOT: u64 = 1_000_000;
/// Fewest packets per slot: n / L may be at most MC_STATES_PER_SLOT / this.
pub(crate) const MC_MIN_PACKETS: u64 = 100;

/// How the simulated world's short-packet values of a run are computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FblMethod {
    /// One fading state per packet: closed forms by quadrature.
    Quadrature,
    /// `blocks` coherence blocks per packet: `packets` channel draws per slot.
    MonteCarlo { blocks: u64, packets: u64 },
}

impl FblMethod {
    /// The method's name in outputs.
    pub fn label(&self) -> &'static str {
        match self {
            FblMethod::Quadrature => "quadrature",
            FblMethod::MonteCarlo { .. } => "monte-carlo",
        }
    }
}

/// What a short-packet evaluation of the simulated world needs besides the schedule.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FblRun {
    pub targets: FblTargets,
    /// L: symbols per coherence block (`simulation.coherence_symbols`).
    pub coherence_symbols: u64,
    pub seed: u64,
    /// The scheme's stream (rng.rs); the Monte Carlo draws from a stream derived from it.
    pub stream: u64,
    /// Also the joint Eve's leakage.
    pub joint: bool,
    /// Multiplier of E|g_be|^2 (SimConfig::g2g_scale).
    pub g2g_scale: f64,
}

impl FblRun {
    /// Whether some reported receiver fades within a packet of n > L symbols
    /// (Rician air-to-ground links, or the joint Eve's Rayleigh G2G link).
    fn spans_blocks(&self, imp: &Impairments) -> bool {
        let n = self.targets.blocklength as u64;
        n > self.coherence_symbols && (imp.fading.is_faded() || self.joint)
    }

    /// The method, checked before any work: with n > L in a fading world, n
    /// must be a multiple of L, with at most MC_STATES_PER_SLOT / MC_MIN_PACKETS blocks per packet.
    pub fn method(&self, imp: &Impairments) -> Result<FblMethod> {
        if !self.spans_blocks(imp) {
            return Ok(FblMethod::Quadrature);
        }
        let (n, l) = (self.targets.blocklength as u64, self.coherence_symbols);
        let fields = "fbl.blocklength, simulation.coherence_symbols";
        if n % l != 0 {
            return Err(Error::input(
                fields,
                format!(
                    "a packet of n = {n} channel uses spans more than one coherence block of L = {l} \
                     symbols; allowed: n <= L, or n a multiple of L (the packet then sees n / L fading states)"
                ),
            ));
        }
        let blocks = n / l;
        let max_blocks = MC_STATES_PER_SLOT / MC_MIN_PACKETS;
        if blocks > max_blocks {
            return Err(Error::input(
                fields,
                format!(
                    "n / L = {blocks} coherence blocks per packet; allowed: at most {max_blocks} \
                     (the channel-draw Monte Carlo draws n / L states per packet)"
                ),
            ));
        }
        let packets = (MC_STATES_PER_SLOT / blocks).min(MC_PACKETS);
        Ok(FblMethod::MonteCarlo { blocks, packets })
    }
}

/// One slot in the simulated world: Bob's mean error and the two Eves' mean
/// leakages, with standard errors where a Monte Carlo estimated them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FblWorldSlot {
    pub slot: FblSlot,
    pub block_error_stderr: Option<f64>,
    pub leakage_stderr: Option<f64>,
    pub leakage_joint: Option<f64>,
    pub leakage_joint_stderr: Option<f64>,
}

/// A schedule's short-packet values: the design world's and the simulated world's.
#[derive(Debug, Clone, PartialEq)]
pub struct FblWorld {
    pub method: FblMethod,
    pub targets: FblTargets,
    /// The design world (the rates' own SINRs: error eps, leakage delta).
    pub design: FblSummary,
    pub slots: Vec<FblWorldSlot>,
    pub summary: FblSummary,
    /// Standard errors of the summary's AST, AIL and BLER (Monte Carlo only).
    pub ast_stderr: Option<f64>,
    pub ail_stderr: Option<f64>,
    pub bler_bob_stderr: Option<f64>,
    /// The joint Eve's AIL (mean over the sending slots) and its standard error.
    pub ail_joint: Option<f64>,
    pub ail_joint_stderr: Option<f64>,
}

/// The schedule's short-packet values in the design world (rates from the
/// designed SINRs against `eve`) and in the simulated world `imp` (docs/fbl.md).
pub fn simulated_fbl(
    design: &System,
    sched: &Schedule,
    eve: &dyn EveModel,
    imp: &Impairments,
    run: &FblRun,
) -> Result<FblWorld> {
    let method = run.method(imp)?;
    let t = run.targets;
    let rates = design_rates(sched, design, eve, &t);
    let design_slots = crate::model::fbl_schedule::design_slots(sched, design, eve, &t);

    // Bob and the paper's Eve on the FINE rule: within 3e-8 of the direct
    // integrals; the default rule was off by up to 3.6e-4 at K = 0 dB, n = 1000
    // (tests/suite/fbl_quadrature.rs). The joint Eve's 3-D quadrature keeps the
    // default rule (the FINE one would cost ~15x; docs/fbl.md section 6).
    let rule = GainRule::with_layout(imp.fading, RuleLayout::FINE).expect("the FINE layout");
    let joint_rule = GainRule::new(imp.fading);
    let rho = imp.an_residual;
    let slots: Vec<FblWorldSlot> = (0..sched.len())
        .into_par_iter()
        .map(|k| {
            let link = simulated_link(design, sched, imp, k);
            let s = imp.simulated_system_at(design, sched.position(k));
            let mean_g = run.g2g_scale * g2g_mean_gain(s.gamma0, distance(s.bob, s.eve), s.eta);
            let w = SlotWorldRef {
                link,
                bob_los: bob_sinr_analytic(&link, imp, imp.ls_block_symbols as f64),
                mean_g,
                rule: &rule,
                joint_rule: &joint_rule,
                rho,
                joint: run.joint,
                n: t.blocklength,
            };
            world_slot(&w, &rates[k], method, run, k as u64)
        })
        .collect();
    Ok(summarise_world(method, t, summarise(&design_slots), slots))
}

/// One slot's simulated-world values by the run's method.
fn world_slot(
    w: &SlotWorldRef,
    r: &FblRates,
    method: FblMethod,
    run: &FblRun,
    k: u64,
) -> FblWorldSlot {
    let n = w.n;
    let fades = !w.rule.is_los();
    let closed = |joint: bool| {
        let e = if fades {
            mean_block_error_fading(w.rule, w.rule, &w.link, w.rho, r.codeword, n)
        } else {
            crate::model::fbl::block_error_at(w.bob_los, r.codeword, n)
        };
        let d = if fades {
            mean_leakage_fading(w.rule, w.rule, &w.link, r.redundancy, n)
        } else {
            crate::model::fbl::leakage_at(w.link.sinr_eve(), r.redundancy, n)
        };
        let dj = joint
            .then(|| mean_leakage_joint(Some(w.joint_rule), &w.link, w.mean_g, r.redundancy, n));
        (e, d, dj)
    };
    match method {
        FblMethod::Quadrature => {
            let (e, d, dj) = closed(w.joint);
            FblWorldSlot {
                slot: FblSlot {
                    rates: *r,
                    block_error: e,
                    leakage: d,
                },
                block_error_stderr: None,
                leakage_stderr: None,
                leakage_joint: dj,
                leakage_joint_stderr: None,
            }
        }
        FblMethod::MonteCarlo { blocks, packets } => {
            let mut rng = fbl_rng(run.seed, run.stream, k);
            let [e, d, dj] = monte_carlo_slot(&mut rng, w, r, blocks, packets);
            // A receiver that does not fade sees one state: its closed form is exact.
            let (e, d) = if fades {
                (e, d)
            } else {
                let (ce, cd, _) = closed(false);
                ((ce, 0.0), (cd, 0.0))
            };
            FblWorldSlot {
                slot: FblSlot {
                    rates: *r,
                    block_error: e.0,
                    leakage: d.0,
                },
                block_error_stderr: fades.then_some(e.1),
                leakage_stderr: fades.then_some(d.1),
                leakage_joint: w.joint.then_some(dj.0),
                leakage_joint_stderr: w.joint.then_some(dj.1),
            }
        }
    }
}

/// sqrt(sum se^2) / count over the sending slots (None without any stderr).
fn pooled_se(
    slots: &[FblWorldSlot],
    se: impl Fn(&FblWorldSlot) -> Option<f64>,
    weight: impl Fn(&FblWorldSlot) -> f64,
    count: usize,
) -> Option<f64> {
    let mut any = false;
    let mut var = 0.0;
    for s in slots.iter().filter(|s| s.slot.rates.sends()) {
        if let Some(x) = se(s) {
            any = true;
            var += (weight(s) * x).powi(2);
        }
    }
    (any && count > 0).then(|| var.sqrt() / count as f64)
}

/// The run's summary and standard errors from its slots.
fn summarise_world(
    method: FblMethod,
    targets: FblTargets,
    design: FblSummary,
    slots: Vec<FblWorldSlot>,
) -> FblWorld {
    let plain: Vec<FblSlot> = slots.iter().map(|s| s.slot).collect();
    let summary = summarise(&plain);
    let sending = slots.iter().filter(|s| s.slot.rates.sends()).count();
    let joint_vals: Option<Vec<f64>> = slots
        .iter()
        .filter(|s| s.slot.rates.sends())
        .map(|s| s.leakage_joint)
        .collect();
    let ail_joint = joint_vals
        .filter(|v| !v.is_empty())
        .map(|v| v.iter().sum::<f64>() / v.len() as f64);
    FblWorld {
        method,
        targets,
        design,
        ast_stderr: pooled_se(
            &slots,
            |s| s.block_error_stderr,
            |s| 0.5 * s.slot.rates.secrecy,
            slots.len(),
        ),
        ail_stderr: pooled_se(&slots, |s| s.leakage_stderr, |_| 1.0, sending),
        bler_bob_stderr: pooled_se(&slots, |s| s.block_error_stderr, |_| 1.0, sending),
        ail_joint,
        ail_joint_stderr: pooled_se(&slots, |s| s.leakage_joint_stderr, |_| 1.0, sending),
        summary,
        slots,
    }
}

impl FblWorld {
    /// The last guard before output: every number is finite (else an internal
    /// error naming the quantity; nothing is printed or written).
    pub fn ensure_finite(&self, scheme: &str) -> Result<()> {
        let s = &self.summary;
        let mut v = vec![
            ("ast", Some(s.ast)),
            ("ail", s.ail),
            ("bler_bob", s.bler_bob),
        ];
        v.extend([
            ("ast_ideal", Some(self.design.ast)),
            ("ast_stderr", self.ast_stderr),
            ("ail_joint_eve", self.ail_joint),
        ]);
        for (k, sl) in self.slots.iter().enumerate() {
            for (name, x) in [
                ("block_error", Some(sl.slot.block_error)),
                ("leakage", Some(sl.slot.leakage)),
                ("leakage_joint_eve", sl.leakage_joint),
                ("rate_secrecy", Some(sl.slot.rates.secrecy)),
            ] {
                if x.is_some_and(|x| !x.is_finite()) {
                    return Err(Error::internal(format!(
                        "{scheme}: short-packet {name} of slot {k} is not finite"
                    )));
                }
            }
        }
        match v
            .into_iter()
            .find(|(_, x)| x.is_some_and(|x| !x.is_finite()))
        {
            Some((name, x)) => Err(Error::internal(format!(
                "{scheme}: short-packet {name} = {x:?} is not finite"
            ))),
            None => Ok(()),
        }
    }
}
