//! `--schedule`: dataset shapes are checked before anything is read, bad files
//! are bad input (exit 2, never "internal error"), and the file's stored
//! scenario is the default that overrides may not contradict.

use crate::cli_common;
use cli_common::{assert_ok, uavsec};
use std::path::Path;
use std::process::Output;

fn assert_bad(out: &Output, needles: &[&str]) {
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(out.stdout.is_empty());
    for n in needles {
        assert!(err.contains(n), "stderr lacks {n:?}: {err}");
    }
    assert!(!err.contains("internal error"), "{err}");
}

/// A file with /schemes/JTDORA holding the five datasets, `x` of `x_shape`
/// (declared, chunked and compressed, never written: a few KB on disk).
fn crafted(path: &Path, x_shape: &[usize]) {
    let f = hdf5::File::create(path).unwrap();
    let g = f
        .create_group("schemes")
        .unwrap()
        .create_group("JTDORA")
        .unwrap();
    let chunk: Vec<usize> = x_shape.iter().map(|&n| n.min(1 << 16)).collect();
    g.new_dataset::<f64>()
        .chunk(chunk)
        .deflate(9)
        .shape(x_shape)
        .create("x")
        .unwrap();
    for name in ["y", "pa", "pb", "alpha"] {
        g.new_dataset_builder()
            .with_data(&[0.0f64; 100])
            .create(name)
            .unwrap();
    }
    drop(g);
    f.close().unwrap();
}

#[test]
fn huge_or_2d_datasets_are_refused_before_reading() {
    let _serial = cli_common::hdf5_serial();
    let dir = tempfile::tempdir().unwrap();
    let huge = dir.path().join("huge.h5");
    // Used to allocate 1.6 GB per dataset (7.8 GB in all) before any check.
    crafted(&huge, &[200_000_000]);
    assert!(std::fs::metadata(&huge).unwrap().len() < 100_000);
    let out = uavsec(&[
        "simulate",
        "--schedule",
        huge.to_str().unwrap(),
        "--trials",
        "150",
    ]);
    assert_bad(
        &out,
        &[
            "--schedule",
            "/schemes/JTDORA/x",
            "200000000 elements",
            "1..=20000",
        ],
    );
    let flat = dir.path().join("flat.h5");
    crafted(&flat, &[10, 10]);
    let out = uavsec(&[
        "validate",
        "--schedule",
        flat.to_str().unwrap(),
        "--scheme",
        "JTDORA",
        "--trials",
        "150",
    ]);
    assert_bad(
        &out,
        &["--schedule", "/schemes/JTDORA/x", "[10, 10]", "1-D"],
    );
    // Unequal lengths, and a dataset that is not there.
    let short = dir.path().join("short.h5");
    crafted(&short, &[99]);
    assert_bad(
        &uavsec(&[
            "simulate",
            "--schedule",
            short.to_str().unwrap(),
            "--trials",
            "150",
        ]),
        &["/schemes/JTDORA", "all equal"],
    );
}

#[test]
fn the_stored_scenario_is_the_default_and_may_not_be_contradicted() {
    let _serial = cli_common::hdf5_serial();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("sol.h5");
    let p = path.to_str().unwrap();
    let out = uavsec(&[
        "solve",
        "--scheme",
        "ANERA",
        "--duration-s",
        "140",
        "--output",
        p,
    ]);
    assert_ok(&out);
    // No scenario given: the file's (T = 140 s) is used.
    let out = uavsec(&[
        "simulate",
        "--schedule",
        p,
        "--scheme",
        "ANERA",
        "--trials",
        "150",
        "--json",
    ]);
    assert_ok(&out);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["duration_s"].as_f64(), Some(140.0));
    // An override or a scenario file that changes the mission is named, not "C1 violated".
    let out = uavsec(&[
        "simulate",
        "--schedule",
        p,
        "--scheme",
        "ANERA",
        "--trials",
        "150",
        "--duration-s",
        "130",
    ]);
    assert_bad(&out, &["--duration-s", "mobility.duration_s", "140"]);
    assert!(!String::from_utf8_lossy(&out.stderr).contains("C1"));
    let out = uavsec(&[
        "validate",
        "--schedule",
        p,
        "--scheme",
        "ANERA",
        "--trials",
        "150",
        "--slots",
        "50",
    ]);
    assert_bad(&out, &["--slots", "mobility.slots", "100"]);
    let sc = dir.path().join("high.toml");
    std::fs::write(
        &sc,
        "[geometry]\nheight_m = 120.0\n[mobility]\nduration_s = 140.0\n",
    )
    .unwrap();
    let out = uavsec(&[
        "simulate",
        sc.to_str().unwrap(),
        "--schedule",
        p,
        "--scheme",
        "ANERA",
        "--trials",
        "150",
    ]);
    assert_bad(&out, &["geometry.height_m", "100"]);
    // Changing what does not fix the schedule (here the seed) is allowed.
    let out = uavsec(&[
        "simulate",
        "--schedule",
        p,
        "--scheme",
        "ANERA",
        "--trials",
        "150",
        "--seed",
        "7",
    ]);
    assert_ok(&out);
}
