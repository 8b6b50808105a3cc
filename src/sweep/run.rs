//! Solving and simulating grid points, and running them in parallel on the
//! current rayon pool while one writer consumes the results. Points that differ
//! only in simulation-only fields share one design, solved once per process
//! (the solve cache, docs/hdf5-layout.md "Solve cache").

use super::Grid;
use super::coded::{SweepCoded, point_coded};
use super::eves::eves_values;
use super::field::{design_key, is_simulation_only, scenario_from_table};
use crate::error::{Error, Result};
use crate::model::System;
use crate::scenario::Scenario;
use crate::sim::analytic::asr_analytic;
use crate::sim::fbl::{FblRun, simulated_fbl};
use crate::sim::monitors::scheme_columns;
use crate::sim::rng::sweep_stream;
use crate::sim::{EveMode, SimConfig, SimReport, simulate_schedule};
use crate::solver::{BcdSettings, Solution, solve_scheme_for};
use rayon::prelude::*;
use std::collections::HashMap;
use std::sync::mpsc::{SyncSender, sync_channel};

/// Monte-Carlo summary of one (grid point, scheme). Only the unclipped
/// ("signed") slot means have an unbiased estimate, so the empirical values are
/// those, beside their analytic counterparts (docs/statistics.md); the sweep
/// always simulates Gaussian symbols against both Eves, so every one exists.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepMc {
    pub asr_signed_analytic: f64,
    pub asr_signed_empirical: f64,
    pub asr_signed_stderr: f64,
    pub asr_joint_eve_analytic: f64,
    pub asr_joint_eve_signed_analytic: f64,
    pub asr_joint_eve_signed_empirical: f64,
    pub asr_joint_eve_signed_stderr: f64,
    pub max_abs_z: f64,
    /// Rounds run: 1 with `--trials`, 2 with a precision target (pilot, main).
    pub rounds: f64,
    /// Symbols simulated per slot over the rounds.
    pub symbols_per_slot: f64,
    /// 1 when a precision target was not reached, else 0.
    pub target_not_reached: f64,
    /// The selected monitors' per-scheme values, in the order of
    /// `sim::monitors::scheme_columns` (each a sweep array of its name).
    pub monitors: Vec<f64>,
    /// With extra Eves: the worst-Eve summaries in the order of
    /// `sweep::eves_columns` (empty with one Eve; sweep/eves.rs).
    pub eves: Vec<f64>,
}

/// The selected monitors' per-scheme values of `r`; each must be present (a
/// sweep array has no missing value and no NaN).
fn monitor_values(r: &SimReport, scheme: &str) -> Result<Vec<f64>> {
    scheme_columns(&r.config.monitors)
        .map(|c| {
            r.monitors.get(c.name).ok_or_else(|| {
                Error::internal(format!(
                    "{scheme}: the monitor column {} has no per-scheme value for the sweep file",
                    c.name
                ))
            })
        })
        .collect()
}

/// Short-packet summary of one (grid point, scheme) (docs/fbl.md): the design
/// world's AST and the point's simulated world (Bob and the paper's Eve).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SweepFbl {
    pub ast_ideal: f64,
    pub ast: f64,
    /// 0 when no slot sends (then silent_slots = slots).
    pub ail: f64,
    pub bler_bob: f64,
    /// 0 for closed forms (one fading state per packet).
    pub ast_stderr: f64,
    pub silent_slots: u64,
}

/// Whether a sweep from `base` over `grid` reports short packets: the base
/// sets `fbl.blocklength` or an axis does (docs/fbl.md).
pub(crate) fn sweep_has_fbl(base: &Scenario, grid: &Grid) -> bool {
    base.fbl.blocklength.is_some() || grid.axes.iter().any(|a| a.field == "fbl.blocklength")
}

/// The short-packet summaries of `sols` at point `p` (None without fbl.blocklength).
fn point_fbl(p: &Point, sols: &[Solution]) -> Result<Option<Vec<SweepFbl>>> {
    let Some(targets) = p.sc.fbl.targets() else {
        return Ok(None);
    };
    let imp = p.sc.impairments();
    sols.iter()
        .map(|s| {
            let run = FblRun {
                targets,
                coherence_symbols: p.sc.simulation.coherence_symbols,
                seed: p.sc.simulation.seed,
                stream: sweep_stream(p.k as u64, s.scheme.name()),
                joint: false,
                g2g_scale: 1.0,
            };
            let w = simulated_fbl(&s.scheme.system(&p.sys), &s.schedule, &*s.eve, &imp, &run)?;
            w.ensure_finite(s.scheme.name())?;
            Ok(SweepFbl {
                ast_ideal: w.design.ast,
                ast: w.summary.ast,
                ail: w.summary.ail.unwrap_or(0.0),
                bler_bob: w.summary.bler_bob.unwrap_or(0.0),
                ast_stderr: w.ast_stderr.unwrap_or(0.0),
                silent_slots: w.summary.silent_slots as u64,
            })
        })
        .collect::<Result<Vec<_>>>()
        .map(Some)
}

