//! The signal chain of one slot (AFF3CT-style: source -> channel -> receivers
//! -> monitors), run symbol by symbol over one work item.
//!
//! Complex baseband, N0 = 1, per symbol:
//! phase I `y_a = sqrt(g2) e^{j phi_ab} z + nu_a`, `y_e1 = sqrt(Pb) g_be z + nu_e1`;
//! phase II `x_a = sqrt(a) s + sqrt(1-a) y_a / sqrt(g2 + 1)`,
//! `y_b = sqrt(Pa h_ab) e^{j phi_ab} x_a + nu_b`, `y_e2 = sqrt(Pa h_ae) e^{j phi_ae} x_a + nu_e2`.
//! Bob subtracts his AN term exactly; g_be ~ CN(0, gamma0 / d_be^eta) is
//! redrawn every coherence block. Twelve normals per symbol (Gaussian s).

use super::estimators::{RegressionAcc, digamma};
use super::joint_eve::lmmse_combiner;
use super::modulation::{Modulation, mi_sample};
use crate::model::link::{distance_sq, g2g_mean_gain};
use crate::model::{Schedule, System, distance};
use num_complex::Complex64;
use rand::{Rng, RngExt};
use rand_distr::StandardNormal;
use std::f64::consts::{FRAC_1_SQRT_2, LN_2, TAU};

/// Speed of light (m/s).
pub const SPEED_OF_LIGHT: f64 = 299_792_458.0;

/// Deterministic LoS phase -2 pi f_c d / c, reduced modulo 2 pi before scaling.
pub fn los_phase(d: f64, carrier_hz: f64) -> f64 {
    -TAU * (d * carrier_hz / SPEED_OF_LIGHT).fract()
}

/// Per-slot constants of the channel and receivers (no trig in the inner loop).
#[derive(Debug, Clone, Copy)]
pub struct SlotChannel {
    /// sqrt(g2) e^{j phi_ab}: AN coefficient at Alice.
    pub kz: Complex64,
    /// sqrt(a).
    pub sa: f64,
    /// sqrt(1 - a) / sqrt(g2 + 1).
    pub fwd: f64,
    /// sqrt(Pa h_ab) e^{j phi_ab}.
    pub hb: Complex64,
    /// sqrt(Pa h_ae) e^{j phi_ae}.
    pub he: Complex64,
    /// hb fwd kz: the AN term Bob subtracts.
    pub bob_an: Complex64,
    /// sqrt(Pb).
    pub sqrt_pb: f64,
    /// Standard deviation per real component of g_be (sqrt(E|g_be|^2 / 2)).
    pub g2g_std: f64,
    /// Eve's coefficients: c_s = he sqrt(a), c_z = he fwd kz, d2 = 1 + |he fwd|^2.
    pub c_s: Complex64,
    pub c_z: Complex64,
    pub d2: f64,
}

impl SlotChannel {
    /// Slot n of `sched`; `g2g_scale` multiplies E|g_be|^2 (0 forces g_be = 0).
    pub fn new(sys: &System, sched: &Schedule, n: usize, carrier_hz: f64, g2g_scale: f64) -> Self {
        let link = sched.link(sys, n);
        let w = sched.position(n);
        let phi_ab = los_phase(distance_sq(w, sys.bob, sys.height).sqrt(), carrier_hz);
        let phi_ae = los_phase(distance_sq(w, sys.eve, sys.height).sqrt(), carrier_hz);
        let g2 = link.pb * link.h_ab;
        let a = link.alpha.clamp(0.0, 1.0);
        let kz = Complex64::from_polar(g2.sqrt(), phi_ab);
        let fwd = (1.0 - a).sqrt() / (g2 + 1.0).sqrt();
        let hb = Complex64::from_polar((link.pa * link.h_ab).sqrt(), phi_ab);
        let he = Complex64::from_polar((link.pa * link.h_ae).sqrt(), phi_ae);
        let sa = a.sqrt();
        let mean_g = g2g_scale * g2g_mean_gain(sys.gamma0, distance(sys.bob, sys.eve), sys.eta);
        SlotChannel {
            kz,
            sa,
            fwd,
            hb,
            he,
            bob_an: hb * fwd * kz,
            sqrt_pb: link.pb.sqrt(),
            g2g_std: (0.5 * mean_g).sqrt(),
            c_s: he * sa,
            c_z: he * fwd * kz,
            d2: 1.0 + (he * fwd).norm_sqr(),
        }
    }
}

/// What one work item hands to the reduction (all sums, O(1) memory).
#[derive(Debug, Clone, Default)]
pub struct ItemOut {
    pub symbols: u64,
    pub bob: RegressionAcc,
    pub eve: RegressionAcc,
    /// Joint Eve: sum over blocks of M_k * unbiased rate estimate (bit).
    pub joint_rate_sum: f64,
    /// Joint Eve: sum over blocks of M_k * unbiased SINR estimate.
    pub joint_sinr_sum: f64,
    /// Joint Eve: sum of M_k * log2(1 + gamma_J(u_k)) (conditional analytic).
    pub joint_cond_rate_sum: f64,
    /// Joint Eve: number of symbols in blocks (sum of M_k).
    pub joint_weight: f64,
    /// Symbols of the blocks (>= 3 symbols) that enter `joint_sinr_sum`.
    pub joint_sinr_weight: f64,
    /// Bit errors and bits at [Bob, baseline Eve, joint Eve].
    pub bit_errors: [u64; 3],
    pub bits: [u64; 3],
    /// Joint Eve: sum over blocks of bits_k * BER_theory(gamma_J(u_k)).
    pub joint_ber_theory_sum: f64,
    /// Finite-alphabet MI sample sums at [Bob, baseline Eve, joint Eve] and their count.
    pub mi_sum: [f64; 3],
    pub mi_count: [u64; 3],
}

