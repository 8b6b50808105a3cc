//! Layered normalised min-sum decoding of a 5G NR LDPC code block in 16-bit
//! fixed point (docs/coding.md §4): the Z check rows of a base-graph row are
//! one layer, processed together as contiguous i16 lanes (src/coding/lanes.rs),
//! check messages stored compressed, early stop on the syndrome.

use super::lanes::{Geometry, LANES, LayerScratch, RowMessages, layer, syndrome_holds};
use super::nr_ldpc::NrLdpc;

/// Normalisation factor of the min-sum check update (docs/coding.md §4),
/// applied in integers as m - floor(m / 4).
pub const MIN_SUM_SCALE: f32 = 0.75;

/// LLR quantisation step 1/`LLR_SCALE`: a channel LLR L becomes the i16
/// round(8 L) (docs/coding.md §4).
pub const LLR_SCALE: f32 = 8.0;

/// Channel LLRs are clamped to +-`CHANNEL_LLR_MAX` / [`LLR_SCALE`] = +-1024
/// before decoding (fillers, "known 0", sit at +1024); APPs and messages then
/// saturate at +-32767 (LLR +-4096).
pub const CHANNEL_LLR_MAX: i16 = 8191;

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
    llr: Vec<f32>,
    app: Vec<i16>,
    min1: Vec<i16>,
    min2: Vec<i16>,
    index: Vec<i16>,
    sign: Vec<i16>,
    signs: Vec<i8>,
    t: Vec<i16>,
    n1: Vec<i16>,
    n2: Vec<i16>,
    nix: Vec<i16>,
    nsp: Vec<i16>,
    parity: Vec<i16>,
}

impl DecodeOutcome {
    /// A workspace sized for `code` (reusable for any code of the same or smaller size).
    pub fn new(code: &NrLdpc) -> Self {
        let mut o = DecodeOutcome {
            bits: Vec::new(),
            iterations: 0,
            syndrome_ok: false,
            llr: Vec::new(),
            app: Vec::new(),
            min1: Vec::new(),
            min2: Vec::new(),
            index: Vec::new(),
            sign: Vec::new(),
            signs: Vec::new(),
            t: Vec::new(),
            n1: Vec::new(),
            n2: Vec::new(),
            nix: Vec::new(),
            nsp: Vec::new(),
            parity: Vec::new(),
        };
        o.fit(code);
        o
    }

    /// Resizes the buffers for `code` (no allocation when already large enough).
    fn fit(&mut self, code: &NrLdpc) {
        let g = Geometry::new(code.graph.z);
        let rows = &code.graph.rows[..code.rows_used];
        let edges: usize = rows.iter().map(Vec::len).sum();
        let max_deg = rows.iter().map(Vec::len).max().unwrap_or(0);
        self.bits.resize(code.k(), 0);
        self.app.resize(code.graph.bg.cols() * g.stride, 0);
        for v in [
            &mut self.min1,
            &mut self.min2,
            &mut self.index,
            &mut self.sign,
        ] {
            v.resize(rows.len() * g.zp, 0);
        }
        self.signs.resize(edges * g.zp, 0);
        self.t.resize(max_deg * g.zp, 0);
        for v in [&mut self.n1, &mut self.n2, &mut self.nix, &mut self.nsp] {
            v.resize(g.zp, 0);
        }
        self.parity.resize(g.zp, 0);
    }
}

/// A (clamped, NaN-free) LLR to its i16 code round(8 L), within +-[`CHANNEL_LLR_MAX`].
fn quantise(l: f32) -> i16 {
    let m = CHANNEL_LLR_MAX as f32;
    (l * LLR_SCALE).round().clamp(-m, m) as i16
}

