//! `uavsec security-gap` (docs/security-gap.md): the threshold readers on
//! curves whose crossings are known, a small measured curve at its two ends
//! (noiseless-like: no error; deep noise: BER 1/2 within |z| < 5), the same
//! numbers for any thread count, and every bad input exit 2 naming the field
//! before any work, no file written.

use crate::cli_common::{assert_bad, json, uavsec};
use uavsec::test_support::study::security_gap_design::{reliability_threshold, security_threshold};

#[test]
fn the_thresholds_are_read_where_the_curves_cross() {
    // log10 BLER linear in dB: 1e-1 at 0 dB, 1e-3 at 2 dB -> 1e-2 exactly at 1 dB.
    let x = [-2.0, 0.0, 2.0, 4.0];
    let bler = [1.0, 1e-1, 1e-3, 0.0];
    let r = reliability_threshold(&x, &bler, 1e-2).unwrap();
    assert!((r - 1.0).abs() < 1e-12, "{r}");
    // A zero beside the crossing: linear in BLER, 1e-3 -> 0 crosses 5e-4 at 3 dB.
    let r = reliability_threshold(&x, &bler, 5e-4).unwrap();
    assert!((r - 3.0).abs() < 1e-12, "{r}");
    // Not bracketed: met at the first point, or never.
    assert_eq!(reliability_threshold(&x, &[1e-4; 4], 1e-3), None);
    assert_eq!(reliability_threshold(&x, &[0.5; 4], 1e-3), None);
    // BER 0.5, 0.5, 0.4, 0.1: 0.45 is crossed half-way between 0 and 2 dB.
    let ber = [0.5, 0.5, 0.4, 0.1];
    let s = security_threshold(&x, &ber, 0.45).unwrap();
    assert!((s - 1.0).abs() < 1e-12, "{s}");
    assert_eq!(security_threshold(&x, &[0.3; 4], 0.45), None);
    assert_eq!(security_threshold(&x, &[0.5; 4], 0.45), None);
}

/// A small curve: QPSK MCS 4 (R = 602/1024) at n = 128 (K = 150), 24 coset bits.
const SMALL: [&str; 14] = [
    "security-gap",
    "--blocklength",
    "128",
    "--mcs",
    "4",
    "--random-bits",
    "24",
    "--sinr-db",
    "-40,30",
    "--max-packets",
    "300",
    "--max-block-errors",
    "300",
    "--json",
];

#[test]
fn the_curve_has_no_error_without_noise_and_half_the_bits_wrong_in_deep_noise() {
    let v = json(&SMALL);
    let c = &v["settings"]["code"];
    assert_eq!(
        (c["info_bits"].as_u64(), c["secret_bits"].as_u64()),
        (Some(150), Some(126))
    );
    let p = v["points"].as_array().unwrap();
    // 30 dB on QPSK: the noise never moves a symbol across a decision
    // boundary in practice (P ~ Q(sqrt(1000)) per bit), so no error at all.
    assert_eq!(p[1]["block_errors"].as_u64(), Some(0));
    assert_eq!(p[1]["secret_bit_errors"].as_u64(), Some(0));
    assert_eq!(p[1]["packets"].as_u64(), Some(300));
    // -40 dB: every packet fails; each secret bit is wrong with probability
    // 1/2 up to a bias the channel's information bounds: 128 uses carry at
    // most 128 log2(1 + 1e-4) = 0.0185 bit, so the mean over the 126 secret
    // (independent) bits of 1 - h(p_i) is <= 1.5e-4, and 1/2 - p <= 0.0072.
    // The pooled BER against 1/2 with the interval's standard error (over
    // independent packets): |z| < 5 beyond a 0.01 bias (false alarm < 1e-6).
    assert_eq!(p[0]["block_errors"].as_u64(), Some(300));
    let (ber, lo, hi) = (
        p[0]["ber"].as_f64().unwrap(),
        p[0]["ber_ci95"][0].as_f64().unwrap(),
        p[0]["ber_ci95"][1].as_f64().unwrap(),
    );
    let se = (hi - lo) / (2.0 * 1.959_963_984_540_054);
    assert!(
        se > 0.0 && (ber - 0.5).abs() < 5.0 * se + 0.01,
        "{ber} {se}"
    );
    // The gap is between the two ends: both thresholds bracketed.
    let (r, s) = (
        v["reliability_threshold_db"].as_f64().unwrap(),
        v["security_threshold_db"].as_f64().unwrap(),
    );
    assert!(
        r > -40.0 && r < 30.0 && s > -40.0 && s < 30.0 && r >= s,
        "{r} {s}"
    );
    assert!((v["security_gap_db"].as_f64().unwrap() - (r - s)).abs() < 1e-12);
    // JTDORA's design is reported slot by slot.
    assert_eq!(v["designed_slots"].as_array().unwrap().len(), 100);
}

