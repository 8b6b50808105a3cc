//! The analytic secrecy rate in the simulated world: one definition that
//! `simulate` (per slot `rsec_analytic`, `asr_analytic`), `validate` and `sweep`
//! (solver-only `asr_analytic`) all use (docs/impairments.md section 5).

use super::chain::receiver::Bob;
use super::ls_estimate::sinr_bob_ls_mean_block;
use crate::model::impairments::sinr_bob_residual;
use crate::model::link::secrecy_rate_from_sinr;
use crate::model::{Schedule, SlotLink, System};
use crate::scenario::Impairments;

/// Slot secrecy rate `0.5 [log2(1+gamma_B) - log2(1+gamma_E)]^+` of `link` (already
/// at Eve's simulated position) with the impairments `imp` (eq. (I1) for a residual,
/// (I6) at L = `simulation.coherence_symbols` for LS-estimated cancellation).
pub fn slot_secrecy_rate_analytic(link: &SlotLink, imp: &Impairments) -> f64 {
    slot_secrecy_rate_at_block(link, imp, imp.ls_block_symbols as f64)
}

/// [`slot_secrecy_rate_analytic`] with LS blocks of mean length `mean_block`
/// (the simulated blocks, docs/impairments.md (I8); unused without LS cancellation).
pub fn slot_secrecy_rate_at_block(link: &SlotLink, imp: &Impairments, mean_block: f64) -> f64 {
    if imp.ls_block().is_some() {
        return secrecy_rate_from_sinr(sinr_bob_ls_mean_block(link, mean_block), link.sinr_eve());
    }
    let rho = imp.an_residual;
    if rho > 0.0 {
        secrecy_rate_from_sinr(sinr_bob_residual(link, rho), link.sinr_eve())
    } else {
        link.secrecy_rate()
    }
}

/// Bob's analytic SINR in the simulated world, the counterpart of his regression
/// estimate: gamma_B, gamma_B(rho) (I1), or gamma_LS (I6) at mean block `mean_block`.
pub fn bob_sinr_analytic(link: &SlotLink, imp: &Impairments, mean_block: f64) -> f64 {
    if imp.ls_block().is_some() {
        sinr_bob_ls_mean_block(link, mean_block)
    } else {
        Bob::analytic_sinr(link, imp.an_residual)
    }
}

/// The link of slot `n` in the simulated world: Eve at her true (or per-slot
/// worst) position, the schedule as designed.
pub fn simulated_link(design: &System, sched: &Schedule, imp: &Impairments, n: usize) -> SlotLink {
    sched.link(&imp.simulated_system_at(design, sched.position(n)), n)
}

/// `asr_analytic`: the mean over slots of [`slot_secrecy_rate_analytic`] in the
/// simulated world (no Monte Carlo; what `simulate` reports beside its estimate).
pub fn asr_analytic(design: &System, sched: &Schedule, imp: &Impairments) -> f64 {
    let n = sched.len();
    (0..n)
        .map(|k| slot_secrecy_rate_analytic(&simulated_link(design, sched, imp, k), imp))
        .sum::<f64>()
        / n as f64
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::baseline_trajectory;
    use crate::scenario::Scenario;
    use crate::sim::{SimConfig, simulate_schedule};

    /// The solver-only `asr_analytic` is the simulator's, bit for bit, with a
    /// residual and Eve moved (the one-definition rule).
    #[test]
    fn asr_analytic_is_the_simulators() {
        let mut sc = Scenario::paper();
        sc.bob.an_residual_db = Some(-20.0);
        sc.geometry.eve_true_xy_m = Some([80.0, 20.0]);
        sc.validate().unwrap();
        let sys = sc.system().unwrap();
        let traj = baseline_trajectory(&sys);
        let sched = Schedule::constant(&traj, sys.budget.pa_bar, sys.budget.pb_bar, 0.6);
        let cfg = SimConfig {
            trials: 300,
            batches: 2,
            ..SimConfig::from_scenario(&sc)
        };
        let r = simulate_schedule(&sys, &sched, &cfg, None).unwrap();
        let a = asr_analytic(&sys, &sched, &cfg.impairments);
        assert_eq!(a.to_bits(), r.asr_analytic.to_bits());
        assert!(a != r.asr_ideal);
    }
}
