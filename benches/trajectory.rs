//! One trajectory step (clarabel solve) for Table 1 at T = 120 s, ANERA powers,
//! from the baseline trajectory, for N = 50, 100, 200.

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use uavsec::model::{Schedule, baseline_trajectory};
use uavsec::scenario::Scenario;
use uavsec::test_support::solver::trajectory::optimize_trajectory;

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("trajectory_step");
    group.sample_size(20);
    for slots in [50u32, 100, 200] {
        let mut sc = Scenario::paper();
        sc.mobility.slots = slots as _;
        let sys = sc.system().expect("valid scenario");
        let sched =
            Schedule::try_constant(&baseline_trajectory(&sys), 0.5e-3, 0.5e-3, 0.5).unwrap();
        group.bench_with_input(BenchmarkId::from_parameter(slots), &sched, |b, sched| {
            b.iter(|| optimize_trajectory(black_box(&sys), black_box(sched)))
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
