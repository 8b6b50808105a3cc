//! Gray QAM of TS 38.211 section 5.1 (QPSK, 16-, 64-, 256-QAM, unit average
//! energy) for coded packets, and the exact per-bit LLRs of an unbiased
//! observation r = s + n, n ~ CN(0, sigma2) (docs/coded-sim.md section 2).
//!
//! 38.211 maps bits b(0..Qm) so that the even bits b0, b2, .. set the real part
//! and the odd bits b1, b3, .. the imaginary part, each a Gray PAM:
//! x = (1 - 2 c0) (2^(m-1) - (1 - 2 c1) (2^(m-2) - ... (2 - (1 - 2 c_(m-1)))))
//! over the m = Qm / 2 bits c of its dimension, divided by sqrt(2 (4^m - 1) / 3).
//! The noise being circular, the sums over the constellation in the exact LLR
//! factor into a real and an imaginary sum, so the LLR of a real-part bit is
//! the exact log-sum-exp over the sqrt(M) levels of the real part alone.

use num_complex::Complex64;

/// One 38.211 QAM alphabet of Q_m bits per symbol.
#[derive(Debug, Clone, PartialEq)]
pub struct NrQam {
    qm: usize,
    /// The 2^(Qm/2) real levels, indexed by the dimension's bits (c0 as the
    /// most significant).
    levels: Vec<f64>,
}

impl NrQam {
    /// The alphabet of `qm` in {2, 4, 6, 8} bits per symbol (None otherwise).
    pub fn new(qm: usize) -> Option<Self> {
        if !matches!(qm, 2 | 4 | 6 | 8) {
            return None;
        }
        let m = qm / 2;
        let scale = (2.0 * ((1u64 << (2 * m)) - 1) as f64 / 3.0).sqrt();
        let levels = (0..1usize << m)
            .map(|idx| {
                let c = |j: usize| ((idx >> (m - 1 - j)) & 1) as f64;
                let mut w = 1.0;
                for (t, j) in (1..m).rev().enumerate() {
                    w = (1u64 << (t + 1)) as f64 - (1.0 - 2.0 * c(j)) * w;
                }
                (1.0 - 2.0 * c(0)) * w / scale
            })
            .collect();
        Some(NrQam { qm, levels })
    }

    /// Bits per symbol Q_m.
    pub fn bits_per_symbol(&self) -> usize {
        self.qm
    }

    /// The real levels, indexed by a dimension's bits (c0 most significant).
    pub fn levels(&self) -> &[f64] {
        &self.levels
    }

    /// The symbol of bits `b[0..Qm]` (0/1), 38.211 5.1.
    pub fn map(&self, b: &[u8]) -> Complex64 {
        let m = self.qm / 2;
        let (mut i, mut q) = (0usize, 0usize);
        for j in 0..m {
            i = (i << 1) | (b[2 * j] & 1) as usize;
            q = (q << 1) | (b[2 * j + 1] & 1) as usize;
        }
        Complex64::new(self.levels[i], self.levels[q])
    }

    /// Every constellation point, indexed by the bits b0 b1 .. as an integer
    /// with b0 the least significant bit.
    pub fn points(&self) -> Vec<Complex64> {
        (0..1usize << self.qm)
            .map(|v| {
                let b: Vec<u8> = (0..self.qm).map(|k| ((v >> k) & 1) as u8).collect();
                self.map(&b)
            })
            .collect()
    }

    /// Exact LLRs ln P(b=0 | r) / P(b=1 | r) of the Q_m bits of one symbol from
    /// the unbiased observation `r` with complex noise variance `sigma2`
    /// (`out[k]` for bit b_k). sigma2 = inf (a silent receiver) gives 0.
    pub fn llrs(&self, r: Complex64, sigma2: f64, out: &mut [f32]) {
        let m = self.qm / 2;
        if !(sigma2 > 0.0 && sigma2.is_finite()) {
            out[..self.qm].fill(0.0);
            return;
        }
        for (dim, x) in [(0usize, r.re), (1, r.im)] {
            for j in 0..m {
                let bit = m - 1 - j;
                let (mut l0, mut l1) = (f64::NEG_INFINITY, f64::NEG_INFINITY);
                for (idx, &a) in self.levels.iter().enumerate() {
                    let metric = -(x - a) * (x - a) / sigma2;
                    if (idx >> bit) & 1 == 0 {
                        l0 = log_add(l0, metric);
                    } else {
                        l1 = log_add(l1, metric);
                    }
                }
                out[2 * j + dim] = (l0 - l1) as f32;
            }
        }
    }
}

/// ln(e^a + e^b), exact (either may be -inf).
#[inline]
fn log_add(a: f64, b: f64) -> f64 {
    let (hi, lo) = if a > b { (a, b) } else { (b, a) };
    if lo == f64::NEG_INFINITY {
        hi
    } else {
        hi + (lo - hi).exp().ln_1p()
    }
}

/// The exact LLRs by brute force over all 2^Qm points (the definition; tests).
pub fn llrs_brute_force(points: &[Complex64], qm: usize, r: Complex64, sigma2: f64) -> Vec<f64> {
    (0..qm)
        .map(|k| {
            let (mut l0, mut l1) = (f64::NEG_INFINITY, f64::NEG_INFINITY);
            for (v, &x) in points.iter().enumerate() {
                let metric = -(r - x).norm_sqr() / sigma2;
                if (v >> k) & 1 == 0 {
                    l0 = log_add(l0, metric);
                } else {
                    l1 = log_add(l1, metric);
                }
            }
            l0 - l1
        })
        .collect()
}
