//! Finite-blocklength (short-packet) secrecy: the normal approximation of
//! Polyanskiy-Poor-Verdu and Yang-Schaefer-Poor with the log2(n)/(2n) term
//! dropped (docs/fbl.md, eqs. (F1)-(F6)). Pure functions of SINRs, blocklength
//! and targets; nothing here knows about schedules or fading laws.

use std::f64::consts::{FRAC_1_SQRT_2, LOG2_E};

/// Shannon capacity C(g) = log2(1 + g) in bit per channel use (F1).
pub fn capacity(g: f64) -> f64 {
    g.ln_1p() * LOG2_E
}

/// Channel dispersion V(g) = (1 - (1 + g)^-2) (log2 e)^2 in bit^2 (F1).
pub fn dispersion(g: f64) -> f64 {
    // 1 - (1+g)^-2 = g (2 + g) / (1 + g)^2, without cancellation at small g.
    let one_g = 1.0 + g;
    g * (2.0 + g) / (one_g * one_g) * LOG2_E * LOG2_E
}

/// Gaussian tail Q(x) = P(N(0,1) > x) = erfc(x / sqrt 2) / 2.
pub fn q_tail(x: f64) -> f64 {
    0.5 * libm::erfc(x * FRAC_1_SQRT_2)
}

/// Inverse Gaussian tail Qinv(p), p in (0, 1): Acklam's rational start, then
/// two Halley steps on Q, so that Q(Qinv(p)) = p to a few ulps (F2).
pub fn q_inv(p: f64) -> f64 {
    debug_assert!(p > 0.0 && p < 1.0, "q_inv needs p in (0, 1), got {p}");
    // Qinv(p) = -Phi^-1(p).
    let mut x = -acklam_probit(p);
    for _ in 0..2 {
        let err = q_tail(x) - p;
        let pdf = (-0.5 * x * x).exp() / (2.0 * std::f64::consts::PI).sqrt();
        // Q'(x) = -pdf(x), Q''(x) = x pdf(x): Halley's update for Q(x) - p = 0.
        let u = err / -pdf;
        x -= u / (1.0 - 0.5 * u * x);
    }
    x
}

/// Acklam's rational approximation of the standard normal quantile Phi^-1(p)
/// (relative error below 1.2e-9), the start of [`q_inv`].
fn acklam_probit(p: f64) -> f64 {
    const A: [f64; 6] = [
        -3.969_683_028_665_376e1,
        2.209_460_984_245_205e2,
        -2.759_285_104_469_687e2,
        1.383_577_518_672_69e2,
        -3.066_479_806_614_716e1,
        2.506_628_277_459_239,
    ];
    const B: [f64; 5] = [
        -5.447_609_879_822_406e1,
        1.615_858_368_580_409e2,
        -1.556_989_798_598_866e2,
        6.680_131_188_771_972e1,
        -1.328_068_155_288_572e1,
    ];
    const C: [f64; 6] = [
        -7.784_894_002_430_293e-3,
        -3.223_964_580_411_365e-1,
        -2.400_758_277_161_838,
        -2.549_732_539_343_734,
        4.374_664_141_464_968,
        2.938_163_982_698_783,
    ];
    const D: [f64; 4] = [
        7.784_695_709_041_462e-3,
        3.224_671_290_700_398e-1,
        2.445_134_137_142_996,
        3.754_408_661_907_416,
    ];
    let tail = |q: f64| {
        (((((C[0] * q + C[1]) * q + C[2]) * q + C[3]) * q + C[4]) * q + C[5])
            / ((((D[0] * q + D[1]) * q + D[2]) * q + D[3]) * q + 1.0)
    };
    const P_LOW: f64 = 0.02425;
    if p < P_LOW {
        tail((-2.0 * p.ln()).sqrt())
    } else if p <= 1.0 - P_LOW {
        let q = p - 0.5;
        let r = q * q;
        (((((A[0] * r + A[1]) * r + A[2]) * r + A[3]) * r + A[4]) * r + A[5]) * q
            / (((((B[0] * r + B[1]) * r + B[2]) * r + B[3]) * r + B[4]) * r + 1.0)
    } else {
        -tail((-2.0 * (1.0 - p).ln()).sqrt())
    }
}

