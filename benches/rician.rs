//! Cost of the Rician quadrature: building a rule for one K, the per-slot
//! ergodic secrecy rate (2-D rules for Bob with rho > 0 and for Eve), and the
//! per-slot secrecy outage probability (the fast route beside the reference
//! route it replaced, in the same run).

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use uavsec::model::SlotLink;
use uavsec::model::rician::{RicianRule, ergodic_secrecy_rate};
use uavsec::model::rician_outage::{secrecy_outage, secrecy_outage_reference};

fn bench(c: &mut Criterion) {
    let link = SlotLink {
        pa: 1e-3,
        pb: 1e-3,
        alpha: 0.5,
        h_ab: 1e4,
        h_ae: 5e3,
    };
    let mut g = c.benchmark_group("rician");
    g.sample_size(20);
    g.bench_function("rule_k_6db", |b| {
        b.iter(|| RicianRule::from_db(black_box(6.0)))
    });
    for kdb in [-20.0, 6.0, 60.0] {
        let rule = RicianRule::from_db(kdb).unwrap();
        for rho in [0.0, 1e-3] {
            g.bench_function(format!("ergodic_rate_k_{kdb}db_rho_{rho}"), |b| {
                b.iter(|| ergodic_secrecy_rate(&rule, black_box(&link), black_box(rho)))
            });
        }
    }
    for kdb in [0.0, 6.0, 15.0] {
        let rule = RicianRule::from_db(kdb).unwrap();
        for rho in [0.0, 1e-3] {
            g.bench_function(format!("outage_k_{kdb}db_rho_{rho}"), |b| {
                b.iter(|| secrecy_outage(&rule, black_box(&link), rho, black_box(0.5)))
            });
            g.bench_function(format!("outage_reference_k_{kdb}db_rho_{rho}"), |b| {
                b.iter(|| secrecy_outage_reference(&rule, black_box(&link), rho, black_box(0.5)))
            });
        }
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
