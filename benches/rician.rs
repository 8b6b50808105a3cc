//! Cost of the Rician quadrature: building a rule for one K, the per-slot
//! ergodic secrecy rate (2-D rules for Bob with rho > 0 and for Eve), and the
//! per-slot secrecy outage probability (the fast route beside the reference
//! route it replaced, in the same run), and the joint Eve's ergodic rate.

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use uavsec::model::SlotLink;
use uavsec::model::fading::{GainRule, ergodic_secrecy_rate};
use uavsec::model::joint_eve_fading::ergodic_joint_eve_rate;
use uavsec::model::rician_outage::{secrecy_outage, secrecy_outage_reference};

fn bench(c: &mut Criterion) {
    let link = SlotLink::new(1e-3, 1e-3, 0.5, 1e4, 5e3).unwrap();
    let mut g = c.benchmark_group("rician");
    g.sample_size(20);
    g.bench_function("rule_k_6db", |b| {
        b.iter(|| GainRule::rician_db(black_box(6.0)))
    });
    for kdb in [-20.0, 6.0, 60.0] {
        let rule = GainRule::rician_db(kdb).unwrap();
        for rho in [0.0, 1e-3] {
            g.bench_function(format!("ergodic_rate_k_{kdb}db_rho_{rho}"), |b| {
                b.iter(|| ergodic_secrecy_rate(&rule, black_box(&link), black_box(rho)))
            });
        }
    }
    for kdb in [0.0, 6.0, 15.0] {
        let rule = GainRule::rician_db(kdb).unwrap();
        for rho in [0.0, 1e-3] {
            g.bench_function(format!("outage_k_{kdb}db_rho_{rho}"), |b| {
                b.iter(|| secrecy_outage(&rule, black_box(&link), rho, black_box(0.5)))
            });
            g.bench_function(format!("outage_reference_k_{kdb}db_rho_{rho}"), |b| {
                b.iter(|| secrecy_outage_reference(&rule, black_box(&link), rho, black_box(0.5)))
            });
        }
    }
    for kdb in [0.0, 6.0, 15.0] {
        let rule = GainRule::rician_db(kdb).unwrap();
        // Table 1's G2G mean gain at d_be = 100 m, eta = 2.5 (mu = Pb E|g_be|^2 = 0.5 with Pb = 0.5 mW).
        let mean_g = 1e3;
        g.bench_function(format!("joint_eve_rate_k_{kdb}db"), |b| {
            b.iter(|| ergodic_joint_eve_rate(&rule, black_box(&link), black_box(mean_g)))
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
