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
    put_f64_attr(&mc, "asr_signed_analytic", r.asr_signed_analytic)?;
    put_opt_attr(&mc, "asr_signed_empirical", r.asr_signed_empirical)?;
    put_opt_attr(&mc, "asr_z", r.asr_z)?;
    put_opt_attr(&mc, "asr_joint_eve_analytic", r.asr_joint_eve_analytic)?;
    put_opt_attr(&mc, "asr_joint_eve_empirical", r.asr_joint_eve_empirical)?;
    put_opt_attr(&mc, "asr_joint_eve_stderr", r.asr_joint_eve_stderr)?;
    put_opt_attr(
        &mc,
        "asr_joint_eve_signed_analytic",
        r.asr_joint_eve_signed_analytic,
    )?;
    put_opt_attr(
        &mc,
        "asr_joint_eve_signed_empirical",
        r.asr_joint_eve_signed_empirical,
    )?;
    put_opt_attr(&mc, "asr_joint_eve_z", r.asr_joint_eve_z)?;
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
    type Field = (&'static str, fn(&SlotResult) -> Option<f64>, &'static str);
    let fields: [Field; 55] = [
        (
            "silent_bob",
            |s| Some(f64::from(u8::from(s.silent_bob))),
            "1",
        ),
        (
            "silent_eve",
            |s| Some(f64::from(u8::from(s.silent_eve))),
            "1",
        ),
        (
            "rsec_signed_analytic",
            |s| Some(s.rsec_signed_analytic),
            "bit/s/Hz",
        ),
        (
            "rsec_signed_empirical",
            |s| s.rsec_signed_empirical,
            "bit/s/Hz",
        ),
        (
            "rsec_joint_signed_analytic",
            |s| s.rsec_joint_signed_analytic,
            "bit/s/Hz",
        ),
        (
            "rsec_joint_signed_empirical",
            |s| s.rsec_joint_signed_empirical,
            "bit/s/Hz",
        ),
        ("gamma_b_analytic", |s| Some(s.gamma_b_analytic), "1"),
        ("gamma_b_empirical", |s| Some(s.gamma_b_empirical), "1"),
        ("gamma_b_stderr", |s| Some(s.gamma_b_stderr), "1"),
        ("gamma_b_z", |s| Some(s.gamma_b_z), "1"),
        ("rate_b_analytic", |s| Some(s.rate_b_analytic), "bit/s/Hz"),
        ("rate_b_empirical", |s| Some(s.rate_b_empirical), "bit/s/Hz"),
        ("rate_b_stderr", |s| Some(s.rate_b_stderr), "bit/s/Hz"),
        ("gamma_e_analytic", |s| Some(s.gamma_e_analytic), "1"),
        ("gamma_e_empirical", |s| s.gamma_e_empirical, "1"),
        ("gamma_e_stderr", |s| s.gamma_e_stderr, "1"),
        ("gamma_e_z", |s| s.gamma_e_z, "1"),
        ("rate_e_analytic", |s| Some(s.rate_e_analytic), "bit/s/Hz"),
        ("rate_e_empirical", |s| s.rate_e_empirical, "bit/s/Hz"),
        ("rate_e_stderr", |s| s.rate_e_stderr, "bit/s/Hz"),
        ("rsec_analytic", |s| Some(s.rsec_analytic), "bit/s/Hz"),
        ("rsec_empirical", |s| s.rsec_empirical, "bit/s/Hz"),
        ("rsec_stderr", |s| s.rsec_stderr, "bit/s/Hz"),
        ("rsec_z", |s| s.rsec_z, "1"),
        ("gamma_joint_analytic", |s| s.gamma_j_analytic, "1"),
        ("gamma_joint_empirical", |s| s.gamma_j_empirical, "1"),
        ("gamma_joint_stderr", |s| s.gamma_j_stderr, "1"),
        ("gamma_joint_z", |s| s.gamma_j_z, "1"),
        ("rate_joint_analytic", |s| s.rate_j_analytic, "bit/s/Hz"),
        ("rate_joint_empirical", |s| s.rate_j_empirical, "bit/s/Hz"),
        ("rate_joint_stderr", |s| s.rate_j_stderr, "bit/s/Hz"),
        ("rate_joint_z", |s| s.rate_j_z, "1"),
        ("rsec_joint_analytic", |s| s.rsec_joint_analytic, "bit/s/Hz"),
        (
            "rsec_joint_empirical",
            |s| s.rsec_joint_empirical,
            "bit/s/Hz",
        ),
        ("rsec_joint_stderr", |s| s.rsec_joint_stderr, "bit/s/Hz"),
        ("rsec_joint_z", |s| s.rsec_joint_z, "1"),
        ("ber_b_theory", |s| s.ber_b_theory, "1"),
        ("ber_b_empirical", |s| s.ber_b_empirical, "1"),
        ("ber_b_stderr", |s| s.ber_b_stderr, "1"),
        ("ber_b_z", |s| s.ber_b_z, "1"),
        ("ber_e_theory", |s| s.ber_e_theory, "1"),
        ("ber_e_empirical", |s| s.ber_e_empirical, "1"),
        ("ber_e_stderr", |s| s.ber_e_stderr, "1"),
        ("ber_e_z", |s| s.ber_e_z, "1"),
        ("ber_joint_theory", |s| s.ber_j_theory, "1"),
        ("ber_joint_empirical", |s| s.ber_j_empirical, "1"),
        ("ber_joint_stderr", |s| s.ber_j_stderr, "1"),
        ("ber_joint_z", |s| s.ber_j_z, "1"),
        ("mi_b", |s| s.mi_b, "bit/symbol"),
        ("mi_e", |s| s.mi_e, "bit/symbol"),
        ("mi_joint", |s| s.mi_j, "bit/symbol"),
        ("rsec_mi", |s| s.rsec_mi, "bit/s/Hz"),
        ("rsec_mi_joint", |s| s.rsec_mi_joint, "bit/s/Hz"),
        ("symbols", |s| Some(s.symbols as f64), "symbols"),
        (
            "rate_joint_conditional",
            |s| s.rate_j_conditional,
            "bit/s/Hz",
        ),
    ];
    for (name, get, units) in fields {
        put_opt(&mc, name, &r.per_slot, get, units)?;
    }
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
