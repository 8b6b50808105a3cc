//! Running a scheme to termination, with JTDORA's escape from the no-AN
//! corner (docs/solver.md, "Corner escape").
//!
//! Once every slot has `alpha = 1` or `Pb = 0`, gamma_B no longer depends on
//! Pb and gamma_E no longer on alpha's AN share in a way a single block can
//! exploit: every block update is stationary there, so BCD cannot leave the
//! corner even where AN helps. When JTDORA ends there with Bob's budget
//! unused, a second start is tried from the same trajectory and Pa with Bob's
//! budget concentrated at his peak power in the slots nearest Bob and the
//! split of (P4) for it; the better of the two converged runs is returned
//! (each run's history is non-decreasing; when the restart point is not below
//! the first run's end, the two histories are joined into one).

use super::alpha::optimize_alpha_against;
use super::bcd::{Bcd, BcdSettings, BcdStats, StopReason};
use super::objective::{
    Objective, schedule_design_ast, schedule_design_ast_against, silent_slots, silent_slots_against,
};
use super::observer::{NoObserver, Observer};
use super::schemes::Scheme;
use crate::model::eve::{EveSpec, WorstOfSeveral};
use crate::model::eve_region::worst_case_asr;
use crate::model::{EveModel, Schedule, SharedEve, System};
use serde::Serialize;
use std::time::Instant;

/// The result of a solve.
#[derive(Debug, Clone, Serialize)]
pub struct Solution {
    pub scheme: Scheme,
    /// The Eve model `asr` and `history` are computed against (written as its name).
    #[serde(rename = "eve_model", serialize_with = "eve_name")]
    pub eve: SharedEve,
    pub schedule: Schedule,
    /// The ASR against `eve_model` (the acceptance test's ASR).
    pub asr: f64,
    /// The schedule's ASR against the paper's Eve (with several Eves: the
    /// worst of them at their positions).
    pub asr_ideal: f64,
    /// The schedule's worst-case ASR over Eve's uncertainty disk (equal to
    /// `asr_ideal` when the radius is 0; docs/robust-eve.md (E2); with
    /// several Eves over every disk).
    pub asr_worst_case: f64,
    pub history: Vec<f64>,
    pub iterations: usize,
    pub stop: StopReason,
    pub seconds: f64,
    pub stats: BcdStats,
    /// Extra starts tried (JTDORA's corner escape, `solve`); the solution is
    /// the best converged run, `history` that run's.
    pub restarts: usize,
    /// The schedule's design-world AST (`model::fbl::design_ast`, the paper's
    /// Eve; with several Eves the worst at their positions) when the settings carry short-packet targets; FJTDORA's `history`
    /// is this objective's (docs/fjtdora.md).
    pub design_ast: Option<f64>,
    /// The schedule's slots that send no secret packet in the design world
    /// (R_s <= 0), when the settings carry short-packet targets.
    pub silent_slots: Option<usize>,
}

/// Run BCD from `bcd`'s start to termination, `obs` called after every iteration.
fn run(mut bcd: Bcd, t0: Instant, obs: &mut dyn Observer) -> Solution {
    let stop = bcd.run_observed(obs);
    // FJTDORA's acceptance objective is the AST; its `asr` is the ASR of its schedule.
    let asr = match bcd.objective {
        Objective::Asr => bcd.asr,
        Objective::Ast(_) => bcd.eve.asr(&bcd.schedule, &bcd.system),
    };
    let fbl = bcd.settings.fbl();
    Solution {
        scheme: bcd.scheme,
        eve: bcd.eve.clone(),
        iterations: bcd.history.len() - 1,
        asr,
        design_ast: fbl.map(|t| schedule_design_ast(&bcd.system, &bcd.schedule, &t)),
        silent_slots: fbl.map(|t| silent_slots(&bcd.system, &bcd.schedule, &t)),
        asr_ideal: bcd.schedule.asr(&bcd.system),
        asr_worst_case: bcd.schedule.asr(&bcd.system),
        history: bcd.history,
        schedule: bcd.schedule,
        stop,
        seconds: t0.elapsed().as_secs_f64(),
        stats: bcd.stats,
        restarts: 0,
    }
}

/// Whether a schedule sends no AN at all (alpha = 1 or Pb = 0 in every slot).
pub(crate) fn in_no_an_corner(s: &Schedule) -> bool {
    s.pb.iter()
        .zip(&s.alpha)
        .all(|(&pb, &a)| pb == 0.0 || a >= 1.0)
}

/// The corner-escape start: `s`'s trajectory and Pa; Bob's whole budget
/// `N Pb_bar` at his peak `Pb_hat` in the slots of largest `h_ab` (the rest in
/// the next one, 0 elsewhere: AN helps only where it is strong), and the (P4)
/// split for those powers (against `eve`).
pub(crate) fn an_restart(sys: &System, eve: &dyn EveModel, s: &Schedule) -> Schedule {
    let mut r = s.clone();
    let n = r.len();
    let h: Vec<f64> = (0..n).map(|k| r.link(sys, k).h_ab).collect();
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&a, &b| h[b].total_cmp(&h[a]).then(a.cmp(&b)));
    let mut left = sys.budget.pb_bar * n as f64;
    r.pb.iter_mut().for_each(|p| *p = 0.0);
    for k in order {
        if left <= 0.0 {
            break;
        }
        r.pb[k] = left.min(sys.budget.pb_hat);
        left -= r.pb[k];
    }
    r.alpha = optimize_alpha_against(sys, eve, &r);
    r
}

