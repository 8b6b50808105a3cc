//! Issue 18: Nakagami-m as a gain law (docs/impairments.md section 6). The
//! rule against brute-force numerical integration of the Gamma(m, 1/m)
//! density (trapezoid rule in s = ln x, exponentially accurate for these
//! analytic integrands; Simpson's rule up to the cut for the CDF), against the
//! FINE layout, against Monte-Carlo draws of the law's own sampler, and m = 1
//! against Rayleigh (Rician K = 0) to 1e-10 in every analytic quantity.
//!
//! False alarms: `sampler_moments_and_expectations_match_the_rule` computes 45
//! z-scores with the sample standard deviation of 2e5 i.i.d. draws, |z| < 5
//! each (normal: 5.7e-7), family-wise <= 2.6e-5 (seeds fixed, so reproducible).

use crate::common::draws::random_link;
use rand::prelude::*;
use rand_distr::StandardNormal;
use rand_xoshiro::Xoshiro256PlusPlus;
use uavsec::model::SlotLink;
use uavsec::model::fading::{
    FadingSpec, GainRule, GainSource, RuleLayout, ergodic_rates, sinr_bob_fading, sinr_eve_fading,
};
use uavsec::model::joint_eve_fading::{ergodic_joint_eve_rate, ergodic_joint_eve_sinr};
use uavsec::model::rician_ls::ergodic_bob_ls;
use uavsec::model::rician_outage::secrecy_outage;
use uavsec::test_support::sim::analytic::mean_sinrs;

const SHAPES: [f64; 6] = [0.5, 0.75, 1.0, 2.5, 3.0, 20.0];

/// ln of the Gamma(m, 1/m) density of s = ln x times dx/ds = x.
fn log_density_s(m: f64, s: f64) -> f64 {
    m * m.ln() + m * s - m * s.exp() - libm::lgamma(m)
}

/// E phi(X) by the trapezoid rule in s over [-100, 6] (n = 1500 steps of 0.07:
/// the error of the trapezoid rule for an integrand analytic in a strip of
/// half-width d is ~exp(-2 pi d / h); here d >= 0.2 (the density's width in s
/// at m = 20) for the density and pi for the integrands, so < 1e-14).
fn brute_expect(m: f64, phi: impl Fn(f64) -> f64) -> f64 {
    let (a, b, n) = (-100.0, 6.0, 1500);
    let h = (b - a) / n as f64;
    (0..=n)
        .map(|i| {
            let s = a + h * i as f64;
            let w = if i == 0 || i == n { 0.5 } else { 1.0 };
            w * h * log_density_s(m, s).exp() * phi(s.exp())
        })
        .sum()
}

/// P(X <= x0) by Simpson's rule in s over [-100, ln x0] (n = 200000 panels).
fn brute_cdf(m: f64, x0: f64) -> f64 {
    let (a, b, n) = (-100.0, x0.ln(), 200_000);
    let h = (b - a) / n as f64;
    let f = |s: f64| log_density_s(m, s).exp();
    let mut sum = f(a) + f(b);
    for i in 1..n {
        sum += if i % 2 == 1 { 4.0 } else { 2.0 } * f(a + h * i as f64);
    }
    sum * h / 3.0
}

fn rule(m: f64) -> GainRule {
    GainRule::nakagami(m).unwrap()
}

#[test]
fn moments_and_cdf_match_brute_force_integration() {
    for m in SHAPES.into_iter().chain([100.0, 1e4]) {
        let r = rule(m);
        // For m < 1 the density's corner t^{2m-1} at t = 0 limits the default
        // rule's geometric panels to ~1e-10 (docs/impairments.md section 6).
        let tol = if m < 1.0 { 1e-9 } else { 1e-12 };
        let ex = r.expect(|x| x);
        assert!((ex - 1.0).abs() < tol, "m = {m}: E X - 1 = {:e}", ex - 1.0);
        let ex2 = r.expect(|x| x * x);
        assert!((ex2 - (1.0 + 1.0 / m)).abs() < tol, "m = {m}: E X^2 {ex2}");
        let ctol = if m < 1.0 { 1e-9 } else { 1e-11 };
        if m > 20.0 {
            continue;
        }
        for x0 in [1e-6, 1e-3, 0.1, 0.5, 1.0, 2.0, 5.0] {
            let (a, b) = (r.cdf(x0), brute_cdf(m, x0));
            assert!((a - b).abs() < ctol, "m = {m}, x0 = {x0}: cdf {a} vs {b}");
            let g = r.cdf_by_gauss_legendre(x0);
            assert!(
                (g - b).abs() < ctol,
                "m = {m}, x0 = {x0}: GL cdf {g} vs {b}"
            );
            // Partial expectation E[X 1{X < x0}].
            let (pa, pb) = (r.expect_below(x0, |x| x), {
                let mut v = 0.0;
                let (lo, n) = (-100.0, 200_000);
                let h = (x0.ln() - lo) / n as f64;
                let f = |s: f64| log_density_s(m, s).exp() * s.exp();
                for i in 0..=n {
                    let c = if i == 0 || i == n {
                        1.0
                    } else if i % 2 == 1 {
                        4.0
                    } else {
                        2.0
                    };
                    v += c * f(lo + h * i as f64);
                }
                v * h / 3.0
            });
            assert!((pa - pb).abs() < ctol, "m = {m}, x0 = {x0}: {pa} vs {pb}");
        }
    }
}

