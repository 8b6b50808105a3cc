//! Block fading on the three air-to-ground links by any gain law of
//! `model::fading` (docs/impairments.md sections 3 and 6): one draw per
//! coherence block, independent across links and blocks; Alice's fixed
//! forwarding gain keeps the large-scale normalisation `1/sqrt(Pb h_ab + 1)`;
//! the G2G link as in [`LosChannel`]. Rician: `h = sqrt(gain) (sqrt(K/(K+1))
//! e^{j theta} + sqrt(1/(K+1)) w)`, `w ~ CN(0,1)`; Nakagami-m: `h = sqrt(gain X)
//! e^{j theta}`, `X ~ Gamma(m, 1/m)`.
//!
//! Draw order per block: link 1 (Bob -> Alice, band I, enters `kz`), link 2
//! (Alice -> Bob, band II, `hb`), link 3 (Alice -> Eve, band II, `he`), then
//! the G2G g_be.

use super::channel::{Block, Channel, LosChannel};
use crate::model::fading::{FadingSpec, GainSource};
use crate::model::{Schedule, System};
use crate::sim::normal::standard_normal;
use num_complex::Complex64;
use rand::Rng;

/// A gain law's random numbers from the simulator's stream: normals by
/// [`standard_normal`], uniforms in (0, 1] from the top 53 bits of a word.
pub(crate) struct RngSource<'a, R: ?Sized>(pub &'a mut R);

impl<R: Rng + ?Sized> GainSource for RngSource<'_, R> {
    #[inline]
    fn normal(&mut self) -> f64 {
        standard_normal(self.0)
    }
    #[inline]
    fn uniform(&mut self) -> f64 {
        ((self.0.next_u64() >> 11) + 1) as f64 * (1.0 / (1u64 << 53) as f64)
    }
}

/// The faded channel of one slot.
#[derive(Debug, Clone, Copy)]
pub struct FadedChannel {
    /// The LoS channel of the slot (LoS coefficients, forwarding gain, G2G draw).
    pub los: LosChannel,
    /// The gain law of the three air-to-ground links.
    pub fading: FadingSpec,
}

impl FadedChannel {
    /// Slot n of `sched` under `fading`.
    pub fn new(
        sys: &System,
        sched: &Schedule,
        n: usize,
        carrier_hz: f64,
        g2g_scale: f64,
        fading: FadingSpec,
    ) -> Self {
        FadedChannel {
            los: LosChannel::new(sys, sched, n, carrier_hz, g2g_scale),
            fading,
        }
    }
}

impl Channel for FadedChannel {
    const SLOT_CONSTANT: bool = false;

    /// The LoS coefficients (E|h|^2 of every link: the estimators' centring).
    fn reference(&self) -> Block {
        self.los.fixed
    }

    /// Links 1, 2, 3 by the law, then the G2G draw (module docs).
    #[inline]
    fn block<R: Rng + ?Sized>(&self, rng: &mut R) -> Block {
        let f = &self.los.fixed;
        let law = self.fading.law();
        let mut src = RngSource(&mut *rng);
        let kz = law.fade(f.kz, &mut src);
        let hb = law.fade(f.hb, &mut src);
        let he = law.fade(f.he, &mut src);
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
