//! `simulate --code nr-ldpc` (docs/coded-sim.md): bad inputs exit 2 naming
//! the field before any work, and a small coded run reports per scheme and
//! slot the MCS, Bob's BLER with its Wilson interval and the Eves' BER.

use crate::cli_common::{json, refused};

#[test]
fn bad_coded_inputs_exit_2_naming_the_field() {
    let base = [
        "simulate", "--trials", "300", "--quiet", "--eve", "baseline",
    ];
    let cases: &[(&[&str], &[&str])] = &[
        (
            &[
                "--code",
                "nr-ldpc",
                "--blocklength",
                "256",
                "--modulation",
                "gaussian",
            ],
            &["--modulation", "--code"],
        ),
        (
            &["--code", "nr-ldpc"],
            &["--code (coding.code)", "fbl.blocklength"],
        ),
        (
            &[
                "--code",
                "nr-ldpc",
                "--blocklength",
                "256",
                "--code-backoff-db",
                "nan",
            ],
            &["--code-backoff-db (coding.backoff_db)"],
        ),
        (
            &[
                "--code",
                "nr-ldpc",
                "--blocklength",
                "256",
                "--code-backoff-db",
                "-1",
            ],
            &["--code-backoff-db (coding.backoff_db)", "[0, 30]"],
        ),
        // K beyond one code block at 256-QAM: before any work.
        (
            &["--code", "nr-ldpc", "--blocklength", "2000"],
            &["--blocklength (fbl.blocklength)", "n <= 1140"],
        ),
        (
            &["--modulation", "256qam"],
            &["--modulation", "coding.code"],
        ),
    ];
    for (args, needles) in cases {
        let mut a: Vec<&str> = base.to_vec();
        a.extend(*args);
        for n in *needles {
            refused(&a, n);
        }
    }
}

#[test]
fn coded_run_reports_mcs_bler_interval_and_eve_ber() {
    let v = json(&[
        "simulate",
        "--trials",
        "300",
        "--quiet",
        "--json",
        "--per-slot",
        "--eve",
        "baseline",
        "--slots",
        "10",
        "--code",
        "nr-ldpc",
        "--blocklength",
        "64",
    ]);
    assert_eq!(v["coding"]["interval"], "wilson-95");
    let c = &v["schemes"][0]["coded"];
    assert!(c["ast_coded"].as_f64().unwrap() >= 0.0);
    assert!(c["ast_fbl"].as_f64().unwrap() > 0.0);
    let slots = c["per_slot"].as_array().unwrap();
    assert_eq!(slots.len(), 10);
    let mut sending = 0;
    for s in slots {
        if s["stop"] == "silent" {
            assert!(s["mcs_index"].is_null());
            continue;
        }
        sending += 1;
        let p = s["bler_bob"].as_f64().unwrap();
        let ci = s["bler_bob_ci95"].as_array().unwrap();
        let (lo, hi) = (ci[0].as_f64().unwrap(), ci[1].as_f64().unwrap());
        assert!(lo <= p && p <= hi, "{s}");
        assert!(s["ber_eve"].as_f64().is_some(), "{s}");
        assert!(s["mcs_index"].as_u64().unwrap() <= 27);
        let (k, sec, rnd) = (
            s["info_bits"].as_u64().unwrap(),
            s["secret_bits"].as_u64().unwrap(),
            s["random_bits"].as_u64().unwrap(),
        );
        assert_eq!(k, sec + rnd);
        assert!(sec > 0);
    }
    assert!(sending > 0, "no slot sends: {c}");
}
