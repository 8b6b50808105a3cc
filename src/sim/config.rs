//! The Monte-Carlo settings ([`SimConfig`], [`EveMode`]) and their checks: what
//! every stage of the simulator reads (the orchestrator is `runner.rs`).

use super::modulation::Modulation;
use crate::error::{Error, Result};
use crate::scenario::Impairments;
use crate::scenario::Scenario;
use crate::scenario::limits::MAX_TARGET_STDERR;
use serde::Serialize;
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
    /// The extra Eves' positions (m, `geometry.extra_eves_xy_m`; empty: the
    /// scenario's Eve only), simulated beside her (`sim::eves`).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub extra_eves_xy_m: Vec<[f64; 2]>,
    /// The registered monitors to run, by name, in output order
    /// (`simulation.monitors`, `--monitor`; `sim::monitors::REGISTRY`); empty:
    /// none. No stream depends on it.
    pub monitors: Vec<String>,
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
            max_trials: DEFAULT_MAX_TRIALS,
            first_batch: 0,
            extra_eves_xy_m: sc.geometry.extra_eves_xy_m.clone(),
            monitors: sc.simulation.monitors.clone(),
        }
    }

    /// Check the settings (exit 2 naming the field) before any simulation.
    pub fn check(&self) -> Result<()> {
        if self.target_stderr.is_some() {
            check_target(self)?;
            // The rounds' sizes replace `trials`: the rest is checked at the pilot's.
            let pilot = SimConfig {
                trials: pilot_trials(self),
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
        super::monitors::select("simulation.monitors", &self.monitors)?;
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

/// Fewest coherence blocks per batch `validate` accepts under fading: each batch
/// value is a mean over its blocks' channel draws, and the Student t rule needs
/// batch values close to normal (docs/statistics.md "Block estimators under fading").
pub const MIN_FADING_BLOCKS_PER_BATCH: u64 = 10;

/// Fewest LS blocks per batch `validate` accepts with LS-estimated cancellation:
/// the jackknife pseudo-values are skewed when a batch holds few blocks, and the
/// measured false-alarm rate reached about 2 alpha at 2 blocks per batch, alpha from
/// 20 on (docs/statistics.md "Bob with LS-estimated cancellation").
pub const MIN_LS_BLOCKS_PER_BATCH: u64 = 20;

/// Default most symbols per slot of a precision-target run (`--max-trials`).
pub const DEFAULT_MAX_TRIALS: u64 = 10_000_000;

/// The pilot's symbols per slot before rounding to whole batches.
pub const PILOT_TRIALS: u64 = 10_000;

/// Symbols per slot must be whole multiples of this (whole batches; with LS
/// estimation under fading, whole coherence blocks per batch: `SimConfig::check`).
pub(crate) fn trials_unit(cfg: &SimConfig) -> u64 {
    let b = u64::from(cfg.batches.max(1));
    let imp = &cfg.impairments;
    if !imp.an_cancellation.is_perfect() && imp.fading.is_faded() {
        b * cfg.coherence_symbols.max(1)
    } else {
        b
    }
}

/// The pilot's symbols per slot: [`PILOT_TRIALS`] (and >= 3 per batch; under
/// fading or with LS cancellation the coherence blocks per batch `validate`'s
/// batch-means rule needs, so that the main sample, never smaller, has them),
/// rounded up to whole units of [`trials_unit`].
pub fn pilot_trials(cfg: &SimConfig) -> u64 {
    let u = trials_unit(cfg);
    let per_block = u64::from(cfg.batches) * cfg.coherence_symbols;
    let blocks = if cfg.impairments.fading.is_faded() {
        MIN_FADING_BLOCKS_PER_BATCH * per_block
    } else if cfg.impairments.ls_block().is_some() {
        MIN_LS_BLOCKS_PER_BATCH * per_block
    } else {
        0
    };
    let n = PILOT_TRIALS.max(3 * u64::from(cfg.batches)).max(blocks);
    n.div_ceil(u).saturating_mul(u)
}

/// The precision part of [`SimConfig::check`]: the target finite in
/// (0, MAX_TARGET_STDERR], `--max-trials` room for the pilot and a main sample of
/// its size, and a signed ASR with a standard error to aim at.
pub(crate) fn check_target(cfg: &SimConfig) -> Result<()> {
    let Some(x) = cfg.target_stderr else {
        return Ok(());
    };
    if !(x > 0.0 && x <= MAX_TARGET_STDERR) {
        return Err(Error::input(
            "--target-stderr (simulation.target_stderr)",
            format!("{x} is out of range; allowed: a finite number in (0, {MAX_TARGET_STDERR}]"),
        ));
    }
    let n0 = pilot_trials(cfg);
    let least = 2 * n0;
    if !(least..=MAX_TRIALS).contains(&cfg.max_trials) {
        return Err(Error::input(
            "--max-trials",
            format!(
                "{} is out of range; allowed: {least}..={MAX_TRIALS:e} (the pilot's {n0} symbols per slot and a main sample at least as large)",
                cfg.max_trials
            ),
        ));
    }
    if !cfg.eve.baseline() && cfg.modulation != Modulation::Gaussian {
        return Err(Error::input(
            "--target-stderr, --eve",
            "the joint Eve alone has no signed-ASR estimate with QPSK / 16-QAM (docs/statistics.md); allowed: --eve baseline or both, or Gaussian symbols",
        ));
    }
    Ok(())
}
