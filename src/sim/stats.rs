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
pub(crate) fn ln_gamma(x: f64) -> f64 {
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
pub(crate) fn incomplete_beta(a: f64, b: f64, x: f64) -> f64 {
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
pub(crate) fn t_two_sided_tail(t: f64, df: f64) -> f64 {
    let t = t.abs();
    incomplete_beta(0.5 * df, 0.5, df / (df + t * t))
}

/// The threshold t with P(|T_df| > t) = p (bisection; p in (0, 1)).
pub(crate) fn t_critical(p: f64, df: f64) -> f64 {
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

/// erfc(x), relative error < 1.2e-7 everywhere (Chebyshev fit, Numerical Recipes `erfcc`).
pub(crate) fn erfc(x: f64) -> f64 {
    let z = x.abs();
    let t = 1.0 / (1.0 + 0.5 * z);
    let poly = -z * z - 1.265_512_23
        + t * (1.000_023_68
            + t * (0.374_091_96
                + t * (0.096_784_18
                    + t * (-0.186_288_06
                        + t * (0.278_868_07
                            + t * (-1.135_203_98
                                + t * (1.488_515_87 + t * (-0.822_152_23 + t * 0.170_872_77))))))));
    let r = t * poly.exp();
    if x >= 0.0 { r } else { 2.0 - r }
}

/// ln(Gamma(b + a) / Gamma(b)) for a >= 0, b > 0, accurate also for b up to 1e13.
fn ln_gamma_ratio(b: f64, a: f64) -> f64 {
    if b < 1e6 {
        return ln_gamma(b + a) - ln_gamma(b);
    }
    // Stirling: the large terms combined, (b - 1/2) ln(1 + a/b) + a ln(b + a) - a + O(a / b^2).
    (b - 0.5) * (a / b).ln_1p() + a * (b + a).ln() - a + (1.0 / (b + a) - 1.0 / b) / 12.0
}

/// Noncentral F(2, 2b; 2 mu) at `x`: (CDF, 1 - CDF), each summed directly (no 1 - CDF
/// cancellation). Poisson(mu) mixture of I_y(1 + j, b), y = x / (x + b), for mu <= 1e6.
fn noncentral_f2_exact(x: f64, b: f64, mu: f64) -> (f64, f64) {
    let y = x / (x + b);
    let sd = mu.sqrt();
    let jm = mu.floor();
    let lo = (jm - 12.0 * sd - 30.0).max(0.0);
    let hi = jm + 12.0 * sd + 30.0;
    let ln_w = |j: f64| -mu + if mu > 0.0 { j * mu.ln() } else { 0.0 } - ln_gamma(j + 1.0);
    // t_a = y^a (1-y)^b Gamma(a+b) / (Gamma(a+1) Gamma(b)): I_y(a+1, b) = I_y(a, b) - t_a.
    let ln_t = |a: f64| a * y.ln() + b * (-y).ln_1p() + ln_gamma_ratio(b, a) - ln_gamma(a + 1.0);
    let (mut cdf, mut sf) = (0.0, 0.0);
    let a0 = 1.0 + jm;
    let (i0, c0) = (incomplete_beta(a0, b, y), incomplete_beta(b, a0, 1.0 - y));
    if mu <= 0.0 {
        return (i0, c0);
    }
    // Upward from the mode.
    let (mut i, mut c, mut j) = (i0, c0, jm);
    while j <= hi {
        let w = ln_w(j).exp();
        cdf += w * i.max(0.0);
        sf += w * c.max(0.0);
        let t = ln_t(1.0 + j).exp();
        i -= t;
        c += t;
        j += 1.0;
    }
    // Downward: I_y(a - 1, b) = I_y(a, b) + t_{a-1}.
    let (mut i, mut c, mut j) = (i0, c0, jm);
    while j > lo {
        let t = ln_t(j).exp();
        i += t;
        c -= t;
        j -= 1.0;
        let w = ln_w(j).exp();
        cdf += w * i.min(1.0);
        sf += w * c.max(0.0);
    }
    (cdf.min(1.0), sf.min(1.0))
}

/// The same for mu > 1e6: the numerator N = chi'^2_2(2 mu) / 2 is normal to a skewness
/// of 2 / sqrt(mu) < 2e-3; the denominator D = chi^2_{2b} / (2b) is integrated exactly
/// (Simpson over ln D, +-14 standard deviations).
fn noncentral_f2_normal_numerator(x: f64, b: f64, mu: f64) -> (f64, f64) {
    let (m, s) = (1.0 + mu, (1.0 + 2.0 * mu).sqrt());
    let sd_u = (1.0 / b).sqrt();
    let n = 1400;
    let h = 28.0 * sd_u / n as f64;
    let (mut norm, mut cdf, mut sf) = (0.0, 0.0, 0.0);
    for k in 0..=n {
        let u = -14.0 * sd_u + k as f64 * h;
        let wk = if k == 0 || k == n {
            1.0
        } else if k % 2 == 1 {
            4.0
        } else {
            2.0
        };
        let g = wk * (-b * (u.exp_m1() - u)).exp();
        let z = (x * u.exp() - m) / s;
        norm += g;
        cdf += g * 0.5 * erfc(-z / std::f64::consts::SQRT_2);
        sf += g * 0.5 * erfc(z / std::f64::consts::SQRT_2);
    }
    (cdf / norm, sf / norm)
}

/// Two-sided p-value of the least-squares statistic T = |h^|^2 S_ss (M - 1) / RSS of
/// a receiver with `m` symbols, under gamma = `gamma`: T is noncentral F(2, 2(M-1);
/// 2 gamma S_ss) given the symbols (docs/statistics.md "The exact per-slot test").
pub(crate) fn lsq_p_value(t: f64, m: u64, sss: f64, gamma: f64) -> f64 {
    if m < 3 || !(t.is_finite() && t >= 0.0 && gamma.is_finite() && gamma >= 0.0) {
        return if t.is_nan() || gamma.is_nan() {
            0.0
        } else {
            1.0
        };
    }
    let b = m as f64 - 1.0;
    let mu = gamma * sss;
    let (cdf, sf) = if mu <= 1e6 {
        noncentral_f2_exact(t, b, mu)
    } else {
        noncentral_f2_normal_numerator(t, b, mu)
    };
    (2.0 * cdf.min(sf)).min(1.0)
}

/// The family-wise rule of one run: K tests, each rejected when its p-value is
/// below alpha / K (Bonferroni), so P(any false rejection) <= alpha.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FamilyRule {
    /// Family-wise false-alarm bound: P(a correct closed form fails) <= alpha.
    pub family_alpha: f64,
    /// Number of tests in the family (silent slot quantities excluded).
    pub tests: usize,
    /// Per-test two-sided level alpha / K.
    pub per_test_alpha: f64,
    /// Degrees of freedom of the batch-means z-scores (batches - 1).
    pub df: f64,
    /// The |z| threshold t_{df}(1 - alpha / (2K)) of the batch-means tests.
    pub z_threshold: f64,
}

impl FamilyRule {
    /// The Bonferroni rule for `k` tests at family level `alpha` (`df` for the z-scores).
    pub(crate) fn bonferroni(alpha: f64, k: usize, df: f64) -> Self {
        let per = alpha / k.max(1) as f64;
        FamilyRule {
            family_alpha: alpha,
            tests: k,
            per_test_alpha: per,
            df,
            z_threshold: t_critical(per, df),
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
        for t in [0.5f64, 2.0, 30.0] {
            let exact = 1.0 - t / (2.0 + t * t).sqrt();
            assert!((t_two_sided_tail(t, 2.0) - exact).abs() < 1e-12);
        }
        // Tabulated t_{10}(0.975) = 2.228139.
        assert!((t_critical(0.05, 10.0) - 2.228_138_85).abs() < 1e-6);
        assert!((ln_gamma(10.0) - 362_880f64.ln()).abs() < 1e-12);
        // erfc(1) = 0.157299207050285, erfc(4) = 1.541725790028e-8.
        assert!((erfc(1.0) / 0.157_299_207_050_285 - 1.0).abs() < 2e-7);
        assert!((erfc(4.0) / 1.541_725_790_028e-8 - 1.0).abs() < 2e-7);
    }

    #[test]
    fn central_f_tail_is_exact() {
        // mu = 0: P(T <= x) = 1 - (1 + x / b)^(-b) for F(2, 2b).
        for (x, b) in [(0.01f64, 10.0f64), (1.0, 99.0), (7.0, 999.0), (20.0, 5e4)] {
            let (cdf, sf) = noncentral_f2_exact(x, b, 0.0);
            let exact_sf = (1.0 + x / b).powf(-b);
            assert!(
                (sf / exact_sf - 1.0).abs() < 1e-9,
                "{x} {b}: {sf} vs {exact_sf}"
            );
            assert!((cdf - (1.0 - exact_sf)).abs() < 1e-12);
        }
    }

    #[test]
    fn the_two_noncentral_branches_agree_at_the_switch() {
        // At mu = 1e6 the exact Poisson mixture and the normal-numerator integral agree.
        let mu: f64 = 1e6;
        for b in [999.0, 1e5] {
            for dz in [-5.0, -2.0, 0.0, 3.0, 5.0] {
                let sd = ((1.0 + 2.0 * mu) + (1.0 + mu) * (1.0 + mu) / b).sqrt();
                let x = 1.0 + mu + dz * sd;
                let (c1, s1) = noncentral_f2_exact(x, b, mu);
                let (c2, s2) = noncentral_f2_normal_numerator(x, b, mu);
                let tol = |p: f64| 2e-2 * p + 1e-9;
                assert!((c1 - c2).abs() < tol(c1), "b {b} dz {dz}: cdf {c1} vs {c2}");
                assert!((s1 - s2).abs() < tol(s1), "b {b} dz {dz}: sf {s1} vs {s2}");
            }
        }
    }
}
