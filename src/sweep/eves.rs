//! The worst-Eve arrays of a Monte-Carlo sweep with several Eves
//! (`geometry.extra_eves_xy_m`; docs/hdf5-layout.md "Several Eves in a
//! sweep"): per point and scheme, simulate's worst-Eve summaries
//! (`sim::eves::SUMMARY_COLUMNS`, the one definition) read from the point's
//! [`SimReport`], so a sweep point equals `simulate` at that point bit for bit.
//! As for the one-Eve arrays, only the unclipped ("signed") estimates are
//! written: the clipped means are biased upward near 0 (docs/statistics.md).

use crate::error::{Error, Result};
use crate::scenario::Scenario;
use crate::sim::SimReport;
use crate::sim::eves::{EveColumn, EvesReport, SUMMARY_COLUMNS};

/// simulate's summaries a sweep does not write: the clipped estimates.
const CLIPPED: [&str; 2] = ["asr_worst_eve_empirical", "asr_worst_joint_eve_empirical"];

/// The sweep array name of simulate's summary `name`: the same name, except
/// `max_abs_z`, which is `eves_max_abs_z` beside the one-Eve `max_abs_z`
/// (the scenario's Eve only) as it is `eves.max_abs_z` in simulate's JSON.
fn sweep_name(name: &'static str) -> &'static str {
    match name {
        "max_abs_z" => "eves_max_abs_z",
        n => n,
    }
}

/// One worst-Eve array of a sweep: its name, and simulate's column it holds.
pub struct SweepEveColumn {
    pub name: &'static str,
    pub column: &'static EveColumn<EvesReport>,
}

/// The worst-Eve arrays of a Monte-Carlo sweep with several Eves, in file order.
pub fn eves_columns() -> impl Iterator<Item = SweepEveColumn> {
    SUMMARY_COLUMNS
        .iter()
        .filter(|c| !CLIPPED.contains(&c.0))
        .map(|c| SweepEveColumn {
            name: sweep_name(c.0),
            column: c,
        })
}

/// Whether a sweep from `base` has several Eves (the worst-Eve arrays, with
/// the Monte Carlo): an axis moves an extra Eve of the base, never adds one.
pub fn sweep_has_eves(base: &Scenario) -> bool {
    !base.geometry.extra_eves_xy_m.is_empty()
}

/// The worst-Eve values of `r` in the order of [`eves_columns`] (empty with
/// one Eve); each must be present (a sweep array has no missing value).
pub(crate) fn eves_values(r: &SimReport, scheme: &str) -> Result<Vec<f64>> {
    let Some(e) = &r.eves else {
        return Ok(Vec::new());
    };
    eves_columns()
        .map(|c| {
            (c.column.3)(e).ok_or_else(|| {
                Error::internal(format!(
                    "{scheme}: the several-Eves column {} has no value for the sweep file",
                    c.name
                ))
            })
        })
        .collect()
}

/// The Markdown table of the worst-Eve arrays (docs/hdf5-layout.md, held
/// equal by `tests/suite/sweep_eves.rs`).
pub fn eves_columns_table() -> String {
    let mut t = String::from(
        "| dataset | shape | units | meaning (simulate's `eves.<name>`) |\n|---|---|---|---|\n",
    );
    for c in eves_columns() {
        let (name, unit, meaning, _) = c.column;
        let alias = if c.name == *name {
            String::new()
        } else {
            format!(" (simulate's `{name}`)")
        };
        let meaning = meaning.replace('|', "\\|");
        t.push_str(&format!(
            "| `{}` | [A, S] | {unit} | {meaning}{alias} |\n",
            c.name
        ));
    }
    t
}
