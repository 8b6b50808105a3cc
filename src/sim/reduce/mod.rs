//! Reduction of one slot's work items into its [`SlotResult`]
//! (docs/statistics.md: silent slots, the signed secrecy rate, finite alphabets).

use super::analytic::{
    SlotAnalytic, joint_eve_rate_fading, joint_eve_sinr_fading, log2_1p, slot_analytic_at_block,
};
use super::chain::monitor::{BlockMse, ItemOut, Regression};
use super::chain::receiver::{Bob, JointEveRx};
use super::config::SimConfig;
use super::estimators::{LsqStat, MeanSe, mean_se, z_score};
use super::ls_estimate::{jackknife_pseudo_values, ls_cancels, slot_mean_block};
use super::modulation::Modulation;
use super::report::SlotResult;
use crate::model::SlotLink;
use crate::model::fading::GainRule;
use std::f64::consts::LN_2;

mod fields;
use fields::{Parts, fill_bob_eve, fill_joint, fill_outage};

fn opt(flag: bool, v: f64) -> Option<f64> {
    flag.then_some(v)
}

fn opt_stat(flag: bool, v: LsqStat) -> Option<LsqStat> {
    flag.then_some(v)
}

fn ratio(num: f64, den: f64) -> f64 {
    if den > 0.0 { num / den } else { 0.0 }
}

/// True when the receiver's information-symbol coefficient sqrt(Pa h) sqrt(alpha)
/// is exactly 0: its received samples do not depend on s, so its SINR is exactly 0
/// (docs/statistics.md "Silent slots").
pub(crate) fn is_silent(pa: f64, h: f64, alpha: f64) -> bool {
    (pa * h).sqrt() * alpha.clamp(0.0, 1.0).sqrt() == 0.0
}

/// Second-order (delta-method) estimate of log2(1 + g) from an unbiased estimate
/// `m` of g with standard error `se`: log2(1 + m) + se^2 / (2 (1 + m)^2 ln 2).
/// Its bias is O(se^3), against O(se^2) for the plug-in (docs/statistics.md).
pub(crate) fn log2_1p_debiased(m: MeanSe) -> f64 {
    let one = (1.0 + m.mean).max(1e-300);
    log2_1p(m.mean) + m.stderr * m.stderr / (2.0 * one * one * LN_2)
}

/// The per-batch statistics of one slot.
struct Stats {
    gb: MeanSe,
    ge: MeanSe,
    rb: MeanSe,
    re: MeanSe,
    dsec: MeanSe,
    gj: MeanSe,
    rj: MeanSe,
    dsec_j: MeanSe,
    outage: MeanSe,
}

/// psi(M) - ln S per block, symbol-weighted mean in bit (docs/statistics.md
/// "Block estimators under fading").
fn block_rate(m: &BlockMse) -> f64 {
    ratio(m.rate_sum, m.weight)
}

/// The slot's per-batch statistics; `bob`: Bob's per-batch (SINR, rate) values
/// ([`bob_batch_values`]).
fn slot_stats(it: &[ItemOut], bob: &[(f64, f64)], silent_e: bool, fading: bool) -> Stats {
    let stat =
        |f: &dyn Fn(&ItemOut) -> f64| -> MeanSe { mean_se(&it.iter().map(f).collect::<Vec<_>>()) };
    let per_bob = |f: fn(&(f64, f64)) -> f64| mean_se(&bob.iter().map(f).collect::<Vec<_>>());
    // Per batch: f(Bob's rate value, the batch), index order of `it`.
    let both = |f: &dyn Fn(f64, &ItemOut) -> f64| -> MeanSe {
        mean_se(
            &it.iter()
                .zip(bob)
                .map(|(o, b)| f(b.1, o))
                .collect::<Vec<_>>(),
        )
    };
    // A silent receiver's estimators are exactly 0 (module docs of `is_silent`).
    let se = |o: &ItemOut| if silent_e { 0.0 } else { o.eve.batch_sinr() };
    let re = |o: &ItemOut| match (silent_e, fading) {
        (true, _) => 0.0,
        (false, true) => block_rate(&o.eve_rate),
        (false, false) => log2_1p(o.eve.batch_sinr()),
    };
    let sj = |o: &ItemOut| {
        if silent_e {
            0.0
        } else {
            ratio(o.joint.sinr_sum, o.joint.sinr_weight)
        }
    };
    let rj = |o: &ItemOut| if silent_e { 0.0 } else { block_rate(&o.joint) };
    Stats {
        gb: per_bob(|b| b.0),
        ge: stat(&|o| se(o)),
        rb: per_bob(|b| b.1),
        re: stat(&|o| re(o)),
        dsec: both(&|rb, o| 0.5 * (rb - re(o))),
        gj: stat(&|o| sj(o)),
        rj: stat(&|o| rj(o)),
        dsec_j: both(&|rb, o| 0.5 * (rb - rj(o))),
        outage: stat(&|o| ratio(o.outage_symbols as f64, o.symbols as f64)),
    }
}

