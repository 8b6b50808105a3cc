//! Short packets in sweep files (docs/fbl.md section 8): `fbl.blocklength`
//! as an axis, each point's arrays equal to `solve` / the simulated world at
//! that point, shards merge bit for bit, and no array without it.

use crate::cli_common;
use cli_common::*;

fn read_f64(f: &hdf5::File, name: &str) -> Vec<f64> {
    f.dataset(&format!("sweep/{name}"))
        .unwrap()
        .read_raw::<f64>()
        .unwrap()
}

#[test]
fn blocklength_axis_matches_solve_and_shards_merge() {
    let _serial = hdf5_serial();
    let dir = tempfile::tempdir().unwrap();
    let p = |n: &str| dir.path().join(n).to_str().unwrap().to_string();
    let common = ["--scheme", "JTDORA,TDPC", "--quiet", "--slots", "30"];
    let mut a = vec!["sweep", "--axis", "fbl.blocklength=100,1000"];
    a.extend(common);
    let full = p("full.h5");
    a.extend(["--output", &full]);
    assert_ok(&uavsec(&a));
    for k in ["0/2", "1/2"] {
        let mut a = vec!["sweep", "--axis", "fbl.blocklength=100,1000", "--shard", k];
        a.extend(common);
        let out = p(&format!("shard{}.h5", &k[..1]));
        a.extend(["--output", &out]);
        assert_ok(&uavsec(&a));
    }
    let merged = p("merged.h5");
    assert_ok(&uavsec(&[
        "merge",
        &merged,
        &p("shard0.h5"),
        &p("shard1.h5"),
    ]));
    assert_ok(&uavsec(&["compare", &full, &merged]));
    let f = hdf5::File::open(&full).unwrap();
    let (ast_ideal, ast, ail) = (
        read_f64(&f, "ast_ideal"),
        read_f64(&f, "ast"),
        read_f64(&f, "ail"),
    );
    let silent = f
        .dataset("sweep/silent_slots")
        .unwrap()
        .read_raw::<u64>()
        .unwrap();
    for (i, n) in ["100", "1000"].iter().enumerate() {
        let v = json(&[
            "solve",
            "--scheme",
            "JTDORA,TDPC",
            "--slots",
            "30",
            "--blocklength",
            n,
            "--json",
        ]);
        for (j, s) in v["schemes"].as_array().unwrap().iter().enumerate() {
            let k = i * 2 + j;
            assert_eq!(ast_ideal[k], s["ast"].as_f64().unwrap(), "n {n} scheme {j}");
            // The sweep's simulated world is the ideal one here: the design world.
            assert!((ast[k] - ast_ideal[k]).abs() < 1e-12);
            assert!((ail[k] - 1e-3).abs() < 1e-12);
            assert_eq!(silent[k], s["silent_slots"].as_u64().unwrap());
        }
    }
    // Without fbl.blocklength the file has no short-packet array.
    let plain = p("plain.h5");
    let mut a = vec!["sweep", "--axis", "power.lambda=0.5"];
    a.extend(common);
    a.extend(["--output", &plain]);
    assert_ok(&uavsec(&a));
    let f = hdf5::File::open(&plain).unwrap();
    assert!(f.dataset("sweep/ast").is_err());
}

/// Under fading with n > L, a point's short-packet values are the simulated
/// world's Monte Carlo (with its standard error); n not a multiple of L is a
/// skipped point naming both fields.
#[test]
fn fading_points_and_refused_points() {
    let _serial = hdf5_serial();
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("s.h5");
    assert_ok(&uavsec(&[
        "sweep",
        "--axis",
        "fbl.blocklength=100,150,200",
        "--axis",
        "channel.rician_k_db=6",
        "--scheme",
        "JTDORA",
        "--slots",
        "20",
        "--quiet",
        "--output",
        out.to_str().unwrap(),
    ]));
    let f = hdf5::File::open(&out).unwrap();
    let skipped = f
        .dataset("sweep/skipped")
        .unwrap()
        .read_raw::<u8>()
        .unwrap();
    assert_eq!(skipped, vec![0, 1, 0]);
    let reason = f.dataset("sweep/skip_reason").unwrap();
    let text = format!(
        "{:?}",
        reason.read_raw::<hdf5::types::FixedAscii<200>>().unwrap()[1]
    );
    assert!(
        text.contains("fbl.blocklength") && text.contains("simulation.coherence_symbols"),
        "{text}"
    );
    let (ast, ideal, se) = (
        read_f64(&f, "ast"),
        read_f64(&f, "ast_ideal"),
        read_f64(&f, "ast_stderr"),
    );
    assert!(ast[0] < ideal[0] && ast[2] < ideal[2]);
    assert_eq!(se[0], 0.0, "n = L: one state per packet, closed forms");
    assert!(se[2] > 0.0, "n = 2L: Monte Carlo");
}
