//! `validate` with extra Eves (`geometry.extra_eves_xy_m`): every extra Eve's
//! per-slot quantities join the family of tests with the scenario's Eve's
//! tests (the exact F test of gamma_E,k; under fading the batch-means t tests
//! of E gamma_E,k and E log2(1 + gamma_E,k); the joint Eve's z-scores), so the
//! Bonferroni level alpha / K counts them (docs/statistics.md "Several Eves").

use super::tally::Tally;
use super::{ClosedForms, Test, slot_forms};
use crate::model::fading::GainRule;
use crate::model::{Schedule, System};
use crate::sim::estimators::z_score;
use crate::sim::eves::eve_system;
use crate::sim::report::{SimReport, SlotResult};
use crate::sim::stats::{lsq_p_value, t_two_sided_tail};

/// `$q` with the suffixes `_eve1` .. `_eve16` (the test names of the extra Eves).
macro_rules! per_eve {
    ($q:literal) => {
        [
            concat!($q, "_eve1"),
            concat!($q, "_eve2"),
            concat!($q, "_eve3"),
            concat!($q, "_eve4"),
            concat!($q, "_eve5"),
            concat!($q, "_eve6"),
            concat!($q, "_eve7"),
            concat!($q, "_eve8"),
            concat!($q, "_eve9"),
            concat!($q, "_eve10"),
            concat!($q, "_eve11"),
            concat!($q, "_eve12"),
            concat!($q, "_eve13"),
            concat!($q, "_eve14"),
            concat!($q, "_eve15"),
            concat!($q, "_eve16"),
        ]
    };
}

const GAMMA_E: [&str; 16] = per_eve!("gamma_e");
const RATE_E: [&str; 16] = per_eve!("rate_e");
const GAMMA_J: [&str; 16] = per_eve!("gamma_j");
const RATE_J: [&str; 16] = per_eve!("rate_j");

/// Extra Eve k's (>= 1) tests of slot n: the exact F test of gamma_E,k on a
/// slot-constant channel, the batch-means t tests under fading, and the joint
/// Eve's z-scores (Student t, `df` degrees of freedom).
fn eve_tests(
    r: &SlotResult,
    ge: f64,
    fading: Option<(f64, f64)>,
    df: f64,
    n: usize,
    k: usize,
) -> Vec<Test> {
    let i = k - 1;
    let mut out = Vec::new();
    let mut t = |emp: Option<f64>, se: Option<f64>, ana: f64, name| {
        if let (Some(e), Some(s)) = (emp, se) {
            out.push((t_two_sided_tail(z_score(e, ana, s), df), n, name));
        }
    };
    match fading {
        Some((mean_gamma, rate)) => {
            t(
                r.gamma_e_empirical,
                r.gamma_e_stderr,
                mean_gamma,
                GAMMA_E[i],
            );
            t(r.rate_e_empirical, r.rate_e_stderr, rate, RATE_E[i]);
        }
        None => {
            if let Some(s) = r.lsq_e {
                out.push((lsq_p_value(s.t, s.symbols, s.sss, ge), n, GAMMA_E[i]));
            }
        }
    }
    for (name, z) in [(GAMMA_J[i], r.gamma_j_z), (RATE_J[i], r.rate_j_z)] {
        if let Some(z) = z {
            out.push((t_two_sided_tail(z, df), n, name));
        }
    }
    out
}

/// Add every extra Eve's tests of `report` to the tally `t` (no-op with one Eve);
/// a silent slot is checked exactly (her closed form must be 0).
pub(super) fn add_extra_eves(
    sys: &System,
    sched: &Schedule,
    report: &SimReport,
    forms: &ClosedForms,
    rule: Option<&GainRule>,
    lbar: f64,
    t: &mut Tally,
) {
    let Some(eves) = &report.eves else { return };
    let imp = report.config.impairments;
    let df = f64::from(report.config.batches) - 1.0;
    for (k, rows) in eves.per_eve.iter().enumerate().skip(1) {
        let e = eves.positions[k];
        for (n, r) in rows.iter().enumerate() {
            let link = sched.link(&eve_system(sys, &imp, e, sched.position(n)), n);
            let (f, _, ge) = slot_forms(forms, &imp, rule, lbar, &link);
            if r.silent_eve {
                t.silent += 1;
                if ge != 0.0 {
                    t.failures.push(format!(
                        "slot {n}, Eve {k}: no signal reaches her (Pa h alpha = 0), so gamma_E = 0 exactly, but the closed form gives {ge:e}"
                    ));
                }
                continue;
            }
            let fading = f.map(|f| (f.gamma_e, f.rates.eve));
            t.tests.extend(eve_tests(r, ge, fading, df, n, k));
        }
    }
}
