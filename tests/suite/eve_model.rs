//! The Eve-model extension point (docs/extending.md): a model defined in this
//! file alone runs through the solver, and its rate is what the solution and
//! its JSON report; the registry and the scheme keys behave.

use std::sync::Arc;
use uavsec::cli::solution_json;
use uavsec::model::eve::{EveModel, EveSpec, Nominal, REGISTRY, eve_model};
use uavsec::model::link::{distance_sq, los_gain};
use uavsec::model::{Point, Schedule, SlotLink, System};
use uavsec::scenario::Scenario;
use uavsec::solver::{Scheme, parse_schemes, solve_scheme, solve_scheme_against};

/// Test-only Eve: the paper's Eve with a receive antenna 6 dB better (4x gain).
#[derive(Debug)]
struct LoudEve;

impl EveModel for LoudEve {
    fn name(&self) -> &str {
        "loud-eve (test)"
    }
    fn link(&self, sys: &System, w: Point, pa: f64, pb: f64, alpha: f64) -> SlotLink {
        let l = SlotLink::at(sys, w, pa, pb, alpha);
        let h_ae = 4.0 * los_gain(sys.gamma0(), distance_sq(w, sys.eve(), sys.height()));
        SlotLink::new(l.pa(), l.pb(), l.alpha(), l.h_ab(), h_ae).unwrap()
    }
    fn distance_terms_scaled(&self, sys: &System, ws: Point) -> Vec<(f64, Point)> {
        // h_ae = 4 gamma0 / (d^2 + H^2) = gamma0 / (H^2 (f + 1)) with
        // f = (d^2 + H^2) / (4 H^2) - 1: convex in w, gradient 2 (ws - e) / 4.
        let (d2, g) = Nominal.distance_terms_scaled(sys, ws)[0];
        vec![((d2 + 1.0) / 4.0 - 1.0, [g[0] / 4.0, g[1] / 4.0])]
    }
}

/// Independent ASR against the loud Eve, from the closed forms of eq. (11).
fn loud_asr(s: &Schedule, sys: &System) -> f64 {
    let rates: Vec<f64> = (0..s.len())
        .map(|n| {
            let l = s.link(sys, n);
            let l = SlotLink::new(l.pa(), l.pb(), l.alpha(), l.h_ab(), l.h_ae() * 4.0).unwrap();
            l.secrecy_rate()
        })
        .collect();
    rates.iter().sum::<f64>() / rates.len() as f64
}

#[test]
fn a_test_only_eve_model_runs_through_the_solver_and_reaches_the_json() {
    let sc = Scenario::paper();
    let sys = sc.system().unwrap();
    let set = (&sc.solver).try_into().unwrap();
    let sol = solve_scheme_against(&sys, Scheme::Jtdora, set, Arc::new(LoudEve));
    assert_eq!(sol.eve.name(), "loud-eve (test)");
    assert!(sol.stop.is_converged(), "{}", sol.stop.label());
    let truth = loud_asr(&sol.schedule, &sys);
    assert!(
        (sol.asr - truth).abs() <= 1e-14 * truth,
        "{} vs {truth}",
        sol.asr
    );
    assert!(sol.history.windows(2).all(|h| h[1] >= h[0]));
    // Designed against a stronger Eve, the rate against her is lower than the
    // paper's design achieves against the paper's Eve, and the design differs.
    let nominal = solve_scheme(&sys, Scheme::Jtdora, set);
    assert!(sol.asr < nominal.asr);
    assert!(sol.asr >= loud_asr(&nominal.schedule, &sys) - 1e-12);
    let v = solution_json(&sol, 0.0, false);
    assert_eq!(v["eve_model"], "loud-eve (test)");
    assert_eq!(v["asr"].as_f64(), Some(sol.asr));
    assert_eq!(v["asr_ideal"].as_f64(), Some(sol.asr_ideal));
    assert!(v.get("asr_worst_case").is_none());
}

#[test]
fn registry_names_and_scheme_keys_are_stable() {
    let names: Vec<&str> = REGISTRY.iter().map(|e| e.name).collect();
    assert_eq!(names, ["nominal", "worst-case-disk", "worst-of-several"]);
    let sys = Scenario::paper().system().unwrap();
    let one = EveSpec::single(&sys, 25.0);
    assert!(eve_model("nominal", &one).is_some());
    assert!(eve_model("no-such-eve", &one).is_none());
    for s in Scheme::REGISTERED {
        assert_eq!(
            s.stream_key(),
            uavsec::test_support::sim::rng::fnv1a64(s.name())
        );
        assert_eq!(s.name().parse::<Scheme>().unwrap(), s);
        assert!(s.eve_model(&one).name() == s.def().eve);
    }
    // Keys are distinct, and the paper's schemes keep their positions.
    let mut keys: Vec<u64> = Scheme::REGISTERED.iter().map(|s| s.stream_key()).collect();
    keys.sort_unstable();
    keys.dedup();
    assert_eq!(keys.len(), Scheme::REGISTERED.len());
    for (k, s) in Scheme::ALL.iter().enumerate() {
        assert_eq!(s.index(), k as u64);
    }
    assert_eq!(parse_schemes("all").unwrap(), Scheme::ALL.to_vec());
    assert_eq!(
        parse_schemes("jtdora, RJTDORA").unwrap(),
        vec![Scheme::Jtdora, Scheme::Rjtdora]
    );
}
