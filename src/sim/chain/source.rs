//! The source module: the information symbol (with its bits) and Bob's AN
//! symbol z, drawn in this order for every channel use (docs/extending-sim.md).

use super::channel::cn;
use crate::sim::modulation::Modulation;
use num_complex::Complex64;
use rand::Rng;

/// What the source emits for one channel use.
#[derive(Debug, Clone, Copy)]
pub struct Emitted {
    /// Alice's information symbol s (E|s|^2 = 1).
    pub s: Complex64,
    /// The bits of s (0 for Gaussian symbols).
    pub bits: u64,
    /// Bob's artificial-noise symbol z ~ CN(0, 1) (phase I).
    pub z: Complex64,
}

/// The information source and Bob's AN generator.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Source {
    pub modulation: Modulation,
}

impl Source {
    /// Draw s (and its bits), then z: two to three normals per symbol.
    #[inline(always)]
    pub(crate) fn emit<R: Rng + ?Sized>(&self, rng: &mut R) -> Emitted {
        let (s, bits) = self.modulation.draw(rng);
        let z = cn(rng);
        Emitted { s, bits, z }
    }
}
