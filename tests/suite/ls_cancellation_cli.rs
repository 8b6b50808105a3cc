//! `--an-cancellation` / `bob.an_cancellation` on the command line: bad values
//! exit 2 naming the field and the allowed values before any computation; a
//! good one is named in the output, and `validate` passes with it on Table 1.
//!
//! False alarms: the passing `validate` run has a family-wise false-alarm
//! probability <= 1e-3 (docs/statistics.md; fixed seed, so reproducible).

use crate::cli_common;
use cli_common::{assert_ok, uavsec};

fn scenario_file(name: &str, text: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("uavsec-ls-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn bad_an_cancellation_exits_2_naming_the_fields() {
    let _serial = cli_common::hdf5_serial();
    let l1 = scenario_file(
        "l1.toml",
        "[simulation]\ncoherence_symbols = 1\n[bob]\nan_cancellation = \"estimated\"\n",
    );
    let unknown = scenario_file("unknown.toml", "[bob]\nan_cancellation = \"maybe\"\n");
    let both = scenario_file(
        "both.toml",
        "[bob]\nan_cancellation = \"estimated\"\nan_residual_db = -20\n",
    );
    let (l1, unknown, both) = (
        l1.to_str().unwrap(),
        unknown.to_str().unwrap(),
        both.to_str().unwrap(),
    );
    for (args, needles) in [
        (
            vec!["--an-cancellation", "maybe"],
            vec!["--an-cancellation", "perfect", "estimated"],
        ),
        (
            vec![unknown],
            vec!["bob.an_cancellation", "perfect", "estimated"],
        ),
        (
            vec![l1],
            vec![
                "bob.an_cancellation",
                "simulation.coherence_symbols",
                ">= 2",
            ],
        ),
        (
            vec![l1, "--an-cancellation", "estimated"],
            vec!["bob.an_cancellation", "simulation.coherence_symbols"],
        ),
        (
            vec![both],
            vec!["bob.an_cancellation", "bob.an_residual_db"],
        ),
        (
            vec!["--an-cancellation", "estimated", "--an-residual-db", "-20"],
            vec!["bob.an_cancellation", "bob.an_residual_db"],
        ),
        (
            vec!["--an-cancellation", "estimated", "--batches", "10"],
            vec!["--batches", ">= 50"],
        ),
    ] {
        cli_common::simulate_and_validate_refuse(&args, &needles);
    }
}

#[test]
fn estimated_cancellation_is_named_and_validates_on_table_1() {
    let _serial = cli_common::hdf5_serial();
    let out = uavsec(&[
        "simulate",
        "--trials",
        "3000",
        "--quiet",
        "--an-cancellation",
        "estimated",
    ]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert_ok(&out);
    assert!(
        text.contains("LS-estimated per block of 100 symbols"),
        "{text}"
    );
    let out = uavsec(&[
        "validate",
        "--trials",
        "1e5",
        "--quiet",
        "--scheme",
        "JTDORA,TDPC",
        "--an-cancellation",
        "estimated",
    ]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(0), "{text}");
    assert!(text.contains("jackknife z of gamma_B"), "{text}");
    assert!(text.contains("verdict: PASS"), "{text}");
}
