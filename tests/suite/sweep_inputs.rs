//! `uavsec sweep` inputs through the binary: grids, flags and ranges refused
//! before any work, exact seeds, float ranges that keep their stop.

use crate::cli_common;
use cli_common::{assert_ok, refused, uavsec};

#[test]
fn bad_grids_are_refused_before_any_work() {
    let _serial = cli_common::hdf5_serial();
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("x.h5");
    let p = p.to_str().unwrap();
    let huge = [
        "sweep",
        "--duration-s",
        "100:10099:1",
        "--p-ave-dbm",
        "-200:99.97:0.03",
        "--lambda",
        "0:0.9999:0.0001",
        "--output",
        p,
    ];
    let t = std::time::Instant::now();
    refused(&huge, "at most 1e6 grid points");
    assert!(t.elapsed().as_secs_f64() < 5.0);
    refused(
        &["sweep", "--duration-s", "100:160", "--output", p],
        "--duration-s",
    );
    refused(
        &["sweep", "--duration-s", "90:100:5", "--output", p],
        "--duration-s",
    );
    refused(
        &["sweep", "--axis", "power.nope=1", "--output", p],
        "power.nope",
    );
    refused(
        &["sweep", "--axis", "geometry.eve_xy_m=1", "--output", p],
        "geometry.eve_xy_m",
    );
    refused(
        &["sweep", "--axis", "mobility.slots=10,20", "--output", p],
        "mobility.slots",
    );
    refused(
        &["sweep", "--axis", "geometry.height_m=0,100", "--output", p],
        "geometry.height_m",
    );
    refused(
        &[
            "sweep",
            "--axis",
            "power.lambda=0.5",
            "--lambda",
            "0.1",
            "--output",
            p,
        ],
        "twice",
    );
    refused(
        &["sweep", "--axis", "power.lambda", "--output", p],
        "--axis",
    );
    refused(&["sweep", "--threads", "100000", "--output", p], "1..=1024");
    refused(&["sweep", "--threads", "0", "--output", p], "--threads");
    refused(&["sweep", "--shard", "3/3", "--output", p], "--shard");
    refused(&["sweep", "--trials", "10", "--output", p], "--trials");
    assert!(std::fs::read_dir(dir.path()).unwrap().next().is_none());
}

#[test]
fn seeds_above_two_to_the_63_sweep_and_are_stored_exactly() {
    let _serial = cli_common::hdf5_serial();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("seed.h5");
    let p = path.to_str().unwrap();
    let seed = u64::MAX;
    let seed_text = seed.to_string();
    assert_ok(&uavsec(&[
        "sweep",
        "--seed",
        &seed_text,
        "--duration-s",
        "120",
        "--scheme",
        "ANERA",
        "--quiet",
        "--output",
        p,
    ]));
    let f = hdf5::File::open(&path).unwrap();
    assert_eq!(f.attr("seed").unwrap().read_scalar::<u64>().unwrap(), seed);
}

#[test]
fn float_ranges_keep_their_stop() {
    let _serial = cli_common::hdf5_serial();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("l.h5");
    let p = path.to_str().unwrap();
    assert_ok(&uavsec(&[
        "sweep",
        "--lambda",
        "0.09:1:0.07",
        "--scheme",
        "ANERA",
        "--quiet",
        "--output",
        p,
    ]));
    let f = hdf5::File::open(&path).unwrap();
    let l = f
        .group("sweep")
        .unwrap()
        .dataset("power.lambda")
        .unwrap()
        .read_raw::<f64>()
        .unwrap();
    assert_eq!(l.len(), 14);
    assert_eq!(*l.last().unwrap(), 1.0);
    let out = uavsec(&[
        "sweep",
        "--duration-s",
        "120:120.0000001:1e-8",
        "--scheme",
        "ANERA",
        "--dry-run",
    ]);
    assert_ok(&out);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("points 11\n") && text.contains("solves 11\n"),
        "{text}"
    );
    assert!(text.contains("estimated_seconds "), "{text}");
    // A dry run touches no file, even with --output.
    let q = dir.path().join("dry.h5");
    let out = uavsec(&[
        "sweep",
        "--trials",
        "1e4",
        "--shard",
        "1/4",
        "--dry-run",
        "--output",
        q.to_str().unwrap(),
    ]);
    assert_ok(&out);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("simulated_symbols 5.000000e6\n") && text.contains("shard_points 0\n"),
        "{text}"
    );
    assert!(!q.exists());
}