/// Run a scheme to termination against its own Eve model with Eve's
/// uncertainty radius 0 (Algorithm 1; with the corner escape where the scheme has it).
pub fn solve_scheme(sys: &System, scheme: Scheme, settings: BcdSettings) -> Solution {
    solve_scheme_against(
        sys,
        scheme,
        settings,
        scheme.eve_model(&EveSpec::single(sys, 0.0)),
    )
}

/// Run a scheme to termination against its Eve model for uncertainty radius `r` (m).
/// `asr_worst_case` is the schedule's worst case over the disk of radius `r`.
pub fn solve_scheme_at(sys: &System, scheme: Scheme, settings: BcdSettings, r: f64) -> Solution {
    solve_scheme_for(sys, scheme, settings, &EveSpec::single(sys, r))
}

/// Run a scheme to termination against its Eve model built from `spec` (one
/// or several Eves, each with her disk). `asr_ideal` is against every Eve
/// at her position, `asr_worst_case` over every disk (the worst Eve per slot).
pub fn solve_scheme_for(
    sys: &System,
    scheme: Scheme,
    settings: BcdSettings,
    spec: &EveSpec,
) -> Solution {
    solve_scheme_observed(sys, scheme, settings, spec, &mut NoObserver)
}

/// [`solve_scheme_for`] with `obs` called after every BCD iteration (of each start).
pub fn solve_scheme_observed(
    sys: &System,
    scheme: Scheme,
    settings: BcdSettings,
    spec: &EveSpec,
    obs: &mut dyn Observer,
) -> Solution {
    let mut sol = solve_scheme_against_observed(sys, scheme, settings, scheme.eve_model(spec), obs);
    let ssys = scheme.system(sys);
    if spec.is_several() {
        let nominal = WorstOfSeveral::new(spec, 0.0);
        sol.asr_ideal = nominal.asr(&sol.schedule, &ssys);
        if let Some(t) = settings.fbl() {
            sol.design_ast = Some(schedule_design_ast_against(
                &nominal,
                &ssys,
                &sol.schedule,
                &t,
            ));
            sol.silent_slots = Some(silent_slots_against(&nominal, &ssys, &sol.schedule, &t));
        }
        sol.asr_worst_case = WorstOfSeveral::new(spec, spec.radius).asr(&sol.schedule, &ssys);
    } else {
        sol.asr_worst_case = worst_case_asr(&sol.schedule, &ssys, spec.radius);
    }
    sol
}

/// Serialise an Eve model as its name.
fn eve_name<S: serde::Serializer>(eve: &SharedEve, s: S) -> Result<S::Ok, S::Error> {
    s.serialize_str(eve.name())
}

/// Run a scheme's blocks to termination against the Eve model `eve`.
pub fn solve_scheme_against(
    sys: &System,
    scheme: Scheme,
    settings: BcdSettings,
    eve: SharedEve,
) -> Solution {
    solve_scheme_against_observed(sys, scheme, settings, eve, &mut NoObserver)
}

/// [`solve_scheme_against`] with `obs` called after every BCD iteration.
pub fn solve_scheme_against_observed(
    sys: &System,
    scheme: Scheme,
    settings: BcdSettings,
    eve: SharedEve,
    obs: &mut dyn Observer,
) -> Solution {
    let t0 = Instant::now();
    let first = run(Bcd::init(sys, scheme, settings, eve.clone()), t0, obs);
    let budget = scheme.system(sys).budget;
    let escape = scheme.def().corner_escape;
    if !escape || budget.pb_bar <= 0.0 || !in_no_an_corner(&first.schedule) {
        return first;
    }
    let start = an_restart(&scheme.system(sys), &*eve, &first.schedule);
    let second = run(Bcd::init_at(sys, scheme, settings, eve, start), t0, obs);
    let solves = escape_counts(&first.stats.clarabel_solves, &second.stats.clarabel_solves);
    let ipm = escape_counts(&first.stats.ipm_iterations, &second.stats.ipm_iterations);
    let (mut best, other) = if second.asr > first.asr {
        let mut best = second;
        if best.history[0] >= first.asr {
            // The restart point does not lower the ASR: one continuous,
            // non-decreasing history from the scheme's own start.
            let mut h = first.history.clone();
            h.extend_from_slice(&best.history);
            best.history = h;
            best.iterations = best.history.len() - 1;
        }
        (best, first)
    } else {
        (first, second)
    };
    best.restarts = 1;
    best.seconds = t0.elapsed().as_secs_f64();
    best.stats.clarabel_seconds += other.stats.clarabel_seconds;
    (best.stats.clarabel_solves, best.stats.ipm_iterations) = (solves, ipm);
    best
}

/// Counts by phase of a solve with the corner escape: the first run's main
/// and tight phases, and the escape run's total.
fn escape_counts(first: &[usize; 3], escape: &[usize; 3]) -> [usize; 3] {
    [first[0], first[1], escape.iter().sum()]
}
