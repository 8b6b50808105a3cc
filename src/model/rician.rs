//! Rician block fading on the three air-to-ground links with fixed-gain
//! forwarding: instantaneous SINRs, the per-slot ergodic secrecy rate and the
//! quadrature rule over the non-central chi-square gains (the secrecy outage
//! is in `rician_outage`) (docs/impairments.md sections 3-4).

use super::impairments::sinr_bob_residual;
use super::link::{SlotLink, secrecy_rate_from_sinr};
use super::quadrature::{bessel_i0_scaled, gauss_legendre};

mod panels;

/// Panel layout of a [`RicianRule`] in the amplitude r = |sqrt(K) + w|.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RuleLayout {
    /// Gauss-Legendre order per bulk panel.
    pub order: usize,
    /// Largest bulk panel width in r.
    pub panel_width: f64,
    /// Half-width of the covered range around sqrt(K) (tail mass ~ erfc(tail)).
    pub tail: f64,
    /// Gauss-Legendre order per geometric panel of [0, 1] (used when sqrt(K) - tail < 1).
    pub geo_order: usize,
    /// Ratio of consecutive geometric panels [1/ratio^(j+1), 1/ratio^j].
    pub geo_ratio: f64,
    /// Number of geometric panels; [0, ratio^-geo_panels] is one more panel.
    pub geo_panels: usize,
}

impl RuleLayout {
    /// The default rule: 12 nodes per bulk panel of width <= 2 over sqrt(K) +- 7.5,
    /// and 9 geometric panels of ratio 4 with 8 nodes each near r = 0.
    pub const DEFAULT: RuleLayout = RuleLayout {
        order: 12,
        panel_width: 2.0,
        tail: 7.5,
        geo_order: 8,
        geo_ratio: 4.0,
        geo_panels: 9,
    };
    /// A much finer rule (tests): 24 nodes per panel of width <= 1 over sqrt(K) +- 9,
    /// 30 geometric panels of ratio 2 with 16 nodes.
    pub const FINE: RuleLayout = RuleLayout {
        order: 24,
        panel_width: 1.0,
        tail: 9.0,
        geo_order: 16,
        geo_ratio: 2.0,
        geo_panels: 30,
    };
}

/// One panel [lo, hi] in r integrated with Gauss-Legendre rule `gl` (0 bulk, 1 geometric).
#[derive(Debug, Clone, PartialEq)]
struct Panel {
    lo: f64,
    hi: f64,
    gl: usize,
    /// Probability mass below `lo` (normalised).
    mass_below: f64,
    /// The panel's nodes (normalised power x, normalised weight), unpruned.
    nodes: Vec<(f64, f64)>,
    /// Chebyshev coefficients in u = (2r - lo - hi)/(hi - lo) of the normalised density in r.
    pdf: Vec<f64>,
    /// Chebyshev coefficients of the normalised mass from `lo` to r.
    cdf: Vec<f64>,
    /// The panel's normalised mass and the weighted mean of its node powers.
    mass: f64,
    centroid: f64,
}

impl Panel {
    /// A panel with no nodes yet (filled by `RicianRule::fill_nodes`).
    const EMPTY: Panel = Panel {
        lo: 0.0,
        hi: 0.0,
        gl: 0,
        mass_below: 0.0,
        nodes: Vec::new(),
        pdf: Vec::new(),
        cdf: Vec::new(),
        mass: 0.0,
        centroid: 0.0,
    };
}

/// Quadrature rule for E[phi(X)], X = |h|^2 / E|h|^2 ~ |sqrt(K) + w|^2 / (K + 1),
/// w ~ CN(0,1) (docs/impairments.md section 4); K = +inf is the LoS point mass at 1.
#[derive(Debug, Clone, PartialEq)]
pub struct RicianRule {
    k: f64,
    /// Nodes in normalised power x.
    x: Vec<f64>,
    /// Weights (sum 1).
    w: Vec<f64>,
    panels: Vec<Panel>,
    /// Gauss-Legendre rules: bulk, geometric, and the fast outage's graded
    /// sub-panels with and without the monotone stop.
    gl: [(Vec<f64>, Vec<f64>); 4],
    total: f64,
}

