//! The `sweep` study's plan: the grid, the Monte-Carlo settings and the shard,
//! checked against the sweep bounds before any work; the points a shard owns;
//! a time estimate from a short calibration; and the run over pending points.

use crate::error::Result;
use crate::scenario::Scenario;
use crate::sim::SimConfig;
use crate::sweep::{
    Counts, Grid, Outcome, PointResult, compute_point, design_groups, run_points, scenario_table,
};
use std::time::Instant;

/// Everything a sweep needs, checked before any work.
#[derive(Debug, Clone)]
pub struct SweepPlan {
    pub base: Scenario,
    pub grid: Grid,
    /// The Monte Carlo at every point, if any.
    pub mc: Option<SimConfig>,
    /// This run's shard (K, N): the points k with k mod N = K.
    pub shard: (u64, u64),
    pub counts: Counts,
    /// max_iterations + 1 over the base and any solver.max_iterations axis.
    pub history_length: usize,
}

impl SweepPlan {
    /// The plan of `grid` on `base`, its size and axes checked (exit 2 naming
    /// the field before any work); `mc`, if given, is checked too.
    pub fn new(
        base: Scenario,
        grid: Grid,
        mc: Option<SimConfig>,
        shard: (u64, u64),
    ) -> Result<Self> {
        if let Some(c) = &mc {
            c.check()?;
        }
        let history_length = grid
            .axes
            .iter()
            .filter(|a| a.field == "solver.max_iterations")
            .flat_map(|a| a.values.iter().copied())
            .fold(base.solver.max_iterations as f64, f64::max)
            .min(1e6) as usize
            + 1;
        let trials = mc.as_ref().map_or(0, |c| c.trials);
        let counts = grid.check_size(base.mobility.slots, history_length as u64, trials)?;
        grid.check_axes(&base)?;
        Ok(SweepPlan {
            base,
            grid,
            mc,
            shard,
            counts,
            history_length,
        })
    }

    /// The global indices of this shard's points.
    pub fn shard_points(&self) -> Vec<usize> {
        let (k, n) = self.shard;
        (k as usize..self.grid.points())
            .step_by(n as usize)
            .collect()
    }

    /// Compute the `pending` points (global indices) on the current pool, each
    /// distinct design solved once (the solve cache), handing each result to
    /// `sink` as it is done; the order of the results does not change them.
    pub fn run(
        &self,
        pending: &[usize],
        sink: impl FnMut(PointResult) -> Result<()> + Send,
    ) -> Result<()> {
        let table = scenario_table(&self.base)?;
        let groups = design_groups(&self.grid, pending, true);
        run_points(&table, &self.grid, &groups, self.mc.as_ref(), sink)
    }
}

/// The size of a shard and the time it should take (`sweep --dry-run`).
#[derive(Debug, Clone, PartialEq)]
pub struct DryRunEstimate {
    pub shard_points: usize,
    pub shard_solves: usize,
    /// Distinct designs among the shard's points, each solved once.
    pub shard_designs: usize,
    pub shard_symbols: f64,
    pub threads: usize,
    /// Seconds to solve one point, and to simulate it with the plan's trials.
    pub calibration_solve_seconds: f64,
    pub calibration_simulate_seconds: f64,
    pub estimated_seconds: f64,
}

impl DryRunEstimate {
    /// Calibrate on the shard's first non-skipped point (solved, and simulated
    /// with at most 2e4 trials, scaled to the plan's) and scale to the shard
    /// on the current pool.
    pub fn of(p: &SweepPlan) -> Result<Self> {
        let pts = p.shard_points();
        let cal = p.mc.as_ref().map(|c| SimConfig {
            trials: c.trials.min(20_000),
            ..c.clone()
        });
        let (solve, mc) = calibrate(p, &pts, cal.as_ref())?;
        let scale =
            p.mc.as_ref()
                .zip(cal.as_ref())
                .map_or(0.0, |(c, k)| c.trials as f64 / k.trials as f64);
        let threads = rayon::current_num_threads();
        let share = pts.len() as f64 / p.counts.points.max(1) as f64;
        let designs = design_groups(&p.grid, &pts, true).len();
        let est = (solve * designs as f64 + mc * scale * pts.len() as f64) / threads as f64;
        Ok(DryRunEstimate {
            shard_points: pts.len(),
            shard_solves: pts.len() * p.grid.schemes.len(),
            shard_designs: designs,
            shard_symbols: p.counts.symbols * share,
            threads,
            calibration_solve_seconds: solve,
            calibration_simulate_seconds: mc * scale,
            estimated_seconds: est,
        })
    }
}

/// Seconds to solve, and to simulate with `cal` trials, one point that is not
/// skipped (the first of up to five of the shard's points).
fn calibrate(p: &SweepPlan, pts: &[usize], cal: Option<&SimConfig>) -> Result<(f64, f64)> {
    let table = scenario_table(&p.base)?;
    for &k in pts.iter().take(5) {
        let t0 = Instant::now();
        if let Outcome::Skipped(_) = compute_point(&table, &p.grid, k, None)?.outcome {
            continue;
        }
        let solve = t0.elapsed().as_secs_f64();
        let Some(cal) = cal else {
            return Ok((solve, 0.0));
        };
        let t1 = Instant::now();
        compute_point(&table, &p.grid, k, Some(cal))?;
        return Ok((solve, (t1.elapsed().as_secs_f64() - solve).max(0.0)));
    }
    Ok((0.0, 0.0))
}
