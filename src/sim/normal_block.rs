//! Standard normals in blocks for the chain's hot loop (docs/statistics.md
//! "Random numbers"): [`LANES`] independent Xoshiro256++ generators stepped in
//! lock-step (structure-of-arrays state, a loop LLVM vectorises; compiled for
//! AVX-512, AVX2 and baseline x86-64 and picked at run time, same bits), each
//! word the first try of the 1024-box ziggurat of [`super::normal_zig`] (one
//! packed table load per draw). The ~0.43 % of words that fail the fast test
//! are finished in order by the ziggurat's wedge, strip and tail steps with
//! fresh words of the item's scalar generator, so a block's bits depend only
//! on the seed.
//!
//! Streams: lane l of item seed h starts from `seed_from_u64(splitmix64(h ^
//! LANE_KEY ^ l))`; the item's scalar generator stays `item_rng` (seed h).

use super::normal_zig::{LAYERS, first_try, slow, tables};
use crate::model::stable_hash::splitmix64;
use rand::Rng;

/// Generators stepped together; a block's length must be a multiple of this.
pub const LANES: usize = 8;

/// Domain-separation key of the lane seeds from the item seed.
pub const LANE_KEY: u64 = 0x4E0B_1AC5_0000_0000;

/// [`LANES`] Xoshiro256++ states, component-major (`s[k][lane]`).
#[derive(Debug, Clone)]
pub struct BlockNormals {
    s: [[u64; LANES]; 4],
}

