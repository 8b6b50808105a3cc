//! Monte-Carlo results in HDF5: `/schemes/<NAME>/montecarlo` per scheme and
//! `/joint_eve_vs_eta` (the joint Eve's secrecy loss against eta).

use super::hdf5_file::{
    group, put_f64_array, put_f64_attr, put_f64_dataset, put_str_attr, put_str_dataset,
    put_u64_attr,
};
use crate::error::Result;
use crate::sim::{SimReport, SlotResult};
use hdf5::Group;

/// Write a per-slot quantity if every slot has it (no NaN is ever written).
fn put_opt(
    g: &Group,
    name: &str,
    rows: &[SlotResult],
    f: impl Fn(&SlotResult) -> Option<f64>,
    units: &str,
) -> Result<()> {
    let v: Option<Vec<f64>> = rows.iter().map(&f).collect();
    match v {
        Some(v) if v.iter().all(|x| x.is_finite()) => put_f64_dataset(g, name, &v, units),
        _ => Ok(()),
    }
}

fn put_opt_attr(g: &Group, name: &str, v: Option<f64>) -> Result<()> {
    match v {
        Some(x) if x.is_finite() => put_f64_attr(g, name, x),
        _ => Ok(()),
    }
}

/// Write one scheme's Monte-Carlo report into `<g>/montecarlo`.
pub fn write_report(g: &Group, r: &SimReport) -> Result<()> {
    let mc = group(g, "montecarlo")?;
    put_u64_attr(&mc, "trials", r.config.trials)?;
    put_u64_attr(&mc, "batches", u64::from(r.config.batches))?;
    put_u64_attr(&mc, "seed", r.config.seed)?;
    put_u64_attr(&mc, "stream", r.config.stream)?;
    put_u64_attr(&mc, "coherence_symbols", r.config.coherence_symbols)?;
    put_f64_attr(&mc, "carrier_hz", r.config.carrier_hz)?;
    put_str_attr(&mc, "modulation", &format!("{:?}", r.config.modulation))?;
    put_str_attr(&mc, "eve", &format!("{:?}", r.config.eve))?;
    put_f64_attr(&mc, "g2g_mean_gain", r.g2g_mean_gain)?;
    put_f64_attr(&mc, "asr_analytic", r.asr_analytic)?;
    put_opt_attr(&mc, "asr_empirical", r.asr_empirical)?;
    put_opt_attr(&mc, "asr_empirical_stderr", r.asr_empirical_stderr)?;
    put_opt_attr(&mc, "asr_z", r.asr_z)?;
    put_opt_attr(&mc, "asr_joint_eve_analytic", r.asr_joint_eve_analytic)?;
    put_opt_attr(&mc, "asr_joint_eve_empirical", r.asr_joint_eve_empirical)?;
    put_opt_attr(&mc, "asr_joint_eve_stderr", r.asr_joint_eve_stderr)?;
    put_opt_attr(&mc, "asr_mi", r.asr_mi)?;
    put_opt_attr(&mc, "asr_mi_joint", r.asr_mi_joint)?;
    put_f64_attr(&mc, "max_abs_z", r.max_abs_z)?;
    put_u64_attr(&mc, "symbols", r.symbols)?;
    put_f64_attr(&mc, "ns_per_symbol", r.ns_per_symbol)?;
    put_str_attr(
        &mc,
        "stderr_method",
        "batch means over the per-slot batches",
    )?;
    let rows = &r.per_slot;
    let some = |x: f64| Some(x);
    put_opt(
        &mc,
        "gamma_b_analytic",
        rows,
        |s| some(s.gamma_b_analytic),
        "1",
    )?;
    put_opt(
        &mc,
        "gamma_b_empirical",
        rows,
        |s| some(s.gamma_b_empirical),
        "1",
    )?;
    put_opt(&mc, "gamma_b_stderr", rows, |s| some(s.gamma_b_stderr), "1")?;
    put_opt(&mc, "gamma_b_z", rows, |s| some(s.gamma_b_z), "1")?;
    put_opt(
        &mc,
        "rate_b_analytic",
        rows,
        |s| some(s.rate_b_analytic),
        "bit/s/Hz",
    )?;
    put_opt(
        &mc,
        "rate_b_empirical",
        rows,
        |s| some(s.rate_b_empirical),
        "bit/s/Hz",
    )?;
    put_opt(
        &mc,
        "rate_b_stderr",
        rows,
        |s| some(s.rate_b_stderr),
        "bit/s/Hz",
    )?;
    put_opt(
        &mc,
        "gamma_e_analytic",
        rows,
        |s| some(s.gamma_e_analytic),
        "1",
    )?;
    put_opt(&mc, "gamma_e_empirical", rows, |s| s.gamma_e_empirical, "1")?;
    put_opt(&mc, "gamma_e_stderr", rows, |s| s.gamma_e_stderr, "1")?;
    put_opt(&mc, "gamma_e_z", rows, |s| s.gamma_e_z, "1")?;
    put_opt(
        &mc,
        "rate_e_analytic",
        rows,
        |s| some(s.rate_e_analytic),
        "bit/s/Hz",
    )?;
    put_opt(
        &mc,
        "rate_e_empirical",
        rows,
        |s| s.rate_e_empirical,
        "bit/s/Hz",
    )?;
    put_opt(&mc, "rate_e_stderr", rows, |s| s.rate_e_stderr, "bit/s/Hz")?;
    put_opt(
        &mc,
        "rsec_analytic",
        rows,
        |s| some(s.rsec_analytic),
        "bit/s/Hz",
    )?;
    put_opt(
        &mc,
        "rsec_empirical",
        rows,
        |s| s.rsec_empirical,
        "bit/s/Hz",
    )?;
    put_opt(&mc, "rsec_stderr", rows, |s| s.rsec_stderr, "bit/s/Hz")?;
    put_opt(&mc, "rsec_z", rows, |s| s.rsec_z, "1")?;
    put_opt(
        &mc,
        "gamma_joint_analytic",
        rows,
        |s| s.gamma_j_analytic,
        "1",
    )?;
    put_opt(
        &mc,
        "gamma_joint_empirical",
        rows,
        |s| s.gamma_j_empirical,
        "1",
    )?;
    put_opt(&mc, "gamma_joint_stderr", rows, |s| s.gamma_j_stderr, "1")?;
    put_opt(&mc, "gamma_joint_z", rows, |s| s.gamma_j_z, "1")?;
    put_opt(
        &mc,
        "rate_joint_analytic",
        rows,
        |s| s.rate_j_analytic,
        "bit/s/Hz",
    )?;
    put_opt(
        &mc,
        "rate_joint_empirical",
        rows,
        |s| s.rate_j_empirical,
        "bit/s/Hz",
    )?;
    put_opt(
        &mc,
        "rate_joint_stderr",
        rows,
        |s| s.rate_j_stderr,
        "bit/s/Hz",
    )?;
    put_opt(&mc, "rate_joint_z", rows, |s| s.rate_j_z, "1")?;
    put_opt(
        &mc,
        "rsec_joint_analytic",
        rows,
        |s| s.rsec_joint_analytic,
        "bit/s/Hz",
    )?;
    put_opt(
        &mc,
        "rsec_joint_empirical",
        rows,
        |s| s.rsec_joint_empirical,
        "bit/s/Hz",
    )?;
    put_opt(
        &mc,
        "rsec_joint_stderr",
        rows,
        |s| s.rsec_joint_stderr,
        "bit/s/Hz",
    )?;
    put_opt(&mc, "rsec_joint_z", rows, |s| s.rsec_joint_z, "1")?;
    for (who, th, em, se, z) in [
        (
            "b",
            (|s: &SlotResult| s.ber_b_theory) as fn(&SlotResult) -> Option<f64>,
            (|s: &SlotResult| s.ber_b_empirical) as fn(&SlotResult) -> Option<f64>,
            (|s: &SlotResult| s.ber_b_stderr) as fn(&SlotResult) -> Option<f64>,
            (|s: &SlotResult| s.ber_b_z) as fn(&SlotResult) -> Option<f64>,
        ),
        (
            "e",
            |s: &SlotResult| s.ber_e_theory,
            |s: &SlotResult| s.ber_e_empirical,
            |s: &SlotResult| s.ber_e_stderr,
            |s: &SlotResult| s.ber_e_z,
        ),
        (
            "joint",
            |s: &SlotResult| s.ber_j_theory,
            |s: &SlotResult| s.ber_j_empirical,
            |s: &SlotResult| s.ber_j_stderr,
            |s: &SlotResult| s.ber_j_z,
        ),
    ] {
        put_opt(&mc, &format!("ber_{who}_theory"), rows, th, "1")?;
        put_opt(&mc, &format!("ber_{who}_empirical"), rows, em, "1")?;
        put_opt(&mc, &format!("ber_{who}_stderr"), rows, se, "1")?;
        put_opt(&mc, &format!("ber_{who}_z"), rows, z, "1")?;
    }
    put_opt(&mc, "mi_b", rows, |s| s.mi_b, "bit/symbol")?;
    put_opt(&mc, "mi_e", rows, |s| s.mi_e, "bit/symbol")?;
    put_opt(&mc, "mi_joint", rows, |s| s.mi_j, "bit/symbol")?;
    put_opt(&mc, "rsec_mi", rows, |s| s.rsec_mi, "bit/s/Hz")?;
    put_opt(&mc, "rsec_mi_joint", rows, |s| s.rsec_mi_joint, "bit/s/Hz")?;
    Ok(())
}

