//! Rician fading: the quadrature building blocks against independent routes,
//! the ergodic rates against a much finer rule over the pinned box and against
//! brute-force channel draws, the K = +inf reduction to the LoS closed forms,
//! and the secrecy outage against brute force.

use crate::common;
use crate::common::draws::rule_k;
use common::draws::{db, default_and_fine, random_link, rel};
use rand::prelude::*;
use rand_distr::StandardNormal;
use rand_xoshiro::Xoshiro256PlusPlus;
use uavsec::model::SlotLink;
use uavsec::model::fading::*;
use uavsec::model::impairments::sinr_bob_residual;
use uavsec::model::quadrature::{bessel_i0_scaled, gauss_legendre};
use uavsec::model::rician_outage::secrecy_outage;

#[test]
fn gauss_legendre_is_exact_for_polynomials() {
    for m in [1usize, 2, 5, 12, 24, 40] {
        let (x, w) = gauss_legendre(m);
        for k in 0..2 * m {
            let q: f64 = x.iter().zip(&w).map(|(x, w)| w * x.powi(k as i32)).sum();
            let exact = if k % 2 == 1 {
                0.0
            } else {
                2.0 / (k as f64 + 1.0)
            };
            assert!((q - exact).abs() < 1e-14, "m {m} k {k}: {q} vs {exact}");
        }
    }
}

/// I0(x) e^{-x} = (1/pi) int_0^pi e^{x (cos t - 1)} dt by the trapezoid rule,
/// which converges geometrically for this smooth periodic integrand.
fn i0e_trapezoid(x: f64) -> f64 {
    let n = 20_000;
    let h = std::f64::consts::PI / n as f64;
    let f = |t: f64| (x * (t.cos() - 1.0)).exp();
    let inner: f64 = (1..n).map(|i| f(i as f64 * h)).sum();
    (inner + 0.5 * (f(0.0) + f(std::f64::consts::PI))) * h / std::f64::consts::PI
}

#[test]
fn scaled_bessel_matches_its_integral_form() {
    let mut worst: f64 = 0.0;
    for i in 0..=120 {
        let x = 10f64.powf(-3.0 + 7.0 * i as f64 / 120.0);
        worst = worst.max(rel(bessel_i0_scaled(x), i0e_trapezoid(x)));
    }
    for x in [29.999, 30.0, 30.001] {
        worst = worst.max(rel(bessel_i0_scaled(x), i0e_trapezoid(x)));
    }
    assert!(worst < 1e-13, "worst relative error {worst}");
    assert_eq!(bessel_i0_scaled(0.0), 1.0);
}

#[test]
fn rule_reproduces_the_moments_and_the_rayleigh_cdf() {
    for i in 0..=16 {
        let k = db(-20.0 + 5.0 * i as f64);
        let rule = GainRule::rician(k).unwrap();
        let m1 = rule.expect(|x| x);
        let m2 = rule.expect(|x| x * x);
        // E|sqrt K + w|^2 = K + 1, E|sqrt K + w|^4 = K^2 + 4K + 2.
        assert!(rel(m1, 1.0) < 1e-13, "K {k}: E X = {m1}");
        assert!(rel(m2, (k * k + 4.0 * k + 2.0) / ((k + 1.0) * (k + 1.0))) < 1e-12);
        let mut prev = 0.0;
        for j in 0..200 {
            let c = rule.cdf(j as f64 * 0.02);
            assert!(c >= prev && c <= 1.0);
            prev = c;
        }
    }
    let ray = GainRule::rician(0.0).unwrap();
    for j in 1..200 {
        let x = j as f64 * 0.05;
        assert!((ray.cdf(x) - (-(-x).exp_m1())).abs() < 1e-13, "x {x}");
    }
    assert!(GainRule::rician(f64::NAN).is_none() && GainRule::rician(-1.0).is_none());
}

#[test]
fn infinite_k_gives_the_los_closed_forms() {
    let los = GainRule::rician_db(f64::INFINITY).unwrap();
    let near = GainRule::rician(1e9).unwrap();
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(11);
    for _ in 0..2000 {
        let l = random_link(&mut rng, -27.0);
        let rho = [0.0, 1e-3, 1.0][rng.random_range(0..3)];
        let r = ergodic_secrecy_rate(&los, &l, rho);
        if rho == 0.0 {
            assert!(rel(r, l.secrecy_rate()) < 1e-12);
        }
        let e = ergodic_rates(&los, &l, rho);
        assert!(rel(e.eve, l.sinr_eve().ln_1p() / 2f64.ln()) < 1e-12);
        assert!(rel(e.bob, sinr_bob_residual(&l, rho).ln_1p() / 2f64.ln()) < 1e-12);
        // Instantaneous forms at unit gains are the LoS SINRs.
        assert!(rel(sinr_eve_fading(&l, 1.0, 1.0), l.sinr_eve()) < 1e-12);
        assert!(
            rel(
                sinr_bob_fading(&l, rho, 1.0, 1.0),
                sinr_bob_residual(&l, rho)
            ) < 1e-12
        );
        // Continuity: K = 1e9 is within O(1/sqrt K) of LoS.
        let en = ergodic_rates(&near, &l, rho);
        assert!((en.bob - e.bob).abs() <= 1e-3 * (e.bob + 1e-300) + 1e-300);
        assert!((en.eve - e.eve).abs() <= 1e-3 * (e.eve + 1e-300) + 1e-300);
        let target = 0.5 * (e.bob - e.eve);
        let o = secrecy_outage(&los, &l, rho, (target + 0.01).max(0.0));
        assert!(o == 0.0 || o == 1.0);
    }
}

