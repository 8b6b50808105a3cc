//! CI check of the fixed-point min-sum decoder against ldpc-toolbox's layered
//! BP on the same LLRs (docs/coding.md §6), at three Eb/N0 x: our BLER at
//! x + GAP_MAX is no worse than BP's at x, and ours at x is no better than
//! BP's at x (six z-checks, false alarm < 6 x 6e-7 = 3.6e-6 for the run).
//!
//! Statistics: each comparison is a two-sample z of binomial proportions
//! (pooled variance) over `FRAMES` frames per decoder; |z| < 5 has a
//! false-alarm probability < 6e-7 per check under the normal approximation
//! (the counts here are >= 30). The same-SNR pair shares its frames, which
//! only shrinks the true variance of the difference: conservative.

use crate::coding_gap::block_errors;
use uavsec::coding::NrLdpc;

/// Bound on the min-sum loss for this code (K' = 200): the largest measured by
/// `coding_gap::` at BLER 1e-2 for K' <= 500 (0.305 +- 0.023 dB at K' = 500;
/// 0.19 dB at K' = 100) plus 4 sigma, rounded up. The loss grows with K'
/// (0.43 dB at K' = 2000, docs/coding.md §6), so this bound is per size.
const GAP_MAX_DB: f64 = 0.4;
/// Frames per decoder and point.
const FRAMES: usize = 1024;

/// z of p1 - p2 for two binomial counts out of `n` each (pooled variance).
fn two_sample_z(e1: usize, e2: usize, n: usize) -> f64 {
    let (p1, p2) = (e1 as f64 / n as f64, e2 as f64 / n as f64);
    let p = (p1 + p2) / 2.0;
    let se = (p * (1.0 - p) * 2.0 / n as f64).sqrt().max(1e-12);
    (p1 - p2) / se
}

#[test]
fn min_sum_within_measured_loss_of_bp() {
    let c = NrLdpc::new(200, 400).unwrap();
    for (i, x) in [1.25f64, 1.5, 1.75].into_iter().enumerate() {
        let point = 100 + 2 * i as u64;
        let [ms_x, bp_x] = block_errors(&c, x, point, 0..FRAMES, [true, true]);
        let [ms_hi, _] = block_errors(&c, x + GAP_MAX_DB, point + 1, 0..FRAMES, [true, false]);
        let z_loss = two_sample_z(ms_hi, bp_x, FRAMES);
        let z_same = two_sample_z(ms_x, bp_x, FRAMES);
        eprintln!(
            "K'=200 E=400 (rate 1/2): BP {bp_x}/{FRAMES}, min-sum {ms_x}/{FRAMES} at {x} dB; \
             min-sum {ms_hi}/{FRAMES} at {:.2} dB; z_loss {z_loss:.2}, z_same {z_same:.2}",
            x + GAP_MAX_DB
        );
        assert!(
            bp_x >= 30,
            "BP at {x} dB: too few errors ({bp_x}) for the z test"
        );
        assert!(
            z_loss < 5.0,
            "min-sum loses > {GAP_MAX_DB} dB at {x} dB: z = {z_loss}"
        );
        assert!(
            z_same > -5.0,
            "min-sum beats BP at the same Eb/N0 {x} dB: z = {z_same}"
        );
    }
}
