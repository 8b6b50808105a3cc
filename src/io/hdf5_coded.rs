//! Coded-packet results in HDF5 (docs/hdf5-layout.md, "Coded packets";
//! docs/coded-sim.md): `/schemes/<NAME>/coded` with the run's coded settings
//! and the scheme's means as attributes, per-slot datasets over every slot,
//! and `coded/sending` with the datasets defined only where a packet was sent.

use super::hdf5_file::{
    flush_dataset, group, h5err, put_f64_attr, put_f64_dataset, put_str_attr, put_str_dataset,
    put_u64_attr,
};
use crate::error::{Error, Result};
use crate::model::fbl::FblTargets;
use crate::scenario::coding::CodedConfig;
use crate::sim::coded::{CodedReport, CodedSlot, StopReason};
use crate::sim::fbl::FblWorld;
use hdf5::Group;

/// Name of the coded group under `/schemes/<NAME>`.
pub(crate) const CODED_GROUP: &str = "coded";

/// A stop reason as written (`errors`, `packets`, `silent`).
pub(crate) fn stop_name(s: StopReason) -> &'static str {
    match s {
        StopReason::Errors => "errors",
        StopReason::Packets => "packets",
        StopReason::Silent => "silent",
    }
}

/// Write a 1-D u64 dataset (fletcher32) with a `units` attribute.
pub(crate) fn put_u64_dataset(g: &Group, name: &str, data: &[u64], units: &str) -> Result<()> {
    let ds = g
        .new_dataset_builder()
        .fletcher32()
        .with_data(data)
        .create(name)
        .map_err(h5err(name))?;
    put_str_attr(&ds, "units", units)?;
    flush_dataset(&ds, name)
}

/// What one scheme's coded group holds besides its report.
pub(crate) struct CodedOutput<'a> {
    pub config: &'a CodedConfig,
    pub targets: &'a FblTargets,
    pub seed: u64,
    /// The scheme's stream (its coded packets draw from `coded_stream(stream)`).
    pub stream: u64,
    /// The smallest backoff meeting eps (outer None: not searched; inner: none on the grid).
    pub backoff_meeting_epsilon: Option<Option<f64>>,
    /// The short-packet simulated world of the same schedule (its per-slot predictions).
    pub fbl: Option<&'a FblWorld>,
}

/// The coded settings and the run's identity as attributes of `g`.
fn put_settings(g: &Group, o: &CodedOutput) -> Result<()> {
    let c = o.config;
    put_str_attr(g, "code", "nr-ldpc")?;
    put_u64_attr(g, "seed", o.seed)?;
    put_u64_attr(g, "stream", o.stream)?;
    put_str_attr(g, "uavsec_version", env!("CARGO_PKG_VERSION"))?;
    put_u64_attr(g, "blocklength", o.targets.blocklength as u64)?;
    put_f64_attr(g, "epsilon", o.targets.epsilon)?;
    put_f64_attr(g, "delta", o.targets.delta)?;
    put_f64_attr(g, "backoff_db", c.backoff_db)?;
    put_u64_attr(g, "max_block_errors", c.max_block_errors)?;
    put_u64_attr(g, "max_packets", c.max_packets)?;
    put_u64_attr(g, "max_iterations", u64::from(c.max_iterations))?;
    put_u64_attr(g, "batch_packets", crate::sim::coded::BATCH_PACKETS)?;
    if let Some(q) = c.qm {
        put_u64_attr(g, "forced_qm", u64::from(q))?;
    }
    put_str_attr(g, "interval", "wilson-95")
}

/// The scheme's means as attributes of `g` (a mean over no sending slot is absent).
fn put_means(g: &Group, r: &CodedReport, o: &CodedOutput) -> Result<()> {
    put_f64_attr(g, "ast_coded", r.ast_coded)?;
    put_f64_attr(g, "ast", r.ast_fbl)?;
    for (name, x) in [
        ("bler_bob", r.bler_bob),
        ("ber_bob", r.ber_bob),
        ("ber_eve", r.ber_eve),
        ("bler_eve", r.bler_eve),
        ("ber_joint_eve", r.ber_joint_eve),
    ] {
        if let Some(x) = x {
            put_f64_attr(g, name, x)?;
        }
    }
    put_u64_attr(g, "silent_slots", r.silent_slots as u64)?;
    put_u64_attr(g, "packets", r.packets)?;
    put_f64_attr(g, "seconds", r.seconds)?;
    let mix: Vec<String> = r.mcs_mix.iter().map(|(i, n)| format!("{i}:{n}")).collect();
    put_str_attr(g, "mcs_mix", &mix.join(" "))?;
    match o.backoff_meeting_epsilon {
        None => Ok(()),
        Some(Some(b)) => put_f64_attr(g, "backoff_meeting_epsilon_db", b),
        Some(None) => put_str_attr(
            g,
            "backoff_meeting_epsilon_db",
            "none on the grid up to 30 dB",
        ),
    }
}

