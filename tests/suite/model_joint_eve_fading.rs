//! The joint Eve under Rician fading of the air-to-ground links: the LoS rule
//! gives today's closed form, the block constants equal h^H R^{-1} h of the
//! explicit 2x2 signal model, the quadrature agrees with a much finer rule and
//! with brute-force draws of (x1, x3, g_be).

use crate::common;
use crate::common::draws::rule_k;
use common::draws::{cn, db, default_and_fine, rel, rician_coefficient};
use num_complex::Complex64;
use rand::prelude::*;
use rand_distr::Exp1;
use rand_xoshiro::Xoshiro256PlusPlus;
use uavsec::model::SlotLink;
use uavsec::model::fading::GainRule;
use uavsec::model::joint_eve_fading::{
    JointEve, ergodic_joint_eve_rate, ergodic_joint_eve_sinr, exp_e1, exp_e1_fast,
};

fn links() -> [SlotLink; 3] {
    [
        SlotLink::new(1e-3, 5e-4, 0.6, 1e4, 2e3).unwrap(),
        SlotLink::new(4e-3, 1e-4, 0.3, 1e6, 1e7).unwrap(),
        SlotLink::new(1.0, 1.0, 0.9, 1e2, 1e-1).unwrap(),
    ]
}

/// gamma_J = h^H R^{-1} h, R = v v^H + diag(1, d2), from the block's
/// coefficients (explicit 2x2 inverse, no Sherman-Morrison).
fn lmmse_sinr_explicit(c_s: Complex64, c_z: Complex64, d2: f64, v1: Complex64) -> f64 {
    let r11 = v1.norm_sqr() + 1.0;
    let r22 = c_z.norm_sqr() + d2;
    let r12 = v1 * c_z.conj();
    let det = r11 * r22 - r12.norm_sqr();
    // h = (0, c_s): h^H R^{-1} h = |c_s|^2 (R^{-1})_22 = |c_s|^2 r11 / det.
    c_s.norm_sqr() * r11 / det
}

#[test]
fn los_rule_gives_the_closed_form() {
    let los = GainRule::rician_db(f64::INFINITY).unwrap();
    let near = GainRule::rician(1e9).unwrap();
    for l in links() {
        for mean_g in [0.0, 1e-3, 1.0, 1e3] {
            let je = JointEve::new(&l, mean_g);
            assert_eq!(ergodic_joint_eve_rate(&los, &l, mean_g), je.ergodic_rate());
            assert_eq!(ergodic_joint_eve_sinr(&los, &l, mean_g), je.ergodic_sinr());
            assert!(
                rel(
                    JointEve::with_fading(&l, mean_g, 1.0, 1.0).ergodic_rate(),
                    je.ergodic_rate()
                ) < 1e-12
            );
            // K = 1e9 is within O(1/sqrt K) of LoS.
            assert!(rel(ergodic_joint_eve_rate(&near, &l, mean_g), je.ergodic_rate()) < 1e-3);
        }
    }
}

/// The block constants against the explicit signal model: Eve's coefficients
/// c_s = sqrt(a) h_e, c_z = h_e fwd k_z, d2 = 1 + |h_e fwd|^2 from Rician draws.
#[test]
fn block_constants_are_the_lmmse_sinr_of_the_signal_model() {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(201);
    for i in 0..20_000 {
        let l = links()[i % 3];
        let k = [0.0, db(6.0), db(15.0)][i % 3];
        let g2 = l.pb() * l.h_ab();
        let (h1, h3) = (
            rician_coefficient(&mut rng, k),
            rician_coefficient(&mut rng, k),
        );
        let kz = h1 * g2.sqrt();
        let he = h3 * (l.pa() * l.h_ae()).sqrt();
        let fwd = (1.0 - l.alpha()).sqrt() / (g2 + 1.0).sqrt();
        let mean_g: f64 = 0.3;
        let v1 = cn(&mut rng) * (l.pb() * mean_g).sqrt();
        let explicit = lmmse_sinr_explicit(
            he * l.alpha().sqrt(),
            he * fwd * kz,
            1.0 + (he * fwd).norm_sqr(),
            v1,
        );
        let je = JointEve::with_fading(&l, mean_g, h1.norm_sqr(), h3.norm_sqr());
        let closed = je.sinr(v1.norm_sqr());
        assert!(
            rel(explicit, closed) < 1e-10,
            "{l:?}: {explicit} vs {closed}"
        );
    }
}

/// The default rule against the FINE rule: relative difference <= 1e-6
/// (measured worst printed) over K from -20 to 60 dB, the three links and
/// G2G mean gains from 0 to 1e3.
#[test]
fn default_rule_agrees_with_a_much_finer_rule() {
    let mut worst: f64 = 0.0;
    for i in 0..=16 {
        let k = db(-20.0 + 5.0 * i as f64);
        let (def, fine) = default_and_fine(k);
        for l in links() {
            for mean_g in [0.0, 1e-2, 1.0, 1e3] {
                let (a, b) = (
                    ergodic_joint_eve_rate(&def, &l, mean_g),
                    ergodic_joint_eve_rate(&fine, &l, mean_g),
                );
                let (s, t) = (
                    ergodic_joint_eve_sinr(&def, &l, mean_g),
                    ergodic_joint_eve_sinr(&fine, &l, mean_g),
                );
                assert!(
                    rel(a, b) < 1e-6 && rel(s, t) < 1e-6,
                    "K {k} {l:?} {mean_g}: {a} {b} {s} {t}"
                );
                worst = worst.max(rel(a, b)).max(rel(s, t));
            }
        }
    }
    println!("worst relative difference default vs fine: {worst:e}");
}

