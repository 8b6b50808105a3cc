//! The channel module: per coherence block it hands the receivers the block's
//! coefficients, per channel use it takes the four noises and forms the
//! received samples (two-phase protocol, docs/statistics.md "Signal model").
//!
//! Complex baseband, N0 = 1, per symbol:
//! phase I `y_a = k_z z + nu_a`, `y_e1 = v_1 z + nu_e1` (`v_1 = sqrt(Pb) g_be`);
//! phase II `x_a = sqrt(a) s + fwd y_a`,
//! `y_b = h_b x_a + nu_b`, `y_e2 = h_e x_a + nu_e2`.
//! A fading model is one new type implementing [`Channel`].

use super::source::{Emitted, cn};
use crate::model::link::{distance_sq, g2g_mean_gain};
use crate::model::{Schedule, System, distance};
use num_complex::Complex64;
use rand::Rng;
use std::f64::consts::TAU;

/// Speed of light (m/s).
pub(crate) const SPEED_OF_LIGHT: f64 = 299_792_458.0;

/// Deterministic LoS phase -2 pi f_c d / c, reduced modulo 2 pi before scaling.
pub(crate) fn los_phase(d: f64, carrier_hz: f64) -> f64 {
    -TAU * (d * carrier_hz / SPEED_OF_LIGHT).fract()
}

/// The coefficients of one coherence block (constant over its symbols).
#[derive(Debug, Clone, Copy)]
pub struct Block {
    /// k_z: Bob -> Alice (band I) coefficient times sqrt(Pb), e.g. sqrt(g2) e^{j phi_ab}.
    pub kz: Complex64,
    /// sqrt(a).
    pub sa: f64,
    /// sqrt(1 - a) / sqrt(E|y_a|^2): Alice's forwarding gain.
    pub fwd: f64,
    /// h_b: Alice -> Bob (band II) amplitude coefficient times sqrt(Pa).
    pub hb: Complex64,
    /// h_e: Alice -> Eve (band II) amplitude coefficient times sqrt(Pa).
    pub he: Complex64,
    /// v_1 = sqrt(Pb) g_be: Bob -> Eve (G2G) coefficient of z at Eve in phase I.
    pub v1: Complex64,
}

impl Block {
    /// h_b fwd k_z: the AN term Bob would subtract with perfect cancellation.
    #[inline(always)]
    pub(crate) fn bob_an(&self) -> Complex64 {
        self.hb * self.fwd * self.kz
    }
}

/// The received samples of one channel use.
#[derive(Debug, Clone, Copy)]
pub struct Received {
    /// Bob, phase II, before he removes his AN.
    pub yb: Complex64,
    /// Eve's phase-I noise nu_e1 (her phase-I sample is `v_1 z + nu_e1`, formed
    /// by the receiver that uses it).
    pub nu_e1: Complex64,
    /// Eve, phase II.
    pub ye2: Complex64,
}

/// A channel model: coefficients per coherence block, noises per channel use.
pub trait Channel: Sync {
    /// True when every block of a slot has the same coefficients except v_1 (the
    /// G2G link), so the regression estimators may pool a whole batch.
    const SLOT_CONSTANT: bool;
    /// Nominal coefficients (no draw): the centring reference of the estimators.
    fn reference(&self) -> Block;
    /// The coefficients of the next coherence block (draws from `rng` if random).
    fn block<R: Rng + ?Sized>(&self, rng: &mut R) -> Block;
    /// Form the samples from the noises nu_a, nu_e1, nu_b, nu_e2 (in that
    /// order, real part first, each component N(0, 1/2)) of the chain's block.
    #[inline(always)]
    fn transmit(&self, b: &Block, e: &Emitted, nu: &[f64; 8]) -> Received {
        self.transmit_with_xa(b, e, nu).0
    }
    /// [`Channel::transmit`] (the same noises) and Alice's transmitted
    /// phase-II sample `x_a`, which every extra Eve receives too
    /// (`chain::eves`). A channel that overrides `transmit` overrides this as well.
    #[inline(always)]
    fn transmit_with_xa(&self, b: &Block, e: &Emitted, nu: &[f64; 8]) -> (Received, Complex64) {
        let nu_a = Complex64::new(nu[0], nu[1]);
        let nu_e1 = Complex64::new(nu[2], nu[3]);
        let nu_b = Complex64::new(nu[4], nu[5]);
        let nu_e2 = Complex64::new(nu[6], nu[7]);
        let ya = b.kz * e.z + nu_a;
        let xa = e.s * b.sa + ya * b.fwd;
        let y = Received {
            yb: b.hb * xa + nu_b,
            nu_e1,
            ye2: b.he * xa + nu_e2,
        };
        (y, xa)
    }
}

/// The paper's channel: deterministic LoS air-to-ground links (constant over the
/// slot) and the Rayleigh G2G link Bob -> Eve redrawn every coherence block.
#[derive(Debug, Clone, Copy)]
pub struct LosChannel {
    /// The slot's block with v_1 = 0 (every field but v_1 is constant).
    pub fixed: Block,
    /// sqrt(Pb).
    pub sqrt_pb: f64,
    /// Standard deviation per real component of g_be (sqrt(E|g_be|^2 / 2)).
    pub g2g_std: f64,
}

impl LosChannel {
    /// Slot n of `sched`; `g2g_scale` multiplies E|g_be|^2 (0 forces g_be = 0).
    pub fn new(sys: &System, sched: &Schedule, n: usize, carrier_hz: f64, g2g_scale: f64) -> Self {
        let link = sched.link(sys, n);
        let w = sched.position(n);
        let phi_ab = los_phase(distance_sq(w, sys.bob, sys.height).sqrt(), carrier_hz);
        let phi_ae = los_phase(distance_sq(w, sys.eve, sys.height).sqrt(), carrier_hz);
        let g2 = link.pb * link.h_ab;
        let a = link.alpha.clamp(0.0, 1.0);
        let mean_g = g2g_scale * g2g_mean_gain(sys.gamma0, distance(sys.bob, sys.eve), sys.eta);
        LosChannel {
            fixed: Block {
                kz: Complex64::from_polar(g2.sqrt(), phi_ab),
                sa: a.sqrt(),
                fwd: (1.0 - a).sqrt() / (g2 + 1.0).sqrt(),
                hb: Complex64::from_polar((link.pa * link.h_ab).sqrt(), phi_ab),
                he: Complex64::from_polar((link.pa * link.h_ae).sqrt(), phi_ae),
                v1: Complex64::new(0.0, 0.0),
            },
            sqrt_pb: link.pb.sqrt(),
            g2g_std: (0.5 * mean_g).sqrt(),
        }
    }
}

impl Channel for LosChannel {
    const SLOT_CONSTANT: bool = true;

    fn reference(&self) -> Block {
        self.fixed
    }

    /// One G2G draw per block (drawn even if no Eve uses it, so that the streams
    /// do not depend on the Eve mode); the LoS coefficients are constants.
    #[inline]
    fn block<R: Rng + ?Sized>(&self, rng: &mut R) -> Block {
        let g = cn(rng) * (2.0f64.sqrt() * self.g2g_std);
        Block {
            v1: g * self.sqrt_pb,
            ..self.fixed
        }
    }
}
