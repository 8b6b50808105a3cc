//! Monitors: a Monte-Carlo metric is one type implementing [`Monitor`], in the
//! manner of AFF3CT's monitor modules (docs/extending-sim.md "A new metric").
//!
//! Per work item (one batch of one slot) the run loop starts the monitor's
//! state with the slot's context ([`SlotCtx`]), calls `begin_block` with each
//! coherence block's coefficients, `observe` per channel use (only when the
//! monitor says it observes symbols: otherwise the paper's inner loop runs
//! unchanged), `end_block`, then `end_item`. The reduction merges the slot's
//! item states in index order (`merge`, associative) and asks the merged state
//! for its per-slot values. Its [`Column`]s, declared once, name those values
//! everywhere: the per-slot JSON keys and HDF5 datasets, the per-scheme JSON
//! keys and HDF5 attributes, the sweep file's per-scheme arrays, and the docs
//! table of docs/hdf5-layout.md ([`monitor_columns_table`]).
//!
//! A new metric inside the crate is one file here (a private module, as
//! `zero_rate.rs`) and one line of [`REGISTRY`], whose name is its key; outside
//! the crate a type implementing [`Monitor`] passed to `sim::simulate_schedule_with`.
//!
//! Monitors are opt-in (as AFF3CT and Sionna let a user choose what to
//! measure): a run carries the registered monitors its `SimConfig::monitors`
//! names (`simulation.monitors`, `--monitor NAME`), in that order, and none by
//! default, so an unselected metric costs nothing.

use super::chain::channel::{Block, Received};
use super::chain::source::Emitted;
use super::modulation::Modulation;
use crate::error::{Error, Result};
use crate::model::SlotLink;
use crate::model::fading::GainRule;

mod erased;
mod zero_rate;

pub use erased::{DynMonitor, ItemMonitor, MonitorSummary, MonitorValues, State, pool_scheme};
pub(crate) use erased::{reduce_monitors, start_items};
pub use zero_rate::ZeroRateBlocks;

/// A registered monitor: the name that selects it (`simulation.monitors`,
/// `--monitor`) and the monitor.
pub struct Entry {
    pub name: &'static str,
    pub monitor: &'static dyn DynMonitor,
}

/// Every monitor a run may select, by name (one line per metric).
pub static REGISTRY: &[Entry] = &[Entry {
    name: zero_rate::NAME,
    monitor: &ZeroRateBlocks,
}];

/// The registered names, comma-separated (the "allowed" of an error).
fn allowed_names() -> String {
    let names: Vec<&str> = REGISTRY.iter().map(|e| e.name).collect();
    names.join(", ")
}

/// The registered monitor `name`.
pub fn find(name: &str) -> Option<&'static Entry> {
    REGISTRY.iter().find(|e| e.name == name)
}

/// The monitors `names` selects, in its order: each a registered name, none
/// twice (else exit 2 naming `field` and listing the allowed names).
pub fn select(field: &str, names: &[String]) -> Result<Vec<&'static dyn DynMonitor>> {
    let mut out: Vec<&'static dyn DynMonitor> = Vec::with_capacity(names.len());
    for (k, name) in names.iter().enumerate() {
        let Some(e) = find(name) else {
            return Err(Error::input(
                field,
                format!("unknown monitor {name:?}; allowed: {}", allowed_names()),
            ));
        };
        if names[..k].contains(name) {
            return Err(Error::input(
                field,
                format!(
                    "monitor {name:?} is selected twice; allowed: each of {} at most once",
                    allowed_names()
                ),
            ));
        }
        out.push(e.monitor);
    }
    Ok(out)
}

/// The columns of the registered monitors `names` selects (unknown names
/// skipped: a selection is checked by [`select`] before any run).
fn selected_columns(names: &[String]) -> impl Iterator<Item = &'static Column> + '_ {
    names
        .iter()
        .filter_map(|n| find(n))
        .flat_map(|e| e.monitor.columns().iter())
}

/// What a column holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Role {
    /// The closed form (the analytic counterpart).
    Analytic,
    /// A Monte-Carlo estimate.
    Empirical,
    /// Batch-means standard error of an estimate.
    Stderr,
    /// (empirical - analytic) / stderr.
    Z,
    /// A 0/1 flag (boolean in JSON).
    Flag,
    /// An integer count (integer in JSON).
    Count,
}

impl Role {
    /// The spelling in the docs table.
    pub fn name(self) -> &'static str {
        match self {
            Role::Analytic => "analytic",
            Role::Empirical => "empirical",
            Role::Stderr => "stderr",
            Role::Z => "z",
            Role::Flag => "flag",
            Role::Count => "count",
        }
    }
}

/// How a column's per-scheme value is formed from its per-slot values.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Pool {
    /// No per-scheme value.
    None,
    /// The mean over the slots (absent if a slot lacks the value).
    Mean,
    /// sqrt(sum of the per-slot squared standard errors) / N: the standard
    /// error of the mean of N independent slot estimates.
    StderrOfMean,
    /// z_score(empirical, analytic, stderr) of the pooled columns at these
    /// indices of the monitor's column list.
    Z {
        empirical: usize,
        analytic: usize,
        stderr: usize,
    },
}

impl Pool {
    /// The spelling in the docs table.
    pub fn describe(self) -> &'static str {
        match self {
            Pool::None => "-",
            Pool::Mean => "mean over slots",
            Pool::StderrOfMean => "sqrt(sum se^2) / N",
            Pool::Z { .. } => "z of the pooled values",
        }
    }
}