impl NrLdpc {
    /// E channel LLRs (ln P(0)/P(1), positive = 0) -> K' bits by layered
    /// normalised min-sum in i16 lanes, stopping once the hard decisions satisfy
    /// the syndrome, at most `max_iterations` (docs/coding.md §4).
    pub fn decode(&self, llr: &[f32], max_iterations: u32, out: &mut DecodeOutcome) {
        out.fit(self);
        let mut full = std::mem::take(&mut out.llr);
        self.rate_recover(llr, &mut full);
        let g = Geometry::new(self.graph.z);
        let (z, stride) = (g.z, g.stride);
        let cols = self.graph.bg.systematic_cols() + self.rows_used;
        for (blk, l) in out
            .app
            .chunks_exact_mut(stride)
            .zip(full.chunks_exact(z))
            .take(cols)
        {
            let (first, rest) = blk.split_at_mut(z);
            for (q, &v) in first.iter_mut().zip(l) {
                *q = quantise(v);
            }
            let (second, pad) = rest.split_at_mut(z);
            second.copy_from_slice(first);
            pad.fill(0);
        }
        out.llr = full;
        let n = self.rows_used * g.zp;
        for v in [&mut out.min1, &mut out.min2, &mut out.index, &mut out.sign] {
            v[..n].fill(0);
        }
        out.signs.fill(0);
        let (iterations, ok) = self.run_iterations(out, max_iterations);
        out.iterations = iterations;
        out.syndrome_ok = ok;
        for (c, bits) in out.bits.chunks_mut(z).enumerate() {
            for (b, &a) in bits.iter_mut().zip(&out.app[c * stride..]) {
                *b = (a < 0) as u8;
            }
        }
    }

    /// The iterations with the widest vector unit the CPU has: (iterations, syndrome).
    fn run_iterations(&self, ws: &mut DecodeOutcome, max_iterations: u32) -> (u32, bool) {
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx512bw") {
                // SAFETY: the CPU has AVX-512F/BW, checked on the line above.
                return unsafe { self.iterations_avx512(ws, max_iterations) };
            }
            if std::arch::is_x86_feature_detected!("avx2") {
                // SAFETY: the CPU has AVX2, checked on the line above.
                return unsafe { self.iterations_avx2(ws, max_iterations) };
            }
        }
        self.iterations_lanes(ws, max_iterations)
    }

    /// [`NrLdpc::iterations_lanes`] compiled for AVX-512BW.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx512f,avx512bw")]
    fn iterations_avx512(&self, ws: &mut DecodeOutcome, max_iterations: u32) -> (u32, bool) {
        self.iterations_lanes(ws, max_iterations)
    }

    /// [`NrLdpc::iterations_lanes`] compiled for AVX2.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn iterations_avx2(&self, ws: &mut DecodeOutcome, max_iterations: u32) -> (u32, bool) {
        self.iterations_lanes(ws, max_iterations)
    }

    /// Layered iterations over the used rows (docs/coding.md §4): each layer
    /// reports whether its checks hold on the APPs it wrote; only when every
    /// layer of an iteration said so (and after the first and the last
    /// iteration) is the exact syndrome computed; a satisfied one stops.
    #[inline(always)]
    fn iterations_lanes(&self, ws: &mut DecodeOutcome, max_iterations: u32) -> (u32, bool) {
        let g = Geometry::new(self.graph.z);
        debug_assert_eq!(g.zp % LANES, 0);
        let zp = g.zp;
        let rows = &self.graph.rows[..self.rows_used];
        for it in 1..=max_iterations {
            let mut clean = true;
            let mut edge_off = 0;
            for (i, row) in rows.iter().enumerate() {
                let deg = row.len();
                let lanes = i * zp..(i + 1) * zp;
                let msg = RowMessages {
                    min1: &mut ws.min1[lanes.clone()],
                    min2: &mut ws.min2[lanes.clone()],
                    index: &mut ws.index[lanes.clone()],
                    sign: &mut ws.sign[lanes],
                };
                let scr = LayerScratch {
                    t: &mut ws.t[..deg * zp],
                    n1: &mut ws.n1,
                    n2: &mut ws.n2,
                    nix: &mut ws.nix,
                    nsp: &mut ws.nsp,
                    parity: &mut ws.parity,
                };
                let signs = &mut ws.signs[edge_off * zp..(edge_off + deg) * zp];
                clean &= layer(row, g, &mut ws.app, msg, signs, scr);
                edge_off += deg;
            }
            if (clean || it == 1 || it == max_iterations)
                && syndrome_holds(rows, g, &ws.app, &mut ws.parity)
            {
                return (it, true);
            }
        }
        if max_iterations == 0 {
            return (0, syndrome_holds(rows, g, &ws.app, &mut ws.parity));
        }
        (max_iterations, false)
    }
}
