//! Several non-colluding Eves in the chain (`geometry.extra_eves_xy_m`,
//! docs/statistics.md "Several Eves"). Every Eve receives the same channel
//! uses: Alice's phase-II sample `x_a` (her symbol s, the forwarded AN and her
//! forwarded noise) and Bob's AN symbol z in phase I. Each extra Eve k has her
//! own LoS link from Alice (faded by the scenario's law), her own Rayleigh G2G
//! link from Bob (one draw per coherence block) and her own thermal noises,
//! all drawn from her own generator keyed by her global index k ([`eve_stream`]):
//! adding an Eve changes neither Bob's draws nor any other Eve's.
//!
//! Draws of extra Eve k per block: her link-3 gain by the law (none under
//! LoS), then her g_be (her scalar generator); per channel use: nu_e1, nu_e2,
//! drawn per chunk of the chain's symbols by her own block generator
//! (`sim::normal_block`; its slow path on her scalar generator).

use super::channel::{Block, LosChannel, Received};
use super::fading::RngSource;
use super::monitor::ItemOut;
use super::monitor::{BlockMse, Regression};
use super::plan::{CHUNK, ItemPlan};
use super::receiver::{JointEveRx, PaperEve};
use super::source::{Emitted, cn};
use crate::model::fading::FadingSpec;
use crate::model::{Schedule, System};
use crate::sim::modulation::Modulation;
use crate::sim::normal_block::LANES;
use crate::sim::rng::{ItemStreams, item_streams, splitmix64};
use num_complex::Complex64;
use std::f64::consts::FRAC_1_SQRT_2;

/// Normals per symbol of an extra Eve: nu_e1, nu_e2 (complex).
const EVE_NORMALS: usize = 4;

/// The stream of extra Eve `k` (global index in the scenario, >= 1) of a run
/// on stream `stream`: a SplitMix64 chain of both (docs/hdf5-layout.md,
/// "Random streams"). Eve 0 is the scenario's Eve and draws from the run's stream.
pub(crate) fn eve_stream(stream: u64, k: u64) -> u64 {
    splitmix64(splitmix64(stream ^ 0xE7E5_5EED_0000_0000) ^ splitmix64(k))
}

/// Extra Eve k's links in one slot: the LoS coefficient of Alice -> Eve k
/// (band II, times sqrt(Pa)) and the standard deviation of sqrt(Pb) g_be,k.
#[derive(Debug, Clone, Copy)]
pub(crate) struct EveLink {
    /// Her global index in the scenario (>= 1).
    pub index: u64,
    pub he: Complex64,
    /// sqrt(Pb E|g_be,k|^2): `v_1 = amp * w`, w ~ CN(0, 1).
    pub v1_amp: f64,
}

impl EveLink {
    /// Eve `index` of slot n, with `sys.eve` her position in that slot.
    pub(crate) fn new(
        sys: &System,
        sched: &Schedule,
        n: usize,
        carrier_hz: f64,
        g2g_scale: f64,
        index: u64,
    ) -> Self {
        let ch = LosChannel::new(sys, sched, n, carrier_hz, g2g_scale);
        EveLink {
            index,
            he: ch.fixed.he,
            v1_amp: 2.0f64.sqrt() * ch.g2g_std * ch.sqrt_pb,
        }
    }
}

/// What extra Eve k's receivers hand to the reduction (the Eve fields of
/// [`ItemOut`]; [`EveOut::item`] swaps them into the item of the scenario's Eve).
#[derive(Debug, Clone)]
pub(crate) struct EveOut {
    pub eve: Regression,
    pub eve_rate: BlockMse,
    pub joint: BlockMse,
    /// Under fading: symbols of the blocks in secrecy outage against her.
    pub outage_symbols: u64,
    /// [paper's Eve, joint Eve].
    pub bit_errors: [u64; 2],
    pub bits: [u64; 2],
    pub joint_ber_theory_sum: f64,
    pub mi_sum: [f64; 2],
    pub mi_count: [u64; 2],
}

impl EveOut {
    /// `main` (Bob and the scenario's Eve) with this Eve's fields in place of
    /// Eve 0's: the item as seen against her (monitor states dropped).
    pub(crate) fn item(&self, main: &ItemOut) -> ItemOut {
        ItemOut {
            eve: self.eve,
            eve_rate: self.eve_rate,
            joint: self.joint,
            outage_symbols: self.outage_symbols,
            bit_errors: [main.bit_errors[0], self.bit_errors[0], self.bit_errors[1]],
            bits: [main.bits[0], self.bits[0], self.bits[1]],
            joint_ber_theory_sum: self.joint_ber_theory_sum,
            mi_sum: [main.mi_sum[0], self.mi_sum[0], self.mi_sum[1]],
            mi_count: [main.mi_count[0], self.mi_count[0], self.mi_count[1]],
            monitors: Vec::new(),
            symbols: main.symbols,
            bob: main.bob,
            bob_rate: main.bob_rate,
            bob_ls_fading: main.bob_ls_fading,
        }
    }
}

/// One extra Eve during a work item: her links, streams, the current chunk's
/// noises, block and receivers.
struct ExtraEve {
    link: EveLink,
    st: ItemStreams,
    nu: [f64; EVE_NORMALS * CHUNK],
    block: Block,
    eve: PaperEve,
    joint: JointEveRx,
    outage_symbols: u64,
}

