//! The receiver modules: Bob (AN removed), the paper's Eve (phase II only) and
//! the joint Eve (LMMSE over phases I and II). Each owns its estimators (the
//! monitors of [`super::monitor`]) and names its analytic counterpart
//! (docs/statistics.md, docs/joint-eve.md, docs/extending-sim.md).

use super::channel::{Block, Received};
use super::fading::{bob_signal_noise, eve_signal_noise};
use super::monitor::{BlockMse, Regression};
use super::source::Emitted;
use crate::model::SlotLink;
use crate::model::impairments::sinr_bob_residual;
use crate::sim::estimators::RegressionAcc;
use crate::sim::joint_eve::{JointEve, lmmse_combiner};
use crate::sim::modulation::{Modulation, mi_sample};
use num_complex::Complex64;

/// 1 / gamma, the noise variance of a unit-signal MI sample (inf at gamma = 0).
fn sig2(g: f64) -> f64 {
    if g > 0.0 { 1.0 / g } else { f64::INFINITY }
}

/// The zero-forcing equaliser 1 / c (1 where c = 0: the receiver is silent).
fn zf_inverse(c: Complex64) -> Complex64 {
    if c.norm_sqr() > 0.0 {
        c.inv()
    } else {
        Complex64::new(1.0, 0.0)
    }
}

/// The per-block LMMSE rate monitor of a single-sample receiver under fading
/// (docs/statistics.md "Block estimators under fading"): the error sum
/// S = sum |w^* y - s|^2 of the LMMSE estimate given the block's coefficient c
/// and its known noise-plus-interference variance N, and psi(M) - ln S per block.
/// With y = c s + n and e = a s + b n (a = -N/D, b = c^*/D, D = |c|^2 + N),
/// S = a^2 sum|s|^2 + |b|^2 sum|n|^2 + 2 a Re(b sum n s^*): exactly the block's
/// regression sums centred at c, so no work per symbol.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct LmmseRate {
    pub mse: BlockMse,
    /// a = -N / D.
    a: f64,
    /// b = c^* / D.
    b: Complex64,
    /// The block's true SINR |c|^2 / N.
    pub gamma: f64,
}

impl LmmseRate {
    /// Start a block with signal coefficient `c` and noise-plus-interference `n`.
    #[inline(always)]
    fn begin_block(&mut self, c: Complex64, n: f64) {
        let p = c.norm_sqr();
        let d = p + n;
        self.a = -n / d;
        self.b = c.conj() / d;
        self.gamma = p / n;
    }
    /// Close a block from its regression sums centred at c (`acc`).
    #[inline]
    fn end_block(&mut self, acc: &RegressionAcc) {
        let s = self.a * self.a * acc.sss
            + self.b.norm_sqr() * acc.syy
            + 2.0 * self.a * (self.b * acc.sys).re;
        self.mse.begin_block();
        self.mse.push(s.max(0.0));
        self.mse.end_block(acc.n, self.gamma);
    }
}

/// Hard-decision bit errors and finite-alphabet MI samples of one receiver.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Detection {
    /// Bit errors of the current block (added to `bit_errors` when it ends).
    pub block_errors: u64,
    pub bit_errors: u64,
    pub bits: u64,
    pub mi_sum: f64,
    pub mi_count: u64,
}

impl Detection {
    #[inline(always)]
    fn decide(&mut self, m: Modulation, r: Complex64, bits: u64) {
        self.block_errors += (m.decide(r) ^ bits).count_ones() as u64;
    }
    #[inline(always)]
    fn mi(&mut self, points: &[Complex64], s: Complex64, r: Complex64, sigma2: f64) {
        self.mi_sum += mi_sample(points, s, r, sigma2);
        self.mi_count += 1;
    }
    /// Close a block of `bits` bits (`keep`: whether its errors count).
    fn end_block(&mut self, bits: u64, keep: bool) {
        if keep {
            self.bit_errors += self.block_errors;
            self.bits += bits;
        }
        self.block_errors = 0;
    }
}

