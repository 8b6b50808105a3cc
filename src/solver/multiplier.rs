//! Shared pieces of the two power sub-problems (P2, P3): the positive root of
//! the per-slot KKT quadratic, and the bracketed search for the multiplier of the
//! average-power constraint.

/// The larger root of `a2 x^2 + b x + c0 = 0` (a2 >= 0, b > 0), in the
/// cancellation-free form -2 c0 / (b + sqrt(b^2 - 4 a2 c0)); valid at a2 = 0.
pub(crate) fn kkt_root(a2: f64, b: f64, c0: f64) -> f64 {
    if c0 == f64::NEG_INFINITY {
        return f64::INFINITY; // k / price overflowed: a price of ~0 buys the peak
    }
    let disc = (b * b - 4.0 * a2 * c0).max(0.0);
    let den = b + disc.sqrt();
    if den > 0.0 { -2.0 * c0 / den } else { 0.0 }
}

/// Result of the multiplier search.
#[derive(Debug, Clone, PartialEq)]
pub struct Allocation {
    /// Per-slot powers (W), each in [0, peak], mean <= average.
    pub power: Vec<f64>,
    /// Multiplier of the average-power constraint (0 when it is slack).
    pub multiplier: f64,
}

/// The multiplier search could not bracket the budget: even at a huge price
/// the responses stay above it (non-finite or overflowing gains).
#[derive(Debug, Clone, PartialEq)]
pub struct BracketFailure {
    /// The last multiplier tried.
    pub multiplier: f64,
    /// Sum of the clipped responses there and the budget (W, summed over slots).
    pub spent: f64,
    pub budget: f64,
}

impl std::fmt::Display for BracketFailure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "power multiplier not bracketed: at mu = {:e} the slots still spend {:e} W > budget {:e} W",
            self.multiplier, self.spent, self.budget
        )
    }
}

/// Doublings of the multiplier before giving up (2^2100 overflows f64).
const MAX_DOUBLINGS: usize = 2100;

/// Find mu >= 0 such that x(mu) = (response(n, mu))_n, each clipped to
/// [0, peak], has mean <= `average`, with equality when mu > 0 (KKT of a
/// separable concave maximisation under one average-power constraint).
/// `response` must be non-increasing in mu; `mu_max` is a multiplier at which
/// every response is 0 (e.g. the largest marginal utility at 0).
pub fn allocate_average_power(
    slots: usize,
    average: f64,
    peak: f64,
    mu_max: f64,
    response: impl Fn(usize, f64) -> f64,
) -> Result<Allocation, BracketFailure> {
    let at = |mu: f64| -> Vec<f64> {
        (0..slots)
            .map(|n| {
                let x = response(n, mu);
                if x.is_nan() { 0.0 } else { x.clamp(0.0, peak) }
            })
            .collect()
    };
    let budget = average * slots as f64;
    // The same sum as `sum(&at(mu))`, without the vector.
    let spent_at = |mu: f64| -> f64 {
        (0..slots)
            .map(|n| {
                let x = response(n, mu);
                if x.is_nan() { 0.0 } else { x.clamp(0.0, peak) }
            })
            .sum()
    };
    let free = at(0.0);
    if sum(&free) <= budget {
        return Ok(Allocation {
            power: free,
            multiplier: 0.0,
        });
    }
    // Bracket [lo, hi]: sum(lo) > budget >= sum(hi); log-space bisection while
    // hi / lo > 4, then the secant steps in `illinois`.
    // Every loop is capped: no input can make this search hang.
    let hi = bracket_above(mu_max, budget, &spent_at)?;
    let excess = |mu: f64| spent_at(mu) - budget;
    let mut lo = hi;
    while excess(lo) <= 0.0 && lo > 1e-300 {
        lo *= 0.5;
    }
    let hi = illinois(lo, hi, budget, &excess);
    let mut power = at(hi);
    use_slack(&mut power, budget, peak);
    Ok(Allocation {
        power,
        multiplier: hi,
    })
}

/// Sum of the slots' powers, in slot order.
fn sum(v: &[f64]) -> f64 {
    v.iter().sum::<f64>()
}

/// The upper end of the bracket: a multiplier from `mu_max` on, doubled until the
/// spending `spent_at` is at most `budget` (at most [`MAX_DOUBLINGS`] times).
fn bracket_above(
    mu_max: f64,
    budget: f64,
    spent_at: &impl Fn(f64) -> f64,
) -> Result<f64, BracketFailure> {
    let mut hi = mu_max.max(f64::MIN_POSITIVE);
    if !hi.is_finite() {
        hi = f64::MAX;
    }
    let mut spent = spent_at(hi);
    let mut doublings = 0;
    while spent > budget || spent.is_nan() {
        if doublings >= MAX_DOUBLINGS || hi >= f64::MAX {
            return Err(BracketFailure {
                multiplier: hi,
                spent,
                budget,
            });
        }
        hi = (hi * 2.0).min(f64::MAX);
        spent = spent_at(hi);
        doublings += 1;
    }
    Ok(hi)
}

/// Shrink the bracket [lo, hi] of the multiplier (at most 200 steps); returns its
/// feasible end hi.
fn illinois(mut lo: f64, mut hi: f64, budget: f64, excess: &impl Fn(f64) -> f64) -> f64 {
    // Safeguarded Illinois (regula falsi) on excess(mu), continuous and
    // non-increasing, with the bracket invariant excess(lo) > 0 >= excess(hi);
    // `w_lo`, `w_hi` are the (Illinois-halved) weights of the secant. When two
    // steps together have not halved the bracket the next step bisects.
    let mut e_hi = excess(hi);
    let (mut w_lo, mut w_hi) = (excess(lo), e_hi);
    let mut last_side = 0i8;
    let mut widths = [f64::INFINITY; 2];
    for _ in 0..200 {
        if hi - lo <= 1e-15 * hi || -e_hi <= 1e-15 * budget {
            break;
        }
        let width = hi - lo;
        let mid = if hi / lo > 4.0 {
            (lo * hi).sqrt()
        } else {
            let secant = hi - w_hi * (hi - lo) / (w_hi - w_lo);
            if width > 0.5 * widths[1] || !(secant > lo && secant < hi) {
                0.5 * (lo + hi)
            } else {
                secant
            }
        };
        widths = [width, widths[0]];
        let e = excess(mid);
        if e > 0.0 {
            (lo, w_lo) = (mid, e);
            if last_side == -1 {
                w_hi *= 0.5;
            }
            last_side = -1;
        } else {
            (hi, e_hi, w_hi) = (mid, e, e);
            if last_side == 1 {
                w_lo *= 0.5;
            }
            last_side = 1;
        }
    }
    hi
}

/// Use the slack of the feasible side: scale up the interior slots to meet
/// the budget to rounding (never above it).
pub(crate) fn use_slack(power: &mut [f64], budget: f64, peak: f64) {
    let s = sum(power);
    if s > 0.0 && s < budget {
        let f = budget / s;
        for p in power.iter_mut() {
            if *p < peak {
                *p = (*p * f).min(peak);
            }
        }
        let s2 = sum(power);
        if s2 > budget {
            let g = budget / s2;
            power.iter_mut().for_each(|p| *p *= g);
        }
    }
}
