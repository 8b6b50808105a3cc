//! The `validate` verdict: do the closed forms gamma_B and gamma_E agree with
//! the signal-level simulation?
//!
//! The family of tests of one run: per slot gamma_B and gamma_E by the exact
//! test of the slot-pooled least-squares statistic (noncentral F given the
//! symbols), when the joint Eve is simulated E gamma_J and E log2(1 + gamma_J) by
//! their batch-means z (Student t, B - 1 df), and the pooled z of gamma_B and of
//! gamma_E over all slots (Student t, conservative). The run passes when every
//! p-value is >= alpha / K (Bonferroni), so a correct closed form fails with
//! probability <= alpha (docs/statistics.md). A silent slot quantity (no signal:
//! SINR exactly 0) is checked exactly instead. Under Rician fading the exact F
//! test does not apply (the channel changes per block): per slot E gamma_B,
//! E gamma_E and E log2(1 + gamma_B), E log2(1 + gamma_E) are tested by their
//! batch-means z (Student t) with the same Bonferroni rule. With LS-estimated
//! cancellation Bob's per-slot test is his jackknife z (Student t, B - 1 df)
//! against gamma_LS (docs/statistics.md). The closed forms are injected, so a
//! test can show that a perturbed formula fails.

use super::analytic::{fading_rule, mean_sinrs};
use super::config::SimConfig;
pub(crate) use super::config::{MIN_FADING_BLOCKS_PER_BATCH, MIN_LS_BLOCKS_PER_BATCH};
use super::estimators::z_score;
use super::ls_estimate::{ls_cancels, slot_mean_block};
use super::report::SimReport;
use super::report::SlotResult;
use super::simulate::simulate_schedule;
use super::stats::{FamilyRule, lsq_p_value, t_two_sided_tail};
use crate::error::{Error, Result};
use crate::model::fading::{ErgodicRates, GainRule, ergodic_rates};
use crate::model::{Schedule, SlotLink, System};
use crate::scenario::Impairments;
use serde::Serialize;

mod eves;
mod tally;
use crate::model::rician_ls::LsErgodic;
use tally::Tally;

/// The closed forms under test.
#[derive(Clone, Copy)]
pub struct ClosedForms {
    pub gamma_b: fn(&SlotLink) -> f64,
    pub gamma_e: fn(&SlotLink) -> f64,
    /// gamma_B with an AN residual rho > 0 at Bob (used when the report has one).
    pub gamma_b_residual: fn(&SlotLink, f64) -> f64,
    /// Under Rician fading: E log2(1 + gamma_B), E log2(1 + gamma_E) (eq. (R5)).
    pub ergodic_rates: fn(&GainRule, &SlotLink, f64) -> ErgodicRates,
    /// Under Rician fading: E gamma_B, E gamma_E.
    pub mean_sinrs: fn(&GainRule, &SlotLink, f64) -> (f64, f64),
    /// gamma_LS of LS-estimated cancellation at a mean block length (docs/impairments.md (I6), (I8)).
    pub gamma_b_ls: fn(&SlotLink, f64) -> f64,
    /// Under fading with LS-estimated cancellation: E gamma_LS, E log2(1 + gamma_LS),
    /// E 1/(1 + gamma_LS) at block length L (docs/impairments.md (I9), (I10)).
    pub ergodic_bob_ls: fn(&GainRule, &SlotLink, f64) -> LsErgodic,
}

