//! One 5G NR LDPC code block: parameters, linear-time encoder, rate matching
//! (TS 38.212 5.2.2, 5.3.2, 5.4.2; docs/coding.md §1-§3).

use super::CodeError;
use super::base_graph::{
    BaseGraph, Edge, LiftedGraph, kb_columns, max_code_block, select_base_graph,
    select_lifting_size,
};

/// Largest E accepted: above one NR slot's coded bits (273 PRB x 12 x 14 x
/// 8 bit x 4 layers ~ 1.47e6), so a larger E is a caller's mistake.
pub const MAX_E_BITS: usize = 1 << 21;

/// Highest code rate K'/E accepted: the UE may skip decoding above 0.95
/// (TS 38.214 5.1.3.1).
pub const MAX_CODE_RATE: f64 = 0.95;

/// A 5G NR LDPC code block with rate matching for redundancy version 0: K'
/// information bits (the transport block including its CRC, one code block)
/// to E rate-matched bits and back (docs/coding.md).
#[derive(Clone, Debug)]
pub struct NrLdpc {
    pub(crate) graph: LiftedGraph,
    k_info: usize,
    e: usize,
    /// Base rows the decoder must process: the 4 core rows plus each extension
    /// row whose degree-1 parity column has a transmitted bit.
    pub(crate) rows_used: usize,
    /// For each of the E output bits, its index in the full codeword (68 Z or 52 Z).
    pub(crate) selection: Vec<u32>,
}

impl NrLdpc {
    /// The code for K' = `k_info` bits in E = `e_bits` coded bits, base graph by
    /// TS 38.212 7.2.2 with A = K' and R = K'/E (docs/coding.md §1).
    pub fn new(k_info: usize, e_bits: usize) -> Result<Self, CodeError> {
        check_sizes(k_info, e_bits)?;
        let bg = select_base_graph(k_info, k_info as f64 / e_bits as f64);
        Self::with_base_graph(bg, k_info, e_bits)
    }

    /// The code on a given base graph (the standard's choice is [`NrLdpc::new`]).
    pub fn with_base_graph(bg: BaseGraph, k_info: usize, e_bits: usize) -> Result<Self, CodeError> {
        check_sizes(k_info, e_bits)?;
        let max_k = max_code_block(bg);
        if k_info > max_k {
            return Err(CodeError::InfoBits {
                k: k_info,
                max: max_k,
                base_graph: bg.number(),
            });
        }
        let z = select_lifting_size(bg, k_info).ok_or(CodeError::InfoBits {
            k: k_info,
            max: max_k,
            base_graph: bg.number(),
        })?;
        let graph = LiftedGraph::new(bg, z).expect("Z comes from Table 5.3.2-1");
        let k_pad = bg.systematic_cols() * z;
        let n_full = bg.cols() * z;
        let ncb = n_full - 2 * z;
        let selection = bit_selection(e_bits, 2 * z, ncb, k_info, k_pad);
        let max_col = selection.iter().map(|&i| i as usize / z).max().unwrap_or(0);
        let kb = bg.systematic_cols();
        let rows_used = (max_col + 1).saturating_sub(kb).clamp(4, bg.rows());
        Ok(NrLdpc {
            graph,
            k_info,
            e: e_bits,
            rows_used,
            selection,
        })
    }

    /// K': information bits per code block (incl. CRC), the encoder's input length.
    pub fn k(&self) -> usize {
        self.k_info
    }

    /// E: rate-matched output bits.
    pub fn e(&self) -> usize {
        self.e
    }

    /// The base graph (TS 38.212 7.2.2).
    pub fn base_graph(&self) -> BaseGraph {
        self.graph.bg
    }

    /// Lifting size Z_c (TS 38.212 5.2.2, Table 5.3.2-1).
    pub fn lifting_size(&self) -> usize {
        self.graph.z
    }

    /// K = 22 Z_c (BG1) or 10 Z_c (BG2): systematic bits incl. fillers.
    pub fn k_padded(&self) -> usize {
        self.graph.bg.systematic_cols() * self.graph.z
    }

    /// F = K - K' filler bits (known zeros, never transmitted; TS 38.212 5.2.2).
    pub fn filler_bits(&self) -> usize {
        self.k_padded() - self.k_info
    }

    /// K_b of TS 38.212 5.2.2 (the column count that chose Z_c).
    pub fn kb(&self) -> usize {
        kb_columns(self.graph.bg, self.k_info)
    }

    /// Full codeword length 68 Z_c or 52 Z_c (with the 2 Z_c punctured bits).
    pub fn n_full(&self) -> usize {
        self.graph.bg.cols() * self.graph.z
    }

    /// Circular-buffer length N_cb = N = 66 Z_c or 50 Z_c (full buffer, no LBRM; 5.4.2.1).
    pub fn ncb(&self) -> usize {
        self.n_full() - 2 * self.graph.z
    }

