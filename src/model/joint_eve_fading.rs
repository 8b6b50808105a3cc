//! The joint Eve (LMMSE combining of her phase-I and phase-II observations):
//! the closed forms under the paper's channels (LoS air-to-ground links,
//! Rayleigh G2G link) and their expectation under Rician block fading of the
//! air-to-ground links (docs/joint-eve.md; docs/impairments.md section 4).
//!
//! ## Derivation (see also `docs/joint-eve.md`)
//!
//! Per symbol, with `g2 = Pb h_ab`, `g3 = Pa h_ae`, `a = alpha`, unit-power
//! s, z ~ CN(0,1) and unit noises, Eve observes
//!
//! ```text
//! y1 = sqrt(Pb) g_be z + nu_e1
//! y2 = c_s s + c_z z + c_n nu_a + nu_e2,
//! c_s = sqrt(a g3) e^{j phi_ae},  c_z = sqrt((1-a) g3 g2 / (g2+1)) e^{j(phi_ae+phi_ab)},
//! c_n = sqrt((1-a) g3 / (g2+1)) e^{j phi_ae}.
//! ```
//!
//! So `y = h s + v z + n` with `h = (0, c_s)`, `v = (sqrt(Pb) g_be, c_z)` and
//! noise covariance `D = diag(1, d2)`, `d2 = 1 + |c_n|^2`. The interference
//! plus noise covariance is `R = v v^H + D` (z is common to both entries).
//! Eve knows her channels (g_be, phases, gains) but not z. The LMMSE (= max
//! SINR) combiner `w = R^{-1} h` gives `gamma_J = h^H R^{-1} h`; with the
//! Sherman-Morrison formula,
//!
//! ```text
//! gamma_J = |c_s|^2/d2 - |c_s|^2 |c_z|^2 / (d2^2 (1 + u + |c_z|^2/d2)),   u = Pb |g_be|^2
//!         = A (1+u) / (C (1+u) + D),
//! A = a g3,   C = 1 + (1-a) g3 / (g2+1),   D = (1-a) g3 g2 / (g2+1).
//! ```
//!
//! At u = 0, `C + D = 1 + (1-a) g3`: gamma_J reduces to the paper's gamma_E.
//! As u -> oo, gamma_J -> a g3 / C: Eve removes the AN and keeps only the
//! forwarded copy of nu_a.
//!
//! ## Ergodic averages over u ~ Exp(mean mu), mu = Pb gamma0 / d_be^eta
//!
//! With `f(x) = e^x E1(x)` and, for c > 0, `E ln(c + u) = ln c + f(c/mu)` and
//! `E[1/(c + u)] = f(c/mu) / mu`:
//!
//! ```text
//! 1 + gamma_J = ((C+A)(1+u) + D) / (C(1+u) + D)
//! E ln(1 + gamma_J) = ln((C+A+D)/(C+D)) + f(c1/mu) - f(c2/mu),  c1 = 1 + D/(C+A),  c2 = 1 + D/C
//! E gamma_J         = (A/C) (1 - (D/C) f(c2/mu) / mu)
//! ```
//!
//! (mu = 0 gives the u = 0 values; f(oo) = 0, f(x)/mu -> 1/c.) The joint-Eve
//! secrecy rate of a slot is `0.5 [log2(1 + gamma_B) - E log2(1 + gamma_J)]^+`
//! (codewords span many coherence blocks).
//!
//! ## Under Rician fading of the air-to-ground links
//!
//! With the normalised gains `x1 = |h1|^2/h_ab` (Bob -> Alice, band I) and
//! `x3 = |h3|^2/h_ae` (Alice -> Eve), and Alice's large-scale normalisation
//! `1/(g2+1)`, the block's constants are `A = a g3 x3`,
//! `C = 1 + (1-a) g3 x3/(g2+1)`, `D = (1-a) g3 x3 g2 x1/(g2+1)`; u stays
//! independent. So the ergodic rate is the expectation over (x1, x3) of the
//! closed form above with those constants, by the 2-D rule.

use super::SlotLink;
use super::fading::GainRule;
use std::f64::consts::LN_2;

