//! Configuration, the rayon runner over (slot, batch) work items, and the
//! index-ordered reduction into the report.

use super::estimators::{MeanSe, mean_se, z_score};
use super::joint_eve::JointEve;
use super::modulation::Modulation;
use super::protocol::{ItemOut, ItemPlan, SlotChannel, run_item};
use super::report::assemble;
pub use super::report::{SimReport, SlotResult};
use super::rng::item_rng;
use crate::error::{Error, Result};
use crate::model::link::g2g_mean_gain;
use crate::model::{Schedule, System, distance};
use crate::scenario::Scenario;
use rayon::prelude::*;
use serde::Serialize;
use std::time::Instant;

/// Which eavesdroppers to simulate.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Default)]
pub enum EveMode {
    /// The paper's Eve: phase II only, AN treated as noise (gamma_E).
    Baseline,
    /// Eve also using her phase-I observation (LMMSE over both).
    Joint,
    /// Both receivers (they see the same symbols).
    #[default]
    Both,
}

impl EveMode {
    pub fn baseline(self) -> bool {
        matches!(self, EveMode::Baseline | EveMode::Both)
    }
    pub fn joint(self) -> bool {
        matches!(self, EveMode::Joint | EveMode::Both)
    }
}

/// Monte-Carlo settings. Stop criterion: a fixed number of symbols per slot.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SimConfig {
    /// Symbols per slot (split evenly over the batches), >= 3 * batches.
    pub trials: u64,
    /// Batches per slot for the batch-means standard errors, >= 2.
    pub batches: u32,
    /// Master seed.
    pub seed: u64,
    /// Stream id (e.g. the scheme index), so that schemes get independent draws.
    pub stream: u64,
    pub modulation: Modulation,
    /// Symbols per G2G coherence block (>= 1); fading also restarts at each batch.
    pub coherence_symbols: u64,
    /// Carrier (Hz) of the deterministic LoS phases.
    pub carrier_hz: f64,
    pub eve: EveMode,
    /// Worker threads (None: rayon's default). Results do not depend on it.
    pub threads: Option<usize>,
    /// Multiplier of E|g_be|^2 (1 = the model; 0 forces g_be = 0).
    pub g2g_scale: f64,
    /// Finite-alphabet MI samples per work item (QPSK / 16-QAM only).
    pub mi_symbols_per_batch: u64,
}

impl Default for SimConfig {
    fn default() -> Self {
        SimConfig {
            trials: 100_000,
            batches: 50,
            seed: 20_210_601,
            stream: 0,
            modulation: Modulation::Gaussian,
            coherence_symbols: 100,
            carrier_hz: 2.4e9,
            eve: EveMode::Both,
            threads: None,
            g2g_scale: 1.0,
            mi_symbols_per_batch: 1000,
        }
    }
}

impl SimConfig {
    /// Defaults with the scenario's seed, coherence block and carrier.
    pub fn from_scenario(sc: &Scenario) -> Self {
        SimConfig {
            seed: sc.simulation.seed,
            coherence_symbols: sc.simulation.coherence_symbols,
            carrier_hz: sc.channel.carrier_hz,
            ..Default::default()
        }
    }

    fn check(&self) -> Result<()> {
        if self.batches < 2 {
            return Err(Error::input("batches", "must be >= 2"));
        }
        if self.trials < 3 * self.batches as u64 {
            return Err(Error::input(
                "trials",
                format!("must be >= 3 * batches = {}", 3 * self.batches),
            ));
        }
        if self.coherence_symbols == 0 {
            return Err(Error::input("coherence_symbols", "must be >= 1"));
        }
        if !(self.carrier_hz > 0.0 && self.carrier_hz.is_finite()) {
            return Err(Error::input("carrier_hz", "must be finite and > 0"));
        }
        if !(self.g2g_scale >= 0.0 && self.g2g_scale.is_finite()) {
            return Err(Error::input("g2g_scale", "must be finite and >= 0"));
        }
        if self.threads == Some(0) {
            return Err(Error::input("threads", "must be >= 1"));
        }
        Ok(())
    }
}

fn log2_1p(g: f64) -> f64 {
    (1.0 + g).max(1e-300).log2()
}

fn check_schedule(sched: &Schedule) -> Result<()> {
    let n = sched.len();
    if n == 0 {
        return Err(Error::input("schedule", "has no slot"));
    }
    if [
        sched.y.len(),
        sched.pa.len(),
        sched.pb.len(),
        sched.alpha.len(),
    ]
    .iter()
    .any(|&l| l != n)
    {
        return Err(Error::input("schedule", "fields have different lengths"));
    }
    if !sched.is_finite() {
        return Err(Error::input("schedule", "contains a non-finite number"));
    }
    for k in 0..n {
        if sched.pa[k] < 0.0 || sched.pb[k] < 0.0 || !(0.0..=1.0).contains(&sched.alpha[k]) {
            return Err(Error::input(
                "schedule",
                format!("slot {k}: powers must be >= 0, alpha in [0, 1]"),
            ));
        }
    }
    Ok(())
}