    /// Starting position k0 of redundancy version 0 (TS 38.212 Table 5.4.2.1-2): 0.
    pub fn k0(&self) -> usize {
        0
    }

    /// The lifted base graph (rows of (column, shift)).
    pub fn graph(&self) -> &LiftedGraph {
        &self.graph
    }

    /// For each of the E output bits, its index in the full codeword.
    pub fn selection(&self) -> &[u32] {
        &self.selection
    }

    /// K' info bits (0/1) -> E rate-matched bits (TS 38.212 5.3.2 then 5.4.2.1).
    pub fn encode(&self, info: &[u8]) -> Vec<u8> {
        let mut codeword = Vec::new();
        let mut out = Vec::new();
        self.encode_into(info, &mut codeword, &mut out);
        out
    }

    /// [`NrLdpc::encode`] into reused buffers: `codeword` is scratch (full
    /// codeword, parity of the unused extension rows left 0), `out` gets E bits.
    pub fn encode_into(&self, info: &[u8], codeword: &mut Vec<u8>, out: &mut Vec<u8>) {
        encode_full(self, info, self.rows_used, codeword);
        out.clear();
        out.extend(self.selection.iter().map(|&i| codeword[i as usize]));
    }

    /// The full codeword x (length 68 Z_c / 52 Z_c, fillers as 0, nothing
    /// punctured) with H x = 0: the mother code's systematic encoding.
    pub fn encode_codeword(&self, info: &[u8]) -> Vec<u8> {
        let mut codeword = Vec::new();
        encode_full(self, info, self.graph.bg.rows(), &mut codeword);
        codeword
    }

    /// Circular-buffer bit selection of a full codeword (TS 38.212 5.4.2.1): E bits.
    pub fn rate_match(&self, codeword: &[u8]) -> Vec<u8> {
        self.selection
            .iter()
            .map(|&i| codeword[i as usize])
            .collect()
    }

    /// De-rate-matching: E channel LLRs -> full-codeword LLRs (`out`, length
    /// 68 Z_c / 52 Z_c): repeated positions summed, fillers +[`FILLER_LLR`],
    /// punctured and untransmitted 0; non-finite inputs clamped (NaN -> 0).
    pub fn rate_recover(&self, llr: &[f32], out: &mut Vec<f32>) {
        assert_eq!(llr.len(), self.e, "rate_recover: expected E LLRs");
        out.clear();
        out.resize(self.n_full(), 0.0);
        for (&i, &l) in self.selection.iter().zip(llr) {
            out[i as usize] += clamp_llr(l);
        }
        for v in out.iter_mut() {
            *v = clamp_llr(*v);
        }
        for v in &mut out[self.k_info..self.k_padded()] {
            *v = FILLER_LLR;
        }
    }
}

/// Magnitude bound of every LLR the decoder sees; fillers get +this ("known 0").
pub const FILLER_LLR: f32 = 1.0e4;

/// Clamps an LLR to [-FILLER_LLR, FILLER_LLR], NaN to 0 (an erasure).
fn clamp_llr(l: f32) -> f32 {
    if l.is_nan() {
        0.0
    } else {
        l.clamp(-FILLER_LLR, FILLER_LLR)
    }
}

/// Range checks on K' and E shared by the constructors (docs/coding.md §1).
fn check_sizes(k_info: usize, e_bits: usize) -> Result<(), CodeError> {
    if k_info == 0 || k_info > max_code_block(BaseGraph::Bg1) {
        return Err(CodeError::InfoBits {
            k: k_info,
            max: max_code_block(BaseGraph::Bg1),
            base_graph: 1,
        });
    }
    if e_bits == 0 || e_bits > MAX_E_BITS {
        return Err(CodeError::CodedBits {
            e: e_bits,
            min: 1,
            max: MAX_E_BITS,
        });
    }
    // K'/E <= 0.95 in integers: 20 K' <= 19 E.
    if 20 * k_info > 19 * e_bits {
        return Err(CodeError::CodeRate {
            k: k_info,
            e: e_bits,
            max: MAX_CODE_RATE,
        });
    }
    Ok(())
}

/// Bit selection for rv0 (TS 38.212 5.4.2.1): walk the circular buffer
/// d_j = x_{j + 2Z} (j < N_cb) from k0 = 0, skipping fillers (x_{K'..K}),
/// wrapping until E bits are taken; returns their full-codeword indices.
fn bit_selection(e: usize, punct: usize, ncb: usize, k_info: usize, k_pad: usize) -> Vec<u32> {
    let mut sel = Vec::with_capacity(e);
    let mut j = 0usize;
    while sel.len() < e {
        let x = punct + j % ncb;
        if !(k_info..k_pad).contains(&x) {
            sel.push(x as u32);
        }
        j += 1;
    }
    sel
}

