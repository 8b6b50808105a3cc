//! The secrecy outage of `sim::outage`: the block SINRs against eqs. (R1)-(R3),
//! the fraction of blocks in outage (blocks drawn here from the pinned model of
//! docs/impairments.md section 3) against the analytic probability, the LoS
//! indicator and its tie rule, and the default rule against the FINE rule.

use crate::common;
use crate::common::draws::rule_k;
use common::draws::{db, default_and_fine, random_link, rel, rician_coefficient};
use num_complex::Complex64;
use rand::prelude::*;
use rand_xoshiro::Xoshiro256PlusPlus;
use uavsec::model::SlotLink;
use uavsec::model::fading::{GainRule, RuleLayout, sinr_bob_fading, sinr_eve_fading};
use uavsec::model::rician_outage::{secrecy_outage, secrecy_outage_reference};
use uavsec::sim::Block;
use uavsec::test_support::sim::outage::{block_in_outage, block_sinrs, slot_outage_analytic};

/// One coherence block of the pinned model and its normalised gains (x1, x2, x3).
fn draw_block(rng: &mut impl Rng, k: f64, l: &SlotLink) -> (Block, [f64; 3]) {
    let g2 = l.pb() * l.h_ab();
    let a = l.alpha();
    let (h1, h2, h3) = (
        rician_coefficient(rng, k),
        rician_coefficient(rng, k),
        rician_coefficient(rng, k),
    );
    let b = Block {
        kz: h1 * g2.sqrt(),
        sa: a.sqrt(),
        fwd: (1.0 - a).sqrt() / (g2 + 1.0).sqrt(),
        hb: h2 * (l.pa() * l.h_ab()).sqrt(),
        he: h3 * (l.pa() * l.h_ae()).sqrt(),
        v1: Complex64::new(0.0, 0.0),
    };
    (b, [h1.norm_sqr(), h2.norm_sqr(), h3.norm_sqr()])
}

#[test]
fn block_sinrs_are_eqs_r1_to_r3() {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(101);
    for i in 0..20_000 {
        let l = random_link(&mut rng, -27.0);
        let k = [0.0, db(6.0), db(15.0), db(-20.0)][i % 4];
        let rho = [0.0, 1e-3, 1.0][i % 3];
        let (b, [x1, x2, x3]) = draw_block(&mut rng, k, &l);
        let (gb, ge) = block_sinrs(&b, rho);
        let (eb, ee) = (
            sinr_bob_fading(&l, rho, x1, x2),
            sinr_eve_fading(&l, x1, x3),
        );
        assert!(rel(gb, eb) < 1e-12, "{l:?} rho {rho}: {gb} vs {eb}");
        assert!(rel(ge, ee) < 1e-12, "{l:?}: {ge} vs {ee}");
    }
}

/// Half-width e of Bernstein's inequality P(|p^ - p| >= e) <= 2 exp(-n e^2 /
/// (2 v + 2e/3)) = delta for the mean of n i.i.d. indicators with variance
/// v = p (1 - p): e = (L/3 + sqrt(L^2/9 + 2 n v L)) / n, L = ln(2/delta).
/// Exact for every p (no normal approximation, also for p near 0 or 1).
fn bernstein_half_width(n: f64, p: f64, delta: f64) -> f64 {
    let l = (2.0 / delta).ln();
    let v = p * (1.0 - p);
    (l / 3.0 + (l * l / 9.0 + 2.0 * n * v * l).sqrt()) / n
}