#[test]
fn ergodic_rates_match_brute_force_integration() {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(1801);
    let mut worst: f64 = 0.0;
    for m in SHAPES {
        let r = rule(m);
        for _ in 0..6 {
            let l = random_link(&mut rng, -6.0);
            // rho = 0: Bob's rate is a 1-D expectation over x2; Eve's is 2-D (x1, x3).
            let rates = ergodic_rates(&r, &l, 0.0);
            let bob = brute_expect(m, |x2| sinr_bob_fading(&l, 0.0, 1.0, x2).ln_1p())
                / std::f64::consts::LN_2;
            let eve = brute_expect(m, |x1| {
                brute_expect(m, |x3| sinr_eve_fading(&l, x1, x3).ln_1p())
            }) / std::f64::consts::LN_2;
            for (a, b) in [(rates.bob, bob), (rates.eve, eve)] {
                let e = (a - b).abs() / b.abs().max(1e-300);
                worst = worst.max(e);
                assert!(e < 1e-7, "m = {m}: {a} vs {b} ({l:?})");
            }
        }
    }
    println!("worst relative error of the ergodic rates vs brute force: {worst:.2e}");
}

#[test]
fn default_rule_is_within_1e6_of_the_fine_rule() {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(1802);
    let mut worst: f64 = 0.0;
    for m in SHAPES.into_iter().chain([100.0, 1e3, 1e4]) {
        let (d, f) = (
            rule(m),
            GainRule::with_layout(FadingSpec::nakagami(m).unwrap(), RuleLayout::FINE).unwrap(),
        );
        for _ in 0..20 {
            let l = random_link(&mut rng, -12.0);
            for rho in [0.0, 1e-3, 1.0] {
                let (a, b) = (ergodic_rates(&d, &l, rho), ergodic_rates(&f, &l, rho));
                for (u, v) in [(a.bob, b.bob), (a.eve, b.eve)] {
                    let e = (u - v).abs() / v.abs().max(1e-300);
                    worst = worst.max(e);
                    assert!(e < 1e-6, "m = {m}, rho = {rho}: {u} vs {v}");
                }
            }
        }
    }
    println!("worst relative default-vs-FINE difference: {worst:.2e}");
}

/// The law's draws from a test stream (rand_distr's normal, a uniform in (0, 1]).
struct TestSource(Xoshiro256PlusPlus);

impl GainSource for TestSource {
    fn normal(&mut self) -> f64 {
        self.0.sample(StandardNormal)
    }
    fn uniform(&mut self) -> f64 {
        1.0 - self.0.random::<f64>()
    }
}

/// z of the sample mean of `v` against `mu` (sample standard deviation).
fn z(v: &[f64], mu: f64) -> f64 {
    let n = v.len() as f64;
    let mean = v.iter().sum::<f64>() / n;
    let var = v.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / (n - 1.0);
    (mean - mu) / (var / n).sqrt()
}

/// z of the fraction of `hits` in `n` draws against the probability `p`
/// (binomial standard deviation from p, so that p ~ 0 with no hit gives z ~ 0).
fn z_binomial(hits: usize, n: usize, p: f64) -> f64 {
    let n = n as f64;
    (hits as f64 / n - p) / (p * (1.0 - p) / n).sqrt().max(1e-300)
}

