//! Secrecy outage probability per block under the pinned Rician model:
//! P(0.5 [log2(1+gamma_B) - log2(1+gamma_E)] < R_s) by quadrature with the
//! breakpoints of the outage region, by a fast route (what the simulator
//! calls) and the reference route it replaced (docs/impairments.md section 4).

use super::fading::{GainRule, sinr_form};
use super::impairments::sinr_bob_residual;
use super::link::SlotLink;

/// Rates within this many bit/s/Hz below the target are not an outage, so a
/// tie (a LoS slot whose target is its own design rate) is decided the same
/// way by every route, not by rounding (docs/impairments.md section 4).
pub const OUTAGE_TIE_BITS: f64 = 1e-9;

/// The outage event of one block: 0.5 [log2(1+gamma_B) - log2(1+gamma_E)] <
/// R_s - [`OUTAGE_TIE_BITS`] (docs/impairments.md eq. (R6)).
pub fn rate_in_outage(gamma_b: f64, gamma_e: f64, target_rate: f64) -> bool {
    let rate = 0.5 * (gamma_b.ln_1p() - gamma_e.ln_1p()) / std::f64::consts::LN_2;
    rate < target_rate - OUTAGE_TIE_BITS
}

/// P(0.5 [log2(1+gamma_B) - log2(1+gamma_E)] < R_s) per block
/// (docs/impairments.md eq. (R6), with R_s lowered by [`OUTAGE_TIE_BITS`]):
/// given |h1|^2, the outage region in (|h2|^2, |h3|^2) is integrated exactly
/// in |h2|^2 (its CDF) and by the rule in |h3|^2 up to where the outage
/// becomes certain; then averaged over |h1|^2, split where that point is
/// infinite. The LoS rule gives the 0/1 indicator [`rate_in_outage`].
pub fn secrecy_outage(rule: &GainRule, l: &SlotLink, rho: f64, target_rate: f64) -> f64 {
    outage_by(rule, l, rho, target_rate, false)
}

/// The same probability by the reference route (docs/impairments.md section
/// 4): Gauss-Legendre CDF, every clipped panel graded 24 times, no skipping.
pub fn secrecy_outage_reference(rule: &GainRule, l: &SlotLink, rho: f64, target_rate: f64) -> f64 {
    outage_by(rule, l, rho, target_rate, true)
}

/// The x1 integral of eq. (R6), by the fast or the reference route.
fn outage_by(rule: &GainRule, l: &SlotLink, rho: f64, target_rate: f64, reference: bool) -> f64 {
    if rule.is_los() {
        let out = rate_in_outage(sinr_bob_residual(l, rho), l.sinr_eve(), target_rate);
        return if out { 1.0 } else { 0.0 };
    }
    let scale = (2.0 * (target_rate - OUTAGE_TIE_BITS)).exp2();
    if l.pa * l.h_ab <= 0.0 {
        // gamma_B = 0: outage iff R_s > 0 or gamma_E > 0 (a.s. when a Pa h_ae > 0).
        let certain = scale > 1.0 || l.alpha * l.pa * l.h_ae > 0.0;
        return if certain { 1.0 } else { 0.0 };
    }
    if !reference {
        return outage_fast(rule, l, rho, scale);
    }
    // Beyond x1_c the outage is certain whatever |h2|^2, |h3|^2, and where the
    // certain-outage threshold of |h3|^2 goes to infinity (roots of a
    // quadratic in x1) the conditional probability steepens: split the x1
    // integral at both (docs/impairments.md section 4).
    let (g2, a) = (l.pb * l.h_ab, l.alpha);
    let x1_c = if rho > 0.0 && g2 > 0.0 && a < 1.0 && scale > 1.0 {
        (a * (g2 + 1.0) / ((1.0 - a) * (scale - 1.0)) - 1.0) / (rho * g2)
    } else {
        f64::INFINITY
    };
    if x1_c <= 0.0 {
        return 1.0;
    }
    let mut cuts = vec![0.0];
    cuts.extend(
        threshold_poles(g2, a, rho, scale)
            .into_iter()
            .filter(|&u| u > 0.0 && u < x1_c),
    );
    cuts.push(x1_c);
    let mut total = if x1_c.is_finite() {
        1.0 - rule.cdf_by_gauss_legendre(x1_c)
    } else {
        0.0
    };
    for pair in cuts.windows(2) {
        total += rule.expect_between(pair[0], pair[1], |x1| {
            outage_given_x1_reference(rule, l, rho, scale, x1)
        });
    }
    total.clamp(0.0, 1.0)
}

