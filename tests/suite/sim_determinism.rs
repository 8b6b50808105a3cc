//! Reproducibility: thread count, seeds, streams; bounded memory at 1e7 symbols.

use crate::common;
use common::*;
use uavsec::sim::{SimReport, simulate_schedule};

fn fingerprint(r: &SimReport) -> String {
    // Everything except timing.
    serde_json::to_string(&(
        &r.per_slot,
        r.asr_empirical,
        r.asr_joint_eve_empirical,
        r.max_abs_z,
    ))
    .unwrap()
}

#[test]
fn bit_identical_across_threads_and_runs() {
    let sys = paper_system();
    let sched = truncate(&varied(&sys), 12);
    let mut cfg = config(20_000);
    cfg.batches = 8;
    let mut prints = Vec::new();
    for t in [1, 2, 4, 4] {
        cfg.threads = Some(t);
        prints.push(fingerprint(
            &simulate_schedule(&sys, &sched, &cfg, None).unwrap(),
        ));
    }
    assert!(
        prints.iter().all(|p| p == &prints[0]),
        "results depend on the thread count"
    );
    cfg.seed += 1;
    assert_ne!(
        fingerprint(&simulate_schedule(&sys, &sched, &cfg, None).unwrap()),
        prints[0]
    );
    cfg.seed -= 1;
    cfg.stream = 1;
    assert_ne!(
        fingerprint(&simulate_schedule(&sys, &sched, &cfg, None).unwrap()),
        prints[0]
    );
}

#[test]
fn progress_counts_every_symbol() {
    use std::sync::atomic::{AtomicU64, Ordering};
    let sys = paper_system();
    let sched = truncate(&anera(&sys), 5);
    let cfg = config(10_001);
    let done = AtomicU64::new(0);
    let cb = |n: u64| {
        done.fetch_add(n, Ordering::Relaxed);
    };
    let rep = simulate_schedule(&sys, &sched, &cfg, Some(&cb)).unwrap();
    assert_eq!(done.load(Ordering::Relaxed), 5 * 10_001);
    assert_eq!(rep.symbols, 5 * 10_001);
}

#[test]
fn ten_million_symbols_per_slot_in_bounded_memory() {
    // The work items keep O(1) sums; the report is O(slots). 1e7 symbols on one slot.
    let sys = paper_system();
    let sched = truncate(&anera(&sys), 1);
    let mut cfg = config(10_000_000);
    cfg.batches = 20;
    let rep = simulate_schedule(&sys, &sched, &cfg, None).unwrap();
    assert_eq!(rep.symbols, 10_000_000);
    // 4 batch-means z (Student t, 19 df): P(max |z| >= 8) <= 4 x 1.6e-7 = 6e-7.
    assert!(rep.max_abs_z < 8.0);
}

#[test]
fn bad_config_is_an_input_error() {
    let sys = paper_system();
    let sched = anera(&sys);
    let mut cfg = config(100);
    cfg.batches = 50;
    assert!(simulate_schedule(&sys, &sched, &cfg, None).is_err());
    cfg.batches = 1;
    assert!(simulate_schedule(&sys, &sched, &cfg, None).is_err());
}
