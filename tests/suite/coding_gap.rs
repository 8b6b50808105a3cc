//! The min-sum loss against ldpc-toolbox's BP at BLER 1e-2 (BPSK, AWGN), for
//! three code sizes: an ignored measurement (docs/coding.md §6, BENCHMARKS.md).
//! Run: `cargo test --release --test suite coding_gap:: -- --ignored --nocapture`.
//!
//! Method: an Eb/N0 grid of `STEP` dB from a start below both crossings; at
//! each point both decoders see the same frames, in batches of `BATCH`, until
//! each still-active decoder has `MIN_ERRORS` block errors or `MAX_FRAMES`
//! frames; a decoder stops at the first point with BLER <= 1e-2. Its Eb/N0 at
//! BLER 1e-2 is the log-linear interpolation between that point and the one
//! before; the 1-sigma uncertainty of log10 BLER at a point is
//! log10(e)/sqrt(errors), carried to dB through the local slope.

use ldpc_toolbox::decoder::factory::{DecoderFactory, DecoderImplementation};
use rand::{RngExt, SeedableRng};
use rand_distr::StandardNormal;
use rand_xoshiro::Xoshiro256PlusPlus;
use rayon::prelude::*;
use uavsec::coding::{DecodeOutcome, NrLdpc};

/// Grid step in dB.
const STEP: f64 = 0.2;
/// Frames per parallel batch.
const BATCH: usize = 256;
/// Block errors wanted per decoder and point.
const MIN_ERRORS: usize = 50;
/// Frame cap per point.
const MAX_FRAMES: usize = 20_000;
/// Iterations: ours 20 (the project's default), the toolbox's layered BP 50.
const MS_ITER: u32 = 20;
const BP_ITER: usize = 50;

