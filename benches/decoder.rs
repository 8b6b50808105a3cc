//! Decoder throughput: information bits per second per core of the project's
//! layered min-sum decoder (uavsec::coding) and of ldpc-toolbox's decoders on
//! the same frames (BPSK over AWGN near BLER 1e-2), one thread, same run,
//! for three code sizes (BENCHMARKS.md "LDPC decoder"). The toolbox's fastest
//! decoder (HLMinstarapproxi8, the reference of the >= 20x target) runs at
//! every size; its four floating-point decoders only at the smallest (they
//! take many seconds per sample at the larger ones).

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use ldpc_toolbox::decoder::factory::{DecoderFactory, DecoderImplementation};
use rand::{RngExt, SeedableRng};
use rand_distr::StandardNormal;
use rand_xoshiro::Xoshiro256PlusPlus;
use std::hint::black_box;
use uavsec::coding::{DecodeOutcome, NrLdpc};

const FRAMES: usize = 32;
const MAX_ITER: u32 = 20;

/// `FRAMES` noisy frames of `code` at Eb/N0 `ebn0_db`: channel LLRs (E each).
fn frames(code: &NrLdpc, ebn0_db: f64) -> Vec<Vec<f32>> {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(7);
    let rate = code.k() as f64 / code.e() as f64;
    let sigma2 = 1.0 / (2.0 * rate * 10f64.powf(ebn0_db / 10.0));
    (0..FRAMES)
        .map(|_| {
            let info: Vec<u8> = (0..code.k()).map(|_| rng.random_range(0..2u8)).collect();
            code.encode(&info)
                .iter()
                .map(|&b| {
                    let n: f64 = rng.sample(StandardNormal);
                    let y = 1.0 - 2.0 * b as f64 + sigma2.sqrt() * n;
                    (2.0 * y / sigma2) as f32
                })
                .collect()
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    // (K', E, Eb/N0 dB): BG2 small, BG2 medium, BG1 large; near BLER 1e-2.
    let cases = [
        (520usize, 1040usize, 2.0f64),
        (1000, 2000, 2.0),
        (4000, 6000, 2.4),
    ];
    for (k, e, ebn0) in cases {
        let code = NrLdpc::new(k, e).unwrap();
        let llrs = frames(&code, ebn0);
        let name = format!(
            "decoder/bg{}_z{}_k{k}_e{e}",
            code.base_graph().number(),
            code.lifting_size()
        );
        let mut g = c.benchmark_group(name);
        g.throughput(Throughput::Elements((FRAMES * k) as u64));
        g.sample_size(10);
        let mut out = DecodeOutcome::new(&code);
        let mut iters = 0u64;
        for l in &llrs {
            code.decode(l, MAX_ITER, &mut out);
            iters += out.iterations as u64;
        }
        eprintln!(
            "layered min-sum: {:.2} iterations per frame",
            iters as f64 / FRAMES as f64
        );
        g.bench_function("uavsec_layered_min_sum_i16", |b| {
            b.iter(|| {
                for l in &llrs {
                    code.decode(black_box(l), MAX_ITER, &mut out);
                    black_box(&out.bits);
                }
            })
        });
        // The toolbox decoders see the de-rate-matched LLRs of the full codeword.
        let full: Vec<Vec<f64>> = llrs
            .iter()
            .map(|l| {
                let mut f = Vec::new();
                code.rate_recover(l, &mut f);
                f.iter().map(|&v| v as f64).collect()
            })
            .collect();
        let fastest = [DecoderImplementation::HLMinstarapproxi8];
        let slow = [
            DecoderImplementation::HLMinstarapproxf32,
            DecoderImplementation::Phif64,
            DecoderImplementation::HLPhif64,
            DecoderImplementation::Aminstarf32,
        ];
        let smallest = k == cases[0].0;
        for imp in fastest
            .into_iter()
            .chain(slow.into_iter().filter(|_| smallest))
        {
            let mut dec = imp.build_decoder(code.graph().toolbox_matrix());
            g.bench_function(format!("toolbox_{imp}"), |b| {
                b.iter(|| {
                    for f in &full {
                        let r = dec.decode(black_box(f), MAX_ITER as usize);
                        let _ = black_box(r);
                    }
                })
            });
        }
        g.finish();
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
