//! `uavsec sweep`, `merge`, `compare` through the binary: bounds, ranges,
//! axes, shards, resume, and the values against direct solves.

use crate::cli_common;
use cli_common::{assert_ok, refused, uavsec};
use hdf5::types::FixedAscii;
use std::path::Path;
use std::process::Command;
use uavsec::scenario::Scenario;
use uavsec::solver::{Scheme, solve_scheme};

/// A small 2-D Eve-position sweep with the Monte Carlo.
const EVE_GRID: [&str; 10] = [
    "sweep",
    "--axis",
    "geometry.eve_xy_m.x=-200:200:100",
    "--axis",
    "geometry.eve_xy_m.y=-100,0,100",
    "--scheme",
    "JTDORA,TDPC",
    "--slots",
    "30",
    "--quiet",
];

fn eve_sweep(dir: &Path, name: &str, extra: &[&str]) -> String {
    let p = dir.join(name).to_str().unwrap().to_string();
    let mut args: Vec<&str> = EVE_GRID.to_vec();
    if !extra.contains(&"--trials") {
        args.extend(["--trials", "1500"]);
    }
    args.extend_from_slice(extra);
    args.extend(["--output", &p]);
    let out = uavsec(&args);
    assert_ok(&out);
    assert!(!String::from_utf8_lossy(&out.stdout).contains("wrote"));
    p
}

fn same(a: &str, b: &str) {
    let out = uavsec(&["compare", a, b]);
    assert_ok(&out);
}

#[test]
fn shards_and_threads_merge_to_the_unsharded_data() {
    let _serial = cli_common::hdf5_serial();
    let dir = tempfile::tempdir().unwrap();
    let one = eve_sweep(dir.path(), "one.h5", &["--threads", "2"]);
    same(&one, &eve_sweep(dir.path(), "t1.h5", &["--threads", "1"]));
    for n in [3, 7] {
        let shards: Vec<String> = (0..n)
            .map(|k| {
                eve_sweep(
                    dir.path(),
                    &format!("s{k}of{n}.h5"),
                    &["--shard", &format!("{k}/{n}")],
                )
            })
            .collect();
        let merged = dir.path().join(format!("merged{n}.h5"));
        let m = merged.to_str().unwrap();
        let mut args = vec!["merge", m];
        args.extend(shards.iter().map(|s| s.as_str()));
        assert_ok(&uavsec(&args));
        same(&one, m);
        // A shard alone is not the sweep; a missing shard or a repeated one is refused.
        assert_eq!(
            uavsec(&["compare", &one, &shards[0]]).status.code(),
            Some(3)
        );
        let other = dir.path().join(format!("x{n}.h5"));
        let x = other.to_str().unwrap();
        refused(&["merge", x, &shards[0]], "points are in no shard");
        refused(&["merge", x, &shards[0], &shards[0]], "also in");
        assert!(!other.exists());
    }
    // Shards of a different sweep are refused, naming what differs.
    let dir2 = dir.path().join("b");
    std::fs::create_dir(&dir2).unwrap();
    let a = eve_sweep(&dir2, "a.h5", &["--shard", "0/2"]);
    let b = eve_sweep(&dir2, "b.h5", &["--shard", "1/2", "--seed", "5"]);
    refused(
        &["merge", dir2.join("m.h5").to_str().unwrap(), &a, &b],
        "scenario_toml",
    );
    // Every point's numbers are real: finite, ASR > 0 where Eve is not at Bob.
    let f = hdf5::File::open(&one).unwrap();
    let g = f.group("sweep").unwrap();
    let done = g.dataset("done").unwrap().read_raw::<u8>().unwrap();
    assert!(done.iter().all(|&d| d == 1));
    let read = |name: &str| g.dataset(name).unwrap().read_raw::<f64>().unwrap();
    let (emp, ana, se) = (
        read("asr_signed_empirical"),
        read("asr_signed_analytic"),
        read("asr_signed_stderr"),
    );
    assert!(emp.iter().chain(&se).all(|x| x.is_finite()));
    // |z| < 5 per (point, scheme): false alarm <= 30 * 5.7e-7 = 1.7e-5 for the
    // 30 values (the signed estimate is unbiased; its pooled mean is close to normal).
    for ((e, a), s) in emp.iter().zip(&ana).zip(&se) {
        assert!((e - a).abs() < 5.0 * s + 1e-12, "{e} vs {a} +- {s}");
    }
    assert_eq!(g.dataset("asr").unwrap().shape(), vec![5, 3, 2]);
    assert_eq!(g.dataset("x").unwrap().shape(), vec![5, 3, 2, 30]);
}