/// Datasets over every slot (silent slots hold their defined values: 0 bits,
/// 0 packets, throughput 0).
fn put_all_slots(g: &Group, s: &[CodedSlot], o: &CodedOutput) -> Result<()> {
    let f = |h: &dyn Fn(&CodedSlot) -> f64| s.iter().map(h).collect::<Vec<f64>>();
    let u = |h: &dyn Fn(&CodedSlot) -> u64| s.iter().map(h).collect::<Vec<u64>>();
    put_f64_dataset(
        g,
        "rate_codeword",
        &f(&|x| x.rate_codeword),
        "bit/channel use",
    )?;
    put_f64_dataset(
        g,
        "rate_redundancy",
        &f(&|x| x.rate_redundancy),
        "bit/channel use",
    )?;
    put_f64_dataset(g, "throughput", &f(&|x| x.throughput), "bit/s/Hz")?;
    put_f64_dataset(g, "throughput_fbl", &f(&|x| x.throughput_fbl), "bit/s/Hz")?;
    put_u64_dataset(g, "sends", &u(&|x| u64::from(x.mcs_index.is_some())), "1")?;
    put_u64_dataset(g, "info_bits", &u(&|x| x.info_bits), "bit")?;
    put_u64_dataset(g, "random_bits", &u(&|x| x.random_bits), "bit")?;
    put_u64_dataset(g, "secret_bits", &u(&|x| x.secret_bits), "bit")?;
    put_u64_dataset(g, "coded_bits", &u(&|x| x.coded_bits), "bit")?;
    put_u64_dataset(g, "packets", &u(&|x| x.packets), "packets")?;
    put_u64_dataset(g, "bob_block_errors", &u(&|x| x.bob_block_errors), "1")?;
    let stops: Vec<&str> = s.iter().map(|x| stop_name(x.stop)).collect();
    put_str_dataset(g, "stop", &stops)?;
    if let Some(w) = o.fbl {
        if w.slots.len() != s.len() {
            return Err(Error::internal(format!(
                "coded output: {} short-packet slots for {} coded slots",
                w.slots.len(),
                s.len()
            )));
        }
        let b: Vec<f64> = w.slots.iter().map(|x| x.slot.block_error).collect();
        let l: Vec<f64> = w.slots.iter().map(|x| x.slot.leakage).collect();
        put_f64_dataset(g, "fbl_block_error", &b, "1")?;
        put_f64_dataset(g, "fbl_leakage", &l, "1")?;
        let lj: Option<Vec<f64>> = w.slots.iter().map(|x| x.leakage_joint).collect();
        if let Some(lj) = lj {
            put_f64_dataset(g, "fbl_leakage_joint_eve", &lj, "1")?;
        }
    }
    Ok(())
}

/// Datasets over the sending slots only (`slot` indexes the schedule); an Eve
/// not simulated has no dataset.
fn put_sending(g: &Group, s: &[CodedSlot]) -> Result<()> {
    let idx: Vec<usize> = (0..s.len()).filter(|&k| s[k].mcs_index.is_some()).collect();
    let sg = group(g, "sending")?;
    put_u64_dataset(
        &sg,
        "slot",
        &idx.iter().map(|&k| k as u64).collect::<Vec<_>>(),
        "1",
    )?;
    let u = |h: &dyn Fn(&CodedSlot) -> Option<u8>| -> Vec<u64> {
        idx.iter().map(|&k| h(&s[k]).map_or(0, u64::from)).collect()
    };
    put_u64_dataset(&sg, "mcs_index", &u(&|x| x.mcs_index), "1")?;
    put_u64_dataset(&sg, "qm", &u(&|x| x.qm), "bit/symbol")?;
    let opt = |name: &str, h: &dyn Fn(&CodedSlot) -> Option<f64>, units: &str| -> Result<()> {
        let v: Option<Vec<f64>> = idx.iter().map(|&k| h(&s[k])).collect();
        match v {
            Some(v) => put_f64_dataset(&sg, name, &v, units),
            None if idx.iter().all(|&k| h(&s[k]).is_none()) => Ok(()),
            None => Err(Error::internal(format!(
                "coded output: {name} missing in some sending slots"
            ))),
        }
    };
    opt("code_rate_x1024", &|x| x.code_rate_x1024, "1/1024")?;
    opt("bler_bob", &|x| x.bler_bob, "1")?;
    opt("bler_bob_lo", &|x| x.bler_bob_ci95.map(|c| c[0]), "1")?;
    opt("bler_bob_hi", &|x| x.bler_bob_ci95.map(|c| c[1]), "1")?;
    opt("ber_bob", &|x| x.ber_bob, "1")?;
    opt("mean_iterations_bob", &|x| x.mean_iterations_bob, "1")?;
    opt("ber_eve", &|x| x.ber_eve, "1")?;
    opt("bler_eve", &|x| x.bler_eve, "1")?;
    opt("ber_joint_eve", &|x| x.ber_joint_eve, "1")?;
    opt("bler_joint_eve", &|x| x.bler_joint_eve, "1")
}

/// `<scheme group>/coded`: settings, means, per-slot datasets (docs/hdf5-layout.md).
pub(crate) fn write_coded(scheme: &Group, r: &CodedReport, o: &CodedOutput) -> Result<()> {
    let g = group(scheme, CODED_GROUP)?;
    put_settings(&g, o)?;
    put_means(&g, r, o)?;
    put_all_slots(&g, &r.per_slot, o)?;
    put_sending(&g, &r.per_slot)
}