/// The fraction of 1e5 blocks in outage against `slot_outage_analytic`:
/// 3 K x 2 rho x 2 links x 3 targets = 36 checks, each with false-alarm
/// probability <= 1e-7 by Bernstein's inequality (in z units the bound is
/// about 5.5 standard errors for p in [0.01, 0.99]): family-wise <= 3.6e-6.
#[test]
fn fraction_of_blocks_in_outage_matches_the_analytic_probability() {
    let links = [
        SlotLink::new(1e-3, 2e-3, 0.6, 1e4, 2e3).unwrap(),
        SlotLink::new(4e-3, 1e-4, 0.3, 1e6, 1e6).unwrap(),
    ];
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(102);
    let n = 100_000;
    let mut checks = 0;
    for kdb in [0.0, 6.0, 15.0] {
        let rule = GainRule::rician_db(kdb).unwrap();
        for rho in [0.0, 1e-3] {
            for l in &links {
                let design = l.secrecy_rate_signed();
                for target in [design - 0.3, design, design + 0.1] {
                    let p = slot_outage_analytic(&rule, l, rho, target);
                    let hits = (0..n)
                        .filter(|_| {
                            block_in_outage(&draw_block(&mut rng, rule_k(&rule), l).0, rho, target)
                        })
                        .count();
                    let phat = hits as f64 / n as f64;
                    let e = bernstein_half_width(n as f64, p, 1e-7);
                    let z = (phat - p) / (p * (1.0 - p) / n as f64).sqrt();
                    println!(
                        "K {kdb} dB rho {rho} target {target:.4}: p {p:.6} p^ {phat:.6} z {z:.2}"
                    );
                    assert!(
                        (phat - p).abs() < e,
                        "K {kdb} dB rho {rho} {l:?} target {target}: {phat} vs {p} (z {z})"
                    );
                    checks += 1;
                }
            }
        }
    }
    assert_eq!(checks, 36);
}

/// K = +inf: the analytic outage is the 0/1 indicator of the closed forms, the
/// same as the event of the LoS block; a target equal to the slot's own rate
/// is a tie and not an outage.
#[test]
fn los_outage_is_the_indicator_of_the_closed_forms() {
    let los = GainRule::rician_db(f64::INFINITY).unwrap();
    assert!(los.is_los());
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(103);
    for i in 0..5000 {
        let l = random_link(&mut rng, -27.0);
        let rho = [0.0, 1e-3, 1.0][i % 3];
        let rate = uavsec::model::impairments::secrecy_rate_residual(&l, rho);
        let signed = 0.5
            * (uavsec::model::impairments::sinr_bob_residual(&l, rho).ln_1p()
                - l.sinr_eve().ln_1p())
            / std::f64::consts::LN_2;
        let (b, _) = draw_block(&mut rng, f64::INFINITY, &l);
        for target in [signed, rate, signed + 1e-6, signed - 1e-6, 0.0, 1.0] {
            let p = slot_outage_analytic(&los, &l, rho, target);
            assert!(p == 0.0 || p == 1.0);
            assert_eq!(p == 1.0, block_in_outage(&b, rho, target), "{l:?} {target}");
            assert_eq!(p == 1.0, signed < target - 1e-9, "{l:?} {target}");
        }
        assert_eq!(slot_outage_analytic(&los, &l, rho, signed), 0.0);
    }
}

/// The default rule's fast outage against the reference route (Gauss-Legendre
/// CDF, full grading) on the FINE rule: absolute difference <= 1e-6 (measured
/// worst printed) at the test points of `tests/suite/model_rician.rs`, the bench
/// link, links at the corners of the pinned box and random links, with K from
/// -20 to 60 dB, rho in {0, 1e-3, 1} and targets around the LoS rate.
#[test]
fn fast_outage_agrees_with_the_reference_route_on_the_fine_rule() {
    let mut cases: Vec<(f64, f64, SlotLink, f64)> = vec![];
    let l_a = SlotLink::new(4e-3, 1e-4, 0.3, 1e6, 1e7).unwrap();
    let l_b = SlotLink::new(1e-3, 2e-3, 0.6, 1e4, 2e3).unwrap();
    let bench = SlotLink::new(1e-3, 1e-3, 0.5, 1e4, 5e3).unwrap();
    cases.extend([
        (-20.0, 1e-2, l_a, 1.75),
        (6.0, 0.0, l_b, 0.5),
        (60.0, 1e-2, l_b, 0.9),
        (15.0, 1.0, l_a, 0.2),
    ]);
    for kdb in [0.0, 6.0, 15.0] {
        for rho in [0.0, 1e-3] {
            cases.push((kdb, rho, bench, 0.5));
        }
    }
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(104);
    let corner = [1e-12, 1e-3, 1.0, 1e4, 1e15];
    for i in 0..24 {
        let mut l = random_link(&mut rng, -27.0);
        if i % 2 == 0 {
            let h_ab = corner[rng.random_range(0..5)];
            let pb = corner[rng.random_range(0..5)] / h_ab;
            let h_ae = corner[rng.random_range(0..5)];
            l = SlotLink::new(l.pa(), pb, l.alpha(), h_ab, h_ae).unwrap();
        }
        let kdb = [-20.0, 0.0, 6.0, 15.0, 30.0, 60.0][i % 6];
        let rho = [0.0, 1e-3, 1.0][i % 3];
        let signed = 0.5
            * (uavsec::model::impairments::sinr_bob_residual(&l, rho).ln_1p()
                - l.sinr_eve().ln_1p())
            / std::f64::consts::LN_2;
        cases.push((kdb, rho, l, (signed + [-0.2, 0.0, 0.2][i % 3]).max(0.0)));
    }
    let mut worst: f64 = 0.0;
    for (kdb, rho, l, target) in cases {
        let k = db(kdb);
        let (def, fine) = default_and_fine(k);
        let fast = secrecy_outage(&def, &l, rho, target);
        let reference = secrecy_outage_reference(&fine, &l, rho, target);
        println!("K {kdb} rho {rho} target {target:.4}: {fast:.12} vs {reference:.12}");
        assert!(
            (fast - reference).abs() <= 1e-6,
            "K {kdb} dB rho {rho} {l:?} target {target}: {fast} vs {reference}"
        );
        worst = worst.max((fast - reference).abs());
    }
    println!("worst outage difference fast default vs reference fine: {worst:e}");
}

