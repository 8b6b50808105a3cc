//! Coded runs in files (docs/hdf5-layout.md "Coded packets", docs/coded-sim.md
//! section 6): `simulate --code nr-ldpc --output` read back against its own
//! JSON, `sweep` with a code reproducible for any thread and shard count,
//! `--eve both` with packets ending in part of a coherence block, and the
//! coded bad inputs.

use crate::cli_common::{assert_ok, hdf5_serial, json_of, paper_with, refused, uavsec};
use hdf5::types::VarLenUnicode;
use std::path::Path;

/// The paper's scenario with a code and `max_packets` packets per slot.
fn coded_scenario(dir: &Path, max_packets: u64) -> String {
    let text =
        paper_with(|s| format!("{s}\n[coding]\ncode = \"nr-ldpc\"\nmax_packets = {max_packets}\n"));
    let p = dir.join("coded.toml");
    std::fs::write(&p, text).unwrap();
    p.to_str().unwrap().to_string()
}

fn f64_vec(g: &hdf5::Group, name: &str) -> Vec<f64> {
    g.dataset(name)
        .unwrap_or_else(|e| panic!("{name}: {e}"))
        .read_raw::<f64>()
        .unwrap()
}

fn u64_vec(g: &hdf5::Group, name: &str) -> Vec<u64> {
    g.dataset(name)
        .unwrap_or_else(|e| panic!("{name}: {e}"))
        .read_raw::<u64>()
        .unwrap()
}

