//! Reduction of one slot's work items into its [`SlotResult`]
//! (docs/statistics.md: silent slots, the signed secrecy rate, finite alphabets).

use super::analytic::{bob_sinr_analytic, slot_secrecy_rate_at_block};
use super::chain::monitor::{ItemOut, Regression};
use super::chain::receiver::{Bob, JointEveRx, PaperEve};
use super::estimators::{LsqStat, MeanSe, mean_se, z_score};
use super::ls_estimate::{jackknife_pseudo_values, slot_mean_block};
use super::metrics::{CustomMetric, CustomValue};
use super::modulation::Modulation;
use super::report::SlotResult;
use super::runner::SimConfig;
use crate::model::SlotLink;
use std::f64::consts::LN_2;

/// log2(1 + g), floored so that an estimate g <= -1 gives a finite value.
pub(crate) fn log2_1p(g: f64) -> f64 {
    (1.0 + g).max(1e-300).log2()
}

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
pub fn is_silent(pa: f64, h: f64, alpha: f64) -> bool {
    (pa * h).sqrt() * alpha.clamp(0.0, 1.0).sqrt() == 0.0
}

/// Second-order (delta-method) estimate of log2(1 + g) from an unbiased estimate
/// `m` of g with standard error `se`: log2(1 + m) + se^2 / (2 (1 + m)^2 ln 2).
/// Its bias is O(se^3), against O(se^2) for the plug-in (docs/statistics.md).
pub fn log2_1p_debiased(m: MeanSe) -> f64 {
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
}

fn slot_stats(it: &[ItemOut], bob: &[(f64, f64)], silent_e: bool) -> Stats {
    let stat =
        |f: &dyn Fn(&ItemOut) -> f64| -> MeanSe { mean_se(&it.iter().map(f).collect::<Vec<_>>()) };
    let per_bob = |f: fn(&(f64, f64)) -> f64| mean_se(&bob.iter().map(f).collect::<Vec<_>>());
    // Per batch: (Bob's SINR value, his rate value), index order of `it`.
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
    let sj = |o: &ItemOut| {
        if silent_e {
            0.0
        } else {
            ratio(o.joint.sinr_sum, o.joint.sinr_weight)
        }
    };
    let rj = |o: &ItemOut| {
        if silent_e {
            0.0
        } else {
            ratio(o.joint.rate_sum, o.joint.weight)
        }
    };
    Stats {
        gb: per_bob(|b| b.0),
        ge: stat(&|o| se(o)),
        rb: per_bob(|b| b.1),
        re: stat(&|o| log2_1p(se(o))),
        dsec: both(&|rb, o| 0.5 * (rb - log2_1p(se(o)))),
        gj: stat(&|o| sj(o)),
        rj: stat(&|o| rj(o)),
        dsec_j: both(&|rb, o| 0.5 * (rb - rj(o))),
    }
}

