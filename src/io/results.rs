//! The solver's results in HDF5: one group per scheme under `/schemes`, and
//! reading the schedules back (`simulate --schedule`).

use super::hdf5_file::{
    get_str_attr, group, put_f64_attr, put_f64_dataset, put_str_attr, put_u64_attr,
};
use super::scenario_file::parse_scenario;
use crate::error::{Error, Result};
use crate::model::eve::{EveModel, Nominal};
use crate::model::{Schedule, System};
use crate::scenario::{MAX_SLOTS, Scenario};
use crate::solver::{Scheme, Solution};
use hdf5::{File, Group};
use std::path::Path;

/// Write one scheme's schedule and its analytic per-slot values (paper's Eve) into `g`.
pub(crate) fn write_schedule(g: &Group, sys: &System, scheme: Scheme, s: &Schedule) -> Result<()> {
    write_schedule_against(g, sys, scheme, s, &Nominal)
}

/// Write one scheme's schedule and its analytic per-slot values against the
/// Eve model `eve` (named in the attribute `eve_model`) into `g`.
pub(crate) fn write_schedule_against(
    g: &Group,
    sys: &System,
    scheme: Scheme,
    s: &Schedule,
    eve: &dyn EveModel,
) -> Result<()> {
    let ssys = scheme.system(sys);
    put_str_attr(g, "scheme", scheme.name())?;
    put_f64_attr(g, "asr", eve.asr(s, &ssys))?;
    put_str_attr(g, "eve_model", eve.name())?;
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
    let links: Vec<_> = (0..s.len()).map(|n| eve.slot_link(s, &ssys, n)).collect();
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
    put_f64_dataset(g, "rsec", &eve.secrecy_rates(s, &ssys), "bit/s/Hz")
}

/// Write the solve's convergence record into `g` (attributes and `convergence/`).
pub(crate) fn write_convergence(g: &Group, sol: &Solution) -> Result<()> {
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
    put_u64_attr(
        g,
        "trajectory_fallbacks",
        sol.stats.trajectory_fallbacks as u64,
    )?;
    put_u64_attr(g, "power_failures", sol.stats.power_failures as u64)?;
    put_u64_attr(g, "restarts", sol.restarts as u64)?;
    let conv = group(g, "convergence")?;
    put_f64_dataset(&conv, "asr", &sol.history, "bit/s/Hz")?;
    put_str_attr(&conv, "stop_reason", &sol.stop.label())?;
    put_str_attr(
        &conv,
        "note",
        "true ASR at the start (index 0) and after each BCD iteration",
    )
}

/// Write one scheme's solution into `g`: schedule, analytic per-slot values
/// against the scheme's Eve model for uncertainty radius `r` (m), the nominal
/// ASR, the worst-case ASR when `r > 0` (docs/robust-eve.md), convergence.
pub(crate) fn write_solution(g: &Group, sys: &System, sol: &Solution, r: f64) -> Result<()> {
    write_schedule_against(g, sys, sol.scheme, &sol.schedule, &*sol.eve)?;
    put_f64_attr(g, "asr_ideal", sol.asr_ideal)?;
    if r > 0.0 {
        put_f64_attr(g, "eve_uncertainty_m", r)?;
        put_f64_attr(g, "asr_worst_case", sol.asr_worst_case)?;
    }
    write_convergence(g, sol)
}

/// Write every solution under `/schemes/<NAME>` (Eve's uncertainty radius `r`, m).
pub(crate) fn write_solutions(f: &File, sys: &System, sols: &[Solution], r: f64) -> Result<Group> {
    let root = group(f, "schemes")?;
    for sol in sols {
        let g = group(&root, sol.scheme.name())?;
        write_solution(&g, sys, sol, r)?;
    }
    Ok(root)
}

/// The five per-slot datasets of a schedule, in `Schedule` order.
const SCHEDULE_DATASETS: [&str; 5] = ["x", "y", "pa", "pb", "alpha"];

