//! The running tally of [`super::validate_report`] over the slots and its verdict.

use super::{Criteria, FadingForms, Test, Validation};
use crate::sim::estimators::z_score;
use crate::sim::report::SlotResult;
use crate::sim::stats::{FamilyRule, t_two_sided_tail};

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

/// What `validate_report` gathers over the slots: the family's tests, the
/// failures, the pooled sums, the silent count and the largest |z|.
pub(super) struct Tally {
    pub(super) tests: Vec<Test>,
    pub(super) failures: Vec<String>,
    pool_b: Pool,
    pool_e: Pool,
    pool_rb: Pool,
    pool_re: Pool,
    rates_pooled: bool,
    pub(super) silent: usize,
    max_z: (f64, usize, &'static str),
}

impl Default for Tally {
    fn default() -> Self {
        Tally {
            tests: Vec::new(),
            failures: Vec::new(),
            pool_b: Pool::default(),
            pool_e: Pool::default(),
            pool_rb: Pool::default(),
            pool_re: Pool::default(),
            rates_pooled: false,
            silent: 0,
            max_z: (0.0f64, 0usize, "gamma_b"),
        }
    }
}

impl Tally {
    /// Add slot `n`'s non-silent SINR (and under fading rate) estimates to the
    /// pools and the largest |z|; `eve`: (closed form, estimate, stderr) of gamma_E.
    pub(super) fn add_slot(
        &mut self,
        r: &SlotResult,
        n: usize,
        gb: f64,
        eve: (f64, f64, f64),
        fading: Option<&FadingForms>,
    ) {
        let (ge, ge_emp, ge_se) = eve;
        if !r.silent_bob {
            self.pool_b.add(r.gamma_b_empirical, gb, r.gamma_b_stderr);
            let z = z_score(r.gamma_b_empirical, gb, r.gamma_b_stderr).abs();
            if z > self.max_z.0 {
                self.max_z = (z, n, "gamma_b");
            }
        }
        if !r.silent_eve {
            self.pool_e.add(ge_emp, ge, ge_se);
            let z = z_score(ge_emp, ge, ge_se).abs();
            if z > self.max_z.0 {
                self.max_z = (z, n, "gamma_e");
            }
        }
        if let Some(f) = fading {
            if let (Some(eb), Some(sb), false) = (r.rate_b_empirical, r.rate_b_stderr, r.silent_bob)
            {
                self.pool_rb.add(eb, f.rates.bob, sb);
                self.rates_pooled = true;
            }
            if let (Some(ee), Some(se), false) = (r.rate_e_empirical, r.rate_e_stderr, r.silent_eve)
            {
                self.pool_re.add(ee, f.rates.eve, se);
            }
        }
    }

    /// The verdict over `n` slots: the pooled tests join the family, which is then
    /// judged by the Bonferroni rule of `criteria`.
    pub(super) fn verdict(self, n: usize, df: f64, criteria: Criteria) -> Validation {
        let Tally {
            mut tests,
            mut failures,
            pool_b,
            pool_e,
            pool_rb,
            pool_re,
            rates_pooled,
            silent,
            max_z,
        } = self;
        let (zb, ze) = (pool_b.z(), pool_e.z());
        let (zrb, zre) = (pool_rb.z(), pool_re.z());
        if rates_pooled {
            tests.push((t_two_sided_tail(zrb, df), n, "rate_b_pooled"));
            tests.push((t_two_sided_tail(zre, df), n, "rate_e_pooled"));
        }
        tests.push((t_two_sided_tail(zb, df), n, "gamma_b_pooled"));
        tests.push((t_two_sided_tail(ze, df), n, "gamma_e_pooled"));
        let rule = FamilyRule::bonferroni(criteria.family_alpha, tests.len(), df);
        let worst = tests
            .iter()
            .copied()
            .fold((1.0, 0, "gamma_b"), |a, t| if t.0 < a.0 { t } else { a });
        // A NaN p-value counts as a rejection.
        let rejected = |p: f64| p.is_nan() || p < rule.per_test_alpha;
        for &(p, slot, name) in tests.iter().filter(|t| rejected(t.0)) {
            failures.push(format!(
                "p = {p:.2e} for {name} at slot {slot} (level alpha / K = {:.2e})",
                rule.per_test_alpha
            ));
        }
        Validation {
            pass: failures.is_empty(),
            criteria,
            rule,
            min_p_value: worst.0,
            worst_slot: worst.1,
            worst_quantity: worst.2.to_string(),
            max_abs_z: max_z.0,
            max_abs_z_slot: max_z.1,
            max_abs_z_quantity: max_z.2.to_string(),
            pooled_z_gamma_b: zb,
            pooled_z_gamma_e: ze,
            pooled_z_rate_b: rates_pooled.then_some(zrb),
            pooled_z_rate_e: rates_pooled.then_some(zre),
            rel_err_gamma_b: pool_b.rel(),
            rel_err_gamma_e: pool_e.rel(),
            silent_excluded: silent,
            failures,
        }
    }
}
