//! The coded chain's independent check (docs/coded-sim.md section 7): each
//! receiver's hard decisions on the coded bits before decoding (the nearest
//! level of its unbiased observation, per real dimension) against their exact
//! distribution given the coherence block and the sent symbol, a Gray PAM of
//! the receiver's own effective noise: the error count's conditional mean and
//! variance, and Bernstein's bound on its deviation.

use crate::sim::modulation::q_function;

/// The hard-decision tally of one receiver over a slot: errors counted, their
/// exact conditional mean and variance (sums over symbols and dimensions).
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize)]
pub struct HardTally {
    pub bits: u64,
    pub errors: u64,
    pub mean: f64,
    pub variance: f64,
}

impl HardTally {
    /// Add another tally (independent given the blocks).
    pub fn add(&mut self, o: &HardTally) {
        self.bits += o.bits;
        self.errors += o.errors;
        self.mean += o.mean;
        self.variance += o.variance;
    }
    /// (errors - mean) / sqrt(variance) (0 when the variance is 0 and they agree).
    pub fn z(&self) -> f64 {
        let d = self.errors as f64 - self.mean;
        if self.variance > 0.0 {
            d / self.variance.sqrt()
        } else if d.abs() < 0.5 {
            0.0
        } else {
            f64::INFINITY
        }
    }
    /// Bernstein's two-sided bound on P(|X - mean| >= |errors - mean|) for a
    /// sum X of independent terms each within `range` of its mean
    /// (docs/coded-sim.md (V2)): 2 exp(-t^2 / (2 (v + range t / 3))), capped at 1.
    pub fn p_bound(&self, range: f64) -> f64 {
        let t = (self.errors as f64 - self.mean).abs();
        if t == 0.0 {
            return 1.0;
        }
        let den = 2.0 * (self.variance + range * t / 3.0);
        if den <= 0.0 {
            return 0.0;
        }
        (2.0 * (-t * t / den).exp()).min(1.0)
    }
}

/// Per sent level of one real dimension: the exact mean and variance of the
/// Hamming distance between its bits and those of the nearest level to
/// `a + n`, n ~ N(0, sigma2 / 2) (docs/coded-sim.md (V1)).
#[derive(Debug, Clone, Default)]
pub struct LevelTable {
    pub mean: Vec<f64>,
    pub var: Vec<f64>,
}

/// The nearest level's index (levels indexed by the dimension's bits).
pub fn nearest_level(levels: &[f64], x: f64) -> usize {
    let mut best = 0;
    let mut d = f64::INFINITY;
    for (i, &a) in levels.iter().enumerate() {
        let e = (x - a).abs();
        if e < d {
            d = e;
            best = i;
        }
    }
    best
}

impl LevelTable {
    /// Refill with the table of `levels` at complex noise variance `sigma2` (finite, > 0).
    pub fn fill(&mut self, levels: &[f64], sigma2: f64) {
        let out = self;
        let n = levels.len();
        let mut order: Vec<usize> = (0..n).collect();
        order.sort_by(|&i, &j| levels[i].total_cmp(&levels[j]));
        let s = (sigma2 / 2.0).sqrt();
        out.mean.clear();
        out.var.clear();
        for (ia, a) in levels.iter().enumerate() {
            let (mut m1, mut m2) = (0.0, 0.0);
            for (r, &l) in order.iter().enumerate() {
                // The decision region of level l: between the midpoints to its neighbours.
                let lo = if r == 0 {
                    f64::NEG_INFINITY
                } else {
                    0.5 * (levels[order[r - 1]] + levels[l])
                };
                let hi = if r + 1 == n {
                    f64::INFINITY
                } else {
                    0.5 * (levels[l] + levels[order[r + 1]])
                };
                let p = region_probability(lo, hi, *a, s);
                let h = f64::from((ia ^ l).count_ones());
                m1 += p * h;
                m2 += p * h * h;
            }
            out.mean.push(m1);
            out.var.push((m2 - m1 * m1).max(0.0));
        }
    }
}

/// P(lo < a + s N(0, 1) < hi) = Q(u) - Q(v), from the tails for accuracy.
fn region_probability(lo: f64, hi: f64, a: f64, s: f64) -> f64 {
    let (u, v) = ((lo - a) / s, (hi - a) / s);
    if v <= 0.0 {
        q_function(-v) - q_function(-u)
    } else if u >= 0.0 {
        q_function(u) - q_function(v)
    } else {
        1.0 - q_function(-u) - q_function(v)
    }
}
