//! Seed derivation: every work item (slot, batch) carries its own generator.
//!
//! The generator is the portable, named `Xoshiro256PlusPlus` (never `StdRng`
//! or `SmallRng`, whose streams may change between releases). Its 64-bit seed
//! is a SplitMix64 hash chain of (seed, stream, slot, batch); the generator
//! then expands that seed with SplitMix64 (`seed_from_u64`). Results therefore
//! depend only on these four numbers, not on the thread that runs the item.

use rand::SeedableRng;
use rand_xoshiro::Xoshiro256PlusPlus;

/// One step of SplitMix64 (Steele, Lea, Flood 2014): a bijective 64-bit mixer.
pub fn splitmix64(x: u64) -> u64 {
    let mut z = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The 64-bit seed of work item (slot, batch) of stream `stream` under master `seed`.
pub fn item_seed(seed: u64, stream: u64, slot: u64, batch: u64) -> u64 {
    let mut h = splitmix64(seed ^ 0x5EC0_0A11_D5EE_D000);
    for (k, v) in [stream, slot, batch].into_iter().enumerate() {
        h = splitmix64(h ^ splitmix64(v.wrapping_add((k as u64 + 1) << 56)));
    }
    h
}

/// The generator of work item (slot, batch).
pub fn item_rng(seed: u64, stream: u64, slot: u64, batch: u64) -> Xoshiro256PlusPlus {
    Xoshiro256PlusPlus::seed_from_u64(item_seed(seed, stream, slot, batch))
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
}
