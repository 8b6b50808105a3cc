//! A per-slot schedule (trajectory, powers, AN split), its true ASR, and the
//! checker of constraints C1-C8 (paper eqs. (1)-(3), (6)-(7)).

use super::link::SlotLink;
use super::system::{Point, System, distance};
use crate::error::Error;
use serde::Serialize;
use std::fmt;

/// Per slot n = 0..N-1: UAV position (m), Alice's and Bob's powers (W), alpha.
///
/// Built from outside the crate only by [`Schedule::new`] (or
/// [`Schedule::try_constant`], [`Schedule::with_trajectory`]), which check the
/// schedule's own domain: five fields of one length >= 1, every value finite,
/// Pa, Pb >= 0 and alpha in [0, 1]. Feasibility against a [`System`] (the
/// paper's C1-C8: the trajectory's hops, the power budget, N slots) is a
/// separate check, [`check_constraints`]. In-crate code (the solver) builds
/// and edits schedules through the `pub(crate)` fields without these checks.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Schedule {
    pub(crate) x: Vec<f64>,
    pub(crate) y: Vec<f64>,
    pub(crate) pa: Vec<f64>,
    pub(crate) pb: Vec<f64>,
    pub(crate) alpha: Vec<f64>,
}

/// A schedule's per-slot fields `(x, y, pa, pb, alpha)` ([`Schedule::into_parts`]).
pub type ScheduleParts = (Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>);

/// The five per-slot fields as error names, with the allowed range of each
/// (lowest, highest, the range as a message says it), in [`Schedule::new`]'s order.
const FIELDS: [(&str, f64, f64, &str); 5] = [
    (
        "schedule.x",
        f64::NEG_INFINITY,
        f64::INFINITY,
        "a finite number (m)",
    ),
    (
        "schedule.y",
        f64::NEG_INFINITY,
        f64::INFINITY,
        "a finite number (m)",
    ),
    ("schedule.pa", 0.0, f64::INFINITY, "finite and >= 0 W"),
    ("schedule.pb", 0.0, f64::INFINITY, "finite and >= 0 W"),
    ("schedule.alpha", 0.0, 1.0, "[0, 1]"),
];

impl Schedule {
    /// A schedule from its per-slot fields: UAV position `x`, `y` (m), Alice's
    /// and Bob's powers `pa`, `pb` (W), Alice's split `alpha`. Errors (naming
    /// the field, e.g. `schedule.pa`, the slot and the allowed range) unless
    /// all five have one length >= 1, every value is finite, `pa`, `pb` >= 0
    /// and `alpha` is in [0, 1]. Feasibility for a [`System`] is not checked
    /// here: that is [`check_constraints`].
    pub fn new(
        x: Vec<f64>,
        y: Vec<f64>,
        pa: Vec<f64>,
        pb: Vec<f64>,
        alpha: Vec<f64>,
    ) -> crate::Result<Schedule> {
        let s = Schedule {
            x,
            y,
            pa,
            pb,
            alpha,
        };
        s.validate()?;
        Ok(s)
    }

    /// The checks of [`Schedule::new`] (their one home; the simulator runs
    /// them too, on schedules the crate built itself).
    pub(crate) fn validate(&self) -> crate::Result<()> {
        let columns = self.columns();
        let lens = columns.map(<[f64]>::len);
        // The length most fields have; the first field of another length is named.
        let common = lens
            .iter()
            .copied()
            .max_by_key(|&l| (lens.iter().filter(|&&m| m == l).count(), usize::MAX - l))
            .unwrap_or(0);
        if let Some(k) = lens.iter().position(|&l| l != common) {
            return Err(Error::input(
                FIELDS[k].0,
                format!(
                    "has {} slots where most fields have {common}; allowed: all equal \
                     (lengths of x, y, pa, pb, alpha: {lens:?})",
                    lens[k]
                ),
            ));
        }
        if common == 0 {
            return Err(Error::input(
                FIELDS[0].0,
                "has no slot; allowed: at least 1 slot",
            ));
        }
        for (column, &(field, lo, hi, allowed)) in columns.iter().zip(&FIELDS) {
            if let Some((n, v)) = column
                .iter()
                .enumerate()
                .find(|(_, v)| !(v.is_finite() && (lo..=hi).contains(*v)))
            {
                return Err(Error::input(
                    field,
                    format!("{v} at slot {n} is out of range; allowed: {allowed}"),
                ));
            }
        }
        Ok(())
    }

    /// The five per-slot fields, in [`Schedule::new`]'s order.
    fn columns(&self) -> [&[f64]; 5] {
        [&self.x, &self.y, &self.pa, &self.pb, &self.alpha]
    }

