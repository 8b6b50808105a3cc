//! Short-packet results (docs/fbl.md) in JSON and HDF5: the design world of
//! a schedule (`/schemes/<NAME>/fbl`) and the simulated world
//! (`/schemes/<NAME>/montecarlo/fbl`), written through the common helpers.

use super::hdf5_file::{group, put_f64_attr, put_f64_dataset, put_str_attr, put_u64_attr};
use crate::error::Result;
use crate::model::fbl::FblTargets;
use crate::model::fbl_schedule::{FblSlot, FblSummary};
use crate::sim::fbl::FblWorld;
use hdf5::Group;
use serde_json::{Value, json};

/// The targets as JSON (`fbl` of every output).
pub(crate) fn targets_json(t: &FblTargets) -> Value {
    json!({ "blocklength": t.blocklength as u64, "epsilon": t.epsilon, "delta": t.delta })
}

/// A summary's keys (`ast`, `ail`, `bler_bob`, `silent_slots`) into `v`, with `prefix`.
pub(crate) fn put_summary_json(v: &mut Value, prefix: &str, s: &FblSummary) {
    v[format!("{prefix}ast")] = json!(s.ast);
    v[format!("{prefix}ail")] = json!(s.ail);
    v[format!("{prefix}bler_bob")] = json!(s.bler_bob);
    v[format!("{prefix}silent_slots")] = json!(s.silent_slots);
}

/// The per-slot arrays of `slots` as JSON.
pub(crate) fn slots_json(slots: &[FblSlot]) -> Value {
    let col = |f: &dyn Fn(&FblSlot) -> f64| slots.iter().map(f).collect::<Vec<f64>>();
    json!({
        "rate_codeword": col(&|s| s.rates.codeword),
        "rate_redundancy": col(&|s| s.rates.redundancy),
        "rate_secrecy": col(&|s| s.rates.secrecy),
        "sends": slots.iter().map(|s| s.rates.sends()).collect::<Vec<bool>>(),
        "block_error": col(&|s| s.block_error),
        "leakage": col(&|s| s.leakage),
        "throughput": col(&|s| s.throughput()),
    })
}

/// The simulated world's keys of one scheme into `v` (`ast_ideal` etc.: the
/// design world; `ast`, `ail`, `bler_bob`, `ail_joint_eve` with standard errors).
pub(crate) fn put_world_json(v: &mut Value, w: &FblWorld, per_slot: bool) {
    put_summary_json(v, "", &w.summary);
    v["ast_ideal"] = json!(w.design.ast);
    v["ast_stderr"] = json!(w.ast_stderr);
    v["ail_stderr"] = json!(w.ail_stderr);
    v["bler_bob_stderr"] = json!(w.bler_bob_stderr);
    v["ail_joint_eve"] = json!(w.ail_joint);
    v["ail_joint_eve_stderr"] = json!(w.ail_joint_stderr);
    v["fbl_method"] = json!(w.method.label());
    if per_slot {
        let slots: Vec<FblSlot> = w.slots.iter().map(|s| s.slot).collect();
        let mut p = slots_json(&slots);
        p["leakage_joint_eve"] = json!(w.slots.iter().map(|s| s.leakage_joint).collect::<Vec<_>>());
        p["block_error_stderr"] = json!(
            w.slots
                .iter()
                .map(|s| s.block_error_stderr)
                .collect::<Vec<_>>()
        );
        p["leakage_stderr"] = json!(w.slots.iter().map(|s| s.leakage_stderr).collect::<Vec<_>>());
        v["fbl_per_slot"] = p;
    }
}

/// The targets and a summary as attributes of `g` (absent means: no slot sends).
fn put_summary_attrs(g: &Group, t: &FblTargets, s: &FblSummary) -> Result<()> {
    put_u64_attr(g, "blocklength", t.blocklength as u64)?;
    put_f64_attr(g, "epsilon", t.epsilon)?;
    put_f64_attr(g, "delta", t.delta)?;
    put_f64_attr(g, "ast", s.ast)?;
    if let Some(x) = s.ail {
        put_f64_attr(g, "ail", x)?;
    }
    if let Some(x) = s.bler_bob {
        put_f64_attr(g, "bler_bob", x)?;
    }
    put_u64_attr(g, "silent_slots", s.silent_slots as u64)?;
    put_str_attr(g, "ast_units", "bit/s/Hz")
}

