//! The simulator chain of one work item, after AFF3CT's modules:
//! [`source`] -> [`channel`] -> [`receiver`]s -> [`monitor`]s.
//!
//! Per coherence block the channel hands its coefficients to every receiver; per
//! channel use the source emits (s, z), the channel forms the received samples,
//! and each receiver updates its own monitors. A new channel model is one type
//! implementing [`channel::Channel`]; a new receiver is one type in the style of
//! [`receiver::Bob`] (docs/extending-sim.md). Random draws per block: the
//! channel's (the Rician channel of [`fading`]: w1, w2, w3, g_be); per symbol:
//! s, z, nu_a, nu_e1, nu_b, nu_e2 (twelve normals with Gaussian s), whatever
//! receivers run, drawn in chunks of symbols by the block generator
//! (`sim::normal_block`, docs/statistics.md "Random numbers").

pub(crate) mod channel;
pub(crate) mod eves;
pub(crate) mod fading;
pub(crate) mod items;
pub(crate) mod monitor;
pub(crate) mod plan;
pub(crate) mod receiver;
pub(crate) mod receiver_ls;
pub(crate) mod source;

use super::monitors::ItemMonitor;
use crate::sim::normal_block::LANES;
use crate::sim::rng::ItemStreams;
use channel::{Channel, Received};
use eves::ExtraEves;
use monitor::ItemOut;
use num_complex::Complex64;
pub(crate) use plan::CHUNK;
pub use plan::ItemPlan;
use rand::Rng;
use receiver::{Bob, JointEveRx, PaperEve};
use receiver_ls::BobLs;
use source::{Emitted, Source};
use std::f64::consts::FRAC_1_SQRT_2;

/// The receivers of one item.
#[derive(Clone, Copy)]
struct Receivers {
    bob: Bob,
    bob_ls: BobLs,
    eve: PaperEve,
    joint: JointEveRx,
}