/// The CDF by the panels' Chebyshev interpolants against Gauss-Legendre from
/// each panel start (the reference route), for both layouts over K from -20
/// to 60 dB; and the Rayleigh CDF 1 - e^{-x}.
#[test]
fn interpolated_cdf_matches_gauss_legendre() {
    let mut worst: f64 = 0.0;
    for i in 0..=16 {
        let k = db(-20.0 + 5.0 * i as f64);
        for layout in [RuleLayout::DEFAULT, RuleLayout::FINE] {
            let rule = GainRule::rician_with_layout(k, layout).unwrap();
            let top = rule.x_max();
            for j in 0..=3000 {
                let x = top * 1.05 * (j as f64 / 3000.0).powi(3);
                let d = (rule.cdf(x) - rule.cdf_by_gauss_legendre(x)).abs();
                worst = worst.max(d);
                assert!(d < 1e-14, "K {k} x {x}: {d}");
            }
            assert_eq!(rule.cdf(top * 1.001), 1.0);
        }
    }
    let ray = GainRule::rician(0.0).unwrap();
    for j in 1..2000 {
        let x = j as f64 * 0.005;
        assert!((ray.cdf(x) + (-x).exp_m1()).abs() < 1e-14, "x {x}");
    }
    println!("worst CDF difference interpolant vs Gauss-Legendre: {worst:e}");
}

/// Corners of the pinned box: blocks with gains 0, 1e-12, 1e15 (and a fading
/// draw of 60 in power) give finite SINRs; the analytic outage lies in [0, 1]
/// for rho in {0, 1}, targets 0, 1 and 25 bit/s/Hz, K at -20 dB, 60 dB, LoS.
#[test]
fn corners_of_the_box_give_finite_outages() {
    let gains: [f64; 3] = [0.0, 1e-12, 1e15];
    for &g1 in &gains {
        for &g2 in &gains {
            for &g3 in &gains {
                for a in [0.0, 0.5, 1.0] {
                    let b = Block {
                        kz: Complex64::new((60.0 * g2).sqrt(), 0.0),
                        sa: f64::sqrt(a),
                        fwd: (1.0 - a).sqrt() / (g2 + 1.0).sqrt(),
                        hb: Complex64::new(0.0, (60.0 * g1).sqrt()),
                        he: Complex64::new((60.0 * g3).sqrt(), 0.0),
                        v1: Complex64::new(0.0, 0.0),
                    };
                    for rho in [0.0, 1.0] {
                        let (gb, ge) = block_sinrs(&b, rho);
                        assert!(gb.is_finite() && ge.is_finite() && gb >= 0.0 && ge >= 0.0);
                    }
                    for kdb in [-20.0, 60.0, f64::INFINITY] {
                        let rule = GainRule::rician_db(kdb).unwrap();
                        let l = SlotLink::new(1.0, g2 / g1.max(1e-12), a, g1, g3).unwrap();
                        for rho in [0.0, 1.0] {
                            for target in [0.0, 1.0, 25.0] {
                                let p = slot_outage_analytic(&rule, &l, rho, target);
                                assert!((0.0..=1.0).contains(&p), "{l:?} {rho} {target}: {p}");
                            }
                        }
                    }
                }
            }
        }
    }
}
