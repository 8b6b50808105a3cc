//! The run loop's view of the monitors: object-safe, one boxed state per item,
//! and the per-slot and per-scheme reductions of their values.

use super::{Column, Monitor, Pool, SlotCtx};
use crate::sim::chain::channel::{Block, Received};
use crate::sim::chain::source::Emitted;
use crate::sim::estimators::z_score;
use serde::ser::SerializeMap;
use serde::{Serialize, Serializer};
use std::any::Any;

/// The finished state of one monitor for one item (its `Monitor::Acc`).
pub type State = Box<dyn Any + Send + Sync>;

/// A [`Monitor`] behind a pointer: what the run loop and the reduction call.
/// Every `Monitor` is one (blanket implementation).
pub trait DynMonitor: Send + Sync {
    fn columns(&self) -> &'static [Column];
    fn observes_symbols(&self) -> bool;
    /// The running monitor of one item of slot `ctx.slot`.
    fn start_item<'a>(&'a self, ctx: SlotCtx<'a>) -> Box<dyn ItemMonitor + 'a>;
    /// The slot's values from its items' states, merged in index order.
    fn reduce_slot(&self, items: &[&State], ctx: &SlotCtx) -> Vec<Option<f64>>;
}

/// One monitor running over one item (the hooks of `chain::run_item`).
pub trait ItemMonitor: Send {
    fn observes_symbols(&self) -> bool;
    fn begin_block(&mut self, b: &Block, len: u64);
    fn observe(&mut self, e: &Emitted, b: &Block, y: &Received);
    fn end_block(&mut self, b: &Block, len: u64);
    /// The item ends: its state.
    fn finish(&mut self) -> State;
}

struct Running<'a, M: Monitor> {
    m: &'a M,
    ctx: SlotCtx<'a>,
    acc: M::Acc,
}

impl<M: Monitor> ItemMonitor for Running<'_, M> {
    fn observes_symbols(&self) -> bool {
        M::OBSERVES_SYMBOLS
    }
    #[inline]
    fn begin_block(&mut self, b: &Block, len: u64) {
        self.m.begin_block(&mut self.acc, &self.ctx, b, len);
    }
    #[inline]
    fn observe(&mut self, e: &Emitted, b: &Block, y: &Received) {
        if M::OBSERVES_SYMBOLS {
            self.m.observe(&mut self.acc, &self.ctx, e, b, y);
        }
    }
    #[inline]
    fn end_block(&mut self, b: &Block, len: u64) {
        self.m.end_block(&mut self.acc, &self.ctx, b, len);
    }
    fn finish(&mut self) -> State {
        self.m.end_item(&mut self.acc, &self.ctx);
        Box::new(self.acc.clone())
    }
}

impl<M: Monitor> DynMonitor for M {
    fn columns(&self) -> &'static [Column] {
        Monitor::columns(self)
    }
    fn observes_symbols(&self) -> bool {
        M::OBSERVES_SYMBOLS
    }
    fn start_item<'a>(&'a self, ctx: SlotCtx<'a>) -> Box<dyn ItemMonitor + 'a> {
        Box::new(Running {
            m: self,
            acc: self.start(&ctx),
            ctx,
        })
    }
    fn reduce_slot(&self, items: &[&State], ctx: &SlotCtx) -> Vec<Option<f64>> {
        // The states were made by this monitor's own `start_item` (same index).
        let mut accs = items.iter().filter_map(|s| s.downcast_ref::<M::Acc>());
        let Some(first) = accs.next() else {
            return vec![None; Monitor::columns(self).len()];
        };
        let mut acc = first.clone();
        for next in accs {
            self.merge(&mut acc, next);
        }
        self.slot_values(&acc, ctx)
    }
}

/// One monitor's values (per slot, or pooled per scheme), beside its columns.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct MonitorValues {
    pub columns: &'static [Column],
    pub values: Vec<Option<f64>>,
}