/// The joint Eve's analytic secrecy loss (baseline ASR - joint-Eve ASR) on an
/// eta grid, one column per scheme, and the Monte-Carlo loss at the scenario's eta.
pub struct JointEveCurve<'a> {
    pub eta: Vec<f64>,
    pub schemes: Vec<&'a str>,
    /// Row-major [eta][scheme].
    pub loss: Vec<f64>,
    pub eta_mc: f64,
    /// Per scheme: (loss, stderr) from the Monte Carlo, when both Eves were simulated.
    pub loss_mc: Option<Vec<(f64, f64)>>,
}

/// Write `/joint_eve_vs_eta`.
pub fn write_joint_eve_curve(f: &hdf5::File, c: &JointEveCurve) -> Result<()> {
    let g = group(f, "joint_eve_vs_eta")?;
    put_f64_dataset(&g, "eta", &c.eta, "1")?;
    put_str_dataset(&g, "scheme", &c.schemes)?;
    put_f64_array(
        &g,
        "secrecy_loss",
        &c.loss,
        &[c.eta.len(), c.schemes.len()],
        "bit/s/Hz",
        &["eta", "scheme"],
    )?;
    put_str_attr(
        &g,
        "note",
        "analytic ASR against the paper's Eve minus the ergodic ASR against the joint (phase I + II, LMMSE) Eve",
    )?;
    if let Some(mc) = &c.loss_mc {
        put_f64_dataset(&g, "eta_mc", &[c.eta_mc], "1")?;
        let l: Vec<f64> = mc.iter().map(|x| x.0).collect();
        let s: Vec<f64> = mc.iter().map(|x| x.1).collect();
        put_f64_array(
            &g,
            "secrecy_loss_mc",
            &l,
            &[1, mc.len()],
            "bit/s/Hz",
            &["eta_mc", "scheme"],
        )?;
        put_f64_array(
            &g,
            "secrecy_loss_mc_stderr",
            &s,
            &[1, mc.len()],
            "bit/s/Hz",
            &["eta_mc", "scheme"],
        )?;
        put_str_attr(
            &g,
            "stderr_note",
            "sqrt(se_baseline^2 + se_joint^2): conservative, the two estimates share the symbols",
        )?;
    }
    Ok(())
}