/// Which receivers an item runs and how.
#[derive(Debug, Clone, Copy)]
pub struct ItemPlan {
    pub symbols: u64,
    pub coherence: u64,
    pub modulation: Modulation,
    pub baseline: bool,
    pub joint: bool,
    /// MI samples per item (first symbols of the item).
    pub mi_symbols: u64,
    /// Analytic SINRs of Bob and the baseline Eve (noise variance of the MI estimator).
    pub gamma_b: f64,
    pub gamma_e: f64,
}

#[inline(always)]
fn cn<R: Rng + ?Sized>(rng: &mut R) -> Complex64 {
    let re: f64 = rng.sample(StandardNormal);
    let im: f64 = rng.sample(StandardNormal);
    Complex64::new(re * FRAC_1_SQRT_2, im * FRAC_1_SQRT_2)
}

fn zf_inverse(c: Complex64) -> Complex64 {
    if c.norm_sqr() > 0.0 {
        c.inv()
    } else {
        Complex64::new(1.0, 0.0)
    }
}

/// Run one work item of `plan.symbols` symbols on slot channel `ch`.
pub fn run_item<R: Rng + ?Sized>(ch: &SlotChannel, plan: &ItemPlan, rng: &mut R) -> ItemOut {
    let mut out = ItemOut {
        symbols: plan.symbols,
        bob: RegressionAcc::centred(ch.hb * ch.sa),
        eve: RegressionAcc::centred(ch.he * ch.sa),
        ..Default::default()
    };
    let m = plan.modulation;
    let nbits = m.bits_per_symbol() as u64;
    let points = m.points();
    let inv_b = zf_inverse(ch.hb * ch.sa);
    let inv_e = zf_inverse(ch.he * ch.sa);
    let sig2 = |g: f64| if g > 0.0 { 1.0 / g } else { f64::INFINITY };
    let (sig2_b, sig2_e) = (sig2(plan.gamma_b), sig2(plan.gamma_e));
    let mut done = 0u64;
    while done < plan.symbols {
        let len = plan.coherence.min(plan.symbols - done);
        // Block fading: one G2G draw per block (drawn even if unused, so that
        // the streams do not depend on the Eve mode).
        let g = cn(rng) * (2.0f64.sqrt() * ch.g2g_std);
        let v1 = g * ch.sqrt_pb;
        let (w, gamma_j) = lmmse_combiner(ch.c_s, ch.c_z, ch.d2, v1);
        let (w1c, w2c) = (w[0].conj(), w[1].conj());
        let mmse_scale = 1.0 / (1.0 + gamma_j);
        let unbiased = if gamma_j > 0.0 { 1.0 / gamma_j } else { 1.0 };
        let sig2_j = sig2(gamma_j);
        let mut err = 0.0;
        let mut errs = [0u64; 3];
        for k in 0..len {
            let (s, bits) = m.draw(rng);
            let z = cn(rng);
            let nu_a = cn(rng);
            let nu_e1 = cn(rng);
            let nu_b = cn(rng);
            let nu_e2 = cn(rng);
            let ya = ch.kz * z + nu_a;
            let xa = s * ch.sa + ya * ch.fwd;
            let yb = ch.hb * xa + nu_b - ch.bob_an * z;
            let ye2 = ch.he * xa + nu_e2;
            out.bob.push(yb, s);
            if plan.baseline {
                out.eve.push(ye2, s);
            }
            let mut rj = Complex64::new(0.0, 0.0);
            if plan.joint {
                let ye1 = v1 * z + nu_e1;
                rj = w1c * ye1 + w2c * ye2;
                err += (rj * mmse_scale - s).norm_sqr();
            }
            if nbits > 0 {
                let (rb, re) = (yb * inv_b, ye2 * inv_e);
                let rju = rj * unbiased;
                errs[0] += (m.decide(rb) ^ bits).count_ones() as u64;
                errs[1] += (m.decide(re) ^ bits).count_ones() as u64;
                errs[2] += (m.decide(rju) ^ bits).count_ones() as u64;
                if done + k < plan.mi_symbols {
                    out.mi_sum[0] += mi_sample(&points, s, rb, sig2_b);
                    out.mi_count[0] += 1;
                    if plan.baseline {
                        out.mi_sum[1] += mi_sample(&points, s, re, sig2_e);
                        out.mi_count[1] += 1;
                    }
                    if plan.joint {
                        out.mi_sum[2] += mi_sample(&points, s, rju, sig2_j);
                        out.mi_count[2] += 1;
                    }
                }
            }
        }
        let mf = len as f64;
        if nbits > 0 {
            out.bit_errors[0] += errs[0];
            out.bits[0] += nbits * len;
            if plan.baseline {
                out.bit_errors[1] += errs[1];
                out.bits[1] += nbits * len;
            }
        }
        if plan.joint {
            let err = err.max(f64::MIN_POSITIVE);
            out.joint_rate_sum += mf * (digamma(mf) - err.ln()) / LN_2;
            // (M - 1)/S - 1 is unbiased for M >= 2 but has infinite variance
            // below M = 3: short tail blocks enter the rate, not the SINR.
            if len >= 3 {
                out.joint_sinr_sum += mf * ((mf - 1.0) / err - 1.0);
                out.joint_sinr_weight += mf;
            }
            out.joint_cond_rate_sum += mf * gamma_j.ln_1p() / LN_2;
            out.joint_weight += mf;
            if let Some(p) = m.ber_theory(gamma_j) {
                out.bit_errors[2] += errs[2];
                out.bits[2] += nbits * len;
                out.joint_ber_theory_sum += p * (nbits * len) as f64;
            }
        }
        done += len;
    }
    out
}
