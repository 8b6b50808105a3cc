//! The joint (phase I + II) Eve: closed form vs brute force, ergodic average vs
//! quadrature, and the Monte-Carlo against the analytic average.

use crate::common;
use common::*;
use nalgebra::{Matrix2, Vector2};
use num_complex::Complex64;
use rand::{RngExt, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;
use uavsec::model::{Schedule, SlotLink};
use uavsec::sim::JointEve;
use uavsec::sim::{EveMode, simulate_schedule};
use uavsec::test_support::sim::joint_eve::{exp_e1, lmmse_combiner};

/// h^H R^{-1} h from the explicit mixing of (z, nu_a, nu_e1, nu_e2) into (y1, y2).
/// `p1`, `p2`: the LoS phases of Alice-Eve and Alice-Bob.
fn brute_force(l: &SlotLink, g: Complex64, p1: f64, p2: f64) -> f64 {
    let (pa, pb, a, h_ab, h_ae) = (l.pa(), l.pb(), l.alpha(), l.h_ab(), l.h_ae());
    let he = Complex64::from_polar((pa * h_ae).sqrt(), p1);
    let kz = Complex64::from_polar((pb * h_ab).sqrt(), p2);
    let fwd = (1.0 - a).sqrt() / (pb * h_ab + 1.0).sqrt();
    let zero = Complex64::new(0.0, 0.0);
    let one = Complex64::new(1.0, 0.0);
    // rows: y1, y2; columns: z, nu_a, nu_e1, nu_e2
    let gm = [
        [g * pb.sqrt(), zero, one, zero],
        [he * fwd * kz, he * fwd, zero, one],
    ];
    let mut r = Matrix2::<Complex64>::zeros();
    for i in 0..2 {
        for j in 0..2 {
            r[(i, j)] = (0..4).map(|k| gm[i][k] * gm[j][k].conj()).sum();
        }
    }
    let h = Vector2::new(zero, he * a.sqrt());
    let rinv = r.try_inverse().unwrap();
    (h.adjoint() * rinv * h)[(0, 0)].re
}

#[test]
fn closed_form_matches_brute_force_lmmse() {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(99);
    for _ in 0..500 {
        let pa = 10f64.powf(rng.random_range(-5.0..-1.0));
        let pb = 10f64.powf(rng.random_range(-5.0..-1.0));
        let a: f64 = rng.random_range(0.0..1.0);
        let h_ab = 10f64.powf(rng.random_range(2.0..5.0));
        let h_ae = 10f64.powf(rng.random_range(2.0..5.0));
        let g = Complex64::new(rng.random_range(-3.0..3.0), rng.random_range(-3.0..3.0));
        let (p1, p2) = (rng.random_range(-3.0..3.0), rng.random_range(-3.0..3.0));
        let bf = brute_force(&SlotLink::new(pa, pb, a, h_ab, h_ae).unwrap(), g, p1, p2);
        let link = SlotLink::new(pa, pb, a, h_ab, h_ae).unwrap();
        let je = JointEve::new(&link, 1.0);
        let cf = je.sinr(pb * g.norm_sqr());
        assert!(
            (cf - bf).abs() <= 1e-9 * bf.max(1e-12),
            "closed form {cf} vs brute force {bf}"
        );
        // The combiner used by the simulator gives the same SINR.
        let he = Complex64::from_polar((pa * h_ae).sqrt(), p1);
        let kz = Complex64::from_polar((pb * h_ab).sqrt(), p2);
        let fwd = (1.0 - a).sqrt() / (pb * h_ab + 1.0).sqrt();
        let (_, gw) = lmmse_combiner(
            he * a.sqrt(),
            he * fwd * kz,
            1.0 + (he * fwd).norm_sqr(),
            g * pb.sqrt(),
        );
        assert!((gw - bf).abs() <= 1e-9 * bf.max(1e-12));
        // u = 0 is the paper's Eve.
        assert!((je.sinr(0.0) - link.sinr_eve()).abs() <= 1e-12 * link.sinr_eve().max(1e-300));
    }
}

/// Simpson integration of E[phi(u)], u ~ Exp(mean mu).
fn expect_exp(mu: f64, phi: impl Fn(f64) -> f64) -> f64 {
    let n = 400_000;
    let tmax = 60.0;
    let h = tmax / n as f64;
    let f = |t: f64| phi(mu * t) * (-t).exp();
    let mut s = f(0.0) + f(tmax);
    for k in 1..n {
        s += f(k as f64 * h) * if k % 2 == 1 { 4.0 } else { 2.0 };
    }
    s * h / 3.0
}

#[test]
fn ergodic_averages_match_quadrature() {
    for x in [0.01, 0.5, 0.999, 1.0, 3.0, 40.0, 1e4] {
        let q = expect_exp(1.0, |u| 1.0 / (x + u));
        assert!(
            (exp_e1(x) - q).abs() < 1e-8 * q,
            "f({x}) = {} vs {q}",
            exp_e1(x)
        );
    }
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(5);
    for _ in 0..50 {
        let link = SlotLink::new(
            rng.random_range(1e-4..2e-3),
            rng.random_range(1e-4..2e-3),
            rng.random_range(0.0..1.0),
            10f64.powf(rng.random_range(3.0..4.5)),
            10f64.powf(rng.random_range(3.0..4.5)),
        )
        .unwrap();
        let je = JointEve::new(&link, 10f64.powf(rng.random_range(-3.0..4.0)));
        let qr = expect_exp(je.mu, |u| je.sinr(u).ln_1p() / std::f64::consts::LN_2);
        let qs = expect_exp(je.mu, |u| je.sinr(u));
        assert!(
            (je.ergodic_rate() - qr).abs() < 1e-8 * qr.max(1e-12),
            "{je:?}"
        );
        assert!(
            (je.ergodic_sinr() - qs).abs() < 1e-8 * qs.max(1e-12),
            "{je:?}"
        );
    }
}

/// Every 5th slot of ANERA (20 slots along the whole trajectory).
fn sampled_anera(sys: &uavsec::model::System) -> Schedule {
    let s = anera(sys);
    let idx: Vec<usize> = (0..s.len()).step_by(5).collect();
    let pick = |v: &[f64]| idx.iter().map(|&k| v[k]).collect();
    Schedule::new(
        pick(s.x()),
        pick(s.y()),
        pick(s.pa()),
        pick(s.pb()),
        pick(s.alpha()),
    )
    .unwrap()
}

fn check_joint(eta: f64, g2g_scale: f64) {
    let sys = system_with_eta(eta);
    let sched = sampled_anera(&sys);
    let mut cfg = config(100_000);
    cfg.g2g_scale = g2g_scale;
    let rep = simulate_schedule(&sys, &sched, &cfg, None).unwrap();
    let (emp, se, ana) = (
        rep.asr_joint_eve_signed_empirical.unwrap(),
        rep.asr_joint_eve_stderr.unwrap(),
        rep.asr_joint_eve_signed_analytic.unwrap(),
    );
    // False alarm: |z| >= 5 has probability 5.7e-7 for a normal z (per check).
    assert!(
        (emp - ana).abs() < 5.0 * se,
        "eta {eta} x{g2g_scale}: {emp} +- {se} vs {ana}"
    );
    // Family of 4 x 20 batch-means z (t with 49 df): P(max |z| >= 6) <= 80 x 2.3e-7 = 2e-5.
    assert!(rep.max_abs_z < 6.0, "eta {eta}: max |z| {}", rep.max_abs_z);
    // Pooled ergodic rate of the joint Eve.
    let d: f64 = rep
        .per_slot
        .iter()
        .map(|r| r.rate_j_empirical.unwrap() - r.rate_j_analytic.unwrap())
        .sum();
    let v: f64 = rep
        .per_slot
        .iter()
        .map(|r| r.rate_j_stderr.unwrap().powi(2))
        .sum();
    // False alarm: |z| >= 5 has probability 5.7e-7 for a normal z (per check).
    assert!(
        d.abs() < 5.0 * v.sqrt(),
        "eta {eta}: pooled rate_j diff {d} vs se {}",
        v.sqrt()
    );
    // The joint Eve is never worse than the baseline Eve.
    for r in &rep.per_slot {
        assert!(r.rate_j_analytic.unwrap() >= r.rate_e_analytic - 1e-15);
    }
}

#[test]
fn joint_eve_mc_matches_analytic_eta_2_5() {
    check_joint(2.5, 1.0);
}

#[test]
fn joint_eve_mc_matches_analytic_eta_3() {
    check_joint(3.0, 1.0);
}

#[test]
fn joint_eve_mc_matches_analytic_eta_4() {
    check_joint(4.0, 1.0);
}

#[test]
fn joint_eve_mc_matches_analytic_strong_g2g() {
    // E|g_be|^2 x 1000 (Eve much closer to Bob): the AN is largely removed.
    check_joint(3.0, 1000.0);
}

#[test]
fn zero_g2g_reduces_to_baseline_eve() {
    let sys = paper_system();
    let sched = sampled_anera(&sys);
    let mut cfg = config(50_000);
    cfg.g2g_scale = 0.0;
    cfg.eve = EveMode::Both;
    let rep = simulate_schedule(&sys, &sched, &cfg, None).unwrap();
    let ana = rep.asr_joint_eve_analytic.unwrap();
    assert!(
        (ana - rep.asr_analytic).abs() <= 1e-12,
        "{ana} vs {}",
        rep.asr_analytic
    );
    for r in &rep.per_slot {
        assert!((r.rate_j_analytic.unwrap() - r.rate_e_analytic).abs() <= 1e-12);
        assert!(
            (r.gamma_j_analytic.unwrap() - r.gamma_e_analytic).abs() <= 1e-12 * r.gamma_e_analytic
        );
    }
    let (emp, se) = (
        rep.asr_joint_eve_signed_empirical.unwrap(),
        rep.asr_joint_eve_stderr.unwrap(),
    );
    // False alarm: |z| >= 5 has probability 5.7e-7 for a normal z (per check).
    assert!(
        (emp - rep.asr_signed_analytic).abs() < 5.0 * se,
        "{emp} +- {se} vs {}",
        rep.asr_signed_analytic
    );
}