#[test]
fn sampler_moments_and_expectations_match_the_rule() {
    let n = 200_000;
    let l = SlotLink::new(1.0, 0.3, 0.6, 2e-8 * 1e7, 3e-9 * 1e7).unwrap();
    for (i, m) in [0.5, 0.75, 1.0, 3.0, 20.0].into_iter().enumerate() {
        let spec = FadingSpec::nakagami(m).unwrap();
        let (law, r) = (spec.law(), rule(m));
        let mut src = TestSource(Xoshiro256PlusPlus::seed_from_u64(7000 + i as u64));
        let draws: Vec<[f64; 3]> = (0..n)
            .map(|_| {
                [
                    law.power_gain(&mut src),
                    law.power_gain(&mut src),
                    law.power_gain(&mut src),
                ]
            })
            .collect();
        let x: Vec<f64> = draws.iter().map(|d| d[0]).collect();
        let mut checks = vec![
            (z(&x, 1.0), "E X"),
            (
                z(&x.iter().map(|v| v * v).collect::<Vec<_>>(), 1.0 + 1.0 / m),
                "E X^2",
            ),
        ];
        for x0 in [0.1, 1.0, 2.0] {
            let hits = x.iter().filter(|&&v| v <= x0).count();
            checks.push((z_binomial(hits, n, r.cdf(x0)), "cdf"));
        }
        let rho = 1e-2;
        let rates = ergodic_rates(&r, &l, rho);
        let (gb, ge) = mean_sinrs(&r, &l, rho);
        let bob: Vec<f64> = draws
            .iter()
            .map(|d| sinr_bob_fading(&l, rho, d[0], d[1]))
            .collect();
        let eve: Vec<f64> = draws
            .iter()
            .map(|d| sinr_eve_fading(&l, d[0], d[2]))
            .collect();
        let log2 = |v: &[f64]| {
            v.iter()
                .map(|g| g.ln_1p() / std::f64::consts::LN_2)
                .collect::<Vec<_>>()
        };
        checks.push((z(&log2(&bob), rates.bob), "E log2(1+gB)"));
        checks.push((z(&log2(&eve), rates.eve), "E log2(1+gE)"));
        checks.push((z(&bob, gb), "E gB"));
        checks.push((z(&eve, ge), "E gE"));
        // Outage at a target near the median secrecy rate.
        let target = 0.5 * (rates.bob - rates.eve).max(0.05);
        let hits = bob
            .iter()
            .zip(&eve)
            .filter(|&(&b, &e)| 0.5 * (b.ln_1p() - e.ln_1p()) / std::f64::consts::LN_2 < target)
            .count();
        checks.push((
            z_binomial(hits, n, secrecy_outage(&r, &l, rho, target)),
            "outage",
        ));
        for (zv, what) in checks {
            // |z| < 5: P <= 5.7e-7 per check (module docs).
            assert!(zv.abs() < 5.0, "m = {m}: {what} z = {zv}");
        }
    }
}

/// |a - b| <= 1e-10 max(1, |b|).
fn close(a: f64, b: f64, what: &str) {
    assert!(
        (a - b).abs() <= 1e-10 * b.abs().max(1.0),
        "{what}: Nakagami m = 1 {a} vs Rician K = 0 {b}"
    );
}

#[test]
fn m_1_equals_rayleigh_to_1e10() {
    let (n, k) = (rule(1.0), GainRule::rician(0.0).unwrap());
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(1804);
    for x0 in [1e-8, 1e-3, 0.1, 1.0, 3.0, 20.0] {
        close(n.cdf(x0), k.cdf(x0), "cdf");
        close(n.cdf(x0), 1.0 - (-x0).exp(), "Rayleigh cdf");
    }
    for _ in 0..40 {
        let l = random_link(&mut rng, -12.0);
        for rho in [0.0, 1e-3, 1.0] {
            let (a, b) = (ergodic_rates(&n, &l, rho), ergodic_rates(&k, &l, rho));
            close(a.bob, b.bob, "E log2(1+gB)");
            close(a.eve, b.eve, "E log2(1+gE)");
            let (a, b) = (mean_sinrs(&n, &l, rho), mean_sinrs(&k, &l, rho));
            close(a.0, b.0, "E gB");
            close(a.1, b.1, "E gE");
            for target in [0.0, 0.1, 1.0] {
                let (a, b) = (
                    secrecy_outage(&n, &l, rho, target),
                    secrecy_outage(&k, &l, rho, target),
                );
                close(a, b, "outage");
            }
        }
        for mean_g in [0.0, 1e-3, 1.0, 1e3] {
            close(
                ergodic_joint_eve_rate(&n, &l, mean_g),
                ergodic_joint_eve_rate(&k, &l, mean_g),
                "joint Eve rate",
            );
            close(
                ergodic_joint_eve_sinr(&n, &l, mean_g),
                ergodic_joint_eve_sinr(&k, &l, mean_g),
                "joint Eve SINR",
            );
        }
        for len in [2.0, 10.0, 100.0] {
            let (a, b) = (ergodic_bob_ls(&n, &l, len), ergodic_bob_ls(&k, &l, len));
            close(a.sinr, b.sinr, "E gamma_LS");
            close(a.rate, b.rate, "E log2(1+gamma_LS)");
            close(a.mse, b.mse, "E MSE_LS");
        }
    }
}

#[test]
fn the_spec_checks_its_range() {
    for m in [0.49, 0.0, -1.0, f64::NAN, 1e4 * 1.0001, f64::INFINITY] {
        assert!(FadingSpec::nakagami(m).is_none(), "{m}");
    }
    for m in [0.5, 1.0, 1e4] {
        assert!(FadingSpec::nakagami(m).unwrap().is_faded());
    }
    assert!(!FadingSpec::rician(f64::INFINITY).unwrap().is_faded());
    assert!(FadingSpec::rician(-1.0).is_none());
}