#[test]
fn the_same_numbers_for_any_thread_count() {
    let args = [
        "security-gap",
        "--blocklength",
        "128",
        "--mcs",
        "4",
        "--sinr-db",
        "0:6:2",
        "--max-packets",
        "200",
        "--max-block-errors",
        "20",
        "--json",
    ];
    let mut one = args.to_vec();
    one.extend(["--threads", "1"]);
    let mut two = args.to_vec();
    two.extend(["--threads", "2"]);
    let (a, b) = (json(&one), json(&two));
    assert_eq!(a["points"], b["points"]);
    // The stop rule: at batch ends only, 20 errors or 200 packets.
    for p in a["points"].as_array().unwrap() {
        let (k, e) = (
            p["packets"].as_u64().unwrap(),
            p["block_errors"].as_u64().unwrap(),
        );
        match p["stop"].as_str().unwrap() {
            "errors" => assert!(e >= 20 && k % 100 == 0 && k <= 200),
            "packets" => assert!(k == 200 && e < 20),
            s => panic!("{s}"),
        }
    }
}

#[test]
fn the_typical_slot_is_the_median_sending_slot_of_jtdora() {
    let v = json(&[
        "security-gap",
        "--blocklength",
        "256",
        "--from-slot",
        "--sinr-db",
        "10",
        "--max-packets",
        "100",
        "--json",
    ]);
    let k = v["typical_slot"].as_u64().unwrap() as usize;
    let slots = v["designed_slots"].as_array().unwrap();
    let mut sending: Vec<(f64, usize)> = slots
        .iter()
        .filter(|s| s["mcs_index"].is_u64())
        .map(|s| {
            (
                s["sinr_bob_db"].as_f64().unwrap(),
                s["slot"].as_u64().unwrap() as usize,
            )
        })
        .collect();
    sending.sort_by(|a, b| a.partial_cmp(b).unwrap());
    assert_eq!(sending[(sending.len() - 1) / 2].1, k);
    assert!(slots[k]["same_code"].as_bool().unwrap());
    assert_eq!(
        v["settings"]["code"]["mcs_index"].as_u64(),
        slots[k]["mcs_index"].as_u64()
    );
}

#[test]
fn bad_inputs_exit_2_naming_the_field_and_write_nothing() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let out = dir.join("gap.txt");
    let o = out.to_str().unwrap();
    let base = ["security-gap", "--blocklength", "128", "--sinr-db", "0"];
    let cases: &[(&[&str], &str)] = &[
        (&["--mcs", "28"], "--mcs"),
        (&["--mcs", "-1"], "--mcs"),
        (&["--mcs", "4", "--from-slot"], "--mcs, --from-slot"),
        (&[], "--mcs, --from-slot"),
        (&["--from-slot", "--random-bits", "3"], "--random-bits"),
        (&["--mcs", "4", "--random-bits", "150"], "--random-bits"),
        (&["--mcs", "4", "--max-packets", "0"], "--max-packets"),
        (
            &["--mcs", "4", "--max-block-errors", "0"],
            "--max-block-errors",
        ),
        (
            &["--mcs", "4", "--coding-max-iterations", "0"],
            "--coding-max-iterations",
        ),
        (&["--mcs", "4", "--delta-s", "0.5"], "--delta-s"),
        (&["--mcs", "4", "--delta-s", "nan"], "--delta-s"),
        (&["--mcs", "4", "--output", o], "--output"),
    ];
    for (extra, field) in cases {
        let mut a = base.to_vec();
        a.extend_from_slice(extra);
        assert_bad(uavsec(&a), &[field]);
    }
    for grid in ["5,3", "0:10:0", "nan", "1:0:1", "0,70", "a:b:c"] {
        assert_bad(
            uavsec(&[
                "security-gap",
                "--blocklength",
                "128",
                "--mcs",
                "4",
                "--sinr-db",
                grid,
            ]),
            &["--sinr-db"],
        );
    }
    assert_bad(
        uavsec(&["security-gap", "--mcs", "4", "--sinr-db", "0"]),
        &["fbl.blocklength"],
    );
    // K = floor(2000 x 8 x 948 / 1024) = 14812 > 8448: outside one code block.
    assert_bad(
        uavsec(&[
            "security-gap",
            "--blocklength",
            "2000",
            "--mcs",
            "27",
            "--sinr-db",
            "0",
        ]),
        &["fbl.blocklength", "MCS 27"],
    );
    assert!(!out.exists());
    // An existing output is refused before any work, and left as it was.
    let j = dir.join("gap.json");
    std::fs::write(&j, "keep").unwrap();
    let mut a = base.to_vec();
    a.extend(["--mcs", "4", "--output", j.to_str().unwrap()]);
    assert_bad(uavsec(&a), &["--output"]);
    assert_eq!(std::fs::read_to_string(&j).unwrap(), "keep");
}

#[test]
fn the_report_file_is_written_as_json_or_hdf5() {
    let dir = tempfile::tempdir().unwrap();
    for name in ["gap.json", "gap.h5"] {
        let p = dir.path().join(name);
        let out = uavsec(&[
            "security-gap",
            "--blocklength",
            "128",
            "--mcs",
            "4",
            "--sinr-db",
            "0,4",
            "--max-packets",
            "100",
            "--output",
            p.to_str().unwrap(),
        ]);
        crate::cli_common::assert_ok(&out);
        assert!(p.metadata().unwrap().len() > 100, "{name}");
    }
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("gap.json")).unwrap())
            .unwrap();
    assert_eq!(v["points"].as_array().unwrap().len(), 2);
    assert!(v["provenance"]["seed"].is_u64());
    assert_eq!(
        crate::cli_common::dir_names(dir.path()),
        ["gap.h5", "gap.json"]
    );
}
