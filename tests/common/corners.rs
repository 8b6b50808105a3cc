//! The corners of the pinned input box, shared by the simulator's edge tests
//! (tests/sim_edges.rs, tests/fading_edges.rs).

use uavsec::model::{Budget, Schedule, System};

/// A system with the given geometry and radio constants (powers set by the schedule).
pub fn system(height: f64, bob: [f64; 2], eve: [f64; 2], gamma0: f64, eta: f64, p: f64) -> System {
    System {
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
        budget: Budget {
            pa_bar: p,
            pa_hat: p,
            pb_bar: p,
            pb_hat: p,
        },
        alpha_bar: 0.5,
    }
}

/// Three slots: above Bob, above Eve, at the far corner of the box.
pub fn schedule(sys: &System, pa: f64, pb: f64, alpha: f64) -> Schedule {
    Schedule {
        x: vec![sys.bob[0], sys.eve[0], 1e5],
        y: vec![sys.bob[1], sys.eve[1], -1e5],
        pa: vec![pa; 3],
        pb: vec![pb; 3],
        alpha: vec![alpha; 3],
    }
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
