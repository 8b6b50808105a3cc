//! Perfect cancellation stays bit-identical to the simulator before LS-estimated
//! cancellation existed: a digest of every Monte-Carlo number of two runs
//! (Gaussian symbols with both Eves, QPSK with BER and MI), recorded with the
//! code of commit 7f47696 (before the `bob.an_cancellation` setting), and
//! regenerated when the chain's normals became block draws (issue 22,
//! `sim::normal_block`: every stream changed; the perfect-cancellation path
//! itself did not) and when the block draws moved to the 1024-box ziggurat
//! (issue 22 part 3, `sim::normal_zig`).

use crate::common;
use common::*;
use uavsec::sim::{EveMode, Modulation, SimConfig, SimReport, simulate_schedule};

/// FNV-1a over the bits of the report's estimates (no timing, no column layout).
fn digest(r: &SimReport) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    let mut eat = |v: f64| {
        for b in v.to_bits().to_le_bytes() {
            h = (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3);
        }
    };
    for s in &r.per_slot {
        for v in [
            s.gamma_b_empirical,
            s.gamma_b_stderr,
            s.rate_b_empirical.unwrap_or(-1.0),
            s.gamma_b_analytic,
            s.rsec_analytic,
            s.lsq_b.t,
            s.gamma_e_empirical.unwrap_or(-1.0),
            s.rsec_signed_empirical.unwrap_or(-1.0),
            s.rsec_stderr.unwrap_or(-1.0),
            s.gamma_j_empirical.unwrap_or(-1.0),
            s.rate_j_empirical.unwrap_or(-1.0),
            s.ber_b_empirical.unwrap_or(-1.0),
            s.ber_e_empirical.unwrap_or(-1.0),
            s.mi_b.unwrap_or(-1.0),
        ] {
            eat(v);
        }
    }
    eat(r.asr_empirical.unwrap_or(-1.0));
    eat(r.asr_analytic);
    h
}

#[test]
fn perfect_cancellation_is_bit_identical_to_before() {
    let sys = paper_system();
    let sched = truncate(&varied(&sys), 12);
    let gauss = SimConfig {
        eve: EveMode::Both,
        ..config(3000)
    };
    let qpsk = SimConfig {
        modulation: Modulation::Qpsk,
        mi_symbols_per_batch: 20,
        ..gauss.clone()
    };
    let d: Vec<u64> = [gauss, qpsk]
        .iter()
        .map(|c| digest(&simulate_schedule(&sys, &sched, c, None).unwrap()))
        .collect();
    println!("digests {d:#x?}");
    assert_eq!(d, GOLDEN);
}

const GOLDEN: [u64; 2] = [0x2f7c_34a8_5175_b45d, 0x5ef9_c77b_e68d_5b85];
