//! The per-slot trajectory surrogate: a global lower bound of the true per-slot
//! rate `ln(1 + gamma_B) - ln(1 + gamma_E)` (nats, no `[.]^+`, no 1/2) as a
//! function of the UAV position `w`, tight at the expansion point `w0`
//! (model.md, "Structure of the subproblems", trajectory bullets).
//!
//! # Scaling
//!
//! Everything here is non-dimensional: lengths are in units of the flying
//! height `H`, so squared distances `s = ||w - w_b||^2 + H^2` become
//! `s / H^2 >= 1`, and every gain constant `P gamma0` (m^2) is divided by `H^2`.
//! With Table 1 (`gamma0 = 1e8`, powers ~ 1e-3 W, `H = 100 m`) the scaled `s`,
//! roots and Eve constants are all O(1)..O(100) instead of 1e4..1e5.
//!
//! # The surrogate
//!
//! Bob: `1 + gamma_B = (s^2 + p s + q) / (s (s + r))` with `p = (Pa + Pb) g`,
//! `q = a Pa Pb g^2`, `r = (Pb + (1 - a) Pa) g`, `g = gamma0 / H^2`; the numerator
//! is `(s + s1)(s + s2)`, `s1, s2 >= 0`. So `ln(1 + gamma_B) = sum_i ln(s + c_i)
//! - sum_j ln(s + d_j)` with `c = {s1, s2}`, `d = {0, r}` after cancelling equal
//! constants (exactly: `a = 1` gives `c = {Pa g, Pb g}`, `d = {0, Pb g}`; `Pb = 0`
//! gives `c = {Pa g, 0}`, `d = {0, r}`). The concave part is kept, the convex part
//! `-sum_j ln(s + d_j)` is replaced by its tangent at `s0` (a global minorant).
//! The true Bob term decreases in `s`, so with `s >= s(w)` relaxed the surrogate
//! is `max_{s >= s(w)} G(s) <= G_true(s(w))`, equal at `w0`.
//!
//! Eve: `-ln(1 + gamma_E) = ln(1 - c2 / (v + c2 + c3)) = ln(v + c3) - ln(v + c2 + c3)`,
//! `c2 = a Pa g`, `c3 = (1 - a) Pa g`, increasing and concave in
//! `v = ||w - w_e||^2 / H^2 + 1`; `v` is replaced by its tangent `v_t` at `w0`
//! (below the convex function), so the Eve part is a minorant as well; it is
//! `-inf` where `v_t + c3 <= 0`. Two forms (docs/solver.md, "Eve term"):
//!
//! - **exact in `v_t`** while `sigma0 = (v0 + c3) / (v0 + c2 + c3) >= 0.1`;
//! - **linearised** at high SNR (`sigma0 < 0.1`): the convex `-ln(v_t + c2 + c3)`
//!   is replaced by its tangent at `v0` as well (a global under-estimator), so
//!   the term is `ln(v_t + c3) - ln(u0) - (v_t - v0) / u0`, `u0 = v0 + c2 + c3`.
//!   The exact form would need `1 - c2 / u` to relative accuracy `sigma0`, which
//!   an interior-point solver cannot deliver once `sigma0` is ~1e-7.
//!
//! With several Eve terms (`EveModel::distance_terms_scaled`, e.g. several Eves)
//! each term has its own `v_k`, tangent and form, and the Eve part is their
//! minimum: the worst Eve (docs/solver.md, "Several Eve terms").

use super::fbl_surrogate::FblTerms;
use crate::model::eve::{EveModel, Nominal};
use crate::model::{Point, System};

/// Smallest `sigma0 = 1 / (1 + gamma_E(w0))` at which the Eve term is kept
/// exact in `v_t`; below it the dropped curvature is < 1 % of the kept one.
pub(crate) const EXACT_EVE_MIN_SIGMA: f64 = 0.1;

/// The per-slot data of the surrogate in scaled units (see module docs).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct SlotSurrogate {
    /// False when `Pa = 0` or `alpha = 0`: the slot's rate is identically 0.
    pub active: bool,
    /// Constants `c_i` of the kept concave terms `ln(s + c_i)`.
    pub concave: Vec<f64>,
    /// Constants `d_j` of the linearised convex terms `-ln(s + d_j)`.
    pub convex: Vec<f64>,
    /// Expansion point `s0 = ||w0 - w_b||^2 / H^2 + 1`.
    pub s0: f64,
    /// Slope `K = sum_j 1 / (s0 + d_j)` of the linearised convex part.
    pub slope: f64,
    /// `sum_j ln(s0 + d_j)`: the convex part's value at `s0`.
    pub convex_at_s0: f64,
    /// Eve constants `c2 = a Pa g`, `c3 = (1 - a) Pa g`.
    pub c2: f64,
    pub c3: f64,
    /// Scaled expansion point `w0 / H` and Bob `w_b / H`.
    pub w0: Point,
    pub bob: Point,
    /// The Eve terms, one per convex distance term of the model (at least
    /// one); the Eve part is their minimum (docs/solver.md, "Several Eve terms").
    pub eve: Vec<EveTerm>,
    /// FJTDORA's short-packet terms (`fbl_surrogate`); `None` for the ASR.
    pub fbl: Option<FblTerms>,
}

