//! The short-packet flags and outputs of the binary (docs/fbl.md section 8):
//! every bad value exits 2 naming the field before any work, a packet over
//! part of a coherence block is refused naming both fields, and the metrics
//! reach JSON and HDF5 (and nothing changes without `--blocklength`).

use crate::cli_common;
use cli_common::*;

/// Every command with every bad short-packet value: exit 2, empty stdout,
/// the field (and its flag) in stderr.
#[test]
fn bad_values_exit_2_naming_the_field() {
    let bad: [(&[&str], &str); 10] = [
        (&["--blocklength", "0"], "fbl.blocklength"),
        (&["--blocklength", "1000000001"], "fbl.blocklength"),
        (&["--blocklength", "2e9"], "fbl.blocklength"),
        (&["--blocklength", "2.5"], "fbl.blocklength"),
        (&["--blocklength", "-3"], "fbl.blocklength"),
        (
            &["--blocklength", "200", "--fbl-epsilon", "0.5"],
            "fbl.epsilon",
        ),
        (
            &["--blocklength", "200", "--fbl-epsilon", "0"],
            "fbl.epsilon",
        ),
        (
            &["--blocklength", "200", "--fbl-epsilon", "NaN"],
            "fbl.epsilon",
        ),
        (
            &["--blocklength", "200", "--fbl-delta", "-0.1"],
            "fbl.delta",
        ),
        (&["--blocklength", "200", "--fbl-delta", "nan"], "fbl.delta"),
    ];
    for cmd in ["asr", "solve", "simulate", "validate", "sweep"] {
        for (args, field) in bad {
            let mut a = vec![cmd];
            if cmd == "sweep" {
                a.extend(["--dry-run", "--output", "/tmp/uavsec-fbl-never.h5"]);
            }
            a.extend(args.iter().copied());
            assert_bad(uavsec(&a), &[field]);
        }
    }
    // A scenario file's values are checked too.
    bad_file(
        &paper_with(|s| s + "\n[fbl]\nblocklength = 0\n"),
        &["fbl.blocklength"],
    );
    bad_file(
        &paper_with(|s| s + "\n[fbl]\nepsilon = 0.7\n"),
        &["fbl.epsilon", "(0, 0.5)"],
    );
}

/// n > L with fading: n must be a multiple of L (both fields named), and at
/// most 1e4 blocks per packet; n <= L and multiples are accepted.
#[test]
fn packets_over_part_of_a_coherence_block_are_refused() {
    let base = [
        "simulate", "--trials", "300", "--quiet", "--slots", "10", "--json",
    ];
    let run = |extra: &[&str]| {
        let mut a = base.to_vec();
        a.extend(extra);
        uavsec(&a)
    };
    assert_bad(
        run(&["--blocklength", "150"]),
        &[
            "--blocklength (fbl.blocklength)",
            "simulation.coherence_symbols",
            "multiple",
        ],
    );
    assert_bad(
        run(&["--blocklength", "1e9", "--rician-k-db", "6"]),
        &[
            "fbl.blocklength",
            "simulation.coherence_symbols",
            "blocks per packet",
        ],
    );
    // Only the paper's Eve under LoS: nothing fades, any n is fine.
    let v = json_of(&run(&["--blocklength", "150", "--eve", "baseline"]));
    assert_eq!(v["schemes"][0]["fbl_method"], "quadrature");
    let v = json_of(&run(&["--blocklength", "300", "--rician-k-db", "6"]));
    assert_eq!(v["schemes"][0]["fbl_method"], "monte-carlo");
    assert!(v["schemes"][0]["ast_stderr"].as_f64().unwrap() > 0.0);
    // The channel draws are keyed by (seed, scheme, slot): any thread count, same numbers.
    let one = json_of(&run(&[
        "--blocklength",
        "300",
        "--rician-k-db",
        "6",
        "--threads",
        "1",
    ]));
    for key in ["ast", "ast_stderr", "ail", "ail_joint_eve", "bler_bob"] {
        assert_eq!(one["schemes"][0][key], v["schemes"][0][key], "{key}");
    }
    // Without --blocklength simulate reports none of it.
    let plain = json_of(&run(&[]));
    assert!(plain.get("fbl").is_none() && plain["schemes"][0].get("ast").is_none());
}

/// `solve --blocklength 200 --json`: ast, ail, bler_bob, silent_slots beside
/// asr; the design world's ail = delta and bler_bob = eps; AST < ASR / 2... < ASR.
#[test]
fn solve_reports_the_design_world() {
    let v = json(&[
        "solve",
        "--scheme",
        "JTDORA,TDPC",
        "--blocklength",
        "200",
        "--json",
        "--per-slot",
    ]);
    assert_eq!(v["fbl"]["blocklength"], 200);
    for s in v["schemes"].as_array().unwrap() {
        let (asr, ast) = (s["asr"].as_f64().unwrap(), s["ast"].as_f64().unwrap());
        assert!(ast > 0.0 && ast < asr, "{}: ast {ast} asr {asr}", s["name"]);
        assert!((s["ail"].as_f64().unwrap() - 1e-3).abs() < 1e-12);
        assert!((s["bler_bob"].as_f64().unwrap() - 1e-3).abs() < 1e-12);
        let silent = s["silent_slots"].as_u64().unwrap();
        let sends = s["fbl_per_slot"]["sends"].as_array().unwrap();
        assert_eq!(
            sends.iter().filter(|b| !b.as_bool().unwrap()).count() as u64,
            silent
        );
    }
    // Without --blocklength none of it appears.
    let v = json(&["solve", "--scheme", "JTDORA", "--json"]);
    assert!(v.get("fbl").is_none());
    assert!(v["schemes"][0].get("ast").is_none());
}

/// `simulate --blocklength 200 --rician-k-db 6`: the simulated world below the
/// design world, every key present and finite, and the HDF5 groups written.
#[test]
fn simulate_reports_the_simulated_world_in_json_and_hdf5() {
    let _serial = hdf5_serial();
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run.h5");
    let v = json(&[
        "simulate",
        "--trials",
        "300",
        "--quiet",
        "--slots",
        "20",
        "--blocklength",
        "200",
        "--rician-k-db",
        "6",
        "--json",
        "--output",
        out.to_str().unwrap(),
    ]);
    let s = &v["schemes"][0];
    for key in [
        "ast",
        "ast_ideal",
        "ail",
        "bler_bob",
        "ail_joint_eve",
        "ast_stderr",
        "ail_stderr",
    ] {
        assert!(
            s[key].as_f64().is_some_and(f64::is_finite),
            "{key}: {}",
            s[key]
        );
    }
    assert!(s["ast"].as_f64().unwrap() < s["ast_ideal"].as_f64().unwrap());
    assert!(s["bler_bob"].as_f64().unwrap() > 1e-3);
    let f = hdf5::File::open(&out).unwrap();
    let g = f.group("schemes/JTDORA/montecarlo/fbl").unwrap();
    let ast: f64 = g.attr("ast").unwrap().read_scalar().unwrap();
    assert_eq!(ast, s["ast"].as_f64().unwrap());
    let d = f.group("schemes/JTDORA/fbl").unwrap();
    assert_eq!(d.dataset("rate_secrecy").unwrap().shape(), vec![20]);
}
