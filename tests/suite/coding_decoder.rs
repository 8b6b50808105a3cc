//! The layered min-sum decoder: noiseless decoding of every (BG, Z) in one
//! iteration, a tiny QC code whose codebook is enumerated (distance, bounded-
//! distance correction), and agreement with ldpc-toolbox's BP decoder on AWGN.

use ldpc_toolbox::decoder::factory::{DecoderFactory, DecoderImplementation};
use rand::{Rng, RngExt, SeedableRng};
use rand_distr::StandardNormal;
use rand_xoshiro::Xoshiro256PlusPlus;
use uavsec::coding::{BaseGraph, DecodeOutcome, NrLdpc};
use uavsec::test_support::coding::base_graph::lifting_sizes;

fn random_bits(rng: &mut impl Rng, n: usize) -> Vec<u8> {
    (0..n).map(|_| rng.random_range(0..2u8)).collect()
}

/// Noiseless BPSK LLRs of magnitude `m` (positive = bit 0).
fn clean_llr(bits: &[u8], m: f32) -> Vec<f32> {
    bits.iter().map(|&b| if b == 0 { m } else { -m }).collect()
}

#[test]
fn noiseless_decode_every_bg_and_z_in_one_iteration() {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(30);
    let mut worst = 0;
    for bg in [BaseGraph::Bg1, BaseGraph::Bg2] {
        for z in lifting_sizes() {
            let k = (1..=bg.systematic_cols() * z)
                .rev()
                .find(|&k| uavsec::coding::select_lifting_size(bg, k) == Some(z))
                .unwrap();
            // High rate (few rows), rate 1/2, and repetition past N_cb.
            // Rate 0.95 only from K' = 200: for small blocks with many
            // fillers, 2Z punctured info bits and few parity bits sent leave
            // erasure stopping sets that iterative decoding cannot resolve
            // even without noise (e.g. BG2, Z = 7, K' = 42, E = 45).
            let high = (k >= 200).then(|| (k * 20).div_ceil(19));
            for e in high.into_iter().chain([2 * k, 3 * bg.cols() * z]) {
                let c = NrLdpc::with_base_graph(bg, k, e).unwrap();
                let info = random_bits(&mut rng, k);
                let sent = c.encode(&info);
                let llr = clean_llr(&sent, 6.0);
                let mut out = DecodeOutcome::new(&c);
                c.decode(&llr, 20, &mut out);
                assert!(out.syndrome_ok, "{bg:?} Z={z} E={e}");
                assert_eq!(out.bits, info, "{bg:?} Z={z} E={e}");
                let high_rate = 20 * k > 19 * (e - 1);
                // At rate 0.95 the erased bits (punctured, untransmitted core
                // parity) are resolved a few per pass; otherwise one pass.
                if high_rate {
                    worst = worst.max(out.iterations);
                } else {
                    assert_eq!(out.iterations, 1, "{bg:?} Z={z} E={e}");
                }
            }
        }
    }
    eprintln!("noiseless at rate 0.95: at most {worst} iterations");
}

/// The smallest code: BG2, K' = 6 -> K_b = 6, Z = 2 (14 fillers), E = 24.
fn tiny() -> NrLdpc {
    let c = NrLdpc::with_base_graph(BaseGraph::Bg2, 6, 24).unwrap();
    assert_eq!((c.lifting_size(), c.filler_bits()), (2, 14));
    c
}

fn codebook(c: &NrLdpc) -> Vec<(Vec<u8>, Vec<u8>)> {
    (0..1u32 << c.k())
        .map(|m| {
            let info: Vec<u8> = (0..c.k()).map(|i| ((m >> i) & 1) as u8).collect();
            let cw = c.encode(&info);
            (info, cw)
        })
        .collect()
}

fn hamming(a: &[u8], b: &[u8]) -> usize {
    a.iter().zip(b).filter(|(x, y)| x != y).count()
}

