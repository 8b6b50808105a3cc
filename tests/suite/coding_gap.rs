//! The min-sum loss against ldpc-toolbox's BP at BLER 1e-2 (BPSK, AWGN), for
//! three code sizes: an ignored measurement (docs/coding.md §6, BENCHMARKS.md).
//! Run: `cargo test --release --test suite coding_gap:: -- --ignored --nocapture`.

use ldpc_toolbox::decoder::factory::{DecoderFactory, DecoderImplementation};
use rand::{RngExt, SeedableRng};
use rand_distr::StandardNormal;
use rand_xoshiro::Xoshiro256PlusPlus;
use rayon::prelude::*;
use uavsec::coding::{DecodeOutcome, NrLdpc};

/// Frame `i` of a point: its own stream (seed, size, point, index), so every
/// decoder and thread count sees the same frames.
fn frame(c: &NrLdpc, ebn0_db: f64, point: u64, i: u64) -> (Vec<u8>, Vec<f32>) {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64((c.k() as u64) << 40 ^ point << 32 ^ i);
    let info: Vec<u8> = (0..c.k()).map(|_| rng.random_range(0..2u8)).collect();
    let rate = c.k() as f64 / c.e() as f64;
    let sigma2 = 1.0 / (2.0 * rate * 10f64.powf(ebn0_db / 10.0));
    let llr = c
        .encode(&info)
        .iter()
        .map(|&b| {
            let n: f64 = rng.sample(StandardNormal);
            let y = 1.0 - 2.0 * b as f64 + sigma2.sqrt() * n;
            (2.0 * y / sigma2) as f32
        })
        .collect();
    (info, llr)
}

/// Block errors and frames of one decoder at one point: batches of 200 frames
/// until `min_errors` errors or `max_frames` frames.
fn bler(
    c: &NrLdpc,
    ebn0_db: f64,
    point: u64,
    bp: bool,
    min_errors: usize,
    max_frames: usize,
) -> (usize, usize) {
    let (mut errors, mut frames) = (0, 0);
    while errors < min_errors && frames < max_frames {
        let batch: usize = (frames..frames + 200)
            .into_par_iter()
            .map_init(
                || {
                    let h = c.graph().toolbox_matrix();
                    (
                        DecodeOutcome::new(c),
                        DecoderImplementation::Phif64.build_decoder(h),
                        Vec::new(),
                    )
                },
                |(out, dec, full), i| {
                    let (info, llr) = frame(c, ebn0_db, point, i as u64);
                    if bp {
                        c.rate_recover(&llr, full);
                        let l64: Vec<f64> = full.iter().map(|&v| v as f64).collect();
                        let cw = match dec.decode(&l64, 50) {
                            Ok(o) | Err(o) => o.codeword,
                        };
                        usize::from(cw[..c.k()] != info[..])
                    } else {
                        c.decode(&llr, 20, out);
                        usize::from(out.bits != info)
                    }
                },
            )
            .sum();
        errors += batch;
        frames += 200;
    }
    (errors, frames)
}

/// Eb/N0 at BLER 1e-2 by log-linear interpolation on a 0.25 dB grid from `start`.
fn ebn0_at_1e2(c: &NrLdpc, start: f64, bp: bool) -> f64 {
    let mut prev: Option<(f64, f64)> = None;
    for p in 0..40u64 {
        let x = start + 0.25 * p as f64;
        let (e, n) = bler(c, x, p, bp, 50, 20_000);
        let b = (e.max(1) as f64 / n as f64).log10();
        eprintln!(
            "  K'={} {} Eb/N0 {x:.2} dB: {e}/{n}",
            c.k(),
            if bp { "BP" } else { "min-sum" }
        );
        if b <= -2.0 {
            return match prev {
                Some((x0, b0)) => x0 + (x - x0) * (b0 + 2.0) / (b0 - b),
                None => x,
            };
        }
        prev = Some((x, b));
    }
    f64::NAN
}

#[test]
#[ignore = "measurement, minutes in release"]
fn min_sum_loss_at_bler_1e2() {
    for (k, e, start) in [(100, 200, 2.0), (500, 1000, 1.25), (2000, 4000, 1.0)] {
        let c = NrLdpc::new(k, e).unwrap();
        let ms = ebn0_at_1e2(&c, start, false);
        let bp = ebn0_at_1e2(&c, start, true);
        println!(
            "K'={k} E={e} BG{} Z={}: BP {bp:.2} dB, min-sum {ms:.2} dB, loss {:.2} dB",
            c.base_graph().number(),
            c.lifting_size(),
            ms - bp
        );
    }
}
