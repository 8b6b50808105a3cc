//! The precision target (`--target-stderr`): a two-stage rule that keeps the
//! 95 % interval honest (docs/statistics.md "A precision target").
//!
//! Round 1, the pilot: a fixed `pilot_trials` symbols per slot in the batch index
//! range [0, B). Its standard error s0 of the signed ASR fixes the main sample's
//! size; round 2, the main sample: that many fresh symbols per slot in the batch
//! index range [B, 2B) (independent streams). Only the main sample gives the
//! estimate, its standard error and its interval: given its size it is an
//! ordinary fixed-trials run, whose size depends on the pilot alone.

pub(crate) use super::config::{DEFAULT_MAX_TRIALS, pilot_trials};
use super::config::{SimConfig, trials_unit};
use super::monitors::DynMonitor;
pub(crate) use super::report::Precision;
use super::report::SimReport;
use super::runner::simulate_fixed_trials;
use crate::error::{Error, Result};
use crate::model::{Schedule, System};
use std::time::Instant;

/// The main sample is sized for the target divided by 1 + z / sqrt(nu), nu the
/// pilot variance's degrees of freedom ([`effective_dof`]), with this z: the main
/// sample's own standard error (an estimate, as the pilot's is) is then <= the
/// target in about 95 % of runs (docs/statistics.md "A precision target").
pub(crate) const PILOT_MARGIN_Z: f64 = 1.645;

pub(crate) use crate::scenario::limits::MAX_TARGET_STDERR;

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
pub(crate) fn signed_asr_stderr(r: &SimReport) -> Option<f64> {
    [r.asr_empirical_stderr, r.asr_joint_eve_stderr]
        .into_iter()
        .flatten()
        .reduce(f64::max)
}

/// Satterthwaite's degrees of freedom of the pooled variance behind
/// [`signed_asr_stderr`]: (sum_k s_k^2)^2 / sum_k s_k^4 / (B - 1) over the slots'
/// batch-means variances s_k^2 of the Eve whose stderr it is (infinite when
/// every s_k is 0: nothing is random).
pub(crate) fn effective_dof(r: &SimReport) -> f64 {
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

/// Run the two-stage rule to `target` (module docs): the pilot, then the main
/// sample whose report is returned, with its [`Precision`] summary.
pub(crate) fn simulate_to_target(
    sys: &System,
    sched: &Schedule,
    cfg: &SimConfig,
    target: f64,
    progress: Option<&(dyn Fn(u64) + Sync)>,
    extra: &[&dyn DynMonitor],
) -> Result<SimReport> {
    let start = Instant::now();
    let n0 = pilot_trials(cfg);
    let pilot_cfg = SimConfig {
        trials: n0,
        target_stderr: None,
        ..cfg.clone()
    };
    let pilot = simulate_fixed_trials(sys, sched, &pilot_cfg, progress, extra)?;
    let none = || Error::internal("precision target: a report without the signed ASR's stderr");
    let s0 = signed_asr_stderr(&pilot).ok_or_else(none)?;
    let (n_main, capped) = main_trials(cfg, n0, s0, effective_dof(&pilot), target);
    let main_cfg = SimConfig {
        trials: n_main,
        target_stderr: None,
        first_batch: cfg.first_batch + u64::from(cfg.batches),
        ..cfg.clone()
    };
    let mut r = simulate_fixed_trials(sys, sched, &main_cfg, progress, extra)?;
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
