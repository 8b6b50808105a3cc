//! The analytic counterparts in the simulated world: one definition that
//! `simulate` (per slot `rsec_analytic`, `asr_analytic`, the SINR and rate
//! columns), `validate` and `sweep` (solver-only `asr_analytic`) all use
//! (docs/impairments.md sections 3 and 5).

use super::chain::receiver::{Bob, PaperEve};
use super::ls_estimate::{ls_cancels, sinr_bob_ls_mean_block};
pub use super::outage::slot_outage_analytic;
use crate::model::fading::{
    ErgodicRates, GainRule, ergodic_rates, sinr_bob_fading, sinr_eve_fading,
};
use crate::model::joint_eve_fading::{ergodic_joint_eve_rate, ergodic_joint_eve_sinr};
use crate::model::link::secrecy_rate_from_sinr;
use crate::model::rician_ls::ergodic_bob_ls;
use crate::model::{Schedule, SlotLink, System};
use crate::scenario::Impairments;

/// The fading rule of the simulated world, built once per run (None = pure LoS).
pub fn fading_rule(imp: &Impairments) -> Option<GainRule> {
    imp.fading.is_faded().then(|| GainRule::new(imp.fading))
}

/// One slot's analytic values: SINR columns (E gamma under fading), rate columns
/// (E log2(1 + gamma)), and the secrecy rate signed and clipped.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SlotAnalytic {
    pub gamma_b: f64,
    pub gamma_e: f64,
    pub rate_b: f64,
    pub rate_e: f64,
    pub rsec_signed: f64,
    pub rsec: f64,
}

/// log2(1 + g), floored so that an estimate g <= -1 gives a finite value.
pub(crate) fn log2_1p(g: f64) -> f64 {
    (1.0 + g).max(1e-300).log2()
}

/// E gamma_B and E gamma_E under the rule's fading with residual rho (tensor
/// product of the rule over x1 and x2, x3; docs/impairments.md eqs. (R1)-(R3)).
pub fn mean_sinrs(rule: &GainRule, l: &SlotLink, rho: f64) -> (f64, f64) {
    let (x, w) = rule.nodes();
    let e2 = |f: &dyn Fn(f64, f64) -> f64| -> f64 {
        x.iter()
            .zip(w)
            .map(|(&u, &wu)| wu * x.iter().zip(w).map(|(&v, &wv)| wv * f(u, v)).sum::<f64>())
            .sum()
    };
    let gb = if rho > 0.0 {
        e2(&|x1, x2| sinr_bob_fading(l, rho, x1, x2))
    } else {
        rule.expect(|x2| sinr_bob_fading(l, 0.0, 1.0, x2))
    };
    (gb, e2(&|x1, x3| sinr_eve_fading(l, x1, x3)))
}

/// The slot's analytic values with the fading formulas `rates` and `sinrs`
/// (injectable, so that `validate` can show that a perturbed formula fails).
/// `mean_block`: the simulated LS blocks' mean length (eq. (I8); used only with
/// LS-estimated cancellation; under fading the blocks are whole, `mean_block` = L).
pub(crate) fn slot_analytic_with(
    link: &SlotLink,
    imp: &Impairments,
    rule: Option<&GainRule>,
    mean_block: f64,
    rates: fn(&GainRule, &SlotLink, f64) -> ErgodicRates,
    sinrs: fn(&GainRule, &SlotLink, f64) -> (f64, f64),
) -> SlotAnalytic {
    let rho = imp.an_residual;
    let Some(rule) = rule else {
        let (gb, ge) = (
            bob_sinr_analytic(link, imp, mean_block),
            PaperEve::analytic_sinr(link),
        );
        let (rb, re) = (log2_1p(gb), log2_1p(ge));
        let rsec = if rho > 0.0 || ls_cancels(imp, link) {
            secrecy_rate_from_sinr(gb, ge)
        } else {
            link.secrecy_rate()
        };
        return SlotAnalytic {
            gamma_b: gb,
            gamma_e: ge,
            rate_b: rb,
            rate_e: re,
            rsec_signed: 0.5 * (rb - re),
            rsec,
        };
    };
    let mut r = rates(rule, link, rho);
    let (mut gb, ge) = sinrs(rule, link, rho);
    if ls_cancels(imp, link) {
        // LS-estimated cancellation: E over x2 of (I6) per block (eq. (I9)).
        let e = ergodic_bob_ls(rule, link, mean_block);
        (gb, r.bob) = (e.sinr, e.rate);
    }
    let signed = 0.5 * (r.bob - r.eve);
    SlotAnalytic {
        gamma_b: gb,
        gamma_e: ge,
        rate_b: r.bob,
        rate_e: r.eve,
        rsec_signed: signed,
        rsec: signed.max(0.0),
    }
}

/// [`slot_analytic_with`] with the model's formulas: eq. (11) / (I1) under LoS,
/// eq. (R5) and the mean SINRs under fading.
pub fn slot_analytic(link: &SlotLink, imp: &Impairments, rule: Option<&GainRule>) -> SlotAnalytic {
    slot_analytic_at_block(link, imp, rule, imp.ls_block_symbols as f64)
}

