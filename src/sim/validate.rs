//! The `validate` verdict: do the closed forms gamma_B and gamma_E agree with
//! the signal-level simulation?
//!
//! The family of z-scores of one run: per slot gamma_B, gamma_E (and, when the
//! joint Eve is simulated, E gamma_J and E log2(1 + gamma_J)), plus the pooled
//! z of gamma_B and of gamma_E over all slots. Each is Student-t with B - 1
//! degrees of freedom under the null (B batches); the run passes when every
//! |z| is below the Bonferroni threshold t_{B-1}(1 - alpha / (2K)), so a correct
//! closed form fails with probability <= alpha (docs/statistics.md). A silent
//! slot quantity (no signal: SINR exactly 0) is checked exactly instead. The
//! closed forms are injected, so a test can show that a perturbed formula fails.

use super::estimators::z_score;
use super::runner::{SimConfig, SimReport, simulate_schedule};
use super::stats::FamilyRule;
use crate::error::{Error, Result};
use crate::model::{Schedule, SlotLink, System};
use serde::Serialize;

/// The closed forms under test.
#[derive(Clone, Copy)]
pub struct ClosedForms {
    pub gamma_b: fn(&SlotLink) -> f64,
    pub gamma_e: fn(&SlotLink) -> f64,
}

impl Default for ClosedForms {
    /// The paper's eqs. (9)-(10) as implemented in `model::link`.
    fn default() -> Self {
        ClosedForms {
            gamma_b: SlotLink::sinr_bob,
            gamma_e: SlotLink::sinr_eve,
        }
    }
}

/// The verdict's error budget: the family-wise false-alarm probability of one run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Criteria {
    /// Bound on P(a correct closed form fails) per run (docs/statistics.md).
    pub family_alpha: f64,
}

impl Default for Criteria {
    fn default() -> Self {
        Criteria { family_alpha: 1e-3 }
    }
}

/// The verdict.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Validation {
    pub pass: bool,
    pub criteria: Criteria,
    /// The decision rule actually applied: K z-scores, Student-t threshold.
    pub rule: FamilyRule,
    /// Largest |z| and where: slot and quantity ("gamma_b", "gamma_e", "gamma_j",
    /// "rate_j"; slot = number of slots for the pooled "gamma_b_pooled", "gamma_e_pooled").
    pub max_abs_z: f64,
    pub worst_slot: usize,
    pub worst_quantity: String,
    /// z of the pooled differences sum_n (gamma^_n - gamma_n) / sqrt(sum_n se_n^2).
    pub pooled_z_gamma_b: f64,
    pub pooled_z_gamma_e: f64,
    /// Pooled relative errors |sum_n (gamma^_n - gamma_n)| / sum_n gamma_n (information only).
    pub rel_err_gamma_b: f64,
    pub rel_err_gamma_e: f64,
    /// Slot quantities checked exactly instead of by a z-score: no signal reaches
    /// the receiver, so its SINR is exactly 0 and so must the closed form be.
    pub silent_excluded: usize,
    /// Human-readable reasons of a failure (empty on pass).
    pub failures: Vec<String>,
}

/// Sums of the pooled test: (sum of differences, sum of variances, sum of analytic values).
#[derive(Default)]
struct Pool {
    d: f64,
    v: f64,
    s: f64,
}

impl Pool {
    fn add(&mut self, emp: f64, ana: f64, se: f64) {
        self.d += emp - ana;
        self.v += se * se;
        self.s += ana;
    }
    fn z(&self) -> f64 {
        z_score(self.d, 0.0, self.v.sqrt())
    }
    fn rel(&self) -> f64 {
        if self.s > 0.0 {
            (self.d / self.s).abs()
        } else {
            self.d.abs()
        }
    }
}