/// The fast x1 integral: the outage is certain beyond x1_top, where the
/// certain-outage point x3_top of [`outage_given_x1`] reaches 0 (p(x1) = p*);
/// below, it is split and graded where x3_top is infinite, which is where the
/// conditional probability leaves its plateau (docs/impairments.md section 4).
fn outage_fast(rule: &GainRule, l: &SlotLink, rho: f64, scale: f64) -> f64 {
    let (g2, a, c1) = (l.pb * l.h_ab, l.alpha, l.pa * l.h_ab);
    let xc = rule.x_max() * c1;
    let x1_top = if rho * g2 > 0.0 && a > 0.0 && a < 1.0 && scale > 1.0 {
        let p_star = (xc * a / (scale - 1.0) - 1.0) / (xc * (1.0 - a));
        ((g2 + 1.0) * p_star - 1.0) / (rho * g2)
    } else {
        f64::INFINITY
    };
    if x1_top <= 0.0 {
        return 1.0;
    }
    let certain = if x1_top.is_finite() {
        1.0 - rule.cdf(x1_top)
    } else {
        0.0
    };
    let mut cuts = vec![0.0];
    cuts.extend(
        top_poles(g2, a, rho, scale, xc)
            .into_iter()
            .filter(|&u| u > 0.0 && u < x1_top),
    );
    cuts.push(x1_top);
    let mut inner = |x1| outage_given_x1(rule, l, rho, scale, x1);
    let mut total = certain;
    for pair in cuts.windows(2) {
        total += rule.expect_between_adaptive(pair[0], pair[1], None, &mut inner);
    }
    total.clamp(0.0, 1.0)
}

/// The x1 where a = ge_b(x1) (1-a) q(x1), i.e. the certain-outage threshold of
/// |h3|^2 is infinite: roots of A u^2 + B u + C with G = g2 + 1, m = (1-a)(1-scale).
fn threshold_poles(g2: f64, a: f64, rho: f64, scale: f64) -> Vec<f64> {
    if a >= 1.0 {
        return vec![];
    }
    let gg = g2 + 1.0;
    let m = (1.0 - a) * (1.0 - scale);
    let qa = m * rho * g2 * g2;
    let qb = g2 * (a * gg + m) + m * rho * g2 - a * scale * gg * rho * g2;
    let qc = a * gg + m - a * scale * gg;
    quadratic_roots(qa, qb, qc)
}

/// The x1 where x3_top of [`outage_given_x1`] is infinite, a = ge_top(x1) (1-a) q(x1):
/// with beta = x_max c1, M = 1 + beta (1-a) p = m0 + m1 x1, q = q0 + q1 x1 and
/// n = beta a + (1 - scale) M, the roots of a scale M - (1-a) q n (docs/impairments.md section 4).
fn top_poles(g2: f64, a: f64, rho: f64, scale: f64, beta: f64) -> Vec<f64> {
    if a >= 1.0 {
        return vec![];
    }
    let gg = g2 + 1.0;
    let (m0, m1) = (
        1.0 + beta * (1.0 - a) / gg,
        beta * (1.0 - a) * rho * g2 / gg,
    );
    let (q0, q1) = (1.0 / gg, g2 / gg);
    let (n0, n1) = (beta * a + (1.0 - scale) * m0, (1.0 - scale) * m1);
    let qa = -(1.0 - a) * q1 * n1;
    let qb = a * scale * m1 - (1.0 - a) * (q0 * n1 + q1 * n0);
    let qc = a * scale * m0 - (1.0 - a) * q0 * n0;
    quadratic_roots(qa, qb, qc)
}

/// Real roots of qa u^2 + qb u + qc, ascending (the cancellation-free form).
fn quadratic_roots(qa: f64, qb: f64, qc: f64) -> Vec<f64> {
    if qa == 0.0 {
        return if qb != 0.0 { vec![-qc / qb] } else { vec![] };
    }
    let disc = qb * qb - 4.0 * qa * qc;
    if disc < 0.0 {
        return vec![];
    }
    let t = -0.5 * (qb + qb.signum() * disc.sqrt());
    let mut roots = vec![t / qa];
    if t != 0.0 {
        roots.push(qc / t);
    }
    roots.sort_by(f64::total_cmp);
    roots
}

