//! The arrays of a sweep file, declared once (docs/hdf5-layout.md, "Arrays"):
//! the solver's, the Monte Carlo's, the monitors', the worst Eve's, the short
//! and the coded packets', and which of them a sweep holds ([`Parts`]).

use crate::scenario::Scenario;
use crate::sim::monitors::{Pool, REGISTRY};
use crate::sweep::{Grid, eves_columns, sweep_has_eves};
use std::sync::LazyLock;

/// The trailing dimensions of an array beyond the grid's axes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Per {
    Point,
    Scheme,
    Slot,
    /// Per BCD iteration (the convergence history).
    Iteration,
}

/// Element type of an array.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Kind {
    F64,
    U64,
    U8,
    Stop,
    Skip,
}

/// One data array of `/sweep`.
pub(crate) struct Var {
    pub name: &'static str,
    pub kind: Kind,
    pub per: Per,
    pub units: &'static str,
}

const fn v(name: &'static str, kind: Kind, per: Per, units: &'static str) -> Var {
    Var {
        name,
        kind,
        per,
        units,
    }
}

/// The solver's arrays, then the Monte Carlo's (with `--trials`).
pub(crate) const SOLVE_VARS: [Var; 19] = [
    v("done", Kind::U8, Per::Point, "1"),
    v("skipped", Kind::U8, Per::Point, "1"),
    v("skip_reason", Kind::Skip, Per::Point, ""),
    v("asr", Kind::F64, Per::Scheme, "bit/s/Hz"),
    v("asr_worst_case", Kind::F64, Per::Scheme, "bit/s/Hz"),
    v("asr_ideal", Kind::F64, Per::Scheme, "bit/s/Hz"),
    v("asr_analytic", Kind::F64, Per::Scheme, "bit/s/Hz"),
    v("iterations", Kind::U64, Per::Scheme, "1"),
    v("trajectory_almost_solved", Kind::U64, Per::Scheme, "1"),
    v("trajectory_failures", Kind::U64, Per::Scheme, "1"),
    v("rejected_steps", Kind::U64, Per::Scheme, "1"),
    v("stop_reason", Kind::Stop, Per::Scheme, ""),
    v("solve_seconds", Kind::F64, Per::Scheme, "s"),
    v("x", Kind::F64, Per::Slot, "m"),
    v("y", Kind::F64, Per::Slot, "m"),
    v("pa", Kind::F64, Per::Slot, "W"),
    v("pb", Kind::F64, Per::Slot, "W"),
    v("alpha", Kind::F64, Per::Slot, "1"),
    v("history", Kind::F64, Per::Iteration, "bit/s/Hz"),
];
pub(crate) const MC_VARS: [Var; 11] = [
    v("asr_signed_analytic", Kind::F64, Per::Scheme, "bit/s/Hz"),
    v("asr_signed_empirical", Kind::F64, Per::Scheme, "bit/s/Hz"),
    v("asr_signed_stderr", Kind::F64, Per::Scheme, "bit/s/Hz"),
    v("asr_joint_eve_analytic", Kind::F64, Per::Scheme, "bit/s/Hz"),
    v(
        "asr_joint_eve_signed_analytic",
        Kind::F64,
        Per::Scheme,
        "bit/s/Hz",
    ),
    v(
        "asr_joint_eve_signed_empirical",
        Kind::F64,
        Per::Scheme,
        "bit/s/Hz",
    ),
    v(
        "asr_joint_eve_signed_stderr",
        Kind::F64,
        Per::Scheme,
        "bit/s/Hz",
    ),
    v("max_abs_z", Kind::F64, Per::Scheme, "1"),
    // The precision target's rounds (docs/statistics.md "A precision target"):
    // 1 round of `trials` symbols without one.
    v("mc_rounds", Kind::F64, Per::Scheme, "1"),
    v("mc_symbols_per_slot", Kind::F64, Per::Scheme, "symbols"),
    v("mc_target_not_reached", Kind::F64, Per::Scheme, "1"),
];
/// The short-packet arrays (with fbl.blocklength; docs/fbl.md).
pub(crate) const FBL_VARS: [Var; 6] = [
    v("ast_ideal", Kind::F64, Per::Scheme, "bit/s/Hz"),
    v("ast", Kind::F64, Per::Scheme, "bit/s/Hz"),
    v("ast_stderr", Kind::F64, Per::Scheme, "bit/s/Hz"),
    v("ail", Kind::F64, Per::Scheme, "1"),
    v("bler_bob", Kind::F64, Per::Scheme, "1"),
    v("silent_slots", Kind::U64, Per::Scheme, "1"),
];
/// The coded-packet arrays (with coding.code; docs/coded-sim.md section 6;
/// their values: io/sweep_coded.rs).
pub(crate) const CODED_VARS: [Var; 6] = [
    v("ast_coded", Kind::F64, Per::Scheme, "bit/s/Hz"),
    v("coded_bler_bob", Kind::F64, Per::Scheme, "1"),
    v("coded_ber_eve", Kind::F64, Per::Scheme, "1"),
    v("coded_ber_joint_eve", Kind::F64, Per::Scheme, "1"),
    v("coded_packets", Kind::U64, Per::Scheme, "packets"),
    v("coded_silent_slots", Kind::U64, Per::Scheme, "1"),
];
/// The registered monitors' per-scheme arrays (with `--trials`; after the
/// Monte Carlo's, docs/hdf5-layout.md "Monitor columns").
/// Every registered monitor's per-scheme arrays, by its name (a sweep with the
/// Monte Carlo has those of its selection after the Monte Carlo's,
/// docs/hdf5-layout.md "Monitor columns").
static MONITOR_VARS: LazyLock<Vec<(&'static str, Vec<Var>)>> = LazyLock::new(|| {
    let arrays = |cols: &'static [crate::sim::monitors::Column]| {
        cols.iter()
            .filter(|c| c.scheme != Pool::None)
            .map(|c| v(c.name, Kind::F64, Per::Scheme, c.unit))
            .collect()
    };
    REGISTRY
        .iter()
        .map(|e| (e.name, arrays(e.monitor.columns())))
        .collect()
});

