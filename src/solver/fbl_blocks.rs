//! FJTDORA's power and split blocks (docs/fjtdora.md, "Power blocks" and
//! "Split block"): the short-packet penalty `sqrt(V(g)/n) Qinv(.)` breaks the
//! closed forms of (P2)-(P4), so each block maximises the true per-slot
//! objective `[R_B - R_E]^+` (docs/fbl.md (F3)) directly, one variable per
//! slot: a grid over the whole range (the objective is not concave, and is 0
//! where the slot is silent) refined by golden section. The power blocks do
//! this for the Lagrangian `[R_s(x)]^+ - mu x` of each slot, with the
//! multiplier `mu` of the average-power constraint found by the same bracketed
//! search as (P2) and (P3) (`multiplier`), so C5-C8 hold exactly.

use super::multiplier::{BracketFailure, allocate_average_power, use_slack};
use super::schemes::Block;
use crate::model::eve::EveModel;
use crate::model::fbl::{FblTargets, capacity, dispersion, q_inv};
use crate::model::{Schedule, SlotLink, System};

/// The penalty weights of (F3): `Qinv(eps) / sqrt(n)` (Bob) and
/// `Qinv(delta) / sqrt(n)` (Eve), so that `R_B = C(gB) - bob sqrt(V(gB))`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Penalty {
    pub bob: f64,
    pub eve: f64,
}

impl Penalty {
    /// The weights of the targets `t`.
    pub(crate) fn new(t: &FblTargets) -> Self {
        let root_n = t.blocklength.sqrt();
        Penalty {
            bob: q_inv(t.epsilon) / root_n,
            eve: q_inv(t.delta) / root_n,
        }
    }
}

/// The signed secrecy rate `R_s = R_B - R_E` (bit per channel use, (F3)) of a link.
pub(crate) fn signed_secrecy(l: &SlotLink, p: Penalty) -> f64 {
    let (gb, ge) = (l.sinr_bob(), l.sinr_eve());
    capacity(gb) - p.bob * dispersion(gb).sqrt() - capacity(ge) - p.eve * dispersion(ge).sqrt()
}

/// Grid intervals over a variable's range.
const GRID: usize = 24;
/// Golden-section steps in the two grid cells around the best grid point
/// (the bracket shrinks to 0.618^20 = 7e-5 of them).
const GOLDEN_STEPS: usize = 20;

/// The grid `hi * i / GRID`, i = 0..=GRID.
fn grid(hi: f64) -> Vec<f64> {
    (0..=GRID).map(|i| hi * i as f64 / GRID as f64).collect()
}

/// The grid point maximising `h - mu x` (the smallest on ties).
fn grid_index(xs: &[f64], hs: &[f64], mu: f64) -> usize {
    let mut best = 0;
    for i in 1..xs.len() {
        if hs[i] - mu * xs[i] > hs[best] - mu * xs[best] {
            best = i;
        }
    }
    best
}

/// [`grid_index`]'s point.
fn grid_best(xs: &[f64], hs: &[f64], mu: f64) -> f64 {
    xs[grid_index(xs, hs, mu)]
}

/// The maximiser over `[0, xs[GRID]]` of `h(x) - mu x`, given `hs = h(xs)`
/// on the grid: the best grid point (the smallest on ties), then golden
/// section on its two neighbouring cells, kept only if strictly better.
fn maximise_1d(h: &impl Fn(f64) -> f64, xs: &[f64], hs: &[f64], mu: f64) -> f64 {
    let lag = |x: f64, hx: f64| hx - mu * x;
    let best = grid_index(xs, hs, mu);
    let (mut a, mut b) = (xs[best.saturating_sub(1)], xs[(best + 1).min(xs.len() - 1)]);
    let f = |x: f64| lag(x, h(x));
    const R: f64 = 0.618_033_988_749_894_8;
    let (mut c, mut d) = (b - R * (b - a), a + R * (b - a));
    let (mut fc, mut fd) = (f(c), f(d));
    for _ in 0..GOLDEN_STEPS {
        if fc >= fd {
            (b, d, fd) = (d, c, fc);
            c = b - R * (b - a);
            fc = f(c);
        } else {
            (a, c, fc) = (c, d, fd);
            d = a + R * (b - a);
            fd = f(d);
        }
    }
    let (x, fx) = if fc >= fd { (c, fc) } else { (d, fd) };
    if fx > lag(xs[best], hs[best]) {
        x
    } else {
        xs[best]
    }
}

