//! Issue 8, "JTDORA stops short or sticks": the default stopping rule ends at
//! the converged value, and JTDORA is at least each of its special cases.
//!
//! The full 168-point grid of BENCHMARKS.md (T 100:200:5 s x P_ave -5, 0, 5,
//! 10 dBm x lambda 0.5, 0.9) is `#[ignore]`d (a few minutes in release):
//! `cargo test --release --test solver_convergence -- --ignored --nocapture`.
//! A subset of the grid runs in the normal suite. These are deterministic
//! solves: no statistical error rate is involved.

use rayon::prelude::*;
use uavsec::model::System;
use uavsec::scenario::Scenario;
use uavsec::solver::{BcdSettings, Scheme, solve_scheme};

/// Relative gap allowed between the default run and the epsilon = 1e-8 run.
const GAP: f64 = 2e-4;

#[derive(Debug, Clone, Copy)]
struct Point {
    t: f64,
    p: f64,
    lambda: f64,
}

fn system(pt: Point) -> (System, BcdSettings) {
    let mut sc = Scenario::paper();
    sc.mobility.duration_s = pt.t;
    sc.power.p_ave_dbm = pt.p;
    sc.power.lambda = pt.lambda;
    (sc.system().unwrap(), (&sc.solver).try_into().unwrap())
}

/// ASRs of JTDORA, ANOPC, ANTD, ANERA, TDPC and TDPC with Alice's budget
/// lambda P_ave (JTDORA's no-AN special case), at `epsilon`.
fn asrs(pt: Point, epsilon: Option<f64>) -> [f64; 6] {
    let (sys, set) = system(pt);
    let set = match epsilon {
        Some(e) => BcdSettings::new(e, 10_000, set.inner_passes() as u64).unwrap(),
        None => set,
    };
    let mut out = [0.0; 6];
    for (i, s) in Scheme::ALL.iter().enumerate() {
        let sol = solve_scheme(&sys, *s, set);
        assert!(sol.stop.is_converged(), "{s} {pt:?}: {}", sol.stop.label());
        out[i] = sol.asr;
    }
    let mut lam = sys.spec();
    lam.p_ave = pt.lambda * sys.p_ave();
    let lam = System::new(lam).unwrap();
    out[5] = solve_scheme(&lam, Scheme::Tdpc, set).asr;
    out
}

const NAMES: [&str; 6] = ["JTDORA", "ANOPC", "ANTD", "ANERA", "TDPC", "TDPC(lambda)"];

