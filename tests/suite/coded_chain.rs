//! Coded packets (docs/coded-sim.md): the MCS table against TS 38.214, the
//! 38.211 QAM mapping and its exact LLRs against brute force, the chain on a
//! noiseless channel, the chain's BLER against an independent AWGN route, and
//! the stop rule (exact, bit-identical for any thread count).

use crate::common::solve;
use num_complex::Complex64;
use rand::SeedableRng;
use rand_xoshiro::Xoshiro256PlusPlus;
use uavsec::model::eve::Nominal;
use uavsec::model::fbl::FblTargets;
use uavsec::model::mcs::{MCS_TABLE_256QAM, packet_bits, select_mcs};
use uavsec::scenario::Scenario;
use uavsec::sim::SimConfig;
use uavsec::sim::coded::{BATCH_PACKETS, CodedConfig, StopReason, simulate_coded};
use uavsec::sim::{Block, Emitted, Received};
use uavsec::solver::Scheme;
use uavsec::test_support::sim::chain::channel::Channel;
use uavsec::test_support::sim::coded::code::PacketCode;
use uavsec::test_support::sim::coded::packet::{PacketPlan, Workspace, run_packet};
use uavsec::test_support::sim::coded::stats::wilson_interval;
use uavsec::test_support::sim::qam::{NrQam, llrs_brute_force};
use uavsec::test_support::sim::rng::item_streams;

/// TS 38.214 Table 5.1.3.1-2 as printed: (Q_m, R x 1024, spectral efficiency).
const TABLE: [(u8, f64, f64); 28] = [
    (2, 120.0, 0.2344),
    (2, 193.0, 0.3770),
    (2, 308.0, 0.6016),
    (2, 449.0, 0.8770),
    (2, 602.0, 1.1758),
    (4, 378.0, 1.4766),
    (4, 434.0, 1.6953),
    (4, 490.0, 1.9141),
    (4, 553.0, 2.1602),
    (4, 616.0, 2.4063),
    (4, 658.0, 2.5703),
    (6, 466.0, 2.7305),
    (6, 517.0, 3.0293),
    (6, 567.0, 3.3223),
    (6, 616.0, 3.6094),
    (6, 666.0, 3.9023),
    (6, 719.0, 4.2129),
    (6, 772.0, 4.5234),
    (6, 822.0, 4.8164),
    (6, 873.0, 5.1152),
    (8, 682.5, 5.3320),
    (8, 711.0, 5.5547),
    (8, 754.0, 5.8906),
    (8, 797.0, 6.2266),
    (8, 841.0, 6.5703),
    (8, 885.0, 6.9141),
    (8, 916.5, 7.1602),
    (8, 948.0, 7.4063),
];

#[test]
fn mcs_table_is_the_standards() {
    for (i, (m, (qm, r, se))) in MCS_TABLE_256QAM.iter().zip(TABLE).enumerate() {
        assert_eq!(m.index as usize, i);
        assert_eq!(m.qm, qm, "MCS {i}");
        assert_eq!(m.rate_x1024(), r, "MCS {i}");
        assert!((m.efficiency() - se).abs() <= 0.5e-4 + 1e-12, "MCS {i}");
    }
    // The rule: the highest efficiency <= R_B; below MCS 0 nothing.
    assert_eq!(select_mcs(0.2, None), None);
    assert_eq!(select_mcs(0.2344, None).unwrap().index, 0);
    assert_eq!(select_mcs(1.30, None).unwrap().index, 4);
    assert_eq!(select_mcs(1.4765, None).unwrap().index, 4);
    assert_eq!(select_mcs(1.4765625, None).unwrap().index, 5);
    assert_eq!(select_mcs(2.67, None).unwrap().index, 10);
    assert_eq!(select_mcs(100.0, None).unwrap().index, 27);
    // A forced order caps the rate at its highest row.
    assert_eq!(select_mcs(2.67, Some(2)).unwrap().index, 4);
    assert_eq!(select_mcs(1.30, Some(4)), None);
    // K = floor(n Q_m R), ceil(R_E n) coset bits, the rest secret.
    let p = packet_bits(1.5, 0.5, 256, None).unwrap();
    assert_eq!(p.info, (256 * 4 * 378) / 1024);
    assert_eq!(p.random, 128);
    assert_eq!(p.secret, p.info - 128);
    assert_eq!(p.coded, 1024);
    assert_eq!(packet_bits(1.5, 1.5, 256, None), None);
}

