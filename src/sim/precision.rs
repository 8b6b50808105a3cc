//! The precision target (`--target-stderr`): a two-stage rule that keeps the
//! 95 % interval honest (docs/statistics.md "A precision target").
//!
//! Round 1, the pilot: a fixed `pilot_trials` symbols per slot in the batch index
//! range [0, B). Its standard error s0 of the signed ASR fixes the main sample's
//! size; round 2, the main sample: that many fresh symbols per slot in the batch
//! index range [B, 2B) (independent streams). Only the main sample gives the
//! estimate, its standard error and its interval: given its size it is an
//! ordinary fixed-trials run, whose size depends on the pilot alone.

use super::config::{MAX_TRIALS, SimConfig};
use super::metrics::CustomMetric;
use super::modulation::Modulation;
use super::runner::{SimReport, simulate_schedule_with};
use crate::error::{Error, Result};
use crate::model::{Schedule, System};
use serde::Serialize;
use std::time::Instant;

/// Default most symbols per slot of a precision-target run (`--max-trials`).
pub const DEFAULT_MAX_TRIALS: u64 = 10_000_000;

/// The pilot's symbols per slot before rounding to whole batches.
pub const PILOT_TRIALS: u64 = 10_000;

/// The main sample is sized for the target divided by 1 + z / sqrt(nu), nu the
/// pilot variance's degrees of freedom ([`effective_dof`]), with this z: the main
/// sample's own standard error (an estimate, as the pilot's is) is then <= the
/// target in about 95 % of runs (docs/statistics.md "A precision target").
pub const PILOT_MARGIN_Z: f64 = 1.645;

pub use crate::scenario::limits::MAX_TARGET_STDERR;

/// What a precision-target run did, per scheme (reported beside the estimates).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Precision {
    /// The requested standard error of the signed ASR.
    pub target_stderr: f64,
    /// The most symbols per slot allowed (pilot and main).
    pub max_trials: u64,
    /// Rounds run: the pilot and the main sample.
    pub rounds: u32,
    /// Symbols per slot of the pilot (round 1, batches [0, B)).
    pub pilot_trials: u64,
    /// The pilot's standard error of the signed ASR (sizes the main sample only).
    pub pilot_stderr: f64,
    /// Its degrees of freedom ([`effective_dof`]; the margin's).
    pub pilot_dof: f64,
    /// Symbols per slot of the main sample (round 2, batches [B, 2B)).
    pub main_trials: u64,
    /// Symbols simulated in total over the slots, pilot and main.
    pub symbols: u64,
    /// The standard error reached: the main sample's, that of the reported estimate.
    pub stderr: f64,
    /// The main sample's size was cut to `max_trials` - `pilot_trials`.
    pub capped: bool,
    /// `stderr` <= `target_stderr`.
    pub reached: bool,
}

impl Precision {
    /// "reached" or "target not reached" (with the reason), for the text reports.
    pub fn verdict(&self) -> String {
        match (self.reached, self.capped) {
            (true, _) => "reached".into(),
            (false, true) => "target not reached (--max-trials)".into(),
            (false, false) => "target not reached (pilot underestimated the variance)".into(),
        }
    }
}

