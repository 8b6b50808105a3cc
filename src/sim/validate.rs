//! The `validate` verdict: do the closed forms gamma_B and gamma_E agree with
//! the signal-level simulation?
//!
//! Pass when every per-slot |z| < `max_abs_z` (gamma_B, gamma_E, and, when the
//! joint Eve is simulated, E gamma_J and E log2(1 + gamma_J)) and the pooled
//! relative errors `|sum_n (gamma^_n - gamma_n)| / sum_n gamma_n` of gamma_B
//! and gamma_E are each below `max_rel_err`. The closed forms are injected, so
//! a test can show that a perturbed formula fails.

use super::estimators::z_score;
use super::runner::{SimConfig, SimReport, simulate_schedule};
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

/// Thresholds of the verdict.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Criteria {
    pub max_abs_z: f64,
    pub max_rel_err: f64,
}

impl Default for Criteria {
    fn default() -> Self {
        Criteria {
            max_abs_z: 5.0,
            max_rel_err: 0.005,
        }
    }
}

/// The verdict.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Validation {
    pub pass: bool,
    pub criteria: Criteria,
    /// Largest |z| and where: slot and quantity ("gamma_b", "gamma_e", "gamma_j", "rate_j").
    pub max_abs_z: f64,
    pub worst_slot: usize,
    pub worst_quantity: String,
    pub rel_err_gamma_b: f64,
    pub rel_err_gamma_e: f64,
    /// Human-readable reasons of a failure (empty on pass).
    pub failures: Vec<String>,
}

fn pooled_rel_err(pairs: impl Iterator<Item = (f64, f64)>) -> f64 {
    let (mut d, mut s) = (0.0, 0.0);
    for (emp, ana) in pairs {
        d += emp - ana;
        s += ana;
    }
    if s > 0.0 { (d / s).abs() } else { d.abs() }
}

/// Judge `report` (from `simulate_schedule(sys, sched, ..)` with the baseline
/// Eve) against the closed forms `forms`.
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
    let mut worst = (0.0f64, 0usize, String::from("gamma_b"));
    let mut failures = Vec::new();
    let mut pairs_b = Vec::with_capacity(sched.len());
    let mut pairs_e = Vec::with_capacity(sched.len());
    for (n, r) in report.per_slot.iter().enumerate() {
        let link = sched.link(sys, n);
        let (gb, ge) = ((forms.gamma_b)(&link), (forms.gamma_e)(&link));
        let (Some(ge_emp), Some(ge_se)) = (r.gamma_e_empirical, r.gamma_e_stderr) else {
            return Err(Error::input(
                "eve",
                "validate needs the baseline Eve (EveMode::Baseline or Both)",
            ));
        };
        pairs_b.push((r.gamma_b_empirical, gb));
        pairs_e.push((ge_emp, ge));
        let zs = [
            (
                "gamma_b",
                Some(z_score(r.gamma_b_empirical, gb, r.gamma_b_stderr)),
            ),
            ("gamma_e", Some(z_score(ge_emp, ge, ge_se))),
            ("gamma_j", r.gamma_j_z),
            ("rate_j", r.rate_j_z),
        ];
        for (name, z) in zs {
            if let Some(z) = z
                && z.abs() > worst.0
            {
                worst = (z.abs(), n, name.to_string());
            }
        }
    }
    let rel_b = pooled_rel_err(pairs_b.into_iter());
    let rel_e = pooled_rel_err(pairs_e.into_iter());
    if worst.0 >= criteria.max_abs_z {
        failures.push(format!(
            "|z| = {:.2} for {} at slot {} (limit {})",
            worst.0, worst.2, worst.1, criteria.max_abs_z
        ));
    }
    for (name, rel) in [("gamma_B", rel_b), ("gamma_E", rel_e)] {
        if rel.is_nan() || rel >= criteria.max_rel_err {
            failures.push(format!(
                "pooled relative error of {name} = {rel:.3e} (limit {:.1e})",
                criteria.max_rel_err
            ));
        }
    }
    Ok(Validation {
        pass: failures.is_empty(),
        criteria,
        max_abs_z: worst.0,
        worst_slot: worst.1,
        worst_quantity: worst.2,
        rel_err_gamma_b: rel_b,
        rel_err_gamma_e: rel_e,
        failures,
    })
}

/// Simulate `sched` and judge the closed forms `forms` (default criteria:
/// |z| < 5, pooled relative errors < 0.5 %). Returns the verdict and the report.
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
