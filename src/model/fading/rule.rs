//! The quadrature rule of a gain law: panels in the law's amplitude variable t
//! (X = t^2 / denom), nodes and weights for E[phi(X)], the CDF by per-panel
//! Chebyshev interpolants (the partial expectations are in `panels`)
//! (docs/impairments.md section 4).

use super::FadingSpec;

mod panels;
use crate::model::quadrature::gauss_legendre;

/// Panel layout of a [`GainRule`] in the amplitude r = |sqrt(K) + w|.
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
    /// A panel with no nodes yet (filled by `GainRule::fill_nodes`).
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

/// Quadrature rule for E[phi(X)], X = |h|^2 / E|h|^2 of the law `spec`
/// (docs/impairments.md section 4); LoS is the point mass at 1.
#[derive(Debug, Clone, PartialEq)]
pub struct GainRule {
    spec: FadingSpec,
    /// denom in X = t^2 / denom (K + 1 for Rician, m for Nakagami).
    denom: f64,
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

impl GainRule {
    /// The default rule of the law `spec`.
    pub fn new(spec: FadingSpec) -> Self {
        Self::with_layout(spec, RuleLayout::DEFAULT).expect("the default layout is valid")
    }

    /// The default Rician rule for the linear K-factor `k` >= 0 (+inf = LoS); None for NaN or k < 0.
    pub fn rician(k: f64) -> Option<Self> {
        FadingSpec::rician(k).map(Self::new)
    }

    /// The Rician rule for the K-factor in dB (+inf dB = LoS, -inf dB = Rayleigh).
    pub fn rician_db(k_db: f64) -> Option<Self> {
        Self::rician(10f64.powf(k_db / 10.0))
    }

    /// The Rician rule with an explicit layout (None for NaN, K < 0 or an invalid layout).
    pub fn rician_with_layout(k: f64, layout: RuleLayout) -> Option<Self> {
        FadingSpec::rician(k).and_then(|s| Self::with_layout(s, layout))
    }

    /// The default Nakagami-m rule (None outside the allowed m).
    pub fn nakagami(m: f64) -> Option<Self> {
        FadingSpec::nakagami(m).map(Self::new)
    }

    /// The rule of `spec` with an explicit panel layout (None for an invalid layout).
    pub fn with_layout(spec: FadingSpec, layout: RuleLayout) -> Option<Self> {
        if layout.order == 0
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
        let law = spec.law();
        if law.is_point_mass() {
            return Some(GainRule {
                spec: FadingSpec::Los,
                denom: 1.0,
                x: vec![1.0],
                w: vec![1.0],
                panels: vec![],
                gl,
                total: 1.0,
            });
        }
        let sk = law.centre();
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
        let mut rule = GainRule {
            spec,
            denom: law.denom(),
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
        let law = self.spec.law();
        let mut mass = 0.0;
        let (mut x, mut w) = (vec![], vec![]);
        for p in self.panels.iter_mut() {
            p.mass_below = mass;
            for (r, wr) in panel_nodes(&self.gl[p.gl], p.lo, p.hi) {
                let wi = wr * law.density(r);
                mass += wi;
                x.push(r * r / (self.denom));
                w.push(wi);
            }
        }
        self.total = mass;
        let scale = 1.0 / (self.denom);
        for p in self.panels.iter_mut() {
            p.mass_below /= mass;
            p.nodes = panel_nodes(&self.gl[p.gl], p.lo, p.hi)
                .map(|(r, wr)| (r * r * scale, wr * law.density(r) / mass))
                .collect();
            p.pdf = panels::chebyshev_fit(|r| law.density(r) / mass, p.lo, p.hi);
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

    /// The law of the rule.
    pub fn spec(&self) -> &FadingSpec {
        &self.spec
    }

    /// True for the LoS rule (the point mass at X = 1).
    pub fn is_los(&self) -> bool {
        self.spec.law().is_point_mass()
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
        self.cdf_r((x * (self.denom)).sqrt())
    }

    /// The same CDF by Gauss-Legendre from the panel start (the reference route).
    pub fn cdf_by_gauss_legendre(&self, x: f64) -> f64 {
        if self.is_los() {
            return if x >= 1.0 { 1.0 } else { 0.0 };
        }
        if x <= 0.0 {
            return 0.0;
        }
        let rho = (x * (self.denom)).sqrt();
        let law = self.spec.law();
        let Some(p) = self.panels.iter().find(|p| rho < p.hi) else {
            return 1.0;
        };
        if rho <= p.lo {
            return p.mass_below;
        }
        let part: f64 = panel_nodes(&self.gl[p.gl], p.lo, rho)
            .map(|(r, wr)| wr * law.density(r))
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
