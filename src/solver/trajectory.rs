//! The trajectory subproblem of the BCD: with the per-slot powers and AN split
//! fixed, maximise the sum of the per-slot surrogates of
//! [`trajectory_surrogate`] (global lower bounds of the true rates, tight at
//! the current trajectory `w0`) subject to the mobility constraints C1-C3, as
//! one conic program solved by clarabel.
//!
//! # Scaling
//!
//! Lengths are in units of the flying height `H` (positions `w / H`, squared
//! distances `/ H^2`, gain constants `P gamma0 / H^2`, `d_max / H`), so with
//! Table 1 every variable and constant is O(1)..O(100); see
//! [`trajectory_surrogate`] (module `trajectory_surrogate.rs`) for the constants.
//!
//! # The conic program (scaled)
//!
//! Variables per slot: `x, y`; for an active slot (`Pa > 0`, `alpha > 0`) also
//! `s` (Bob's squared distance), `t_i` / `gm, t` (the kept concave Bob terms), `tau`
//! and `t_e` (Eve). Maximise `sum_n [sum_i t_i - K s + t_e]` (+ constants) s.t.
//!
//! - `||(2 (w - w_b), s - 2)|| <= s`, i.e. `s >= ||w - w_b||^2 + 1`;
//! - `(t_i, 1, s + c_i)` in the exponential cone: `t_i <= ln(s + c_i)`; with
//!   two kept terms instead `||(2 gm, c1 - c2)|| <= 2 s + c1 + c2` (i.e.
//!   `gm^2 <= (s + c1)(s + c2)`) and `(t, 1, gm)` exponential, objective `2 t`;
//! - `||(2 sqrt(c2), tau - u)|| <= tau + u` with `u = v_tan(w) + c2 + c3`
//!   affine: `tau >= c2 / u` (the rotated cone);
//! - `(t_e, 1, 1 - tau)` in the exponential cone: `t_e <= ln(1 - tau)`;
//! - C1-C3: `||w[1] - w_i|| <= d`, `||w[n+1] - w[n]|| <= d`, `||w_f - w[N]|| <= d`.
//!
//! Each slot couples only to its neighbours: the constraint matrix is banded
//! and is assembled from triplets.

pub use super::trajectory_surrogate::trajectory_surrogate;
use super::trajectory_surrogate::{SlotSurrogate, scaled};
use crate::model::{Constraint, Point, Schedule, System, Tolerance, check_constraints, distance};
use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};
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
}

/// Affine expressions `constant + sum coef * var` collected into clarabel's
/// `A x + s = b` form (`A = -coef`, `b = constant`), cone by cone.
struct ConeBuilder {
    rows: usize,
    ai: Vec<usize>,
    aj: Vec<usize>,
    av: Vec<f64>,
    b: Vec<f64>,
    cones: Vec<SupportedConeT<f64>>,
}

type Affine<'a> = (f64, &'a [(usize, f64)]);

impl ConeBuilder {
    fn new(capacity_rows: usize) -> Self {
        ConeBuilder {
            rows: 0,
            ai: Vec::with_capacity(3 * capacity_rows),
            aj: Vec::with_capacity(3 * capacity_rows),
            av: Vec::with_capacity(3 * capacity_rows),
            b: Vec::with_capacity(capacity_rows),
            cones: Vec::new(),
        }
    }