impl BlockNormals {
    /// The lanes of item seed `item_seed` (`rng::item_seed`).
    pub fn new(item_seed: u64) -> Self {
        let mut s = [[0u64; LANES]; 4];
        for lane in 0..LANES {
            let mut z = splitmix64(item_seed ^ LANE_KEY ^ lane as u64);
            // Xoshiro256++'s state is not exposed: build it with the same
            // SplitMix64 expansion as its `seed_from_u64` (tested equal).
            for row in s.iter_mut() {
                z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
                let mut v = z;
                v = (v ^ (v >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
                v = (v ^ (v >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
                row[lane] = v ^ (v >> 31);
            }
        }
        BlockNormals { s }
    }

    /// Fill `out` (length a multiple of [`LANES`], at most [`LANES`] x
    /// [`MAX_GROUPS`]) with independent N(0, scale^2) draws: word k of the
    /// block's lane-major sequence gives draw k; a draw that fails the fast
    /// test takes its extra words from `rng`, in order. The same code compiled
    /// for AVX-512, AVX2 or baseline x86-64, chosen at run time: integer steps
    /// and IEEE multiplies only (no FMA, no libm), so the bits are the same on
    /// every path (tested).
    #[inline]
    pub fn fill<R: Rng + ?Sized>(&mut self, out: &mut [f64], scale: f64, rng: &mut R) {
        assert!(
            out.len().is_multiple_of(LANES),
            "block length {}",
            out.len()
        );
        let bad = self.fill_fast(out, scale);
        finish(out, &bad, scale, rng);
    }

    /// The fast path of [`BlockNormals::fill`] on the best instruction set of
    /// this CPU: per group of [`LANES`] draws, byte l = 1 if lane l must be redone.
    pub fn fill_fast(&mut self, out: &mut [f64], scale: f64) -> [u64; MAX_GROUPS] {
        let p = &tables().packed;
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx512f")
                && std::arch::is_x86_feature_detected!("avx512vl")
                && std::arch::is_x86_feature_detected!("avx512dq")
            {
                // SAFETY: the features were detected on this CPU.
                return unsafe { fill_avx512(&mut self.s, out, scale, p) };
            }
            if std::arch::is_x86_feature_detected!("avx2") {
                // SAFETY: the feature was detected on this CPU.
                return unsafe { fill_avx2(&mut self.s, out, scale, p) };
            }
        }
        fill_lanes(&mut self.s, out, scale, p)
    }

    /// The baseline path of [`BlockNormals::fill_fast`] (tests compare the paths).
    pub fn fill_baseline(&mut self, out: &mut [f64], scale: f64) -> [u64; MAX_GROUPS] {
        fill_lanes(&mut self.s, out, scale, &tables().packed)
    }

    /// The AVX2 path of [`BlockNormals::fill_fast`], None on a CPU without AVX2
    /// (tests compare the paths).
    pub fn fill_avx2(&mut self, out: &mut [f64], scale: f64) -> Option<[u64; MAX_GROUPS]> {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the feature was detected on this CPU.
            return Some(unsafe { fill_avx2(&mut self.s, out, scale, &tables().packed) });
        }
        None
    }
}

/// Groups of [`LANES`] draws per call at most.
pub(crate) const MAX_GROUPS: usize = 64;

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx512vl,avx512dq")]
unsafe fn fill_avx512(
    s: &mut [[u64; LANES]; 4],
    out: &mut [f64],
    scale: f64,
    p: &[u64; LAYERS],
) -> [u64; MAX_GROUPS] {
    fill_lanes(s, out, scale, p)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn fill_avx2(
    s: &mut [[u64; LANES]; 4],
    out: &mut [f64],
    scale: f64,
    p: &[u64; LAYERS],
) -> [u64; MAX_GROUPS] {
    fill_lanes(s, out, scale, p)
}

/// Step the lanes once per group of `out`, write each word's first ziggurat
/// try (a failed try keeps its word, as f64 bits, for [`finish`]), and return
/// per group the failed lanes as bytes (one store per group, no reduction).
#[inline(always)]
#[allow(clippy::needless_range_loop)] // one index over the four state arrays
fn fill_lanes(
    state: &mut [[u64; LANES]; 4],
    out: &mut [f64],
    scale: f64,
    p: &[u64; LAYERS],
) -> [u64; MAX_GROUPS] {
    assert!(
        out.len() <= LANES * MAX_GROUPS,
        "block length {}",
        out.len()
    );
    let [mut s0, mut s1, mut s2, mut s3] = *state;
    let mut bad = [0u64; MAX_GROUPS];
    for (chunk, m) in out.chunks_exact_mut(LANES).zip(bad.iter_mut()) {
        let mut failed = [0u8; LANES];
        for l in 0..LANES {
            let w = s0[l]
                .wrapping_add(s3[l])
                .rotate_left(23)
                .wrapping_add(s0[l]);
            let t = s1[l] << 17;
            s2[l] ^= s0[l];
            s3[l] ^= s1[l];
            s1[l] ^= s2[l];
            s0[l] ^= s3[l];
            s2[l] ^= t;
            s3[l] = s3[l].rotate_left(45);
            let (x, fast) = first_try(w, p);
            chunk[l] = if fast { x * scale } else { f64::from_bits(w) };
            failed[l] = u8::from(!fast);
        }
        *m = u64::from_le_bytes(failed);
    }
    *state = [s0, s1, s2, s3];
    bad
}

/// Redo, in order, the draws of `out` whose first try failed (`bad`: per
/// group the failed lanes' bytes; `out` holds their words as f64 bits),
/// skipping eight groups at a time when none failed.
#[inline(never)]
fn finish<R: Rng + ?Sized>(out: &mut [f64], bad: &[u64; MAX_GROUPS], scale: f64, rng: &mut R) {
    let t = tables();
    let groups = out.len() / LANES;
    for (c, masks) in bad[..groups].chunks(8).enumerate() {
        if masks.iter().fold(0, |a, &m| a | m) == 0 {
            continue;
        }
        for (k, &m) in masks.iter().enumerate() {
            let mut m = m;
            while m != 0 {
                let v = &mut out[(c * 8 + k) * LANES + (m.trailing_zeros() / 8) as usize];
                *v = slow(rng, v.to_bits(), t) * scale;
                m &= m - 1;
            }
        }
    }
}
