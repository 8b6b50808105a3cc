//! Streaming estimators (the "monitor" modules): O(1) memory per work item.
//!
//! ## Regression SINR estimator (Bob, baseline Eve)
//!
//! A receiver observes `y_k = h s_k + w_k`, k = 1..M, with `w_k` i.i.d.
//! CN(0, sigma^2) independent of the known (genie) symbols `s_k`, and the SINR
//! is `gamma = |h|^2 / sigma^2` (E|s|^2 = 1). With `S_ss = sum |s|^2`,
//! `S_ys = sum y s*`, `S_yy = sum |y|^2`, the least-squares coefficient is
//! `h^ = S_ys / S_ss` and the residual `RSS = S_yy - |S_ys|^2 / S_ss`.
//! Conditionally on the symbols, `h^ ~ CN(h, sigma^2 / S_ss)` and
//! `RSS ~ sigma^2 Gamma(M - 1, 1)` are independent, so
//! `E|h^|^2 = |h|^2 + sigma^2 / S_ss`, `E[(M - 2) / RSS] = 1 / sigma^2`, and
//!
//! `gamma^ = |h^|^2 (M - 2) / RSS - 1 / S_ss`
//!
//! is **exactly unbiased** for any alphabet of s (it is conditioned on s), as
//! long as interference plus noise is Gaussian and independent of s, which
//! holds for every receiver here (AN z and all noises are Gaussian). It is
//! computed per batch; the slot estimate is the mean of the B batch
//! estimates, and its standard error the batch-means one, `sd / sqrt(B)`.
//!
//! ## MSE rate estimator (joint Eve, per coherence block)
//!
//! For an LMMSE estimate `s^` of Gaussian s with MSE `m = 1 / (1 + gamma)`,
//! the errors `e = s^ - s` are i.i.d. CN(0, m) within a block, so
//! `S = sum |e|^2 ~ m Gamma(M, 1)`, `E ln S = ln m + psi(M)`, `E[1/S] =
//! 1 / (m (M - 1))`. Hence `(psi(M) - ln S) / ln 2` is an exactly unbiased
//! estimate of the block's rate `log2(1 + gamma)` and `(M - 1) / S - 1` of its
//! SINR (Gaussian symbols; for QPSK / 16-QAM e is not exactly Gaussian and
//! the correction is approximate, of order 1 / M).

use num_complex::Complex64;
use serde::Serialize;

/// Sums for the regression SINR estimator of one receiver.
///
/// The sums are taken of the centred samples `r = y - c s` for a fixed reference
/// coefficient `c` (the simulator's true signal coefficient). The least-squares fit
/// of r on s gives `h^ - c` and the same residual, so the estimator is unchanged
/// algebraically; numerically, `RSS = S_rr - |S_rs|^2 / S_ss` no longer cancels
/// two numbers of size SNR x M at high SNR (docs/statistics.md).
#[derive(Debug, Clone, Copy, Default)]
pub struct RegressionAcc {
    pub n: u64,
    /// Reference coefficient c subtracted from every sample.
    pub c: Complex64,
    pub syy: f64,
    pub sss: f64,
    pub sys: Complex64,
}

impl RegressionAcc {
    /// Empty sums centred at the reference coefficient `c`.
    pub(crate) fn centred(c: Complex64) -> Self {
        RegressionAcc {
            c,
            ..Default::default()
        }
    }

    /// Add one observation `y` of the known symbol `s`.
    #[inline(always)]
    pub fn push(&mut self, y: Complex64, s: Complex64) {
        let r = y - self.c * s;
        self.n += 1;
        self.syy += r.norm_sqr();
        self.sss += s.norm_sqr();
        self.sys += r * s.conj();
    }

