//! ns per simulated symbol (both Eves, Gaussian symbols), one thread and all
//! threads. The floor (drawing the same 12 normals per symbol) is in
//! `benches/rng_floor.rs`: in a shared binary the same generator was measured
//! much slower (dependencies.md).
//!
//! Fading (issue 10): the chain of one slot (`chain::run_item`, one thread) over
//! the LoS channel and over the Rician channel at the default coherence block
//! (100 symbols), in the same run; and `simulate_schedule` end to end with K =
//! 6 dB (which adds the per-slot quadratures: ergodic rates, mean SINRs, outage).
//!
//! Run: `cargo bench --bench montecarlo` and `cargo bench --bench rng_floor`.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use std::hint::black_box;
use uavsec::model::fading::FadingSpec;
use uavsec::model::{Schedule, System, baseline_trajectory};
use uavsec::scenario::{Impairments, Scenario};
use uavsec::sim::Modulation;
use uavsec::sim::{EveMode, SimConfig, simulate_schedule};
use uavsec::test_support::sim::chain::channel::{Channel, LosChannel};
use uavsec::test_support::sim::chain::fading::FadedChannel;
use uavsec::test_support::sim::chain::{ItemPlan, run_item};
use uavsec::test_support::sim::rng::item_streams;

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
    let sched = Schedule::average_powers_on(&sys, &traj).unwrap();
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
    let cfg = SimConfig {
        trials: TRIALS,
        batches: 20,
        eve: EveMode::Both,
        threads: Some(1),
        impairments: Impairments {
            fading: FadingSpec::rician(10f64.powf(0.6)).unwrap(),
            ..Impairments::IDEAL
        },
        ..SimConfig::default()
    };
    g.bench_function("fading_k6db_both_eves_gaussian_1_thread", |b| {
        b.iter(|| {
            black_box(
                simulate_schedule(&sys, &sched, &cfg, None)
                    .unwrap()
                    .asr_empirical,
            )
        })
    });
    g.finish();
    chain(c, &sys, &sched);
}

/// One slot's chain, both Eves, Gaussian symbols, 1 thread: LoS against Rician.
fn chain(c: &mut Criterion, sys: &System, sched: &Schedule) {
    const SYMBOLS: u64 = 200_000;
    let n = SLOTS / 2;
    let link = sched.link(sys, n);
    let plan = ItemPlan {
        symbols: SYMBOLS,
        coherence: 100,
        modulation: Modulation::Gaussian,
        baseline: true,
        joint: true,
        mi_symbols: 0,
        gamma_b: link.sinr_bob(),
        gamma_e: link.sinr_eve(),
        an_keep: 1.0,
        an_residual: 0.0,
        target_rate: link.secrecy_rate(),
        ls: false,
    };
    let mut g = c.benchmark_group("chain");
    g.throughput(Throughput::Elements(SYMBOLS));
    g.sample_size(20);
    fn item<C: Channel>(ch: &C, plan: &ItemPlan) -> f64 {
        let mut st = item_streams(1, 0, 0, 0);
        run_item(ch, plan, &mut [], &mut st).bob.batch_sinr()
    }
    let los = LosChannel::new(sys, sched, n, 2.4e9, 1.0);
    let k6 = FadingSpec::rician(10f64.powf(0.6)).unwrap();
    let rician = FadedChannel::new(sys, sched, n, 2.4e9, 1.0, k6);
    g.bench_function("los_block100", |b| b.iter(|| black_box(item(&los, &plan))));
    g.bench_function("rician_k6db_block100", |b| {
        b.iter(|| black_box(item(&rician, &plan)))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