/// Steps of the refined multiplier bisection: the bracket [mu/2, mu] shrinks
/// to a ratio 2^(2^-12), 1.7e-4 relative.
const REFINE_STEPS: usize = 12;

/// The refined responses `at(mu)` at a multiplier (from near the coarse
/// `mu0`) whose total meets `budget` from below, then the slack given to the
/// slots below `peak` (`multiplier::use_slack`), so C5-C8 hold exactly.
fn refined_allocation(budget: f64, peak: f64, mu0: f64, at: &dyn Fn(f64) -> Vec<f64>) -> Vec<f64> {
    let total = |p: &[f64]| p.iter().sum::<f64>();
    let free = at(0.0);
    if total(&free) <= budget {
        return free;
    }
    let mut hi = (1.25 * mu0).max(f64::MIN_POSITIVE);
    let mut p_hi = at(hi);
    for _ in 0..2100 {
        if total(&p_hi) <= budget || hi >= f64::MAX {
            break;
        }
        hi = (2.0 * hi).min(f64::MAX);
        p_hi = at(hi);
    }
    let mut lo = 0.5 * hi;
    for _ in 0..2100 {
        if total(&at(lo)) > budget || lo <= 1e-300 {
            break;
        }
        (hi, lo) = (lo, 0.5 * lo);
    }
    p_hi = at(hi);
    for _ in 0..REFINE_STEPS {
        let mid = (lo * hi).sqrt();
        let p = at(mid);
        if total(&p) > budget {
            lo = mid;
        } else {
            (hi, p_hi) = (mid, p);
        }
    }
    if total(&p_hi) > budget {
        // Not bracketed (responses above the budget at every price): scale down.
        let f = budget / total(&p_hi);
        p_hi.iter_mut().for_each(|p| *p *= f);
    }
    use_slack(&mut p_hi, budget, peak);
    p_hi
}

/// Per-slot powers maximising `sum_n h(n, x_n)` subject to `mean x <= average`,
/// `0 <= x_n <= peak` by the multiplier search; `current` is kept when no
/// slot can send at any power (nothing to allocate for).
fn allocate_by_slots(
    average: f64,
    peak: f64,
    current: &[f64],
    h: impl Fn(usize, f64) -> f64,
) -> Result<Vec<f64>, BracketFailure> {
    let n = current.len();
    if peak <= 0.0 || average <= 0.0 {
        return Ok(vec![0.0; n]);
    }
    let xs = grid(peak);
    let hs: Vec<Vec<f64>> = (0..n)
        .map(|k| xs.iter().map(|&x| h(k, x)).collect())
        .collect();
    // The steepest chord from 0 on the grid bounds the useful multiplier
    // (h(n, 0) = 0: no power, no rate); the search doubles it if needed.
    let mu_max = hs
        .iter()
        .flat_map(|row| row.iter().zip(&xs).skip(1).map(|(&v, &x)| v / x))
        .fold(0.0, f64::max);
    if mu_max <= 0.0 {
        return Ok(current.to_vec());
    }
    // First the multiplier of the grid alone (cheap: no evaluation of h),
    // then a bisection with the refined responses from around it.
    let coarse = allocate_average_power(n, average, peak, 2.0 * mu_max, |k, mu| {
        grid_best(&xs, &hs[k], mu)
    })?;
    let at = |mu: f64| -> Vec<f64> {
        (0..n)
            .map(|k| maximise_1d(&|x| h(k, x), &xs, &hs[k], mu).clamp(0.0, peak))
            .collect()
    };
    Ok(refined_allocation(
        average * n as f64,
        peak,
        coarse.multiplier,
        &at,
    ))
}

