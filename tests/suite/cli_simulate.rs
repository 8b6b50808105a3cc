//! `simulate` and `validate` end to end: the verdict on Table 1, the CI of the
//! empirical ASR, thread-count determinism, bad `--trials`, and the
//! `--schedule` round trip through an HDF5 file from `solve`.

use crate::cli_common;
use cli_common::{assert_ok, json_of, uavsec};
use serde_json::Value;

/// The JSON without the fields that measure time.
fn without_timing(mut v: Value) -> Value {
    for s in v["schemes"].as_array_mut().unwrap() {
        s.as_object_mut().unwrap().remove("symbols_per_second");
    }
    v
}

#[test]
fn validate_passes_on_jtdora_and_anera_of_table_one() {
    let _serial = cli_common::hdf5_serial();
    let out = uavsec(&[
        "validate",
        "--trials",
        "1e5",
        "--scheme",
        "JTDORA,ANERA",
        "--json",
        "--quiet",
    ]);
    // False alarm: P(a correct closed form fails) <= 1e-3 per run, as the JSON states.
    let v = json_of(&out);
    assert_eq!(v["pass"], true, "{v}");
    assert_eq!(
        v["decision_rule"]["family_false_alarm_probability"].as_f64(),
        Some(1e-3)
    );
    for s in v["schemes"].as_array().unwrap() {
        let val = &s["validation"];
        let rule = &val["rule"];
        assert!(
            rule["family_alpha"].as_f64().unwrap() <= 5e-4,
            "split over 2 schemes"
        );
        assert!(val["min_p_value"].as_f64().unwrap() >= rule["per_test_alpha"].as_f64().unwrap());
    }
    // The table form names the worst slot and the verdict.
    let out = uavsec(&[
        "validate", "--trials", "2e4", "--scheme", "ANERA", "--quiet",
    ]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("worst |z|") && text.contains("verdict:"),
        "{text}"
    );
}

#[test]
fn empirical_signed_asr_within_five_standard_errors() {
    let _serial = cli_common::hdf5_serial();
    let v = json_of(&uavsec(&[
        "simulate",
        "--trials",
        "1e5",
        "--scheme",
        "JTDORA,ANERA",
        "--json",
        "--quiet",
    ]));
    assert_eq!(v["trials"], 100_000);
    for s in v["schemes"].as_array().unwrap() {
        let (a, e, se) = (
            s["asr_signed_analytic"].as_f64().unwrap(),
            s["asr_signed_empirical"].as_f64().unwrap(),
            s["asr_empirical_stderr"].as_f64().unwrap(),
        );
        assert!(se > 0.0 && se < 0.01 * a, "{s}");
        // False alarm: |z| >= 5 has probability 5.7e-7 for a normal z (per check).
        assert!(
            (e - a).abs() < 5.0 * se,
            "{}: {e} vs {a} +- {se}",
            s["name"]
        );
        let (ja, je, jse) = (
            s["asr_joint_eve_signed_analytic"].as_f64().unwrap(),
            s["asr_joint_eve_signed_empirical"].as_f64().unwrap(),
            s["asr_joint_eve_stderr"].as_f64().unwrap(),
        );
        assert!(
            s["asr_joint_eve_analytic"].as_f64().unwrap() <= s["asr_analytic"].as_f64().unwrap(),
            "the joint Eve cannot do worse than the paper's"
        );
        // False alarm: as above, 5.7e-7.
        assert!((je - ja).abs() < 5.0 * jse, "{je} vs {ja} +- {jse}");
    }
}

#[test]
fn results_do_not_depend_on_threads_and_follow_the_seed() {
    let _serial = cli_common::hdf5_serial();
    let run = |threads: &str, seed: &str| {
        without_timing(json_of(&uavsec(&[
            "simulate",
            "--trials",
            "3e4",
            "--scheme",
            "ANERA,TDPC",
            "--threads",
            threads,
            "--seed",
            seed,
            "--json",
            "--quiet",
        ])))
    };
    let one = run("1", "7");
    assert_eq!(one, run("2", "7"));
    assert_eq!(one, run("4", "7"));
    assert_ne!(one, run("2", "8"));
    assert_eq!(one["seed"], 7);
}