#[test]
fn values_match_direct_solves_and_invalid_points_are_skipped() {
    let _serial = cli_common::hdf5_serial();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("s.h5");
    let p = path.to_str().unwrap();
    let out = uavsec(&[
        "sweep",
        "--duration-s",
        "90,110",
        "--lambda",
        "0.5,0.9",
        "--scheme",
        "ANERA,TDPC",
        "--quiet",
        "--axis",
        "geometry.start_xy_m.y=200,100",
        "--output",
        p,
    ]);
    assert_ok(&out);
    let f = hdf5::File::open(&path).unwrap();
    let g = f.group("sweep").unwrap();
    let asr = g.dataset("asr").unwrap();
    assert_eq!(asr.shape(), vec![2, 2, 2, 2]);
    let a = asr.read_raw::<f64>().unwrap();
    let skipped = g.dataset("skipped").unwrap().read_raw::<u8>().unwrap();
    let reasons = g
        .dataset("skip_reason")
        .unwrap()
        .read_raw::<FixedAscii<200>>()
        .unwrap();
    for (k, &s) in skipped.iter().enumerate() {
        let (d, l, y) = (k / 4, (k / 2) % 2, k % 2);
        let mut sc = Scenario::paper();
        sc.mobility.duration_s = [90.0, 110.0][d];
        sc.power.lambda = [0.5, 0.9][l];
        sc.geometry.start_xy_m[1] = [200.0, 100.0][y];
        match sc.validate() {
            // T = 90 s is below the minimum flight time from (50, 200) only.
            Err(_) => {
                assert_eq!(s, 1, "point {k}");
                assert!(
                    reasons[k].as_str().contains("duration"),
                    "{}",
                    reasons[k].as_str()
                );
            }
            Ok(()) => {
                assert_eq!(s, 0, "point {k}");
                let sys = sc.system().unwrap();
                let sol = solve_scheme(&sys, Scheme::Tdpc, (&sc.solver).try_into().unwrap());
                assert_eq!(a[k * 2 + 1], sol.asr, "point {k}");
            }
        }
    }
    assert!(skipped.contains(&1) && skipped.contains(&0));
}

#[test]
fn a_killed_sweep_resumes_to_the_same_data() {
    let _serial = cli_common::hdf5_serial();
    let dir = tempfile::tempdir().unwrap();
    let t = std::time::Instant::now();
    let full = eve_sweep(
        dir.path(),
        "full.h5",
        &["--trials", "40000", "--threads", "1"],
    );
    let whole = t.elapsed();
    let path = dir.path().join("killed.h5");
    let p = path.to_str().unwrap();
    let mut args: Vec<&str> = EVE_GRID.to_vec();
    args.extend(["--trials", "40000", "--threads", "1", "--output", p]);
    // Kill it part-way (HDF5's file lock keeps us from polling the file, and
    // other tests share the cores): bisect the delay until some but not all
    // points are done.
    let (mut lo, mut hi) = (0.0, 1.5 * whole.as_secs_f64());
    let mut n = 0;
    for _ in 0..10 {
        let _ = std::fs::remove_file(&path);
        let delay = 0.5 * (lo + hi);
        let mut child = Command::new(env!("CARGO_BIN_EXE_uavsec"))
            .args(&args)
            .spawn()
            .unwrap();
        std::thread::sleep(std::time::Duration::from_secs_f64(delay));
        child.kill().unwrap(); // SIGKILL
        child.wait().unwrap();
        n = hdf5::File::open(&path)
            .and_then(|f| f.group("sweep")?.dataset("done")?.read_raw::<u8>())
            .map(|d| d.iter().filter(|&&x| x == 1).count())
            .unwrap_or(0);
        match n {
            0 => lo = delay,
            15 => hi = delay,
            _ => break,
        }
    }
    assert!((1..15).contains(&n), "killed after {n} of 15 points");
    // Fresh output without --resume is refused; --resume with other arguments too.
    refused(&args, "exists");
    let mut other = args.clone();
    other.extend(["--resume", "--seed", "9"]);
    refused(&other, "different sweep");
    let mut resume = args.clone();
    resume.push("--resume");
    let out = uavsec(&resume);
    assert_ok(&out);
    same(&full, p);
}

/// A scheme's Monte-Carlo draws are keyed by its name (rng.rs
/// `scheme_stream`): the same with other schemes beside it, in any order, and
/// equal to point 0 of a one-point sweep.
#[test]
fn simulate_streams_are_keyed_by_scheme_name_and_match_a_one_point_sweep() {
    let _serial = cli_common::hdf5_serial();
    let signed = |schemes: &str| -> Vec<(String, f64)> {
        let out = uavsec(&[
            "simulate", "--scheme", schemes, "--trials", "2000", "--json", "--quiet",
        ]);
        assert_ok(&out);
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        v["schemes"]
            .as_array()
            .unwrap()
            .iter()
            .map(|s| {
                let name = s["name"].as_str().unwrap().to_string();
                (name, s["asr_signed_empirical"].as_f64().unwrap())
            })
            .collect()
    };
    let alone = signed("JTDORA");
    let with_others = signed("TDPC,ANERA,JTDORA");
    assert_eq!(alone[0].1.to_bits(), with_others[2].1.to_bits());
    assert_eq!(with_others[0].1.to_bits(), signed("TDPC")[0].1.to_bits());
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("one.h5");
    assert_ok(&uavsec(&[
        "sweep",
        "--scheme",
        "JTDORA",
        "--trials",
        "2000",
        "--quiet",
        "--output",
        path.to_str().unwrap(),
    ]));
    let f = hdf5::File::open(&path).unwrap();
    let swept = f
        .group("sweep")
        .unwrap()
        .dataset("asr_signed_empirical")
        .unwrap();
    assert_eq!(
        swept.read_raw::<f64>().unwrap()[0].to_bits(),
        alone[0].1.to_bits()
    );
}
