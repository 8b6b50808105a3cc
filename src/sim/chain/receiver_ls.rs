//! Bob with least-squares estimated AN cancellation (docs/impairments.md
//! section 2, "In the simulator"): per coherence block he estimates the
//! composite AN coefficient by `c_hat = z^H y / ||z||^2` from the block's own
//! samples and subtracts `c_hat z` from the same samples. Nothing is buffered:
//! the regression of the cancelled samples on s needs only six block sums, from
//! which the cancelled sums follow exactly (O(1) memory for blocks up to 1e7
//! symbols). No hard decisions: the cancelled sample of a symbol is known only
//! when its block ends, so Bob's BER and MI are not reported in this mode.

use super::channel::{Block, Received};
use super::monitor::{LsFadingSums, Regression};
use super::source::Emitted;
use num_complex::Complex64;

/// Sums of one block of Bob's phase-II samples, centred at the true
/// coefficients: `u = y - c z - h s` (everything but the AN and the signal).
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct BobLs {
    /// True AN coefficient c of the block (centring only; Bob does not use it).
    c: Complex64,
    /// True signal coefficient h = h_b sqrt(a) of the block (centring only).
    h: Complex64,
    n: u64,
    suu: f64,
    sus: Complex64,
    suz: Complex64,
    szs: Complex64,
    szz: f64,
    sss: f64,
}

/// The centred sums of the cancelled samples `q_k = r_k - h s_k`,
/// `r = y - c_hat z`, of one block (docs/impairments.md eq. (I7)).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct CancelledSums {
    pub n: u64,
    /// sum |q_k|^2.
    pub sqq: f64,
    /// sum q_k s_k^*.
    pub sqs: Complex64,
    /// sum |s_k|^2.
    pub sss: f64,
}

impl BobLs {
    /// Start a block with coefficients `b` (empty sums).
    #[inline(always)]
    pub(crate) fn begin_block(&mut self, b: &Block) {
        *self = BobLs {
            c: b.bob_an(),
            h: b.hb * b.sa,
            ..BobLs::default()
        };
    }

    /// Add one channel use: Bob's sample `r.yb`, the symbol `e.s` and his AN `e.z`.
    #[inline(always)]
    pub(crate) fn observe(&mut self, e: &Emitted, r: &Received) {
        let u = r.yb - self.c * e.z - self.h * e.s;
        self.n += 1;
        self.suu += u.norm_sqr();
        self.sus += u * e.s.conj();
        self.suz += u * e.z.conj();
        self.szs += e.z * e.s.conj();
        self.szz += e.z.norm_sqr();
        self.sss += e.s.norm_sqr();
    }

    /// The block's cancelled sums from its six sums (docs/impairments.md eq. (I7)):
    /// with `P = I - z z^H / S_zz`, `q = P u - h z (z^H s) / S_zz`, so
    /// `sum |q|^2 = S_uu - |S_uz|^2/S_zz + |h|^2 |S_zs|^2/S_zz` (`P u` is orthogonal
    /// to z) and `sum q s^* = S_us - S_uz S_zs / S_zz - h |S_zs|^2 / S_zz`.
    pub(crate) fn cancelled(&self) -> CancelledSums {
        let (sqq, sqs) = if self.szz > 0.0 {
            let k = self.szs.norm_sqr() / self.szz;
            let pu = (self.suu - self.suz.norm_sqr() / self.szz).max(0.0);
            (
                pu + self.h.norm_sqr() * k,
                self.sus - self.suz * self.szs / self.szz - self.h * k,
            )
        } else {
            // z = 0 in the whole block (probability 0): nothing to estimate,
            // c_hat = 0 and the AN stays; counted as noise.
            let cz = self.c * self.c.conj() * self.szz;
            (self.suu + cz.re, self.sus)
        };
        CancelledSums {
            n: self.n,
            sqq,
            sqs,
            sss: self.sss,
        }
    }

