//! The code of one packet: an adapter over the project's 5G NR LDPC code
//! ([`crate::coding::NrLdpc`], TS 38.212; docs/coding.md) with its decoder
//! workspace, mapping its errors to input errors naming the field and the
//! quantity out of range.

use crate::coding::{DecodeOutcome, NrLdpc};
use crate::error::{Error, Result};

/// Largest single-code-block K of TS 38.212 (base graph 1, K_cb = 8448).
pub(crate) const MAX_K: usize = 8448;

/// One code (K information bits -> E coded bits) with its decoder workspace.
#[derive(Debug, Clone)]
pub struct PacketCode {
    code: NrLdpc,
    work: DecodeOutcome,
    codeword: Vec<u8>,
}

impl PacketCode {
    /// The code of `k` information bits rate-matched to `e` coded bits; an
    /// input error naming `field` when K, E or K/E is outside the code's range.
    pub fn new(k: usize, e: usize, field: &str) -> Result<Self> {
        let code = NrLdpc::new(k, e).map_err(|err| {
            Error::input(
                field,
                format!("{} out of range: {err} (K = {k}, E = {e})", err.quantity()),
            )
        })?;
        Ok(PacketCode {
            work: DecodeOutcome::new(&code),
            code,
            codeword: Vec::new(),
        })
    }
    /// K.
    pub fn k(&self) -> usize {
        self.code.k()
    }
    /// E.
    pub fn e(&self) -> usize {
        self.code.e()
    }
    /// The base graph (1 or 2) and lifting size Z.
    pub fn graph(&self) -> (u8, usize) {
        (self.code.base_graph().number(), self.code.lifting_size())
    }
    /// K bits -> E coded bits (TS 38.212 5.3.2 encoding, 5.4.2 rate matching rv0).
    pub fn encode(&mut self, info: &[u8], out: &mut Vec<u8>) {
        self.code.encode_into(info, &mut self.codeword, out);
    }
    /// E LLRs (positive = 0) -> K bits (layered normalised min-sum, at most
    /// `max_iterations`): the decided bits, iterations, syndrome.
    pub fn decode(&mut self, llr: &[f32], max_iterations: u32) -> &DecodeOutcome {
        self.code.decode(llr, max_iterations, &mut self.work);
        &self.work
    }
}
