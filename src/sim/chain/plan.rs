//! What one work item runs: its symbols, receivers and analytic references.

use crate::sim::modulation::Modulation;

/// Symbols whose normals are drawn in one block by the chain (the buffers fit
/// in L1; docs/statistics.md "Random numbers").
pub(crate) const CHUNK: usize = 32;

/// Which receivers an item runs and how.
#[derive(Debug, Clone, Copy)]
pub struct ItemPlan {
    pub symbols: u64,
    pub coherence: u64,
    pub modulation: Modulation,
    pub baseline: bool,
    pub joint: bool,
    /// MI samples per item (first symbols of the item).
    pub mi_symbols: u64,
    /// Analytic SINRs of Bob and the baseline Eve (noise variance of the MI estimator).
    pub gamma_b: f64,
    pub gamma_e: f64,
    /// 1 - sqrt(rho): the share of his AN term Bob subtracts (1 = perfect).
    pub an_keep: f64,
    /// rho: Bob's AN residual (the outage event's gamma_B).
    pub an_residual: f64,
    /// Secrecy-outage target (bit/s/Hz) of the per-block outage count (fading only).
    pub target_rate: f64,
    /// Bob estimates his AN coefficient per block by least squares ([`BobLs`]; on
    /// slot-constant channels the cancelled sums are pooled over the item, under
    /// fading each block gives its own values, [`super::monitor::LsFadingSums`]).
    pub ls: bool,
}