#[test]
fn qam_is_38_211_gray_unit_energy() {
    // Explicit points of TS 38.211 5.1.
    let q16 = NrQam::new(4).unwrap();
    let s = 10f64.sqrt();
    assert_eq!(q16.map(&[0, 0, 0, 0]), Complex64::new(1.0 / s, 1.0 / s));
    assert_eq!(q16.map(&[1, 0, 1, 0]), Complex64::new(-3.0 / s, 1.0 / s));
    assert_eq!(q16.map(&[0, 1, 0, 1]), Complex64::new(1.0 / s, -3.0 / s));
    let q256 = NrQam::new(8).unwrap();
    let s = 170f64.sqrt();
    assert!((q256.map(&[0; 8]) - Complex64::new(5.0 / s, 5.0 / s)).norm() < 1e-15);
    let b = [0, 0, 1, 0, 1, 0, 1, 0];
    assert!((q256.map(&b) - Complex64::new(15.0 / s, 5.0 / s)).norm() < 1e-15);
    let q64 = NrQam::new(6).unwrap();
    let s = 42f64.sqrt();
    assert!((q64.map(&[1, 1, 1, 1, 1, 1]) - Complex64::new(-7.0 / s, -7.0 / s)).norm() < 1e-15);
    for qm in [2, 4, 6, 8] {
        let q = NrQam::new(qm).unwrap();
        let pts = q.points();
        let e: f64 = pts.iter().map(|p| p.norm_sqr()).sum::<f64>() / pts.len() as f64;
        assert!((e - 1.0).abs() < 1e-12, "Qm = {qm}");
        // Gray: the nearest neighbours of every point differ in one bit.
        let dmin = pts
            .iter()
            .enumerate()
            .flat_map(|(i, a)| pts.iter().skip(i + 1).map(move |b| (a - b).norm()))
            .fold(f64::INFINITY, f64::min);
        for (i, a) in pts.iter().enumerate() {
            for (j, b) in pts.iter().enumerate() {
                if i != j && ((a - b).norm() - dmin).abs() < 1e-9 {
                    assert_eq!((i ^ j).count_ones(), 1, "Qm = {qm}: {i} {j}");
                }
            }
        }
    }
    assert!(NrQam::new(3).is_none());
}

#[test]
fn llrs_are_exact_against_brute_force() {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(3);
    for qm in [2, 4, 6, 8] {
        let q = NrQam::new(qm).unwrap();
        let pts = q.points();
        let mut out = vec![0f32; qm];
        for k in 0..200 {
            let sigma2 = [0.01, 0.1, 1.0, 10.0][k % 4];
            let u =
                |r: &mut Xoshiro256PlusPlus| (rand::Rng::next_u64(r) >> 11) as f64 / 2f64.powi(53);
            let r = Complex64::new(3.0 * u(&mut rng) - 1.5, 3.0 * u(&mut rng) - 1.5);
            q.llrs(r, sigma2, &mut out);
            let bf = llrs_brute_force(&pts, qm, r, sigma2);
            for (a, b) in out.iter().zip(&bf) {
                // f32 output: relative 1e-6 of the magnitude.
                assert!(
                    (*a as f64 - b).abs() <= 1e-5 * (1.0 + b.abs()),
                    "Qm {qm}: {a} vs {b}"
                );
            }
        }
    }
}

/// A constant channel: Bob's AN is present and cancelled; `noise` scales every
/// noise (0: noiseless).
struct ConstChannel {
    b: Block,
    noise: f64,
}

