//! Monitors are opt-in (`simulation.monitors`, `--monitor NAME`; issue 18): an
//! unselected monitor leaves no column and changes no other number; a bad
//! selection is exit 2 before any work with no file touched; `--monitor` flags
//! replace the scenario's list; the selection is recorded in the outputs and is
//! part of a sweep's identity, so shards of different selections do not merge.

use crate::cli_common;
use crate::common;
use cli_common::{assert_bad, assert_ok, dir_names, json, paper_with, uavsec};
use common::*;
use uavsec::model::fading::FadingSpec;
use uavsec::sim::{SimConfig, SimReport, simulate_schedule};

const ZR: &str = "zero_rate_blocks";

fn faded_run(monitors: &[&str]) -> SimReport {
    let sys = paper_system();
    let sched = truncate(&varied(&sys), 4);
    let cfg = SimConfig {
        coherence_symbols: 10,
        monitors: monitors.iter().map(|s| s.to_string()).collect(),
        impairments: uavsec::scenario::Impairments {
            fading: FadingSpec::rician(2.0).unwrap(),
            ..SimConfig::default().impairments
        },
        ..config(6000)
    };
    simulate_schedule(&sys, &sched, &cfg, None).unwrap()
}

/// The JSON of `v` without the monitor's keys and the timing fields.
fn strip(v: &serde_json::Value) -> serde_json::Value {
    match v {
        serde_json::Value::Object(m) => m
            .iter()
            .filter(|(k, _)| {
                !k.starts_with("zero_rate_blocks")
                    && !matches!(
                        k.as_str(),
                        "seconds" | "symbols_per_second" | "ns_per_symbol" | "config"
                    )
            })
            .map(|(k, v)| (k.clone(), strip(v)))
            .collect(),
        serde_json::Value::Array(a) => a.iter().map(strip).collect(),
        other => other.clone(),
    }
}

#[test]
fn an_unselected_monitor_has_no_column_and_changes_no_other_number() {
    let (off, on) = (faded_run(&[]), faded_run(&[ZR]));
    assert!(off.per_slot.iter().all(|s| s.monitors.is_empty()));
    let (jo, jn) = (
        serde_json::to_value(&off).unwrap(),
        serde_json::to_value(&on).unwrap(),
    );
    let text = jo.to_string();
    assert!(!text.contains("zero_rate_blocks_"), "{text}");
    for s in jn["per_slot"].as_array().unwrap() {
        for k in ["analytic", "empirical", "stderr", "z"] {
            assert!(s[format!("{ZR}_{k}")].is_number(), "{s}");
        }
    }
    assert!(jn[format!("{ZR}_empirical")].is_number());
    // The selection draws nothing: every other number is bit-identical
    // (serde_json keeps f64 exactly).
    assert_eq!(strip(&jo), strip(&jn));
    assert_eq!(on.config.monitors, vec![ZR.to_string()]);
}

#[test]
fn bad_selections_exit_2_before_any_work_and_touch_no_file() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out.h5");
    let out = out.to_str().unwrap();
    let toml = dir.path().join("bad.toml");
    std::fs::write(
        &toml,
        paper_with(|s| s.replace("[simulation]\n", "[simulation]\nmonitors = [\"nope\"]\n")),
    )
    .unwrap();
    let toml = toml.to_str().unwrap();
    let cases: [(&[&str], &[&str]); 3] = [
        (&["--monitor", "nope"], &["--monitor", "\"nope\"", ZR]),
        (
            &["--monitor", ZR, "--monitor", ZR],
            &["--monitor", "twice", ZR],
        ),
        (&[toml], &["simulation.monitors", "\"nope\"", ZR]),
    ];
    for (extra, needles) in cases {
        for cmd in ["simulate", "validate", "sweep"] {
            // 1e9 symbols per slot: refused at once, or the test would take hours.
            let mut a = vec![cmd, "--trials", "1e9", "--quiet"];
            if cmd != "validate" {
                a.extend(["--output", out]);
            }
            a.extend(extra);
            let t = std::time::Instant::now();
            assert_bad(uavsec(&a), needles);
            assert!(t.elapsed().as_secs() < 60, "{a:?}: not refused before work");
            assert_eq!(dir_names(dir.path()), ["bad.toml"], "{a:?}");
        }
    }
}

