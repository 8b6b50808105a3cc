//! Layered normalised min-sum decoding of a 5G NR LDPC code block
//! (docs/coding.md §4): the Z check rows of a base-graph row are one layer,
//! processed together as contiguous f32 lanes.

use super::nr_ldpc::NrLdpc;

/// Normalisation factor of the min-sum check update (docs/coding.md §4).
pub const MIN_SUM_SCALE: f32 = 0.75;

const SIGN: u32 = 0x8000_0000;

/// The result of one decode, and the reusable workspace of one decoding thread:
/// build one per thread with [`DecodeOutcome::new`]; [`NrLdpc::decode`] then
/// allocates nothing.
#[derive(Clone, Debug)]
pub struct DecodeOutcome {
    /// The K' decided information bits (0/1).
    pub bits: Vec<u8>,
    /// Layered iterations run (1..=max_iterations; 0 if max_iterations = 0).
    pub iterations: u32,
    /// Whether the hard decisions satisfy every parity check of the processed rows.
    pub syndrome_ok: bool,
    app: Vec<f32>,
    c2v: Vec<f32>,
    t: Vec<f32>,
    min1: Vec<f32>,
    min2: Vec<f32>,
    idx: Vec<u32>,
    sgn: Vec<u32>,
    hard: Vec<u8>,
}

impl DecodeOutcome {
    /// A workspace sized for `code` (reusable for any code of the same or smaller size).
    pub fn new(code: &NrLdpc) -> Self {
        let mut o = DecodeOutcome {
            bits: Vec::new(),
            iterations: 0,
            syndrome_ok: false,
            app: Vec::new(),
            c2v: Vec::new(),
            t: Vec::new(),
            min1: Vec::new(),
            min2: Vec::new(),
            idx: Vec::new(),
            sgn: Vec::new(),
            hard: Vec::new(),
        };
        o.fit(code);
        o
    }

    /// Resizes the buffers for `code` (no allocation when already large enough).
    fn fit(&mut self, code: &NrLdpc) {
        let z = code.graph.z;
        let edges: usize = code.graph.rows[..code.rows_used].iter().map(Vec::len).sum();
        let max_deg = code.graph.rows.iter().map(Vec::len).max().unwrap_or(0);
        self.bits.resize(code.k(), 0);
        self.c2v.resize(edges * z, 0.0);
        self.t.resize(max_deg * z, 0.0);
        self.min1.resize(z, 0.0);
        self.min2.resize(z, 0.0);
        self.idx.resize(z, 0);
        self.sgn.resize(z, 0);
        self.hard.resize(code.n_full(), 0);
    }
}

impl NrLdpc {
    /// E channel LLRs (ln P(0)/P(1), positive = 0) -> K' bits by layered
    /// normalised min-sum, stopping at the first iteration whose hard decisions
    /// satisfy the syndrome, at most `max_iterations` (docs/coding.md §4).
    pub fn decode(&self, llr: &[f32], max_iterations: u32, out: &mut DecodeOutcome) {
        out.fit(self);
        let mut app = std::mem::take(&mut out.app);
        self.rate_recover(llr, &mut app);
        out.app = app;
        let z = self.graph.z;
        let edges: usize = self.graph.rows[..self.rows_used].iter().map(Vec::len).sum();
        out.c2v[..edges * z].iter_mut().for_each(|v| *v = 0.0);
        out.iterations = 0;
        out.syndrome_ok = false;
        for it in 1..=max_iterations {
            self.layered_iteration(out);
            out.iterations = it;
            if self.syndrome_satisfied(out) {
                out.syndrome_ok = true;
                break;
            }
        }
        if max_iterations == 0 {
            out.syndrome_ok = self.syndrome_satisfied(out);
        }
        let k = self.k();
        for (b, &l) in out.bits.iter_mut().zip(&out.app[..k]) {
            *b = (l < 0.0) as u8;
        }
    }

