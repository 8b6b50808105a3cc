//! Seed derivation: every work item (slot, batch) carries its own generator.
//!
//! The generator is the portable, named `Xoshiro256PlusPlus` (never `StdRng`
//! or `SmallRng`, whose streams may change between releases). Its 64-bit seed
//! is a SplitMix64 hash chain of (seed, stream, slot, batch); the generator
//! then expands that seed with SplitMix64 (`seed_from_u64`). Results therefore
//! depend only on these four numbers, not on the thread that runs the item.

use super::normal_block::BlockNormals;
use rand::SeedableRng;
use rand_xoshiro::Xoshiro256PlusPlus;

/// One step of SplitMix64 (one definition, in `model::stable_hash`).
pub use crate::model::stable_hash::splitmix64;

/// The 64-bit seed of work item (slot, batch) of stream `stream` under master `seed`.
pub fn item_seed(seed: u64, stream: u64, slot: u64, batch: u64) -> u64 {
    let mut h = splitmix64(seed ^ 0x5EC0_0A11_D5EE_D000);
    for (k, v) in [stream, slot, batch].into_iter().enumerate() {
        h = splitmix64(h ^ splitmix64(v.wrapping_add((k as u64 + 1) << 56)));
    }
    h
}

/// FNV-1a (64-bit) of a scheme's name: its stable key in random streams
/// (one definition, in `model::stable_hash`).
pub use crate::model::stable_hash::fnv1a64;

/// The stream id of (global grid point, scheme name) in a sweep: a SplitMix64
/// chain of the point index and the FNV-1a hash of the name (docs/hdf5-layout.md,
/// "Random streams"). Independent of the shard and of the thread count.
pub(crate) fn sweep_stream(point: u64, scheme: &str) -> u64 {
    splitmix64(splitmix64(point ^ 0x5EE9_0000_0000_0001) ^ fnv1a64(scheme))
}

/// The stream of `scheme` in a single run (`simulate`, `validate`): that of
/// point 0 of a sweep, so a one-point sweep with `--trials` draws the same
/// numbers, and adding or reordering schemes changes no scheme's draws.
pub(crate) fn scheme_stream(scheme: &str) -> u64 {
    sweep_stream(0, scheme)
}

/// The generator of work item (slot, batch).
pub fn item_rng(seed: u64, stream: u64, slot: u64, batch: u64) -> Xoshiro256PlusPlus {
    Xoshiro256PlusPlus::seed_from_u64(item_seed(seed, stream, slot, batch))
}

/// The random streams of one chain work item: the scalar generator (block
/// coefficients, symbol bits, the normals' slow path) and the per-symbol
/// normals in blocks, both keyed by the item seed (docs/statistics.md "Random numbers").
#[derive(Debug, Clone)]
pub struct ItemStreams {
    pub rng: Xoshiro256PlusPlus,
    pub normals: BlockNormals,
}

/// The streams of chain work item (slot, batch) of stream `stream` under `seed`.
pub fn item_streams(seed: u64, stream: u64, slot: u64, batch: u64) -> ItemStreams {
    let h = item_seed(seed, stream, slot, batch);
    ItemStreams {
        rng: Xoshiro256PlusPlus::seed_from_u64(h),
        normals: BlockNormals::new(h),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seeds_differ_per_coordinate() {
        let base = item_seed(1, 2, 3, 4);
        assert_ne!(base, item_seed(0, 2, 3, 4));
        assert_ne!(base, item_seed(1, 0, 3, 4));
        assert_ne!(base, item_seed(1, 2, 0, 4));
        assert_ne!(base, item_seed(1, 2, 3, 0));
        // Swapping coordinates must not collide.
        assert_ne!(item_seed(1, 2, 3, 4), item_seed(1, 2, 4, 3));
    }

    #[test]
    fn fnv1a_matches_reference_vectors() {
        // Reference values of FNV-1a 64 (Fowler, Noll, Vo test suite).
        assert_eq!(fnv1a64(""), 0xcbf2_9ce4_8422_2325);
        assert_eq!(fnv1a64("a"), 0xaf63_dc4c_8601_ec8c);
        assert_eq!(fnv1a64("foobar"), 0x8594_4171_f739_67e8);
    }

    #[test]
    fn sweep_streams_differ_by_point_and_scheme() {
        let s = sweep_stream(7, "JTDORA");
        assert_ne!(s, sweep_stream(8, "JTDORA"));
        assert_ne!(s, sweep_stream(7, "TDPC"));
        assert_eq!(s, sweep_stream(7, "JTDORA"));
    }
}