/// `f(x) = e^x E1(x)` for x >= 0: series for x < 1, Lentz continued fraction
/// otherwise; the limits f(0) = +inf and f(+inf) = 0 are returned exactly, and
/// NaN (never a panic) for x < 0 or NaN, where f is not defined.
pub fn exp_e1(x: f64) -> f64 {
    if x.is_nan() || x < 0.0 {
        return f64::NAN;
    }
    if x == 0.0 {
        return f64::INFINITY;
    }
    if x.is_infinite() {
        return 0.0;
    }
    if x < 1.0 {
        let euler = 0.577_215_664_901_532_9;
        let mut sum = 0.0;
        let mut term = 1.0;
        for k in 1..200 {
            term *= -x / k as f64;
            let t = -term / k as f64;
            sum += t;
            if t.abs() < 1e-17 * sum.abs() {
                break;
            }
        }
        (-euler - x.ln() + sum) * x.exp()
    } else {
        let tiny = 1e-300;
        let mut b = x + 1.0;
        let mut c = 1.0 / tiny;
        let mut d = 1.0 / b;
        let mut h = d;
        for i in 1..1000 {
            let an = -((i * i) as f64);
            b += 2.0;
            d = 1.0 / (an * d + b);
            c = b + an / c;
            let del = c * d;
            h *= del;
            if (del - 1.0).abs() < 1e-16 {
                break;
            }
        }
        h
    }
}

/// The slot constants of the joint-Eve closed form.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointEve {
    /// A = a g3.
    pub a: f64,
    /// C = 1 + (1-a) g3 / (g2+1).
    pub c: f64,
    /// D = (1-a) g3 g2 / (g2+1).
    pub d: f64,
    /// Mean of u = Pb |g_be|^2.
    pub mu: f64,
}

impl JointEve {
    /// From the slot link and the mean G2G gain E|g_be|^2.
    pub fn new(link: &SlotLink, g2g_mean: f64) -> Self {
        let g2 = link.pb * link.h_ab;
        let g3 = link.pa * link.h_ae;
        let b = (1.0 - link.alpha) * g3;
        JointEve {
            a: link.alpha * g3,
            c: 1.0 + b / (g2 + 1.0),
            d: b * g2 / (g2 + 1.0),
            mu: link.pb * g2g_mean,
        }
    }

    /// Instantaneous gamma_J at phase-I SNR u = Pb |g_be|^2.
    pub fn sinr(&self, u: f64) -> f64 {
        self.a * (1.0 + u) / (self.c * (1.0 + u) + self.d)
    }

    /// Ergodic rate E log2(1 + gamma_J) in bit (module docs). As mu -> oo,
    /// f(c1/mu) - f(c2/mu) -> ln(c2/c1) (f(x) = -euler - ln x + O(x ln x)).
    pub fn ergodic_rate(&self) -> f64 {
        self.ergodic_rate_with(exp_e1)
    }

    /// [`JointEve::ergodic_rate`] with `e1(x)` = e^x E1(x) supplied ([`exp_e1`]
    /// or [`exp_e1_fast`]).
    fn ergodic_rate_with(&self, e1: fn(f64) -> f64) -> f64 {
        let base = ((self.c + self.a + self.d) / (self.c + self.d)).ln();
        if self.mu <= 0.0 || self.a <= 0.0 {
            return base / LN_2;
        }
        let c1 = 1.0 + self.d / (self.c + self.a);
        let c2 = 1.0 + self.d / self.c;
        let (x1, x2) = (c1 / self.mu, c2 / self.mu);
        if x1 == 0.0 || x2 == 0.0 {
            return (base + (c2 / c1).ln()) / LN_2;
        }
        (base + e1(x1) - e1(x2)) / LN_2
    }

    /// Ergodic SINR E gamma_J (module docs).
    pub fn ergodic_sinr(&self) -> f64 {
        let c2 = 1.0 + self.d / self.c;
        let x = c2 / self.mu;
        let e_inv = if self.mu <= 0.0 {
            1.0 / c2
        } else if x == 0.0 {
            // E[1/(c2 + u)] = f(x)/mu ~ (-euler - ln x)/mu -> 0 as mu -> oo.
            0.0
        } else {
            exp_e1(x) / self.mu
        };
        (self.a / self.c) * (1.0 - (self.d / self.c) * e_inv)
    }
}

