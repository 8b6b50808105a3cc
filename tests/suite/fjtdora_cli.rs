//! `--scheme FJTDORA` from the command line: without `fbl.blocklength` every
//! command that would solve it exits 2 naming the field before any work (no
//! file written); with an `[fbl]` section it solves beside JTDORA.

use crate::cli_common::{assert_bad, json, uavsec};

#[test]
fn fjtdora_without_blocklength_exits_2_naming_the_field() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("s.h5");
    let out = out.to_str().unwrap();
    for args in [
        vec!["solve", "--scheme", "FJTDORA"],
        vec!["solve", "--scheme", "JTDORA,fjtdora", "--json"],
        vec!["solve", "--scheme", "FJTDORA", "--output", out],
        vec![
            "simulate", "--trials", "300", "--quiet", "--scheme", "FJTDORA",
        ],
        vec!["sweep", "--scheme", "FJTDORA", "--quiet", "--output", out],
    ] {
        assert_bad(uavsec(&args), &["fbl.blocklength", "1..=1000000000"]);
    }
    assert!(crate::cli_common::dir_names(dir.path()).is_empty());
}

#[test]
fn fjtdora_with_an_fbl_section_solves_beside_jtdora() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("fbl.toml");
    std::fs::write(&p, "[fbl]\nblocklength = 200\n").unwrap();
    let v = json(&[
        "solve",
        p.to_str().unwrap(),
        "--scheme",
        "JTDORA,FJTDORA",
        "--json",
    ]);
    let s = v["schemes"].as_array().unwrap();
    assert_eq!(s[0]["name"], "JTDORA");
    assert_eq!(s[1]["name"], "FJTDORA");
    assert_eq!(s[1]["stop_reason"], "converged");
    // FJTDORA's history is its AST (here 0.1976 at n = 200), non-decreasing.
    let h: Vec<f64> = s[1]["history"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    assert!(h.windows(2).all(|w| w[1] >= w[0]), "{h:?}");
    assert!((h[h.len() - 1] - 0.1976).abs() < 1e-3, "{h:?}");
    // Its ASR is below JTDORA's: it maximises something else.
    assert!(s[1]["asr"].as_f64().unwrap() < s[0]["asr"].as_f64().unwrap());
}
