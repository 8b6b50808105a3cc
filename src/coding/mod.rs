//! The 5G NR LDPC code layer (TS 38.212; docs/coding.md): K' information bits
//! to E rate-matched coded bits ([`NrLdpc::encode`]) and E channel LLRs back to
//! K' decided bits ([`NrLdpc::decode`], layered normalised min-sum). Pure:
//! no I/O, no randomness; one [`DecodeOutcome`] workspace per decoding thread.

pub(crate) mod base_graph;
pub(crate) mod decoder;
mod lanes;
pub(crate) mod nr_ldpc;

pub use base_graph::{BaseGraph, Edge, LiftedGraph, select_base_graph, select_lifting_size};
pub use decoder::{CHANNEL_LLR_MAX, DecodeOutcome, LLR_SCALE, MIN_SUM_SCALE};
pub use nr_ldpc::{FILLER_LLR, MAX_CODE_RATE, MAX_E_BITS, NrLdpc};

use std::fmt;

/// A code size outside what one 5G NR LDPC code block supports; names the quantity.
#[derive(Clone, Debug, PartialEq)]
pub enum CodeError {
    /// K' (information bits incl. CRC) outside 1..=K_cb of the base graph (TS 38.212 5.2.2).
    InfoBits {
        k: usize,
        max: usize,
        base_graph: u8,
    },
    /// E (rate-matched bits) outside min..=max.
    CodedBits { e: usize, min: usize, max: usize },
    /// Code rate K'/E above the decodable maximum (TS 38.214 5.1.3.1).
    CodeRate { k: usize, e: usize, max: f64 },
}

impl CodeError {
    /// The quantity out of range: "k_info", "e_bits" or "code_rate".
    pub fn quantity(&self) -> &'static str {
        match self {
            CodeError::InfoBits { .. } => "k_info",
            CodeError::CodedBits { .. } => "e_bits",
            CodeError::CodeRate { .. } => "code_rate",
        }
    }
}

impl fmt::Display for CodeError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CodeError::InfoBits { k, max, base_graph } => write!(
                f,
                "information bits per code block K' = {k} outside 1..={max} \
                 (one code block of LDPC base graph {base_graph}, TS 38.212 5.2.2; \
                 segmentation into several blocks is not supported)"
            ),
            CodeError::CodedBits { e, min, max } => {
                write!(f, "rate-matched bits E = {e} outside {min}..={max}")
            }
            CodeError::CodeRate { k, e, max } => write!(
                f,
                "code rate K'/E = {k}/{e} = {:.4} above {max} (TS 38.214 5.1.3.1)",
                *k as f64 / *e as f64
            ),
        }
    }
}

impl std::error::Error for CodeError {}