impl JointEve {
    /// The block's constants under air-to-ground fading gains x1 (band I,
    /// Bob -> Alice) and x3 (Alice -> Eve): g3 -> g3 x3, and the AN power
    /// g2 -> g2 x1 in D with Alice's normalisation 1/(g2+1) kept (module docs).
    pub fn with_fading(link: &SlotLink, g2g_mean: f64, x1: f64, x3: f64) -> Self {
        let g2 = link.pb * link.h_ab;
        let g3 = link.pa * link.h_ae * x3;
        let b = (1.0 - link.alpha) * g3;
        JointEve {
            a: link.alpha * g3,
            c: 1.0 + b / (g2 + 1.0),
            d: b * (g2 * x1) / (g2 + 1.0),
            mu: link.pb * g2g_mean,
        }
    }
}

/// f(x) = e^x E1(x) as [`exp_e1`], for the fading averages' inner loop: the
/// series up to x < 2 (where the continued fraction converges slowest; the
/// series' cancellation costs at most a factor e^2 of the rounding there),
/// and beyond, the same continued fraction stopped at |del - 1| <= 4.5e-16
/// (two ulps: `exp_e1`'s 1e-16 can be missed by rounding for large x, which
/// then runs all its 1000 steps).
pub fn exp_e1_fast(x: f64) -> f64 {
    if !(x > 0.0 && x.is_finite()) {
        return exp_e1(x);
    }
    if x >= 2.0 {
        let mut b = x + 1.0;
        let mut c = 1e300;
        let mut d = 1.0 / b;
        let mut h = d;
        for i in 1..1000 {
            let an = -((i * i) as f64);
            b += 2.0;
            d = 1.0 / (an * d + b);
            c = b + an / c;
            let del = c * d;
            h *= del;
            if (del - 1.0).abs() <= 4.5e-16 {
                break;
            }
        }
        return h;
    }
    let euler = 0.577_215_664_901_532_9;
    let (mut sum, mut term) = (0.0, 1.0);
    for k in 1..200 {
        term *= -x / k as f64;
        let t = -term / k as f64;
        sum += t;
        if t.abs() < 1e-17 * sum.abs() {
            break;
        }
    }
    (-euler - x.ln() + sum) * x.exp()
}

/// E_{x1, x3}[phi(x1, x3)] by the tensor rule; products of weights below
/// 1e-13 are dropped (the nodes are in descending weight; the dropped mass is
/// below 5e-11 for every K, and the integrands are at most ~60 times their mean).
fn expect_over_x1_x3(rule: &GainRule, phi: impl Fn(f64, f64) -> f64) -> f64 {
    let (x, w) = rule.nodes();
    x.iter()
        .zip(w)
        .map(|(&x1, &w1)| {
            let inner: f64 = x
                .iter()
                .zip(w)
                .take_while(|&(_, &w3)| w3 >= 1e-13 / w1)
                .map(|(&x3, &w3)| w3 * phi(x1, x3))
                .sum();
            w1 * inner
        })
        .sum()
}

/// E log2(1 + gamma_J) of a slot under the rule's Rician fading of the
/// air-to-ground links and the Rayleigh G2G link of mean gain `mean_g`
/// (module docs, "Under Rician fading"); the LoS rule gives
/// [`JointEve::ergodic_rate`].
pub fn ergodic_joint_eve_rate(rule: &GainRule, link: &SlotLink, mean_g: f64) -> f64 {
    if rule.is_los() {
        return JointEve::new(link, mean_g).ergodic_rate();
    }
    expect_over_x1_x3(rule, |x1, x3| {
        JointEve::with_fading(link, mean_g, x1, x3).ergodic_rate_with(exp_e1_fast)
    })
}

/// E gamma_J of a slot under the same fading (module docs); the LoS rule
/// gives [`JointEve::ergodic_sinr`].
pub fn ergodic_joint_eve_sinr(rule: &GainRule, link: &SlotLink, mean_g: f64) -> f64 {
    if rule.is_los() {
        return JointEve::new(link, mean_g).ergodic_sinr();
    }
    expect_over_x1_x3(rule, |x1, x3| {
        JointEve::with_fading(link, mean_g, x1, x3).ergodic_sinr()
    })
}
