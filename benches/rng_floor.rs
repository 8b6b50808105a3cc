//! The floor of the Monte-Carlo bench: only draw the 12 standard normals per
//! symbol with the same generator (Xoshiro256++, rand_distr::StandardNormal),
//! on one thread. Kept in its own binary (dependencies.md: a shared binary
//! measured the same generator up to 2x slower).

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use rand::{RngExt, SeedableRng};
use rand_distr::StandardNormal;
use rand_xoshiro::Xoshiro256PlusPlus;
use std::hint::black_box;

const SYMBOLS: u64 = 2_000_000;

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("rng_floor");
    g.throughput(Throughput::Elements(SYMBOLS));
    g.sample_size(10);
    g.bench_function("12_normals_per_symbol_1_thread", |b| {
        let mut seed = 0u64;
        b.iter(|| {
            // A local generator (as in the simulator's work items), so that its
            // state can live in registers.
            seed += 1;
            let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
            let mut acc = 0.0f64;
            for _ in 0..SYMBOLS {
                for _ in 0..12 {
                    let x: f64 = rng.sample(StandardNormal);
                    acc += x;
                }
            }
            black_box(acc)
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