#[test]
fn the_flags_replace_the_scenario_list_and_the_outputs_record_the_selection() {
    let _serial = cli_common::hdf5_serial();
    let dir = tempfile::tempdir().unwrap();
    let toml = dir.path().join("zr.toml");
    let with = format!("[simulation]\nmonitors = [\"{ZR}\"]\n");
    std::fs::write(&toml, paper_with(|s| s.replace("[simulation]\n", &with))).unwrap();
    let toml = toml.to_str().unwrap();
    let base = [
        "simulate", "--scheme", "JTDORA", "--trials", "600", "--quiet",
    ];
    // The scenario selects it; the flag names it again: replaced, not appended.
    let mut a = base.to_vec();
    a.extend([toml, "--monitor", ZR, "--json"]);
    let v = json(&a);
    assert_eq!(v["monitors"], serde_json::json!([ZR]));
    assert!(v["schemes"][0][format!("{ZR}_empirical")].is_number());
    // Its HDF5 file: the columns, and the selection in the provenance.
    let h5 = dir.path().join("on.h5");
    let mut a = base.to_vec();
    a.extend([toml, "--output", h5.to_str().unwrap()]);
    assert_ok(&uavsec(&a));
    let f = hdf5::File::open(&h5).unwrap();
    let mc = f.group("schemes/JTDORA/montecarlo").unwrap();
    assert!(mc.dataset(&format!("{ZR}_empirical")).is_ok());
    let sc = f.group("scenario").unwrap();
    let attr: hdf5::types::VarLenUnicode = sc
        .attr("simulation.monitors")
        .unwrap()
        .read_scalar()
        .unwrap();
    assert!(attr.as_str().contains(ZR), "{}", attr.as_str());
    drop(f);
    // Nothing selected: no column, an empty list recorded.
    let v = json(&[&base[..], &["--json"]].concat());
    assert_eq!(v["monitors"], serde_json::json!([]));
    assert!(v["schemes"][0].get(format!("{ZR}_empirical")).is_none());
    let h5 = dir.path().join("off.h5");
    let mut a = base.to_vec();
    a.extend(["--output", h5.to_str().unwrap()]);
    assert_ok(&uavsec(&a));
    let f = hdf5::File::open(&h5).unwrap();
    let mc = f.group("schemes/JTDORA/montecarlo").unwrap();
    assert!(mc.dataset(&format!("{ZR}_empirical")).is_err());
}

#[test]
fn sweep_shards_of_different_selections_refuse_to_merge() {
    let _serial = cli_common::hdf5_serial();
    let dir = tempfile::tempdir().unwrap();
    let p = |n: &str| dir.path().join(n).to_str().unwrap().to_string();
    let shard = |k: &str, out: &str, monitors: &[&str]| {
        let mut a = vec![
            "sweep", "--scheme", "ANERA", "--lambda", "0.3,0.6", "--trials", "600", "--shard", k,
            "--quiet", "--output", out,
        ];
        a.extend(monitors);
        assert_ok(&uavsec(&a));
    };
    let (a, b, c) = (p("a.h5"), p("b.h5"), p("c.h5"));
    shard("0/2", &a, &["--monitor", ZR]);
    shard("1/2", &b, &[]);
    shard("1/2", &c, &["--monitor", ZR]);
    let merged = p("m.h5");
    assert_bad(
        uavsec(&["merge", &merged, &a, &b]),
        &[&b, "not the same sweep"],
    );
    assert!(!std::path::Path::new(&merged).exists());
    // The same selection merges, with the monitor's arrays.
    assert_ok(&uavsec(&["merge", &merged, &a, &c]));
    let g = hdf5::File::open(&merged).unwrap().group("sweep").unwrap();
    let x = g
        .dataset(&format!("{ZR}_empirical"))
        .unwrap()
        .read_raw::<f64>()
        .unwrap();
    assert_eq!(x.len(), 2);
    assert!(x.iter().all(|v| (0.0..=1.0).contains(v)), "{x:?}");
    let gb = hdf5::File::open(&b).unwrap().group("sweep").unwrap();
    assert!(gb.dataset(&format!("{ZR}_empirical")).is_err());
}
