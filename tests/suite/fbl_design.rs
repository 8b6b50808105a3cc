//! Short packets in the design world (docs/fbl.md sections 3-5): every
//! sending slot's realised error is eps and its leakage delta (to 1e-12), in
//! the schedule-level code and through the simulated-world code with an
//! ideal world; and n -> inf reproduces the ASR, within the exact
//! 1/sqrt(n) bound of (F3).

use crate::common::{paper_system, solve};
use uavsec::model::eve::{Nominal, WorstCaseDisk};
use uavsec::model::fbl::{FblTargets, dispersion, q_inv};
use uavsec::model::fbl_schedule::{design_slots, summarise};
use uavsec::scenario::{Impairments, Scenario};
use uavsec::solver::Scheme;
use uavsec::test_support::sim::fbl::{FblMethod, FblRun, simulated_fbl};

fn targets(n: f64, eps: f64, delta: f64) -> FblTargets {
    FblTargets {
        blocklength: n,
        epsilon: eps,
        delta,
    }
}

/// Every scheme's schedule, every target: error = eps and leakage = delta in
/// every sending slot where Eve receives a signal (gamma_E > 0; else 0 leaks).
#[test]
fn design_world_error_is_eps_and_leakage_is_delta_in_every_sending_slot() {
    let sc = Scenario::paper();
    let mut checked = 0;
    for scheme in Scheme::ALL {
        let (sys, sol) = solve(&sc, scheme);
        let ssys = scheme.system(&sys);
        for t in [
            targets(50.0, 1e-3, 1e-3),
            targets(200.0, 1e-2, 0.2),
            targets(1e4, 1e-5, 1e-4),
        ] {
            let slots = design_slots(&sol.schedule, &ssys, &Nominal, &t);
            for (k, s) in slots.iter().enumerate() {
                if !s.rates.sends() {
                    continue;
                }
                assert!(
                    (s.block_error - t.epsilon).abs() < 1e-12,
                    "{scheme} slot {k}: {}",
                    s.block_error
                );
                assert!(
                    (s.leakage - t.delta).abs() < 1e-12,
                    "{scheme} slot {k}: {}",
                    s.leakage
                );
                checked += 1;
            }
            let m = summarise(&slots);
            if m.silent_slots < slots.len() {
                assert!((m.ail.unwrap() - t.delta).abs() < 1e-12);
                assert!((m.bler_bob.unwrap() - t.epsilon).abs() < 1e-12);
            }
        }
    }
    assert!(checked > 300, "only {checked} sending slots checked");
}

/// The same through `simulated_fbl` with the ideal world (LoS, Eve where
/// designed): the simulated world is the design world, slot for slot.
#[test]
fn ideal_simulated_world_is_the_design_world() {
    let sc = Scenario::paper();
    let (sys, sol) = solve(&sc, Scheme::Jtdora);
    let t = targets(200.0, 1e-3, 1e-3);
    let run = FblRun {
        targets: t,
        coherence_symbols: 100,
        seed: 1,
        stream: 2,
        joint: false,
        g2g_scale: 1.0,
    };
    let w = simulated_fbl(&sys, &sol.schedule, &Nominal, &Impairments::IDEAL, &run).unwrap();
    assert_eq!(w.method, FblMethod::Quadrature);
    for (k, s) in w.slots.iter().enumerate() {
        if s.slot.rates.sends() {
            assert!((s.slot.block_error - 1e-3).abs() < 1e-12, "slot {k}");
            assert!((s.slot.leakage - 1e-3).abs() < 1e-12, "slot {k}");
        }
    }
    assert!((w.summary.ast - w.design.ast).abs() < 1e-12);
    assert_eq!(w.summary.silent_slots, w.design.silent_slots);
}

/// The robust scheme's rates come from the worst-case Eve it was designed
/// against: against that Eve the leakage is delta, against the nominal one below.
#[test]
fn rates_follow_the_eve_model_of_the_design() {
    let mut sc = Scenario::paper();
    sc.geometry.eve_uncertainty_m = 25.0;
    let sys = sc.system().unwrap();
    let settings = (&sc.solver).try_into().unwrap();
    let sol = uavsec::solver::solve_scheme_at(&sys, Scheme::Rjtdora, settings, 25.0);
    let ssys = Scheme::Rjtdora.system(&sys);
    let t = targets(200.0, 1e-3, 1e-3);
    let wc = design_slots(&sol.schedule, &ssys, &WorstCaseDisk::new(25.0), &t);
    let nominal = design_slots(&sol.schedule, &ssys, &Nominal, &t);
    let (a, b) = (summarise(&wc), summarise(&nominal));
    assert!((a.ail.unwrap() - 1e-3).abs() < 1e-12);
    // A lower redundancy rate suffices against the nominal Eve: more throughput.
    assert!(b.ast > a.ast, "{} vs {}", b.ast, a.ast);
}

/// n -> inf: AST / (1 - eps) -> ASR, from below, within the exact bound
/// 0.5 mean_n (sqrt(V_B) Qinv(eps) + sqrt(V_E) Qinv(delta)) / sqrt(n)
/// ([.]^+ is 1-Lipschitz), at n = 1e4, 1e6, 1e8, for every paper scheme.
#[test]
fn long_packets_reproduce_the_asr() {
    let sys = paper_system();
    let sc = Scenario::paper();
    for scheme in Scheme::ALL {
        let (_, sol) = solve(&sc, scheme);
        let ssys = scheme.system(&sys);
        let asr = sol.schedule.asr(&ssys);
        let (eps, delta) = (1e-3, 1e-3);
        let links: Vec<_> = (0..sol.schedule.len())
            .map(|n| sol.schedule.link(&ssys, n))
            .collect();
        let spread = 0.5
            * links
                .iter()
                .map(|l| {
                    dispersion(l.sinr_bob()).sqrt() * q_inv(eps)
                        + dispersion(l.sinr_eve()).sqrt() * q_inv(delta)
                })
                .sum::<f64>()
            / links.len() as f64;
        let mut last_gap = f64::INFINITY;
        for n in [1e4, 1e6, 1e8] {
            let m = summarise(&design_slots(
                &sol.schedule,
                &ssys,
                &Nominal,
                &targets(n, eps, delta),
            ));
            let gap = asr - m.ast / (1.0 - eps);
            assert!(
                gap >= -1e-12,
                "{scheme} n {n}: AST above the ASR by {}",
                -gap
            );
            assert!(
                gap <= spread / n.sqrt() + 1e-12,
                "{scheme} n {n}: gap {gap} > bound {}",
                spread / n.sqrt()
            );
            assert!(gap <= last_gap);
            last_gap = gap;
        }
        assert!(last_gap < 1e-3, "{scheme}: gap {last_gap} at n = 1e8");
    }
}
