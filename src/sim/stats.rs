//! Tail probabilities and the family-wise decision rule of `validate`
//! (docs/statistics.md "The decision rule").
//!
//! A batch-means z-score with B batches of (near-)normal batch estimates is
//! Student-t with B - 1 degrees of freedom under the null. With K z-scores in
//! one run and the per-score threshold `t*` solving `P(|T_{B-1}| > t*) = alpha / K`,
//! Bonferroni's inequality bounds the probability that any of them exceeds `t*`
//! by alpha, whatever their dependence.

use serde::Serialize;

/// ln Gamma(x) for x > 0 (Lanczos, g = 7, n = 9; relative error < 1e-14).
pub fn ln_gamma(x: f64) -> f64 {
    const C: [f64; 9] = [
        0.999_999_999_999_809_9,
        676.520_368_121_885_1,
        -1_259.139_216_722_402_8,
        771.323_428_777_653_1,
        -176.615_029_162_140_6,
        12.507_343_278_686_905,
        -0.138_571_095_265_720_12,
        9.984_369_578_019_572e-6,
        1.505_632_735_149_311_6e-7,
    ];
    if x < 0.5 {
        let pi = std::f64::consts::PI;
        return (pi / (pi * x).sin()).ln() - ln_gamma(1.0 - x);
    }
    let x = x - 1.0;
    let mut a = C[0];
    let t = x + 7.5;
    for (i, c) in C.iter().enumerate().skip(1) {
        a += c / (x + i as f64);
    }
    0.5 * (2.0 * std::f64::consts::PI).ln() + (x + 0.5) * t.ln() - t + a.ln()
}

/// Continued fraction of the regularized incomplete beta (modified Lentz).
fn beta_cf(a: f64, b: f64, x: f64) -> f64 {
    let tiny = 1e-300;
    let (qab, qap, qam) = (a + b, a + 1.0, a - 1.0);
    let mut c = 1.0;
    let mut d = 1.0 - qab * x / qap;
    if d.abs() < tiny {
        d = tiny;
    }
    d = 1.0 / d;
    let mut h = d;
    for m in 1..500 {
        let m = m as f64;
        let m2 = 2.0 * m;
        for aa in [
            m * (b - m) * x / ((qam + m2) * (a + m2)),
            -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2)),
        ] {
            d = 1.0 + aa * d;
            if d.abs() < tiny {
                d = tiny;
            }
            c = 1.0 + aa / c;
            if c.abs() < tiny {
                c = tiny;
            }
            d = 1.0 / d;
            h *= d * c;
        }
        if (d * c - 1.0).abs() < 1e-15 {
            break;
        }
    }
    h
}

/// Regularized incomplete beta I_x(a, b) for a, b > 0, x in [0, 1].
pub fn incomplete_beta(a: f64, b: f64, x: f64) -> f64 {
    if x <= 0.0 {
        return 0.0;
    }
    if x >= 1.0 {
        return 1.0;
    }
    let ln_front = ln_gamma(a + b) - ln_gamma(a) - ln_gamma(b) + a * x.ln() + b * (1.0 - x).ln();
    if x < (a + 1.0) / (a + b + 2.0) {
        ln_front.exp() * beta_cf(a, b, x) / a
    } else {
        1.0 - ln_front.exp() * beta_cf(b, a, 1.0 - x) / b
    }
}

/// Two-sided Student-t tail P(|T_df| > t) = I_{df/(df+t^2)}(df/2, 1/2).
pub fn t_two_sided_tail(t: f64, df: f64) -> f64 {
    let t = t.abs();
    incomplete_beta(0.5 * df, 0.5, df / (df + t * t))
}

/// The threshold t with P(|T_df| > t) = p (bisection; p in (0, 1)).
pub fn t_critical(p: f64, df: f64) -> f64 {
    let (mut lo, mut hi) = (0.0f64, 1.0f64);
    while t_two_sided_tail(hi, df) > p && hi < 1e12 {
        hi *= 2.0;
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if t_two_sided_tail(mid, df) > p {
            lo = mid;
        } else {
            hi = mid;
        }
        if hi - lo <= 1e-12 * hi {
            break;
        }
    }
    hi
}

/// The family-wise rule of one run: K z-scores, each Student-t with `df`
/// degrees of freedom under the null, rejected when |z| >= `threshold`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FamilyRule {
    /// Family-wise false-alarm bound (Bonferroni): P(any |z| >= threshold) <= alpha.
    pub family_alpha: f64,
    /// Number of z-scores in the family (silent slot quantities excluded).
    pub z_scores: usize,
    /// Degrees of freedom of each z-score (batches - 1).
    pub df: f64,
    /// Per-score two-sided level alpha / K.
    pub per_score_alpha: f64,
    /// The |z| threshold t_{df}(1 - alpha / (2K)).
    pub threshold: f64,
}

impl FamilyRule {
    /// The Bonferroni rule for `k` z-scores with `df` degrees of freedom at family level `alpha`.
    pub fn bonferroni(alpha: f64, k: usize, df: f64) -> Self {
        let per = alpha / k.max(1) as f64;
        FamilyRule {
            family_alpha: alpha,
            z_scores: k,
            df,
            per_score_alpha: per,
            threshold: t_critical(per, df),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tails_match_known_values() {
        // Large df approaches the normal: P(|Z| > 1.959964) = 0.05, P(|Z| > 5) = 5.733e-7.
        assert!((t_two_sided_tail(1.959_963_985, 1e6) - 0.05).abs() < 1e-6);
        assert!((t_two_sided_tail(5.0, 1e6) / 5.733_031_438e-7 - 1.0).abs() < 1e-3);
        // t_1 is Cauchy: P(|T| > t) = 1 - 2 atan(t) / pi.
        for t in [0.3, 1.0, 7.0] {
            let exact = 1.0 - 2.0 * f64::atan(t) / std::f64::consts::PI;
            assert!((t_two_sided_tail(t, 1.0) - exact).abs() < 1e-12);
        }
        // t_2: P(|T| > t) = 1 - t / sqrt(2 + t^2).
        for t in [0.5, 2.0, 30.0] {
            let exact = 1.0 - t / (2.0 + t * t).sqrt();
            assert!((t_two_sided_tail(t, 2.0) - exact).abs() < 1e-12);
        }
        // Tabulated t_{10}(0.975) = 2.228139.
        assert!((t_critical(0.05, 10.0) - 2.228_138_85).abs() < 1e-6);
        assert!((ln_gamma(10.0) - 362_880f64.ln()).abs() < 1e-12);
    }
}
