//! Issue-10 flags on the command line: bad values exit 2 naming the flag and
//! the field before any computation; good ones say in the output that the
//! simulated world differs from the designed one.

use crate::cli_common;
use cli_common::{assert_ok, uavsec};

#[test]
fn bad_impairments_exit_2_naming_the_field() {
    let _serial = cli_common::hdf5_serial();
    for (args, needles) in [
        (
            vec!["--an-residual-db", "1"],
            vec!["--an-residual-db", "bob.an_residual_db"],
        ),
        (
            vec!["--an-residual-db", "nan"],
            vec!["--an-residual-db", "bob.an_residual_db"],
        ),
        (
            vec!["--eve-true-xy-m", "0,0.5"],
            vec!["--eve-true-xy-m", "geometry.eve_true_xy_m"],
        ),
        (vec!["--eve-true-xy-m", "1"], vec!["--eve-true-xy-m", "X,Y"]),
        (
            vec!["--eve-true-xy-m", "1,inf"],
            vec!["--eve-true-xy-m", "geometry.eve_true_xy_m"],
        ),
    ] {
        cli_common::simulate_and_validate_refuse(&args, &needles);
    }
}

#[test]
fn impaired_runs_name_the_impairments_and_report_the_design() {
    let _serial = cli_common::hdf5_serial();
    let args = [
        "simulate",
        "--trials",
        "3000",
        "--quiet",
        "--an-residual-db",
        "-30",
        "--eve-true-xy-m",
        "80,20",
    ];
    let out = uavsec(&args);
    assert_eq!(out.status.code(), Some(0));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("simulated world differs from the designed one"),
        "{text}"
    );
    assert!(text.contains("AN residual at Bob -30 dB"), "{text}");
    assert!(text.contains("designed ASR"), "{text}");
    let mut j = args.to_vec();
    j.push("--json");
    let out = uavsec(&j);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(v["design_note"].as_str().unwrap().contains("ideal model"));
    let s = &v["schemes"][0];
    let (ideal, ana) = (
        s["asr_ideal"].as_f64().unwrap(),
        s["asr_analytic"].as_f64().unwrap(),
    );
    assert!(ideal > ana, "{ideal} vs {ana}");
    assert!(s["asr_empirical"].as_f64().is_some() && s["asr_empirical_stderr"].as_f64().is_some());
}

#[test]
fn the_hdf5_file_carries_the_impairments_and_the_design() {
    let _serial = cli_common::hdf5_serial();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("imp.h5");
    let p = path.to_str().unwrap();
    let out = uavsec(&[
        "simulate",
        "--trials",
        "3000",
        "--quiet",
        "--an-residual-db",
        "-20",
        "--eve-true-xy-m",
        "80,20",
        "--output",
        p,
    ]);
    assert_ok(&out);
    let f = hdf5::File::open(&path).unwrap();
    let mc = f.group("schemes/JTDORA/montecarlo").unwrap();
    let s = |n: &str| -> String {
        mc.attr(n)
            .unwrap()
            .read_scalar::<hdf5::types::VarLenUnicode>()
            .unwrap()
            .to_string()
    };
    let x = |n: &str| -> f64 { mc.attr(n).unwrap().read_scalar::<f64>().unwrap() };
    assert!(s("impairments").contains("AN residual at Bob -20 dB"));
    assert!(s("design_note").contains("ideal model"));
    assert!((x("an_residual") - 0.01).abs() < 1e-15);
    assert_eq!((x("eve_true_x_m"), x("eve_true_y_m")), (80.0, 20.0));
    assert!(x("asr_ideal") > x("asr_analytic"));
    let ideal = mc.dataset("rsec_ideal").unwrap().read_raw::<f64>().unwrap();
    assert_eq!(ideal.len(), 100);
}