/// The short-packet targets of a slot: blocklength n (channel uses per packet
/// in phase II), Bob's block-error target eps and Eve's leakage target delta.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FblTargets {
    /// Channel uses per packet, n >= 1.
    pub blocklength: f64,
    /// Bob's block-error target eps in (0, 0.5).
    pub epsilon: f64,
    /// Eve's information-leakage target delta in (0, 0.5).
    pub delta: f64,
}

/// The rates a slot's packets are coded at (F3), fixed by the design.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FblRates {
    /// Codeword rate R_B = C(gB) - sqrt(V(gB)/n) Qinv(eps).
    pub codeword: f64,
    /// Redundancy rate R_E = C(gE) + sqrt(V(gE)/n) Qinv(delta).
    pub redundancy: f64,
    /// Secrecy rate R_s = R_B - R_E (may be <= 0: then the slot is silent).
    pub secrecy: f64,
}

impl FblRates {
    /// True when the slot sends secret packets (R_s > 0).
    pub fn sends(&self) -> bool {
        self.secrecy > 0.0
    }
}

/// Codeword rate R_B = C(g) - sqrt(V(g)/n) Qinv(eps) at Bob's designed SINR (F3).
pub fn codeword_rate(g_bob: f64, t: &FblTargets) -> f64 {
    capacity(g_bob) - (dispersion(g_bob) / t.blocklength).sqrt() * q_inv(t.epsilon)
}

/// Redundancy rate R_E = C(g) + sqrt(V(g)/n) Qinv(delta) at Eve's designed SINR (F3).
pub fn redundancy_rate(g_eve: f64, t: &FblTargets) -> f64 {
    capacity(g_eve) + (dispersion(g_eve) / t.blocklength).sqrt() * q_inv(t.delta)
}

/// The rates of a slot from its designed SINRs (F3).
pub fn fbl_rates(g_bob: f64, g_eve: f64, t: &FblTargets) -> FblRates {
    let codeword = codeword_rate(g_bob, t);
    let redundancy = redundancy_rate(g_eve, t);
    FblRates {
        codeword,
        redundancy,
        secrecy: codeword - redundancy,
    }
}

/// Bob's block-error probability for a packet whose n uses see mean capacity
/// `c` and mean dispersion `v` (one fading state: c = C(g), v = V(g); several:
/// their averages), coded at rate `r_b` (F4). With v = 0 (no signal) it is 1
/// when c < r_b, as the limit g -> 0 of the formula.
pub fn block_error(c: f64, v: f64, r_b: f64, n: f64) -> f64 {
    if v <= 0.0 {
        return if c >= r_b { 0.0 } else { 1.0 };
    }
    q_tail((c - r_b) / (v / n).sqrt())
}

/// Eve's information leakage for a packet whose n uses see mean capacity `c`
/// and mean dispersion `v`, with redundancy rate `r_e` (F5). With v = 0 (no
/// signal at Eve) it is 0 when c < r_e.
pub fn leakage(c: f64, v: f64, r_e: f64, n: f64) -> f64 {
    if v <= 0.0 {
        return if c > r_e { 1.0 } else { 0.0 };
    }
    q_tail((r_e - c) / (v / n).sqrt())
}

/// Block error at one fading state with Bob's SINR `g` (F4).
pub fn block_error_at(g: f64, r_b: f64, n: f64) -> f64 {
    block_error(capacity(g), dispersion(g), r_b, n)
}

/// Leakage at one fading state with Eve's SINR `g` (F5).
pub fn leakage_at(g: f64, r_e: f64, n: f64) -> f64 {
    leakage(capacity(g), dispersion(g), r_e, n)
}