impl ConstChannel {
    /// Bob's post-cancellation SINR |h sqrt(a)|^2 / (|h fwd|^2 + 1) = `snr` with a = 0.8.
    fn with_bob_sinr(snr: f64, noise: f64) -> Self {
        let (a, kz) = (0.8f64, Complex64::new(30.0, 10.0));
        let fwd = (1.0 - a).sqrt() / (kz.norm_sqr() + 1.0).sqrt();
        // |h|^2 a = snr (|h|^2 fwd^2 + 1).
        let h2 = snr / (a - snr * fwd * fwd);
        assert!(h2 > 0.0);
        let hb = Complex64::from_polar(h2.sqrt(), 0.7);
        ConstChannel {
            b: Block {
                kz,
                sa: a.sqrt(),
                fwd,
                hb,
                he: hb * 0.3,
                v1: Complex64::new(0.5, -0.2),
            },
            noise,
        }
    }
}

impl Channel for ConstChannel {
    const SLOT_CONSTANT: bool = true;
    fn reference(&self) -> Block {
        self.b
    }
    fn block<R: rand::Rng + ?Sized>(&self, _rng: &mut R) -> Block {
        self.b
    }
    fn transmit(&self, b: &Block, e: &Emitted, nu: &[f64; 8]) -> Received {
        let c = |i: usize| Complex64::new(nu[i], nu[i + 1]) * self.noise;
        let (nu_a, nu_e1, nu_b, nu_e2) = (c(0), c(2), c(4), c(6));
        let xa = e.s * b.sa + (b.kz * e.z + nu_a) * b.fwd;
        Received {
            yb: b.hb * xa + nu_b,
            nu_e1,
            ye2: b.he * xa + nu_e2,
        }
    }
}

fn plan(secret: usize) -> PacketPlan {
    PacketPlan {
        coherence: 64,
        an_keep: 1.0,
        ls: false,
        baseline: true,
        joint: true,
        secret,
        max_iterations: 20,
        hard: false,
    }
}

#[test]
fn noiseless_channel_decodes_every_packet() {
    let mut st = item_streams(5, 0, 0, 0);
    for (qm, k) in [(2usize, 200usize), (4, 500), (6, 700), (8, 1500)] {
        let n = 256;
        let mut code = PacketCode::new(k, n * qm, "test").unwrap();
        let q = NrQam::new(qm).unwrap();
        let ch = ConstChannel::with_bob_sinr(1000.0, 0.0);
        let mut ws = Workspace::default();
        for _ in 0..20 {
            let o = run_packet(&ch, &plan(k / 2), &mut code, &q, &mut ws, &mut st);
            // Bob only: the Eves still see the AN without noise.
            assert!(
                !o.bob.block_error && o.bob.secret_bit_errors == 0,
                "Qm {qm}"
            );
        }
    }
}

