//! The channel-draw Monte Carlo of short packets (docs/fbl.md section 7):
//! packets of n / L fading states, capacity and dispersion averaged over a
//! packet's states (F8), the slot's mean error and leakages with their
//! standard errors; one Xoshiro256++ stream per (seed, scheme, slot).

use super::chain::fading::RngSource;
use super::normal::standard_normal;
use super::rng::{fnv1a64, item_rng, splitmix64};
use crate::model::SlotLink;
use crate::model::fading::{GainRule, sinr_bob_fading, sinr_eve_fading};
use crate::model::fbl::{FblRates, block_error, capacity, dispersion, leakage};
use crate::model::joint_eve_fading::JointEve;
use rand_xoshiro::Xoshiro256PlusPlus;

/// One fading state's SINRs (Bob, paper's Eve, joint Eve).
fn draw_state(rng: &mut Xoshiro256PlusPlus, w: &SlotWorldRef) -> (f64, f64, f64) {
    let (rule, rho, joint) = (w.rule, w.rho, w.joint);
    let law = rule.spec().law();
    let mut gain = |fades: bool| {
        if !fades {
            return 1.0;
        }
        law.power_gain(&mut RngSource(&mut *rng))
    };
    let fades = !rule.is_los();
    let (x1, x2, x3) = (gain(fades), gain(fades), gain(fades));
    let (gb, ge) = if fades {
        (
            sinr_bob_fading(&w.link, rho, x1, x2),
            sinr_eve_fading(&w.link, x1, x3),
        )
    } else {
        (w.bob_los, w.link.sinr_eve())
    };
    let gj = if joint {
        let (re, im) = (standard_normal(rng), standard_normal(rng));
        let u = w.link.pb * w.mean_g * 0.5 * (re * re + im * im);
        JointEve::with_fading(&w.link, w.mean_g, x1, x3).sinr(u)
    } else {
        0.0
    };
    (gb, ge, gj)
}

/// Mean and standard error of the mean of `v`.
fn mean_se(sum: f64, sum_sq: f64, k: f64) -> (f64, f64) {
    let m = sum / k;
    let var = ((sum_sq - k * m * m) / (k - 1.0)).max(0.0);
    (m, (var / k).sqrt())
}

/// The channel-draw Monte Carlo of one slot: `packets` packets of `blocks`
/// states each, C and V averaged over a packet's states (docs/fbl.md (F8));
/// (mean, stderr) of Bob's error, Eve's leakage and the joint Eve's leakage.
pub fn monte_carlo_slot(
    rng: &mut Xoshiro256PlusPlus,
    w: &SlotWorldRef,
    rates: &FblRates,
    blocks: u64,
    packets: u64,
) -> [(f64, f64); 3] {
    let n = w.n;
    let mut acc = [(0.0, 0.0); 3];
    for _ in 0..packets {
        let mut cv = [(0.0, 0.0); 3];
        for _ in 0..blocks {
            let (gb, ge, gj) = draw_state(rng, w);
            for (i, g) in [gb, ge, gj].into_iter().enumerate() {
                cv[i].0 += capacity(g);
                cv[i].1 += dispersion(g);
            }
        }
        let b = blocks as f64;
        let v = [
            block_error(cv[0].0 / b, cv[0].1 / b, rates.codeword, n),
            leakage(cv[1].0 / b, cv[1].1 / b, rates.redundancy, n),
            leakage(cv[2].0 / b, cv[2].1 / b, rates.redundancy, n),
        ];
        for (a, x) in acc.iter_mut().zip(v) {
            a.0 += x;
            a.1 += x * x;
        }
    }
    acc.map(|(s, s2)| mean_se(s, s2, packets as f64))
}

/// A slot of the simulated world as the formulas and the Monte Carlo see it.
#[derive(Debug, Clone, Copy)]
pub struct SlotWorldRef<'a> {
    pub link: SlotLink,
    /// Bob's SINR on the LoS channel in this world ((I1), (I6)).
    pub bob_los: f64,
    /// E|g_be|^2 at Eve's simulated position.
    pub mean_g: f64,
    /// The fading law (its K for the draws; Bob's and the paper's Eve's
    /// quadrature: the simulator passes the FINE rule).
    pub rule: &'a GainRule,
    /// The rule of the joint Eve's quadrature (the simulator: the default one).
    pub joint_rule: &'a GainRule,
    pub rho: f64,
    pub joint: bool,
    pub n: f64,
}

/// The Monte Carlo's generator of slot `slot`: its own stream, derived from the scheme's.
pub(crate) fn fbl_rng(seed: u64, stream: u64, slot: u64) -> Xoshiro256PlusPlus {
    item_rng(seed, splitmix64(stream ^ fnv1a64("fbl")), slot, 0)
}
