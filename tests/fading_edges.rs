//! The simulator under Rician fading at the corners of the pinned input box
//! (every large-scale gain and SNR in [0, 1e15]) and at the extremes of the
//! K-factor (-20 dB, 60 dB): Ok with finite numbers, never a panic, NaN or hang.

use uavsec::model::{Schedule, System};
use uavsec::scenario::Impairments;
use uavsec::sim::{EveMode, Modulation, SimConfig, simulate_schedule};

mod common;
use common::corners::{assert_all_finite, schedule, system};

#[test]
fn fading_at_the_corners_of_the_pinned_box_gives_finite_results() {
    let mut corners = 0;
    for height in [1.0, 1e4] {
        for gamma0_db in [0.0f64, 150.0] {
            for eta in [2.000_001, 10.0] {
                for (bob, eve) in [([0.0, 0.0], [1.0, 0.0]), ([-1e5, -1e5], [1e5, 1e5])] {
                    let gamma0 = 10f64.powf(gamma0_db / 10.0);
                    let d_be = uavsec::model::distance(bob, eve);
                    let p_hi = 1e3f64
                        .min(1e15 * height * height / gamma0)
                        .min(1e15 * d_be.powf(eta) / gamma0);
                    for p in [1e-13, p_hi] {
                        let sys = system(height, bob, eve, gamma0, eta, p);
                        for (pb, alpha) in [(0.0, 1.0), (p, 0.5), (p, 0.0)] {
                            check_corner(&sys, &schedule(&sys, p, pb, alpha));
                            corners += 1;
                        }
                    }
                }
            }
        }
    }
    assert_eq!(corners, 96);
}

fn check_corner(sys: &System, sched: &Schedule) {
    for (k_db, m, rho) in [
        (-20.0, Modulation::Gaussian, 0.0),
        (60.0, Modulation::Gaussian, 1e-3),
        (-20.0, Modulation::Qpsk, 1.0),
    ] {
        let cfg = SimConfig {
            trials: 300,
            batches: 3,
            seed: 7,
            modulation: m,
            coherence_symbols: 10,
            eve: EveMode::Both,
            mi_symbols_per_batch: 20,
            impairments: Impairments {
                rician_k: Some(10f64.powf(k_db / 10.0)),
                an_residual: rho,
                ..Impairments::IDEAL
            },
            ..SimConfig::default()
        };
        let rep = simulate_schedule(sys, sched, &cfg, None)
            .unwrap_or_else(|e| panic!("{sys:?} {sched:?}: {e}"));
        let json = serde_json::to_value(&rep).unwrap();
        assert_all_finite(&json, "report");
        for r in &rep.per_slot {
            assert!(r.gamma_b_empirical.is_finite() && r.rsec_signed_analytic.is_finite());
            let p = r.secrecy_outage_analytic.unwrap();
            assert!((0.0..=1.0).contains(&p), "outage {p}");
        }
    }
}
