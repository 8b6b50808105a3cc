//! The source module: the information symbol (with its bits) and Bob's AN
//! symbol z, drawn in this order for every channel use (docs/extending-sim.md).

use crate::sim::modulation::Modulation;
use crate::sim::normal::standard_normal;
use num_complex::Complex64;
use rand::Rng;
use std::f64::consts::FRAC_1_SQRT_2;

/// One CN(0, 1) draw (two standard normals, real part first).
#[inline(always)]
pub fn cn<R: Rng + ?Sized>(rng: &mut R) -> Complex64 {
    let re = standard_normal(rng);
    let im = standard_normal(rng);
    Complex64::new(re * FRAC_1_SQRT_2, im * FRAC_1_SQRT_2)
}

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
