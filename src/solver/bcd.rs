//! The BCD driver of Algorithm 1, as `init / next_iter / terminate` with a
//! typed termination reason. Every block update is evaluated with the TRUE ASR
//! (eq. (12)) against the run's Eve model (`model::eve`, which the driver
//! does not inspect); a step that would lower it is rejected, so the recorded history
//! is non-decreasing by construction and the tests check that the surrogates
//! make rejections rare.

use super::alpha::optimize_alpha_against;
use super::clarabel_reuse::SolverCache;
use super::extrapolate::extrapolate;
use super::fbl_blocks::ast_block;
use super::objective::Objective;
use super::observer::{BlockOutcome, BlockResult, IterationState, Observer};
use super::power_alice::optimize_alice_power_against;
use super::power_bob::optimize_bob_power;
use super::schemes::{Block, Scheme};
pub use super::settings::BcdSettings;
pub use super::stop::{BcdStats, StopReason};
use super::trajectory::{TrajectoryStatus, optimize_trajectory_reusing};
use crate::model::{Schedule, SharedEve, System};

/// State of a running BCD.
#[derive(Debug, Clone)]
pub struct Bcd {
    pub(crate) scheme: Scheme,
    /// The system as the scheme sees it (TDPC's budget).
    pub(crate) system: System,
    pub(crate) settings: BcdSettings,
    /// The Eve model every block and the acceptance test use.
    pub(crate) eve: SharedEve,
    /// What the blocks and the acceptance test maximise (the ASR, or
    /// FJTDORA's design-world AST).
    pub(crate) objective: Objective,
    pub(crate) schedule: Schedule,
    /// True objective (ASR, or AST for FJTDORA) against `eve`.
    pub(crate) asr: f64,
    /// True objective at the start (index 0) and after every iteration.
    pub(crate) history: Vec<f64>,
    pub(crate) stats: BcdStats,
    /// Whether the last iteration accepted any change to the schedule.
    changed: bool,
    /// A block that failed in the last iteration, and why.
    failure: Option<(Block, String)>,
    /// Whether the final tight phase (tolerance epsilon * TIGHT_FACTOR) runs.
    tight: bool,
    /// The trajectory steps' clarabel set-ups, reused between iterations
    /// (taken from the thread's pool and given back when the run ends).
    solver_cache: SolverCache,
    /// The block updates of the current iteration (for the observer).
    steps: Vec<BlockResult>,
}

/// The final phase's tolerance relative to epsilon (docs/solver.md,
/// "Stopping rule"): the block updates can creep along a valley with gains
/// far below epsilon for a few iterations before they speed up again.
pub(crate) const TIGHT_FACTOR: f64 = 1e-3;

/// The inner passes of the cheap blocks continue (up to `inner_passes`) while
/// their estimated remaining gain exceeds this fraction of the ASR: fixed,
/// not tied to epsilon, so a looser epsilon does not change the path the
/// iterations take, only where they stop.
pub(crate) const INNER_TOLERANCE: f64 = 1e-12;

/// Passes of FJTDORA's (exact) power and split blocks per iteration, at most.
pub(crate) const AST_PASSES: usize = 2;

impl Bcd {
    /// Algorithm 1, step 1: the scheme's feasible starting point.
    pub fn init(sys: &System, scheme: Scheme, settings: BcdSettings, eve: SharedEve) -> Self {
        Bcd::init_at(sys, scheme, settings, eve, scheme.initial_schedule(sys))
    }

    /// Start from a given schedule (feasible for the scheme's system).
    pub fn init_at(
        sys: &System,
        scheme: Scheme,
        settings: BcdSettings,
        eve: SharedEve,
        schedule: Schedule,
    ) -> Self {
        let system = scheme.system(sys);
        // A scheme whose targets are missing runs as its ASR twin; `solve`
        // refuses it before (`check_schemes_runnable`).
        let objective = Objective::of(scheme, settings.fbl).unwrap_or(Objective::Asr);
        let asr = objective.value(&*eve, &schedule, &system);
        Bcd {
            scheme,
            system,
            settings,
            eve,
            objective,
            schedule,
            asr,
            history: vec![asr],
            stats: BcdStats::default(),
            changed: false,
            failure: None,
            tight: false,
            solver_cache: SolverCache::pooled(),
            steps: Vec::new(),
        }
    }

    /// The current schedule.
    pub fn schedule(&self) -> &Schedule {
        &self.schedule
    }

    /// The true ASR against the run's Eve model at the start and after every iteration.
    pub fn history(&self) -> &[f64] {
        &self.history
    }

