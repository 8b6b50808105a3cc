//! Extrapolation of the power and split blocks (docs/solver.md,
//! "Extrapolation"): BCD on (Pa, Pb, alpha) can creep along a shallow valley
//! with gains of 1e-8 per iteration for a dozen iterations before it speeds up.
//! After each iteration the change of those blocks is extended,
//! `x + beta (x - x_prev)` for beta = 1, 2, 4, ..., projected back onto
//! C5-C8 (clipped to [0, peak], then scaled down to the average budget) and
//! alpha clipped to [0, 1], while the true ASR keeps rising.

use super::schemes::Block;
use crate::model::{Schedule, System};

/// Largest number of doublings of beta tried per iteration.
const MAX_DOUBLINGS: usize = 16;

/// `x + beta (x - prev)` clipped to `[0, peak]` and scaled to mean `<= average`.
fn extend_power(x: &[f64], prev: &[f64], beta: f64, average: f64, peak: f64) -> Vec<f64> {
    let mut v: Vec<f64> = x
        .iter()
        .zip(prev)
        .map(|(&a, &b)| (a + beta * (a - b)).clamp(0.0, peak))
        .collect();
    let budget = average * v.len() as f64;
    let sum: f64 = v.iter().sum();
    if sum > budget {
        let f = budget / sum;
        v.iter_mut().for_each(|p| *p *= f);
    }
    v
}

/// The extrapolated schedule for `beta` (only the blocks in `blocks` move).
fn extended(sys: &System, blocks: &[Block], x: &Schedule, prev: &Schedule, beta: f64) -> Schedule {
    let b = sys.budget;
    let mut c = x.clone();
    if blocks.contains(&Block::AlicePower) {
        c.pa = extend_power(&x.pa, &prev.pa, beta, b.pa_bar, b.pa_hat);
    }
    if blocks.contains(&Block::BobPower) {
        c.pb = extend_power(&x.pb, &prev.pb, beta, b.pb_bar, b.pb_hat);
    }
    if blocks.contains(&Block::Alpha) {
        for (k, a) in c.alpha.iter_mut().enumerate() {
            *a = (x.alpha[k] + beta * (x.alpha[k] - prev.alpha[k])).clamp(0.0, 1.0);
        }
    }
    c
}

/// The best extrapolation of `x` away from `prev` whose true objective
/// `value` (the run's ASR or AST) exceeds `asr`, or None. The trajectory is `x`'s.
pub(crate) fn extrapolate(
    sys: &System,
    value: &dyn Fn(&Schedule) -> f64,
    blocks: &[Block],
    x: &Schedule,
    prev: &Schedule,
    asr: f64,
) -> Option<(Schedule, f64)> {
    let moved = x.pa != prev.pa || x.pb != prev.pb || x.alpha != prev.alpha;
    if !moved || x.len() != prev.len() {
        return None;
    }
    let mut best: Option<(Schedule, f64)> = None;
    let mut beta = 1.0;
    for _ in 0..MAX_DOUBLINGS {
        let c = extended(sys, blocks, x, prev, beta);
        let a = value(&c);
        let bar = best.as_ref().map_or(asr, |b| b.1);
        if !(c.is_finite() && a > bar) {
            break;
        }
        best = Some((c, a));
        beta *= 2.0;
    }
    best
}
