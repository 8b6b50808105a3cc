//! `uavsec asr`: the ASR of the ANERA point.

use super::args::AsrArgs;
use super::{emit, print_json};
use crate::error::Result;
use crate::io::finite::ensure_finite_value;
use crate::model::{Schedule, baseline_trajectory};
use serde_json::json;
use std::fmt::Write;

/// Run `asr`.
pub fn run(a: &AsrArgs) -> Result<i32> {
    let scenario = a.scenario.scenario()?;
    let sys = scenario.system()?;
    let traj = baseline_trajectory(&sys);
    let s = Schedule::average_powers_on(&sys, &traj)?;
    let rates = s.secrecy_rates(&sys);
    let asr = s.asr(&sys);
    ensure_finite_value("ANERA ASR", &(asr, &rates))?;
    if a.json {
        let mut v = json!({ "scheme": "ANERA", "asr": asr, "duration_s": sys.duration, "slots": sys.slots });
        if a.per_slot {
            v["per_slot"] = json!(rates);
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