/// What became of a grid point.
#[derive(Debug, Clone)]
pub enum Outcome {
    /// The point's scenario is invalid (the reason, naming the field).
    Skipped(String),
    /// Every scheme solved, in the grid's scheme order, its `asr_analytic` in
    /// the point's simulated world, and the Monte Carlo if asked.
    Done {
        sols: Vec<Solution>,
        analytic: Vec<f64>,
        mc: Option<Vec<SweepMc>>,
        /// With fbl.blocklength: the short-packet summaries.
        fbl: Option<Vec<SweepFbl>>,
        /// With coding.code: the coded-packet summaries (sweep/coded.rs).
        coded: Option<Vec<SweepCoded>>,
    },
}

/// The result of global grid point `index`.
#[derive(Debug, Clone)]
pub struct PointResult {
    pub index: usize,
    pub outcome: Outcome,
}

/// Simulate `sol` at point `k` with the stream of (k, scheme name) (rng.rs);
/// its `asr_analytic` must be `analytic`, the solver-only value, bit for bit.
fn simulate_one(
    sys: &System,
    sol: &Solution,
    analytic: f64,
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
    if r.asr_analytic.to_bits() != analytic.to_bits() {
        return Err(Error::internal(format!(
            "{}: the Monte Carlo's asr_analytic {} is not the solver-only {analytic}",
            sol.scheme.name(),
            r.asr_analytic
        )));
    }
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
        rounds: r.precision.as_ref().map_or(1.0, |p| f64::from(p.rounds)),
        symbols_per_slot: r
            .precision
            .as_ref()
            .map_or(r.config.trials, |p| p.pilot_trials + p.main_trials)
            as f64,
        target_not_reached: r
            .precision
            .as_ref()
            .map_or(0.0, |p| f64::from(u8::from(!p.reached))),
        monitors: monitor_values(&r, sol.scheme.name())?,
        eves: eves_values(&r, sol.scheme.name())?,
    })
}

/// A valid grid point: its scenario, system and design key (sweep/field/).
struct Point {
    k: usize,
    sc: Scenario,
    sys: System,
    key: String,
}

/// The point `k`, or its skip (an invalid scenario or system is a skip, an
/// internal failure an error).
fn setup(
    base: &toml::Table,
    grid: &Grid,
    k: usize,
) -> Result<std::result::Result<Point, PointResult>> {
    let made = grid.table(base, k).and_then(|t| {
        let key = design_key(&t)?;
        let sc = scenario_from_table(t)?;
        let sys = sc.system()?;
        Ok(Point { k, sc, sys, key })
    });
    match made {
        Ok(p) => Ok(Ok(p)),
        Err(e @ Error::Input { .. }) => Ok(Err(PointResult {
            index: k,
            outcome: Outcome::Skipped(e.to_string()),
        })),
        Err(e) => Err(e),
    }
}

/// Solve every scheme of the grid at `p` (the design: the ideal model).
fn solve_design(p: &Point, grid: &Grid) -> Result<Vec<Solution>> {
    let settings = BcdSettings::of_scenario(&p.sc)?;
    let spec = p.sc.eve_spec();
    Ok(grid
        .schemes
        .iter()
        .map(|&s| solve_scheme_for(&p.sys, s, settings, &spec))
        .collect())
}

/// The point's result from its design `sols`: `asr_analytic` per scheme in the
/// point's simulated world (sim::analytic, the one definition), and the Monte
/// Carlo with `mc` (whose `asr_analytic` must be the same number).
fn finish(p: &Point, sols: Vec<Solution>, mc: Option<&SimConfig>) -> Result<PointResult> {
    let imp = p.sc.impairments();
    let fbl = match point_fbl(p, &sols) {
        Ok(f) => f,
        Err(e @ Error::Input { .. }) => {
            return Ok(PointResult {
                index: p.k,
                outcome: Outcome::Skipped(e.to_string()),
            });
        }
        Err(e) => return Err(e),
    };
    let coded = match point_coded(p.k, &p.sc, &p.sys, &sols) {
        Ok(c) => c,
        Err(e @ Error::Input { .. }) => {
            return Ok(PointResult {
                index: p.k,
                outcome: Outcome::Skipped(e.to_string()),
            });
        }
        Err(e) => return Err(e),
    };
    let analytic: Vec<f64> = sols
        .iter()
        .map(|s| asr_analytic(&s.scheme.system(&p.sys), &s.schedule, &imp))
        .collect();
    let mc = match mc {
        None => None,
        Some(cfg) => {
            let cfg = SimConfig {
                seed: p.sc.simulation.seed,
                coherence_symbols: p.sc.simulation.coherence_symbols,
                carrier_hz: p.sc.channel.carrier_hz,
                impairments: imp,
                // The point's own extra Eves (an axis may move one).
                extra_eves_xy_m: p.sc.geometry.extra_eves_xy_m.clone(),
                ..cfg.clone()
            };
            let sim: Result<Vec<SweepMc>> = sols
                .iter()
                .zip(&analytic)
                .map(|(s, &a)| simulate_one(&p.sys, s, a, p.k, &cfg))
                .collect();
            match sim {
                Ok(v) => Some(v),
                Err(e @ Error::Input { .. }) => {
                    return Ok(PointResult {
                        index: p.k,
                        outcome: Outcome::Skipped(e.to_string()),
                    });
                }
                Err(e) => return Err(e),
            }
        }
    };
    Ok(PointResult {
        index: p.k,
        outcome: Outcome::Done {
            sols,
            analytic,
            mc,
            fbl,
            coded,
        },
    })
}

