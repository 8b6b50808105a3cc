//! The floor of the Monte-Carlo bench: only draw the 12 standard normals per
//! symbol, on one thread: with the scalar generator of the chain before issue
//! 22 (Xoshiro256++, rand_distr::StandardNormal) and with today's block
//! generator (`sim::normal_block`, 32 symbols per block as in the chain). Kept in its own binary (dependencies.md: a shared binary
//! measured the same generator up to 2x slower).

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use rand::{RngExt, SeedableRng};
use rand_distr::StandardNormal;
use rand_xoshiro::Xoshiro256PlusPlus;
use std::hint::black_box;
use uavsec::test_support::sim::rng::item_streams;

const SYMBOLS: u64 = 2_000_000;

/// Draw 12 normals per symbol into a buffer that `black_box` keeps alive (no
/// add chain serialises the draws). Not inlined, like a simulator work item.
#[inline(never)]
fn draw_normals(seed: u64, symbols: u64) {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    let mut buf = [0.0f64; 12];
    for _ in 0..symbols {
        for x in buf.iter_mut() {
            *x = rng.sample(StandardNormal);
        }
        black_box(&buf);
    }
}

/// The same with the chain's block generator: 12 x 32 normals per fill.
#[inline(never)]
fn draw_normal_blocks(seed: u64, symbols: u64) {
    let mut st = item_streams(seed, 0, 0, 0);
    let mut buf = [0.0f64; 12 * 32];
    for _ in 0..symbols / 32 {
        st.normals.fill(&mut buf, 1.0, &mut st.rng);
        black_box(&buf);
    }
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("rng_floor");
    g.throughput(Throughput::Elements(SYMBOLS));
    g.sample_size(10);
    g.bench_function("12_normals_per_symbol_1_thread", |b| {
        let mut seed = 0u64;
        b.iter(|| {
            seed += 1;
            draw_normals(seed, SYMBOLS)
        })
    });
    g.bench_function("12_normals_per_symbol_blocks_1_thread", |b| {
        let mut seed = 0u64;
        b.iter(|| {
            seed += 1;
            draw_normal_blocks(seed, SYMBOLS)
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
