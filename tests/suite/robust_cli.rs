//! `solve` with Eve's uncertainty disk: the JSON and HDF5 carry `asr`,
//! `eve_model` and `asr_worst_case`; a bad radius exits 2 before computing
//! and touches no file.

use crate::cli_common;
use cli_common::{assert_ok, json, uavsec};

#[test]
fn solve_reports_the_worst_case_next_to_the_design_asr() {
    let _serial = cli_common::hdf5_serial();
    let v = json(&[
        "solve",
        "--scheme",
        "JTDORA,RJTDORA",
        "--eve-uncertainty-m",
        "25",
        "--json",
    ]);
    assert_eq!(v["eve_uncertainty_m"], 25.0);
    let s = v["schemes"].as_array().unwrap();
    let (jt, rj) = (&s[0], &s[1]);
    assert_eq!(
        (jt["name"].as_str(), rj["name"].as_str()),
        (Some("JTDORA"), Some("RJTDORA"))
    );
    assert_eq!(jt["eve_model"], "nominal");
    assert_eq!(rj["eve_model"], "worst-case-disk");
    let f = |x: &serde_json::Value, k: &str| x[k].as_f64().unwrap_or_else(|| panic!("{k}"));
    assert_eq!(f(jt, "asr"), f(jt, "asr_ideal"));
    assert_eq!(f(rj, "asr"), f(rj, "asr_worst_case"));
    assert!(f(rj, "asr_worst_case") > f(jt, "asr_worst_case"));
    assert!(f(jt, "asr_worst_case") < f(jt, "asr"));
    // r = 0: the worst case is the nominal ASR, and the key is absent.
    let v0 = json(&["solve", "--scheme", "RJTDORA", "--json"]);
    let r0 = &v0["schemes"][0];
    assert!(r0.get("asr_worst_case").is_none());
    assert_eq!(f(r0, "asr"), f(r0, "asr_ideal"));
}