impl MonitorValues {
    /// The value of column `name`, if this monitor has it and it is present.
    pub fn get(&self, name: &str) -> Option<f64> {
        let k = self.columns.iter().position(|c| c.name == name)?;
        self.values.get(k).copied().flatten()
    }
}

/// The running monitors of one item: one per entry of `monitors`.
pub(crate) fn start_items<'a>(
    monitors: &[&'a dyn DynMonitor],
    ctx: SlotCtx<'a>,
) -> Vec<Box<dyn ItemMonitor + 'a>> {
    monitors.iter().map(|m| m.start_item(ctx)).collect()
}

/// The slot's values of every monitor; `items[i][k]` is item i's state of monitor k.
pub(crate) fn reduce_monitors(
    monitors: &[&dyn DynMonitor],
    items: &[&[State]],
    ctx: &SlotCtx,
) -> Vec<MonitorValues> {
    monitors
        .iter()
        .enumerate()
        .map(|(k, m)| {
            let states: Vec<&State> = items.iter().filter_map(|i| i.get(k)).collect();
            MonitorValues {
                columns: m.columns(),
                values: m.reduce_slot(&states, ctx),
            }
        })
        .collect()
}

/// Column `k` of every slot (None if a slot lacks it).
fn column_of(slots: &[&MonitorValues], k: usize) -> Option<Vec<f64>> {
    slots
        .iter()
        .map(|s| s.values.get(k).copied().flatten())
        .collect()
}

/// One monitor's per-scheme values from its per-slot values (each column's [`Pool`]).
pub fn pool_scheme(slots: &[&MonitorValues]) -> MonitorValues {
    let Some(first) = slots.first() else {
        return MonitorValues::default();
    };
    let n = slots.len() as f64;
    let mut values: Vec<Option<f64>> = first
        .columns
        .iter()
        .enumerate()
        .map(|(k, c)| match c.scheme {
            Pool::Mean => column_of(slots, k).map(|v| v.iter().sum::<f64>() / n),
            Pool::StderrOfMean => {
                column_of(slots, k).map(|v| v.iter().map(|s| s * s).sum::<f64>().sqrt() / n)
            }
            Pool::None | Pool::Z { .. } => None,
        })
        .collect();
    for (k, c) in first.columns.iter().enumerate() {
        if let Pool::Z {
            empirical,
            analytic,
            stderr,
        } = c.scheme
        {
            let at = |i: usize| values.get(i).copied().flatten();
            values[k] = match (at(empirical), at(analytic), at(stderr)) {
                (Some(e), Some(a), Some(s)) => Some(z_score(e, a, s)),
                _ => None,
            };
        }
    }
    MonitorValues {
        columns: first.columns,
        values,
    }
}

/// The per-scheme values of a run's monitors (serialised as `name: value`
/// entries of the columns with a per-scheme value).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct MonitorSummary(pub Vec<MonitorValues>);

impl MonitorSummary {
    /// Every column with a per-scheme value and its value, in output order.
    pub fn entries(&self) -> impl Iterator<Item = (&'static Column, Option<f64>)> + '_ {
        self.0.iter().flat_map(|m| {
            m.columns
                .iter()
                .zip(&m.values)
                .filter(|(c, _)| c.scheme != Pool::None)
                .map(|(c, v)| (c, *v))
        })
    }
    /// The per-scheme value of column `name`.
    pub fn get(&self, name: &str) -> Option<f64> {
        self.entries()
            .find(|(c, _)| c.name == name)
            .and_then(|(_, v)| v)
    }
}

impl Serialize for MonitorSummary {
    fn serialize<S: Serializer>(&self, ser: S) -> Result<S::Ok, S::Error> {
        let mut m = ser.serialize_map(None)?;
        for (c, v) in self.entries() {
            m.serialize_entry(c.name, &v)?;
        }
        m.end()
    }
}
