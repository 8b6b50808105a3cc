//! Rician fading on the command line (issue 10): bad K-factors and targets exit 2
//! naming the flag and the field; without K (or with K = +inf) the LoS numbers
//! are those of the code before fading existed, bit for bit; with K the JSON and
//! HDF5 outputs carry the designed and realised ASRs and the outage.

use crate::cli_common;
use cli_common::{assert_bad, bad_file, json, paper_with, uavsec};

#[test]
fn bad_k_and_target_exit_2_naming_the_field() {
    let _serial = cli_common::hdf5_serial();
    for (args, needles) in [
        (
            vec!["--rician-k-db", "-21"],
            vec!["--rician-k-db", "channel.rician_k_db", "-20"],
        ),
        (
            vec!["--rician-k-db", "nan"],
            vec!["--rician-k-db", "channel.rician_k_db"],
        ),
        (
            vec!["--rician-k-db", "-inf"],
            vec!["--rician-k-db", "channel.rician_k_db"],
        ),
        (
            vec!["--target-rate", "-0.1"],
            vec!["--target-rate", "simulation.target_rate"],
        ),
        (
            vec!["--target-rate", "inf"],
            vec!["--target-rate", "simulation.target_rate"],
        ),
    ] {
        for cmd in ["simulate", "validate"] {
            let mut a = vec![cmd, "--trials", "300", "--quiet"];
            a.extend(&args);
            assert_bad(uavsec(&a), &needles);
        }
    }
    // validate under fading needs enough blocks per batch for its t rule.
    assert_bad(
        uavsec(&[
            "validate",
            "--trials",
            "1e4",
            "--quiet",
            "--rician-k-db",
            "6",
        ]),
        &["--trials", "coherence blocks per batch"],
    );
    let k =
        |v: &str| paper_with(|t| t.replace("[channel]", &format!("[channel]\nrician_k_db = {v}")));
    bad_file(&k("-30"), &["channel.rician_k_db", "-20"]);
    bad_file(&k("nan"), &["channel.rician_k_db"]);
    bad_file(&k("-inf"), &["channel.rician_k_db"]);
}

/// The LoS path is the pre-fading code's: the values were printed by the binary
/// of commit 7f47696 (before fading) for these arguments, and re-pinned after the
/// solver speed-up of issue 12 changed the Table-1 schedule in its last digits
/// (the pre-fading binary gives these same numbers on that schedule, `--schedule`),
/// re-pinned once when the chain's normals became block draws (issue 22,
/// `sim::normal_block`: every Monte-Carlo stream changed), and once more when
/// the block draws moved to the 1024-box ziggurat (issue 22 part 3).
#[test]
fn los_numbers_are_unchanged_bit_for_bit() {
    let _serial = cli_common::hdf5_serial();
    let base = [
        "simulate",
        "--trials",
        "3000",
        "--batches",
        "10",
        "--json",
        "--quiet",
    ];
    // 1000 dB is above the quadrature's point-mass limit (K > 1e32): LoS too.
    for extra in [
        &[][..],
        &["--rician-k-db", "inf"][..],
        &["--rician-k-db", "1000"][..],
    ] {
        let mut a = base.to_vec();
        a.extend(extra);
        let v = json(&a);
        let s = &v["schemes"][0];
        assert_eq!(
            s["asr_signed_empirical"].as_f64().unwrap(),
            0.3390241413746358
        );
        assert_eq!(
            s["asr_joint_eve_signed_empirical"].as_f64().unwrap(),
            0.32932404256230263
        );
        assert!(v["impairments"]["rician_k"].is_null());
    }
}

#[test]
fn fading_outputs_carry_designed_and_realised_asr() {
    let _serial = cli_common::hdf5_serial();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("fading.h5");
    let p = path.to_str().unwrap();
    let v = json(&[
        "simulate",
        "--trials",
        "2000",
        "--batches",
        "10",
        "--json",
        "--quiet",
        "--rician-k-db",
        "6",
        "--target-rate",
        "0.2",
        "--output",
        p,
    ]);
    let s = &v["schemes"][0];
    for k in [
        "asr_ideal",
        "asr_analytic",
        "asr_empirical",
        "asr_empirical_stderr",
        "secrecy_outage_analytic",
        "secrecy_outage_empirical",
        "secrecy_outage_stderr",
    ] {
        assert!(s[k].as_f64().unwrap().is_finite(), "{k}");
    }
    assert!(s["asr_joint_eve_analytic"].as_f64().unwrap().is_finite());
    assert!(s["asr_analytic"].as_f64() < s["asr_ideal"].as_f64());
    assert!(v["impairments_text"].as_str().unwrap().contains("K = 6 dB"));
    let f = hdf5::File::open(&path).unwrap();
    let mc = f.group("schemes/JTDORA/montecarlo").unwrap();
    let x = |n: &str| -> f64 { mc.attr(n).unwrap().read_scalar::<f64>().unwrap() };
    assert!((x("rician_k_db") - 6.0).abs() < 1e-12);
    assert_eq!(x("target_rate"), 0.2);
    let out = mc
        .dataset("secrecy_outage_empirical")
        .unwrap()
        .read_raw::<f64>()
        .unwrap();
    assert_eq!(out.len(), 100);
    assert!(mc.dataset("rate_b_z").is_ok());
}