/// Solve every scheme at point `k` (and simulate with `mc`), without the cache.
pub fn compute_point(
    base: &toml::Table,
    grid: &Grid,
    k: usize,
    mc: Option<&SimConfig>,
) -> Result<PointResult> {
    match setup(base, grid, k)? {
        Err(skip) => Ok(skip),
        Ok(p) => {
            let sols = solve_design(&p, grid)?;
            finish(&p, sols, mc)
        }
    }
}

/// The points of `pending` grouped by design: equal indices on every axis
/// that is not simulation-only (sweep/field/), in order of their first point.
/// With `cached = false` every point is its own group.
pub fn design_groups(grid: &Grid, pending: &[usize], cached: bool) -> Vec<Vec<usize>> {
    if !cached {
        return pending.iter().map(|&k| vec![k]).collect();
    }
    let design: Vec<bool> = grid
        .axes
        .iter()
        .map(|a| !is_simulation_only(&a.field))
        .collect();
    let mut at: HashMap<Vec<usize>, usize> = HashMap::new();
    let mut groups: Vec<Vec<usize>> = Vec::new();
    for &k in pending {
        let id: Vec<usize> = grid
            .multi_index(k)
            .into_iter()
            .zip(&design)
            .filter_map(|(i, &d)| d.then_some(i))
            .collect();
        let g = *at.entry(id).or_insert_with(|| {
            groups.push(Vec::new());
            groups.len() - 1
        });
        groups[g].push(k);
    }
    groups
}

/// Compute the points of one design group: the design is solved once, at the
/// group's first valid point, and reused at every point whose design key is
/// the same text (a point with another key, which the grouping never makes,
/// would be solved itself). The points after the first run in parallel.
pub(crate) fn compute_group(
    base: &toml::Table,
    grid: &Grid,
    pts: &[usize],
    mc: Option<&SimConfig>,
    tx: &SyncSender<PointResult>,
) -> Result<()> {
    let send = |tx: &SyncSender<PointResult>, r| {
        tx.send(r)
            .map_err(|_| Error::internal("the sweep writer stopped"))
    };
    let mut design: Option<(String, Vec<Solution>)> = None;
    let mut first = 0;
    while design.is_none() && first < pts.len() {
        let k = pts[first];
        first += 1;
        match setup(base, grid, k)? {
            Err(skip) => send(tx, skip)?,
            Ok(p) => {
                let sols = solve_design(&p, grid)?;
                send(tx, finish(&p, sols.clone(), mc)?)?;
                design = Some((p.key, sols));
            }
        }
    }
    pts[first..]
        .par_iter()
        .try_for_each_with(tx.clone(), |tx, &k| {
            let r = match setup(base, grid, k)? {
                Err(skip) => skip,
                Ok(p) => match &design {
                    Some((key, sols)) if *key == p.key => finish(&p, sols.clone(), mc)?,
                    _ => finish(&p, solve_design(&p, grid)?, mc)?,
                },
            };
            send(tx, r)
        })
}

/// Compute the design `groups` in parallel on the current rayon pool (each
/// group with [`compute_group`]) and hand each point's result to `sink` on one
/// writer thread as it finishes (at most `2 x threads` results in flight:
/// memory bounded by a few points).
pub fn run_points<S>(
    base: &toml::Table,
    grid: &Grid,
    groups: &[Vec<usize>],
    mc: Option<&SimConfig>,
    sink: S,
) -> Result<()>
where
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
        let work = groups
            .par_iter()
            .try_for_each_with(tx, |tx, pts| compute_group(base, grid, pts, mc, tx));
        let written = writer
            .join()
            .unwrap_or_else(|_| Err(Error::internal("the sweep writer panicked")));
        // The writer's own error explains a send failure; report it first.
        written.and(work)
    })
}