/// Density of the amplitude r: 2 r exp(-(r - sqrt K)^2) I0e(2 sqrt(K) r) = 2 r e^{-(r^2+K)} I0(2 sqrt(K) r).
fn amplitude_pdf(r: f64, sk: f64) -> f64 {
    2.0 * r * (-(r - sk) * (r - sk)).exp() * bessel_i0_scaled(2.0 * sk * r)
}

/// Above this linear K-factor the rule is the LoS point mass: x = |sqrt K + w|^2 /
/// (K + 1) has standard deviation sqrt(2K + 1) / (K + 1) < 1.5e-16, below the
/// resolution of an f64 at 1, and the panels around sqrt K would lose every digit
/// (docs/impairments.md section 4).
pub const K_POINT_MASS: f64 = 1e32;

impl RicianRule {
    /// The default rule for the linear K-factor `k` >= 0 (+inf = LoS); None for NaN or k < 0.
    pub fn new(k: f64) -> Option<Self> {
        Self::with_layout(k, RuleLayout::DEFAULT)
    }

    /// The rule for the K-factor in dB (+inf dB = LoS, -inf dB = Rayleigh).
    pub fn from_db(k_db: f64) -> Option<Self> {
        Self::new(10f64.powf(k_db / 10.0))
    }

    /// The rule with an explicit panel layout.
    pub fn with_layout(k: f64, layout: RuleLayout) -> Option<Self> {
        if k.is_nan()
            || k < 0.0
            || layout.order == 0
            || layout.geo_order == 0
            || !(layout.panel_width > 0.0 && layout.geo_ratio > 1.0)
        {
            return None;
        }
        let gl = [
            gauss_legendre(layout.order),
            gauss_legendre(layout.geo_order),
            gauss_legendre(panels::GRADED_ORDER_MONOTONE),
            gauss_legendre(panels::GRADED_ORDER),
        ];
        if k > K_POINT_MASS {
            return Some(RicianRule {
                k: f64::INFINITY,
                x: vec![1.0],
                w: vec![1.0],
                panels: vec![],
                gl,
                total: 1.0,
            });
        }
        let sk = k.sqrt();
        let mut panels = Vec::new();
        let mut lo = sk - layout.tail;
        if lo < 1.0 {
            let mut edge = layout.geo_ratio.powi(-(layout.geo_panels as i32));
            panels.push(Panel {
                lo: 0.0,
                hi: edge,
                gl: 1,
                ..Panel::EMPTY
            });
            for _ in 0..layout.geo_panels {
                let next = (edge * layout.geo_ratio).min(1.0);
                panels.push(Panel {
                    lo: edge,
                    hi: next,
                    gl: 1,
                    ..Panel::EMPTY
                });
                edge = next;
            }
            lo = 1.0;
        }
        let hi = sk + layout.tail;
        let count = ((hi - lo) / layout.panel_width).ceil().max(1.0) as usize;
        let width = (hi - lo) / count as f64;
        for j in 0..count {
            let a = lo + width * j as f64;
            let b = if j + 1 == count { hi } else { a + width };
            panels.push(Panel {
                lo: a,
                hi: b,
                gl: 0,
                ..Panel::EMPTY
            });
        }
        let mut rule = RicianRule {
            k,
            x: vec![],
            w: vec![],
            panels,
            gl,
            total: 1.0,
        };
        rule.fill_nodes();
        Some(rule)
    }

