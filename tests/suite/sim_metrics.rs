//! Metrics declared once: the docs tables, the JSON keys and the HDF5 names are
//! the metric table's; a metric defined here alone runs through the simulator.

use crate::common;
use common::*;
use std::collections::BTreeSet;
use uavsec::model::fading::FadingSpec;
use uavsec::sim::monitors::{BatchValues, Column, Monitor, Pool, Role, SlotCtx};
use uavsec::sim::{
    Block, Emitted, Modulation, Received, SLOT_METRICS, SimReport, simulate_schedule_with,
};
use uavsec::test_support::sim::estimators::z_score;
use uavsec::test_support::sim::metrics::{
    report_columns, report_metrics_table, slot_metrics_table,
};

/// Test-only metric: Eve's received power in phase II, E|y_e2|^2 = Pa h_ae + 1
/// (E|x_a|^2 = alpha + (1 - alpha) = 1 and unit noise), a monitor defined in
/// this file alone.
struct EvePower;

#[derive(Clone, Default)]
struct EvePowerAcc {
    sum: f64,
    n: u64,
    batches: BatchValues,
}

const fn column(name: &'static str, role: Role) -> Column {
    Column {
        name,
        unit: "1",
        role,
        doc: "E|y_e2|^2",
        scheme: Pool::None,
    }
}

static EVE_POWER: [Column; 4] = [
    column("test_eve_power_analytic", Role::Analytic),
    column("test_eve_power_empirical", Role::Empirical),
    column("test_eve_power_stderr", Role::Stderr),
    column("test_eve_power_z", Role::Z),
];

impl Monitor for EvePower {
    type Acc = EvePowerAcc;
    fn columns(&self) -> &'static [Column] {
        &EVE_POWER
    }
    fn start(&self, _ctx: &SlotCtx) -> EvePowerAcc {
        EvePowerAcc::default()
    }
    fn observe(&self, a: &mut EvePowerAcc, _c: &SlotCtx, _e: &Emitted, _b: &Block, y: &Received) {
        a.sum += y.ye2.norm_sqr();
        a.n += 1;
    }
    fn end_item(&self, a: &mut EvePowerAcc, _ctx: &SlotCtx) {
        a.batches.0.push(a.sum / a.n.max(1) as f64);
    }
    fn merge(&self, a: &mut EvePowerAcc, next: &EvePowerAcc) {
        a.batches.merge(&next.batches);
    }
    fn slot_values(&self, a: &EvePowerAcc, ctx: &SlotCtx) -> Vec<Option<f64>> {
        let p = ctx.link.pa() * ctx.link.h_ae() + 1.0;
        let st = a.batches.mean_se();
        [p, st.mean, st.stderr, z_score(st.mean, p, st.stderr)]
            .map(Some)
            .to_vec()
    }
}

fn run(m: Modulation) -> SimReport {
    run_with(m, None)
}

/// Under fading with LS-estimated cancellation (the mse_b columns): whole blocks
/// of 100 symbols, 50 batches; the first 3 slots of `varied` (Bob cancels in
/// each: slot 3 has Pa = 0, no AN on his link, so no MSE column there).
fn run_ls_fading() -> SimReport {
    let sys = paper_system();
    let sched = truncate(&varied(&sys), 3);
    let mut cfg = config(20_000);
    cfg.coherence_symbols = 100;
    cfg.impairments.fading = FadingSpec::rician(4.0).unwrap();
    cfg.impairments.an_cancellation = uavsec::scenario::impairments::AnCancellation::Estimated;
    cfg.impairments.ls_block_symbols = 100;
    simulate_schedule_with(&sys, &sched, &cfg, None, &[&EvePower]).unwrap()
}

/// `rician_k`: the linear K-factor of the fading columns (None = LoS).
fn run_with(m: Modulation, rician_k: Option<f64>) -> SimReport {
    let sys = paper_system();
    let sched = truncate(&varied(&sys), 6);
    let mut cfg = config(20_000);
    cfg.batches = 20;
    cfg.modulation = m;
    cfg.impairments.fading = rician_k.map_or(FadingSpec::Los, |k| FadingSpec::rician(k).unwrap());
    simulate_schedule_with(&sys, &sched, &cfg, None, &[&EvePower]).unwrap()
}

