//! Configuration, the rayon runner over (slot, batch) work items, and the
//! index-ordered reduction into the report.

use super::analytic::{fading_rule, simulated_link};
use super::chain::items::{Run, run_channels};
use super::metrics::CustomMetric;
use super::modulation::Modulation;
use super::reduce::{SlotContext, reduce_custom, reduce_slot};
use super::report::assemble;
pub use super::report::{SimReport, SlotResult};
use crate::error::{Error, Result};
use crate::model::eve_region::worst_case_asr;
use crate::model::link::g2g_mean_gain;
use crate::model::{Schedule, System, distance};
use crate::scenario::Impairments;
use crate::scenario::Scenario;
use rayon::prelude::*;
use serde::Serialize;
use std::time::Instant;

/// Fewest batches per slot with LS-estimated cancellation (the jackknife's bias
/// measured against its standard error, docs/statistics.md).
pub const MIN_LS_BATCHES: u32 = 50;

/// Largest accepted worker-thread count (`--threads` of every command).
pub const MAX_THREADS: usize = 1024;

/// Largest accepted symbols per slot (`--trials`).
pub const MAX_TRIALS: u64 = 1_000_000_000_000;

/// Which eavesdroppers to simulate.
/// Written to files with the CLI's spelling (`--eve`): [`EveMode::cli_name`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Default)]
#[serde(rename_all = "lowercase")]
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
    /// The `--eve` value of this mode (the name every output uses).
    pub fn cli_name(self) -> &'static str {
        match self {
            EveMode::Baseline => "baseline",
            EveMode::Joint => "joint",
            EveMode::Both => "both",
        }
    }
    pub fn baseline(self) -> bool {
        matches!(self, EveMode::Baseline | EveMode::Both)
    }
    pub fn joint(self) -> bool {
        matches!(self, EveMode::Joint | EveMode::Both)
    }
}

/// Monte-Carlo settings. Stop criterion: a fixed number of symbols per slot, or
/// with `target_stderr` the two-stage precision rule of `sim::precision`.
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
    /// What the simulated world relaxes of the designed one (issue 10): the
    /// closed forms the estimates are compared with follow it; `asr_ideal` does not.
    pub impairments: Impairments,
    /// The precision target (`--target-stderr`, `simulation.target_stderr`): the
    /// standard error of the signed ASR D to reach; None = `trials` symbols per slot.
    pub target_stderr: Option<f64>,
    /// With `target_stderr`: the most symbols per slot, pilot and main together
    /// (`--max-trials`).
    pub max_trials: u64,
    /// Global index of this run's first batch: the batch index range of a round
    /// (0 for a fixed-trials run; the main round of the precision rule starts
    /// after the pilot's batches). Streams are keyed by the global index.
    pub first_batch: u64,
}

/// Default symbols per slot (`--trials`).
pub const DEFAULT_TRIALS: u64 = 100_000;
/// Default batches per slot (`--batches`).
pub const DEFAULT_BATCHES: u32 = 50;

/// The built-in Table-1 scenario's settings ([`SimConfig::from_scenario`]).
impl Default for SimConfig {
    fn default() -> Self {
        SimConfig::from_scenario(&Scenario::default())
    }
}

impl SimConfig {
    /// The defaults: the scenario's seed, coherence block, carrier and
    /// impairments; [`DEFAULT_TRIALS`], [`DEFAULT_BATCHES`], both Eves,
    /// Gaussian symbols, the model's G2G gain, rayon's pool.
    pub fn from_scenario(sc: &Scenario) -> Self {
        SimConfig {
            trials: DEFAULT_TRIALS,
            batches: DEFAULT_BATCHES,
            seed: sc.simulation.seed,
            stream: 0,
            modulation: Modulation::Gaussian,
            coherence_symbols: sc.simulation.coherence_symbols,
            carrier_hz: sc.channel.carrier_hz,
            eve: EveMode::Both,
            threads: None,
            g2g_scale: 1.0,
            mi_symbols_per_batch: 1000,
            impairments: sc.impairments(),
            target_stderr: sc.simulation.target_stderr,
            max_trials: super::precision::DEFAULT_MAX_TRIALS,
            first_batch: 0,
        }
    }

