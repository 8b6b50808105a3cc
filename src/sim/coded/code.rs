//! The code of one packet: an adapter over the project's 5G NR LDPC code
//! (`coding::NrLdpc`, TS 38.212; docs/coding.md), mapping its errors to input
//! errors naming the quantity out of range.
//!
//! TEMPORARY STAND-IN until the `ldpc-code` branch is merged: a systematic
//! repetition code (coded bit i = info bit i mod K, LLRs summed per info bit),
//! with the same interface, so the chain, the stop rule and the outputs can be
//! built and tested against the contract.

use crate::error::{Error, Result};

/// Largest single-code-block K of TS 38.212 (base graph 1, K_cb = 8448).
pub const MAX_K: usize = 8448;

/// The decoder's result of one packet.
#[derive(Debug, Clone, Default)]
pub struct Decoded {
    /// The K decided information bits (0/1).
    pub bits: Vec<u8>,
    pub iterations: u32,
    /// Whether the parity checks were all satisfied.
    pub syndrome_ok: bool,
}

/// One code (K information bits -> E coded bits) with its decoder workspace.
#[derive(Debug, Clone)]
pub struct PacketCode {
    k: usize,
    e: usize,
}

impl PacketCode {
    /// The code of `k` information bits rate-matched to `e` coded bits; an
    /// input error naming `field` when K or E is outside the code's range.
    pub fn new(k: usize, e: usize, field: &str) -> Result<Self> {
        if k == 0 || k > MAX_K || e < k {
            return Err(Error::input(
                field,
                format!(
                    "K = {k} information bits into E = {e} coded bits; allowed: 1 <= K <= {MAX_K}, E >= K"
                ),
            ));
        }
        Ok(PacketCode { k, e })
    }
    /// K.
    pub fn k(&self) -> usize {
        self.k
    }
    /// E.
    pub fn e(&self) -> usize {
        self.e
    }
    /// K bits -> E coded bits.
    pub fn encode(&self, info: &[u8], out: &mut Vec<u8>) {
        out.clear();
        out.extend((0..self.e).map(|i| info[i % self.k]));
    }
    /// E LLRs (positive = 0) -> K bits.
    pub fn decode(&mut self, llr: &[f32], _max_iterations: u32, out: &mut Decoded) {
        out.bits.clear();
        out.bits.resize(self.k, 0);
        let mut sum = vec![0f32; self.k];
        for (i, l) in llr.iter().enumerate() {
            sum[i % self.k] += l;
        }
        for (b, s) in out.bits.iter_mut().zip(&sum) {
            *b = u8::from(*s < 0.0);
        }
        out.iterations = 1;
        out.syndrome_ok = true;
    }
}