/// P(outage | |h1|^2 = x1 h_ab) with scale = 2^(2 R_s), reference route.
fn outage_given_x1_reference(rule: &GainRule, l: &SlotLink, rho: f64, scale: f64, x1: f64) -> f64 {
    let g2 = l.pb * l.h_ab;
    let (c1, c3, a) = (l.pa * l.h_ab, l.pa * l.h_ae, l.alpha);
    let p = (1.0 + rho * g2 * x1) / (g2 + 1.0);
    let q = (1.0 + g2 * x1) / (g2 + 1.0);
    // gamma_B < t(x3) = scale (1 + gamma_E(x3)) - 1  <=>  x2 c1 d < t, d = a - t (1-a) p.
    let x2_threshold = |x3: f64| -> f64 {
        let t = scale * (1.0 + sinr_form(a, c3, x3, q)) - 1.0;
        let d = a - t * (1.0 - a) * p;
        if t <= 0.0 {
            0.0
        } else if c1 <= 0.0 || d <= 0.0 {
            f64::INFINITY
        } else {
            t / (c1 * d)
        }
    };
    // d <= 0 (certain outage) <=> gamma_E(x3) >= ge_b; x3_b solves gamma_E(x3_b) = ge_b.
    let ge_b = if a < 1.0 {
        (a / ((1.0 - a) * p) + 1.0) / scale - 1.0
    } else {
        f64::INFINITY
    };
    if c1 <= 0.0 {
        // gamma_B = 0: outage iff t > 0, i.e. R_s > 0 or gamma_E > 0 (a.s. when a c3 > 0).
        return if scale > 1.0 || a * c3 > 0.0 {
            1.0
        } else {
            0.0
        };
    }
    if ge_b <= 0.0 {
        return 1.0;
    }
    let den = c3 * (a - ge_b * (1.0 - a) * q);
    let x3_b = if ge_b.is_finite() && den > 0.0 {
        ge_b / den
    } else {
        f64::INFINITY
    };
    let certain = if x3_b.is_finite() {
        1.0 - rule.cdf_by_gauss_legendre(x3_b)
    } else {
        0.0
    };
    certain + rule.expect_below(x3_b, |x3| rule.cdf_by_gauss_legendre(x2_threshold(x3)))
}

/// P(outage | |h1|^2 = x1 h_ab) with scale = 2^(2 R_s): the x3 integral up to
/// x3_top, where Bob's threshold x2 reaches the rule's largest node power
/// (beyond, the outage is certain), with the monotone stop towards x3_top.
fn outage_given_x1(rule: &GainRule, l: &SlotLink, rho: f64, scale: f64, x1: f64) -> f64 {
    let g2 = l.pb * l.h_ab;
    let (c1, c3, a) = (l.pa * l.h_ab, l.pa * l.h_ae, l.alpha);
    let p = (1.0 + rho * g2 * x1) / (g2 + 1.0);
    let q = (1.0 + g2 * x1) / (g2 + 1.0);
    if c1 <= 0.0 {
        // gamma_B = 0: outage iff t > 0, i.e. R_s > 0 or gamma_E > 0 (a.s. when a c3 > 0).
        return if scale > 1.0 || a * c3 > 0.0 {
            1.0
        } else {
            0.0
        };
    }
    // x2 threshold t / (c1 d) = x_max  <=>  t = t_top; gamma_E(x3_top) = ge_top.
    let x_max = rule.x_max();
    let t_top = x_max * c1 * a / (1.0 + x_max * c1 * (1.0 - a) * p);
    let ge_top = (t_top + 1.0) / scale - 1.0;
    if ge_top < 0.0 {
        return 1.0;
    }
    let den = c3 * (a - ge_top * (1.0 - a) * q);
    let x3_top = if den > 0.0 {
        ge_top / den
    } else {
        f64::INFINITY
    };
    let x2_threshold = |x3: f64| -> f64 {
        let t = scale * (1.0 + sinr_form(a, c3, x3, q)) - 1.0;
        let d = a - t * (1.0 - a) * p;
        if t <= 0.0 {
            0.0
        } else if d <= 0.0 {
            f64::INFINITY
        } else {
            t / (c1 * d)
        }
    };
    let certain = if x3_top.is_finite() {
        1.0 - rule.cdf(x3_top)
    } else {
        0.0
    };
    let mut phi = |x3: f64| rule.cdf(x2_threshold(x3));
    certain + rule.expect_between_adaptive(0.0, x3_top, Some(1.0), &mut phi)
}
