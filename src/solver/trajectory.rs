//! The trajectory subproblem of the BCD: with the per-slot powers and AN split
//! fixed, maximise the sum of the per-slot surrogates of
//! [`trajectory_surrogate`] (global lower bounds of the true rates, tight at
//! the current trajectory `w0`) subject to the mobility constraints C1-C3, as
//! one conic program solved by clarabel.
//!
//! The program itself (scaled so that its data stay O(1) at any SNR) is
//! assembled in `trajectory_program`. A step that clarabel does not solve is
//! retried with fallbacks (docs/solver.md, "Fallback"): clarabel's own
//! equilibration and iterative refinement, then a trust region
//! `||w - w0|| <= r d_max` with r = 1, 1/4. Only when all fail is the step
//! reported `Failed` (trajectory kept).

use super::clarabel_reuse::SolverCache;
use super::fbl_blocks::Penalty;
use super::fbl_surrogate::fbl_slot_surrogate;
use super::trajectory_program::{Program, build_program};
use super::trajectory_surrogate::{SlotSurrogate, scaled};
pub use super::trajectory_surrogate::{trajectory_surrogate, trajectory_surrogate_against};
use crate::model::eve::{EveModel, Nominal};
use crate::model::fbl::FblTargets;
use crate::model::{Constraint, Point, Schedule, System, Tolerance, check_constraints, distance};
use clarabel::solver::{DefaultSettings, DefaultSettingsBuilder, SolverStatus};
use std::time::Instant;

/// Outcome of one trajectory step.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum TrajectoryStatus {
    /// clarabel reported `Solved`.
    Solved,
    /// clarabel reported `AlmostSolved` (reduced accuracy); the trajectory was
    /// still checked and is used.
    AlmostSolved,
    /// Anything else; the returned trajectory is `w0` unchanged.
    Failed(String),
}

/// The result of [`optimize_trajectory`].
#[derive(Debug, Clone, PartialEq)]
pub struct TrajectoryStep {
    /// The new trajectory (feasible for C1-C3 with `Tolerance::default()`).
    pub trajectory: Vec<Point>,
    pub status: TrajectoryStatus,
    /// Sum over slots of the surrogate (nats) at `trajectory`; a lower bound
    /// of the true sum of `ln(1+gamma_B) - ln(1+gamma_E)` there, and `>=` the
    /// true sum at `w0` unless the step failed.
    pub surrogate_value: f64,
    /// Wall time of clarabel's setup and solve (s).
    pub clarabel_seconds: f64,
    pub clarabel_iterations: u32,
    /// clarabel solves tried (1 = the first one worked; more = fallbacks).
    pub attempts: u32,
}

fn failed(w0: &[Point], value: f64, reason: String, secs: f64, iters: u32) -> TrajectoryStep {
    TrajectoryStep {
        trajectory: w0.to_vec(),
        status: TrajectoryStatus::Failed(reason),
        surrogate_value: value,
        clarabel_seconds: secs,
        clarabel_iterations: iters,
        attempts: 0,
    }
}

/// Sum of the per-slot surrogates at `traj` (nats).
fn surrogate_sum(sys: &System, slots: &[SlotSurrogate], traj: &[Point]) -> f64 {
    let bob = scaled(sys, sys.bob);
    slots
        .iter()
        .zip(traj)
        .map(|(slot, &w)| slot.value_scaled(scaled(sys, w), bob))
        .sum()
}

fn validate(sys: &System, sched: &Schedule) -> Result<(), String> {
    let n = sys.slots;
    if n == 0 {
        return Err("no slots".into());
    }
    let lens = [
        sched.x.len(),
        sched.y.len(),
        sched.pa.len(),
        sched.pb.len(),
        sched.alpha.len(),
    ];
    if lens.iter().any(|&l| l != n) {
        return Err(format!("schedule lengths {lens:?} differ from N = {n}"));
    }
    if !sched.is_finite() {
        return Err("schedule has a non-finite entry".into());
    }
    for k in 0..n {
        if sched.pa[k] < 0.0 || sched.pb[k] < 0.0 || !(0.0..=1.0).contains(&sched.alpha[k]) {
            return Err(format!("slot {k}: negative power or alpha outside [0, 1]"));
        }
    }
    Ok(())
}

/// Largest hop of `w_i -> traj -> w_f`.
fn max_hop(sys: &System, traj: &[Point]) -> f64 {
    let mut hop = distance(sys.start, traj[0]).max(distance(traj[traj.len() - 1], sys.end));
    for pair in traj.windows(2) {
        hop = hop.max(distance(pair[0], pair[1]));
    }
    hop
}

