//! Standard normals in blocks for the chain's hot loop (docs/statistics.md
//! "Random numbers"): [`LANES`] independent Xoshiro256++ generators stepped in
//! lock-step (structure-of-arrays state, a loop LLVM vectorises; compiled for
//! AVX-512, AVX2 and baseline x86-64 and picked at run time, same bits), each
//! word fed to the fast path of the normal ziggurat (the tables of
//! [`super::normal`]). The ~1.5 % of words that fail the
//! fast test are finished in order by the ziggurat's wedge and tail steps with
//! fresh words of the item's scalar generator, and `libm`'s `exp`/`log` (pure
//! Rust, no CPU-feature dispatch), so a block's bits depend only on the seed.
//!
//! Streams: lane l of item seed h starts from `seed_from_u64(splitmix64(h ^
//! LANE_KEY ^ l))`; the item's scalar generator stays `item_rng` (seed h).

use super::normal::{ZIG_NORM_F, ZIG_NORM_R, ZIG_NORM_X, with_exponent};
use super::rng::splitmix64;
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

    /// Fill `out` (length a multiple of [`LANES`]) with independent N(0, scale^2)
    /// draws: word k of the block's lane-major sequence gives draw k; a draw
    /// that fails the fast test takes its extra words from `rng`, in order.
    /// The same code compiled for AVX-512, AVX2 or baseline x86-64, chosen at
    /// run time: integer steps and IEEE mul/sub/compare only (no FMA, no
    /// libm), so the bits are the same on every path (tested).
    #[inline]
    pub fn fill<R: Rng + ?Sized>(&mut self, out: &mut [f64], scale: f64, rng: &mut R) {
        assert!(
            out.len().is_multiple_of(LANES),
            "block length {}",
            out.len()
        );
        let bad = self.fill_fast(out, scale);
        if bad.iter().any(|&m| m != 0) {
            finish(out, &bad, scale, rng);
        }
    }

    /// The fast path of [`BlockNormals::fill`] on the best instruction set of
    /// this CPU: per group of [`LANES`] draws, the mask of lanes to redo.
    pub fn fill_fast(&mut self, out: &mut [f64], scale: f64) -> [u8; MAX_GROUPS] {
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx512f")
                && std::arch::is_x86_feature_detected!("avx512vl")
                && std::arch::is_x86_feature_detected!("avx512dq")
            {
                // SAFETY: the features were detected on this CPU.
                return unsafe { fill_avx512(&mut self.s, out, scale) };
            }
            if std::arch::is_x86_feature_detected!("avx2") {
                // SAFETY: the feature was detected on this CPU.
                return unsafe { fill_avx2(&mut self.s, out, scale) };
            }
        }
        fill_lanes(&mut self.s, out, scale)
    }

    /// The baseline path of [`BlockNormals::fill_fast`] (tests compare the paths).
    pub fn fill_baseline(&mut self, out: &mut [f64], scale: f64) -> [u8; MAX_GROUPS] {
        fill_lanes(&mut self.s, out, scale)
    }
}

/// Groups of [`LANES`] draws per call at most.
pub const MAX_GROUPS: usize = 64;

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx512vl,avx512dq")]
unsafe fn fill_avx512(s: &mut [[u64; LANES]; 4], out: &mut [f64], scale: f64) -> [u8; MAX_GROUPS] {
    fill_lanes(s, out, scale)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn fill_avx2(s: &mut [[u64; LANES]; 4], out: &mut [f64], scale: f64) -> [u8; MAX_GROUPS] {
    fill_lanes(s, out, scale)
}

/// Step the lanes once per group of `out`, write each word's first ziggurat
/// try, and return per group the mask of lanes whose try failed.
#[inline(always)]
#[allow(clippy::needless_range_loop)] // one index over the four state arrays
fn fill_lanes(state: &mut [[u64; LANES]; 4], out: &mut [f64], scale: f64) -> [u8; MAX_GROUPS] {
    assert!(
        out.len() <= LANES * MAX_GROUPS,
        "block length {}",
        out.len()
    );
    let [mut s0, mut s1, mut s2, mut s3] = *state;
    let mut bad = [0u8; MAX_GROUPS];
    for (chunk, m) in out.chunks_exact_mut(LANES).zip(bad.iter_mut()) {
        let mut mask = 0u8;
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
            let (x, limit) = fast(w);
            let failed = x.abs() >= limit;
            // A failed try keeps its word (as f64 bits) for [`finish`].
            chunk[l] = if failed { f64::from_bits(w) } else { x * scale };
            mask |= u8::from(failed) << l;
        }
        *m = mask;
    }
    *state = [s0, s1, s2, s3];
    bad
}

/// The ziggurat's first try from one word: (x, the layer's fast-accept bound).
#[inline(always)]
fn fast(bits: u64) -> (f64, f64) {
    let i = (bits & 0xff) as usize;
    let u = with_exponent(bits >> 12, 1) - 3.0;
    (u * ZIG_NORM_X[i], ZIG_NORM_X[i + 1])
}

/// Redo, in order, the draws of `out` whose first try failed (`bad`: per
/// group the lane mask; `out` holds their words as f64 bits).
#[cold]
#[inline(never)]
fn finish<R: Rng + ?Sized>(out: &mut [f64], bad: &[u8; MAX_GROUPS], scale: f64, rng: &mut R) {
    for (g, &m) in bad.iter().enumerate().take(out.len() / LANES) {
        let mut m = m;
        while m != 0 {
            let v = &mut out[g * LANES + m.trailing_zeros() as usize];
            *v = slow(rng, v.to_bits()) * scale;
            m &= m - 1;
        }
    }
}

/// The ziggurat after a failed fast test of word `bits`: tail, wedge test,
/// and on rejection a new try with a word of `rng`.
fn slow<R: Rng + ?Sized>(rng: &mut R, mut bits: u64) -> f64 {
    let mut x = fast(bits).0;
    loop {
        let i = (bits & 0xff) as usize;
        if i == 0 {
            let u = with_exponent(bits >> 12, 1) - 3.0;
            return tail(rng, u);
        }
        let f = ZIG_NORM_F[i + 1] + (ZIG_NORM_F[i] - ZIG_NORM_F[i + 1]) * uniform01(rng);
        if f < libm::exp(-x * x / 2.0) {
            return x;
        }
        bits = rng.next_u64();
        let (y, limit) = fast(bits);
        if y.abs() < limit {
            return y;
        }
        x = y;
    }
}

/// 53-bit uniform on [0, 1).
#[inline]
fn uniform01<R: Rng + ?Sized>(rng: &mut R) -> f64 {
    (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

/// 52-bit uniform on (0, 1).
#[inline]
fn open01<R: Rng + ?Sized>(rng: &mut R) -> f64 {
    with_exponent(rng.next_u64() >> 12, 0) - (1.0 - f64::EPSILON / 2.0)
}

/// The normal tail beyond R (Marsaglia's exponential rejection), sign of `u`.
fn tail<R: Rng + ?Sized>(rng: &mut R, u: f64) -> f64 {
    let (mut x, mut y) = (1.0f64, 0.0f64);
    while -2.0 * y < x * x {
        x = libm::log(open01(rng)) / ZIG_NORM_R;
        y = libm::log(open01(rng));
    }
    if u < 0.0 {
        x - ZIG_NORM_R
    } else {
        ZIG_NORM_R - x
    }
}