/// Run one work item of `plan.symbols` symbols over channel `ch`, with the
/// running `monitors` (`sim::monitors`): their block hooks run per block; when
/// none observes symbols the per-symbol loop is the paper's path, instantiated
/// apart so that its inner loop stays as small as without monitors.
pub fn run_item<C: Channel>(
    ch: &C,
    plan: &ItemPlan,
    monitors: &mut [Box<dyn ItemMonitor + '_>],
    st: &mut ItemStreams,
) -> ItemOut {
    let none = &mut ExtraEves::none();
    if !monitors.iter().any(|m| m.observes_symbols()) {
        run_item_impl::<false, false, C>(ch, plan, monitors, none, st)
    } else {
        run_item_impl::<true, false, C>(ch, plan, monitors, none, st)
    }
}

/// [`run_item`] with the `extras` Eves receiving the same channel uses (their
/// own links, noises and generators: [`eves`]); a separate instantiation, so
/// the scenario's-Eve-only loop is unchanged.
pub(crate) fn run_item_eves<C: Channel>(
    ch: &C,
    plan: &ItemPlan,
    monitors: &mut [Box<dyn ItemMonitor + '_>],
    extras: &mut ExtraEves,
    st: &mut ItemStreams,
) -> ItemOut {
    if !monitors.iter().any(|m| m.observes_symbols()) {
        run_item_impl::<false, true, C>(ch, plan, monitors, extras, st)
    } else {
        run_item_impl::<true, true, C>(ch, plan, monitors, extras, st)
    }
}

/// [`run_item`], with or without monitors observing symbols: one function per
/// instantiation, so that each stays small enough for LLVM to inline the normal
/// draws into its loop (measured: 9 % of the time when both share one body).
#[inline(never)]
fn run_item_impl<const OBSERVE: bool, const EXTRA: bool, C: Channel>(
    ch: &C,
    plan: &ItemPlan,
    monitors: &mut [Box<dyn ItemMonitor + '_>],
    extras: &mut ExtraEves,
    st: &mut ItemStreams,
) -> ItemOut {
    let m = plan.modulation;
    let src = Source { modulation: m };
    let nbits = m.bits_per_symbol() as u64;
    let points = m.points();
    let b0 = ch.reference();
    // Under fading: per-block LMMSE rate monitors and the outage count.
    let fading = !C::SLOT_CONSTANT;
    let mut outage_symbols = 0u64;
    let mut ls_fading = monitor::LsFadingSums::default();
    let mut r = Receivers {
        bob: Bob::new(&b0, plan.gamma_b, plan.an_keep, !C::SLOT_CONSTANT),
        bob_ls: BobLs::default(),
        eve: PaperEve::new(&b0, plan.gamma_e, !C::SLOT_CONSTANT),
        joint: JointEveRx::default(),
    };
    let mut buf = [0.0f64; NORMALS_PER_SYMBOL * CHUNK];
    let mut done = 0u64;
    while done < plan.symbols {
        let len = plan.coherence.min(plan.symbols - done);
        let b = ch.block(&mut st.rng);
        if plan.ls {
            r.bob_ls.begin_block(&b);
        } else {
            r.bob.begin_block(&b, plan.an_keep, fading);
        }
        if plan.baseline {
            r.eve.begin_block(&b, fading);
        }
        if fading && crate::sim::outage::block_in_outage(&b, plan.an_residual, plan.target_rate) {
            outage_symbols += len;
        }
        if plan.joint {
            r.joint.begin_block(&b);
        }
        if EXTRA {
            extras.begin_block(&b, len, plan, fading);
        }
        for mon in monitors.iter_mut() {
            mon.begin_block(&b, len);
        }
        // Finite alphabets (BER, MI) and Gaussian symbols get separate loops.
        let mon = &mut *monitors;
        if nbits > 0 {
            run_block::<true, OBSERVE, EXTRA, _>(
                ch, &b, &src, &points, plan, done, len, &mut r, mon, extras, st, &mut buf,
            );
        } else {
            run_block::<false, OBSERVE, EXTRA, _>(
                ch, &b, &src, &points, plan, done, len, &mut r, mon, extras, st, &mut buf,
            );
        }
        if plan.ls && fading {
            r.bob_ls.end_block_fading(&b, &mut ls_fading);
        } else if plan.ls {
            // No hard decisions with LS cancellation (receiver_ls module docs).
            r.bob_ls.end_block(&mut r.bob.rx.sinr);
            r.bob.end_block(len, 0, fading);
        } else {
            r.bob.end_block(len, nbits * len, fading);
        }
        if plan.baseline {
            r.eve.end_block(len, nbits * len, fading);
        }
        if plan.joint {
            r.joint.end_block(len, m);
        }
        if EXTRA {
            extras.end_block(len, plan, fading);
        }
        for mon in monitors.iter_mut() {
            mon.end_block(&b, len);
        }
        done += len;
    }
    ItemOut {
        symbols: plan.symbols,
        bob: r.bob.rx.sinr,
        eve: r.eve.rx.sinr,
        joint: r.joint.mse,
        bob_rate: r.bob.rx.rate.mse,
        eve_rate: r.eve.rx.rate.mse,
        bob_ls_fading: ls_fading,
        outage_symbols,
        bit_errors: [
            r.bob.rx.det.bit_errors,
            r.eve.rx.det.bit_errors,
            r.joint.det.bit_errors,
        ],
        bits: [r.bob.rx.det.bits, r.eve.rx.det.bits, r.joint.det.bits],
        joint_ber_theory_sum: r.joint.ber_theory_sum,
        mi_sum: [r.bob.rx.det.mi_sum, r.eve.rx.det.mi_sum, r.joint.det.mi_sum],
        mi_count: [
            r.bob.rx.det.mi_count,
            r.eve.rx.det.mi_count,
            r.joint.det.mi_count,
        ],
        monitors: monitors.iter_mut().map(|m| m.finish()).collect(),
    }
}

/// Normals per symbol at most: s, z and the four channel noises (complex).
const NORMALS_PER_SYMBOL: usize = 12;

/// The `len` channel uses of one block, from symbol `done` of the item on, in
/// chunks of [`CHUNK`] symbols whose normals are drawn at once into `buf` (per
/// symbol: the source's, then the channel's 8; a finite alphabet's bits from
/// one word of the scalar generator per symbol, after the chunk's normals;
/// each extra Eve draws her chunk's noises from her own streams, [`eves`]).
/// The receivers are copied into locals for the loop (kept in registers).
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn run_block<const FA: bool, const OBSERVE: bool, const EXTRA: bool, C: Channel>(
    ch: &C,
    b: &channel::Block,
    src: &Source,
    points: &[Complex64],
    plan: &ItemPlan,
    done: u64,
    len: u64,
    rx: &mut Receivers,
    monitors: &mut [Box<dyn ItemMonitor + '_>],
    extras: &mut ExtraEves,
    st: &mut ItemStreams,
    buf: &mut [f64; NORMALS_PER_SYMBOL * CHUNK],
) {
    let m = plan.modulation;
    let (mut bob, mut bob_ls, mut eve, mut joint) = (rx.bob, rx.bob_ls, rx.eve, rx.joint);
    let per = if FA { 10 } else { 12 };
    debug_assert_eq!(per, src.normals() + 8);
    let mut k0 = 0u64;
    while k0 < len {
        let n = (len - k0).min(CHUNK as u64) as usize;
        let drawn = (n * per).next_multiple_of(LANES);
        st.normals
            .fill(&mut buf[..drawn], FRAC_1_SQRT_2, &mut st.rng);
        if EXTRA {
            extras.draw_chunk(n);
        }
        for (j, nu) in buf[..n * per].chunks_exact(per).enumerate() {
            let k = k0 + j as u64;
            let word = if FA { st.rng.next_u64() } else { 0 };
            let e: Emitted = src.emit(word, nu);
            let noise: &[f64; 8] = nu[per - 8..].try_into().unwrap();
            let (y, xa): (Received, _) = if EXTRA {
                ch.transmit_with_xa(b, &e, noise)
            } else {
                (ch.transmit(b, &e, noise), Complex64::new(0.0, 0.0))
            };
            let fa = FA.then_some((m, points, done + k < plan.mi_symbols));
            if EXTRA {
                extras.observe(j, &e, xa, plan, fa);
            }
            if plan.ls {
                bob_ls.observe(&e, &y);
            } else {
                bob.observe(&e, &y, fa);
            }
            if plan.baseline {
                eve.observe(&e, &y, fa);
            }
            if plan.joint {
                joint.observe(&e, &y, fa);
            }
            if OBSERVE {
                for mon in monitors.iter_mut() {
                    mon.observe(&e, b, &y);
                }
            }
        }
        k0 += n as u64;
    }
    (rx.bob, rx.bob_ls, rx.eve, rx.joint) = (bob, bob_ls, eve, joint);
}

#[cfg(test)]
mod tests {
    use super::channel::{Block, Channel, LosChannel};
    use super::*;
    use crate::model::baseline_trajectory;
    use crate::model::{Schedule, System};
    use crate::scenario::Scenario;
    use crate::sim::estimators::mean_se;
    use crate::sim::modulation::Modulation;
    use crate::sim::rng::item_streams;

    /// The paper's channel declared as changing per block: the regression
    /// monitors then estimate per coherence block.
    struct PerBlock(LosChannel);

    impl Channel for PerBlock {
        const SLOT_CONSTANT: bool = false;
        fn reference(&self) -> Block {
            self.0.reference()
        }
        fn block<R: Rng + ?Sized>(&self, rng: &mut R) -> Block {
            self.0.block(rng)
        }
    }

    fn slot() -> (System, Schedule) {
        let sys = Scenario::paper().system().unwrap();
        let traj = baseline_trajectory(&sys);
        let sched = Schedule::constant(&traj, sys.budget.pa_bar, sys.budget.pb_bar, 0.6);
        (sys, sched)
    }

    #[test]
    fn per_block_regression_is_unbiased() {
        let (sys, sched) = slot();
        let n = 40;
        let link = sched.link(&sys, n);
        let ch = PerBlock(LosChannel::new(&sys, &sched, n, 2.4e9, 1.0));
        let plan = ItemPlan {
            symbols: 2000,
            coherence: 50,
            modulation: Modulation::Gaussian,
            baseline: true,
            joint: false,
            mi_symbols: 0,
            gamma_b: link.sinr_bob(),
            gamma_e: link.sinr_eve(),
            an_keep: 1.0,
            an_residual: 0.0,
            target_rate: 0.0,
            ls: false,
        };
        let (mut b, mut e) = (Vec::new(), Vec::new());
        for item in 0..400 {
            let mut st = item_streams(7, 0, n as u64, item);
            let out = run_item(&ch, &plan, &mut [], &mut st);
            assert!(out.bob.pooled().is_none());
            b.push(out.bob.batch_sinr());
            e.push(out.eve.batch_sinr());
        }
        // 400 independent item values, each a mean of 40 unbiased block estimates:
        // the batch-means z is t(399), P(|z| > 5) < 1e-6 per check, 2e-6 for both.
        for (v, a) in [
            (mean_se(&b), link.sinr_bob()),
            (mean_se(&e), link.sinr_eve()),
        ] {
            let z = (v.mean - a) / v.stderr;
            assert!(z.abs() < 5.0, "{} vs {a}: z = {z}", v.mean);
        }
    }
}
