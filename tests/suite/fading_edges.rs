//! The simulator under Rician fading at the corners of the pinned input box
//! (every large-scale gain and SNR in [0, 1e15]) and at the extremes of the
//! K-factor (-20 dB, 60 dB): Ok with finite numbers, never a panic, NaN or hang.

use uavsec::model::fading::FadingSpec;
use uavsec::model::{Schedule, System};
use uavsec::scenario::Impairments;
use uavsec::sim::{EveMode, Modulation, SimConfig};

use crate::common;
use common::corners::{finite_report, for_each_corner};

#[test]
fn fading_at_the_corners_of_the_pinned_box_gives_finite_results() {
    assert_eq!(for_each_corner(check_corner), 96);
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
                fading: FadingSpec::rician(10f64.powf(k_db / 10.0)).unwrap(),
                an_residual: rho,
                ..Impairments::IDEAL
            },
            ..SimConfig::default()
        };
        let rep = finite_report(sys, sched, &cfg);
        for r in &rep.per_slot {
            let p = r.secrecy_outage_analytic.unwrap();
            assert!((0.0..=1.0).contains(&p), "outage {p}");
        }
    }
}