/// [`slot_analytic`] with LS blocks of mean length `mean_block` (the simulated
/// blocks, docs/impairments.md (I8); unused without LS cancellation).
pub(crate) fn slot_analytic_at_block(
    link: &SlotLink,
    imp: &Impairments,
    rule: Option<&GainRule>,
    mean_block: f64,
) -> SlotAnalytic {
    slot_analytic_with(link, imp, rule, mean_block, ergodic_rates, mean_sinrs)
}

/// Bob's analytic SINR on the LoS channel, the counterpart of his regression
/// estimate: gamma_B, gamma_B(rho) (I1), or gamma_LS (I6) at mean block `mean_block`.
pub(crate) fn bob_sinr_analytic(link: &SlotLink, imp: &Impairments, mean_block: f64) -> f64 {
    if ls_cancels(imp, link) {
        sinr_bob_ls_mean_block(link, mean_block)
    } else {
        Bob::analytic_sinr(link, imp.an_residual)
    }
}

/// Slot secrecy rate of `link` (already at Eve's simulated position) in the
/// simulated world: `0.5 [.]^+` of eq. (11), (I1) or (R5).
pub(crate) fn slot_secrecy_rate_analytic(
    link: &SlotLink,
    imp: &Impairments,
    rule: Option<&GainRule>,
) -> f64 {
    if rule.is_none() {
        // Only the rate is needed: no SINR means by quadrature.
        return slot_analytic(link, imp, None).rsec;
    }
    let rule = rule.unwrap();
    let mut r = ergodic_rates(rule, link, imp.an_residual);
    if ls_cancels(imp, link) {
        r.bob = ergodic_bob_ls(rule, link, imp.ls_block_symbols as f64).rate;
    }
    (0.5 * (r.bob - r.eve)).max(0.0)
}

/// The joint Eve's E log2(1 + gamma_J) under Rician fading (docs/impairments.md
/// eq. (R7)); `Option` so that a model without it can report it absent.
pub(crate) fn joint_eve_rate_fading(rule: &GainRule, link: &SlotLink, mean_g: f64) -> Option<f64> {
    Some(ergodic_joint_eve_rate(rule, link, mean_g))
}

/// The joint Eve's E gamma_J under Rician fading (docs/impairments.md eq. (R7)).
pub(crate) fn joint_eve_sinr_fading(rule: &GainRule, link: &SlotLink, mean_g: f64) -> Option<f64> {
    Some(ergodic_joint_eve_sinr(rule, link, mean_g))
}

/// The link of slot `n` in the simulated world: Eve at her true (or per-slot
/// worst) position, the schedule as designed.
pub(crate) fn simulated_link(
    design: &System,
    sched: &Schedule,
    imp: &Impairments,
    n: usize,
) -> SlotLink {
    sched.link(&imp.simulated_system_at(design, sched.position(n)), n)
}

/// `asr_analytic`: the mean over slots of [`slot_secrecy_rate_analytic`] in the
/// simulated world (no Monte Carlo; what `simulate` reports beside its estimate).
pub fn asr_analytic(design: &System, sched: &Schedule, imp: &Impairments) -> f64 {
    let n = sched.len();
    let rule = fading_rule(imp);
    (0..n)
        .map(|k| {
            slot_secrecy_rate_analytic(&simulated_link(design, sched, imp, k), imp, rule.as_ref())
        })
        .sum::<f64>()
        / n as f64
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::baseline_trajectory;
    use crate::scenario::Scenario;
    use crate::sim::{SimConfig, simulate_schedule};

    /// The solver-only `asr_analytic` of `sc`'s world on the baseline trajectory
    /// (every `step`-th waypoint) and the simulator's, and its `asr_ideal`.
    fn both_asr_analytic(sc: &Scenario, step: usize) -> (f64, f64, f64) {
        sc.validate().unwrap();
        let sys = sc.system().unwrap();
        let traj: Vec<_> = baseline_trajectory(&sys)
            .into_iter()
            .step_by(step)
            .collect();
        let sched = Schedule::constant(&traj, sys.budget.pa_bar, sys.budget.pb_bar, 0.6);
        let cfg = SimConfig {
            trials: 300,
            batches: 2,
            ..SimConfig::from_scenario(sc)
        };
        let r = simulate_schedule(&sys, &sched, &cfg, None).unwrap();
        let a = asr_analytic(&sys, &sched, &cfg.impairments);
        (a, r.asr_analytic, r.asr_ideal)
    }

    /// The solver-only `asr_analytic` is the simulator's, bit for bit, with a
    /// residual and Eve moved (the one-definition rule).
    #[test]
    fn asr_analytic_is_the_simulators() {
        let mut sc = Scenario::paper();
        sc.bob.an_residual_db = Some(-20.0);
        sc.geometry.eve_true_xy_m = Some([80.0, 20.0]);
        let (a, sim, ideal) = both_asr_analytic(&sc, 1);
        assert_eq!(a.to_bits(), sim.to_bits());
        assert!(a != ideal);
    }

    /// The same under Rician fading (one rule per run in both).
    #[test]
    fn asr_analytic_is_the_simulators_under_fading() {
        let mut sc = Scenario::paper();
        sc.channel.rician_k_db = Some(6.0);
        sc.bob.an_residual_db = Some(-30.0);
        let (a, sim, ideal) = both_asr_analytic(&sc, 25);
        assert_eq!(a.to_bits(), sim.to_bits());
        assert!(a < ideal);
    }
}
