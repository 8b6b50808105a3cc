//! The corners of the pinned input box, shared by the simulator's edge tests
//! (tests/suite/sim_edges.rs, tests/suite/fading_edges.rs).

use uavsec::model::{Budget, Schedule, System, SystemSpec};
use uavsec::sim::{SimConfig, SimReport, simulate_schedule};

/// A system with the given geometry and radio constants (powers set by the schedule).
pub fn system(height: f64, bob: [f64; 2], eve: [f64; 2], gamma0: f64, eta: f64, p: f64) -> System {
    System::new(SystemSpec {
        height,
        bob,
        eve,
        start: [0.0, 0.0],
        end: [0.0, 0.0],
        speed: 1.0,
        duration: 1.0,
        slots: 3,
        gamma0,
        eta,
        p_ave: p,
        budget: Budget::new(p, p, p, p).unwrap(),
        alpha_bar: 0.5,
    })
    .unwrap()
}

/// Three slots: above Bob, above Eve, at the far corner of the box.
pub fn schedule(sys: &System, pa: f64, pb: f64, alpha: f64) -> Schedule {
    Schedule::new(
        vec![sys.bob()[0], sys.eve()[0], 1e5],
        vec![sys.bob()[1], sys.eve()[1], -1e5],
        vec![pa; 3],
        vec![pb; 3],
        vec![alpha; 3],
    )
    .unwrap()
}

/// Simulate one corner: Ok (a panic naming the corner otherwise), every
/// number of the report finite, and each slot's gamma_B and signed analytic
/// rate finite.
pub fn finite_report(sys: &System, sched: &Schedule, cfg: &SimConfig) -> SimReport {
    let rep = simulate_schedule(sys, sched, cfg, None)
        .unwrap_or_else(|e| panic!("{sys:?} {sched:?}: {e}"));
    let json = serde_json::to_value(&rep).unwrap();
    assert_all_finite(&json, "report");
    for r in &rep.per_slot {
        assert!(r.gamma_b_empirical.is_finite() && r.rsec_signed_analytic.is_finite());
    }
    rep
}

pub fn assert_all_finite(v: &serde_json::Value, path: &str) {
    match v {
        serde_json::Value::Number(n) => assert!(n.as_f64().unwrap().is_finite(), "{path}"),
        serde_json::Value::Array(a) => a
            .iter()
            .enumerate()
            .for_each(|(i, x)| assert_all_finite(x, &format!("{path}[{i}]"))),
        serde_json::Value::Object(o) => o
            .iter()
            .for_each(|(k, x)| assert_all_finite(x, &format!("{path}.{k}"))),
        _ => {}
    }
}

/// Calls `f` at every corner of the pinned box (heights 1 and 1e4 m, gamma0 0 and
/// 150 dB, eta just above 2 and 10, Bob-Eve 1 m apart and 2.8e5 m apart, the
/// smallest and the largest power the derived checks allow, and three
/// (Pb, alpha) settings) and returns how many there were (96).
pub fn for_each_corner(mut f: impl FnMut(&System, &Schedule)) -> usize {
    let mut corners = 0;
    for height in [1.0, 1e4] {
        for gamma0_db in [0.0f64, 150.0] {
            for eta in [2.000_001, 10.0] {
                for (bob, eve) in [([0.0, 0.0], [1.0, 0.0]), ([-1e5, -1e5], [1e5, 1e5])] {
                    let gamma0 = 10f64.powf(gamma0_db / 10.0);
                    let d_be = uavsec::model::distance(bob, eve);
                    // Largest power the derived checks allow (peak 60 dBm x 1000 = 1 kW).
                    let p_hi = 1e3f64
                        .min(1e15 * height * height / gamma0)
                        .min(1e15 * d_be.powf(eta) / gamma0);
                    for p in [1e-13, p_hi] {
                        let sys = system(height, bob, eve, gamma0, eta, p);
                        for (pb, alpha) in [(0.0, 1.0), (p, 0.5), (p, 0.0)] {
                            f(&sys, &schedule(&sys, p, pb, alpha));
                            corners += 1;
                        }
                    }
                }
            }
        }
    }
    corners
}
