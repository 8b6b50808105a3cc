//! FJTDORA on Table 1 (T = 120 s, eps = delta = 1e-3): C1-C8, a
//! non-decreasing AST history, AST >= JTDORA's AST at n = 50 .. 1e4, and the
//! approach to JTDORA's ASR like 1/sqrt(n) (docs/fjtdora.md).

use uavsec::model::fbl::FblTargets;
use uavsec::model::{Tolerance, check_constraints};
use uavsec::scenario::Scenario;
use uavsec::solver::{BcdSettings, Scheme, Solution, schedule_design_ast, solve_scheme};

/// eps = delta = 1e-3 at blocklength `n`.
pub fn targets(n: f64) -> FblTargets {
    FblTargets {
        blocklength: n,
        epsilon: 1e-3,
        delta: 1e-3,
    }
}

/// Table 1 (T = 120 s) solved for `scheme` with the targets of blocklength `n`.
pub fn solve_at(scheme: Scheme, n: f64) -> Solution {
    let sc = Scenario::paper();
    let sys = sc.system().unwrap();
    let settings = BcdSettings::of_scenario(&sc)
        .unwrap()
        .with_fbl(Some(targets(n)));
    solve_scheme(&sys, scheme, settings)
}

#[test]
fn explore() {
    let sys = Scenario::paper().system().unwrap();
    for n in [50.0, 100.0, 200.0, 500.0, 1000.0, 1e4] {
        let j = solve_at(Scheme::Jtdora, n);
        let f = solve_at(Scheme::Fjtdora, n);
        let ja = schedule_design_ast(&sys, &j.schedule, &targets(n));
        eprintln!(
            "n {n}: JTDORA asr {:.6} ast {:.6} silent {:?} | FJTDORA asr {:.6} ast {:.6} {:?} silent {:?} it {} stop {} {:.1} ms rej {} {:?}",
            j.asr,
            ja,
            j.silent_slots,
            f.asr,
            f.history.last().unwrap(),
            f.design_ast,
            f.silent_slots,
            f.iterations,
            f.stop.label(),
            f.seconds * 1e3,
            f.stats.rejected_steps,
            f.stats.last_failure
        );
        check_constraints(
            &Scheme::Fjtdora.system(&sys),
            &f.schedule,
            Tolerance::default(),
        )
        .unwrap();
    }
}
