//! Issue 22 part 2, "count first": the BCD's clarabel solves and
//! interior-point iterations by phase (`BcdStats::clarabel_solves`,
//! `BcdStats::ipm_iterations`: main BCD, tight phase, corner-escape run;
//! docs/solver.md, "Counts"). Deterministic solves: no statistical error rate.
//! The table of BENCHMARKS.md ("Issue 22, part 2: counts") is printed by the
//! ignored test: `cargo test --release --test suite solver_counts:: --
//! --ignored --nocapture`.

use uavsec::scenario::Scenario;
use uavsec::solver::{Scheme, Solution, solve_scheme};

/// JTDORA on Table 1 with `slots` slots, and at `p_ave_dbm`, `lambda`.
fn jtdora(slots: u64, p_ave_dbm: f64, lambda: f64) -> Solution {
    let mut sc = Scenario::paper();
    sc.mobility.slots = slots;
    sc.power.p_ave_dbm = p_ave_dbm;
    sc.power.lambda = lambda;
    let sys = sc.system().unwrap();
    solve_scheme(&sys, Scheme::Jtdora, (&sc.solver).try_into().unwrap())
}

#[test]
fn table1_counts_one_solve_per_trajectory_step_and_a_tight_phase() {
    let p = Scenario::paper();
    let sol = jtdora(p.mobility.slots, p.power.p_ave_dbm, p.power.lambda);
    let (s, it) = (sol.stats.clarabel_solves, sol.stats.ipm_iterations);
    assert!(sol.stop.is_converged());
    assert_eq!((sol.restarts, sol.stats.trajectory_fallbacks), (0, 0));
    // One trajectory step per BCD iteration, each solved at the first attempt.
    assert_eq!(s[0] + s[1], sol.iterations, "{s:?}");
    // The final tight phase ran (docs/solver.md, "Stopping rule"); no escape run.
    assert!(s[1] >= 1 && s[2] == 0, "{s:?}");
    assert_eq!(it[2], 0);
    // clarabel reports its iterations: a few per solve, within max_iter.
    for phase in 0..2 {
        assert!(
            it[phase] >= 3 * s[phase] && it[phase] <= 200 * s[phase],
            "{it:?} {s:?}"
        );
    }
}

#[test]
fn corner_escape_run_is_counted_apart() {
    // -5 dBm, lambda = 0.9: JTDORA ends in the no-AN corner and restarts
    // (tests/suite/solver_convergence.rs).
    let sol = jtdora(100, -5.0, 0.9);
    assert_eq!(sol.restarts, 1);
    let (s, it) = (sol.stats.clarabel_solves, sol.stats.ipm_iterations);
    assert!(s[0] >= 1 && s[2] >= 1 && it[2] >= 3 * s[2], "{s:?} {it:?}");
}

/// Prints the counts for N = 100, 200, 400, 1000 (BENCHMARKS.md).
#[test]
#[ignore = "N up to 1000: run in release with --ignored --nocapture"]
fn counts_by_phase_against_n() {
    eprintln!("N | solves main/tight/escape | IPM iterations | per solve | clarabel ms per solve");
    for n in [100u64, 200, 400, 1000] {
        let sol = jtdora(n, 0.0, 0.5);
        let (s, it) = (sol.stats.clarabel_solves, sol.stats.ipm_iterations);
        let solves: usize = s.iter().sum();
        eprintln!(
            "{n} | {s:?} | {it:?} | {:.1} | {:.1}",
            it.iter().sum::<usize>() as f64 / solves as f64,
            1e3 * sol.stats.clarabel_seconds / solves as f64
        );
    }
}