    /// Accept `candidate` if it does not lower the true ASR.
    fn offer(&mut self, candidate: Schedule) {
        if !candidate.is_finite() {
            self.stats.rejected_steps += 1;
            return;
        }
        let asr = self.objective.value(&*self.eve, &candidate, &self.system);
        if asr >= self.asr {
            self.changed |= candidate != self.schedule;
            self.schedule = candidate;
            self.asr = asr;
        } else {
            self.stats.rejected_steps += 1;
        }
    }

    /// [`Bcd::update_block`], recording what it did for the observer.
    fn update(&mut self, block: Block) {
        let rejected = self.stats.rejected_steps;
        self.update_block(block);
        self.record(Some(block), rejected);
    }

    /// The outcome of the step just taken (`rejected`: the count before it).
    fn record(&mut self, block: Option<Block>, rejected: usize) {
        let outcome = match &self.failure {
            Some((b, why)) if Some(*b) == block => BlockOutcome::Failed(why.clone()),
            _ if self.stats.rejected_steps > rejected => BlockOutcome::Rejected,
            _ => BlockOutcome::Accepted,
        };
        self.steps.push(BlockResult {
            block,
            outcome,
            objective: self.asr,
        });
    }

    fn update_block(&mut self, block: Block) {
        let mut c = self.schedule.clone();
        let eve = &*self.eve;
        let fbl = match self.objective {
            Objective::Ast(t) => Some(t),
            Objective::Asr => None,
        };
        if let Some(t) = &fbl
            && let Some(step) = ast_block(block, &self.system, eve, &self.schedule, t)
        {
            match step {
                Ok(c) => self.offer(c),
                Err(e) => {
                    self.stats.power_failures += 1;
                    self.stats.last_failure = Some(e.to_string());
                    self.failure = Some((block, e.to_string()));
                }
            }
            return;
        }
        let power = match block {
            Block::AlicePower => optimize_alice_power_against(&self.system, eve, &self.schedule)
                .map(|a| c.pa = a.power),
            Block::BobPower => {
                optimize_bob_power(&self.system, &self.schedule).map(|a| c.pb = a.power)
            }
            Block::Alpha => {
                c.alpha = optimize_alpha_against(&self.system, eve, &self.schedule);
                Ok(())
            }
            Block::Trajectory => {
                let cache = &mut self.solver_cache;
                let step = optimize_trajectory_reusing(
                    &self.system,
                    eve,
                    &self.schedule,
                    cache,
                    fbl.as_ref(),
                );
                self.stats.clarabel_seconds += step.clarabel_seconds;
                let phase = usize::from(self.tight);
                self.stats.clarabel_solves[phase] += step.attempts as usize;
                self.stats.ipm_iterations[phase] += step.clarabel_iterations as usize;
                if step.attempts > 1 {
                    self.stats.trajectory_fallbacks += 1;
                }
                match step.status {
                    TrajectoryStatus::Solved => {}
                    TrajectoryStatus::AlmostSolved => self.stats.almost_solved += 1,
                    TrajectoryStatus::Failed(why) => {
                        self.stats.trajectory_failures += 1;
                        self.stats.last_failure = Some(why.clone());
                        self.failure = Some((block, why));
                        return;
                    }
                }
                c.set_trajectory(&step.trajectory);
                Ok(())
            }
        };
        if let Err(e) = power {
            self.stats.power_failures += 1;
            self.stats.last_failure = Some(e.to_string());
            self.failure = Some((block, e.to_string()));
            return;
        }
        self.offer(c);
    }

    /// One BCD iteration (Algorithm 1, steps 3-6): the power and split blocks
    /// (repeated up to `inner_passes` times while they gain), then the
    /// trajectory; returns the new true ASR.
    pub fn next_iter(&mut self) -> f64 {
        self.changed = false;
        self.failure = None;
        self.steps.clear();
        let start = self.schedule.clone();
        let blocks = self.scheme.blocks();
        let cheap = || blocks.iter().filter(|&&b| b != Block::Trajectory);
        let mut last_gain = f64::INFINITY;
        let passes = match self.objective {
            Objective::Asr => self.settings.inner_passes,
            // FJTDORA's blocks are exact maximisations: a second pass still
            // gains, more do not (docs/fjtdora.md, "Passes").
            Objective::Ast(_) => self.settings.inner_passes.min(AST_PASSES),
        };
        for _ in 0..passes.max(1) {
            let before = self.asr;
            for &b in cheap() {
                self.update(b);
            }
            // Stop the passes when their geometric tail (as in
            // `remaining_gain_estimate`) is below epsilon / 10 (relative).
            let gain = self.asr - before;
            let r = gain / last_gain;
            let tail = if gain <= 0.0 {
                0.0
            } else if r < 1.0 {
                gain / (1.0 - r)
            } else {
                f64::INFINITY
            };
            last_gain = gain;
            if cheap().next().is_none() || tail <= INNER_TOLERANCE * self.asr {
                break;
            }
        }
        if blocks.contains(&Block::Trajectory) {
            self.update(Block::Trajectory);
        }
        let (sys, eve, obj) = (&self.system, &*self.eve, self.objective);
        let value = |s: &Schedule| obj.value(eve, s, sys);
        if let Some((c, _)) = extrapolate(sys, &value, blocks, &self.schedule, &start, self.asr) {
            self.stats.extrapolations += 1;
            let rejected = self.stats.rejected_steps;
            self.offer(c);
            self.record(None, rejected);
        }
        self.history.push(self.asr);
        self.asr
    }

