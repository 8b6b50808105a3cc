//! JTDORA on Table 1 (T = 120 s) for N = 50 .. 1000, and the split between
//! clarabel and the rest (printed once per N).

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use uavsec::scenario::Scenario;
use uavsec::solver::{Scheme, solve_scheme};

fn jtdora(c: &mut Criterion) {
    let mut g = c.benchmark_group("jtdora_table1_T120");
    g.sample_size(10);
    for n in [50u64, 100, 200, 400, 1000] {
        let mut sc = Scenario::paper();
        sc.mobility.slots = n;
        let sys = sc.system().unwrap();
        let settings = (&sc.solver).into();
        let sol = solve_scheme(&sys, Scheme::Jtdora, settings);
        eprintln!(
            "N = {n}: ASR {:.6}, {} iterations, {:.1} ms total, {:.1} ms in clarabel ({:.0} %)",
            sol.asr,
            sol.iterations,
            sol.seconds * 1e3,
            sol.stats.clarabel_seconds * 1e3,
            100.0 * sol.stats.clarabel_seconds / sol.seconds
        );
        g.bench_with_input(BenchmarkId::from_parameter(n), &n, |b, _| {
            b.iter(|| black_box(solve_scheme(&sys, Scheme::Jtdora, settings)))
        });
    }
    g.finish();
}

criterion_group!(benches, jtdora);
criterion_main!(benches);
