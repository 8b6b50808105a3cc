//! The field groups of [`super::reduce_slot`]'s [`SlotResult`]: Bob and the paper's
//! Eve, the joint Eve, the secrecy outage.

use super::{SlotContext, Stats, joint_analytic, opt, ratio};
use crate::sim::analytic::{SlotAnalytic, slot_outage_analytic};
use crate::sim::chain::monitor::ItemOut;
use crate::sim::config::SimConfig;
use crate::sim::estimators::{MeanSe, z_score};
use crate::sim::report::SlotResult;

/// What the field groups of [`reduce_slot`] share: the slot's statistics, its
/// closed forms, which receivers are simulated and which estimates are reported.
pub(super) struct Parts<'a> {
    pub(super) st: &'a Stats,
    pub(super) a: &'a SlotAnalytic,
    /// The paper's (baseline) Eve, the joint Eve simulated.
    pub(super) bl: bool,
    pub(super) jt: bool,
    pub(super) fading: bool,
    pub(super) gauss: bool,
    /// The joint Eve's estimates reported (joint Eve and Gaussian symbols).
    pub(super) jz: bool,
    /// Bob's and the paper's Eve's rate estimates reported.
    pub(super) rates_ok: bool,
    /// Bob's rate estimate.
    pub(super) rb_e: f64,
}

/// The z-score of the batch-means estimate `m` against the closed form `v`.
fn sz(m: &MeanSe, v: f64) -> f64 {
    z_score(m.mean, v, m.stderr)
}

/// Bob's and the paper's Eve's SINR, rate and secrecy-rate fields.
pub(super) fn fill_bob_eve(r: &mut SlotResult, p: &Parts, re_e: f64, sec_signed: f64) {
    let (st, a, bl, rates_ok) = (p.st, p.a, p.bl, p.rates_ok);
    let (fading, gauss, rb_e) = (p.fading, p.gauss, p.rb_e);
    r.gamma_b_analytic = a.gamma_b;
    r.gamma_b_empirical = st.gb.mean;
    r.gamma_b_stderr = st.gb.stderr;
    r.gamma_b_z = sz(&st.gb, a.gamma_b);
    r.rate_b_analytic = a.rate_b;
    r.rate_b_empirical = opt(rates_ok, rb_e);
    r.rate_b_stderr = opt(rates_ok, st.rb.stderr);
    r.rate_b_z = opt(fading && gauss, sz(&st.rb, a.rate_b));
    r.gamma_e_analytic = a.gamma_e;
    r.gamma_e_empirical = opt(bl, st.ge.mean);
    r.gamma_e_stderr = opt(bl, st.ge.stderr);
    r.gamma_e_z = opt(bl, sz(&st.ge, a.gamma_e));
    r.rate_e_analytic = a.rate_e;
    r.rate_e_empirical = opt(bl && rates_ok, re_e);
    r.rate_e_stderr = opt(bl && rates_ok, st.re.stderr);
    r.rate_e_z = opt(bl && fading && gauss, sz(&st.re, a.rate_e));
    r.rsec_analytic = a.rsec;
    r.rsec_empirical = opt(bl && rates_ok, sec_signed.max(0.0));
    r.rsec_stderr = opt(bl && rates_ok, st.dsec.stderr);
    r.rsec_signed_analytic = a.rsec_signed;
    r.rsec_signed_empirical = opt(bl && rates_ok, sec_signed);
    r.rsec_z = opt(
        bl && rates_ok,
        z_score(sec_signed, a.rsec_signed, st.dsec.stderr),
    );
}

/// The joint Eve's SINR, rate and secrecy-rate fields.
pub(super) fn fill_joint(r: &mut SlotResult, p: &Parts, ctx: &SlotContext, it: &[ItemOut]) {
    let (st, a, jt, jz) = (p.st, p.a, p.jt, p.jz);
    let (gj_a, rj_a) = joint_analytic(ctx);
    let sec_j_signed = 0.5 * (p.rb_e - st.rj.mean);
    let sec_ja_signed = rj_a.map(|r| 0.5 * (a.rate_b - r));
    let (w_sum, c_sum): (f64, f64) = it
        .iter()
        .map(|o| (o.joint.weight, o.joint.cond_rate_sum))
        .fold((0.0, 0.0), |a, b| (a.0 + b.0, a.1 + b.1));
    // Her SINR estimate (M-1)/S - 1 needs blocks of >= 3 symbols (finite
    // variance); with coherence blocks of 1 or 2 symbols a batch has none, and
    // nothing is reported (never a 0 with a 0 standard error).
    let gz = jz && it.iter().all(|o| o.joint.sinr_weight > 0.0);
    r.gamma_j_analytic = gj_a.filter(|_| jt);
    r.gamma_j_empirical = opt(gz, st.gj.mean);
    r.gamma_j_stderr = opt(gz, st.gj.stderr);
    r.gamma_j_z = gj_a.filter(|_| gz).map(|g| sz(&st.gj, g));
    r.rate_j_analytic = rj_a.filter(|_| jt);
    r.rate_j_empirical = opt(jz, st.rj.mean);
    r.rate_j_stderr = opt(jz, st.rj.stderr);
    r.rate_j_z = rj_a.filter(|_| jz).map(|g| sz(&st.rj, g));
    r.rate_j_conditional = opt(jt, ratio(c_sum, w_sum));
    r.rsec_joint_analytic = sec_ja_signed.filter(|_| jt).map(|v| v.max(0.0));
    r.rsec_joint_empirical = opt(jz, sec_j_signed.max(0.0));
    r.rsec_joint_stderr = opt(jz, st.dsec_j.stderr);
    r.rsec_joint_signed_analytic = sec_ja_signed.filter(|_| jt);
    r.rsec_joint_signed_empirical = opt(jz, sec_j_signed);
    r.rsec_joint_z = sec_ja_signed
        .filter(|_| jz)
        .map(|v| z_score(sec_j_signed, v, st.dsec_j.stderr));
}

/// The secrecy-outage fields (under fading only).
pub(super) fn fill_outage(r: &mut SlotResult, p: &Parts, ctx: &SlotContext, cfg: &SimConfig) {
    let (st, fading) = (p.st, p.fading);
    r.secrecy_outage_analytic = ctx.rule.map(|rule| {
        slot_outage_analytic(rule, ctx.link, cfg.impairments.an_residual, ctx.target_rate)
    });
    r.secrecy_outage_empirical = opt(fading, st.outage.mean);
    r.secrecy_outage_stderr = opt(fading, st.outage.stderr);
}