fn jf(v: &serde_json::Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

#[test]
fn simulate_writes_the_coded_results_and_reads_back_equal_to_its_json() {
    let _serial = hdf5_serial();
    let dir = tempfile::tempdir().unwrap();
    let sc = coded_scenario(dir.path(), 200);
    let out = dir.path().join("c.h5");
    let o = out.to_str().unwrap();
    let args = [
        sc.as_str(),
        "--trials",
        "300",
        "--quiet",
        "--json",
        "--per-slot",
        "--eve",
        "both",
        "--slots",
        "8",
        "--scheme",
        "JTDORA",
        "--blocklength",
        "64",
        "--seed",
        "11",
    ];
    let mut a = vec!["simulate"];
    a.extend(args);
    a.extend(["--output", o]);
    let v = json_of(&uavsec(&a));
    let c = &v["schemes"][0]["coded"];
    let f = hdf5::File::open(&out).unwrap();
    let g = f.group("schemes/JTDORA/coded").unwrap();
    let attr_f = |n: &str| g.attr(n).unwrap().read_scalar::<f64>().unwrap();
    let attr_u = |n: &str| g.attr(n).unwrap().read_scalar::<u64>().unwrap();
    assert_eq!(attr_u("seed"), 11);
    assert_eq!(attr_u("blocklength"), 64);
    assert_eq!(attr_u("max_packets"), 200);
    assert_eq!(attr_u("max_block_errors"), 100);
    let code: VarLenUnicode = g.attr("code").unwrap().read_scalar().unwrap();
    assert_eq!(code.as_str(), "nr-ldpc");
    let ver: VarLenUnicode = g.attr("uavsec_version").unwrap().read_scalar().unwrap();
    assert_eq!(ver.as_str(), env!("CARGO_PKG_VERSION"));
    // The same numbers bit for bit (JSON numbers round-trip f64 exactly).
    assert_eq!(attr_f("ast_coded"), jf(&c["ast_coded"]));
    assert_eq!(attr_f("ast"), jf(&c["ast_fbl"]));
    for k in [
        "bler_bob",
        "ber_bob",
        "ber_eve",
        "ber_joint_eve",
        "bler_eve",
    ] {
        if c[k].is_null() {
            assert!(g.attr(k).is_err(), "{k} written though absent");
        } else {
            assert_eq!(attr_f(k), jf(&c[k]), "{k}");
        }
    }
    assert_eq!(attr_u("packets"), c["packets"].as_u64().unwrap());
    let slots = c["per_slot"].as_array().unwrap();
    assert_eq!(slots.len(), 8);
    let sends = u64_vec(&g, "sends");
    let packets = u64_vec(&g, "packets");
    let secret = u64_vec(&g, "secret_bits");
    let errors = u64_vec(&g, "bob_block_errors");
    let thr = f64_vec(&g, "throughput");
    let fbl_e = f64_vec(&g, "fbl_block_error");
    assert_eq!(fbl_e.len(), 8);
    let stops: Vec<VarLenUnicode> = g.dataset("stop").unwrap().read_raw().unwrap();
    let sg = g.group("sending").unwrap();
    let idx = u64_vec(&sg, "slot");
    let bler = f64_vec(&sg, "bler_bob");
    let (lo, hi) = (f64_vec(&sg, "bler_bob_lo"), f64_vec(&sg, "bler_bob_hi"));
    let ber_eve = f64_vec(&sg, "ber_eve");
    let ber_joint = f64_vec(&sg, "ber_joint_eve");
    let mcs = u64_vec(&sg, "mcs_index");
    let mut j = 0;
    for (k, s) in slots.iter().enumerate() {
        assert_eq!(stops[k].as_str(), s["stop"].as_str().unwrap());
        assert_eq!(packets[k], s["packets"].as_u64().unwrap());
        assert_eq!(secret[k], s["secret_bits"].as_u64().unwrap());
        assert_eq!(errors[k], s["bob_block_errors"].as_u64().unwrap());
        assert_eq!(thr[k], jf(&s["throughput"]));
        if s["mcs_index"].is_null() {
            assert_eq!(sends[k], 0);
            continue;
        }
        assert_eq!(sends[k], 1);
        assert_eq!(idx[j], k as u64);
        assert_eq!(mcs[j], s["mcs_index"].as_u64().unwrap());
        assert_eq!(bler[j], jf(&s["bler_bob"]));
        assert_eq!(lo[j], jf(&s["bler_bob_ci95"][0]));
        assert_eq!(hi[j], jf(&s["bler_bob_ci95"][1]));
        assert_eq!(ber_eve[j], jf(&s["ber_eve"]));
        assert_eq!(ber_joint[j], jf(&s["ber_joint_eve"]));
        j += 1;
    }
    assert!(j > 0, "no slot sends");
    assert_eq!(idx.len(), j);
    drop(f);
    // Created exclusively: a second run to the same path is refused (exit 2).
    refused(&a, "exists");
}

/// --eve both with n = 150 over L = 100: the coded packets span a partial
/// last block; the short-packet predictions (whole blocks only) are omitted
/// and the run says why, naming both fields.
#[test]
fn eve_both_runs_with_packets_ending_in_part_of_a_block() {
    let dir = tempfile::tempdir().unwrap();
    let sc = coded_scenario(dir.path(), 100);
    let v = json_of(&uavsec(&[
        "simulate",
        &sc,
        "--trials",
        "300",
        "--quiet",
        "--json",
        "--eve",
        "both",
        "--slots",
        "6",
        "--scheme",
        "JTDORA",
        "--blocklength",
        "150",
    ]));
    let why = v["coding"]["fbl_world_omitted"].as_str().unwrap();
    assert!(why.contains("fbl.blocklength"), "{why}");
    assert!(why.contains("simulation.coherence_symbols"), "{why}");
    let c = &v["schemes"][0]["coded"];
    assert!(jf(&c["ast_coded"]) >= 0.0);
    assert!(c["packets"].as_u64().unwrap() > 0, "{c}");
    assert!(!c["ber_joint_eve"].is_null(), "{c}");
}

/// A small coded sweep: threads 1 and 2, and two shards merged, give the same
/// file (`compare` checks every array bit for bit, the coded ones included).
#[test]
fn coded_sweep_is_the_same_for_any_thread_and_shard_count() {
    let _serial = hdf5_serial();
    let dir = tempfile::tempdir().unwrap();
    let sc = coded_scenario(dir.path(), 100);
    let run = |name: &str, extra: &[&str]| -> String {
        let p = dir.path().join(name).to_str().unwrap().to_string();
        let mut a = vec![
            "sweep",
            sc.as_str(),
            "--axis",
            "geometry.eve_xy_m.x=-100,100",
            "--scheme",
            "JTDORA",
            "--slots",
            "6",
            "--blocklength",
            "64",
            "--quiet",
        ];
        a.extend(extra);
        a.extend(["--output", &p]);
        assert_ok(&uavsec(&a));
        p
    };
    let one = run("t2.h5", &["--threads", "2"]);
    let t1 = run("t1.h5", &["--threads", "1"]);
    assert_ok(&uavsec(&["compare", &one, &t1]));
    let s0 = run("s0.h5", &["--shard", "0/2"]);
    let s1 = run("s1.h5", &["--shard", "1/2"]);
    let m = dir.path().join("m.h5");
    let m = m.to_str().unwrap();
    assert_ok(&uavsec(&["merge", m, &s0, &s1]));
    assert_ok(&uavsec(&["compare", &one, m]));
    let f = hdf5::File::open(&one).unwrap();
    let g = f.group("sweep").unwrap();
    assert_eq!(
        g.attr("layout_version")
            .unwrap()
            .read_scalar::<u64>()
            .unwrap(),
        4
    );
    let ast = f64_vec(&g, "ast_coded");
    let packets = u64_vec(&g, "coded_packets");
    let silent = u64_vec(&g, "coded_silent_slots");
    let bler = f64_vec(&g, "coded_bler_bob");
    assert_eq!(ast.len(), 2);
    for k in 0..2 {
        assert!(ast[k] >= 0.0 && (0.0..=1.0).contains(&bler[k]));
        // Every sending slot sent between 100 and max_packets packets.
        assert!(
            packets[k] <= 100 * (6 - silent[k]),
            "{packets:?} {silent:?}"
        );
        assert!(packets[k] >= 100 * (6 - silent[k]).min(1));
    }
    // The bit-identity compare relies on: two different seeds differ.
    let other = run("seed.h5", &["--seed", "99"]);
    let g2 = hdf5::File::open(&other).unwrap();
    let ast2 = f64_vec(&g2.group("sweep").unwrap(), "coded_ber_eve");
    assert_ne!(ast2, f64_vec(&g, "coded_ber_eve"));
}

#[test]
fn coded_bad_inputs_exit_2_naming_the_field() {
    let dir = tempfile::tempdir().unwrap();
    let sc = coded_scenario(dir.path(), 100);
    // Several Eves: simulate (and so its coded packets) runs one.
    let eves = dir.path().join("eves.toml");
    let text = std::fs::read_to_string(&sc).unwrap().replacen(
        "[geometry]",
        "[geometry]\nextra_eves_xy_m = [[-100.0, 0.0]]",
        1,
    );
    std::fs::write(&eves, text).unwrap();
    refused(
        &[
            "simulate",
            eves.to_str().unwrap(),
            "--trials",
            "300",
            "--quiet",
            "--blocklength",
            "64",
        ],
        "geometry.extra_eves_xy_m",
    );
    // solve sends no packets: the flags are refused, naming them.
    refused(
        &[
            "solve",
            "--code",
            "nr-ldpc",
            "--blocklength",
            "64",
            "--slots",
            "10",
        ],
        "--code",
    );
    refused(
        &["solve", "--code-backoff-db", "1", "--slots", "10"],
        "--code-backoff-db",
    );
    // A code without a blocklength in a sweep.
    refused(
        &[
            "sweep",
            &sc,
            "--axis",
            "geometry.eve_xy_m.x=-100,100",
            "--quiet",
        ],
        "fbl.blocklength",
    );
    // K beyond one code block in a sweep: before any work.
    refused(
        &[
            "sweep",
            &sc,
            "--axis",
            "geometry.eve_xy_m.x=-100,100",
            "--blocklength",
            "5000",
            "--quiet",
        ],
        "fbl.blocklength",
    );
}