/// A one-tap receiver of y = c s + noise: the regression estimate of its SINR,
/// under fading the per-block LMMSE rate monitor, and detection with the
/// zero-forcing equaliser 1 / c. Bob (after removing his AN) and the paper's
/// Eve (phase II) are this receiver on their own observation.
#[derive(Debug, Clone, Copy)]
pub(crate) struct OneTapRx {
    pub sinr: Regression,
    /// Under fading only (per-block mode): the LMMSE rate monitor.
    pub rate: LmmseRate,
    pub det: Detection,
    inv: Complex64,
    sig2: f64,
}

impl OneTapRx {
    fn new(c: Complex64, gamma: f64, per_block: bool) -> Self {
        OneTapRx {
            sinr: Regression::new(c, per_block),
            rate: LmmseRate::default(),
            det: Detection::default(),
            inv: zf_inverse(c),
            sig2: sig2(gamma),
        }
    }
    /// Start a block of signal coefficient `c`; under fading (`signal_noise`
    /// given) also the LMMSE rate monitor and the MI noise variance from the
    /// block's own SINR.
    #[inline(always)]
    fn begin_block(&mut self, c: Complex64, signal_noise: Option<(Complex64, f64)>) {
        self.inv = zf_inverse(c);
        self.sinr.begin_block(c);
        if let Some((c, n)) = signal_noise {
            self.rate.begin_block(c, n);
            self.sig2 = sig2(self.rate.gamma);
        }
    }
    #[inline(always)]
    fn observe(&mut self, y: Complex64, e: &Emitted, fa: Option<(Modulation, &[Complex64], bool)>) {
        self.sinr.push(y, e.s);
        if let Some((m, points, mi)) = fa {
            let r = y * self.inv;
            self.det.decide(m, r, e.bits);
            if mi {
                self.det.mi(points, e.s, r, self.sig2);
            }
        }
    }
    /// Close a block of `len` symbols and `bits` bits (`fading`: the rate monitor too).
    fn end_block(&mut self, len: u64, bits: u64, fading: bool) {
        if fading {
            debug_assert_eq!(self.sinr.acc.n, len);
            self.rate.end_block(&self.sinr.acc);
        }
        self.sinr.end_block();
        self.det.end_block(bits, bits > 0);
    }
}

/// Bob: subtracts the share `keep` of his AN term (1: perfect cancellation; a
/// residual fraction rho of the AN power is keep = 1 - sqrt(rho)), then a
/// one-tap receiver on s.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Bob {
    pub rx: OneTapRx,
    an: Complex64,
}

impl Bob {
    /// Analytic SINR, the counterpart of Bob's regression estimate: gamma_B
    /// (eq. 9), or with a residual rho > 0 gamma_B(rho) (docs/impairments.md eq. (I1)).
    pub(crate) fn analytic_sinr(link: &SlotLink, rho: f64) -> f64 {
        if rho > 0.0 {
            sinr_bob_residual(link, rho)
        } else {
            link.sinr_bob()
        }
    }
    pub(crate) fn new(first: &Block, gamma: f64, keep: f64, per_block: bool) -> Self {
        Bob {
            rx: OneTapRx::new(first.hb * first.sa, gamma, per_block),
            an: first.bob_an() * keep,
        }
    }
    /// Start a block; `fading`: also the LMMSE rate monitor.
    #[inline(always)]
    pub(crate) fn begin_block(&mut self, b: &Block, keep: f64, fading: bool) {
        self.an = b.bob_an() * keep;
        let sn = fading.then(|| bob_signal_noise(b, keep));
        self.rx.begin_block(b.hb * b.sa, sn);
    }
    #[inline(always)]
    pub(crate) fn observe(
        &mut self,
        e: &Emitted,
        r: &Received,
        fa: Option<(Modulation, &[Complex64], bool)>,
    ) {
        self.rx.observe(r.yb - self.an * e.z, e, fa);
    }
    /// Close a block of `len` symbols and `bits` bits (`fading`: the rate monitor too).
    pub(crate) fn end_block(&mut self, len: u64, bits: u64, fading: bool) {
        self.rx.end_block(len, bits, fading);
    }
}