/// One convex Eve distance term `v_k` of a slot, expanded at `w0`.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct EveTerm {
    /// `v_k(w0) = f_k(w0 / H) + 1` (`||w0 - w_e||^2 / H^2 + 1` for the paper's Eve).
    pub v0: f64,
    /// `sigma0 = (v0 + c3) / (v0 + c2 + c3)`: `1 / (1 + gamma_E)` at `w0`.
    pub sigma0: f64,
    /// Whether the term is exact in `v_t` (else linearised, module docs).
    pub exact: bool,
    /// Gradient of `v_k` at `w0` (scaled; `2 (w0 - w_e) / H` for the paper's Eve).
    pub grad_v: Point,
}

/// Scaled copy of a point: `w / H`.
pub(crate) fn scaled(sys: &System, w: Point) -> Point {
    [w[0] / sys.height, w[1] / sys.height]
}

/// Scaled `||w - g||^2 + 1` for scaled points.
pub(crate) fn scaled_dist_sq(w: Point, g: Point) -> f64 {
    let dx = w[0] - g[0];
    let dy = w[1] - g[1];
    dx * dx + dy * dy + 1.0
}

impl SlotSurrogate {
    /// Build the surrogate of a slot with powers `pa`, `pb` (W), split `alpha`,
    /// expanded at the (unscaled) position `w0`, against `eve` (whose
    /// `distance_terms_scaled` gives each term's `v0 - 1` and `grad_v`).
    pub(crate) fn new(
        sys: &System,
        eve: &dyn EveModel,
        link_params: (f64, f64, f64),
        w0: Point,
    ) -> Self {
        let (pa, pb, alpha) = link_params;
        let g = sys.gamma0 / (sys.height * sys.height);
        let w0s = scaled(sys, w0);
        let bob = scaled(sys, sys.bob);
        let s0 = scaled_dist_sq(w0s, bob);
        let terms = eve.distance_terms_scaled(sys, w0s);
        let a = alpha;
        let active = pa > 0.0 && a > 0.0;
        let (mut concave, mut convex) = if !active {
            (vec![], vec![])
        } else if a >= 1.0 {
            (vec![pa * g, pb * g], vec![0.0, pb * g])
        } else if pb <= 0.0 {
            (vec![pa * g, 0.0], vec![0.0, (1.0 - a) * pa * g])
        } else {
            let p = (pa + pb) * g;
            let q = a * pa * pb * g * g;
            let r = (pb + (1.0 - a) * pa) * g;
            // p^2 - 4q = g^2 ((Pa - Pb)^2 + 4 (1 - a) Pa Pb): no cancellation.
            let disc = g * g * ((pa - pb) * (pa - pb) + 4.0 * (1.0 - a) * pa * pb);
            let root = p + disc.sqrt();
            (vec![0.5 * root, 2.0 * q / root], vec![0.0, r])
        };
        // Cancel exactly equal constants: ln(s + c) - ln(s + c) = 0.
        let mut i = 0;
        while i < concave.len() {
            if let Some(j) = convex.iter().position(|&d| d == concave[i]) {
                concave.swap_remove(i);
                convex.swap_remove(j);
            } else {
                i += 1;
            }
        }
        let slope = convex.iter().map(|d| 1.0 / (s0 + d)).sum();
        let convex_at_s0 = convex.iter().map(|d| (s0 + d).ln()).sum();
        let (c2, c3) = if active {
            (a * pa * g, (1.0 - a) * pa * g)
        } else {
            (0.0, 0.0)
        };
        let eve = terms
            .into_iter()
            .map(|(f0, grad_v)| {
                let v0 = f0 + 1.0;
                let sigma0 = (v0 + c3) / (v0 + c2 + c3);
                EveTerm {
                    v0,
                    sigma0,
                    exact: sigma0 >= EXACT_EVE_MIN_SIGMA,
                    grad_v,
                }
            })
            .collect();
        SlotSurrogate {
            active,
            concave,
            convex,
            s0,
            slope,
            convex_at_s0,
            c2,
            c3,
            w0: w0s,
            bob,
            eve,
            fbl: None,
        }
    }

    /// The Bob part `G(s) = sum ln(s + c_i) - [convex_at_s0 + K (s - s0)]`.
    pub(crate) fn bob_at(&self, s: f64) -> f64 {
        let kept: f64 = self.concave.iter().map(|c| (s + c).ln()).sum();
        let g = kept - self.convex_at_s0 - self.slope * (s - self.s0);
        match &self.fbl {
            None => g,
            Some(t) => g + t.constant[0] + t.bob_at(s),
        }
    }