/// Pull a trajectory whose hops exceed `d_max` by solver round-off back into
/// C1-C3: the convex combination with the uniform straight line (hops
/// `L / (N + 1) < d_max`) whose largest hop is `d_max`.
fn restore_mobility(sys: &System, traj: &mut [Point]) {
    let n = traj.len();
    let d = sys.max_step();
    let h_line = distance(sys.start, sys.end) / (n as f64 + 1.0);
    let h_max = max_hop(sys, traj);
    if h_max <= d || h_line >= d {
        return;
    }
    let theta = ((h_max - d) / (h_max - h_line)).clamp(0.0, 1.0);
    for (k, w) in traj.iter_mut().enumerate() {
        let t = (k as f64 + 1.0) / (n as f64 + 1.0);
        for (c, wc) in w.iter_mut().enumerate() {
            let line = sys.start[c] + t * (sys.end[c] - sys.start[c]);
            *wc = (1.0 - theta) * *wc + theta * line;
        }
    }
}

/// One trajectory step: with `sched`'s powers and split fixed, maximise the
/// sum of the per-slot surrogates expanded at `sched`'s trajectory `w0`
/// (which must satisfy C1-C3). The result never decreases the surrogate
/// below its value at `w0` (= the true sum there): a solution that would is
/// discarded for `w0`. Never returns NaN. The paper's Eve.
pub fn optimize_trajectory(sys: &System, sched: &Schedule) -> TrajectoryStep {
    optimize_trajectory_against(sys, &Nominal, sched)
}

/// [`optimize_trajectory`] with Eve's term from the model `eve`.
pub(crate) fn optimize_trajectory_against(
    sys: &System,
    eve: &dyn EveModel,
    sched: &Schedule,
) -> TrajectoryStep {
    optimize_trajectory_reusing(sys, eve, sched, &mut SolverCache::default(), None)
}

/// FJTDORA's trajectory step: [`optimize_trajectory`] for the design-world
/// short-packet objective with targets `t` (the paper's Eve; the surrogate of
/// `fbl_surrogate`, docs/fjtdora.md). `surrogate_value` is in nats of
/// `ln 2 sum_n [R_B - R_E]^+`.
pub fn optimize_trajectory_fbl(sys: &System, sched: &Schedule, t: &FblTargets) -> TrajectoryStep {
    optimize_trajectory_reusing(sys, &Nominal, sched, &mut SolverCache::default(), Some(t))
}

/// [`optimize_trajectory_against`], the first attempt through `cache` (the
/// BCD run's clarabel set-up, reused while the program's pattern stays);
/// with `fbl`, FJTDORA's surrogate for those targets.
pub(crate) fn optimize_trajectory_reusing(
    sys: &System,
    eve: &dyn EveModel,
    sched: &Schedule,
    cache: &mut SolverCache,
    fbl: Option<&FblTargets>,
) -> TrajectoryStep {
    if let Err(reason) = validate(sys, sched) {
        let w0: Vec<Point> = (0..sched.x.len().min(sched.y.len()))
            .map(|k| [sched.x[k], sched.y[k]])
            .collect();
        return failed(&w0, 0.0, format!("invalid input: {reason}"), 0.0, 0);
    }
    let w0 = sched.trajectory();
    let n = sys.slots;
    let pen = fbl.map(Penalty::new);
    let slots: Vec<SlotSurrogate> = (0..n)
        .map(|k| {
            let params = (sched.pa[k], sched.pb[k], sched.alpha[k]);
            match pen {
                None => SlotSurrogate::new(sys, eve, params, w0[k]),
                Some(p) => fbl_slot_surrogate(sys, eve, p, params, w0[k]),
            }
        })
        .collect();
    let value0 = surrogate_sum(sys, &slots, &w0);
    let unchanged = |value: f64| TrajectoryStep {
        trajectory: w0.clone(),
        status: TrajectoryStatus::Solved,
        surrogate_value: value,
        clarabel_seconds: 0.0,
        clarabel_iterations: 0,
        attempts: 0,
    };
    if !value0.is_finite() {
        return failed(&w0, 0.0, "surrogate at w0 is not finite".into(), 0.0, 0);
    }
    // Nothing to gain: every slot's rate is identically zero.
    if slots.iter().all(|s| !s.active) {
        return unchanged(value0);
    }
    // At the minimum flight time the feasible set is the straight line (up to
    // tolerance): the conic program has no interior, so do not ask clarabel.
    let d = sys.max_step();
    let slack = (n as f64 + 1.0) * d - distance(sys.start, sys.end);
    if slack <= 1e-9 * (n as f64 + 1.0) * d {
        return unchanged(value0);
    }

    let mut secs = 0.0;
    let mut iters = 0;
    let mut reasons = Vec::new();
    for (attempt, &(robust, trust)) in FALLBACKS.iter().enumerate() {
        let prog = build_program(sys, &slots, &w0, trust);
        let mut fresh = SolverCache::default();
        let solver_cache = if attempt == 0 {
            &mut *cache
        } else {
            &mut fresh
        };
        match solve_program(sys, sched, &prog, clarabel_settings(robust), solver_cache) {
            Ok((traj, status, t, it)) => {
                secs += t;
                iters += it;
                let value = surrogate_sum(sys, &slots, &traj);
                let (trajectory, surrogate_value) = if value < value0 || value.is_nan() {
                    // Round-off at a stationary point: keep w0 (the step is a no-op).
                    (w0.clone(), value0)
                } else {
                    (traj, value)
                };
                return TrajectoryStep {
                    trajectory,
                    status,
                    surrogate_value,
                    clarabel_seconds: secs,
                    clarabel_iterations: iters,
                    attempts: attempt as u32 + 1,
                };
            }
            Err((why, t, it)) => {
                secs += t;
                iters += it;
                reasons.push(why);
            }
        }
    }
    let mut step = failed(&w0, value0, reasons.join("; "), secs, iters);
    step.attempts = FALLBACKS.len() as u32;
    step
}