    /// The per-slot fields `(x, y, pa, pb, alpha)`, the arguments of [`Schedule::new`].
    pub fn into_parts(self) -> ScheduleParts {
        (self.x, self.y, self.pa, self.pb, self.alpha)
    }

    /// UAV x coordinate per slot (m).
    pub fn x(&self) -> &[f64] {
        &self.x
    }

    /// UAV y coordinate per slot (m).
    pub fn y(&self) -> &[f64] {
        &self.y
    }

    /// Alice's power per slot Pa[n] (W).
    pub fn pa(&self) -> &[f64] {
        &self.pa
    }

    /// Bob's AN power per slot Pb[n] (W).
    pub fn pb(&self) -> &[f64] {
        &self.pb
    }

    /// Alice's power split per slot alpha[n] (share on the information symbol).
    pub fn alpha(&self) -> &[f64] {
        &self.alpha
    }

    /// The average-power schedule on `traj`: Pa_bar, Pb_bar and alpha_bar in
    /// every slot (on the baseline trajectory, the ANERA point), checked.
    pub fn average_powers_on(sys: &System, traj: &[Point]) -> crate::Result<Schedule> {
        let b = &sys.budget;
        Schedule::try_constant(traj, b.pa_bar, b.pb_bar, sys.alpha_bar)
    }

    /// A schedule on `traj` with constant powers and split, checked as by
    /// [`Schedule::new`].
    pub fn try_constant(traj: &[Point], pa: f64, pb: f64, alpha: f64) -> crate::Result<Schedule> {
        let s = Schedule::constant(traj, pa, pb, alpha);
        s.validate()?;
        Ok(s)
    }

    /// A schedule on `traj` with constant powers and split. Unchecked, so
    /// in-crate only, for values that come from a validated [`System`]
    /// (its budget, alpha_bar); from outside use [`Schedule::try_constant`].
    pub(crate) fn constant(traj: &[Point], pa: f64, pb: f64, alpha: f64) -> Self {
        let n = traj.len();
        Schedule {
            x: traj.iter().map(|w| w[0]).collect(),
            y: traj.iter().map(|w| w[1]).collect(),
            pa: vec![pa; n],
            pb: vec![pb; n],
            alpha: vec![alpha; n],
        }
    }

    /// Number of slots.
    pub fn len(&self) -> usize {
        self.x.len()
    }

    /// True when the schedule has no slot.
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }

    /// UAV position in slot n.
    pub fn position(&self, n: usize) -> Point {
        [self.x[n], self.y[n]]
    }

    /// The trajectory as points.
    pub fn trajectory(&self) -> Vec<Point> {
        (0..self.len()).map(|n| self.position(n)).collect()
    }

    /// This schedule on the trajectory `traj` (one finite point per slot),
    /// checked as by [`Schedule::new`].
    pub fn with_trajectory(&self, traj: &[Point]) -> crate::Result<Schedule> {
        if traj.len() != self.len() {
            return Err(Error::input(
                FIELDS[0].0,
                format!(
                    "the trajectory has {} points; allowed: {} (one per slot)",
                    traj.len(),
                    self.len()
                ),
            ));
        }
        let mut s = self.clone();
        s.set_trajectory(traj);
        s.validate()?;
        Ok(s)
    }

    /// Replace the trajectory (unchecked; in-crate only).
    pub(crate) fn set_trajectory(&mut self, traj: &[Point]) {
        self.x = traj.iter().map(|w| w[0]).collect();
        self.y = traj.iter().map(|w| w[1]).collect();
    }

    /// The link of slot n.
    pub fn link(&self, sys: &System, n: usize) -> SlotLink {
        SlotLink::at(sys, self.position(n), self.pa[n], self.pb[n], self.alpha[n])
    }

    /// Per-slot secrecy rates R_sec[n] (bit/s/Hz), eq. (11).
    pub fn secrecy_rates(&self, sys: &System) -> Vec<f64> {
        (0..self.len())
            .map(|n| self.link(sys, n).secrecy_rate())
            .collect()
    }

    /// The true average secrecy rate (1/N) sum_n R_sec[n] (problem (P)).
    pub fn asr(&self, sys: &System) -> f64 {
        if self.is_empty() {
            return 0.0;
        }
        self.secrecy_rates(sys).iter().sum::<f64>() / self.len() as f64
    }

    /// True when every number in the schedule is finite (always, for a
    /// schedule built by [`Schedule::new`]; the solver's may not be).
    pub fn is_finite(&self) -> bool {
        self.columns()
            .iter()
            .all(|v| v.iter().all(|z| z.is_finite()))
    }
}

