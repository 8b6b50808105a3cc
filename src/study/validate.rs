//! The `validate` study: each design simulated against the paper's Eve and
//! its closed forms judged, under one family-wise false-alarm budget per run
//! (docs/statistics.md).

use super::designs::Design;
use crate::error::Result;
use crate::model::System;
use crate::sim::rng::scheme_stream;
use crate::sim::validate::check_fading_batches;
use crate::sim::{
    ClosedForms, Criteria, EveMode, SimConfig, SimReport, Validation, simulate_schedule,
    validate_report,
};
use crate::solver::Scheme;

/// The per-slot test `validate` applies, fixed by the simulated world.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PerSlotTest {
    /// Rician fading: batch-means Student t of E gamma and E log2(1 + gamma).
    FadingBatchMeans,
    /// LS-estimated cancellation: a jackknife z of gamma_B against gamma_LS,
    /// the exact F test of gamma_E.
    LsJackknife,
    /// The exact slot-pooled least-squares statistic (noncentral F).
    ExactF,
}

impl PerSlotTest {
    /// The test `cfg` calls for.
    pub fn of(cfg: &SimConfig) -> Self {
        if cfg.impairments.fading.is_faded() {
            PerSlotTest::FadingBatchMeans
        } else if cfg.impairments.ls_block().is_some() {
            PerSlotTest::LsJackknife
        } else {
            PerSlotTest::ExactF
        }
    }
}

/// The verdicts of a run and the rule they were reached under.
#[derive(Debug, Clone)]
pub struct ValidateStudy {
    /// The configuration simulated (the paper's Eve only).
    pub cfg: SimConfig,
    pub results: Vec<(Scheme, Validation)>,
    /// The Monte Carlo each verdict judged, in the order of `results`.
    pub reports: Vec<SimReport>,
    /// The run's family-wise false-alarm probability.
    pub run_alpha: f64,
    /// Each scheme's share of it (the budget split evenly).
    pub criteria: Criteria,
    /// Tests over all schemes.
    pub tests: usize,
    pub per_slot_test: PerSlotTest,
    pub pass: bool,
}

/// The configuration `validate` simulates: `cfg` with the paper's Eve only,
/// checked (with the fading and LS rules on blocks per batch) before any work.
pub fn validation_config(cfg: &SimConfig) -> Result<SimConfig> {
    let c = SimConfig {
        eve: EveMode::Baseline,
        ..cfg.clone()
    };
    c.check()?;
    // A precision target's rounds have the blocks per batch by construction
    // (`sim::precision::pilot_trials`); `trials` is not used then.
    if c.target_stderr.is_none() {
        check_fading_batches(&c)?;
    }
    Ok(c)
}

/// Simulate and judge every design; the run's false-alarm budget 1e-3 is split
/// evenly over the designs (Bonferroni), so a run with correct closed forms
/// fails with probability <= 1e-3 whatever the number of schemes.
pub fn validate_designs(
    sys: &System,
    designs: &[Design],
    cfg: &SimConfig,
    progress: Option<&(dyn Fn(u64) + Sync)>,
) -> Result<ValidateStudy> {
    let cfg = validation_config(cfg)?;
    let run_alpha = Criteria::default().family_alpha;
    let criteria = Criteria {
        family_alpha: run_alpha / designs.len().max(1) as f64,
    };
    let (mut results, mut reports) = (Vec::new(), Vec::new());
    for d in designs {
        let c = SimConfig {
            stream: scheme_stream(d.scheme.name()),
            ..cfg.clone()
        };
        let s = d.scheme.system(sys);
        let report = simulate_schedule(&s, &d.schedule, &c, progress)?;
        let v = validate_report(&s, &d.schedule, &report, &ClosedForms::default(), criteria)?;
        results.push((d.scheme, v));
        reports.push(report);
    }
    Ok(ValidateStudy {
        tests: results.iter().map(|(_, v)| v.rule.tests).sum(),
        pass: results.iter().all(|(_, v)| v.pass),
        per_slot_test: PerSlotTest::of(&cfg),
        cfg,
        results,
        reports,
        run_alpha,
        criteria,
    })
}
