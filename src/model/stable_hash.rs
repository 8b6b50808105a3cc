//! A stable hash of names for random streams.

/// FNV-1a (64-bit) of `name` (offset basis 0xcbf29ce484222325, prime
/// 0x100000001b3), the one definition: the solver's `Scheme::stream_key` and
/// the simulator's streams (`sim::rng` re-exports it) both use it.
pub fn fnv1a64(name: &str) -> u64 {
    name.bytes().fold(0xCBF2_9CE4_8422_2325, |h, b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01B3)
    })
}