    /// Estimated ASR still to gain (docs/solver.md, "Stopping rule"): with the
    /// last two gains `g_k`, `g_{k-1}` and their ratio `r = g_k / g_{k-1}`, the
    /// geometric tail `g_k / (1 - r)` (infinite when `r >= 1`: the gains are
    /// not shrinking, so a small step is a plateau, not convergence); after
    /// the first iteration, `2 g_1`. Zero when the last iteration gained nothing.
    fn remaining_gain_estimate(&self) -> f64 {
        let h = &self.history;
        let k = h.len() - 1;
        let g = h[k] - h[k - 1];
        if g <= 0.0 {
            return 0.0;
        }
        if k < 2 {
            return 2.0 * g;
        }
        let r = g / (h[k - 1] - h[k - 2]);
        if r.is_finite() && r < 1.0 {
            g / (1.0 - r)
        } else {
            f64::INFINITY
        }
    }

    /// The current relative tolerance: epsilon, then epsilon * TIGHT_FACTOR.
    fn tolerance(&self) -> f64 {
        if self.tight {
            self.settings.epsilon * TIGHT_FACTOR
        } else {
            self.settings.epsilon
        }
    }

    /// Whether to stop, and why (Algorithm 1, step 7). Converged means: the
    /// estimated remaining gain fell below epsilon, and then below
    /// epsilon * TIGHT_FACTOR in the final phase (at once if the same positive
    /// estimate already is), or the last iteration changed nothing (a fixed point).
    pub fn terminate(&mut self) -> Option<StopReason> {
        if self.scheme.blocks().is_empty() {
            return Some(StopReason::NothingToOptimise);
        }
        let k = self.history.len() - 1;
        if k == 0 {
            if self.system.budget.pa_bar <= 0.0 {
                return Some(StopReason::Degenerate(
                    "Alice's average power is 0 (power.lambda = 0 or P_ave = 0): the ASR is 0"
                        .into(),
                ));
            }
            return None;
        }
        if let Some((block, reason)) = &self.failure {
            let (iteration, reason) = (k, reason.clone());
            return Some(match block {
                Block::Trajectory => StopReason::TrajectoryFailed { iteration, reason },
                _ => StopReason::PowerFailed { iteration, reason },
            });
        }
        let (prev, now) = (self.history[k - 1], self.history[k]);
        if now <= 0.0 && prev <= 0.0 {
            // A zero-rate iteration that still moved the schedule (e.g. alpha
            // leaving 0) may open the way for the next one.
            if self.changed && k < self.settings.max_iterations {
                return None;
            }
            let what = match self.objective {
                Objective::Asr => "ASR",
                Objective::Ast(_) => "short-packet AST",
            };
            return Some(StopReason::Degenerate(format!(
                "the {what} is 0 and no block raises it"
            )));
        }
        if !self.changed {
            // The iteration accepted no change: every later one would repeat
            // it exactly (each block reads only the schedule), a fixed point.
            return Some(StopReason::Converged);
        }
        let estimate = self.remaining_gain_estimate();
        if estimate < self.tolerance() * now {
            // The tail bound may already meet the final tolerance when phase 1
            // ends; a zero gain (estimate 0) from a changed schedule does not.
            let tight_met = estimate > 0.0 && estimate < self.settings.epsilon * TIGHT_FACTOR * now;
            if self.tight || tight_met {
                return Some(StopReason::Converged);
            }
            self.tight = true;
        }
        if k >= self.settings.max_iterations {
            return Some(StopReason::MaxIterations);
        }
        None
    }
}

impl Bcd {
    /// The state after the last iteration, as the observer sees it.
    pub fn iteration_state(&self) -> IterationState<'_> {
        IterationState {
            scheme: self.scheme,
            iteration: self.history.len() - 1,
            objective: self.asr,
            blocks: &self.steps,
            schedule: &self.schedule,
        }
    }

    /// Iterate to termination (Algorithm 1), calling `obs` after every iteration.
    pub fn run_observed(&mut self, obs: &mut dyn Observer) -> StopReason {
        loop {
            if let Some(r) = self.terminate() {
                return r;
            }
            self.next_iter();
            obs.observe_iteration(&self.iteration_state());
        }
    }
}