    /// Nodes and weights of every panel, cumulative masses, normalisation and
    /// pruning of weights below 1e-18 (their nodes lie in the far tails).
    fn fill_nodes(&mut self) {
        let sk = self.k.sqrt();
        let mut mass = 0.0;
        let (mut x, mut w) = (vec![], vec![]);
        for p in self.panels.iter_mut() {
            p.mass_below = mass;
            for (r, wr) in panel_nodes(&self.gl[p.gl], p.lo, p.hi) {
                let wi = wr * amplitude_pdf(r, sk);
                mass += wi;
                x.push(r * r / (self.k + 1.0));
                w.push(wi);
            }
        }
        self.total = mass;
        let scale = 1.0 / (self.k + 1.0);
        for p in self.panels.iter_mut() {
            p.mass_below /= mass;
            p.nodes = panel_nodes(&self.gl[p.gl], p.lo, p.hi)
                .map(|(r, wr)| (r * r * scale, wr * amplitude_pdf(r, sk) / mass))
                .collect();
            p.pdf = panels::chebyshev_fit(|r| amplitude_pdf(r, sk) / mass, p.lo, p.hi);
            p.cdf = panels::chebyshev_integral(&p.pdf, 0.5 * (p.hi - p.lo));
            p.mass = p.nodes.iter().map(|n| n.1).sum();
            p.centroid = p.nodes.iter().map(|n| n.0 * n.1).sum::<f64>() / p.mass.max(1e-300);
        }
        let mut keep: Vec<usize> = (0..w.len()).filter(|&i| w[i] >= 1e-18 * mass).collect();
        // Descending weights, so a 2-D sum can stop where w_x w_y < 1e-17.
        keep.sort_by(|&i, &j| w[j].total_cmp(&w[i]));
        let kept: f64 = keep.iter().map(|&i| w[i]).sum();
        self.x = keep.iter().map(|&i| x[i]).collect();
        self.w = keep.iter().map(|&i| w[i] / kept).collect();
    }

    /// The linear K-factor.
    pub fn k(&self) -> f64 {
        self.k
    }

    /// True for the LoS rule (K = +inf).
    pub fn is_los(&self) -> bool {
        self.k == f64::INFINITY
    }

    /// Nodes (normalised power) and weights in descending weight, sum of weights 1.
    pub fn nodes(&self) -> (&[f64], &[f64]) {
        (&self.x, &self.w)
    }

    /// E[phi(X)] by the rule.
    pub fn expect(&self, phi: impl Fn(f64) -> f64) -> f64 {
        self.x.iter().zip(&self.w).map(|(&x, &w)| w * phi(x)).sum()
    }

    /// CDF P(X <= x) of the normalised power by the panels' Chebyshev
    /// interpolants of the mass (docs/impairments.md eq. (R4)).
    pub fn cdf(&self, x: f64) -> f64 {
        if self.is_los() {
            return if x >= 1.0 { 1.0 } else { 0.0 };
        }
        if x <= 0.0 {
            return 0.0;
        }
        self.cdf_r((x * (self.k + 1.0)).sqrt())
    }

    /// The same CDF by Gauss-Legendre from the panel start (the reference route).
    pub fn cdf_by_gauss_legendre(&self, x: f64) -> f64 {
        if self.is_los() {
            return if x >= 1.0 { 1.0 } else { 0.0 };
        }
        if x <= 0.0 {
            return 0.0;
        }
        let rho = (x * (self.k + 1.0)).sqrt();
        let sk = self.k.sqrt();
        let Some(p) = self.panels.iter().find(|p| rho < p.hi) else {
            return 1.0;
        };
        if rho <= p.lo {
            return p.mass_below;
        }
        let part: f64 = panel_nodes(&self.gl[p.gl], p.lo, rho)
            .map(|(r, wr)| wr * amplitude_pdf(r, sk))
            .sum();
        (p.mass_below + part / self.total).min(1.0)
    }
}

/// (r, weight) of Gauss-Legendre on [lo, hi].
fn panel_nodes(
    gl: &(Vec<f64>, Vec<f64>),
    lo: f64,
    hi: f64,
) -> impl Iterator<Item = (f64, f64)> + '_ {
    let half = 0.5 * (hi - lo);
    gl.0.iter()
        .zip(&gl.1)
        .map(move |(&xi, &wi)| (lo + half * (xi + 1.0), half * wi))
}

/// a c x / ((1-a) c x q + 1): the common form of both SINRs (docs/impairments.md eq. (R1)).
pub(crate) fn sinr_form(a: f64, c: f64, x: f64, q: f64) -> f64 {
    a * c * x / ((1.0 - a) * c * x * q + 1.0)
}

/// Instantaneous gamma_B = a Pa|h2|^2 / ((1-a) Pa|h2|^2 (1 + rho Pb|h1|^2)/(Pb h_ab + 1) + 1),
/// x1 = |h1|^2/h_ab, x2 = |h2|^2/h_ab (docs/impairments.md eq. (R2)).
pub fn sinr_bob_fading(l: &SlotLink, rho: f64, x1: f64, x2: f64) -> f64 {
    let g2 = l.pb * l.h_ab;
    sinr_form(
        l.alpha,
        l.pa * l.h_ab,
        x2,
        (1.0 + rho * g2 * x1) / (g2 + 1.0),
    )
}