    fn bob_slope(&self, s: f64) -> f64 {
        let g = self.concave.iter().map(|c| 1.0 / (s + c)).sum::<f64>() - self.slope;
        match &self.fbl {
            None => g,
            Some(t) => g + t.bob_slope(s),
        }
    }

    /// `max_{s >= s_min} G(s)` (G is concave; its maximiser is below `s0`).
    pub(crate) fn bob_best(&self, s_min: f64) -> f64 {
        if self.bob_slope(s_min) <= 0.0 {
            return self.bob_at(s_min);
        }
        let (mut lo, mut hi) = (s_min, self.s0.max(s_min));
        for _ in 0..200 {
            if self.bob_slope(hi) <= 0.0 {
                break;
            }
            hi = 2.0 * hi + 1.0;
        }
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if self.bob_slope(mid) > 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
            if hi - lo <= 1e-15 * hi {
                break;
            }
        }
        self.bob_at(lo).max(self.bob_at(hi))
    }

    /// Tangent of Eve term `k`'s `v_k` at `w0`, evaluated at the scaled point `ws`.
    pub(crate) fn v_tangent(&self, k: usize, ws: Point) -> f64 {
        let t = &self.eve[k];
        t.v0 + t.grad_v[0] * (ws[0] - self.w0[0]) + t.grad_v[1] * (ws[1] - self.w0[1])
    }

    /// Eve term `k`'s part at the tangent value `v`: `ln(1 - c2 / (v + c2 + c3))`
    /// (exact form) or `ln(v + c3) - ln(u0) - (v - v0) / u0` (linearised form);
    /// `-inf` where `v + c3 <= 0`.
    pub(crate) fn eve_at(&self, k: usize, v: f64) -> f64 {
        if self.c2 == 0.0 {
            return 0.0;
        }
        if v + self.c3 <= 0.0 {
            return f64::NEG_INFINITY;
        }
        let t = &self.eve[k];
        if t.exact {
            (-self.c2 / (v + self.c2 + self.c3)).ln_1p()
        } else {
            // ln((v + c3) / (v0 + c3)) + ln(sigma0) - (v - v0) / u0, each piece O(1).
            let m0 = t.v0 + self.c3;
            let u0 = m0 + self.c2;
            ((v - t.v0) / m0).ln_1p() + t.sigma0.ln() - (v - t.v0) / u0
        }
    }

    /// Eve term `k`'s whole part at `ws` with the short-packet penalty, relative
    /// to term 0's constant (which `bob_at` carries).
    pub(crate) fn eve_term_at(&self, k: usize, ws: Point) -> f64 {
        let v = self.v_tangent(k, ws);
        let e = self.eve_at(k, v);
        match &self.fbl {
            None => e,
            Some(t) => e + t.eve_at(k, v, self.c3) + (t.constant[k] - t.constant[0]),
        }
    }

    /// The surrogate (nats) at the scaled position `ws`: Bob's part plus the
    /// minimum of the Eve terms (the worst Eve; docs/solver.md, "Several Eve terms").
    pub(crate) fn value_scaled(&self, ws: Point, bob: Point) -> f64 {
        if !self.active {
            return 0.0;
        }
        let s_min = scaled_dist_sq(ws, bob);
        if self.eve.len() > 1 {
            let worst = (0..self.eve.len())
                .map(|k| self.eve_term_at(k, ws))
                .fold(f64::INFINITY, f64::min);
            return self.bob_best(s_min) + worst;
        }
        let v = self.v_tangent(0, ws);
        let value = self.bob_best(s_min) + self.eve_at(0, v);
        match &self.fbl {
            None => value,
            Some(t) => value + t.eve_at(0, v, self.c3),
        }
    }
}

/// Per-slot surrogate (nats) at candidate position `w`, expanded at `w0`, for
/// powers `(pa, pb, alpha)`: `<=` the true `ln(1+gamma_B) - ln(1+gamma_E)` at
/// `w`, equal at `w = w0`. May be `-inf` far from `w0`; never NaN for finite,
/// valid inputs. The paper's Eve.
pub fn trajectory_surrogate(
    sys: &System,
    link_params: (f64, f64, f64),
    w0: Point,
    w: Point,
) -> f64 {
    trajectory_surrogate_against(sys, &Nominal, link_params, w0, w)
}

/// [`trajectory_surrogate`] against the Eve model `eve`: `<=` the true rate
/// against `eve` at `w`, equal at `w0` (docs/robust-eve.md (E3)).
pub fn trajectory_surrogate_against(
    sys: &System,
    eve: &dyn EveModel,
    link_params: (f64, f64, f64),
    w0: Point,
    w: Point,
) -> f64 {
    let slot = SlotSurrogate::new(sys, eve, link_params, w0);
    slot.value_scaled(scaled(sys, w), scaled(sys, sys.bob))
}
