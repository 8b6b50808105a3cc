//! The sweep's solve cache and its solver-only analytic columns, in process:
//! a grid over simulation-only fields (bob.an_residual_db, Eve's true
//! position, the coherence block) and one design axis gives the same results
//! bit for bit with the cache (one solve per design) and without it (one solve
//! per point); `asr_ideal` is simulate's designed ASR and `asr_analytic` the
//! simulated world's, from the one definition in sim::analytic.

use std::sync::Mutex;
use uavsec::model::System;
use uavsec::scenario::Scenario;
use uavsec::sim::{SimConfig, simulate_schedule};
use uavsec::solver::{Scheme, Solution};
use uavsec::sweep::{Axis, Grid, Outcome, PointResult, design_groups, run_points, scenario_table};
use uavsec::test_support::sim::analytic::asr_analytic;

fn axis(field: &str, values: &[f64]) -> Axis {
    Axis {
        field: field.into(),
        flag: "--axis".into(),
        values: values.to_vec(),
    }
}

/// lambda (design) x residual x Eve's true x x coherence block (simulation-only).
fn grid() -> Grid {
    Grid {
        axes: vec![
            axis("bob.an_residual_db", &[f64::NEG_INFINITY, -30.0, 0.0]),
            axis("power.lambda", &[0.4, 0.7]),
            axis("geometry.eve_true_xy_m.x", &[100.0, 60.0, 0.0]),
            axis("simulation.coherence_symbols", &[1.0, 50.0]),
        ],
        schemes: vec![Scheme::Jtdora, Scheme::Tdpc],
    }
}

fn base() -> Scenario {
    let mut s = Scenario::paper();
    s.mobility.slots = 20;
    s
}

fn run(grid: &Grid, cached: bool, mc: Option<&SimConfig>) -> Vec<PointResult> {
    let table = scenario_table(&base()).unwrap();
    let pending: Vec<usize> = (0..grid.points()).collect();
    let groups = design_groups(grid, &pending, cached);
    let out = Mutex::new(Vec::new());
    run_points(&table, grid, &groups, mc, |r| {
        out.lock().unwrap().push(r);
        Ok(())
    })
    .unwrap();
    let mut v = out.into_inner().unwrap();
    v.sort_by_key(|r| r.index);
    v
}

fn sol_bits(s: &Solution) -> Vec<u64> {
    let sc = &s.schedule;
    [sc.x(), sc.y(), sc.pa(), sc.pb(), sc.alpha(), &s.history]
        .iter()
        .flat_map(|v| v.iter().map(|x| x.to_bits()))
        .chain([s.asr, s.asr_ideal, s.asr_worst_case].map(f64::to_bits))
        .chain([s.iterations as u64])
        .collect()
}

/// Every number of a result except the wall-clock solve time.
fn bits(r: &PointResult) -> (Vec<u64>, String) {
    match &r.outcome {
        Outcome::Skipped(why) => (vec![], why.clone()),
        Outcome::Done {
            sols, analytic, mc, ..
        } => {
            let mut v: Vec<u64> = sols.iter().flat_map(sol_bits).collect();
            v.extend(analytic.iter().map(|x| x.to_bits()));
            for m in mc.iter().flatten() {
                v.extend(
                    [
                        m.asr_signed_analytic,
                        m.asr_signed_empirical,
                        m.asr_signed_stderr,
                        m.asr_joint_eve_analytic,
                        m.asr_joint_eve_signed_empirical,
                        m.max_abs_z,
                    ]
                    .map(f64::to_bits),
                );
            }
            let stops = sols.iter().map(|s| s.stop.label()).collect();
            (v, stops)
        }
    }
}

#[test]
fn two_designs_are_grouped_and_cached_results_equal_uncached() {
    let g = grid();
    let pending: Vec<usize> = (0..g.points()).collect();
    assert_eq!(design_groups(&g, &pending, true).len(), 2);
    assert_eq!(design_groups(&g, &pending, false).len(), g.points());
    let cfg = SimConfig {
        trials: 600,
        batches: 2,
        ..SimConfig::from_scenario(&base())
    };
    let (a, b) = (run(&g, true, Some(&cfg)), run(&g, false, Some(&cfg)));
    assert_eq!(a.len(), g.points());
    for (x, y) in a.iter().zip(&b) {
        assert_eq!(x.index, y.index);
        assert_eq!(bits(x), bits(y), "point {}", x.index);
    }
    // Eve's true position at Bob (x = 0, y = eve_xy_m.y = 0) is skipped, naming the field.
    let skipped: Vec<&PointResult> = a
        .iter()
        .filter(|r| matches!(r.outcome, Outcome::Skipped(_)))
        .collect();
    assert_eq!(skipped.len(), 3 * 2 * 2);
    for r in skipped {
        assert_eq!(g.multi_index(r.index)[2], 2);
        assert!(
            bits(r).1.contains("geometry.eve_true_xy_m"),
            "{}",
            bits(r).1
        );
    }
}

/// The columns against direct computations at every point: `asr_ideal` is
/// simulate's `asr_ideal` (and the nominal schemes' `asr`), `asr_analytic`
/// simulate's `asr_analytic`, both bit for bit; perfect cancellation with
/// Eve where designed gives `asr_analytic = asr_ideal`.
#[test]
fn solver_only_columns_equal_simulates() {
    let g = grid();
    let table = scenario_table(&base()).unwrap();
    for r in run(&g, true, None) {
        let Outcome::Done {
            sols, analytic, mc, ..
        } = &r.outcome
        else {
            continue;
        };
        assert!(mc.is_none());
        let sc = g.scenario(&table, r.index).unwrap();
        let sys: System = sc.system().unwrap();
        let idx = g.multi_index(r.index);
        for (s, &a) in sols.iter().zip(analytic) {
            let design = s.scheme.system(&sys);
            let cfg = SimConfig {
                trials: 60,
                batches: 2,
                ..SimConfig::from_scenario(&sc)
            };
            let sim = simulate_schedule(&design, &s.schedule, &cfg, None).unwrap();
            assert_eq!(s.asr_ideal.to_bits(), sim.asr_ideal.to_bits());
            assert_eq!(s.asr.to_bits(), s.asr_ideal.to_bits());
            assert_eq!(a.to_bits(), sim.asr_analytic.to_bits());
            let direct = asr_analytic(&design, &s.schedule, &sc.impairments());
            assert_eq!(a.to_bits(), direct.to_bits());
            if idx[0] == 0 && idx[2] == 0 {
                assert_eq!(a.to_bits(), s.asr_ideal.to_bits());
            }
        }
    }
}