    /// Close a block under fading: its gamma_LS from the block's true gains
    /// (gamma_0 = a|h_b|^2 / (|h_b fwd|^2 + 1), eq. (I9)) and the squared error
    /// of `conj(w) r - s` with `w = h / sigma^2`, `sigma^2 = |h|^2 + sigma_m^2`:
    /// `conj(w) r - s = conj(w) q - (sigma_m^2/sigma^2) s` (eq. (I10)).
    pub(crate) fn end_block_fading(&self, b: &Block, into: &mut LsFadingSums) {
        let q = self.cancelled();
        let m = q.n as f64;
        let h2 = self.h.norm_sqr();
        let sm2 = (b.hb * b.fwd).norm_sqr() + 1.0;
        let g0 = h2 / sm2;
        // 1 + gamma_LS = M (1 + g0) / (M + g0).
        let (num, den) = (m * (1.0 + g0), m + g0);
        let s2 = h2 + sm2;
        let w = self.h / s2;
        let rm = sm2 / s2;
        let err = w.norm_sqr() * q.sqq - 2.0 * rm * (w.conj() * q.sqs).re + rm * rm * q.sss;
        into.sinr_sum += m * (num / den - 1.0);
        into.rate_sum += m * (num / den).log2();
        into.err_sum += err.max(0.0);
        into.weight += m;
    }

    /// Close the block: add its cancelled sums to `into` (pooled sums centred at
    /// `into.acc.c`; re-centred from this block's h when they differ).
    pub(crate) fn end_block(&self, into: &mut Regression) {
        let q = self.cancelled();
        let acc = &mut into.acc;
        let d = self.h - acc.c;
        acc.n += q.n;
        acc.sss += q.sss;
        if d == Complex64::new(0.0, 0.0) {
            acc.syy += q.sqq;
            acc.sys += q.sqs;
        } else {
            // q' = q + d s: sums of the samples centred at acc.c instead of h.
            acc.syy += q.sqq + 2.0 * (d.conj() * q.sqs).re + d.norm_sqr() * q.sss;
            acc.sys += q.sqs + d * q.sss;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::source::cn;
    use super::*;
    use rand::SeedableRng;
    use rand_xoshiro::Xoshiro256PlusPlus;

    /// The sums derived from the six block sums equal those of the cancelled
    /// samples formed explicitly (buffered block, c_hat computed first).
    #[test]
    fn derived_sums_match_the_buffered_block() {
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(5);
        for len in [1usize, 2, 3, 17, 400] {
            let b = Block {
                kz: Complex64::new(3.0, -1.0),
                sa: 0.7,
                fwd: 0.3,
                hb: Complex64::new(-2.0, 5.0),
                he: Complex64::new(1.0, 0.0),
                v1: Complex64::new(0.0, 0.0),
            };
            let (c, h) = (b.bob_an(), b.hb * b.sa);
            let mut ls = BobLs::default();
            ls.begin_block(&b);
            let mut v = Vec::new();
            for _ in 0..len {
                let e = Emitted {
                    s: cn(&mut rng),
                    bits: 0,
                    z: cn(&mut rng),
                };
                let y = c * e.z + h * e.s + cn(&mut rng) * 1.7;
                let r = Received {
                    yb: y,
                    nu_e1: Complex64::new(0.0, 0.0),
                    ye2: Complex64::new(0.0, 0.0),
                };
                ls.observe(&e, &r);
                v.push((y, e.s, e.z));
            }
            let szz: f64 = v.iter().map(|t| t.2.norm_sqr()).sum();
            let c_hat = v.iter().map(|t| t.2.conj() * t.0).sum::<Complex64>() / szz;
            let q: Vec<(Complex64, Complex64)> = v
                .iter()
                .map(|t| (t.0 - c_hat * t.2 - h * t.1, t.1))
                .collect();
            let sqq: f64 = q.iter().map(|t| t.0.norm_sqr()).sum();
            let sqs: Complex64 = q.iter().map(|t| t.0 * t.1.conj()).sum();
            let d = ls.cancelled();
            let scale = 1.0 + sqq + h.norm_sqr() * len as f64;
            assert!(
                (d.sqq - sqq).abs() < 1e-10 * scale,
                "{len}: {} vs {sqq}",
                d.sqq
            );
            assert!(
                (d.sqs - sqs).norm() < 1e-10 * scale,
                "{len}: {} vs {sqs}",
                d.sqs
            );
            assert_eq!(d.n, len as u64);
        }
    }
}
