//! Solving and simulating one grid point, and running a list of points in
//! parallel on the current rayon pool while one writer consumes the results.

use super::Grid;
use crate::error::{Error, Result};
use crate::sim::rng::sweep_stream;
use crate::sim::{EveMode, SimConfig, simulate_schedule};
use crate::solver::{Solution, solve_scheme_at};
use rayon::prelude::*;
use std::sync::mpsc::sync_channel;

/// Monte-Carlo summary of one (grid point, scheme). Only the unclipped
/// ("signed") slot means have an unbiased estimate, so the empirical values are
/// those, beside their analytic counterparts (docs/statistics.md); the sweep
/// always simulates Gaussian symbols against both Eves, so every one exists.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SweepMc {
    pub asr_signed_analytic: f64,
    pub asr_signed_empirical: f64,
    pub asr_signed_stderr: f64,
    pub asr_joint_eve_analytic: f64,
    pub asr_joint_eve_signed_analytic: f64,
    pub asr_joint_eve_signed_empirical: f64,
    pub asr_joint_eve_signed_stderr: f64,
    pub max_abs_z: f64,
}

/// What became of a grid point.
#[derive(Debug, Clone)]
pub enum Outcome {
    /// The point's scenario is invalid (the reason, naming the field).
    Skipped(String),
    /// Every scheme solved, in the grid's scheme order, and simulated if asked.
    Done {
        sols: Vec<Solution>,
        mc: Option<Vec<SweepMc>>,
    },
}

/// The result of global grid point `index`.
#[derive(Debug, Clone)]
pub struct PointResult {
    pub index: usize,
    pub outcome: Outcome,
}

/// Simulate `sol` at point `k` with the stream of (k, scheme name) (rng.rs).
fn simulate_one(
    sys: &crate::model::System,
    sol: &Solution,
    k: usize,
    cfg: &SimConfig,
) -> Result<SweepMc> {
    let c = SimConfig {
        stream: sweep_stream(k as u64, sol.scheme.name()),
        eve: EveMode::Both,
        threads: None,
        ..cfg.clone()
    };
    let r = simulate_schedule(&sol.scheme.system(sys), &sol.schedule, &c, None)?;
    let missing = |what: &str| Error::internal(format!("sweep Monte Carlo without {what}"));
    Ok(SweepMc {
        asr_signed_analytic: r.asr_signed_analytic,
        asr_signed_empirical: r.asr_signed_empirical.ok_or_else(|| missing("the ASR"))?,
        asr_signed_stderr: r
            .asr_empirical_stderr
            .ok_or_else(|| missing("its stderr"))?,
        asr_joint_eve_analytic: r
            .asr_joint_eve_analytic
            .ok_or_else(|| missing("joint Eve"))?,
        asr_joint_eve_signed_analytic: r
            .asr_joint_eve_signed_analytic
            .ok_or_else(|| missing("joint Eve"))?,
        asr_joint_eve_signed_empirical: r
            .asr_joint_eve_signed_empirical
            .ok_or_else(|| missing("joint Eve"))?,
        asr_joint_eve_signed_stderr: r.asr_joint_eve_stderr.ok_or_else(|| missing("joint Eve"))?,
        max_abs_z: r.max_abs_z,
    })
}

/// Solve every scheme at point `k` (and simulate with `mc`); an invalid
/// scenario or system at the point is a skip, an internal failure an error.
pub fn compute_point(
    base: &toml::Table,
    grid: &Grid,
    k: usize,
    mc: Option<&SimConfig>,
) -> Result<PointResult> {
    let skip = |e: Error| match e {
        Error::Input { .. } => Ok(PointResult {
            index: k,
            outcome: Outcome::Skipped(e.to_string()),
        }),
        other => Err(other),
    };
    let sc = match grid.scenario(base, k) {
        Ok(s) => s,
        Err(e) => return skip(e),
    };
    let sys = match sc.system() {
        Ok(s) => s,
        Err(e) => return skip(e),
    };
    let sols: Vec<Solution> = grid
        .schemes
        .iter()
        .map(|&s| solve_scheme_at(&sys, s, (&sc.solver).into(), sc.geometry.eve_uncertainty_m))
        .collect();
    let mc = match mc {
        None => None,
        Some(cfg) => {
            let cfg = SimConfig {
                seed: sc.simulation.seed,
                coherence_symbols: sc.simulation.coherence_symbols,
                carrier_hz: sc.channel.carrier_hz,
                // The point's simulated world (e.g. the uncertainty radius of an axis).
                impairments: sc.impairments(),
                ..cfg.clone()
            };
            match sols
                .iter()
                .map(|s| simulate_one(&sys, s, k, &cfg))
                .collect()
            {
                Ok(v) => Some(v),
                Err(e) => return skip(e),
            }
        }
    };
    Ok(PointResult {
        index: k,
        outcome: Outcome::Done { sols, mc },
    })
}

/// Compute `pending` points in parallel on the current rayon pool and hand
/// each result to `sink` on one writer thread as it finishes (at most
/// `2 x threads` results in flight: memory bounded by a few points).
pub fn run_points<C, S>(pending: &[usize], compute: C, sink: S) -> Result<()>
where
    C: Fn(usize) -> Result<PointResult> + Sync,
    S: FnMut(PointResult) -> Result<()> + Send,
{
    let (tx, rx) = sync_channel::<PointResult>(2 * rayon::current_num_threads());
    std::thread::scope(|scope| {
        let writer = scope.spawn(move || -> Result<()> {
            let mut sink = sink;
            for r in rx {
                sink(r)?;
            }
            Ok(())
        });
        let work = pending.par_iter().try_for_each_with(tx, |tx, &k| {
            let r = compute(k)?;
            tx.send(r)
                .map_err(|_| Error::internal("the sweep writer stopped"))
        });
        let written = writer
            .join()
            .unwrap_or_else(|_| Err(Error::internal("the sweep writer panicked")));
        // The writer's own error explains a send failure; report it first.
        written.and(work)
    })
}