/// The default rule against the FINE rule (4x the nodes per unit of r, a wider
/// tail) at the corners of the pinned box and at random interior points:
/// every expectation agrees to 1e-6 relative (measured worst is printed).
#[test]
fn default_rule_agrees_with_a_much_finer_rule_over_the_box() {
    let gains = [1e-12, 1e-3, 1.0, 1e4, 1e15];
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(12);
    let mut worst: f64 = 0.0;
    for i in 0..=16 {
        let k = db(-20.0 + 5.0 * i as f64);
        let (def, fine) = default_and_fine(k);
        for case in 0..30 {
            let mut l = random_link(&mut rng, -27.0);
            if case < 20 {
                // Corners: every gain at an end or an interior decade of the box.
                let alpha = [0.02, 0.5, 0.98, 1.0][case % 4];
                let h_ab = gains[rng.random_range(0..5)];
                let pb = gains[rng.random_range(0..5)] / h_ab;
                let h_ae = gains[rng.random_range(0..5)];
                l = SlotLink::new(1.0, pb, alpha, h_ab, h_ae).unwrap();
            }
            let rho = [0.0, 1e-3, 1.0][case % 3];
            let (a, b) = (ergodic_rates(&def, &l, rho), ergodic_rates(&fine, &l, rho));
            let (eb, ee) = (rel(a.bob, b.bob), rel(a.eve, b.eve));
            assert!(
                eb < 1e-6 && ee < 1e-6,
                "K {k}, {l:?}, rho {rho}: {a:?} vs {b:?}"
            );
            worst = worst.max(eb).max(ee);
        }
    }
    println!("worst relative difference default vs fine: {worst:e}");
}

/// Normalised power |sqrt(K) + w|^2 / (K + 1) of one draw, w ~ CN(0,1).
fn draw(rng: &mut impl Rng, k: f64) -> f64 {
    let (re, im): (f64, f64) = (rng.sample(StandardNormal), rng.sample(StandardNormal));
    let (re, im) = (k.sqrt() + re * 0.5f64.sqrt(), im * 0.5f64.sqrt());
    (re * re + im * im) / (k + 1.0)
}

fn z_score(sum: f64, sum_sq: f64, n: f64, mean: f64) -> f64 {
    let avg = sum / n;
    let var = (sum_sq / n - avg * avg) * n / (n - 1.0);
    (avg - mean) / (var / n).sqrt()
}

/// Quadrature against brute-force channel draws: per (K, link), the means of
/// log2(1 + gamma_B), log2(1 + gamma_E) and of the outage indicator over 2e5
/// i.i.d. draws (finite variances), z-scores with the sample variance. 5 K x
/// 3 links x 3 = 45 z-scores with |z| < 5: family-wise false-alarm
/// probability <= 45 * 5.7e-7 < 3e-5.
#[test]
fn quadrature_matches_brute_force_channel_draws() {
    let links = [
        SlotLink::new(1e-3, 2e-3, 0.6, 1e4, 2e3).unwrap(),
        SlotLink::new(4e-3, 1e-4, 0.3, 1e6, 1e7).unwrap(),
        SlotLink::new(1.0, 1.0, 0.9, 1e2, 1e-1).unwrap(),
    ];
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(20261214);
    let n = 200_000;
    for kdb in [-20.0, 0.0, 6.0, 15.0, 30.0] {
        let rule = GainRule::rician_db(kdb).unwrap();
        for (li, l) in links.iter().enumerate() {
            let rho = 1e-2;
            let e = ergodic_rates(&rule, l, rho);
            let target = 0.5 * (e.bob - e.eve).abs().max(0.05);
            let p_out = secrecy_outage(&rule, l, rho, target);
            let mut s = [[0.0f64; 2]; 3];
            for _ in 0..n {
                let (x1, x2, x3) = (
                    draw(&mut rng, rule_k(&rule)),
                    draw(&mut rng, rule_k(&rule)),
                    draw(&mut rng, rule_k(&rule)),
                );
                let b = sinr_bob_fading(l, rho, x1, x2).ln_1p() / 2f64.ln();
                let v = sinr_eve_fading(l, x1, x3).ln_1p() / 2f64.ln();
                let out = if 0.5 * (b - v) < target { 1.0 } else { 0.0 };
                for (i, y) in [b, v, out].into_iter().enumerate() {
                    s[i][0] += y;
                    s[i][1] += y * y;
                }
            }
            let nf = n as f64;
            let z = [
                z_score(s[0][0], s[0][1], nf, e.bob),
                z_score(s[1][0], s[1][1], nf, e.eve),
                z_score(s[2][0], s[2][1], nf, p_out),
            ];
            for (i, zi) in z.iter().enumerate() {
                assert!(
                    zi.abs() < 5.0,
                    "K {kdb} dB, link {li}, quantity {i}: z = {zi} (p_out {p_out})"
                );
            }
        }
    }
}

