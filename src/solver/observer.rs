//! The BCD driver's observer hook: a per-iteration callback with the
//! iteration, the true objective and the block results (argmin's observer
//! style; the CLI's progress bar uses it). Observers only watch.

use super::schemes::{Block, Scheme};
use crate::model::Schedule;

/// What one block update of an iteration did (the observer's view).
#[derive(Debug, Clone, PartialEq)]
pub enum BlockOutcome {
    /// The update raised (or kept) the true objective and was taken.
    Accepted,
    /// The update would have lowered the true objective: rejected.
    Rejected,
    /// The block's solve failed (its reason); the schedule was kept.
    Failed(String),
}

/// One block update: which block (None: the extrapolation step), what it did,
/// and the true objective after it.
#[derive(Debug, Clone, PartialEq)]
pub struct BlockResult {
    pub block: Option<Block>,
    pub outcome: BlockOutcome,
    pub objective: f64,
}

/// What the driver reports after each iteration (argmin's observer style).
#[derive(Debug, Clone, Copy)]
pub struct IterationState<'a> {
    pub scheme: Scheme,
    /// 1 for the first iteration (the history's index of `objective`).
    pub iteration: usize,
    /// The true objective after the iteration (ASR, or FJTDORA's AST).
    pub objective: f64,
    /// The iteration's block updates, in order.
    pub blocks: &'a [BlockResult],
    pub schedule: &'a Schedule,
}

/// A per-iteration callback of the BCD driver ([`Bcd::run_observed`]); it
/// only watches, so results are the same with any observer.
pub trait Observer {
    fn observe_iteration(&mut self, state: &IterationState<'_>);
}

/// The observer that does nothing.
pub struct NoObserver;

impl Observer for NoObserver {
    fn observe_iteration(&mut self, _: &IterationState<'_>) {}
}

impl<F: FnMut(&IterationState<'_>)> Observer for F {
    fn observe_iteration(&mut self, state: &IterationState<'_>) {
        self(state)
    }
}