/// The chain's Bob BLER (NR LDPC, QPSK, K = 100, n = 128) at post-cancellation SINR g against the same code on
/// s + CN(0, 1/g) drawn directly (an independent route to the same
/// distribution): two binomial counts of m packets each, z of their difference
/// (pooled variance); |z| < 5 per SNR, three SNRs: false alarm <= 3 * 5.7e-7.
#[test]
fn awgn_bler_matches_a_direct_route_at_three_snrs() {
    let (qm, n, k) = (2usize, 128usize, 100usize);
    let q = NrQam::new(qm).unwrap();
    let m = 1000u64;
    for snr_db in [-1.0f64, 0.0, 1.0] {
        let g = 10f64.powf(snr_db / 10.0);
        let mut code = PacketCode::new(k, n * qm, "test").unwrap();
        let ch = ConstChannel::with_bob_sinr(g, 1.0);
        let mut ws = Workspace::default();
        let mut st = item_streams(11, 0, 0, 0);
        let chain: u64 = (0..m)
            .map(|_| {
                u64::from(
                    run_packet(&ch, &plan(k), &mut code, &q, &mut ws, &mut st)
                        .bob
                        .block_error,
                )
            })
            .sum();
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(12);
        let (mut info, mut coded, mut llr) = (Vec::new(), Vec::new(), vec![0f32; n * qm]);
        let mut direct = 0u64;
        for _ in 0..m {
            info.clear();
            info.extend((0..k).map(|_| (rand::Rng::next_u64(&mut rng) & 1) as u8));
            code.encode(&info, &mut coded);
            for t in 0..n {
                let s = q.map(&coded[t * qm..(t + 1) * qm]);
                let r =
                    s + uavsec::test_support::sim::chain::source::cn(&mut rng) * (1.0 / g).sqrt();
                q.llrs(r, 1.0 / g, &mut llr[t * qm..(t + 1) * qm]);
            }
            direct += u64::from(code.decode(&llr, 20).bits != info);
        }
        let p = (chain + direct) as f64 / (2 * m) as f64;
        let se = (2.0 * p * (1.0 - p) / m as f64).sqrt();
        let z = (chain as f64 - direct as f64) / m as f64 / se;
        assert!(
            p > 0.01 && p < 0.99,
            "{snr_db} dB: BLER {p} too close to 0 or 1 to test"
        );
        assert!(
            z.abs() < 5.0,
            "{snr_db} dB: chain {chain} vs direct {direct} of {m}: z = {z}"
        );
    }
}

#[test]
fn wilson_interval_values() {
    let (lo, hi) = wilson_interval(0, 100);
    assert_eq!(lo, 0.0);
    assert!((hi - 0.036_995).abs() < 1e-5, "{hi}");
    let (lo, hi) = wilson_interval(50, 100);
    assert!((lo - 0.403_831).abs() < 1e-5 && (hi - 0.596_169).abs() < 1e-5);
}

fn coded_run(threads: usize, max_packets: u64, max_errors: u64) -> uavsec::sim::coded::CodedReport {
    let sc = Scenario::paper();
    let (sys, sol) = solve(&sc, Scheme::Jtdora);
    let cfg = SimConfig {
        threads: Some(threads),
        stream: 9,
        ..SimConfig::from_scenario(&sc)
    };
    let coded = CodedConfig {
        max_packets,
        max_block_errors: max_errors,
        ..CodedConfig::default()
    };
    let t = FblTargets {
        blocklength: 64.0,
        epsilon: 1e-3,
        delta: 1e-3,
    };
    let mut r = simulate_coded(&sys, &sol.schedule, &Nominal, &cfg, &coded, &t).unwrap();
    r.seconds = 0.0;
    r
}

#[test]
fn stop_rule_is_exact_and_reproducible() {
    let (max_p, max_e) = (250, 3);
    let a = coded_run(1, max_p, max_e);
    let b = coded_run(2, max_p, max_e);
    assert_eq!(a, b, "thread count changed the results");
    let mut seen = [0usize; 3];
    for (k, s) in a.per_slot.iter().enumerate() {
        match s.stop {
            StopReason::Silent => {
                assert_eq!(s.packets, 0);
                seen[0] += 1;
            }
            StopReason::Packets => {
                assert_eq!(s.packets, max_p, "slot {k}");
                assert!(s.bob_block_errors < max_e, "slot {k}");
                seen[1] += 1;
            }
            StopReason::Errors => {
                assert!(s.bob_block_errors >= max_e, "slot {k}");
                assert!(
                    s.packets % BATCH_PACKETS == 0 || s.packets == max_p,
                    "slot {k}"
                );
                seen[2] += 1;
            }
        }
    }
    assert!(seen[1] + seen[2] > 0, "{seen:?}");
    // A larger cap only appends batches: a slot ended by errors within the
    // first cap ends identically.
    let c = coded_run(1, 2 * max_p, max_e);
    for (s, t) in a.per_slot.iter().zip(&c.per_slot) {
        if s.stop == StopReason::Errors {
            assert_eq!(s, t);
        }
    }
}