/// Simulate every slot of `sched`. `progress`, if given, is called from the
/// workers with the number of symbols each finished work item added (an increment).
pub fn simulate_schedule(
    sys: &System,
    sched: &Schedule,
    cfg: &SimConfig,
    progress: Option<&(dyn Fn(u64) + Sync)>,
) -> Result<SimReport> {
    cfg.check()?;
    check_schedule(sched)?;
    let start = Instant::now();
    let n_slots = sched.len();
    let nb = cfg.batches as usize;
    let mean_g = cfg.g2g_scale * g2g_mean_gain(sys.gamma0, distance(sys.bob, sys.eve), sys.eta);
    let channels: Vec<SlotChannel> = (0..n_slots)
        .map(|n| SlotChannel::new(sys, sched, n, cfg.carrier_hz, cfg.g2g_scale))
        .collect();
    let links: Vec<_> = (0..n_slots).map(|n| sched.link(sys, n)).collect();
    let per = cfg.trials / nb as u64;
    let extra = cfg.trials % nb as u64;
    // One rayon pool per process: the CLI builds it once, sized by --threads,
    // so `cfg.threads` equals the current pool and the items run on it. Only a
    // library caller asking for another size gets a pool for this call.
    let own_pool = match cfg.threads {
        Some(n) if n != rayon::current_num_threads() => Some(
            rayon::ThreadPoolBuilder::new()
                .num_threads(n)
                .build()
                .map_err(|e| Error::internal(format!("thread pool: {e}")))?,
        ),
        _ => None,
    };
    let threads = own_pool
        .as_ref()
        .map_or_else(rayon::current_num_threads, |p| p.current_num_threads());
    let run_items = || {
        (0..n_slots * nb)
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
                    gamma_b: links[slot].sinr_bob(),
                    gamma_e: links[slot].sinr_eve(),
                };
                let mut rng = item_rng(cfg.seed, cfg.stream, slot as u64, batch as u64);
                let out = run_item(&channels[slot], &plan, &mut rng);
                if let Some(p) = progress {
                    p(plan.symbols);
                }
                out
            })
            .collect::<Vec<ItemOut>>()
    };
    let items = match &own_pool {
        Some(p) => p.install(run_items),
        None => run_items(),
    };
    let per_slot: Vec<SlotResult> = (0..n_slots)
        .map(|n| reduce_slot(n, &links[n], mean_g, cfg, &items[n * nb..(n + 1) * nb]))
        .collect();
    let seconds = start.elapsed().as_secs_f64();
    Ok(assemble(per_slot, cfg, threads, mean_g, seconds))
}

fn opt(flag: bool, v: f64) -> Option<f64> {
    flag.then_some(v)
}

fn ratio(num: f64, den: f64) -> f64 {
    if den > 0.0 { num / den } else { 0.0 }
}

