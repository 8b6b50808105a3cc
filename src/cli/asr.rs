//! `uavsec asr`: the ASR of the ANERA point.

use super::args::AsrArgs;
use super::print_json;
use crate::error::Result;
use crate::model::{Schedule, baseline_trajectory};
use serde_json::json;

/// Run `asr`.
pub fn run(a: &AsrArgs) -> Result<i32> {
    let scenario = a.scenario.scenario()?;
    let sys = scenario.system()?;
    let traj = baseline_trajectory(&sys);
    let s = Schedule::constant(&traj, sys.budget.pa_bar, sys.budget.pb_bar, sys.alpha_bar);
    let rates = s.secrecy_rates(&sys);
    let asr = s.asr(&sys);
    if a.json {
        let mut v = json!({ "scheme": "ANERA", "asr": asr, "duration_s": sys.duration, "slots": sys.slots });
        if a.per_slot {
            v["per_slot"] = json!(rates);
        }
        print_json(&v)?;
    } else {
        println!(
            "scheme  ASR (bit/s/Hz)   T = {} s, N = {}",
            sys.duration, sys.slots
        );
        println!("ANERA   {asr:.6}");
        if a.per_slot {
            println!("\nslot      x (m)      y (m)   R_sec (bit/s/Hz)");
            for (n, r) in rates.iter().enumerate() {
                println!("{n:>4} {:>10.3} {:>10.3} {r:>18.6}", s.x[n], s.y[n]);
            }
        }
    }
    Ok(0)
}