#[test]
fn bad_trials_and_options_exit_2() {
    let _serial = cli_common::hdf5_serial();
    for bad in [
        "0", "-5", "1.5", "1e-3", "abc", "1e13", "1e+13", "+5", "2.5e+0",
    ] {
        let out = uavsec(&["simulate", "--trials", bad, "--quiet"]);
        assert_eq!(out.status.code(), Some(2), "--trials {bad}");
        assert!(out.stdout.is_empty());
        assert!(
            String::from_utf8_lossy(&out.stderr).contains("--trials"),
            "{bad}"
        );
    }
    for (args, field) in [
        (vec!["simulate", "--trials", "10", "--quiet"], "--trials"),
        (vec!["simulate", "--batches", "1", "--quiet"], "--batches"),
        (vec!["simulate", "--threads", "0", "--quiet"], "--threads"),
        (
            vec!["simulate", "--threads", "100000", "--quiet"],
            "1..=1024",
        ),
        (vec!["validate", "--threads", "1025"], "--threads"),
        (vec!["simulate", "--scheme", "FOO", "--quiet"], "--scheme"),
        (
            vec!["simulate", "--modulation", "bpsk", "--quiet"],
            "--modulation",
        ),
        (vec!["validate", "--trials", "0"], "--trials"),
        (
            vec!["simulate", "--schedule", "/nonexistent.h5", "--quiet"],
            "--schedule",
        ),
    ] {
        let out = uavsec(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        assert!(
            String::from_utf8_lossy(&out.stderr).contains(field),
            "{args:?}"
        );
    }
}

#[test]
fn schedule_round_trip_through_hdf5() {
    let _serial = cli_common::hdf5_serial();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("solve.h5");
    let p = path.to_str().unwrap();
    let out = uavsec(&["solve", "--duration-s", "110", "--output", p]);
    assert_eq!(out.status.code(), Some(0));
    let common = [
        "--duration-s",
        "110",
        "--trials",
        "2e4",
        "--scheme",
        "JTDORA,TDPC",
        "--json",
        "--quiet",
    ];
    let direct = without_timing(json_of(&uavsec(&[&["simulate"][..], &common[..]].concat())));
    let from_file = without_timing(json_of(&uavsec(
        &[&["simulate", "--schedule", p][..], &common[..]].concat(),
    )));
    assert_eq!(direct, from_file);
    // The file's schedules belong to T = 110 s: another T is named, not "C1 violated".
    let out = uavsec(&[
        "simulate",
        "--schedule",
        p,
        "--duration-s",
        "100",
        "--quiet",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--duration-s (mobility.duration_s)"));
    let out = uavsec(&[
        "simulate",
        "--schedule",
        p,
        "--duration-s",
        "110",
        "--slots",
        "50",
        "--quiet",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("slots"));
    // simulate --output keeps the Monte Carlo beside the schedule.
    let run = dir.path().join("run.h5");
    let out = uavsec(&[
        "simulate",
        "--trials",
        "2e4",
        "--scheme",
        "ANERA",
        "--quiet",
        "--output",
        run.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(0));
    let f = hdf5::File::open(&run).unwrap();
    let mc = f.group("schemes/ANERA/montecarlo").unwrap();
    let n = mc
        .dataset("rsec_empirical")
        .unwrap()
        .read_raw::<f64>()
        .unwrap();
    assert_eq!(n.len(), 100);
    assert!(n.iter().all(|x| x.is_finite()));
    assert_eq!(
        mc.attr("trials").unwrap().read_scalar::<u64>().unwrap(),
        20_000
    );
    assert!(f.group("joint_eve_vs_eta").is_ok());
    assert!(
        mc.dataset("ber_b_empirical").is_err(),
        "no BER with Gaussian symbols"
    );
}

#[test]
fn finite_alphabets_report_ber_and_mi() {
    let _serial = cli_common::hdf5_serial();
    for m in ["qpsk", "16qam"] {
        let out = uavsec(&[
            "simulate",
            "--trials",
            "2e4",
            "--scheme",
            "ANERA",
            "--modulation",
            m,
            "--quiet",
        ]);
        assert_ok(&out);
        let text = String::from_utf8_lossy(&out.stdout);
        assert!(
            text.contains("BER Bob") && text.contains("R_sec(MI)"),
            "{text}"
        );
        let v = json_of(&uavsec(&[
            "simulate",
            "--trials",
            "2e4",
            "--scheme",
            "ANERA",
            "--modulation",
            m,
            "--per-slot",
            "--json",
            "--quiet",
        ]));
        let s = &v["schemes"][0];
        // The finite-alphabet secrecy rate cannot exceed the Gaussian-input closed form by much.
        let mi = s["asr_mi"].as_f64().unwrap();
        assert!(
            mi > 0.0 && mi < s["asr_analytic"].as_f64().unwrap() * 1.05,
            "{mi}"
        );
        for slot in s["per_slot"].as_array().unwrap() {
            let (e, t) = (
                slot["ber_b_empirical"].as_f64().unwrap(),
                slot["ber_b_analytic"].as_f64().unwrap(),
            );
            assert!((0.0..=0.5).contains(&e) && (0.0..=0.5).contains(&t));
        }
    }
    // Gaussian symbols have no BER table.
    let out = uavsec(&[
        "simulate", "--trials", "2e4", "--scheme", "ANERA", "--quiet",
    ]);
    assert!(!String::from_utf8_lossy(&out.stdout).contains("BER Bob"));
}

#[test]
fn trials_with_a_signed_exponent_are_accepted() {
    let _serial = cli_common::hdf5_serial();
    let v = json_of(&uavsec(&[
        "simulate", "--trials", "1e+3", "--scheme", "ANERA", "--json", "--quiet",
    ]));
    assert_eq!(v["trials"], 1000);
}

#[test]
fn tdpc_at_the_minimum_time_has_an_unbiased_signed_rate() {
    let _serial = cli_common::hdf5_serial();
    // T = T_min = 400 N / ((N + 1) V): TDPC's secrecy rate is 0 in (almost) every slot,
    // where clipping at 0 biased the empirical ASR upward. The signed mean is unbiased:
    // |z| >= 5 has probability 5.7e-7 for a normal z (per check).
    let t_min = format!("{}", 400.0 * 100.0 / (101.0 * 4.0));
    let v = json_of(&uavsec(&[
        "simulate",
        "--duration-s",
        &t_min,
        "--trials",
        "1e5",
        "--scheme",
        "TDPC",
        "--json",
        "--quiet",
        "--per-slot",
    ]));
    let s = &v["schemes"][0];
    let (a, e, se) = (
        s["asr_signed_analytic"].as_f64().unwrap(),
        s["asr_signed_empirical"].as_f64().unwrap(),
        s["asr_empirical_stderr"].as_f64().unwrap(),
    );
    assert!(s["asr_analytic"].as_f64().unwrap() < 1e-4);
    assert!((e - a).abs() < 5.0 * se, "{e} vs {a} +- {se}");
    assert!(s["asr_z"].as_f64().unwrap().abs() < 5.0);
    // No negative SINR estimate of a silent slot reaches the output.
    for slot in s["per_slot"].as_array().unwrap() {
        if slot["silent_bob"] == true {
            assert_eq!(slot["gamma_b_empirical"].as_f64(), Some(0.0));
        }
        if slot["silent_eve"] == true {
            assert_eq!(slot["gamma_e_empirical"].as_f64(), Some(0.0));
        }
    }
}

#[test]
fn finite_alphabets_print_no_joint_eve_estimate() {
    let _serial = cli_common::hdf5_serial();
    let v = json_of(&uavsec(&[
        "simulate",
        "--trials",
        "2e4",
        "--scheme",
        "ANERA",
        "--modulation",
        "qpsk",
        "--json",
        "--quiet",
    ]));
    let s = &v["schemes"][0];
    assert!(s["asr_joint_eve_analytic"].as_f64().is_some());
    assert!(s["asr_joint_eve_empirical"].is_null(), "{s}");
    assert!(s["asr_joint_eve_signed_empirical"].is_null(), "{s}");
}