/// The per-scheme arrays of the monitors `names` selects, in its order (that of
/// `sim::monitors::scheme_columns`).
fn monitor_vars(names: &[String]) -> impl Iterator<Item = &'static Var> + '_ {
    names
        .iter()
        .filter_map(|n| MONITOR_VARS.iter().find(|(m, _)| m == n))
        .flat_map(|(_, vars)| vars.iter())
}
/// Arrays whose values are wall-clock times: not compared, not part of the result.
pub(crate) const TIMING_VARS: [&str; 1] = ["solve_seconds"];

/// The worst-Eve arrays (with `--trials` and extra Eves; after the monitors'
/// and before the short packets', docs/hdf5-layout.md "Several Eves in a sweep").
static EVES_VARS: LazyLock<Vec<Var>> = LazyLock::new(|| {
    eves_columns()
        .map(|c| v(c.name, Kind::F64, Per::Scheme, c.column.1))
        .collect()
});

/// Which optional sets of arrays a sweep file holds.
#[derive(Debug, Clone, PartialEq)]
pub struct Parts {
    /// The Monte Carlo's and the monitors' (`--trials` or `--target-stderr`).
    pub mc: bool,
    /// The short packets' (`sweep::sweep_has_fbl`).
    pub fbl: bool,
    /// The coded packets' (`sweep::coded::sweep_has_coded`).
    pub coded: bool,
    /// The worst Eve's (the Monte Carlo with `geometry.extra_eves_xy_m`).
    pub eves: bool,
    /// The selected monitors (the scenario's `simulation.monitors`): their
    /// per-scheme arrays are present with the Monte Carlo.
    pub monitors: Vec<String>,
}

impl Parts {
    /// The parts of a sweep from `base` over `grid` with `trials` symbols per
    /// slot (0: no Monte Carlo).
    pub fn of(base: &Scenario, grid: &Grid, trials: u64) -> Self {
        let mc = trials > 0;
        Parts {
            mc,
            fbl: crate::sweep::sweep_has_fbl(base, grid),
            coded: crate::sweep::coded::sweep_has_coded(base, grid),
            eves: mc && sweep_has_eves(base),
            monitors: base.simulation.monitors.clone(),
        }
    }
}

/// The arrays of a sweep with the parts `p` (io/sweep_coded.rs for the coded).
pub(crate) fn vars(p: &Parts) -> impl Iterator<Item = &'static Var> + '_ {
    SOLVE_VARS
        .iter()
        .chain(MC_VARS.iter().filter(move |_| p.mc))
        .chain(monitor_vars(&p.monitors).filter(move |_| p.mc))
        .chain(EVES_VARS.iter().filter(move |_| p.eves))
        .chain(FBL_VARS.iter().filter(move |_| p.fbl))
        .chain(CODED_VARS.iter().filter(move |_| p.coded))
}