/// The outage probability by the default rule against the FINE rule
/// (absolute difference; measured worst printed).
#[test]
fn outage_agrees_with_a_much_finer_rule() {
    let links = [
        SlotLink::new(4e-3, 1e-4, 0.3, 1e6, 1e7).unwrap(),
        SlotLink::new(1e-3, 2e-3, 0.6, 1e4, 2e3).unwrap(),
    ];
    let mut worst: f64 = 0.0;
    for (kdb, rho, li, target) in [
        (-20.0, 1e-2, 0, 1.75),
        (6.0, 0.0, 1, 0.5),
        (60.0, 1e-2, 1, 0.9),
        (15.0, 1.0, 0, 0.2),
    ] {
        let k = db(kdb);
        let (def, fine) = default_and_fine(k);
        let (a, b) = (
            secrecy_outage(&def, &links[li], rho, target),
            secrecy_outage(&fine, &links[li], rho, target),
        );
        assert!((a - b).abs() < 1e-6, "K {kdb} dB rho {rho}: {a} vs {b}");
        worst = worst.max((a - b).abs());
    }
    println!("worst outage difference default vs fine: {worst:e}");
}

/// Corners of the pinned box (gains 0, 1e-12, 1e15; a in {0, 1}; rho in {0, 1};
/// K at -20 dB, 60 dB and LoS; R_s in {0, 1}): every output finite and in range.
#[test]
fn corners_of_the_box_give_finite_numbers() {
    let gains: [f64; 3] = [0.0, 1e-12, 1e15];
    let mut n_outage = 0;
    for kdb in [-20.0, 60.0, f64::INFINITY] {
        let rule = GainRule::rician_db(kdb).unwrap();
        for (i, &g1) in gains.iter().enumerate() {
            for (j, &g2) in gains.iter().enumerate() {
                for (m, &g3) in gains.iter().enumerate() {
                    for a in [0.0, 1.0] {
                        for rho in [0.0, 1.0] {
                            let l = SlotLink::new(1.0, g2 / g1.max(1e-12), a, g1, g3).unwrap();
                            let e = ergodic_rates(&rule, &l, rho);
                            let r = ergodic_secrecy_rate(&rule, &l, rho);
                            assert!(
                                e.bob.is_finite() && e.eve.is_finite() && r.is_finite() && r >= 0.0,
                                "{l:?}"
                            );
                            if (i + j + m) % 4 == 0 {
                                for rs in [0.0, 1.0] {
                                    let o = secrecy_outage(&rule, &l, rho, rs);
                                    assert!(
                                        (0.0..=1.0).contains(&o),
                                        "{l:?} rho {rho} rs {rs}: {o}"
                                    );
                                    n_outage += 1;
                                }
                            }
                        }
                    }
                }
            }
        }
    }
    assert!(n_outage > 0);
    // No Bob signal and no Eve signal: gamma_B = gamma_E = 0, never an outage at R_s = 0.
    let l = SlotLink::new(0.0, 1.0, 0.5, 1.0, 1.0).unwrap();
    assert_eq!(
        secrecy_outage(&GainRule::rician_db(0.0).unwrap(), &l, 0.0, 0.0),
        0.0
    );
    assert_eq!(
        secrecy_outage(&GainRule::rician_db(0.0).unwrap(), &l, 0.0, 0.1),
        1.0
    );
}

/// An absurd but allowed K-factor (up to 1e300 dB, and the overflow to +inf)
/// is the LoS point mass: finite, and the LoS closed forms exactly (it was NaN
/// from about 400 dB before the point-mass limit).
#[test]
fn huge_k_factors_are_the_los_point_mass() {
    use uavsec::model::fading::{GainRule, ergodic_secrecy_rate};
    let sys = uavsec::scenario::Scenario::paper().system().unwrap();
    let traj = uavsec::model::baseline_trajectory(&sys);
    let sched = uavsec::model::Schedule::try_constant(
        &traj,
        sys.budget().pa_bar(),
        sys.budget().pb_bar(),
        0.6,
    )
    .unwrap();
    let los = GainRule::rician(f64::INFINITY).unwrap();
    for k_db in [330.0, 400.0, 1000.0, 1e300] {
        let rule = GainRule::rician_db(k_db).unwrap();
        assert!(rule.is_los(), "{k_db} dB");
        for n in [0, 40, 99] {
            let l = sched.link(&sys, n);
            for rho in [0.0, 1e-3] {
                let (a, b) = (
                    ergodic_secrecy_rate(&rule, &l, rho),
                    ergodic_secrecy_rate(&los, &l, rho),
                );
                assert!(a.is_finite() && a.to_bits() == b.to_bits(), "{k_db} dB");
            }
        }
    }
}
