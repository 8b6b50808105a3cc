//! The solver's results in HDF5: one group per scheme under `/schemes`, and
//! reading the schedules back (`simulate --schedule`).

use super::hdf5_file::{
    get_f64_dataset, get_str_attr, group, put_f64_attr, put_f64_dataset, put_str_attr, put_u64_attr,
};
use crate::error::{Error, Result};
use crate::model::{Schedule, System};
use crate::solver::{Scheme, Solution};
use hdf5::{File, Group};
use std::path::Path;

/// Write one scheme's schedule and its analytic per-slot values into `g`.
pub fn write_schedule(g: &Group, sys: &System, scheme: Scheme, s: &Schedule) -> Result<()> {
    let ssys = scheme.system(sys);
    put_str_attr(g, "scheme", scheme.name())?;
    put_f64_attr(g, "asr", s.asr(&ssys))?;
    put_str_attr(g, "asr_units", "bit/s/Hz")?;
    put_f64_attr(g, "pa_bar_w", ssys.budget.pa_bar)?;
    put_f64_attr(g, "pb_bar_w", ssys.budget.pb_bar)?;
    let t: Vec<f64> = (0..s.len()).map(|n| ssys.slot_time(n)).collect();
    put_f64_dataset(g, "t", &t, "s")?;
    put_f64_dataset(g, "x", &s.x, "m")?;
    put_f64_dataset(g, "y", &s.y, "m")?;
    put_f64_dataset(g, "pa", &s.pa, "W")?;
    put_f64_dataset(g, "pb", &s.pb, "W")?;
    put_f64_dataset(g, "alpha", &s.alpha, "1")?;
    let links: Vec<_> = (0..s.len()).map(|n| s.link(&ssys, n)).collect();
    put_f64_dataset(
        g,
        "gamma_b",
        &links.iter().map(|l| l.sinr_bob()).collect::<Vec<_>>(),
        "1",
    )?;
    put_f64_dataset(
        g,
        "gamma_e",
        &links.iter().map(|l| l.sinr_eve()).collect::<Vec<_>>(),
        "1",
    )?;
    put_f64_dataset(g, "rsec", &s.secrecy_rates(&ssys), "bit/s/Hz")
}

/// Write the solve's convergence record into `g` (attributes and `convergence/`).
pub fn write_convergence(g: &Group, sol: &Solution) -> Result<()> {
    put_u64_attr(g, "iterations", sol.iterations as u64)?;
    put_str_attr(g, "stop_reason", &sol.stop.label())?;
    put_f64_attr(g, "seconds", sol.seconds)?;
    put_u64_attr(g, "rejected_steps", sol.stats.rejected_steps as u64)?;
    put_u64_attr(
        g,
        "trajectory_almost_solved",
        sol.stats.almost_solved as u64,
    )?;
    put_u64_attr(
        g,
        "trajectory_failures",
        sol.stats.trajectory_failures as u64,
    )?;
    let conv = group(g, "convergence")?;
    put_f64_dataset(&conv, "asr", &sol.history, "bit/s/Hz")?;
    put_str_attr(&conv, "stop_reason", &sol.stop.label())?;
    put_str_attr(
        &conv,
        "note",
        "true ASR at the start (index 0) and after each BCD iteration",
    )
}

/// Write one scheme's solution into `g`: schedule, analytic per-slot values, convergence.
pub fn write_solution(g: &Group, sys: &System, sol: &Solution) -> Result<()> {
    write_schedule(g, sys, sol.scheme, &sol.schedule)?;
    write_convergence(g, sol)
}

/// Write every solution under `/schemes/<NAME>`.
pub fn write_solutions(f: &File, sys: &System, sols: &[Solution]) -> Result<Group> {
    let root = group(f, "schemes")?;
    for sol in sols {
        let g = group(&root, sol.scheme.name())?;
        write_solution(&g, sys, sol)?;
    }
    Ok(root)
}

/// Read the schedules of an earlier `solve` (or `simulate`) output, in file order of the schemes.
pub fn read_schedules(path: &Path) -> Result<Vec<(Scheme, Schedule)>> {
    let bad = |m: String| Error::input("--schedule", format!("{}: {m}", path.display()));
    let f = File::open(path).map_err(|e| bad(format!("cannot open as HDF5: {e}")))?;
    let root = f
        .group("schemes")
        .map_err(|_| bad("no /schemes group (not a uavsec solve output)".into()))?;
    let mut names = root.member_names().map_err(|e| bad(e.to_string()))?;
    names.sort_by_key(|n| n.parse::<Scheme>().map(|s| s.index()).unwrap_or(u64::MAX));
    let mut out = Vec::new();
    for name in names {
        let g = root.group(&name).map_err(|e| bad(e.to_string()))?;
        let scheme: Scheme = get_str_attr(&g, "scheme")
            .unwrap_or(name.clone())
            .parse()
            .map_err(|_| bad(format!("unknown scheme {name:?}")))?;
        let read = |n: &str| get_f64_dataset(&g, n).map_err(|e| bad(format!("{name}/{n}: {e}")));
        let s = Schedule {
            x: read("x")?,
            y: read("y")?,
            pa: read("pa")?,
            pb: read("pb")?,
            alpha: read("alpha")?,
        };
        if !s.is_finite() {
            return Err(bad(format!("{name}: schedule has non-finite values")));
        }
        out.push((scheme, s));
    }
    if out.is_empty() {
        return Err(bad("no schemes in /schemes".into()));
    }
    Ok(out)
}
