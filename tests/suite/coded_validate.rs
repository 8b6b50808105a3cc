//! `validate --code nr-ldpc` (docs/coded-sim.md section 7): the hard-decision
//! tables (V1) against a direct Monte Carlo of Gray PAM on AWGN, the test's
//! power against a wrong noise variance, and the verdict through the binary.

use crate::cli_common::{json_of, paper_with, refused, uavsec};
use rand::{RngExt, SeedableRng};
use rand_distr::StandardNormal;
use rand_xoshiro::Xoshiro256PlusPlus;
use uavsec::test_support::sim::coded::hard::{HardTally, LevelTable, nearest_level};
use uavsec::test_support::sim::qam::NrQam;

/// Hard decisions of `symbols` uniform levels of one dimension sent with noise
/// variance `true_s2` (complex), tallied against the table of `assumed_s2`.
fn tally(qm: usize, true_s2: f64, assumed_s2: f64, symbols: usize, seed: u64) -> HardTally {
    let q = NrQam::new(qm).unwrap();
    let lv = q.levels();
    let mut tab = LevelTable::default();
    tab.fill(lv, assumed_s2);
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    let mut t = HardTally::default();
    let s = (true_s2 / 2.0).sqrt();
    for _ in 0..symbols {
        let a = rng.random_range(0..lv.len());
        let n: f64 = rng.sample(StandardNormal);
        let d = nearest_level(lv, lv[a] + s * n);
        t.bits += (qm / 2) as u64;
        t.errors += u64::from((a ^ d).count_ones());
        t.mean += tab.mean[a];
        t.variance += tab.var[a];
    }
    t
}

/// (V1): the exact mean and variance agree with the counted errors for every
/// order at three noise levels; 12 tests at family-wise 1e-6 (|z| and the
/// Bernstein bound), and a 20 % wrong variance is rejected at 1e5 symbols.
#[test]
fn hard_decision_tables_match_awgn_and_detect_a_wrong_variance() {
    let mut seed = 1;
    let mut powered = 0;
    for qm in [2usize, 4, 6, 8] {
        for snr_db in [0.0, 8.0, 16.0] {
            let s2 = 10f64.powf(-snr_db / 10.0);
            seed += 1;
            let t = tally(qm, s2, s2, 100_000, seed);
            // Bernstein: P(bound < 1e-6 / 12) <= 1e-6 / 12 per test.
            let p = t.p_bound((qm / 2) as f64);
            assert!(p >= 1e-6 / 12.0, "qm {qm} snr {snr_db}: {t:?} bound {p:e}");
            let wrong = tally(qm, s2, 0.8 * s2, 100_000, seed + 1000);
            if wrong.mean > 1000.0 {
                powered += 1;
                let pw = wrong.p_bound((qm / 2) as f64);
                assert!(
                    pw < 1e-9,
                    "qm {qm} snr {snr_db}: wrong variance passes: {wrong:?} {pw:e}"
                );
            }
        }
    }
    assert!(powered >= 4, "{powered}");
}

#[test]
fn validate_with_a_code_reports_the_coded_check_and_passes() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("c.toml");
    std::fs::write(
        &p,
        paper_with(|s| format!("{s}\n[coding]\ncode = \"nr-ldpc\"\nmax_packets = 200\n")),
    )
    .unwrap();
    let sc = p.to_str().unwrap();
    let v = json_of(&uavsec(&[
        "validate",
        sc,
        "--blocklength",
        "128",
        "--slots",
        "12",
        "--trials",
        "3000",
        "--quiet",
        "--json",
        "--an-residual-db",
        "-20",
    ]));
    let c = &v["coded_check"];
    assert_eq!(c["alpha"], 1e-3);
    assert!(c["tests"].as_u64().unwrap() > 0, "{c}");
    assert_eq!(c["pass"], true, "{c}");
    assert_eq!(v["pass"], true);
    // A code without a blocklength, and K beyond one code block: exit 2 before any work.
    refused(
        &["validate", sc, "--trials", "3000", "--quiet"],
        "fbl.blocklength",
    );
    refused(
        &[
            "validate",
            sc,
            "--trials",
            "3000",
            "--quiet",
            "--blocklength",
            "5000",
        ],
        "--blocklength (fbl.blocklength)",
    );
}
