//! The orchestrator: the rayon runner over (slot, batch) work items and the
//! index-ordered reduction into the report (its settings: `config.rs`).

use super::analytic::{fading_rule, simulated_link};
use super::chain::items::{Run, run_channels};
use super::config::SimConfig;
use super::eves::{ExtraWorlds, eves_report, worst_by_gain};
use super::monitors::{DynMonitor, SlotCtx, reduce_monitors, select};
use super::reduce::{SlotContext, reduce_slot};
use super::report::assemble;
pub use super::report::{SimReport, SlotResult};
use crate::error::{Error, Result};
use crate::model::eve_region::worst_case_asr;
use crate::model::link::g2g_mean_gain;
use crate::model::{Schedule, System, distance};
use rayon::prelude::*;
use std::time::Instant;

/// Largest SNR-like product (Pa h, Pb h, Pb E|g_be|^2) the simulator accepts: 300 dB.
/// The pinned scenario ranges keep every one below 1e15; beyond 1e30 the sums of
/// the estimators would lose their precision.
pub(crate) const MAX_LINK_SNR: f64 = 1e30;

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

/// The fixed-trials run behind [`crate::sim::simulate_schedule_with`]: `cfg.trials`
/// symbols per slot (`cfg.target_stderr` must be None; `sim::precision` runs the
/// precision rule's rounds through this).
pub(crate) fn simulate_fixed_trials(
    sys: &System,
    sched: &Schedule,
    cfg: &SimConfig,
    progress: Option<&(dyn Fn(u64) + Sync)>,
    extra: &[&dyn DynMonitor],
) -> Result<SimReport> {
    cfg.check()?;
    sched.validate()?;
    debug_assert!(cfg.target_stderr.is_none());
    let design = sys;
    let imp = &cfg.impairments;
    let systems: Vec<System> = (0..sched.len())
        .map(|n| imp.simulated_system_at(design, sched.position(n)))
        .collect();
    check_link_snrs(&systems, sched, cfg.g2g_scale, imp.eve_at_worst_point)?;
    let worlds = ExtraWorlds::new(design, sched, cfg);
    for s in &worlds.systems {
        check_link_snrs(s, sched, cfg.g2g_scale, imp.eve_at_worst_point)?;
    }
    let eve_links = worlds.eve_links(sched, cfg);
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
    // The selected monitors (none by default), then the caller's; their slot contexts.
    let mut monitors: Vec<&dyn DynMonitor> = select("simulation.monitors", &cfg.monitors)?;
    monitors.extend_from_slice(extra);
    let ctxs: Vec<SlotCtx> = (0..n_slots)
        .map(|n| SlotCtx {
            slot: n,
            link: &links[n],
            rule: rule.as_ref(),
            an_residual: imp.an_residual,
            target_rate: targets[n],
            coherence_symbols: cfg.coherence_symbols,
            modulation: cfg.modulation,
        })
        .collect();
    let run = Run {
        cfg,
        links: &links,
        targets: &targets,
        monitors: &monitors,
        ctxs: &ctxs,
        progress,
        eve_links: &eve_links,
    };
    // Slots reduce independently (the outage quadrature is ~0.1 s per slot).
    let work = || {
        let (items, eve_outs): (Vec<_>, Vec<_>) =
            run_channels(&run, &systems, sched).into_iter().unzip();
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
                let states: Vec<&[_]> = it.iter().map(|o| o.monitors.as_slice()).collect();
                r.monitors = reduce_monitors(&monitors, &states, &ctxs[n]);
                let eo = &eve_outs[n * nb..(n + 1) * nb];
                let x = worlds.reduce_slot(n, cfg, rule.as_ref(), targets[n], it, eo);
                (r, x)
            })
            .collect::<Vec<(SlotResult, Vec<SlotResult>)>>()
    };
    let per_slot = match &own_pool {
        Some(p) => p.install(work),
        None => work(),
    };
    let seconds = start.elapsed().as_secs_f64();
    let (per_slot, extra_rows): (Vec<SlotResult>, Vec<Vec<SlotResult>>) =
        per_slot.into_iter().unzip();
    let mut report = assemble(per_slot, cfg, threads, mean_g, seconds);
    if !cfg.extra_eves_xy_m.is_empty() {
        // extra_rows is [n][k - 1]; the report holds [k - 1][n].
        let by_eve = (0..cfg.extra_eves_xy_m.len())
            .map(|j| extra_rows.iter().map(|r| r[j].clone()).collect())
            .collect();
        let mut positions = vec![design.eve];
        positions.extend_from_slice(&cfg.extra_eves_xy_m);
        let worst: Vec<usize> = (0..n_slots)
            .map(|n| worst_by_gain(&links, &worlds, n))
            .collect();
        report.eves = Some(eves_report(&report.per_slot, by_eve, positions, &worst));
    }
    let r = imp.eve_uncertainty_m;
    report.asr_worst_case = (r > 0.0).then(|| worst_case_asr(sched, design, r));
    Ok(report)
}
