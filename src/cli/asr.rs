//! `uavsec asr`: the ASR of the ANERA point.

use super::args::AsrArgs;
use super::{emit, print_json};
use crate::error::Result;
use crate::io::fbl_output::{put_summary_json, slots_json, targets_json};
use crate::io::finite::ensure_finite_value;
use crate::model::eve::eve_model;
use crate::model::fbl_schedule::{design_slots, summarise};
use crate::model::{Schedule, baseline_trajectory};
use serde_json::json;
use std::fmt::Write;

/// Run `asr`.
pub(super) fn run(a: &AsrArgs) -> Result<i32> {
    let scenario = a.scenario.scenario()?;
    let sys = scenario.system()?;
    let traj = baseline_trajectory(&sys);
    let s = Schedule::average_powers_on(&sys, &traj)?;
    // The paper's Eve, or with geometry.extra_eves_xy_m the worst Eve per slot.
    let eve = eve_model("nominal", &scenario.eve_spec()).expect("a registered Eve model");
    let rates = eve.secrecy_rates(&s, &sys);
    let asr = eve.asr(&s, &sys);
    ensure_finite_value("ANERA ASR", &(asr, &rates))?;
    // Short packets (docs/fbl.md): the design world of the ANERA point.
    let fbl = scenario.fbl.targets().map(|t| {
        let slots = design_slots(&s, &sys, &*eve, &t);
        let summary = summarise(&slots);
        (t, slots, summary)
    });
    if let Some((_, _, m)) = &fbl {
        ensure_finite_value("ANERA AST", &m.ast)?;
    }
    if a.json {
        let mut v = json!({ "scheme": "ANERA", "asr": asr, "duration_s": sys.duration, "slots": sys.slots });
        if a.per_slot {
            v["per_slot"] = json!(rates);
        }
        if let Some((t, slots, m)) = &fbl {
            v["fbl"] = targets_json(t);
            put_summary_json(&mut v, "", m);
            if a.per_slot {
                v["fbl_per_slot"] = slots_json(slots);
            }
        }
        print_json(&v)?;
    } else {
        let mut out = String::new();
        writeln!(
            out,
            "scheme  ASR (bit/s/Hz)   T = {} s, N = {}",
            sys.duration, sys.slots
        )
        .ok();
        writeln!(out, "ANERA   {asr:.6}").ok();
        if let Some((t, _, m)) = &fbl {
            super::solve::fbl_table(&mut out, t, &[("ANERA", asr, m)]);
        }
        if a.per_slot {
            writeln!(out, "\nslot      x (m)      y (m)   R_sec (bit/s/Hz)").ok();
            for (n, r) in rates.iter().enumerate() {
                writeln!(out, "{n:>4} {:>10.3} {:>10.3} {r:>18.6}", s.x[n], s.y[n]).ok();
            }
        }
        emit(&out)?;
    }
    Ok(0)
}
