//! The studies are library calls: the CLI's numbers are the study's, bit for
//! bit, whatever the pool size; given schedules are checked against the
//! scenario; a plan refuses a bad configuration before any work.

use crate::cli_common;

use cli_common::uavsec;
use uavsec::Error;
use uavsec::model::Schedule;
use uavsec::model::baseline_trajectory;
use uavsec::scenario::Scenario;
use uavsec::sim::SimConfig;
use uavsec::solver::Scheme;
use uavsec::study::{
    GivenSchedules, designs_from_schedules, simulate_designs, solve_designs, with_pool,
};
use uavsec::sweep::{Axis, Grid, SweepPlan};

fn config(sc: &Scenario) -> SimConfig {
    SimConfig {
        trials: 4000,
        batches: 20,
        ..SimConfig::from_scenario(sc)
    }
}

fn field_of(e: Error) -> String {
    match e {
        Error::Input { field, .. } => field,
        other => panic!("expected an input error, got {other}"),
    }
}

#[test]
fn simulate_json_is_the_study_bit_for_bit_for_any_pool() {
    let sc = Scenario::paper();
    let sys = sc.system().unwrap();
    let schemes = [Scheme::Tdpc, Scheme::Jtdora];
    let run = |threads| {
        with_pool(Some(threads), || {
            let ds = solve_designs(&sc, &schemes).unwrap();
            let cfg = SimConfig {
                threads: Some(threads),
                ..config(&sc)
            };
            simulate_designs(&sys, &ds, &cfg, None).unwrap()
        })
        .unwrap()
    };
    let (one, two) = (run(1), run(2));
    let out = uavsec(&[
        "simulate",
        "--trials",
        "4000",
        "--batches",
        "20",
        "--scheme",
        "TDPC,JTDORA",
        "--json",
        "--quiet",
        "--threads",
        "1",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for (k, (a, b)) in one.iter().zip(&two).enumerate() {
        let a_d = a.asr_signed_empirical.unwrap();
        assert_eq!(a_d.to_bits(), b.asr_signed_empirical.unwrap().to_bits());
        assert_eq!(a.asr_analytic.to_bits(), b.asr_analytic.to_bits());
        let cli = &v["schemes"][k];
        assert_eq!(cli["name"], schemes[k].name());
        assert_eq!(
            cli["asr_signed_empirical"].as_f64().unwrap().to_bits(),
            a_d.to_bits()
        );
        assert_eq!(
            cli["asr_analytic"].as_f64().unwrap().to_bits(),
            a.asr_analytic.to_bits()
        );
    }
}

#[test]
fn given_schedules_are_checked_against_the_scenario() {
    let sc = Scenario::paper();
    let sys = sc.system().unwrap();
    let traj = baseline_trajectory(&sys);
    let ok = Schedule::average_powers_on(&sys, &traj).unwrap();
    let given = |schedules| GivenSchedules {
        field: "--schedule".into(),
        origin: "test.h5".into(),
        schedules,
    };
    let ds = designs_from_schedules(
        &sc,
        &[Scheme::Anera],
        &given(vec![(Scheme::Anera, ok.clone())]),
    );
    assert_eq!(ds.unwrap()[0].schedule, ok);
    // Missing, too short, and over the peak power (C6): each names the field.
    let missing = designs_from_schedules(&sc, &[Scheme::Jtdora], &given(vec![(Scheme::Anera, ok)]));
    assert_eq!(field_of(missing.unwrap_err()), "--schedule");
    let short = Schedule::try_constant(
        &traj[..10],
        sys.budget().pa_bar(),
        sys.budget().pb_bar(),
        0.5,
    )
    .unwrap();
    let e = designs_from_schedules(&sc, &[Scheme::Anera], &given(vec![(Scheme::Anera, short)]));
    assert_eq!(field_of(e.unwrap_err()), "--schedule");
    let hot = Schedule::try_constant(
        &traj,
        10.0 * sys.budget().pa_hat(),
        sys.budget().pb_bar(),
        0.5,
    )
    .unwrap();
    let e = designs_from_schedules(&sc, &[Scheme::Anera], &given(vec![(Scheme::Anera, hot)]));
    let Error::Input { field, message } = e.unwrap_err() else {
        panic!()
    };
    assert_eq!(field, "--schedule");
    assert!(message.contains("not feasible"), "{message}");
}

#[test]
fn a_sweep_plan_refuses_a_bad_monte_carlo_before_any_work() {
    let sc = Scenario::paper();
    let grid = Grid {
        axes: vec![Axis {
            field: "mobility.duration_s".into(),
            flag: "--duration-s".into(),
            values: vec![110.0, 120.0],
        }],
        schemes: vec![Scheme::Jtdora],
    };
    let bad = |cfg: SimConfig| {
        field_of(SweepPlan::new(sc.clone(), grid.clone(), Some(cfg), (0, 1)).unwrap_err())
    };
    assert_eq!(
        bad(SimConfig {
            batches: 1,
            ..config(&sc)
        }),
        "--batches"
    );
    assert_eq!(
        bad(SimConfig {
            trials: 10,
            ..config(&sc)
        }),
        "--trials"
    );
    assert_eq!(
        bad(SimConfig {
            threads: Some(0),
            ..config(&sc)
        }),
        "--threads"
    );
    let p = SweepPlan::new(sc.clone(), grid, Some(config(&sc)), (1, 2)).unwrap();
    assert_eq!(p.shard_points(), vec![1]);
    assert_eq!(p.counts.points, 2);
}

#[test]
fn every_command_parses_scheme_and_threads_once_before_work() {
    for (args, needle) in [
        (vec!["validate", "--scheme", "NOPE"], "--scheme"),
        (vec!["simulate", "--scheme", "JTDORA,JTDORA"], "--scheme"),
        (
            vec!["sweep", "--scheme", "TDPC,tdpc", "--dry-run"],
            "--scheme",
        ),
        (vec!["simulate", "--threads", "-1"], "--threads"),
        (vec!["validate", "--threads", "0"], "--threads"),
        (vec!["sweep", "--threads", "1025", "--dry-run"], "--threads"),
    ] {
        let out = uavsec(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        // clap's value parsers refuse it while parsing, before any solve.
        assert!(
            err.contains("invalid value") && err.contains(needle),
            "{args:?}: {err}"
        );
    }
}

#[test]
fn the_simulator_defaults_are_the_built_in_scenario_s() {
    let d = SimConfig::default();
    let sc = Scenario::default();
    assert_eq!(d, SimConfig::from_scenario(&sc));
    // The ideal world (its LS block length is the scenario's coherence block,
    // used only with LS-estimated cancellation).
    assert!(d.impairments.is_ideal() && d.impairments.ls_block().is_none());
    assert_eq!(
        (d.seed, d.coherence_symbols),
        (sc.simulation.seed, sc.simulation.coherence_symbols)
    );
    assert_eq!(d.carrier_hz, sc.channel.carrier_hz);
    assert_eq!((d.trials, d.batches), (100_000, 50));
}
