//! The short-packet terms of FJTDORA's trajectory surrogate (docs/fjtdora.md,
//! "Trajectory block"). In nats, the slot objective is
//! `f = [ln(1+gB) - ln(1+gE) - b W(gB) - e W(gE)]^+`, `W = sqrt(V) ln 2`
//! (`W(g) = sqrt(1 - (1+g)^-2)`), `b, e` the penalty weights of
//! `fbl_blocks::Penalty`. `W` is concave and increasing, so its tangent at
//! the expansion point over-estimates it: `-b W(gB) >= -b W(gB0) - b W'(gB0) (gB - gB0)`.
//! In the scaled squared distances `s` (Bob) and `v` (Eve) of
//! `trajectory_surrogate`, `gB(s) = A1 / s + A2 / (s + R)` with `A1, A2, R >= 0`
//! is convex and decreasing, `gE(v) = c2 / (v + c3)` likewise, so
//! `-gB(s)` is concave in `s` and `-gE(v_t)` concave and increasing in Eve's
//! tangent `v_t <= v`: both added terms keep the surrogate concave and below the
//! truth. Slots silent at the expansion point are left out (0 <= f, tight).

use super::fbl_blocks::{Penalty, signed_secrecy};
use super::trajectory_surrogate::{SlotSurrogate, scaled};
use crate::model::eve::{EveModel, Nominal};
use crate::model::fbl::{FblTargets, dispersion};
use crate::model::{Point, System};
use std::f64::consts::LOG2_E;

/// `W(g) = sqrt(V(g)) ln 2 = sqrt(1 - (1+g)^-2)` and its slope `(1+g)^-3 / W(g)`.
fn root_dispersion_nats(g: f64) -> (f64, f64) {
    let w = dispersion(g).sqrt() / LOG2_E;
    let u = 1.0 + g;
    (w, 1.0 / (u * u * u * w))
}

/// The added terms of one sending slot, in the scaled units of `SlotSurrogate`.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct FblTerms {
    /// Bob's penalty `-sum_j k_j / (s + d_j)`: the pairs `(k_j, d_j)`.
    pub bob: Vec<(f64, f64)>,
    /// Eve's penalty `-k_e / (v_t + c3)`, per Eve term (`k_e` of term `k`).
    pub eve: Vec<f64>,
    /// The tangents' constants `-b (W(gB0) - W'(gB0) gB0) - e (W(gE0) - W'(gE0) gE0)`,
    /// per Eve term (`gE0` of term `k`).
    pub constant: Vec<f64>,
}

impl FblTerms {
    /// The terms for scaled gain constants `p = Pa g`, `q = Pb g`, split `a`,
    /// expanded at Bob's `s0` and each Eve term's `v0` (`c2 = a p`, `c3 = (1 - a) p`).
    pub(crate) fn new(pen: Penalty, (p, q, a): (f64, f64, f64), s0: f64, v0: &[f64]) -> Self {
        let r = q + (1.0 - a) * p;
        // gB(s) = a p (s + q) / (s (s + r)) = A1 / s + A2 / (s + r).
        let parts: Vec<(f64, f64)> = if r > 0.0 {
            vec![(a * p * q / r, 0.0), (a * (1.0 - a) * p * p / r, r)]
        } else {
            vec![(a * p, 0.0)]
        };
        let gb0: f64 = parts.iter().map(|&(k, d)| k / (s0 + d)).sum();
        let (c2, c3) = (a * p, (1.0 - a) * p);
        let (wb, sb) = root_dispersion_nats(gb0);
        let eve_tangent = |v0: f64| {
            let ge0 = c2 / (v0 + c3);
            let (we, se) = if ge0 > 0.0 {
                root_dispersion_nats(ge0)
            } else {
                (0.0, 0.0)
            };
            (
                pen.eve * se * c2,
                -pen.bob * (wb - sb * gb0) - pen.eve * (we - se * ge0),
            )
        };
        let (eve, constant) = v0.iter().map(|&v| eve_tangent(v)).unzip();
        FblTerms {
            bob: parts
                .into_iter()
                .filter(|&(k, _)| k > 0.0)
                .map(|(k, d)| (pen.bob * sb * k, d))
                .collect(),
            eve,
            constant,
        }
    }

    /// Bob's penalty at `s` (without the constant).
    pub(crate) fn bob_at(&self, s: f64) -> f64 {
        -self.bob.iter().map(|&(k, d)| k / (s + d)).sum::<f64>()
    }

    /// Slope of [`FblTerms::bob_at`] in `s`.
    pub(crate) fn bob_slope(&self, s: f64) -> f64 {
        self.bob.iter().map(|&(k, d)| k / ((s + d) * (s + d))).sum()
    }

    /// Eve term `k`'s penalty at the tangent value `v` (`-inf` where `v + c3 <= 0`).
    pub(crate) fn eve_at(&self, k: usize, v: f64, c3: f64) -> f64 {
        if self.eve[k] == 0.0 {
            0.0
        } else if v + c3 <= 0.0 {
            f64::NEG_INFINITY
        } else {
            -self.eve[k] / (v + c3)
        }
    }
}

/// The slot surrogate of FJTDORA's trajectory step for powers
/// `(pa, pb, alpha)` expanded at `w0` against `eve`: `SlotSurrogate::new`
/// plus the [`FblTerms`] when the slot sends at `w0`, inactive (0) otherwise.
pub(crate) fn fbl_slot_surrogate(
    sys: &System,
    eve: &dyn EveModel,
    pen: Penalty,
    link_params: (f64, f64, f64),
    w0: Point,
) -> SlotSurrogate {
    let (pa, pb, alpha) = link_params;
    let mut slot = SlotSurrogate::new(sys, eve, link_params, w0);
    let sends = signed_secrecy(&eve.link(sys, w0, pa, pb, alpha), pen) > 0.0;
    if !slot.active || !sends {
        slot.active = false;
        return slot;
    }
    let g = sys.gamma0 / (sys.height * sys.height);
    let v0: Vec<f64> = slot.eve.iter().map(|t| t.v0).collect();
    slot.fbl = Some(FblTerms::new(pen, (pa * g, pb * g, alpha), slot.s0, &v0));
    slot
}

/// FJTDORA's per-slot trajectory surrogate (nats) at candidate position `w`,
/// expanded at `w0`, powers `(pa, pb, alpha)`, the paper's Eve: `<=`
/// `ln 2 [R_B - R_E]^+` (docs/fbl.md (F3)) at `w` for every `w`, equal at
/// `w0` (docs/fjtdora.md, "Trajectory block"). May be `-inf` far from `w0`.
pub fn fbl_trajectory_surrogate(
    sys: &System,
    t: &FblTargets,
    link_params: (f64, f64, f64),
    w0: Point,
    w: Point,
) -> f64 {
    fbl_trajectory_surrogate_against(sys, &Nominal, t, link_params, w0, w)
}

/// [`fbl_trajectory_surrogate`] against the Eve model `eve` (with several Eve
/// terms, the worst Eve's penalty: docs/solver.md, "Several Eve terms").
pub fn fbl_trajectory_surrogate_against(
    sys: &System,
    eve: &dyn EveModel,
    t: &FblTargets,
    link_params: (f64, f64, f64),
    w0: Point,
    w: Point,
) -> f64 {
    let slot = fbl_slot_surrogate(sys, eve, Penalty::new(t), link_params, w0);
    slot.value_scaled(scaled(sys, w), scaled(sys, sys.bob))
}
