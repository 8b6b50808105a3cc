//! Monte-Carlo results in HDF5: `/schemes/<NAME>/montecarlo` per scheme and
//! `/joint_eve_vs_eta` (the joint Eve's secrecy loss against eta).

use super::hdf5_file::{
    group, put_f64_array, put_f64_attr, put_f64_dataset, put_str_attr, put_str_dataset,
    put_u64_attr,
};
use crate::error::Result;
use crate::scenario::Impairments;
use crate::sim::SimReport;
use crate::sim::metrics::{report_columns, slot_columns};
use crate::sim::precision::Precision;
use crate::study::JointEveCurve;
use hdf5::Group;

/// Write a per-slot column if every slot has it (no NaN is ever written).
fn put_column(g: &Group, name: &str, v: Option<Vec<f64>>, units: &str) -> Result<()> {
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

/// The simulated world's impairments (issue 10) as attributes of `mc`.
fn write_impairments(mc: &Group, imp: &Impairments) -> Result<()> {
    put_f64_attr(mc, "an_residual", imp.an_residual)?;
    if let Some([x, y]) = imp.eve_true_xy_m {
        put_f64_attr(mc, "eve_true_x_m", x)?;
        put_f64_attr(mc, "eve_true_y_m", y)?;
    }
    put_f64_attr(mc, "eve_uncertainty_m", imp.eve_uncertainty_m)?;
    // The fading law's parameters only under fading (e.g. rician_k and
    // rician_k_db, or nakagami_m): absent = pure LoS.
    for (name, v) in imp.fading.law().attributes() {
        put_f64_attr(mc, name, v)?;
    }
    if let Some(t) = imp.target_rate {
        put_f64_attr(mc, "target_rate", t)?;
    }
    put_u64_attr(mc, "eve_at_worst_point", u64::from(imp.eve_at_worst_point))?;
    let what = if imp.is_ideal() {
        "none: the simulated world is the paper's".to_string()
    } else {
        imp.describe()
    };
    put_str_attr(mc, "impairments", &what)?;
    put_str_attr(mc, "design_note", DESIGN_NOTE)
}

/// Said in every output: the impairments change the simulation, not the design.
pub(crate) const DESIGN_NOTE: &str = "the solver designs on the paper's ideal model (pure LoS without small-scale fading, perfect AN cancellation, Eve at geometry.eve_xy_m); the impairments change only what is simulated and evaluated: asr_ideal is the design's promise, asr_analytic and the estimates are in the simulated world";

/// The precision-target summary as `precision_*` attributes of `mc`
/// (docs/statistics.md "A precision target"; the estimates are the main sample's).
fn write_precision(mc: &Group, p: &Precision) -> Result<()> {
    put_f64_attr(mc, "precision_target_stderr", p.target_stderr)?;
    put_u64_attr(mc, "precision_max_trials", p.max_trials)?;
    put_u64_attr(mc, "precision_rounds", u64::from(p.rounds))?;
    put_u64_attr(mc, "precision_pilot_trials", p.pilot_trials)?;
    put_f64_attr(mc, "precision_pilot_stderr", p.pilot_stderr)?;
    put_f64_attr(mc, "precision_pilot_dof", p.pilot_dof)?;
    put_u64_attr(mc, "precision_main_trials", p.main_trials)?;
    put_u64_attr(mc, "precision_symbols", p.symbols)?;
    put_f64_attr(mc, "precision_stderr", p.stderr)?;
    put_u64_attr(mc, "precision_capped", u64::from(p.capped))?;
    put_u64_attr(mc, "precision_reached", u64::from(p.reached))?;
    put_str_attr(mc, "precision_verdict", &p.verdict())?;
    put_str_attr(
        mc,
        "precision_rule",
        "two-stage: a pilot (batches [0, B)) sizes a fresh main sample (batches [B, 2B)); the estimates, stderrs and intervals are the main sample's",
    )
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
    put_str_attr(&mc, "modulation", r.config.modulation.cli_name())?;
    put_str_attr(&mc, "eve", r.config.eve.cli_name())?;
    put_f64_attr(&mc, "g2g_mean_gain", r.g2g_mean_gain)?;
    write_impairments(&mc, &r.config.impairments)?;
    for (name, unit, v) in report_columns(r) {
        match (unit, v) {
            ("symbols", Some(v)) => put_u64_attr(&mc, name, v as u64)?,
            (_, v) => put_opt_attr(&mc, name, v)?,
        }
    }
    put_f64_attr(&mc, "ns_per_symbol", r.ns_per_symbol)?;
    if let Some(p) = &r.precision {
        write_precision(&mc, p)?;
    }
    put_str_attr(
        &mc,
        "stderr_method",
        "batch means over the per-slot batches",
    )?;
    // One dataset per column of the metric table and of the monitors.
    let Some(first) = r.per_slot.first() else {
        return Ok(());
    };
    let rows: Vec<_> = r.per_slot.iter().map(slot_columns).collect();
    for (c, (name, units, _, _)) in slot_columns(first).iter().enumerate() {
        let v: Option<Vec<f64>> = rows
            .iter()
            .map(|row| row.get(c).and_then(|x| x.3))
            .collect();
        put_column(&mc, name, v, units)?;
    }
    if let Some(e) = &r.eves {
        super::eves_file::write_eves(&mc, e)?;
    }
    Ok(())
}

/// Write `/joint_eve_vs_eta`.
pub(crate) fn write_joint_eve_curve(f: &hdf5::File, c: &JointEveCurve) -> Result<()> {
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
