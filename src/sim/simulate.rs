//! The entry points of a link-level run: a fixed number of symbols per slot
//! (`runner.rs`) or, with `cfg.target_stderr`, the two-stage precision rule
//! (`precision.rs`, docs/statistics.md "A precision target").

use super::config::SimConfig;
use super::monitors::DynMonitor;
use super::report::SimReport;
use crate::error::Result;
use crate::model::{Schedule, System};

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

/// [`simulate_schedule`] with the caller's monitors `extra` run after the
/// registered ones (`sim::monitors`; their columns join the outputs).
pub fn simulate_schedule_with(
    sys: &System,
    sched: &Schedule,
    cfg: &SimConfig,
    progress: Option<&(dyn Fn(u64) + Sync)>,
    extra: &[&dyn DynMonitor],
) -> Result<SimReport> {
    match cfg.target_stderr {
        Some(x) => {
            cfg.check()?;
            sched.validate()?;
            super::precision::simulate_to_target(sys, sched, cfg, x, progress, extra)
        }
        None => super::runner::simulate_fixed_trials(sys, sched, cfg, progress, extra),
    }
}