/// The extra Eves of one work item (empty: the scenario's Eve only).
pub(crate) struct ExtraEves {
    eves: Vec<ExtraEve>,
    fading: FadingSpec,
}

impl ExtraEves {
    /// The extra Eves of work item (slot, global batch) of `key` = (seed,
    /// stream, slot, batch) on `links` (one per Eve); `first` is the channel's
    /// reference block (her regression is centred at her coefficient in it).
    pub(crate) fn new(
        links: &[EveLink],
        fading: FadingSpec,
        key: (u64, u64, u64, u64),
        first: &Block,
    ) -> Self {
        let (seed, stream, slot, batch) = key;
        let per_block = fading.is_faded();
        let eves = links
            .iter()
            .map(|&link| {
                let block = Block {
                    he: link.he,
                    ..*first
                };
                ExtraEve {
                    link,
                    st: item_streams(seed, eve_stream(stream, link.index), slot, batch),
                    nu: [0.0; EVE_NORMALS * CHUNK],
                    block,
                    // Her analytic SINR (eq. 10) sets the MI noise variance under LoS.
                    eve: PaperEve::new(&block, gamma_e_of_block(&block), per_block),
                    joint: JointEveRx::default(),
                    outage_symbols: 0,
                }
            })
            .collect();
        ExtraEves { eves, fading }
    }

    /// No extra Eve.
    pub(crate) fn none() -> Self {
        ExtraEves {
            eves: Vec::new(),
            fading: FadingSpec::Los,
        }
    }

    /// Start a block of `len` symbols whose shared coefficients are `b`: each
    /// Eve draws her own link-3 gain and G2G coefficient.
    #[inline]
    pub(crate) fn begin_block(&mut self, b: &Block, len: u64, plan: &ItemPlan, fading: bool) {
        let law = self.fading.law();
        for e in &mut self.eves {
            let he = law.fade(e.link.he, &mut RngSource(&mut e.st.rng));
            let v1 = cn(&mut e.st.rng) * e.link.v1_amp;
            e.block = Block { he, v1, ..*b };
            if plan.baseline {
                e.eve.begin_block(&e.block, fading);
            }
            if fading
                && crate::sim::outage::block_in_outage(&e.block, plan.an_residual, plan.target_rate)
            {
                e.outage_symbols += len;
            }
            if plan.joint {
                e.joint.begin_block(&e.block);
            }
        }
    }

    /// Draw every Eve's noises of the chain's next chunk of `n` <= [`CHUNK`]
    /// symbols (nu_e1, nu_e2 per symbol, from her own block generator).
    #[inline]
    pub(crate) fn draw_chunk(&mut self, n: usize) {
        let drawn = (n * EVE_NORMALS).next_multiple_of(LANES);
        for e in &mut self.eves {
            e.st.normals
                .fill(&mut e.nu[..drawn], FRAC_1_SQRT_2, &mut e.st.rng);
        }
    }

    /// Channel use `j` of the chunk: every Eve receives `x_a` and z through
    /// her own links.
    #[inline(always)]
    pub(crate) fn observe(
        &mut self,
        j: usize,
        s: &Emitted,
        xa: Complex64,
        plan: &ItemPlan,
        fa: Option<(Modulation, &[Complex64], bool)>,
    ) {
        for e in &mut self.eves {
            let nu = &e.nu[j * EVE_NORMALS..(j + 1) * EVE_NORMALS];
            let nu_e1 = Complex64::new(nu[0], nu[1]);
            let nu_e2 = Complex64::new(nu[2], nu[3]);
            let y = Received {
                yb: Complex64::new(0.0, 0.0),
                nu_e1,
                ye2: e.block.he * xa + nu_e2,
            };
            if plan.baseline {
                e.eve.observe(s, &y, fa);
            }
            if plan.joint {
                e.joint.observe(s, &y, fa);
            }
        }
    }

    /// Close a block of `len` symbols.
    pub(crate) fn end_block(&mut self, len: u64, plan: &ItemPlan, fading: bool) {
        let m = plan.modulation;
        let nbits = m.bits_per_symbol() as u64;
        for e in &mut self.eves {
            if plan.baseline {
                e.eve.end_block(len, nbits * len, fading);
            }
            if plan.joint {
                e.joint.end_block(len, m);
            }
        }
    }

    /// Every extra Eve's sums, in the order of `links`.
    pub(crate) fn outs(&self) -> Vec<EveOut> {
        self.eves
            .iter()
            .map(|e| EveOut {
                eve: e.eve.rx.sinr,
                eve_rate: e.eve.rx.rate.mse,
                joint: e.joint.mse,
                outage_symbols: e.outage_symbols,
                bit_errors: [e.eve.rx.det.bit_errors, e.joint.det.bit_errors],
                bits: [e.eve.rx.det.bits, e.joint.det.bits],
                joint_ber_theory_sum: e.joint.ber_theory_sum,
                mi_sum: [e.eve.rx.det.mi_sum, e.joint.det.mi_sum],
                mi_count: [e.eve.rx.det.mi_count, e.joint.det.mi_count],
            })
            .collect()
    }
}

/// The paper's Eve's SINR |h_e sqrt(a)|^2 / (|h_e fwd|^2 (|k_z|^2 + 1) + 1) of
/// a block (eq. 10 on the block's coefficients).
fn gamma_e_of_block(b: &Block) -> f64 {
    let (c, n) = super::fading::eve_signal_noise(b);
    c.norm_sqr() / n
}