/// acc[r] ^= src[(r + s) mod Z]: adds the block P^s src (H's circulant convention).
pub(crate) fn xor_shifted(acc: &mut [u8], src: &[u8], s: usize) {
    let z = acc.len();
    let (a_lo, a_hi) = acc.split_at_mut(z - s);
    for (a, &b) in a_lo.iter_mut().zip(&src[s..]) {
        *a ^= b;
    }
    for (a, &b) in a_hi.iter_mut().zip(&src[..s]) {
        *a ^= b;
    }
}

/// Systematic encoding through base rows 0..`rows` (TS 38.212 5.3.2; docs/coding.md §2):
/// info + fillers, the 4 Z core parity bits by the double-diagonal structure,
/// then each extension row's degree-1 parity block as the sum of its other blocks.
fn encode_full(code: &NrLdpc, info: &[u8], rows: usize, x: &mut Vec<u8>) {
    assert_eq!(info.len(), code.k_info, "encode: expected K' info bits");
    let g = &code.graph;
    let z = g.z;
    let kb = g.bg.systematic_cols();
    x.clear();
    x.resize(code.n_full(), 0);
    x[..info.len()].copy_from_slice(info);
    for b in &mut x[..info.len()] {
        *b &= 1;
    }
    // lambda_i for the 4 core rows: sum of the systematic blocks.
    let mut acc = vec![0u8; 4 * z];
    for (i, row) in g.rows[..4].iter().enumerate() {
        for e in row.iter().filter(|e| (e.col as usize) < kb) {
            let c = e.col as usize;
            let (src, dst) = (x[c * z..(c + 1) * z].to_vec(), &mut acc[i * z..(i + 1) * z]);
            xor_shifted(dst, &src, e.shift as usize);
        }
    }
    solve_core(&g.rows[..4], kb, z, &mut acc, x);
    let (sys_core, ext) = x.split_at_mut((kb + 4) * z);
    for (t, row) in g.rows[4..rows].iter().enumerate() {
        let dst = &mut ext[t * z..(t + 1) * z];
        for e in row.iter().filter(|e| (e.col as usize) < kb + 4) {
            let c = e.col as usize;
            xor_shifted(dst, &sys_core[c * z..(c + 1) * z], e.shift as usize);
        }
    }
}

/// Core parity p_0..p_3 (columns K_b..K_b+3) from lambda (`acc`, 4 Z): the sum of
/// the 4 rows leaves one block P^x p_0, then peel rows with one unknown block.
fn solve_core(core: &[Vec<Edge>], kb: usize, z: usize, acc: &mut [u8], x: &mut [u8]) {
    let parity = |e: &&Edge| (e.col as usize) >= kb;
    // Sum of rows: per parity column, shifts occurring an odd number of times.
    let mut surviving = Vec::new();
    for c in kb..kb + 4 {
        let mut shifts: Vec<u32> = core
            .iter()
            .flat_map(|r| r.iter().filter(parity).filter(|e| e.col as usize == c))
            .map(|e| e.shift)
            .collect();
        shifts.sort_unstable();
        let mut k = 0;
        while k < shifts.len() {
            if k + 1 < shifts.len() && shifts[k] == shifts[k + 1] {
                k += 2;
            } else {
                surviving.push((c, shifts[k] as usize));
                k += 1;
            }
        }
    }
    assert_eq!(surviving.len(), 1, "5G NR core is double-diagonal");
    let (c0, s0) = surviving[0];
    let mut total = vec![0u8; z];
    for i in 0..4 {
        for (t, &a) in total.iter_mut().zip(&acc[i * z..(i + 1) * z]) {
            *t ^= a;
        }
    }
    let mut known = [false; 4];
    let set_block = |c: usize, val: &[u8], x: &mut [u8], acc: &mut [u8], known: &mut [bool; 4]| {
        x[c * z..(c + 1) * z].copy_from_slice(val);
        known[c - kb] = true;
        for (i, row) in core.iter().enumerate() {
            for e in row.iter().filter(|e| e.col as usize == c) {
                xor_shifted(&mut acc[i * z..(i + 1) * z], val, e.shift as usize);
            }
        }
    };
    let mut p = vec![0u8; z];
    xor_shifted(&mut p, &total, (z - s0) % z);
    set_block(c0, &p, x, acc, &mut known);
    while known.iter().any(|k| !k) {
        let (i, e) = core
            .iter()
            .enumerate()
            .find_map(|(i, row)| {
                let unknown: Vec<&Edge> = row
                    .iter()
                    .filter(parity)
                    .filter(|e| !known[e.col as usize - kb])
                    .collect();
                (unknown.len() == 1).then(|| (i, *unknown[0]))
            })
            .expect("5G NR core peels row by row");
        p.iter_mut().for_each(|b| *b = 0);
        xor_shifted(&mut p, &acc[i * z..(i + 1) * z], (z - e.shift as usize) % z);
        set_block(e.col as usize, &p, x, acc, &mut known);
    }
}