/// The attempts of one step: (clarabel's equilibration and refinement on,
/// trust radius in units of d_max).
const FALLBACKS: [(bool, Option<f64>); 4] = [
    (false, None),
    (true, None),
    (true, Some(1.0)),
    (true, Some(0.25)),
];

/// clarabel settings; `robust` turns clarabel's equilibration and iterative
/// refinement back on and allows more iterations.
fn clarabel_settings(robust: bool) -> DefaultSettings<f64> {
    let mut settings = DefaultSettingsBuilder::default()
        .verbose(false)
        .build()
        .expect("static clarabel settings are valid");
    // The problem is already scaled (module docs); clarabel's own
    // equilibration made it stall (AlmostSolved) near SCA convergence.
    settings.equilibrate_enable = robust;
    // Iterative refinement of the KKT solves cost ~30 % of the BCD's CPU time.
    settings.iterative_refinement_enable = robust;
    if robust {
        settings.max_iter = 400;
    }
    // The BCD rejects any step that lowers the true ASR, so the sub-problem
    // needs no 1e-8 gap (BENCHMARKS.md).
    settings.tol_gap_abs = 1e-6;
    settings.tol_gap_rel = 1e-6;
    settings.tol_feas = 1e-7;
    settings
}

type Attempt = Result<(Vec<Point>, TrajectoryStatus, f64, u32), (String, f64, u32)>;

/// Solve one program and map it back to a C1-C3-feasible trajectory (m).
fn solve_program(
    sys: &System,
    sched: &Schedule,
    prog: &Program,
    settings: DefaultSettings<f64>,
    cache: &mut SolverCache,
) -> Attempt {
    let started = Instant::now();
    let solver = match cache.solve(prog, settings) {
        Ok(s) => s,
        Err(why) => return Err((why, 0.0, 0)),
    };
    let secs = started.elapsed().as_secs_f64();
    let sol = &solver.solution;
    let iters = sol.iterations;
    let status = match sol.status {
        SolverStatus::Solved => TrajectoryStatus::Solved,
        SolverStatus::AlmostSolved => TrajectoryStatus::AlmostSolved,
        other => return Err((format!("clarabel: {other:?}"), secs, iters)),
    };
    if sol.x.iter().any(|v| !v.is_finite()) {
        return Err(("clarabel: non-finite solution".into(), secs, iters));
    }
    let u = prog.unit;
    let mut traj: Vec<Point> = prog
        .xy
        .iter()
        .zip(&prog.origin)
        .map(|(&(ix, iy), w)| [w[0] + u * sol.x[ix], w[1] + u * sol.x[iy]])
        .collect();
    restore_mobility(sys, &mut traj);
    let mut check = sched.clone();
    check.set_trajectory(&traj);
    // Only the mobility constraints are this step's business.
    if let Err(v) = check_constraints(sys, &check, Tolerance::default())
        && matches!(
            v.constraint,
            Constraint::C1 | Constraint::C2 | Constraint::C3
        )
    {
        return Err((format!("solution infeasible: {v}"), secs, iters));
    }
    Ok((traj, status, secs, iters))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::baseline_trajectory;
    use crate::scenario::Scenario;

    // Moved from tests/suite/solver_trajectory.rs (assertions unchanged): a NaN
    // cannot pass `Schedule::new`, so only the crate can build this input.
    #[test]
    fn invalid_input_fails_with_w0() {
        let mut sc = Scenario::paper();
        sc.mobility.duration_s = 120.0;
        let sys = sc.system().expect("valid scenario");
        let w0 = baseline_trajectory(&sys);
        let mut sched = Schedule::constant(&w0, 1e-3, 1e-3, 0.5);
        sched.alpha[3] = f64::NAN;
        let step = optimize_trajectory(&sys, &sched);
        assert!(matches!(step.status, TrajectoryStatus::Failed(_)));
        assert_eq!(step.trajectory, w0);
        assert!(!step.surrogate_value.is_nan());
    }
}
