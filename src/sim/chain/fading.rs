//! Rician block fading on the three air-to-ground links (the pinned model of
//! docs/impairments.md section 3): one draw per coherence block,
//! `h = sqrt(gain) (sqrt(K/(K+1)) e^{j theta} + sqrt(1/(K+1)) w)`, `w ~ CN(0,1)`,
//! independent across links and blocks; Alice's fixed forwarding gain keeps the
//! large-scale normalisation `1/sqrt(Pb h_ab + 1)`; the G2G link as in [`LosChannel`].
//!
//! Draw order per block: w1 (Bob -> Alice, band I, enters `kz`), w2 (Alice ->
//! Bob, band II, `hb`), w3 (Alice -> Eve, band II, `he`), then the G2G g_be.

use super::channel::{Block, Channel, LosChannel};
use super::source::cn;
use crate::model::{Schedule, System};
use num_complex::Complex64;
use rand::Rng;

/// The pinned Rician channel of one slot.
#[derive(Debug, Clone, Copy)]
pub struct RicianChannel {
    /// The LoS channel of the slot (LoS coefficients, forwarding gain, G2G draw).
    pub los: LosChannel,
    /// sqrt(K/(K+1)): the weight of the LoS component.
    pub los_weight: f64,
    /// sqrt(1/(K+1)): the weight of the scattered component w.
    pub scatter_weight: f64,
}

impl RicianChannel {
    /// Slot n of `sched` with linear K-factor `k` (> 0 finite or 0 = Rayleigh).
    pub fn new(
        sys: &System,
        sched: &Schedule,
        n: usize,
        carrier_hz: f64,
        g2g_scale: f64,
        k: f64,
    ) -> Self {
        RicianChannel {
            los: LosChannel::new(sys, sched, n, carrier_hz, g2g_scale),
            los_weight: (k / (k + 1.0)).sqrt(),
            scatter_weight: (1.0 / (k + 1.0)).sqrt(),
        }
    }

    /// sqrt(gain) (los_weight e^{j theta} + scatter_weight w) from the LoS
    /// coefficient `c = sqrt(gain) e^{j theta}` and the draw `w`.
    #[inline(always)]
    fn faded(&self, c: Complex64, w: Complex64) -> Complex64 {
        c * self.los_weight + w * (c.norm() * self.scatter_weight)
    }
}

impl Channel for RicianChannel {
    const SLOT_CONSTANT: bool = false;

    /// The LoS coefficients (E|h|^2 of every link: the estimators' centring).
    fn reference(&self) -> Block {
        self.los.fixed
    }

    /// w1, w2, w3, then the G2G draw (module docs).
    #[inline]
    fn block<R: Rng + ?Sized>(&self, rng: &mut R) -> Block {
        let f = &self.los.fixed;
        let (w1, w2, w3) = (cn(rng), cn(rng), cn(rng));
        let kz = self.faded(f.kz, w1);
        let hb = self.faded(f.hb, w2);
        let he = self.faded(f.he, w3);
        Block {
            kz,
            hb,
            he,
            ..self.los.block(rng)
        }
    }
}

/// Bob's signal coefficient h_b sqrt(a) and noise-plus-interference variance
/// |h_b fwd|^2 (1 + |(1 - keep) k_z|^2) + 1 after cancelling the share `an_keep`
/// of his AN term (docs/impairments.md eq. (R2)).
#[inline]
pub(crate) fn bob_signal_noise(b: &Block, an_keep: f64) -> (Complex64, f64) {
    let hf = (b.hb * b.fwd).norm_sqr();
    let res = (b.kz * (1.0 - an_keep)).norm_sqr();
    (b.hb * b.sa, hf * (1.0 + res) + 1.0)
}

/// The paper's Eve's signal coefficient h_e sqrt(a) and her noise-plus-AN
/// variance |h_e fwd|^2 (|k_z|^2 + 1) + 1 (docs/impairments.md eq. (R3)).
#[inline]
pub(crate) fn eve_signal_noise(b: &Block) -> (Complex64, f64) {
    let hf = (b.he * b.fwd).norm_sqr();
    (b.he * b.sa, hf * (b.kz.norm_sqr() + 1.0) + 1.0)
}