/// Slot secrecy throughput S = 0.5 (1 - e) R_s for a sending slot, 0 for a
/// silent one (F6; the 0.5 is the two-phase protocol's pre-log).
pub fn slot_throughput(rates: &FblRates, mean_block_error: f64) -> f64 {
    if rates.sends() {
        0.5 * (1.0 - mean_block_error) * rates.secrecy
    } else {
        0.0
    }
}

/// A slot's secrecy throughput in the design world, where Bob's error is
/// exactly eps: 0.5 (1 - eps) [R_B - R_E]^+ from the designed SINRs (F6).
pub fn design_slot_throughput(g_bob: f64, g_eve: f64, t: &FblTargets) -> f64 {
    let rates = fbl_rates(g_bob, g_eve, t);
    slot_throughput(&rates, t.epsilon)
}

/// Average secrecy throughput (AST) of a schedule in the design world: the
/// mean over slots of [`design_slot_throughput`] at the slots' designed SINRs
/// (gamma_B, gamma_E) (F7).
pub fn design_ast(sinrs: &[(f64, f64)], t: &FblTargets) -> f64 {
    if sinrs.is_empty() {
        return 0.0;
    }
    let sum: f64 = sinrs
        .iter()
        .map(|&(gb, ge)| design_slot_throughput(gb, ge, t))
        .sum();
    sum / sinrs.len() as f64
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn q_inv_inverts_q_to_ulps() {
        for &p in &[
            1e-300, 1e-12, 1e-6, 1e-3, 0.01, 0.02425, 0.1, 0.3, 0.4999, 0.5, 0.7, 0.99,
        ] {
            let x = q_inv(p);
            assert!(
                (q_tail(x) / p - 1.0).abs() < 1e-13,
                "p {p}: Q(Qinv) = {}",
                q_tail(x)
            );
        }
        // Known quantiles: Qinv(1e-3) = 3.090232306167813, Qinv(0.5) = 0.
        assert!((q_inv(1e-3) - 3.090_232_306_167_813).abs() < 1e-12);
        assert!(q_inv(0.5).abs() < 1e-15);
    }

    #[test]
    fn design_world_error_and_leakage_equal_targets() {
        let t = FblTargets {
            blocklength: 200.0,
            epsilon: 1e-3,
            delta: 2e-3,
        };
        for &(gb, ge) in &[(3.0, 0.5), (100.0, 1.0), (1e-3, 1e-6), (1e6, 10.0)] {
            let r = fbl_rates(gb, ge, &t);
            assert!((block_error_at(gb, r.codeword, t.blocklength) - t.epsilon).abs() < 1e-15);
            assert!((leakage_at(ge, r.redundancy, t.blocklength) - t.delta).abs() < 1e-15);
        }
    }

    #[test]
    fn dispersion_matches_direct_form_and_limits() {
        for &g in &[1e-9_f64, 1e-3, 0.5, 3.0, 1e6] {
            let direct = (1.0 - (1.0 + g).powi(-2)) * LOG2_E * LOG2_E;
            assert!((dispersion(g) / direct - 1.0).abs() < 1e-6, "g {g}");
        }
        assert_eq!(dispersion(0.0), 0.0);
        assert_eq!(block_error_at(0.0, 0.1, 100.0), 1.0);
        assert_eq!(leakage_at(0.0, 0.1, 100.0), 0.0);
    }

    #[test]
    fn long_packets_tend_to_capacity_like_one_over_sqrt_n() {
        let (gb, ge) = (10.0, 1.0);
        let gap = |n: f64| {
            let t = FblTargets {
                blocklength: n,
                epsilon: 1e-3,
                delta: 1e-3,
            };
            capacity(gb) - capacity(ge) - fbl_rates(gb, ge, &t).secrecy
        };
        let (g4, g6) = (gap(1e4), gap(1e6));
        assert!(g4 > 0.0 && g6 > 0.0);
        assert!((g4 / g6 - 10.0).abs() < 1e-9, "gap ratio {}", g4 / g6);
    }
}