impl Default for ClosedForms {
    /// The paper's eqs. (9)-(10) as implemented in `model::link`.
    fn default() -> Self {
        ClosedForms {
            gamma_b: SlotLink::sinr_bob,
            gamma_e: SlotLink::sinr_eve,
            gamma_b_residual: crate::model::impairments::sinr_bob_residual,
            ergodic_rates,
            mean_sinrs,
            gamma_b_ls: super::ls_estimate::sinr_bob_ls_mean_block,
            ergodic_bob_ls: crate::model::rician_ls::ergodic_bob_ls,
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
    /// The decision rule actually applied: K tests at level alpha / K each.
    pub rule: FamilyRule,
    /// Smallest p-value and where: slot and quantity ("gamma_b", "gamma_e", "gamma_j",
    /// "rate_j"; slot = number of slots for the pooled "gamma_b_pooled", "gamma_e_pooled").
    pub min_p_value: f64,
    pub worst_slot: usize,
    pub worst_quantity: String,
    /// Largest batch-means |z| of gamma_B, gamma_E (information; not the test).
    pub max_abs_z: f64,
    pub max_abs_z_slot: usize,
    pub max_abs_z_quantity: String,
    /// z of the pooled differences sum_n (gamma^_n - gamma_n) / sqrt(sum_n se_n^2).
    pub pooled_z_gamma_b: f64,
    pub pooled_z_gamma_e: f64,
    /// Under fading: the same pooled z of E log2(1 + gamma_B) and E log2(1 + gamma_E).
    pub pooled_z_rate_b: Option<f64>,
    pub pooled_z_rate_e: Option<f64>,
    /// Pooled relative errors |sum_n (gamma^_n - gamma_n)| / sum_n gamma_n (information only).
    pub rel_err_gamma_b: f64,
    pub rel_err_gamma_e: f64,
    /// Slot quantities checked exactly instead of by a z-score: no signal reaches
    /// the receiver, so its SINR is exactly 0 and so must the closed form be.
    pub silent_excluded: usize,
    /// Human-readable reasons of a failure (empty on pass).
    pub failures: Vec<String>,
}

/// One test of the family: (p-value, slot, quantity).
type Test = (f64, usize, &'static str);

/// The p-values of one slot's non-silent quantities (the exact F test for gamma_B and
/// gamma_E; Student t for the joint Eve's batch-means z-scores, and for Bob's
/// jackknife z with LS-estimated cancellation, `ls`).
fn slot_tests(r: &SlotResult, gb: f64, ge: f64, df: f64, ls: bool, n: usize, out: &mut Vec<Test>) {
    if !r.silent_bob {
        let s = r.lsq_b;
        let p = if ls {
            t_two_sided_tail(z_score(r.gamma_b_empirical, gb, r.gamma_b_stderr), df)
        } else {
            lsq_p_value(s.t, s.symbols, s.sss, gb)
        };
        out.push((p, n, "gamma_b"));
    }
    if !r.silent_eve {
        if let Some(s) = r.lsq_e {
            out.push((lsq_p_value(s.t, s.symbols, s.sss, ge), n, "gamma_e"));
        }
        for (name, z) in [("gamma_j", r.gamma_j_z), ("rate_j", r.rate_j_z)] {
            if let Some(z) = z {
                out.push((t_two_sided_tail(z, df), n, name));
            }
        }
    }
}

/// Under fading: the batch-means z of E gamma_B, E gamma_E and (Gaussian
/// symbols) E log2(1 + gamma_B), E log2(1 + gamma_E), each Student t with B - 1
/// degrees of freedom (docs/statistics.md "Block estimators under fading").
fn fading_tests(r: &SlotResult, an: &FadingForms, df: f64, n: usize, out: &mut Vec<Test>) {
    let mut t = |emp: Option<f64>, se: Option<f64>, ana: f64, name| {
        if let (Some(e), Some(s)) = (emp, se) {
            out.push((t_two_sided_tail(z_score(e, ana, s), df), n, name));
        }
    };
    if !r.silent_bob {
        t(
            Some(r.gamma_b_empirical),
            Some(r.gamma_b_stderr),
            an.gamma_b,
            "gamma_b",
        );
        t(r.rate_b_empirical, r.rate_b_stderr, an.rates.bob, "rate_b");
        if let Some(m) = an.mse {
            t(r.mse_b_empirical, r.mse_b_stderr, m, "mse_b");
        }
    }
    if !r.silent_eve {
        t(r.gamma_e_empirical, r.gamma_e_stderr, an.gamma_e, "gamma_e");
        t(r.rate_e_empirical, r.rate_e_stderr, an.rates.eve, "rate_e");
        // The joint Eve's z-scores against her fading closed forms (eq. (R7)).
        for (name, z) in [("gamma_j", r.gamma_j_z), ("rate_j", r.rate_j_z)] {
            if let Some(z) = z {
                out.push((t_two_sided_tail(z, df), n, name));
            }
        }
    }
}

/// One slot's closed forms under fading.
struct FadingForms {
    gamma_b: f64,
    gamma_e: f64,
    rates: ErgodicRates,
    /// With LS-estimated cancellation: E 1/(1 + gamma_LS) (eq. (I10)).
    mse: Option<f64>,
}

/// The exact checks of a slot's silent quantities (the closed form must be 0 where
/// no signal reaches the receiver); returns how many quantities were silent.
fn silent_checks(r: &SlotResult, gb: f64, ge: f64, n: usize, failures: &mut Vec<String>) -> usize {
    // A joint Eve adds up to two quantities per slot (E gamma_J, E log2(1 + gamma_J)).
    let eve_quantities = 1 + usize::from(r.gamma_j_z.is_some()) + usize::from(r.rate_j_z.is_some());
    let mut silent = 0;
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
    silent
}

/// Judge `report` (from `simulate_schedule(sys, sched, ..)` with the baseline
/// Eve; `sys` the designed system, the report's impairments applied here) against the closed forms `forms` with the family-wise rule of `criteria`.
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
    check_fading_batches(&report.config)?;
    let df = f64::from(report.config.batches) - 1.0;
    let mut t = Tally::default();
    // The closed forms of the simulated world: Eve at her true position, Bob's
    // residual, Rician fading (then the exact F test, which needs a channel
    // constant over the slot, gives way to the batch-means t tests).
    let imp = report.config.impairments;
    let rule = fading_rule(&imp);
    let lbar = slot_mean_block(&report.config);
    for (n, r) in report.per_slot.iter().enumerate() {
        let link = sched.link(&imp.simulated_system_at(sys, sched.position(n)), n);
        let (fading, gb, ge) = slot_forms(forms, &imp, rule.as_ref(), lbar, &link);
        let (Some(ge_emp), Some(ge_se)) = (r.gamma_e_empirical, r.gamma_e_stderr) else {
            return Err(Error::input(
                "eve",
                "validate needs the baseline Eve (EveMode::Baseline or Both)",
            ));
        };
        t.silent += silent_checks(r, gb, ge, n, &mut t.failures);
        t.add_slot(r, n, gb, (ge, ge_emp, ge_se), fading.as_ref());
        match &fading {
            Some(f) => fading_tests(r, f, df, n, &mut t.tests),
            None => slot_tests(r, gb, ge, df, ls_cancels(&imp, &link), n, &mut t.tests),
        }
    }
    eves::add_extra_eves(sys, sched, report, forms, rule.as_ref(), lbar, &mut t);
    Ok(t.verdict(sched.len(), df, criteria))
}

/// One slot's closed forms: under fading its [`FadingForms`], and the (E) gamma_B,
/// gamma_E the slot's SINR estimates are tested against.
fn slot_forms(
    forms: &ClosedForms,
    imp: &Impairments,
    rule: Option<&GainRule>,
    lbar: f64,
    link: &SlotLink,
) -> (Option<FadingForms>, f64, f64) {
    let fading = rule.map(|rule| {
        let (mut gamma_b, gamma_e) = (forms.mean_sinrs)(rule, link, imp.an_residual);
        let mut rates = (forms.ergodic_rates)(rule, link, imp.an_residual);
        let mut mse = None;
        if ls_cancels(imp, link) {
            // Whole blocks of L under fading (SimConfig::check), so lbar = L.
            let e = (forms.ergodic_bob_ls)(rule, link, lbar);
            (gamma_b, rates.bob, mse) = (e.sinr, e.rate, Some(e.mse));
        }
        FadingForms {
            gamma_b,
            gamma_e,
            rates,
            mse,
        }
    });
    let (gb, ge) = match &fading {
        Some(f) => (f.gamma_b, f.gamma_e),
        None if ls_cancels(imp, link) => ((forms.gamma_b_ls)(link, lbar), (forms.gamma_e)(link)),
        None if imp.an_residual > 0.0 => (
            (forms.gamma_b_residual)(link, imp.an_residual),
            (forms.gamma_e)(link),
        ),
        None => ((forms.gamma_b)(link), (forms.gamma_e)(link)),
    };
    (fading, gb, ge)
}

/// Under fading, at least [`MIN_FADING_BLOCKS_PER_BATCH`] blocks per batch, and with
/// LS-estimated cancellation at least [`MIN_LS_BLOCKS_PER_BATCH`] (checked before
/// any simulation; the error names the settings).
pub fn check_fading_batches(cfg: &SimConfig) -> Result<()> {
    let per_batch = cfg.trials / u64::from(cfg.batches.max(1));
    let blocks = per_batch / cfg.coherence_symbols.max(1);
    let (need, what) = if cfg.impairments.fading.is_faded() {
        (MIN_FADING_BLOCKS_PER_BATCH, "under fading")
    } else if cfg.impairments.ls_block().is_some() {
        (MIN_LS_BLOCKS_PER_BATCH, "with LS-estimated AN cancellation")
    } else {
        return Ok(());
    };
    if blocks < need {
        return Err(Error::input(
            "--trials, --batches, simulation.coherence_symbols",
            format!(
                "{what} validate needs >= {need} coherence blocks per batch, got {blocks}; allowed: trials >= {} (= {need} x batches x coherence_symbols)",
                need * u64::from(cfg.batches) * cfg.coherence_symbols
            ),
        ));
    }
    Ok(())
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
    cfg.check()?;
    check_fading_batches(cfg)?;
    let report = simulate_schedule(sys, sched, cfg, progress)?;
    let v = validate_report(sys, sched, &report, forms, Criteria::default())?;
    Ok((v, report))
}