/// Read one per-slot dataset of `group` after checking its shape: 1-D with
/// `1..=MAX_SLOTS` elements (checked before any data is read).
fn read_slot_dataset(
    g: &Group,
    group: &str,
    name: &str,
    bad: &dyn Fn(String) -> Error,
) -> Result<Vec<f64>> {
    let ds = g
        .dataset(name)
        .map_err(|e| bad(format!("no dataset /schemes/{group}/{name}: {e}")))?;
    let shape = ds.shape();
    if shape.len() != 1 {
        return Err(bad(format!(
            "dataset /schemes/{group}/{name} has shape {shape:?}; allowed: 1-D (one value per slot)"
        )));
    }
    if shape[0] == 0 || shape[0] as u64 > MAX_SLOTS {
        return Err(bad(format!(
            "dataset /schemes/{group}/{name} has {} elements; allowed: 1..={MAX_SLOTS} (mobility.slots)",
            shape[0]
        )));
    }
    ds.read_raw::<f64>().map_err(|e| {
        bad(format!(
            "dataset /schemes/{group}/{name} cannot be read as numbers: {e}"
        ))
    })
}

/// The scenario stored in an earlier output (`/scenario` attribute `toml`),
/// None when the file has none.
pub(crate) fn read_stored_scenario(path: &Path) -> Result<Option<Scenario>> {
    let bad = |m: String| Error::input("--schedule", format!("{}: {m}", path.display()));
    let f = File::open(path).map_err(|e| bad(format!("cannot open as HDF5: {e}")))?;
    // Absent in files of other tools; present but unreadable is damage.
    if !f.link_exists("scenario") {
        return Ok(None);
    }
    let g = f.group("scenario").map_err(|e| {
        bad(format!(
            "group /scenario cannot be read (the file is damaged): {e}"
        ))
    })?;
    let text = get_str_attr(&g, "toml")
        .map_err(|_| bad("/scenario has no readable `toml` attribute".into()))?;
    // Files since issue 17 carry the text's digest (absent in older files).
    if let Ok(a) = g.attr("toml_fnv1a64") {
        let stored: u64 = a.read_scalar().map_err(|e| {
            bad(format!(
                "/scenario attribute toml_fnv1a64 cannot be read: {e}"
            ))
        })?;
        if stored != crate::model::stable_hash::fnv1a64(&text) {
            return Err(bad(
                "/scenario attribute toml does not match its checksum toml_fnv1a64 (the file is damaged)"
                    .into(),
            ));
        }
    }
    let origin = format!("{} (/scenario/toml)", path.display());
    parse_scenario(&text, &origin).map(Some)
}

/// Read the schedules of an earlier `solve` (or `simulate`) output, in file
/// order of the schemes; every dataset's shape is checked before it is read,
/// and each schedule is built by [`Schedule::new`] (its error names the field).
pub fn read_schedules(path: &Path) -> Result<Vec<(Scheme, Schedule)>> {
    let bad = |m: String| Error::input("--schedule", format!("{}: {m}", path.display()));
    let f = File::open(path).map_err(|e| bad(format!("cannot open as HDF5: {e}")))?;
    let root = f
        .group("schemes")
        .map_err(|_| bad("no /schemes group (not a uavsec solve output)".into()))?;
    let mut names = root.member_names().map_err(|e| bad(e.to_string()))?;
    if names.len() > Scheme::REGISTERED.len() {
        return Err(bad(format!(
            "/schemes has {} members; allowed: at most {} (one per scheme)",
            names.len(),
            Scheme::REGISTERED.len()
        )));
    }
    names.sort_by_key(|n| n.parse::<Scheme>().map(|s| s.index()).unwrap_or(u64::MAX));
    let mut out: Vec<(Scheme, Schedule)> = Vec::new();
    for name in names {
        let g = root
            .group(&name)
            .map_err(|e| bad(format!("/schemes/{name} is not a group: {e}")))?;
        let scheme: Scheme = get_str_attr(&g, "scheme")
            .unwrap_or(name.clone())
            .parse()
            .map_err(|_| bad(format!("unknown scheme {name:?} in /schemes")))?;
        if out.iter().any(|(k, _)| *k == scheme) {
            return Err(bad(format!("scheme {scheme} appears twice in /schemes")));
        }
        let mut v = Vec::with_capacity(SCHEDULE_DATASETS.len());
        for d in SCHEDULE_DATASETS {
            v.push(read_slot_dataset(&g, &name, d, &bad)?);
        }
        let [x, y, pa, pb, alpha] =
            <[Vec<f64>; 5]>::try_from(v).map_err(|_| bad("datasets".into()))?;
        let s = Schedule::new(x, y, pa, pb, alpha).map_err(|e| match e {
            Error::Input { field, message } => bad(format!("/schemes/{name}: {field}: {message}")),
            other => other,
        })?;
        out.push((scheme, s));
    }
    if out.is_empty() {
        return Err(bad("no schemes in /schemes".into()));
    }
    Ok(out)
}