fn check_grid(points: &[Point]) {
    let rows: Vec<(Point, [f64; 6], [f64; 6])> = points
        .par_iter()
        .map(|&pt| (pt, asrs(pt, None), asrs(pt, Some(1e-8))))
        .collect();
    let mut failures = Vec::new();
    let mut worst = [0.0f64; 6];
    for (pt, def, tight) in &rows {
        for i in 0..6 {
            let gap = (tight[i] - def[i]) / tight[i].max(1e-300);
            worst[i] = worst[i].max(gap);
            if gap > GAP {
                failures.push(format!(
                    "{} {pt:?}: {} vs {} (gap {gap:.2e})",
                    NAMES[i], def[i], tight[i]
                ));
            }
        }
        for i in [1, 2, 3, 5] {
            if def[0] < def[i] {
                failures.push(format!(
                    "JTDORA {} < {} {} at {pt:?}",
                    def[0], NAMES[i], def[i]
                ));
            }
        }
    }
    eprintln!(
        "worst relative gap to epsilon = 1e-8 over {} points:",
        rows.len()
    );
    for i in 0..6 {
        eprintln!("  {:<13} {:.2e}", NAMES[i], worst[i]);
    }
    assert!(
        failures.is_empty(),
        "{} failures:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

fn grid() -> Vec<Point> {
    let mut v = Vec::new();
    for k in 0..21 {
        for p in [-5.0, 0.0, 5.0, 10.0] {
            for lambda in [0.5, 0.9] {
                v.push(Point {
                    t: 100.0 + 5.0 * k as f64,
                    p,
                    lambda,
                });
            }
        }
    }
    v
}

#[test]
fn converged_and_above_special_cases_on_a_grid_subset() {
    let pts: Vec<Point> = grid()
        .into_iter()
        .filter(|pt| [110.0, 140.0].contains(&pt.t))
        .collect();
    check_grid(&pts);
}

#[test]
#[ignore = "168 points, a few minutes in release: run with --ignored"]
fn converged_and_above_special_cases_on_the_full_grid() {
    check_grid(&grid());
}

#[test]
fn jtdora_leaves_the_no_an_corner_at_lambda_0_9() {
    for (p, min) in [(0.0, 0.3312), (-5.0, 0.2307)] {
        let (sys, set) = system(Point {
            t: 120.0,
            p,
            lambda: 0.9,
        });
        let sol = solve_scheme(&sys, Scheme::Jtdora, set);
        assert!(
            sol.asr >= min,
            "JTDORA at {p} dBm, lambda 0.9: {} < {min}",
            sol.asr
        );
    }
}

/// BENCHMARKS.md, "Inner passes": over the full grid, how the default
/// `inner_passes = 20` compares with Algorithm 1 as printed (`inner_passes = 1`),
/// per scheme (printed; asserts only that both runs converge).
#[test]
#[ignore = "168 points x 2 settings: run with --ignored --nocapture"]
fn inner_passes_effect_on_the_full_grid() {
    // Per scheme: (ASR with 20 passes, ASR with 1, seconds with 20, with 1).
    type Pair = (f64, f64, f64, f64);
    let rows: Vec<(Point, Vec<Pair>)> = grid()
        .par_iter()
        .map(|&pt| {
            let (sys, set) = system(pt);
            let one = set.with_inner_passes(1).unwrap();
            let v = [Scheme::Jtdora, Scheme::Anopc, Scheme::Tdpc]
                .iter()
                .map(|&s| {
                    let a = solve_scheme(&sys, s, set);
                    let b = solve_scheme(&sys, s, one);
                    assert!(a.stop.is_converged() && b.stop.is_converged(), "{s} {pt:?}");
                    (a.asr, b.asr, a.seconds, b.seconds)
                })
                .collect();
            (pt, v)
        })
        .collect();
    for (i, name) in ["JTDORA", "ANOPC", "TDPC"].iter().enumerate() {
        let lower: Vec<f64> = rows
            .iter()
            .map(|(_, v)| v[i].1 - v[i].0)
            .filter(|&d| d > 0.0)
            .collect();
        let higher = rows.iter().filter(|(_, v)| v[i].0 > v[i].1).count();
        let worst = lower.iter().cloned().fold(0.0, f64::max);
        let big = lower.iter().filter(|&&d| d > 2e-3).count();
        // Beyond the convergence tolerance of both runs (2e-4 relative).
        let beyond = rows
            .iter()
            .filter(|(_, v)| v[i].1 - v[i].0 > 2e-4 * v[i].1)
            .count();
        let beyond_up = rows
            .iter()
            .filter(|(_, v)| v[i].0 - v[i].1 > 2e-4 * v[i].1)
            .count();
        eprintln!(
            "{name}: lower by > 2e-4 (relative) at {beyond} points, higher by > 2e-4 at {beyond_up}"
        );
        let (ta, tb): (f64, f64) = rows
            .iter()
            .fold((0.0, 0.0), |(x, y), (_, v)| (x + v[i].2, y + v[i].3));
        eprintln!(
            "{name}: inner_passes = 20 lower than = 1 at {} of {} points (max by {worst:.2e}, {big} by > 2e-3), higher at {higher}; total time {ta:.1} s vs {tb:.1} s",
            lower.len(),
            rows.len()
        );
        for (pt, v) in rows.iter().filter(|(_, v)| v[i].1 - v[i].0 > 2e-3) {
            eprintln!("  {pt:?}: {} vs {}", v[i].0, v[i].1);
        }
    }
}