/// The paper's Eve: phase II only, AN treated as noise; a one-tap receiver.
#[derive(Debug, Clone, Copy)]
pub(crate) struct PaperEve {
    pub rx: OneTapRx,
}

impl PaperEve {
    /// Analytic SINR gamma_E (eq. 10), the counterpart of her regression estimate.
    pub(crate) fn analytic_sinr(link: &SlotLink) -> f64 {
        link.sinr_eve()
    }
    pub(crate) fn new(first: &Block, gamma: f64, per_block: bool) -> Self {
        PaperEve {
            rx: OneTapRx::new(first.he * first.sa, gamma, per_block),
        }
    }
    /// Start a block (`fading`: as [`Bob::begin_block`]).
    #[inline(always)]
    pub(crate) fn begin_block(&mut self, b: &Block, fading: bool) {
        let sn = fading.then(|| eve_signal_noise(b));
        self.rx.begin_block(b.he * b.sa, sn);
    }
    #[inline(always)]
    pub(crate) fn observe(
        &mut self,
        e: &Emitted,
        r: &Received,
        fa: Option<(Modulation, &[Complex64], bool)>,
    ) {
        self.rx.observe(r.ye2, e, fa);
    }
    /// Close a block of `len` symbols and `bits` bits (`fading`: the rate monitor too).
    pub(crate) fn end_block(&mut self, len: u64, bits: u64, fading: bool) {
        self.rx.end_block(len, bits, fading);
    }
}

/// The joint Eve: LMMSE combiner of (y_e1, y_e2) per block, knowing her channels.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct JointEveRx {
    pub mse: BlockMse,
    pub det: Detection,
    /// Sum over blocks of bits_k * BER_theory(gamma_J(u_k)).
    pub ber_theory_sum: f64,
    v1: Complex64,
    w1c: Complex64,
    w2c: Complex64,
    mmse_scale: f64,
    unbiased: f64,
    sig2: f64,
    gamma: f64,
}

impl JointEveRx {
    /// Her analytic counterpart: the ergodic closed forms over the G2G fading.
    pub(crate) fn analytic(link: &SlotLink, mean_g: f64) -> JointEve {
        JointEve::new(link, mean_g)
    }
    #[inline(always)]
    pub(crate) fn begin_block(&mut self, b: &Block) {
        let c_s = b.he * b.sa;
        let c_z = b.he * b.fwd * b.kz;
        let d2 = 1.0 + (b.he * b.fwd).norm_sqr();
        let (w, gamma_j) = lmmse_combiner(c_s, c_z, d2, b.v1);
        (self.w1c, self.w2c) = (w[0].conj(), w[1].conj());
        self.mmse_scale = 1.0 / (1.0 + gamma_j);
        self.unbiased = if gamma_j > 0.0 { 1.0 / gamma_j } else { 1.0 };
        self.sig2 = sig2(gamma_j);
        self.gamma = gamma_j;
        self.v1 = b.v1;
        self.mse.begin_block();
    }
    #[inline(always)]
    pub(crate) fn observe(
        &mut self,
        e: &Emitted,
        r: &Received,
        fa: Option<(Modulation, &[Complex64], bool)>,
    ) {
        let ye1 = self.v1 * e.z + r.nu_e1;
        let rj = self.w1c * ye1 + self.w2c * r.ye2;
        self.mse.push((rj * self.mmse_scale - e.s).norm_sqr());
        if let Some((m, points, mi)) = fa {
            let rju = rj * self.unbiased;
            self.det.decide(m, rju, e.bits);
            if mi {
                self.det.mi(points, e.s, rju, self.sig2);
            }
        }
    }
    /// Close a block of `len` symbols with `nbits` bits per symbol.
    pub(crate) fn end_block(&mut self, len: u64, m: Modulation) {
        self.mse.end_block(len, self.gamma);
        let nbits = m.bits_per_symbol() as u64;
        let theory = m.ber_theory(self.gamma);
        self.det.end_block(nbits * len, theory.is_some());
        if let Some(p) = theory {
            self.ber_theory_sum += p * (nbits * len) as f64;
        }
    }
}