#[test]
fn a_bad_radius_exits_2_before_computing_and_writes_nothing() {
    let _serial = cli_common::hdf5_serial();
    let dir = tempfile::tempdir().unwrap();
    let o = dir.path().join("o.h5");
    let o = o.to_str().unwrap();
    for bad in ["-1", "nan", "inf", "2e6"] {
        let out = uavsec(&["solve", "--eve-uncertainty-m", bad, "--output", o]);
        assert_eq!(out.status.code(), Some(2), "{bad}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            err.contains("--eve-uncertainty-m") && err.contains("geometry.eve_uncertainty_m"),
            "{err}"
        );
        assert!(!std::path::Path::new(o).exists());
    }
    let toml = dir.path().join("s.toml");
    std::fs::write(&toml, "[geometry]\neve_uncertainty_m = -5.0\n").unwrap();
    let out = uavsec(&["solve", toml.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("allowed: [0, 1000000] m"));
}

#[test]
fn the_hdf5_output_names_the_eve_model_and_the_worst_case() {
    let _serial = cli_common::hdf5_serial();
    let dir = tempfile::tempdir().unwrap();
    let o = dir.path().join("o.h5");
    let args = [
        "solve",
        "--scheme",
        "RJTDORA,TDPC",
        "--eve-uncertainty-m",
        "10",
        "--output",
    ];
    let out = uavsec(&[&args[..], &[o.to_str().unwrap()]].concat());
    assert_ok(&out);
    let f = hdf5::File::open(&o).unwrap();
    let g = f.group("schemes/RJTDORA").unwrap();
    let attr = |g: &hdf5::Group, k: &str| g.attr(k).unwrap().read_scalar::<f64>().unwrap();
    assert_eq!(attr(&g, "asr"), attr(&g, "asr_worst_case"));
    assert_eq!(attr(&g, "eve_uncertainty_m"), 10.0);
    let t = f.group("schemes/TDPC").unwrap();
    assert_eq!(attr(&t, "asr"), attr(&t, "asr_ideal"));
    assert!(attr(&t, "asr_worst_case") < attr(&t, "asr"));
}

#[test]
fn a_sweep_over_the_radius_records_the_worst_case() {
    let _serial = cli_common::hdf5_serial();
    let dir = tempfile::tempdir().unwrap();
    let o = dir.path().join("s.h5");
    let out = uavsec(&[
        "sweep",
        "--axis",
        "geometry.eve_uncertainty_m=0,25",
        "--scheme",
        "JTDORA,RJTDORA",
        "--slots",
        "20",
        "--quiet",
        "--output",
        o.to_str().unwrap(),
    ]);
    assert_ok(&out);
    let f = hdf5::File::open(&o).unwrap();
    let g = f.group("sweep").unwrap();
    let read = |k: &str| g.dataset(k).unwrap().read_raw::<f64>().unwrap();
    let (asr, wc) = (read("asr"), read("asr_worst_case"));
    assert_eq!(g.dataset("asr_worst_case").unwrap().shape(), vec![2, 2]);
    // [r, scheme]: at r = 0 both equal JTDORA's ASR; at r = 25 RJTDORA's asr
    // is its worst case and beats JTDORA's worst case.
    assert_eq!(wc[0], asr[0]);
    assert_eq!(wc[1], asr[1]);
    assert_eq!(asr[0].to_bits(), asr[1].to_bits());
    assert_eq!(wc[3], asr[3]);
    assert!(wc[3] > wc[2] && wc[2] < asr[2]);
    // The same numbers as `solve`.
    let v = json(&[
        "solve",
        "--scheme",
        "JTDORA,RJTDORA",
        "--slots",
        "20",
        "--eve-uncertainty-m",
        "25",
        "--json",
    ]);
    assert_eq!(v["schemes"][0]["asr_worst_case"].as_f64(), Some(wc[2]));
    assert_eq!(v["schemes"][1]["asr_worst_case"].as_f64(), Some(wc[3]));
}

#[test]
fn simulate_reports_the_worst_case_for_every_scheme_in_json_table_and_hdf5() {
    let _serial = cli_common::hdf5_serial();
    let dir = tempfile::tempdir().unwrap();
    let o = dir.path().join("m.h5");
    let common = [
        "--scheme",
        "JTDORA,RJTDORA,TDPC",
        "--slots",
        "20",
        "--trials",
        "600",
        "--batches",
        "10",
        "--quiet",
    ];
    let solve = json(
        &[
            &["solve", "--eve-uncertainty-m", "25", "--json"][..],
            &common[..4],
        ]
        .concat(),
    );
    let sim = json(
        &[
            &["simulate", "--eve-uncertainty-m", "25", "--json"][..],
            &common[..],
        ]
        .concat(),
    );
    for k in 0..3 {
        let (a, b) = (&solve["schemes"][k], &sim["schemes"][k]);
        assert_eq!(a["name"], b["name"]);
        assert_eq!(b["asr_worst_case"].as_f64(), a["asr_worst_case"].as_f64());
        assert!(b["asr_worst_case"].as_f64().is_some(), "{b}");
    }
    // r = 0: no worst case.
    let sim0 = json(&[&["simulate", "--json"][..], &common[..]].concat());
    assert!(sim0["schemes"][0].get("asr_worst_case").is_none());
    // The table names it; HDF5 stores it as an attribute of montecarlo.
    let out = uavsec(
        &[
            &["simulate", "--eve-uncertainty-m", "25", "--output"][..],
            &[o.to_str().unwrap()],
            &common[..],
        ]
        .concat(),
    );
    assert_ok(&out);
    let table = String::from_utf8_lossy(&out.stdout);
    assert!(table.contains("worst-case ASR (cf)"), "{table}");
    let f = hdf5::File::open(&o).unwrap();
    for (k, s) in ["JTDORA", "RJTDORA", "TDPC"].iter().enumerate() {
        let g = f.group(&format!("schemes/{s}/montecarlo")).unwrap();
        let radius = g
            .attr("eve_uncertainty_m")
            .unwrap()
            .read_scalar::<f64>()
            .unwrap();
        let worst = g
            .attr("eve_at_worst_point")
            .unwrap()
            .read_scalar::<u64>()
            .unwrap();
        assert_eq!((radius, worst), (25.0, 0));
        let v = g
            .attr("asr_worst_case")
            .unwrap()
            .read_scalar::<f64>()
            .unwrap();
        assert_eq!(Some(v), sim["schemes"][k]["asr_worst_case"].as_f64());
    }
}

#[test]
fn the_worst_point_option_matches_the_worst_case_and_excludes_a_true_position() {
    let _serial = cli_common::hdf5_serial();
    let common = [
        "--scheme",
        "RJTDORA",
        "--slots",
        "20",
        "--trials",
        "2000",
        "--batches",
        "10",
        "--quiet",
    ];
    let v = json(
        &[
            &[
                "simulate",
                "--eve-uncertainty-m",
                "50",
                "--eve-at-worst-point",
                "--json",
            ][..],
            &common[..],
        ]
        .concat(),
    );
    let s = &v["schemes"][0];
    let f = |k: &str| s[k].as_f64().unwrap_or_else(|| panic!("{k}"));
    assert!(
        (f("asr_analytic") - f("asr_worst_case")).abs() < 1e-12,
        "{s}"
    );
    let out = uavsec(
        &[
            &[
                "validate",
                "--eve-uncertainty-m",
                "50",
                "--eve-at-worst-point",
            ][..],
            &common[..],
        ]
        .concat(),
    );
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stdout)
    );
    let out = uavsec(
        &[
            &[
                "simulate",
                "--eve-at-worst-point",
                "--eve-true-xy-m",
                "80,20",
            ][..],
            &common[..],
        ]
        .concat(),
    );
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("--eve-at-worst-point") && err.contains("geometry.eve_true_xy_m"),
        "{err}"
    );
}

