//! Issue 17 item 6: coherence blocks of 1 or 2 symbols. Under Rician fading the
//! per-block SINR estimate needs >= 3 symbols, so `simulate` and `validate`
//! refuse (exit 2 naming `simulation.coherence_symbols` and
//! `channel.rician_k_db`) and a sweep records such points as skipped; on the LoS
//! channel (the joint Eve's G2G link still fades per block) the joint Eve's
//! SINR estimate is not reported. No sentinel (the former z = 1e300 with a 0
//! estimate and a 0 standard error) reaches the JSON or a sweep file.

use crate::cli_common;
use cli_common::{assert_ok, json, uavsec};

fn scenario(dir: &std::path::Path, l: u64) -> String {
    let p = dir.join(format!("c{l}.toml"));
    std::fs::write(&p, format!("[simulation]\ncoherence_symbols = {l}\n")).unwrap();
    p.to_str().unwrap().to_string()
}

/// Every number in `v` has |x| < 1e100 (no sentinel of the 1e300 kind).
fn no_huge_number(v: &serde_json::Value, path: &str) {
    match v {
        serde_json::Value::Number(n) => {
            let x = n.as_f64().unwrap();
            assert!(x.abs() < 1e100, "{path} = {x}");
        }
        serde_json::Value::Array(a) => {
            for (i, x) in a.iter().enumerate() {
                no_huge_number(x, &format!("{path}[{i}]"));
            }
        }
        serde_json::Value::Object(o) => {
            for (k, x) in o {
                no_huge_number(x, &format!("{path}.{k}"));
            }
        }
        _ => {}
    }
}

#[test]
fn fading_with_blocks_of_one_or_two_symbols_is_refused_naming_both_fields() {
    let dir = tempfile::tempdir().unwrap();
    for l in [1u64, 2] {
        let sc = scenario(dir.path(), l);
        for cmd in ["validate", "simulate"] {
            let out = uavsec(&[
                cmd,
                &sc,
                "--slots",
                "5",
                "--trials",
                "1e4",
                "--rician-k-db",
                "6",
                "--quiet",
            ]);
            let err = String::from_utf8_lossy(&out.stderr);
            assert_eq!(out.status.code(), Some(2), "{cmd} L = {l}: {err}");
            assert!(out.stdout.is_empty(), "{cmd} L = {l}");
            for n in [
                "simulation.coherence_symbols",
                "channel.rician_k_db",
                ">= 3",
            ] {
                assert!(err.contains(n), "{cmd} L = {l}: {n:?} not in {err}");
            }
        }
    }
    // Pure LoS (inf) and L = 3 under fading run.
    let sc1 = scenario(dir.path(), 1);
    assert_ok(&uavsec(&[
        "simulate",
        &sc1,
        "--slots",
        "3",
        "--trials",
        "600",
        "--rician-k-db",
        "inf",
        "--quiet",
    ]));
    let sc3 = scenario(dir.path(), 3);
    let v = json(&[
        "simulate",
        &sc3,
        "--slots",
        "3",
        "--trials",
        "600",
        "--rician-k-db",
        "6",
        "--quiet",
        "--json",
    ]);
    no_huge_number(&v, "");
}

#[test]
fn los_blocks_of_one_or_two_symbols_report_no_joint_eve_sinr_and_no_sentinel() {
    let dir = tempfile::tempdir().unwrap();
    for l in [1u64, 2] {
        let sc = scenario(dir.path(), l);
        let v = json(&[
            "simulate",
            &sc,
            "--slots",
            "5",
            "--trials",
            "1e4",
            "--quiet",
            "--json",
            "--per-slot",
        ]);
        no_huge_number(&v, "");
        for s in v["schemes"].as_array().unwrap() {
            let z = s["max_abs_z"].as_f64().unwrap();
            // 5 slots x <= 6 quantities of Student t(49): P(|T| >= 8) < 1e-9 each.
            assert!(z < 8.0, "L = {l}: max_abs_z {z}");
            for slot in s["per_slot"].as_array().unwrap() {
                assert!(slot["gamma_joint_empirical"].is_null(), "L = {l}: {slot}");
                assert!(slot["gamma_joint_z"].is_null(), "L = {l}");
                // Her rate estimate psi(M) - ln S works for any block length.
                assert!(slot["rate_joint_empirical"].is_number(), "L = {l}");
            }
        }
    }
}

#[test]
fn a_sweep_skips_fading_points_with_short_blocks_and_writes_no_sentinel() {
    let _serial = cli_common::hdf5_serial();
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("s.h5");
    let o = out.to_str().unwrap();
    assert_ok(&uavsec(&[
        "sweep",
        "--axis",
        "simulation.coherence_symbols=2,3",
        "--axis",
        "channel.rician_k_db=6,inf",
        "--scheme",
        "JTDORA,TDPC",
        "--slots",
        "5",
        "--trials",
        "600",
        "--quiet",
        "--output",
        o,
    ]));
    let f = hdf5::File::open(&out).unwrap();
    let g = f.group("sweep").unwrap();
    let skipped = g.dataset("skipped").unwrap().read_raw::<u8>().unwrap();
    // [coherence 2, 3] x [K 6 dB, inf]: only (2, 6 dB) is skipped.
    assert_eq!(skipped, vec![1, 0, 0, 0]);
    let reasons = g
        .dataset("skip_reason")
        .unwrap()
        .read_raw::<hdf5::types::FixedAscii<200>>()
        .unwrap();
    assert!(
        reasons[0].as_str().contains("simulation.coherence_symbols"),
        "{}",
        reasons[0].as_str()
    );
    let mut checked = 0;
    for name in g.member_names().unwrap() {
        let Ok(d) = g.dataset(&name) else { continue };
        if d.dtype().unwrap().is::<f64>() {
            for x in d.read_raw::<f64>().unwrap() {
                assert!(!(x.is_finite() && x.abs() >= 1e100), "{name}: {x}");
            }
            checked += 1;
        }
    }
    assert!(checked > 10, "{checked} float datasets");
}
