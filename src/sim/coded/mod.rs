//! Coded packets through the chain (issue 20; docs/coded-sim.md): per slot the
//! NR MCS of its finite-blocklength codeword rate, K information bits of which
//! ceil(R_E n) are coset bits and the rest secret, one 5G NR LDPC codeword per
//! packet of n channel uses, exact LLRs at Bob, the paper's Eve and the joint
//! Eve, and a deterministic AFF3CT-style stop rule per slot.

pub mod code;
pub mod packet;
pub mod slot;
pub mod stats;

pub use slot::{CodedReport, CodedSlot, StopReason, simulate_coded};

use crate::error::{Error, Result};

/// Default Bob block errors that end a slot (`coding.max_block_errors`).
pub const DEFAULT_MAX_BLOCK_ERRORS: u64 = 100;
/// Default packets that end a slot (`coding.max_packets`; docs/coded-sim.md
/// section 4 on the 2-minute target and the precision).
pub const DEFAULT_MAX_PACKETS: u64 = 2000;
/// Default decoder iteration cap (`coding.max_iterations`).
pub const DEFAULT_MAX_ITERATIONS: u32 = 20;
/// Packets per batch of the stop rule (each batch has its own stream).
pub const BATCH_PACKETS: u64 = 100;
/// Largest accepted `coding.max_packets`.
pub const MAX_PACKETS: u64 = 100_000_000;
/// Largest accepted `coding.max_iterations`.
pub const MAX_ITERATIONS: u32 = 1000;
/// Largest accepted `coding.backoff_db`.
pub const MAX_BACKOFF_DB: f64 = 30.0;

/// The coded simulation's settings (checked by [`CodedConfig::check`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CodedConfig {
    /// dB subtracted from Bob's designed SINR before the rate is chosen, >= 0.
    pub backoff_db: f64,
    pub max_block_errors: u64,
    pub max_packets: u64,
    pub max_iterations: u32,
    /// A forced modulation order Q_m (None: the MCS table's choice).
    pub qm: Option<u8>,
}

impl Default for CodedConfig {
    fn default() -> Self {
        CodedConfig {
            backoff_db: 0.0,
            max_block_errors: DEFAULT_MAX_BLOCK_ERRORS,
            max_packets: DEFAULT_MAX_PACKETS,
            max_iterations: DEFAULT_MAX_ITERATIONS,
            qm: None,
        }
    }
}

impl CodedConfig {
    /// Every field in range; the error names the scenario field and its range.
    pub fn check(&self) -> Result<()> {
        let b = self.backoff_db;
        if !(b.is_finite() && (0.0..=MAX_BACKOFF_DB).contains(&b)) {
            return Err(Error::input(
                "coding.backoff_db",
                format!("{b} is out of range; allowed: [0, {MAX_BACKOFF_DB}] dB"),
            ));
        }
        if !(1..=MAX_PACKETS).contains(&self.max_block_errors) {
            return Err(Error::input(
                "coding.max_block_errors",
                format!(
                    "{} is out of range; allowed: 1..={MAX_PACKETS}",
                    self.max_block_errors
                ),
            ));
        }
        if !(1..=MAX_PACKETS).contains(&self.max_packets) {
            return Err(Error::input(
                "coding.max_packets",
                format!(
                    "{} is out of range; allowed: 1..={MAX_PACKETS}",
                    self.max_packets
                ),
            ));
        }
        if !(1..=MAX_ITERATIONS).contains(&self.max_iterations) {
            return Err(Error::input(
                "coding.max_iterations",
                format!(
                    "{} is out of range; allowed: 1..={MAX_ITERATIONS}",
                    self.max_iterations
                ),
            ));
        }
        self.check_qm()
    }

    /// The forced Q_m, if any, is a 38.211 QAM order.
    fn check_qm(&self) -> Result<()> {
        if let Some(q) = self.qm
            && !matches!(q, 2 | 4 | 6 | 8)
        {
            return Err(Error::input(
                "coding.modulation",
                format!("Q_m = {q}; allowed: qpsk, 16qam, 64qam, 256qam"),
            ));
        }
        Ok(())
    }
}

/// Largest packet length n whose every allowed MCS keeps K within one code
/// block (before any work: `fbl.blocklength` against the forced or the table's
/// highest order's rate).
pub fn max_coded_blocklength(qm: Option<u8>) -> u64 {
    let top = crate::model::mcs::MCS_TABLE_256QAM
        .iter()
        .filter(|m| qm.is_none_or(|q| q == m.qm))
        .map(|m| m.qm as u64 * m.rate_x2048 as u64)
        .max()
        .unwrap_or(1);
    (code::MAX_K as u64 * 2048) / top
}

/// `fbl.blocklength` within [`max_coded_blocklength`] (K <= the single-code-block limit).
pub fn check_coded_blocklength(n: u64, qm: Option<u8>) -> Result<()> {
    let max = max_coded_blocklength(qm);
    if n > max {
        return Err(Error::input(
            "fbl.blocklength",
            format!(
                "n = {n} channel uses would carry more than K = {} information bits at the highest MCS allowed (one 5G NR LDPC code block); allowed with a code: n <= {max}",
                code::MAX_K
            ),
        ));
    }
    Ok(())
}
