//! Coded packets through the chain (issue 20; docs/coded-sim.md): per slot the
//! NR MCS of its finite-blocklength codeword rate, K information bits of which
//! ceil(R_E n) are coset bits and the rest secret, one 5G NR LDPC codeword per
//! packet of n channel uses, exact LLRs at Bob, the paper's Eve and the joint
//! Eve, and a deterministic AFF3CT-style stop rule per slot.

pub(crate) mod code;
pub(crate) mod hard;
pub(crate) mod packet;
pub(crate) mod slot;
pub(crate) mod stats;

pub use slot::{CodedReport, CodedSlot, StopReason, simulate_coded};

use crate::error::{Error, Result};

pub use crate::scenario::coding::{
    CodedConfig, DEFAULT_MAX_BLOCK_ERRORS, DEFAULT_MAX_ITERATIONS, DEFAULT_MAX_PACKETS,
    MAX_BACKOFF_DB, MAX_ITERATIONS, MAX_PACKETS,
};

/// Packets per batch of the stop rule (each batch has its own stream).
pub const BATCH_PACKETS: u64 = 100;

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