/// Bob's per-batch (SINR, rate) values: under fading his per-block LMMSE rate
/// estimates (unbiased for E log2(1 + gamma)); on the LoS channel his batch SINR
/// estimate and log2(1 + it), or with LS cancellation the jackknife
/// pseudo-values of the slot-pooled estimate and their linearised rates
/// (docs/statistics.md "Bob with LS-estimated cancellation").
fn bob_batch_values(it: &[ItemOut], silent_b: bool, ls: bool, fading: bool) -> Vec<(f64, f64)> {
    if silent_b {
        return vec![(0.0, 0.0); it.len()];
    }
    if ls && fading {
        // Per block from the block's true gains (eq. (I9)): i.i.d. channel
        // draws, so the symbol-weighted means are unbiased for E gamma_LS and
        // E log2(1 + gamma_LS) (docs/statistics.md).
        return it
            .iter()
            .map(|o| {
                let s = &o.bob_ls_fading;
                (ratio(s.sinr_sum, s.weight), ratio(s.rate_sum, s.weight))
            })
            .collect();
    }
    if !ls {
        return it
            .iter()
            .map(|o| {
                let g = o.bob.batch_sinr();
                (
                    g,
                    if fading {
                        block_rate(&o.bob_rate)
                    } else {
                        log2_1p(g)
                    },
                )
            })
            .collect();
    }
    let accs: Vec<_> = it.iter().map(|o| o.bob.acc).collect();
    let p = jackknife_pseudo_values(&accs);
    let theta = p.iter().sum::<f64>() / p.len().max(1) as f64;
    let one = (1.0 + theta).max(1e-300);
    p.iter()
        .map(|&g| (g, log2_1p(theta) + (g - theta) / (one * LN_2)))
        .collect()
}

/// What the reduction of one slot needs besides its items.
pub(crate) struct SlotContext<'a> {
    pub link: &'a SlotLink,
    /// E|g_be|^2 of the slot.
    pub mean_g: f64,
    /// The run's fading rule (None = the paper's LoS channel).
    pub rule: Option<&'a GainRule>,
    /// The slot's secrecy-outage target (bit/s/Hz).
    pub target_rate: f64,
}

/// The joint Eve's analytic E gamma_J and E log2(1 + gamma_J): the closed forms
/// over the G2G fading under LoS; under Rician fading by the 2-D rule over x1, x3 (eq. (R7)).
fn joint_analytic(ctx: &SlotContext) -> (Option<f64>, Option<f64>) {
    match ctx.rule {
        None => {
            let je = JointEveRx::analytic(ctx.link, ctx.mean_g);
            (Some(je.ergodic_sinr()), Some(je.ergodic_rate()))
        }
        Some(rule) => (
            joint_eve_sinr_fading(rule, ctx.link, ctx.mean_g),
            joint_eve_rate_fading(rule, ctx.link, ctx.mean_g),
        ),
    }
}