/// One output column of a monitor, declared once.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Column {
    /// Per-slot JSON key and HDF5 dataset; per-scheme JSON key, HDF5
    /// attribute and sweep array (when `scheme` is not [`Pool::None`]).
    pub name: &'static str,
    pub unit: &'static str,
    pub role: Role,
    /// What it means (the docs table's text).
    pub doc: &'static str,
    /// Its per-scheme value.
    pub scheme: Pool,
}

/// What a monitor knows about the slot its item belongs to.
#[derive(Debug, Clone, Copy)]
pub struct SlotCtx<'a> {
    pub slot: usize,
    /// The slot's link in the simulated world (powers, split, gains).
    pub link: &'a SlotLink,
    /// The run's fading rule (None: the paper's LoS channel).
    pub rule: Option<&'a GainRule>,
    /// Bob's AN residual rho.
    pub an_residual: f64,
    /// The slot's secrecy-outage target (bit/s/Hz).
    pub target_rate: f64,
    pub coherence_symbols: u64,
    pub modulation: Modulation,
}

/// A Monte-Carlo metric: its per-item state, the hooks of the run loop, the
/// merge of items and its per-slot values (module docs).
pub trait Monitor: Send + Sync {
    /// The state of one work item (O(1) in the item's symbols), and after
    /// merges that of a run of consecutive items.
    type Acc: Clone + Send + Sync + 'static;
    /// Whether [`Monitor::observe`] does anything: when false the loop over the
    /// channel uses is the one without monitors (block hooks only).
    const OBSERVES_SYMBOLS: bool = true;
    /// Its columns, in output order ([`Monitor::slot_values`] follows it).
    fn columns(&self) -> &'static [Column];
    /// A fresh state for one item of slot `ctx.slot`.
    fn start(&self, ctx: &SlotCtx) -> Self::Acc;
    /// A coherence block of `len` channel uses with coefficients `b` begins.
    fn begin_block(&self, _acc: &mut Self::Acc, _ctx: &SlotCtx, _b: &Block, _len: u64) {}
    /// One channel use: what the source emitted and the received samples.
    fn observe(
        &self,
        _acc: &mut Self::Acc,
        _ctx: &SlotCtx,
        _e: &Emitted,
        _b: &Block,
        _y: &Received,
    ) {
    }
    /// The block of `len` channel uses ends.
    fn end_block(&self, _acc: &mut Self::Acc, _ctx: &SlotCtx, _b: &Block, _len: u64) {}
    /// The item ends (e.g. fold its counts into a batch value).
    fn end_item(&self, _acc: &mut Self::Acc, _ctx: &SlotCtx) {}
    /// Fold `next`, the state of the following items in index order, into
    /// `acc`. Associative, so any grouping of the in-order fold gives the same
    /// state; the reduction folds left to right, bit-identical for any thread count.
    fn merge(&self, acc: &mut Self::Acc, next: &Self::Acc);
    /// The slot's values, one per column, from the merged state of its items.
    fn slot_values(&self, acc: &Self::Acc, ctx: &SlotCtx) -> Vec<Option<f64>>;
}

/// The batch values of consecutive items: merged by concatenation (exactly
/// associative), reduced by the batch-means estimator (`estimators::mean_se`).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct BatchValues(pub Vec<f64>);

impl BatchValues {
    /// Append the next items' values.
    pub fn merge(&mut self, next: &BatchValues) {
        self.0.extend_from_slice(&next.0);
    }
    /// The mean of the batch values and its batch-means standard error.
    pub fn mean_se(&self) -> super::estimators::MeanSe {
        super::estimators::mean_se(&self.0)
    }
}

/// The columns of a run selecting `names`, then those of `extra`, in output order.
pub fn all_columns<'a>(
    names: &'a [String],
    extra: &'a [&'a dyn DynMonitor],
) -> impl Iterator<Item = &'static Column> + 'a {
    let selected = selected_columns(names);
    selected.chain(extra.iter().flat_map(|m| m.columns().iter()))
}

/// The selected columns with a per-scheme value, in output order: the
/// per-scheme arrays a sweep file selecting `names` adds (docs/hdf5-layout.md).
pub fn scheme_columns(names: &[String]) -> impl Iterator<Item = &'static Column> + '_ {
    selected_columns(names).filter(|c| c.scheme != Pool::None)
}

/// Every registered column with the name of its monitor, in registry order.
pub fn registered_columns() -> impl Iterator<Item = (&'static str, &'static Column)> {
    REGISTRY
        .iter()
        .flat_map(|e| e.monitor.columns().iter().map(move |c| (e.name, c)))
}

/// The Markdown table of the registered monitors' columns (as in
/// docs/hdf5-layout.md between `monitor-columns:begin` and `:end`).
pub fn monitor_columns_table() -> String {
    let mut o = String::from(
        "| monitor (`--monitor`) | dataset / JSON key | units | role | per scheme (attribute, sweep array) | meaning |\n|---|---|---|---|---|---|\n",
    );
    for (m, c) in registered_columns() {
        o.push_str(&format!(
            "| `{m}` | `{}` | {} | {} | {} | {} |\n",
            c.name,
            c.unit,
            c.role.name(),
            c.scheme.describe(),
            c.doc
        ));
    }
    o
}