/// Brute force: 2e5 draws of (x1, x3) from the pinned model and u ~ Exp(mu),
/// the mean of log2(1 + gamma_J) against the quadrature; z-scores with the
/// sample variance (finite: log2(1 + gamma_J) <= log2(1 + A/C) has all moments).
/// 3 K x 3 links x 2 mean gains = 18 z-scores with |z| < 5: family-wise
/// false-alarm probability <= 18 x 5.7e-7 < 1.1e-5.
#[test]
fn quadrature_matches_brute_force_draws() {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(202);
    let n = 200_000;
    for kdb in [0.0, 6.0, 15.0] {
        let rule = GainRule::rician_db(kdb).unwrap();
        for l in links() {
            for mean_g in [0.1, 1e3] {
                let expected = ergodic_joint_eve_rate(&rule, &l, mean_g);
                let (mut s1, mut s2) = (0.0, 0.0);
                for _ in 0..n {
                    let x1 = rician_coefficient(&mut rng, rule_k(&rule)).norm_sqr();
                    let x3 = rician_coefficient(&mut rng, rule_k(&rule)).norm_sqr();
                    let e: f64 = rng.sample(Exp1);
                    let u = l.pb() * mean_g * e;
                    let y = JointEve::with_fading(&l, mean_g, x1, x3).sinr(u).ln_1p() / 2f64.ln();
                    s1 += y;
                    s2 += y * y;
                }
                let nf = n as f64;
                let mean = s1 / nf;
                let var = (s2 / nf - mean * mean) * nf / (nf - 1.0);
                let z = (mean - expected) / (var / nf).sqrt();
                println!("K {kdb} mean_g {mean_g}: {mean:.6} vs {expected:.6} z {z:.2}");
                assert!(z.abs() < 5.0, "K {kdb} dB {l:?} mean_g {mean_g}: z = {z}");
            }
        }
    }
}

/// The fading path's e^x E1(x) (series up to x < 2, a two-ulp stop beyond)
/// against the closed form's `exp_e1` for x from 1e-6 to 100 and against the
/// asymptotic series sum_k (-1)^k k! / x^(k+1) (20 terms: truncation below
/// 1e-24 relative) from 100 to 1e18 (where `exp_e1` may run its 1000 steps
/// and drift by up to ~1e-13): relative 1e-13.
#[test]
fn fast_exp_e1_matches_the_closed_forms() {
    let asymptotic = |x: f64| {
        let (mut term, mut sum) = (1.0 / x, 0.0);
        for k in 0..20 {
            sum += term;
            term *= -((k + 1) as f64) / x;
        }
        sum
    };
    let mut worst: f64 = 0.0;
    for i in 0..=24000 {
        let x = 10f64.powf(-6.0 + 24.0 * i as f64 / 24000.0);
        let reference = if x < 100.0 { exp_e1(x) } else { asymptotic(x) };
        let d = rel(exp_e1_fast(x), reference);
        worst = worst.max(d);
        assert!(d < 1e-13, "x {x}: {} vs {reference}", exp_e1_fast(x));
    }
    println!("worst relative difference: {worst:e}");
    assert_eq!(exp_e1_fast(0.0), f64::INFINITY);
    assert_eq!(exp_e1_fast(f64::INFINITY), 0.0);
    assert!(exp_e1_fast(-1.0).is_nan());
}

/// Corners of the pinned box (gains 0, 1e-12, 1e15; a in {0, 1}; phase-I SNR
/// mean 0, 1e-12, 1e15; K at -20 dB, 60 dB and LoS): finite, non-negative.
#[test]
fn corners_of_the_box_give_finite_numbers() {
    let gains: [f64; 3] = [0.0, 1e-12, 1e15];
    for kdb in [-20.0, 60.0, f64::INFINITY] {
        let rule = GainRule::rician_db(kdb).unwrap();
        for &g1 in &gains {
            for &g2 in &gains {
                for &g3 in &gains {
                    for a in [0.0, 1.0] {
                        for &mu in &gains {
                            let pb = g2 / g1.max(1e-12);
                            let l = SlotLink::new(1.0, pb, a, g1, g3).unwrap();
                            let mean_g = if pb > 0.0 { mu / pb } else { 0.0 };
                            let r = ergodic_joint_eve_rate(&rule, &l, mean_g);
                            let s = ergodic_joint_eve_sinr(&rule, &l, mean_g);
                            assert!(r.is_finite() && r >= 0.0, "{l:?} {mean_g}: {r}");
                            assert!(s.is_finite() && s >= 0.0, "{l:?} {mean_g}: {s}");
                        }
                    }
                }
            }
        }
    }
}