/// The slot's result from its batches `it` (index order).
pub(crate) fn reduce_slot(
    slot: usize,
    ctx: &SlotContext,
    cfg: &SimConfig,
    it: &[ItemOut],
) -> SlotResult {
    let link = ctx.link;
    let (bl, jt) = (cfg.eve.baseline(), cfg.eve.joint());
    let fading = ctx.rule.is_some();
    // The block estimators ((M-1)/S - 1, psi(M) - ln S) are unbiased for Gaussian
    // symbols only (S is then Gamma-distributed); with QPSK or 16-QAM they are
    // biased, so none is reported beside its analytic value: the joint Eve's,
    // and under fading Bob's and the paper's Eve's rates (docs/statistics.md).
    let gauss = cfg.modulation == Modulation::Gaussian;
    let silent_b = is_silent(link.pa, link.h_ab, link.alpha);
    let silent_e = is_silent(link.pa, link.h_ae, link.alpha);
    let ls = ls_cancels(&cfg.impairments, link);
    let st = slot_stats(
        it,
        &bob_batch_values(it, silent_b, ls, fading),
        silent_e,
        fading,
    );
    // With LS cancellation: (I6) at the simulated blocks' mean length (I8).
    let a: SlotAnalytic =
        slot_analytic_at_block(link, &cfg.impairments, ctx.rule, slot_mean_block(cfg));
    let (rb_e, re_e, sec_signed) = slot_rates(&st, fading);
    let p = Parts {
        st: &st,
        a: &a,
        bl,
        jt,
        fading,
        gauss,
        jz: jt && gauss,
        rates_ok: gauss || !fading,
        rb_e,
    };
    let mut r = SlotResult {
        slot,
        // Bob's exact F test does not apply to LS-cancelled samples (not white).
        lsq_b: if ls {
            LsqStat::default()
        } else {
            pool(it, |o| &o.bob)
        },
        lsq_e: opt_stat(bl, pool(it, |o| &o.eve)),
        symbols: it.iter().map(|o| o.symbols).sum(),
        silent_bob: silent_b,
        silent_eve: silent_e,
        ..SlotResult::default()
    };
    fill_bob_eve(&mut r, &p, re_e, sec_signed);
    fill_joint(&mut r, &p, ctx, it);
    fill_outage(&mut r, &p, ctx, cfg);
    if ls && fading {
        fill_ls_fading(&mut r, ctx, cfg, it, silent_b);
    }
    fill_finite_alphabet(&mut r, link, cfg, it, fading);
    r
}

/// With LS-estimated cancellation under fading: Bob's mean LMMSE error on his
/// cancelled samples against E 1/(1 + gamma_LS) (eq. (I10)); the outage is not
/// reported (its event (R6) assumes cancellation with the true coefficient).
fn fill_ls_fading(
    r: &mut SlotResult,
    ctx: &SlotContext,
    cfg: &SimConfig,
    it: &[ItemOut],
    silent_b: bool,
) {
    let Some(rule) = ctx.rule else { return };
    let a = crate::model::rician_ls::ergodic_bob_ls(rule, ctx.link, cfg.coherence_symbols as f64);
    let v: Vec<f64> = it
        .iter()
        .map(|o| {
            if silent_b {
                1.0
            } else {
                ratio(o.bob_ls_fading.err_sum, o.bob_ls_fading.weight)
            }
        })
        .collect();
    let st = mean_se(&v);
    r.mse_b_analytic = Some(a.mse);
    r.mse_b_empirical = Some(st.mean);
    r.mse_b_stderr = Some(st.stderr);
    r.mse_b_z = (!silent_b).then(|| z_score(st.mean, a.mse, st.stderr));
    r.secrecy_outage_analytic = None;
    r.secrecy_outage_empirical = None;
    r.secrecy_outage_stderr = None;
}

/// Bob's and the paper's Eve's rate estimates and the signed secrecy rate.
fn slot_rates(st: &Stats, fading: bool) -> (f64, f64, f64) {
    // Under LoS the rates are second-order estimates from the SINR estimates; under
    // fading the per-block estimates, exactly unbiased for E log2(1 + gamma).
    if fading {
        (st.rb.mean, st.re.mean, st.dsec.mean)
    } else {
        let (rb, re) = (log2_1p_debiased(st.gb), log2_1p_debiased(st.ge));
        (rb, re, 0.5 * (rb - re))
    }
}