#[test]
fn tiny_code_every_codeword_decodes_and_bounded_distance_errors_are_corrected() {
    let c = tiny();
    let book = codebook(&c);
    // Linear code: d_min is the least nonzero weight.
    let d_min = (1..book.len())
        .map(|i| hamming(&book[0].1, &book[i].1))
        .min()
        .unwrap();
    assert!(d_min >= 5, "d_min = {d_min}");
    let mut out = DecodeOutcome::new(&c);
    let (mut doubles, mut doubles_fixed) = (0, 0);
    for (info, cw) in &book {
        c.decode(&clean_llr(cw, 4.0), 20, &mut out);
        assert_eq!(&out.bits, info);
        assert_eq!(out.iterations, 1);
        // One hard error: the nearest codeword (the ML decision for
        // equal-magnitude LLRs) is `cw`, and min-sum must find it.
        for a in 0..c.e() {
            let mut llr = clean_llr(cw, 4.0);
            llr[a] = -llr[a];
            c.decode(&llr, 20, &mut out);
            assert_eq!(&out.bits, info, "flip {a}");
            assert!(out.syndrome_ok);
        }
        // Two errors (d_min >= 5: `cw` is still the unique ML decision).
        // Min-sum is not ML and may fail, but it never settles on a wrong
        // codeword: a satisfied syndrome must mean the sent word.
        for a in 0..c.e() {
            for b in a + 1..c.e() {
                let mut llr = clean_llr(cw, 4.0);
                llr[a] = -llr[a];
                llr[b] = -llr[b];
                c.decode(&llr, 20, &mut out);
                doubles += 1;
                doubles_fixed += usize::from(&out.bits == info);
                if out.syndrome_ok {
                    let got = &book[book.iter().position(|(i, _)| *i == out.bits).unwrap()].1;
                    assert!(hamming(got, &clean_bits(&llr)) <= 2 || &out.bits == info);
                }
            }
        }
    }
    eprintln!("tiny code: d_min {d_min}, double errors corrected {doubles_fixed}/{doubles}");
    assert!(
        doubles_fixed * 10 >= doubles * 9,
        "{doubles_fixed}/{doubles}"
    );
}

fn clean_bits(llr: &[f32]) -> Vec<u8> {
    llr.iter().map(|&l| u8::from(l < 0.0)).collect()
}

/// BPSK over AWGN at Eb/N0 `ebn0_db`: channel LLRs 2y/sigma^2.
fn awgn_llr(rng: &mut impl Rng, cw: &[u8], rate: f64, ebn0_db: f64) -> Vec<f32> {
    let sigma2 = 1.0 / (2.0 * rate * 10f64.powf(ebn0_db / 10.0));
    cw.iter()
        .map(|&b| {
            let n: f64 = rng.sample(StandardNormal);
            let y = 1.0 - 2.0 * b as f64 + sigma2.sqrt() * n;
            (2.0 * y / sigma2) as f32
        })
        .collect()
}

/// Block error counts of min-sum (20 iterations) and of ldpc-toolbox's flooding
/// BP (`Phif64`, 100 iterations) on the same frames.
fn bler_pair(c: &NrLdpc, ebn0_db: f64, frames: usize, seed: u64) -> (usize, usize) {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    let mut bp = DecoderImplementation::Phif64.build_decoder(c.graph().toolbox_matrix());
    let mut out = DecodeOutcome::new(c);
    let rate = c.k() as f64 / c.e() as f64;
    let (mut err_ms, mut err_bp) = (0, 0);
    let mut full = Vec::new();
    for _ in 0..frames {
        let info = random_bits(&mut rng, c.k());
        let llr = awgn_llr(&mut rng, &c.encode(&info), rate, ebn0_db);
        c.decode(&llr, 20, &mut out);
        err_ms += usize::from(out.bits != info);
        c.rate_recover(&llr, &mut full);
        let l64: Vec<f64> = full.iter().map(|&v| v as f64).collect();
        let cw = match bp.decode(&l64, 100) {
            Ok(o) | Err(o) => o.codeword,
        };
        err_bp += usize::from(cw[..c.k()] != info[..]);
    }
    (err_ms, err_bp)
}

/// z of p1 - p2 for two independent binomial counts out of n (pooled variance).
fn two_sample_z(e1: usize, e2: usize, n: usize) -> f64 {
    let (p1, p2) = (e1 as f64 / n as f64, e2 as f64 / n as f64);
    let p = (p1 + p2) / 2.0;
    let se = (p * (1.0 - p) * 2.0 / n as f64).sqrt().max(1e-12);
    (p1 - p2) / se
}

/// Min-sum is no better than BP at the same Eb/N0 and no worse than BP
/// 0.5 dB lower (the normalised min-sum loss is ~0.1-0.3 dB). Each comparison is
/// a two-sample z on independent frames; |z| < 5 has false-alarm probability
/// < 6e-7 per check under the normal approximation (counts here are >= 20).
#[test]
fn min_sum_within_half_a_db_of_toolbox_bp() {
    let c = NrLdpc::new(200, 400).unwrap();
    let n = 400;
    let (ms, bp) = bler_pair(&c, 1.5, n, 31);
    let (_, bp_lower) = bler_pair(&c, 1.0, n, 32);
    let z_same = two_sample_z(ms, bp, n);
    let z_loss = two_sample_z(ms, bp_lower, n);
    eprintln!("min-sum {ms}/{n}, BP {bp}/{n} at 1.5 dB; BP {bp_lower}/{n} at 1.0 dB");
    assert!(z_same > -5.0, "min-sum beats BP: z = {z_same}");
    assert!(z_loss < 5.0, "min-sum loses > 0.5 dB: z = {z_loss}");
}