/// Instantaneous gamma_E = a Pa|h3|^2 / ((1-a) Pa|h3|^2 (Pb|h1|^2 + 1)/(Pb h_ab + 1) + 1),
/// x1 = |h1|^2/h_ab, x3 = |h3|^2/h_ae (docs/impairments.md eq. (R3)).
pub fn sinr_eve_fading(l: &SlotLink, x1: f64, x3: f64) -> f64 {
    let g2 = l.pb * l.h_ab;
    sinr_form(l.alpha, l.pa * l.h_ae, x3, (1.0 + g2 * x1) / (g2 + 1.0))
}

/// E ln(1 + a c X / ((1-a) c X q(Y) + 1)), q(Y) = (1 + b Y)/(g2 + 1), X, Y i.i.d. by `rule`.
fn ergodic_ln(rule: &RicianRule, a: f64, c: f64, b: f64, g2: f64) -> f64 {
    let (x, w) = rule.nodes();
    // Nodes are in descending weight: terms with w_x w_y < 1e-17 are dropped
    // (at most ~2e4 of them, each below 1e-17 times max ln(1+gamma)).
    let inner = |q: f64, cut: f64| -> f64 {
        x.iter()
            .zip(w)
            .take_while(|&(_, &wi)| wi >= cut)
            .map(|(&xi, &wi)| wi * ln_one_plus_sinr(a * c * xi, (1.0 - a) * c * xi * q))
            .sum()
    };
    if b == 0.0 {
        return inner(1.0 / (g2 + 1.0), 0.0);
    }
    x.iter()
        .zip(w)
        .map(|(&y, &wy)| wy * inner((1.0 + b * y) / (g2 + 1.0), 1e-17 / wy))
        .sum()
}

/// ln(1 + s / (i + 1)) = ln((i + 1 + s) / (i + 1)); ln of the ratio (cheaper)
/// unless the SINR is below 1e-3, where ln_1p keeps the relative accuracy.
#[inline]
pub(crate) fn ln_one_plus_sinr(s: f64, i: f64) -> f64 {
    let den = i + 1.0;
    if s > 1e-3 * den {
        ((den + s) / den).ln()
    } else {
        (s / den).ln_1p()
    }
}

/// E log2(1 + gamma_B) and E log2(1 + gamma_E) of one slot (bit/s/Hz without the 1/2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ErgodicRates {
    pub bob: f64,
    pub eve: f64,
}

/// The slot's ergodic log-rates under the rule's fading, residual rho (docs/impairments.md eq. (R5)).
pub fn ergodic_rates(rule: &RicianRule, l: &SlotLink, rho: f64) -> ErgodicRates {
    let ln2 = std::f64::consts::LN_2;
    if rule.is_los() {
        return ErgodicRates {
            bob: sinr_bob_residual(l, rho).ln_1p() / ln2,
            eve: l.sinr_eve().ln_1p() / ln2,
        };
    }
    let g2 = l.pb * l.h_ab;
    ErgodicRates {
        bob: ergodic_ln(rule, l.alpha, l.pa * l.h_ab, rho * g2, g2) / ln2,
        eve: ergodic_ln(rule, l.alpha, l.pa * l.h_ae, g2, g2) / ln2,
    }
}

/// R[n] = 0.5 [E log2(1+gamma_B) - E log2(1+gamma_E)]^+ (docs/impairments.md eq. (R5));
/// the LoS rule gives the closed form `secrecy_rate_from_sinr(gamma_B(rho), gamma_E)`.
pub fn ergodic_secrecy_rate(rule: &RicianRule, l: &SlotLink, rho: f64) -> f64 {
    if rule.is_los() {
        return secrecy_rate_from_sinr(sinr_bob_residual(l, rho), l.sinr_eve());
    }
    let r = ergodic_rates(rule, l, rho);
    (0.5 * (r.bob - r.eve)).max(0.0)
}