/// The lines of docs/hdf5-layout.md between `<!-- NAME:begin -->` and `<!-- NAME:end -->`.
fn docs_block(name: &str) -> String {
    let d = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/hdf5-layout.md"))
        .unwrap();
    let (b, e) = (
        format!("<!-- {name}:begin -->\n"),
        format!("<!-- {name}:end -->"),
    );
    let i = d.find(&b).unwrap_or_else(|| panic!("no {b} in docs")) + b.len();
    let j = d[i..].find(&e).unwrap() + i;
    d[i..j].to_string()
}

#[test]
fn docs_tables_are_the_metric_tables() {
    assert_eq!(docs_block("slot-metrics"), slot_metrics_table());
    assert_eq!(docs_block("report-metrics"), report_metrics_table());
}

fn custom_columns() -> BTreeSet<String> {
    ["analytic", "empirical", "stderr", "z"]
        .iter()
        .map(|s| format!("test_eve_power_{s}"))
        .collect()
}

#[test]
fn json_keys_and_hdf5_datasets_are_the_metric_names() {
    let mut expect: BTreeSet<String> = SLOT_METRICS.iter().map(|m| m.name.to_string()).collect();
    expect.extend(custom_columns());
    let dir = tempfile::tempdir().unwrap();
    let mut in_hdf5 = BTreeSet::new();
    for (k, (m, rician_k, ls)) in [
        (Modulation::Gaussian, None, false),
        (Modulation::Qpsk, None, false),
        (Modulation::Gaussian, Some(4.0), false),
        (Modulation::Gaussian, Some(4.0), true),
    ]
    .into_iter()
    .enumerate()
    {
        let r = if ls {
            run_ls_fading()
        } else {
            run_with(m, rician_k)
        };
        let v = serde_json::to_value(&r.per_slot[0]).unwrap();
        let keys: BTreeSet<String> = v
            .as_object()
            .unwrap()
            .keys()
            .filter(|k| !["slot", "lsq_b", "lsq_e"].contains(&k.as_str()))
            .cloned()
            .collect();
        assert_eq!(keys, expect, "JSON keys");
        let path = dir.path().join(format!("m{k}.h5"));
        let f = hdf5::File::create(&path).unwrap();
        uavsec::test_support::io::montecarlo_file::write_report(&f, &r).unwrap();
        let mc = f.group("montecarlo").unwrap();
        let names = mc.member_names().unwrap();
        for n in &names {
            assert!(
                expect.contains(n),
                "HDF5 dataset {n} is not a declared metric"
            );
        }
        in_hdf5.extend(names);
        for (name, _, v) in report_columns(&r) {
            if v.is_some() {
                assert!(mc.attr(name).is_ok(), "attribute {name}");
            }
        }
    }
    // Every declared column is written by one of the four runs (QPSK: BER and
    // MI; Gaussian: the joint Eve's estimates; fading: the rate z and outage;
    // fading with LS-estimated cancellation: Bob's MSE).
    assert_eq!(in_hdf5, expect, "HDF5 datasets");
}

#[test]
fn a_test_only_metric_runs_through_the_simulator_and_appears_in_the_json() {
    let r = run(Modulation::Gaussian);
    for s in &r.per_slot {
        let v = serde_json::to_value(s).unwrap();
        let (e, a, se) = (
            v["test_eve_power_empirical"].as_f64().unwrap(),
            v["test_eve_power_analytic"].as_f64().unwrap(),
            v["test_eve_power_stderr"].as_f64().unwrap(),
        );
        let z = v["test_eve_power_z"].as_f64().unwrap();
        assert!(e > 0.0 && se > 0.0, "slot {}", s.slot);
        // Batch means of 1000 symbols each over 20 batches: the t(19) tail at 5 is
        // ~7e-5 per slot, so the family-wise false-alarm rate over 6 slots is < 5e-4.
        assert!(
            z.abs() < 5.0,
            "slot {}: {e} vs {a} (se {se}, z {z})",
            s.slot
        );
    }
}