/// Symbols per slot must be whole multiples of this (whole batches; with LS
/// estimation under fading, whole coherence blocks per batch: `SimConfig::check`).
fn trials_unit(cfg: &SimConfig) -> u64 {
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
    use super::validate::{MIN_FADING_BLOCKS_PER_BATCH, MIN_LS_BLOCKS_PER_BATCH};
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

/// The main sample's symbols per slot from the pilot's `pilot_stderr` at `n0`
/// symbols with `dof` degrees of freedom: n0 (s0 m / X)^2, m = 1 + z / sqrt(dof)
/// ([`PILOT_MARGIN_Z`]), in whole units, >= n0 and <= max_trials - n0; and
/// whether that cap cut it.
pub fn main_trials(
    cfg: &SimConfig,
    n0: u64,
    pilot_stderr: f64,
    dof: f64,
    target: f64,
) -> (u64, bool) {
    let u = trials_unit(cfg);
    let cap = (cfg.max_trials.saturating_sub(n0) / u) * u;
    let m = 1.0 + PILOT_MARGIN_Z / dof.max(1.0).sqrt();
    let want = n0 as f64 * (pilot_stderr * m / target).powi(2);
    if !want.is_finite() || want > cap as f64 {
        return (cap, true);
    }
    let n = (want.ceil() as u64).div_ceil(u) * u;
    (n.clamp(n0, cap), false)
}

/// The standard error the target applies to: the largest over the simulated
/// Eves of the signed ASR's (the paper's Eve, the joint Eve).
pub fn signed_asr_stderr(r: &SimReport) -> Option<f64> {
    [r.asr_empirical_stderr, r.asr_joint_eve_stderr]
        .into_iter()
        .flatten()
        .reduce(f64::max)
}

/// Satterthwaite's degrees of freedom of the pooled variance behind
/// [`signed_asr_stderr`]: (sum_k s_k^2)^2 / sum_k s_k^4 / (B - 1) over the slots'
/// batch-means variances s_k^2 of the Eve whose stderr it is (infinite when
/// every s_k is 0: nothing is random).
pub fn effective_dof(r: &SimReport) -> f64 {
    let joint = r.asr_joint_eve_stderr.is_some()
        && r.asr_joint_eve_stderr >= r.asr_empirical_stderr.or(Some(0.0));
    let b1 = f64::from(r.config.batches.max(2) - 1);
    let (mut sum, mut sum_sq) = (0.0, 0.0);
    for s in &r.per_slot {
        let se = if joint {
            s.rsec_joint_stderr
        } else {
            s.rsec_stderr
        };
        let v = se.unwrap_or(0.0).powi(2);
        sum += v;
        sum_sq += v * v / b1;
    }
    if sum_sq > 0.0 {
        sum * sum / sum_sq
    } else {
        f64::INFINITY
    }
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

/// Run the two-stage rule to `target` (module docs): the pilot, then the main
/// sample whose report is returned, with its [`Precision`] summary.
pub fn simulate_to_target(
    sys: &System,
    sched: &Schedule,
    cfg: &SimConfig,
    target: f64,
    progress: Option<&(dyn Fn(u64) + Sync)>,
    custom: &[CustomMetric],
) -> Result<SimReport> {
    let start = Instant::now();
    let n0 = pilot_trials(cfg);
    let pilot_cfg = SimConfig {
        trials: n0,
        target_stderr: None,
        ..cfg.clone()
    };
    let pilot = simulate_schedule_with(sys, sched, &pilot_cfg, progress, custom)?;
    let none = || Error::internal("precision target: a report without the signed ASR's stderr");
    let s0 = signed_asr_stderr(&pilot).ok_or_else(none)?;
    let (n_main, capped) = main_trials(cfg, n0, s0, effective_dof(&pilot), target);
    let main_cfg = SimConfig {
        trials: n_main,
        target_stderr: None,
        first_batch: cfg.first_batch + u64::from(cfg.batches),
        ..cfg.clone()
    };
    let mut r = simulate_schedule_with(sys, sched, &main_cfg, progress, custom)?;
    let s = signed_asr_stderr(&r).ok_or_else(none)?;
    let symbols = pilot.symbols + r.symbols;
    r.seconds = start.elapsed().as_secs_f64();
    r.ns_per_symbol = r.seconds * 1e9 / symbols.max(1) as f64;
    r.config.target_stderr = Some(target);
    r.precision = Some(Precision {
        target_stderr: target,
        max_trials: cfg.max_trials,
        rounds: 2,
        pilot_trials: n0,
        pilot_stderr: s0,
        pilot_dof: effective_dof(&pilot),
        main_trials: n_main,
        symbols,
        stderr: s,
        capped,
        reached: s <= target,
    });
    Ok(r)
}