/// Frame `i` of a point: its own stream (seed, size, point, index), so every
/// decoder and thread count sees the same frames.
pub fn frame(c: &NrLdpc, ebn0_db: f64, point: u64, i: u64) -> (Vec<u8>, Vec<f32>) {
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

/// Block errors of (min-sum, BP) on frames `from..from + n` of a point; a
/// decoder not `active` is skipped (0 errors).
pub fn block_errors(
    c: &NrLdpc,
    ebn0_db: f64,
    point: u64,
    frames: std::ops::Range<usize>,
    active: [bool; 2],
) -> [usize; 2] {
    frames
        .into_par_iter()
        .map_init(
            || {
                let h = c.graph().toolbox_matrix();
                let bp = DecoderImplementation::HLPhif64.build_decoder(h);
                (DecodeOutcome::new(c), bp, Vec::new())
            },
            |(out, bp, full), i| {
                let (info, llr) = frame(c, ebn0_db, point, i as u64);
                let mut err = [0, 0];
                if active[0] {
                    c.decode(&llr, MS_ITER, out);
                    err[0] = usize::from(out.bits != info);
                }
                if active[1] {
                    c.rate_recover(&llr, full);
                    let l64: Vec<f64> = full.iter().map(|&v| v as f64).collect();
                    let cw = match bp.decode(&l64, BP_ITER) {
                        Ok(o) | Err(o) => o.codeword,
                    };
                    err[1] = usize::from(cw[..c.k()] != info[..]);
                }
                err
            },
        )
        .reduce(|| [0, 0], |a, b| [a[0] + b[0], a[1] + b[1]])
}

/// A decoder's crossing: Eb/N0 at BLER 1e-2 and its 1-sigma uncertainty (dB).
#[derive(Debug, Clone, Copy)]
struct Crossing {
    ebn0: f64,
    sigma: f64,
}

/// Log-linear interpolation to BLER 1e-2 between (x0, e0/n0) and (x1, e1/n1).
fn interpolate(x0: f64, (e0, n0): (usize, usize), x1: f64, (e1, n1): (usize, usize)) -> Crossing {
    let b0 = (e0.max(1) as f64 / n0 as f64).log10();
    let b1 = (e1.max(1) as f64 / n1 as f64).log10();
    let slope = (b0 - b1) / (x1 - x0); // decades per dB, > 0
    let w = (b0 + 2.0) / (b0 - b1);
    let ebn0 = x0 + (x1 - x0) * w;
    let s0 = std::f64::consts::LOG10_E / (e0.max(1) as f64).sqrt();
    let s1 = std::f64::consts::LOG10_E / (e1.max(1) as f64).sqrt();
    let sigma = (((1.0 - w) * s0).powi(2) + (w * s1).powi(2)).sqrt() / slope;
    Crossing { ebn0, sigma }
}

/// The crossings of one code for the decoders in `want` (min-sum, BP),
/// walking the grid up from `start` dB.
fn crossings(c: &NrLdpc, start: f64, want: [bool; 2]) -> [Option<Crossing>; 2] {
    let mut prev: [Option<(f64, (usize, usize))>; 2] = [None, None];
    let mut found: [Option<Crossing>; 2] = [None, None];
    let mut done = want.map(|w| !w);
    for p in 0..30u64 {
        let x = start + STEP * p as f64;
        let active = [!done[0], !done[1]];
        if !active[0] && !active[1] {
            break;
        }
        let (mut err, mut n) = ([0usize; 2], [0usize; 2]);
        while (0..2).any(|d| active[d] && err[d] < MIN_ERRORS && n[d] < MAX_FRAMES) {
            let want = [0, 1].map(|d| active[d] && err[d] < MIN_ERRORS && n[d] < MAX_FRAMES);
            let from = n[0].max(n[1]);
            let got = block_errors(c, x, p, from..from + BATCH, want);
            for d in 0..2 {
                if want[d] {
                    err[d] += got[d];
                    n[d] += BATCH;
                }
            }
        }
        for d in 0..2 {
            if !active[d] {
                continue;
            }
            let name = ["min-sum", "BP"][d];
            eprintln!("  K'={} {name} Eb/N0 {x:.2} dB: {}/{}", c.k(), err[d], n[d]);
            if err[d] * 100 <= n[d] {
                let (x0, c0) = prev[d].expect("grid start must lie above BLER 1e-2");
                found[d] = Some(interpolate(x0, c0, x, (err[d], n[d])));
                done[d] = true;
            }
            prev[d] = Some((x, (err[d], n[d])));
        }
    }
    assert!(done.iter().all(|&d| d), "BLER 1e-2 not reached on the grid");
    found
}

#[test]
#[ignore = "measurement, minutes in release"]
fn min_sum_loss_at_bler_1e2() {
    for (k, e, start) in [(100, 200, 2.4), (500, 1000, 1.4), (2000, 4000, 1.0)] {
        let c = NrLdpc::new(k, e).unwrap();
        let [ms, bp] = crossings(&c, start, [true, true]).map(Option::unwrap);
        let loss = ms.ebn0 - bp.ebn0;
        let sigma = ms.sigma.hypot(bp.sigma);
        println!(
            "K'={k} E={e} BG{} Z={}: BP {:.3} +- {:.3} dB, min-sum {:.3} +- {:.3} dB, \
             loss {loss:.3} +- {sigma:.3} dB",
            c.base_graph().number(),
            c.lifting_size(),
            bp.ebn0,
            bp.sigma,
            ms.ebn0,
            ms.sigma,
        );
        assert!(loss > -5.0 * sigma, "min-sum beats BP by {loss} dB");
    }
}

/// The min-sum crossing alone for K' = 2000 (the BP reference needs ~1e7
/// decoded bits per point near BLER 1e-2 there: more than a loaded shared
/// machine gives in a session). With BP's BLER at one Eb/N0 x_BP above 1e-2,
/// loss <= (min-sum crossing) - x_BP (docs/coding.md §6).
#[test]
#[ignore = "measurement, minutes"]
fn min_sum_crossing_k2000() {
    let c = NrLdpc::new(2000, 4000).unwrap();
    let [ms, _] = crossings(&c, 1.0, [true, false]);
    let ms = ms.unwrap();
    println!(
        "K'=2000 E=4000 BG{} Z={}: min-sum {:.3} +- {:.3} dB",
        c.base_graph().number(),
        c.lifting_size(),
        ms.ebn0,
        ms.sigma
    );
}

/// The BP reference's crossing alone for K' = 2000 (with
/// `min_sum_crossing_k2000`, the third code size of docs/coding.md §6; the
/// frames are the same as in `min_sum_loss_at_bler_1e2`, point by point).
#[test]
#[ignore = "measurement, ~10 min on 2 idle cores"]
fn bp_crossing_k2000() {
    let c = NrLdpc::new(2000, 4000).unwrap();
    let [_, bp] = crossings(&c, 1.0, [false, true]);
    let bp = bp.unwrap();
    println!(
        "K'=2000 E=4000 BG{} Z={}: BP {:.3} +- {:.3} dB",
        c.base_graph().number(),
        c.lifting_size(),
        bp.ebn0,
        bp.sigma
    );
}