#[test]
fn a_worst_point_at_bob_exits_2_naming_the_option() {
    let _serial = cli_common::hdf5_serial();
    // r = 100 m around Eve at (100, 0) reaches Bob at (0, 0), and RJTDORA flies over him.
    let dir = tempfile::tempdir().unwrap();
    let o = dir.path().join("w.h5");
    let out = uavsec(&[
        "simulate",
        "--scheme",
        "RJTDORA",
        "--eve-uncertainty-m",
        "100",
        "--eve-at-worst-point",
        "--trials",
        "300",
        "--batches",
        "10",
        "--quiet",
        "--output",
        o.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("geometry.eve_at_worst_point") && err.contains(">= 1 m"),
        "{err}"
    );
    assert!(!o.exists());
}

#[test]
fn a_sweep_over_the_radius_simulates_each_point_at_its_own_worst_point() {
    let _serial = cli_common::hdf5_serial();
    let dir = tempfile::tempdir().unwrap();
    let (toml, o) = (dir.path().join("w.toml"), dir.path().join("w.h5"));
    std::fs::write(&toml, "[geometry]\neve_at_worst_point = true\n").unwrap();
    let out = uavsec(&[
        "sweep",
        toml.to_str().unwrap(),
        "--axis",
        "geometry.eve_uncertainty_m=0,25",
        "--scheme",
        "RJTDORA",
        "--slots",
        "20",
        "--trials",
        "600",
        "--quiet",
        "--output",
        o.to_str().unwrap(),
    ]);
    assert_ok(&out);
    let f = hdf5::File::open(&o).unwrap();
    let g = f.group("sweep").unwrap();
    let read = |k: &str| g.dataset(k).unwrap().read_raw::<f64>().unwrap();
    let (wc, signed) = (read("asr_worst_case"), read("asr_signed_analytic"));
    // The point's radius reaches the simulation: the closed form simulated is the worst case.
    for k in 0..2 {
        assert!((wc[k] - signed[k]).abs() < 1e-12, "{wc:?} {signed:?}");
    }
    assert!(wc[1] < wc[0]);
}
