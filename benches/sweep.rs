//! Sweep throughput: one point of the 41 x 41 Eve-position grid solved for the
//! five schemes (x 1681 / cores = the secrecy-map sweep's time), and the
//! Monte Carlo of a point through the sweep's path (`compute_point`, the
//! (point, scheme-name) streams, the current pool) against `simulate_schedule`
//! called directly on the same schedules: symbols per second of both.
//!
//! Run: `cargo bench --bench sweep`.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use std::hint::black_box;
use uavsec::scenario::Scenario;
use uavsec::sim::{SimConfig, simulate_schedule};
use uavsec::solver::{Scheme, solve_scheme};
use uavsec::sweep::{Axis, Grid, compute_point, scenario_table};

const TRIALS: u64 = 20_000;

fn eve_grid() -> Grid {
    let v: Vec<f64> = (0..41).map(|k| -200.0 + 10.0 * k as f64).collect();
    let axis = |f: &str| Axis {
        field: f.into(),
        flag: "--axis".into(),
        values: v.clone(),
    };
    Grid {
        axes: vec![axis("geometry.eve_xy_m.x"), axis("geometry.eve_xy_m.y")],
        schemes: Scheme::ALL.to_vec(),
    }
}

fn bench(c: &mut Criterion) {
    let base = Scenario::paper();
    let table = scenario_table(&base).unwrap();
    let grid = eve_grid();
    // Points at the nominal Eve (100, 0), near Bob (10, 10) and far (-200, 200).
    let points = [
        (30, 20, "nominal_eve"),
        (21, 21, "eve_near_bob"),
        (0, 40, "eve_far"),
    ];
    let mut g = c.benchmark_group("sweep_point_solve_5_schemes");
    g.sample_size(10);
    for (ix, iy, name) in points {
        let k = ix * 41 + iy;
        g.bench_function(name, |b| {
            b.iter(|| black_box(compute_point(&table, &grid, k, None).unwrap()))
        });
    }
    g.finish();

    let cfg = SimConfig {
        trials: TRIALS,
        ..SimConfig::from_scenario(&base)
    };
    let sys = base.system().unwrap();
    let sols: Vec<_> = Scheme::ALL
        .iter()
        .map(|&s| solve_scheme(&sys, s, (&base.solver).try_into().unwrap()))
        .collect();
    let symbols = 5 * base.mobility.slots * TRIALS;
    let mut g = c.benchmark_group("sweep_montecarlo");
    g.throughput(Throughput::Elements(symbols));
    g.sample_size(10);
    g.bench_function("simulate_schedule_5_schemes", |b| {
        b.iter(|| {
            for s in &sols {
                let c = SimConfig {
                    stream: s.scheme.index(),
                    ..cfg.clone()
                };
                black_box(
                    simulate_schedule(&s.scheme.system(&sys), &s.schedule, &c, None).unwrap(),
                );
            }
        })
    });
    // The same point through the sweep (its solves included: see the first group).
    let one = Grid {
        axes: vec![Axis {
            field: "mobility.duration_s".into(),
            flag: "--duration-s".into(),
            values: vec![120.0],
        }],
        schemes: Scheme::ALL.to_vec(),
    };
    g.bench_function("sweep_point_5_schemes_with_solves", |b| {
        b.iter(|| black_box(compute_point(&table, &one, 0, Some(&cfg)).unwrap()))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
