//! The JSON of a solver's solution (`solve --json`).

use crate::solver::Solution;
use serde_json::{Value, json};

/// The ASR of `s`'s schedule against the paper's Eve and, when `r > 0`, its
/// worst case over the disk of radius `r` (docs/robust-eve.md (E2)).
pub fn evaluated_asr(s: &Solution, r: f64) -> (f64, Option<f64>) {
    (s.asr_ideal, (r > 0.0).then_some(s.asr_worst_case))
}

/// JSON of one solution (SI units: m, W, s); `asr` and `history` are against
/// `eve_model`, `asr_worst_case` is present when `r > 0`.
pub fn solution_json(s: &Solution, r: f64, per_slot: bool) -> Value {
    let (nominal, worst) = evaluated_asr(s, r);
    let mut v = json!({
        "name": s.scheme.name(),
        "eve_model": s.eve.name(),
        "asr": s.asr,
        "asr_ideal": nominal,
        "iterations": s.iterations,
        "history": s.history,
        "stop_reason": s.stop.label(),
        "seconds": s.seconds,
        "rejected_steps": s.stats.rejected_steps,
        "trajectory_almost_solved": s.stats.almost_solved,
        "trajectory_failures": s.stats.trajectory_failures,
        "trajectory_fallbacks": s.stats.trajectory_fallbacks,
        "power_failures": s.stats.power_failures,
        "restarts": s.restarts,
    });
    if let Some(w) = worst {
        v["asr_worst_case"] = json!(w);
        v["eve_uncertainty_m"] = json!(r);
    }
    if per_slot {
        v["schedule"] = json!({
            "x": s.schedule.x, "y": s.schedule.y, "pa": s.schedule.pa,
            "pb": s.schedule.pb, "alpha": s.schedule.alpha,
        });
    }
    v
}
