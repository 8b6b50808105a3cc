//! (P4): the corrected closed-form alpha* against a dense 1-D search.

use rand::prelude::*;
use rand_xoshiro::Xoshiro256PlusPlus;
use uavsec::test_support::solver::alpha::{optimal_alpha, rate_in_alpha};

/// Brute force: the best rate over a grid of 20001 points plus a golden refinement.
fn grid_best(g1: f64, g2: f64, g3: f64) -> (f64, f64) {
    let m = 20_000;
    let (mut best_a, mut best) = (0.0, f64::NEG_INFINITY);
    for k in 0..=m {
        let a = k as f64 / m as f64;
        let r = rate_in_alpha(g1, g2, g3, a);
        if r > best {
            best = r;
            best_a = a;
        }
    }
    (best_a, best)
}

#[test]
fn closed_form_matches_dense_search() {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(11);
    let mut interior = 0;
    for _ in 0..600 {
        // Log-uniform SNRs from -10 dB to 40 dB.
        let mut snr = || 10f64.powf(rng.random_range(-1.0..4.0));
        let (g1, g2, g3) = (snr(), snr(), snr());
        let a = optimal_alpha(g1, g2, g3).unwrap();
        assert!((0.0..=1.0).contains(&a));
        let (ga, gbest) = grid_best(g1, g2, g3);
        let r = rate_in_alpha(g1, g2, g3, a);
        // The closed form is at least as good as the grid (to rounding) ...
        assert!(
            r >= gbest - 1e-12 * gbest.abs().max(1.0),
            "g=({g1},{g2},{g3}): a*={a} r={r} grid a={ga} r={gbest}"
        );
        // ... and lies next to the grid's best point unless the rate is flat there.
        if (r - rate_in_alpha(g1, g2, g3, ga)).abs() > 1e-9 {
            assert!((a - ga).abs() <= 2e-4, "a*={a} grid={ga}");
        }
        if a > 0.0 && a < 1.0 {
            interior += 1;
        }
    }
    assert!(
        interior > 100,
        "too few interior optima ({interior}) to test the formula"
    );
}

#[test]
fn paper_formula_is_wrong_and_the_correction_matters() {
    // The paper's eq. (24) without the +g3 term: (g2 g3 - g1) in place of (g3 (1 + g2) - g1).
    let paper = |g1: f64, g2: f64, g3: f64| {
        let inner = (g2 * g3 - g1) * (1.0 + g2) * (1.0 + g1 + g2) * g2 * g3;
        ((1.0 + g1 + g2) / g1 - inner.max(0.0).sqrt() / (g1 * g2 * g3)).clamp(0.0, 1.0)
    };
    let (g1, g2, g3) = (5.0, 2.0, 8.0);
    let a = optimal_alpha(g1, g2, g3).unwrap();
    let (ga, _) = grid_best(g1, g2, g3);
    assert!((a - ga).abs() < 1e-4);
    assert!(
        (paper(g1, g2, g3) - ga).abs() > 1e-2,
        "paper {} grid {ga}",
        paper(g1, g2, g3)
    );
}

#[test]
fn no_an_when_it_does_not_help_and_edge_cases() {
    // Eve far away (g3 small): all power on the information symbol.
    assert_eq!(optimal_alpha(100.0, 10.0, 0.01), Some(1.0));
    // Pb = 0: alpha = 1 when Bob is stronger, 0 (no rate either way) when Eve is.
    assert_eq!(optimal_alpha(10.0, 0.0, 1.0), Some(1.0));
    assert_eq!(optimal_alpha(1.0, 0.0, 10.0), Some(0.0));
    // Pa = 0: alpha has no effect.
    assert_eq!(optimal_alpha(0.0, 1.0, 0.0), None);
}