/// The exact least-squares statistic pooled over the slot (slot-constant channels only).
fn pool(it: &[ItemOut], f: fn(&ItemOut) -> &Regression) -> LsqStat {
    let mut accs = it.iter().map(|o| f(o).pooled());
    let Some(Some(first)) = accs.next() else {
        return LsqStat::default();
    };
    accs.try_fold(*first, |acc, o| o.map(|o| acc.merged(o)))
        .map_or_else(LsqStat::default, |a| a.lsq_stat())
}

/// BER and finite-alphabet MI fields (QPSK / 16-QAM only).
fn fill_finite_alphabet(
    r: &mut SlotResult,
    link: &SlotLink,
    cfg: &SimConfig,
    it: &[ItemOut],
    fading: bool,
) {
    let (bl, jt) = (cfg.eve.baseline(), cfg.eve.joint());
    let b_ok = cfg.modulation.bits_per_symbol() > 0;
    // No hard decisions with LS cancellation (sim::chain::receiver_ls docs).
    let bob_ok = b_ok && cfg.impairments.ls_block().is_none();
    let stat =
        |f: &dyn Fn(&ItemOut) -> f64| -> MeanSe { mean_se(&it.iter().map(f).collect::<Vec<_>>()) };
    let ber = |k: usize| stat(&|o: &ItemOut| ratio(o.bit_errors[k] as f64, o.bits[k] as f64));
    let (ber_b, ber_e, ber_j) = (ber(0), ber(1), ber(2));
    let bits_j: u64 = it.iter().map(|o| o.bits[2]).sum();
    let ber_j_th = ratio(
        it.iter().map(|o| o.joint_ber_theory_sum).sum(),
        bits_j as f64,
    );
    // Under fading the closed-form BER at the mean channel is not the mean BER:
    // no theory is printed for Bob and the paper's Eve there.
    let ber_b_th = (!fading)
        .then(|| {
            cfg.modulation
                .ber_theory(Bob::analytic_sinr(link, cfg.impairments.an_residual))
        })
        .flatten()
        .filter(|_| bob_ok);
    let ber_e_th = (!fading)
        .then(|| cfg.modulation.ber_theory(link.sinr_eve()))
        .flatten();
    let mi = |k: usize| stat(&|o: &ItemOut| ratio(o.mi_sum[k], o.mi_count[k] as f64));
    let (mi_b, mi_e, mi_j) = (mi(0), mi(1), mi(2));
    r.ber_b_analytic = ber_b_th;
    r.ber_b_empirical = opt(bob_ok, ber_b.mean);
    r.ber_b_stderr = opt(bob_ok, ber_b.stderr);
    r.ber_b_z = ber_b_th.map(|t| z_score(ber_b.mean, t, ber_b.stderr));
    r.ber_e_analytic = ber_e_th.filter(|_| bl);
    r.ber_e_empirical = opt(b_ok && bl, ber_e.mean);
    r.ber_e_stderr = opt(b_ok && bl, ber_e.stderr);
    r.ber_e_z = ber_e_th
        .filter(|_| bl)
        .map(|t| z_score(ber_e.mean, t, ber_e.stderr));
    r.ber_j_analytic = opt(b_ok && jt, ber_j_th);
    r.ber_j_empirical = opt(b_ok && jt, ber_j.mean);
    r.ber_j_stderr = opt(b_ok && jt, ber_j.stderr);
    r.ber_j_z = opt(b_ok && jt, z_score(ber_j.mean, ber_j_th, ber_j.stderr));
    r.mi_b = opt(bob_ok, mi_b.mean);
    r.mi_b_stderr = opt(bob_ok, mi_b.stderr);
    r.mi_e = opt(b_ok && bl, mi_e.mean);
    r.mi_e_stderr = opt(b_ok && bl, mi_e.stderr);
    r.mi_j = opt(b_ok && jt, mi_j.mean);
    r.mi_j_stderr = opt(b_ok && jt, mi_j.stderr);
    r.rsec_mi = opt(bob_ok && bl, (0.5 * (mi_b.mean - mi_e.mean)).max(0.0));
    r.rsec_mi_joint = opt(bob_ok && jt, (0.5 * (mi_b.mean - mi_j.mean)).max(0.0));
}