fn reduce_slot(
    slot: usize,
    link: &crate::model::SlotLink,
    mean_g: f64,
    cfg: &SimConfig,
    it: &[ItemOut],
) -> SlotResult {
    let (bl, jt) = (cfg.eve.baseline(), cfg.eve.joint());
    // The joint Eve's block estimators ((M-1)/S - 1, psi(M) - ln S) are unbiased
    // for Gaussian symbols only (S is then Gamma-distributed); with QPSK or
    // 16-QAM, e.g. in a slot without signal, S is not, so no z-score is formed.
    let jz = jt && cfg.modulation == Modulation::Gaussian;
    let stat =
        |f: &dyn Fn(&ItemOut) -> f64| -> MeanSe { mean_se(&it.iter().map(f).collect::<Vec<_>>()) };
    let gb = stat(&|o| o.bob.sinr());
    let ge = stat(&|o| o.eve.sinr());
    let rb = stat(&|o| log2_1p(o.bob.sinr()));
    let re = stat(&|o| log2_1p(o.eve.sinr()));
    let dsec = stat(&|o| 0.5 * (log2_1p(o.bob.sinr()) - log2_1p(o.eve.sinr())));
    let gj = stat(&|o| ratio(o.joint_sinr_sum, o.joint_sinr_weight));
    let rj = stat(&|o| ratio(o.joint_rate_sum, o.joint_weight));
    let dsec_j = stat(&|o| 0.5 * (log2_1p(o.bob.sinr()) - ratio(o.joint_rate_sum, o.joint_weight)));
    let (w_sum, c_sum): (f64, f64) = it
        .iter()
        .map(|o| (o.joint_weight, o.joint_cond_rate_sum))
        .fold((0.0, 0.0), |a, b| (a.0 + b.0, a.1 + b.1));
    let je = JointEve::new(link, mean_g);
    let (gb_a, ge_a) = (link.sinr_bob(), link.sinr_eve());
    let (rb_a, re_a) = (log2_1p(gb_a), log2_1p(ge_a));
    let rj_a = je.ergodic_rate();
    let (rb_e, re_e) = (log2_1p(gb.mean), log2_1p(ge.mean));
    let sec_signed = 0.5 * (rb_e - re_e);
    let sec_j_signed = 0.5 * (rb_e - rj.mean);
    let has_bits = cfg.modulation.bits_per_symbol() > 0;
    let ber = |k: usize| stat(&|o: &ItemOut| ratio(o.bit_errors[k] as f64, o.bits[k] as f64));
    let (ber_b, ber_e, ber_j) = (ber(0), ber(1), ber(2));
    let bits_j: u64 = it.iter().map(|o| o.bits[2]).sum();
    let ber_j_th = ratio(
        it.iter().map(|o| o.joint_ber_theory_sum).sum(),
        bits_j as f64,
    );
    let ber_b_th = cfg.modulation.ber_theory(gb_a);
    let ber_e_th = cfg.modulation.ber_theory(ge_a);
    let mi = |k: usize| stat(&|o: &ItemOut| ratio(o.mi_sum[k], o.mi_count[k] as f64));
    let (mi_b, mi_e, mi_j) = (mi(0), mi(1), mi(2));
    let b_ok = has_bits;
    SlotResult {
        slot,
        symbols: it.iter().map(|o| o.symbols).sum(),
        gamma_b_analytic: gb_a,
        gamma_b_empirical: gb.mean,
        gamma_b_stderr: gb.stderr,
        gamma_b_z: z_score(gb.mean, gb_a, gb.stderr),
        rate_b_analytic: rb_a,
        rate_b_empirical: rb_e,
        rate_b_stderr: rb.stderr,
        gamma_e_analytic: ge_a,
        gamma_e_empirical: opt(bl, ge.mean),
        gamma_e_stderr: opt(bl, ge.stderr),
        gamma_e_z: opt(bl, z_score(ge.mean, ge_a, ge.stderr)),
        rate_e_analytic: re_a,
        rate_e_empirical: opt(bl, re_e),
        rate_e_stderr: opt(bl, re.stderr),
        rsec_analytic: link.secrecy_rate(),
        rsec_empirical: opt(bl, sec_signed.max(0.0)),
        rsec_stderr: opt(bl, dsec.stderr),
        rsec_z: opt(bl, z_score(sec_signed, 0.5 * (rb_a - re_a), dsec.stderr)),
        gamma_j_analytic: opt(jt, je.ergodic_sinr()),
        gamma_j_empirical: opt(jt, gj.mean),
        gamma_j_stderr: opt(jt, gj.stderr),
        gamma_j_z: opt(jz, z_score(gj.mean, je.ergodic_sinr(), gj.stderr)),
        rate_j_analytic: opt(jt, rj_a),
        rate_j_empirical: opt(jt, rj.mean),
        rate_j_stderr: opt(jt, rj.stderr),
        rate_j_z: opt(jz, z_score(rj.mean, rj_a, rj.stderr)),
        rate_j_conditional: opt(jt, ratio(c_sum, w_sum)),
        rsec_joint_analytic: opt(jt, (0.5 * (rb_a - rj_a)).max(0.0)),
        rsec_joint_empirical: opt(jt, sec_j_signed.max(0.0)),
        rsec_joint_stderr: opt(jt, dsec_j.stderr),
        rsec_joint_z: opt(
            jz,
            z_score(sec_j_signed, 0.5 * (rb_a - rj_a), dsec_j.stderr),
        ),
        ber_b_theory: ber_b_th,
        ber_b_empirical: opt(b_ok, ber_b.mean),
        ber_b_stderr: opt(b_ok, ber_b.stderr),
        ber_b_z: ber_b_th.map(|t| z_score(ber_b.mean, t, ber_b.stderr)),
        ber_e_theory: ber_e_th.filter(|_| bl),
        ber_e_empirical: opt(b_ok && bl, ber_e.mean),
        ber_e_stderr: opt(b_ok && bl, ber_e.stderr),
        ber_e_z: ber_e_th
            .filter(|_| bl)
            .map(|t| z_score(ber_e.mean, t, ber_e.stderr)),
        ber_j_theory: opt(b_ok && jt, ber_j_th),
        ber_j_empirical: opt(b_ok && jt, ber_j.mean),
        ber_j_stderr: opt(b_ok && jt, ber_j.stderr),
        ber_j_z: opt(b_ok && jt, z_score(ber_j.mean, ber_j_th, ber_j.stderr)),
        mi_b: opt(b_ok, mi_b.mean),
        mi_b_stderr: opt(b_ok, mi_b.stderr),
        mi_e: opt(b_ok && bl, mi_e.mean),
        mi_e_stderr: opt(b_ok && bl, mi_e.stderr),
        mi_j: opt(b_ok && jt, mi_j.mean),
        mi_j_stderr: opt(b_ok && jt, mi_j.stderr),
        rsec_mi: opt(b_ok && bl, (0.5 * (mi_b.mean - mi_e.mean)).max(0.0)),
        rsec_mi_joint: opt(b_ok && jt, (0.5 * (mi_b.mean - mi_j.mean)).max(0.0)),
    }
}
