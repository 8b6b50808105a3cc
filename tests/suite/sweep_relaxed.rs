//! `uavsec sweep` over the optional (issue-10) fields through the binary:
//! out-of-range values refused before any work, `inf`/`-inf` in lists, and a
//! cached mismatch sweep split in 3 shards merging to the unsharded data.

use crate::cli_common;
use cli_common::{assert_ok, uavsec};

#[test]
fn out_of_range_optional_axes_are_refused_naming_the_field() {
    let _serial = cli_common::hdf5_serial();
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("x.h5");
    let o = out.to_str().unwrap();
    for (axis, field) in [
        ("bob.an_residual_db=-inf,1", "bob.an_residual_db"),
        ("bob.an_residual_db=inf", "bob.an_residual_db"),
        ("bob.an_residual_db=nan", "bob.an_residual_db"),
        ("geometry.eve_true_xy_m.x=2e5", "geometry.eve_true_xy_m"),
        // Eve's true position on Bob: (0, eve_xy_m.y = 0).
        ("geometry.eve_true_xy_m.x=0", "geometry.eve_true_xy_m"),
        ("geometry.eve_true_xy_m.z=0", "geometry.eve_true_xy_m.z"),
        ("power.lambda=-inf", "power.lambda"),
    ] {
        let r = uavsec(&["sweep", "--axis", axis, "--quiet", "--output", o]);
        let err = String::from_utf8_lossy(&r.stderr);
        assert_eq!(r.status.code(), Some(2), "{axis}: {err}");
        assert!(err.contains(field), "{axis}: {err}");
        assert!(!out.exists(), "{axis}");
    }
    // A value that conflicts with the base scenario at every point is refused too.
    let worst = dir.path().join("worst.toml");
    std::fs::write(
        &worst,
        "[geometry]\neve_at_worst_point = true\neve_uncertainty_m = 10\n",
    )
    .unwrap();
    let r = uavsec(&[
        "sweep",
        worst.to_str().unwrap(),
        "--axis",
        "geometry.eve_true_xy_m.x=80,90",
        "--axis",
        "power.lambda=0.4,0.6",
        "--quiet",
        "--output",
        o,
    ]);
    let err = String::from_utf8_lossy(&r.stderr);
    assert_eq!(r.status.code(), Some(2), "{err}");
    assert!(
        err.contains("geometry.eve_at_worst_point")
            && err.contains("--axis geometry.eve_true_xy_m.x"),
        "{err}"
    );
    assert!(!out.exists());
}

#[test]
fn a_cached_mismatch_sweep_in_three_shards_merges_to_the_unsharded_data() {
    let _serial = cli_common::hdf5_serial();
    let dir = tempfile::tempdir().unwrap();
    let path = |n: &str| dir.path().join(n).to_str().unwrap().to_string();
    let args = |out: &str, extra: &[&str]| {
        let mut a: Vec<String> = [
            "sweep",
            "--axis",
            "bob.an_residual_db=-inf,-40:0:20",
            "--axis",
            "geometry.eve_true_xy_m.y=-30,0",
            "--lambda",
            "0.5,0.8",
            "--scheme",
            "JTDORA,TDPC",
            "--slots",
            "20",
            "--trials",
            "600",
            "--quiet",
            "--output",
            out,
        ]
        .map(String::from)
        .to_vec();
        a.extend(extra.iter().map(|s| s.to_string()));
        a
    };
    let run =
        |a: Vec<String>| assert_ok(&uavsec(&a.iter().map(|s| s.as_str()).collect::<Vec<_>>()));
    let one = path("one.h5");
    run(args(&one, &[]));
    let shards: Vec<String> = (0..3).map(|k| path(&format!("s{k}.h5"))).collect();
    for (k, s) in shards.iter().enumerate() {
        run(args(s, &["--shard", &format!("{k}/3"), "--threads", "1"]));
    }
    let merged = path("m.h5");
    let mut m = vec!["merge", merged.as_str()];
    m.extend(shards.iter().map(|s| s.as_str()));
    assert_ok(&uavsec(&m));
    assert_ok(&uavsec(&["compare", &one, &merged]));
    // The residual axis keeps its -inf; at -inf with Eve where designed,
    // asr_analytic = asr_ideal = asr; a 0 dB residual costs JTDORA, not TDPC.
    let f = hdf5::File::open(&one).unwrap();
    let g = f.group("sweep").unwrap();
    let res = g.dataset("bob.an_residual_db").unwrap();
    assert_eq!(
        res.read_raw::<f64>().unwrap(),
        vec![f64::NEG_INFINITY, -40.0, -20.0, 0.0]
    );
    let read = |n: &str| g.dataset(n).unwrap().read_raw::<f64>().unwrap();
    let (asr, ideal, ana) = (read("asr"), read("asr_ideal"), read("asr_analytic"));
    assert_eq!(asr, ideal);
    // Layout [lambda 2 (the shorthand comes first), residual 4, y 2, scheme 2]: y = 0 is index 1.
    let at = |r: usize, l: usize, y: usize, s: usize| ((l * 4 + r) * 2 + y) * 2 + s;
    for l in 0..2 {
        assert_eq!(ana[at(0, l, 1, 0)], asr[at(0, l, 1, 0)]);
        assert!(ana[at(3, l, 1, 0)] < ana[at(0, l, 1, 0)] - 1e-3);
        assert_eq!(ana[at(3, l, 1, 1)], ana[at(0, l, 1, 1)]);
    }
}

#[test]
fn files_of_another_layout_version_are_refused() {
    let _serial = cli_common::hdf5_serial();
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("old.h5");
    let old = p.to_str().unwrap();
    assert_ok(&uavsec(&[
        "sweep", "--lambda", "0.5", "--slots", "10", "--quiet", "--output", old,
    ]));
    {
        let f = hdf5::File::open_rw(old).unwrap();
        let a = f.group("sweep").unwrap().attr("layout_version").unwrap();
        a.write_scalar(&2u64).unwrap();
    }
    let m = dir.path().join("m.h5");
    for args in [
        vec!["merge", m.to_str().unwrap(), old],
        vec!["compare", old, old],
        vec![
            "sweep", "--lambda", "0.5", "--slots", "10", "--quiet", "--resume", "--output", old,
        ],
    ] {
        let r = uavsec(&args);
        let err = String::from_utf8_lossy(&r.stderr);
        assert_eq!(r.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains("layout_version 2"), "{args:?}: {err}");
    }
    assert!(!m.exists());
}