    /// The unbiased SINR estimate (module docs); needs n >= 3. Finite always.
    pub fn sinr(&self) -> f64 {
        if self.n < 3 || self.sss <= 0.0 {
            return 0.0;
        }
        let h2 = (self.sys / self.sss + self.c).norm_sqr();
        let rss = (self.syy - self.sys.norm_sqr() / self.sss).max(f64::MIN_POSITIVE);
        let g = h2 * (self.n as f64 - 2.0) / rss - 1.0 / self.sss;
        if g.is_finite() { g } else { 0.0 }
    }
}

/// The slot-pooled least-squares statistic of one receiver: `t = |h^|^2 S_ss (M - 1) / RSS`
/// over all `symbols` of the slot, noncentral F(2, 2(M-1); 2 gamma S_ss) given the symbols.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Default)]
pub struct LsqStat {
    pub t: f64,
    pub symbols: u64,
    pub sss: f64,
}

impl RegressionAcc {
    /// The sums of `self` and `o` (same reference coefficient).
    pub fn merged(&self, o: &RegressionAcc) -> RegressionAcc {
        RegressionAcc {
            n: self.n + o.n,
            c: self.c,
            syy: self.syy + o.syy,
            sss: self.sss + o.sss,
            sys: self.sys + o.sys,
        }
    }

    /// The least-squares statistic of these sums (finite; 0 without data).
    pub(crate) fn lsq_stat(&self) -> LsqStat {
        if self.n < 3 || self.sss <= 0.0 {
            return LsqStat::default();
        }
        let h2 = (self.sys / self.sss + self.c).norm_sqr();
        let rss = (self.syy - self.sys.norm_sqr() / self.sss).max(f64::MIN_POSITIVE);
        let t = h2 * self.sss * (self.n as f64 - 1.0) / rss;
        LsqStat {
            t: if t.is_finite() { t } else { f64::MAX },
            symbols: self.n,
            sss: self.sss,
        }
    }
}

/// Digamma psi(x) for x > 0 (recurrence to x >= 8, then the asymptotic series).
pub(crate) fn digamma(mut x: f64) -> f64 {
    let mut acc = 0.0;
    while x < 8.0 {
        acc -= 1.0 / x;
        x += 1.0;
    }
    let r = 1.0 / (x * x);
    acc + x.ln()
        - 0.5 / x
        - r * (1.0 / 12.0 - r * (1.0 / 120.0 - r * (1.0 / 252.0 - r * (1.0 / 240.0 - r / 132.0))))
}

/// Mean and batch-means standard error of `v` (0 standard error for fewer than 2 values).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Default)]
pub struct MeanSe {
    pub mean: f64,
    pub stderr: f64,
}

/// The mean of `v` and its standard error `sd / sqrt(len)`.
pub fn mean_se(v: &[f64]) -> MeanSe {
    let n = v.len();
    if n == 0 {
        return MeanSe::default();
    }
    let mean = v.iter().sum::<f64>() / n as f64;
    if n < 2 {
        return MeanSe { mean, stderr: 0.0 };
    }
    let var = v.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / (n as f64 - 1.0);
    MeanSe {
        mean,
        stderr: (var / n as f64).sqrt(),
    }
}

/// z-score (empirical - analytic) / stderr; 0 when both differences and errors vanish,
/// never NaN or infinite.
pub fn z_score(empirical: f64, analytic: f64, stderr: f64) -> f64 {
    let d = empirical - analytic;
    if d == 0.0 || !d.is_finite() {
        return 0.0;
    }
    let z = d / stderr.max(1e-300);
    z.clamp(-1e300, 1e300)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn digamma_matches_harmonic_numbers() {
        let euler = 0.577_215_664_901_532_9;
        let mut h = 0.0;
        for m in 1..200u32 {
            let psi = -euler + h;
            assert!((digamma(m as f64) - psi).abs() < 1e-12, "m = {m}");
            h += 1.0 / m as f64;
        }
    }

    #[test]
    fn z_score_is_finite() {
        assert_eq!(z_score(1.0, 1.0, 0.0), 0.0);
        assert!(z_score(1.0, 0.0, 0.0).is_finite());
    }
}
