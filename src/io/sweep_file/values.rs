//! The values one finished point writes into each per-scheme, per-slot and
//! per-iteration array of a sweep file (docs/hdf5-layout.md, "Arrays").

use crate::error::{Error, Result};
use crate::sim::monitors::scheme_columns;
use crate::solver::Solution;
use crate::sweep::{SweepFbl, SweepMc, eves_columns};

/// The per-scheme f64 array `name` of a point (None: not a per-scheme f64 array,
/// or a Monte-Carlo one without the Monte Carlo); `mc` is the Monte Carlo and
/// the selected monitors.
pub(super) fn scheme_values(
    sols: &[Solution],
    analytic: &[f64],
    (mc, monitors): (Option<&[SweepMc]>, &[String]),
    fbl: Option<&[SweepFbl]>,
    name: &str,
) -> Option<Vec<f64>> {
    let s = |f: fn(&Solution) -> f64| Some(sols.iter().map(f).collect());
    let m = |f: fn(&SweepMc) -> f64| mc.map(|m| m.iter().map(f).collect());
    let b = |f: fn(&SweepFbl) -> f64| fbl.map(|m| m.iter().map(f).collect());
    match name {
        "asr" => s(|x| x.asr),
        "asr_worst_case" => s(|x| x.asr_worst_case),
        // The paper's closed form at the designed Eve: simulate's asr_ideal.
        "asr_ideal" => s(|x| x.asr_ideal),
        "asr_analytic" => Some(analytic.to_vec()),
        "solve_seconds" => s(|x| x.seconds),
        "asr_signed_analytic" => m(|x| x.asr_signed_analytic),
        "asr_signed_empirical" => m(|x| x.asr_signed_empirical),
        "asr_signed_stderr" => m(|x| x.asr_signed_stderr),
        "asr_joint_eve_analytic" => m(|x| x.asr_joint_eve_analytic),
        "asr_joint_eve_signed_analytic" => m(|x| x.asr_joint_eve_signed_analytic),
        "asr_joint_eve_signed_empirical" => m(|x| x.asr_joint_eve_signed_empirical),
        "asr_joint_eve_signed_stderr" => m(|x| x.asr_joint_eve_signed_stderr),
        "max_abs_z" => m(|x| x.max_abs_z),
        "mc_rounds" => m(|x| x.rounds),
        "mc_symbols_per_slot" => m(|x| x.symbols_per_slot),
        "mc_target_not_reached" => m(|x| x.target_not_reached),
        "ast_ideal" => b(|x| x.ast_ideal),
        "ast" => b(|x| x.ast),
        "ast_stderr" => b(|x| x.ast_stderr),
        "ail" => b(|x| x.ail),
        "bler_bob" => b(|x| x.bler_bob),
        _ => monitor_values(mc, monitors, name).or_else(|| eves_values(mc, name)),
    }
}

/// The per-scheme values of the worst-Eve array `name` (`sweep::eves_columns`,
/// with the Monte Carlo and extra Eves).
fn eves_values(mc: Option<&[SweepMc]>, name: &str) -> Option<Vec<f64>> {
    let k = eves_columns().position(|c| c.name == name)?;
    mc?.iter().map(|x| x.eves.get(k).copied()).collect()
}

/// The per-scheme values of the monitor column `name` (the arrays of
/// `sim::monitors::scheme_columns` of the selection `monitors`, with the Monte Carlo).
fn monitor_values(mc: Option<&[SweepMc]>, monitors: &[String], name: &str) -> Option<Vec<f64>> {
    let k = scheme_columns(monitors).position(|c| c.name == name)?;
    mc?.iter().map(|x| x.monitors.get(k).copied()).collect()
}

pub(super) fn count_values(
    sols: &[Solution],
    fbl: Option<&[SweepFbl]>,
    name: &str,
) -> Result<Vec<u64>> {
    if name == "silent_slots" {
        return fbl
            .map(|f| f.iter().map(|x| x.silent_slots).collect())
            .ok_or_else(|| Error::internal("no short-packet values for silent_slots"));
    }
    Ok(sols
        .iter()
        .map(|s| match name {
            "iterations" => s.iterations,
            "trajectory_almost_solved" => s.stats.almost_solved,
            "trajectory_failures" => s.stats.trajectory_failures,
            _ => s.stats.rejected_steps,
        } as u64)
        .collect())
}

pub(super) fn slot_values(sols: &[Solution], name: &str) -> Vec<f64> {
    sols.iter()
        .flat_map(|s| {
            let v = match name {
                "x" => &s.schedule.x,
                "y" => &s.schedule.y,
                "pa" => &s.schedule.pa,
                "pb" => &s.schedule.pb,
                _ => &s.schedule.alpha,
            };
            v.iter().copied()
        })
        .collect()
}

/// The true ASR per iteration, padded with the final value to `len` entries
/// (the `iterations` array says where each run stopped).
pub(super) fn history_values(sols: &[Solution], len: usize) -> Vec<f64> {
    sols.iter()
        .flat_map(|s| {
            let h = &s.history;
            (0..len).map(move |k| {
                h.get(k.min(h.len().saturating_sub(1)))
                    .copied()
                    .unwrap_or(s.asr)
            })
        })
        .collect()
}