/// The candidate of one power or split block for the design-world AST with
/// targets `t` against `eve` (`None` for the trajectory block).
pub(crate) fn ast_block(
    block: Block,
    sys: &System,
    eve: &dyn EveModel,
    sched: &Schedule,
    t: &FblTargets,
) -> Option<Result<Schedule, BracketFailure>> {
    let pen = Penalty::new(t);
    let links: Vec<SlotLink> = (0..sched.len())
        .map(|k| eve.slot_link(sched, sys, k))
        .collect();
    let b = sys.budget;
    let mut c = sched.clone();
    let rate = |l: SlotLink| signed_secrecy(&l, pen).max(0.0);
    match block {
        Block::AlicePower => {
            let h = |k: usize, x: f64| rate(SlotLink { pa: x, ..links[k] });
            Some(
                allocate_by_slots(b.pa_bar, b.pa_hat, &sched.pa, h).map(|p| {
                    c.pa = p;
                    c
                }),
            )
        }
        Block::BobPower => {
            let h = |k: usize, x: f64| rate(SlotLink { pb: x, ..links[k] });
            Some(
                allocate_by_slots(b.pb_bar, b.pb_hat, &sched.pb, h).map(|p| {
                    c.pb = p;
                    c
                }),
            )
        }
        Block::Alpha => {
            c.alpha = ast_alpha(sys, &links, &sched.alpha, pen);
            Some(Ok(c))
        }
        Block::Trajectory => None,
    }
}

/// The split of every slot maximising its signed `R_s` (the same maximiser
/// as `[R_s]^+` wherever the slot can send). As (P4): where Pa = 0 the split
/// is chosen for Pa_bar, and a best split of 0 (the slot cannot send) is
/// replaced by 1, so no slot is shut for good.
fn ast_alpha(sys: &System, links: &[SlotLink], current: &[f64], pen: Penalty) -> Vec<f64> {
    let xs = grid(1.0);
    links
        .iter()
        .zip(current)
        .map(|(l, &a0)| {
            let pa = if l.pa > 0.0 { l.pa } else { sys.budget.pa_bar };
            if pa <= 0.0 || l.h_ab <= 0.0 {
                return a0;
            }
            let h = |a: f64| signed_secrecy(&SlotLink { pa, alpha: a, ..*l }, pen);
            let hs: Vec<f64> = xs.iter().map(|&a| h(a)).collect();
            let a = maximise_1d(&h, &xs, &hs, 0.0);
            if a > 0.0 { a } else { 1.0 }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `maximise_1d` against a 20001-point scan of `[R_s(x)]^+ - mu x` over
    /// Alice's power, for links across the SNR range and multipliers from 0
    /// to beyond the steepest chord: never more than 1e-9 below the scan.
    #[test]
    fn one_dimensional_search_matches_a_dense_scan() {
        let pen = Penalty::new(&FblTargets {
            blocklength: 100.0,
            epsilon: 1e-3,
            delta: 1e-3,
        });
        let peak = 4e-3;
        let xs = grid(peak);
        let (mut checked, mut sending) = (0, 0);
        for &h_ab in &[1e3, 1e4, 1e5] {
            for &h_ae in &[1e2, 1e3, 1e4] {
                for &(pb, alpha) in &[(1e-3, 0.8), (0.0, 1.0), (2e-3, 0.5), (1e-4, 0.95)] {
                    let l = SlotLink {
                        pa: 0.0,
                        pb,
                        alpha,
                        h_ab,
                        h_ae,
                    };
                    let h = |x: f64| signed_secrecy(&SlotLink { pa: x, ..l }, pen).max(0.0);
                    let hs: Vec<f64> = xs.iter().map(|&x| h(x)).collect();
                    let chord = hs
                        .iter()
                        .zip(&xs)
                        .skip(1)
                        .map(|(v, x)| v / x)
                        .fold(0.0, f64::max);
                    for mu in [0.0, 0.1 * chord, 0.5 * chord, 0.9 * chord, 2.0 * chord] {
                        let x = maximise_1d(&h, &xs, &hs, mu);
                        let got = h(x) - mu * x;
                        let scan = (0..=20000)
                            .map(|i| {
                                let x = peak * i as f64 / 20000.0;
                                h(x) - mu * x
                            })
                            .fold(f64::NEG_INFINITY, f64::max);
                        assert!(
                            got >= scan - 1e-9 * (1.0 + scan.abs()),
                            "h_ab {h_ab} h_ae {h_ae} pb {pb} alpha {alpha} mu {mu}: {got} < {scan}"
                        );
                        checked += 1;
                        sending += usize::from(x > 0.0);
                    }
                }
            }
        }
        assert_eq!(checked, 180);
        assert!(
            sending >= 60,
            "only {sending} cases with a positive maximiser"
        );
    }
}