/// Bob's per-batch (SINR, rate) values: his batch estimates, or with LS
/// cancellation the jackknife pseudo-values of the slot-pooled estimate and
/// their linearised rates (docs/statistics.md "Bob with LS-estimated cancellation").
fn bob_batch_values(it: &[ItemOut], silent_b: bool, ls: bool) -> Vec<(f64, f64)> {
    if silent_b {
        return vec![(0.0, 0.0); it.len()];
    }
    if !ls {
        return it
            .iter()
            .map(|o| {
                let g = o.bob.batch_sinr();
                (g, log2_1p(g))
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

/// The slot's result from its batches `it` (index order).
pub fn reduce_slot(
    slot: usize,
    link: &SlotLink,
    mean_g: f64,
    cfg: &SimConfig,
    it: &[ItemOut],
) -> SlotResult {
    let (bl, jt) = (cfg.eve.baseline(), cfg.eve.joint());
    // The joint Eve's block estimators ((M-1)/S - 1, psi(M) - ln S) are unbiased
    // for Gaussian symbols only (S is then Gamma-distributed); with QPSK or
    // 16-QAM they are biased, so no joint-Eve estimate is reported beside its
    // analytic value (docs/statistics.md "Finite alphabets").
    let jz = jt && cfg.modulation == Modulation::Gaussian;
    let silent_b = is_silent(link.pa, link.h_ab, link.alpha);
    let silent_e = is_silent(link.pa, link.h_ae, link.alpha);
    let imp = &cfg.impairments;
    let ls = imp.ls_block().is_some();
    let st = slot_stats(it, &bob_batch_values(it, silent_b, ls), silent_e);
    let je = JointEveRx::analytic(link, mean_g);
    // With LS cancellation: (I6) at the simulated blocks' mean length (I8).
    let lbar = slot_mean_block(cfg);
    let (gb_a, ge_a) = (
        bob_sinr_analytic(link, imp, lbar),
        PaperEve::analytic_sinr(link),
    );
    let rsec_a = slot_secrecy_rate_at_block(link, imp, lbar);
    let (rb_a, re_a) = (log2_1p(gb_a), log2_1p(ge_a));
    let rj_a = je.ergodic_rate();
    let (rb_e, re_e) = (log2_1p_debiased(st.gb), log2_1p_debiased(st.ge));
    let sec_signed = 0.5 * (rb_e - re_e);
    let sec_a_signed = 0.5 * (rb_a - re_a);
    let sec_j_signed = 0.5 * (rb_e - st.rj.mean);
    let sec_ja_signed = 0.5 * (rb_a - rj_a);
    let (w_sum, c_sum): (f64, f64) = it
        .iter()
        .map(|o| (o.joint.weight, o.joint.cond_rate_sum))
        .fold((0.0, 0.0), |a, b| (a.0 + b.0, a.1 + b.1));
    // The exact least-squares statistic pools the slot (slot-constant channels only).
    let pool = |f: fn(&ItemOut) -> &Regression| -> LsqStat {
        let mut accs = it.iter().map(|o| f(o).pooled());
        let Some(Some(first)) = accs.next() else {
            return LsqStat::default();
        };
        accs.try_fold(*first, |acc, o| o.map(|o| acc.merged(o)))
            .map_or_else(LsqStat::default, |a| a.lsq_stat())
    };
    let mut r = SlotResult {
        slot,
        // Bob's exact F test does not apply to LS-cancelled samples (not white).
        lsq_b: if ls {
            LsqStat::default()
        } else {
            pool(|o| &o.bob)
        },
        lsq_e: opt_stat(bl, pool(|o| &o.eve)),
        symbols: it.iter().map(|o| o.symbols).sum(),
        silent_bob: silent_b,
        silent_eve: silent_e,
        gamma_b_analytic: gb_a,
        gamma_b_empirical: st.gb.mean,
        gamma_b_stderr: st.gb.stderr,
        gamma_b_z: z_score(st.gb.mean, gb_a, st.gb.stderr),
        rate_b_analytic: rb_a,
        rate_b_empirical: rb_e,
        rate_b_stderr: st.rb.stderr,
        gamma_e_analytic: ge_a,
        gamma_e_empirical: opt(bl, st.ge.mean),
        gamma_e_stderr: opt(bl, st.ge.stderr),
        gamma_e_z: opt(bl, z_score(st.ge.mean, ge_a, st.ge.stderr)),
        rate_e_analytic: re_a,
        rate_e_empirical: opt(bl, re_e),
        rate_e_stderr: opt(bl, st.re.stderr),
        rsec_analytic: rsec_a,
        rsec_empirical: opt(bl, sec_signed.max(0.0)),
        rsec_stderr: opt(bl, st.dsec.stderr),
        rsec_signed_analytic: sec_a_signed,
        rsec_signed_empirical: opt(bl, sec_signed),
        rsec_z: opt(bl, z_score(sec_signed, sec_a_signed, st.dsec.stderr)),
        gamma_j_analytic: opt(jt, je.ergodic_sinr()),
        gamma_j_empirical: opt(jz, st.gj.mean),
        gamma_j_stderr: opt(jz, st.gj.stderr),
        gamma_j_z: opt(jz, z_score(st.gj.mean, je.ergodic_sinr(), st.gj.stderr)),
        rate_j_analytic: opt(jt, rj_a),
        rate_j_empirical: opt(jz, st.rj.mean),
        rate_j_stderr: opt(jz, st.rj.stderr),
        rate_j_z: opt(jz, z_score(st.rj.mean, rj_a, st.rj.stderr)),
        rate_j_conditional: opt(jt, ratio(c_sum, w_sum)),
        rsec_joint_analytic: opt(jt, sec_ja_signed.max(0.0)),
        rsec_joint_empirical: opt(jz, sec_j_signed.max(0.0)),
        rsec_joint_stderr: opt(jz, st.dsec_j.stderr),
        rsec_joint_signed_analytic: opt(jt, sec_ja_signed),
        rsec_joint_signed_empirical: opt(jz, sec_j_signed),
        rsec_joint_z: opt(jz, z_score(sec_j_signed, sec_ja_signed, st.dsec_j.stderr)),
        ..SlotResult::default()
    };
    fill_finite_alphabet(&mut r, link, cfg, it);
    r
}

/// BER and finite-alphabet MI fields (QPSK / 16-QAM only).
fn fill_finite_alphabet(r: &mut SlotResult, link: &SlotLink, cfg: &SimConfig, it: &[ItemOut]) {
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
    let ber_b_th = cfg
        .modulation
        .ber_theory(Bob::analytic_sinr(link, cfg.impairments.an_residual))
        .filter(|_| bob_ok);
    let ber_e_th = cfg.modulation.ber_theory(link.sinr_eve());
    let mi = |k: usize| stat(&|o: &ItemOut| ratio(o.mi_sum[k], o.mi_count[k] as f64));
    let (mi_b, mi_e, mi_j) = (mi(0), mi(1), mi(2));
    r.ber_b_theory = ber_b_th;
    r.ber_b_empirical = opt(bob_ok, ber_b.mean);
    r.ber_b_stderr = opt(bob_ok, ber_b.stderr);
    r.ber_b_z = ber_b_th.map(|t| z_score(ber_b.mean, t, ber_b.stderr));
    r.ber_e_theory = ber_e_th.filter(|_| bl);
    r.ber_e_empirical = opt(b_ok && bl, ber_e.mean);
    r.ber_e_stderr = opt(b_ok && bl, ber_e.stderr);
    r.ber_e_z = ber_e_th
        .filter(|_| bl)
        .map(|t| z_score(ber_e.mean, t, ber_e.stderr));
    r.ber_j_theory = opt(b_ok && jt, ber_j_th);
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

/// The custom metrics of one slot: batch means, batch-means stderr, z where analytic.
pub fn reduce_custom(custom: &[CustomMetric], link: &SlotLink, it: &[ItemOut]) -> Vec<CustomValue> {
    custom
        .iter()
        .enumerate()
        .map(|(k, c)| {
            let st = mean_se(&it.iter().map(|o| o.custom[k]).collect::<Vec<_>>());
            let analytic = c.analytic.map(|f| f(link));
            CustomValue {
                name: c.name,
                unit: c.unit,
                analytic,
                empirical: st.mean,
                stderr: st.stderr,
                z: analytic.map(|a| z_score(st.mean, a, st.stderr)),
            }
        })
        .collect()
}
