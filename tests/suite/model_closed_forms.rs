//! Closed-form SINRs (eqs. (9), (10)) against the signal model: the received
//! signals are built as explicit linear combinations of the independent
//! unit-power terms s, z, nu_a, nu_b / nu_e, and the SINR is read off the
//! coefficients, without any of the closed forms' algebra.

use crate::common;
use common::draws::rel;
use rand::prelude::*;
use rand_xoshiro::Xoshiro256PlusPlus;
use uavsec::model::SlotLink;
use uavsec::model::link::secrecy_rate_from_sinr;

/// Coefficients (amplitudes) of the independent unit-power terms.
struct Terms {
    s: f64,
    z: f64,
    nu_a: f64,
    nu_rx: f64,
}

impl Terms {
    /// SINR with the AN term treated as interference (or removed when `cancel_z`).
    fn sinr(&self, cancel_z: bool) -> f64 {
        let z = if cancel_z { 0.0 } else { self.z * self.z };
        self.s * self.s / (z + self.nu_a * self.nu_a + self.nu_rx * self.nu_rx)
    }
}

/// x_a = sqrt(a) s + sqrt(1-a) (sqrt(Pb h_ab) z + nu_a) / sqrt(Pb h_ab + 1), sent
/// with power Pa over gain `h_rx`; plus unit receiver noise.
fn received(l: &SlotLink, h_rx: f64) -> Terms {
    let amp = (l.pa() * h_rx).sqrt();
    let norm = (l.pb() * l.h_ab() + 1.0).sqrt();
    Terms {
        s: amp * l.alpha().sqrt(),
        z: amp * (1.0 - l.alpha()).sqrt() * (l.pb() * l.h_ab()).sqrt() / norm,
        nu_a: amp * (1.0 - l.alpha()).sqrt() / norm,
        nu_rx: 1.0,
    }
}

fn random_link(rng: &mut impl Rng) -> SlotLink {
    let gamma0 = 1e8;
    let d2 = |r: &mut dyn FnMut() -> f64| {
        let (x, y) = (r() * 600.0 - 300.0, r() * 600.0 - 300.0);
        x * x + y * y + 100.0 * 100.0
    };
    let mut u = || rng.random::<f64>();
    let h_ab = gamma0 / d2(&mut u);
    let h_ae = gamma0 / d2(&mut u);
    SlotLink::new(4e-3 * u(), 4e-3 * u(), u(), h_ab, h_ae).unwrap()
}

#[test]
fn closed_forms_match_signal_model_at_random_points() {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(7);
    for _ in 0..5000 {
        let l = random_link(&mut rng);
        let gb = received(&l, l.h_ab()).sinr(true);
        let ge = received(&l, l.h_ae()).sinr(false);
        assert!(
            rel(l.sinr_bob(), gb) < 1e-12,
            "{l:?}: {} vs {gb}",
            l.sinr_bob()
        );
        assert!(
            rel(l.sinr_eve(), ge) < 1e-12,
            "{l:?}: {} vs {ge}",
            l.sinr_eve()
        );
        assert!(rel(l.one_plus_sinr_bob(), 1.0 + gb) < 1e-12);
        assert!(rel(l.one_plus_sinr_eve(), 1.0 + ge) < 1e-12);
        let r = 0.5 * ((1.0 + gb).log2() - (1.0 + ge).log2());
        assert!((l.secrecy_rate() - r.max(0.0)).abs() < 1e-12);
    }
}

#[test]
fn edge_cases_alpha_one_alpha_zero_pb_zero() {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(8);
    for _ in 0..1000 {
        let mut l = random_link(&mut rng);
        // alpha = 1: no AN, plain SNRs.
        l = SlotLink::new(l.pa(), l.pb(), 1.0, l.h_ab(), l.h_ae()).unwrap();
        assert!(rel(l.sinr_bob(), l.pa() * l.h_ab()) < 1e-12);
        assert!(rel(l.sinr_eve(), l.pa() * l.h_ae()) < 1e-12);
        assert!(rel(l.sinr_bob(), received(&l, l.h_ab()).sinr(true)) < 1e-12);
        // alpha = 0: no information at all.
        l = SlotLink::new(l.pa(), l.pb(), 0.0, l.h_ab(), l.h_ae()).unwrap();
        assert_eq!(l.sinr_bob(), 0.0);
        assert_eq!(l.sinr_eve(), 0.0);
        assert_eq!(l.secrecy_rate(), 0.0);
        // Pb = 0: Alice forwards only her own noise.
        l = SlotLink::new(l.pa(), 0.0, rng.random::<f64>(), l.h_ab(), l.h_ae()).unwrap();
        let g1 = l.pa() * l.h_ab();
        let want = l.alpha() * g1 / ((1.0 - l.alpha()) * g1 + 1.0);
        assert!(rel(l.sinr_bob(), want) < 1e-12);
        assert!(rel(l.sinr_bob(), received(&l, l.h_ab()).sinr(true)) < 1e-12);
        assert!(rel(l.sinr_eve(), received(&l, l.h_ae()).sinr(false)) < 1e-12);
    }
}

#[test]
fn secrecy_rate_is_clipped_at_zero() {
    // Eve much closer than Bob and no AN: negative difference clipped to 0.
    let l = SlotLink::new(1e-3, 0.0, 1.0, 1.0, 1e4).unwrap();
    assert!(l.secrecy_rate_signed() < 0.0);
    assert_eq!(l.secrecy_rate(), 0.0);
    assert_eq!(secrecy_rate_from_sinr(1.0, 3.0), 0.0);
    assert!((secrecy_rate_from_sinr(3.0, 1.0) - 0.5).abs() < 1e-15);
}
