//! Stable hashes for random streams: of names (FNV-1a) and of words (SplitMix64).

/// FNV-1a (64-bit) of `name` (offset basis 0xcbf29ce484222325, prime
/// 0x100000001b3), the one definition: the solver's `Scheme::stream_key` and
/// the simulator's streams (`sim::rng` re-exports it) both use it.
pub fn fnv1a64(name: &str) -> u64 {
    name.bytes().fold(0xCBF2_9CE4_8422_2325, |h, b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01B3)
    })
}

/// One step of SplitMix64 (Steele, Lea, Flood 2014): a bijective 64-bit mixer,
/// the one definition (`sim::rng` re-exports it; `sim::normal_block` seeds
/// its lanes with it).
pub fn splitmix64(x: u64) -> u64 {
    let mut z = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}
