//! Short packets under fading, one state per packet (docs/fbl.md section 6):
//! the quadrature against the channel-draw Monte Carlo (|z| < 5), and the
//! average information leakage against a direct numerical integration over
//! the Rician law in polar form (an independent route: no Bessel function,
//! no panels, no grading, no q-transform).

use crate::common::solve;
use rand::SeedableRng;
use rand_xoshiro::Xoshiro256PlusPlus;
use uavsec::model::SlotLink;
use uavsec::model::fading::{GainRule, RuleLayout, sinr_bob_fading, sinr_eve_fading};
use uavsec::model::fbl::{FblTargets, block_error_at, fbl_rates, leakage_at};
use uavsec::model::fbl_fading::{mean_block_error_fading, mean_leakage_fading, mean_leakage_joint};
use uavsec::model::joint_eve_fading::JointEve;
use uavsec::scenario::Scenario;
use uavsec::solver::Scheme;
use uavsec::test_support::sim::fbl::{SlotWorldRef, monte_carlo_slot};

/// E|g_be|^2 of Table 1's Eve (gamma0 / d_be^eta, d_be = 100 m, eta = 3).
const MEAN_G: f64 = 1e8 / 1e6;

/// A spread of sending JTDORA slots of Table 1 (their links and n = 200 rates).
fn jtdora_links() -> Vec<SlotLink> {
    let (sys, sol) = solve(&Scenario::paper(), Scheme::Jtdora);
    let t = targets(200.0);
    (0..sol.schedule.len())
        .map(|n| sol.schedule.link(&sys, n))
        .filter(|l| fbl_rates(l.sinr_bob(), l.sinr_eve(), &t).sends())
        .step_by(8)
        .collect()
}

fn targets(n: f64) -> FblTargets {
    FblTargets {
        blocklength: n,
        epsilon: 1e-3,
        delta: 1e-3,
    }
}

/// Quadrature = channel-draw Monte Carlo (one state per packet, 20 000
/// packets) for Bob (residual 0 and -20 dB), the paper's Eve and the joint
/// Eve at K = 0, 6, 15 dB, with the LoS-designed rates. Each z is ~N(0, 1)
/// (a mean of 20 000 i.i.d. values in [0, 1]; checked only where the mean and
/// its complement are >= 100 / 20 000, so the normal approximation holds);
/// P(|z| > 5) = 5.7e-7 per check, so with at most 108 checks the test fails
/// by chance with probability <= 6.2e-5 (Bonferroni).
#[test]
fn quadrature_equals_channel_draw_monte_carlo() {
    let packets = 20_000u64;
    let links = jtdora_links();
    let t = targets(200.0);
    let (mut checked, mut worst) = (0, 0.0f64);
    for k_db in [0.0, 6.0, 15.0] {
        let rule = GainRule::rician_db(k_db).unwrap();
        let outer =
            GainRule::rician_with_layout(10f64.powf(k_db / 10.0), RuleLayout::FINE).unwrap();
        for rho in [0.0, 0.01] {
            for (i, l) in links.iter().enumerate() {
                let r = fbl_rates(l.sinr_bob(), l.sinr_eve(), &t);
                let w = SlotWorldRef {
                    link: *l,
                    bob_los: 0.0,
                    mean_g: MEAN_G,
                    rule: &rule,
                    joint_rule: &rule,
                    rho,
                    joint: true,
                    n: t.blocklength,
                };
                let seed = ((k_db as u64) << 32) | ((rho > 0.0) as u64 * 1000 + i as u64);
                let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
                let mc = monte_carlo_slot(&mut rng, &w, &r, 1, packets);
                let quad = [
                    mean_block_error_fading(&rule, &outer, l, rho, r.codeword, t.blocklength),
                    mean_leakage_fading(&rule, &outer, l, r.redundancy, t.blocklength),
                    mean_leakage_joint(Some(&rule), l, MEAN_G, r.redundancy, t.blocklength),
                ];
                for (j, ((m, se), q)) in mc.into_iter().zip(quad).enumerate() {
                    let floor = 100.0 / packets as f64;
                    if q < floor || 1.0 - q < floor {
                        continue;
                    }
                    let z = (m - q) / se;
                    assert!(
                        z.abs() < 5.0,
                        "K {k_db} dB rho {rho} link {i} receiver {j}: quadrature {q}, MC {m} +- {se} (z {z})"
                    );
                    worst = worst.max(z.abs());
                    checked += 1;
                }
            }
        }
    }
    assert!(checked >= 40, "only {checked} checks in the normal regime");
    eprintln!("{checked} checks, largest |z| {worst:.2}");
}

