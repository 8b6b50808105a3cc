//! JTDORA on Table 1 (T = 120 s) for N = 50 .. 1000, and the split between
//! clarabel and the rest (printed once per N); RJTDORA (r = 25 m) against
//! JTDORA at N = 100 (README "Robust design": within 1.5x); FJTDORA at
//! blocklength n = 100 and 1000 against JTDORA at N = 100 (docs/fjtdora.md:
//! within 2x); JTDORA at N = 100 with an empty set-up pool (a fresh thread
//! per solve).

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use uavsec::model::fbl::FblTargets;
use uavsec::scenario::Scenario;
use uavsec::solver::{BcdSettings, Scheme, solve_scheme, solve_scheme_at};

fn jtdora(c: &mut Criterion) {
    let mut g = c.benchmark_group("jtdora_table1_T120");
    g.sample_size(10);
    for n in [50u64, 100, 200, 400, 1000] {
        let mut sc = Scenario::paper();
        sc.mobility.slots = n;
        let sys = sc.system().unwrap();
        let settings = (&sc.solver).try_into().unwrap();
        let sol = solve_scheme(&sys, Scheme::Jtdora, settings);
        eprintln!(
            "N = {n}: ASR {:.6}, {} iterations, {:.1} ms total, {:.1} ms in clarabel ({:.0} %), \
             clarabel solves (main, tight, escape) {:?}, IPM iterations {:?}",
            sol.asr,
            sol.iterations,
            sol.seconds * 1e3,
            sol.stats.clarabel_seconds * 1e3,
            100.0 * sol.stats.clarabel_seconds / sol.seconds,
            sol.stats.clarabel_solves,
            sol.stats.ipm_iterations
        );
        g.bench_with_input(BenchmarkId::from_parameter(n), &n, |b, _| {
            b.iter(|| black_box(solve_scheme(&sys, Scheme::Jtdora, settings)))
        });
    }
    g.finish();
}

fn rjtdora(c: &mut Criterion) {
    let mut g = c.benchmark_group("robust_table1_T120_N100");
    g.sample_size(10);
    let sc = Scenario::paper();
    let sys = sc.system().unwrap();
    let settings = (&sc.solver).try_into().unwrap();
    for (name, scheme, r) in [
        ("JTDORA", Scheme::Jtdora, 0.0),
        ("RJTDORA_r25", Scheme::Rjtdora, 25.0),
    ] {
        let sol = solve_scheme_at(&sys, scheme, settings, r);
        eprintln!(
            "{name}: worst-case ASR {:.6}, {} iterations, {:.1} ms",
            sol.asr_worst_case,
            sol.iterations,
            sol.seconds * 1e3
        );
        g.bench_function(name, |b| {
            b.iter(|| black_box(solve_scheme_at(&sys, scheme, settings, r)))
        });
    }
    g.finish();
}

fn fjtdora(c: &mut Criterion) {
    let mut g = c.benchmark_group("fjtdora_table1_T120_N100");
    g.sample_size(10);
    let sc = Scenario::paper();
    let sys = sc.system().unwrap();
    let base = BcdSettings::of_scenario(&sc).unwrap();
    for (name, scheme, n) in [
        ("JTDORA", Scheme::Jtdora, None),
        ("FJTDORA_n100", Scheme::Fjtdora, Some(100.0)),
        ("FJTDORA_n1000", Scheme::Fjtdora, Some(1000.0)),
    ] {
        let settings = base.with_fbl(n.map(|blocklength| FblTargets {
            blocklength,
            epsilon: 1e-3,
            delta: 1e-3,
        }));
        let sol = solve_scheme(&sys, scheme, settings);
        eprintln!(
            "{name}: objective {:.6}, {} iterations, {:.1} ms ({:.1} ms in clarabel)",
            sol.history.last().unwrap(),
            sol.iterations,
            sol.seconds * 1e3,
            sol.stats.clarabel_seconds * 1e3
        );
        g.bench_function(name, |b| {
            b.iter(|| black_box(solve_scheme(&sys, scheme, settings)))
        });
    }
    g.finish();
}

/// JTDORA at N = 100 on a fresh thread per solve: the thread's pool of
/// clarabel set-ups (docs/solver.md) starts empty, as for a sweep's first
/// point; `jtdora_table1_T120/100` repeats solves on one thread (warm pool).
fn jtdora_cold(c: &mut Criterion) {
    let mut g = c.benchmark_group("jtdora_cold_pool_T120");
    g.sample_size(10);
    let sc = Scenario::paper();
    let sys = sc.system().unwrap();
    let settings: BcdSettings = (&sc.solver).try_into().unwrap();
    g.bench_function("100", |b| {
        b.iter(|| {
            let sys = sys.clone();
            let sol = std::thread::spawn(move || solve_scheme(&sys, Scheme::Jtdora, settings));
            black_box(sol.join().expect("solve thread"))
        })
    });
    g.finish();
}

criterion_group!(benches, jtdora, jtdora_cold, rjtdora, fjtdora);
criterion_main!(benches);