    /// Check the settings (exit 2 naming the field) before any simulation.
    pub fn check(&self) -> Result<()> {
        if self.target_stderr.is_some() {
            super::precision::check_target(self)?;
            // The rounds' sizes replace `trials`: the rest is checked at the pilot's.
            let pilot = SimConfig {
                trials: super::precision::pilot_trials(self),
                target_stderr: None,
                ..self.clone()
            };
            return pilot.check();
        }
        if self.batches < 2 {
            return Err(Error::input(
                "--batches",
                format!("{} is out of range; allowed: >= 2", self.batches),
            ));
        }
        if !(1..=MAX_TRIALS).contains(&self.trials) {
            return Err(Error::input(
                "--trials",
                format!(
                    "{} is out of range; allowed: 1..={MAX_TRIALS:e}",
                    self.trials
                ),
            ));
        }
        if self.trials < 3 * self.batches as u64 {
            return Err(Error::input(
                "--trials",
                format!(
                    "{} is too few for {} batches; allowed: >= 3 x --batches = {}",
                    self.trials,
                    self.batches,
                    3 * self.batches as u64
                ),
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
        if let Some(t) = self.threads
            && !(1..=MAX_THREADS).contains(&t)
        {
            return Err(Error::input(
                "--threads",
                format!("{t} is out of range; allowed: 1..={MAX_THREADS}"),
            ));
        }
        self.check_impairments()
    }

    /// The impairments part of [`SimConfig::check`].
    fn check_impairments(&self) -> Result<()> {
        let rho = self.impairments.an_residual;
        if !(0.0..=1.0).contains(&rho) {
            return Err(Error::input("bob.an_residual_db", "must be <= 0 dB"));
        }
        if let Some(t) = self.impairments.target_rate
            && !(t >= 0.0 && t.is_finite())
        {
            return Err(Error::input(
                "simulation.target_rate",
                "must be finite and >= 0 bit/s/Hz",
            ));
        }
        let imp = &self.impairments;
        if !imp.an_cancellation.is_perfect()
            && (imp.ls_block().is_none() || imp.ls_block_symbols != self.coherence_symbols)
        {
            return Err(Error::input(
                "bob.an_cancellation",
                format!(
                    "\"estimated\" needs coherence blocks of >= 2 symbols, the same in the impairments ({}) and the simulation ({}); allowed: simulation.coherence_symbols >= 2",
                    imp.ls_block_symbols, self.coherence_symbols
                ),
            ));
        }
        let per = self.trials / u64::from(self.batches.max(1));
        if !imp.an_cancellation.is_perfect()
            && imp.fading.is_faded()
            && (!self.trials.is_multiple_of(u64::from(self.batches.max(1)))
                || !per.is_multiple_of(self.coherence_symbols))
        {
            return Err(Error::input(
                "--trials, --batches, simulation.coherence_symbols",
                format!(
                    "bob.an_cancellation = \"estimated\" under fading needs whole coherence blocks: --trials ({}) a multiple of --batches x simulation.coherence_symbols ({} x {} = {}), so that every block has L symbols (docs/impairments.md (I9)); allowed: e.g. --trials {}",
                    self.trials,
                    self.batches,
                    self.coherence_symbols,
                    u64::from(self.batches) * self.coherence_symbols,
                    (self
                        .trials
                        .div_ceil(u64::from(self.batches) * self.coherence_symbols))
                    .max(1)
                        * u64::from(self.batches)
                        * self.coherence_symbols
                ),
            ));
        }
        if !imp.an_cancellation.is_perfect() && self.batches < MIN_LS_BATCHES {
            return Err(Error::input(
                "--batches",
                format!(
                    "{} batches with bob.an_cancellation = \"estimated\"; allowed: >= {MIN_LS_BATCHES} (the bias of Bob's jackknifed SINR estimate, measured below 0.05 of its standard error at {MIN_LS_BATCHES} batches, reaches 0.2 at 2 batches; docs/statistics.md)",
                    self.batches
                ),
            ));
        }
        Ok(())
    }
}

/// Largest SNR-like product (Pa h, Pb h, Pb E|g_be|^2) the simulator accepts: 300 dB.
/// The pinned scenario ranges keep every one below 1e15; beyond 1e30 the sums of
/// the estimators would lose their precision.
pub const MAX_LINK_SNR: f64 = 1e30;

/// Every gain and SNR of every slot is finite and in [0, MAX_LINK_SNR]; slot k
/// is simulated in `systems[k]` (Eve may move from slot to slot: `moving`, and then
/// each of her points must be >= MIN_BOB_EVE_M from Bob, as the scenario's are).
fn check_link_snrs(
    systems: &[System],
    sched: &Schedule,
    g2g_scale: f64,
    moving: bool,
) -> Result<()> {
    for (k, sys) in systems.iter().enumerate() {
        let d_be = distance(sys.bob, sys.eve);
        if moving && d_be < crate::scenario::limits::MIN_BOB_EVE_M {
            return Err(Error::input(
                "geometry.eve_at_worst_point",
                format!(
                    "slot {k}: the worst point of the disk is {d_be:e} m from Bob; allowed: a horizontal Bob-Eve distance >= {} m (shrink geometry.eve_uncertainty_m)",
                    crate::scenario::limits::MIN_BOB_EVE_M
                ),
            ));
        }
        let mean_g = g2g_scale * g2g_mean_gain(sys.gamma0, d_be, sys.eta);
        let l = sched.link(sys, k);
        for (name, v) in [
            ("Pa h_ab", l.pa * l.h_ab),
            ("Pb h_ab", l.pb * l.h_ab),
            ("Pa h_ae", l.pa * l.h_ae),
            ("Pb E|g_be|^2", l.pb * mean_g),
        ] {
            if !(0.0..=MAX_LINK_SNR).contains(&v) {
                return Err(Error::input(
                    "channel",
                    format!(
                        "slot {k}: the SNR {name} = {v:e} is outside [0, {MAX_LINK_SNR:e}]; \
                         geometry.height_m, the positions, channel.gamma0_db, channel.eta and the powers must keep it finite"
                    ),
                ));
            }
        }
    }
    Ok(())
}

/// One rayon pool per process: the CLI builds it once, sized by --threads,
/// so `cfg.threads` equals the current pool and the items run on it. Only a
/// library caller asking for another size gets a pool for its call.
fn own_pool(cfg: &SimConfig) -> Result<Option<rayon::ThreadPool>> {
    match cfg.threads {
        Some(n) if n != rayon::current_num_threads() => rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .map(Some)
            .map_err(|e| Error::internal(format!("thread pool: {e}"))),
        _ => Ok(None),
    }
}

/// Simulate every slot of `sched` (designed for `sys`; simulated in
/// `cfg.impairments.simulated_system(sys)`). `progress`, if given, is called from the
/// workers with the number of symbols each finished work item added (an increment;
/// 0 as an item starts, a point where the caller may stop the run by unwinding).
pub fn simulate_schedule(
    sys: &System,
    sched: &Schedule,
    cfg: &SimConfig,
    progress: Option<&(dyn Fn(u64) + Sync)>,
) -> Result<SimReport> {
    simulate_schedule_with(sys, sched, cfg, progress, &[])
}

/// [`simulate_schedule`] with custom metrics run beside the declared ones.
pub fn simulate_schedule_with(
    sys: &System,
    sched: &Schedule,
    cfg: &SimConfig,
    progress: Option<&(dyn Fn(u64) + Sync)>,
    custom: &[CustomMetric],
) -> Result<SimReport> {
    cfg.check()?;
    sched.validate()?;
    if let Some(x) = cfg.target_stderr {
        return super::precision::simulate_to_target(sys, sched, cfg, x, progress, custom);
    }
    let design = sys;
    let imp = &cfg.impairments;
    let systems: Vec<System> = (0..sched.len())
        .map(|n| imp.simulated_system_at(design, sched.position(n)))
        .collect();
    check_link_snrs(&systems, sched, cfg.g2g_scale, imp.eve_at_worst_point)?;
    let start = Instant::now();
    let n_slots = sched.len();
    let nb = cfg.batches as usize;
    let g2g = |s: &System| cfg.g2g_scale * g2g_mean_gain(s.gamma0, distance(s.bob, s.eve), s.eta);
    let mean_gs: Vec<f64> = systems.iter().map(g2g).collect();
    // The report's E|g_be|^2: Eve's fixed one, or its mean over the slots when she moves.
    let mean_g = if imp.eve_at_worst_point {
        mean_gs.iter().sum::<f64>() / n_slots as f64
    } else {
        g2g(&imp.simulated_system(design))
    };
    let links: Vec<_> = (0..n_slots)
        .map(|n| simulated_link(design, sched, imp, n))
        .collect();
    let ideal: Vec<f64> = (0..n_slots)
        .map(|n| sched.link(design, n).secrecy_rate())
        .collect();
    let targets: Vec<f64> = match imp.target_rate {
        Some(t) => vec![t; n_slots],
        None => ideal.clone(),
    };
    // The fading rule, built once per run (docs/impairments.md section 4).
    let rule = fading_rule(imp);
    let own_pool = own_pool(cfg)?;
    let threads = own_pool
        .as_ref()
        .map_or_else(rayon::current_num_threads, |p| p.current_num_threads());
    let run = Run {
        cfg,
        links: &links,
        targets: &targets,
        custom,
        progress,
    };
    // Slots reduce independently (the outage quadrature is ~0.1 s per slot).
    let work = || {
        let items = run_channels(&run, &systems, sched);
        (0..n_slots)
            .into_par_iter()
            .map(|n| {
                let it = &items[n * nb..(n + 1) * nb];
                let ctx = SlotContext {
                    link: &links[n],
                    mean_g: mean_gs[n],
                    rule: rule.as_ref(),
                    target_rate: targets[n],
                };
                let mut r = reduce_slot(n, &ctx, cfg, it);
                r.rsec_ideal = ideal[n];
                r.custom = reduce_custom(custom, &links[n], it);
                r
            })
            .collect::<Vec<SlotResult>>()
    };
    let per_slot = match &own_pool {
        Some(p) => p.install(work),
        None => work(),
    };
    let seconds = start.elapsed().as_secs_f64();
    let mut report = assemble(per_slot, cfg, threads, mean_g, seconds);
    let r = imp.eve_uncertainty_m;
    report.asr_worst_case = (r > 0.0).then(|| worst_case_asr(sched, design, r));
    Ok(report)
}