    /// One pass over the used base rows, each a layer of Z checks (docs/coding.md §4).
    fn layered_iteration(&self, ws: &mut DecodeOutcome) {
        let z = self.graph.z;
        let mut c2v_off = 0;
        for row in &self.graph.rows[..self.rows_used] {
            let deg = row.len();
            let c2v = &mut ws.c2v[c2v_off..c2v_off + deg * z];
            c2v_off += deg * z;
            let t = &mut ws.t[..deg * z];
            // Gather: t_e = APP (rotated by the shift) - old check message.
            for (e, edge) in row.iter().enumerate() {
                let s = edge.shift as usize;
                let blk = &ws.app[edge.col as usize * z..(edge.col as usize + 1) * z];
                let te = &mut t[e * z..(e + 1) * z];
                let re = &c2v[e * z..(e + 1) * z];
                let (t_lo, t_hi) = te.split_at_mut(z - s);
                let (r_lo, r_hi) = re.split_at(z - s);
                for ((t, &a), &r) in t_lo.iter_mut().zip(&blk[s..]).zip(r_lo) {
                    *t = a - r;
                }
                for ((t, &a), &r) in t_hi.iter_mut().zip(&blk[..s]).zip(r_hi) {
                    *t = a - r;
                }
            }
            // Two smallest magnitudes, position of the smallest, sign product.
            let (min1, min2) = (&mut ws.min1[..z], &mut ws.min2[..z]);
            let (idx, sgn) = (&mut ws.idx[..z], &mut ws.sgn[..z]);
            min1.iter_mut().for_each(|v| *v = f32::MAX);
            min2.iter_mut().for_each(|v| *v = f32::MAX);
            sgn.iter_mut().for_each(|v| *v = 0);
            for e in 0..deg {
                let te = &t[e * z..(e + 1) * z];
                let eu = e as u32;
                for r in 0..z {
                    let v = te[r];
                    let a = v.abs();
                    let m1 = min1[r];
                    let new = a < m1;
                    let m2 = if a < min2[r] { a } else { min2[r] };
                    min2[r] = if new { m1 } else { m2 };
                    min1[r] = if new { a } else { m1 };
                    idx[r] = if new { eu } else { idx[r] };
                    sgn[r] ^= v.to_bits() & SIGN;
                }
            }
            // New messages and APPs, scattered back through the shift.
            for (e, edge) in row.iter().enumerate() {
                let te = &mut t[e * z..(e + 1) * z];
                let re = &mut c2v[e * z..(e + 1) * z];
                let eu = e as u32;
                for r in 0..z {
                    let v = te[r];
                    let mag = MIN_SUM_SCALE * if idx[r] == eu { min2[r] } else { min1[r] };
                    let s = (sgn[r] ^ v.to_bits()) & SIGN;
                    let m = f32::from_bits(mag.to_bits() | s);
                    re[r] = m;
                    te[r] = v + m;
                }
                let s = edge.shift as usize;
                let blk = &mut ws.app[edge.col as usize * z..(edge.col as usize + 1) * z];
                let (b_lo, b_hi) = blk.split_at_mut(s);
                b_hi.copy_from_slice(&te[..z - s]);
                b_lo.copy_from_slice(&te[z - s..]);
            }
        }
    }

    /// Whether the hard decisions of the APPs satisfy every check of the used rows.
    fn syndrome_satisfied(&self, ws: &mut DecodeOutcome) -> bool {
        let z = self.graph.z;
        let cols = self.graph.bg.systematic_cols() + self.rows_used;
        for (h, &l) in ws.hard[..cols * z].iter_mut().zip(&ws.app[..cols * z]) {
            *h = (l < 0.0) as u8;
        }
        let mut acc = std::mem::take(&mut ws.idx);
        let ok = self.graph.rows[..self.rows_used].iter().all(|row| {
            let a = &mut acc[..z];
            a.iter_mut().for_each(|v| *v = 0);
            for edge in row {
                let s = edge.shift as usize;
                let blk = &ws.hard[edge.col as usize * z..(edge.col as usize + 1) * z];
                let (a_lo, a_hi) = a.split_at_mut(z - s);
                for (x, &b) in a_lo.iter_mut().zip(&blk[s..]) {
                    *x ^= b as u32;
                }
                for (x, &b) in a_hi.iter_mut().zip(&blk[..s]) {
                    *x ^= b as u32;
                }
            }
            a.iter().all(|&v| v == 0)
        });
        ws.idx = acc;
        ok
    }
}
