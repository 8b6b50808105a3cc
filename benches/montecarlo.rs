//! ns per simulated symbol (both Eves, Gaussian symbols), one thread and all
//! threads. The floor (drawing the same 12 normals per symbol) is in
//! `benches/rng_floor.rs`: in a shared binary the same generator was measured
//! much slower (dependencies.md).
//!
//! Run: `cargo bench --bench montecarlo` and `cargo bench --bench rng_floor`.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use std::hint::black_box;
use uavsec::model::{Schedule, baseline_trajectory};
use uavsec::scenario::Scenario;
use uavsec::sim::{EveMode, SimConfig, simulate_schedule};

const SLOTS: usize = 8;
const TRIALS: u64 = 250_000;

fn bench(c: &mut Criterion) {
    let sys = Scenario::paper().system().unwrap();
    let traj = baseline_trajectory(&sys);
    let traj: Vec<_> = traj
        .iter()
        .step_by(traj.len() / SLOTS)
        .take(SLOTS)
        .copied()
        .collect();
    let sched = Schedule::constant(&traj, sys.budget.pa_bar, sys.budget.pb_bar, sys.alpha_bar);
    let mut g = c.benchmark_group("montecarlo");
    g.throughput(Throughput::Elements(SLOTS as u64 * TRIALS));
    g.sample_size(10);
    for (name, threads) in [
        ("both_eves_gaussian_1_thread", Some(1)),
        ("both_eves_gaussian_all_threads", None),
    ] {
        let cfg = SimConfig {
            trials: TRIALS,
            batches: 20,
            eve: EveMode::Both,
            threads,
            ..SimConfig::default()
        };
        g.bench_function(name, |b| {
            b.iter(|| {
                black_box(
                    simulate_schedule(&sys, &sched, &cfg, None)
                        .unwrap()
                        .asr_empirical,
                )
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