/// One z-score of the family: (|z|, slot, quantity).
type Score = (f64, usize, &'static str);

/// Judge `report` (from `simulate_schedule(sys, sched, ..)` with the baseline
/// Eve) against the closed forms `forms` with the family-wise rule of `criteria`.
pub fn validate_report(
    sys: &System,
    sched: &Schedule,
    report: &SimReport,
    forms: &ClosedForms,
    criteria: Criteria,
) -> Result<Validation> {
    if report.per_slot.len() != sched.len() {
        return Err(Error::input("report", "does not belong to this schedule"));
    }
    let mut scores: Vec<Score> = Vec::new();
    let mut failures = Vec::new();
    let (mut pool_b, mut pool_e) = (Pool::default(), Pool::default());
    let mut silent = 0;
    for (n, r) in report.per_slot.iter().enumerate() {
        let link = sched.link(sys, n);
        let (gb, ge) = ((forms.gamma_b)(&link), (forms.gamma_e)(&link));
        let (Some(ge_emp), Some(ge_se)) = (r.gamma_e_empirical, r.gamma_e_stderr) else {
            return Err(Error::input(
                "eve",
                "validate needs the baseline Eve (EveMode::Baseline or Both)",
            ));
        };
        // A joint Eve adds two quantities per slot (E gamma_J, E log2(1 + gamma_J)).
        let eve_quantities = if r.gamma_j_z.is_some() { 3 } else { 1 };
        for (is_silent, name, value, k) in [
            (r.silent_bob, "gamma_B", gb, 1),
            (r.silent_eve, "gamma_E", ge, eve_quantities),
        ] {
            if is_silent {
                silent += k;
                if value != 0.0 {
                    failures.push(format!(
                        "slot {n}: no signal reaches the receiver (Pa h alpha = 0), so {name} = 0 exactly, but the closed form gives {value:e}"
                    ));
                }
            }
        }
        if !r.silent_bob {
            pool_b.add(r.gamma_b_empirical, gb, r.gamma_b_stderr);
            scores.push((
                z_score(r.gamma_b_empirical, gb, r.gamma_b_stderr).abs(),
                n,
                "gamma_b",
            ));
        }
        if !r.silent_eve {
            pool_e.add(ge_emp, ge, ge_se);
            scores.push((z_score(ge_emp, ge, ge_se).abs(), n, "gamma_e"));
            for (name, z) in [("gamma_j", r.gamma_j_z), ("rate_j", r.rate_j_z)] {
                if let Some(z) = z {
                    scores.push((z.abs(), n, name));
                }
            }
        }
    }
    let n = sched.len();
    let (zb, ze) = (pool_b.z(), pool_e.z());
    scores.push((zb.abs(), n, "gamma_b_pooled"));
    scores.push((ze.abs(), n, "gamma_e_pooled"));
    let df = f64::from(report.config.batches) - 1.0;
    let rule = FamilyRule::bonferroni(criteria.family_alpha, scores.len(), df);
    let worst = scores
        .iter()
        .copied()
        .fold((0.0, 0, "gamma_b"), |a, s| if s.0 > a.0 { s } else { a });
    for &(z, slot, name) in scores.iter().filter(|s| !(s.0 < rule.threshold)) {
        failures.push(format!(
            "|z| = {z:.2} for {name} at slot {slot} (threshold {:.3})",
            rule.threshold
        ));
    }
    Ok(Validation {
        pass: failures.is_empty(),
        criteria,
        rule,
        max_abs_z: worst.0,
        worst_slot: worst.1,
        worst_quantity: worst.2.to_string(),
        pooled_z_gamma_b: zb,
        pooled_z_gamma_e: ze,
        rel_err_gamma_b: pool_b.rel(),
        rel_err_gamma_e: pool_e.rel(),
        silent_excluded: silent,
        failures,
    })
}

/// Simulate `sched` and judge the closed forms `forms` (default criteria: family-wise
/// false-alarm probability <= 1e-3 per run). Returns the verdict and the report.
pub fn validate_closed_forms(
    sys: &System,
    sched: &Schedule,
    cfg: &SimConfig,
    forms: &ClosedForms,
    progress: Option<&(dyn Fn(u64) + Sync)>,
) -> Result<(Validation, SimReport)> {
    let report = simulate_schedule(sys, sched, cfg, progress)?;
    let v = validate_report(sys, sched, &report, forms, Criteria::default())?;
    Ok((v, report))
}