/// Nodes and weights of E[phi(X)], X = |sqrt(K) + w|^2 / (K + 1), w ~ CN(0, 1),
/// built directly: the density of r = |sqrt(K) + w| by the trapezoid rule over
/// the angle (periodic, so spectrally accurate), times composite Simpson
/// weights in r over [0, sqrt(K) + 10] with `points` intervals.
fn rician_direct(k: f64, points: usize) -> Vec<(f64, f64)> {
    let sk = k.sqrt();
    let m = points - points % 2;
    let h = (sk + 10.0) / m as f64;
    let thetas = 256;
    let density = |r: f64| {
        let s: f64 = (0..thetas)
            .map(|j| {
                let th = std::f64::consts::TAU * j as f64 / thetas as f64;
                (-(r * r - 2.0 * r * sk * th.cos() + k)).exp()
            })
            .sum();
        r / std::f64::consts::PI * s * std::f64::consts::TAU / thetas as f64
    };
    (0..=m)
        .map(|i| {
            let r = i as f64 * h;
            let c = if i == 0 || i == m {
                1.0
            } else if i % 2 == 1 {
                4.0
            } else {
                2.0
            };
            (r * r / (k + 1.0), c * density(r) * h / 3.0)
        })
        .collect()
}

/// E[phi(X)] by a direct rule.
fn expect_direct(rule: &[(f64, f64)], phi: impl Fn(f64) -> f64) -> f64 {
    rule.iter().map(|&(x, w)| w * phi(x)).sum()
}

/// E over u ~ Exp(mu) of phi(u) directly: composite Simpson in u over [0, 60 mu].
fn exponential_direct(mu: f64, points: usize, phi: impl Fn(f64) -> f64) -> f64 {
    let m = points - points % 2;
    let h = 60.0 * mu / m as f64;
    (0..=m)
        .map(|i| {
            let u = i as f64 * h;
            let c = if i == 0 || i == m {
                1.0
            } else if i % 2 == 1 {
                4.0
            } else {
                2.0
            };
            c * (-u / mu).exp() / mu * phi(u)
        })
        .sum::<f64>()
        * h
        / 3.0
}

/// The paper's Eve's AIL under Rician fading (over x1 and x3), Bob's block
/// error (over x2) and the joint Eve's AIL over the G2G law under LoS, against
/// the direct integrals, at n = 100 and 1000 and K = 0 and 6 dB. The direct
/// rules' own error (Simpson with h <= 8e-4 in r against steps of width at
/// least 0.008; 400 outer intervals changed the result by 1e-12 against 1600)
/// is below 1e-9. With the FINE rule (inside and outside) the quadrature is
/// within 3e-8 of them (measured: at most 5.8e-9): the method converges to the
/// direct value (the simulator uses the FINE rule for these receivers; the
/// default rule was off by up to 3.6e-4 at K = 0 dB, n = 1000). The joint
/// Eve's exponential law has its own rule: within 3e-8.
#[test]
fn average_information_leakage_against_direct_integration() {
    let links = jtdora_links();
    let mut worst = 0.0f64;
    for n in [100.0, 1000.0] {
        let t = targets(n);
        for k_db in [0.0, 6.0] {
            let k = 10f64.powf(k_db / 10.0);
            let (coarse, fine) = (rician_direct(k, 400), rician_direct(k, 20_000));
            let fine_rule = GainRule::rician_with_layout(k, RuleLayout::FINE).unwrap();
            for l in links.iter().step_by(2) {
                let r = fbl_rates(l.sinr_bob(), l.sinr_eve(), &t);
                let direct = expect_direct(&coarse, |x1| {
                    expect_direct(&fine, |x3| {
                        leakage_at(sinr_eve_fading(l, x1, x3), r.redundancy, n)
                    })
                });
                let bler_direct = expect_direct(&fine, |x2| {
                    block_error_at(sinr_bob_fading(l, 0.0, 1.0, x2), r.codeword, n)
                });
                {
                    let (rule, tol) = (&fine_rule, 3e-8);
                    let ail = mean_leakage_fading(rule, rule, l, r.redundancy, n);
                    let bler = mean_block_error_fading(rule, rule, l, 0.0, r.codeword, n);
                    for (what, a, b) in [("AIL", ail, direct), ("BLER", bler, bler_direct)] {
                        let d = (a - b).abs();
                        assert!(
                            d < tol,
                            "n {n} K {k_db} dB {what}: quadrature {a}, direct {b} (tolerance {tol})"
                        );
                        worst = worst.max(d);
                    }
                }
            }
        }
        for l in &links {
            let r = fbl_rates(l.sinr_bob(), l.sinr_eve(), &t);
            let j = JointEve::new(l, MEAN_G);
            let a = mean_leakage_joint(None, l, MEAN_G, r.redundancy, n);
            let b = exponential_direct(j.mu, 200_000, |u| leakage_at(j.sinr(u), r.redundancy, n));
            assert!(
                (a - b).abs() < 3e-8,
                "n {n} joint Eve (LoS): quadrature {a}, direct {b}"
            );
            worst = worst.max((a - b).abs());
        }
    }
    eprintln!("largest difference {worst:.2e}");
}