    fn rows(&mut self, exprs: &[Affine<'_>]) {
        for &(constant, terms) in exprs {
            for &(var, coef) in terms {
                self.ai.push(self.rows);
                self.aj.push(var);
                self.av.push(-coef);
            }
            self.b.push(constant);
            self.rows += 1;
        }
    }

    fn soc(&mut self, exprs: &[Affine<'_>]) {
        self.rows(exprs);
        self.cones
            .push(SupportedConeT::SecondOrderConeT(exprs.len()));
    }

    fn exp(&mut self, exprs: &[Affine<'_>; 3]) {
        self.rows(exprs);
        self.cones.push(SupportedConeT::ExponentialConeT());
    }
}

fn failed(w0: &[Point], value: f64, reason: String, secs: f64, iters: u32) -> TrajectoryStep {
    TrajectoryStep {
        trajectory: w0.to_vec(),
        status: TrajectoryStatus::Failed(reason),
        surrogate_value: value,
        clarabel_seconds: secs,
        clarabel_iterations: iters,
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
/// discarded for `w0`. Never returns NaN.
pub fn optimize_trajectory(sys: &System, sched: &Schedule) -> TrajectoryStep {
    if let Err(reason) = validate(sys, sched) {
        let w0: Vec<Point> = (0..sched.x.len().min(sched.y.len()))
            .map(|k| [sched.x[k], sched.y[k]])
            .collect();
        return failed(&w0, 0.0, format!("invalid input: {reason}"), 0.0, 0);
    }
    let w0 = sched.trajectory();
    let n = sys.slots;
    let slots: Vec<SlotSurrogate> = (0..n)
        .map(|k| SlotSurrogate::new(sys, sched.pa[k], sched.pb[k], sched.alpha[k], w0[k]))
        .collect();
    let value0 = surrogate_sum(sys, &slots, &w0);
    let unchanged = |value: f64| TrajectoryStep {
        trajectory: w0.clone(),
        status: TrajectoryStatus::Solved,
        surrogate_value: value,
        clarabel_seconds: 0.0,
        clarabel_iterations: 0,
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

    let (p, q, a, b, cones, xy) = build_problem(sys, &slots);
    let mut settings = DefaultSettingsBuilder::default()
        .verbose(false)
        .build()
        .expect("static clarabel settings are valid");
    // The problem is already scaled (module docs); clarabel's own
    // equilibration made it stall (AlmostSolved) near SCA convergence.
    settings.equilibrate_enable = false;
    // Iterative refinement of the KKT solves cost ~30 % of the BCD's CPU time.
    // Without it, over a 168-point sweep (T 100:200:5, P_ave -5..10 dBm, lambda
    // 0.5/0.9) the ASRs moved by at most 1.3e-6, AlmostSolved went from 328 to
    // 299 and Failed (trajectory kept, counted) from 0 to 2 of 4973 steps.
    settings.iterative_refinement_enable = false;
    // The BCD stops at a relative ASR gain of epsilon = 1e-4 and rejects any
    // step that lowers the true ASR, so the sub-problem needs no 1e-8 gap: at
    // 1e-6 the JTDORA ASR of Table 1 moves by 2.6e-6 (relative) and the solve
    // is 30 % cheaper (BENCHMARKS.md).
    settings.tol_gap_abs = 1e-6;
    settings.tol_gap_rel = 1e-6;
    settings.tol_feas = 1e-7;
    let started = Instant::now();
    let mut solver = match DefaultSolver::new(&p, &q, &a, &b, &cones, settings) {
        Ok(s) => s,
        Err(e) => return failed(&w0, value0, format!("clarabel setup: {e:?}"), 0.0, 0),
    };
    solver.solve();
    let secs = started.elapsed().as_secs_f64();
    let sol = &solver.solution;
    let iters = sol.iterations;
    let status = match sol.status {
        SolverStatus::Solved => TrajectoryStatus::Solved,
        SolverStatus::AlmostSolved => TrajectoryStatus::AlmostSolved,
        other => return failed(&w0, value0, format!("clarabel: {other:?}"), secs, iters),
    };
    if sol.x.iter().any(|v| !v.is_finite()) {
        return failed(
            &w0,
            value0,
            "clarabel: non-finite solution".into(),
            secs,
            iters,
        );
    }
    let h = sys.height;
    let mut traj: Vec<Point> = xy
        .iter()
        .map(|&(ix, iy)| [sol.x[ix] * h, sol.x[iy] * h])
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
        return failed(
            &w0,
            value0,
            format!("solution infeasible: {v}"),
            secs,
            iters,
        );
    }
    let value = surrogate_sum(sys, &slots, &traj);
    if value < value0 || value.is_nan() {
        // Round-off at a stationary point: keep w0 (the step is a no-op).
        return TrajectoryStep {
            trajectory: w0,
            status,
            surrogate_value: value0,
            clarabel_seconds: secs,
            clarabel_iterations: iters,
        };
    }
    TrajectoryStep {
        trajectory: traj,
        status,
        surrogate_value: value,
        clarabel_seconds: secs,
        clarabel_iterations: iters,
    }
}

type Problem = (
    CscMatrix<f64>,
    Vec<f64>,
    CscMatrix<f64>,
    Vec<f64>,
    Vec<SupportedConeT<f64>>,
    Vec<(usize, usize)>,
);

/// Assemble the scaled conic program (module docs). Returns `P = 0`, `q`, `A`,
/// `b`, the cones and the indices of each slot's `(x, y)` variables.
fn build_problem(sys: &System, slots: &[SlotSurrogate]) -> Problem {
    let n = slots.len();
    let h = sys.height;
    let d = sys.max_step() / h;
    let start = scaled(sys, sys.start);
    let end = scaled(sys, sys.end);
    let bob = scaled(sys, sys.bob);

    // Variable layout, slot by slot: x, y, [s, t_1.., tau, t_e].
    let mut xy = Vec::with_capacity(n);
    let mut q = Vec::with_capacity(7 * n);
    let mut builder = ConeBuilder::new(16 * n + 3);
    let mut prev: Option<(usize, usize)> = None;
    for slot in slots {
        let (ix, iy) = (q.len(), q.len() + 1);
        q.extend([0.0, 0.0]);
        xy.push((ix, iy));
        // C1 / C2: hop from the previous waypoint (or w_i).
        match prev {
            None => builder.soc(&[
                (d, &[]),
                (-start[0], &[(ix, 1.0)]),
                (-start[1], &[(iy, 1.0)]),
            ]),
            Some((px, py)) => builder.soc(&[
                (d, &[]),
                (0.0, &[(ix, 1.0), (px, -1.0)]),
                (0.0, &[(iy, 1.0), (py, -1.0)]),
            ]),
        }
        prev = Some((ix, iy));
        if !slot.active {
            continue;
        }
        let is = q.len();
        q.push(slot.slope);
        // s >= ||w - w_b||^2 + 1.
        builder.soc(&[
            (0.0, &[(is, 1.0)]),
            (-2.0 * bob[0], &[(ix, 2.0)]),
            (-2.0 * bob[1], &[(iy, 2.0)]),
            (-2.0, &[(is, 1.0)]),
        ]);
        match slot.concave[..] {
            [c1, c2] => {
                // ln(s + c1) + ln(s + c2) = 2 ln(gm), gm <= sqrt((s + c1)(s + c2)):
                // one rotated cone and one exponential cone instead of two.
                let (igm, it) = (q.len(), q.len() + 1);
                q.extend([0.0, -2.0]);
                builder.soc(&[
                    (c1 + c2, &[(is, 2.0)]),
                    (0.0, &[(igm, 2.0)]),
                    (c1 - c2, &[]),
                ]);
                builder.exp(&[(0.0, &[(it, 1.0)]), (1.0, &[]), (0.0, &[(igm, 1.0)])]);
            }
            _ => {
                for &c in &slot.concave {
                    let it = q.len();
                    q.push(-1.0);
                    builder.exp(&[(0.0, &[(it, 1.0)]), (1.0, &[]), (c, &[(is, 1.0)])]);
                }
            }
        }
        let (itau, ite) = (q.len(), q.len() + 1);
        q.extend([0.0, -1.0]);
        // u = v0 + grad . (w - w0) + c2 + c3, affine in (x, y).
        let g = slot.grad_v;
        let u0 = slot.v0 - g[0] * slot.w0[0] - g[1] * slot.w0[1] + slot.c2 + slot.c3;
        builder.soc(&[
            (u0, &[(itau, 1.0), (ix, g[0]), (iy, g[1])]),
            (2.0 * slot.c2.sqrt(), &[]),
            (-u0, &[(itau, 1.0), (ix, -g[0]), (iy, -g[1])]),
        ]);
        builder.exp(&[(0.0, &[(ite, 1.0)]), (1.0, &[]), (1.0, &[(itau, -1.0)])]);
    }
    // C3: last hop to w_f.
    let (lx, ly) = prev.expect("at least one slot");
    builder.soc(&[(d, &[]), (end[0], &[(lx, -1.0)]), (end[1], &[(ly, -1.0)])]);

    let nvar = q.len();
    let a = CscMatrix::new_from_triplets(builder.rows, nvar, builder.ai, builder.aj, builder.av);
    let p = CscMatrix::zeros((nvar, nvar));
    (p, q, a, builder.b, builder.cones, xy)
}