/// One of the paper's constraints C1-C8.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum Constraint {
    /// ||w[1] - w_i|| <= d_max
    C1,
    /// ||w[n+1] - w[n]|| <= d_max
    C2,
    /// ||w_f - w[N]|| <= d_max
    C3,
    /// 0 <= alpha[n] <= 1
    C4,
    /// mean Pa <= Pa_bar
    C5,
    /// 0 <= Pa[n] <= Pa_hat
    C6,
    /// mean Pb <= Pb_bar
    C7,
    /// 0 <= Pb[n] <= Pb_hat
    C8,
    /// Not a constraint of the paper: the schedule does not have N slots in
    /// every field.
    Length,
}

/// The first violated constraint: which, in which slot (None for C5/C7), by how much.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Violation {
    pub constraint: Constraint,
    /// 0-based slot index (for C2, the hop from slot `slot` to `slot + 1`).
    pub slot: Option<usize>,
    /// Amount by which the bound is exceeded (m or W or 1), > 0; NaN is reported as infinite.
    pub amount: f64,
}

impl fmt::Display for Violation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.slot {
            Some(n) => write!(
                f,
                "{:?} violated at slot {} by {:.3e}",
                self.constraint, n, self.amount
            ),
            None => write!(f, "{:?} violated by {:.3e}", self.constraint, self.amount),
        }
    }
}

/// Tolerances of the checker: distances may exceed d_max by `rel * d_max`,
/// powers their bounds by `rel * bound` (plus a tiny absolute floor).
#[derive(Debug, Clone, Copy)]
pub struct Tolerance {
    pub rel: f64,
}

impl Default for Tolerance {
    fn default() -> Self {
        Tolerance { rel: 1e-7 }
    }
}

/// Check C1-C8 in order and return the first violation (paper eqs. (1)-(3), (6)-(7)).
pub fn check_constraints(sys: &System, s: &Schedule, tol: Tolerance) -> Result<(), Violation> {
    let n = sys.slots;
    let lens = [s.x.len(), s.y.len(), s.pa.len(), s.pb.len(), s.alpha.len()];
    if n == 0 || lens.iter().any(|&l| l != n) {
        return Err(Violation {
            constraint: Constraint::Length,
            slot: None,
            amount: f64::INFINITY,
        });
    }
    let excess = |value: f64, bound: f64, scale: f64| -> Option<f64> {
        let over = value - bound;
        if over.is_nan() {
            Some(f64::INFINITY)
        } else if over > tol.rel * scale.abs() + 1e-300 {
            Some(over)
        } else {
            None
        }
    };
    let dmax = sys.max_step();
    let v = |constraint, slot, amount| {
        Err(Violation {
            constraint,
            slot,
            amount,
        })
    };
    if let Some(a) = excess(distance(s.position(0), sys.start), dmax, dmax) {
        return v(Constraint::C1, Some(0), a);
    }
    for k in 0..n.saturating_sub(1) {
        if let Some(a) = excess(distance(s.position(k + 1), s.position(k)), dmax, dmax) {
            return v(Constraint::C2, Some(k), a);
        }
    }
    if let Some(a) = excess(distance(sys.end, s.position(n - 1)), dmax, dmax) {
        return v(Constraint::C3, Some(n - 1), a);
    }
    for k in 0..n {
        if let Some(a) = excess(-s.alpha[k], 0.0, 1.0).or(excess(s.alpha[k], 1.0, 1.0)) {
            return v(Constraint::C4, Some(k), a);
        }
    }
    let b = sys.budget;
    let mean = |p: &[f64]| p.iter().sum::<f64>() / n as f64;
    if let Some(a) = excess(mean(&s.pa), b.pa_bar, b.pa_bar) {
        return v(Constraint::C5, None, a);
    }
    for k in 0..n {
        if let Some(a) = excess(-s.pa[k], 0.0, b.pa_hat).or(excess(s.pa[k], b.pa_hat, b.pa_hat)) {
            return v(Constraint::C6, Some(k), a);
        }
    }
    if let Some(a) = excess(mean(&s.pb), b.pb_bar, b.pb_bar) {
        return v(Constraint::C7, None, a);
    }
    for k in 0..n {
        if let Some(a) = excess(-s.pb[k], 0.0, b.pb_hat).or(excess(s.pb[k], b.pb_hat, b.pb_hat)) {
            return v(Constraint::C8, Some(k), a);
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests;