/// The per-slot datasets of `slots` into `g`.
fn put_slot_datasets(g: &Group, slots: &[FblSlot]) -> Result<()> {
    let col = |f: &dyn Fn(&FblSlot) -> f64| slots.iter().map(f).collect::<Vec<f64>>();
    put_f64_dataset(
        g,
        "rate_codeword",
        &col(&|s| s.rates.codeword),
        "bit/channel use",
    )?;
    put_f64_dataset(
        g,
        "rate_redundancy",
        &col(&|s| s.rates.redundancy),
        "bit/channel use",
    )?;
    put_f64_dataset(
        g,
        "rate_secrecy",
        &col(&|s| s.rates.secrecy),
        "bit/channel use",
    )?;
    put_f64_dataset(g, "block_error", &col(&|s| s.block_error), "1")?;
    put_f64_dataset(g, "leakage", &col(&|s| s.leakage), "1")?;
    put_f64_dataset(g, "throughput", &col(&|s| s.throughput()), "bit/s/Hz")
}

/// `<root>/<name>/fbl` (the scheme's group already written): the design world.
pub(crate) fn write_design_under(
    root: &Group,
    name: &str,
    t: &FblTargets,
    slots: &[FblSlot],
    s: &FblSummary,
) -> Result<()> {
    let g = root
        .group(name)
        .map_err(|e| crate::error::Error::internal(format!("HDF5 {name}: {e}")))?;
    write_design(&g, t, slots, s)
}

/// `<g>/fbl`: the design world of a schedule (rates from its designed SINRs).
pub(crate) fn write_design(
    g: &Group,
    t: &FblTargets,
    slots: &[FblSlot],
    s: &FblSummary,
) -> Result<()> {
    let f = group(g, "fbl")?;
    put_summary_attrs(&f, t, s)?;
    put_str_attr(
        &f,
        "world",
        "design: LoS, the designed Eve; rates (F3) from the designed SINRs, error and leakage (F4), (F5) at those SINRs",
    )?;
    put_slot_datasets(&f, slots)
}

/// `<mc>/fbl`: the simulated world of a schedule (same rates; docs/fbl.md section 6).
pub(crate) fn write_world(mc: &Group, w: &FblWorld) -> Result<()> {
    let f = group(mc, "fbl")?;
    put_summary_attrs(&f, &w.targets, &w.summary)?;
    put_f64_attr(&f, "ast_ideal", w.design.ast)?;
    put_str_attr(&f, "method", w.method.label())?;
    for (name, v) in [
        ("ast_stderr", w.ast_stderr),
        ("ail_stderr", w.ail_stderr),
        ("bler_bob_stderr", w.bler_bob_stderr),
        ("ail_joint_eve", w.ail_joint),
        ("ail_joint_eve_stderr", w.ail_joint_stderr),
    ] {
        if let Some(x) = v {
            put_f64_attr(&f, name, x)?;
        }
    }
    let slots: Vec<FblSlot> = w.slots.iter().map(|s| s.slot).collect();
    put_slot_datasets(&f, &slots)?;
    let opt = |f: &dyn Fn(&crate::sim::fbl::FblWorldSlot) -> Option<f64>| {
        w.slots.iter().map(f).collect::<Option<Vec<f64>>>()
    };
    for (name, v) in [
        ("leakage_joint_eve", opt(&|s| s.leakage_joint)),
        ("block_error_stderr", opt(&|s| s.block_error_stderr)),
        ("leakage_stderr", opt(&|s| s.leakage_stderr)),
        ("leakage_joint_eve_stderr", opt(&|s| s.leakage_joint_stderr)),
    ] {
        if let Some(v) = v {
            put_f64_dataset(&f, name, &v, "1")?;
        }
    }
    Ok(())
}
